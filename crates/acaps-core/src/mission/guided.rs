//! The closed-loop keys of `[guidance]` (`law = "npc" | "fnpag"`, the
//! target, the period, the bank limits, the attitude limits, the lateral
//! logic, the density estimator) and `[guidance.onboard]`, the predictor's
//! own atmosphere; their defaults, and their range checks
//! (docs/mission-format.md, "Closed-loop guidance"). The laws themselves
//! fly in `crate::guided`, above the simulator.

use std::path::Path;

use serde::Deserialize;

use crate::atmosphere::{Exponential, Table};

use super::file::{AtmosphereFile, Key, Kind, ATMOSPHERE};
use super::validate::{fmt_num, Problems};

/// The closed-loop laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GuidanceLaw {
    /// Constant-bank numerical predictor-corrector, apoapsis targeting.
    Npc,
    /// Lu's fully numerical predictor-corrector aerocapture guidance.
    Fnpag,
    /// Single-event jettison drag modulation (Putnam & Braun 2014): the
    /// vehicle flies `[vehicle]` until the jettison time the predictor
    /// solves for, then `[vehicle.after_jettison]`.
    DragModulation,
}

impl GuidanceLaw {
    /// The name as written in a mission file.
    pub fn name(&self) -> &'static str {
        match self {
            GuidanceLaw::Npc => "npc",
            GuidanceLaw::Fnpag => "fnpag",
            GuidanceLaw::DragModulation => "drag_modulation",
        }
    }
}

/// What the density estimate is (`density_estimate`, docs/model.md §13.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum DensityEstimate {
    /// One fading-memory ratio, applied by the predictor to the whole pass.
    Scalar,
    /// The measured ratio recorded against altitude on the way down; the
    /// predictor applies, at each altitude, the ratio measured there.
    #[default]
    Altitude,
}

impl DensityEstimate {
    /// The name as written in a mission file.
    pub fn name(&self) -> &'static str {
        match self {
            DensityEstimate::Scalar => "scalar",
            DensityEstimate::Altitude => "altitude",
        }
    }
}

/// The lateral logic (`lateral`, docs/model.md §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum LateralLogic {
    /// The inclination deadband narrowing with speed (the Apollo test) and
    /// the predictive one-reversal test on the exit inclination.
    Deadband,
    /// Reversals planned from the predicted exit plane: one for an
    /// inclined target, two for an equatorial one.
    #[default]
    Planned,
}

impl LateralLogic {
    /// The name as written in a mission file.
    pub fn name(&self) -> &'static str {
        match self {
            LateralLogic::Deadband => "deadband",
            LateralLogic::Planned => "planned",
        }
    }
}

/// The names `lateral` accepts.
pub const LATERAL_NAMES: &[&str] = &["deadband", "planned"];

/// The names `density_estimate` accepts.
pub const DENSITY_ESTIMATE_NAMES: &[&str] = &["scalar", "altitude"];

/// The names `law` accepts.
pub const LAW_NAMES: &[&str] = &["npc", "fnpag", "drag_modulation"];

/// The predictor's atmosphere (`[guidance.onboard] atmosphere = …`).
#[derive(Debug, Clone, PartialEq)]
pub struct OnboardAtmosphere {
    pub exponential: Exponential,
    pub table: Option<Table>,
    /// Multiplies the onboard density (a biased onboard model).
    pub density_scale: f64,
}

