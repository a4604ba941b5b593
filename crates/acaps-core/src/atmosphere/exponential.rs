//! Exponential atmosphere `ρ(h) = ρ₀ exp(−(h − h₀)/H)` (MODEL.md §4).

/// Exponential atmosphere.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Exponential {
    pub density_kg_m3: f64,
    pub reference_altitude_m: f64,
    pub scale_height_m: f64,
}

impl Exponential {
    /// Density at `altitude_m`, kg/m³.
    #[inline]
    pub fn density(&self, altitude_m: f64) -> f64 {
        self.density_kg_m3 * (-(altitude_m - self.reference_altitude_m) / self.scale_height_m).exp()
    }
}
