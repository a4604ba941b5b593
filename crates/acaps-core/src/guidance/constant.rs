//! Constant bank, angle of attack and thrust.

use super::{Command, Guidance, GuidanceInput};

/// The same command for the whole flight.
///
/// ```
/// use acaps_core::guidance::{Command, ConstantGuidance, Guidance, GuidanceInput, FlightState};
/// let mut law = ConstantGuidance(Command { bank_rad: std::f64::consts::PI, ..Command::default() });
/// # let state = FlightState { radius_m: 3.5e6, altitude_m: 1e5, longitude_rad: 0.0, latitude_rad: 0.0,
/// #   speed_m_s: 6e3, heading_rad: 0.0, flight_path_angle_rad: -0.1, mass_kg: 500.0 };
/// let c = law.command(&GuidanceInput { time_s: 10.0, state: &state, derived: None });
/// assert_eq!(c.bank_rad, std::f64::consts::PI); // lift down
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantGuidance(pub Command);

impl Guidance for ConstantGuidance {
    fn command(&mut self, _input: &GuidanceInput<'_>) -> Command {
        self.0
    }
    fn constant(&self) -> Option<Command> {
        Some(self.0)
    }
}
