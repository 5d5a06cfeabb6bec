//! A Hoop/Column-like frame model with the report's geometry and masses (NASA CR-169360 §V.1,
//! §VI.4, Table 6.1), and a classifier that names its modes the way the report's Fig. 5.3 does.
//!
//! # What comes from the report, and what is assumed
//! From the report: a hoop of 24 points at 15° (grids 1101–1124, 1101 on +x), four support
//! rings 1200–1500 of 24 points each, the mast grids 98, 99, 102–127 (bottom to top), the feed
//! mast grids 128–136, the solar panels 100, 101 (lower) and 135 (upper), and every mass of
//! Table 6.1 at its grid point (ring series spread evenly over their 24 points, the footnote's
//! 244.5 lb at 1101, 1107, 1113 and 1119 first): 9803 lb = 4446.5 kg.
//!
//! Assumed, because the structural data is in the unpublished Reference 2 (the Harris model):
//! every dimension except the 122 m diameter and every stiffness. The defaults
//! ([`HoopColumnSpec::default`]) are round numbers of the right order for a graphite-epoxy
//! structure of this size, not fitted to anything: the mast an equivalent 0.8 m tube from
//! z = −40 m to z = 56 m; the hoop at z = 0; the reflector a paraboloid of focal length 73.2 m
//! (F/D = 0.6) through the hoop, rings at 0.8, 0.6, 0.4 and 0.2 of the hoop radius; the hoop hung
//! from the mast top and bottom by 48 quartz cables (bars); the surface a triangulated cord net
//! (radial, circumferential and diagonal bars) tied to the mast bottom and carried at its centre
//! by 24 frame spokes to the mast node nearest the paraboloid's vertex; the feed mast 6 m of
//! smaller tube on top of the mast, the feed panels 128–131 on 2 m arms at +x, +y, −x, −y, the
//! solar panels on 6 m arms. Elements are massless (the masses are Table 6.1's point masses,
//! translational only: the table gives no inertias). Cables are linear bars without pre-tension
//! (no geometric stiffness).
//!
//! Every assumption is a field of [`HoopColumnSpec`] (serde, so a TOML file can change it; an
//! unknown field is an error).

// Index loops mirror the geometry; `!(x > 0)` rejects NaN on purpose.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use std::collections::HashMap;

use faer::Mat;
use serde::{Deserialize, Serialize};

use super::HoopColumnError;
use crate::data::{table6_1, HOOP_POINTS, HOOP_POINT_LB, LB_TO_KG};
use crate::fe::{Bar, FeModel, Frame, MassKind, PointMass, Section, DOF};

/// Every dimension and stiffness of the model (SI). See the module documentation for which
/// values come from the report and which are assumptions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoopColumnSpec {
    /// Hoop radius (m); the report: 122 m diameter.
    pub hoop_radius: f64,
    /// Radii of the support rings 1200, 1300, 1400, 1500 (m), outermost first.
    pub ring_radii: [f64; 4],
    /// Focal length of the paraboloid through the hoop that carries the rings (m).
    pub focal_length: f64,
    /// z of the hoop plane (m).
    pub hoop_z: f64,
    /// z of the mast bottom, grid 98 (m).
    pub mast_bottom_z: f64,
    /// z of the mast top, grid 127 (m).
    pub mast_top_z: f64,
    /// Feed mast length above grid 127 (m).
    pub feed_mast_length: f64,
    /// Arm of the feed panels 128–131 and the S-band reflector 134 (m).
    pub feed_arm: f64,
    /// Arm of the solar panels 100, 101, 135 (m).
    pub solar_arm: f64,
    /// Mast section.
    pub mast: Section,
    /// Hoop section.
    pub hoop: Section,
    /// Feed mast section.
    pub feed_mast: Section,
    /// Section of the appendage arms.
    pub arm: Section,
    /// Section of the spokes that carry the innermost ring to the mast.
    pub spoke: Section,
    /// EA of the 48 hoop cables (N).
    pub hoop_cable_ea: f64,
    /// EA of the surface cord net (N).
    pub cord_ea: f64,
    /// EA of the ties from each ring point to the mast bottom (N).
    pub tie_ea: f64,
}

impl Default for HoopColumnSpec {
    fn default() -> Self {
        // graphite-epoxy, axial-dominated lay-up
        let (e, g) = (1.0e11, 2.0e10);
        HoopColumnSpec {
            hoop_radius: 61.0,
            ring_radii: [48.8, 36.6, 24.4, 12.2],
            focal_length: 73.2,
            hoop_z: 0.0,
            mast_bottom_z: -40.0,
            mast_top_z: 56.0,
            feed_mast_length: 6.0,
            feed_arm: 2.0,
            solar_arm: 6.0,
            mast: Section::tube(e, g, 0.8, 0.004),
            hoop: Section {
                e,
                g,
                area: 2.4e-3,
                iy: 3.6e-5,
                iz: 3.6e-5,
                j: 5.4e-5,
                density: 0.0,
            },
            feed_mast: Section::tube(e, g, 0.4, 0.003),
            arm: Section::tube(e, g, 0.3, 0.005),
            spoke: Section::tube(e, g, 0.1, 0.002),
            hoop_cable_ea: 2.0e5,
            cord_ea: 2.0e5,
            tie_ea: 5.0e5,
        }
    }
}

