//! `law = "drag_modulation"`: single-event jettison drag-modulation
//! aerocapture (Z. R. Putnam and R. D. Braun, "Drag-Modulation
//! Flight-Control System Options for Planetary Aerocapture", J. Spacecraft
//! and Rockets 51(1), 2014, the single-stage jettison system; as A. P.
//! Girija's AMAT flies it for the SmallSat designs of Austin et al. 2019).
//!
//! The vehicle flies `[vehicle]` (ballistic coefficient β₁) until it
//! jettisons its drag device, then `[vehicle.after_jettison]` (β₂). Every
//! guidance period, before the jettison, the law predicts the rest of the
//! pass with the core's predictor ([`Predictor`], the onboard model scaled
//! by the density estimate) twice: jettison now (β₂ from the current
//! state) and never (β₁ to the end). The apoapsis falls as the jettison
//! comes later (β₁ < β₂: the longer the large drag area flies, the more
//! energy the pass takes), so the target apoapsis h* is reachable when
//! h(now) ≥ h* ≥ h(never). The law then predicts a jettison one period
//! ahead (β₁ for one period, then β₂); when that one falls below h*, the
//! jettison time t_j that puts the predicted apoapsis on h* lies within
//! the period and is solved for by Brent's method, so t_j is not tied to
//! the guidance ticks. When h(now) < h* the law jettisons at once (at the
//! first cycle that is saturated: the target is out of reach even with
//! β₂ all the way); when h(never) > h* it holds β₁ (saturated).
//!
//! The jettison is an event of the flown pass: the integrator stops
//! exactly at t_j and restarts there with the second configuration's
//! equations ([`simulate`]). Values chosen here (not from the paper): the
//! time tolerance of t_j (1 ms), the stand-in apoapsis errors of passes
//! that escape or do not exit, and the density estimator (the same
//! fading-memory ratio of measured to onboard drag as the bank laws'; it
//! reads the g-load, which is all drag for a ballistic vehicle).
//!
//! ```no_run
//! let m = acaps_core::mission::Mission::from_file("missions/examples/venus-smallsat-drag-modulation.toml")?;
//! let t = acaps_core::guided::simulate(&m)?;
//! let g = t.guidance.as_ref().unwrap();
//! println!("jettison at {:?} s, apoapsis error {:?} m", g.jettison_time_s, g.apoapsis_error_m);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod stitch;
mod summary;

use crate::dynamics::Controls;
use crate::guidance::{Command, ConstantGuidance, FlightState, Guidance, GuidanceInput, GuidanceRate};
use crate::mission::{GuidanceSpec, GuidedSpec, Mission, SimulationSettings};
use crate::simulate::{self, simulate_from_state, FinalState, SimulateOptions, SimulationError, Termination, Trajectory};
use crate::STANDARD_GRAVITY_M_S2;

use super::predictor::{Prediction, Predictor, Profile};
use super::solve::brent_root;
use super::{onboard_mission, GuidanceSample, GuidedTrajectory};

/// Stand-in apoapsis errors (m) of a pass that escapes (+) or does not
/// exit (−): beyond any real error, so the root finder sees the right sign.
const ESCAPE_ERROR_M: f64 = 1e9;
/// Tolerance of the jettison time, s: a jettison 1 ms late moves the
/// apoapsis of the Venus SmallSat case by about 10 m, far below the
/// accuracy any drag-modulation study reports (tens of km).
const JETTISON_TIME_TOL_S: f64 = 1e-3;
/// Apoapsis tolerance of the jettison-time solve, m.
const APOAPSIS_TOL_M: f64 = 10.0;
/// Most predictions of one jettison-time solve.
const MAX_SOLVE_PREDICTIONS: usize = 30;
/// Measured load below which the density estimator does not update, g₀
/// (as the bank laws: an accelerometer's useful resolution).
const ESTIMATOR_MIN_LOAD_G: f64 = 0.01;

/// The drag-modulation law: a periodic [`Guidance`] that holds the
/// mission's command (bank, α, thrust) and decides the jettison time. Its
/// whole state is in the value (deterministic, `Send`).
#[derive(Debug, Clone)]
pub struct DragModulationLaw {
    /// The onboard predictors of the two configurations.
    before: Predictor,
    after: Predictor,
    /// Settings of the onboard flights of β₁ up to a future jettison.
    settings: SimulationSettings,
    command: Command,
    /// Mass dropped at the jettison, kg.
    mass_drop_kg: f64,
    period_s: f64,
    target_apoapsis_m: f64,
    estimator: bool,
    gain: f64,
    ratio: f64,
    /// Whether the estimator has had its first measurement (which sets the
    /// ratio outright; the filter runs from the second on).
    seeded: bool,
    cycles: usize,
    /// Onboard flights of β₁ up to a future jettison (besides the predictors' own).
    partial_calls: usize,
    partial_evaluations: usize,
    saturated_cycles: usize,
    last_saturated: bool,
    jettison_time_s: Option<f64>,
    last_apoapsis_m: Option<f64>,
    log: Vec<GuidanceSample>,
    error: Option<SimulationError>,
    /// β₁ and β₂, kg/m².
    ballistic_coefficients_kg_m2: [f64; 2],
}

