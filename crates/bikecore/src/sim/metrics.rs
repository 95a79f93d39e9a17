//! Envelope metrics of the free roll response: half-amplitude and doubling times, the
//! fitted exponent, frequency and damping ratio from the half-cycle peaks (DESIGN.md,
//! "Time domain").

use crate::checks;
use crate::error::{BikestabError, Result};

/// Envelope metrics of an oscillatory signal (roll angle), from the peaks of its free
/// response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeMetrics {
    /// Half-amplitude time `T_1/2 = ln 2 / (-sigma)` \[s\] (NaN unless decaying and
    /// oscillating).
    pub t_half: f64,
    /// Doubling time `T_2 = ln 2 / sigma` \[s\] (NaN unless growing and oscillating).
    pub t_double: f64,
    /// Fitted exponent `sigma` [1/s] of the envelope (of `|y|` if it does not oscillate).
    pub exponent: f64,
    /// Frequency \[Hz\] from the zero crossings used (NaN if it does not oscillate).
    pub frequency: f64,
    /// Damping ratio `-sigma / sqrt(sigma^2 + (2 pi f)^2)` (NaN if it does not oscillate).
    pub damping_ratio: f64,
    /// Zero-to-peak amplitude of the initial peak (the peak of the second cycle after the
    /// disturbance ends); NaN if there is none.
    pub initial_amplitude: f64,
    /// Time of the initial peak \[s\] (NaN if none).
    pub initial_time: f64,
    /// Number of peaks in the fit (0 if it does not oscillate).
    pub peaks: usize,
}

/// Half-cycle peaks of `y` after `t_free`: for each stretch between zero crossings, the
/// largest `|y|` (refined by a parabola through the neighbouring samples), with its time;
/// also the interpolated zero-crossing times.
fn half_cycle_peaks(t: &[f64], y: &[f64], t_free: f64) -> (Vec<(f64, f64)>, Vec<f64>) {
    let start = t.partition_point(|&x| x < t_free);
    let mut peaks = Vec::new();
    let mut crossings = Vec::new();
    let mut best: Option<usize> = None;
    let mut last_nonzero: Option<usize> = None;
    for i in start..y.len() {
        if y[i] != 0.0 {
            if let Some(j) = last_nonzero {
                if (y[j] > 0.0) != (y[i] > 0.0) {
                    // a zero crossing between j and i closes the stretch
                    if let Some(b) = best.take() {
                        peaks.push(refine(t, y, b));
                    }
                    let (y0, y1) = (y[j], y[i]);
                    crossings.push(t[j] + (t[i] - t[j]) * y0 / (y0 - y1));
                }
            }
            last_nonzero = Some(i);
        }
        if y[i] != 0.0 && best.is_none_or(|b| y[i].abs() > y[b].abs()) {
            best = Some(i);
        }
    }
    // the last stretch counts only if its peak is interior (the signal turned)
    if let Some(b) = best {
        if b + 1 < y.len() && b > start {
            peaks.push(refine(t, y, b));
        }
    }
    (peaks, crossings)
}

fn refine(t: &[f64], y: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= y.len() {
        return (t[i], y[i].abs());
    }
    let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
    let den = a - 2.0 * b + c;
    if den == 0.0 {
        return (t[i], b.abs());
    }
    let d = (0.5 * (a - c) / den).clamp(-1.0, 1.0);
    let h = t[i + 1] - t[i];
    (t[i] + d * h, (b - 0.25 * (a - c) * d).abs())
}

/// Least-squares slope and intercept of `y` against `x`.
fn fit_line(x: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

/// Roll-envelope metrics as bikestab's DESIGN.md defines them.
///
/// Take the zero-to-peak amplitudes `|y|` of successive half-cycle peaks after the
/// disturbance ends at `t_free` (one peak between consecutive zero crossings; the stretch
/// from `t_free` to the first crossing is the first half cycle); the initial amplitude is
/// the peak of the second cycle, i.e. the third peak. Fit `ln|y_k| = ln A + sigma t_k` by
/// least squares through it and every later peak above `1e-9` times the initial one, and
/// report `T_1/2 = ln 2 / (-sigma)` or `T_2 = ln 2 / sigma`; the frequency is
/// `(crossings - 1) / (2 (last - first crossing))` over the crossings of the fitted
/// stretch. With fewer than three peaks to fit the response does not oscillate: times,
/// frequency and damping are NaN and `exponent` is the slope of `ln|y|` over the free
/// response (samples above `1e-9` times its maximum).
pub fn envelope_metrics(t: &[f64], y: &[f64], t_free: f64) -> Result<EnvelopeMetrics> {
    if t.len() != y.len() {
        return Err(BikestabError::Shape(format!(
            "metrics need as many times as values, got {} and {}",
            t.len(),
            y.len()
        )));
    }
    checks::finite("t_free", t_free)?;
    let nan = f64::NAN;
    let (peaks, crossings) = half_cycle_peaks(t, y, t_free);
    let mut fit: Vec<(f64, f64)> = peaks.iter().skip(2).copied().collect();
    if let Some(&(_, a0)) = fit.first() {
        fit.retain(|&(_, a)| a > 1e-9 * a0 && a > 0.0);
    }
    if fit.len() >= 3 {
        let (ts, ls): (Vec<f64>, Vec<f64>) = fit.iter().map(|&(t, a)| (t, a.ln())).unzip();
        let (sigma, _) = fit_line(&ts, &ls);
        let (t0, t1) = (ts[0], ts[ts.len() - 1]);
        let cs: Vec<f64> = crossings
            .iter()
            .copied()
            .filter(|&c| c >= t0 && c <= t1)
            .collect();
        let frequency = if cs.len() >= 2 {
            (cs.len() - 1) as f64 / (2.0 * (cs[cs.len() - 1] - cs[0]))
        } else {
            nan
        };
        let w = 2.0 * std::f64::consts::PI * frequency;
        let ln2 = std::f64::consts::LN_2;
        return Ok(EnvelopeMetrics {
            t_half: if sigma < 0.0 { -ln2 / sigma } else { nan },
            t_double: if sigma > 0.0 { ln2 / sigma } else { nan },
            exponent: sigma,
            frequency,
            damping_ratio: -sigma / (sigma * sigma + w * w).sqrt(),
            initial_amplitude: fit[0].1,
            initial_time: fit[0].0,
            peaks: fit.len(),
        });
    }
    let start = t.partition_point(|&x| x < t_free);
    let ymax = y[start.min(y.len())..]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let (ts, ls): (Vec<f64>, Vec<f64>) = (start..y.len())
        .filter(|&i| y[i].abs() > 1e-9 * ymax && y[i] != 0.0)
        .map(|i| (t[i], y[i].abs().ln()))
        .unzip();
    let exponent = if ts.len() >= 2 {
        fit_line(&ts, &ls).0
    } else {
        nan
    };
    Ok(EnvelopeMetrics {
        t_half: nan,
        t_double: nan,
        exponent,
        frequency: nan,
        damping_ratio: nan,
        initial_amplitude: fit.first().map_or(nan, |p| p.1),
        initial_time: fit.first().map_or(nan, |p| p.0),
        peaks: 0,
    })
}
