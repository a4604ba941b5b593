//! The U.S. Standard Atmosphere 1976 (NOAA/NASA/USAF, NOAA-S/T 76-1562,
//! October 1976), from its defining equations and constants.
//!
//! - 0–86 km geometric (to 84.852 km geopotential): the seven geopotential
//!   layers of linear molecular-scale temperature T_M (standard §1.2.5,
//!   Table 4), hydrostatic pressure (eqs. 33a/33b) and `ρ = P M₀/(R* T_M)`
//!   (eq. 42); kinetic temperature `T = T_M · M/M₀` with the standard's
//!   molecular-weight ratio between 80 and 86 km (Table 8); speed of sound
//!   `a = √(γ R* T_M / M₀)` (eq. 50).
//! - 86–1000 km: kinetic temperature from the standard's four defining
//!   segments (isothermal, elliptical, linear, exponential: eqs. 25–31);
//!   density log-linear between the standard's own tabulated values (its
//!   Table 1 at 86, 90, 91, 100, 110, 115, 120, 130, … 1000 km), because the
//!   standard defines that region by species diffusion equations that are
//!   not reproduced here. Between those nodes the density is therefore an
//!   interpolation, not the standard (see docs/validation.md). The standard
//!   gives no speed of sound above 86 km (the mean molecular mass varies):
//!   there `speed_of_sound_m_s` and `pressure_pa` are `None`, and Mach comes
//!   from temperature with the Earth preset's γ = 1.4 and M₀.
//! - Below −5 km (the standard's lower end) and above 1000 km the end
//!   formulas continue (above 1000 km: the top shell's scale height).

use std::sync::OnceLock;

use super::AtmosphereSample;

/// Standard gravity g₀, m/s² (US76 Table 2).
const G0: f64 = 9.80665;
/// Universal gas constant R*, J/(kmol K) (US76 Table 2: 8.31432e3 N m/(kmol K)).
const R_STAR: f64 = 8.31432e3;
/// Sea-level mean molecular weight M₀, kg/kmol (US76 Table 2).
const M0: f64 = 28.9644;
/// Effective Earth radius for geopotential altitude r₀, m (US76 eq. 18).
const R0_M: f64 = 6.356766e6;
/// Ratio of specific heats of air (US76 eq. 50).
const GAMMA: f64 = 1.4;
/// Sea-level temperature, K, and pressure, Pa (US76 Table 2).
const T_SEA_LEVEL_K: f64 = 288.15;
const P_SEA_LEVEL_PA: f64 = 101_325.0;
/// Geopotential layer bases H_b (m') and molecular-temperature gradients L_b
/// (K/m'), US76 Table 4. The last layer ends at 84.852 km' (86 km geometric).
const LAYERS: [(f64, f64); 7] = [
    (0.0, -6.5e-3),
    (11_000.0, 0.0),
    (20_000.0, 1.0e-3),
    (32_000.0, 2.8e-3),
    (47_000.0, 0.0),
    (51_000.0, -2.8e-3),
    (71_000.0, -2.0e-3),
];
/// Top of the geopotential layers: 86 km geometric.
pub const LOWER_TOP_M: f64 = 86_000.0;
/// M/M₀ from 80 to 86 km geometric every 0.5 km (US76 Table 8).
const MOLECULAR_WEIGHT_RATIO: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];
/// Geometric altitude (m) and density (kg/m³) above 86 km as tabulated by
/// US76 (Table 1).
pub(crate) const UPPER_DENSITY: [(f64, f64); 25] = [
    (86e3, 6.958e-6),
    (90e3, 3.416e-6),
    (91e3, 2.860e-6),
    (100e3, 5.604e-7),
    (110e3, 9.708e-8),
    (115e3, 4.289e-8),
    (120e3, 2.222e-8),
    (130e3, 8.152e-9),
    (140e3, 3.831e-9),
    (150e3, 2.076e-9),
    (160e3, 1.233e-9),
    (175e3, 6.339e-10),
    (180e3, 5.194e-10),
    (200e3, 2.541e-10),
    (250e3, 6.073e-11),
    (300e3, 1.916e-11),
    (350e3, 7.014e-12),
    (400e3, 2.803e-12),
    (450e3, 1.184e-12),
    (500e3, 5.215e-13),
    (600e3, 1.137e-13),
    (700e3, 3.070e-14),
    (800e3, 1.136e-14),
    (900e3, 5.759e-15),
    (1000e3, 3.561e-15),
];
/// Exosphere temperature T∞, K, and the parameters of the 86–120 km
/// segments (US76 §1.2.5, eqs. 25–31).
const T_86_K: f64 = 186.8673;
const ELLIPSE_TC_K: f64 = 263.1905;
const ELLIPSE_A_K: f64 = -76.3232;
const ELLIPSE_SMALL_A_M: f64 = -19_942.9;
const T_110_K: f64 = 240.0;
const LINEAR_LK_K_M: f64 = 12.0e-3;
const T_120_K: f64 = 360.0;
const T_INF_K: f64 = 1000.0;
const LAMBDA_PER_M: f64 = 0.01875e-3;

