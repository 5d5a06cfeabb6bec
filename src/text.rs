//! Text helpers for the messages of errors.

/// A piece of untrusted text as it may appear inside a one-line error message: trimmed, control
/// characters (newlines inside a quoted CSV field, say) shown as `?`, cut to 60 characters.
pub(crate) fn excerpt(s: &str) -> String {
    let s = s.trim();
    let mut out: String = s
        .chars()
        .take(60)
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if s.chars().count() > 60 {
        out.push_str("...");
    }
    out
}