/// A closed-loop guidance law and its settings (SI, degrees as written).
#[derive(Debug, Clone, PartialEq)]
pub struct GuidedSpec {
    pub law: GuidanceLaw,
    /// Apoapsis altitude the laws target, m.
    pub target_apoapsis_altitude_m: f64,
    /// Periapsis altitude of the target orbit, m, for the ΔV bookkeeping
    /// and FNPAG's cost (default: the target apoapsis, a circular orbit).
    pub target_periapsis_altitude_m: Option<f64>,
    /// Guidance (predictor) period, s.
    pub period_s: f64,
    /// Attitude step, s: the flown bank is updated (rate and acceleration
    /// limited) and held at this step; a divisor of `period_s`.
    pub attitude_step_s: f64,
    /// Bounds of the bank magnitude |σ| the corrector may command, deg.
    pub bank_min_deg: f64,
    pub bank_max_deg: f64,
    /// Relative tolerance of the predictor's integrations (None: from the
    /// target's apoapsis sensitivity, [`GuidedSpec::predictor_rtol`]).
    pub rtol: Option<f64>,
    /// Bank rate and acceleration limits, deg/s and deg/s².
    pub bank_rate_limit_deg_s: f64,
    pub bank_acceleration_limit_deg_s2: f64,
    /// Reverse through lift-down instead of the shorter way.
    pub reverse_through_lift_down: bool,
    /// Target inclination of the exit orbit, deg (None: the entry state's).
    pub target_inclination_deg: Option<f64>,
    /// Inclination deadband at the high and low speeds, deg, and those
    /// speeds, m/s (None: the entry speed and half of it).
    pub deadband_high_speed_deg: f64,
    pub deadband_low_speed_deg: f64,
    pub deadband_high_speed_m_s: Option<f64>,
    pub deadband_low_speed_m_s: Option<f64>,
    /// Least time between two bank reversals, s.
    pub min_reversal_interval_s: f64,
    /// Most bank reversals in a pass.
    pub max_reversals: u32,
    /// The density estimator (fading-memory ratio of measured to onboard drag).
    pub density_estimator: bool,
    /// Its gain per guidance sample, in (0, 1].
    pub density_filter_gain: f64,
    /// One ratio, or a ratio against altitude (npc and fnpag).
    pub density_estimate: DensityEstimate,
    /// The lateral logic of npc and fnpag.
    pub lateral: LateralLogic,
    /// FNPAG phase 1: the bank before the switch σ₀ and after it σ_d, deg.
    pub bank_initial_deg: f64,
    pub bank_exit_deg: f64,
    /// The predictor's atmosphere (None: the mission's own, unscaled).
    pub onboard: Option<OnboardAtmosphere>,
}

impl GuidedSpec {
    /// The predictor's relative tolerance: `rtol` as written, else
    /// min(`MAX_AUTO_PREDICTOR_RTOL`, `AUTO_PREDICTOR_APOAPSIS_M` / S), S
    /// the target orbit's apoapsis sensitivity to the exit speed,
    /// ∂r_a/∂ln v = 4·a·r_a/r at the interface radius r (vis-viva with
    /// r_a = 2a − r for an exit near periapsis; docs/model.md §13): a
    /// relative speed error of rtol moves the apoapsis by at most 1 km, the
    /// accuracy asked of a nominal pass. S is 1.6e7 m for Mars 2007's
    /// 400 km target (1e-6, the cap: its misses at 1e-6 and at 1e-7 differ
    /// by less than 20 m over 1000 dispersed passes) and 1.05e10 m for
    /// Neptune's 330 000 km one (9.5e-8, where 1e-6 missed by 70 800 km).
    /// `radius_m`: the planet's; `interface_altitude_m`: the mission's.
    pub fn predictor_rtol(&self, radius_m: f64, interface_altitude_m: f64) -> f64 {
        if let Some(rtol) = self.rtol {
            return rtol;
        }
        self.apoapsis_sensitivity_m(radius_m, interface_altitude_m).map_or(MAX_AUTO_PREDICTOR_RTOL, |s| MAX_AUTO_PREDICTOR_RTOL.min(AUTO_PREDICTOR_APOAPSIS_M / s))
    }

    /// The predictor's relative tolerance on the exit leg (climbing, the
    /// load below a quarter of its peak: docs/model.md §13), where an
    /// integration error is corrected by no later cycle and stays in the
    /// final miss: [`GuidedSpec::predictor_rtol`], and at most
    /// `EXIT_LEG_APOAPSIS_M` / S (100 m of apoapsis). Mars 2007's 400 km
    /// target: 1e-6 (6e-6 from S, above the predictor's); Neptune at
    /// Triton's distance: 9.5e-9 (its pass missed by 4.3 km with the exit
    /// leg at 1e-7 and by 0.13 km at 1e-8).
    pub fn exit_leg_rtol(&self, radius_m: f64, interface_altitude_m: f64) -> f64 {
        let rtol = self.predictor_rtol(radius_m, interface_altitude_m);
        self.apoapsis_sensitivity_m(radius_m, interface_altitude_m).map_or(rtol, |s| rtol.min(EXIT_LEG_APOAPSIS_M / s))
    }

