//! Finite-element modal data addressed as the report addresses it — by (grid id, degree of
//! freedom), `B_c(128, 2, 1)` — never by raw row numbers in user code (NASA CR-169360 Chapter V
//! eqs 5.1–5.4, Table 5.1).

use std::collections::HashMap;

use faer::{Mat, MatRef};

use super::{modal_state_space, ModelError, StatePair};
use crate::linalg::check_finite;

/// Degrees of freedom per grid point: T1 T2 T3 R1 R2 R3 (NASTRAN's order), numbered 1–6.
pub const DOF_PER_POINT: usize = 6;

/// A degree of freedom of a grid point, in NASTRAN's order: translations T1 T2 T3 and rotations
/// R1 R2 R3 about x, y, z. Files and the command line number them 1–6 as the report does
/// (`B_c(128, 2, 1)`: grid 128, dof 2 = T2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// Translation along x (dof 1).
    T1,
    /// Translation along y (dof 2).
    T2,
    /// Translation along z (dof 3).
    T3,
    /// Rotation about x (dof 4).
    R1,
    /// Rotation about y (dof 5).
    R2,
    /// Rotation about z (dof 6).
    R3,
}

impl Dof {
    /// The six, in order.
    pub const ALL: [Dof; 6] = [Dof::T1, Dof::T2, Dof::T3, Dof::R1, Dof::R2, Dof::R3];

    /// The dof numbered `n` (1–6), as files and the report number them.
    pub fn from_number(n: u8) -> Option<Dof> {
        Dof::ALL.get(usize::from(n).checked_sub(1)?).copied()
    }

    /// The 1-based number (1–6).
    pub fn number(self) -> u8 {
        self as u8 + 1
    }

    /// The 0-based offset within a grid point's six rows.
    pub fn offset(self) -> usize {
        self as usize
    }

    /// Whether it is a rotation (R1–R3: the load is a torque, N·m).
    pub fn is_rotation(self) -> bool {
        self.offset() >= 3
    }
}

impl std::str::FromStr for Dof {
    type Err = ModelError;

    /// `1`–`6` or `T1 T2 T3 R1 R2 R3` (any case).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let by_name = Dof::ALL
            .iter()
            .copied()
            .find(|d| format!("{d:?}").eq_ignore_ascii_case(t));
        by_name
            .or_else(|| t.parse::<u8>().ok().and_then(Dof::from_number))
            .ok_or_else(|| ModelError::BadGridDof {
                text: crate::text::excerpt(s),
                why: "the dof is not 1-6 or T1..R3",
            })
    }
}

/// A grid point's degree of freedom: where an actuator, a sensor or a load acts, written
/// `GRID:DOF` as Table 5.1 lists the actuators (`128:2`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GridDof {
    /// The grid point's id.
    pub grid: u32,
    /// The degree of freedom.
    pub dof: Dof,
}

impl GridDof {
    /// Grid `grid`, dof numbered `dof` (1–6).
    ///
    /// # Errors
    /// [`ModelError::BadGridDof`] for a dof outside 1–6.
    pub fn new(grid: u32, dof: u8) -> Result<GridDof, ModelError> {
        let dof = Dof::from_number(dof).ok_or_else(|| ModelError::BadGridDof {
            text: format!("{grid}:{dof}"),
            why: "the dof is not 1-6",
        })?;
        Ok(GridDof { grid, dof })
    }
}

impl std::fmt::Display for GridDof {
    /// `GRID:DOF` with the dof's number, as Table 5.1 (`128:2`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.grid, self.dof.number())
    }
}

impl std::str::FromStr for GridDof {
    type Err = ModelError;

    /// `GRID:DOF` or `GRID,DOF`, the dof 1–6 or T1 T2 T3 R1 R2 R3.
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let bad = |why: &'static str| ModelError::BadGridDof {
            text: crate::text::excerpt(text),
            why,
        };
        let (g, d) = text
            .split_once([':', ','])
            .ok_or_else(|| bad("expected GRID:DOF, e.g. 128:2"))?;
        let grid = g
            .trim()
            .parse::<u32>()
            .map_err(|_| bad("the grid is not a grid id"))?;
        let dof = d
            .parse::<Dof>()
            .map_err(|_| bad("the dof is not 1-6 or T1..R3"))?;
        Ok(GridDof { grid, dof })
    }
}

