//! Parameter types: the benchmark bicycle, tyres and front-frame compliance, with
//! validation that runs before any computation.
//!
//! Names and conventions are those of Meijaard, Papadopoulos, Ruina & Schwab (2007),
//! "Linearized dynamics equations for the balance and steer of a bicycle: a benchmark
//! and review", Proc. R. Soc. A 463, 1955-1982, doi:10.1098/rspa.2007.1857, Table 1:
//! x forward, y right, z down, origin at the rear contact point; bodies R (rear wheel),
//! B (rear frame with rigid rider), H (front frame), F (front wheel); inertias about each
//! body's centre of mass. Tyre and compliance names follow Doria & Roa (2017),
//! doi:10.1080/00423114.2017.1403032.

#![allow(non_snake_case)]

use crate::error::{BikestabError, Result};

/// Generates a parameter struct with named `f64` fields, its ordered name list and
/// name-based access, so Python dictionaries and study factors map onto fields by the
/// literature's names without hand-written tables.
macro_rules! named_params {
    ($(#[$meta:meta])* $ty:ident { $($(#[$fmeta:meta])* $field:ident),+ $(,)? }) => {
        named_params! { $(#[$meta])* $ty { $($(#[$fmeta])* $field),+ } extra {} }
    };
    ($(#[$meta:meta])* $ty:ident { $($(#[$fmeta:meta])* $field:ident),+ $(,)? }
     extra { $($(#[$emeta:meta])* $efield:ident = $edefault:expr),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $ty {
            $($(#[$fmeta])* pub $field: f64,)+
            $($(#[$emeta])* pub $efield: f64,)*
        }

        impl $ty {
            /// Parameter names in storage order.
            pub const NAMES: &'static [&'static str] = &[$(stringify!($field)),+];

            /// Value of the parameter called `name`, if there is one.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($field) => Some(self.$field),)+
                    _ => None,
                }
            }

            /// Set the parameter called `name` (no validation; call `validate`).
            pub fn set(&mut self, name: &str, value: f64) -> Result<()> {
                match name {
                    $(stringify!($field) => { self.$field = value; Ok(()) })+
                    _ => Err(BikestabError::UnknownParameter {
                        name: name.to_string(),
                        allowed: Self::NAMES.join(", "),
                    }),
                }
            }

            /// All values in the order of [`Self::NAMES`].
            pub fn to_vec(&self) -> Vec<f64> {
                vec![$(self.$field),+]
            }

            /// Build from values in the order of [`Self::NAMES`], then validate.
            pub fn from_slice(values: &[f64]) -> Result<Self> {
                if values.len() != Self::NAMES.len() {
                    return Err(BikestabError::Shape(format!(
                        "{} needs {} values ({}), got {}",
                        stringify!($ty),
                        Self::NAMES.len(),
                        Self::NAMES.join(", "),
                        values.len()
                    )));
                }
                let mut it = values.iter().copied();
                let p = Self {
                    $($field: it.next().unwrap_or(f64::NAN),)+
                    $($efield: $edefault,)*
                };
                p.validate()?;
                Ok(p)
            }
        }
    };
}

named_params! {
    /// The 25 benchmark parameters of Meijaard et al. (2007), Table 1, plus gravity `g`.
    /// SI units, angles in rad; `lam` is the steer-axis tilt from vertical, `c` the trail,
    /// `w` the wheelbase; `x*`, `z*` centre of mass coordinates of body B and H;
    /// inertia tensors about the body centre of mass (wheels: `Ixx = Izz`).
    Bicycle {
        /// Wheelbase w \[m\].
        w,
        /// Trail c \[m\].
        c,
        /// Steer axis tilt lambda from vertical \[rad\].
        lam,
        /// Gravity g [m/s^2].
        g,
        /// Rear wheel radius \[m\].
        rR,
        /// Rear wheel mass \[kg\].
        mR,
        /// Rear wheel diametral inertia [kg m^2].
        IRxx,
        /// Rear wheel polar (spin) inertia [kg m^2].
        IRyy,
        /// Rear frame centre of mass x \[m\].
        xB,
        /// Rear frame centre of mass z \[m\] (negative: above ground).
        zB,
        /// Rear frame mass \[kg\].
        mB,
        /// Rear frame inertia xx [kg m^2].
        IBxx,
        /// Rear frame inertia yy [kg m^2].
        IByy,
        /// Rear frame inertia zz [kg m^2].
        IBzz,
        /// Rear frame inertia xz [kg m^2].
        IBxz,
        /// Front frame centre of mass x \[m\].
        xH,
        /// Front frame centre of mass z \[m\].
        zH,
        /// Front frame mass \[kg\].
        mH,
        /// Front frame inertia xx [kg m^2].
        IHxx,
        /// Front frame inertia yy [kg m^2].
        IHyy,
        /// Front frame inertia zz [kg m^2].
        IHzz,
        /// Front frame inertia xz [kg m^2].
        IHxz,
        /// Front wheel radius \[m\].
        rF,
        /// Front wheel mass \[kg\].
        mF,
        /// Front wheel diametral inertia [kg m^2].
        IFxx,
        /// Front wheel polar (spin) inertia [kg m^2].
        IFyy,
    }
    extra {
        /// Triangle tolerance \[kg m^2\], not a parameter (not in `NAMES`, 0 unless set):
        /// the largest excess `I_i - (I_j + I_k)` of a principal moment over the sum of the
        /// other two that [`Bicycle::validate`] accepts, for measured inertias whose
        /// violation lies within measurement error. `f64::INFINITY`: inertias that need not
        /// be a rigid body's (no triangle inequality, each tensor positive semidefinite;
        /// every model then checks that its mass matrix is positive definite). The values
        /// are never changed.
        triangle_tolerance = 0.0,
    }
}

named_params! {
    /// Linear tyre coefficients normalised by the static vertical load Fz of the tyre
    /// (DESIGN.md, "Extended"; Doria & Roa 2017, Table 4):
    /// `Fy = Fz (C_alpha a' + C_gamma g')`, `Mz = Fz (-C_Malpha a' + C_Mgamma g')`,
    /// `Mx = -Fz C_Mx g`, relaxation `(sigma/v) d(a')/dt + a' = a`.
    Tyre {
        /// Cornering stiffness [1/rad].
        C_alpha,
        /// Camber stiffness [1/rad].
        C_gamma,
        /// Self-aligning moment stiffness [m/rad].
        C_Malpha,
        /// Twisting moment (camber) stiffness [m/rad].
        C_Mgamma,
        /// Overturning couple stiffness, the crown radius [m/rad].
        C_Mx,
        /// Relaxation length of the slip angle \[m\].
        sigma_alpha,
        /// Relaxation length of the camber angle \[m\] (default 0.1 sigma_alpha).
        sigma_gamma,
    }
}

named_params! {
    /// Lumped lateral compliance of frame, fork and wheel: a twist joint between front
    /// frame H and front wheel F whose axis lies in the plane of symmetry, perpendicular
    /// to the steer axis, through the point `h_beta` above the front wheel centre.
    Compliance {
        /// Torsional stiffness about the twist axis [N m/rad].
        k_beta,
        /// Torsional damping about the twist axis [N m s/rad].
        c_beta,
        /// Height of the twist axis above the front wheel centre \[m\].
        h_beta,
    }
}

fn check_finite(name: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(BikestabError::invalid(
            name,
            value,
            "must be a finite number",
        ))
    }
}

/// Largest magnitude accepted for a bicycle parameter in SI units (m, kg, kg m^2, m/s^2):
/// far beyond any vehicle, small enough that products of parameters in the matrices of
/// Meijaard et al. (2007) cannot overflow (their entries are at most cubic in them).
pub const MAX_BICYCLE_MAGNITUDE: f64 = 1e6;

/// Smallest accepted length and mass of a bicycle (`w`, `rR`, `rF`, the four masses):
/// below it the mass matrix is singular to working precision.
pub const MIN_BICYCLE_SIZE: f64 = 1e-6;

/// Largest accepted tyre coefficient, relaxation length, twist stiffness or damping:
/// far beyond the nonholonomic limit (`C_alpha = 1e6`, `k_beta = 1e9`), with room for
/// the state matrix's products of them.
pub const MAX_EXTENDED_MAGNITUDE: f64 = 1e12;

fn check_range(name: &str, value: f64, lo: f64, hi: f64, what: &str) -> Result<()> {
    check_finite(name, value)?;
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(BikestabError::invalid(
            name,
            value,
            format!("{what} must lie in [{lo:e}, {hi:e}]"),
        ))
    }
}

fn check_positive(name: &str, value: f64) -> Result<()> {
    check_finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, value, "must be > 0"))
    }
}

fn check_nonnegative(name: &str, value: f64) -> Result<()> {
    check_finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(BikestabError::invalid(name, value, "must be >= 0"))
    }
}

/// Check that the symmetric tensor `[[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]` is positive
/// definite and that its principal moments satisfy the triangle inequalities
/// (each at most the sum of the other two), as every rigid body's must.
pub fn check_inertia(body: &str, xx: f64, yy: f64, zz: f64, xz: f64) -> Result<()> {
    check_inertia_within(body, xx, yy, zz, xz, 0.0)
}

/// [`check_inertia`] accepting a principal moment that exceeds the sum of the other two by
/// at most `tolerance` \[kg m^2\] (`I_i <= I_j + I_k + tolerance`; measured inertias whose
/// violation is within measurement error). Positive definiteness is required for a finite
/// `tolerance`; an infinite one (inertias that need not be a rigid body's) checks no
/// triangle inequality and requires only positive semidefiniteness (principal moments
/// `>= 0`, as a kinetic energy `w . I w / 2 >= 0` needs).
pub fn check_inertia_within(
    body: &str,
    xx: f64,
    yy: f64,
    zz: f64,
    xz: f64,
    tolerance: f64,
) -> Result<()> {
    let name = format!("{body} inertia");
    if tolerance == f64::INFINITY {
        if !(xx >= 0.0 && yy >= 0.0 && zz >= 0.0 && xx * zz - xz * xz >= 0.0) {
            return Err(BikestabError::invalid(
                name,
                xx * zz - xz * xz,
                format!(
                    "the tensor (Ixx={xx}, Iyy={yy}, Izz={zz}, Ixz={xz}) must be positive \
                     semidefinite: Ixx, Iyy, Izz >= 0 and Ixx*Izz - Ixz^2 >= 0 (value shown: \
                     Ixx*Izz - Ixz^2)"
                ),
            ));
        }
        return Ok(());
    }
    if !(xx > 0.0 && yy > 0.0 && zz > 0.0 && xx * zz - xz * xz > 0.0) {
        return Err(BikestabError::invalid(
            name,
            xx * zz - xz * xz,
            format!(
                "the tensor (Ixx={xx}, Iyy={yy}, Izz={zz}, Ixz={xz}) must be positive definite: \
                 Ixx, Iyy, Izz > 0 and Ixx*Izz - Ixz^2 > 0 (value shown: Ixx*Izz - Ixz^2)"
            ),
        ));
    }
    // Principal moments: Iyy and the eigenvalues of the x-z block.
    let mean = 0.5 * (xx + zz);
    let rad = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
    let p = [mean + rad, mean - rad, yy];
    let slack = 1e-9 * (p[0] + p[1] + p[2]) + tolerance;
    for i in 0..3 {
        let others = p[(i + 1) % 3] + p[(i + 2) % 3];
        if p[i] > others + slack {
            let allowed = if tolerance > 0.0 {
                format!(" by more than the triangle tolerance {tolerance:e} kg m^2")
            } else {
                String::new()
            };
            return Err(BikestabError::invalid(
                name,
                p[i],
                format!(
                    "principal moments [{:.6e}, {:.6e}, {:.6e}] violate the triangle \
                     inequality{allowed}: {:.6e} exceeds the sum of the other two by {:.4e} kg m^2",
                    p[0],
                    p[1],
                    p[2],
                    p[i],
                    p[i] - others
                ),
            ));
        }
    }
    Ok(())
}

impl Bicycle {
    /// The benchmark bicycle of Meijaard et al. (2007), Table 1.
    pub fn benchmark() -> Self {
        Self {
            w: 1.02,
            c: 0.08,
            lam: std::f64::consts::PI / 10.0,
            g: 9.81,
            rR: 0.3,
            mR: 2.0,
            IRxx: 0.0603,
            IRyy: 0.12,
            xB: 0.3,
            zB: -0.9,
            mB: 85.0,
            IBxx: 9.2,
            IByy: 11.0,
            IBzz: 2.8,
            IBxz: 2.4,
            xH: 0.9,
            zH: -0.7,
            mH: 4.0,
            IHxx: 0.05892,
            IHyy: 0.06,
            IHzz: 0.00708,
            IHxz: -0.00756,
            rF: 0.35,
            mF: 3.0,
            IFxx: 0.1405,
            IFyy: 0.28,
            triangle_tolerance: 0.0,
        }
    }

    /// Validate every field: finite values of magnitude at most [`MAX_BICYCLE_MAGNITUDE`];
    /// `w`, radii and masses in [[`MIN_BICYCLE_SIZE`], [`MAX_BICYCLE_MAGNITUDE`]]; `g >= 0`;
    /// `|lam| < pi/2`; every inertia tensor positive definite with principal moments
    /// satisfying the triangle inequalities.
    ///
    /// The triangle inequalities allow an excess of [`Bicycle::triangle_tolerance`]
    /// (in `[0, MAX_BICYCLE_MAGNITUDE]`, or infinite: no triangle inequality, tensors
    /// positive semidefinite; see [`check_inertia_within`]).
    pub fn validate(&self) -> Result<()> {
        let tol = self.triangle_tolerance;
        if tol != f64::INFINITY {
            check_range(
                "triangle_tolerance",
                tol,
                0.0,
                MAX_BICYCLE_MAGNITUDE,
                "the triangle tolerance (kg m^2, or inf: inertias need not be a rigid body's)",
            )?;
        }
        for (name, value) in Self::NAMES.iter().zip(self.to_vec()) {
            check_finite(name, value)?;
            if value.abs() > MAX_BICYCLE_MAGNITUDE {
                return Err(BikestabError::invalid(
                    *name,
                    value,
                    format!("|value| must be <= {MAX_BICYCLE_MAGNITUDE:e} (SI units)"),
                ));
            }
        }
        for (name, value) in [
            ("w", self.w),
            ("rR", self.rR),
            ("rF", self.rF),
            ("mR", self.mR),
            ("mB", self.mB),
            ("mH", self.mH),
            ("mF", self.mF),
        ] {
            check_positive(name, value)?;
            check_range(
                name,
                value,
                MIN_BICYCLE_SIZE,
                MAX_BICYCLE_MAGNITUDE,
                "lengths (m) and masses (kg)",
            )?;
        }
        check_nonnegative("g", self.g)?;
        if self.lam.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(BikestabError::invalid(
                "lam",
                self.lam,
                "steer axis tilt must satisfy |lam| < pi/2 rad",
            ));
        }
        check_inertia_within(
            "rear_wheel (IRxx, IRyy)",
            self.IRxx,
            self.IRyy,
            self.IRxx,
            0.0,
            tol,
        )?;
        check_inertia_within(
            "rear_frame (IBxx, IByy, IBzz, IBxz)",
            self.IBxx,
            self.IByy,
            self.IBzz,
            self.IBxz,
            tol,
        )?;
        check_inertia_within(
            "front_frame (IHxx, IHyy, IHzz, IHxz)",
            self.IHxx,
            self.IHyy,
            self.IHzz,
            self.IHxz,
            tol,
        )?;
        check_inertia_within(
            "front_wheel (IFxx, IFyy)",
            self.IFxx,
            self.IFyy,
            self.IFxx,
            0.0,
            tol,
        )?;
        Ok(())
    }

    /// [`Bicycle::from_slice`] with a [`Bicycle::triangle_tolerance`] \[kg m^2\], validated.
    pub fn from_slice_with_tolerance(values: &[f64], triangle_tolerance: f64) -> Result<Self> {
        let mut b = Self::from_slice_unvalidated(values)?;
        b.triangle_tolerance = triangle_tolerance;
        b.validate()?;
        Ok(b)
    }

    fn from_slice_unvalidated(values: &[f64]) -> Result<Self> {
        if values.len() != Self::NAMES.len() {
            return Self::from_slice(values);
        }
        let mut b = Self::benchmark();
        for (name, v) in Self::NAMES.iter().zip(values) {
            b.set(name, *v)?;
        }
        Ok(b)
    }

    /// Total mass \[kg\].
    pub fn total_mass(&self) -> f64 {
        self.mR + self.mB + self.mH + self.mF
    }

    /// Centre of mass (x, z) of the whole vehicle \[m\], Meijaard et al. (2007) eq. (A 5).
    pub fn centre_of_mass(&self) -> (f64, f64) {
        let mt = self.total_mass();
        let xt = (self.xB * self.mB + self.xH * self.mH + self.w * self.mF) / mt;
        let zt =
            (-self.rR * self.mR + self.zB * self.mB + self.zH * self.mH - self.rF * self.mF) / mt;
        (xt, zt)
    }

    /// Static vertical loads (rear, front) on the tyres \[N\], from the whole vehicle's
    /// centre of mass: `Fz_f = m g x_t / w`, `Fz_r = m g (w - x_t) / w`.
    pub fn static_loads(&self) -> (f64, f64) {
        let mt = self.total_mass();
        let (xt, _) = self.centre_of_mass();
        let front = mt * self.g * xt / self.w;
        (mt * self.g - front, front)
    }
}

