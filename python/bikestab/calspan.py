"""The Calspan data sheet of the Harley-Davidson Electra-Glide and its conversion into the
four bodies of the benchmark model, with tyres, frame compliance and steering damper.

The sheet (``bikestab/data/calspan/electra_glide.toml``, bundled) is the standard
configuration as measured for the Calspan study: Roland, "Simulation study of motorcycle
stability at high speed", 1973, Figure 3. It gives whole-vehicle data in US units; the
benchmark model (Meijaard et al. 2007, doi:10.1098/rspa.2007.1857) needs four bodies in SI
units. Every assumption is listed here (A13-A15: the aerodynamics, :func:`convert_aero`; A16: the
rider's lean, :func:`electra_glide_rider_lean`);
``tools/electra_glide.py`` writes the bundled vehicle file ``electra_glide`` from
:func:`convert` and repeats them in it as comments.

Units (factors as printed in the data file): 1 in = 0.0254 m; 1 lb (weight) -> 0.45359237
kg of mass; 1 lb-in-s^2 = 0.112984829 kg m^2; 1 in-lb = 0.112984829 N m; deg -> rad by
pi/180.

Axes: benchmark axes x forward, y right, z down, origin at the rear contact point. The
benchmark's products of inertia are *tensor entries*, ``Ixz = -int x z dm``.

Assumptions (A1-A16)
--------------------
A1  Geometry. w = wheelbase; lam = caster angle (the caster angle is the steer-axis tilt
    from vertical); c = trail; rR, rF = rolling radii.
A2  Motorcycle without rider (790 lb): centre of mass x from the front weight fraction
    (x = 0.379 w, static moment balance about the rear contact), z = -cg height. Its
    inertias are about axes through its own centre of mass parallel to the benchmark axes
    (roll = xx, pitch = yy, yaw = zz).
A3  Product-of-inertia convention of the Calspan data. The Calspan motorcycle model is
    taken to use SAE vehicle axes (x forward, y right, z down) with the aeronautical
    definition of the product of inertia, ``I_xz = +int x z dm``, which enters the angular
    momentum with a minus sign, ``h_x = I_xx p - I_xy q - I_xz r`` (confirmed as the
    flight-dynamics convention by the Stanford AA208 course notes,
    adg.stanford.edu/aa208/dynamics/eom.html, eq. 2.4a; Etkin, "Dynamics of Atmospheric
    Flight", Wiley 1972, uses the same convention, but its section was not checked). That
    Calspan used it is NOT confirmed: the report was not available. Under it the
    benchmark's tensor entry is the *negated*
    Calspan value: motorcycle Ixz = +7.30 lb-in-s^2, front assembly Ix'z' = -3.82. The
    motorcycle study reports how much the results move when both signs are flipped
    (``sign_sensitivity``).
A4  Rider (220 lb): x from the portion of rider weight on the front wheel (x = 0.26 w),
    z = -rider cg height; inertias about the rider's centre of mass in benchmark axes;
    product 0 (as given). The rider is rigidly attached to the rear frame (benchmark B).
    The printed saddle height (40.1 in) is only used as the point of the saddle force.
A5  Front assembly (128 lb: fork, wheel, handlebars). Its centre of mass lies 1.90 in
    *ahead of* the steer axis (the side of the front axle, whose offset from the axis is
    rF sin(lam) - c cos(lam) = 2.13 in) and 12.80 in above the front wheel centre measured
    along the steer axis (between the feet of the perpendiculars). Its inertias are about
    its centre of mass in steer-axis axes: x' perpendicular to the steer axis in the plane
    of symmetry (forward, up), y' = y, z' along the steer axis (down); they are rotated into
    the benchmark axes by lam about y.
A6  Wheels. The data gives only spin inertias. Front wheel: polar inertia IFyy as given;
    diametral inertia IFxx = IFyy / 2 (perpendicular-axis theorem for a planar wheel);
    mass from an assumed radius of gyration k = 0.75 rF (rim and tyre carry most of the
    mass of a wire-spoked motorcycle wheel; an assumption, not a measurement). Rear wheel:
    same size and tyre as the front (equal rolling radius and section width in the data),
    so the same mass; its polar inertia IRyy is the given 11.6 lb-in-s^2, which includes
    the effective engine spin inertia (as the data says), and its diametral inertia is
    IRxx = IRyy / 2 (the body R then carries wheel + engine spin as one planar rotor,
    which keeps its tensor physical; B absorbs the difference, A7).
    The lateral equations of the benchmark model depend on the wheels only through the
    spin inertias IRyy, IFyy and the totals of the rear (R + B) and front (H + F)
    assemblies, which A2-A5 fix; so A6 does not change the rigid-front results at all
    (tested), only how the twist compliance splits the front assembly.
A7  Rear frame B = (motorcycle + rider) - R - H - F, by the parallel-axis theorem, so the
    total mass, centre of mass and inertia (xx, yy, zz, xz) of the four bodies equal the
    data. IByy absorbs the engine's effective spin inertia put into IRyy (pitch does not
    enter the lateral equations), and IBxx, IBzz the part of IRxx that is engine.
    Front frame H = front assembly - F.
A8  Tyres (both, as the data): C_alpha = 0.101 /deg, C_gamma = 0.0115 /deg (lateral force
    per vertical load, the normalisation of bikestab's Tyre) -> per rad by 180/pi. The cubic
    cornering coefficient -0.00041 /deg^3 -> C_alpha3 = -0.00041 (180/pi)^3 /rad^3, read as
    the coefficient of alpha^3 in Fy/Fz (the sheet's name; the report's equation was not
    available); the linear model (eigenvalues) does not use it, time responses with
    tyres="cubic" do.
A9  Overturning moment: C_Mx = crown radius = half the tyre section width (5.10 in / 2 =
    0.0648 m), the estimate Doria & Roa (2017, Vehicle System Dynamics, doi:10.1080/
    00423114.2017.1403032, Tables 2-3) use for bicycle tyres (the contact point moves by
    the crown radius times the camber to the lean side, a toroidal tyre). Not checked for
    motorcycle tyres in a citable source (see "Sources checked").
A10 Aligning moment: C_Malpha = t_p C_alpha with an ASSUMED pneumatic trail t_p = 0.03 m
    (C_Malpha = 0.174 m/rad). No source for this value was confirmed; earlier versions
    cited Cossalter (2006, ch. 2) and Pacejka (2012, ch. 11) for "a few centimetres", but
    neither book was read. Twisting (camber) moment C_Mgamma = 0: the Calspan data gives
    none, and Sharp's (1971) tyre is taken to have none (side force from slip and camber
    with a lag; not confirmed from the paper itself, see "Sources checked").
A11 Relaxation: sigma_alpha = 0.2286 m (0.75 ft), sigma_gamma = 0.1 sigma_alpha (bikestab
    default). ASSUMED: earlier versions called 0.2286 m "the motorcycle tyre relaxation
    length in Sharp (1971)" from memory; Sharp (1971) does use a relaxation length, but its
    value there was not confirmed. Wobble depends on it strongly.
A12 Steering damper 0.59 in-lb per deg/s -> c_delta = 0.59 x 0.112984829 x 180/pi =
    3.8194 N m s/rad: from the Calspan data itself (not literature). Frame compliance (not
    in the data): the [compliance] table is ASSUMED, k_beta = 1.0e5 N m/rad, c_beta =
    50 N m s/rad, h_beta = 0.40 m (twist axis near the lower fork crown); no source for
    these values was confirmed. Sharp & Alstead (1980) treat this kind of compliance
    (their model (c): torsion at the steering head about an axis perpendicular to the
    steering axis); their stiffnesses were not read. The motorcycle study uses the
    compliant front only as a variant; the rigid front is primary.
A13 Aerodynamics (:func:`convert_aero`; off in the bundled vehicle, see A15): air density
    rho = 1.225 kg/m^3, the ISA sea-level value (ISO 2533:1975; ICAO Doc 7488), not in the
    data. Drag areas Cd A from the data: total 1.20 x 1193 in^2 = 0.9236 m^2, windshield
    1.00 x 500 in^2 = 0.3226 m^2. ASSUMED: the frontal area 1193 in^2 is the *total* and
    includes the windshield (issue #17 calls it the "total frontal area"; and the drag
    power 0.5 rho 0.9236 v^3 is 50 kW at 100 mph, while 0.9236 + 0.3226 m^2 would need 68 kW,
    more than the roughly 60 hp of the engine as remembered, NOT checked in a source: a
    plausibility argument only), so the windshield's drag acts on the front frame and the
    rest, 0.6011 m^2, on the rear frame. ASSUMED: the data's centre
    of pressure height (24 in) is that of the total drag, so the rear frame's part acts at
    the height that keeps the total drag's moment about the ground; its x is ASSUMED at
    the whole vehicle's centre of mass (the data gives no x).
A14 Windshield centre of pressure: 12 in ahead of the steer axis (perpendicular distance,
    data); its height is ASSUMED 45 in (1.143 m, about the middle of a fork-mounted
    fairing's windshield; not in the data). It is fixed in the front frame and turns with
    the fork.
A15 No lift and no pitching moment (cl_area = cm_volume = 0): the data gives none. The
    bundled vehicle file carries no [aero] table (its results stay those of the model
    without aerodynamics); :func:`electra_glide_aero` gives these values for
    ``Vehicle.with_aero``.
A16 Rider lean (:func:`electra_glide_rider_lean`; off in the bundled vehicle, as in
    Calspan's weave runs, which locked it): the leaning body is the whole rider of A4 (the
    third of Calspan's three rigid masses; mass, centre of mass and inertias as A4). The
    sheet gives no hinge height, lean stiffness or lean damping: the caller must choose
    them (the function has no defaults for them), and a study that uses them labels them
    as its own assumptions.

Sources checked (issue #7, in stored copies of public pages and code; nothing was read in
the original books or reports)
-------------------------------------------------------------------------------------
- Sharp, R. S. (1971). The stability and control of motorcycles. Journal of Mechanical
  Engineering Science 13(5), 316-329. Confirmed: the reference and the paper's first page
  (two rigid frames joined at the steering axis, restrained by a linear steering damper;
  rigid-disc wheels rolling without longitudinal slip; three alternative tyre
  assumptions). Not confirmed: its parameter values (Appendix 1), hence not 0.2286 m.
- Sharp, R. S., Alstead, C. J. (1980). The influence of structural flexibilities on the
  straight-running stability of motorcycles. Vehicle System Dynamics 9(6), 327-357,
  doi:10.1080/00423118008968629. Confirmed: reference and abstract (models with (a)
  lateral front-wheel compliance in the forks, (b) fork torsion, (c) torsion at the
  steering head about an axis perpendicular to the steering axis; four large production
  machines). Not confirmed: any stiffness value.
- Koenen, C. (1983). The dynamic behaviour of a motorcycle when running straight ahead and
  when cornering. Doctoral thesis, Delft University of Technology. Reference confirmed;
  contents not read.
- Sharp, R. S., Evangelou, S., Limebeer, D. J. N. (2004). Advances in the modelling of
  motorcycle dynamics. Multibody System Dynamics 12, 251-283. Reference and abstract
  confirmed (Magic Formula motorcycle tyre parameters identified for contemporary tyres;
  frame flexibility important); no value from it is used.
- Cossalter, V. (2006). Motorcycle Dynamics, 2nd ed.; Pacejka, H. B. (2012). Tire and
  Vehicle Dynamics, 3rd ed., Butterworth-Heinemann. Neither was read; no value here
  comes from them. An uncitable transcription of Cossalter's Table 7.2 (a sport-touring
  motorcycle), seen in a public code index without its repository, lists per-unit-load
  stiffnesses cornering 16.0/14.5 1/rad, self-aligning 0.2 m/rad, twisting 0.015/0.018
  m/rad (front/rear), cross-section radii 0.064/0.078 m, a fork bending stiffness of
  38 kN m/rad and a steering damper of 1.0 N m s/rad: a lead to check in the book,
  not a source.
- Spierings, P. T. J. (1981), on front fork flexibility: not found.
"""

