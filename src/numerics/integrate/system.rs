//! What the integrator integrates: a right-hand side and optional event functions.

use super::events::EventSpec;
use nalgebra::SVector;

/// An ODE system y' = f(t, y) with event functions g_k(t, y).
///
/// The integrator calls [`OdeSystem::derivative`] at the stage points of every attempted
/// step, including steps it then rejects, and not in increasing order of t. A system with
/// internal state must therefore not advance that state inside `derivative`; it can use
/// [`OdeSystem::step_accepted`], which is called once per accepted step.
pub trait OdeSystem<const N: usize> {
    /// dy/dt at (t, y).
    fn derivative(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N>;

    /// Number of event functions.
    fn event_count(&self) -> usize {
        0
    }

    /// Direction and terminal flag of event `index`.
    fn event_spec(&self, _index: usize) -> EventSpec {
        EventSpec::default()
    }

    /// Value of event function `index` at (t, y); an event is a sign change.
    fn event_value(&mut self, _index: usize, _t: f64, _y: &SVector<f64, N>) -> f64 {
        0.0
    }

    /// Hook called after each accepted step ending at (t, y) (before events are reported).
    fn step_accepted(&mut self, _t: f64, _y: &SVector<f64, N>) {}
}

/// Event function type of [`FnSystem`].
pub type EventFn<'a, const N: usize> = Box<dyn FnMut(f64, &SVector<f64, N>) -> f64 + 'a>;

/// An [`OdeSystem`] made of closures.
pub struct FnSystem<'a, F, const N: usize> {
    rhs: F,
    events: Vec<(EventSpec, EventFn<'a, N>)>,
}

impl<'a, F, const N: usize> FnSystem<'a, F, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    /// A system with right-hand side `rhs` and no events.
    pub fn new(rhs: F) -> Self {
        Self {
            rhs,
            events: Vec::new(),
        }
    }

    /// Add an event function g(t, y).
    pub fn with_event(
        mut self,
        spec: EventSpec,
        g: impl FnMut(f64, &SVector<f64, N>) -> f64 + 'a,
    ) -> Self {
        self.events.push((spec, Box::new(g)));
        self
    }
}

impl<F, const N: usize> OdeSystem<N> for FnSystem<'_, F, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    fn derivative(&mut self, t: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        (self.rhs)(t, y)
    }
    fn event_count(&self) -> usize {
        self.events.len()
    }
    fn event_spec(&self, index: usize) -> EventSpec {
        self.events.get(index).map(|e| e.0).unwrap_or_default()
    }
    fn event_value(&mut self, index: usize, t: f64, y: &SVector<f64, N>) -> f64 {
        match self.events.get_mut(index) {
            Some((_, g)) => g(t, y),
            None => f64::NAN,
        }
    }
}
