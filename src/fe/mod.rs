//! Finite elements for large space structures: 3-D Euler–Bernoulli frame elements (12 dof:
//! axial, torsion, two bending planes) and bars (truss members, cables without pre-tension),
//! lumped or consistent masses plus point masses, sparse assembly of K and M, supports; and the
//! lowest modes of `Kφ = ω²Mφ` ([`eigen`]) — the "structural dynamics" box of the report's
//! Fig. 1 software chain, which it marks "in progress".
//!
//! # Conventions
//! Six dof per node, NASTRAN's order T1 T2 T3 R1 R2 R3 (0-based 0–5 here); SI units
//! throughout. A frame element's local x axis runs from its first node to its second; its local
//! y axis is the component of the element's `orientation` vector normal to x, and z = x × y, so
//! `iy` is the second moment about local y (bending in the x–z plane) and `iz` about local z
//! (bending in x–y). Dof no element stiffens and no mass loads (the rotations of a node only
//! bars reach, say) are dropped from the assembled system and reported
//! ([`Assembled::inactive`]), since they would make K − σM singular for every σ.
//!
//! # References
//! J. S. Przemieniecki, *Theory of Matrix Structural Analysis* (1968), §5.6 and §11.3 (the
//! element stiffness and consistent mass matrices used here); NASA CR-169360 Fig. 1.

// Index loops mirror the element matrices; `!(x > 0)` rejects NaN on purpose.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod eigen;

use std::collections::HashMap;

use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;
use serde::Serialize;

/// Dof per node.
pub const DOF: usize = 6;

/// Errors of the finite-element kernels.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeError {
    /// A node, element, section, point mass or support that cannot be used.
    #[error("{item}: {why}")]
    Item {
        /// The item, as the model numbers it ("frame 3 (0-based)", "node 1101").
        item: String,
        /// What is wrong with it.
        why: String,
    },
    /// A property outside its range.
    #[error("{what} = {value}: {why}")]
    Value {
        /// The property, with its item ("section 0 (0-based): E").
        what: String,
        /// The value.
        value: f64,
        /// The rule.
        why: &'static str,
    },
    /// The model has no free dof with mass.
    #[error("the model has no free degree of freedom with mass: nothing vibrates")]
    Empty,
    /// A factorisation failed: K − σM is not positive definite (a mechanism with mass, a
    /// negative stiffness, or a shift above an eigenvalue).
    #[error("{what} is not positive definite: {why}")]
    NotPositiveDefinite {
        /// Which matrix.
        what: String,
        /// What the factorisation or the eigenvalues showed.
        why: String,
    },
    /// The eigensolver did not converge.
    #[error("{what}: {detail}")]
    NoConvergence {
        /// Which solver.
        what: &'static str,
        /// Iterations and residuals.
        detail: String,
    },
    /// A request the solver cannot serve: shapes, counts, options.
    #[error("{what}: {why}")]
    Request {
        /// What was asked.
        what: &'static str,
        /// Why it cannot be served.
        why: String,
    },
}

/// Cross-section and material of a frame element (SI: Pa, m², m⁴, kg/m³). As a serde record
/// (model specs in TOML), unknown fields are errors and an absent `density` is 0 (a massless
/// element, whose mass is carried by point masses).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Young's modulus E.
    pub e: f64,
    /// Shear modulus G.
    pub g: f64,
    /// Area A.
    pub area: f64,
    /// Second moment about local y, I_y (bending in the local x–z plane).
    pub iy: f64,
    /// Second moment about local z, I_z (bending in the local x–y plane).
    pub iz: f64,
    /// Torsion constant J (St Venant).
    pub j: f64,
    /// Density ρ (the element's mass per length is ρA; its torsional inertia per length
    /// ρ(I_y + I_z)).
    #[serde(default)]
    pub density: f64,
}

impl Section {
    /// A thin-walled circular tube of diameter `d` and wall `t` (m), massless: A = πdt,
    /// I = πd³t/8, J = 2I.
    pub fn tube(e: f64, g: f64, d: f64, t: f64) -> Self {
        let i = std::f64::consts::PI * d.powi(3) * t / 8.0;
        Section {
            e,
            g,
            area: std::f64::consts::PI * d * t,
            iy: i,
            iz: i,
            j: 2.0 * i,
            density: 0.0,
        }
    }
}