/// The U.S. Standard Atmosphere 1976 (Earth).
///
/// ```
/// use acaps_core::atmosphere::Us76;
/// let s = Us76.sample(0.0);
/// assert_eq!((s.temperature_k, s.pressure_pa), (Some(288.15), Some(101_325.0)));
/// assert!((s.density_kg_m3 - 1.2250).abs() < 5e-5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Us76;

/// Base molecular temperature and pressure of each layer, computed once
/// from the defining equations.
fn layer_bases() -> &'static [(f64, f64); 7] {
    static BASES: OnceLock<[(f64, f64); 7]> = OnceLock::new();
    BASES.get_or_init(|| {
        let mut bases = [(T_SEA_LEVEL_K, P_SEA_LEVEL_PA); 7];
        for i in 1..7 {
            let (h0, l) = LAYERS[i - 1];
            let (t0, p0) = bases[i - 1];
            let dh = LAYERS[i].0 - h0;
            bases[i] = layer_state(t0, p0, l, dh);
        }
        bases
    })
}

/// (T_M, P) at `dh` above a layer base (T_M0, P0) of gradient `l`
/// (US76 eqs. 23, 33a, 33b).
fn layer_state(t0: f64, p0: f64, l: f64, dh: f64) -> (f64, f64) {
    let g = G0 * M0 / R_STAR;
    if l == 0.0 {
        (t0, p0 * (-g * dh / t0).exp())
    } else {
        let t = t0 + l * dh;
        (t, p0 * (t0 / t).powf(g / l))
    }
}

/// Kinetic temperature above 86 km, K (US76 eqs. 25–31).
fn upper_temperature_k(z_m: f64) -> f64 {
    if z_m < 91e3 {
        T_86_K
    } else if z_m < 110e3 {
        let x = (z_m - 91e3) / ELLIPSE_SMALL_A_M;
        ELLIPSE_TC_K + ELLIPSE_A_K * (1.0 - x * x).max(0.0).sqrt()
    } else if z_m < 120e3 {
        T_110_K + LINEAR_LK_K_M * (z_m - 110e3)
    } else {
        let xi = (z_m - 120e3) * (R0_M + 120e3) / (R0_M + z_m);
        T_INF_K - (T_INF_K - T_120_K) * (-LAMBDA_PER_M * xi).exp()
    }
}

/// Log-linear density between the tabulated upper nodes (top shell's scale
/// height above 1000 km).
fn upper_density_kg_m3(z_m: f64) -> f64 {
    let n = UPPER_DENSITY.len();
    let k = UPPER_DENSITY[1..n - 1].partition_point(|&(z, _)| z <= z_m);
    let (z0, r0) = UPPER_DENSITY[k];
    let (z1, r1) = UPPER_DENSITY[k + 1];
    if z_m == z0 {
        return r0;
    }
    r0 * ((r1 / r0).ln() * (z_m - z0) / (z1 - z0)).exp()
}

impl Us76 {
    /// Geopotential altitude of geometric altitude `z_m`, m' (US76 eq. 18).
    pub fn geopotential_altitude_m(z_m: f64) -> f64 {
        R0_M * z_m / (R0_M + z_m)
    }

    /// Density at geometric altitude `altitude_m`, kg/m³.
    #[inline]
    pub fn density(&self, altitude_m: f64) -> f64 {
        self.sample(altitude_m).density_kg_m3
    }

