//! The scalar the Jacobian's model is written in ([`Num`]: f64 or [`Dual9`]) and the
//! hand-written forward-mode dual number over the 9 directions of r, V and p_V.
//!
//! Why not `num_dual::DualSVec64<9>` (used before): its derivative part is an
//! `Option<SVector>` (`None` for constants), so every operation branches on it and moves an
//! 88-byte value through `Option` plumbing the optimiser does not see through. [`Dual9`] is
//! a plain `Copy` array with inlined operators, which the compiler vectorises (a dual
//! 3-vector dot product is ~115 SSE2 instructions). Measured with cachegrind on
//! `ascent plan missions/ch6-m3.toml` (4860 Jacobians with FD):
//! - one Jacobian: 40.2k instructions with num-dual, 20.9k now (this type and the smaller
//!   savings in [`super`]: real-vector products, 1_Vr and K v^2 computed once,
//!   C_N,alpha(Ma, 0) without the full coefficient evaluation);
//! - the whole plan, FD: 685M instructions before, 602M with this type alone, 590M in all;
//!   FPI (~1500 Jacobians, 2.5 % of its plan now): 1.259G before, 1.232G.
//!
//! The results are unchanged to the bit (the plan's profile and summary).
//!
//! The derivative formulas are the usual ones, evaluated in num-dual's operation order, so
//! that the Jacobians are the same bits as with `DualSVec64<9>` (the robustness matrices pin
//! iteration and throttle-update counts that move with the last bit of the Jacobian). The
//! one exception: atan2(y, x) for x negligible against y, where num-dual's d(y/x)/(1 + q^2)
//! is NaN (x = 0) and [`Dual9`] evaluates (x dy - y dx)/(x^2 + y^2).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The number of directions of [`Dual9`]: r, V and p_V (the p_r columns of the Jacobian are
/// constant; module docs of [`super`]).
pub(crate) const DIRECTIONS: usize = 9;

/// |x|/max(1, |y|) up to which [`Dual9`]'s atan2(y, x) avoids the quotient y/x (its 1/x^2
/// overflows below ~1e-154).
const ATAN2_TINY_X: f64 = 1e-100;

/// The scalar the model is evaluated in: f64 (the rhs itself) or [`Dual9`] (the rhs and
/// its derivatives along 9 directions). Exactly the operations the Jacobian's model uses.
pub(crate) trait Num:
    Copy
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The real part.
    fn re(self) -> f64;
    fn zero() -> Self;
    fn sqrt(self) -> Self;
    fn recip(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn asin(self) -> Self;
    /// atan2(self, x), self the ordinate.
    fn atan2(self, x: Self) -> Self;
}

impl Num for f64 {
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn zero() -> Self {
        0.0
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn recip(self) -> Self {
        f64::recip(self)
    }
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline]
    fn asin(self) -> Self {
        f64::asin(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
}

/// A dual number re + sum_k eps[k] e_k over 9 directions (e_j e_k = 0): the value and its
/// directional derivatives, carried through every operation by the chain rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual9 {
    pub re: f64,
    pub eps: [f64; DIRECTIONS],
}

impl Dual9 {
    /// re with derivative 1 along direction `k` (0 along the others).
    #[inline]
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; DIRECTIONS];
        eps[k] = 1.0;
        Self { re, eps }
    }

    /// f(self) from f(re) and f'(re).
    #[inline]
    fn chain(self, f0: f64, f1: f64) -> Self {
        Self {
            re: f0,
            eps: self.eps.map(|e| e * f1),
        }
    }
}

impl From<f64> for Dual9 {
    #[inline]
    fn from(re: f64) -> Self {
        Self {
            re,
            eps: [0.0; DIRECTIONS],
        }
    }
}

impl Add for Dual9 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self {
            re: self.re + o.re,
            eps: std::array::from_fn(|k| self.eps[k] + o.eps[k]),
        }
    }
}

impl Sub for Dual9 {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self {
            re: self.re - o.re,
            eps: std::array::from_fn(|k| self.eps[k] - o.eps[k]),
        }
    }
}

// The product and quotient rules mix the operators (clippy's suspicious_arithmetic_impl).
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dual9 {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        Self {
            re: self.re * o.re,
            eps: std::array::from_fn(|k| self.eps[k] * o.re + o.eps[k] * self.re),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for Dual9 {
    type Output = Self;
    /// (a/b)' = (a' b - b' a)/b^2, as (a' b - b' a) (1/b) (1/b).
    #[inline]
    fn div(self, o: Self) -> Self {
        let inv = o.re.recip();
        Self {
            re: self.re * inv,
            eps: std::array::from_fn(|k| (self.eps[k] * o.re - o.eps[k] * self.re) * inv * inv),
        }
    }
}

impl Neg for Dual9 {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self {
            re: -self.re,
            eps: self.eps.map(|e| -e),
        }
    }
}

impl Add<f64> for Dual9 {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Self {
            re: self.re + o,
            ..self
        }
    }
}

impl Sub<f64> for Dual9 {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Self {
            re: self.re - o,
            ..self
        }
    }
}

impl Mul<f64> for Dual9 {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        Self {
            re: self.re * o,
            eps: self.eps.map(|e| e * o),
        }
    }
}

impl Div<f64> for Dual9 {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        Self {
            re: self.re / o,
            eps: self.eps.map(|e| e / o),
        }
    }
}

impl Num for Dual9 {
    #[inline]
    fn re(self) -> f64 {
        self.re
    }
    #[inline]
    fn zero() -> Self {
        Self::from(0.0)
    }
    /// d sqrt(x) = dx sqrt(x) (1/x) / 2.
    #[inline]
    fn sqrt(self) -> Self {
        let f0 = self.re.sqrt();
        self.chain(f0, f0 * self.re.recip() * 0.5)
    }
    /// d (1/x) = -dx (1/x)^2.
    #[inline]
    fn recip(self) -> Self {
        let f0 = self.re.recip();
        self.chain(f0, -f0 * f0)
    }
    /// d sin(x) = dx cos(x), d cos(x) = -dx sin(x).
    #[inline]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, c), self.chain(c, -s))
    }
    /// d asin(x) = dx sqrt(1/(1 - x^2)).
    #[inline]
    fn asin(self) -> Self {
        let f1 = (1.0 - self.re * self.re).recip().sqrt();
        self.chain(self.re.asin(), f1)
    }
    /// d atan2(y, x) = (x dy - y dx)/(x^2 + y^2), evaluated as num-dual does, as
    /// d(y/x)/(1 + (y/x)^2) (the same bits as before, which the pinned iteration counts of
    /// the robustness matrices depend on), except where x is negligible against y
    /// (|x| <= `ATAN2_TINY_X` max(1, |y|)): there 1/x^2 overflows (NaN at x = 0) and the
    /// formula is used as it stands.
    #[inline]
    fn atan2(self, x: Self) -> Self {
        let y = self;
        let re = y.re.atan2(x.re);
        if x.re.abs() <= ATAN2_TINY_X * y.re.abs().max(1.0) {
            let inv = (x.re * x.re + y.re * y.re).recip();
            return Self {
                re,
                eps: std::array::from_fn(|k| (x.re * y.eps[k] - y.re * x.eps[k]) * inv),
            };
        }
        let q = y / x;
        let rec = (1.0 + q.re * q.re).recip();
        Self {
            re,
            eps: q.eps.map(|e| e * rec),
        }
    }
}