/// A frame element between two nodes (indices into [`FeModel::nodes`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Frame {
    /// The nodes (0-based indices).
    pub nodes: [usize; 2],
    /// Index into [`FeModel::sections`].
    pub section: usize,
    /// A vector not parallel to the element fixing its local y axis.
    pub orientation: [f64; 3],
}

/// A bar (axial force only: truss member or cable) between two nodes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bar {
    /// The nodes (0-based indices).
    pub nodes: [usize; 2],
    /// Axial stiffness E·A (N).
    pub ea: f64,
    /// Mass per length ρA (kg/m).
    pub mass_per_length: f64,
}

/// A lumped mass at a node, with optional rotary inertias about the global axes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointMass {
    /// The node (0-based index).
    pub node: usize,
    /// Mass (kg).
    pub mass: f64,
    /// Rotary inertias about the global x, y, z axes through the node (kg·m²).
    pub inertia: [f64; 3],
}

/// How element masses are distributed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum MassKind {
    /// Consistent (the element's shape functions): frequency error O(h⁴) for bending.
    #[default]
    Consistent,
    /// Lumped: half the element's mass at each end on the translations (and half its
    /// torsional inertia on the axial rotation); no rotary inertia for bending: O(h²).
    Lumped,
}

/// A frame/bar model.
#[derive(Clone, Debug, Default, Serialize)]
pub struct FeModel {
    /// Node ids (grid ids as a FE program numbers them), one per node.
    pub ids: Vec<u32>,
    /// Node coordinates (m).
    pub nodes: Vec<[f64; 3]>,
    /// Frame sections.
    pub sections: Vec<Section>,
    /// Frame elements.
    pub frames: Vec<Frame>,
    /// Bars.
    pub bars: Vec<Bar>,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Fixed dof: (node index, dof 0–5).
    pub supports: Vec<(usize, usize)>,
    /// Mass distribution of the elements.
    pub mass_kind: MassKind,
}

/// The assembled system on the active dof.
#[derive(Clone, Debug)]
pub struct Assembled {
    /// Stiffness (symmetric, both triangles stored), active dof × active dof.
    pub k: SparseColMat<usize, f64>,
    /// Mass (symmetric, both triangles stored).
    pub m: SparseColMat<usize, f64>,
    /// For each active dof, its global dof `6 · node + d`.
    pub dofs: Vec<usize>,
    /// Global dof that are free but neither stiffened nor loaded with mass (dropped).
    pub inactive: Vec<usize>,
    /// Total mass of the model (kg): elements and point masses.
    pub total_mass: f64,
}

impl Assembled {
    /// Shapes on the active dof (rows as [`Assembled::dofs`]) spread to all six dof of each of
    /// `nodes` nodes (fixed and inactive dof zero): `6 · nodes` rows, one column per mode, as
    /// the modal data of [`crate::model::ModalData`] has them.
    pub fn nodal_shapes(&self, shapes: &Mat<f64>, nodes: usize) -> Mat<f64> {
        let mut out = Mat::<f64>::zeros(DOF * nodes, shapes.ncols());
        for (r, &g) in self.dofs.iter().enumerate() {
            for c in 0..shapes.ncols() {
                out[(g, c)] = shapes[(r, c)];
            }
        }
        out
    }
}

fn item(item: impl Into<String>, why: impl Into<String>) -> FeError {
    FeError::Item {
        item: item.into(),
        why: why.into(),
    }
}

fn positive(what: &str, v: f64) -> Result<(), FeError> {
    if !(v.is_finite() && v > 0.0) {
        return Err(FeError::Value {
            what: what.to_string(),
            value: v,
            why: "must be finite and > 0",
        });
    }
    Ok(())
}