from __future__ import annotations

import math
from importlib import resources
from typing import TYPE_CHECKING, Any

from bikestab.loading import parse_toml

if TYPE_CHECKING:
    from bikestab.aero import Aero
    from bikestab.rider_lean import RiderLean

#: The bundled data sheet (US units, as printed).
SHEET = resources.files("bikestab") / "data" / "calspan" / "electra_glide.toml"

IN = 0.0254  # m
LB = 0.45359237  # kg (of mass, for a weight in lb)
LBIN2 = 0.112984829  # kg m^2 per lb-in-s^2
INLB = 0.112984829  # N m per in-lb
DEG = math.pi / 180.0

#: Assumed values that the data lacks (see A6, A10-A12).
WHEEL_GYRATION_RATIO = 0.75
PNEUMATIC_TRAIL = 0.03
SIGMA_ALPHA = 0.2286
K_BETA, C_BETA, H_BETA = 1.0e5, 50.0, 0.40
#: Air density [kg/m^3]: ISA sea level (ISO 2533:1975), A13.
RHO = 1.225
#: ASSUMED height of the windshield's centre of pressure [in] (A14).
WINDSHIELD_CP_HEIGHT_IN = 45.0


def load_sheet() -> dict[str, Any]:
    """The bundled Calspan data sheet as a dict (US units, keys as in the file).

    The sheet is Roland (1973), "Simulation study of motorcycle stability at high speed",
    Figure 3: the standard configuration of the Harley-Davidson Electra-Glide.

    Returns
    -------
    dict of str to Any
        Key -> value as printed, the unit in the key's suffix (``_in`` [in], ``_lb``
        [lb weight], ``_deg`` [deg], ``_percent`` [%]; inertias [lb-in-s^2], damping
        [in-lb per deg/s]).

    Examples
    --------
    >>> d = load_sheet()
    >>> d["wheelbase_in"], d["caster_angle_deg"], d["trail_in"]
    (61.5, 30.7, 5.36)
    """
    return parse_toml(SHEET.read_text(encoding="utf-8"), "the bundled Calspan data sheet")


