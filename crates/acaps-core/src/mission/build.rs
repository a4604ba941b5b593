//! From the parsed `MissionFile` to a [`Mission`]: presets and defaults,
//! required keys, mutually exclusive keys, names (preset, table), table
//! loading; `[guidance]` and `[simulation]` are in `settings.rs`. Range checks are not here: they run on the
//! built mission (`validate.rs`), the same as in [`Mission::validate`].
//! Missing values become NaN placeholders; their "required" problem is
//! reported first and hides the range check's.

use std::path::Path;

use crate::aero::{builtin_aero_table, AeroTable, BUILTIN_AERO_TABLES};
use crate::atmosphere::{
    builtin_table, AltitudeUnit, AtmosphereError, Column, ColumnSpec, Exponential, GramDensity, Interpolation, ProfileFamily,
    Table, BUILTIN_TABLES,
};
use crate::files::{FileError, TablePolicy};
use crate::planet::{self, Planet, PRESET_NAMES};
use crate::heating::{Radiative, RADIATIVE_NAMES};
use crate::vehicle::{Aerodynamics, Heating, Vehicle};

use super::file::{AtmosphereFile, EntryFile, MissionFile, PlanetFile, TableSource, TableSpecFile, VehicleFile};
use super::settings::{build_guidance, build_simulation};
use super::suggest;
use super::validate::{fmt_num, Problems};
use crate::math::wrap_360_deg;
use super::{EntryState, Mission};

/// `value`, or report `field` as required and return a NaN placeholder.
pub(crate) fn need(p: &mut Problems, value: Option<f64>, field: &str, what: &str) -> f64 {
    value.unwrap_or_else(|| {
        p.required(field, what);
        f64::NAN
    })
}

pub(crate) fn build(file: MissionFile, base_dir: &Path, policy: &TablePolicy, p: &mut Problems) -> Mission {
    let name = file.name.unwrap_or_else(|| {
        p.required(
            "name",
            "a name for the mission, e.g. name = \"Mars 2007 aerocapture\"",
        );
        String::new()
    });
    let (mut planet, has_preset) = build_planet(p, file.planet);
    let heating = build_heating(p, file.heating, has_preset.then_some((planet.heating, planet.name.as_str())));
    let atmosphere = file.atmosphere.unwrap_or_default();
    let density_scale = atmosphere.density_scale.unwrap_or(1.0);
    let exponential = build_exponential(
        p,
        &atmosphere,
        has_preset.then_some(planet.exponential_atmosphere),
    );
    let table_source = atmosphere.table.or_else(|| {
        (has_preset && !planet.default_table.is_empty())
            .then(|| TableSource::Name(planet.default_table.to_string()))
    });
    let table = build_table(p, table_source, atmosphere.interpolation.as_deref(), base_dir, policy);
    let vehicle = build_vehicle(p, file.vehicle, base_dir, policy);
    let entry_given = file.entry.is_some();
    let approach = super::approach::build_approach(p, file.approach, entry_given);
    let entry = if approach.is_some() || p.has("approach") { nan_entry() } else { build_entry(p, file.entry) };
    let open_loop: Vec<&str> = match &file.guidance {
        Some(g) => [("bank_deg", g.bank_deg.is_some()), ("schedule", g.schedule.is_some())]
            .iter()
            .filter(|(_, given)| *given)
            .map(|(k, _)| *k)
            .collect(),
        None => Vec::new(),
    };
    let guidance = build_guidance(p, file.guidance);
    let guided = file.guided.and_then(|g| {
        let mut load = |p: &mut Problems, a: AtmosphereFile, dir: &Path, field: &str| {
            onboard_atmosphere(p, a, dir, field, exponential, policy)
        };
        super::guided::build_guided(p, g, &open_loop, base_dir, &mut load)
    });
    let simulation = build_simulation(
        p,
        file.simulation,
        has_preset.then_some(planet.interface_altitude_m),
    );
    planet.heating = heating;
    planet.exponential_atmosphere = exponential;
    if simulation.interface_altitude_m.is_finite() {
        planet.interface_altitude_m = simulation.interface_altitude_m;
    }
    let mut mission = Mission {
        name,
        planet,
        exponential,
        table,
        vehicle,
        heating,
        entry,
        approach,
        guidance,
        guided,
        density_scale,
        simulation,
        parachute: super::descent::build_parachute(p, file.parachute),
        source: None,
    };
    if let Some(e) = super::approach::derive_entry(p, &mission) {
        mission.entry = e;
    }
    mission
}

