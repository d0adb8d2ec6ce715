//! Campaign statistics: the success rate with its Wilson 95 % interval and, for each
//! insertion error and the reserve, mean, sigma, min, max and the 0.135 / 50 / 99.865
//! percentiles (the 3-sigma points of a normal distribution).

use crate::output::campaign_row::{RunOutcome, RunRow};
use serde::Serialize;

/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval of k successes in n trials at 95 % (Wilson 1927).
pub fn wilson_95(k: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Percentile p (0..100) of sorted values, linear between order statistics
/// (x[(n-1) p/100]).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let pos = (n - 1) as f64 * p / 100.0;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Statistics of one quantity over the runs that have it.
/// The values are in the quantity's own unit (its name ends in it); a statistic that
/// needs more runs than there are (sigma of one run) is written as null.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Moments {
    pub name: String,
    pub count: usize,
    #[schemars(with = "Option<f64>")]
    pub mean: f64,
    /// Sample standard deviation (n - 1); null for one run.
    #[schemars(with = "Option<f64>")]
    pub sigma: f64,
    #[schemars(with = "Option<f64>")]
    pub min: f64,
    #[schemars(with = "Option<f64>")]
    pub max: f64,
    #[schemars(with = "Option<f64>")]
    pub p0_135: f64,
    #[schemars(with = "Option<f64>")]
    pub p50: f64,
    #[schemars(with = "Option<f64>")]
    pub p99_865: f64,
}

impl Moments {
    pub fn of(name: &str, values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = if n > 0 {
            v.iter().sum::<f64>() / n as f64
        } else {
            f64::NAN
        };
        let sigma = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        Self {
            name: name.to_string(),
            count: n,
            mean,
            sigma,
            min: v.first().copied().unwrap_or(f64::NAN),
            max: v.last().copied().unwrap_or(f64::NAN),
            p0_135: percentile(&v, 0.135),
            p50: percentile(&v, 50.0),
            p99_865: percentile(&v, 99.865),
        }
    }
}

/// The statistics of a set of rows.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CampaignStats {
    pub runs: usize,
    pub orbit_reached: usize,
    pub missed: usize,
    pub guidance_failure: usize,
    pub flight_failure: usize,
    pub time_cap: usize,
    /// Fraction of the runs that reached the orbit (0-1); null for no runs.
    #[schemars(with = "Option<f64>")]
    pub success_rate: f64,
    /// Wilson score interval at 95 %.
    pub success_rate_95: (f64, f64),
    /// Over the runs flown to cut-off (reached or missed).
    pub quantities: Vec<Moments>,
    /// Total and mean wall time of the runs (s).
    pub total_run_wall_s: f64,
    #[schemars(with = "Option<f64>")]
    pub mean_run_wall_s: f64,
}

/// How a summarised quantity is read from a row.
pub type Reader = fn(&RunRow) -> Option<f64>;

/// The quantities a campaign summarises, with how each is read from a row.
pub const QUANTITIES: [(&str, Reader); 10] = [
    ("delta_r_m", |r| r.delta_r_m),
    ("delta_v_mps", |r| r.delta_v_mps),
    ("delta_gamma_deg", |r| r.delta_gamma_deg),
    ("delta_i_deg", |r| r.delta_i_deg),
    ("delta_e", |r| r.delta_e),
    ("delta_omega_deg", |r| r.delta_omega_deg),
    ("reserve_kg", |r| r.reserve_kg),
    ("final_mass_kg", |r| r.final_mass_kg),
    ("peak_q_pa", |r| r.peak_q_pa),
    ("peak_axial_g", |r| r.peak_axial_g),
];

