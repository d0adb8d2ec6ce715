//! Aerodynamic coefficient models (Eqs. 3.7-3.8, 6.1-6.2, Appendix B).
//!
//! Both models give body-axis coefficients: the axial force q S C_A opposes 1_b and the
//! normal force q S C_N acts along 1_n (Eqs. 3.3-3.4; docs/model.md gives the sign of alpha
//! and the side of 1_n). The coefficients hold no vehicle data: the fits come from the
//! vehicle file.

pub mod drag_table;
mod rational;
pub mod table;
#[cfg(test)]
pub(crate) mod tests;

pub use drag_table::DragTable;
pub use rational::{DENOMINATOR_SAMPLES, MAX_POWER};
use serde::Serialize;
pub use table::{MachSpline, TableAero};

/// A rational fit in Mach number, as in Eqs. 8.43-8.48:
/// `sum(num[k] * Ma^num_powers[k]) / sum(den[k] * Ma^den_powers[k])`.
/// The leading 1.0 of the printed denominators is an explicit term (power 0, value 1.0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RationalFit {
    pub num_powers: Vec<u32>,
    pub num: Vec<f64>,
    pub den_powers: Vec<u32>,
    pub den: Vec<f64>,
}

/// The six fits of Appendix B: C_A = CA0 + CA1*alpha + CA2*alpha^2, same for C_N.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RationalAero {
    pub ca0: RationalFit,
    pub ca1: RationalFit,
    pub ca2: RationalFit,
    pub cn0: RationalFit,
    pub cn1: RationalFit,
    pub cn2: RationalFit,
    /// Mach number is clamped to this before the fits are evaluated (10 in Appendix B).
    pub mach_clamp: f64,
}

/// Which aerodynamic model a vehicle uses.
// One per vehicle and never moved in a hot loop: boxing the large variant buys nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum AeroModel {
    /// Axial and normal coefficients from the rational fits of Appendix B.
    Rational(RationalAero),
    /// Drag only: force q*S*C_D against the relative velocity, no lift.
    DragOnly { cd: f64 },
    /// Axial and normal coefficients from a Mach x alpha table ([`table`]).
    Table(TableAero),
    /// Drag only with C_D against Mach number from a table ([`drag_table`]).
    DragTable(DragTable),
}

/// Axial and normal force coefficients with their partial derivatives in Mach number
/// and angle of attack (radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AeroCoefficients {
    pub ca: f64,
    pub cn: f64,
    /// d C_A / d Ma.
    pub ca_mach: f64,
    pub cn_mach: f64,
    /// d C_A / d alpha (per rad).
    pub ca_alpha: f64,
    pub cn_alpha: f64,
    /// d^2 C_A / d alpha^2 (per rad^2).
    pub ca_alpha2: f64,
    pub cn_alpha2: f64,
    /// d^2 C_A / (d Ma d alpha).
    pub ca_mach_alpha: f64,
    pub cn_mach_alpha: f64,
}

impl AeroCoefficients {
    /// The coefficients at `alpha_rad` from the fits' (value, d/dMa) of
    /// [CA0, CA1, CA2] and [CN0, CN1, CN2] ([`RationalAero::fits_at`]).
    pub(crate) fn from_fits(fits: &[[(f64, f64); 3]; 2], alpha_rad: f64) -> Self {
        let (ca, ca_mach, ca_alpha, ca_alpha2, ca_mach_alpha) = quadratic(fits[0], alpha_rad);
        let (cn, cn_mach, cn_alpha, cn_alpha2, cn_mach_alpha) = quadratic(fits[1], alpha_rad);
        Self {
            ca,
            cn,
            ca_mach,
            cn_mach,
            ca_alpha,
            cn_alpha,
            ca_alpha2,
            cn_alpha2,
            ca_mach_alpha,
            cn_mach_alpha,
        }
    }
}

