//! Events (scalar functions g(t, x) whose zeros are located on the dense
//! output) and the all-at-once driver [`integrate`].

use super::{DenseSegment, IntegratorError, OdeSystem, Options, Stats};

/// Which sign changes of g count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction { Rising, Falling, Both }

/// An event: a zero of `g` crossed in `direction`; integration stops at the
/// first terminal one.
pub struct Event<'a, const N: usize> {
    pub g: Box<dyn Fn(f64, &[f64; N]) -> f64 + 'a>,
    pub direction: Direction,
    pub terminal: bool,
}

/// A located event.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index into the events slice.
    pub index: usize,
    pub t: f64,
    pub x: [f64; N],
}

/// Result of [`integrate`].
#[derive(Debug, Clone)]
pub struct Solution<const N: usize> {
    /// The requested output times reached, with the states there.
    pub t: Vec<f64>,
    pub x: Vec<[f64; N]>,
    /// Every located event, in time order.
    pub events: Vec<EventHit<N>>,
    /// Final time and state (t_end or the terminal event).
    pub t_final: f64,
    pub x_final: [f64; N],
    pub stats: Stats,
}

/// Locates a zero of `g` on a dense-output segment, given the values of g
/// at the segment's ends (of opposite sign, or one of them zero), to
/// |Δt| ≤ `t_tol` (bracketing root finder on the dense output).
pub fn find_root<const N: usize>(
    segment: &DenseSegment<N>,
    g: &dyn Fn(f64, &[f64; N]) -> f64,
    g_prev: f64,
    g_curr: f64,
    t_tol: f64,
) -> f64 {
    let _ = (segment, g, g_prev, g_curr, t_tol);
    todo!()
}

/// Integrates from `(t0, x0)` to `t_end`, sampling the dense output at
/// `output_times` (monotone, inside [t0, t_end]) and locating `events`.
pub fn integrate<const N: usize, S: OdeSystem<N>>(
    system: &mut S,
    t0: f64,
    x0: [f64; N],
    t_end: f64,
    output_times: &[f64],
    events: &[Event<'_, N>],
    options: Options<N>,
) -> Result<Solution<N>, IntegratorError> {
    let _ = (system, t0, x0, t_end, output_times, events, options);
    todo!()
}