    /// S = ∂r_a/∂ln v of the target orbit at the interface (m): 4·a·r_a/r
    /// (see [`GuidedSpec::predictor_rtol`]); None unless finite and
    /// positive (a target below the planet's centre, built by hand).
    fn apoapsis_sensitivity_m(&self, radius_m: f64, interface_altitude_m: f64) -> Option<f64> {
        let r = radius_m + interface_altitude_m;
        let ra = radius_m + self.target_apoapsis_altitude_m;
        let a = 0.5 * (ra + r);
        Some(4.0 * a * ra / r).filter(|s| s.is_finite() && *s > 0.0)
    }
}

/// Defaults of the closed-loop keys (docs/mission-format.md).
pub const DEFAULT_GUIDANCE_PERIOD_S: f64 = 1.0;
pub const DEFAULT_ATTITUDE_STEP_S: f64 = 0.2;
/// The loosest predictor tolerance the default takes
/// ([`GuidedSpec::predictor_rtol`]).
pub const MAX_AUTO_PREDICTOR_RTOL: f64 = 1e-6;
/// The apoapsis change (m) a relative error of the default predictor
/// tolerance in the exit speed may make ([`GuidedSpec::predictor_rtol`]).
pub const AUTO_PREDICTOR_APOAPSIS_M: f64 = 1e3;
/// The apoapsis change (m) a relative error of the exit leg's predictor
/// tolerance in the exit speed may make ([`GuidedSpec::exit_leg_rtol`]).
pub const EXIT_LEG_APOAPSIS_M: f64 = 100.0;
pub const DEFAULT_BANK_MIN_DEG: f64 = 10.0;
pub const DEFAULT_BANK_MAX_DEG: f64 = 170.0;
pub const DEFAULT_BANK_RATE_LIMIT_DEG_S: f64 = 20.0;
pub const DEFAULT_BANK_ACCELERATION_LIMIT_DEG_S2: f64 = 5.0;
pub const DEFAULT_DEADBAND_HIGH_SPEED_DEG: f64 = 1.0;
pub const DEFAULT_DEADBAND_LOW_SPEED_DEG: f64 = 0.2;
pub const DEFAULT_MIN_REVERSAL_INTERVAL_S: f64 = 10.0;
pub const DEFAULT_MAX_REVERSALS: u32 = 5;
pub const DEFAULT_DENSITY_FILTER_GAIN: f64 = 0.2;
pub const DEFAULT_BANK_INITIAL_DEG: f64 = 15.0;
pub const DEFAULT_BANK_EXIT_DEG: f64 = 150.0;

/// The closed-loop keys of `[guidance]` (serde mirror).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OnboardFile {
    pub atmosphere: Option<OnboardAtmosphereFile>,
}

/// `[atmosphere]`'s forms plus `density_scale`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OnboardAtmosphereFile {
    pub exponential: Option<super::file::ExponentialFile>,
    pub table: Option<super::file::TableSource>,
    pub interpolation: Option<String>,
    pub density_scale: Option<f64>,
}

pub(crate) const ONBOARD: &[Key] = &[Key { name: "atmosphere", kind: Kind::Table(ATMOSPHERE) }];

/// The closed-loop keys in `[guidance]` (see `GuidanceFile`).
pub(crate) const GUIDED_KEYS: [Key; 24] = [
    Key { name: "law", kind: Kind::Text },
    Key { name: "target_apoapsis_altitude_m", kind: Kind::Number },
    Key { name: "target_periapsis_altitude_m", kind: Kind::Number },
    Key { name: "period_s", kind: Kind::Number },
    Key { name: "attitude_step_s", kind: Kind::Number },
    Key { name: "bank_min_deg", kind: Kind::Number },
    Key { name: "bank_max_deg", kind: Kind::Number },
    Key { name: "rtol", kind: Kind::Number },
    Key { name: "bank_rate_limit_deg_s", kind: Kind::Number },
    Key { name: "bank_acceleration_limit_deg_s2", kind: Kind::Number },
    Key { name: "reverse_through_lift_down", kind: Kind::Boolean },
    Key { name: "target_inclination_deg", kind: Kind::Number },
    Key { name: "deadband_high_speed_deg", kind: Kind::Number },
    Key { name: "deadband_low_speed_deg", kind: Kind::Number },
    Key { name: "deadband_high_speed_m_s", kind: Kind::Number },
    Key { name: "deadband_low_speed_m_s", kind: Kind::Number },
    Key { name: "min_reversal_interval_s", kind: Kind::Number },
    Key { name: "max_reversals", kind: Kind::Integer },
    Key { name: "density_estimator", kind: Kind::Boolean },
    Key { name: "density_filter_gain", kind: Kind::Number },
    Key { name: "density_estimate", kind: Kind::Text },
    Key { name: "lateral", kind: Kind::Text },
    Key { name: "bank_initial_deg", kind: Kind::Number },
    Key { name: "bank_exit_deg", kind: Kind::Number },
];