def shift(m: float, x: float, z: float) -> list[float]:
    """Parallel-axis terms (xx, yy, zz, xz tensor entry) of a mass m at (x, z).

    ``[m z^2, m (x^2 + z^2), m x^2, -m x z]`` for a point in the plane of symmetry (y = 0),
    the product as the benchmark's tensor entry ``Ixz = -int x z dm`` (Meijaard et al. 2007,
    doi:10.1098/rspa.2007.1857).

    Parameters
    ----------
    m : float
        Mass [kg].
    x, z : float
        Position of the mass in benchmark axes (x forward, z down) [m].

    Returns
    -------
    list of float
        ``[Ixx, Iyy, Izz, Ixz]`` to add to an inertia about the centre of mass [kg m^2].

    Examples
    --------
    >>> shift(2.0, 1.0, -0.5)
    [0.5, 2.5, 2.0, 1.0]
    """
    return [m * z * z, m * (x * x + z * z), m * x * x, -m * x * z]


def rotate_steer(ixx: float, iyy: float, izz: float, ixz: float, lam: float) -> list[float]:
    """Tensor in steer axes -> benchmark axes (assumption A5 of the module).

    Steer axes: x' forward-up perpendicular to the steer axis, y' = y, z' along the steer
    axis, down. ``I = R I' R^T`` with the columns of R ``e1 = (cos lam, -sin lam)`` and
    ``e3 = (sin lam, cos lam)`` in the (x, z) plane.

    Parameters
    ----------
    ixx, iyy, izz, ixz : float
        Inertia entries in steer axes, the product as a tensor entry [kg m^2].
    lam : float
        Steer-axis tilt from vertical (caster angle) [rad].

    Returns
    -------
    list of float
        ``[Ixx, Iyy, Izz, Ixz]`` in benchmark axes [kg m^2].

    Examples
    --------
    >>> import math
    >>> [round(x, 4) for x in rotate_steer(1.0, 2.0, 3.0, 0.0, math.radians(30))]
    [1.5, 2.0, 2.5, 0.866]
    """
    c, s = math.cos(lam), math.sin(lam)
    return [
        ixx * c * c + izz * s * s + 2 * ixz * c * s,
        iyy,
        ixx * s * s + izz * c * c - 2 * ixz * c * s,
        (izz - ixx) * c * s + ixz * (c * c - s * s),
    ]


