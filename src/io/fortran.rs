//! Numbers printed in Fortran `D` format whose `D` the report's transcription lost.

use super::IoError;

/// Parses a number from the transcription of NASA CR-169360 Table 5.2, printed by Fortran as
/// `0.449003D-12` and transcribed with the `D` read as a zero: `0.4490030-12` is
/// `0.449003e-12`, `0.6358480 00` is `0.635848`, `-0.2095890-04` is `-0.209589e-4`, and a bare
/// `0.0` is zero.
///
/// The form accepted is exactly: optional sign, `0.`, six mantissa digits, the lost-`D` digit
/// `0`, then an exponent of a sign or a space and two digits. Anything else is rejected, so an OCR
/// fault in a token is reported rather than silently misread.
///
/// Written by hand because the format is an artefact of this transcription: no crate parses it.
///
/// # Errors
/// [`IoError::Parse`] naming the token when it does not have that form.
///
/// # Examples
/// ```
/// use flexspace::io::parse_fortran_lost_d;
/// assert_eq!(parse_fortran_lost_d("0.4490030-12").unwrap(), 0.449003e-12);
/// assert_eq!(parse_fortran_lost_d("0.6358480 00").unwrap(), 0.635848);
/// assert_eq!(parse_fortran_lost_d("-0.2095890-04").unwrap(), -0.209589e-4);
/// assert_eq!(parse_fortran_lost_d("0.0").unwrap(), 0.0);
/// assert!(parse_fortran_lost_d("0.449003D-12x").is_err());
/// ```
pub fn parse_fortran_lost_d(token: &str) -> Result<f64, IoError> {
    let t = token.trim();
    if t == "0.0" {
        return Ok(0.0);
    }
    let bad = || IoError::Parse {
        source_name: "lost-D Fortran number".into(),
        message: format!(
            "'{}' is not a lost-D Fortran number like 0.4490030-12 or 0.6358480 00",
            super::excerpt(token)
        ),
    };
    let (sign, body) = match t.as_bytes().first() {
        Some(b'-') => (-1.0, &t[1..]),
        Some(b'+') => (1.0, &t[1..]),
        _ => (1.0, t),
    };
    // body: "0." + 6 digits + "0" + [ +-] + 2 digits  = 12 bytes
    let b = body.as_bytes();
    if b.len() != 12 || !body.is_ascii() || &body[..2] != "0." {
        return Err(bad());
    }
    let mantissa = &body[2..8];
    let lost_d = b[8];
    let exp_sign = b[9];
    let exp_digits = &body[10..12];
    if !mantissa.bytes().all(|c| c.is_ascii_digit())
        || lost_d != b'0'
        || !matches!(exp_sign, b' ' | b'+' | b'-')
        || !exp_digits.bytes().all(|c| c.is_ascii_digit())
    {
        return Err(bad());
    }
    let exp: i32 = exp_digits.parse().map_err(|_| bad())?;
    let exp = if exp_sign == b'-' { -exp } else { exp };
    let value: f64 = format!("0.{mantissa}e{exp}").parse().map_err(|_| bad())?;
    Ok(sign * value)
}