/// The mission flown after the jettison: the second configuration.
fn jettisoned(mission: &Mission) -> Result<Mission, SimulationError> {
    let Some(v2) = mission.vehicle.jettisoned() else {
        return Err(SimulationError::Mission(crate::mission::MissionError::Invalid {
            source_name: mission.name.clone(),
            problems: vec![crate::mission::Problem {
                field: "vehicle.after_jettison".into(),
                value: "(missing)".into(),
                message: "law = \"drag_modulation\" needs the second configuration [vehicle.after_jettison]".into(),
                source: None,
            }],
        }));
    };
    let mut m = mission.clone();
    m.vehicle = v2;
    Ok(m)
}

/// The command the law holds: the mission's constant one (its α and
/// thrust; bank 0, lift up, unless the mission gives one), the first node's
/// for a schedule.
fn held_command(mission: &Mission) -> Command {
    match &mission.guidance {
        GuidanceSpec::Constant(c) => *c,
        GuidanceSpec::Schedule(_) => Command::default(),
    }
}

impl DragModulationLaw {
    /// The law of `spec` for `mission` (which has `[vehicle.after_jettison]`).
    ///
    /// ```no_run
    /// let m = acaps_core::mission::Mission::from_file("missions/examples/venus-smallsat-drag-modulation.toml")?;
    /// let law = acaps_core::guided::DragModulationLaw::new(&m, m.guided.as_ref().unwrap())?;
    /// assert!(law.jettison_time_s().is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(mission: &Mission, spec: &GuidedSpec) -> Result<Self, SimulationError> {
        let m2 = jettisoned(mission)?;
        let command = held_command(mission);
        let onboard1 = simulate::dynamics(&onboard_mission(mission, spec))?;
        let onboard2 = simulate::dynamics(&onboard_mission(&m2, spec))?;
        let rtol = spec.predictor_rtol(mission.planet.radius_m, mission.simulation.interface_altitude_m);
        let before = Predictor::new(onboard1, &mission.simulation, rtol, command.alpha_rad, command.thrust_n);
        let after = Predictor::new(onboard2, &mission.simulation, rtol, command.alpha_rad, command.thrust_n);
        let mut settings = mission.simulation.clone();
        settings.rtol = rtol;
        let mut law = Self {
            before,
            after,
            settings,
            command,
            mass_drop_kg: mission.vehicle.mass_kg - m2.vehicle.mass_kg,
            period_s: spec.period_s,
            target_apoapsis_m: spec.target_apoapsis_altitude_m,
            estimator: spec.density_estimator,
            gain: spec.density_filter_gain,
            ratio: 1.0,
            seeded: false,
            cycles: 0,
            partial_calls: 0,
            partial_evaluations: 0,
            saturated_cycles: 0,
            last_saturated: false,
            jettison_time_s: None,
            last_apoapsis_m: None,
            log: Vec::new(),
            error: None,
            ballistic_coefficients_kg_m2: [mission.vehicle.ballistic_coefficient_kg_m2(), m2.vehicle.ballistic_coefficient_kg_m2()],
        };
        let sign = if command.bank_rad < 0.0 { -1.0 } else { 1.0 };
        law.before.set_bank_sign(sign);
        law.after.set_bank_sign(sign);
        Ok(law)
    }

    /// The jettison time decided, s since entry (None: not yet, or never).
    pub fn jettison_time_s(&self) -> Option<f64> {
        self.jettison_time_s
    }

    /// The profile of the held bank for the predictor.
    fn profile(&self) -> Profile {
        let b = self.command.bank_rad.abs();
        Profile::constant(b, b)
    }

    /// The predicted apoapsis error (m) of `p`, with the stand-ins.
    fn error_m(&self, p: &Prediction) -> f64 {
        match p.apoapsis_altitude_m {
            Some(a) => a - self.target_apoapsis_m,
            None if p.termination == Termination::AtmosphericExit => ESCAPE_ERROR_M,
            None => -ESCAPE_ERROR_M,
        }
    }

    /// The pass predicted from `s` at `time_s` with the jettison `delay_s`
    /// from now (0: now): β₁ for `delay_s` (an onboard flight to that
    /// time), then β₂ to the end with the predictor.
    fn predict_jettison(&mut self, time_s: f64, s: &FlightState, delay_s: f64) -> Result<Prediction, SimulationError> {
        let profile = self.profile();
        if delay_s <= 0.0 {
            let after = FlightState { mass_kg: s.mass_kg - self.mass_drop_kg, ..*s };
            let x = self.after.canonical(&after);
            return self.after.predict(time_s, &x, profile);
        }
        let x = self.before.canonical(s);
        let mut settings = self.settings.clone();
        settings.duration_s = delay_s;
        let options = SimulateOptions { samples: false, periapsis_altitude_m: None, stop_when_trapped: true };
        self.partial_calls += 1;
        let flown = simulate_from_state(self.before.dynamics(), &settings, x, &mut ConstantGuidance(self.command), &options);
        let t = match flown {
            Ok(t) => t,
            // As the predictor: deep inside, the pass does not come out.
            Err(SimulationError::BelowAtmosphere { time_s: t, .. }) => return Ok(no_exit(Termination::BelowAtmosphereTable, t)),
            Err(SimulationError::Singular { time_s: t, .. }) => return Ok(no_exit(Termination::SingularState, t)),
            Err(e) => return Err(e),
        };
        self.partial_evaluations += t.summary.stats.rhs_evaluations;
        if t.summary.termination != Termination::TimeLimit {
            // The pass ended (exit, impact, trapped) before the jettison.
            let o = t.summary.orbit;
            return Ok(Prediction {
                termination: t.summary.termination,
                apoapsis_altitude_m: o.and_then(|o| o.apoapsis_altitude_m),
                periapsis_altitude_m: o.map(|o| o.periapsis_altitude_m),
                inclination_deg: o.map(|o| o.inclination_deg),
                exit_speed_m_s: o.map(|_| t.summary.final_state.speed_m_s),
                end_time_s: t.summary.final_state.time_s,
            });
        }
        let at = flight_state(&t.summary.final_state, t.summary.final_state.mass_kg - self.mass_drop_kg);
        let x = self.after.canonical(&at);
        let mut p = self.after.predict(time_s + delay_s, &x, profile)?;
        p.end_time_s += delay_s;
        Ok(p)
    }

    /// One guidance cycle at `time_s` (see the module documentation).
    fn cycle(&mut self, time_s: f64, s: &FlightState) -> Result<(), SimulationError> {
        self.cycles += 1;
        let now = self.predict_jettison(time_s, s, 0.0)?;
        let f_now = self.error_m(&now);
        self.last_apoapsis_m = now.apoapsis_altitude_m;
        if f_now <= 0.0 {
            // Jettisoning now reaches the target (or, at the first cycle,
            // falls short of it: out of reach, the highest apoapsis is
            // the best there is).
            self.last_saturated = f_now < -APOAPSIS_TOL_M;
            self.saturated_cycles += usize::from(self.last_saturated);
            self.jettison_time_s = Some(time_s);
            return Ok(());
        }
        let x = self.before.canonical(s);
        let profile = self.profile();
        let never = self.before.predict(time_s, &x, profile)?;
        if self.error_m(&never) > 0.0 {
            // Even β₁ to the end overshoots: hold it (saturated).
            self.last_saturated = true;
            self.saturated_cycles += 1;
            return Ok(());
        }
        self.last_saturated = false;
        let period = self.period_s;
        let next = self.predict_jettison(time_s, s, period)?;
        let f_next = self.error_m(&next);
        if f_next > 0.0 {
            return Ok(());
        }
        let (delay, _, _) = brent_root(
            |d| self.predict_jettison(time_s, s, d).map(|p| (self.error_m(&p), ())),
            (0.0, f_now, ()),
            (period, f_next, ()),
            JETTISON_TIME_TOL_S,
            APOAPSIS_TOL_M,
            MAX_SOLVE_PREDICTIONS,
        )?;
        self.jettison_time_s = Some(time_s + delay.clamp(0.0, period));
        Ok(())
    }

    /// The density estimator: the measured load over the onboard model's
    /// load at the same state (its density without the estimate), filtered
    /// with a fading memory k ← k + K (measured − k), started at the first
    /// measurement rather than at 1: a filter started at 1 still carries
    /// (1 − K)ⁿ of the initial error n cycles later (0.16 % of a 14 %
    /// density offset after 20 cycles at K = 0.2), and a jettison decided
    /// early in a steep pass (the last moment the law can act) then misses
    /// by tens of km where the apoapsis is most sensitive to density.
    fn estimate(&mut self, s: &FlightState, measured_g: f64) {
        if !self.estimator || measured_g < ESTIMATOR_MIN_LOAD_G {
            return;
        }
        let d = self.before.dynamics();
        let x = self.before.canonical(s);
        let model_g = d.load(&x, &Controls::new(self.command)) * d.scales().acceleration_m_s2() / STANDARD_GRAVITY_M_S2 / self.ratio;
        if !(model_g.is_finite() && model_g > 0.0) {
            return;
        }
        let measured = measured_g / model_g;
        if self.seeded {
            self.ratio += self.gain * (measured - self.ratio);
        } else {
            self.ratio = measured;
            self.seeded = true;
        }
        self.before.set_density_ratio(self.ratio);
        self.after.set_density_ratio(self.ratio);
    }

    fn log_sample(&mut self, time_s: f64) {
        let bank_deg = self.command.bank_rad.to_degrees();
        self.log.push(GuidanceSample {
            time_s,
            bank_commanded_deg: bank_deg,
            bank_flown_deg: bank_deg,
            density_ratio: self.ratio,
            predicted_apoapsis_altitude_m: self.last_apoapsis_m,
        });
    }
}

