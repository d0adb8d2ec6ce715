//! The Dormand-Prince 5(4) stepper with PI step-size control, dense output and exact
//! event location. The controller and the starting-step heuristic follow Hairer's
//! `dopri5.f` (Hairer, Norsett, Wanner, Vol. I, Sec. II.4 and IV.2).

use super::dense::DenseStep;
use super::error::IntegrateError;
use super::events::brent;
use super::options::Options;
use super::system::OdeSystem;
use super::tableau as tb;
use nalgebra::SVector;
use std::collections::VecDeque;

/// Why [`Dopri5::step`] returned.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason<const N: usize> {
    /// One step was accepted; the dense output covers it.
    Step,
    /// Event function `index` changed sign at `t` (state `y` there). After a terminal
    /// event the integrator's state is (t, y); after a non-terminal one it is the end of
    /// the step the event lies in.
    Event {
        index: usize,
        t: f64,
        y: SVector<f64, N>,
        terminal: bool,
    },
    /// The stop time was reached exactly; the stop time is then cleared.
    TStop,
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations (including the starting-step heuristic).
    pub evaluations: usize,
    pub accepted: usize,
    pub rejected: usize,
    /// Event-function evaluations.
    pub event_evaluations: usize,
}

/// Adaptive Dormand-Prince 5(4) integrator over `SVector<f64, N>`, driven step by step.
/// Integration runs forward in time only.
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    opts: Options,
    t: f64,
    y: SVector<f64, N>,
    /// Derivative at (t, y) (first stage of the next step, FSAL).
    f: SVector<f64, N>,
    /// Next step size.
    h: f64,
    t_stop: Option<f64>,
    dense: Option<DenseStep<N>>,
    /// Event values at (t, y).
    g: Vec<f64>,
    pending: VecDeque<StopReason<N>>,
    facold: f64,
    reject: bool,
    stats: Stats,
}

fn eval<const N: usize>(
    sys: &mut impl OdeSystem<N>,
    t: f64,
    y: &SVector<f64, N>,
    stats: &mut Stats,
) -> Result<SVector<f64, N>, IntegrateError> {
    stats.evaluations += 1;
    let f = sys.derivative(t, y);
    match f.iter().position(|v| !v.is_finite()) {
        Some(component) => Err(IntegrateError::NonFiniteDerivative {
            t,
            component,
            value: f[component],
        }),
        None => Ok(f),
    }
}

fn event_value<const N: usize>(
    sys: &mut impl OdeSystem<N>,
    index: usize,
    t: f64,
    y: &SVector<f64, N>,
    count: &mut usize,
) -> Result<f64, IntegrateError> {
    *count += 1;
    let value = sys.event_value(index, t, y);
    if value.is_finite() {
        Ok(value)
    } else {
        Err(IntegrateError::NonFiniteEvent { t, index, value })
    }
}

fn all_events<const N: usize>(
    sys: &mut impl OdeSystem<N>,
    t: f64,
    y: &SVector<f64, N>,
    count: &mut usize,
) -> Result<Vec<f64>, IntegrateError> {
    (0..sys.event_count())
        .map(|k| event_value(sys, k, t, y, count))
        .collect()
}

/// Weighted RMS norm of Hairer's `dopri5.f`: sqrt(mean((v_i / sk_i)^2)),
/// sk_i = atol + rtol * max(|a_i|, |b_i|).
fn wrms<const N: usize>(
    o: &Options,
    v: &SVector<f64, N>,
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
) -> f64 {
    let s: f64 = (0..N)
        .map(|i| {
            let sk = o.abs_tol + o.rel_tol * a[i].abs().max(b[i].abs());
            (v[i] / sk).powi(2)
        })
        .sum();
    (s / N as f64).sqrt()
}

impl<const N: usize> Dopri5<N> {
    /// Start at (t0, y0). Evaluates f(t0, y0), the starting step (unless given) and the
    /// event functions.
    pub fn new(
        options: Options,
        sys: &mut impl OdeSystem<N>,
        t0: f64,
        y0: SVector<f64, N>,
    ) -> Result<Self, IntegrateError> {
        options.validate()?;
        let mut stats = Stats::default();
        let f = eval(sys, t0, &y0, &mut stats)?;
        let g = all_events(sys, t0, &y0, &mut stats.event_evaluations)?;
        let mut me = Self {
            opts: options,
            t: t0,
            y: y0,
            f,
            h: 0.0,
            t_stop: None,
            dense: None,
            g,
            pending: VecDeque::new(),
            facold: 1e-4,
            reject: false,
            stats,
        };
        me.h = match options.initial_step {
            Some(h) => h.min(options.max_step),
            None => me.initial_step(sys)?,
        };
        Ok(me)
    }