impl CampaignStats {
    pub fn of(rows: &[RunRow]) -> Self {
        let count = |o: RunOutcome| rows.iter().filter(|r| r.outcome == o).count();
        let n = rows.len();
        let ok = count(RunOutcome::OrbitReached);
        let quantities = QUANTITIES
            .iter()
            .filter_map(|(name, get)| {
                let v: Vec<f64> = rows.iter().filter_map(get).collect();
                (!v.is_empty()).then(|| Moments::of(name, &v))
            })
            .collect();
        let wall: f64 = rows.iter().map(|r| r.wall_s).sum();
        Self {
            runs: n,
            orbit_reached: ok,
            missed: count(RunOutcome::Missed),
            guidance_failure: count(RunOutcome::GuidanceFailure),
            flight_failure: count(RunOutcome::FlightFailure),
            time_cap: count(RunOutcome::TimeCap),
            success_rate: if n > 0 {
                ok as f64 / n as f64
            } else {
                f64::NAN
            },
            success_rate_95: wilson_95(ok as u64, n as u64),
            quantities,
            total_run_wall_s: wall,
            mean_run_wall_s: if n > 0 { wall / n as f64 } else { f64::NAN },
        }
    }

    /// "N of M runs reached the orbit (P %, Wilson 95 % interval A-B %); missed ...": the
    /// campaign's outcome in one sentence, for the table and the command line.
    pub fn success_sentence(&self) -> String {
        format!(
            "{} of {} runs reached the orbit ({:.2} %, Wilson 95 % interval {:.2}-{:.2} %); missed {}, guidance failure {}, flight failure {}, time cap {}",
            self.orbit_reached,
            self.runs,
            100.0 * self.success_rate,
            100.0 * self.success_rate_95.0,
            100.0 * self.success_rate_95.1,
            self.missed,
            self.guidance_failure,
            self.flight_failure,
            self.time_cap
        )
    }

    /// The table as Markdown.
    pub fn markdown(&self, title: &str) -> String {
        let mut s = format!("# {title}\n\n");
        s += &format!("Success: {}.\n\n", self.success_sentence());
        s += "| quantity | n | mean | sigma | min | 0.135 % | 50 % | 99.865 % | max |\n";
        s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        for m in &self.quantities {
            s += &format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                m.name,
                m.count,
                g(m.mean),
                g(m.sigma),
                g(m.min),
                g(m.p0_135),
                g(m.p50),
                g(m.p99_865),
                g(m.max)
            );
        }
        s
    }

    /// The table as CSV (one row per quantity).
    pub fn csv(&self) -> String {
        let mut s = String::from("quantity,count,mean,sigma,min,p0_135,p50,p99_865,max\n");
        for m in &self.quantities {
            s += &format!(
                "{},{},{},{},{},{},{},{},{}\n",
                m.name, m.count, m.mean, m.sigma, m.min, m.p0_135, m.p50, m.p99_865, m.max
            );
        }
        s
    }
}

/// Four significant digits.
fn g(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
        format!("{x:.3e}")
    } else {
        let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{x:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_the_formula_values() {
        // 95 of 100: Wilson interval 0.8883-0.9785 (standard tables).
        let (lo, hi) = wilson_95(95, 100);
        assert!(
            (lo - 0.8883).abs() < 1e-4 && (hi - 0.9785).abs() < 1e-4,
            "{lo} {hi}"
        );
        // 1000 of 1000: lower bound 0.99617.
        let (lo, hi) = wilson_95(1000, 1000);
        assert!((lo - 0.99617).abs() < 1e-5 && hi == 1.0, "{lo}");
        assert_eq!(wilson_95(0, 0), (0.0, 1.0));
    }

    #[test]
    fn percentiles_interpolate_order_statistics() {
        let v: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(percentile(&v, 50.0), 50.0);
        assert!((percentile(&v, 0.135) - 0.135).abs() < 1e-12);
        assert!((percentile(&v, 99.865) - 99.865).abs() < 1e-12);
        let m = Moments::of("x", &[3.0, 1.0, f64::NAN, 2.0]);
        assert_eq!(
            (m.count, m.mean, m.sigma, m.min, m.max),
            (3, 2.0, 1.0, 1.0, 3.0)
        );
    }
}