    /// Temperature, pressure, density and speed of sound at geometric
    /// altitude `altitude_m` (pressure and speed of sound only to 86 km).
    pub fn sample(&self, altitude_m: f64) -> AtmosphereSample {
        if altitude_m >= LOWER_TOP_M {
            return AtmosphereSample {
                density_kg_m3: upper_density_kg_m3(altitude_m),
                temperature_k: Some(upper_temperature_k(altitude_m)),
                pressure_pa: None,
                speed_of_sound_m_s: None,
            };
        }
        let h = Self::geopotential_altitude_m(altitude_m);
        let i = LAYERS[1..].partition_point(|&(hb, _)| hb <= h);
        let (hb, l) = LAYERS[i];
        let (tb, pb) = layer_bases()[i];
        let (t_m, p) = layer_state(tb, pb, l, h - hb);
        let density = p * M0 / (R_STAR * t_m);
        AtmosphereSample {
            density_kg_m3: density,
            temperature_k: Some(t_m * molecular_weight_ratio(altitude_m)),
            pressure_pa: Some(p),
            speed_of_sound_m_s: Some((GAMMA * R_STAR * t_m / M0).sqrt()),
        }
    }
}

/// M/M₀ at geometric altitude `z_m` (1 below 80 km, Table 8 linearly
/// interpolated to 86 km).
fn molecular_weight_ratio(z_m: f64) -> f64 {
    if z_m <= 80e3 {
        return 1.0;
    }
    let x = ((z_m - 80e3) / 500.0).min(12.0);
    let k = (x.floor() as usize).min(11);
    let f = x - k as f64;
    MOLECULAR_WEIGHT_RATIO[k] + (MOLECULAR_WEIGHT_RATIO[k + 1] - MOLECULAR_WEIGHT_RATIO[k]) * f
}

/// The built-in table `us76`: the model sampled every 250 m (and at each
/// layer base) to 86 km and
/// every 1 km (to 200 km) and 5 km (to 1000 km) above, with its
/// temperature and speed of sound (above 86 km `√(γ R* T / M₀)` with the
/// sea-level molecular mass, an approximation the standard does not make).
/// Columns: altitude, density, temperature, speed of sound.
pub(crate) fn us76_table_columns() -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut altitudes: Vec<f64> = (0..344).map(|i| i as f64 * 250.0).collect();
    // The layer bases as nodes: ln ρ has a kink where the temperature
    // gradient changes, which a shell straddling it would smooth (~2e-3).
    altitudes.extend(LAYERS[1..].iter().map(|&(h, _)| R0_M * h / (R0_M - h)));
    altitudes.sort_by(f64::total_cmp);
    altitudes.extend((86..200).map(|km| km as f64 * 1e3));
    altitudes.extend((40..=200).map(|k| k as f64 * 5e3));
    let mut rho = Vec::with_capacity(altitudes.len());
    let mut temp = Vec::with_capacity(altitudes.len());
    let mut sound = Vec::with_capacity(altitudes.len());
    for &z in &altitudes {
        let s = Us76.sample(z);
        let t = s.temperature_k.unwrap_or(T_INF_K);
        rho.push(s.density_kg_m3);
        temp.push(t);
        sound.push(
            s.speed_of_sound_m_s
                .unwrap_or_else(|| (GAMMA * R_STAR * t / M0).sqrt()),
        );
    }
    (altitudes, rho, temp, sound)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layer bases reproduce the standard's Table 4 base pressures
    /// (printed to 5–6 digits).
    #[test]
    fn base_pressures_match_table_4() {
        let expected = [
            101_325.0, 22_632.06, 5_474.889, 868.0187, 110.9063, 66.938_87, 3.956_420,
        ];
        for (i, (&(_, p), e)) in layer_bases().iter().zip(expected).enumerate() {
            assert!(((p - e) / e).abs() < 1e-6, "layer {i}: {p} vs {e}");
        }
    }

    /// Temperature is continuous at 86, 91, 110 and 120 km (the segments
    /// join there by construction of the standard's constants).
    #[test]
    fn upper_temperature_continuous() {
        for z in [91e3, 110e3, 120e3] {
            let (a, b) = (upper_temperature_k(z - 1e-6), upper_temperature_k(z + 1e-6));
            assert!((a - b).abs() < 1e-3, "{z}: {a} vs {b}");
        }
        let below = Us76.sample(LOWER_TOP_M - 1e-6).temperature_k.unwrap_or(0.0);
        assert!((below - T_86_K).abs() < 2e-3, "{below}");
    }
}
