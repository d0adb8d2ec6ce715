//! The junction guess of the lift-off plan (`[guess]`, `robustness.guesses`): the state at
//! tau_1 the first junction iteration (Sec. 5.1) starts from, checked against the site.

use super::checks::{above_upto, closed, issue, join, num, Checked};
use super::derived::inclination_reachable;
use super::plausible::MAX_GUESS_SPEED_MPS;
use super::raw::RawGuess;
use super::{JunctionGuess, Start};
use crate::model::planet::LaunchSite;
use crate::model::vehicle::Vehicle;

/// A `[guess]`-like table at `prefix` (`guess`, `robustness.guesses[2]`).
pub(super) fn validate_guess(
    prefix: &str,
    raw: &RawGuess,
    site: &LaunchSite,
    start: &Start,
    v: &Vehicle,
) -> Checked<JunctionGuess> {
    if let Start::State(s) = start {
        if !v.segments[s.segment].atmospheric {
            return Err(issue(
                prefix,
                format!("[{prefix}] seeds the atmospheric solver, but [start] begins in a vacuum segment"),
            ));
        }
    }
    let r1_km = raw.r1_km;
    if !(r1_km.is_finite() && r1_km > 0.0 && r1_km <= 1000.0) {
        return Err(issue(
            join(prefix, "r1_km"),
            format!(
                "expected a junction altitude in (0, 1000] km, got {}",
                num(r1_km)
            ),
        ));
    }
    let gamma1_deg = raw.gamma1_deg;
    if !(gamma1_deg.is_finite() && gamma1_deg.abs() < 90.0) {
        return Err(issue(
            join(prefix, "gamma1_deg"),
            format!(
                "expected a flight-path angle in (-90, 90) deg, got {}",
                num(gamma1_deg)
            ),
        ));
    }
    Ok(JunctionGuess {
        r1_km,
        v1_mps: above_upto(
            &join(prefix, "v1_mps"),
            raw.v1_mps,
            0.0,
            MAX_GUESS_SPEED_MPS,
            "m/s",
        )?,
        gamma1_deg,
        inclination_deg: reachable_inclination(
            &join(prefix, "inclination_deg"),
            raw.inclination_deg,
            site,
        )?,
    })
}

/// Inclination in [0, 180] deg that some azimuth from the site reaches (Eq. 3.9).
pub(super) fn reachable_inclination(field: &str, i_deg: f64, site: &LaunchSite) -> Checked<f64> {
    let i_deg = closed(field, i_deg, 0.0, 180.0, "deg")?;
    if !inclination_reachable(site.latitude_deg, i_deg) {
        let lo = site.latitude_deg.abs();
        return Err(issue(
            field,
            format!(
                "no launch azimuth from latitude {} deg reaches inclination {i_deg} deg \
                 (Eq. 3.9 needs |cos i| <= cos(latitude): expected i in [{lo}, {}] deg)",
                site.latitude_deg,
                180.0 - lo
            ),
        ));
    }
    Ok(i_deg)
}
