//! Modes and indexes of the extended model (tyres + twist compliance), benchmark bicycle
//! with the nominal tyre and compliance values.

mod support;

mod with_extended {
    use super::support::{factor_levels, factorial_run, reference_bicycle};
    use bikecore::critical::Crossing;
    use bikecore::extended::Extended;
    use bikecore::indexes::{indexes, IndexOptions};
    use bikecore::model::StateSpace;
    use bikecore::modes::{sweep, Label, ModeOptions};
    use bikecore::{Bicycle, Compliance, Tyre};

    fn model(compliance: Option<&Compliance>) -> StateSpace {
        let t = Tyre::nominal();
        let e = Extended::new(&Bicycle::benchmark(), &t, &t, compliance, 0.0).unwrap();
        let (a0, a1, a2) = e.polynomial();
        let n = e.n_states();
        StateSpace::new(
            e.state_names().to_vec(),
            vec!["Tphi", "Tdelta"],
            [a0.to_vec(), a1.to_vec(), a2.to_vec()],
            vec![0.0; 2 * n],
        )
        .unwrap()
    }

    #[test]
    fn wobble_is_wobble_at_every_speed_and_weave_coalesces() {
        let ss = model(Some(&Compliance::nominal()));
        let speeds: Vec<f64> = (0..=250).map(|k| 0.1 * k as f64).collect();
        let s = sweep(&ss, &speeds, &ModeOptions::default()).unwrap();
        let names: Vec<&str> = s.modes.iter().map(|m| m.name.as_str()).collect();
        eprintln!("extended modes: {names:?}");
        for m in &s.modes {
            eprintln!(
                "  {} {:?} osc {} f {:.2} Hz",
                m.name, m.composition, m.oscillatory, m.frequency
            );
        }
        let wob = s
            .modes
            .iter()
            .find(|m| m.label == Label::Wobble)
            .expect("a wobble mode");
        let weave = s
            .modes
            .iter()
            .find(|m| m.label == Label::Weave)
            .expect("a weave mode");
        assert!(
            s.modes.iter().any(|m| m.label == Label::Capsize),
            "{names:?}"
        );
        for (k, e) in s.eigenvalues.iter().enumerate() {
            if speeds[k] > 0.5 {
                let w = e[wob.curves[0]];
                assert!(w.im != 0.0, "wobble real at {} m/s", speeds[k]);
                // Above the weave's frequency wherever both oscillate.
                let f = e[weave.curves[0]];
                if f.im != 0.0 {
                    assert!(w.im.abs() > f.im.abs(), "v = {}", speeds[k]);
                }
            }
        }
        assert!(
            s.critical
                .iter()
                .any(|c| c.label == Label::Weave && c.crossing == Crossing::RealToComplex),
            "{:?}",
            s.critical
        );
        for c in &s.critical {
            eprintln!("  {} {:.10} {:?}", c.name, c.speed, c.crossing);
        }
    }

    #[test]
    fn extended_indexes_within_tolerance_and_budget() {
        for comp in [Some(Compliance::nominal()), None] {
            let ss = model(comp.as_ref());
            let t = std::time::Instant::now();
            let ix = indexes(&ss, &IndexOptions::default()).unwrap();
            let dt = t.elapsed();
            eprintln!(
                "extended ({} states): weave {:?} capsize {:?} wobble {:?} self {} range {} {:?} tol {:e} solves {} in {:?}",
                ss.n, ix.weave_area, ix.capsize_area, ix.wobble_area, ix.self_stability_area,
                ix.self_stability_range, ix.self_stable_intervals, ix.tolerance, ix.solves, dt
            );
            assert!(ix.tolerance <= 1e-8);
            assert!(ix.weave_area.is_some());
        }
    }