impl Tyre {
    /// Nominal values of Doria & Roa (2017), Table 4, with `sigma_gamma = 0.1 sigma_alpha`.
    pub fn nominal() -> Self {
        Self {
            C_alpha: 12.753,
            C_gamma: 1.149,
            C_Malpha: 0.312,
            C_Mgamma: 0.0520,
            C_Mx: 0.0151,
            sigma_alpha: 0.075,
            sigma_gamma: 0.0075,
        }
    }

    /// Validate: stiffnesses in [0, [`MAX_EXTENDED_MAGNITUDE`]], relaxation lengths in
    /// [1e-12, [`MAX_EXTENDED_MAGNITUDE`]] m, all finite.
    pub fn validate(&self) -> Result<()> {
        for (name, value) in [
            ("C_alpha", self.C_alpha),
            ("C_gamma", self.C_gamma),
            ("C_Malpha", self.C_Malpha),
            ("C_Mgamma", self.C_Mgamma),
            ("C_Mx", self.C_Mx),
        ] {
            check_nonnegative(name, value)?;
            check_range(
                name,
                value,
                0.0,
                MAX_EXTENDED_MAGNITUDE,
                "tyre coefficients",
            )?;
        }
        for (name, value) in [
            ("sigma_alpha", self.sigma_alpha),
            ("sigma_gamma", self.sigma_gamma),
        ] {
            check_positive(name, value)?;
            check_range(
                name,
                value,
                1e-12,
                MAX_EXTENDED_MAGNITUDE,
                "relaxation lengths (m)",
            )?;
        }
        Ok(())
    }
}