def convert(d: dict, product_sign: float = -1.0) -> dict:
    """The four benchmark bodies, tyre, compliance and damper from the Calspan data.

    Converts Roland (1973, Figure 3) into the bodies R, B, H, F of Meijaard et al. (2007,
    doi:10.1098/rspa.2007.1857) and the tyre of Doria & Roa (2017,
    doi:10.1080/00423114.2017.1403032) under assumptions A1-A12 of the module (the
    aerodynamics, A13-A15, are :func:`convert_aero`'s).

    Parameters
    ----------
    d : dict
        The data sheet in US units, keys as in :func:`load_sheet`.
    product_sign : float, default -1.0
        Multiplies the Calspan products of inertia to give the benchmark's tensor entries:
        -1 under assumption A3, +1 for the opposite convention.

    Returns
    -------
    dict
        ``bike`` (flat benchmark names, SI: [m], [kg], [kg m^2], [rad]), ``tyre``
        (:data:`bikestab.tyres.TYRE_NAMES`, the same for both wheels), ``compliance``
        (``k_beta`` [N m/rad], ``c_beta`` [N m s/rad], ``h_beta`` [m]), ``c_delta``
        [N m s/rad], ``whole`` (the data's totals ``m`` [kg], ``x``, ``z`` [m] and
        ``inertia`` ``[xx, yy, zz, xz]`` [kg m^2], for the checks), ``front_assembly`` (the
        same for the front assembly) and ``saddle`` (``x``, ``z`` [m] of the saddle point).

    Examples
    --------
    >>> conv = convert(load_sheet())
    >>> round(conv["bike"]["w"], 4), round(conv["c_delta"], 4)   # 61.50 in; 0.59 in-lb/(deg/s)
    (1.5621, 3.8194)
    >>> round(conv["whole"]["m"], 3), round(conv["tyre"]["C_alpha"], 3)  # [kg], [1/rad]
    (458.128, 5.787)
    >>> round(conv["bike"]["IBxz"], 4), round(convert(load_sheet(), product_sign=1.0)["bike"]["IBxz"], 4)
    (-7.8047, -9.8674)
    """
    w = d["wheelbase_in"] * IN
    lam = d["caster_angle_deg"] * DEG
    c = d["trail_in"] * IN
    r_r = d["rear_rolling_radius_in"] * IN
    r_f = d["front_rolling_radius_in"] * IN

    # A2, A4: motorcycle and rider, each about its own centre of mass.
    m_m = d["total_weight_motorcycle_lb"] * LB
    x_m, z_m = d["front_weight_fraction_percent"] / 100 * w, -d["cg_height_motorcycle_in"] * IN
    i_m = [
        d["roll_inertia_motorcycle"] * LBIN2,
        d["pitch_inertia_motorcycle"] * LBIN2,
        d["yaw_inertia_motorcycle"] * LBIN2,
        product_sign * d["roll_yaw_product_motorcycle"] * LBIN2,
    ]
    m_p = d["rider_weight_lb"] * LB
    x_p, z_p = d["rider_weight_portion_front_percent"] / 100 * w, -d["rider_cg_height_in"] * IN
    i_p = [
        d["rider_roll_inertia"] * LBIN2,
        d["rider_pitch_inertia"] * LBIN2,
        d["rider_yaw_inertia"] * LBIN2,
        product_sign * d["rider_roll_yaw_product"] * LBIN2,
    ]

    # A5: front assembly position from the steer axis.
    s, co = math.sin(lam), math.cos(lam)
    e1 = (co, -s)  # perpendicular to the steer axis, forward and up
    e3 = (s, co)  # along the steer axis, down and forward
    ground = (w + c, 0.0)
    wheel = (w, -r_f)
    along_wheel = (wheel[0] - ground[0]) * e3[0] + (wheel[1] - ground[1]) * e3[1]
    along_cg = along_wheel - d["front_assembly_cg_to_wheel_centre_along_steer_axis_in"] * IN
    off_cg = d["front_assembly_cg_offset_from_steer_axis_in"] * IN
    x_a = ground[0] + along_cg * e3[0] + off_cg * e1[0]
    z_a = ground[1] + along_cg * e3[1] + off_cg * e1[1]
    m_a = d["front_assembly_weight_lb"] * LB
    i_a = rotate_steer(
        d["front_assembly_roll_inertia"] * LBIN2,
        d["front_assembly_pitch_inertia"] * LBIN2,
        d["front_assembly_yaw_inertia_about_steer_axis"] * LBIN2,
        product_sign * d["front_assembly_roll_yaw_product"] * LBIN2,
        lam,
    )

    # A6: wheels.
    i_fyy = d["front_wheel_spin_inertia"] * LBIN2
    i_ryy = d["rear_wheel_spin_inertia"] * LBIN2
    m_f = i_fyy / (WHEEL_GYRATION_RATIO * r_f) ** 2
    i_fxx = i_fyy / 2
    m_r, i_rxx = m_f, i_ryy / 2

    # A7: front frame H = assembly - F; rear frame B = whole - R - H - F (about the origin).
    def about_origin(m: float, x: float, z: float, i: list[float]) -> list[float]:
        return [a + b for a, b in zip(i, shift(m, x, z), strict=True)]

    m_h = m_a - m_f
    x_h = (m_a * x_a - m_f * w) / m_h
    z_h = (m_a * z_a + m_f * r_f) / m_h
    i_f_own = [i_fxx, i_fyy, i_fxx, 0.0]
    h_origin = [
        a - f for a, f in zip(about_origin(m_a, x_a, z_a, i_a), about_origin(m_f, w, -r_f, i_f_own), strict=True)
    ]
    i_h = [a - b for a, b in zip(h_origin, shift(m_h, x_h, z_h), strict=True)]

    m_t = m_m + m_p
    x_t, z_t = (m_m * x_m + m_p * x_p) / m_t, (m_m * z_m + m_p * z_p) / m_t
    t_origin = [a + b for a, b in zip(about_origin(m_m, x_m, z_m, i_m), about_origin(m_p, x_p, z_p, i_p), strict=True)]
    i_t = [a - b for a, b in zip(t_origin, shift(m_t, x_t, z_t), strict=True)]
    r_origin = about_origin(m_r, 0.0, -r_r, [i_rxx, i_ryy, i_rxx, 0.0])
    f_origin = about_origin(m_f, w, -r_f, i_f_own)
    m_b = m_t - m_r - m_h - m_f
    x_b = (m_t * x_t - m_h * x_h - m_f * w) / m_b
    z_b = (m_t * z_t + m_r * r_r - m_h * z_h + m_f * r_f) / m_b
    b_origin = [t - r - h - f for t, r, h, f in zip(t_origin, r_origin, h_origin, f_origin, strict=True)]
    i_b = [a - b for a, b in zip(b_origin, shift(m_b, x_b, z_b), strict=True)]

    bike = {
        "w": w, "c": c, "lam": lam, "g": 9.81,
        "rR": r_r, "mR": m_r, "IRxx": i_rxx, "IRyy": i_ryy,
        "xB": x_b, "zB": z_b, "mB": m_b, "IBxx": i_b[0], "IByy": i_b[1], "IBzz": i_b[2], "IBxz": i_b[3],
        "xH": x_h, "zH": z_h, "mH": m_h, "IHxx": i_h[0], "IHyy": i_h[1], "IHzz": i_h[2], "IHxz": i_h[3],
        "rF": r_f, "mF": m_f, "IFxx": i_fxx, "IFyy": i_fyy,
    }  # fmt: skip
    c_alpha = d["cornering_coefficient_per_deg"] / DEG
    tyre = {
        "C_alpha": c_alpha,
        "C_gamma": d["camber_coefficient_per_deg"] / DEG,
        "C_Malpha": PNEUMATIC_TRAIL * c_alpha,
        "C_Mgamma": 0.0,
        "C_Mx": d["tyre_section_width_in"] * IN / 2,
        "sigma_alpha": SIGMA_ALPHA,
        "sigma_gamma": 0.1 * SIGMA_ALPHA,
        "C_alpha3": d["cornering_cubic_coefficient_per_deg3"] / DEG**3,
    }
    return {
        "bike": bike,
        "tyre": tyre,
        "compliance": {"k_beta": K_BETA, "c_beta": C_BETA, "h_beta": H_BETA},
        "c_delta": d["steering_viscous_damping_in_lb_per_deg_per_s"] * INLB / DEG,
        "whole": {"m": m_t, "x": x_t, "z": z_t, "inertia": i_t},
        "front_assembly": {"m": m_a, "x": x_a, "z": z_a, "inertia": i_a},
        "saddle": {"x": x_p, "z": -d["saddle_height_in"] * IN},
    }