    /// Starting step of `dopri5.f` (`HINIT`, order 5).
    fn initial_step(&mut self, sys: &mut impl OdeSystem<N>) -> Result<f64, IntegrateError> {
        let o = &self.opts;
        let sk = self.y.map(|v| o.abs_tol + o.rel_tol * v.abs());
        let dnf: f64 = self.f.component_div(&sk).norm_squared();
        let dny: f64 = self.y.component_div(&sk).norm_squared();
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * (dny / dnf).sqrt()
        };
        h = h.min(o.max_step);
        let y1 = self.y + self.f * h;
        let f1 = eval(sys, self.t + h, &y1, &mut self.stats)?;
        let der2 = (f1 - self.f).component_div(&sk).norm() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(1.0 / tb::ORDER)
        };
        Ok((100.0 * h).min(h1).min(self.opts.max_step))
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }
    /// Derivative at the current state.
    pub fn derivative(&self) -> &SVector<f64, N> {
        &self.f
    }
    /// Step size the next step will try.
    pub fn step_size(&self) -> f64 {
        self.h
    }
    pub fn stats(&self) -> Stats {
        self.stats
    }
    pub fn options(&self) -> &Options {
        &self.opts
    }
    pub fn stop_time(&self) -> Option<f64> {
        self.t_stop
    }
    /// Interval [t0, t1] covered by the dense output (the last accepted step, cut at a
    /// terminal event).
    pub fn last_step(&self) -> Option<(f64, f64)> {
        self.dense.as_ref().map(|d| (d.t0, d.t1))
    }

    /// Stop exactly at `t_stop`: steps are shortened to land on it and [`Self::step`]
    /// then returns [`StopReason::TStop`].
    pub fn set_stop_time(&mut self, t_stop: f64) -> Result<(), IntegrateError> {
        if !t_stop.is_finite() || t_stop < self.t {
            return Err(IntegrateError::StopTimeBehind { t: self.t, t_stop });
        }
        self.t_stop = Some(t_stop);
        Ok(())
    }
    pub fn clear_stop_time(&mut self) {
        self.t_stop = None;
    }

    /// Dense output (Shampine's 4th-order continuous extension) at t in the last step.
    pub fn dense_output(&self, t: f64) -> Result<SVector<f64, N>, IntegrateError> {
        let d = self.dense.as_ref().ok_or(IntegrateError::NoStepYet { t })?;
        let slack = 4.0 * f64::EPSILON * d.t0.abs().max(d.t1.abs());
        if !(t >= d.t0 - slack && t <= d.t1 + slack) {
            return Err(IntegrateError::OutsideLastStep {
                t,
                t0: d.t0,
                t1: d.t1,
            });
        }
        Ok(d.eval(t))
    }

    /// Restart from (t, y), e.g. after a discontinuity (a dropped mass, a new phase) or a
    /// change of the system's event functions. Keeps the step size and the stop time;
    /// drops the dense output and unreported events.
    pub fn reset(
        &mut self,
        sys: &mut impl OdeSystem<N>,
        t: f64,
        y: SVector<f64, N>,
    ) -> Result<(), IntegrateError> {
        self.f = eval(sys, t, &y, &mut self.stats)?;
        self.g = all_events(sys, t, &y, &mut self.stats.event_evaluations)?;
        self.t = t;
        self.y = y;
        self.dense = None;
        self.pending.clear();
        self.facold = 1e-4;
        self.reject = false;
        Ok(())
    }

    /// Integrate to `t_end`, passing over non-terminal events. Returns `TStop` at t_end or
    /// the first terminal event (the stop time then stays set).
    pub fn integrate_to(
        &mut self,
        sys: &mut impl OdeSystem<N>,
        t_end: f64,
    ) -> Result<StopReason<N>, IntegrateError> {
        self.set_stop_time(t_end)?;
        loop {
            match self.step(sys)? {
                StopReason::Step
                | StopReason::Event {
                    terminal: false, ..
                } => {}
                r => return Ok(r),
            }
        }
    }

    /// Take one accepted step (retrying rejected ones), or report a pending event or the
    /// stop time.
    pub fn step(&mut self, sys: &mut impl OdeSystem<N>) -> Result<StopReason<N>, IntegrateError> {
        if let Some(r) = self.pending.pop_front() {
            return Ok(r);
        }
        if let Some(ts) = self.t_stop {
            if self.t >= ts {
                self.t_stop = None;
                return Ok(StopReason::TStop);
            }
        }
        if self.g.len() != sys.event_count() {
            self.g = all_events(sys, self.t, &self.y, &mut self.stats.event_evaluations)?;
        }
        let o = self.opts;
        let expo1 = 1.0 / tb::ORDER - 0.75 * o.beta;
        loop {
            if self.stats.accepted + self.stats.rejected >= o.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t: self.t,
                    max_steps: o.max_steps,
                });
            }
            let mut h = self.h.min(o.max_step);
            let mut last = false;
            if let Some(ts) = self.t_stop {
                if self.t + 1.01 * h >= ts {
                    h = ts - self.t;
                    last = true;
                }
            }
            if h < o.min_step || 0.1 * h <= self.t.abs() * f64::EPSILON {
                return Err(IntegrateError::StepSizeTooSmall {
                    t: self.t,
                    h,
                    h_min: o.min_step,
                });
            }
            let (t, y, k1) = (self.t, self.y, self.f);
            let st = &mut self.stats;
            let k2 = eval(sys, t + tb::C[1] * h, &(y + k1 * (h * tb::A2[0])), st)?;
            let k3 = eval(
                sys,
                t + tb::C[2] * h,
                &(y + (k1 * tb::A3[0] + k2 * tb::A3[1]) * h),
                st,
            )?;
            let y4 = y + (k1 * tb::A4[0] + k2 * tb::A4[1] + k3 * tb::A4[2]) * h;
            let k4 = eval(sys, t + tb::C[3] * h, &y4, st)?;
            let y5 = y + (k1 * tb::A5[0] + k2 * tb::A5[1] + k3 * tb::A5[2] + k4 * tb::A5[3]) * h;
            let k5 = eval(sys, t + tb::C[4] * h, &y5, st)?;
            let y6 = y
                + (k1 * tb::A6[0]
                    + k2 * tb::A6[1]
                    + k3 * tb::A6[2]
                    + k4 * tb::A6[3]
                    + k5 * tb::A6[4])
                    * h;
            let k6 = eval(sys, t + h, &y6, st)?;
            let y_new = y
                + (k1 * tb::B[0] + k3 * tb::B[2] + k4 * tb::B[3] + k5 * tb::B[4] + k6 * tb::B[5])
                    * h;
            let t_new = match (last, self.t_stop) {
                (true, Some(ts)) => ts,
                _ => t + h,
            };
            let k7 = eval(sys, t_new, &y_new, st)?;
            let e = (k1 * tb::E[0]
                + k3 * tb::E[2]
                + k4 * tb::E[3]
                + k5 * tb::E[4]
                + k6 * tb::E[5]
                + k7 * tb::E[6])
                * h;
            let err = wrms(&o, &e, &y, &y_new);
            let fac11 = err.powf(expo1);
            let fac = (fac11 / self.facold.powf(o.beta) / o.safety)
                .clamp(1.0 / o.max_factor, 1.0 / o.min_factor);
            if err <= 1.0 {
                self.stats.accepted += 1;
                self.facold = err.max(1e-4);
                let mut h_new = (h / fac).min(o.max_step);
                if self.reject {
                    h_new = h_new.min(h);
                }
                self.reject = false;
                self.h = h_new;
                let d = [k1, k3, k4, k5, k6, k7];
                self.dense = Some(DenseStep::new(t, t_new, h, &y, &y_new, &d));
                self.t = t_new;
                self.y = y_new;
                self.f = k7;
                self.locate_events(sys, t)?;
                if last && self.t_stop.is_some_and(|ts| self.t >= ts) {
                    self.t_stop = None;
                    self.pending.push_back(StopReason::TStop);
                }
                sys.step_accepted(self.t, &self.y);
                return Ok(self.pending.pop_front().unwrap_or(StopReason::Step));
            }
            self.stats.rejected += 1;
            self.reject = true;
            self.h = h / (1.0 / o.min_factor).min(fac11 / o.safety);
        }
    }

    /// Find the sign changes of the event functions over the step just accepted, which
    /// began at `t0` and ends at the current state; queue them in time order up to the
    /// first terminal one, and move the state back to a terminal event.
    fn locate_events(
        &mut self,
        sys: &mut impl OdeSystem<N>,
        t0: f64,
    ) -> Result<(), IntegrateError> {
        let n = sys.event_count();
        if n == 0 {
            return Ok(());
        }
        let Some(dense) = self.dense.clone() else {
            return Ok(());
        };
        let (t1, y1) = (self.t, self.y);
        let mut count = 0;
        let mut g_new = Vec::with_capacity(n);
        // (t, index, g on the far side, terminal)
        let mut hits: Vec<(f64, usize, f64, bool)> = Vec::new();
        for k in 0..n {
            let g1 = event_value(sys, k, t1, &y1, &mut count)?;
            g_new.push(g1);
            let spec = sys.event_spec(k);
            let g0 = self.g.get(k).copied().unwrap_or(0.0);
            if spec.triggers(g0, g1) {
                let gf = |s: f64| event_value(sys, k, s, &dense.eval(s), &mut count);
                let root = brent(gf, t0, t1, g0, g1, self.opts.event_tol)?;
                hits.push((root.t, k, root.g, spec.terminal));
            }
        }
        hits.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some(pos) = hits.iter().position(|h| h.3) {
            hits.truncate(pos + 1);
            let te = hits[pos].0;
            if te < t1 {
                let ye = dense.eval(te);
                self.f = eval(sys, te, &ye, &mut self.stats)?;
                self.t = te;
                self.y = ye;
                g_new = all_events(sys, te, &ye, &mut count)?;
                if let Some(d) = self.dense.as_mut() {
                    d.t1 = te;
                }
            }
            // Events found at the stop point keep their far-side values, so they are not
            // found again when the integration continues.
            for &(t, k, g, _) in &hits {
                if t == te {
                    g_new[k] = g;
                }
            }
        }
        self.g = g_new;
        self.stats.event_evaluations += count;
        for &(t, index, _, terminal) in &hits {
            let y = if t == self.t { self.y } else { dense.eval(t) };
            self.pending.push_back(StopReason::Event {
                index,
                t,
                y,
                terminal,
            });
        }
        Ok(())
    }
}