impl Guidance for DragModulationLaw {
    fn rate(&self) -> GuidanceRate {
        GuidanceRate::Periodic { period_s: self.period_s }
    }
    fn command(&mut self, input: &GuidanceInput<'_>) -> Command {
        if self.jettison_time_s.is_none() && self.error.is_none() {
            if let Some(d) = input.derived {
                self.estimate(input.state, d.g_load);
                if let Err(e) = self.cycle(input.time_s, input.state) {
                    self.error = Some(e);
                }
            }
        }
        self.log_sample(input.time_s);
        self.command
    }
}

fn no_exit(termination: Termination, end_time_s: f64) -> Prediction {
    Prediction { termination, apoapsis_altitude_m: None, periapsis_altitude_m: None, inclination_deg: None, exit_speed_m_s: None, end_time_s }
}

/// The flight state of a run's final state, with mass `mass_kg`.
fn flight_state(f: &FinalState, mass_kg: f64) -> FlightState {
    FlightState {
        radius_m: f64::NAN,
        altitude_m: f.altitude_m,
        longitude_rad: f.longitude_deg.to_radians(),
        latitude_rad: f.latitude_deg.to_radians(),
        speed_m_s: f.speed_m_s,
        // Vinh's heading, from east toward north, of the azimuth.
        heading_rad: (90.0 - f.heading_deg).to_radians(),
        flight_path_angle_rad: f.flight_path_angle_deg.to_radians(),
        mass_kg,
    }
}

