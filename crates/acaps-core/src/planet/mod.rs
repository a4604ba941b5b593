//! Planets: physical constants, presets and the zonal gravity field
//! (MODEL.md §3).

mod gravity;
mod presets;

pub use gravity::{GravityModel, ZonalGravity};
pub use presets::{preset, PRESET_NAMES};

/// A planet's constants, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Planet {
    /// Lower-case preset name, or the user's.
    pub name: String,
    /// Reference (equatorial) radius R, m. Altitude is `r − R` (MODEL.md §4).
    pub radius_m: f64,
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
    /// Rotation rate Ω about the polar axis, rad/s (negative: retrograde).
    pub rotation_rad_s: f64,
    /// Zonal harmonics (unnormalised).
    pub j2: f64,
    pub j3: f64,
    /// Default stagnation heating law for this planet (Sutton–Graves).
    pub heating: crate::vehicle::Heating,
    /// Default exponential atmosphere.
    pub exponential_atmosphere: crate::atmosphere::Exponential,
    /// Name of the default built-in atmosphere table.
    pub default_table: &'static str,
    /// Default atmospheric interface altitude, m.
    pub interface_altitude_m: f64,
}
