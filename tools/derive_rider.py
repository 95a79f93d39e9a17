#!/usr/bin/env python3
"""The rider-lean degree of freedom of the extended model, linearized; writes Rust.

Run by ``python3 tools/derive_extended.py`` (it calls :func:`main` with its own module,
whose kinematics this uses), which also writes ``crates/bikecore/src/rider_generated.rs``.

Model (the eighth degree of freedom of the Calspan motorcycle simulation: Roland,
"Simulation study of motorcycle stability at high speed", 1973; Sharp 1971 locks it, as
Calspan did for its weave runs). The rear frame B of the benchmark parameters holds the
rider. Part of it, the rider's leaning body U (mass m_u, mass centre at the nominal
benchmark coordinates (x_u, 0, z_u), inertia [[Iuxx, 0, Iuxz], [0, Iuyy, 0], [Iuxz, 0,
Iuzz]] about its mass centre in axes that coincide with the benchmark axes upright), is
hinged to the rest of B about the axis B.x (longitudinal, in the plane of symmetry)
through the point K at height h_u above the ground upright (nominal coordinates
(0, 0, -h_u)); its lean angle relative to B is phi_u (right-handed about B.x: phi_u > 0
leans the rider to the right of the frame), U = B rotated phi_u about B.x. A spring and
damper in the hinge give the torque T_u = -k_u phi_u - c_u phi_udot on U about B.x,
reaction on B; the Rust closure adds them (crates/bikecore/src/extended/rider.rs).

Because B already holds U's mass and inertia, the equations with the hinge are those of
derive_extended.py plus what U's motion relative to B adds. At phi_u = phi_udot = 0
the leaning kinematics are the rigid ones, so (to first order) the additions are only:
  - a new column on the old rows: the terms in phi_u, phi_udot, phi_uddot of U's
    generalized inertia and gravity forces on the speeds u = [v_y, r, phidot, deltadot,
    betadot];
  - a new row, the equation of the speed phi_udot: U's generalized forces with the partial
    velocities with respect to phi_udot.
The old block is unchanged (asserted below), so a locked rider is exactly today's model.
Loads: no tyre, steer or twist load works on phi_udot (the contact points, the steer and
twist axes do not move with the rider); the aerodynamic loads act on B and H (asserted
for the tyres and joints; the aero points are fixed in B and H by construction).
Result, for u6 = [v_y, r, phidot, deltadot, betadot, phi_udot] and q4 = [phi, delta, beta,
phi_u]: the rider parts m, c1, k0, k2 (6 x 6, 6 x 6, 6 x 4, 6 x 4) with a zero 5 x 5 /
5 x 3 block, so that
  (M + m) du6/dt + v (C1 + c1) u6 + (g (K0 + k0) + v^2 (K2 + k2)) q4 = B f + T_u e_u,
M, C1, K0, K2 of derive_extended.py embedded with a zero row and column.

Cross-checks (derive_extended.py --check): the rider mass parts equal the Hessian of U's
kinetic energy in u6 (upright, the dependent speeds eliminated), and are symmetric; the
rider's gravity parts on the roll, steer, twist and lean rows equal the Hessian of U's
potential energy on the constraint manifold theta(q); with U's mass centre on the hinge
axis the lean row's stiffness is zero, and the pendulum stiffness -m_u g (h - h_u) of a
mass centre at height h (z_u = -h) appears on the lean diagonal and the roll-lean entries.
"""

from __future__ import annotations

import hashlib
import pathlib
import subprocess

import sympy as sm
import sympy.physics.mechanics as me

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "bikecore" / "src" / "rider_generated.rs"
RIDER_NAMES = "m_u x_u z_u Iuxx Iuyy Iuzz Iuxz h_u".split()
R = {n: sm.Symbol(n, real=True) for n in RIDER_NAMES}
m_u, x_u, z_u, Iuxx, Iuyy, Iuzz, Iuxz, h_u = (R[n] for n in RIDER_NAMES)
phi_u, phi_ud, phi_udd = sm.symbols("phi_u phi_udot phi_udd", real=True)


