//! Tyre laws of a response: the linear law of the model, or a Magic-Formula-shaped
//! saturation of each tyre's lateral force and aligning moment with unit slope at the
//! origin (Pacejka 2012, sec. 4.3.2).

use crate::checks;
use crate::error::Result;

/// A Magic-Formula-shaped saturation `Y(s) = D sin(C atan(s / (C D)))` with unit slope at
/// the origin (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., Butterworth-Heinemann 2012,
/// sec. 4.3.2, with the stiffness factor `B = 1 / (C D)` so that `Y'(0) = 1`).
///
/// `D` is the peak of `Y` when `C > 1` (reached at `s = C D tan(pi / (2 C))`); `C` shapes
/// the fall after the peak (`Y(inf) = D sin(C pi / 2)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MagicFormula {
    /// Peak `D` (a friction coefficient for the force, a length \[m\] for the moment).
    pub d: f64,
    /// Shape factor `C` (> 0).
    pub c: f64,
}

impl MagicFormula {
    /// `Y(s) = D sin(C atan(s / (C D)))`.
    #[inline]
    pub fn y(&self, s: f64) -> f64 {
        self.d * (self.c * (s / (self.c * self.d)).atan()).sin()
    }

    /// `D > 0` and `C > 0`, both finite; errors name `name.D` / `name.C`.
    pub fn validate(&self, name: &str) -> Result<()> {
        checks::positive(&format!("{name} D"), self.d)?;
        checks::positive(&format!("{name} C"), self.c)
    }
}

/// Saturation of both tyres: lateral force and aligning moment, `[rear, front]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saturation {
    /// `Y_F` of the normalised lateral force `s = Fy / Fz` (D: friction coefficient).
    pub force: [MagicFormula; 2],
    /// `Y_M` of the normalised aligning moment `m = Mz / Fz` (D: a length \[m\]).
    pub moment: [MagicFormula; 2],
}

impl Saturation {
    /// Default force saturation: `D = 1.0` (peak friction coefficient of a tyre on a dry
    /// road; Pacejka 2012, sec. 4.3.2, gives `D = mu Fz` with `mu` near 1 on dry asphalt)
    /// and `C = 1.3`, Pacejka's shape factor for the side force (Pacejka 2012, sec. 4.3.2;
    /// Bakker, Pacejka & Lidner 1989, SAE 890087).
    pub const FORCE: MagicFormula = MagicFormula { d: 1.0, c: 1.3 };
    /// Default moment saturation: `C = 2.4`, Pacejka's shape factor for the aligning
    /// torque (same references), and `D = 0.017` m, chosen so that the nominal bicycle
    /// tyre (`C_Malpha = 0.312` m/rad, Doria & Roa 2017 Table 4) peaks at a slip angle of
    /// 0.10 rad (the peak lies at `m = C D tan(pi/(2C)) = 1.84 D`), where aligning
    /// torques of pneumatic tyres typically peak; the published bicycle tyre tests
    /// (Doria et al. 2013, doi:10.1080/00423114.2012.754048) stay in the linear range and
    /// do not fix it.
    pub const MOMENT: MagicFormula = MagicFormula { d: 0.017, c: 2.4 };

    /// The defaults [`Saturation::FORCE`] and [`Saturation::MOMENT`] on both tyres.
    pub fn literature() -> Self {
        Self {
            force: [Self::FORCE; 2],
            moment: [Self::MOMENT; 2],
        }
    }

    /// Validate every factor.
    pub fn validate(&self) -> Result<()> {
        for (t, w) in ["rear", "front"].iter().enumerate() {
            self.force[t].validate(&format!("{w} tyre force saturation"))?;
            self.moment[t].validate(&format!("{w} tyre moment saturation"))?;
        }
        Ok(())
    }
}

impl Default for Saturation {
    fn default() -> Self {
        Self::literature()
    }
}

/// The cubic cornering law of the Calspan motorcycle simulation:
/// `Fy / Fz = C_alpha alpha + C3 alpha^3 + C_gamma gamma` (aligning and other moments
/// stay linear).
///
/// Source: the Calspan data sheet of the Electra-Glide (Roland 1973, "Simulation study of
/// motorcycle stability at high speed", Figure 3; `python/bikestab/data/calspan/
/// electra_glide.toml`): a "cornering coefficient" 0.101 per deg and a cubic cornering
/// coefficient -0.00041 per deg^3 of the lateral force per unit vertical load, i.e.
/// `C3 = -0.00041 (180/pi)^3 = -77.12` per rad^3 (that this is the coefficient of
/// `alpha^3` in `Fy/Fz` is how the data sheet's name reads; the report's equation was not
/// available). `alpha` is the slip angle the model's force uses: the transient slip `a'`
/// of a relaxed tyre, `-s / v` of a no-lag one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cubic {
    /// `C3` per tyre `[rear, front]` [1/rad^3] (negative: the force grows less than
    /// linearly with the slip).
    pub c3: [f64; 2],
}

impl Cubic {
    /// `C3` finite with `|C3| <= 1e12` on both tyres; errors name `rear/front tyre C3`.
    pub fn validate(&self) -> Result<()> {
        for (t, w) in ["rear", "front"].iter().enumerate() {
            let name = format!("{w} tyre C_alpha3");
            checks::finite(&name, self.c3[t])?;
            if self.c3[t].abs() > 1e12 {
                return Err(crate::error::BikestabError::invalid(
                    &name,
                    self.c3[t],
                    "the cubic cornering coefficient must satisfy |C3| <= 1e12 per rad^3",
                ));
            }
        }
        Ok(())
    }
}

/// Tyre law of a response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tyres {
    /// The linear law of the model.
    Linear,
    /// Saturating lateral force and aligning moment (extended model only).
    Saturating(Saturation),
    /// The Calspan cubic cornering law ([`Cubic`], extended model only).
    Cubic(Cubic),
}