/// The closed-loop fields of `GuidanceFile`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GuidedFile {
    pub law: Option<String>,
    pub target_apoapsis_altitude_m: Option<f64>,
    pub target_periapsis_altitude_m: Option<f64>,
    pub period_s: Option<f64>,
    pub attitude_step_s: Option<f64>,
    pub bank_min_deg: Option<f64>,
    pub bank_max_deg: Option<f64>,
    pub rtol: Option<f64>,
    pub bank_rate_limit_deg_s: Option<f64>,
    pub bank_acceleration_limit_deg_s2: Option<f64>,
    pub reverse_through_lift_down: Option<bool>,
    pub target_inclination_deg: Option<f64>,
    pub deadband_high_speed_deg: Option<f64>,
    pub deadband_low_speed_deg: Option<f64>,
    pub deadband_high_speed_m_s: Option<f64>,
    pub deadband_low_speed_m_s: Option<f64>,
    pub min_reversal_interval_s: Option<f64>,
    pub max_reversals: Option<i64>,
    pub density_estimator: Option<bool>,
    pub density_filter_gain: Option<f64>,
    pub density_estimate: Option<String>,
    pub lateral: Option<String>,
    pub bank_initial_deg: Option<f64>,
    pub bank_exit_deg: Option<f64>,
    pub onboard: Option<OnboardFile>,
}

impl GuidedFile {
    /// The closed-loop keys given (for the "law is required" message).
    fn given(&self) -> Vec<&'static str> {
        let f = self;
        let mut v = Vec::new();
        let mut add = |name: &'static str, given: bool| {
            if given {
                v.push(name);
            }
        };
        add("target_apoapsis_altitude_m", f.target_apoapsis_altitude_m.is_some());
        add("period_s", f.period_s.is_some());
        add("bank_min_deg", f.bank_min_deg.is_some());
        add("bank_max_deg", f.bank_max_deg.is_some());
        add("target_inclination_deg", f.target_inclination_deg.is_some());
        add("density_estimator", f.density_estimator.is_some());
        add("density_estimate", f.density_estimate.is_some());
        add("lateral", f.lateral.is_some());
        add("onboard", f.onboard.is_some());
        v
    }
}

/// Builds an atmosphere from `[atmosphere]`'s keys, reporting under a field prefix.
pub(crate) type LoadAtmosphere<'a> = dyn FnMut(&mut Problems, AtmosphereFile, &Path, &str) -> (Exponential, Option<Table>) + 'a;

/// Moves the closed-loop keys (and `onboard`) out of the raw `[guidance]`
/// table, already checked against the schema, into a [`GuidedFile`] (None
/// when there are none), so that the open-loop `GuidanceFile` keeps its
/// `deny_unknown_fields`.
pub(crate) fn split_off(root: &mut toml::Table, p: &mut Problems) -> Option<GuidedFile> {
    let guidance = root.get_mut("guidance")?.as_table_mut()?;
    let mut moved = toml::Table::new();
    for name in GUIDED_KEYS.iter().map(|k| k.name).chain(["onboard"]) {
        if let Some(v) = guidance.remove(name) {
            moved.insert(name.to_string(), v);
        }
    }
    if moved.is_empty() {
        return None;
    }
    match toml::Value::Table(moved).try_into() {
        Ok(f) => Some(f),
        Err(e) => {
            p.push("guidance", "", format!("internal error, please report: {e}"));
            None
        }
    }
}

