#!/usr/bin/env python3
"""Independent cross-check of tools/derive_extended.py by a second route.

Run (from the repository root; needs numpy; a few minutes)::

    python3 tools/check_extended_nonlinear.py
    python3 tools/check_extended_nonlinear.py --aero   # with the aerodynamic loads too
    python3 tools/check_extended_nonlinear.py --rider  # with the rider's lean hinge

Route: the *nonlinear* equations of motion with sympy.physics.mechanics.KanesMethod
(its own partial velocities, accelerations from time derivatives of the orientation
angles, wheel rotation angles as coordinates, the dependent pitch through
`configuration_constraints`, the wheel spins and pitch rate through
`velocity_constraints`), linearized by sympy's Linearizer, at the benchmark parameters
with h_beta = 0.32 m. The geometry is re-stated with a different parametrization: the
front frame H coincides with B at zero steer and turns about the steer-axis vector
sin(lam) B.x + cos(lam) B.z, the twist axis is the H-fixed vector
cos(lam) H.x - sin(lam) H.z, bodies are located from nominal benchmark coordinates, and
the front contact is Fo + rF a x (n x a) / |n x a|. Same definitions as the derivation
(DESIGN.md "Extended"), different machinery and coordinates.

It compares du/dt = A_q q + A_u u + B_f f of the independent speeds
u = [v_y, r, phidot, deltadot, betadot] with Minv (-g K0 q - v C1 u + B f) of the
generated mechanics, and the linearized sliding velocities and camber angles (dependent
speeds and pitch eliminated through the linearized constraints), at three speeds.

With ``--aero`` the loads of tools/derive_aero.py are added in their nonlinear form (drag
-k |V| V at the body and windshield centres of pressure with V the points' velocities in
the ground frame from sympy's v2pt_theory, lift, a pitching moment on B, the thrust on the
rear wheel's material contact point and the drive torque between B and R) at AERO below,
and du/dt is compared with Minv (-g K0 q - v (C1 + C1a) u - v^2 K2a q + B f).

With ``--rider`` the rear frame is split the other way round from tools/derive_rider.py:
there the whole rear frame B keeps its benchmark values and the hinge adds a row and a
column; here B is replaced by two bodies, the rest of the rear frame (mass, centre of mass
and inertia of B minus the leaning body, parallel-axis theorem) and the leaning body U
(derive_rider.RIDER_VALUES) on its own hinge coordinate ``phiu`` about B.x through the
point h_u above the ground, with a hinge torque input T_u; du/dt of the six speeds
(``phiud`` last) is compared with the first route's mechanics with the rider parts added.
It linearizes at each speed with v numeric (the symbolic LU in v of the 13 states is the
slow part); about 35 minutes on the loaded 2-core machine, agreeing to 2.9e-12.
"""

from __future__ import annotations

import math
import pathlib
import sys
import time

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
T0 = time.time()

BENCH = dict(w=1.02, c=0.08, lam=math.pi / 10, g=9.81, rR=0.3, mR=2.0, IRxx=0.0603,
             IRyy=0.12, xB=0.3, zB=-0.9, mB=85.0, IBxx=9.2, IByy=11.0, IBzz=2.8,
             IBxz=2.4, xH=0.9, zH=-0.7, mH=4.0, IHxx=0.05892, IHyy=0.06, IHzz=0.00708,
             IHxz=-0.00756, rF=0.35, mF=3.0, IFxx=0.1405, IFyy=0.28, h_beta=0.32)


AERO = dict(k_a=0.4, x_a=0.5, z_a=-0.8, k_w=0.15, x_w=1.25, z_w=-1.05, k_l=0.07, c_m=0.3)


def log(msg):
    print(f"[{time.time() - T0:7.1f} s] {msg}", flush=True)