fn non_negative(what: &str, v: f64) -> Result<(), FeError> {
    if !(v.is_finite() && v >= 0.0) {
        return Err(FeError::Value {
            what: what.to_string(),
            value: v,
            why: "must be finite and >= 0",
        });
    }
    Ok(())
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// The local frame `[ex; ey; ez]` (rows) of an element from `a` to `b` with the orientation
/// vector `v`, and its length.
fn local_frame(
    a: [f64; 3],
    b: [f64; 3],
    v: [f64; 3],
    what: &str,
) -> Result<([[f64; 3]; 3], f64), FeError> {
    let d = sub(b, a);
    let l = norm(d);
    if !(l > 0.0 && l.is_finite()) {
        return Err(item(what, format!("its nodes coincide (length {l})")));
    }
    let ex = scale(d, 1.0 / l);
    let z = cross(ex, v);
    let nz = norm(z);
    // the orientation must make an angle of more than ~1e-6 rad with the element
    if !(nz > 1e-6 * norm(v)) || !nz.is_finite() {
        return Err(item(
            what,
            format!("the orientation vector {v:?} is parallel to the element (or zero)"),
        ));
    }
    let ez = scale(z, 1.0 / nz);
    let ey = cross(ez, ex);
    Ok(([ex, ey, ez], l))
}

/// Local 12 × 12 stiffness of a frame element (Przemieniecki eq 5.115).
pub fn frame_stiffness_local(s: &Section, l: f64) -> [[f64; 12]; 12] {
    let mut k = [[0.0; 12]; 12];
    let ea = s.e * s.area / l;
    let gj = s.g * s.j / l;
    k[0][0] = ea;
    k[6][6] = ea;
    k[0][6] = -ea;
    k[6][0] = -ea;
    k[3][3] = gj;
    k[9][9] = gj;
    k[3][9] = -gj;
    k[9][3] = -gj;
    // bending in x–y (about z): v1 θz1 v2 θz2 = 1 5 7 11
    let c = s.e * s.iz / (l * l * l);
    let b = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ];
    let idx = [1, 5, 7, 11];
    for r in 0..4 {
        for q in 0..4 {
            k[idx[r]][idx[q]] += c * b[r][q];
        }
    }
    // bending in x–z (about y): w1 θy1 w2 θy2 = 2 4 8 10, rotations of the opposite sign
    let c = s.e * s.iy / (l * l * l);
    let idx = [2, 4, 8, 10];
    let sgn = [1.0, -1.0, 1.0, -1.0];
    for r in 0..4 {
        for q in 0..4 {
            k[idx[r]][idx[q]] += c * b[r][q] * sgn[r] * sgn[q];
        }
    }
    k
}