class Ext:
    """The speeds, coordinates and first-order operators with the rider's added."""

    def __init__(self, d):
        self.d = d
        self.Q = list(d.Q) + [phi_u]
        self.QD = list(d.QD) + [phi_ud]
        self.U = list(d.U) + [phi_ud]
        self.UD = list(d.UD) + [phi_udd]
        self.scale = dict(d.SCALE)
        self.scale.update({phi_u: d.eps * phi_u, phi_ud: d.eps * phi_ud, phi_udd: d.eps * phi_udd})
        self.zero = dict(d.ZERO)
        self.zero.update({phi_u: 0, phi_ud: 0, phi_udd: 0})

    def order0(self, e):
        return sm.sympify(e).xreplace(self.zero)

    def order1(self, e):
        e = sm.sympify(e).xreplace(self.scale)
        return sm.expand(sm.diff(e, self.d.eps).xreplace({self.d.eps: 0}))

    def partials(self, vec):
        m = vec.to_matrix(self.d.Y)
        return [m.diff(u) for u in self.U]

    def ddt_first_order(self, m1):
        out = sm.zeros(*m1.shape)
        for k, q in enumerate(self.Q):
            out += m1.diff(q) * self.QD[k]
        for k, u in enumerate(self.U):
            out += m1.diff(u) * self.UD[k]
        return out


def body(d):
    """U's frame, mass centre position (from P0), velocity and angular velocity."""
    Bu = d.B.orientnew("Bu", "Axis", (phi_u, d.B.x))
    pK = d.pRo + (d.rR - h_u) * d.B.z
    pU = pK + x_u * Bu.x + (z_u + h_u) * Bu.z
    wU = d.wB + phi_ud * d.B.x
    vK = d.vRo + d.wB.cross(pK - d.pRo)
    vU = d.dep(vK + wU.cross(pU - pK))
    return Bu, pU, vU, d.dep(wU)


def derive(d):
    """The rider parts {m, c1, k0, k2} (6 x 6, 6 x 6, 6 x 4, 6 x 4)."""
    x = Ext(d)
    Y, v, g = d.Y, d.v, d.g
    Bu, pU, vU, wU = body(d)
    inert = me.inertia(Bu, Iuxx, Iuyy, Iuzz, 0, 0, Iuxz)
    wYm = sm.Matrix([0, 0, d.r])
    vm = d.mat(vU, Y)
    v0, v1 = vm.applyfunc(x.order0), vm.applyfunc(x.order1)
    a1 = x.ddt_first_order(v1) + wYm.cross(v0)
    hm = d.mat(inert.dot(wU), Y)
    h0, h1 = hm.applyfunc(x.order0), hm.applyfunc(x.order1)
    hd1 = x.ddt_first_order(h1) + wYm.cross(h0)
    Vp, Wp = x.partials(vU), x.partials(wU)
    E = sm.zeros(6, 1)
    for i in range(6):
        V0, W0 = Vp[i].applyfunc(x.order0), Wp[i].applyfunc(x.order0)
        fg = m_u * g * Vp[i][2]
        assert sm.simplify(x.order0(fg)) == 0
        E[i] = sm.expand(m_u * a1.dot(V0) + hd1.dot(W0) - x.order1(fg))
    d.log("rider body done")
    # what the hinge adds: on the old rows only the rider's own coordinate and speed act
    new = [phi_u, phi_ud, phi_udd]
    for i in range(5):
        E[i] = sm.expand(sum((sm.diff(E[i], s) * s for s in new), sm.S.Zero))
    # no tyre, steer or twist load works on phi_udot
    for vec in (d.vP0m, d.vQm):
        assert all(sm.simplify(x.order0(e)) == 0 for e in d.mat(vec, Y).diff(phi_ud))
    for w_ in (d.wRw_, d.wFw_, d.wB_, d.wH_, d.wT_):
        assert all(e == 0 for e in d.mat(w_, Y).diff(phi_ud))
    Mm, Cu, Kq = E.jacobian(x.UD), E.jacobian(x.U), E.jacobian(x.Q)
    rest = E - Mm * sm.Matrix(x.UD) - Cu * sm.Matrix(x.U) - Kq * sm.Matrix(x.Q)
    assert rest.applyfunc(sm.expand) == sm.zeros(6, 1), "rider equations not linear"
    C1 = Cu.applyfunc(lambda e: sm.expand(e / v))
    assert all(sm.diff(e, v) == 0 for e in C1), "rider damping not proportional to v"
    K0 = Kq.applyfunc(lambda e: sm.expand(sm.diff(e, g)))
    K2 = Kq.applyfunc(lambda e: sm.expand(sm.diff(e, v, 2) / 2))
    assert (Kq - g * K0 - v**2 * K2).applyfunc(sm.expand) == sm.zeros(6, 4), "rider stiffness form"
    assert Mm[:5, :5] == sm.zeros(5, 5) and C1[:5, :5] == sm.zeros(5, 5)
    assert K0[:5, :3] == sm.zeros(5, 3) and K2[:5, :3] == sm.zeros(5, 3)
    d.log("rider mechanics linearized")
    return {"m": Mm, "c1": C1, "k0": K0, "k2": K2}


