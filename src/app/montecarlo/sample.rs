//! Draws from the distributions of `[dispersions]` and first-order Gauss-Markov
//! processes in altitude.

use super::rng::RunRng;
use crate::mission::dispersions::Distribution;

/// Most rejections of a truncated normal before giving up: the validated bounds accept
/// at least 38 % of the draws, so this is never reached in practice (0.62^1000).
const MAX_REJECTIONS: usize = 1000;

/// One draw.
pub fn draw(d: &Distribution, rng: &mut RunRng) -> f64 {
    match *d {
        Distribution::Normal { mean, sigma } => mean + sigma * rng.normal(),
        Distribution::TruncatedNormal {
            mean,
            sigma,
            low,
            high,
        } => {
            for _ in 0..MAX_REJECTIONS {
                let x = mean + sigma * rng.normal();
                if (low..=high).contains(&x) {
                    return x;
                }
            }
            mean
        }
        Distribution::Uniform { low, high } => low + (high - low) * rng.uniform(),
    }
}

/// A stationary first-order Gauss-Markov process sampled at n equally spaced points
/// `step` apart: x_0 ~ N(0, sigma^2), x_{k+1} = phi x_k + sqrt(1 - phi^2) sigma w_k with
/// phi = exp(-step / correlation) (the exact discretisation of dx/dh = -x/L + noise), so
/// every x_k has standard deviation sigma and corr(x_j, x_k) = exp(-|h_j - h_k| / L).
pub fn gauss_markov(
    n: usize,
    step: f64,
    correlation: f64,
    sigma: f64,
    rng: &mut RunRng,
) -> Vec<f64> {
    let phi = (-step / correlation).exp();
    let drive = (1.0 - phi * phi).sqrt() * sigma;
    let mut out = Vec::with_capacity(n);
    let mut x = sigma * rng.normal();
    for k in 0..n {
        if k > 0 {
            x = phi * x + drive * rng.normal();
        }
        out.push(x);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distributions_have_their_moments_and_bounds() {
        let mut r = RunRng::new(11, 0);
        let n = 100_000;
        let u = Distribution::Uniform {
            low: 2.0,
            high: 4.0,
        };
        let xs: Vec<f64> = (0..n).map(|_| draw(&u, &mut r)).collect();
        assert!(xs.iter().all(|x| (2.0..4.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / n as f64;
        // sigma of a uniform on [2, 4] is 2/sqrt(12); 5 standard errors.
        assert!((mean - 3.0).abs() < 5.0 * 0.5774 / (n as f64).sqrt());
        let t = Distribution::TruncatedNormal {
            mean: 0.0,
            sigma: 1.0,
            low: -1.0,
            high: 2.0,
        };
        let ts: Vec<f64> = (0..n).map(|_| draw(&t, &mut r)).collect();
        assert!(ts.iter().all(|x| (-1.0..=2.0).contains(x)));
        // Mean of N(0,1) truncated to [-1, 2]: (phi(-1) - phi(2)) / (Phi(2) - Phi(-1)).
        let expect = (0.241_970_724_519_143_3 - 0.053_990_966_513_188_06)
            / (0.977_249_868_051_820_8 - 0.158_655_253_931_457_05);
        let m = ts.iter().sum::<f64>() / n as f64;
        assert!(
            (m - expect).abs() < 5.0 / (n as f64).sqrt(),
            "{m} vs {expect}"
        );
        let z = Distribution::Normal {
            mean: 0.25,
            sigma: 0.0,
        };
        assert_eq!(draw(&z, &mut r), 0.25);
    }

    #[test]
    fn gauss_markov_has_its_variance_and_correlation() {
        let mut r = RunRng::new(5, 9);
        let (n, step, l, sigma) = (200_000, 100.0, 1000.0, 2.0);
        let x = gauss_markov(n, step, l, sigma, &mut r);
        let var = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
        let lag = 10; // 1000 m: correlation exp(-1)
        let cov = x.windows(lag + 1).map(|w| w[0] * w[lag]).sum::<f64>() / (n - lag) as f64;
        // Effective sample size ~ n step / (2 L) = 10^4: a few per cent of statistical error.
        assert!((var / (sigma * sigma) - 1.0).abs() < 0.05, "{var}");
        assert!((cov / var - (-1.0f64).exp()).abs() < 0.05, "{}", cov / var);
        assert!(gauss_markov(5, 1.0, 1.0, 0.0, &mut r)
            .iter()
            .all(|&v| v == 0.0));
    }
}
