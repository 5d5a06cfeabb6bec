//! Lumped masses at grid points from CSV (`grid,mass,x,y,z` or `grid,mass,r,theta,z`).

use super::IoError;

/// Lumped masses at grid points, as read from a points file.
#[derive(Clone, Debug)]
pub struct GridMasses {
    /// The `grid` column of each point, as written.
    pub grids: Vec<String>,
    /// Coordinates (Cartesian) and masses.
    pub points: crate::coupling::MassPoints,
    /// Whether the file gave cylindrical coordinates (`r,theta,z`, θ in degrees), converted
    /// with [`crate::model::geometry::cylindrical_to_cartesian`] (the report's DCS).
    pub cylindrical: bool,
}

impl GridMasses {
    /// The grid ids, when every `grid` entry is a non-negative integer.
    pub fn ids(&self) -> Option<Vec<u32>> {
        self.grids.iter().map(|g| g.parse().ok()).collect()
    }
}

/// Parses a points/masses CSV into validated [`crate::coupling::MassPoints`] with their grid
/// column: a header naming the columns `grid`, `mass` and either `x,y,z` or `r,theta,z`
/// (cylindrical, θ in degrees, as Reference 2 lists the Hoop/Column nodes), in any order; `#`
/// comments. `source_name` names the text in messages.
///
/// # Errors
/// [`IoError::Parse`] naming the record (1-based, after the header) or the header;
/// [`IoError::Coupling`] for points that are not valid (a mass ≤ 0, a non-finite coordinate).
pub fn parse_grid_masses(text: &str, source_name: &str) -> Result<GridMasses, IoError> {
    let perr = |message: String| IoError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = rdr
        .headers()
        .map_err(|e| perr(format!("header: {e}")))?
        .clone();
    let col = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
    let (grid, mass) = match (col("grid"), col("mass")) {
        (Some(g), Some(m)) => (g, m),
        _ => {
            return Err(perr(format!(
                "the header must name the columns grid, mass and x,y,z or r,theta,z; found '{}'",
                super::excerpt(&header.iter().collect::<Vec<_>>().join(","))
            )))
        }
    };
    let (coords_cols, cylindrical) = match (col("x"), col("y"), col("z"), col("r"), col("theta")) {
        (Some(x), Some(y), Some(z), None, None) => ([x, y, z], false),
        (None, None, Some(z), Some(r), Some(t)) => ([r, t, z], true),
        _ => {
            return Err(perr(format!(
                "the header must name either x,y,z or r,theta,z (not both); found '{}'",
                super::excerpt(&header.iter().collect::<Vec<_>>().join(","))
            )))
        }
    };
    let (mut grids, mut coords, mut ms) = (Vec::new(), Vec::new(), Vec::new());
    for (i, r) in rdr.records().enumerate() {
        let rec = i + 1;
        let r = r.map_err(|e| {
            let msg = e
                .to_string()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ");
            perr(format!("record {rec} (1-based, after the header): {msg}"))
        })?;
        let num = |c: usize| -> Result<f64, IoError> {
            let s = r.get(c).unwrap_or("");
            s.parse::<f64>().map_err(|_| {
                perr(format!(
                    "record {rec} (1-based, after the header): {} = '{}' is not a number",
                    super::excerpt(&header[c]),
                    super::excerpt(s)
                ))
            })
        };
        let (a, b, c) = (
            num(coords_cols[0])?,
            num(coords_cols[1])?,
            num(coords_cols[2])?,
        );
        coords.push(if cylindrical {
            crate::model::geometry::cylindrical_to_cartesian(a, b, c)
        } else {
            [a, b, c]
        });
        ms.push(num(mass)?);
        grids.push(r.get(grid).unwrap_or("").to_string());
    }
    let points =
        crate::coupling::MassPoints::new(coords, ms).map_err(|source| IoError::Coupling {
            source_name: source_name.to_string(),
            source,
        })?;
    Ok(GridMasses {
        grids,
        points,
        cylindrical,
    })
}