impl Compliance {
    /// Nominal values of Doria & Roa (2017), Table 4.
    pub fn nominal() -> Self {
        Self {
            k_beta: 2800.0,
            c_beta: 25.0,
            h_beta: 0.32,
        }
    }

    /// Validate: `0 < k_beta <= 1e12`, `0 <= c_beta <= 1e12`, `|h_beta| <= 1e6` m.
    pub fn validate(&self) -> Result<()> {
        check_positive("k_beta", self.k_beta)?;
        check_range(
            "k_beta",
            self.k_beta,
            0.0,
            MAX_EXTENDED_MAGNITUDE,
            "twist stiffness (N m/rad)",
        )?;
        check_nonnegative("c_beta", self.c_beta)?;
        check_range(
            "c_beta",
            self.c_beta,
            0.0,
            MAX_EXTENDED_MAGNITUDE,
            "twist damping (N m s/rad)",
        )?;
        check_finite("h_beta", self.h_beta)?;
        check_range(
            "h_beta",
            self.h_beta,
            -MAX_BICYCLE_MAGNITUDE,
            MAX_BICYCLE_MAGNITUDE,
            "h_beta (m)",
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benchmark_is_valid() {
        Bicycle::benchmark().validate().unwrap();
        Tyre::nominal().validate().unwrap();
        Compliance::nominal().validate().unwrap();
    }

    #[test]
    fn names_round_trip() {
        let b = Bicycle::benchmark();
        assert_eq!(Bicycle::NAMES.len(), 26);
        let back = Bicycle::from_slice(&b.to_vec()).unwrap();
        assert_eq!(b, back);
        assert_eq!(b.get("IBxz"), Some(2.4));
        assert!(b.get("nope").is_none());
    }

    #[test]
    fn triangle_tolerance_accepts_exactly_the_excess_it_allows() {
        // IRyy = 0.5 exceeds IRxx + IRxx = 0.1206 by 0.3794 kg m^2.
        let mut v = Bicycle::benchmark().to_vec();
        let excess = 0.5 - 2.0 * 0.0603;
        v[7] = 0.5;
        assert!(Bicycle::from_slice(&v).is_err());
        let e = Bicycle::from_slice_with_tolerance(&v, 0.99 * excess).unwrap_err();
        assert!(e.to_string().contains("triangle tolerance"), "{e}");
        let b = Bicycle::from_slice_with_tolerance(&v, 1.01 * excess).unwrap();
        assert_eq!(b.to_vec(), v, "the values are never changed");
        assert_eq!(b.triangle_tolerance, 1.01 * excess);
        // Re-validation (every model's) uses the bicycle's own tolerance.
        assert!(b.validate().is_ok());
        let strict = Bicycle {
            triangle_tolerance: 0.0,
            ..b
        };
        assert!(strict.validate().is_err());
        for bad in [-1e-3, f64::NAN, f64::NEG_INFINITY, 2e6] {
            let e = Bicycle::from_slice_with_tolerance(&v, bad).unwrap_err();
            assert!(e.to_string().contains("triangle_tolerance"), "{e}");
        }
        // Positive definiteness is never relaxed.
        let mut v = Bicycle::benchmark().to_vec();
        v[14] = 10.0;
        assert!(Bicycle::from_slice_with_tolerance(&v, 1e3).is_err());
    }

    #[test]
    fn an_infinite_tolerance_needs_only_semidefinite_tensors() {
        // IRyy = 4 IRxx (BicycleParameters' optimiser outputs) and IHyy = 0.
        let mut v = Bicycle::benchmark().to_vec();
        v[7] = 4.0 * v[6];
        v[19] = 0.0;
        assert!(
            Bicycle::from_slice_with_tolerance(&v, 1e3).is_err(),
            "IHyy = 0"
        );
        let b = Bicycle::from_slice_with_tolerance(&v, f64::INFINITY).unwrap();
        assert_eq!(b.to_vec(), v, "the values are never changed");
        // An indefinite tensor (IHxx IHzz < IHxz^2) is refused whatever the tolerance.
        v[21] = 0.1;
        let e = Bicycle::from_slice_with_tolerance(&v, f64::INFINITY).unwrap_err();
        assert!(e.to_string().contains("positive semidefinite"), "{e}");
        v[21] = Bicycle::benchmark().IHxz;
        v[19] = -1e-9;
        assert!(Bicycle::from_slice_with_tolerance(&v, f64::INFINITY).is_err());
    }

    #[test]
    fn invalid_values_name_the_field() {
        let mut b = Bicycle::benchmark();
        b.mB = -1.0;
        let e = b.validate().unwrap_err().to_string();
        assert!(e.contains("mB") && e.contains("> 0"), "{e}");
        let mut b = Bicycle::benchmark();
        b.IBxz = 10.0;
        let e = b.validate().unwrap_err().to_string();
        assert!(
            e.contains("rear_frame") && e.contains("positive definite"),
            "{e}"
        );
        let mut b = Bicycle::benchmark();
        b.IRyy = 0.5; // polar moment exceeds twice the diametral one
        let e = b.validate().unwrap_err().to_string();
        assert!(e.contains("triangle"), "{e}");
        let mut b = Bicycle::benchmark();
        b.c = f64::NAN;
        assert!(b.validate().unwrap_err().to_string().contains("c = NaN"));
        let mut t = Tyre::nominal();
        t.sigma_alpha = 0.0;
        assert!(t
            .validate()
            .unwrap_err()
            .to_string()
            .contains("sigma_alpha"));
        let mut k = Compliance::nominal();
        k.c_beta = -1.0;
        assert!(k.validate().unwrap_err().to_string().contains("c_beta"));
    }

    #[test]
    fn static_loads_sum_to_weight() {
        let b = Bicycle::benchmark();
        let (r, f) = b.static_loads();
        assert!((r + f - b.total_mass() * b.g).abs() < 1e-9);
        assert!(f > 0.0 && r > f);
    }
}