/// The entry placeholder of an `[approach]` mission before its derivation.
fn nan_entry() -> EntryState {
    EntryState { altitude_m: f64::NAN, latitude_deg: f64::NAN, longitude_deg: f64::NAN, speed_m_s: f64::NAN, flight_path_angle_deg: f64::NAN, heading_deg: f64::NAN }
}

/// The onboard atmosphere of `[guidance.onboard]`, problems reported under
/// `field`: its exponential keys default to the mission's (`exponential`),
/// its table is the one given (None if only an exponential is given: the
/// predictor then flies the exponential model).
fn onboard_atmosphere(
    p: &mut Problems,
    a: AtmosphereFile,
    base_dir: &Path,
    field: &str,
    exponential: Exponential,
    policy: &TablePolicy,
) -> (Exponential, Option<Table>) {
    let mut q = Problems::default();
    let e = build_exponential(&mut q, &a, Some(exponential));
    let t = build_table(&mut q, a.table, a.interpolation.as_deref(), base_dir, policy);
    for problem in q.into_vec() {
        let name = problem.field.strip_prefix("atmosphere").map_or(problem.field.clone(), |rest| format!("{field}{rest}"));
        p.push(&name, problem.value, problem.message);
    }
    (e, t)
}

fn build_planet(p: &mut Problems, file: Option<PlanetFile>) -> (Planet, bool) {
    let Some(f) = file else {
        p.required(
            "planet",
            &format!(
                "a [planet] table with `preset` (one of: {}) or radius_m and mu_m3_s2",
                suggest::list(PRESET_NAMES)
            ),
        );
        return (stand_in_planet(), true);
    };
    let preset = f.preset.as_deref().map(|name| {
        planet::preset(&name.to_ascii_lowercase()).unwrap_or_else(|| {
            let hint = suggest::did_you_mean(name, PRESET_NAMES);
            p.push(
                "planet.preset",
                format!("{name:?}"),
                format!(
                    "unknown planet preset; {hint}known presets: {}",
                    suggest::list(PRESET_NAMES)
                ),
            );
            stand_in_planet()
        })
    });
    let has_preset = preset.is_some();
    let mut planet = match preset {
        Some(pl) => pl,
        None => {
            let radius = need(
                p,
                f.radius_m,
                "planet.radius_m",
                "planet radius, m, > 0 (or a `preset`)",
            );
            let mu = need(
                p,
                f.mu_m3_s2,
                "planet.mu_m3_s2",
                "gravitational parameter, m³/s², > 0 (or a `preset`)",
            );
            custom_planet(radius, mu)
        }
    };
    if let Some(v) = f.radius_m {
        planet.radius_m = v;
    }
    if let Some(v) = f.mu_m3_s2 {
        planet.mu_m3_s2 = v;
    }
    if let Some(v) = f.rotation_rad_s {
        planet.rotation_rad_s = v;
    }
    if let Some(v) = f.j2 {
        planet.j2 = v;
    }
    if let Some(v) = f.j3 {
        planet.j3 = v;
    }
    (planet, has_preset)
}

/// A planet standing in for one that is missing or unknown (already
/// reported), so that the rest of the file is still checked without a
/// cascade of "required without a preset" problems.
fn stand_in_planet() -> Planet {
    planet::preset("mars").unwrap_or_else(|| custom_planet(1.0, 1.0))
}

fn custom_planet(radius_m: f64, mu_m3_s2: f64) -> Planet {
    Planet {
        name: "custom".into(),
        radius_m,
        mu_m3_s2,
        rotation_rad_s: 0.0,
        j2: 0.0,
        j3: 0.0,
        heating: Heating {
            coefficient: f64::NAN,
            density_exponent: f64::NAN,
            velocity_exponent: f64::NAN,
            radiative: crate::heating::Radiative::None,
        },
        exponential_atmosphere: Exponential {
            density_kg_m3: f64::NAN,
            reference_altitude_m: 0.0,
            scale_height_m: f64::NAN,
        },
        default_table: "",
        interface_altitude_m: f64::NAN,
        gas: None,
        // A planet of the user's: altitude 0 is a surface unless it says otherwise.
        solid_surface: true,
    }
}

