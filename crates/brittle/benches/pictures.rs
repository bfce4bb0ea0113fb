//! Cost of the pictures on the R = 30 cm disc (≈ 2,900 polygons, ≈ 8,500
//! beams): the crack pattern and a strain snapshot, built and encoded as PNG.
//!
//! Run: `cargo bench --bench pictures`.

use brittle::config::Config;
use brittle::cracks::paths::{PathOptions, crack_paths};
use brittle::cracks::{broken_sides, impact_point};
use brittle::output::image::{crack_scene, snapshot_scene};
use brittle::sim::Simulation;
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_pictures(c: &mut Criterion) {
    let cfg = Config {
        radius: 30.0,
        energy: 3.6e8,
        ..Config::default()
    };
    let mut sim = Simulation::new(&cfg).unwrap();
    for _ in 0..2000 {
        sim.step();
    }
    let (frags, frag_of) = sim.fragments();
    let paths = crack_paths(
        &broken_sides(&sim),
        impact_point(&sim),
        30f64.to_radians(),
        &PathOptions::default(),
    );
    let state = sim.state();
    let mut group = c.benchmark_group("pictures");
    group.sample_size(10);
    group.bench_function("crack_png/R30", |b| {
        b.iter(|| crack_scene(&sim, &frag_of, frags.len(), &paths).to_png())
    });
    group.bench_function("crack_svg/R30", |b| {
        b.iter(|| crack_scene(&sim, &frag_of, frags.len(), &paths).to_svg())
    });
    group.bench_function("snapshot_png/R30", |b| {
        b.iter(|| snapshot_scene(&sim, &state).to_png())
    });
    group.finish();
}

criterion_group!(benches, bench_pictures);
criterion_main!(benches);