    /// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 1.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// The weave, capsize, wobble and self-stability integrands at `speeds` from one
    /// tracked sweep with every speed a skeleton node (no interpolated assignment), and
    /// the least-damped mode at each speed.
    fn integrands(ss: &StateSpace, speeds: &[f64]) -> Vec<([f64; 4], usize)> {
        let s = sweep(ss, speeds, &ModeOptions::default()).unwrap();
        let m = |l: Label| s.modes.iter().position(|m| m.label == l);
        let interest = [m(Label::Weave), m(Label::Capsize), m(Label::Wobble)];
        s.eigenvalues
            .iter()
            .map(|e| {
                let mut out = [0.0; 4];
                let (mut gmax, mut arg) = (f64::NEG_INFINITY, 0);
                for (k, mi) in interest.iter().enumerate() {
                    if let Some(mi) = mi {
                        let g = s.modes[*mi]
                            .curves
                            .iter()
                            .map(|&c| e[c].re)
                            .fold(f64::NEG_INFINITY, f64::max);
                        out[k] = (-g).max(0.0);
                        if g > gmax {
                            (gmax, arg) = (g, k);
                        }
                    }
                }
                out[3] = (-gmax).max(0.0);
                (out, arg)
            })
            .collect()
    }

    /// An independent reference for the areas of `ss` and its indexes: composite
    /// 10-point Gauss-Legendre on panels of 0.001 m/s below 1 m/s and 0.01 m/s above
    /// (about 34,000 speeds, all of them nodes of one tracked sweep), with breakpoints at
    /// the indexes' critical speeds and at the least-damped switches, located by
    /// bisection on three-speed sweeps (independent of the root finders of `indexes`).
    pub(super) fn fine_rule(ss: &StateSpace) -> ([f64; 4], [f64; 4]) {
        fine_rule_with(ss, &[])
    }

    /// [`fine_rule`] with the `extra` breakpoints too.
    pub(super) fn fine_rule_with(ss: &StateSpace, extra: &[f64]) -> ([f64; 4], [f64; 4]) {
        let ix = indexes(ss, &IndexOptions::default()).unwrap();
        let mut bps: Vec<f64> = vec![0.0, 25.0];
        bps.extend_from_slice(extra);
        bps.extend(ix.critical.iter().map(|e| e.speed));
        // Least-damped switches: scan a 0.05 m/s grid, then bisect.
        let scan: Vec<f64> = (0..=500).map(|k| 0.05 * k as f64).collect();
        let lead = integrands(ss, &scan);
        for k in 0..500 {
            let (a0, a1) = (lead[k].1, lead[k + 1].1);
            if a0 != a1 && lead[k].0[3] > 0.0 && lead[k + 1].0[3] > 0.0 {
                let (mut x0, mut x1) = (scan[k], scan[k + 1]);
                while x1 - x0 > 1e-13 {
                    let xm = 0.5 * (x0 + x1);
                    if integrands(ss, &[0.0, xm, 25.0])[1].1 == a0 {
                        x0 = xm;
                    } else {
                        x1 = xm;
                    }
                }
                bps.push(0.5 * (x0 + x1));
            }
        }
        bps.sort_by(f64::total_cmp);
        bps.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let gl = gauss_legendre(10);
        let (mut nodes, mut weights) = (vec![], vec![]);
        for w in bps.windows(2) {
            let (a, b) = (w[0], w[1]);
            let h = if b <= 1.0 { 0.001 } else { 0.01 };
            let np = ((b - a) / h).ceil().max(1.0) as usize;
            for p in 0..np {
                let pa = a + (b - a) * p as f64 / np as f64;
                let pb = a + (b - a) * (p + 1) as f64 / np as f64;
                for &(x, wt) in &gl {
                    nodes.push(0.5 * (pa + pb) + 0.5 * (pb - pa) * x);
                    weights.push(0.5 * (pb - pa) * wt);
                }
            }
        }
        let vals = integrands(ss, &nodes);
        let mut reference = [0.0; 4];
        for (v, w) in vals.iter().zip(&weights) {
            for (r, x) in reference.iter_mut().zip(v.0) {
                *r += w * x;
            }
        }
        let got = [
            ix.weave_area.unwrap(),
            ix.capsize_area.unwrap(),
            ix.wobble_area.unwrap(),
            ix.self_stability_area,
        ];
        eprintln!(
            "fine rule {reference:?}\nindexes   {got:?} ({} solves)",
            ix.solves
        );
        (got, reference)
    }