fn build_heating(
    p: &mut Problems,
    file: Option<super::file::HeatingFile>,
    preset: Option<(Heating, &str)>,
) -> Heating {
    let f = file.unwrap_or_default();
    let radiative = build_radiative(p, f.radiative.as_deref(), preset);
    match preset {
        Some((h, _)) => Heating {
            coefficient: f.coefficient.unwrap_or(h.coefficient),
            density_exponent: f.density_exponent.unwrap_or(h.density_exponent),
            velocity_exponent: f.velocity_exponent.unwrap_or(h.velocity_exponent),
            radiative,
        },
        None => {
            let why = "without a planet preset";
            Heating {
                coefficient: need(
                    p,
                    f.coefficient,
                    "heating.coefficient",
                    &format!("heating coefficient C (SI, q̇ in W/m²), > 0, {why}"),
                ),
                density_exponent: need(
                    p,
                    f.density_exponent,
                    "heating.density_exponent",
                    &format!("density exponent N, {why}"),
                ),
                velocity_exponent: need(
                    p,
                    f.velocity_exponent,
                    "heating.velocity_exponent",
                    &format!("velocity exponent M, {why}"),
                ),
                radiative,
            }
        }
    }
}

/// `[heating] radiative` (docs/mission-format.md): a correlation fitted for
/// the preset's atmosphere, or "none"; default the preset's (none without
/// a preset).
fn build_radiative(p: &mut Problems, name: Option<&str>, preset: Option<(Heating, &str)>) -> Radiative {
    let planet = preset.map(|(_, name)| name);
    let Some(name) = name else {
        return preset.map_or(Radiative::None, |(h, _)| h.radiative);
    };
    let Some(r) = Radiative::from_name(name, planet) else {
        let allowed = RADIATIVE_NAMES.join(", ");
        let note = if name == "tauber-sutton" {
            "\"tauber-sutton\" picks the Earth or Mars relation of the planet preset, which is neither here: give \"tauber-sutton-earth\" or \"tauber-sutton-mars\" explicitly".to_string()
        } else {
            format!("unknown radiative correlation; {}", suggest::hint(name, RADIATIVE_NAMES))
        };
        p.push("heating.radiative", format!("{name:?}"), format!("{note} (allowed: {allowed})"));
        return Radiative::None;
    };
    if let Some(planet) = planet {
        if !r.is_none() && !r.planets().contains(&planet) {
            p.push(
                "heating.radiative",
                format!("{name:?}"),
                format!(
                    "{} is fitted for the atmosphere of {}, not {planet}'s: give the correlation for {planet} ({:?}) or \"none\"",
                    r.name(),
                    r.planets().join(" and "),
                    Radiative::default_for(planet).name()
                ),
            );
            return Radiative::None;
        }
    }
    r
}

fn build_exponential(
    p: &mut Problems,
    a: &AtmosphereFile,
    preset: Option<Exponential>,
) -> Exponential {
    let f = a.exponential.as_ref();
    let get = |pick: fn(&super::file::ExponentialFile) -> Option<f64>| f.and_then(pick);
    match preset {
        Some(e) => Exponential {
            density_kg_m3: get(|e| e.density_kg_m3).unwrap_or(e.density_kg_m3),
            reference_altitude_m: get(|e| e.reference_altitude_m).unwrap_or(e.reference_altitude_m),
            scale_height_m: get(|e| e.scale_height_m).unwrap_or(e.scale_height_m),
        },
        None => Exponential {
            density_kg_m3: need(
                p,
                get(|e| e.density_kg_m3),
                "atmosphere.exponential.density_kg_m3",
                "reference density ρ₀, kg/m³, ≥ 0, without a planet preset",
            ),
            reference_altitude_m: get(|e| e.reference_altitude_m).unwrap_or(0.0),
            scale_height_m: need(
                p,
                get(|e| e.scale_height_m),
                "atmosphere.exponential.scale_height_m",
                "scale height H, m, > 0, without a planet preset",
            ),
        },
    }
}