def convert_aero(d: dict) -> dict[str, float]:
    """The aerodynamic parameters of :class:`bikestab.aero.Aero` from the Calspan data (A13-A15).

    Parameters
    ----------
    d : dict
        The data sheet in US units, keys as in :func:`load_sheet`.

    Returns
    -------
    dict of str to float
        ``rho`` [kg/m^3], ``cd_area`` [m^2] and centre of pressure ``x``, ``z`` [m] of the
        rear frame's part, ``windshield_cd_area`` [m^2], ``windshield_x``,
        ``windshield_z`` [m], ``cl_area`` = ``cm_volume`` = 0.

    Examples
    --------
    >>> a = convert_aero(load_sheet())
    >>> round(a["cd_area"] + a["windshield_cd_area"], 4), round(a["windshield_cd_area"], 4)  # 1.2 x 1193, 500 in^2
    (0.9236, 0.3226)
    >>> round(a["windshield_z"] / IN, 2)
    -45.0
    """
    conv = convert(d)
    bike = conv["bike"]
    w, c, lam = bike["w"], bike["c"], bike["lam"]
    total = d["aero_drag_coefficient"] * d["frontal_area_in2"] * IN * IN
    shield = d["windshield_drag_coefficient"] * d["windshield_area_in2"] * IN * IN
    body = total - shield
    h_total = d["centre_of_pressure_height_in"] * IN
    h_w = WINDSHIELD_CP_HEIGHT_IN * IN
    h_body = (total * h_total - shield * h_w) / body  # keeps the total's moment (A13)
    ahead = d["windshield_centre_of_pressure_ahead_of_steer_axis_in"] * IN
    # distance ahead of the steer axis: (x - w - c) cos(lam) - z sin(lam), z = -h_w (A14)
    x_w = w + c + (ahead - h_w * math.sin(lam)) / math.cos(lam)
    return {
        "rho": RHO, "cd_area": body, "x": conv["whole"]["x"], "z": -h_body,
        "windshield_cd_area": shield, "windshield_x": x_w, "windshield_z": -h_w,
        "cl_area": 0.0, "cm_volume": 0.0,
    }  # fmt: skip