/// What a group of grid points is, for naming modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GroupKind {
    /// Points on the z axis (the mast and the feed mast).
    Axis,
    /// The hoop ring.
    Hoop,
    /// A support ring of the reflector surface.
    Surface,
    /// The feed panels around the feed mast.
    FeedPanels,
    /// An appendage (solar panels, S-band feed and reflector) with the node that carries it.
    Appendage,
}

/// Grid points that move together in a named way.
#[derive(Clone, Debug, Serialize)]
pub struct Group {
    /// A name ("mast", "ring 1300", …).
    pub name: String,
    /// Its kind.
    pub kind: GroupKind,
    /// Node indices (0-based, into the model's nodes); for [`GroupKind::Axis`] ordered by z.
    pub nodes: Vec<usize>,
}

/// The model, its point groups and its masses.
#[derive(Clone, Debug)]
pub struct HoopColumn {
    /// The frame/bar model (free-free).
    pub model: FeModel,
    /// Named groups covering every node with mass, each node in one group.
    pub groups: Vec<Group>,
    /// The mast's nodes bottom to top (98, 99, 102–127).
    pub mast: Vec<usize>,
    /// Table 6.1's masses as placed: `(grid, kg)` for every grid with mass.
    pub masses: Vec<(u32, f64)>,
}

fn spec(field: impl Into<String>, value: f64, why: &'static str) -> HoopColumnError {
    HoopColumnError::Spec {
        field: field.into(),
        value,
        why,
    }
}

/// Every dimension finite (and > 0 where a length or stiffness), the mast bottom below its top,
/// the elements massless, the rings nested strictly inside the hoop.
fn validate_spec(s: &HoopColumnSpec) -> Result<(), HoopColumnError> {
    for (what, v) in [
        ("hoop_radius", s.hoop_radius),
        ("focal_length", s.focal_length),
        ("feed_mast_length", s.feed_mast_length),
        ("feed_arm", s.feed_arm),
        ("solar_arm", s.solar_arm),
        ("hoop_cable_ea", s.hoop_cable_ea),
        ("cord_ea", s.cord_ea),
        ("tie_ea", s.tie_ea),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(spec(what, v, "must be finite and > 0"));
        }
    }
    for (what, v) in [
        ("hoop_z", s.hoop_z),
        ("mast_bottom_z", s.mast_bottom_z),
        ("mast_top_z", s.mast_top_z),
    ] {
        if !v.is_finite() {
            return Err(spec(what, v, "must be finite"));
        }
    }
    if !(s.mast_top_z > s.mast_bottom_z) {
        return Err(spec(
            "mast_top_z",
            s.mast_top_z,
            "must be above mast_bottom_z",
        ));
    }
    for (what, sec) in [
        ("mast.density", &s.mast),
        ("hoop.density", &s.hoop),
        ("feed_mast.density", &s.feed_mast),
        ("arm.density", &s.arm),
        ("spoke.density", &s.spoke),
    ] {
        if sec.density != 0.0 {
            return Err(spec(
                what,
                sec.density,
                "must be 0: the elements are massless, Table 6.1's point masses hold the structure's mass",
            ));
        }
    }
    let mut prev = s.hoop_radius;
    for (k, &r) in s.ring_radii.iter().enumerate() {
        if !(r.is_finite() && r > 0.0 && r < prev) {
            return Err(spec(
                format!("ring_radii[{k}]"),
                r,
                "the rings must be strictly inside the hoop and each inside the previous, > 0",
            ));
        }
        prev = r;
    }
    Ok(())
}

/// Local x axis, the orientation of the axial frames.
const X: [f64; 3] = [1.0, 0.0, 0.0];
/// Local z axis, the orientation of the arms, hoop and spokes.
const Z: [f64; 3] = [0.0, 0.0, 1.0];

/// The model under construction, the grid-id → node-index map and the section indices.
struct Builder {
    m: FeModel,
    index: HashMap<u32, usize>,
    mast_s: usize,
    hoop_s: usize,
    feed_s: usize,
    arm_s: usize,
    spoke_s: usize,
}

/// The nodes of the feed mast and the appendages that the groups name.
struct Appendages {
    n100: usize,
    n101: usize,
    n132: usize,
    n133: usize,
    n134: usize,
    n135: usize,
    n136: usize,
    panels: Vec<usize>,
}

impl Builder {
    /// An empty lumped-mass model with the spec's five sections.
    fn new(s: &HoopColumnSpec) -> Self {
        let mut m = FeModel {
            mass_kind: MassKind::Lumped,
            ..Default::default()
        };
        let mut sec = |b: &Section| -> usize {
            m.sections.push(*b);
            m.sections.len() - 1
        };
        let (mast_s, hoop_s, feed_s, arm_s, spoke_s) = (
            sec(&s.mast),
            sec(&s.hoop),
            sec(&s.feed_mast),
            sec(&s.arm),
            sec(&s.spoke),
        );
        Builder {
            m,
            index: HashMap::new(),
            mast_s,
            hoop_s,
            feed_s,
            arm_s,
            spoke_s,
        }
    }

    /// Adds grid `id` at `p`; returns its node index.
    fn add(&mut self, id: u32, p: [f64; 3]) -> usize {
        self.m.ids.push(id);
        self.m.nodes.push(p);
        self.index.insert(id, self.m.nodes.len() - 1);
        self.m.nodes.len() - 1
    }