/// C = c0 + c1 alpha + c2 alpha^2 from fits `(value, d/dMa)`: (C, dC/dMa, dC/dalpha,
/// d2C/dalpha2, d2C/dMa dalpha).
fn quadratic(c: [(f64, f64); 3], alpha: f64) -> (f64, f64, f64, f64, f64) {
    let [(c0, d0), (c1, d1), (c2, d2)] = c;
    (
        c0 + (c1 + c2 * alpha) * alpha,
        d0 + (d1 + d2 * alpha) * alpha,
        c1 + 2.0 * c2 * alpha,
        2.0 * c2,
        d1 + 2.0 * d2 * alpha,
    )
}

impl RationalAero {
    /// Eqs. 3.7-3.8 with the Appendix B fits. Ma is clamped to [0, `mach_clamp`] before
    /// the fits are evaluated; the Mach derivatives are those of the fits inside that
    /// interval (end points included) and 0 outside it.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        AeroCoefficients::from_fits(&self.fits_at(mach), alpha_rad)
    }

    /// Mach number `mach` clamped to [0, `mach_clamp`]. max/min rather than f64::clamp,
    /// which panics on a NaN or negative clamp; a NaN Mach number stays NaN (f64::max
    /// would turn it into 0).
    fn clamped(&self, mach: f64) -> f64 {
        if mach.is_nan() {
            mach
        } else {
            mach.max(0.0).min(self.mach_clamp)
        }
    }

    /// (value, d/dMa) of [CA0, CA1, CA2] and [CN0, CN1, CN2] at `mach`, clamped; the
    /// slopes are 0 outside [0, `mach_clamp`] (end points included inside).
    pub(crate) fn fits_at(&self, mach: f64) -> [[(f64, f64); 3]; 2] {
        let inside = if (0.0..=self.mach_clamp).contains(&mach) {
            1.0
        } else {
            0.0
        };
        let x = self.power_table(self.clamped(mach));
        let fit = |f: &RationalFit| {
            let (v, s) = f.value_and_slope_at(&x);
            (v, s * inside)
        };
        [
            [fit(&self.ca0), fit(&self.ca1), fit(&self.ca2)],
            [fit(&self.cn0), fit(&self.cn1), fit(&self.cn2)],
        ]
    }

    /// (C_A, C_N, C_N,alpha at alpha = 0) at Mach `mach` (clamped as in
    /// [`RationalAero::coefficients`]) and `alpha_rad`, without the slopes: what the truth
    /// model's forces need, bitwise equal to the same entries of `coefficients`.
    pub fn forces(&self, mach: f64, alpha_rad: f64) -> (f64, f64, f64) {
        let x = self.power_table(self.clamped(mach));
        let c = |f0: &RationalFit, f1: &RationalFit, f2: &RationalFit| {
            let (c0, c1, c2) = (f0.value_at(&x), f1.value_at(&x), f2.value_at(&x));
            (c0 + (c1 + c2 * alpha_rad) * alpha_rad, c1)
        };
        let (ca, _) = c(&self.ca0, &self.ca1, &self.ca2);
        let (cn, cn_alpha_at_zero) = c(&self.cn0, &self.cn1, &self.cn2);
        (ca, cn, cn_alpha_at_zero)
    }

    /// C_A at zero angle of attack: the CA0 fit alone at the clamped Mach, bitwise the first
    /// entry of `forces(mach, 0.0)` (there c0 + (c1 + c2 0) 0 = c0) for a sixth of the work:
    /// what the drag of the pitch-program guess needs.
    pub fn axial_at_zero_alpha(&self, mach: f64) -> f64 {
        let x = rational::PowerTable::new(self.clamped(mach), self.ca0.max_power());
        self.ca0.value_at(&x)
    }

    /// The powers of `mach` that the six fits use (one table for all of them): every power
    /// up to [`MAX_POWER`], the most a valid fit uses. Filling the whole table (one
    /// multiplication per entry) is cheaper than scanning the fits for their largest power
    /// on each call, and its entries do not depend on where it stops.
    pub(crate) fn power_table(&self, mach: f64) -> rational::PowerTable {
        rational::PowerTable::new(mach, MAX_POWER)
    }

    /// Checks `mach_clamp` (finite, > 0) and each fit on [0, `mach_clamp`]
    /// ([`RationalFit::validate`]); the message names the fit.
    pub fn validate(&self) -> Result<(), String> {
        let clamp = self.mach_clamp;
        if !(clamp.is_finite() && clamp > 0.0) {
            return Err(format!("mach_clamp = {clamp}: must be finite and > 0"));
        }
        let fits = [
            ("ca0", &self.ca0),
            ("ca1", &self.ca1),
            ("ca2", &self.ca2),
            ("cn0", &self.cn0),
            ("cn1", &self.cn1),
            ("cn2", &self.cn2),
        ];
        for (name, fit) in fits {
            fit.validate(self.mach_clamp)
                .map_err(|e| format!("{name}: {e}"))?;
        }
        Ok(())
    }
}

