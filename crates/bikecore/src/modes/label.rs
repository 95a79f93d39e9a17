//! Modes from tracked curves: conjugate pairs taken at the label speeds, the
//! eigenvector composition of each group, the label rules, and the canonical order of
//! modes and curves (see the [module documentation](super)).

use super::assign::conj_index;
use super::march::Track;
use super::solver::Solver;
use super::Label;
use num_complex::Complex64 as C;

/// One mode: a group of curves (a conjugate pair with the real roots it is born from,
/// or a single real curve) and its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The label.
    pub label: Label,
    /// Unique name: the label's name, with `_2`, `_3`, ... for repeated labels.
    pub name: String,
    /// Curve indices (columns of the tracked values).
    pub curves: Vec<usize>,
    /// Mean coordinate fractions over the label speeds (for an oscillatory mode, over
    /// those where it is oscillatory): roll, steer, twist (as fractions
    /// of these three), the tyre states' share of roll + steer + twist + tyre, then the
    /// lateral (`v_y`, `r` over `max(|lambda|, 1)`) and other states' shares of the whole
    /// vector.
    pub composition: [f64; 6],
    /// Fraction of label speeds at which the mode is oscillatory.
    pub oscillatory: f64,
    /// Mean frequency `|Im lambda| / (2 pi)` over the label speeds where the mode is
    /// oscillatory \[Hz\] (0 for a mode real at every label speed).
    pub frequency: f64,
}

/// Coordinate group of a state name and whether it is a speed (whose displacement is
/// `x / max(|lambda|, 1 1/s)`): 0 roll, 1 steer, 2 twist, 3 tyre, 4 lateral (`v_y`, yaw
/// rate `r`), 5 any other state (e.g. an ignorable yaw angle, the rider's lean
/// `phi_rider`); None for the velocity states of roll, steer, twist and rider lean (they
/// are `lambda` times the angles).
fn coordinate_group(name: &str) -> Option<(usize, bool)> {
    match name {
        "phi" => Some((0, false)),
        "delta" => Some((1, false)),
        "beta" => Some((2, false)),
        "v_y" | "r" => Some((4, true)),
        "phidot" | "deltadot" | "betadot" | "phi_riderdot" => None,
        _ if name.starts_with("alpha") || name.starts_with("gamma") => Some((3, false)),
        _ => Some((5, false)),
    }
}

/// The modes as groups of curves: the conjugate pairs formed at the label speeds (the
/// `label_nodes` of the skeleton), and every other curve alone. A curve paired with
/// different partners at different label speeds (on the Electra-Glide the divergent
/// capsize root is paired with a weave root at 2.5 m/s, below the weave's own coalescence
/// at 6.1 m/s) belongs to the pair seen at the most label speeds; ties go to the pair seen
/// at the highest label speed, then to the lower curve indices. Pairs formed only between
/// label speeds (tyre and castering roots near v = 0) do not join curves: whether a
/// skeleton node falls inside such an interval depends on the caller's grid and range,
/// the label speeds do not. Each group has one or two curves, in increasing order; the
/// groups are ordered by their first curve.
fn pair_curves_at_label_speeds(t: &Track, label_nodes: &[usize], n: usize) -> Vec<Vec<usize>> {
    // (i, j) -> (label speeds where paired, highest such node)
    let mut seen: Vec<((usize, usize), usize, usize)> = vec![];
    for &k in label_nodes {
        let vals = &t.values[k];
        for i in 0..n {
            if vals[i].im > 0.0 {
                if let Some(j) = conj_index(vals, i) {
                    let key = (i.min(j), i.max(j));
                    match seen.iter_mut().find(|e| e.0 == key) {
                        Some(e) => {
                            e.1 += 1;
                            e.2 = e.2.max(k);
                        }
                        None => seen.push((key, 1, k)),
                    }
                }
            }
        }
    }
    seen.sort_by(|a, b| b.1.cmp(&a.1).then(b.2.cmp(&a.2)).then(a.0.cmp(&b.0)));
    let mut group_of: Vec<Option<usize>> = vec![None; n];
    let mut groups: Vec<Vec<usize>> = vec![];
    for ((i, j), _, _) in seen {
        if group_of[i].is_none() && group_of[j].is_none() {
            group_of[i] = Some(groups.len());
            group_of[j] = Some(groups.len());
            groups.push(vec![i, j]);
        }
    }
    for i in 0..n {
        if group_of[i].is_none() {
            groups.push(vec![i]);
        }
    }
    groups.sort_by_key(|g| g[0]);
    groups
}

