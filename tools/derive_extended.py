#!/usr/bin/env python3
"""Derive the linearized mechanics of the extended bicycle model and write Rust.

Regenerate (from the repository root)::

    python3 tools/derive_extended.py            # writes crates/bikecore/src/extended_generated.rs
    python3 tools/derive_extended.py --check    # also runs the cross-checks (needs numpy)

The generated file records the SHA-256 of this script; a Rust test fails when the two
disagree, i.e. when this script changed and the file was not regenerated.

Model (bikestab DESIGN.md, "Extended"; Meijaard et al. 2007 doi:10.1098/rspa.2007.1857
for the bodies and parameters; Doria & Roa 2017 doi:10.1080/00423114.2017.1403032 for
tyres and compliance)
=====================================================================================

Bodies: rear wheel R, rear frame B (rigid rider), front frame H, massless twist carrier
T, front wheel F. All 26 benchmark parameters and h_beta stay symbolic; tyre
coefficients, k_beta, c_beta and c_delta are closed around the mechanics in Rust
(crates/bikecore/src/extended.rs).

Axes. Benchmark axes: x forward, y right, z down, origin at the rear contact point P0
in the upright reference configuration. Y is the yaw frame (heading of the rear frame;
Y.z = ground normal, pointing down), it rotates at the yaw rate r about Y.z relative to
the ground; every vector is resolved in Y, so the yaw angle never appears.

Coordinates (angles, right-handed about the named axis):
  phi   roll of the rear frame: L = Y rotated phi about Y.x (phi > 0: leaning right);
  theta rear-frame pitch: B = L rotated theta about L.y; dependent (front contact on
        the ground), of second order; only its rate enters, through the constraint;
  delta steer: D = B rotated lam about B.y (D.z is the steer axis, pointing down and
        forward), H = D rotated delta about D.z (delta > 0: steering right);
  beta  twist: T = H rotated beta about H.x. H.x is the twist axis: in the plane of
        symmetry, perpendicular to the steer axis, pointing forward and up; it passes
        through the point P_beta at height h_beta above the front wheel centre, on the
        vertical through that centre in the upright configuration. beta > 0 leans the
        front wheel to the right relative to the front frame (its contact moves left by
        (rF + h_beta) cos(lam) beta). The front wheel (and its axle T.y) turns with T.
Speeds: v_y (lateral velocity of the rear contact point P0 along Y.y), r (yaw rate),
  phidot, deltadot, betadot (rates of phi, delta, beta); u_x, the forward velocity of P0
  along Y.x, is held at the constant forward speed v. Dependent: thetadot (from the time
  derivative of the front-contact height constraint), the wheel spins omega_R, omega_F
  relative to B and T (no longitudinal slip of the material contact points).
Positions (nominal coordinates in the benchmark axes): rear wheel centre (0, 0, -rR);
  B mass centre (xB, 0, zB); steer axis through the ground point (w + c, 0, 0); H mass
  centre (xH, 0, zH); P_beta (w, 0, -rF - h_beta); front wheel centre (w, 0, -rF) fixed
  in T; knife-edge wheels: the front contact point Q is rF along the projection of the
  ground normal onto the wheel plane from the wheel centre. Inertia tensors as in the
  benchmark, [[Ixx, 0, Ixz], [0, Iyy, 0], [Ixz, 0, Izz]] about each mass centre in axes
  that coincide with the benchmark axes upright; the carrier T is massless.
Vertical contact: rigid (holonomic); the normal forces are workless.

Loads (inputs of the mechanics; all vanish in the reference motion):
  Fy_r, Fy_f  lateral tyre forces, at the material point of the wheel at its contact, in
              the ground plane perpendicular to the wheel heading, positive towards +y of
              the wheel (right): along e_lat = n x e_head, e_head = unit(axle x n), n = Y.z;
  Mz_r, Mz_f  tyre moments about the vertical, on the wheel, positive about +z (down),
              i.e. turning the wheel to the right;
  Mx_r, Mx_f  tyre moments about the wheel heading e_head, on the wheel, positive leaning
              the wheel to the right;
  T_delta     torque on H about the steer axis D.z, reaction on B (steer damper);
  T_beta      torque on T about the twist axis H.x, reaction on H (twist spring/damper).
Tyre kinematics (outputs): lateral sliding velocity s = e_lat . (velocity of the wheel's
  material point at the contact), positive to the right; camber g = asin(axle . n), the
  lean of the wheel plane from vertical, positive leaning right. The Rust closure uses
  slip angle a = -s/v, Fy = Fz (C_alpha a' + C_gamma g'), Mz = Fz (-C_Malpha a' +
  C_Mgamma g'), Mx = -Fz C_Mx g, d(a')/dt = -s/sigma_alpha - (v/sigma_alpha) a',
  d(g')/dt = (v/sigma_gamma)(g - g'); T_delta = -c_delta deltadot,
  T_beta = -k_beta beta - c_beta betadot. With these senses the slip force opposes the
  sliding, the camber force pushes to the lean side, the self-aligning moment turns the
  wheel towards its direction of travel, the twisting moment turns it towards the lean
  side and the overturning moment rights it.

Route (Kane's method, formed explicitly with sympy.physics.mechanics frames, vectors and
inertia dyadics, linearized exactly about upright straight running at speed v):
  every lateral quantity q, u, load is scaled by eps, theta by eps**2, and the first
  order part of an expression is d/deps at eps = 0 (the operating point is substituted
  right after differentiating). The dependent speeds are eliminated first:
  thetadot = -(sum_k f_jk q_k / f_theta) qdot_j (f the front-contact height; exact to
  the order that matters, the first derivatives f_j vanish upright), omega_R = -u_x/rR -
  thetadot, omega_F from the front rolling condition (to first order). Constrained
  partial velocities are then plain derivatives with respect to the independent speeds.
  Generalized inertia forces need the partial velocities to zeroth order (accelerations
  and angular-momentum rates vanish in the reference motion); the first-order
  acceleration of a mass centre is d/dt(v1) + r Y.z x v0 (components in the rotating Y
  basis) and likewise for the angular momentum. Gravity's generalized force is taken
  to first order in the configuration, including the first-order partial velocity that
  the pitch constraint contributes (this gives the benchmark's K0). The loads'
  generalized forces are linearized the same way (the products with the load vanish
  except the zeroth-order partial velocity; the script computes it, it does not assume it).
Aerodynamic loads (drag of body and windshield, lift, pitching moment, drive thrust) do
not vanish in the reference motion; tools/derive_aero.py derives them on these
kinematics, by the same linearization, into separate matrices (aero_generated.rs) that
add v C1a and v^2 K2a to the equations below; main() runs it. The rider's lean relative to
the rear frame (an eighth degree of freedom, locked by default) is tools/derive_rider.py
(rider_generated.rs), also run by main(): it adds a row and a column to these equations.
Result, for the speeds u = [v_y, r, phidot, deltadot, betadot] and q = [phi, delta, beta]:
  M du/dt + v C1 u + (g K0 + v^2 K2) q = B [Fy_r, Fy_f, Mz_r, Mz_f, Mx_r, Mx_f, T_delta, T_beta]
  s = (S0 + v S1) u + (Q0 + v Q1) q,   g = G q,   dq/dt = [phidot, deltadot, betadot].
The script asserts that the equations have exactly this polynomial structure (K2 turns
out identically zero: with v_y, r independent there is no v^2 stiffness in the mechanics;
the benchmark's K2 appears once the no-slip constraints eliminate v_y and r).
A rigid front frame is the same system with beta = betadot = 0: drop the beta rows and
columns.

Cross-checks (--check): with the tyre forces replaced by the no-slip constraints s = 0
the rigid-front equations reduce to Meijaard's M, C1, K0, K2 (compared numerically at the
benchmark values); the gravity stiffness equals the Hessian of the potential energy on
the constraint manifold (an independent route through theta(q)); the mass matrix equals
the Hessian of the kinetic energy; the load input matrix equals the transpose of the
kinematic map of the slip velocities for the lateral forces.
A second, independent route (sympy's nonlinear KanesMethod + Linearizer with other
coordinates for the front frame and twist axis) is tools/check_extended_nonlinear.py
(about 10 minutes); it agrees with this derivation to 1e-11 in every matrix.
"""

