//! Aerodynamic coefficients from a table on a Mach x alpha grid (a vehicle's own data in
//! place of the Appendix B fits).
//!
//! At each Mach number of the grid the C_A and C_N columns are fitted in alpha by the
//! quadratics of Eqs. 3.7-3.8, C = C0 + C1 alpha + C2 alpha^2 (interpolation through three
//! alpha points, least squares through more; exact for data that is quadratic in alpha,
//! such as a sample of the Appendix B model). Each of the six coefficient functions
//! CA0..CN2 is then a natural cubic spline in Mach through those values: C2 in Mach, so the
//! costate equations (Eqs. 3.26-3.27), which differentiate the coefficients in Mach and
//! alpha, see continuous first and second derivatives (a piecewise-linear table would make
//! them jump, as the unsmoothed US76 layers did).
//!
//! Past the edges of the Mach grid the table is held constant at its end values with zero
//! Mach slopes (the convention of the Appendix B clamp "if Ma > 10, then set Ma = 10");
//! in alpha the quadratics extend as written.

use serde::Serialize;

/// A natural cubic spline y(x) on strictly increasing knots (second derivative 0 at both
/// ends), held constant outside [x_0, x_n].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl MachSpline {
    /// The spline through (x_i, y_i); at least two knots, x strictly increasing.
    pub fn new(x: &[f64], y: &[f64]) -> Result<Self, String> {
        let n = x.len();
        if n < 2 || y.len() != n {
            return Err(format!(
                "a spline needs at least 2 knots and one value per knot, got {n} knots and {} values",
                y.len()
            ));
        }
        if let Some(i) =
            (1..n).find(|&i| x[i].partial_cmp(&x[i - 1]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(format!(
                "Mach numbers must be strictly increasing; {} after {}",
                x[i],
                x[i - 1]
            ));
        }
        // Tridiagonal system for the interior second derivatives (Thomas algorithm).
        let mut m = vec![0.0; n];
        if n > 2 {
            let k = n - 2;
            let (mut c, mut d) = (vec![0.0; k], vec![0.0; k]);
            for j in 0..k {
                let i = j + 1;
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                let a = h0 / 6.0;
                let b = (h0 + h1) / 3.0;
                let cc = h1 / 6.0;
                let r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
                let (cp, dp) = if j == 0 {
                    (0.0, 0.0)
                } else {
                    (c[j - 1], d[j - 1])
                };
                let den = b - a * cp;
                c[j] = cc / den;
                d[j] = (r - a * dp) / den;
            }
            for j in (0..k).rev() {
                m[j + 1] = d[j] - if j + 1 < k { c[j] * m[j + 2] } else { 0.0 };
            }
        }
        Ok(Self {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        })
    }

    /// (y, dy/dx, d2y/dx2) at `x`; constant (slopes 0) outside the knots. NaN stays NaN.
    pub fn eval(&self, x: f64) -> (f64, f64, f64) {
        let n = self.x.len();
        if x.is_nan() {
            return (f64::NAN, f64::NAN, f64::NAN);
        }
        if x < self.x[0] {
            return (self.y[0], 0.0, 0.0);
        }
        if x > self.x[n - 1] {
            return (self.y[n - 1], 0.0, 0.0);
        }
        let i = self.x.partition_point(|&k| k <= x).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - x) / h, (x - self.x[i]) / h);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let v = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d = (y1 - y0) / h + ((3.0 * b * b - 1.0) * m1 - (3.0 * a * a - 1.0) * m0) * h / 6.0;
        let dd = a * m0 + b * m1;
        (v, d, dd)
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }
}

/// The six coefficient functions CA0, CA1, CA2, CN0, CN1, CN2 of Eqs. 3.7-3.8 as Mach
/// splines fitted to a Mach x alpha table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableAero {
    /// [CA0, CA1, CA2, CN0, CN1, CN2].
    pub fits: [MachSpline; 6],
    /// Where the table came from (for `check`).
    pub source: String,
}

/// Least-squares quadratic c0 + c1 a + c2 a^2 through (a_k, y_k) (at least 3 distinct a).
fn quadratic_fit(alpha: &[f64], y: &[f64]) -> Result<[f64; 3], String> {
    // Normal equations, scaled alpha for conditioning.
    let s = alpha.iter().fold(0.0_f64, |m, a| m.max(a.abs())).max(1e-12);
    let mut ata = [[0.0; 3]; 3];
    let mut aty = [0.0; 3];
    for (&a, &v) in alpha.iter().zip(y) {
        let t = a / s;
        let p = [1.0, t, t * t];
        for r in 0..3 {
            aty[r] += p[r] * v;
            for c in 0..3 {
                ata[r][c] += p[r] * p[c];
            }
        }
    }
    let m = nalgebra::Matrix3::from_fn(|r, c| ata[r][c]);
    let b = nalgebra::Vector3::from(aty);
    let z = m
        .lu()
        .solve(&b)
        .ok_or("the alpha values must hold at least 3 distinct angles")?;
    Ok([z[0], z[1] / s, z[2] / (s * s)])
}