/// Local 12 × 12 mass of a frame element: consistent (Przemieniecki eq 11.41, without the
/// rotary inertia of bending) or lumped.
pub fn frame_mass_local(s: &Section, l: f64, kind: MassKind) -> [[f64; 12]; 12] {
    let mut m = [[0.0; 12]; 12];
    let mass = s.density * s.area * l;
    let torsion = s.density * (s.iy + s.iz) * l;
    match kind {
        MassKind::Lumped => {
            for d in [0, 1, 2, 6, 7, 8] {
                m[d][d] = mass / 2.0;
            }
            m[3][3] = torsion / 2.0;
            m[9][9] = torsion / 2.0;
        }
        MassKind::Consistent => {
            for (a, b, f) in [(0, 6, mass), (3, 9, torsion)] {
                m[a][a] = f / 3.0;
                m[b][b] = f / 3.0;
                m[a][b] = f / 6.0;
                m[b][a] = f / 6.0;
            }
            let c = mass / 420.0;
            let b = [
                [156.0, 22.0 * l, 54.0, -13.0 * l],
                [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
                [54.0, 13.0 * l, 156.0, -22.0 * l],
                [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
            ];
            let sgn = [1.0, -1.0, 1.0, -1.0];
            for (idx, flip) in [([1, 5, 7, 11], false), ([2, 4, 8, 10], true)] {
                for r in 0..4 {
                    for q in 0..4 {
                        let s = if flip { sgn[r] * sgn[q] } else { 1.0 };
                        m[idx[r]][idx[q]] += c * b[r][q] * s;
                    }
                }
            }
        }
    }
    m
}

/// `Tᵀ A T` for the 12 × 12 block-diagonal rotation `T = diag(R, R, R, R)`, `R` the local frame.
fn rotate(a: &[[f64; 12]; 12], r: &[[f64; 3]; 3]) -> [[f64; 12]; 12] {
    // (Tᵀ A T)_{ij} = Σ_{p,q} T_{pi} A_{pq} T_{qj}, T_{pi} = R_{p%3, i%3} when p/3 == i/3
    let mut at = [[0.0; 12]; 12];
    for p in 0..12 {
        for j in 0..12 {
            let bj = j / 3;
            let mut s = 0.0;
            for q in 3 * bj..3 * bj + 3 {
                s += a[p][q] * r[q % 3][j % 3];
            }
            at[p][j] = s;
        }
    }
    let mut out = [[0.0; 12]; 12];
    for i in 0..12 {
        let bi = i / 3;
        for j in 0..12 {
            let mut s = 0.0;
            for p in 3 * bi..3 * bi + 3 {
                s += r[p % 3][i % 3] * at[p][j];
            }
            out[i][j] = s;
        }
    }
    out
}

impl FeModel {
    /// Checks the model: distinct node ids, finite coordinates, elements on existing distinct
    /// nodes with usable orientation, positive properties, supports in range.
    ///
    /// # Errors
    /// [`FeError::Item`] naming the node, element, section, point mass or support;
    /// [`FeError::Value`] naming the property out of range.
    pub fn validate(&self) -> Result<(), FeError> {
        let n = self.nodes.len();
        if self.ids.len() != n {
            return Err(item(
                "node ids",
                format!("{} ids for {n} nodes: one id per node", self.ids.len()),
            ));
        }
        let mut seen = HashMap::with_capacity(n);
        for (i, (&id, x)) in self.ids.iter().zip(&self.nodes).enumerate() {
            if let Some(j) = seen.insert(id, i) {
                return Err(item(
                    format!("node id {id}"),
                    format!("is used by nodes {j} and {i} (0-based)"),
                ));
            }
            if x.iter().any(|c| !c.is_finite()) {
                return Err(item(
                    format!("node {id}"),
                    format!("coordinates {x:?} are not finite"),
                ));
            }
        }
        for (k, s) in self.sections.iter().enumerate() {
            let w = |f: &str| format!("section {k} (0-based): {f}");
            positive(&w("E"), s.e)?;
            positive(&w("G"), s.g)?;
            positive(&w("A"), s.area)?;
            positive(&w("Iy"), s.iy)?;
            positive(&w("Iz"), s.iz)?;
            positive(&w("J"), s.j)?;
            non_negative(&w("density"), s.density)?;
        }
        let node_ok = |e: &str, nodes: [usize; 2]| -> Result<(), FeError> {
            if nodes[0] >= n || nodes[1] >= n {
                return Err(item(
                    e,
                    format!("node index {nodes:?} out of range ({n} nodes)"),
                ));
            }
            if nodes[0] == nodes[1] {
                return Err(item(e, format!("both ends on node {}", self.ids[nodes[0]])));
            }
            Ok(())
        };
        for (k, f) in self.frames.iter().enumerate() {
            let e = format!("frame {k} (0-based)");
            node_ok(&e, f.nodes)?;
            if f.section >= self.sections.len() {
                return Err(item(e, format!("section {} does not exist", f.section)));
            }
            local_frame(
                self.nodes[f.nodes[0]],
                self.nodes[f.nodes[1]],
                f.orientation,
                &e,
            )?;
        }
        for (k, b) in self.bars.iter().enumerate() {
            let e = format!("bar {k} (0-based)");
            node_ok(&e, b.nodes)?;
            positive(&format!("{e}: EA"), b.ea)?;
            non_negative(&format!("{e}: mass per length"), b.mass_per_length)?;
            if norm(sub(self.nodes[b.nodes[1]], self.nodes[b.nodes[0]])) == 0.0 {
                return Err(item(e, "its nodes coincide"));
            }
        }
        for (k, p) in self.point_masses.iter().enumerate() {
            if p.node >= n {
                return Err(item(
                    format!("point mass {k}"),
                    format!("node {} out of range", p.node),
                ));
            }
            non_negative(&format!("point mass {k}: mass"), p.mass)?;
            for (a, &v) in p.inertia.iter().enumerate() {
                non_negative(&format!("point mass {k}: inertia {a}"), v)?;
            }
        }
        for &(node, d) in &self.supports {
            if node >= n || d >= DOF {
                return Err(item(
                    format!("support (node {node}, dof {d})"),
                    format!("out of range ({n} nodes, dof 0-5)"),
                ));
            }
        }
        Ok(())
    }

    /// Assembles K and M on the active dof (free, and stiffened or loaded with mass).
    ///
    /// # Algorithm
    /// Element matrices in local axes, rotated by `Tᵀ(·)T`, scattered as triplets (duplicates
    /// summed by faer's CSC construction): O(elements) work and memory, 144 triplets per frame
    /// and 36 per bar.
    ///
    /// # Errors
    /// [`FeModel::validate`]'s errors; [`FeError::Empty`] when no active dof remains.
    pub fn assemble(&self) -> Result<Assembled, FeError> {
        self.validate()?;
        let n = self.nodes.len();
        let ndof = DOF * n;
        let mut kt: Vec<(usize, usize, f64)> =
            Vec::with_capacity(144 * self.frames.len() + 36 * self.bars.len());
        let mut mt: Vec<(usize, usize, f64)> =
            Vec::with_capacity(kt.capacity() + 6 * self.point_masses.len());
        let mut total_mass = 0.0;
        for (k, f) in self.frames.iter().enumerate() {
            let (a, b) = (self.nodes[f.nodes[0]], self.nodes[f.nodes[1]]);
            let (r, l) = local_frame(a, b, f.orientation, &format!("frame {k}"))?;
            let s = &self.sections[f.section];
            let kg = rotate(&frame_stiffness_local(s, l), &r);
            let mg = rotate(&frame_mass_local(s, l, self.mass_kind), &r);
            total_mass += s.density * s.area * l;
            let map = |i: usize| DOF * f.nodes[i / 6] + i % 6;
            for i in 0..12 {
                for j in 0..12 {
                    if kg[i][j] != 0.0 {
                        kt.push((map(i), map(j), kg[i][j]));
                    }
                    if mg[i][j] != 0.0 {
                        mt.push((map(i), map(j), mg[i][j]));
                    }
                }
            }
        }
        for b in &self.bars {
            let d = sub(self.nodes[b.nodes[1]], self.nodes[b.nodes[0]]);
            let l = norm(d);
            let e = scale(d, 1.0 / l);
            let c = b.ea / l;
            let mass = b.mass_per_length * l;
            total_mass += mass;
            for (p, na) in b.nodes.iter().enumerate() {
                for (q, nb) in b.nodes.iter().enumerate() {
                    let sign = if p == q { 1.0 } else { -1.0 };
                    for x in 0..3 {
                        for y in 0..3 {
                            let v = sign * c * e[x] * e[y];
                            if v != 0.0 {
                                kt.push((DOF * na + x, DOF * nb + y, v));
                            }
                        }
                        let mv = match self.mass_kind {
                            MassKind::Lumped => {
                                if p == q {
                                    mass / 2.0
                                } else {
                                    0.0
                                }
                            }
                            MassKind::Consistent => {
                                if p == q {
                                    mass / 3.0
                                } else {
                                    mass / 6.0
                                }
                            }
                        };
                        if mv != 0.0 {
                            mt.push((DOF * na + x, DOF * nb + x, mv));
                        }
                    }
                }
            }
        }
        for pm in &self.point_masses {
            total_mass += pm.mass;
            for x in 0..3 {
                if pm.mass > 0.0 {
                    mt.push((DOF * pm.node + x, DOF * pm.node + x, pm.mass));
                }
                if pm.inertia[x] > 0.0 {
                    mt.push((DOF * pm.node + 3 + x, DOF * pm.node + 3 + x, pm.inertia[x]));
                }
            }
        }
        let mut fixed = vec![false; ndof];
        for &(node, d) in &self.supports {
            fixed[DOF * node + d] = true;
        }
        let mut touched = vec![false; ndof];
        for &(i, j, _) in kt.iter().chain(&mt) {
            touched[i] = true;
            touched[j] = true;
        }
        let mut index = vec![usize::MAX; ndof];
        let mut dofs = Vec::new();
        let mut inactive = Vec::new();
        for g in 0..ndof {
            if fixed[g] {
                continue;
            }
            if touched[g] {
                index[g] = dofs.len();
                dofs.push(g);
            } else {
                inactive.push(g);
            }
        }
        if dofs.is_empty()
            || !mt
                .iter()
                .any(|&(i, j, _)| index[i] != usize::MAX && index[j] != usize::MAX)
        {
            return Err(FeError::Empty);
        }
        let na = dofs.len();
        let build = |t: &[(usize, usize, f64)]| -> Result<SparseColMat<usize, f64>, FeError> {
            let trip: Vec<Triplet<usize, usize, f64>> = t
                .iter()
                .filter(|&&(i, j, _)| index[i] != usize::MAX && index[j] != usize::MAX)
                .map(|&(i, j, v)| Triplet::new(index[i], index[j], v))
                .collect();
            SparseColMat::try_new_from_triplets(na, na, &trip).map_err(|e| FeError::Request {
                what: "sparse assembly",
                why: format!("{e:?}"),
            })
        };
        Ok(Assembled {
            k: build(&kt)?,
            m: build(&mt)?,
            dofs,
            inactive,
            total_mass,
        })
    }
}

/// A straight line of `elements` frame elements from `a` to `b` (nodes numbered `first_id`,
/// `first_id + 1`, …), all with section 0 and the given orientation: the meshes of the
/// verification tests and benches.
pub fn line_model(
    a: [f64; 3],
    b: [f64; 3],
    elements: usize,
    section: Section,
    orientation: [f64; 3],
    first_id: u32,
) -> FeModel {
    let nodes: Vec<[f64; 3]> = (0..=elements)
        .map(|i| {
            let t = i as f64 / elements.max(1) as f64;
            [
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]),
                a[2] + t * (b[2] - a[2]),
            ]
        })
        .collect();
    FeModel {
        ids: (0..=elements as u32).map(|i| first_id + i).collect(),
        nodes,
        sections: vec![section],
        frames: (0..elements)
            .map(|i| Frame {
                nodes: [i, i + 1],
                section: 0,
                orientation,
            })
            .collect(),
        ..FeModel::default()
    }
}