from __future__ import annotations

import hashlib
import pathlib
import subprocess
import sys
import time

import sympy as sm
import sympy.physics.mechanics as me

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "bikecore" / "src" / "extended_generated.rs"

T0 = time.time()


def log(msg: str) -> None:
    print(f"[{time.time() - T0:7.2f} s] {msg}", flush=True)


# ---------------------------------------------------------------- symbols
PARAM_NAMES = (
    "w c lam g rR mR IRxx IRyy xB zB mB IBxx IByy IBzz IBxz "
    "xH zH mH IHxx IHyy IHzz IHxz rF mF IFxx IFyy"
).split()
P = {n: sm.Symbol(n, real=True) for n in PARAM_NAMES}
(w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz,
 xH, zH, mH, IHxx, IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy) = (P[n] for n in PARAM_NAMES)
hb = sm.Symbol("h_beta", real=True)
v = sm.Symbol("v", real=True)
eps = sm.Symbol("eps")

phi, theta, delta, beta = sm.symbols("phi theta delta beta", real=True)
vy, r, phid, deltad, betad = sm.symbols("v_y r phidot deltadot betadot", real=True)
vyd, rd, phidd, deltadd, betadd = sm.symbols("v_yd rd phidd deltadd betadd", real=True)
thetad, wR, wF, ux = sm.symbols("thetadot omega_R omega_F u_x", real=True)
LOADS = sm.symbols("Fy_r Fy_f Mz_r Mz_f Mx_r Mx_f T_delta T_beta", real=True)
Fyr, Fyf, Mzr, Mzf, Mxr, Mxf, Tdel, Tbet = LOADS