/// Flies `mission` (`law = "drag_modulation"`): the law decides the
/// jettison over a pass of the first configuration, then the pass is flown
/// with the integrator stopped at the jettison and restarted with the
/// second configuration ([`complete`]).
pub fn simulate(mission: &Mission, spec: &GuidedSpec, options: &SimulateOptions) -> Result<GuidedTrajectory, SimulationError> {
    let mut law = DragModulationLaw::new(mission, spec)?;
    let first = simulate::simulate_with_guidance(mission, &mut law, options)?;
    complete(mission, &law, first, options)
}

/// The guided pass of `law` once it has flown `first` (the first
/// configuration all the way, the law deciding the jettison; a caller may
/// have wrapped the law, e.g. with a navigation error): `first` itself
/// when no jettison was decided before its end, else the pass flown again
/// to the jettison time exactly (the same guidance ticks, so the same
/// steps), the integrator restarted there with the second configuration.
/// Samples after the jettison are at t_j + k·step; both configurations'
/// samples at t_j are kept (the jump in mass and drag shows there). A
/// flight error after the jettison (a singular state, leaving the table)
/// carries the second leg only, on its own clock from t_j (the error's
/// partial trajectory is built inside the simulator).
pub fn complete(mission: &Mission, law: &DragModulationLaw, first: Trajectory, options: &SimulateOptions) -> Result<GuidedTrajectory, SimulationError> {
    if let Some(e) = &law.error {
        return Err(e.clone());
    }
    let end = first.summary.final_state.time_s;
    let trajectory = match law.jettison_time_s.filter(|&t| t < end) {
        None => first,
        Some(tj) => stitch::fly_with_jettison(mission, law.command, law.period_s, tj, options)?,
    };
    let jettison_time_s = law.jettison_time_s.filter(|&t| t < end);
    let summary = summary::summarize(mission, law, &trajectory, jettison_time_s)?;
    let samples = if options.samples { summary::columns(&law.log, &trajectory) } else { Vec::new() };
    Ok(GuidedTrajectory { trajectory, guidance: Some(summary), samples })
}