#: A rider's upper body on the benchmark bicycle (check values only; the rest of the
#: benchmark's rear frame keeps a possible inertia, tools/check_extended_nonlinear.py --rider
#: uses it as a body of its own).
RIDER_VALUES = dict(m_u=40.0, x_u=0.25, z_u=-1.1, Iuxx=1.5, Iuyy=1.4, Iuzz=0.5, Iuxz=0.2, h_u=0.9)


def rider_values():
    """:data:`RIDER_VALUES` as sympy substitutions."""
    return {R[k]: x for k, x in RIDER_VALUES.items()}


def cross_checks(d, res):
    """Kinetic- and potential-energy Hessians, symmetry and the pendulum stiffness."""
    import numpy as np

    x = Ext(d)
    sub = d.benchmark_values()
    sub.update(rider_values())
    num = {k: np.array(m.xreplace(sub).evalf(), dtype=float) for k, m in res.items()}
    Bu, pU, vU, wU = body(d)
    # mass parts = Hessian of U's kinetic energy in u6, minus what U has as part of B
    inert = me.inertia(Bu, Iuxx, Iuyy, Iuzz, 0, 0, Iuxz)
    vm, om = d.mat(vU, d.Y), d.mat(wU, d.Y)
    ke = (m_u * vm.dot(vm) / 2 + om.dot(d.mat(inert.dot(wU), d.Y)) / 2).xreplace(d.zq0 | {phi_u: 0})
    Mke = sm.hessian(ke, x.U).xreplace({d.thetad: 0})
    Mke[:5, :5] = sm.zeros(5, 5)
    Mke = np.array(Mke.xreplace(sub).xreplace({d.ux: 1.0}).evalf(), dtype=float)
    err = np.max(np.abs(Mke - num["m"]))
    print(f"  rider mass parts vs kinetic-energy Hessian: {err:.3e}")
    assert err < 1e-12 and np.allclose(num["m"], num["m"].T, atol=1e-13)
    # gravity parts = Hessian of U's potential energy on the constraint manifold
    Q, fh, ft = d.Q, d.f_hess, d.f_theta
    th2 = -sum(fh[i, j] * Q[i] * Q[j] for i in range(3) for j in range(3)) / (2 * ft)
    pot = -d.g * m_u * d.mat(pU, d.Y)[2]
    z0 = d.zq0 | {phi_u: 0}
    Vth = sm.diff(pot, d.theta).xreplace(z0)
    H = sm.Matrix(4, 4, lambda i, j: sm.diff(pot, x.Q[i], x.Q[j]).xreplace(z0)
                  + Vth * sm.diff(th2, x.Q[i], x.Q[j]))
    H[:3, :3] = sm.zeros(3, 3)
    H = np.array(H.xreplace(sub).evalf(), dtype=float)
    Kg = num["k0"][2:, :] * sub[d.g]
    err = np.max(np.abs(H - Kg))
    print(f"  rider gravity parts vs potential Hessian: {err:.3e}")
    assert err < 1e-12 and np.allclose(num["k0"][:2, :], 0)
    # an inverted pendulum: -m_u g (h - h_u) on the lean diagonal and roll-lean entries
    kp = -sub[m_u] * sub[d.g] * (-sub[z_u] - sub[h_u])
    err = max(abs(Kg[3, 3] - kp), abs(Kg[0, 3] - kp), abs(Kg[3, 0] - kp))
    print(f"  rider pendulum stiffness -m g (h - h_u) = {kp:.6f}: |diff| = {err:.3e}")
    assert err < 1e-12
    d.log("rider cross-checks passed")


