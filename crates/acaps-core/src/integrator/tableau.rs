//! The Dormand–Prince 5(4) Butcher tableau (Dormand & Prince 1980, "A family
//! of embedded Runge–Kutta formulae", J. Comp. Appl. Math. 6, 19–26; Table 2
//! of Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.5.2), its
//! error coefficients (5th minus 4th order weights) and the coefficients of
//! the 4th-order continuous extension (HNW I §II.6, eq. (6.12); the `D1..D7`
//! of Hairer's DOPRI5 code).
//!
//! FSAL: the 7th stage is evaluated at `(t + h, x_new)` with the 5th-order
//! weights as its row (`A7j = Bj`), so it is the first stage of the next step.

// Nodes c_i.
pub(super) const C2: f64 = 1.0 / 5.0;
pub(super) const C3: f64 = 3.0 / 10.0;
pub(super) const C4: f64 = 4.0 / 5.0;
pub(super) const C5: f64 = 8.0 / 9.0;

// Coupling coefficients a_ij.
pub(super) const A21: f64 = 1.0 / 5.0;
pub(super) const A31: f64 = 3.0 / 40.0;
pub(super) const A32: f64 = 9.0 / 40.0;
pub(super) const A41: f64 = 44.0 / 45.0;
pub(super) const A42: f64 = -56.0 / 15.0;
pub(super) const A43: f64 = 32.0 / 9.0;
pub(super) const A51: f64 = 19372.0 / 6561.0;
pub(super) const A52: f64 = -25360.0 / 2187.0;
pub(super) const A53: f64 = 64448.0 / 6561.0;
pub(super) const A54: f64 = -212.0 / 729.0;
pub(super) const A61: f64 = 9017.0 / 3168.0;
pub(super) const A62: f64 = -355.0 / 33.0;
pub(super) const A63: f64 = 46732.0 / 5247.0;
pub(super) const A64: f64 = 49.0 / 176.0;
pub(super) const A65: f64 = -5103.0 / 18656.0;

// 5th-order weights b_i (b2 = b7 = 0); also the 7th row of A (FSAL).
pub(super) const B1: f64 = 35.0 / 384.0;
pub(super) const B3: f64 = 500.0 / 1113.0;
pub(super) const B4: f64 = 125.0 / 192.0;
pub(super) const B5: f64 = -2187.0 / 6784.0;
pub(super) const B6: f64 = 11.0 / 84.0;

// Error coefficients e_i = b_i − b̂_i (5th minus embedded 4th order), as
// E1..E7 in DOPRI5 (e2 = 0).
pub(super) const E1: f64 = 71.0 / 57600.0;
pub(super) const E3: f64 = -71.0 / 16695.0;
pub(super) const E4: f64 = 71.0 / 1920.0;
pub(super) const E5: f64 = -17253.0 / 339200.0;
pub(super) const E6: f64 = 22.0 / 525.0;
pub(super) const E7: f64 = -1.0 / 40.0;

// Dense output coefficients (DOPRI5's D1..D7, d2 = 0; Shampine 1986 /
// HNW I §II.6): the 5th coefficient of the continuous extension is
// h · Σ d_i k_i.
pub(super) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(super) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(super) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(super) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(super) const D6: f64 = -1453857185.0 / 822651844.0;
pub(super) const D7: f64 = 69997945.0 / 29380423.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// Consistency of the tableau (row sums equal the nodes, weights sum to
    /// one, error weights sum to zero): exact rational identities, so the
    /// tolerance is a few ulps.
    #[test]
    fn tableau_is_consistent() {
        let tol = 4.0 * f64::EPSILON;
        assert!((A21 - C2).abs() < tol);
        assert!((A31 + A32 - C3).abs() < tol);
        assert!((A41 + A42 + A43 - C4).abs() < tol);
        assert!((A51 + A52 + A53 + A54 - C5).abs() < 8.0 * tol);
        assert!((A61 + A62 + A63 + A64 + A65 - 1.0).abs() < 8.0 * tol);
        assert!((B1 + B3 + B4 + B5 + B6 - 1.0).abs() < tol);
        assert!((E1 + E3 + E4 + E5 + E6 + E7).abs() < tol);
        // The continuous extension's 5th coefficient multiplies θ²(1−θ)²,
        // and must vanish for a constant derivative: Σ d_i = 0.
        assert!((D1 + D3 + D4 + D5 + D6 + D7).abs() < 16.0 * tol);
    }
}
