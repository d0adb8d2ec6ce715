//! The Dormand-Prince 5(4) tableau (DOPRI5) and Shampine's dense-output coefficients.
//!
//! Source: J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980) 19-26, Table 2; as printed in E. Hairer, S. P. Norsett,
//! G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Springer 1993,
//! Table II.5.2 (p. 178), and coded in Hairer's `dopri5.f` (constants `A21..A76`,
//! `E1..E7`). The dense output (continuous extension of order 4) is that of
//! L. F. Shampine, "Interpolation for Runge-Kutta methods", SIAM J. Numer. Anal. 22 (1985),
//! as coded in `dopri5.f` (`D1..D7`, subroutine `CONTD5`).
//!
//! The method is FSAL: the seventh stage is evaluated at the accepted 5th-order solution
//! and is the first stage of the next step. `E` holds b - b_hat (5th minus 4th order).

/// Stage nodes c_i.
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Coupling coefficients a_ij (row i, strictly lower triangle; the last row is b).
pub const A2: [f64; 1] = [1.0 / 5.0];
pub const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
pub const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
pub const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
pub const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// 5th-order weights b_i (= row 7 of a; b_2 = b_7 = 0).
pub const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];

/// Error weights e_i = b_i - b_hat_i (e_2 = 0).
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Shampine's dense-output weights d_i (d_2 = 0).
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Order of the error estimator + 1 is 5; the step-size exponent is 1/5.
pub const ORDER: f64 = 5.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// Row sums of a equal c, the weights sum to one, the error weights to zero.
    #[test]
    fn tableau_consistency() {
        let rows: [&[f64]; 5] = [&A2, &A3, &A4, &A5, &A6];
        for (i, row) in rows.iter().enumerate() {
            let s: f64 = row.iter().sum();
            assert!((s - C[i + 1]).abs() < 1e-15, "row {} sums to {s}", i + 2);
        }
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(E.iter().sum::<f64>().abs() < 1e-15);
        // Fifth-order condition sum b_i c_i^4 = 1/5.
        let s4: f64 = B.iter().zip(C.iter()).map(|(b, c)| b * c.powi(4)).sum();
        assert!((s4 - 0.2).abs() < 1e-15);
    }
}