def generate(d, res, script_hash: str) -> str:
    names = list(res)
    flat = [e for k in names for e in res[k]]
    reps, reduced = sm.cse(flat, symbols=sm.numbered_symbols("x"), optimizations="basic")
    rs = d.rs
    lines = [
        "// @generated by tools/derive_rider.py (run by tools/derive_extended.py) -- do not edit by hand.",
        f"// derive_rider.py SHA-256: {script_hash}",
        "//! Generated rider-lean parts of the extended model's mechanics (see",
        "//! `tools/derive_rider.py` for the hinge, signs and cross-checks).",
        "",
        "use num_complex::Complex64;",
        "",
        "use crate::complex_step::ComplexBicycle;",
        "use crate::params::Bicycle;",
        "",
        "/// The leaning body's parameters (`crate::extended::rider::RiderLean` makes them).",
        "#[allow(non_snake_case)]",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        "pub(crate) struct RiderBody {",
        *(f"    pub {n}: f64," for n in RIDER_NAMES),
        "}",
        "",
        "/// SHA-256 of `tools/derive_rider.py` that generated this file.",
        f'pub const SCRIPT_SHA256: &str = "{script_hash}";',
        "",
        "/// Rider parts, row-major, on the speeds `u = [v_y, r, phidot, deltadot, betadot,",
        "/// phi_udot]` and coordinates `q = [phi, delta, beta, phi_u]` (their 5 x 5 and 5 x 3",
        "/// blocks are zero): the mechanics become",
        "/// `(M + m) du/dt + v (C1 + c1) u + (g (K0 + k0) + v^2 (K2 + k2)) q = B f + T_u e_u`.",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        "pub(crate) struct RiderMechanics {",
    ]
    for k in names:
        r, c = res[k].shape
        lines += [f"    /// {r} x {c}", f"    pub {k}: [f64; {r * c}],"]
    lines += [
        "}",
        "",
        "/// Evaluate the rider parts for a bicycle, twist-axis height `h_beta` and leaning body.",
        "#[allow(non_snake_case, unused_variables)]",
        "pub(crate) fn rider_mechanics(p: &Bicycle, h_beta: f64, u: &RiderBody) -> RiderMechanics {",
    ]
    lines += [f"    let {n} = p.{n};" for n in d.PARAM_NAMES]
    lines += [f"    let {n} = u.{n};" for n in RIDER_NAMES]
    lines += [f"    let {s.name} = {rs(e)};" for s, e in reps]
    lines.append("    RiderMechanics {")
    pos = 0
    for k in names:
        size = len(res[k])
        lines.append(f"        {k}: [{', '.join(rs(e) for e in reduced[pos:pos + size])}],")
        pos += size
    lines += ["    }", "}"]
    lines += d.complex_twin(
        reps, reduced, res, "ComplexRiderMechanics",
        "/// [`rider_mechanics`] on complex bicycle values and `h_beta` (the complex step).",
        "pub(crate) fn rider_mechanics_complex(p: &ComplexBicycle, h_beta: Complex64, u: &RiderBody)"
        " -> ComplexRiderMechanics",
        [f"let {n} = u.{n};" for n in RIDER_NAMES])
    return "\n".join(lines) + "\n"


def main(d, check: bool = False) -> None:
    """Derive, optionally cross-check, and write rider_generated.rs (d: derive_extended)."""
    res = derive(d)
    if check:
        cross_checks(d, res)
    script_hash = hashlib.sha256(pathlib.Path(__file__).read_bytes()).hexdigest()
    OUT.write_text(generate(d, res, script_hash))
    subprocess.run(["rustfmt", "--edition", "2021", str(OUT)], check=True)
    d.log(f"wrote {OUT.relative_to(ROOT)}")