    fn frame(&mut self, a: usize, b: usize, section: usize, o: [f64; 3]) {
        self.m.frames.push(Frame {
            nodes: [a, b],
            section,
            orientation: o,
        })
    }

    fn bar(&mut self, a: usize, b: usize, ea: f64) {
        self.m.bars.push(Bar {
            nodes: [a, b],
            ea,
            mass_per_length: 0.0,
        })
    }

    /// Adds the 24 points `series + 1 ..= series + 24` of a ring of radius `r` at height `z`.
    fn ring(&mut self, series: u32, r: f64, z: f64) -> Vec<usize> {
        crate::model::geometry::ring(r, z, 24, 0.0)
            .into_iter()
            .enumerate()
            .map(|(j, p)| self.add(series + 1 + j as u32, p))
            .collect()
    }

    /// The mast: 98, 99, 102..=127 bottom to top, equally spaced; returns its nodes.
    fn mast(&mut self, s: &HoopColumnSpec) -> Vec<usize> {
        let mast_ids: Vec<u32> = [98, 99].into_iter().chain(102..=127).collect();
        let dz = (s.mast_top_z - s.mast_bottom_z) / (mast_ids.len() - 1) as f64;
        let mast: Vec<usize> = mast_ids
            .iter()
            .enumerate()
            .map(|(i, &id)| self.add(id, [0.0, 0.0, s.mast_bottom_z + dz * i as f64]))
            .collect();
        for w in mast.windows(2) {
            self.frame(w[0], w[1], self.mast_s, X);
        }
        mast
    }

    /// The feed mast 127 - 132 - 133 - 136 and its appendages: the feed panels, the S-band
    /// reflector and the solar panels.
    fn feed_mast_and_appendages(&mut self, s: &HoopColumnSpec, mast: &[usize]) -> Appendages {
        let top = mast[mast.len() - 1];
        let (feed_s, arm_s) = (self.feed_s, self.arm_s);
        let zt = s.mast_top_z;
        let lf = s.feed_mast_length;
        let n132 = self.add(132, [0.0, 0.0, zt + lf / 2.0]);
        let n133 = self.add(133, [0.0, 0.0, zt + 0.75 * lf]);
        let n136 = self.add(136, [0.0, 0.0, zt + lf]);
        self.frame(top, n132, feed_s, X);
        self.frame(n132, n133, feed_s, X);
        self.frame(n133, n136, feed_s, X);
        let a = s.feed_arm;
        let mut panels = Vec::new();
        for (id, p) in [
            (128, [a, 0.0]),
            (129, [0.0, a]),
            (130, [-a, 0.0]),
            (131, [0.0, -a]),
        ] {
            let n = self.add(id, [p[0], p[1], zt + lf / 2.0]);
            self.frame(n132, n, arm_s, Z);
            panels.push(n);
        }
        let n134 = self.add(134, [-a, 0.0, zt + 0.75 * lf]);
        self.frame(n133, n134, arm_s, Z);
        let n135 = self.add(135, [0.0, s.solar_arm, zt]);
        self.frame(top, n135, arm_s, Z);
        let z99 = self.m.nodes[mast[1]][2];
        let n100 = self.add(100, [0.0, s.solar_arm, z99]);
        let n101 = self.add(101, [0.0, -s.solar_arm, z99]);
        self.frame(mast[1], n100, arm_s, Z);
        self.frame(mast[1], n101, arm_s, Z);
        Appendages {
            n100,
            n101,
            n132,
            n133,
            n134,
            n135,
            n136,
            panels,
        }
    }

    /// The hoop with its cables to the mast top and bottom, and the rings on the paraboloid
    /// with vertex height `zv`, their cord net and ties; returns the hoop and `(series, ring)`s.
    fn hoop_and_rings(
        &mut self,
        s: &HoopColumnSpec,
        zv: f64,
        top: usize,
        bottom: usize,
    ) -> (Vec<usize>, Vec<(u32, Vec<usize>)>) {
        let f = s.focal_length;
        let hoop = self.ring(1100, s.hoop_radius, s.hoop_z);
        for j in 0..24 {
            self.frame(hoop[j], hoop[(j + 1) % 24], self.hoop_s, Z);
            self.bar(hoop[j], top, s.hoop_cable_ea);
            self.bar(hoop[j], bottom, s.hoop_cable_ea);
        }
        let mut rings = Vec::new();
        let mut outer = hoop.clone();
        for (k, &r) in s.ring_radii.iter().enumerate() {
            let series = 1200 + 100 * k as u32;
            let this = self.ring(series, r, zv + r * r / (4.0 * f));
            for j in 0..24 {
                self.bar(outer[j], this[j], s.cord_ea);
                self.bar(outer[j], this[(j + 1) % 24], s.cord_ea);
                self.bar(this[j], this[(j + 1) % 24], s.cord_ea);
                self.bar(this[j], bottom, s.tie_ea);
            }
            outer = this.clone();
            rings.push((series, this));
        }
        (hoop, rings)
    }

    /// Spokes from the innermost ring `inner` to the mast node nearest the vertex height `zv`.
    fn spokes(&mut self, mast: &[usize], zv: f64, inner: &[usize]) {
        let bottom = mast[0];
        let hub = *mast
            .iter()
            .min_by(|&&p, &&q| {
                let (a, b) = (
                    (self.m.nodes[p][2] - zv).abs(),
                    (self.m.nodes[q][2] - zv).abs(),
                );
                a.total_cmp(&b)
            })
            .unwrap_or(&bottom);
        for &n in inner {
            self.frame(n, hub, self.spoke_s, Z);
        }
    }