Q = [phi, delta, beta]
QD = [phid, deltad, betad]  # dq/dt = QD
U = [vy, r, phid, deltad, betad]
UD = [vyd, rd, phidd, deltadd, betadd]

# eps scaling of every lateral quantity; u_x is the constant forward speed v.
SCALE = {s: eps * s for s in Q + U + UD + list(LOADS)}
SCALE[theta] = eps**2 * theta
SCALE[ux] = v
ZERO = {s: 0 for s in Q + U + UD + list(LOADS) + [theta, thetad]}
ZERO[ux] = v


def order0(e):
    return sm.sympify(e).xreplace(ZERO)


def order1(e):
    """First-order part of e about the reference motion (linear in q, u, du/dt, loads)."""
    e = sm.sympify(e).xreplace(SCALE)
    return sm.expand(sm.diff(e, eps).xreplace({eps: 0}))


def mat(vec, frame):
    return vec.to_matrix(frame)


# ---------------------------------------------------------------- kinematics
Y = me.ReferenceFrame("Y")
L = Y.orientnew("L", "Axis", (phi, Y.x))
B = L.orientnew("B", "Axis", (theta, L.y))
D = B.orientnew("D", "Axis", (lam, B.y))
H = D.orientnew("H", "Axis", (delta, D.z))
T = H.orientnew("T", "Axis", (beta, H.x))
Hn = H.orientnew("Hn", "Axis", (-lam, H.y))  # body axes of H, benchmark axes upright
n = Y.z  # ground normal (down)

wY = r * Y.z
wL = wY + phid * Y.x
wB = wL + thetad * L.y
wH = wB + deltad * D.z
wT = wH + betad * H.x
wRw = wB + wR * B.y
wFw = wT + wF * T.y


def fixed(fr, dx, dz):
    """Vector fixed in fr (H or T) equal to dx x + dz z of the benchmark axes upright."""
    return dx * (sm.cos(lam) * fr.x + sm.sin(lam) * fr.z) + dz * (
        -sm.sin(lam) * fr.x + sm.cos(lam) * fr.z
    )


pRo = -rR * L.z
pBo = pRo + xB * B.x + (zB + rR) * B.z
pS = pRo + (w + c) * B.x + rR * B.z
pHo = pS + fixed(H, xH - w - c, zH)
pPb = pS + fixed(H, -c, -rF - hb)
pFo = pPb + fixed(T, 0, hb)

vP0 = ux * Y.x + vy * Y.y
vRo = vP0 + wL.cross(pRo)
vBo = vRo + wB.cross(pBo - pRo)
vS = vRo + wB.cross(pS - pRo)
vHo = vS + wH.cross(pHo - pS)
vPb = vS + wH.cross(pPb - pS)
vFo = vPb + wT.cross(pFo - pPb)

# knife-edge front wheel
ax_f = T.y
an_f = ax_f.dot(n)  # sin(camber)
s_f = sm.sqrt(1 - an_f**2)
ehead_f = ax_f.cross(n) / s_f
elat_f = n.cross(ehead_f)
gdir_f = (n - an_f * ax_f) / s_f
pQ = pFo + rF * gdir_f
# rear wheel: heading L.x = Y.x, lateral Y.y, contact point P0
ehead_r = L.x
elat_r = Y.y

log("kinematics built")