    fn assert_areas(areas: &[usize]) {
        for comp in [Some(Compliance::nominal()), None] {
            let (got, reference) = fine_rule(&model(comp.as_ref()));
            for &k in areas {
                assert_area_close(&got, &reference, k);
            }
        }
    }

    /// Area `k` within 1e-8 (relative) of the fine composite rule's.
    pub(super) fn assert_area_close(got: &[f64], reference: &[f64], k: usize) {
        assert!(
            (got[k] - reference[k]).abs() <= 1e-8 * reference[k].abs(),
            "area {k}: {} vs fine rule {} (rel {:.2e})",
            got[k],
            reference[k],
            (got[k] - reference[k]).abs() / reference[k].abs()
        );
    }

    /// Weave, wobble and self-stability areas of the nominal benchmark runs (compliant
    /// and rigid front) agree with the fine composite rule to the stated 1e-8.
    #[test]
    fn extended_areas_match_a_fine_composite_rule() {
        assert_areas(&[0, 2, 3]);
    }

    /// The capsize area too (the skeleton keeps the two real roots in order through the
    /// avoided crossing near 0.022 m/s, where a tyre relaxation root passes the
    /// mechanical root at about -3 1/s, closest approach about 0.3 1/s).
    #[test]
    fn extended_capsize_area_matches_a_fine_composite_rule() {
        assert_areas(&[1]);
    }

    /// Factorial run 440, whose capsize area midpoint bisection of the GK15 panels got
    /// 2.2e-7 off (62.49244458 instead of 62.49245825) with an error estimate below
    /// 1e-8: every area within 1e-8 of the fine composite rule.
    #[test]
    fn factorial_run_440_areas_match_a_fine_composite_rule() {
        let (got, reference) =
            fine_rule(&factorial_run(&Bicycle::benchmark(), &factor_levels(), 440));
        for k in 0..4 {
            assert_area_close(&got, &reference, k);
        }
    }

    /// pista_rider's factorial run 254: near 23.1 m/s its capsize root passes the weave
    /// pair (at 23.0 m/s the root at -13.11 1/s, the pair at -9.72 +- 2.52i; at 23.2 m/s
    /// the root at -8.70, the pair at -12.44 +- 2.36i), a near-collision of a real root
    /// with a complex one whose branch point lies about 0.005 m/s off the real axis. The
    /// quadrature warps about it (a central piece of about 0.04 m/s, `v* +- w sinh 2`),
    /// and every area agrees with the fine composite rule to 1e-8.
    #[test]
    fn a_real_root_passing_a_pair_is_warped() {
        let ss = factorial_run(&reference_bicycle("pista_rider"), &factor_levels(), 254);
        let ix = indexes(&ss, &IndexOptions::default()).unwrap();
        assert!(
            ix.piece_solves
                .iter()
                .any(|p| p.0 > 23.0 && p.1 < 23.2 && p.1 - p.0 < 0.1),
            "{:?}",
            ix.piece_solves
        );
        let (got, reference) = fine_rule(&ss);
        for k in 0..4 {
            assert_area_close(&got, &reference, k);
        }
    }

    /// The weave's coalescence of the compliant benchmark (about 0.81 m/s) lies where the
    /// weave is unstable: it is a critical speed of the results but no breakpoint, since
    /// every integrand that involves the weave is zero on both sides (the areas against
    /// the fine composite rule: `extended_areas_match_a_fine_composite_rule`). No piece
    /// ends there: the pieces above the low-speed avoided crossing's central panels run on
    /// to the weave's change of stability, cut only where the crossing's outer warped
    /// panel turns plain (a third of the way from the crossing to that speed).
    #[test]
    fn an_unstable_coalescence_is_no_breakpoint() {
        let ix = indexes(
            &model(Some(&Compliance::nominal())),
            &IndexOptions::default(),
        )
        .unwrap();
        let split = ix
            .critical
            .iter()
            .find(|e| e.label == Label::Weave && e.crossing == Crossing::RealToComplex)
            .expect("the weave's coalescence");
        let stable = ix
            .critical
            .iter()
            .find(|e| e.label == Label::Weave && e.crossing == Crossing::Stabilises)
            .expect("the weave's change of stability");
        assert!(
            (split.speed - 0.812).abs() < 1e-3 && split.eigenvalue.re > 0.0,
            "{split:?}"
        );
        let k = ix
            .piece_solves
            .iter()
            .position(|p| p.0 < split.speed && p.1 > split.speed)
            .unwrap_or_else(|| panic!("a piece ends at the coalescence: {:?}", ix.piece_solves));
        let pieces = &ix.piece_solves;
        assert!(
            (pieces[k].1 - stable.speed).abs() < 1e-12
                || (pieces[k + 1].1 == stable.speed && pieces[k].1 > split.speed + 1.0),
            "{pieces:?}"
        );
    }
}

