//! Planet presets with their sources.

use super::Planet;
use crate::atmosphere::Exponential;
use crate::vehicle::Heating;

/// Names accepted by [`preset`].
pub const PRESET_NAMES: &[&str] = &["mars"];

/// The preset called `name` (lower case), if there is one.
///
/// ```
/// let mars = acaps_core::planet::preset("mars").unwrap();
/// assert_eq!(mars.radius_m, 3396.19e3);
/// assert!(acaps_core::planet::preset("vulcan").is_none());
/// ```
pub fn preset(name: &str) -> Option<Planet> {
    match name {
        "mars" => Some(mars()),
        _ => None,
    }
}

/// Mars. Equatorial radius 3396.19 km and μ 4.282837e13 m³/s² (JPL Horizons /
/// NSSDC Mars fact sheet; Archinal et al. 2018 IAU report), rotation
/// 7.088218e-5 rad/s (sidereal day 88 642.66 s), J2 1.96045e-3 and J3
/// 3.15e-5 (NSSDC fact sheet), Sutton–Graves coefficient 1.898e-4 SI with
/// N = 0.5, M = 3 (Girija et al. 2022, DOI 10.2514/1.A35214, Table 3: 1.898e-8
/// W/cm² units × 1e4), interface 125 km (ibid., Table 2); default exponential
/// ρ₀ = 0.020 kg/m³, H = 11.1 km.
fn mars() -> Planet {
    Planet {
        name: "mars".into(),
        radius_m: 3396.19e3,
        mu_m3_s2: 4.282837e13,
        rotation_rad_s: 7.088218e-5,
        j2: 1.96045e-3,
        j3: 3.15e-5,
        heating: Heating { coefficient: 1.898e-4, density_exponent: 0.5, velocity_exponent: 3.0 },
        exponential_atmosphere: Exponential { density_kg_m3: 0.020, reference_altitude_m: 0.0, scale_height_m: 11.1e3 },
        default_table: "mars-gram-mean",
        interface_altitude_m: 125e3,
    }
}
