//! Stumpff functions c2, c3 of the universal-variable Kepler problem and their
//! psi-derivatives (e.g. Vallado, "Fundamentals of Astrodynamics and Applications",
//! Sec. 2.3; Battin 1999, Sec. 4.5):
//!
//! c2(psi) = (1 - cos sqrt(psi))/psi,  c3(psi) = (sqrt(psi) - sin sqrt(psi))/psi^(3/2)
//! for psi > 0, the hyperbolic forms for psi < 0, c2(0) = 1/2, c3(0) = 1/6;
//! dc2/dpsi = (1 - psi c3 - 2 c2)/(2 psi),  dc3/dpsi = (c2 - 3 c3)/(2 psi).
//!
//! For |psi| < [`SERIES_LIMIT`] the Maclaurin series c2 = sum (-psi)^k/(2k+2)!,
//! c3 = sum (-psi)^k/(2k+3)! and their term-by-term derivatives are used: the closed forms
//! lose digits to cancellation there (the derivatives as ~1e-16/|psi|).

/// |psi| below which the series are used.
pub const SERIES_LIMIT: f64 = 1.0;

/// Series terms: at |psi| = 1 the first neglected term is 1/28! ~ 3e-30 (c2), far below
/// rounding.
const SERIES_TERMS: usize = 13;

/// c2, c3 and their derivatives at one psi.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stumpff {
    pub c2: f64,
    pub c3: f64,
    /// dc2/dpsi.
    pub dc2: f64,
    /// dc3/dpsi.
    pub dc3: f64,
}

/// Stumpff functions and derivatives at `psi`.
pub fn stumpff(psi: f64) -> Stumpff {
    if psi.abs() < SERIES_LIMIT {
        return series(psi);
    }
    let (c2, c3) = if psi > 0.0 {
        let s = psi.sqrt();
        ((1.0 - s.cos()) / psi, (s - s.sin()) / (psi * s))
    } else {
        let s = (-psi).sqrt();
        ((s.cosh() - 1.0) / (-psi), (s.sinh() - s) / (-psi * s))
    };
    Stumpff {
        c2,
        c3,
        dc2: (1.0 - psi * c3 - 2.0 * c2) / (2.0 * psi),
        dc3: (c2 - 3.0 * c3) / (2.0 * psi),
    }
}

fn series(psi: f64) -> Stumpff {
    // term2 = (-psi)^k/(2k+2)!, term3 = (-psi)^k/(2k+3)!, summed from the smallest terms
    // up for accuracy.
    let mut t2 = [0.0; SERIES_TERMS];
    let mut t3 = [0.0; SERIES_TERMS];
    t2[0] = 0.5;
    t3[0] = 1.0 / 6.0;
    for k in 1..SERIES_TERMS {
        let kf = k as f64;
        t2[k] = t2[k - 1] * (-psi) / ((2.0 * kf + 1.0) * (2.0 * kf + 2.0));
        t3[k] = t3[k - 1] * (-psi) / ((2.0 * kf + 2.0) * (2.0 * kf + 3.0));
    }
    let (mut c2, mut c3, mut dc2, mut dc3) = (0.0, 0.0, 0.0, 0.0);
    for k in (0..SERIES_TERMS).rev() {
        c2 += t2[k];
        c3 += t3[k];
    }
    // d/dpsi of (-psi)^k/(2k+2)! is -k (-psi)^(k-1)/(2k+2)!; with a(k) = (-psi)^(k-1)/..
    // written through the previous term to avoid dividing by psi.
    let mut p = 1.0; // (-psi)^(k-1)
    let mut fact2 = 24.0; // (2k+2)! at k = 1
    let mut fact3 = 120.0; // (2k+3)! at k = 1
    let mut d2 = [0.0; SERIES_TERMS];
    let mut d3 = [0.0; SERIES_TERMS];
    for k in 1..SERIES_TERMS {
        let kf = k as f64;
        d2[k] = -kf * p / fact2;
        d3[k] = -kf * p / fact3;
        p *= -psi;
        fact2 *= (2.0 * kf + 3.0) * (2.0 * kf + 4.0);
        fact3 *= (2.0 * kf + 4.0) * (2.0 * kf + 5.0);
    }
    for k in (1..SERIES_TERMS).rev() {
        dc2 += d2[k];
        dc3 += d3[k];
    }
    Stumpff { c2, c3, dc2, dc3 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed forms evaluated with no series, for comparison away from psi = 0.
    fn closed(psi: f64) -> (f64, f64) {
        if psi > 0.0 {
            let s = psi.sqrt();
            ((1.0 - s.cos()) / psi, (s - s.sin()) / (psi * s))
        } else {
            let s = (-psi).sqrt();
            ((s.cosh() - 1.0) / (-psi), (s.sinh() - s) / (-psi * s))
        }
    }

    #[test]
    fn values_at_zero_and_continuity_at_the_series_limit() {
        let z = stumpff(0.0);
        assert_eq!((z.c2, z.c3), (0.5, 1.0 / 6.0));
        assert!((z.dc2 + 1.0 / 24.0).abs() < 1e-17 && (z.dc3 + 1.0 / 120.0).abs() < 1e-17);
        for psi in [-SERIES_LIMIT, SERIES_LIMIT] {
            for x in [psi * (1.0 - 1e-12), psi * (1.0 + 1e-12)] {
                let s = stumpff(x);
                let (c2, c3) = closed(x);
                assert!(
                    (s.c2 - c2).abs() < 2e-16 && (s.c3 - c3).abs() < 2e-16,
                    "psi {x}"
                );
                // The closed-form derivative at |psi| = 1 carries ~1e-16 of cancellation.
                let d2 = (1.0 - x * c3 - 2.0 * c2) / (2.0 * x);
                let d3 = (c2 - 3.0 * c3) / (2.0 * x);
                assert!(
                    (s.dc2 - d2).abs() < 1e-15 && (s.dc3 - d3).abs() < 1e-15,
                    "psi {x}"
                );
            }
        }
    }

    /// Five-point central differences, step h = 1e-3 * max(1, |psi|): truncation
    /// ~h^4 c^(5)/30 and rounding ~1e-16/h, both below the 1e-9 relative tolerance.
    #[test]
    fn derivatives_match_central_differences() {
        let psis: [f64; 13] = [
            -60.0, -3.0, -1.0, -0.4, -1e-3, 0.0, 1e-3, 0.7, 1.0, 2.5, 39.0, 40.0, 400.0,
        ];
        for psi in psis {
            let h = 1e-3 * f64::max(1.0, psi.abs());
            let at = |k: f64| stumpff(psi + k * h);
            let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
            let five = |a: f64, b: f64, c: f64, d: f64| (8.0 * (a - b) - (c - d)) / (12.0 * h);
            let s = stumpff(psi);
            let fd2 = five(p1.c2, m1.c2, p2.c2, m2.c2);
            let fd3 = five(p1.c3, m1.c3, p2.c3, m2.c3);
            let tol2 = 1e-9 * s.dc2.abs().max(1e-3 / f64::max(1.0, psi.abs()));
            let tol3 = 1e-9 * s.dc3.abs().max(1e-3 / f64::max(1.0, psi.abs()));
            assert!(
                (fd2 - s.dc2).abs() < tol2,
                "psi {psi}: dc2 {} fd {fd2}",
                s.dc2
            );
            assert!(
                (fd3 - s.dc3).abs() < tol3,
                "psi {psi}: dc3 {} fd {fd3}",
                s.dc3
            );
        }
    }
}