/// Group the curves of `track` into modes by their conjugate partners at the label
/// speeds (see [`pair_curves_at_label_speeds`]) and label the groups; puts the curves
/// (the columns of `track` and `frozen`) in the canonical order. Returns the modes, in
/// their fixed order, and the mode of each curve.
pub(super) fn label_modes(
    solver: &mut Solver<'_>,
    track: &mut Track,
    frozen: &mut [bool],
    label_speeds: &[f64],
) -> (Vec<Mode>, Vec<usize>) {
    let n = solver.ss.n;
    let label_nodes: Vec<usize> = label_speeds
        .iter()
        .filter_map(|v| track.speeds.iter().position(|s| s == v))
        .collect();
    let mut groups = pair_curves_at_label_speeds(track, &label_nodes, n);
    let ng = groups.len();
    let cg: Vec<Option<(usize, bool)>> = solver
        .ss
        .state_names
        .iter()
        .map(|s| coordinate_group(s))
        .collect();
    // Composition and frequency accumulated twice: over every label speed, and over
    // the label speeds where the mode is oscillatory (an oscillatory mode is judged
    // by its oscillation, not by the real roots it is born from or dies into).
    let mut comp_all = vec![[0.0; 6]; ng];
    let mut comp_osc = vec![[0.0; 6]; ng];
    let mut osc = vec![0.0; ng];
    let mut freq = vec![0.0; ng];
    let mut mean_re = vec![0.0; ng];
    // the share of the rider's lean in the eigenvector (models with the hinge only)
    let rider = solver.ss.state_names.iter().position(|s| *s == "phi_rider");
    let mut rider_share = vec![0.0; ng];
    let mut mech_share = vec![0.0; ng];
    let mut count = 0.0;
    for &v in label_speeds {
        let Some(k) = track.speeds.iter().position(|&s| s == v) else {
            continue;
        };
        count += 1.0;
        let vals = track.values[k].clone();
        for (g, curves) in groups.iter().enumerate() {
            let rep = representative(&vals, curves);
            let lam = vals[rep];
            let x = solver.eigenvectors(v, &[lam]).remove(0);
            let mut w = [0.0; 6];
            let inv_l2 = 1.0 / lam.norm_sqr().max(1.0);
            for (s, xs) in x.iter().enumerate() {
                match cg[s] {
                    Some((c, false)) => w[c] += xs.norm_sqr(),
                    Some((c, true)) => w[c] += xs.norm_sqr() * inv_l2,
                    None => {}
                }
            }
            let tot: f64 = w.iter().sum();
            if let (Some(r), true) = (rider, tot > 0.0) {
                rider_share[g] += x[r].norm_sqr() / tot;
                mech_share[g] += w[..3].iter().sum::<f64>() / tot;
            }
            let mech: f64 = w[..3].iter().sum();
            let core = mech + w[3];
            let mut c6 = [0.0; 6];
            if mech > 0.0 {
                for c in 0..3 {
                    c6[c] = w[c] / mech;
                }
            }
            if core > 0.0 {
                c6[3] = w[3] / core;
            }
            if tot > 0.0 {
                c6[4] = w[4] / tot;
                c6[5] = w[5] / tot;
            }
            for c in 0..6 {
                comp_all[g][c] += c6[c];
            }
            if is_pair(&vals, curves) {
                osc[g] += 1.0;
                for c in 0..6 {
                    comp_osc[g][c] += c6[c];
                }
                freq[g] += lam.im.abs() / (2.0 * std::f64::consts::PI);
            }
            mean_re[g] += lam.re;
        }
    }
    let mut comp = vec![[0.0; 6]; ng];
    for g in 0..ng {
        if osc[g] > 0.0 {
            freq[g] /= osc[g];
        }
        if count > 0.0 {
            let (src, d) = if osc[g] >= 0.5 * count {
                (&comp_osc[g], osc[g])
            } else {
                (&comp_all[g], count)
            };
            for c in 0..6 {
                comp[g][c] = src[c] / d;
            }
            osc[g] /= count;
            mean_re[g] /= count;
            rider_share[g] /= count;
            mech_share[g] /= count;
        }
    }
    // Labels, in the order of the rules.
    let mut labels = vec![Label::Other; ng];
    let is_osc = |g: usize| osc[g] >= 0.5;
    // Modes without a share of roll, steer, twist or tyre states stay `other`.
    let core = |g: usize| {
        let share = 1.0 - comp[g][4] - comp[g][5];
        share >= 1e-3 && share >= comp[g][4]
    };
    for g in 0..ng {
        let share = 1.0 - comp[g][4] - comp[g][5];
        if core(g) && comp[g][3] > 0.9 && share * comp[g][3] > comp[g][4] {
            labels[g] = Label::Tyre;
        }
    }
    let free = |labels: &[Label], g: usize| labels[g] == Label::Other && core(g);
    let pick = |labels: &[Label], ok: &dyn Fn(usize) -> bool, key: &dyn Fn(usize) -> f64| {
        (0..ng)
            .filter(|&g| free(labels, g) && ok(g))
            .max_by(|&a, &b| key(a).total_cmp(&key(b)).then(b.cmp(&a)))
    };
    // Rider (a model with the rider's lean hinge): of the modes whose eigenvector weighs
    // more in the rider's lean than in roll, steer and twist together, the one where the
    // lean weighs most; before the weave and wobble, whose rules read only the shares of
    // roll, steer and twist (a soft hinge's lean mode has a large steer fraction of a
    // small steer motion).
    if rider.is_some() {
        let lean_led =
            (0..ng).filter(|&g| labels[g] == Label::Other && rider_share[g] > mech_share[g]);
        if let Some(g) =
            lean_led.max_by(|&a, &b| rider_share[a].total_cmp(&rider_share[b]).then(b.cmp(&a)))
        {
            labels[g] = Label::Rider;
        }
    }
    // Weave: the lowest-frequency oscillation with a real share of roll (a roll-steer
    // oscillation; a steer-only pair is wobble or castering-like, whatever its
    // frequency). Ties by roll fraction.
    let roll_steer = |g: usize| is_osc(g) && comp[g][0] >= 0.1;
    if let Some(g) = pick(&labels, &roll_steer, &|g| -freq[g] + 1e-9 * comp[g][0]) {
        labels[g] = Label::Weave;
    }
    if let Some(g) = pick(
        &labels,
        &|g| is_osc(g) && comp[g][1] + comp[g][2] > comp[g][0],
        &|g| comp[g][1] + 1e-3 * comp[g][2],
    ) {
        labels[g] = Label::Wobble;
    }
    let roll_led = |g: usize| comp[g][0] > comp[g][1] + comp[g][2];
    if let Some(g) = pick(&labels, &|g| !is_osc(g) && roll_led(g), &|g| comp[g][0]) {
        labels[g] = Label::Capsize;
    }
    for g in 0..ng {
        if free(&labels, g) && !is_osc(g) && comp[g][1] > comp[g][0] && mean_re[g] < 0.0 {
            labels[g] = Label::Castering;
        }
    }
    // Fixed order: by label, then by mean real part; unique names.
    let mut order: Vec<usize> = (0..ng).collect();
    order.sort_by(|&a, &b| {
        labels[a]
            .cmp(&labels[b])
            .then(mean_re[b].total_cmp(&mean_re[a]))
            .then(groups[a][0].cmp(&groups[b][0]))
    });
    // Canonical curve order: by mode, then by the value at the first label speed
    // (+Im first, then larger real part), so columns do not depend on the grid.
    let k0 = label_speeds
        .iter()
        .filter_map(|v| track.speeds.iter().position(|s| s == v))
        .min()
        .unwrap_or(0);
    let at = track.values[k0].clone();
    let mut new_of_old = vec![0; n];
    let mut next = 0;
    for &g in &order {
        let mut cs = groups[g].clone();
        cs.sort_by(|&x, &y| {
            (at[y].im, at[y].re)
                .partial_cmp(&(at[x].im, at[x].re))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(x.cmp(&y))
        });
        for c in cs {
            new_of_old[c] = next;
            next += 1;
        }
    }
    for vals in track.values.iter_mut() {
        let old = vals.clone();
        for i in 0..n {
            vals[new_of_old[i]] = old[i];
        }
    }
    let old_frozen = frozen.to_vec();
    for i in 0..n {
        frozen[new_of_old[i]] = old_frozen[i];
    }
    for gr in groups.iter_mut() {
        for c in gr.iter_mut() {
            *c = new_of_old[*c];
        }
        gr.sort_unstable();
    }
    // Within a two-curve mode the first curve carries +Im (a pair) or the larger real
    // root (below coalescence): continuous through the coalescence, and independent of
    // which member the tracking happened to give which root.
    for gr in &groups {
        if let [c0, c1] = gr[..] {
            for vals in track.values.iter_mut() {
                order_pair(vals, c0, c1);
            }
        }
    }
    let mut curve_mode = vec![0; n];
    let mut modes = Vec::with_capacity(order.len());
    for (m, &g) in order.iter().enumerate() {
        let same = order[..m]
            .iter()
            .filter(|&&h| labels[h] == labels[g])
            .count();
        let name = if same == 0 {
            labels[g].name().to_string()
        } else {
            format!("{}_{}", labels[g].name(), same + 1)
        };
        for &c in &groups[g] {
            curve_mode[c] = m;
        }
        modes.push(Mode {
            label: labels[g],
            name,
            curves: groups[g].clone(),
            composition: comp[g],
            oscillatory: osc[g],
            frequency: freq[g],
        });
    }
    (modes, curve_mode)
}

