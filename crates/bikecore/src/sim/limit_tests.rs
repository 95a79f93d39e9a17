//! Tests of the limits of a simulation (issue 15): the memory of its samples is checked
//! before anything is allocated, a response that grows past [`MAX_STATE`] stops with an
//! error naming the time, and speeds beyond [`crate::checks::MAX_SPEED`] are refused.

use super::*;
use crate::params::Bicycle;

fn whipple() -> SimModel {
    SimModel::whipple(&Bicycle::benchmark()).unwrap()
}

fn setup(t_end: f64, dt: f64, v: f64) -> SimSetup {
    SimSetup::new(
        t_end,
        dt,
        Input::SteerTorque,
        Signal::Impulse {
            magnitude: 1.0,
            time: 0.0,
        },
        Speed::Constant(v),
    )
}

fn message(r: Result<Response>) -> String {
    r.map(|_| ()).unwrap_err().to_string()
}

#[test]
fn samples_beyond_the_memory_limit_are_refused_with_the_size() {
    // 1e8 samples of (t, 4 states, 4 loads, input, speed): 8.8e9 bytes = 8.2 GiB
    let e = message(simulate(&whipple(), &setup(99999.0, 0.001, 13.0)));
    assert!(e.starts_with("dt_out = 0.001: would need 8.2 GiB"), "{e}");
    assert!(e.contains("at most 1 GiB"), "{e}");
    // 1e7 samples x 11 values x 8 bytes = 839 MiB fits
    let n: f64 = 1e7;
    assert!(n * 8.0 * 11.0 <= crate::checks::MAX_ALLOCATION_BYTES);
}

#[test]
fn an_unstable_response_stops_where_it_leaves_the_linear_range() {
    // the benchmark weave is unstable at 2 m/s: the states grow as e^(sigma t) and pass
    // 1e100 well before they would overflow
    let e = message(simulate(&whipple(), &setup(5000.0, 0.01, 2.0)));
    assert!(
        e.starts_with("t_end = 5000: the response leaves the linear range at t = "),
        "{e}"
    );
    let t: f64 = e
        .split("at t = ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    // a shorter run up to just before that time is finite throughout
    let r = simulate(&whipple(), &setup(t - 1.0, 0.01, 2.0)).unwrap();
    assert!(r.x.iter().all(|x| x.is_finite() && x.abs() <= MAX_STATE));
    assert!(r.x.iter().fold(0.0_f64, |m, x| m.max(x.abs())) > 1e90);
    // the adaptive path stops too
    let mut s = setup(5000.0, 0.01, 2.0);
    s.method = Method::Adaptive;
    let e = message(simulate(&whipple(), &s));
    assert!(e.contains("leaves the linear range"), "{e}");
}

#[test]
fn huge_speeds_and_inputs_are_refused() {
    let e = message(simulate(&whipple(), &setup(1.0, 0.01, 1e300)));
    assert_eq!(e, "speed = 1e300: must satisfy |v| <= 1e6 m/s");
    let mut s = setup(1.0, 0.01, 5.0);
    s.signal = Signal::Impulse {
        magnitude: 1e300,
        time: 0.0,
    };
    let e = message(simulate(&whipple(), &s));
    assert!(e.starts_with("x0 = "), "{e}");
}
