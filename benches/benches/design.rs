//! The design searches on the shipped Mars 2007 mission at the ACAPS inputs
//! (100 W/cm², 10 g, 125 km minimum apoapsis, 0.001°, the mission's rtol
//! 1e-10): the full corridor (four bounds) and the gamma search of the
//! 375–425 km window, each as the search alone (what `acaps corridor` and
//! `acaps gamma` do without `--csv`) and with the sampled re-flights of the
//! bounds (the library default, and the CLI with `--csv`). The performance
//! issue builds on these. `cargo bench -p acaps-benches --bench design`.

use std::hint::black_box;
use std::path::Path;

use acaps_core::design::{corridor_with_options, gamma_with_options, ApoapsisWindow, CorridorLimits, DesignOptions};
use acaps_core::mission::Mission;
use criterion::{criterion_group, criterion_main, Criterion};

fn mars2007() -> Mission {
    Mission::from_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/mars2007.toml")).expect("shipped mission")
}

fn design(c: &mut Criterion) {
    let m = mars2007();
    let limits = CorridorLimits::default();
    let window = ApoapsisWindow { min_m: 375e3, max_m: 425e3 };
    let mut group = c.benchmark_group("mars2007_design");
    for (suffix, bound_trajectories) in [("", false), ("/with_bound_trajectories", true)] {
        let options = DesignOptions { bound_trajectories };
        group.bench_function(format!("corridor_4_bounds_tol_1e-3{suffix}"), |b| {
            b.iter(|| corridor_with_options(black_box(&m), &limits, &options).expect("corridor"))
        });
        group.bench_function(format!("gamma_375_425km_tol_1e-3{suffix}"), |b| {
            b.iter(|| gamma_with_options(black_box(&m), window, &limits, &options).expect("gamma"))
        });
    }
    group.finish();
}

criterion_group!(benches, design);
criterion_main!(benches);
