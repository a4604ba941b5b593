//! The Dormand–Prince 5(4) stepper (Dormand & Prince 1980, FSAL) with
//! Hairer's initial step selection, stabilised PI step control and the
//! 4th-order continuous extension (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! §II.4–II.6; the constants of DOPRI5).

use super::{IntegratorError, OdeSystem};

/// Integrator options. Tolerances are per component: the error of
/// component i is measured against `atol[i] + rtol[i] * max(|x_old|, |x_new|)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Options<const N: usize> {
    pub rtol: [f64; N],
    pub atol: [f64; N],
    /// Largest allowed |h| (default: infinity).
    pub max_step: f64,
    /// Largest number of steps (accepted + rejected) before giving up.
    pub max_steps: usize,
    /// Initial step; `None` selects it by Hairer's algorithm.
    pub initial_step: Option<f64>,
}

impl<const N: usize> Options<N> {
    /// The same `rtol` and `atol` for every component.
    pub fn uniform(rtol: f64, atol: f64) -> Self {
        let _ = (rtol, atol);
        todo!()
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub rhs_evaluations: usize,
    pub steps_accepted: usize,
    pub steps_rejected: usize,
}

/// A Dormand–Prince 5(4) integration in progress (driven step by step).
#[derive(Debug, Clone)]
pub struct Dopri5<const N: usize> {
    _todo: [f64; N],
}

impl<const N: usize> Dopri5<N> {
    /// Starts an integration at `(t0, x0)` towards `t_end` (which fixes the
    /// direction and bounds the initial step). Evaluates f(t0, x0) and, if
    /// `options.initial_step` is `None`, selects the first step.
    pub fn new<S: OdeSystem<N>>(
        system: &mut S,
        t0: f64,
        x0: [f64; N],
        t_end: f64,
        options: Options<N>,
    ) -> Result<Self, IntegratorError> {
        let _ = (system, t0, x0, t_end, options);
        todo!()
    }

    /// Takes one accepted step, never beyond `t_stop` (the step is shortened
    /// to land on it exactly). After it, `t_prev()..=t()` is the step and
    /// `dense` is valid on it.
    pub fn step<S: OdeSystem<N>>(&mut self, system: &mut S, t_stop: f64) -> Result<(), IntegratorError> {
        let _ = (system, t_stop);
        todo!()
    }

    /// Restarts at `(t, x)` after a discontinuity of the right-hand side
    /// (e.g. a guidance command change): re-evaluates f (the FSAL value is no
    /// longer valid) and keeps the current step size proposal.
    pub fn restart<S: OdeSystem<N>>(&mut self, system: &mut S, t: f64, x: [f64; N]) -> Result<(), IntegratorError> {
        let _ = (system, t, x);
        todo!()
    }

    /// Current time (end of the last accepted step).
    pub fn t(&self) -> f64 { todo!() }
    /// Current state.
    pub fn x(&self) -> &[f64; N] { todo!() }
    /// f(t, x) at the current point (the FSAL stage).
    pub fn dx(&self) -> &[f64; N] { todo!() }
    /// Start of the last accepted step.
    pub fn t_prev(&self) -> f64 { todo!() }
    /// State at the start of the last accepted step.
    pub fn x_prev(&self) -> &[f64; N] { todo!() }
    /// Proposed size of the next step.
    pub fn step_size(&self) -> f64 { todo!() }
    /// Work counters so far.
    pub fn stats(&self) -> Stats { todo!() }
    /// Dense output (4th-order continuous extension) at `t` in the last
    /// accepted step `[t_prev, t]`.
    pub fn dense(&self, t: f64) -> [f64; N] { let _ = t; todo!() }
    /// One component of the dense output.
    pub fn dense_component(&self, i: usize, t: f64) -> f64 { let _ = (i, t); todo!() }
    /// The dense output of the last accepted step as a value, so that a
    /// caller can keep the previous steps' interpolants (e.g. to maximise a
    /// function over two consecutive steps).
    pub fn segment(&self) -> DenseSegment<N> { todo!() }
}

/// The continuous extension of one accepted step, valid on
/// `[t_start, t_end]` (Copy: cheap to keep).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseSegment<const N: usize> {
    _todo: [f64; N],
}

impl<const N: usize> DenseSegment<N> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 { todo!() }
    /// End of the step.
    pub fn t_end(&self) -> f64 { todo!() }
    /// The interpolated state at `t` (4th order; exact at both ends).
    pub fn eval(&self, t: f64) -> [f64; N] { let _ = t; todo!() }
    /// One component at `t`.
    pub fn eval_component(&self, i: usize, t: f64) -> f64 { let _ = (i, t); todo!() }
}
