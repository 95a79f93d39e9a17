#!/usr/bin/env python3
"""Aerodynamic loads of the extended model, linearized like gravity; writes Rust.

Run by ``python3 tools/derive_extended.py`` (it calls :func:`main` with its own module,
whose kinematics this uses), which also writes ``crates/bikecore/src/aero_generated.rs``.

Loads (they do NOT vanish in the reference motion; every symbol is a parameter of
``crates/bikecore/src/extended/aero.rs``, ``k = 0.5 rho Cd A`` [kg/m]):
  body drag        F_a = -k_a |V_a| V_a at the point A of the rear frame B with nominal
                   benchmark coordinates (x_a, 0, z_a); V_a = velocity of A relative to
                   still air (the ground frame);
  windshield drag  F_w = -k_w |V_w| V_w at the point W fixed in the front frame H, with
                   nominal coordinates (x_w, 0, z_w) upright (it turns with the fork);
  lift             -k_l v^2 Y.z (up, along the ground normal) at A;
  pitching moment  c_m v^2 B.y on B (positive nose up) [c_m in kg m];
  drive thrust     T Y.x on the rear wheel's material point at the contact, T = T0 + T1
                   with T0 = (k_a + k_w) v^2 (balancing the drag in the reference motion),
                   produced by a drive torque rR T0 between B and R (-rR T0 B.y on R, +rR
                   T0 B.y on B; a rear-wheel drive).
The forward speed u_x = v stays prescribed (the thrust's first-order part T1 is whatever
holds it). |V| V is expanded about V0 = v Y.x for v > 0: to first order
F = -k v^2 Y.x - k v (V1 + (Y.x . V1) Y.x).

Generalized forces (Kane's method, the speeds u of derive_extended.py): each load's
F . (partial velocity) + M . (partial angular velocity), taken to first order exactly as
gravity's (the partial velocities to first order in the configuration, including the
first-order part that the pitch constraint gives them through thetadot, and the loads
to first order in their direction and magnitude). Results, all computed here:
  - the thrust does no work on the lateral speeds: its partial velocities e_head . dv(P0m)
    /du vanish identically (the material contact point does not slide along the heading:
    omega_R is defined by that), so T0 and T1 drop out (asserted below);
  - the drive torque does: the rear frame's pitch rate thetadot (second order, with
    first-order partials) rotates B relative to R, so rR T0 dthetadot/du enters the
    stiffness (with the drag at the height of A above the rear axle this gives the pitch
    moment of the drag/thrust couple about the ground contact, (k_a h_a + k_w h_w) v^2,
    h = -z);
  - the zeroth-order loads with the first-order partial velocities give a v^2 stiffness
    K2a (the lean-to-yaw moment of the drag/thrust couple k v^2 h phi on the yaw rate, the
    windshield's moment about the steer axis as the fork turns, the moments through the
    pitch constraint); the first-order drag with the zeroth-order partial velocities gives
    a damping v C1a (side forces and moments of the lateral velocities of A and W).
So the aero parts keep the form of the mechanics,
  M du/dt + v (C1 + C1a) u + (g K0 + v^2 (K2 + K2a)) q = B f,
with C1a linear in k_a, k_w and K2a linear in k_a, k_w, k_l, c_m (asserted). They are
generated as separate matrices ``c1`` and ``k2`` (``aero_generated.rs``), added in Rust
only when aerodynamics is given: without it nothing changes.

Cross-checks (run with derive_extended.py --check): K2a on the roll, steer and twist rows
equals the Hessian of the aerodynamic "potential" k_a x_A + k_w x_W - rR (k_a + k_w)
theta + k_l z_A - c_m theta (per v^2; the zeroth-order loads are constant in the yaw
frame) on the constraint manifold theta(q); the yaw row equals -(k_a dy_A/dq + k_w
dy_W/dq + c_m d(B.y . Y.z)/dq) (the moment of the drag about the vertical through P0, y the
lateral position, and the vertical component of the tilted pitching moment);
C1a equals k_a J_A^T J_A + k_w J_W^T J_W with J the zeroth-order lateral partial
velocities of A and W; the windshield's steer stiffness upright without the pitch
constraint is -k_w v^2 d cos(lam), d the distance of W ahead of the steer axis.
"""

from __future__ import annotations

import hashlib
import pathlib
import subprocess

import sympy as sm
import sympy.physics.mechanics as me

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "bikecore" / "src" / "aero_generated.rs"
AERO_NAMES = "k_a x_a z_a k_w x_w z_w k_l c_m".split()
A = {n: sm.Symbol(n, real=True) for n in AERO_NAMES}
k_a, x_a, z_a, k_w, x_w, z_w, k_l, c_m = (A[n] for n in AERO_NAMES)
T1 = sm.Symbol("T_1", real=True)


def points(d):
    """Positions (from P0) and velocities (dependent speeds eliminated) of A and W."""
    pA = d.pRo + x_a * d.B.x + (z_a + d.rR) * d.B.z
    pW = d.pS + d.fixed(d.H, x_w - d.w - d.c, z_w)
    vA = d.dep(d.vRo + d.wB.cross(pA - d.pRo))
    vW = d.dep(d.vS + d.wH.cross(pW - d.pS))
    return pA, pW, vA, vW