# ---------------------------------------------------------------- holonomic constraint
f_height = pFo.dot(n) + rF * s_f  # height (z, down) of the front contact above P0
zq0 = {phi: 0, theta: 0, delta: 0, beta: 0}
f_theta = sm.simplify(sm.diff(f_height, theta).xreplace(zq0))
f_first = [sm.simplify(sm.diff(f_height, q).xreplace(zq0)) for q in Q]
assert sm.simplify(f_height.xreplace(zq0)) == 0, "reference configuration off the ground"
assert all(x == 0 for x in f_first), f_first
f_hess = sm.Matrix(3, 3, lambda i, j: sm.diff(f_height, Q[i], Q[j]).xreplace(zq0))
f_hess = f_hess.applyfunc(sm.expand)
log(f"constraint: f_theta = {f_theta}")
thetad_expr = -sum(
    (sum(f_hess[j, k] * Q[k] for k in range(3)) * QD[j] for j in range(3)), sm.S.Zero
) / f_theta

# rolling of the front wheel: e_head . v(material contact point) = 0, to first order
vQ_noSpin = vFo + wT.cross(pQ - pFo)
wF_full = (-vQ_noSpin.dot(ehead_f) / rF).xreplace({thetad: thetad_expr})
wF0 = sm.simplify(order0(wF_full))
assert sm.simplify(wF0 + v / rF) == 0, wF0
wF1 = order1(wF_full)
log(f"front spin: omega_F = {wF0} + (first order: {sm.simplify(wF1)})")
DEP = {thetad: thetad_expr, wR: -ux / rR - thetad_expr, wF: -ux / rF + wF1}


def dep(vec):
    return vec.subs(DEP)


vRo, vBo, vHo, vFo = (dep(x) for x in (vRo, vBo, vHo, vFo))
wB_, wH_, wT_, wRw_, wFw_ = (dep(x) for x in (wB, wH, wT, wRw, wFw))
vP0m = dep(vRo + wRw.cross(-pRo))  # material point of R at the contact
vQm = dep(vFo + wFw.cross(pQ - pFo))  # material point of F at the contact


def partials(vec):
    """Constrained partial velocities (Y components) w.r.t. the independent speeds."""
    m = mat(vec, Y)
    return [m.diff(u) for u in U]


# ---------------------------------------------------------------- Kane's equations
BODIES = [
    ("R", mR, vRo, wRw_, me.inertia(B, IRxx, IRyy, IRxx)),
    ("B", mB, vBo, wB_, me.inertia(B, IBxx, IByy, IBzz, 0, 0, IBxz)),
    ("H", mH, vHo, wH_, me.inertia(Hn, IHxx, IHyy, IHzz, 0, 0, IHxz)),
    ("F", mF, vFo, wFw_, me.inertia(T, IFxx, IFyy, IFxx)),
]
wYm = sm.Matrix([0, 0, r])


def ddt_first_order(m1):
    """d/dt of a first-order column (linear in q, u): q -> dq/dt, u -> du/dt."""
    out = sm.zeros(*m1.shape)
    for k, q in enumerate(Q):
        out += m1.diff(q) * QD[k]
    for k, u in enumerate(U):
        out += m1.diff(u) * UD[k]
    return out


E = sm.zeros(5, 1)  # E = -(F + F*) = 0
Fgrav = sm.zeros(5, 1)
for name, m, vel, omg, inert in BODIES:
    vm = mat(vel, Y)
    v0 = vm.applyfunc(order0)
    v1 = vm.applyfunc(order1)
    a1 = ddt_first_order(v1) + wYm.cross(v0)
    hm = mat(inert.dot(omg), Y)
    h0 = hm.applyfunc(order0)
    h1 = hm.applyfunc(order1)
    hd1 = ddt_first_order(h1) + wYm.cross(h0)
    Vp = partials(vel)
    Wp = partials(omg)
    for i in range(5):
        V0 = Vp[i].applyfunc(order0)
        W0 = Wp[i].applyfunc(order0)
        E[i] += m * a1.dot(V0) + hd1.dot(W0)
        fg = m * g * Vp[i][2]  # gravity along +Y.z
        assert sm.simplify(order0(fg)) == 0
        Fgrav[i] += order1(fg)
    log(f"body {name} done")

# loads
Vr, Vf = partials(vP0m), partials(vQm)
WR, WF, WB, WH, WT = (partials(x) for x in (wRw_, wFw_, wB_, wH_, wT_))
er_lat, er_head = mat(elat_r, Y), mat(ehead_r, Y)
ef_lat, ef_head = mat(elat_f, Y), mat(ehead_f, Y)
nm = mat(n, Y)
steer_ax, twist_ax = mat(D.z, Y), mat(H.x, Y)
Fload = sm.zeros(5, 1)
for i in range(5):
    gen = (
        Fyr * er_lat.dot(Vr[i]) + Mzr * nm.dot(WR[i]) + Mxr * er_head.dot(WR[i])
        + Fyf * ef_lat.dot(Vf[i]) + Mzf * nm.dot(WF[i]) + Mxf * ef_head.dot(WF[i])
        + Tdel * steer_ax.dot(WH[i] - WB[i]) + Tbet * twist_ax.dot(WT[i] - WH[i])
    )
    Fload[i] = order1(gen)