/// Builds the closed-loop spec (None without `law`), reporting every problem.
/// `open_loop` lists the open-loop keys given (bank_deg, schedule), which a
/// law replaces. `load_table` loads a table source as `[atmosphere]` does,
/// reporting under `field`.
pub(crate) fn build_guided(
    p: &mut Problems,
    f: GuidedFile,
    open_loop: &[&str],
    base_dir: &Path,
    load_atmosphere: &mut LoadAtmosphere<'_>,
) -> Option<GuidedSpec> {
    let Some(name) = f.law.as_deref() else {
        let given = f.given();
        if !given.is_empty() {
            p.push(
                "guidance.law",
                "(missing)",
                format!("required with the closed-loop keys given ({}): one of {}", given.join(", "), LAW_NAMES.join(", ")),
            );
        }
        return None;
    };
    let law = match name {
        "npc" => GuidanceLaw::Npc,
        "fnpag" => GuidanceLaw::Fnpag,
        "drag_modulation" => GuidanceLaw::DragModulation,
        _ => {
            let hint = super::suggest::did_you_mean(name, LAW_NAMES);
            p.push("guidance.law", format!("{name:?}"), format!("unknown guidance law; {hint}one of {}", LAW_NAMES.join(", ")));
            GuidanceLaw::Npc
        }
    };
    if !open_loop.is_empty() {
        p.push(
            "guidance.law",
            format!("{name:?}"),
            format!("a closed-loop law sets the bank itself: remove the open-loop key(s) {}", open_loop.join(", ")),
        );
    }
    let target = f.target_apoapsis_altitude_m.unwrap_or_else(|| {
        p.required("guidance.target_apoapsis_altitude_m", "the apoapsis altitude the law targets, m, > 0");
        f64::NAN
    });
    let onboard = f.onboard.and_then(|o| o.atmosphere).map(|a| {
        let file = AtmosphereFile { exponential: a.exponential, table: a.table, interpolation: a.interpolation, density_scale: None };
        let (exponential, table) = load_atmosphere(p, file, base_dir, "guidance.onboard.atmosphere");
        OnboardAtmosphere { exponential, table, density_scale: a.density_scale.unwrap_or(1.0) }
    });
    let density_estimate = match f.density_estimate.as_deref() {
        Some("scalar") => DensityEstimate::Scalar,
        None | Some("altitude") => DensityEstimate::Altitude,
        Some(other) => {
            let hint = super::suggest::did_you_mean(other, DENSITY_ESTIMATE_NAMES);
            p.push(
                "guidance.density_estimate",
                format!("{other:?}"),
                format!("unknown density estimate; {hint}one of {} (a single ratio, or a ratio against altitude)", DENSITY_ESTIMATE_NAMES.join(", ")),
            );
            DensityEstimate::default()
        }
    };
    let lateral = match f.lateral.as_deref() {
        None => LateralLogic::default(),
        Some("deadband") => LateralLogic::Deadband,
        Some("planned") => LateralLogic::Planned,
        Some(other) => {
            let hint = super::suggest::did_you_mean(other, LATERAL_NAMES);
            p.push(
                "guidance.lateral",
                format!("{other:?}"),
                format!("unknown lateral logic; {hint}one of {} (the speed deadband with the predictive test, or reversals planned from the predicted exit plane)", LATERAL_NAMES.join(", ")),
            );
            LateralLogic::default()
        }
    };
    let max_reversals = match f.max_reversals {
        None => DEFAULT_MAX_REVERSALS,
        Some(n) if (0..=1000).contains(&n) => n as u32,
        Some(n) => {
            p.push("guidance.max_reversals", n.to_string(), "must be an integer from 0 to 1000");
            DEFAULT_MAX_REVERSALS
        }
    };
    Some(GuidedSpec {
        law,
        target_apoapsis_altitude_m: target,
        target_periapsis_altitude_m: f.target_periapsis_altitude_m,
        period_s: f.period_s.unwrap_or(DEFAULT_GUIDANCE_PERIOD_S),
        attitude_step_s: f.attitude_step_s.unwrap_or(DEFAULT_ATTITUDE_STEP_S),
        bank_min_deg: f.bank_min_deg.unwrap_or(DEFAULT_BANK_MIN_DEG),
        bank_max_deg: f.bank_max_deg.unwrap_or(DEFAULT_BANK_MAX_DEG),
        rtol: f.rtol,
        bank_rate_limit_deg_s: f.bank_rate_limit_deg_s.unwrap_or(DEFAULT_BANK_RATE_LIMIT_DEG_S),
        bank_acceleration_limit_deg_s2: f.bank_acceleration_limit_deg_s2.unwrap_or(DEFAULT_BANK_ACCELERATION_LIMIT_DEG_S2),
        reverse_through_lift_down: f.reverse_through_lift_down.unwrap_or(false),
        target_inclination_deg: f.target_inclination_deg,
        deadband_high_speed_deg: f.deadband_high_speed_deg.unwrap_or(DEFAULT_DEADBAND_HIGH_SPEED_DEG),
        deadband_low_speed_deg: f.deadband_low_speed_deg.unwrap_or(DEFAULT_DEADBAND_LOW_SPEED_DEG),
        deadband_high_speed_m_s: f.deadband_high_speed_m_s,
        deadband_low_speed_m_s: f.deadband_low_speed_m_s,
        min_reversal_interval_s: f.min_reversal_interval_s.unwrap_or(DEFAULT_MIN_REVERSAL_INTERVAL_S),
        max_reversals,
        density_estimator: f.density_estimator.unwrap_or(true),
        density_filter_gain: f.density_filter_gain.unwrap_or(DEFAULT_DENSITY_FILTER_GAIN),
        density_estimate,
        lateral,
        bank_initial_deg: f.bank_initial_deg.unwrap_or(DEFAULT_BANK_INITIAL_DEG),
        bank_exit_deg: f.bank_exit_deg.unwrap_or(DEFAULT_BANK_EXIT_DEG),
        onboard,
    })
}

