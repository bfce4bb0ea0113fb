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
//!   derivatives that free fragments carry;
//! * `overlap/*`: `geometry::overlap_with` alone on the candidate pairs of
//!   the R = 20 impact at t = 0.5 ms, split into the pairs that overlap (a
//!   full clip) and those that do not (mostly one hinted pass), per pair.
//!
//! Run: `cargo bench --bench step`.

use brittle::config::Config;
use brittle::contact::TOUCH_FRACTION;
use brittle::geometry::{NO_HINT, OverlapScratch, overlap_with, to_world};
use brittle::integrator::{GEAR_VELOCITY_DEPENDENT, Gear};
use brittle::sim::Simulation;
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use std::time::Duration;

/// A benchmark group of `samples` samples, measured for `measure` s after
/// `warm_up` s.
fn group<'a>(
    c: &'a mut Criterion,
    name: &str,
    samples: usize,
    measure: u64,
    warm_up: u64,
) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(samples)
        .measurement_time(Duration::from_secs(measure))
        .warm_up_time(Duration::from_secs(warm_up));
    group
}

/// `intact/R*`: one step of the disc of `cfg` at rest (no projectile speed).
fn bench_at_rest(group: &mut BenchmarkGroup<'_, WallTime>, cfg: &Config) {
    let mut rest = Simulation::new(cfg).unwrap();
    let n = rest.n_polygons();
    rest.set_velocities(&vec![0.0; 3 * n]).unwrap();
    group.throughput(Throughput::Elements(rest.n_polygons() as u64));
    group.bench_function(format!("intact/R{}", cfg.radius), |b| {
        b.iter(|| rest.step())
    });
}

/// Steps per benchmark iteration.
const BLOCK: usize = 20;

fn bench_step(c: &mut Criterion) {
    let mut group = group(c, "step", 20, 10, 2);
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
    let mut group = group(c, "size", 10, 10, 2);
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
    let mut group = group(c, "gear", 20, 3, 1);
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

/// `overlap_with` on the world polygons of every candidate pair of the
/// R = 20 paper impact after 5,000 steps (t = 0.5 ms), whose bounding
/// circles meet (the pairs the step clips): `overlapping` pairs, each a
/// full clip with area, centroid and contact line, and `apart` ones, with
/// the separating-edge hints that a first pass leaves (as in the step).
/// Elements are pairs.
fn bench_overlap(c: &mut Criterion) {
    let mut group = group(c, "overlap", 20, 5, 1);
    let cfg = Config::default();
    let mut sim = Simulation::new(&cfg).unwrap();
    for _ in 0..5000 {
        sim.step();
    }
    let b = sim.bodies();
    let world: Vec<Vec<_>> = (0..b.len())
        .map(|k| {
            let (x, phi) = sim.position(k);
            let (sin, cos) = libm::sincos(phi);
            b.body_verts(k)
                .iter()
                .map(|&v| to_world(v, cos, sin, x))
                .collect()
        })
        .collect();
    let tol = TOUCH_FRACTION * cfg.cell_size;
    let mut scratch = OverlapScratch::default();
    let (mut overlapping, mut apart) = (vec![], vec![]);
    for &(i, j) in &sim.neighbors().pairs {
        let (i, j) = (i as usize, j as usize);
        let reach = b.radius_bound[i] + b.radius_bound[j];
        if sim.position(i).0.distance_squared(sim.position(j).0) >= reach * reach {
            continue;
        }
        let mut hint = NO_HINT;
        match overlap_with(&mut scratch, &world[i], &world[j], tol, &mut hint) {
            Some(_) => overlapping.push((i, j, hint)),
            None => apart.push((i, j, hint)),
        }
    }
    eprintln!(
        "overlap/R20: {} candidate pairs, {} overlapping, {} apart, the rest beyond reach",
        sim.neighbors().pairs.len(),
        overlapping.len(),
        apart.len()
    );
    for (name, pairs) in [("overlapping", &mut overlapping), ("apart", &mut apart)] {
        group.throughput(Throughput::Elements(pairs.len() as u64));
        group.bench_function(format!("{name}/R20"), |bench| {
            bench.iter(|| {
                let mut area = 0.0;
                for (i, j, hint) in pairs.iter_mut() {
                    if let Some(ov) = overlap_with(&mut scratch, &world[*i], &world[*j], tol, hint)
                    {
                        area += ov.area;
                    }
                }
                area
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_step, bench_size, bench_gear, bench_overlap);
criterion_main!(benches);