log("loads done")

E = (E - Fgrav - Fload).applyfunc(sm.expand)

Mm = E.jacobian(UD)
Cu = E.jacobian(U)
Kq = E.jacobian(Q)
Bl = -E.jacobian(list(LOADS))
rest = (E - Mm * sm.Matrix(UD) - Cu * sm.Matrix(U) - Kq * sm.Matrix(Q) + Bl * sm.Matrix(LOADS))
assert rest.applyfunc(sm.expand) == sm.zeros(5, 1), "equations not linear"

C1 = Cu.applyfunc(lambda e: sm.expand(e / v))
assert all(sm.diff(e, v) == 0 for e in C1), "damping not proportional to v"
K0 = Kq.applyfunc(lambda e: sm.expand(sm.diff(e, g)))
K2 = Kq.applyfunc(lambda e: sm.expand(sm.diff(e, v, 2) / 2))
assert (Kq - g * K0 - v**2 * K2).applyfunc(sm.expand) == sm.zeros(5, 3), "stiffness form"
assert all(sm.diff(e, v) == 0 and sm.diff(e, g) == 0 for e in list(K0) + list(K2) + list(Mm) + list(Bl))
log("mechanics linearized")

# tyre kinematics
slip = sm.Matrix([order1(er_lat.dot(mat(vP0m, Y))), order1(ef_lat.dot(mat(vQm, Y)))])
assert all(sm.simplify(order0(er_lat.dot(mat(vP0m, Y)))) == 0 for _ in [0])
Su = slip.jacobian(U)
Sq = slip.jacobian(Q)
assert (slip - Su * sm.Matrix(U) - Sq * sm.Matrix(Q)).applyfunc(sm.expand) == sm.zeros(2, 1)
S0 = Su.applyfunc(lambda e: e.xreplace({v: 0}))
S1 = Su.applyfunc(lambda e: sm.expand(sm.diff(e, v)))
Q0 = Sq.applyfunc(lambda e: e.xreplace({v: 0}))
Q1 = Sq.applyfunc(lambda e: sm.expand(sm.diff(e, v)))
assert (Su - S0 - v * S1).applyfunc(sm.expand) == sm.zeros(2, 5)
assert (Sq - Q0 - v * Q1).applyfunc(sm.expand) == sm.zeros(2, 3)
camber = sm.Matrix([order1(sm.asin(mat(B.y, Y).dot(nm))), order1(sm.asin(mat(T.y, Y).dot(nm)))])
G = camber.jacobian(Q)
log(f"tyre kinematics done; camber G = {G.applyfunc(sm.simplify).tolist()}")

RESULTS = {
    "m": Mm, "c1": C1, "k0": K0, "k2": K2, "b": Bl,
    "s0": S0, "s1": S1, "q0": Q0, "q1": Q1, "camber": G,
}


# ---------------------------------------------------------------- cross-checks
def benchmark_values():
    import math
    vals = dict(w=1.02, c=0.08, lam=math.pi / 10, g=9.81, rR=0.3, mR=2.0, IRxx=0.0603,
                IRyy=0.12, xB=0.3, zB=-0.9, mB=85.0, IBxx=9.2, IByy=11.0, IBzz=2.8,
                IBxz=2.4, xH=0.9, zH=-0.7, mH=4.0, IHxx=0.05892, IHyy=0.06, IHzz=0.00708,
                IHxz=-0.00756, rF=0.35, mF=3.0, IFxx=0.1405, IFyy=0.28)
    sub = {P[k]: x for k, x in vals.items()}
    sub[hb] = 0.32
    return sub