    /// Places Table 6.1's merged masses `(grid, kg)` as point masses.
    fn place_masses(&mut self, merged: &[(u32, f64)]) -> Result<(), HoopColumnError> {
        for &(g, kg) in merged {
            let node = *self.index.get(&g).ok_or_else(|| HoopColumnError::Masses {
                row: g.to_string(),
                why: "the grid is not in the model",
            })?;
            self.m.point_masses.push(PointMass {
                node,
                mass: kg,
                inertia: [0.0; 3],
            });
        }
        Ok(())
    }
}

/// Table 6.1's masses as `(grid, kg)`, the ring series spread over their 24 points after the
/// footnote's hoop points, one entry per grid (in order of first appearance).
fn table6_1_masses() -> Result<Vec<(u32, f64)>, HoopColumnError> {
    let rows = table6_1()?;
    let mut masses: Vec<(u32, f64)> = Vec::new();
    for r in &rows {
        let lb: f64 = r.components.iter().sum();
        if let Some(series) = r.grid.strip_suffix(" series") {
            let base: u32 = series.trim().parse().map_err(|_| HoopColumnError::Masses {
                row: r.grid.clone(),
                why: "not a series",
            })?;
            let mut spread = lb;
            for &h in HOOP_POINTS.iter().filter(|&&h| h / 100 * 100 == base) {
                masses.push((h, HOOP_POINT_LB * LB_TO_KG));
                spread -= HOOP_POINT_LB;
            }
            for j in 1..=24 {
                masses.push((base + j, spread / 24.0 * LB_TO_KG));
            }
        } else {
            let g: u32 = r.grid.trim().parse().map_err(|_| HoopColumnError::Masses {
                row: r.grid.clone(),
                why: "not a grid id",
            })?;
            masses.push((g, lb * LB_TO_KG));
        }
    }
    let mut merged: Vec<(u32, f64)> = Vec::new();
    for (g, kg) in masses {
        match merged.iter_mut().find(|(h, _)| *h == g) {
            Some((_, v)) => *v += kg,
            None => merged.push((g, kg)),
        }
    }
    Ok(merged)
}

/// The energy groups: appendages with the node that carries them (so that a rotation of the mast
/// about z reads as torsion, not as the panel's translation); the mast profile separately.
fn energy_groups(
    mast: &[usize],
    ap: Appendages,
    hoop: Vec<usize>,
    rings: Vec<(u32, Vec<usize>)>,
) -> Vec<Group> {
    let (n99, n127) = (mast[1], mast[mast.len() - 1]);
    let mast_axis: Vec<usize> = mast
        .iter()
        .copied()
        .filter(|&i| i != n99 && i != n127)
        .collect();
    let mut groups = vec![
        Group {
            name: "mast".into(),
            kind: GroupKind::Axis,
            nodes: mast_axis,
        },
        Group {
            name: "feed mast".into(),
            kind: GroupKind::Axis,
            nodes: vec![ap.n132, ap.n136],
        },
        Group {
            name: "feed panels".into(),
            kind: GroupKind::FeedPanels,
            nodes: ap.panels,
        },
        Group {
            name: "hoop".into(),
            kind: GroupKind::Hoop,
            nodes: hoop,
        },
    ];
    for (series, nodes) in rings {
        groups.push(Group {
            name: format!("ring {series}"),
            kind: GroupKind::Surface,
            nodes,
        });
    }
    for (name, nodes) in [
        ("lower solar panels (99-101)", vec![n99, ap.n100, ap.n101]),
        ("upper solar panel (127, 135)", vec![n127, ap.n135]),
        (
            "S-band feed and reflector (133, 134)",
            vec![ap.n133, ap.n134],
        ),
    ] {
        groups.push(Group {
            name: name.into(),
            kind: GroupKind::Appendage,
            nodes,
        });
    }
    groups
}

/// Builds the model of [`HoopColumnSpec`] with Table 6.1's masses.
///
/// # Errors
/// [`HoopColumnError::Spec`] for a non-positive or non-finite dimension, a mast bottom above its
/// top, rings not strictly inside the hoop; [`HoopColumnError::Masses`] for a Table 6.1 row the
/// model cannot place; [`FeModel::validate`]'s errors.
pub fn hoop_column_model(s: &HoopColumnSpec) -> Result<HoopColumn, HoopColumnError> {
    validate_spec(s)?;
    let mut b = Builder::new(s);
    let mast = b.mast(s);
    let (bottom, top) = (mast[0], mast[mast.len() - 1]);
    let ap = b.feed_mast_and_appendages(s, &mast);
    // hoop and rings on the paraboloid z = z_v + r²/(4F) through the hoop
    let f = s.focal_length;
    let zv = s.hoop_z - s.hoop_radius * s.hoop_radius / (4.0 * f);
    let (hoop, rings) = b.hoop_and_rings(s, zv, top, bottom);
    let inner = rings.last().map_or(&hoop, |(_, r)| r);
    b.spokes(&mast, zv, inner);
    let merged = table6_1_masses()?;
    b.place_masses(&merged)?;
    b.m.validate()?;
    let groups = energy_groups(&mast, ap, hoop, rings);
    Ok(HoopColumn {
        model: b.m,
        groups,
        mast,
        masses: merged,
    })
}

