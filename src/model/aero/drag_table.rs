//! Drag only, C_D against Mach number from a table (a vehicle's drag curve in place of a
//! constant C_D).
//!
//! C_D(Ma) is the natural cubic spline through the table's points ([`MachSpline`]): C2
//! in Mach, so the costate equations (Eqs. 3.26-3.27), which differentiate the force in
//! Mach, see a continuous dC_D/dMa (a piecewise-linear curve would make it jump at every
//! point, as the unsmoothed US76 layers did). The force is q S C_D against the relative
//! velocity, no lift: in body axes C_A = C_D cos(alpha), C_N = C_D sin(alpha) (as the
//! constant drag-only model, docs/model.md).
//!
//! Past the edges of the table C_D is held at its end values with zero Mach slope (the
//! convention of the Appendix B clamp and of the Mach x alpha table); the slope jumps
//! there from the spline's end slope to 0, so a table should reach beyond the Mach
//! numbers the ascent flies (Ma 0 at lift-off to the Mach number at tau_1).

use super::table::MachSpline;
use super::AeroCoefficients;
use serde::Serialize;

/// Whether a table's header (its first line that is not a `#` comment) names the columns
/// `mach` and `cd` and no `alpha_deg`: a drag curve, not a Mach x alpha table.
pub fn is_drag_curve(text: &str) -> bool {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    rdr.headers().is_ok_and(|h| {
        let has = |name: &str| h.iter().any(|c| c == name);
        has("mach") && has("cd") && !has("alpha_deg")
    })
}

/// C_D(Ma) as a natural cubic spline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DragTable {
    pub cd: MachSpline,
    /// Where the table came from (for `check`).
    pub source: String,
}