def rear_frame_without(u):
    """Mass, centre of mass (x, z) and inertia (Ixx, Iyy, Izz, Ixz) of the benchmark's rear
    frame without the leaning body ``u`` (a dict of derive_rider.RIDER_VALUES)."""
    mb, xb, zb = BENCH["mB"], BENCH["xB"], BENCH["zB"]
    m = mb - u["m_u"]
    x, z = (mb * xb - u["m_u"] * u["x_u"]) / m, (mb * zb - u["m_u"] * u["z_u"]) / m

    def shift(mass, px, pz):  # point mass at (px, pz) about (x, z): Ixx, Iyy, Izz, Ixz
        dx, dz = px - x, pz - z
        return np.array([mass * dz**2, mass * (dx**2 + dz**2), mass * dx**2, -mass * dx * dz])

    ib = np.array([BENCH["IBxx"], BENCH["IByy"], BENCH["IBzz"], BENCH["IBxz"]]) + shift(mb, xb, zb)
    iu = np.array([u["Iuxx"], u["Iuyy"], u["Iuzz"], u["Iuxz"]]) + shift(u["m_u"], u["x_u"], u["z_u"])
    return m, x, z, ib - iu


def nonlinear_linearized(aero=False, rider=False, speeds=None):
    p = {k: sm.Float(x) for k, x in BENCH.items()}
    lam, hb = p["lam"], p["h_beta"]
    v = sm.Symbol("v")
    t = me.dynamicsymbols._t
    psi, phi, theta, delta, beta, thR, thF = me.dynamicsymbols("psi phi theta delta beta thR thF")
    vy, r, phid, deltad, betad, thetad, wR, wF = me.dynamicsymbols(
        "vy r phid deltad betad thetad wR wF")
    loads_sym = me.dynamicsymbols("Fyr Fyf Mzr Mzf Mxr Mxf Tdel Tbet")
    Fyr, Fyf, Mzr, Mzf, Mxr, Mxf, Tdel, Tbet = loads_sym
    phiu, phiud, Tu = me.dynamicsymbols("phiu phiud Tu")
    if rider:
        loads_sym = [*loads_sym, Tu]

    N = me.ReferenceFrame("N")
    Y = N.orientnew("Y", "Axis", (psi, N.z))
    L = Y.orientnew("L", "Axis", (phi, Y.x))
    B = L.orientnew("B", "Axis", (theta, L.y))
    steer = sm.sin(lam) * B.x + sm.cos(lam) * B.z
    H = B.orientnew("H", "Axis", (delta, steer))
    twist = sm.cos(lam) * H.x - sm.sin(lam) * H.z
    T = H.orientnew("T", "Axis", (beta, twist))
    Rw = B.orientnew("Rw", "Axis", (thR, B.y))
    Fw = T.orientnew("Fw", "Axis", (thF, T.y))

    P0 = me.Point("P0")
    P0.set_vel(N, v * Y.x + vy * Y.y)
    Ro = P0.locatenew("Ro", -p["rR"] * L.z)
    Ro.set_vel(N, P0.vel(N) + (-p["rR"] * L.z).dt(N))
    Bo = Ro.locatenew("Bo", p["xB"] * B.x + (p["zB"] + p["rR"]) * B.z)
    Bo.v2pt_theory(Ro, N, B)
    S = Ro.locatenew("S", (p["w"] + p["c"]) * B.x + p["rR"] * B.z)
    S.v2pt_theory(Ro, N, B)
    Ho = S.locatenew("Ho", (p["xH"] - p["w"] - p["c"]) * H.x + p["zH"] * H.z)
    Ho.v2pt_theory(S, N, H)
    Pb = S.locatenew("Pb", -p["c"] * H.x + (-p["rF"] - hb) * H.z)
    Pb.v2pt_theory(S, N, H)
    Fo = Pb.locatenew("Fo", hb * T.z)
    Fo.v2pt_theory(Pb, N, T)
    a, n = T.y, N.z
    nxa = n.cross(a)
    down = a.cross(nxa) / sm.sqrt(nxa.dot(nxa))
    Qm = Fo.locatenew("Qm", p["rF"] * down)
    Qm.v2pt_theory(Fo, N, Fw)
    P0m = Ro.locatenew("P0m", p["rR"] * L.z)
    P0m.v2pt_theory(Ro, N, Rw)
    ehead_f = a.cross(n) / sm.sqrt(nxa.dot(nxa))
    elat_f = n.cross(ehead_f)

    q_ind = [psi, phi, delta, beta, thR, thF]
    u_ind = [vy, r, phid, deltad, betad]
    kd = [psi.diff(t) - r, phi.diff(t) - phid, theta.diff(t) - thetad,
          delta.diff(t) - deltad, beta.diff(t) - betad, thR.diff(t) - wR, thF.diff(t) - wF]
    qdot_map = {psi.diff(t): r, phi.diff(t): phid, theta.diff(t): thetad,
                delta.diff(t): deltad, beta.diff(t): betad, thR.diff(t): wR, thF.diff(t): wF}
    if rider:
        q_ind.append(phiu)
        u_ind.append(phiud)
        kd.append(phiu.diff(t) - phiud)
        qdot_map[phiu.diff(t)] = phiud
    height = Qm.pos_from(P0).dot(N.z)
    vel_con = [
        height.diff(t).xreplace(qdot_map),
        P0m.vel(N).dot(Y.x).xreplace(qdot_map),
        Qm.vel(N).dot(ehead_f).xreplace(qdot_map),
    ]
    g = p["g"]
    bodies = [
        me.RigidBody("R", Ro, Rw, p["mR"], (me.inertia(Rw, p["IRxx"], p["IRyy"], p["IRxx"]), Ro)),
        me.RigidBody("B", Bo, B, p["mB"],
                     (me.inertia(B, p["IBxx"], p["IByy"], p["IBzz"], 0, 0, p["IBxz"]), Bo)),
        me.RigidBody("H", Ho, H, p["mH"],
                     (me.inertia(H, p["IHxx"], p["IHyy"], p["IHzz"], 0, 0, p["IHxz"]), Ho)),
        me.RigidBody("F", Fo, Fw, p["mF"], (me.inertia(Fw, p["IFxx"], p["IFyy"], p["IFxx"]), Fo)),
    ]
    loads = [
        (Ro, p["mR"] * g * N.z), (Bo, p["mB"] * g * N.z),
        (Ho, p["mH"] * g * N.z), (Fo, p["mF"] * g * N.z),
        (P0m, Fyr * Y.y), (Rw, Mzr * N.z + Mxr * Y.x),
        (Qm, Fyf * elat_f), (Fw, Mzf * N.z + Mxf * ehead_f),
        (H, Tdel * steer), (B, -Tdel * steer),
        (T, Tbet * twist), (H, -Tbet * twist),
    ]
    if rider:
        import derive_rider

        ru = {k: sm.Float(x) for k, x in derive_rider.RIDER_VALUES.items()}
        m_rest, x_rest, z_rest, i_rest = rear_frame_without(derive_rider.RIDER_VALUES)
        Bo.set_pos(Ro, x_rest * B.x + (z_rest + p["rR"]) * B.z)
        Bo.v2pt_theory(Ro, N, B)
        U = B.orientnew("U", "Axis", (phiu, B.x))
        K = Ro.locatenew("K", (p["rR"] - ru["h_u"]) * B.z)
        K.v2pt_theory(Ro, N, B)
        Uo = K.locatenew("Uo", ru["x_u"] * U.x + (ru["z_u"] + ru["h_u"]) * U.z)
        Uo.v2pt_theory(K, N, U)
        bodies[1] = me.RigidBody("B", Bo, B, m_rest, (me.inertia(B, *i_rest[:3], 0, 0, i_rest[3]), Bo))
        bodies.append(me.RigidBody("U", Uo, U, ru["m_u"],
                                   (me.inertia(U, ru["Iuxx"], ru["Iuyy"], ru["Iuzz"], 0, 0, ru["Iuxz"]), Uo)))
        loads[1] = (Bo, m_rest * g * N.z)
        loads += [(Uo, ru["m_u"] * g * N.z), (U, Tu * B.x), (B, -Tu * B.x)]
    if aero:
        ae = {k: sm.Float(x) for k, x in AERO.items()}
        Ap = Ro.locatenew("Ap", ae["x_a"] * B.x + (ae["z_a"] + p["rR"]) * B.z)
        Ap.v2pt_theory(Ro, N, B)
        Wp = S.locatenew("Wp", (ae["x_w"] - p["w"] - p["c"]) * H.x + ae["z_w"] * H.z)
        Wp.v2pt_theory(S, N, H)
        t0 = (ae["k_a"] + ae["k_w"]) * v**2
        for pt, k in ((Ap, ae["k_a"]), (Wp, ae["k_w"])):
            V = pt.vel(N)
            loads.append((pt, -k * sm.sqrt(V.dot(V)) * V))
        loads += [
            (Ap, -ae["k_l"] * v**2 * N.z), (B, ae["c_m"] * v**2 * B.y),
            (P0m, t0 * Y.x), (Rw, -p["rR"] * t0 * B.y), (B, p["rR"] * t0 * B.y),
        ]
    kane = me.KanesMethod(N, q_ind, u_ind, kd, q_dependent=[theta],
                          configuration_constraints=[height], u_dependent=[thetad, wR, wF],
                          velocity_constraints=vel_con)
    log("KanesMethod set up")
    kane.kanes_equations(bodies, loads)
    log("nonlinear Kane equations formed")
    q_all = q_ind + [theta]
    u_all = u_ind + [thetad, wR, wF]
    op = {x: 0 for x in q_all}
    op.update({x: 0 for x in u_all})
    op[wR] = -v / p["rR"]
    op[wF] = -v / p["rF"]
    op.update({x.diff(t): 0 for x in q_all})
    op.update({x.diff(t): 0 for x in u_all})
    op.update({x: 0 for x in loads_sym})
    lin = kane.to_linearizer(linear_solver="LU")
    log(f"linearizer built; inputs r = {list(lin.r)}")
    assert list(lin.r) == list(loads_sym) or set(lin.r) == set(loads_sym)
    order = [list(lin.r).index(x) for x in loads_sym]
    if speeds is None:
        A_full, B_full = lin.linearize(op_point=op, A_and_B=True)
        B_full = B_full[:, order]
        log(f"linearized: A {A_full.shape}, B {B_full.shape}")
    else:  # one numeric linearization per speed (the symbolic LU in v is the slow part)
        A_full, B_full = {}, {}
        for sp in speeds:
            at = {k: (x.xreplace({v: sp}) if isinstance(x, sm.Basic) else x) for k, x in op.items()}
            at[v] = sp
            a_, b_ = lin.linearize(op_point=at, A_and_B=True)
            A_full[sp], B_full[sp] = a_.xreplace({v: sp}), b_[:, order].xreplace({v: sp})
            log(f"linearized at v = {sp}: A {a_.shape}")
    # tyre kinematics, linearized with the dependent speeds and pitch eliminated by the
    # linearized constraints (not by the first route's results)
    slip = sm.Matrix([P0m.vel(N).dot(Y.y), Qm.vel(N).dot(elat_f)]).xreplace(qdot_map)
    camber = sm.Matrix([sm.asin(B.y.dot(n)), sm.asin(a.dot(n))])
    x_q, x_u = [phi, delta, beta] + ([phiu] if rider else []), u_ind
    dep_u = [thetad, wR, wF]
    zq = {x: 0 for x in q_all}
    Cv = sm.Matrix(vel_con)
    J = lambda m, xs: m.jacobian(xs).xreplace(op)  # noqa: E731
    th_q = -J(sm.Matrix([height]), x_q) / J(sm.Matrix([height]), [theta])[0]
    Cd = J(Cv, dep_u)
    ud_q = -Cd.LUsolve(J(Cv, x_q) + J(Cv, [theta]) * th_q)
    ud_u = -Cd.LUsolve(J(Cv, x_u))
    s_q = J(slip, x_q) + J(slip, [theta]) * th_q + J(slip, dep_u) * ud_q
    s_u = J(slip, x_u) + J(slip, dep_u) * ud_u
    g_q = J(camber, x_q) + J(camber, [theta]) * th_q
    del zq
    log("tyre kinematics linearized")
    return A_full, B_full, v, (s_q, s_u, g_q)


