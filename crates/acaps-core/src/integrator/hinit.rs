//! Hairer's starting step size selection (HNW I §II.4; DOPRI5's `HINIT`).

use super::{OdeSystem, Options};

/// Hairer's initial step (HNW I §II.4, "Starting step size"; DOPRI5's
/// `HINIT`, order 5): h0 = 0.01·‖x0‖/‖f0‖, one explicit Euler step to
/// estimate the second derivative, then h1 = (0.01/max(‖f'‖, ‖f0‖))^(1/5),
/// h = min(100·h0, h1, h_max). Norms are scaled by atol + rtol·|x0| (not
/// divided by N, as in DOPRI5). Makes one call of f.
pub(super) fn hinit<const N: usize, S: OdeSystem<N>>(
    system: &mut S,
    t0: f64,
    x0: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    h_max: f64,
    options: &Options<N>,
) -> f64 {
    let sk = |i: usize| options.atol[i] + options.rtol[i] * x0[i].abs();
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        dnf += (f0[i] / sk(i)).powi(2);
        dny += (x0[i] / sk(i)).powi(2);
    }
    // 1e-10 / 1e-6: DOPRI5's thresholds below which ‖x0‖ or ‖f0‖ is "zero"
    // and its fall-back first guess.
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let mut x1 = [0.0; N];
    for i in 0..N {
        x1[i] = x0[i] + dir * h * f0[i];
    }
    let mut f1 = [0.0; N];
    system.rhs(t0 + dir * h, &x1, &mut f1);
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / sk(i)).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    // 1e-15 / 1e-6 / 1e-3: DOPRI5's "no curvature" threshold and fall-back.
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 5.0)
    };
    let h = (100.0 * h).min(h1).min(h_max);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        // Only if f(t0 + h, x1) was not finite and h_max is infinite.
        1e-6
    }
}