/// The density table of `source` (a built-in name or a file) with the
/// interpolation `interpolation` names: `[atmosphere]`'s and
/// `[guidance.onboard] atmosphere`'s.
fn build_table(p: &mut Problems, source: Option<TableSource>, interpolation: Option<&str>, base_dir: &Path, policy: &TablePolicy) -> Option<Table> {
    let has_table = source.is_some();
    let table = match source {
        Some(TableSource::Name(t)) => load_table(p, &t, base_dir, policy),
        Some(TableSource::Spec(spec)) => load_table_spec(p, *spec, base_dir, policy),
        None => None,
    };
    let interpolation = build_interpolation(p, interpolation, has_table);
    table.map(|t| t.with_interpolation(interpolation))
}

/// `atmosphere.interpolation`: a name of [`Interpolation::NAMES`]; the
/// default (monotone cubic) when absent. A problem when given for a
/// mission without a table.
fn build_interpolation(p: &mut Problems, value: Option<&str>, has_table: bool) -> Interpolation {
    let field = "atmosphere.interpolation";
    let Some(name) = value else { return Interpolation::default() };
    if !has_table {
        p.push(field, format!("{name:?}"), "only applies to a density table: give atmosphere.table (or a planet preset that has one)");
    }
    Interpolation::parse(name).unwrap_or_else(|| {
        p.push(field, format!("{name:?}"), format!("unknown interpolation; {}", suggest::hint(name, Interpolation::NAMES)));
        Interpolation::default()
    })
}

/// A built-in table by name, else a CSV file relative to `base_dir`.
fn load_table(p: &mut Problems, value: &str, base_dir: &Path, policy: &TablePolicy) -> Option<Table> {
    let field = "atmosphere.table";
    if BUILTIN_TABLES.contains(&value) {
        let t = builtin_table(value);
        if t.is_none() {
            p.push(
                field,
                format!("{value:?}"),
                "built-in table could not be loaded (a bug: please report it)",
            );
        }
        return t;
    }
    // Confined and bounded (files.rs, docs/security.md).
    let (path, text) = match policy.read_table(base_dir, value) {
        Ok(found) => found,
        Err(FileError::NotFound { path }) => {
            let hint = suggest::did_you_mean(value, BUILTIN_TABLES);
            p.push(
                field,
                format!("{value:?}"),
                format!(
                    "not a built-in table ({hint}known: {}) and file not found: {path}",
                    suggest::list(BUILTIN_TABLES),
                ),
            );
            return None;
        }
        Err(e) => {
            p.push(field, format!("{value:?}"), format!("not a built-in table and not readable: {e}"));
            return None;
        }
    };
    match Table::from_csv_str(&path.display().to_string(), &text) {
        Ok(t) => Some(t),
        Err(e) => {
            p.push(
                field,
                format!("{value:?}"),
                format!("invalid atmosphere table: {e}"),
            );
            None
        }
    }
}

/// Formats of `table = { file = …, format = … }`.
const TABLE_FORMATS: &[&str] = &["csv", "columns", "gram-monte-carlo"];

/// A column of the file: a number ≥ 0 or a non-empty header name
/// (problem on `field` otherwise; the schema has already refused other types).
fn column_ref(p: &mut Problems, field: &str, value: Option<&toml::Value>) -> Option<Column> {
    match value? {
        toml::Value::Integer(v) => match usize::try_from(*v) {
            Ok(c) => Some(Column::Index(c)),
            Err(_) => {
                p.push(field, v.to_string(), "must be a column number ≥ 0 (columns are counted from 0) or a column name from the file's header");
                None
            }
        },
        toml::Value::String(s) if !s.trim().is_empty() => Some(Column::Name(s.clone())),
        other => {
            p.push(field, other.to_string(), "must be a column number ≥ 0 or a column name from the file's `#` header line");
            None
        }
    }
}