/// The thin aluminium tube (E = 70 GPa, G = 26 GPa, A = 1 cm², I_y = I_z = 10⁻⁸ m⁴,
/// J = 2 · 10⁻⁸ m⁴, ρ = 2700 kg/m³) of the lattice benches, examples and peer runs.
pub const LATTICE_SECTION: Section = Section {
    e: 7e10,
    g: 2.6e10,
    area: 1e-4,
    iy: 1e-8,
    iz: 1e-8,
    j: 2e-8,
    density: 2700.0,
};

/// An `nx × ny × nz` lattice of nodes `spacing` apart with a frame element along every grid line
/// (section 0), free-free: a long truss-frame mast when `nz` is large. The model of the
/// benches and the scale tests.
pub fn lattice_model(nx: usize, ny: usize, nz: usize, spacing: f64, section: Section) -> FeModel {
    let id = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let mut nodes = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                nodes.push([i as f64 * spacing, j as f64 * spacing, k as f64 * spacing]);
            }
        }
    }
    let mut frames = Vec::new();
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let a = id(i, j, k);
                let mut link = |b: usize, o: [f64; 3]| {
                    frames.push(Frame {
                        nodes: [a, b],
                        section: 0,
                        orientation: o,
                    })
                };
                if i + 1 < nx {
                    link(id(i + 1, j, k), [0.0, 0.0, 1.0]);
                }
                if j + 1 < ny {
                    link(id(i, j + 1, k), [0.0, 0.0, 1.0]);
                }
                if k + 1 < nz {
                    link(id(i, j, k + 1), [1.0, 0.0, 0.0]);
                }
            }
        }
    }
    FeModel {
        ids: (1..=nodes.len() as u32).collect(),
        nodes,
        sections: vec![section],
        frames,
        ..FeModel::default()
    }
}
