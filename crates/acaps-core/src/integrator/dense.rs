//! The 4th-order continuous extension of one Dormand–Prince step
//! (HNW I §II.6; `CONTD5` of Hairer's DOPRI5).
//!
//! With θ = (t − t_start)/h and θ' = 1 − θ, the interpolant is
//!
//! ```text
//! x(θ) = r0 + θ·(r1 + θ'·(r2 + θ·(r3 + θ'·r4)))
//! r0 = x_old, r1 = x_new − x_old, r2 = h·k1 − r1,
//! r3 = r1 − h·k7 − r2, r4 = h·Σ d_i k_i
//! ```
//!
//! so x(0) = x_old exactly, x(1) = x_old + (x_new − x_old) (x_new to
//! rounding), and the derivative matches k1 and k7 at the ends (Hermite
//! quartic with one extra degree of freedom fixed by the d_i).

use super::tableau::{D1, D3, D4, D5, D6, D7};

/// The continuous extension of one accepted step, valid on
/// `[t_start, t_end]` (Copy: cheap to keep). `t_end` is the step's end, or
/// a little past it for a step extended by [`super::Dopri5::extend`].
///
/// ```
/// use acaps_core::integrator::{Dopri5, OdeSystem, Options};
/// struct Decay;
/// impl OdeSystem<1> for Decay {
///     fn rhs(&mut self, _t: f64, x: &[f64; 1], dx: &mut [f64; 1]) { dx[0] = -x[0]; }
/// }
/// let mut ode = Decay;
/// let mut solver = Dopri5::new(&mut ode, 0.0, [1.0], 1.0, Options::uniform(1e-8, 1e-10))?;
/// solver.step(&mut ode, 1.0)?;
/// let segment = solver.segment();
/// let t_mid = 0.5 * (segment.t_start() + segment.t_end());
/// assert!((segment.eval_component(0, t_mid) - (-t_mid).exp()).abs() < 1e-7);
/// # Ok::<(), acaps_core::integrator::IntegratorError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseSegment<const N: usize> {
    t_start: f64,
    t_end: f64,
    /// The step, `t_end − t_start` as built (θ = (t − t_start)/h, so
    /// θ = 1 exactly at the step's end; above 1 on an extension).
    h: f64,
    /// The coefficients r0..r4 (see the module doc).
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseSegment<N> {
    /// A zero-length segment at `(t, x)` (before the first step, or right
    /// after a restart): evaluates to `x` everywhere.
    #[inline]
    pub(super) fn point(t: f64, x: [f64; N]) -> Self {
        Self {
            t_start: t,
            t_end: t,
            h: 0.0,
            r: [x, [0.0; N], [0.0; N], [0.0; N], [0.0; N]],
        }
    }

    /// Builds the coefficients of an accepted step from `x_old` at `t_start`
    /// to `x_new` at `t_end`, with step `h` (the one used in the stages) and
    /// the stages k1, k3..k7 (k2 does not enter, d2 = 0).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn from_step(
        t_start: f64,
        t_end: f64,
        h: f64,
        x_old: &[f64; N],
        x_new: &[f64; N],
        k1: &[f64; N],
        k3: &[f64; N],
        k4: &[f64; N],
        k5: &[f64; N],
        k6: &[f64; N],
        k7: &[f64; N],
    ) -> Self {
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let diff = x_new[i] - x_old[i];
            let bspl = h * k1[i] - diff;
            r[0][i] = x_old[i];
            r[1][i] = diff;
            r[2][i] = bspl;
            r[3][i] = diff - h * k7[i] - bspl;
            r[4][i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        Self {
            t_start,
            t_end,
            h: t_end - t_start,
            r,
        }
    }

    /// Extends the segment's range to `t_end` (a little past the step's
    /// end: the polynomial is unchanged, so it is extrapolated there).
    #[inline]
    pub(super) fn extend_to(&mut self, t_end: f64) {
        self.t_end = t_end;
    }

    /// The step's size, as built (`t_end − t_start` unless extended).
    #[inline]
    pub(super) fn step(&self) -> f64 {
        self.h
    }

    /// The state at `t_start` (r0).
    #[inline]
    pub(super) fn start_state(&self) -> &[f64; N] {
        &self.r[0]
    }

    /// Start of the step.
    #[inline]
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// End of the step.
    #[inline]
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// θ = (t − t_start)/h (0 for a zero-length segment). `t` outside the
    /// segment extrapolates the polynomial (not an error, but inaccurate).
    #[inline]
    fn theta(&self, t: f64) -> f64 {
        if self.h == 0.0 {
            0.0
        } else {
            (t - self.t_start) / self.h
        }
    }

    #[inline]
    fn poly(&self, i: usize, s: f64) -> f64 {
        let s1 = 1.0 - s;
        let r = &self.r;
        r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])))
    }

    /// The interpolated state at `t` (4th order; exact at both ends).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        let s = self.theta(t);
        let mut x = [0.0; N];
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = self.poly(i, s);
        }
        x
    }

    /// One component at `t`. Panics if `i >= N`.
    #[inline]
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        self.poly(i, self.theta(t))
    }
}
