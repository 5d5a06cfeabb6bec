//! Lists of poles (eigenvalues to place), one a line.

use super::IoError;

/// Parses a list of poles: one pole a line, `re im` (or `re` alone for a real pole), separated
/// by white space or a comma; blank lines and `#` comments are skipped. `source_name` names the
/// text in messages.
///
/// # Errors
/// [`IoError::Parse`] naming the 1-based line that is not one or two finite numbers, or an
/// input without poles.
pub fn parse_poles(text: &str, source_name: &str) -> Result<Vec<faer::c64>, IoError> {
    let err = |message: String| IoError::Parse {
        source_name: source_name.to_string(),
        message,
    };
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let body = line.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            continue;
        }
        let fields: Vec<&str> = body
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|f| !f.is_empty())
            .collect();
        if fields.is_empty() || fields.len() > 2 {
            return Err(err(format!(
                "line {} (1-based): expected `re im` or `re`, found {:?}",
                i + 1,
                super::excerpt(body)
            )));
        }
        let mut v = [0.0; 2];
        for (k, f) in fields.iter().enumerate() {
            v[k] = f.parse::<f64>().map_err(|_| {
                err(format!(
                    "line {} (1-based): {:?} is not a number",
                    i + 1,
                    super::excerpt(f)
                ))
            })?;
            if !v[k].is_finite() {
                return Err(err(format!(
                    "line {} (1-based): {:?} is not finite",
                    i + 1,
                    super::excerpt(f)
                )));
            }
        }
        out.push(faer::c64::new(v[0], v[1]));
    }
    if out.is_empty() {
        return Err(err("no poles found".into()));
    }
    Ok(out)
}
