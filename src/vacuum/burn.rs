//! The semi-analytical burn arc under linear gravity: Eqs. 5.67-5.71, with the partials
//! of Appendix A (Eqs. 8.7-8.13).
//!
//! With time t measured from ignition, c = cos(w t), s = sin(w t), and the thrust integrals
//! I_c = int_0^t 1_pV cos(w z) A_T dz, I_s = int_0^t 1_pV sin(w z) A_T dz (Eqs. 5.67-5.68),
//! the state equations (4.3) give (Eqs. 5.69-5.70, written in local time):
//!   r(t) = c r0 + (s/w) V0 + (s I_c - c I_s)/w,
//!   V(t) = -w s r0 + c V0 + c I_c + s I_s.
//! The integrals use the composite Milne rule of Eq. 5.71, split at the breakpoints of the
//! thrust law (start of the constant-acceleration arc). The partials are those of the
//! discrete formula itself, so they agree with central differences to rounding.
//! (Appendix A's K(ih), Eq. 8.11, should read (I - 1 1^T)/|p_V|: the derivative of a unit
//! vector; that is what is used here.)

use super::costate::{self, Costate};
use super::gravity::{ArcGravity, Forcing, SubArcCostate};
use super::quadrature::Milne;
use super::thrust::BurnThrust;
use nalgebra::{Matrix3, Matrix3x6, Matrix6, Vector3, Vector6};

/// State x = (r, V) as one 6-vector.
pub type State = Vector6<f64>;

/// End of an arc and its partials with respect to the arc's start and duration.
#[derive(Debug, Clone, PartialEq)]
pub struct ArcEnd {
    pub x: State,
    pub p: Costate,
    pub dx_dx0: Matrix6<f64>,
    pub dx_dp0: Matrix6<f64>,
    pub dp_dp0: Matrix6<f64>,
    pub dx_dt: State,
    pub dp_dt: Costate,
}

/// Thrust integrals and their partials.
struct Integrals {
    ic: Vector3<f64>,
    is: Vector3<f64>,
    dic_dp0: Matrix3x6<f64>,
    dis_dp0: Matrix3x6<f64>,
    dic_dt: Vector3<f64>,
    dis_dt: Vector3<f64>,
}

/// The integrals over [0, t] of a sub-arc that starts `t_off` after ignition (the thrust
/// law and the forcing, if any, are read at t_off + z; the primer comes from the
/// sub-arc's costate model `cs`). Without `partials` only I_c and I_s are formed (the
/// same arithmetic, so the same numbers).
#[allow(clippy::too_many_arguments)]
fn integrals(
    omega: f64,
    cs: &SubArcCostate,
    thrust: &BurnThrust,
    forcing: Option<&Forcing>,
    t_off: f64,
    rule: &Milne,
    p0: &Costate,
    t: f64,
    partials: bool,
) -> Integrals {
    let mut out = Integrals {
        ic: Vector3::zeros(),
        is: Vector3::zeros(),
        dic_dp0: Matrix3x6::zeros(),
        dis_dp0: Matrix3x6::zeros(),
        dic_dt: Vector3::zeros(),
        dis_dt: Vector3::zeros(),
    };
    let mut edges = vec![0.0];
    edges.extend(
        thrust
            .breakpoints()
            .into_iter()
            .map(|b| b - t_off)
            .filter(|&b| b > 0.0 && b < t),
    );
    edges.push(t);
    let last = edges.len() - 2;
    // The p0-partials are summed in the coordinates q of the costate model and mapped
    // back to p0 once (linear in q: d/dp0 = (d/dq) dq/dp0).
    let q = cs.coordinates(p0);
    for (k, w) in edges.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let h = b - a;
        for (frac, wt) in rule.fractions.iter().zip(&rule.weights) {
            let z = a + frac * h;
            let (sz, cz) = (omega * z).sin_cos();
            let (pv, dpv_dz, dpv) = cs.primer(&q, z, (sz, cz));
            let n = pv.norm();
            let u = pv / n;
            let proj = (Matrix3::identity() - u * u.transpose()) / n;
            let (acc, dacc) = thrust.accel(t_off + z);
            let gc = u * (acc * cz);
            let gs = u * (acc * sz);
            out.ic += gc * (wt * h);
            out.is += gs * (wt * h);
            if partials {
                let du_dq = proj * dpv;
                out.dic_dp0 += du_dq * (acc * cz * wt * h);
                out.dis_dp0 += du_dq * (acc * sz * wt * h);
            }
            // The known forcing (no dependence on p0).
            let (fz, dfz) = forcing.map_or((Vector3::zeros(), Vector3::zeros()), |f| {
                f.at(t_off + z, omega)
            });
            out.ic += fz * (cz * wt * h);
            out.is += fz * (sz * wt * h);
            if partials && k == last {
                // d/dt of h * sum w g(a + frac h) with b = t: sum w g + h sum w g'(z) frac.
                let du_dz = proj * dpv_dz;
                let dgc = du_dz * (acc * cz) + u * (dacc * cz - acc * omega * sz);
                let dgs = du_dz * (acc * sz) + u * (dacc * sz + acc * omega * cz);
                out.dic_dt += gc * *wt + dgc * (wt * h * frac);
                out.dis_dt += gs * *wt + dgs * (wt * h * frac);
                let dfc = dfz * cz - fz * (omega * sz);
                let dfs = dfz * sz + fz * (omega * cz);
                out.dic_dt += fz * (cz * wt) + dfc * (wt * h * frac);
                out.dis_dt += fz * (sz * wt) + dfs * (wt * h * frac);
            }
        }
    }
    out.dic_dp0 = cs.to_p0(&out.dic_dp0);
    out.dis_dp0 = cs.to_p0(&out.dis_dp0);
    out
}

