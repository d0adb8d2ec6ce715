//! Evaluation and validation of one rational fit in Mach number (Eqs. 8.43-8.48).

use super::RationalFit;

/// Largest power a fit may use (keeps `powi` exact enough and far from overflow on
/// [0, 10]).
pub const MAX_POWER: u32 = 30;
/// Number of intervals on which [`RationalFit::validate`] samples the denominator.
pub const DENOMINATOR_SAMPLES: usize = 100_000;

/// x^0 ..= x^max for one x, shared by the fits evaluated there, bitwise equal to
/// `x.powi(p)`: that is binary exponentiation (compiler-builtins' `__powidf2`, LLVM's
/// expansion), which multiplies the squares x^(2^j) of the set bits of p in ascending
/// order, so x^p is x^(p - 2^h) times x^(2^h) for the highest bit h of p: one
/// multiplication per entry instead of a `powi` call per term. Powers above `max` (or
/// above [`MAX_POWER`], which [`RationalFit::validate`] rejects) fall back to `powi`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PowerTable {
    x: f64,
    max: u32,
    table: [f64; MAX_POWER as usize + 1],
}

impl PowerTable {
    pub fn new(x: f64, max: u32) -> Self {
        let max = max.min(MAX_POWER);
        let mut table = [0.0; MAX_POWER as usize + 1];
        let mut square = x;
        let mut bit = 1;
        table[0] = 1.0;
        for p in 1..=max as usize {
            if p == 2 * bit {
                square *= square;
                bit = p;
            }
            table[p] = if p == bit {
                square
            } else {
                table[p - bit] * square
            };
        }
        Self { x, max, table }
    }

    /// x^p.
    pub fn pow(&self, p: u32) -> f64 {
        if p <= self.max {
            self.table[p as usize]
        } else {
            self.x.powi(p as i32)
        }
    }
}

/// Value and derivative of `sum(c[k] * x^p[k])`.
fn poly(powers: &[u32], coefs: &[f64], x: &PowerTable) -> (f64, f64) {
    powers
        .iter()
        .zip(coefs)
        .fold((0.0, 0.0), |(v, d), (&p, &c)| {
            let slope = if p == 0 {
                0.0
            } else {
                c * f64::from(p) * x.pow(p - 1)
            };
            (v + c * x.pow(p), d + slope)
        })
}

impl RationalFit {
    /// The fit at Mach number `mach`, as written (no clamp).
    pub fn value(&self, mach: f64) -> f64 {
        let x = PowerTable::new(mach, self.max_power());
        poly(&self.num_powers, &self.num, &x).0 / poly(&self.den_powers, &self.den, &x).0
    }

    /// The fit and its derivative d/dMa at `mach`, as written (no clamp).
    pub fn value_and_slope(&self, mach: f64) -> (f64, f64) {
        self.value_and_slope_at(&PowerTable::new(mach, self.max_power()))
    }

    /// [`RationalFit::value_and_slope`] at the Mach number of a power table.
    pub(crate) fn value_and_slope_at(&self, mach: &PowerTable) -> (f64, f64) {
        let (n, dn) = poly(&self.num_powers, &self.num, mach);
        let (d, dd) = poly(&self.den_powers, &self.den, mach);
        (n / d, (dn * d - n * dd) / (d * d))
    }

    /// [`RationalFit::value`] at the Mach number of a power table, bitwise equal to the
    /// value of [`RationalFit::value_and_slope_at`] (the same sums in the same order).
    pub(crate) fn value_at(&self, mach: &PowerTable) -> f64 {
        let sum = |powers: &[u32], coefs: &[f64]| {
            powers
                .iter()
                .zip(coefs)
                .fold(0.0, |v, (&p, &c)| v + c * mach.pow(p))
        };
        sum(&self.num_powers, &self.num) / sum(&self.den_powers, &self.den)
    }

    /// The largest power of the fit (0 for an empty one).
    pub(crate) fn max_power(&self) -> u32 {
        self.num_powers
            .iter()
            .chain(&self.den_powers)
            .copied()
            .max()
            .unwrap_or(0)
    }

    /// Checks the fit for use on Mach numbers in [0, `mach_max`]: numerator and
    /// denominator each have as many powers as coefficients, the denominator is not
    /// empty, every coefficient is finite, powers are at most [`MAX_POWER`], and the
    /// denominator is > 0 at `DENOMINATOR_SAMPLES` + 1 evenly spaced Mach numbers in
    /// [0, `mach_max`].
    pub fn validate(&self, mach_max: f64) -> Result<(), String> {
        if !(mach_max.is_finite() && mach_max > 0.0) {
            return Err(format!("Mach clamp {mach_max}: must be finite and > 0"));
        }
        for (part, powers, coefs) in [
            ("num", &self.num_powers, &self.num),
            ("den", &self.den_powers, &self.den),
        ] {
            if powers.len() != coefs.len() {
                return Err(format!(
                    "{part}: {} coefficients but {} powers: must be equal",
                    coefs.len(),
                    powers.len()
                ));
            }
            if let Some(p) = powers.iter().find(|&&p| p > MAX_POWER) {
                return Err(format!(
                    "{part}_powers: power {p}: must be in 0..={MAX_POWER}"
                ));
            }
            if let Some(c) = coefs.iter().find(|c| !c.is_finite()) {
                return Err(format!("{part}: coefficient {c}: must be finite"));
            }
        }
        if self.den.is_empty() {
            return Err("den: empty: the denominator needs at least one term".into());
        }
        for i in 0..=DENOMINATOR_SAMPLES {
            let mach = mach_max * i as f64 / DENOMINATOR_SAMPLES as f64;
            let d = poly(
                &self.den_powers,
                &self.den,
                &PowerTable::new(mach, self.max_power()),
            )
            .0;
            if d.is_nan() || d <= 0.0 {
                return Err(format!(
                    "denominator {d:e} at Mach {mach}: must be > 0 on [0, {mach_max}]"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table powers are bitwise `powi` for every power a fit may use, at Mach numbers
    /// in [0, 12] and a few awkward values (0, 1, subnormal, large), so the fits evaluate
    /// exactly as with `powi`.
    #[test]
    fn table_powers_equal_powi_bitwise() {
        let mut xs: Vec<f64> = (0..=1200)
            .map(|i| i as f64 * 0.01 + 1e-3 * (i % 7) as f64)
            .collect();
        xs.extend([0.0, 1.0, 1e-310, 3.7e15, 0.999_999_999, -1.3]);
        for x in xs {
            let t = PowerTable::new(x, MAX_POWER);
            let short = PowerTable::new(x, 4);
            for p in 0..=MAX_POWER + 2 {
                let want = x.powi(p as i32).to_bits();
                assert_eq!(t.pow(p).to_bits(), want, "{x}^{p}");
                assert_eq!(short.pow(p).to_bits(), want, "{x}^{p} beyond the table");
            }
        }
    }
}
