//! Argument checks shared by the analyses: one function, and one wording, per rule.
//!
//! Each returns [`BikestabError::InvalidParameter`] naming the argument, its value and
//! what is allowed (`"v_max = 3: must be > v_min = 5"`); a non-finite value is always
//! reported as `must be a finite number` first.

use crate::error::{BikestabError, Result};

/// Largest memory one result of a single call may need: 1 GiB (`2^30` bytes). Every
/// size that drives an allocation (samples of a response, speeds, models x speeds of a
/// batch) is checked against it with [`allocation`] before anything is allocated, so an
/// accepted input never aborts the process on a failed allocation. The Python layer
/// applies the same limit (`bikestab.limits.MAX_BYTES`).
pub const MAX_ALLOCATION_BYTES: f64 = 1_073_741_824.0;

/// Largest speed magnitude every analysis accepts: `|v| <= 1e6` m/s, the bound on every
/// bicycle parameter ([`crate::params::MAX_BICYCLE_MAGNITUDE`]). Beyond it the `v^2 K2`
/// terms exceed the rest of `A(v)` by more than twelve orders of magnitude and the
/// characteristic quartic's coefficients (`~v^4`) overflow in its resolvent (`~v^12`)
/// from about 4e25 m/s; the model (rolling without slip, Newtonian) means nothing there.
pub const MAX_SPEED: f64 = 1e6;

/// `bytes` in binary units with three significant digits (`"6.94 EiB"`, `"512 B"`).
pub fn format_bytes(bytes: f64) -> String {
    const UNITS: [&str; 9] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB", "ZiB", "YiB"];
    let mut x = bytes;
    let mut k = 0;
    while x >= 1024.0 && k + 1 < UNITS.len() {
        x /= 1024.0;
        k += 1;
    }
    let digits = if x >= 100.0 {
        0
    } else if x >= 10.0 {
        1
    } else {
        2
    };
    let mut num = format!("{x:.digits$}");
    if num.contains('.') {
        num = num.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    format!("{num} {}", UNITS[k])
}

/// An allocation of `count` items of `item_bytes` bytes each (`count` as a float, so a
/// size that overflows `usize` is reported too) fits in [`MAX_ALLOCATION_BYTES`];
/// returns `count` as `usize`. The error names `name` = `value` and says how much it
/// would take: `"dt_out = 1e-09: would need 6.94 EiB for 8e18 samples; at most 1 GiB
/// per result"`.
pub fn allocation(
    name: &str,
    value: f64,
    count: f64,
    item_bytes: f64,
    what: &str,
) -> Result<usize> {
    let bytes = count * item_bytes;
    if bytes.is_finite() && bytes <= MAX_ALLOCATION_BYTES {
        return Ok(count as usize);
    }
    Err(BikestabError::invalid(
        name,
        value,
        format!(
            "would need {} for {count:.3e} {what}; at most {} per result",
            format_bytes(bytes),
            format_bytes(MAX_ALLOCATION_BYTES)
        ),
    ))
}

/// A vector of capacity `n`, or an error instead of the abort of a failed allocation
/// (for sizes under [`MAX_ALLOCATION_BYTES`] that the system still cannot provide, e.g.
/// under `ulimit -v`).
pub fn try_vec<T>(name: &str, n: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| {
        BikestabError::invalid(
            name,
            n as f64,
            format!(
                "allocation of {} failed (out of memory)",
                format_bytes(n as f64 * std::mem::size_of::<T>() as f64)
            ),
        )
    })?;
    Ok(v)
}

/// `v` is a speed [m/s]: finite and `|v| <=` [`MAX_SPEED`].
pub fn speed(name: &str, v: f64) -> Result<()> {
    finite(name, v)?;
    if v.abs() <= MAX_SPEED {
        Ok(())
    } else {
        Err(BikestabError::invalid(
            name,
            v,
            "must satisfy |v| <= 1e6 m/s",
        ))
    }
}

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