/// `table = { file = …, format = …, … }`: a CSV, whitespace-column or GRAM
/// Monte Carlo file, relative to `base_dir`.
fn load_table_spec(p: &mut Problems, spec: TableSpecFile, base_dir: &Path, policy: &TablePolicy) -> Option<Table> {
    let key = |k: &str| format!("atmosphere.table.{k}");
    let Some(file) = spec.file.clone() else {
        p.required(&key("file"), "the table file, a path relative to the mission file");
        return None;
    };
    let column_keys_given = spec.altitude_column.is_some()
        || spec.density_column.is_some()
        || spec.temperature_column.is_some()
        || spec.pressure_column.is_some()
        || spec.speed_of_sound_column.is_some();
    let format = spec.format.clone().unwrap_or_else(|| {
        if spec.profile.is_some() || spec.density.is_some() {
            "gram-monte-carlo".into()
        } else if column_keys_given || spec.altitude_unit.is_some() {
            "columns".into()
        } else {
            "csv".into()
        }
    });
    if !TABLE_FORMATS.contains(&format.as_str()) {
        p.push(&key("format"), format!("{format:?}"), format!("unknown table format; {}", suggest::hint(&format, TABLE_FORMATS)));
        return None;
    }
    // Keys that the chosen format does not use.
    let used: &[&str] = match format.as_str() {
        "csv" => &[],
        "columns" => &["altitude_column", "altitude_unit", "density_column", "temperature_column", "pressure_column", "speed_of_sound_column"],
        _ => &["altitude_column", "altitude_unit", "profile", "density"],
    };
    let given = [
        ("altitude_column", spec.altitude_column.is_some()),
        ("altitude_unit", spec.altitude_unit.is_some()),
        ("density_column", spec.density_column.is_some()),
        ("temperature_column", spec.temperature_column.is_some()),
        ("pressure_column", spec.pressure_column.is_some()),
        ("speed_of_sound_column", spec.speed_of_sound_column.is_some()),
        ("profile", spec.profile.is_some()),
        ("density", spec.density.is_some()),
    ];
    let mut bad = false;
    for (k, is_given) in given {
        if is_given && !used.contains(&k) {
            p.push(&key(k), "(given)", format!("not used by format = {format:?} (the CSV format names its columns in its header; column keys need format = \"columns\", profile and density format = \"gram-monte-carlo\")"));
            bad = true;
        }
    }
    let unit = match spec.altitude_unit.as_deref() {
        None => None,
        Some(u) => match AltitudeUnit::parse(u) {
            Some(unit) => Some(unit),
            None => {
                p.push(&key("altitude_unit"), format!("{u:?}"), format!("not an altitude unit; allowed: {}", suggest::list(AltitudeUnit::NAMES)));
                bad = true;
                None
            }
        },
    };
    // Confined and bounded (files.rs, docs/security.md).
    let (path, text) = match policy.read_table(base_dir, &file) {
        Ok(found) => found,
        Err(e) => {
            p.push(&key("file"), format!("{file:?}"), e.to_string());
            return None;
        }
    };
    let name = path.display().to_string();
    let result: Result<Table, AtmosphereError> = match format.as_str() {
        "csv" => Table::from_csv_str(&name, &text),
        "columns" => {
            if spec.altitude_column.is_none() {
                p.required(&key("altitude_column"), "the altitude column: its number (from 0) or its header name");
            }
            let altitude = column_ref(p, &key("altitude_column"), spec.altitude_column.as_ref());
            if spec.density_column.is_none() {
                p.required(&key("density_column"), "the density column (kg/m³): its number (from 0) or its header name");
            }
            if unit.is_none() && spec.altitude_unit.is_none() {
                p.required(&key("altitude_unit"), &format!("the unit of the altitude column: {}", suggest::list(AltitudeUnit::NAMES)));
            }
            let density = column_ref(p, &key("density_column"), spec.density_column.as_ref());
            let temperature_column = column_ref(p, &key("temperature_column"), spec.temperature_column.as_ref());
            let pressure_column = column_ref(p, &key("pressure_column"), spec.pressure_column.as_ref());
            let speed_of_sound_column = column_ref(p, &key("speed_of_sound_column"), spec.speed_of_sound_column.as_ref());
            let (Some(altitude_column), Some(density_column), Some(altitude_unit)) = (altitude, density, unit) else {
                return None;
            };
            if bad {
                return None;
            }
            let spec = ColumnSpec { altitude_column, altitude_unit, density_column, temperature_column, pressure_column, speed_of_sound_column };
            Table::from_columns_str(&name, &text, &spec)
        }
        _ => {
            let altitude_name = match &spec.altitude_column {
                None => "Var_X".to_string(),
                Some(toml::Value::String(s)) => s.clone(),
                Some(other) => {
                    p.push(&key("altitude_column"), other.to_string(), "must be a column name from the file's header (e.g. \"Var_X\") with format = \"gram-monte-carlo\"");
                    return None;
                }
            };
            let density = match spec.density.as_deref() {
                None => Some(GramDensity::Total),
                Some(d) => GramDensity::parse(d).or_else(|| {
                    p.push(&key("density"), format!("{d:?}"), format!("not a GRAM density column; allowed: {}", suggest::list(GramDensity::NAMES)));
                    None
                }),
            };
            let profile = match spec.profile {
                None => Some(0),
                Some(i) => usize::try_from(i).ok().or_else(|| {
                    p.push(&key("profile"), i.to_string(), "must be a profile number ≥ 0 (profiles are counted from 0)");
                    None
                }),
            };
            let (Some(density), Some(profile)) = (density, profile) else { return None };
            if bad {
                return None;
            }
            let unit = unit.unwrap_or(AltitudeUnit::Kilometers);
            ProfileFamily::from_gram_monte_carlo_str(&name, &text, &altitude_name, unit)
                .and_then(|family| family.profile(profile, density))
        }
    };
    match result {
        Ok(t) => Some(t),
        Err(AtmosphereError::Column { field, value, message, source_name }) => {
            p.push(&key(&field), value, format!("{message} (in {source_name})"));
            None
        }
        Err(e) => {
            p.push(&key("file"), format!("{file:?}"), format!("invalid atmosphere table: {e}"));
            None
        }
    }
}