impl AeroModel {
    /// (C_A, C_N, C_N,alpha at alpha = 0): [`RationalAero::forces`]; for `DragOnly`
    /// (cd cos(alpha), cd sin(alpha), cd), as [`AeroModel::coefficients`] gives them.
    pub fn forces(&self, mach: f64, alpha_rad: f64) -> (f64, f64, f64) {
        match self {
            AeroModel::Rational(r) => r.forces(mach, alpha_rad),
            AeroModel::Table(t) => t.forces(mach, alpha_rad),
            AeroModel::DragTable(t) => t.forces(mach, alpha_rad),
            &AeroModel::DragOnly { cd } => {
                let (s, c) = alpha_rad.sin_cos();
                (cd * c, cd * s, cd)
            }
        }
    }

    /// C_A at zero angle of attack (the drag coefficient of a body flying along its axis),
    /// bitwise the first entry of `forces(mach, 0.0)`; cheaper for the rational fits.
    pub fn axial_at_zero_alpha(&self, mach: f64) -> f64 {
        match self {
            AeroModel::Rational(r) => r.axial_at_zero_alpha(mach),
            other => other.forces(mach, 0.0).0,
        }
    }

    /// Body-axis coefficients at Mach `mach` and angle of attack `alpha_rad`.
    ///
    /// `DragOnly { cd }`: the drag q S cd acts along -1_Vr. With
    /// 1_Vr = cos(alpha) 1_b - sin(alpha) 1_n (docs/model.md), -D 1_Vr = -D cos(alpha) 1_b +
    /// D sin(alpha) 1_n, so C_A = cd cos(alpha) and C_N = cd sin(alpha); no Mach
    /// dependence.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        match self {
            AeroModel::Rational(r) => r.coefficients(mach, alpha_rad),
            AeroModel::Table(t) => t.coefficients(mach, alpha_rad),
            AeroModel::DragTable(t) => t.coefficients(mach, alpha_rad),
            &AeroModel::DragOnly { cd } => {
                let (s, c) = alpha_rad.sin_cos();
                AeroCoefficients {
                    ca: cd * c,
                    cn: cd * s,
                    ca_mach: 0.0,
                    cn_mach: 0.0,
                    ca_alpha: -cd * s,
                    cn_alpha: cd * c,
                    ca_alpha2: -cd * c,
                    cn_alpha2: -cd * s,
                    ca_mach_alpha: 0.0,
                    cn_mach_alpha: 0.0,
                }
            }
        }
    }

    /// Checks the model's data; the message quotes the valid range.
    pub fn validate(&self) -> Result<(), String> {
        match self {
            AeroModel::Rational(r) => r.validate(),
            AeroModel::Table(_) | AeroModel::DragTable(_) => Ok(()),
            &AeroModel::DragOnly { cd } => {
                if cd.is_finite() && cd >= 0.0 {
                    Ok(())
                } else {
                    Err(format!("cd = {cd}: must be finite and >= 0"))
                }
            }
        }
    }
}
