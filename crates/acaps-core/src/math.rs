//! Elementary functions for the hot path of the right-hand side.
//!
//! [`sin_cos`] is the classic fdlibm/musl construction — Cody–Waite
//! reduction by π/2 in two parts, then the minimax kernels `__sin` and
//! `__cos` on [−π/4, π/4] — computing both values from one reduction. The
//! platform `sin_cos` spends most of its time on the general argument
//! reduction that the angles of a trajectory (|x| of a few radians) never
//! need. Accuracy: within 1 ulp of the correctly rounded result, like the
//! library's; the tests compare the two on a dense grid. Arguments beyond
//! |x| = 2¹⁹·π/2 (where the two-part reduction stops being exact) and
//! non-finite ones fall back to the platform function.

// The coefficients are written as published (17+ digits), so that they can
// be checked against the source; the compiler rounds them to the same f64.
#![allow(clippy::excessive_precision)]

// Kernel coefficients of musl's __sin.c / __cos.c (from FreeBSD's
// k_sin.c / k_cos.c, Sun Microsystems 1993): minimax polynomials of
// sin x and cos x on [−π/4, π/4], |error| < 2^−58 and 2^−58.
const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

// π/2 split for Cody–Waite reduction (musl __rem_pio2.c): PIO2_1 has 33
// significant bits, so n·PIO2_1 is exact for |n| < 2²⁰; PIO2_1T is the
// rest of π/2 to double precision.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer.
const TOINT: f64 = 6_755_399_441_055_744.0;
/// Largest |x| reduced here: n < 2¹⁹ keeps n·PIO2_1 exact with margin.
const REDUCTION_LIMIT: f64 = 823_550.0; // ≈ 2¹⁹ · π/2

/// sin(x + y) on [−π/4, π/4], y the tail of the reduced argument.
#[inline(always)]
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) on [−π/4, π/4].
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// (sin x, cos x).
///
/// ```
/// let (s, c) = acaps_core::math::sin_cos(0.5);
/// assert_eq!((s, c), (0.5f64.sin(), 0.5f64.cos()));
/// ```
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCTION_LIMIT {
        return x.sin_cos(); // huge or non-finite
    }
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    // Round to nearest with the 1.5·2⁵² trick (musl): no call to `round`,
    // which on baseline x86-64 (no SSE4.1) is a library function.
    let n = (x * INV_PIO2 + TOINT) - TOINT;
    let r = x - n * PIO2_1;
    let w = n * PIO2_1T;
    let hi = r - w;
    let lo = (r - hi) - w;
    let (s, c) = (kernel_sin(hi, lo), kernel_cos(hi, lo));
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// An angle in degrees wrapped to [0, 360) (−0 becomes +0; `rem_euclid`
/// can round up to 360 for tiny negative inputs, which maps to 0).
///
/// ```
/// use acaps_core::math::wrap_360_deg;
/// assert_eq!(wrap_360_deg(-90.0), 270.0);
/// assert_eq!(wrap_360_deg(725.0), 5.0);
/// ```
pub fn wrap_360_deg(deg: f64) -> f64 {
    // Most angles are already in range, or one turn out: no `fmod`.
    if (0.0..360.0).contains(&deg) {
        return deg + 0.0;
    }
    if (-360.0..0.0).contains(&deg) && deg + 360.0 < 360.0 {
        return deg + 360.0;
    }
    let w = deg.rem_euclid(360.0) + 0.0;
    if w >= 360.0 {
        0.0
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_angles_into_zero_to_360() {
        assert_eq!(wrap_360_deg(-90.0), 270.0);
        assert_eq!(wrap_360_deg(360.0), 0.0);
        assert_eq!(wrap_360_deg(-1e-17), 0.0);
        assert!(wrap_360_deg(-0.0).is_sign_positive());
        assert_eq!(wrap_360_deg(725.0), 5.0);
        // The fast paths give the general formula's bits.
        let general = |d: f64| {
            let w = d.rem_euclid(360.0) + 0.0;
            if w >= 360.0 { 0.0 } else { w }
        };
        for i in -200_000..=200_000 {
            let d = i as f64 * 0.0123456789;
            assert_eq!(wrap_360_deg(d).to_bits(), general(d).to_bits(), "{d}");
        }
        for d in [-360.0, -1e-300, -0.0, 0.0, 359.99999999999994, 360.0, -359.99999999999994] {
            assert_eq!(wrap_360_deg(d).to_bits(), general(d).to_bits(), "{d}");
        }
    }

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        (a - b).abs() / (f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE))
    }

    /// Against the platform library on 2 million points over [−40, 40] rad
    /// (every quadrant, many periods) plus the quadrant boundaries: both are
    /// within 1 ulp of the true value, so they differ by at most 2 ulp —
    /// except where the value itself is tiny (near a zero of sin or cos),
    /// where the bound is 2 ulp of 1 in absolute terms (the reduction's
    /// absolute error).
    #[test]
    fn agrees_with_the_library_to_two_ulps() {
        let n = 2_000_000;
        let mut worst = 0.0f64;
        for i in 0..=n {
            let x = -40.0 + 80.0 * i as f64 / n as f64;
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            for (a, b) in [(s, rs), (c, rc)] {
                let e = if b.abs() > 1e-3 { ulps(a, b) } else { (a - b).abs() / f64::EPSILON };
                worst = worst.max(e);
                assert!(e <= 2.0, "x = {x}: {a} vs {b}");
            }
        }
        for k in -50..=50 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 2.0 * f64::EPSILON && (c - x.cos()).abs() <= 2.0 * f64::EPSILON);
        }
        println!("worst difference from the library: {worst:.2} ulp");
    }

    #[test]
    fn identities_and_special_values() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        for x in [1e-300, 1e-8, 0.3, 1.0, 2.5, 3.1, -7.0, 1000.0, 8e5] {
            let (s, c) = sin_cos(x);
            assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON, "x = {x}");
        }
        // Fall-back beyond the reduction range and for non-finite input.
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, _) = sin_cos(f64::INFINITY);
        assert!(s.is_nan());
    }
}