/// How one mode moves, as energy fractions `Σ m|u|²` (translational, point masses).
#[derive(Clone, Debug, Serialize)]
pub struct ModeClass {
    /// Mode (0-based).
    pub mode: usize,
    /// Frequency (rad/s).
    pub frequency: f64,
    /// The name, in the report's words where one applies ("yaw / first torsion", "first bending
    /// about y", "surface torsion", "feed mast torsion", "second mast bending", …).
    pub label: String,
    /// Fraction of the whole structure's motion that is one rigid-body motion (1 for a rigid
    /// mode).
    pub rigid_fraction: f64,
    /// Energy fractions by motion: rotation about z of the off-axis groups (torsion), motion in
    /// the x–z plane (x translation, rotation about y: bending about y), in the y–z plane, along
    /// z, and deformation within the off-axis groups.
    pub torsion: f64,
    /// See `torsion`.
    pub xz_plane: f64,
    /// See `torsion`.
    pub yz_plane: f64,
    /// See `torsion`.
    pub axial: f64,
    /// See `torsion`.
    pub deformation: f64,
    /// The group carrying the largest share of the mode's dominant motion.
    pub dominant_group: String,
    /// Sign changes of the mast's lateral displacement along z (bending modes).
    pub mast_nodes: usize,
}

fn sym3_pinv_apply(j: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    let mj = nalgebra::Matrix3::from_fn(|r, c| j[r][c]);
    let eig = nalgebra::SymmetricEigen::new(mj);
    let top = eig.eigenvalues.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let mut out = nalgebra::Vector3::zeros();
    let vv = nalgebra::Vector3::new(v[0], v[1], v[2]);
    for k in 0..3 {
        let l = eig.eigenvalues[k];
        if l.abs() > 1e-9 * top && l != 0.0 {
            let e = eig.eigenvectors.column(k);
            out += e * (e.dot(&vv) / l);
        }
    }
    [out[0], out[1], out[2]]
}

/// The modes' translations and the nodes' point masses, for one mode's energy fits at a time.
struct Energies<'a> {
    model: &'a FeModel,
    shapes: &'a Mat<f64>,
    mass: Vec<f64>,
}

impl Energies<'_> {
    /// The translation of `node` in mode `c`.
    fn u(&self, node: usize, c: usize) -> [f64; 3] {
        [
            self.shapes[(DOF * node, c)],
            self.shapes[(DOF * node + 1, c)],
            self.shapes[(DOF * node + 2, c)],
        ]
    }

    /// The rigid fit of mode `c` on `nodes`: its energies `[tx, ty, tz, rx, ry, rz]` and the
    /// nodes' total energy.
    fn fit(&self, nodes: &[usize], c: usize) -> ([f64; 6], f64) {
        let (model, mass) = (self.model, &self.mass);
        // returns energies [tx, ty, tz, rx, ry, rz] and total
        let mt: f64 = nodes.iter().map(|&i| mass[i]).sum();
        if mt <= 0.0 {
            return ([0.0; 6], 0.0);
        }
        let mut cm = [0.0; 3];
        let mut t = [0.0; 3];
        let mut total = 0.0;
        for &i in nodes {
            let ui = self.u(i, c);
            for a in 0..3 {
                cm[a] += mass[i] * model.nodes[i][a] / mt;
                t[a] += mass[i] * ui[a] / mt;
            }
            total += mass[i] * (ui[0] * ui[0] + ui[1] * ui[1] + ui[2] * ui[2]);
        }
        let mut j = [[0.0; 3]; 3];
        let mut h = [0.0; 3];
        for &i in nodes {
            let r = [
                model.nodes[i][0] - cm[0],
                model.nodes[i][1] - cm[1],
                model.nodes[i][2] - cm[2],
            ];
            let ui = self.u(i, c);
            let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            for a in 0..3 {
                for b in 0..3 {
                    j[a][b] += mass[i] * (if a == b { rr } else { 0.0 } - r[a] * r[b]);
                }
            }
            let cr = [
                r[1] * ui[2] - r[2] * ui[1],
                r[2] * ui[0] - r[0] * ui[2],
                r[0] * ui[1] - r[1] * ui[0],
            ];
            for a in 0..3 {
                h[a] += mass[i] * cr[a];
            }
        }
        let w = sym3_pinv_apply(j, h);
        let mut e = [0.0; 6];
        for a in 0..3 {
            e[a] = mt * t[a] * t[a];
            // the rotational energy ωᵀJω split by the diagonal; the off-diagonal part is added to
            // the largest axis so that the parts sum to ωᵀJω
            e[3 + a] = j[a][a] * w[a] * w[a];
        }
        let full: f64 = (0..3)
            .flat_map(|a| (0..3).map(move |b| (a, b)))
            .map(|(a, b)| w[a] * j[a][b] * w[b])
            .sum();
        let diag: f64 = e[3] + e[4] + e[5];
        let big = 3
            + (0..3)
                .max_by(|&a, &b| e[3 + a].total_cmp(&e[3 + b]))
                .unwrap_or(0);
        e[big] += full - diag;
        (e, total)
    }

    /// Mode `c`'s energy parts `[torsion, xz, yz, axial, deformation]` summed over `groups`,
    /// and per group.
    fn group_parts(&self, groups: &[Group], c: usize) -> ([f64; 5], Vec<[f64; 5]>) {
        let mass = &self.mass;
        let mut parts = [0.0; 5]; // torsion, xz, yz, axial, deformation
        let mut by_group: Vec<[f64; 5]> = Vec::with_capacity(groups.len());
        for g in groups {
            let mut p = [0.0; 5];
            match g.kind {
                GroupKind::Axis => {
                    for &i in &g.nodes {
                        let ui = self.u(i, c);
                        p[1] += mass[i] * ui[0] * ui[0];
                        p[2] += mass[i] * ui[1] * ui[1];
                        p[3] += mass[i] * ui[2] * ui[2];
                    }
                }
                _ => {
                    let (e, t) = self.fit(&g.nodes, c);
                    p[0] = e[5];
                    p[1] = e[0] + e[4];
                    p[2] = e[1] + e[3];
                    p[3] = e[2];
                    p[4] = (t - e.iter().sum::<f64>()).max(0.0);
                }
            }
            for k in 0..5 {
                parts[k] += p[k];
            }
            by_group.push(p);
        }
        (parts, by_group)
    }

    /// Sign changes along the mast of mode `c`'s lateral component in the plane of motion
    /// `kind` (y for the y–z plane, x otherwise).
    fn mast_sign_changes(&self, mast: &[usize], c: usize, kind: usize) -> usize {
        // mast sign changes of the lateral component of the mode's plane
        let comp = if kind == 2 { 1 } else { 0 };
        let vals: Vec<f64> = mast.iter().map(|&i| self.u(i, c)[comp]).collect();
        let vmax = vals.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let mut signs = vals
            .iter()
            .filter(|v| v.abs() > 1e-3 * vmax)
            .map(|v| v.signum());
        let mut changes = 0;
        if let Some(mut s0) = signs.next() {
            for s in signs {
                if s != s0 {
                    changes += 1;
                    s0 = s;
                }
            }
        }
        changes
    }
}

