//! The design searches on the shipped Mars 2007 mission at the ACAPS inputs
//! (100 W/cm², 10 g, 125 km minimum apoapsis, 0.001°): the full corridor
//! (four bounds, with the sampled re-flights of the bounds) and the gamma
//! search of the 375–425 km window. The performance issue builds on these.
//! `cargo bench -p acaps-benches --bench design`.

use std::hint::black_box;
use std::path::Path;

use acaps_core::design::{corridor, gamma, ApoapsisWindow, CorridorLimits};
use acaps_core::mission::Mission;
use criterion::{criterion_group, criterion_main, Criterion};

fn mars2007() -> Mission {
    Mission::from_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/mars2007.toml")).expect("shipped mission")
}

fn design(c: &mut Criterion) {
    let m = mars2007();
    let limits = CorridorLimits::default();
    let mut group = c.benchmark_group("mars2007_design");
    group.bench_function("corridor_4_bounds_tol_1e-3", |b| b.iter(|| corridor(black_box(&m), &limits).expect("corridor")));
    let window = ApoapsisWindow { min_m: 375e3, max_m: 425e3 };
    group.bench_function("gamma_375_425km_tol_1e-3", |b| b.iter(|| gamma(black_box(&m), window, &limits).expect("gamma")));
    group.finish();
}

criterion_group!(benches, design);
criterion_main!(benches);