def drag(d, k, vel):
    """-k |V| V in Y components, for v > 0."""
    V = d.mat(vel, d.Y)
    return -k * sm.sqrt(V.dot(V)) * V


def derive(d):
    """(C1a, K2a) of the aero loads: 5 x 5 and 5 x 3, per v and per v^2."""
    v, Y = d.v, d.Y
    pA, pW, vA, vW = points(d)
    VA, VW = d.partials(vA), d.partials(vW)
    Vr = d.partials(d.vP0m)
    WB, WR = d.partials(d.wB_), d.partials(d.wRw_)
    FA, FW = drag(d, k_a, vA), drag(d, k_w, vW)
    lift = sm.Matrix([0, 0, -k_l * v**2])
    pitch = c_m * v**2 * d.mat(d.B.y, Y)
    T0 = (k_a + k_w) * v**2
    tau = d.rR * T0
    by = d.mat(d.B.y, Y)
    thrust = sm.Matrix([T0 + T1, 0, 0])  # along Y.x = e_head of the rear wheel
    Fa = sm.zeros(5, 1)
    for i in range(5):
        work_thrust = thrust.dot(Vr[i])
        assert sm.simplify(d.order0(work_thrust)) == 0
        assert sm.simplify(d.order1(work_thrust)) == 0, "the thrust works on the lateral speeds"
        gen = (FA.dot(VA[i]) + FW.dot(VW[i]) + lift.dot(VA[i]) + pitch.dot(WB[i])
               + tau * by.dot(WB[i] - WR[i]))
        assert sm.simplify(d.order0(gen).xreplace({sm.Abs(v): v})) == 0
        Fa[i] = sm.expand(d.order1(gen).xreplace({sm.Abs(v): v}))
    d.log("aero loads done")
    E = -Fa
    Cu, Kq = E.jacobian(d.U), E.jacobian(d.Q)
    rest = E - Cu * sm.Matrix(d.U) - Kq * sm.Matrix(d.Q)
    assert rest.applyfunc(sm.expand) == sm.zeros(5, 1), "aero loads not linear in u, q"
    assert E.jacobian(d.UD) == sm.zeros(5, 5) and E.jacobian(list(d.LOADS)) == sm.zeros(5, 8)
    C1a = Cu.applyfunc(lambda e: sm.expand(e / v))
    K2a = Kq.applyfunc(lambda e: sm.expand(e / v**2))
    assert all(sm.diff(e, v) == 0 for e in list(C1a) + list(K2a)), "aero terms not v C1a, v^2 K2a"
    zero = {s: 0 for s in (k_a, k_w, k_l, c_m)}
    assert C1a.xreplace(zero) == sm.zeros(5, 5) and K2a.xreplace(zero) == sm.zeros(5, 3)
    assert all(sm.diff(e, k_l) == 0 and sm.diff(e, c_m) == 0 for e in C1a)
    return {"c1": C1a, "k2": K2a}


def cross_checks(d, res):
    """Independent routes for K2a (potential Hessian, yaw moment) and C1a (J^T J)."""
    import numpy as np

    sub = d.benchmark_values()
    sub.update({k_a: 0.4, x_a: 0.5, z_a: -0.8, k_w: 0.15, x_w: 1.25, z_w: -1.05, k_l: 0.07, c_m: 0.3})
    num = {k: np.array(m.xreplace(sub).evalf(), dtype=float) for k, m in res.items()}
    pA, pW, vA, vW = points(d)
    Q, zq0, th = d.Q, d.zq0, d.theta
    fh, ft = d.f_hess, d.f_theta
    th2 = -sum(fh[i, j] * Q[i] * Q[j] for i in range(3) for j in range(3)) / (2 * ft)
    xA, zA = d.mat(pA, d.Y)[0], d.mat(pA, d.Y)[2]
    xW = d.mat(pW, d.Y)[0]
    pot = k_a * xA + k_w * xW - d.rR * (k_a + k_w) * th + k_l * zA - c_m * th
    Vth = sm.diff(pot, th).xreplace(zq0)
    H = sm.Matrix(3, 3, lambda i, j: sm.diff(pot, Q[i], Q[j]).xreplace(zq0) + Vth * sm.diff(th2, Q[i], Q[j]))
    H = np.array(H.xreplace(sub).evalf(), dtype=float)
    err = np.max(np.abs(H - num["k2"][2:, :]))
    print(f"  aero K2 (roll, steer, twist rows) vs potential Hessian: {err:.3e}")
    assert err < 1e-12
    yA, yW = d.mat(pA, d.Y)[1], d.mat(pW, d.Y)[1]
    tilt = d.mat(d.B.y, d.Y)[2]  # the pitching moment's component about the vertical
    yaw = [-(k_a * sm.diff(yA, q) + k_w * sm.diff(yW, q) + c_m * sm.diff(tilt, q)).xreplace(zq0) for q in Q]
    yaw = np.array([float(e.xreplace(sub)) for e in yaw])
    err = max(np.max(np.abs(yaw - num["k2"][1])), np.max(np.abs(num["k2"][0])))
    print(f"  aero K2 (v_y, yaw rows) vs drag moment about the vertical: {err:.3e}")
    assert err < 1e-12
    lam, w, c = (float(sub[s]) for s in (d.lam, d.w, d.c))
    dist = (sub[x_w] - w - c) * np.cos(lam) - sub[z_w] * np.sin(lam)
    JA = [1.0, sub[x_a], -sub[z_a], 0.0, 0.0]
    JW = [1.0, sub[x_w], -sub[z_w], dist, 0.0]  # the twist does not move W (on H)
    C = sub[k_a] * np.outer(JA, JA) + sub[k_w] * np.outer(JW, JW)
    err = np.max(np.abs(C - num["c1"]))
    print(f"  aero C1 vs k J^T J of the lateral partial velocities: {err:.3e}")
    assert err < 1e-12
    # windshield steer stiffness without the pitch constraint: d^2 x_W / d delta^2
    kd = float(sm.diff(xW, d.delta, 2).xreplace(zq0).xreplace(sub)) * sub[k_w]
    print(f"  windshield steer stiffness k_w d^2x_W/ddelta^2 = {kd:.6f}, -k_w d cos(lam) = "
          f"{-sub[k_w] * dist * np.cos(lam):.6f}")
    assert abs(kd + sub[k_w] * dist * np.cos(lam)) < 1e-12
    d.log("aero cross-checks passed")


