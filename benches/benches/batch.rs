//! A batch of 10 000 independent Mars 2007 trajectories (fidelity 5,
//! rtol 1e-8, summary only) with entry flight-path angles dispersed
//! uniformly over −10.9° … −10.0° (inside the corridor), on 1 and 2 threads
//! (rayon). `cargo bench -p acaps-benches --bench batch`. The results are
//! the same bit for bit whatever the thread count (asserted before timing).

use std::hint::black_box;
use std::path::Path;

use acaps_core::mission::Mission;
use acaps_core::simulate::{simulate_with_options, SimulateOptions, Summary};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rayon::prelude::*;

const TRAJECTORIES: usize = 10_000;

fn missions() -> Vec<Mission> {
    let mut base = Mission::from_file(Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions/mars2007.toml")).expect("shipped mission");
    base.set_fidelity(5).expect("degree 5");
    base.simulation.rtol = 1e-8;
    (0..TRAJECTORIES)
        .map(|i| {
            let mut m = base.clone();
            m.entry.flight_path_angle_deg = -10.9 + 0.9 * i as f64 / (TRAJECTORIES - 1) as f64;
            m
        })
        .collect()
}

fn fly(missions: &[Mission]) -> Vec<Summary> {
    let options = SimulateOptions { samples: false, ..SimulateOptions::default() };
    missions.par_iter().map(|m| simulate_with_options(m, &options).expect("flies").summary).collect()
}

fn without_wall_time(mut s: Vec<Summary>) -> Vec<Summary> {
    for x in &mut s {
        x.stats.wall_time_s = 0.0;
    }
    s
}

fn batch(c: &mut Criterion) {
    let missions = missions();
    let pools: Vec<_> = [1, 2].iter().map(|&n| (n, rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("pool"))).collect();
    let sequential: Vec<Summary> = without_wall_time(
        missions.iter().map(|m| simulate_with_options(m, &SimulateOptions { samples: false, ..SimulateOptions::default() }).expect("flies").summary).collect(),
    );
    for (n, pool) in &pools {
        assert!(without_wall_time(pool.install(|| fly(&missions))) == sequential, "{n} threads differ from sequential");
    }
    let mut group = c.benchmark_group("batch_10000_mars2007_rtol_1e-8");
    group.sample_size(10);
    group.throughput(Throughput::Elements(TRAJECTORIES as u64));
    for (n, pool) in &pools {
        group.bench_function(format!("threads_{n}"), |b| b.iter(|| pool.install(|| fly(black_box(&missions)))));
    }
    group.finish();
}

criterion_group!(benches, batch);
criterion_main!(benches);