def cross_checks():
    import numpy as np

    sub = benchmark_values()
    num = {k: np.array(mx.xreplace(sub).evalf(), dtype=float) for k, mx in RESULTS.items()}
    # 1) Whipple reduction, rigid front: speeds [vy, r, phid, deltad], q = [phi, delta]
    iu, iq = [0, 1, 2, 3], [0, 1]
    M = num["m"][np.ix_(iu, iu)]
    C = num["c1"][np.ix_(iu, iu)]
    K0n = num["k0"][np.ix_(iu, iq)]
    K2n = num["k2"][np.ix_(iu, iq)]
    S0n = num["s0"][:, iu]
    S1n = num["s1"][:, iu]
    Q1n = num["q1"][:, iq]
    assert np.allclose(S1n, 0) and np.allclose(num["q0"], 0)
    # no slip: S0[:, :2] [vy, r] + S0[:, 2:] qdot + v Q1 q = 0
    A = np.linalg.solve(S0n[:, :2], -S0n[:, 2:])
    Rq = np.linalg.solve(S0n[:, :2], -Q1n)
    Tm = np.vstack([A, np.eye(2)])  # u = Tm qdot + v R q
    Rm = np.vstack([Rq, np.zeros((2, 2))])
    Mw = Tm.T @ M @ Tm
    C1w = Tm.T @ (M @ Rm + C @ Tm)
    K0w = Tm.T @ K0n
    K2w = Tm.T @ (C @ Rm + K2n)
    ref = dict(
        M=[[80.81722, 2.3194133220870913], [2.3194133220870913, 0.29784188199685553]],
        C1=[[0, 33.866413914924944], [-0.85035641456978437, 1.6854039739755967]],
        K0=[[-80.95, -2.5995168524987164], [-2.5995168524987164, -0.80329488458617688]],
        K2=[[0, 76.597345895732222], [0, 2.6543152379460403]],
    )
    for key, got in dict(M=Mw, C1=C1w, K0=K0w, K2=K2w).items():
        err = np.max(np.abs(got - np.array(ref[key])))
        print(f"  Whipple {key}: max |diff| = {err:.3e}\n{got}")
        assert err < 1e-10, key
    # lateral tyre forces do no work in no-slip motions
    Bn = num["b"][np.ix_(iu, [0, 1])]
    assert np.allclose(Tm.T @ Bn, 0, atol=1e-12)
    # 2) input columns of Fy = transposed slip maps (partial velocities, zeroth order)
    assert np.allclose(num["b"][:, 0], num["s0"][0], atol=1e-13)
    assert np.allclose(num["b"][:, 1], num["s0"][1], atol=1e-13)
    # 3) gravity stiffness = Hessian of the potential on the constraint manifold
    th2 = -sum(f_hess[i, j] * Q[i] * Q[j] for i in range(3) for j in range(3)) / (2 * f_theta)
    height = sum(m * (mat(p, Y)[2]) for m, p in [(mR, pRo), (mB, pBo), (mH, pHo), (mF, pFo)])
    pot = -g * height  # z is down: potential energy = m g (-z)
    Vth = sm.diff(pot, theta).xreplace(zq0)
    Kpe = sm.Matrix(3, 3, lambda i, j: sm.diff(pot, Q[i], Q[j]).xreplace(zq0)
                    + Vth * sm.diff(th2, Q[i], Q[j]))
    Kpe = np.array(Kpe.xreplace(sub).evalf(), dtype=float)
    Kg = num["k0"][2:, :] * sub[g]
    print(f"  gravity stiffness vs potential Hessian: {np.max(np.abs(Kpe - Kg)):.3e}")
    assert np.allclose(Kpe, Kg, atol=1e-10)
    assert np.allclose(num["k0"][:2, :], 0)
    # 4) mass matrix = Hessian of the kinetic energy (upright, dependent speeds eliminated)
    ke = sm.S.Zero
    for _, m, vel, omg, inert in BODIES:
        vm, om = mat(vel, Y), mat(omg, Y)
        ke += m * vm.dot(vm) / 2 + om.dot(mat(inert.dot(omg), Y)) / 2
    ke0 = ke.xreplace(zq0)
    Mke = sm.hessian(ke0, U).xreplace({thetad: 0})
    Mke = np.array(Mke.xreplace(sub).xreplace({ux: 1.0}).evalf(), dtype=float)
    print(f"  mass matrix vs kinetic-energy Hessian: {np.max(np.abs(Mke - num['m'])):.3e}")
    assert np.allclose(Mke, num["m"], atol=1e-10)
    assert np.allclose(num["m"], num["m"].T, atol=1e-12)
    log("cross-checks passed")


# ---------------------------------------------------------------- Rust output
def rs_num(x) -> str:
    x = sm.nsimplify(x) if not isinstance(x, sm.Float) else x
    if isinstance(x, sm.Integer):
        return f"{int(x)}.0"
    if isinstance(x, sm.Rational):
        p, q = int(x.p), int(x.q)
        if q & (q - 1) == 0:
            return repr(p / q)
        return f"({p}.0 / {q}.0)"
    return repr(float(x))


