//! The coast arc (Sec. 5.3.2-5.3.3): the state by the Lagrange f and g coefficients of the
//! true Kepler problem (Eq. 5.72), the costate by the linear-gravity solution (Eq. 5.66),
//! as the dissertation prescribes, or (`along_path`) by the inverse-square costate flow
//! along the reference coast ([`super::costate_flow`]). Partials: the Kepler state transition matrix
//! (Eqs. 8.18-8.20) and the costate transition; in time, the equations of motion.

use super::burn::{ArcEnd, State};
use super::costate::{self, Costate};
use super::gravity::ArcGravity;
use crate::mission::CoastMethod;
use crate::numerics::kepler::{self, KeplerError};
use nalgebra::{Matrix6, Vector3};

/// Propagate a coast of duration `t` (mu = 1); the costate by the arc's costate model
/// ([`ArcGravity::costate_with_partials`]).
///
/// With [`CoastMethod::Series`] the state comes from the truncated series of Eq. 5.73 and
/// the partials from the exact universal-variable solution (the difference is the series
/// truncation error, which the series-vs-universal tests bound).
pub fn propagate(
    gravity: &ArcGravity,
    method: CoastMethod,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> Result<ArcEnd, KeplerError> {
    let r0 = Vector3::new(x0[0], x0[1], x0[2]);
    let v0 = Vector3::new(x0[3], x0[4], x0[5]);
    let (exact, stm) = kepler::propagate_with_partials(&r0, &v0, t, 1.0)?;
    let (r, v) = match method {
        CoastMethod::Universal => (exact.r, exact.v),
        CoastMethod::Series { terms } => {
            let s = kepler::propagate_series(&r0, &v0, t, 1.0, terms);
            (s.r, s.v)
        }
    };
    let (p, dp_dt, dp_dp0) = gravity.costate_with_partials(p0, t);
    Ok(ArcEnd {
        x: costate::join(&r, &v),
        dx_dx0: stm,
        dx_dp0: Matrix6::zeros(),
        dp_dp0,
        dx_dt: costate::join(&v, &(-r / r.norm().powi(3))),
        dp_dt,
        p,
    })
}