impl DragTable {
    /// Read a CSV curve: a header naming the columns `mach` and `cd` (any order, other
    /// columns ignored), then one row per point, Mach numbers strictly increasing, at
    /// least 2 rows, C_D finite and >= 0. An error names the line and column of the file
    /// and what was expected there.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, String> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let header = rdr.headers().map_err(|e| e.to_string())?.clone();
        let col = |name: &str| header.iter().position(|h| h == name);
        let (Some(im), Some(id)) = (col("mach"), col("cd")) else {
            return Err("line 1: the header must name the columns mach and cd".into());
        };
        let (mut mach, mut cd) = (Vec::new(), Vec::new());
        for rec in rdr.records() {
            let rec = rec.map_err(|e| e.to_string())?;
            let line = rec.position().map_or(0, |p| p.line());
            let num = |i: usize, name: &str| -> Result<f64, String> {
                let s = rec.get(i).unwrap_or("");
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "line {line}, column {} ({name}): expected a finite number, got \"{s}\"",
                            i + 1
                        )
                    })
            };
            let (m, d) = (num(im, "mach")?, num(id, "cd")?);
            if !(0.0..=100.0).contains(&m) {
                return Err(format!(
                    "line {line}, column {} (mach): expected a Mach number in [0, 100], got {m}",
                    im + 1
                ));
            }
            if let Some(&prev) = mach.last() {
                if m <= prev {
                    return Err(format!(
                        "line {line}, column {} (mach): Mach numbers must be strictly increasing; {m} after {prev}",
                        im + 1
                    ));
                }
            }
            if !(0.0..=100.0).contains(&d) {
                return Err(format!(
                    "line {line}, column {} (cd): expected a drag coefficient in [0, 100], got {d}",
                    id + 1
                ));
            }
            mach.push(m);
            cd.push(d);
        }
        if mach.len() < 2 {
            return Err(format!(
                "expected at least 2 rows (Mach numbers), got {}",
                mach.len()
            ));
        }
        Ok(Self {
            cd: MachSpline::new(&mach, &cd)?,
            source: source.to_string(),
        })
    }

    /// True inside the table (end points included): the Mach slope is the spline's there
    /// and 0 outside.
    pub fn inside(&self, mach: f64) -> bool {
        let k = self.cd.knots();
        (k[0]..=k[k.len() - 1]).contains(&mach)
    }

    /// (C_D, dC_D/dMa, d2C_D/dMa2) at `mach`; slopes 0 outside the table.
    pub fn taylor_at(&self, mach: f64) -> (f64, f64, f64) {
        self.cd.eval(mach)
    }

    /// Body-axis coefficients: C_A = C_D cos(alpha), C_N = C_D sin(alpha), with their
    /// Mach and alpha partials.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        let (cd, cd_mach, _) = self.taylor_at(mach);
        let (s, c) = alpha_rad.sin_cos();
        AeroCoefficients {
            ca: cd * c,
            cn: cd * s,
            ca_mach: cd_mach * c,
            cn_mach: cd_mach * s,
            ca_alpha: -cd * s,
            cn_alpha: cd * c,
            ca_alpha2: -cd * c,
            cn_alpha2: -cd * s,
            ca_mach_alpha: -cd_mach * s,
            cn_mach_alpha: cd_mach * c,
        }
    }

    /// (C_A, C_N, C_N,alpha at alpha = 0), as [`DragTable::coefficients`] gives them.
    pub fn forces(&self, mach: f64, alpha_rad: f64) -> (f64, f64, f64) {
        let (cd, _, _) = self.taylor_at(mach);
        let (s, c) = alpha_rad.sin_cos();
        (cd * c, cd * s, cd)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A drag curve with a transonic rise (shape of a typical launcher's C_D(Ma)).
    pub(crate) const TRANSONIC_CSV: &str = "# test curve\nmach, cd\n0.0, 0.30\n0.5, 0.28\n0.8, 0.30\n0.93, 0.45\n1.07, 0.55\n1.2, 0.50\n1.5, 0.42\n2.0, 0.35\n3.0, 0.28\n5.0, 0.22\n8.0, 0.20\n";

    pub(crate) fn transonic() -> DragTable {
        DragTable::from_csv(TRANSONIC_CSV, "test.csv").expect("valid curve")
    }

    #[test]
    fn the_curve_passes_through_its_points_and_holds_its_ends() {
        let t = transonic();
        for (m, cd) in [(0.0, 0.30), (0.93, 0.45), (1.07, 0.55), (8.0, 0.20)] {
            assert!((t.taylor_at(m).0 - cd).abs() < 1e-15, "Ma {m}");
        }
        // Constant with zero slopes outside [0, 8].
        assert_eq!(t.taylor_at(9.0), (0.20, 0.0, 0.0));
        assert_eq!(t.taylor_at(-0.1), (0.30, 0.0, 0.0));
        assert!(t.inside(8.0) && !t.inside(8.0 + 1e-12));
    }

    /// Every analytic partial of [`DragTable::coefficients`] against central differences
    /// of the coefficients themselves, inside the table (off and on the knots, through
    /// the transonic rise) at angles of attack up to 0.3 rad; the slope is continuous
    /// across the knots (C2 spline).
    #[test]
    fn partials_match_central_differences() {
        let t = transonic();
        let h = 1e-6;
        for &mach in &[0.2, 0.8, 0.9, 0.97, 1.0, 1.05, 1.13, 1.7, 2.5, 4.0, 7.0] {
            for &alpha in &[-0.3, -0.05, 0.0, 0.1, 0.3] {
                let c = t.coefficients(mach, alpha);
                let dm = |f: fn(&AeroCoefficients) -> f64| {
                    (f(&t.coefficients(mach + h, alpha)) - f(&t.coefficients(mach - h, alpha)))
                        / (2.0 * h)
                };
                let da = |f: fn(&AeroCoefficients) -> f64| {
                    (f(&t.coefficients(mach, alpha + h)) - f(&t.coefficients(mach, alpha - h)))
                        / (2.0 * h)
                };
                let pairs: [(f64, f64, &str); 8] = [
                    (c.ca_mach, dm(|c| c.ca), "dCA/dMa"),
                    (c.cn_mach, dm(|c| c.cn), "dCN/dMa"),
                    (c.ca_alpha, da(|c| c.ca), "dCA/dalpha"),
                    (c.cn_alpha, da(|c| c.cn), "dCN/dalpha"),
                    (c.ca_alpha2, da(|c| c.ca_alpha), "d2CA/dalpha2"),
                    (c.cn_alpha2, da(|c| c.cn_alpha), "d2CN/dalpha2"),
                    (c.ca_mach_alpha, da(|c| c.ca_mach), "d2CA/dMa dalpha"),
                    (c.cn_mach_alpha, da(|c| c.cn_mach), "d2CN/dMa dalpha"),
                ];
                for (analytic, central, name) in pairs {
                    // Central differences err by h^2 f''' / 6 plus rounding 1e-16 / h.
                    assert!(
                        (analytic - central).abs() < 1e-7,
                        "Ma {mach}, alpha {alpha}: {name} analytic {analytic:e} central {central:e}"
                    );
                }
            }
        }
        // The spline's curvature against central differences of its slope.
        for &mach in &[0.3, 0.97, 1.1, 2.2, 6.0] {
            let (_, _, dd) = t.taylor_at(mach);
            let c = (t.taylor_at(mach + h).1 - t.taylor_at(mach - h).1) / (2.0 * h);
            assert!((dd - c).abs() < 1e-6, "Ma {mach}: {dd} vs {c}");
        }
        // C1 across the knots: left and right slopes agree.
        for &k in &[0.5, 0.8, 0.93, 1.07, 1.2, 1.5, 2.0, 3.0, 5.0] {
            let (l, r) = (t.taylor_at(k - 1e-9).1, t.taylor_at(k + 1e-9).1);
            assert!((l - r).abs() < 1e-6, "knot {k}: {l} vs {r}");
        }
    }

    #[test]
    fn forces_are_the_coefficients() {
        let t = transonic();
        for &(m, a) in &[(0.3, 0.02), (1.0, -0.1), (9.0, 0.2)] {
            let c = t.coefficients(m, a);
            let cd = t.taylor_at(m).0;
            assert_eq!(t.forces(m, a), (c.ca, c.cn, cd));
            assert_eq!(t.coefficients(m, 0.0).cn_alpha, cd);
        }
    }

    #[test]
    fn a_bad_curve_is_located_by_line_and_column() {
        let cases = [
            (
                "mach,cdx\n0,0.3\n1,0.4\n",
                "line 1: the header must name the columns mach and cd",
            ),
            (
                "mach,cd\n0,0.3\n1,abc\n",
                "line 3, column 2 (cd): expected a finite number, got \"abc\"",
            ),
            (
                "cd,mach\n0.3,0\n0.4,nan\n",
                "line 3, column 2 (mach): expected a finite number, got \"nan\"",
            ),
            (
                "mach,cd\n0,0.3\n1,0.4\n1,0.5\n",
                "line 4, column 1 (mach): Mach numbers must be strictly increasing; 1 after 1",
            ),
            (
                "mach,cd\n0,0.3\n1,-0.4\n",
                "line 3, column 2 (cd): expected a drag coefficient in [0, 100], got -0.4",
            ),
            (
                "mach,cd\n-1,0.3\n1,0.4\n",
                "line 2, column 1 (mach): expected a Mach number in [0, 100], got -1",
            ),
            (
                "mach,cd\n0,0.3\n",
                "expected at least 2 rows (Mach numbers), got 1",
            ),
            (
                "mach,cd\n# comment\n0,0.3\n2\n",
                "line 4, column 2 (cd): expected a finite number, got \"\"",
            ),
        ];
        for (csv, want) in cases {
            let e = DragTable::from_csv(csv, "x.csv").expect_err(csv);
            assert!(e.contains(want), "{csv:?}: {e}");
        }
    }

    #[test]
    fn the_header_tells_a_drag_curve_from_a_mach_alpha_table() {
        assert!(is_drag_curve("# c\nmach,cd\n0,1\n"));
        assert!(!is_drag_curve("mach,alpha_deg,cd,cl\n0,0,1,0\n"));
        assert!(!is_drag_curve("mach,alpha_deg,ca,cn\n0,0,1,0\n"));
    }
}