/// Propagate a burn of duration `t` from state `x0` and costate `p0` (Eqs. 5.66-5.71).
pub fn propagate(
    omega: f64,
    thrust: &BurnThrust,
    rule: &Milne,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> ArcEnd {
    let cs = SubArcCostate::Linear(omega);
    propagate_offset(omega, &cs, thrust, None, 0.0, rule, x0, p0, t)
}

/// Propagate a burn over its sub-arcs ([`ArcGravity`]): Eqs. 5.66-5.71 on each, the state
/// and costate carried across the nodes, the partials chained (only the last sub-arc's
/// length depends on t). Each sub-arc uses the full quadrature rule.
pub fn propagate_piecewise(
    gravity: &ArcGravity,
    thrust: &BurnThrust,
    rule: &Milne,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> ArcEnd {
    propagate_piecewise_from(gravity, thrust, 0.0, rule, x0, p0, t)
}

/// [`propagate_piecewise`] from local time `t_off` of the burn over `t`.
pub fn propagate_piecewise_from(
    gravity: &ArcGravity,
    thrust: &BurnThrust,
    t_off: f64,
    rule: &Milne,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> ArcEnd {
    let spans = gravity.spans_from(t_off, t);
    let mut acc: Option<ArcEnd> = None;
    for s in spans {
        let (x, p) = acc.as_ref().map_or((*x0, *p0), |a| (a.x, a.p));
        let e = propagate_offset(
            s.omega,
            &gravity.sub_arc(&s),
            thrust,
            gravity.forcing(),
            s.start,
            rule,
            &x,
            &p,
            s.end - s.start,
        );
        acc = Some(match acc {
            None => e,
            Some(a) => ArcEnd {
                dx_dx0: e.dx_dx0 * a.dx_dx0,
                dx_dp0: e.dx_dx0 * a.dx_dp0 + e.dx_dp0 * a.dp_dp0,
                dp_dp0: e.dp_dp0 * a.dp_dp0,
                ..e
            },
        });
    }
    acc.expect("at least one sub-arc")
}

/// [`propagate_piecewise_from`] without the partials: the state and costate only (the
/// same numbers), for sampling a solution.
pub fn advance_piecewise_from(
    gravity: &ArcGravity,
    thrust: &BurnThrust,
    t_off: f64,
    rule: &Milne,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> (State, Costate) {
    let (mut x, mut p) = (*x0, *p0);
    for sp in gravity.spans_from(t_off, t) {
        let (omega, dt) = (sp.omega, sp.end - sp.start);
        let cs = gravity.sub_arc(&sp);
        let ig = integrals(
            omega,
            &cs,
            thrust,
            gravity.forcing(),
            sp.start,
            rule,
            &p,
            dt,
            false,
        );
        x = state_after(omega, dt, &x, &ig);
        p = cs.at(&p, dt).0;
    }
    (x, p)
}

/// The state after `t` from `x0` at local time `t_off` of a burn whose costate is the
/// inverse-square flow Phi of its gravity model, given by its coordinates `q`: p(s) =
/// Phi(s) q at every local time s of the arc (q = Phi(0)^-1 p(0) is constant along it),
/// so that no sub-arc needs Phi^-1 at its start. Eqs. 5.67-5.71 on each sub-arc, as
/// [`advance_piecewise_from`] (the same numbers but for the rounding of the costate
/// chained over the steps). None without a flow.
pub fn advance_state_in_flow(
    gravity: &ArcGravity,
    thrust: &BurnThrust,
    t_off: f64,
    rule: &Milne,
    x0: &State,
    q: &Costate,
    t: f64,
) -> Option<State> {
    let flow = gravity.flow()?;
    let mut x = *x0;
    for sp in gravity.spans_from(t_off, t) {
        let (omega, dt) = (sp.omega, sp.end - sp.start);
        // In the coordinates q the sub-arc's own map to them is the identity.
        let cs = SubArcCostate::Flow {
            flow,
            t_off: sp.start,
            inv: Matrix6::identity(),
        };
        let ig = integrals(
            omega,
            &cs,
            thrust,
            gravity.forcing(),
            sp.start,
            rule,
            q,
            dt,
            false,
        );
        x = state_after(omega, dt, &x, &ig);
    }
    Some(x)
}

/// The state after `t` from `x0` under linear gravity `omega` and the thrust integrals
/// `ig` of that interval (Eqs. 5.69-5.70).
fn state_after(omega: f64, t: f64, x0: &State, ig: &Integrals) -> State {
    let (s, c) = (omega * t).sin_cos();
    let r0 = x0.fixed_rows::<3>(0).into_owned();
    let v0 = x0.fixed_rows::<3>(3).into_owned();
    let r = c * r0 + (s / omega) * v0 + (s * ig.ic - c * ig.is) / omega;
    let v = -omega * s * r0 + c * v0 + c * ig.ic + s * ig.is;
    costate::join(&r, &v)
}

/// A burn sub-arc of duration `t` starting `t_off` after ignition: the state under the
/// linear field of frequency `omega` (plus the forcing), the costate by `cs`.
#[allow(clippy::too_many_arguments)]
fn propagate_offset(
    omega: f64,
    cs: &SubArcCostate,
    thrust: &BurnThrust,
    forcing: Option<&Forcing>,
    t_off: f64,
    rule: &Milne,
    x0: &State,
    p0: &Costate,
    t: f64,
) -> ArcEnd {
    let (s, c) = (omega * t).sin_cos();
    let r0 = x0.fixed_rows::<3>(0).into_owned();
    let v0 = x0.fixed_rows::<3>(3).into_owned();
    let ig = integrals(omega, cs, thrust, forcing, t_off, rule, p0, t, true);
    let r = c * r0 + (s / omega) * v0 + (s * ig.ic - c * ig.is) / omega;
    let v = -omega * s * r0 + c * v0 + c * ig.ic + s * ig.is;
    let mut dx_dx0 = Matrix6::zeros();
    for i in 0..3 {
        dx_dx0[(i, i)] = c;
        dx_dx0[(i, i + 3)] = s / omega;
        dx_dx0[(i + 3, i)] = -omega * s;
        dx_dx0[(i + 3, i + 3)] = c;
    }
    let mut dx_dp0 = Matrix6::zeros();
    dx_dp0
        .fixed_view_mut::<3, 6>(0, 0)
        .copy_from(&((s * ig.dic_dp0 - c * ig.dis_dp0) / omega));
    dx_dp0
        .fixed_view_mut::<3, 6>(3, 0)
        .copy_from(&(c * ig.dic_dp0 + s * ig.dis_dp0));
    let dr_dt =
        -omega * s * r0 + c * v0 + c * ig.ic + s * ig.is + (s * ig.dic_dt - c * ig.dis_dt) / omega;
    let dv_dt = -omega * omega * c * r0 - omega * s * v0 - omega * s * ig.ic
        + omega * c * ig.is
        + c * ig.dic_dt
        + s * ig.dis_dt;
    let (p, dp_dt, dp_dp0) = cs.at(p0, t);
    ArcEnd {
        x: costate::join(&r, &v),
        dp_dt,
        p,
        dx_dx0,
        dx_dp0,
        dp_dp0,
        dx_dt: costate::join(&dr_dt, &dv_dt),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case() -> (f64, BurnThrust, State, Costate) {
        let thrust = BurnThrust {
            force_kg: 160_000.0,
            flow_kg: 148_000.0,
            mass0_kg: 79_168.0,
            accel_max: Some(3.5),
            min_throttle: 0.4,
        };
        let x0 = State::new(0.16, -0.87, 0.49, 0.2, 0.077, 0.166);
        let p0 = Costate::new(-0.3, 0.5, 0.2, 0.7, 0.3, 0.5);
        (0.95, thrust, x0, p0)
    }

    #[test]
    fn partials_match_central_differences() {
        let (w, thrust, x0, p0) = case();
        let rule = Milne::new(4);
        for &t in &[0.1, 0.26, 0.35] {
            let e = propagate(w, &thrust, &rule, &x0, &p0, t);
            let h = 1e-6;
            for j in 0..6 {
                let mut xp = x0;
                xp[j] += h;
                let mut xm = x0;
                xm[j] -= h;
                let d = (propagate(w, &thrust, &rule, &xp, &p0, t).x
                    - propagate(w, &thrust, &rule, &xm, &p0, t).x)
                    / (2.0 * h);
                assert!(
                    (d - e.dx_dx0.column(j)).norm() < 1e-8,
                    "dx/dx0 col {j} t {t}"
                );
                let mut pp = p0;
                pp[j] += h;
                let mut pm = p0;
                pm[j] -= h;
                let ep = propagate(w, &thrust, &rule, &x0, &pp, t);
                let em = propagate(w, &thrust, &rule, &x0, &pm, t);
                let dx = (ep.x - em.x) / (2.0 * h);
                let dp = (ep.p - em.p) / (2.0 * h);
                assert!(
                    (dx - e.dx_dp0.column(j)).norm() < 1e-8,
                    "dx/dp0 col {j} t {t}: {}",
                    (dx - e.dx_dp0.column(j)).norm()
                );
                assert!((dp - e.dp_dp0.column(j)).norm() < 1e-8);
            }
            let ep = propagate(w, &thrust, &rule, &x0, &p0, t + h);
            let em = propagate(w, &thrust, &rule, &x0, &p0, t - h);
            assert!(
                ((ep.x - em.x) / (2.0 * h) - e.dx_dt).norm() < 1e-7,
                "dx/dt t {t}"
            );
            assert!(((ep.p - em.p) / (2.0 * h) - e.dp_dt).norm() < 1e-7);
        }
    }

    /// A reference trajectory for the forcing and the costate flow: a circle of radius
    /// 1.05, 17 samples 0.025 apart.
    fn circle_states() -> Vec<(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>)> {
        (0..=16)
            .map(|i| {
                let t = 0.025 * i as f64;
                let r = nalgebra::Vector3::new(t.cos(), t.sin(), 0.1) * 1.05;
                let v = nalgebra::Vector3::new(-t.sin(), t.cos(), 0.0) * 1.05;
                (r, v)
            })
            .collect()
    }

    #[test]
    fn piecewise_partials_match_central_differences() {
        let (_, thrust, x0, p0) = case();
        let rule = Milne::new(4);
        let states = circle_states();
        let linear = ArcGravity::new(vec![0.0, 0.08, 0.2, 0.31], vec![0.97, 0.95, 0.94, 0.92])
            .with_forcing(Forcing::from_samples(0.025, &states));
        // The same with the inverse-square costate flow along the reference.
        let flow = linear
            .clone()
            .with_flow(super::super::costate_flow::CostateFlow::from_samples(
                0.025, &states,
            ));
        for g in [linear, flow] {
            piecewise_case(&g, &thrust, &rule, &x0, &p0);
        }
        // One sub-arc is the plain arc.
        let u = ArcGravity::uniform(0.95);
        let a = propagate_piecewise(&u, &thrust, &rule, &x0, &p0, 0.3);
        assert_eq!(a, propagate(0.95, &thrust, &rule, &x0, &p0, 0.3));
    }

    /// Under the costate flow the state run in the flow's coordinates of p (no Phi^-1 per
    /// step) is the state of the steps chained with the costate carried, to rounding.
    #[test]
    fn the_state_in_flow_coordinates_is_the_chained_state() {
        let (_, thrust, x0, p0) = case();
        let states = circle_states();
        let g = ArcGravity::new(vec![0.0, 0.08, 0.2, 0.31], vec![0.97, 0.95, 0.94, 0.92])
            .with_forcing(Forcing::from_samples(0.025, &states))
            .with_flow(super::super::costate_flow::CostateFlow::from_samples(
                0.025, &states,
            ));
        let flow = g.flow().unwrap();
        let q = super::super::costate_flow::inverse_at(flow, 0.0) * p0;
        let rule = Milne::new(1);
        let (mut x, mut p, mut xq) = (x0, p0, x0);
        for i in 0..16 {
            let t = 0.025 * i as f64;
            (x, p) = advance_piecewise_from(&g, &thrust, t, &rule, &x, &p, 0.025);
            xq = advance_state_in_flow(&g, &thrust, t, &rule, &xq, &q, 0.025).unwrap();
            assert!((x - xq).amax() < 1e-14, "step {i}: {:e}", (x - xq).amax());
        }
        assert_eq!(
            advance_state_in_flow(
                &ArcGravity::uniform(0.95),
                &thrust,
                0.0,
                &rule,
                &x0,
                &p0,
                0.1
            ),
            None
        );
    }

    fn piecewise_case(g: &ArcGravity, thrust: &BurnThrust, rule: &Milne, x0: &State, p0: &Costate) {
        let (x0, p0) = (*x0, *p0);
        let f = |x: &State, p: &Costate, t: f64| propagate_piecewise(g, thrust, rule, x, p, t);
        // Without the partials the same state and costate, bit for bit.
        for t in [0.05, 0.26] {
            let e = f(&x0, &p0, t);
            let (x, p) = advance_piecewise_from(g, thrust, 0.0, rule, &x0, &p0, t);
            assert_eq!((x, p), (e.x, e.p));
        }
        for &t in &[0.05, 0.26, 0.35] {
            let e = f(&x0, &p0, t);
            let h = 1e-6;
            for j in 0..6 {
                let (mut xp, mut xm) = (x0, x0);
                xp[j] += h;
                xm[j] -= h;
                let d = (f(&xp, &p0, t).x - f(&xm, &p0, t).x) / (2.0 * h);
                assert!((d - e.dx_dx0.column(j)).norm() < 1e-8, "dx/dx0 {j} {t}");
                let (mut pp, mut pm) = (p0, p0);
                pp[j] += h;
                pm[j] -= h;
                let (ep, em) = (f(&x0, &pp, t), f(&x0, &pm, t));
                assert!(((ep.x - em.x) / (2.0 * h) - e.dx_dp0.column(j)).norm() < 1e-8);
                assert!(((ep.p - em.p) / (2.0 * h) - e.dp_dp0.column(j)).norm() < 1e-8);
            }
            let (ep, em) = (f(&x0, &p0, t + h), f(&x0, &p0, t - h));
            assert!(
                ((ep.x - em.x) / (2.0 * h) - e.dx_dt).norm() < 1e-7,
                "dx/dt {t}"
            );
            assert!(((ep.p - em.p) / (2.0 * h) - e.dp_dt).norm() < 1e-7);
            // The costate is the piecewise model's (continuous at the nodes).
            assert!((e.p - g.costate(&p0, t)).norm() < 1e-12);
        }
    }

    #[test]
    fn converges_to_the_linear_gravity_ode_as_panels_grow() {
        // Reference: RK4 with a tiny step on r'' = -w^2 r + A_T 1_pV (Eq. 4.3).
        let (w, thrust, x0, p0) = case();
        let t_end = 0.3;
        let f = |t: f64, y: &State| -> State {
            let pv = costate::p_v(&costate::propagate(w, &p0, t));
            let a = thrust.accel(t).0 * pv / pv.norm();
            let r = y.fixed_rows::<3>(0).into_owned();
            costate::join(&y.fixed_rows::<3>(3).into_owned(), &(-w * w * r + a))
        };
        let n = 20_000;
        let h = t_end / n as f64;
        let mut y = x0;
        for i in 0..n {
            let t = i as f64 * h;
            let k1 = f(t, &y);
            let k2 = f(t + h / 2.0, &(y + k1 * (h / 2.0)));
            let k3 = f(t + h / 2.0, &(y + k2 * (h / 2.0)));
            let k4 = f(t + h, &(y + k3 * h));
            y += (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0);
        }
        let errs: Vec<f64> = [1, 2, 4, 8]
            .iter()
            .map(|&np| (propagate(w, &thrust, &Milne::new(np), &x0, &p0, t_end).x - y).norm())
            .collect();
        assert!(errs[3] < 1e-10, "{errs:?}");
        assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    }
}