def main():
    aero, rider = "--aero" in sys.argv, "--rider" in sys.argv
    speeds = (3.7, 11.0) if aero else (0.0, 3.7, 11.0)
    A_full, B_full, v, (s_q, s_u, g_q) = nonlinear_linearized(aero, rider, speeds if rider else None)
    import derive_extended as d  # the first route (runs its derivation)

    sub = d.benchmark_values()
    num = {k: np.array(mx.xreplace(sub).evalf(), dtype=float) for k, mx in d.RESULTS.items()}
    c1a, k2a = np.zeros((5, 5)), np.zeros((5, 3))
    if aero:
        import derive_aero

        res = derive_aero.derive(d)
        sub.update({derive_aero.A[k]: x for k, x in AERO.items()})
        c1a, k2a = (np.array(res[k].xreplace(sub).evalf(), dtype=float) for k in ("c1", "k2"))
    nu, nq = (6, 4) if rider else (5, 3)

    def embed(m, rows, cols):
        out = np.zeros((rows, cols))
        out[: m.shape[0], : m.shape[1]] = m
        return out

    m_, c1_, k0_, k2a = embed(num["m"], nu, nu), embed(num["c1"], nu, nu), embed(num["k0"], nu, nq), embed(k2a, nu, nq)
    c1a, b_ = embed(c1a, nu, nu), embed(num["b"], nu, 9 if rider else 8)
    if rider:
        import derive_rider

        res = derive_rider.derive(d)
        sub.update(derive_rider.rider_values())
        part = {k: np.array(res[k].xreplace(sub).evalf(), dtype=float) for k in ("m", "c1", "k0", "k2")}
        assert np.allclose(part["k2"], 0)
        m_, c1_, k0_ = m_ + part["m"], c1_ + part["c1"], k0_ + part["k0"]
        b_[5, 8] = 1.0  # the hinge torque on the rider's speed
    Minv = np.linalg.inv(m_)
    g = BENCH["g"]
    # states of the Linearizer: [psi, phi, delta, beta, thR, thF(, phiu), vy, r, phid, deltad, betad(, phiud)]
    nqs = 7 if rider else 6
    iq = [1, 2, 3, 6] if rider else [1, 2, 3]
    worst = 0.0
    def at(m, speed):
        return m[speed] if isinstance(m, dict) else m.xreplace({v: speed})

    for speed in speeds:
        A = np.array(at(A_full, speed).evalf(), dtype=float)
        Bn = np.array(at(B_full, speed).evalf(), dtype=float)
        Au, Aq = A[nqs:, nqs:], A[nqs:, iq]
        want_u = -speed * Minv @ (c1_ + c1a)
        want_q = -Minv @ (g * k0_ + speed**2 * k2a)
        want_b = Minv @ b_
        errs = dict(
            A_u=np.max(np.abs(Au - want_u)), A_q=np.max(np.abs(Aq - want_q)),
            B=np.max(np.abs(Bn[nqs:] - want_b)),
            ignorable=np.max(np.abs(A[nqs:, [0, 4, 5]])),
        )
        sq = np.array(s_q.xreplace({v: speed}).evalf(), dtype=float)
        su = np.array(s_u.xreplace({v: speed}).evalf(), dtype=float)
        errs["slip_q"] = np.max(np.abs(sq - embed(num["q0"] + speed * num["q1"], 2, nq)))
        errs["slip_u"] = np.max(np.abs(su - embed(num["s0"] + speed * num["s1"], 2, nu)))
        errs["camber"] = np.max(np.abs(np.array(g_q.evalf(), dtype=float) - embed(num["camber"], 2, nq)))
        print(f"v = {speed}: " + ", ".join(f"{k} max|diff| = {e:.2e}" for k, e in errs.items()))
        worst = max(worst, *errs.values())
    assert worst < 1e-8, worst
    log("second route agrees with the generated mechanics")


if __name__ == "__main__":
    main()
