//! What the corridor and gamma tests share: the mission and the one
//! summary-only flight their checks fly.

use std::path::Path;

use acaps_core::design::Bank;
use acaps_core::guidance::Command;
use acaps_core::mission::{GuidanceSpec, Mission};
use acaps_core::simulate::{simulate_with_options, SimulateOptions, Summary};

/// `missions/mars2007.toml` (ACAPS 1.1 inputs).
pub fn mars2007() -> Mission {
    Mission::from_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/mars2007.toml")).expect("shipped mission")
}

/// One summary-only flight at (bank, γ), flown out to its usual end.
pub fn fly(mission: &Mission, bank: Bank, gamma_deg: f64) -> Summary {
    let mut m = mission.clone();
    m.entry.flight_path_angle_deg = gamma_deg;
    m.guidance = GuidanceSpec::Constant(Command { bank_rad: bank.bank_rad(), ..Command::default() });
    simulate_with_options(&m, &SimulateOptions { samples: false, ..SimulateOptions::default() }).expect("flies").summary
}
