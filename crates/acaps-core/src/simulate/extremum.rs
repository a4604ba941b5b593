//! Locating the peak of a scalar output (heat rate, g-load) along a
//! trajectory from its values at the step ends and the dense output.

use crate::integrator::DenseSegment;

/// Brent's minimiser (golden section with parabolic interpolation; Brent,
/// *Algorithms for Minimization without Derivatives*, 1973, ch. 5) applied to
/// −f: the maximum of `f` on `[a, b]`, located to `tol` in t.
pub(crate) fn maximise(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    // (3 − √5)/2: the golden-section fraction.
    const CGOLD: f64 = 0.381_966_011_250_105_1;
    let (mut a, mut b) = if a < b { (a, b) } else { (b, a) };
    let mut x = a + CGOLD * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = -f(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    // At most 100 iterations: golden section alone shrinks the interval by
    // 0.618 per iteration, so 100 reduce it by 1e-21, beyond any tolerance.
    for _ in 0..100 {
        let xm = 0.5 * (a + b);
        let tol1 = tol + f64::EPSILON * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Parabola through (v, fv), (w, fw), (x, fx).
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = -f(u);
        if fu <= fx {
            if u >= x { a = x } else { b = x }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x { a = u } else { b = u }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

/// Tracks the largest value of a scalar output along a forward trajectory.
///
/// Each accepted step reports its end value; when the end-point values show
/// a discrete local maximum at the previous step end (rising then falling),
/// the continuous maximum lies in one of the two steps around it and is
/// located by [`maximise`] on their dense output. The caller keeps the
/// previous step's dense output (one copy for all the trackers).
#[derive(Debug, Clone)]
pub(crate) struct PeakTracker {
    /// Values at the ends of the step before the previous one and of the previous one.
    f_before: f64,
    f_last: f64,
    /// Best (t, value) so far.
    pub best: (f64, f64),
}

impl PeakTracker {
    pub fn new(t0: f64, f0: f64) -> Self {
        Self { f_before: f64::NEG_INFINITY, f_last: f0, best: (t0, f0) }
    }

    /// Reports the step `segment` (possibly cut at `t_end` by a terminal
    /// event) whose end value is `f_end`, after the step `previous` (None
    /// for the first); `f` evaluates the output from a time and a state.
    pub fn push<const N: usize>(
        &mut self,
        previous: Option<&DenseSegment<N>>,
        segment: &DenseSegment<N>,
        t_end: f64,
        f_end: f64,
        t_tol: f64,
        mut f: impl FnMut(f64, &[f64; N]) -> f64,
    ) {
        if self.f_last >= self.f_before && self.f_last > f_end {
            let start = previous.map_or(segment.t_start(), |p| p.t_start());
            let eval = |t: f64| {
                let x = match previous {
                    Some(p) if t <= p.t_end() => p.eval(t),
                    _ => segment.eval(t),
                };
                f(t, &x)
            };
            let (t, v) = maximise(eval, start, t_end, t_tol);
            if v > self.best.1 {
                self.best = (t, v);
            }
        }
        if f_end > self.best.1 {
            self.best = (t_end, f_end);
        }
        self.f_before = self.f_last;
        self.f_last = f_end;
    }
}

#[cfg(test)]
mod tests {
    use super::maximise;

    #[test]
    fn brent_finds_the_maximum_of_a_parabola_and_of_a_kink() {
        let (t, v) = maximise(|t| 3.0 - (t - 0.3).powi(2), 0.0, 1.0, 1e-12);
        assert!((t - 0.3).abs() < 1e-8, "t = {t}");
        assert!((v - 3.0).abs() < 1e-15);
        // A kink (|t − 0.7| peak), as a table shell boundary makes.
        let (t, v) = maximise(|t| -(t - 0.7f64).abs(), 0.0, 1.0, 1e-12);
        assert!((t - 0.7).abs() < 1e-10, "t = {t}");
        assert!(v.abs() < 1e-10);
    }
}
