//! Speed-up of two threads over one within a run, measured as a paired
//! comparison robust to a noisy (virtualised, shared) machine: two copies of
//! the paper's impact, one stepping on 1 thread and one on 2, advance in
//! alternating blocks of 20 steps through the same (bit-identical) states.
//! Each block's time ratio is one sample; the median and quartiles are
//! printed. Slow drifts of the machine's speed cancel within a pair.
//!
//! Run: `cargo bench --bench threads` (R = 30 cm; `BRITTLE_BENCH_RADIUS=20`
//! for the smaller disc).

use brittle::analysis::stats::quantile;
use brittle::config::Config;
use brittle::sim::Simulation;
use std::time::Instant;

const BLOCK: usize = 20;
const PAIRS: usize = 300;

fn quartiles(mut x: Vec<f64>) -> [f64; 3] {
    x.sort_by(f64::total_cmp);
    [0.25, 0.5, 0.75].map(|p| quantile(&x, p).expect("samples"))
}

fn main() {
    // `cargo bench` passes `--bench`; this harness takes no arguments.
    let radius: f64 = std::env::var("BRITTLE_BENCH_RADIUS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(30.0);
    let cfg = Config {
        radius,
        energy: 1.6e8 * (radius / 20.0).powi(2),
        ..Config::default()
    };
    let mut sims: Vec<Simulation> = [1, 2]
        .iter()
        .map(|&threads| {
            let mut sim = Simulation::new(&cfg).unwrap();
            for _ in 0..5000 {
                sim.step();
            }
            sim.set_threads(threads);
            sim
        })
        .collect();
    let n = sims[0].n_polygons();
    let mut time = [Vec::new(), Vec::new()];
    for _ in 0..PAIRS {
        for (k, sim) in sims.iter_mut().enumerate() {
            let t = Instant::now();
            sim.in_pool(|s| {
                for _ in 0..BLOCK {
                    s.step();
                }
            });
            time[k].push(t.elapsed().as_secs_f64() / BLOCK as f64);
        }
    }
    assert_eq!(
        sims[0].state(),
        sims[1].state(),
        "1 and 2 threads must stay bit-identical"
    );
    let ratio: Vec<f64> = time[0].iter().zip(&time[1]).map(|(a, b)| a / b).collect();
    let [_, t1, _] = quartiles(time[0].clone());
    let [_, t2, _] = quartiles(time[1].clone());
    let [q1, med, q3] = quartiles(ratio);
    println!(
        "R = {radius} cm, {n} polygons, {PAIRS} pairs of {BLOCK}-step blocks from t = 0.5 ms:\n  \
         1 thread  {:.0} µs/step ({:.2} M polygon-steps/s)\n  \
         2 threads {:.0} µs/step ({:.2} M polygon-steps/s)\n  \
         speed-up (median of paired ratios) {med:.3} [quartiles {q1:.3}, {q3:.3}]",
        t1 * 1e6,
        n as f64 / t1 * 1e-6,
        t2 * 1e6,
        n as f64 / t2 * 1e-6,
    );
}
