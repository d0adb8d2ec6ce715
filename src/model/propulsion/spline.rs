//! Natural cubic spline of the back-pressure thrust change DeltaT(h) (Eq. 3.5, Sec. 3.2).

use crate::model::vehicle::BackPressure;

/// DeltaT(h) as a natural cubic spline through the table nodes (second derivative zero
/// at both ends). Outside the table the end values are held (slope 0).
#[derive(Debug, Clone, PartialEq)]
pub struct BackPressureSpline {
    altitude_m: Vec<f64>,
    delta_thrust_n: Vec<f64>,
    /// Second derivative at each node (N/m^2).
    curvature: Vec<f64>,
}

impl BackPressureSpline {
    /// Fits the spline. The table needs at least 2 nodes, as many thrust values as
    /// altitudes, finite values and strictly increasing altitudes.
    pub fn new(table: &BackPressure) -> Result<Self, String> {
        let (x, y) = (&table.altitude_m, &table.delta_thrust_n);
        if x.len() != y.len() {
            return Err(format!(
                "back pressure: {} altitudes but {} thrust values: must be equal",
                x.len(),
                y.len()
            ));
        }
        if x.len() < 2 {
            return Err(format!(
                "back pressure: {} nodes: at least 2 are needed",
                x.len()
            ));
        }
        if let Some(v) = x.iter().chain(y).find(|v| !v.is_finite()) {
            return Err(format!("back pressure: value {v}: must be finite"));
        }
        if let Some(w) = x.windows(2).find(|w| w[1] <= w[0]) {
            return Err(format!(
                "back pressure: altitude {} m follows {} m: altitudes must increase strictly",
                w[1], w[0]
            ));
        }
        Ok(Self {
            altitude_m: x.clone(),
            delta_thrust_n: y.clone(),
            curvature: natural_curvature(x, y),
        })
    }

    /// DeltaT (N) and dDeltaT/dh (N/m) at `altitude_m`.
    pub fn eval(&self, altitude_m: f64) -> (f64, f64) {
        let (x, y, m) = (&self.altitude_m, &self.delta_thrust_n, &self.curvature);
        let n = x.len();
        if altitude_m <= x[0] {
            return (y[0], 0.0);
        }
        if altitude_m >= x[n - 1] {
            return (y[n - 1], 0.0);
        }
        let i = x.partition_point(|&xi| xi <= altitude_m) - 1;
        let h = x[i + 1] - x[i];
        let t = altitude_m - x[i];
        let b = (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
        let c = 0.5 * m[i];
        let d = (m[i + 1] - m[i]) / (6.0 * h);
        (
            y[i] + t * (b + t * (c + t * d)),
            b + t * (2.0 * c + 3.0 * t * d),
        )
    }
}

/// Node second derivatives of the natural cubic spline through (x, y), by the Thomas
/// algorithm on the tridiagonal system
/// h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i - s_{i-1}),
/// M_0 = M_{n-1} = 0, with h_i the node spacings and s_i the secant slopes.
fn natural_curvature(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let s: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    // Forward sweep over the interior unknowns M_1 .. M_{n-2}.
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = 6.0 * (s[i] - s[i - 1]);
        if i > 1 {
            let w = h[i - 1] / diag[i - 1];
            diag[i] -= w * h[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
    }
    for i in (1..n - 1).rev() {
        m[i] = (rhs[i] - h[i] * m[i + 1]) / diag[i];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(x: &[f64], y: &[f64]) -> BackPressure {
        BackPressure {
            altitude_m: x.to_vec(),
            delta_thrust_n: y.to_vec(),
        }
    }

    /// A bell-nozzle-like loss: -p_a(h) A_e with p_a exponential, at uneven nodes.
    fn bell() -> BackPressureSpline {
        let x = [
            0.0, 2_000.0, 5_000.0, 10_000.0, 18_000.0, 30_000.0, 50_000.0,
        ];
        let y: Vec<f64> = x
            .iter()
            .map(|h: &f64| -2.0e5 * (-h / 7_000.0).exp())
            .collect();
        BackPressureSpline::new(&table(&x, &y)).unwrap()
    }

    #[test]
    fn interpolates_the_nodes() {
        let s = bell();
        for (x, y) in s.altitude_m.iter().zip(&s.delta_thrust_n) {
            assert!((s.eval(*x).0 - y).abs() <= 1e-9 * y.abs(), "node {x}");
        }
    }

    #[test]
    fn is_natural_and_c2() {
        let s = bell();
        assert_eq!((s.curvature[0], s.curvature[6]), (0.0, 0.0));
        // Slope continuity at interior nodes: one-sided slopes 1e-6 m either side.
        for &x in &s.altitude_m[1..6] {
            let (l, r) = (s.eval(x - 1e-6).1, s.eval(x + 1e-6).1);
            assert!(
                (l - r).abs() < 1e-6 * l.abs().max(1.0),
                "slope jump at {x}: {l} vs {r}"
            );
        }
    }

    #[test]
    fn slope_matches_central_differences() {
        // Step 0.01 m on a cubic: truncation d h^2 ~ 1e-14 N/m; rounding eps 2e5 / h ~
        // 2e-9 N/m. Slopes are O(1..30) N/m; tolerance 1e-7 relative, floor 1 N/m.
        let s = bell();
        let h = 1e-2;
        let mut alt = 137.0;
        while alt < 50_000.0 {
            let fd = (s.eval(alt + h).0 - s.eval(alt - h).0) / (2.0 * h);
            let an = s.eval(alt).1;
            assert!(
                (an - fd).abs() < 1e-7 * an.abs().max(1.0),
                "at {alt}: {an} vs {fd}"
            );
            alt += 731.0;
        }
    }

    #[test]
    fn reproduces_a_cubic_with_zero_end_curvature_and_lines() {
        // Two nodes: the straight line through them.
        let s = BackPressureSpline::new(&table(&[0.0, 10.0], &[1.0, 21.0])).unwrap();
        assert_eq!(s.eval(2.5), (6.0, 2.0));
        // A line is reproduced exactly by a natural spline at any nodes.
        let x = [0.0, 1.0, 3.0, 7.0, 8.0];
        let y: Vec<f64> = x.iter().map(|v| 4.0 - 0.5 * v).collect();
        let s = BackPressureSpline::new(&table(&x, &y)).unwrap();
        let (v, d) = s.eval(5.5);
        assert!((v - 1.25).abs() < 1e-14 && (d + 0.5).abs() < 1e-14);
    }

    #[test]
    fn holds_the_end_values_outside() {
        let s = bell();
        let (lo, hi) = (s.delta_thrust_n[0], s.delta_thrust_n[6]);
        assert_eq!(s.eval(-50.0), (lo, 0.0));
        assert_eq!(s.eval(1e6), (hi, 0.0));
    }

    #[test]
    fn rejects_bad_tables() {
        let bad = [
            table(&[0.0, 1.0], &[0.0]),
            table(&[0.0], &[0.0]),
            table(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]),
            table(&[0.0, f64::NAN], &[0.0, 1.0]),
        ];
        let want = ["must be equal", "at least 2", "increase strictly", "finite"];
        for (t, w) in bad.iter().zip(want) {
            let e = BackPressureSpline::new(t).unwrap_err();
            assert!(e.contains(w), "{e}");
        }
    }
}