impl TableAero {
    /// From a full grid: `ca[i][k]`, `cn[i][k]` at `mach[i]` and `alpha_rad[k]`.
    pub fn from_grid(
        mach: &[f64],
        alpha_rad: &[f64],
        ca: &[Vec<f64>],
        cn: &[Vec<f64>],
        source: &str,
    ) -> Result<Self, String> {
        let mut cols: [Vec<f64>; 6] = Default::default();
        for i in 0..mach.len() {
            let qa = quadratic_fit(alpha_rad, &ca[i])?;
            let qn = quadratic_fit(alpha_rad, &cn[i])?;
            for k in 0..3 {
                cols[k].push(qa[k]);
                cols[3 + k].push(qn[k]);
            }
        }
        let mut fits = Vec::with_capacity(6);
        for c in &cols {
            fits.push(MachSpline::new(mach, c)?);
        }
        Ok(Self {
            fits: fits.try_into().expect("six fits"),
            source: source.to_string(),
        })
    }

    /// Read a CSV table: a header naming the columns `mach`, `alpha_deg`, `ca`, `cn` (any
    /// order; `cd` and `cl` instead of `ca` and `cn` give drag and lift, turned into body
    /// axes by C_A = C_D cos(alpha) - C_L sin(alpha), C_N = C_D sin(alpha) +
    /// C_L cos(alpha)), then one row per grid point; every Mach number must have the same
    /// alpha values (at least 3), Mach numbers at least 2.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, String> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let header = rdr.headers().map_err(|e| e.to_string())?.clone();
        let col = |name: &str| header.iter().position(|h| h == name);
        let (im, ia) = match (col("mach"), col("alpha_deg")) {
            (Some(m), Some(a)) => (m, a),
            _ => return Err("the header must name the columns mach and alpha_deg".into()),
        };
        let body = match (col("ca"), col("cn"), col("cd"), col("cl")) {
            (Some(a), Some(n), None, None) => (a, n, false),
            (None, None, Some(d), Some(l)) => (d, l, true),
            _ => return Err("the header must name either ca and cn or cd and cl".into()),
        };
        let mut rows: Vec<(f64, f64, f64, f64)> = Vec::new();
        for (k, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| e.to_string())?;
            let num = |i: usize, name: &str| -> Result<f64, String> {
                let s = rec.get(i).unwrap_or("");
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("row {}: {name}: expected a number, got \"{s}\"", k + 1))
            };
            let (m, a) = (num(im, "mach")?, num(ia, "alpha_deg")?);
            let (c1, c2) = (num(body.0, "coefficient")?, num(body.1, "coefficient")?);
            let ar = a.to_radians();
            let (ca, cn) = if body.2 {
                let (s, c) = ar.sin_cos();
                (c1 * c - c2 * s, c1 * s + c2 * c)
            } else {
                (c1, c2)
            };
            rows.push((m, ar, ca, cn));
        }
        let mut mach: Vec<f64> = rows.iter().map(|r| r.0).collect();
        mach.sort_by(f64::total_cmp);
        mach.dedup();
        let first = mach.first().copied().unwrap_or(f64::NAN);
        let mut alpha: Vec<f64> = rows.iter().filter(|r| r.0 == first).map(|r| r.1).collect();
        alpha.sort_by(f64::total_cmp);
        if mach.len() < 2 || alpha.len() < 3 {
            return Err(format!(
                "expected at least 2 Mach numbers and 3 angles of attack, got {} and {}",
                mach.len(),
                alpha.len()
            ));
        }
        let (mut ca, mut cn) = (Vec::new(), Vec::new());
        for &m in &mach {
            let mut at: Vec<&(f64, f64, f64, f64)> = rows.iter().filter(|r| r.0 == m).collect();
            at.sort_by(|a, b| a.1.total_cmp(&b.1));
            if at.len() != alpha.len() || at.iter().zip(&alpha).any(|(r, a)| r.1 != *a) {
                return Err(format!(
                    "Mach {m}: expected the same angles of attack as Mach {first} ({} of them)",
                    alpha.len()
                ));
            }
            ca.push(at.iter().map(|r| r.2).collect());
            cn.push(at.iter().map(|r| r.3).collect());
        }
        Self::from_grid(&mach, &alpha, &ca, &cn, source)
    }

    /// True inside the Mach grid (end points included): the Mach slopes are the splines'
    /// there and 0 outside, as for the rational fits' clamp.
    pub fn inside(&self, mach: f64) -> bool {
        let k = self.fits[0].knots();
        (k[0]..=k[k.len() - 1]).contains(&mach)
    }

    /// (value, d/dMa, d2/dMa2) of CA0, CA1, CA2, CN0, CN1, CN2 at `mach`.
    pub fn taylor_at(&self, mach: f64) -> [(f64, f64, f64); 6] {
        std::array::from_fn(|k| self.fits[k].eval(mach))
    }

    /// (value, d/dMa) of [CA0, CA1, CA2] and [CN0, CN1, CN2] at `mach`, as
    /// [`super::RationalAero::fits_at`].
    pub(crate) fn fits_at(&self, mach: f64) -> [[(f64, f64); 3]; 2] {
        let t = self.taylor_at(mach);
        let p = |k: usize| (t[k].0, t[k].1);
        [[p(0), p(1), p(2)], [p(3), p(4), p(5)]]
    }

    /// Eqs. 3.7-3.8 with the table's coefficient functions.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> super::AeroCoefficients {
        super::AeroCoefficients::from_fits(&self.fits_at(mach), alpha_rad)
    }

    /// (C_A, C_N, C_N,alpha at alpha = 0).
    pub fn forces(&self, mach: f64, alpha_rad: f64) -> (f64, f64, f64) {
        let c = self.coefficients(mach, alpha_rad);
        (c.ca, c.cn, self.fits[4].eval(mach).0)
    }
}
