//! Frame/bar models from TOML: nodes by id, named sections, elements, point masses and supports
//! (dof numbered 1–6 as NASTRAN numbers them), read with serde and the `toml` crate and checked
//! into a [`FeModel`](crate::fe::FeModel).
//!
//! ```toml
//! mass = "consistent"            # or "lumped"
//! [[node]]
//! id = 1
//! xyz = [0.0, 0.0, 0.0]
//! [[node]]
//! id = 2
//! xyz = [10.0, 0.0, 0.0]
//! [[section]]
//! name = "tube"
//! e = 7.0e10
//! g = 2.6e10
//! area = 1.0e-3
//! iy = 1.0e-6
//! iz = 1.0e-6
//! j = 2.0e-6
//! density = 2700.0
//! [[frame]]
//! nodes = [1, 2]
//! section = "tube"
//! orientation = [0.0, 1.0, 0.0]
//! elements = 10                  # optional: subdivide into equal frames (new node ids follow the largest)
//! [[bar]]
//! nodes = [1, 2]
//! ea = 1.0e6
//! mass_per_length = 0.1
//! [[mass_point]]
//! node = 2
//! mass = 5.0
//! inertia = [0.0, 0.0, 0.0]      # optional
//! [[support]]
//! node = 1
//! dof = [1, 2, 3, 4, 5, 6]
//! ```

use std::collections::HashMap;

use serde::Deserialize;