def rs(e) -> str:
    """Rust source of a sympy expression (f64 arithmetic)."""
    if e.is_Symbol:
        return e.name
    if e.is_Number:
        if e < 0:
            return "-" + rs_num(-e)
        return rs_num(e)
    if e.is_Add:
        terms = list(e.as_ordered_terms())
        out = rs(terms[0])
        for t in terms[1:]:
            coeff, rest = t.as_coeff_Mul()
            if coeff < 0:
                out += " - " + rs_atomwise(-t)
            else:
                out += " + " + rs_atomwise(t)
        return out
    if e.is_Mul:
        coeff, rest = e.as_coeff_Mul()
        if coeff < 0:
            return "-" + rs_paren(-e, mul=True)
        num_f, den_f = [], []
        for f in e.as_ordered_factors():
            if f.is_Pow and f.exp.is_Number and f.exp < 0:
                den_f.append(f.base ** (-f.exp))
            elif f.is_Rational and not f.is_Integer:
                if f.p != 1:
                    num_f.append(sm.Integer(f.p))
                den_f.append(sm.Integer(f.q))
            else:
                num_f.append(f)
        s = " * ".join(rs_paren(f, mul=True) for f in num_f) if num_f else "1.0"
        for f in den_f:
            s += " / " + rs_paren(f, mul=True, strict=True)
        return s
    if e.is_Pow:
        b, x = e.base, e.exp
        if x == sm.S.Half:
            return rs_recv(b) + ".sqrt()"
        if x.is_Integer and x > 0:
            return rs_recv(b) + f".powi({int(x)})"
        if x.is_Integer and x < 0:
            return "1.0 / " + rs_paren(b ** (-x), mul=True, strict=True)
        if x == -sm.S.Half:
            return "1.0 / " + rs_recv(b) + ".sqrt()"
        return rs_recv(b) + f".powf({rs(x)})"
    if isinstance(e, (sm.sin, sm.cos, sm.tan)):
        return rs_recv(e.args[0]) + f".{type(e).__name__}()"
    raise ValueError(f"cannot print {e!r}")


def rs_recv(e) -> str:
    if e.is_Symbol or (e.is_Number and e >= 0 and e.is_Integer):
        return rs(e) if e.is_Symbol else f"{rs(e)}_f64"
    return f"({rs(e)})"


def rs_paren(e, mul=False, strict=False) -> str:
    s = rs(e)
    if e.is_Add or (strict and e.is_Mul) or (e.is_Number and e < 0):
        return f"({s})"
    return s


def rs_atomwise(e) -> str:
    return rs(e)


#: Symbols that the complex-step twins take as complex: the bicycle and the twist-axis height.
COMPLEX_INPUTS = frozenset(PARAM_NAMES) | {"h_beta"}


def complex_twin(reps, reduced, res, struct: str, doc: str, signature: str, lets: list[str]) -> list[str]:
    """Rust lines of the complex-step twin of a generated function: the same CSE temporaries
    and entries as the f64 function (the same expressions, printed by :func:`rs`) on
    ``num_complex::Complex64`` bicycle values and ``h_beta``, for ``dA/dp = Im A(p + i h e) / h``
    (``crate::complex_step``). A temporary is complex when it depends on a complex input; an
    entry that does not (a literal, or one of other f64 inputs only) is wrapped in
    ``Complex64::from``. The f64 function is not changed by this."""
    cplx = set(COMPLEX_INPUTS)
    lines = [
        "",
        "/// The complex-step twin of the f64 parts above (same layout, `Complex64` entries).",
        "#[derive(Debug, Clone, Copy, PartialEq)]",
        f"pub(crate) struct {struct} {{",
    ]
    for k in res:
        lines.append(f"    pub {k}: [Complex64; {len(res[k])}],")
    lines += ["}", "", doc, "#[allow(non_snake_case, unused_variables, clippy::all)]", f"{signature} {{"]
    lines += [f"    let {n} = p.get(\"{n}\");" for n in PARAM_NAMES] + lines_of(lets)
    for sym, e in reps:
        if {x.name for x in e.free_symbols} & cplx:
            cplx.add(sym.name)
        lines.append(f"    let {sym.name} = {rs(e)};")

    def entry(e) -> str:
        return rs(e) if {x.name for x in e.free_symbols} & cplx else f"Complex64::from({rs(e)})"

    lines.append(f"    {struct} {{")
    pos = 0
    for k in res:
        size = len(res[k])
        lines.append(f"        {k}: [{', '.join(entry(e) for e in reduced[pos:pos + size])}],")
        pos += size
    lines += ["    }", "}"]
    return lines