/// Every speed of `speeds` [m/s] is finite with `|v| <=` [`MAX_SPEED`]; the error names
/// `name` and the first bad one.
pub fn finite_speeds(name: &str, speeds: &[f64]) -> Result<()> {
    match speeds.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(BikestabError::invalid(
            name,
            v,
            "every speed must be a finite number",
        )),
        None => match speeds.iter().find(|v| v.abs() > MAX_SPEED) {
            Some(&v) => Err(BikestabError::invalid(
                name,
                v,
                "every speed must satisfy |v| <= 1e6 m/s",
            )),
            None => Ok(()),
        },
    }
}

/// Largest speed magnitude mode tracking (sweeps, indexes) supports: `|v| <= 1e4` m/s.
/// The tracker refines its speed grid where curves come close, with a budget of
/// `MAX_SOLVES` eigenvalue solves; beyond about 2e4 m/s the fast modes of the benchmark
/// bicycle (`|lambda| ~ v`) exhaust it ("mode tracking gave up"), so wider ranges are
/// refused up front. The eigenvalues themselves (no tracking) accept [`MAX_SPEED`].
pub const MAX_TRACKING_SPEED: f64 = 1e4;

/// Every speed of `speeds` [m/s] lies within [`MAX_TRACKING_SPEED`], for mode tracking.
pub fn tracking_speeds(name: &str, speeds: &[f64]) -> Result<()> {
    match speeds
        .iter()
        .find(|v| v.is_nan() || v.abs() > MAX_TRACKING_SPEED)
    {
        Some(&v) => Err(BikestabError::invalid(
            name,
            v,
            "mode tracking (sweeps, indexes) supports |v| <= 1e4 m/s",
        )),
        None => Ok(()),
    }
}

/// A speed range `[v_min, v_max]` [m/s]: both finite and `v_min < v_max`.
pub fn speed_range(v_min: f64, v_max: f64) -> Result<()> {
    speed("v_min", v_min)?;
    speed("v_max", v_max)?;
    if v_min < v_max {
        Ok(())
    } else {
        Err(BikestabError::invalid(
            "v_max",
            v_max,
            format!("must be > v_min = {}", crate::error::short(v_min)),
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
        assert_eq!(
            message(finite_speeds("speeds", &[1.0, -2e6])),
            "speeds = -2000000: every speed must satisfy |v| <= 1e6 m/s"
        );
        assert!(speed("v", 1e6).is_ok() && speed("v", -1e-300).is_ok());
        assert!(tracking_speeds("s", &[-1e4, 0.0, 1e4]).is_ok());
        assert_eq!(
            message(tracking_speeds("v_max", &[0.0, 1e5])),
            "v_max = 100000: mode tracking (sweeps, indexes) supports |v| <= 1e4 m/s"
        );
        assert_eq!(
            message(speed("v_max", 1e26)),
            "v_max = 1e26: must satisfy |v| <= 1e6 m/s"
        );
    }

    #[test]
    fn allocations_say_how_much_they_would_need() {
        assert_eq!(format_bytes(512.0), "512 B");
        assert_eq!(format_bytes(MAX_ALLOCATION_BYTES), "1 GiB");
        assert_eq!(format_bytes(1.5 * 1024.0), "1.5 KiB");
        // parse_speeds("0:1e9:1e-9"): 1e18 speeds of 8 bytes
        assert_eq!(format_bytes(8e18), "6.94 EiB");
        assert_eq!(allocation("n", 3.0, 1e6, 8.0, "speeds"), Ok(1_000_000));
        assert_eq!(
            allocation("dt_out", 1e-9, 1e18, 8.0, "speeds")
                .unwrap_err()
                .to_string(),
            "dt_out = 1e-9: would need 6.94 EiB for 1.000e18 speeds; at most 1 GiB per result"
        );
        assert!(allocation("n", 1.0, f64::INFINITY, 8.0, "speeds").is_err());
        assert!(try_vec::<f64>("n", 10).unwrap().capacity() >= 10);
        assert!(try_vec::<f64>("n", usize::MAX / 4).is_err());
    }
}