/// Whether `curves` are two curves whose values are conjugates of each other.
pub(super) fn is_pair(vals: &[C], curves: &[usize]) -> bool {
    match curves {
        [c0, c1] => vals[*c0].im != 0.0 && conj_index(vals, *c0) == Some(*c1),
        _ => false,
    }
}

/// Put the representative value of curves `c0`, `c1` (see [`representative`]) into `c0`.
pub(super) fn order_pair(vals: &mut [C], c0: usize, c1: usize) {
    if representative(vals, &[c0, c1]) == c1 {
        vals.swap(c0, c1);
    }
}

/// Curve of `curves` representing the mode: the `+Im` member if the curves are a
/// conjugate pair, else the one with the largest real part (then the larger `|Im|`, then
/// the first): a choice that does not depend on which member of a pair formed with
/// another mode a curve happens to carry.
pub(super) fn representative(vals: &[C], curves: &[usize]) -> usize {
    if is_pair(vals, curves) {
        return if vals[curves[0]].im > 0.0 {
            curves[0]
        } else {
            curves[1]
        };
    }
    *curves
        .iter()
        .max_by(|&&a, &&b| {
            vals[a]
                .re
                .total_cmp(&vals[b].re)
                .then(vals[a].im.abs().total_cmp(&vals[b].im.abs()))
                .then(b.cmp(&a))
        })
        .expect("a mode has at least one curve")
}