/// Mode shapes at grid points with their frequencies and modal masses.
#[derive(Clone, Debug)]
pub struct ModalData {
    grids: Vec<u32>,
    index: HashMap<u32, usize>,
    /// Frequencies ωᵢ (rad/s; 0 for rigid-body modes).
    pub frequencies: Vec<f64>,
    /// Modal masses mᵢ > 0.
    pub modal_masses: Vec<f64>,
    /// φ: 6 rows per grid point (dof 1–6 in order), one column per mode.
    pub shapes: Mat<f64>,
    coords: Option<Vec<[f64; 3]>>,
}

impl ModalData {
    /// Validated modal data: distinct grid ids, 6 rows per grid, one frequency and modal mass
    /// per mode, finite entries.
    ///
    /// # Errors
    /// [`ModelError::Shape`] (inconsistent sizes, repeated grid id), [`ModelError::Linalg`]
    /// (NaN/Inf, naming the entry), [`ModelError::BadMode`] (mass ≤ 0, negative frequency).
    pub fn new(
        grids: Vec<u32>,
        shapes: Mat<f64>,
        frequencies: Vec<f64>,
        modal_masses: Vec<f64>,
    ) -> Result<Self, ModelError> {
        if shapes.nrows() != DOF_PER_POINT * grids.len() {
            return Err(ModelError::Shape {
                what: "mode shapes",
                expected: format!("{} rows (6 per grid point)", DOF_PER_POINT * grids.len()),
                found: format!("{} rows", shapes.nrows()),
            });
        }
        let nm = shapes.ncols();
        if frequencies.len() != nm || modal_masses.len() != nm {
            return Err(ModelError::Shape {
                what: "modal data",
                expected: format!("{nm} frequencies and modal masses (one per mode)"),
                found: format!("{} and {}", frequencies.len(), modal_masses.len()),
            });
        }
        check_finite(shapes.as_ref(), "mode shapes")?;
        for (i, (&m, &w)) in modal_masses.iter().zip(&frequencies).enumerate() {
            if !(m.is_finite() && m > 0.0) {
                return Err(ModelError::BadMode {
                    mode: i,
                    what: format!("modal mass {m} must be finite and > 0"),
                });
            }
            if !(w.is_finite() && w >= 0.0) {
                return Err(ModelError::BadMode {
                    mode: i,
                    what: format!("frequency {w} must be finite and >= 0"),
                });
            }
        }
        let mut index = HashMap::with_capacity(grids.len());
        for (i, &g) in grids.iter().enumerate() {
            if index.insert(g, i).is_some() {
                return Err(ModelError::Shape {
                    what: "grid ids",
                    expected: "distinct ids".into(),
                    found: format!("grid {g} twice"),
                });
            }
        }
        Ok(ModalData {
            grids,
            index,
            frequencies,
            modal_masses,
            shapes,
            coords: None,
        })
    }

    /// The same data with the grid points' coordinates (body axes; one per grid, in grid order —
    /// [`crate::model::geometry`] converts the report's cylindrical data).
    ///
    /// # Errors
    /// [`ModelError::Shape`] for a wrong count or a non-finite coordinate (naming the grid).
    pub fn with_coordinates(mut self, coords: Vec<[f64; 3]>) -> Result<Self, ModelError> {
        if coords.len() != self.grids.len() {
            return Err(ModelError::Shape {
                what: "grid coordinates",
                expected: format!("{} (one per grid)", self.grids.len()),
                found: format!("{}", coords.len()),
            });
        }
        if let Some(i) = coords.iter().position(|c| c.iter().any(|x| !x.is_finite())) {
            return Err(ModelError::Shape {
                what: "grid coordinates",
                expected: "finite".into(),
                found: format!("{:?} at grid {}", coords[i], self.grids[i]),
            });
        }
        self.coords = Some(coords);
        Ok(self)
    }

    /// The coordinates of every grid (grid order), when given.
    pub fn coordinates(&self) -> Option<&[[f64; 3]]> {
        self.coords.as_deref()
    }

    /// The coordinates of one grid, when given.
    ///
    /// # Errors
    /// As [`ModalData::row`] for an unknown grid.
    pub fn coordinate(&self, grid: u32) -> Result<Option<[f64; 3]>, ModelError> {
        let r = self.row(GridDof { grid, dof: Dof::T1 })?;
        Ok(self.coords.as_ref().map(|c| c[r / DOF_PER_POINT]))
    }