/// Breakpoints that lie between two neighbouring skeleton nodes with another one of the
/// same kind (so both nodes look alike), found on the first quadrature panels.
mod missed_breakpoints {
    use super::support::{factor_levels, factorial_run, reference_bicycle};
    use bikecore::critical::Crossing;
    use bikecore::indexes::{indexes, IndexOptions};
    use bikecore::model::StateSpace;
    use bikecore::modes::{sweep, Label, ModeEvent, ModeOptions};
    use bikecore::Bicycle;

    /// Pista_rider factorial run 58 (below).
    fn run_58() -> StateSpace {
        factorial_run(&reference_bicycle("pista_rider"), &factor_levels(), 58)
    }

    /// The wobble's events among `events`, in order: two, the first destabilising and the
    /// second stabilising (asserted).
    fn wobble_pair(events: &[ModeEvent]) -> Vec<&ModeEvent> {
        let w: Vec<&ModeEvent> = events.iter().filter(|e| e.label == Label::Wobble).collect();
        assert_eq!(w.len(), 2, "{events:?}");
        assert_eq!(w[0].crossing, Crossing::Destabilises);
        assert_eq!(w[1].crossing, Crossing::Stabilises);
        w
    }

    /// Pista_rider factorial run 58: the wobble destabilises near 8.85 m/s and
    /// stabilises near 9.92 m/s, both inside the skeleton interval [8.75, 10] m/s where
    /// it is stable at both ends. Both are critical speeds of the indexes, each a zero of
    /// the wobble's real part in an independent sweep (every speed a node), with the
    /// wobble unstable between them.
    #[test]
    fn a_pair_of_wobble_critical_speeds_in_one_skeleton_interval() {
        let ss = run_58();
        let ix = indexes(&ss, &IndexOptions::default()).unwrap();
        let wobble = wobble_pair(&ix.critical);
        let (v0, v1) = (wobble[0].speed, wobble[1].speed);
        assert!(8.75 < v0 && v0 < v1 && v1 < 10.0, "{v0} {v1}");
        assert_eq!(ix.wobble_unstable, Some(true));
        let speeds = [8.75, v0, 0.5 * (v0 + v1), v1, 10.0];
        let s = sweep(&ss, &speeds, &ModeOptions::default()).unwrap();
        let m = s
            .modes
            .iter()
            .position(|m| m.label == Label::Wobble)
            .unwrap();
        let g: Vec<f64> = s
            .eigenvalues
            .iter()
            .map(|e| {
                s.modes[m]
                    .curves
                    .iter()
                    .map(|&c| e[c].re)
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        eprintln!("wobble g at {speeds:?}: {g:?}");
        assert!(g[0] < -1e-3 && g[4] < -1e-3 && g[2] > 1e-3, "{g:?}");
        assert!(g[1].abs() < 1e-10 && g[3].abs() < 1e-10, "{g:?}");
    }

    /// The same run's sweep over 0-25 m/s at 0.1 m/s: its speeds show the wobble pair that
    /// the skeleton's nodes do not, and the sweep reports the same two critical speeds as
    /// the indexes (to Brent's tolerance); a sweep over speeds that miss the pair (8.5 and
    /// 10.5 m/s only around it) reports none.
    #[test]
    fn a_sweep_reports_the_pair_its_speeds_show() {
        let ss = run_58();
        let ix = indexes(&ss, &IndexOptions::default()).unwrap();
        let fine: Vec<f64> = (0..=250).map(|k| 0.1 * k as f64).collect();
        let s = sweep(&ss, &fine, &ModeOptions::default()).unwrap();
        for (e, w) in wobble_pair(&s.critical)
            .iter()
            .zip(wobble_pair(&ix.critical))
        {
            assert!(
                (e.speed - w.speed).abs() < 1e-10,
                "{} vs {}",
                e.speed,
                w.speed
            );
        }
        let coarse = sweep(&ss, &[0.0, 8.5, 10.5, 25.0], &ModeOptions::default()).unwrap();
        assert!(
            !coarse.critical.iter().any(|e| e.label == Label::Wobble),
            "{:?}",
            coarse.critical
        );
    }

    /// Benchmark factorial run 504: the least-damped mode of the self-stable range
    /// changes from weave to capsize near 15.05 m/s and back near 16.16 m/s, both between
    /// the skeleton nodes 15 and 16.25 m/s. With the two switches as breakpoints the run
    /// takes a few hundred solves (1,069 before, when the kinks were left to the
    /// subdivision), and its areas still agree with the fine composite rule (whose own
    /// switches come from a 0.05 m/s scan).
    #[test]
    fn a_pair_of_least_damped_switches_in_one_skeleton_interval() {
        let ss = factorial_run(&Bicycle::benchmark(), &factor_levels(), 504);
        let ix = indexes(&ss, &IndexOptions::default()).unwrap();
        let cuts: Vec<f64> = ix
            .piece_solves
            .iter()
            .map(|p| p.0)
            .filter(|&v| v > 15.0 && v < 16.25)
            .collect();
        assert_eq!(cuts.len(), 2, "{:?}", ix.piece_solves);
        assert!(ix.solves < 500, "{} solves", ix.solves);
        let (got, reference) = super::with_extended::fine_rule(&ss);
        for k in 0..4 {
            super::with_extended::assert_area_close(&got, &reference, k);
        }
    }

    /// Pista_rider factorial run 366: above the weave's split into two real roots
    /// (23.65 m/s) the capsize root forms a pair with the weave's lower real root and
    /// splits again, all between the skeleton nodes 23.75 and 25 m/s. The coalescences
    /// are breakpoints (not critical speeds: the pair is not the capsize mode's own), and
    /// the run takes a few hundred solves (1,001 before). The fine composite rule agrees
    /// once it has the same cuts above 23.6 m/s (without them its 0.01 m/s panels across
    /// the square-root singularities leave the capsize area 1.9e-7 off); so does the
    /// rtol-1e-12 run of the code before (`solves_probe compare`).
    #[test]
    fn a_coalescence_with_another_mode_in_one_skeleton_interval() {
        let ss = factorial_run(&reference_bicycle("pista_rider"), &factor_levels(), 366);
        let ix = indexes(&ss, &IndexOptions::default()).unwrap();
        let cuts: Vec<f64> = ix
            .piece_solves
            .iter()
            .map(|p| p.0)
            .filter(|&v| v > 23.6)
            .collect();
        assert!(
            cuts.iter().filter(|&&v| v > 23.75 && v < 25.0).count() >= 2,
            "{cuts:?}"
        );
        assert!(
            !ix.critical.iter().any(|e| e.label == Label::Capsize),
            "{:?}",
            ix.critical
        );
        assert!(ix.solves < 600, "{} solves", ix.solves);
        let (got, reference) = super::with_extended::fine_rule_with(&ss, &cuts);
        for k in 1..4 {
            super::with_extended::assert_area_close(&got, &reference, k);
        }
        // The weave area ends at the weave's split (23.65 m/s), a square-root end that the
        // fine rule's plain 0.01 m/s panels resolve to about 1e-8 only (9.9e-9 here; the
        // rtol-1e-12 run agrees with the indexes to 5e-15).
        let rel = (got[0] - reference[0]).abs() / reference[0];
        assert!(
            rel < 3e-8,
            "weave area {} vs fine rule {} ({rel:.2e})",
            got[0],
            reference[0]
        );
    }
}

/// `Analysis::prefetch` (the batch kernel for the quadrature nodes) changes evaluations
/// at rounding level only, counts the same solves, and gives the same bits whatever
/// speeds are prefetched together.
mod prefetch {
    use bikecore::extended::Extended;
    use bikecore::modes::{Analysis, ModeOptions};
    use bikecore::{Bicycle, Compliance, Tyre};

    #[test]
    fn prefetch_is_rounding_level_and_split_independent() {
        let t = Tyre::nominal();
        let ss = Extended::new(
            &Bicycle::benchmark(),
            &t,
            &t,
            Some(&Compliance::nominal()),
            0.0,
        )
        .unwrap()
        .state_space();
        let opts = ModeOptions::default();
        let range = [0.0, 25.0];
        // 45 speeds inside skeleton intervals (none is a node).
        let speeds: Vec<f64> = (0..45).map(|k| 0.3 + 0.55 * k as f64 + 1e-3).collect();
        let run = |chunk: usize| {
            let mut a = Analysis::new(&ss, &range, &opts).unwrap();
            let s0 = a.solver.solves;
            let mut out = vec![];
            for c in speeds.chunks(chunk.max(1)) {
                if chunk > 0 {
                    a.prefetch(c);
                }
                for &v in c {
                    out.push(a.eval(v).unwrap());
                }
            }
            (out, a.solver.solves - s0)
        };
        let (plain, n_plain) = run(0);
        let (whole, n_whole) = run(45);
        let (split, n_split) = run(4);
        let (single, n_single) = run(1);
        assert_eq!(whole, split, "prefetched bits depend on the batch split");
        assert_eq!(whole, single, "prefetched bits depend on the batch split");
        assert_eq!(n_plain, n_single);
        assert_eq!(n_plain, n_whole);
        assert_eq!(n_plain, n_split);
        let mut worst = 0.0f64;
        for (p, w) in plain.iter().zip(&whole) {
            let scale = p.iter().fold(1.0f64, |s, z| s.max(z.norm()));
            for (x, y) in p.iter().zip(w) {
                worst = worst.max((x - y).norm() / scale);
                // Same curve, same pair structure.
                assert_eq!(x.im == 0.0, y.im == 0.0, "{x} vs {y}");
            }
        }
        assert!(worst < 1e-12, "prefetched values differ by {worst:e}");
        assert!(worst > 0.0, "the batch kernel was not used");
    }
}

/// The skeleton's march on benchmark factorial run 0.
mod march {
    use super::support::{factor_levels, factorial_run};
    use bikecore::modes::{march, Solver};
    use bikecore::Bicycle;

    /// A refused step's speed (or a speculated halving of the first step) that lies in the
    /// second half of a later step becomes that step's end (`Steps::solved_within`), so
    /// its solve is not wasted. On factorial run 0 the capsize root's avoided crossing near
    /// 0.017 m/s shifts the doubling steps after the first step's refusals; at least 6 of
    /// the 8 halvings `1.25 / 2^k` become nodes all the same (2 did before), and at most 2
    /// solves are spent on speeds that are not nodes.
    #[test]
    fn a_step_shortened_to_a_speed_solved_ahead_costs_no_solve() {
        let ss = factorial_run(&Bicycle::benchmark(), &factor_levels(), 0);
        let forced: Vec<f64> = (0..=20).map(|k| 1.25 * k as f64).collect();
        let mut solver = Solver::new(&ss);
        let track = march(&mut solver, &forced, 1.25).unwrap();
        assert_eq!(track.speeds[1], 1.25 / 256.0);
        let used = (1..=8)
            .filter(|&k| track.speeds.contains(&(1.25 * 0.5f64.powi(k))))
            .count();
        assert!(
            used >= 6,
            "{used}: {:?}",
            &track.speeds[..track.speeds.len().min(28)]
        );
        let wasted = solver.solves - track.speeds.len();
        assert!(
            wasted <= 2,
            "{} solves for {} nodes",
            solver.solves,
            track.speeds.len()
        );
    }
}