use super::IoError;
use crate::fe::{Bar, FeModel, Frame, MassKind, PointMass, Section};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    #[serde(default)]
    mass: Option<String>,
    #[serde(default)]
    node: Vec<NodeSpec>,
    #[serde(default)]
    section: Vec<SectionSpec>,
    #[serde(default)]
    frame: Vec<FrameSpec>,
    #[serde(default)]
    bar: Vec<BarSpec>,
    #[serde(default, rename = "mass_point")]
    mass_point: Vec<MassSpec>,
    #[serde(default)]
    support: Vec<SupportSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NodeSpec {
    id: u32,
    xyz: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionSpec {
    name: String,
    e: f64,
    g: f64,
    area: f64,
    iy: f64,
    iz: f64,
    j: f64,
    density: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameSpec {
    nodes: [u32; 2],
    section: String,
    orientation: [f64; 3],
    #[serde(default)]
    elements: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BarSpec {
    nodes: [u32; 2],
    ea: f64,
    mass_per_length: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MassSpec {
    node: u32,
    mass: f64,
    #[serde(default)]
    inertia: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportSpec {
    node: u32,
    dof: Vec<u8>,
}

/// Most elements one `[[frame]]` may be subdivided into (and most nodes a file may define):
/// a file cannot make the reader allocate without bound.
pub const MAX_ITEMS: usize = 1 << 22;

/// Parses a TOML model (the module doc shows the form); point masses are `[[mass_point]]`.
///
/// `source_name` names the text in messages.
///
/// # Errors
/// [`IoError::Parse`]: TOML syntax or unknown fields (the `toml` crate's message with the line),
/// an unknown node id or section name (naming the item), a repeated id, a dof outside 1–6, an
/// unknown mass kind, too many items; [`IoError::Fe`] with [`FeModel::validate`]'s errors.
pub fn parse_fe_model(text: &str, source_name: &str) -> Result<FeModel, IoError> {
    let spec: Spec = super::parse_toml(text, source_name)?;
    let bad = |message: String| IoError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    let mass_kind = match spec.mass.as_deref() {
        None | Some("consistent") => MassKind::Consistent,
        Some("lumped") => MassKind::Lumped,
        Some(other) => {
            return Err(bad(format!(
                "mass = '{}': expected \"consistent\" or \"lumped\"",
                super::excerpt(other)
            )))
        }
    };
    if spec.node.len() > MAX_ITEMS {
        return Err(bad(format!("more than {MAX_ITEMS} nodes")));
    }
    let mut index: HashMap<u32, usize> = HashMap::new();
    let mut model = FeModel {
        mass_kind,
        ..FeModel::default()
    };
    for (i, nd) in spec.node.iter().enumerate() {
        if index.insert(nd.id, i).is_some() {
            return Err(bad(format!("node id {} is defined twice", nd.id)));
        }
        model.ids.push(nd.id);
        model.nodes.push(nd.xyz);
    }
    let node = |id: u32, what: &str| -> Result<usize, IoError> {
        index
            .get(&id)
            .copied()
            .ok_or_else(|| bad(format!("{what}: node {id} is not defined")))
    };
    let mut sections: HashMap<&str, usize> = HashMap::new();
    for (i, s) in spec.section.iter().enumerate() {
        if sections.insert(s.name.as_str(), i).is_some() {
            return Err(bad(format!(
                "section '{}' is defined twice",
                super::excerpt(&s.name)
            )));
        }
        model.sections.push(Section {
            e: s.e,
            g: s.g,
            area: s.area,
            iy: s.iy,
            iz: s.iz,
            j: s.j,
            density: s.density,
        });
    }
    let mut next_id = model.ids.iter().copied().max().unwrap_or(0);
    for (k, f) in spec.frame.iter().enumerate() {
        let what = format!("frame {} (1-based, in file order)", k + 1);
        let (a, b) = (node(f.nodes[0], &what)?, node(f.nodes[1], &what)?);
        let section = *sections.get(f.section.as_str()).ok_or_else(|| {
            bad(format!(
                "{what}: section '{}' is not defined",
                super::excerpt(&f.section)
            ))
        })?;
        let parts = f.elements.unwrap_or(1);
        if parts == 0 || parts > MAX_ITEMS || model.nodes.len() + parts > MAX_ITEMS {
            return Err(bad(format!(
                "{what}: elements = {parts} must be between 1 and {MAX_ITEMS}"
            )));
        }
        let (xa, xb) = (model.nodes[a], model.nodes[b]);
        let mut prev = a;
        for p in 1..=parts {
            let cur = if p == parts {
                b
            } else {
                let t = p as f64 / parts as f64;
                next_id = next_id
                    .checked_add(1)
                    .ok_or_else(|| bad(format!("{what}: no node ids left above {}", u32::MAX)))?;
                model.ids.push(next_id);
                model.nodes.push([
                    xa[0] + t * (xb[0] - xa[0]),
                    xa[1] + t * (xb[1] - xa[1]),
                    xa[2] + t * (xb[2] - xa[2]),
                ]);
                model.nodes.len() - 1
            };
            model.frames.push(Frame {
                nodes: [prev, cur],
                section,
                orientation: f.orientation,
            });
            prev = cur;
        }
    }
    for (k, b) in spec.bar.iter().enumerate() {
        let what = format!("bar {} (1-based)", k + 1);
        model.bars.push(Bar {
            nodes: [node(b.nodes[0], &what)?, node(b.nodes[1], &what)?],
            ea: b.ea,
            mass_per_length: b.mass_per_length,
        });
    }
    for (k, p) in spec.mass_point.iter().enumerate() {
        model.point_masses.push(PointMass {
            node: node(p.node, &format!("mass_point {} (1-based)", k + 1))?,
            mass: p.mass,
            inertia: p.inertia,
        });
    }
    for (k, s) in spec.support.iter().enumerate() {
        let what = format!("support {} (1-based)", k + 1);
        let nd = node(s.node, &what)?;
        for &d in &s.dof {
            if !(1..=6).contains(&d) {
                return Err(bad(format!("{what}: dof {d} is not 1-6")));
            }
            model.supports.push((nd, d as usize - 1));
        }
    }
    model.validate().map_err(|source| IoError::Fe {
        source_name: source_name.to_string(),
        source,
    })?;
    Ok(model)
}