def lines_of(lets: list[str]) -> list[str]:
    return [f"    {x}" for x in lets]


def generate(script_hash: str) -> str:
    names = list(RESULTS)
    flat = []
    for k in names:
        flat.extend(list(RESULTS[k]))
    log(f"cse over {len(flat)} entries")
    reps, reduced = sm.cse(flat, symbols=sm.numbered_symbols("x"), optimizations="basic")
    log(f"cse: {len(reps)} temporaries")
    used = set()
    for _, e in reps:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    lines = []
    lines.append("// @generated by tools/derive_extended.py -- do not edit by hand.")
    lines.append(f"// derive_extended.py SHA-256: {script_hash}")
    lines.append("// Regenerate: python3 tools/derive_extended.py (from the repository root).")
    lines.append("//! Generated linearized mechanics of the extended model (see")
    lines.append("//! `tools/derive_extended.py` for every modelling choice and sign).")
    lines.append("")
    lines.append("use num_complex::Complex64;")
    lines.append("")
    lines.append("use crate::complex_step::ComplexBicycle;")
    lines.append("use crate::params::Bicycle;")
    lines.append("")
    lines.append("/// SHA-256 of `tools/derive_extended.py` that generated this file.")
    lines.append(f'pub const SCRIPT_SHA256: &str = "{script_hash}";')
    lines.append("")
    lines.append("/// Linearized mechanics, row-major. Speeds `u = [v_y, r, phidot, deltadot, betadot]`,")
    lines.append("/// coordinates `q = [phi, delta, beta]`, loads")
    lines.append("/// `f = [Fy_r, Fy_f, Mz_r, Mz_f, Mx_r, Mx_f, T_delta, T_beta]`:")
    lines.append("/// `m du/dt + v c1 u + (g k0 + v^2 k2) q = b f`, sliding velocities")
    lines.append("/// `s = (s0 + v s1) u + (q0 + v q1) q`, camber angles `gamma = camber q`")
    lines.append("/// (rows rear, front).")
    lines.append("#[derive(Debug, Clone, Copy, PartialEq)]")
    lines.append("pub(crate) struct Mechanics {")
    for k in names:
        rws, cls = RESULTS[k].shape
        lines.append(f"    /// {rws} x {cls}")
        lines.append(f"    pub {k}: [f64; {rws * cls}],")
    lines.append("}")
    lines.append("")
    lines.append("/// Evaluate the linearized mechanics for a bicycle and twist-axis height `h_beta`.")
    lines.append("#[allow(non_snake_case, unused_variables)]")
    lines.append("pub(crate) fn mechanics(p: &Bicycle, h_beta: f64) -> Mechanics {")
    for nme in PARAM_NAMES:
        lines.append(f"    let {nme} = p.{nme};")
    for sym, e in reps:
        lines.append(f"    let {sym.name} = {rs(e)};")
    pos = 0
    lines.append("    Mechanics {")
    for k in names:
        size = len(RESULTS[k])
        vals = ", ".join(rs(e) for e in reduced[pos:pos + size])
        pos += size
        lines.append(f"        {k}: [{vals}],")
    lines.append("    }")
    lines.append("}")
    lines += complex_twin(
        reps, reduced, RESULTS, "ComplexMechanics",
        "/// [`mechanics`] on complex bicycle values and `h_beta` (the complex step).",
        "pub(crate) fn mechanics_complex(p: &ComplexBicycle, h_beta: Complex64) -> ComplexMechanics", [])
    return "\n".join(lines) + "\n"


def main() -> None:
    script_hash = hashlib.sha256(pathlib.Path(__file__).read_bytes()).hexdigest()
    if "--check" in sys.argv:
        cross_checks()
    src = generate(script_hash)
    OUT.write_text(src)
    subprocess.run(["rustfmt", "--edition", "2021", str(OUT)], check=True)
    log(f"wrote {OUT.relative_to(ROOT)}")
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
    import derive_aero  # the aerodynamic loads, on this module's kinematics
    import derive_rider  # the rider-lean degree of freedom, on the same kinematics

    derive_aero.main(sys.modules[__name__], check="--check" in sys.argv)
    derive_rider.main(sys.modules[__name__], check="--check" in sys.argv)


if __name__ == "__main__":
    main()
