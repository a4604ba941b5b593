//! Fidelity comparison (`design::compare`). References: the same
//! trajectories flown by `simulate` on their own, and differences recomputed
//! here from those independent trajectories, so every figure the comparison
//! reports is checked against a second computation.

use std::path::Path;

use acaps_core::design::compare::{compare, compare_fidelities, CompareError, CompareOptions, Comparison};
use acaps_core::mission::{Mission, MissionError};
use acaps_core::simulate::{simulate, Sample, Trajectory, COLUMNS};

fn mars2007() -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/mars2007.toml");
    Mission::from_file(path).unwrap()
}

/// One timing flight: these tests check values, not timings.
fn once() -> CompareOptions {
    CompareOptions { timing_runs: 1, ..CompareOptions::default() }
}

fn at(m: &Mission, degree: u8) -> Mission {
    let mut m = m.clone();
    m.set_fidelity(degree).unwrap();
    m
}

/// A trajectory without its wall time (the one field that differs between
/// two flights of the same mission).
fn untimed(t: &Trajectory) -> Trajectory {
    let mut t = t.clone();
    t.summary.stats.wall_time_s = 0.0;
    t
}

fn variable(c: &Comparison, name: &str) -> (f64, f64) {
    let v = c.variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"));
    (v.max_abs_difference, v.time_s)
}

/// A mission compared with itself: every difference is exactly zero (the
/// runs are deterministic, so any non-zero value would be a bookkeeping
/// error), the grid is every sample including the final one.
#[test]
fn a_mission_compared_with_itself_has_zero_differences() {
    let m = mars2007();
    let c = compare(&m, &m, &once()).unwrap();
    let d = &c.summary;
    let f = &d.final_state;
    let all = [
        d.min_altitude_m,
        d.time_of_min_altitude_s,
        d.max_g_load,
        d.time_of_max_g_load_s,
        d.max_heat_rate_w_cm2,
        d.time_of_max_heat_rate_s,
        d.heat_load_j_cm2,
        d.delta_v_m_s,
        f.time_s,
        f.altitude_m,
        f.latitude_deg,
        f.longitude_deg,
        f.speed_m_s,
        f.flight_path_angle_deg,
        f.heading_deg,
        f.mass_kg,
    ];
    assert!(all.iter().all(|&x| x == 0.0), "{d:?}");
    assert_eq!(d.apoapsis_altitude_m, Some(0.0));
    assert!(d.same_termination);
    assert_eq!(c.grid.points, c.a.trajectory.samples.len());
    // Every column but time_s, plus Mach when the table has a speed of sound.
    let mach = c.a.trajectory.samples[0].mach.is_some();
    assert_eq!(c.variables.len(), COLUMNS.len() - 1 + usize::from(mach));
    for v in &c.variables {
        assert_eq!(v.max_abs_difference, 0.0, "{}", v.name);
    }
    assert_eq!(untimed(&c.a.trajectory), untimed(&c.b.trajectory));
}

/// Fidelity 2 vs 5 on Mars 2007: the trajectories are those `simulate` flies
/// at each degree, bit for bit, and every difference equals the one
/// recomputed here from those independent trajectories (exactly: the same
/// subtraction of the same numbers).
#[test]
fn two_vs_five_matches_independent_flights_and_recomputed_differences() {
    let m = mars2007();
    let c = compare_fidelities(&m, 2, 5, &once()).unwrap();
    let ta = simulate(&at(&m, 2)).unwrap();
    let tb = simulate(&at(&m, 5)).unwrap();
    assert_eq!(untimed(&c.a.trajectory), untimed(&ta));
    assert_eq!(untimed(&c.b.trajectory), untimed(&tb));
    assert_eq!(c.a.models.degree(), Some(2));
    assert_eq!(c.b.label, "degree 5: table density, J2+J3 gravity, rotating planet");

    let (sa, sb) = (&ta.summary, &tb.summary);
    let d = &c.summary;
    assert_eq!(d.min_altitude_m, sb.min_altitude_m - sa.min_altitude_m);
    assert_eq!(d.max_g_load, sb.max_g_load - sa.max_g_load);
    assert_eq!(d.max_heat_rate_w_cm2, sb.max_heat_rate_w_cm2 - sa.max_heat_rate_w_cm2);
    assert_eq!(d.heat_load_j_cm2, sb.heat_load_j_cm2 - sa.heat_load_j_cm2);
    assert_eq!(d.final_state.speed_m_s, sb.final_state.speed_m_s - sa.final_state.speed_m_s);
    let apo = |t: &Trajectory| t.summary.orbit.and_then(|o| o.apoapsis_altitude_m);
    assert_eq!(d.apoapsis_altitude_m, apo(&ta).zip(apo(&tb)).map(|(a, b)| b - a));
    assert_eq!(d.same_termination, sa.termination == sb.termination);

    // The common grid recomputed: output times k·Δt present in both runs.
    let step = m.simulation.output_step_s;
    let end = sa.final_state.time_s.min(sb.final_state.time_s);
    let on_grid = |s: &&Sample| s.time_s <= end && (s.time_s / step).fract() == 0.0;
    let ga: Vec<&Sample> = ta.samples.iter().filter(on_grid).collect();
    let gb: Vec<&Sample> = tb.samples.iter().filter(on_grid).collect();
    let n = ga.len().min(gb.len());
    assert_eq!(c.grid.points, n);
    assert_eq!(c.grid.end_s, ga[n - 1].time_s);
    // Independent max |Δ| of a few variables (no wrapping for these).
    for (name, get) in [
        ("altitude_m", (|s: &Sample| s.altitude_m) as fn(&Sample) -> f64),
        ("speed_m_s", |s| s.speed_m_s),
        ("heat_rate_w_cm2", |s| s.heat_rate_w_cm2),
        ("g_load", |s| s.g_load),
        ("density_kg_m3", |s| s.density_kg_m3),
    ] {
        let (mut best, mut when) = (0.0_f64, 0.0);
        for i in 0..n {
            assert_eq!(ga[i].time_s, gb[i].time_s);
            let x = (get(gb[i]) - get(ga[i])).abs();
            if x > best {
                (best, when) = (x, ga[i].time_s);
            }
        }
        assert!(best > 0.0, "{name}: the degrees must differ");
        assert_eq!(variable(&c, name), (best, when), "{name}");
    }
}

