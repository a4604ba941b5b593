//! Tabulated atmosphere: density log-linear between shells, other columns
//! linear (MODEL.md §4), the CSV format of `data/atmospheres/`, and the
//! built-in tables.

use super::{AtmosphereError, AtmosphereSample};

/// Names of the built-in tables (embedded from `data/atmospheres/`).
pub const BUILTIN_TABLES: &[&str] = &["mars-gram-mean"];

/// The built-in table called `name`.
pub fn builtin_table(name: &str) -> Option<Table> {
    let _ = name;
    todo!()
}

/// A tabulated atmosphere.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Built-in name or file path; used in messages.
    pub name: String,
    _todo: (),
}

impl Table {
    /// Builds a table from columns (altitudes strictly increasing, m;
    /// densities positive, kg/m³; optional columns of the same length).
    pub fn new(
        name: impl Into<String>,
        altitudes_m: Vec<f64>,
        densities_kg_m3: Vec<f64>,
        temperatures_k: Option<Vec<f64>>,
        pressures_pa: Option<Vec<f64>>,
        speeds_of_sound_m_s: Option<Vec<f64>>,
    ) -> Result<Self, AtmosphereError> {
        let _ = (name.into(), altitudes_m, densities_kg_m3, temperatures_k, pressures_pa, speeds_of_sound_m_s);
        todo!()
    }
    /// Parses the acaps CSV format (see `data/atmospheres/README.md`).
    pub fn from_csv_str(name: &str, text: &str) -> Result<Self, AtmosphereError> {
        let _ = (name, text);
        todo!()
    }
    /// Reads a CSV table file.
    pub fn from_csv_file(path: &std::path::Path) -> Result<Self, AtmosphereError> {
        let _ = path;
        todo!()
    }
    /// Number of shells.
    pub fn len(&self) -> usize { todo!() }
    /// Always false (a table has at least two shells).
    pub fn is_empty(&self) -> bool { false }
    /// Shell altitudes, m.
    pub fn altitudes_m(&self) -> &[f64] { todo!() }
    /// Whether the table has a speed-of-sound column (so Mach is available).
    pub fn has_speed_of_sound(&self) -> bool { todo!() }
    /// Density at `altitude_m`, kg/m³.
    pub fn density(&self, altitude_m: f64) -> f64 { let _ = altitude_m; todo!() }
    /// All columns at `altitude_m`.
    pub fn sample(&self, altitude_m: f64) -> AtmosphereSample { let _ = altitude_m; todo!() }
    /// `None` if the table starts at 0 m (or below), else its bottom altitude.
    pub fn lower_limit_m(&self) -> Option<f64> { todo!() }
}
