//! `[[robustness.guesses]]`: the initial guesses of a cold-start robustness matrix
//! (Sec. 7.3, Tables 7.2-7.4), each checked like `[guess]` at its own key path
//! (`robustness.guesses[2].v1_mps`), with unique ids.

use super::checks::{issue, join, Checked};
use super::guess::validate_guess;
use super::raw::{RawEndoSolver, RawGuess, RawRobustness};
use super::{EndoSolver, RobustnessGuess, Start};
use crate::model::planet::LaunchSite;
use crate::model::vehicle::Vehicle;

/// Check every entry of `[robustness]` (see docs/mission-format.md).
pub(crate) fn validate_robustness(
    raw: &RawRobustness,
    site: &LaunchSite,
    start: &Start,
    vehicle: &Vehicle,
) -> Checked<Vec<RobustnessGuess>> {
    let mut out: Vec<RobustnessGuess> = Vec::with_capacity(raw.guesses.len());
    for (k, g) in raw.guesses.iter().enumerate() {
        let prefix = format!("robustness.guesses[{k}]");
        if let Some(j) = out.iter().position(|o| o.id == g.id) {
            return Err(issue(
                join(&prefix, "id"),
                format!(
                    "expected a unique guess id, got {} (already the id of robustness.guesses[{j}])",
                    g.id
                ),
            ));
        }
        let plain = RawGuess {
            r1_km: g.r1_km,
            v1_mps: g.v1_mps,
            gamma1_deg: g.gamma1_deg,
            inclination_deg: g.inclination_deg,
        };
        let guess = validate_guess(&prefix, &plain, site, start, vehicle)?;
        let table_works = match &g.table_works {
            None => None,
            Some(list) => {
                let mut solvers: Vec<EndoSolver> = Vec::with_capacity(list.len());
                for (n, s) in list.iter().enumerate() {
                    let (s, name) = match s {
                        RawEndoSolver::Fpi => (EndoSolver::Fpi, "fpi"),
                        RawEndoSolver::Fd => (EndoSolver::Fd, "fd"),
                    };
                    if solvers.contains(&s) {
                        return Err(issue(
                            format!("{prefix}.table_works[{n}]"),
                            format!("expected each solver at most once, got \"{name}\" twice"),
                        ));
                    }
                    solvers.push(s);
                }
                Some(solvers)
            }
        };
        out.push(RobustnessGuess {
            id: g.id,
            guess,
            table_works,
        });
    }
    Ok(out)
}