/// Degrees 1 and 2 differ only by the planet's rotation: same density and
/// gravity models, so the configuration labels say so, and the differences
/// are non-zero (rotation changes the relative-to-inertial relation; Mars
/// turns ~240 m/s at the equator, ~200 m/s at 33° N, so the speed history
/// must move by metres per second at least).
#[test]
fn one_vs_two_differs_only_by_rotation_and_the_differences_are_not_zero() {
    let m = mars2007();
    let c = compare_fidelities(&m, 1, 2, &once()).unwrap();
    let (ma, mb) = (c.a.models, c.b.models);
    assert_eq!((ma.atmosphere, ma.gravity), (mb.atmosphere, mb.gravity));
    assert!(!ma.rotating && mb.rotating);
    assert_ne!(c.summary.min_altitude_m, 0.0);
    assert_ne!(c.summary.final_state.longitude_deg, 0.0);
    assert!(variable(&c, "speed_m_s").0 > 1.0, "{:?}", variable(&c, "speed_m_s"));
    assert!(variable(&c, "altitude_m").0 > 1.0);
    // Same vehicle and guidance: the mass and commands cannot differ.
    for name in ["mass_kg", "alpha_deg", "bank_deg", "thrust_n"] {
        assert_eq!(variable(&c, name).0, 0.0, "{name}");
    }
}

/// Longitude is differenced on the circle: a pure 360° shift of the entry
/// longitude is the same trajectory, so its longitude differences must be
/// ~0, not ~360. Tolerance 1e-6 deg: the shift changes the canonical
/// longitude by 2π, whose rounding (~1e-15 rad) the integrator carries at
/// rtol 1e-10, far below 1e-6 deg.
#[test]
fn longitude_differences_are_taken_on_the_circle() {
    let a = mars2007();
    let mut b = a.clone();
    b.entry.longitude_deg -= 360.0; // 288.85 → −71.15, the same meridian
    b.validate().unwrap(); // any finite longitude is allowed
    let c = compare(&a, &b, &once()).unwrap();
    assert!(c.summary.final_state.longitude_deg.abs() < 1e-6, "{}", c.summary.final_state.longitude_deg);
    assert!(variable(&c, "longitude_deg").0 < 1e-6, "{:?}", variable(&c, "longitude_deg"));
}

/// Invalid degrees are refused with the configuration, the field and the
/// allowed range.
#[test]
fn invalid_fidelities_are_clear_errors() {
    let m = mars2007();
    for (fa, fb, which) in [(0, 5, "A"), (2, 6, "B")] {
        let e = compare_fidelities(&m, fa, fb, &once()).unwrap_err();
        let CompareError::Fidelity { configuration, source: MissionError::Invalid { .. } } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(*configuration, which);
        let text = e.to_string();
        assert!(text.contains("simulation.fidelity") && text.contains("1 to 5"), "{text}");
    }
}

/// Different output steps have no common grid: refused, naming both steps.
#[test]
fn different_output_steps_are_refused() {
    let a = mars2007();
    let mut b = a.clone();
    b.simulation.output_step_s = 0.5;
    let e = compare(&a, &b, &once()).unwrap_err();
    assert_eq!(e, CompareError::OutputStep { a_s: 1.0, b_s: 0.5 });
    assert!(e.to_string().contains("output_step_s"));
}

/// The run time is the median of the requested number of flights.
#[test]
fn run_time_is_the_median_of_the_flights() {
    let m = mars2007();
    let c = compare_fidelities(&m, 3, 5, &CompareOptions { timing_runs: 3, ..CompareOptions::default() }).unwrap();
    for r in [c.a.run_time, c.b.run_time] {
        assert_eq!(r.runs, 3);
        assert!(r.min_s > 0.0 && r.min_s <= r.median_s && r.median_s <= r.max_s, "{r:?}");
    }
}

/// The CSV holds both trajectories, A's rows then B's, tagged.
#[test]
fn csv_has_both_trajectories_tagged() {
    let m = mars2007();
    let c = compare_fidelities(&m, 3, 5, &once()).unwrap();
    let mut buf = Vec::new();
    c.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("configuration,time_s,altitude_m,"), "{header}");
    let rows: Vec<&str> = lines.collect();
    let (na, nb) = (c.a.trajectory.samples.len(), c.b.trajectory.samples.len());
    assert_eq!(rows.len(), na + nb);
    assert!(rows[..na].iter().all(|r| r.starts_with("a,")) && rows[na..].iter().all(|r| r.starts_with("b,")));
    let columns = header.split(',').count();
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
}
