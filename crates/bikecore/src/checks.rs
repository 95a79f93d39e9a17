//! Argument checks shared by the analyses: one function, and one wording, per rule.
//!
//! Each returns [`BikestabError::InvalidParameter`] naming the argument, its value and
//! what is allowed (`"v_max = 3: must be > v_min = 5"`); a non-finite value is always
//! reported as `must be a finite number` first.

use crate::error::{BikestabError, Result};

/// `x` is finite (not NaN, not infinite).
pub fn finite(name: &str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, x, "must be a finite number"))
    }
}

/// `x` is finite and `> 0`.
pub fn positive(name: &str, x: f64) -> Result<()> {
    finite(name, x)?;
    if x > 0.0 {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, x, "must be > 0"))
    }
}

/// `x` is finite and `>= 0`.
pub fn non_negative(name: &str, x: f64) -> Result<()> {
    finite(name, x)?;
    if x >= 0.0 {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, x, "must be >= 0"))
    }
}

/// Every speed of `speeds` [m/s] is finite; the error names `name` and the first bad one.
pub fn finite_speeds(name: &str, speeds: &[f64]) -> Result<()> {
    match speeds.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(BikestabError::invalid(
            name,
            v,
            "every speed must be a finite number",
        )),
        None => Ok(()),
    }
}

/// A speed range `[v_min, v_max]` [m/s]: both finite and `v_min < v_max`.
pub fn speed_range(v_min: f64, v_max: f64) -> Result<()> {
    finite("v_min", v_min)?;
    finite("v_max", v_max)?;
    if v_min < v_max {
        Ok(())
    } else {
        Err(BikestabError::invalid(
            "v_max",
            v_max,
            format!("must be > v_min = {v_min}"),
        ))
    }
}

/// A row-major `n x n` matrix `a`: `n * n` entries (else a shape error), all finite (else
/// a numerical error: a state matrix with NaN or infinite entries has no eigenvalues).
pub fn square_finite(a: &[f64], n: usize) -> Result<()> {
    if a.len() != n * n {
        return Err(BikestabError::Shape(format!(
            "matrix has {} entries, expected {n}x{n}",
            a.len()
        )));
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(BikestabError::Numerical(
            "state matrix has non-finite entries".into(),
        ));
    }
    Ok(())
}

/// A relative tolerance: `0 < x < 1`.
pub fn tolerance(name: &str, x: f64) -> Result<()> {
    if x > 0.0 && x < 1.0 {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, x, "must lie in (0, 1)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(r: Result<()>) -> String {
        r.unwrap_err().to_string()
    }

    #[test]
    fn messages_name_argument_value_and_rule() {
        assert_eq!(
            message(finite("speed", f64::NAN)),
            "speed = NaN: must be a finite number"
        );
        assert_eq!(message(positive("t_end", -1.0)), "t_end = -1: must be > 0");
        assert_eq!(
            message(positive("t_end", f64::INFINITY)),
            "t_end = inf: must be a finite number"
        );
        assert_eq!(
            message(non_negative("start", -0.5)),
            "start = -0.5: must be >= 0"
        );
        assert_eq!(
            message(finite_speeds("speeds", &[1.0, f64::NEG_INFINITY])),
            "speeds = -inf: every speed must be a finite number"
        );
        assert_eq!(
            message(speed_range(5.0, 3.0)),
            "v_max = 3: must be > v_min = 5"
        );
        assert_eq!(
            message(speed_range(f64::NAN, 3.0)),
            "v_min = NaN: must be a finite number"
        );
        assert_eq!(
            message(tolerance("rtol", 1.0)),
            "rtol = 1: must lie in (0, 1)"
        );
        assert!(tolerance("rtol", f64::NAN).is_err());
        assert!(matches!(
            square_finite(&[1.0, 2.0, 3.0], 2),
            Err(BikestabError::Shape(_))
        ));
        assert!(matches!(
            square_finite(&[1.0, f64::NAN, 0.0, 1.0], 2),
            Err(BikestabError::Numerical(_))
        ));
        assert!(square_finite(&[1.0, 2.0, 3.0, 4.0], 2).is_ok());
        assert!(speed_range(0.0, 25.0).is_ok() && positive("x", f64::MIN_POSITIVE).is_ok());
        assert!(non_negative("x", 0.0).is_ok() && finite_speeds("s", &[]).is_ok());
    }
}
