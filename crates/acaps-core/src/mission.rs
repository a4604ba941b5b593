//! Mission files (TOML, serde) and their validation.
//!
//! A mission file is parsed into [`MissionFile`] (the serde mirror of the
//! TOML, `deny_unknown_fields`), merged with the planet preset, and turned
//! into a [`Mission`] by one validation pass that reports every problem it
//! finds with the field name, the value and what is allowed.
//! The keys are those of `missions/mars2007.toml`; see `docs/mission-format.md`.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::atmosphere::{Atmosphere, Exponential, Table};
use crate::dynamics::Models;
use crate::guidance::{Command, ScheduledGuidance};
use crate::planet::Planet;
use crate::vehicle::{Heating, Vehicle};

/// One problem found in a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted field name, e.g. `vehicle.mass_kg`.
    pub field: String,
    /// The offending value as written (or a description).
    pub value: String,
    /// What is allowed, and hints ("did you mean", equivalent state).
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.message)
    }
}

/// Why a mission could not be loaded.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MissionError {
    #[error("cannot read mission file {path}: {message}")]
    Io { path: String, message: String },
    #[error("{source_name}: TOML syntax error: {message}")]
    Syntax { source_name: String, message: String },
    #[error("{source_name}: {} problem(s):\n{}", problems.len(), problems.iter().map(|p| format!("  - {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid { source_name: String, problems: Vec<Problem> },
}

/// The entry state, SI and degrees, as the mission file gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntryState {
    pub altitude_m: f64,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    /// Speed relative to the rotating planet, m/s.
    pub speed_m_s: f64,
    pub flight_path_angle_deg: f64,
    /// Azimuth of the relative velocity, clockwise from north, deg.
    pub heading_deg: f64,
}

/// Open-loop guidance given by a mission file.
#[derive(Debug, Clone, PartialEq)]
pub enum GuidanceSpec {
    Constant(Command),
    Schedule(ScheduledGuidance),
}

/// `[simulation]`: models and numerics.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSettings {
    /// The models in force (from the fidelity degree and the overrides).
    pub models: Models,
    /// The fidelity degree given (1–5), if the models are exactly a preset.
    pub fidelity: Option<u8>,
    /// Time limit (ACAPS `tsim`), s.
    pub duration_s: f64,
    /// Atmospheric interface altitude, m (exit is climbing through it).
    pub interface_altitude_m: f64,
    /// Output sampling step, s.
    pub output_step_s: f64,
    /// Relative tolerance (absolute tolerance = rtol in canonical units).
    pub rtol: f64,
    /// Local mean solar time at the entry point, h (for lighting in plots).
    pub local_mean_solar_time_h: f64,
}

/// A validated mission, ready to fly.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    pub name: String,
    pub planet: Planet,
    /// Exponential model (given, or the preset's).
    pub exponential: Exponential,
    /// Table model (given, or the preset's default), if any.
    pub table: Option<Table>,
    pub vehicle: Vehicle,
    pub heating: Heating,
    pub entry: EntryState,
    pub guidance: GuidanceSpec,
    pub simulation: SimulationSettings,
    /// The file it came from, if any.
    pub source: Option<PathBuf>,
}

impl Mission {
    /// Reads and validates a mission file. Table paths are relative to it.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, MissionError> {
        let _ = path;
        todo!()
    }
    /// Parses and validates mission TOML; relative table paths resolve
    /// against `base_dir`. `source_name` is used in messages.
    pub fn from_toml_str(text: &str, source_name: &str, base_dir: &Path) -> Result<Self, MissionError> {
        let _ = (text, source_name, base_dir);
        todo!()
    }
    /// Re-checks the ranges of every field (after a program changed them,
    /// e.g. a command-line override), reporting every problem.
    pub fn validate(&self) -> Result<(), MissionError> {
        todo!()
    }
    /// The atmosphere the models select (table or exponential).
    pub fn atmosphere(&self) -> Result<Atmosphere, MissionError> {
        todo!()
    }
    /// Sets the models to fidelity degree `degree` (1–5).
    pub fn set_fidelity(&mut self, degree: u8) -> Result<(), MissionError> {
        let _ = degree;
        todo!()
    }
}