    /// Grid ids in row order.
    pub fn grids(&self) -> &[u32] {
        &self.grids
    }

    /// Modes.
    pub fn modes(&self) -> usize {
        self.shapes.ncols()
    }

    /// The row of a grid point's degree of freedom.
    ///
    /// # Errors
    /// [`ModelError::Shape`] naming a grid the model does not have.
    pub fn row(&self, at: GridDof) -> Result<usize, ModelError> {
        let p = *self.index.get(&at.grid).ok_or_else(|| ModelError::Shape {
            what: "actuator or sensor grid id",
            expected: "a grid of the model".into(),
            found: format!("grid {}", at.grid),
        })?;
        Ok(DOF_PER_POINT * p + at.dof.offset())
    }

    /// φ⁽ᵐᵒᵈᵉ⁾ at a grid point's dof; mode 0-based.
    ///
    /// # Errors
    /// As [`ModalData::row`], and a mode out of range.
    pub fn phi(&self, mode: usize, at: GridDof) -> Result<f64, ModelError> {
        let r = self.row(at)?;
        if mode >= self.modes() {
            return Err(ModelError::BadMode {
                mode,
                what: format!("the model has {} modes", self.modes()),
            });
        }
        Ok(self.shapes[(r, mode)])
    }

    /// The influence matrix B_c (6·points × p): actuator j is a unit force (or torque, dof 4–6)
    /// at (grid, dof) — `B_c(grid, dof, j) = 1` in the report's notation.
    ///
    /// # Errors
    /// As [`ModalData::row`].
    pub fn influence(&self, actuators: &[GridDof]) -> Result<Mat<f64>, ModelError> {
        let mut b = Mat::<f64>::zeros(self.shapes.nrows(), actuators.len());
        for (j, &at) in actuators.iter().enumerate() {
            b[(self.row(at)?, j)] = 1.0;
        }
        Ok(b)
    }

    /// φᵀB_c (modes × p): for unit actuators, row (grid, dof) of φ for each actuator — O(N p),
    /// without forming B_c.
    ///
    /// # Errors
    /// As [`ModalData::row`].
    pub fn modal_input(&self, actuators: &[GridDof]) -> Result<Mat<f64>, ModelError> {
        let rows: Vec<usize> = actuators
            .iter()
            .map(|&at| self.row(at))
            .collect::<Result<_, _>>()?;
        Ok(Mat::from_fn(self.modes(), rows.len(), |n, j| {
            self.shapes[(rows[j], n)]
        }))
    }

    /// The modal state pair of eqs 5.3–5.4 for these actuators.
    ///
    /// # Errors
    /// As [`ModalData::row`] and [`modal_state_space`].
    pub fn state_pair(&self, actuators: &[GridDof]) -> Result<StatePair, ModelError> {
        let pb = self.modal_input(actuators)?;
        modal_state_space(&self.modal_masses, &self.frequencies, pb.as_ref())
    }

    /// φᵀB for a general influence matrix `b` (6·points × p), by one product.
    ///
    /// # Errors
    /// [`ModelError::Shape`] when `b` has the wrong row count.
    pub fn modal_input_general(&self, b: MatRef<'_, f64>) -> Result<Mat<f64>, ModelError> {
        if b.nrows() != self.shapes.nrows() {
            return Err(ModelError::Shape {
                what: "influence matrix",
                expected: format!("{} rows", self.shapes.nrows()),
                found: format!("{} rows", b.nrows()),
            });
        }
        Ok(self.shapes.transpose() * b)
    }

    /// The translational components (T1 T2 T3) at `grids`, in that order, as the coupling
    /// coefficients take mode shapes (rows `3i + β`); the model's other grids carry no lumped
    /// mass and are left out.
    ///
    /// # Errors
    /// [`ModelError::Shape`] naming a grid the model does not have.
    pub fn translations_at(&self, grids: &[u32]) -> Result<Mat<f64>, ModelError> {
        let rows: Vec<usize> = grids
            .iter()
            .map(|&grid| self.row(GridDof { grid, dof: Dof::T1 }))
            .collect::<Result<_, _>>()?;
        Ok(Mat::from_fn(3 * grids.len(), self.modes(), |r, n| {
            self.shapes[(rows[r / 3] + r % 3, n)]
        }))
    }
}