/// `vehicle.aero_table`: a built-in name, else a file relative to `base_dir`.
fn load_aero_table(p: &mut Problems, value: &str, base_dir: &Path, policy: &TablePolicy) -> Option<AeroTable> {
    let field = "vehicle.aero_table";
    if let Some(t) = builtin_aero_table(value) {
        return Some(t);
    }
    // Confined and bounded (files.rs, docs/security.md).
    let (path, text) = match policy.read_table(base_dir, value) {
        Ok(found) => found,
        Err(FileError::NotFound { path }) => {
            p.push(
                field,
                format!("{value:?}"),
                format!("not a built-in aerodynamic table (known: {}) and file not found: {path}", suggest::list(BUILTIN_AERO_TABLES)),
            );
            return None;
        }
        Err(e) => {
            p.push(field, format!("{value:?}"), format!("not a built-in aerodynamic table and not readable: {e}"));
            return None;
        }
    };
    match AeroTable::from_csv_str(&path.display().to_string(), &text) {
        Ok(t) => Some(t),
        Err(e) => {
            p.push(field, format!("{value:?}"), format!("invalid aerodynamic table: {e}"));
            None
        }
    }
}

/// What `[vehicle]` needs, for the "required" messages.
const VEHICLE_KEYS: &str = "mass_kg, nose_radius_m, and either area_m2 with cd (or cd0 and drag_polar_k, or aero_table) and cl (default 0), or ballistic_coefficient_kg_m2 with lift_to_drag (default 0)";

