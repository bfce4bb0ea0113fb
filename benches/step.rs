//! Cost of one time step, as polygon-steps per second (criterion's "elements"),
//! on the paper's discs: R = 20 cm (≈ 1,300 polygons) and R = 30 cm (≈ 2,900).
//!
//! * `intact`: the disc at rest, no projectile (beams + broad phase + touching pairs);
//! * `impact`: the paper's impact (E_0 scaled with m_tot from 1.6e8 erg at R = 20),
//!   benchmarked from t = 0.5 ms on, while the compressive wave and the first
//!   cracks run through the disc.
//!
//! * `impact-2threads`: the same with two worker threads in the step;
//! * `size/intact/R*`: the disc at rest at R = 10, 60 and 180 cm (≈ 330 to
//!   ≈ 100,000 polygons), for the cost per polygon-step against size;
//! * `gear/*`: predictor + corrector alone, with and without the subnormal
//!   derivatives that free fragments carry.
//!
//! Run: `cargo bench --bench step`.

use brittle::config::Config;
use brittle::integrator::{GEAR_VELOCITY_DEPENDENT, Gear};
use brittle::sim::Simulation;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use std::time::Duration;

/// `intact/R*`: one step of the disc of `cfg` at rest (no projectile speed).
fn bench_at_rest(group: &mut BenchmarkGroup<'_, WallTime>, cfg: &Config) {
    let mut rest = Simulation::new(cfg).unwrap();
    rest.gear.r[1].fill(0.0);
    group.throughput(Throughput::Elements(rest.n_polygons() as u64));
    group.bench_function(format!("intact/R{}", cfg.radius), |b| {
        b.iter(|| rest.step())
    });
}

/// Steps per benchmark iteration.
const BLOCK: usize = 20;

fn bench_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(2));
    for radius in [20.0f64, 30.0] {
        let energy = 1.6e8 * (radius / 20.0).powi(2);
        let cfg = Config {
            radius,
            energy,
            ..Config::default()
        };
        bench_at_rest(&mut group, &cfg);
        // Impact: blocks of BLOCK steps inside the step's thread pool (one
        // hand-off per block, as a run does), for 1 and 2 threads.
        for threads in [1, 2] {
            let mut sim = Simulation::new(&cfg).unwrap();
            for _ in 0..5000 {
                sim.step();
            }
            sim.set_threads(threads);
            group.throughput(Throughput::Elements((BLOCK * sim.n_polygons()) as u64));
            let name = if threads == 1 {
                format!("impact/R{radius}")
            } else {
                format!("impact-{threads}threads/R{radius}")
            };
            group.bench_function(name, |b| {
                b.iter(|| {
                    sim.in_pool(|s| {
                        for _ in 0..BLOCK {
                            s.step();
                        }
                    })
                })
            });
        }
    }
    group.finish();
}

/// Cost per polygon-step against disc size: the disc at rest from ≈ 330 to
/// ≈ 100,000 polygons (R = 10, 60, 180 cm). Flat means an O(N) step with
/// memory that grows linearly.
fn bench_size(c: &mut Criterion) {
    let mut group = c.benchmark_group("size");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(2));
    for radius in [10.0f64, 60.0, 180.0] {
        let cfg = Config {
            radius,
            ..Config::default()
        };
        bench_at_rest(&mut group, &cfg);
    }
    group.finish();
}

/// Predictor + corrector alone on the R = 20 disc's 3,942 degrees of
/// freedom, all free (no force): `plain`, and `free-fragments` with 5.6% of
/// them carrying the tiny r3…r5 that free polygons had in the paper run
/// (subnormal floats). The two should cost the same: the corrector sets such
/// values to 0 (`integrator::DERIVATIVE_FLOOR`); without that cut the second
/// is ~9× slower.
fn bench_gear(c: &mut Criterion) {
    let mut group = c.benchmark_group("gear");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_secs(1));
    let n = 3942;
    for tiny in [false, true] {
        let mut g = Gear::new(
            vec![1.0; n],
            vec![100.0; n],
            vec![1.0; n],
            1e-7,
            GEAR_VELOCITY_DEPENDENT,
        );
        if tiny {
            for d in (0..n).step_by(18) {
                (g.r[3][d], g.r[4][d], g.r[5][d]) = (3.8e-317, 6.8e-310, 3.4e-303);
            }
        }
        let free = vec![0.0; n];
        group.throughput(Throughput::Elements(n as u64 / 3));
        let name = if tiny {
            "free-fragments/R20"
        } else {
            "plain/R20"
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                g.predict();
                g.correct(&free);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_step, bench_size, bench_gear);
criterion_main!(benches);