/// A mode's name from its rigid fraction, its dominant motion `kind` (torsion, x–z, y–z, axial,
/// deformation) and dominant group; `ordinal` counts the torsion and bending modes named so far.
fn mode_label(
    rigid_fraction: f64,
    kind: usize,
    dom_kind: GroupKind,
    dominant_group: &str,
    ordinal: &mut HashMap<&'static str, usize>,
) -> String {
    if rigid_fraction >= 1.0 - 1e-6 {
        "rigid body".to_string()
    } else {
        match kind {
            0 => match dom_kind {
                GroupKind::Surface => "surface torsion".to_string(),
                GroupKind::FeedPanels => "feed mast torsion".to_string(),
                _ => {
                    let k = ordinal.entry("torsion").or_insert(0);
                    *k += 1;
                    if *k == 1 {
                        "yaw / first torsion".to_string()
                    } else {
                        format!("torsion no. {k} ({dominant_group})")
                    }
                }
            },
            1 | 2 => {
                let key = if kind == 1 { "about y" } else { "about x" };
                let k = ordinal.entry(key).or_insert(0);
                *k += 1;
                match *k {
                    1 => format!("first bending {key}"),
                    2 => format!("second mast bending ({key})"),
                    3 => format!("third bending {key}"),
                    k => format!("bending {key} no. {k}"),
                }
            }
            3 => "axial (z)".to_string(),
            _ => format!("deformation ({dominant_group})"),
        }
    }
}