/// Reports `v` at `field` unless `lo ≤ v ≤ hi` (finite), with `what`.
fn range(p: &mut Problems, field: &str, v: f64, lo: f64, hi: f64, what: &str) {
    if !(v.is_finite() && v >= lo && v <= hi) {
        p.push(field, fmt_num(v), format!("must be {what}"));
    }
}

/// The range checks of a closed-loop spec (also run by `Mission::validate`).
pub(crate) fn check_guided(p: &mut Problems, g: &GuidedSpec, interface_altitude_m: f64) {
    let f = |k: &str| format!("guidance.{k}");
    range(p, &f("target_apoapsis_altitude_m"), g.target_apoapsis_altitude_m, 0.0, f64::MAX, "a finite altitude ≥ 0 m");
    if g.target_apoapsis_altitude_m.is_finite() && g.target_apoapsis_altitude_m <= interface_altitude_m {
        p.push(
            &f("target_apoapsis_altitude_m"),
            fmt_num(g.target_apoapsis_altitude_m),
            format!("must be above the interface altitude ({} m): the orbit's apoapsis is outside the atmosphere", fmt_num(interface_altitude_m)),
        );
    }
    if let Some(h) = g.target_periapsis_altitude_m {
        range(p, &f("target_periapsis_altitude_m"), h, 0.0, f64::MAX, "a finite altitude ≥ 0 m");
        if h.is_finite() && g.target_apoapsis_altitude_m.is_finite() && h > g.target_apoapsis_altitude_m {
            p.push(&f("target_periapsis_altitude_m"), fmt_num(h), "must not exceed target_apoapsis_altitude_m");
        }
    }
    range(p, &f("period_s"), g.period_s, 1e-3, 1e3, "a period from 0.001 to 1000 s");
    range(p, &f("attitude_step_s"), g.attitude_step_s, 1e-3, 1e3, "a step from 0.001 to 1000 s");
    if g.period_s.is_finite() && g.attitude_step_s.is_finite() && g.attitude_step_s > 0.0 {
        let n = g.period_s / g.attitude_step_s;
        if g.attitude_step_s > g.period_s || (n - n.round()).abs() > 1e-9 * n {
            p.push(
                &f("attitude_step_s"),
                fmt_num(g.attitude_step_s),
                format!("must divide period_s ({} s) a whole number of times", fmt_num(g.period_s)),
            );
        }
    }
    range(p, &f("bank_min_deg"), g.bank_min_deg, 0.0, 180.0, "a bank magnitude from 0 to 180 deg");
    range(p, &f("bank_max_deg"), g.bank_max_deg, 0.0, 180.0, "a bank magnitude from 0 to 180 deg");
    if g.bank_min_deg.is_finite() && g.bank_max_deg.is_finite() && g.bank_min_deg >= g.bank_max_deg {
        p.push(&f("bank_max_deg"), fmt_num(g.bank_max_deg), format!("must be above bank_min_deg ({} deg)", fmt_num(g.bank_min_deg)));
    }
    if let Some(rtol) = g.rtol {
        range(p, &f("rtol"), rtol, super::RTOL_RANGE.0, super::RTOL_RANGE.1, "a relative tolerance from 1e-14 to 1e-2");
    }
    range(p, &f("bank_rate_limit_deg_s"), g.bank_rate_limit_deg_s, 1e-3, 1e4, "a rate from 0.001 to 10000 deg/s");
    range(p, &f("bank_acceleration_limit_deg_s2"), g.bank_acceleration_limit_deg_s2, 1e-3, 1e5, "an acceleration from 0.001 to 100000 deg/s²");
    if let Some(i) = g.target_inclination_deg {
        range(p, &f("target_inclination_deg"), i, 0.0, 180.0, "an inclination from 0 to 180 deg");
    }
    range(p, &f("deadband_high_speed_deg"), g.deadband_high_speed_deg, 0.0, 90.0, "a deadband from 0 to 90 deg");
    range(p, &f("deadband_low_speed_deg"), g.deadband_low_speed_deg, 0.0, 90.0, "a deadband from 0 to 90 deg");
    for (k, v) in [("deadband_high_speed_m_s", g.deadband_high_speed_m_s), ("deadband_low_speed_m_s", g.deadband_low_speed_m_s)] {
        if let Some(v) = v {
            range(p, &f(k), v, 0.0, f64::MAX, "a speed ≥ 0 m/s");
        }
    }
    if let (Some(hi), Some(lo)) = (g.deadband_high_speed_m_s, g.deadband_low_speed_m_s) {
        if hi <= lo {
            p.push(&f("deadband_high_speed_m_s"), fmt_num(hi), format!("must be above deadband_low_speed_m_s ({} m/s)", fmt_num(lo)));
        }
    }
    range(p, &f("min_reversal_interval_s"), g.min_reversal_interval_s, 0.0, 1e6, "a time from 0 to 1e6 s");
    if !(g.density_filter_gain > 0.0 && g.density_filter_gain <= 1.0) {
        p.push(&f("density_filter_gain"), fmt_num(g.density_filter_gain), "must be in (0, 1] (the weight of each new measurement)");
    }
    range(p, &f("bank_initial_deg"), g.bank_initial_deg, 0.0, 180.0, "a bank magnitude from 0 to 180 deg");
    range(p, &f("bank_exit_deg"), g.bank_exit_deg, 0.0, 180.0, "a bank magnitude from 0 to 180 deg");
    // FNPAG: phase 1 plans the switch with σ_d flown after it, and phase 2
    // corrects from σ_d within [bank_min_deg, bank_max_deg]. At σ_d ≥ σ_max
    // phase 2 has no lift down left beyond the plan, and any shortfall of
    // drag after the switch (a reversal, the switch rounded to a cycle)
    // saturates it: Mars 2007 at σ_d = σ_max missed by +183 to +691 km in
    // 3 of 12 passes (2 of 3 beyond it), at σ_max − 5° hit within 12 m in
    // all 6 (docs/model.md §13.2).
    if g.law == GuidanceLaw::Fnpag && g.bank_exit_deg.is_finite() && g.bank_max_deg.is_finite() && g.bank_exit_deg >= g.bank_max_deg {
        p.push(
            &f("bank_exit_deg"),
            fmt_num(g.bank_exit_deg),
            format!(
                "must be below bank_max_deg ({} deg): FNPAG's phase 2 corrects from σ_d with |σ| ≤ bank_max_deg, and needs room beyond σ_d (a few degrees at least)",
                fmt_num(g.bank_max_deg)
            ),
        );
    }
    if let Some(o) = &g.onboard {
        range(p, "guidance.onboard.atmosphere.density_scale", o.density_scale, 1e-3, 1e3, "a density multiplier from 0.001 to 1000");
    }
}