def electra_glide_aero() -> Aero:
    """The Electra-Glide's aerodynamics from the bundled data sheet (A13-A15).

    Returns
    -------
    Aero
        For ``Vehicle.named("electra_glide").with_aero(...)`` (the bundled vehicle has none).

    Examples
    --------
    >>> a = electra_glide_aero()
    >>> round(a.rho, 3), round(a.cd_area, 4), a.cl_area
    (1.225, 0.601, 0.0)
    """
    from bikestab.aero import Aero

    return Aero.from_dict(convert_aero(load_sheet()))


def electra_glide_rider_lean(hinge_height: float, stiffness: float, damping: float) -> RiderLean:
    """The Electra-Glide's rider as a leaning body (A16): the sheet's rider on a hinge.

    Parameters
    ----------
    hinge_height : float
        Height of the hinge axis above the ground [m] (not in the sheet: the caller's
        assumption).
    stiffness : float
        Lean stiffness of the hinge [N m/rad], >= 0 (not in the sheet).
    damping : float
        Lean damping of the hinge [N m s/rad], >= 0 (not in the sheet).

    Returns
    -------
    RiderLean
        The 220 lb rider of A4 (mass, centre of mass ``x = 0.26 w``, ``z = -40 in``,
        inertias about it), for ``Vehicle.named("electra_glide").with_rider_lean(...)``.

    Examples
    --------
    >>> r = electra_glide_rider_lean(0.7, 2000.0, 100.0)
    >>> round(r.mass, 2), round(-r.z, 3), round(r.ixx, 3)
    (99.79, 1.016, 5.649)
    """
    from bikestab.rider_lean import RiderLean

    d = load_sheet()
    w = d["wheelbase_in"] * IN
    return RiderLean(
        mass=d["rider_weight_lb"] * LB,
        x=d["rider_weight_portion_front_percent"] / 100 * w,
        z=-d["rider_cg_height_in"] * IN,
        ixx=d["rider_roll_inertia"] * LBIN2,
        iyy=d["rider_pitch_inertia"] * LBIN2,
        izz=d["rider_yaw_inertia"] * LBIN2,
        ixz=-d["rider_roll_yaw_product"] * LBIN2,
        hinge_height=hinge_height,
        stiffness=stiffness,
        damping=damping,
    )