fn build_vehicle(p: &mut Problems, file: Option<VehicleFile>, base_dir: &Path, policy: &TablePolicy) -> Vehicle {
    if file.is_none() {
        p.required("vehicle", &format!("a [vehicle] table with {VEHICLE_KEYS}"));
    }
    let f = file.unwrap_or_default();
    if f.ballistic_coefficient_kg_m2.is_some() || f.lift_to_drag.is_some() {
        return build_vehicle_from_ratios(p, &f);
    }
    let missing = p.has("vehicle");
    let mut need_v = |v: Option<f64>, field: &str, what: &str| {
        if missing {
            v.unwrap_or(f64::NAN)
        } else {
            need(p, v, field, what)
        }
    };
    let mass_kg = need_v(f.mass_kg, "vehicle.mass_kg", "entry mass, kg, > 0");
    let area_m2 = need_v(
        f.area_m2,
        "vehicle.area_m2",
        "aerodynamic reference area, m², > 0 (or give ballistic_coefficient_kg_m2 and lift_to_drag instead of area_m2, cl and cd)",
    );
    let aero_table = f.aero_table.as_deref();
    // No lift unless given: a ballistic vehicle needs no `cl` (docs/mission-format.md).
    let cl = if aero_table.is_some() { f.cl.unwrap_or(f64::NAN) } else { f.cl.unwrap_or(0.0) };
    let nose_radius_m = need_v(
        f.nose_radius_m,
        "vehicle.nose_radius_m",
        "nose radius, m, > 0",
    );
    let aerodynamics = if let Some(name) = aero_table {
        for (k, given) in [("cl", f.cl.is_some()), ("cd", f.cd.is_some()), ("cd0", f.cd0.is_some()), ("drag_polar_k", f.drag_polar_k.is_some())] {
            if given {
                p.push(&format!("vehicle.{k}"), "(given)", "give either `aero_table` or constant coefficients (cl with cd, or cd0 and drag_polar_k), not both");
            }
        }
        match load_aero_table(p, name, base_dir, policy) {
            Some(t) => Aerodynamics::Table(t),
            None => Aerodynamics::Constant { cl: 0.0, cd: 1.0 },
        }
    } else {
        match (f.cd, f.cd0, f.drag_polar_k) {
        (Some(cd), None, None) => Aerodynamics::Constant { cl, cd },
        (Some(cd), cd0, k) => {
            let given = if cd0.is_some() { "cd0" } else { "drag_polar_k" };
            p.push("vehicle.cd", fmt_num(cd), format!("give either `cd` (constant drag) or `cd0` and `drag_polar_k` (drag polar), not both (`{given}` is also given)"));
            Aerodynamics::DragPolar {
                cl,
                cd0: cd0.unwrap_or(f64::NAN),
                k: k.unwrap_or(f64::NAN),
            }
        }
        (None, None, None) => {
            if !missing {
                p.required(
                    "vehicle.cd",
                    "drag coefficient: `cd`, or `cd0` and `drag_polar_k` (C_D = cd0 + K C_L²), or `aero_table`; or ballistic_coefficient_kg_m2 (with lift_to_drag) instead of area_m2, cl and cd",
                );
            }
            Aerodynamics::Constant { cl, cd: f64::NAN }
        }
        (None, cd0, k) => {
            let cd0 = need(
                p,
                cd0,
                "vehicle.cd0",
                "zero-lift drag coefficient, > 0, with drag_polar_k",
            );
            let k = need(
                p,
                k,
                "vehicle.drag_polar_k",
                "drag-polar factor K ≥ 0 (C_D = cd0 + K C_L²), with cd0",
            );
            Aerodynamics::DragPolar { cl, cd0, k }
        }
    }
    };
    let isp_s = build_isp(p, f.isp_s);
    let mut vehicle = Vehicle {
        mass_kg,
        area_m2,
        aerodynamics,
        nose_radius_m,
        isp_s,
        dry_mass_kg: f.dry_mass_kg,
        after_jettison: None,
    };
    vehicle.after_jettison = super::guided::after_jettison(&vehicle, f.after_jettison);
    vehicle
}

