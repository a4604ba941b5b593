//! Zonal gravity, MODEL.md §3 (Vallado §8.6).

/// Which terms of the zonal field are used (MODEL.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GravityModel {
    InverseSquare,
    J2,
    J3,
}

/// The zonal field `U = (μ/r)[1 − J₂(R/r)² P₂(sin φ) − J₃(R/r)³ P₃(sin φ)]`
/// with the terms not selected by the model set to zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZonalGravity {
    pub mu: f64,
    pub radius: f64,
    pub j2: f64,
    pub j3: f64,
}

impl ZonalGravity {
    /// Builds the field of `model` (J2/J3 zeroed as the model says).
    pub fn new(mu: f64, radius: f64, j2: f64, j3: f64, model: GravityModel) -> Self {
        let _ = (mu, radius, j2, j3, model);
        todo!()
    }
    /// The same field in canonical units (μ = 1, R = 1).
    pub fn canonical(&self) -> Self { todo!() }
    /// Potential U at radius `r` and latitude `lat` (rad), in the field's units.
    pub fn potential(&self, r: f64, lat: f64) -> f64 { let _ = (r, lat); todo!() }
    /// (g_r, g_φ): radial (outward) and northward components of ∇U, from
    /// r and (sin φ, cos φ) so that callers that have them pay no trigonometry.
    pub fn acceleration(&self, r: f64, sin_lat: f64, cos_lat: f64) -> (f64, f64) {
        let _ = (r, sin_lat, cos_lat);
        todo!()
    }
}