/// Names every mode of `shapes` (6 rows per node, one column per mode, e.g.
/// the shapes of [`HoopColumnModesOutcome`]) by where its kinetic energy goes.
///
/// # Algorithm
/// Per group, the translations `uᵢ` of its massive points are fitted by one rigid motion
/// `t + ω × (pᵢ − c)` in the mass-weighted least-squares sense (c the group's centre of mass,
/// ω = J⁺ Σ mᵢ rᵢ × uᵢ with J the group's inertia tensor); the fitted energy splits into
/// translation along x, y, z (`M tₐ²`) and rotation about x, y, z (`Jₐₐ ωₐ²`), the rest is
/// deformation within the group. Points on the axis count their translations directly. Summed
/// over groups: torsion = rotation about z of the off-axis groups; x–z plane = x translation +
/// rotation about y; y–z plane = y translation + rotation about x. The largest names the mode:
/// torsion by its dominant group (a surface ring: "surface torsion", the feed panels: "feed mast
/// torsion", the hoop or the mast and its appendages: "yaw / first torsion" the first time), plane motion as bending about y or x with an ordinal per
/// plane in frequency order ("first", "second" — "second mast bending" as the report says), axial
/// as "axial (z)", deformation as "deformation (group)". A mode whose whole-structure motion is
/// ≥ 99.9999 % one rigid motion is "rigid body". Cost O(nodes) per mode.
///
/// # Limits
/// A heuristic: modes that mix motions get the largest share's name (the fractions are
/// returned); the ordinal counts modes of a plane, whatever their mast shape (the mast's sign
/// changes are returned too).
///
/// # Errors
/// [`HoopColumnError::Shape`] when `shapes` does not have 6 rows per node or its column count
/// differs from `frequencies`.
pub fn classify_modes(
    hc: &HoopColumn,
    shapes: &Mat<f64>,
    frequencies: &[f64],
) -> Result<Vec<ModeClass>, HoopColumnError> {
    let model = &hc.model;
    let n = model.nodes.len();
    if shapes.nrows() != DOF * n || shapes.ncols() != frequencies.len() {
        return Err(HoopColumnError::Shape {
            what: "mode shapes",
            expected: format!(
                "{} rows (6 per node) and {} columns",
                DOF * n,
                frequencies.len()
            ),
            found: format!("{} x {}", shapes.nrows(), shapes.ncols()),
        });
    }
    let mut mass = vec![0.0; n];
    for p in &model.point_masses {
        mass[p.node] += p.mass;
    }
    let en = Energies {
        model,
        shapes,
        mass,
    };
    // whole-structure rigid fit
    let all: Vec<usize> = (0..n).filter(|&i| en.mass[i] > 0.0).collect();
    let mut out = Vec::with_capacity(frequencies.len());
    let mut ordinal: HashMap<&'static str, usize> = HashMap::new();
    for c in 0..frequencies.len() {
        let (ew, tot) = en.fit(&all, c);
        let rigid_fraction = if tot > 0.0 {
            (ew.iter().sum::<f64>() / tot).min(1.0)
        } else {
            0.0
        };
        let (parts, by_group) = en.group_parts(&hc.groups, c);
        let sum: f64 = parts.iter().sum();
        let frac = parts.map(|v| if sum > 0.0 { v / sum } else { 0.0 });
        let kind = (0..5)
            .max_by(|&a, &b| frac[a].total_cmp(&frac[b]))
            .unwrap_or(4);
        let dom = (0..hc.groups.len())
            .max_by(|&a, &b| by_group[a][kind].total_cmp(&by_group[b][kind]))
            .unwrap_or(0);
        let dominant_group = hc.groups[dom].name.clone();
        let changes = en.mast_sign_changes(&hc.mast, c, kind);
        let label = mode_label(
            rigid_fraction,
            kind,
            hc.groups[dom].kind,
            &dominant_group,
            &mut ordinal,
        );
        out.push(ModeClass {
            mode: c,
            frequency: frequencies[c],
            label,
            rigid_fraction,
            torsion: frac[0],
            xz_plane: frac[1],
            yz_plane: frac[2],
            axial: frac[3],
            deformation: frac[4],
            dominant_group,
            mast_nodes: changes,
        });
    }
    Ok(out)
}

/// The rigid-body modes in the report's canonical form: translations along x, y, z and rotations
/// about the principal axes through the centre of mass, each mass-normalised, as 6 rows per node
/// (rotational rows the rotation itself). A free-free model's computed rigid modes span the same
/// space but in an arbitrary basis (the eigenvalue 0 is six-fold); this basis makes φᵀB_c of the
/// rigid modes readable (a force along x moves only the x translation and the rotations).
///
/// # Errors
/// [`HoopColumnError::RigidModes`] when the model has no mass or its masses are collinear.
pub fn canonical_rigid_modes(model: &FeModel) -> Result<Mat<f64>, HoopColumnError> {
    let n = model.nodes.len();
    let mut mt = 0.0;
    let mut cm = [0.0; 3];
    for p in &model.point_masses {
        mt += p.mass;
        for a in 0..3 {
            cm[a] += p.mass * model.nodes[p.node][a];
        }
    }
    if !(mt > 0.0) {
        return Err(HoopColumnError::RigidModes {
            detail: "the model has no point mass: no rigid-body modes to form".into(),
        });
    }
    cm = cm.map(|v| v / mt);
    let mut j = nalgebra::Matrix3::<f64>::zeros();
    for p in &model.point_masses {
        let r = nalgebra::Vector3::from_fn(|a, _| model.nodes[p.node][a] - cm[a]);
        j += (nalgebra::Matrix3::identity() * r.dot(&r) - r * r.transpose()) * p.mass;
        for a in 0..3 {
            j[(a, a)] += p.inertia[a];
        }
    }
    let eig = nalgebra::SymmetricEigen::new(j);
    let mut order: Vec<usize> = (0..3).collect();
    // principal axes ordered by the global axis each is closest to (x, y, z)
    order.sort_by_key(|&k| {
        (0..3)
            .max_by(|&a, &b| {
                eig.eigenvectors[(a, k)]
                    .abs()
                    .total_cmp(&eig.eigenvectors[(b, k)].abs())
            })
            .unwrap_or(0)
    });
    let mut out = Mat::<f64>::zeros(DOF * n, 6);
    let st = 1.0 / mt.sqrt();
    for i in 0..n {
        for a in 0..3 {
            out[(DOF * i + a, a)] = st;
        }
    }
    for (col, &k) in order.iter().enumerate() {
        let mut axis = eig.eigenvectors.column(k).into_owned();
        // sign: the axis points along the positive global axis it is closest to
        let big = (0..3)
            .max_by(|&a, &b| axis[a].abs().total_cmp(&axis[b].abs()))
            .unwrap_or(0);
        if axis[big] < 0.0 {
            axis = -axis;
        }
        let lam = eig.eigenvalues[k];
        if !(lam > 0.0) {
            return Err(HoopColumnError::RigidModes {
                detail: format!(
                    "principal moment {lam} about axis {col}: the masses are collinear, a rotation has no inertia"
                ),
            });
        }
        let sr = 1.0 / lam.sqrt();
        for i in 0..n {
            let r = nalgebra::Vector3::from_fn(|a, _| model.nodes[i][a] - cm[a]);
            let v = axis.cross(&r);
            for a in 0..3 {
                out[(DOF * i + a, 3 + col)] = sr * v[a];
                out[(DOF * i + 3 + a, 3 + col)] = sr * axis[a];
            }
        }
    }
    Ok(out)
}