/// The second configuration of `[vehicle.after_jettison]` (None when the
/// table is absent): each key not written keeps the first configuration's
/// value (its C_D and C_L at α = 0 and the highest Mach number for a drag
/// polar or a table). The range checks are [`check_jettison`]'s.
pub(crate) fn after_jettison(v: &crate::vehicle::Vehicle, f: Option<super::file::AfterJettisonFile>) -> Option<crate::vehicle::AfterJettison> {
    let f = f?;
    let (cl, cd) = v.aerodynamics.coefficients(0.0, None);
    Some(crate::vehicle::AfterJettison {
        mass_kg: f.mass_kg.unwrap_or(v.mass_kg),
        area_m2: f.area_m2.unwrap_or(v.area_m2),
        cd: f.cd.unwrap_or(cd),
        cl: f.cl.unwrap_or(cl),
    })
}

/// Relative change of the ballistic coefficient below which a jettison is
/// reported as changing nothing: the two predictions of the law (jettison
/// now, never) would then be the same pass.
const MIN_BALLISTIC_CHANGE: f64 = 1e-3;

/// The checks of `[vehicle.after_jettison]` and its pairing with
/// `law = "drag_modulation"` (also run by `Mission::validate`).
pub(crate) fn check_jettison(p: &mut Problems, v: &crate::vehicle::Vehicle, guided: Option<&GuidedSpec>) {
    let drag_modulation = guided.is_some_and(|g| g.law == GuidanceLaw::DragModulation);
    let Some(a) = v.after_jettison else {
        if drag_modulation {
            p.required("vehicle.after_jettison", "law = \"drag_modulation\" needs the second configuration: a [vehicle.after_jettison] table with any of mass_kg, area_m2, cd, cl (the others keep [vehicle]'s values)");
        }
        return;
    };
    if !drag_modulation {
        p.push("vehicle.after_jettison", "(given)", "is flown only by [guidance] law = \"drag_modulation\": set that law or remove the table");
    }
    let f = |k: &str| format!("vehicle.after_jettison.{k}");
    p.positive(&f("mass_kg"), a.mass_kg, "kg");
    if a.mass_kg.is_finite() && v.mass_kg.is_finite() && a.mass_kg > v.mass_kg {
        p.push(&f("mass_kg"), fmt_num(a.mass_kg), format!("must be at most vehicle.mass_kg = {} kg (a jettison only removes mass)", fmt_num(v.mass_kg)));
    }
    if let Some(dry) = v.dry_mass_kg {
        if a.mass_kg.is_finite() && dry > a.mass_kg {
            p.push(&f("mass_kg"), fmt_num(a.mass_kg), format!("must be at least vehicle.dry_mass_kg = {} kg", fmt_num(dry)));
        }
    }
    p.positive(&f("area_m2"), a.area_m2, "m²");
    p.positive(&f("cd"), a.cd, "(dimensionless)");
    if !a.cl.is_finite() {
        p.push(&f("cl"), fmt_num(a.cl), "must be a finite number (dimensionless)");
    }
    let beta1 = v.ballistic_coefficient_kg_m2();
    let beta2 = a.mass_kg / (a.cd * a.area_m2);
    if beta1.is_finite() && beta2.is_finite() && beta1 > 0.0 && (beta2 / beta1 - 1.0).abs() < MIN_BALLISTIC_CHANGE {
        p.push(
            "vehicle.after_jettison",
            format!("β₂ = {} kg/m²", fmt_num(beta2)),
            format!("must differ from the first configuration's ballistic coefficient β₁ = m/(C_D A) = {} kg/m² by at least 0.1 %: change mass_kg, area_m2 or cd", fmt_num(beta1)),
        );
    }
}

/// `[atmosphere] density_scale`: the flown density multiplier.
pub(crate) fn check_density_scale(p: &mut Problems, scale: f64) {
    range(p, "atmosphere.density_scale", scale, 1e-3, 1e3, "a density multiplier from 0.001 to 1000 (it multiplies the flown density only)");
}