def generate(d, res, script_hash: str) -> str:
    names = list(res)
    flat = [e for k in names for e in res[k]]
    reps, reduced = sm.cse(flat, symbols=sm.numbered_symbols("x"), optimizations="basic")
    rs = d.rs
    lines = [
        "// @generated by tools/derive_aero.py (run by tools/derive_extended.py) -- do not edit by hand.",
        f"// derive_aero.py SHA-256: {script_hash}",
        "//! Generated aerodynamic parts of the extended model's mechanics (see",
        "//! `tools/derive_aero.py` for the loads, signs and cross-checks).",
        "",
        "use num_complex::Complex64;",
        "",
        "use crate::complex_step::ComplexBicycle;",
        "use crate::params::Bicycle;",
        "",
        "/// The loads' coefficients (`k = rho Cd A / 2`; `crate::extended::aero::Aero` makes them).",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        "pub(crate) struct AeroLoads {",
        *(f"    pub {n}: f64," for n in AERO_NAMES),
        "}",
        "",
        "/// SHA-256 of `tools/derive_aero.py` that generated this file.",
        f'pub const SCRIPT_SHA256: &str = "{script_hash}";',
        "",
        "/// Aerodynamic parts, row-major, on the speeds `u = [v_y, r, phidot, deltadot, betadot]`",
        "/// and coordinates `q = [phi, delta, beta]`: the mechanics become",
        "/// `m du/dt + v (c1 + c1a) u + (g k0 + v^2 (k2 + k2a)) q = b f`.",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        "pub(crate) struct AeroMechanics {",
    ]
    for k in names:
        r, c = res[k].shape
        lines += [f"    /// {r} x {c}", f"    pub {k}: [f64; {r * c}],"]
    lines += [
        "}",
        "",
        "/// Evaluate the aerodynamic parts for a bicycle, twist-axis height `h_beta` and loads.",
        "#[allow(non_snake_case, unused_variables)]",
        "pub(crate) fn aero_mechanics(p: &Bicycle, h_beta: f64, a: &AeroLoads) -> AeroMechanics {",
    ]
    lines += [f"    let {n} = p.{n};" for n in d.PARAM_NAMES]
    lines += [f"    let {n} = a.{n};" for n in AERO_NAMES]
    lines += [f"    let {s.name} = {rs(e)};" for s, e in reps]
    lines.append("    AeroMechanics {")
    pos = 0
    for k in names:
        size = len(res[k])
        lines.append(f"        {k}: [{', '.join(rs(e) for e in reduced[pos:pos + size])}],")
        pos += size
    lines += ["    }", "}"]
    lines += d.complex_twin(
        reps, reduced, res, "ComplexAeroMechanics",
        "/// [`aero_mechanics`] on complex bicycle values and `h_beta` (the complex step).",
        "pub(crate) fn aero_mechanics_complex(p: &ComplexBicycle, h_beta: Complex64, a: &AeroLoads)"
        " -> ComplexAeroMechanics",
        [f"let {n} = a.{n};" for n in AERO_NAMES])
    return "\n".join(lines) + "\n"


def main(d, check: bool = False) -> None:
    """Derive, optionally cross-check, and write aero_generated.rs (d: derive_extended)."""
    res = derive(d)
    if check:
        cross_checks(d, res)
    script_hash = hashlib.sha256(pathlib.Path(__file__).read_bytes()).hexdigest()
    OUT.write_text(generate(d, res, script_hash))
    subprocess.run(["rustfmt", "--edition", "2021", str(OUT)], check=True)
    d.log(f"wrote {OUT.relative_to(ROOT)}")


del me  # only the derivation module's frames are used