/// The lowest modes of a [`HoopColumn`] model, on all six dof of every node.
#[derive(Clone, Debug)]
pub struct HoopColumnModesOutcome {
    /// The model.
    pub hc: HoopColumn,
    /// ω (rad/s), ascending; the rigid-body modes exactly 0 (their computed values are in
    /// `rigid_computed`).
    pub frequencies: Vec<f64>,
    /// Mass-normalised shapes, 6 rows per node (inactive dof 0), one column per mode; the
    /// rigid-body modes replaced by [`canonical_rigid_modes`].
    pub shapes: Mat<f64>,
    /// The solver's relative residuals.
    pub residuals: Vec<f64>,
    /// The computed ω of the modes taken as rigid (rad/s; rounding-level).
    pub rigid_computed: Vec<f64>,
    /// How far the canonical rigid modes lie outside the span of the computed ones (largest
    /// M-norm of the part outside, each canonical mode having M-norm 1).
    pub rigid_span_error: f64,
    /// The names of the modes.
    pub classes: Vec<ModeClass>,
    /// Milliseconds: assembly, eigensolution.
    pub timings_ms: [f64; 2],
}

/// Builds the model, computes its lowest `count` modes ([`crate::fe::eigen::lowest_modes`]),
/// replaces the six rigid-body modes by their canonical form and names every mode.
///
/// # Errors
/// The model's and the solver's errors; [`HoopColumnError::TooFewModes`] for fewer than 6
/// modes; [`HoopColumnError::RigidModes`] when the model does not have exactly six rigid-body
/// modes (a mechanism) or the canonical rigid modes are not in the span of the computed ones.
pub fn hoop_column_modes(
    spec: &HoopColumnSpec,
    count: usize,
) -> Result<HoopColumnModesOutcome, HoopColumnError> {
    if count < 6 {
        return Err(HoopColumnError::TooFewModes {
            requested: count,
            needed: 6,
            why: "at least the 6 rigid-body modes are needed",
        });
    }
    let hc = hoop_column_model(spec)?;
    let t0 = std::time::Instant::now();
    let a = hc.model.assemble()?;
    let ta = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = std::time::Instant::now();
    let md = crate::fe::eigen::lowest_modes(&a.k, &a.m, count, &Default::default())?;
    let tm = t1.elapsed().as_secs_f64() * 1e3;
    let n = hc.model.nodes.len();
    let mut shapes = a.nodal_shapes(&md.shapes, n);
    // rigid modes: ω below 1e-6 of the first elastic frequency
    let wmax = md.frequencies.iter().fold(0.0_f64, |x, &y| x.max(y));
    let rigid = md
        .frequencies
        .iter()
        .take_while(|&&w| w <= 1e-4 * wmax)
        .count();
    let elastic = md.frequencies.get(6).copied().unwrap_or(wmax);
    if rigid != 6 || md.frequencies[5] > 1e-4 * elastic {
        return Err(HoopColumnError::RigidModes {
            detail: format!(
                "{rigid} modes with omega <= 1e-4 omega_max (expected 6: a mechanism or a support); omega = {:?}",
                &md.frequencies[..md.frequencies.len().min(8)]
            ),
        });
    }
    let canon = canonical_rigid_modes(&hc.model)?;
    // M-inner products on the 6N rows: M is diagonal here (massless elements, point masses)
    let mut mdiag = vec![0.0; DOF * n];
    for p in &hc.model.point_masses {
        for x in 0..3 {
            mdiag[DOF * p.node + x] += p.mass;
            mdiag[DOF * p.node + 3 + x] += p.inertia[x];
        }
    }
    let mdot = |a: &Mat<f64>, i: usize, b: &Mat<f64>, j: usize| -> f64 {
        (0..DOF * n).map(|r| mdiag[r] * a[(r, i)] * b[(r, j)]).sum()
    };
    let mut span_err = 0.0_f64;
    for j in 0..6 {
        let own = mdot(&canon, j, &canon, j);
        let proj: f64 = (0..6).map(|i| mdot(&shapes, i, &canon, j).powi(2)).sum();
        span_err = span_err.max((own - proj).max(0.0).sqrt() / own.sqrt());
    }
    if !(span_err < 1e-6) {
        return Err(HoopColumnError::RigidModes {
            detail: format!(
                "the canonical rigid modes lie {span_err:.2e} outside the computed ones' span"
            ),
        });
    }
    let rigid_computed = md.frequencies[..6].to_vec();
    for j in 0..6 {
        for r in 0..DOF * n {
            shapes[(r, j)] = canon[(r, j)];
        }
    }
    let mut frequencies = md.frequencies.clone();
    for w in frequencies.iter_mut().take(6) {
        *w = 0.0;
    }
    let classes = classify_modes(&hc, &shapes, &frequencies)?;
    Ok(HoopColumnModesOutcome {
        hc,
        frequencies,
        shapes,
        residuals: md.residuals,
        rigid_computed,
        rigid_span_error: span_err,
        classes,
        timings_ms: [ta, tm],
    })
}