/// `[vehicle]` given as L/D and β = m/(C_D A) instead of C_L, C_D and A.
/// Only β and L/D enter the equations of motion (drag ρv²/(2β), lift that
/// times L/D: docs/model.md §2), so the vehicle is built with C_D = 1,
/// A = m/β and C_L = L/D; lift and drag in newtons do not depend on that
/// choice. L/D defaults to 0 (ballistic); β is required with L/D, and the
/// keys of the other form (area_m2, cl, cd, cd0, drag_polar_k, aero_table)
/// are errors with it.
fn build_vehicle_from_ratios(p: &mut Problems, f: &VehicleFile) -> Vehicle {
    let given = if f.ballistic_coefficient_kg_m2.is_some() { "ballistic_coefficient_kg_m2" } else { "lift_to_drag" };
    for (k, is_given) in [
        ("area_m2", f.area_m2.is_some()),
        ("cl", f.cl.is_some()),
        ("cd", f.cd.is_some()),
        ("cd0", f.cd0.is_some()),
        ("drag_polar_k", f.drag_polar_k.is_some()),
        ("aero_table", f.aero_table.is_some()),
    ] {
        if is_given {
            p.push(
                &format!("vehicle.{k}"),
                "(given)",
                format!("give either area_m2 with cl and cd (or cd0 and drag_polar_k, or aero_table), or ballistic_coefficient_kg_m2 with lift_to_drag, not both (`{given}` is also given)"),
            );
        }
    }
    let mass_kg = need(p, f.mass_kg, "vehicle.mass_kg", "entry mass, kg, > 0");
    let nose_radius_m = need(p, f.nose_radius_m, "vehicle.nose_radius_m", "nose radius, m, > 0");
    let beta_field = "vehicle.ballistic_coefficient_kg_m2";
    let beta = match f.ballistic_coefficient_kg_m2 {
        None => {
            p.required(beta_field, "ballistic coefficient β = m/(C_D A), kg/m², > 0, with lift_to_drag");
            f64::NAN
        }
        Some(b) if !(b.is_finite() && b > 0.0) => {
            p.push(beta_field, fmt_num(b), "must be > 0 kg/m² (β = m/(C_D A)), finite");
            f64::NAN
        }
        Some(b) => b,
    };
    let lift_to_drag = match f.lift_to_drag {
        Some(v) if !v.is_finite() => {
            p.push("vehicle.lift_to_drag", fmt_num(v), "must be a finite number (L/D = C_L/C_D, dimensionless; negative: lift down at bank 0)");
            0.0
        }
        v => v.unwrap_or(0.0),
    };
    // A = m/β where both are valid; otherwise a finite stand-in, so that the
    // range checks report the key written (mass or β), not `area_m2`.
    let area_m2 = if mass_kg > 0.0 && mass_kg.is_finite() && beta.is_finite() { mass_kg / beta } else { 1.0 };
    let isp_s = build_isp(p, f.isp_s);
    let mut vehicle = Vehicle {
        mass_kg,
        area_m2,
        aerodynamics: Aerodynamics::Constant { cl: lift_to_drag, cd: 1.0 },
        nose_radius_m,
        isp_s,
        dry_mass_kg: f.dry_mass_kg,
        after_jettison: None,
    };
    vehicle.after_jettison = super::guided::after_jettison(&vehicle, f.after_jettison);
    vehicle
}

/// `vehicle.isp_s`: 0 stands for "no engine"; an explicit value must be > 0.
fn build_isp(p: &mut Problems, isp_s: Option<f64>) -> f64 {
    match isp_s {
        Some(v) if v.is_nan() || v <= 0.0 => {
            p.push(
                "vehicle.isp_s",
                fmt_num(v),
                "must be > 0 s (leave it out for a vehicle without an engine)",
            );
            v
        }
        Some(v) => v,
        None => 0.0,
    }
}

fn build_entry(p: &mut Problems, file: Option<EntryFile>) -> EntryState {
    if file.is_none() {
        p.required("entry", &super::approach::entry_required_message());
    }
    let missing = p.has("entry");
    let f = file.unwrap_or_default();
    let mut get = |v: Option<f64>, field: &str, what: &str| {
        if missing {
            v.unwrap_or(f64::NAN)
        } else {
            need(p, v, field, what)
        }
    };
    let altitude_m = get(
        f.altitude_m,
        "entry.altitude_m",
        "entry altitude above the reference radius, m, > 0",
    );
    let latitude_deg = get(
        f.latitude_deg,
        "entry.latitude_deg",
        "entry latitude, deg, in (−90, 90)",
    );
    let longitude_deg = get(
        f.longitude_deg,
        "entry.longitude_deg",
        "entry longitude, deg, positive east",
    );
    let speed_m_s = get(
        f.speed_m_s,
        "entry.speed_m_s",
        "entry speed relative to the rotating planet, m/s, > 0",
    );
    let flight_path_angle_deg = get(
        f.flight_path_angle_deg,
        "entry.flight_path_angle_deg",
        "entry flight-path angle, deg, in (−90, 90)",
    );
    let heading = get(
        f.heading_deg,
        "entry.heading_deg",
        "entry azimuth, deg clockwise from north (90 = east)",
    );
    let heading_deg = if heading.is_finite() {
        wrap_360_deg(heading)
    } else {
        heading
    };
    EntryState {
        altitude_m,
        latitude_deg,
        longitude_deg,
        speed_m_s,
        flight_path_angle_deg,
        heading_deg,
    }
}
