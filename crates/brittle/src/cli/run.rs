//! `brittle run`: one simulation into its folder, with a progress bar, and
//! the lines it prints of the finished run.

use super::args::RunArgs;
use super::config::resolve;
use brittle::config::Config;
use brittle::cracks::paths::PathOptions;
use brittle::options::RunOptions;
use brittle::run::{RunError, default_out, run};
use brittle::sim::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub(crate) fn progress_bar(total_steps: u64) -> ProgressBar {
    let bar = ProgressBar::new(total_steps);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {percent:>3}% {msg} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar
}

pub(crate) fn cmd_run(args: RunArgs) -> Result<(), RunError> {
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let Some((cfg, out, opts)) = run_inputs(&args, threads)? else {
        return Ok(());
    };
    let bar = progress_bar(1);
    let start = Instant::now();
    let (mut first, mut steps_before) = (true, 0);
    let mut report = |sim: &Simulation| {
        if first {
            first = false;
            steps_before = sim.steps();
            for w in sim.warnings() {
                bar.suspend(|| {
                    complain!("warning: {w}");
                });
            }
            if sim.steps() > 0 {
                bar.suspend(|| {
                    complain!(
                        "note: going on from the checkpoint at t = {:.4} ms (step {})",
                        sim.time() * 1e3,
                        sim.steps()
                    );
                });
            }
            let planned = (cfg.planned_duration() / sim.time_step()).round() as u64;
            bar.set_length(planned.max(1));
        }
        if sim.steps() > bar.length().unwrap_or(0) {
            bar.set_length(sim.steps() + brittle::run::REPORT_EVERY * 20);
        }
        bar.set_position(sim.steps());
        let rate = (sim.steps() - steps_before) as f64 / start.elapsed().as_secs_f64().max(1e-9);
        bar.set_message(format!(
            "t = {:.3} ms, {} broken, {:.0} steps/s",
            sim.time() * 1e3,
            sim.breaks().len(),
            rate
        ));
    };
    let summary = run(&cfg, &opts, &out, args.force, &mut report);
    bar.finish_and_clear();
    print_run_summary(&out, &summary?)
}

/// What `brittle run` runs: the configuration, the folder and the options,
/// from a checkpoint (`--resume`) or from the flags; `None` when
/// `--print-config` printed the configuration instead.
pub(crate) fn run_inputs(
    args: &RunArgs,
    threads: usize,
) -> Result<Option<(Config, PathBuf, RunOptions)>, RunError> {
    Ok(Some(match &args.resume {
        Some(path) => {
            let (out, ck) = brittle::run::checkpoint_to_resume(path)?;
            let cfg = ck.config().map_err(|e| RunError::Corrupt {
                path: path.clone(),
                line: None,
                why: e.to_string(),
            })?;
            let opts = RunOptions {
                threads,
                checkpoint_every: args.checkpoint_every.or(Some(ck.every)),
                resume_only: true,
                ..ck.outputs
            };
            (cfg, out, opts)
        }
        None => {
            let cfg = resolve(args)?;
            if args.print_config {
                say!("{}", cfg.to_toml().trim_end());
                return Ok(None);
            }
            let out = args.out.clone().unwrap_or_else(|| default_out(&cfg));
            let opts = RunOptions {
                threads,
                snapshots: args.snapshots.clone(),
                snapshot_every: args.snapshot_every,
                svg: args.svg,
                vtk: args.vtk,
                crack_angle_deg: args.crack_angle_deg,
                crack_paths: PathOptions {
                    zone_radius: args.crack_zone,
                    max_turn_deg: args.crack_turn_deg,
                    min_length: args.crack_min_length,
                    direction_length: args.crack_direction_length,
                },
                lean: false,
                checkpoint_every: args.checkpoint_every,
                resume_only: false,
            };
            (cfg, out, opts)
        }
    }))
}

/// The lines `brittle run` prints of its finished run `s` in `out`.
pub(crate) fn print_run_summary(out: &Path, s: &brittle::output::Summary) -> Result<(), RunError> {
    let mt = s.total_mass;
    say!("run folder      {}", out.display());
    say!(
        "polygons        {} ({} beams, {} broken)",
        s.n_polygons,
        s.n_beams,
        s.n_broken
    );
    say!(
        "projectile      {} polygons, M_p = {:.2} g, v_0 = {:.4e} cm/s",
        s.n_projectile,
        s.projectile_mass,
        s.projectile_speed
    );
    say!("fragments       {}", s.n_fragments);
    say!("m_max/m_tot     {:.4}", s.m_max / mt);
    say!("m_2/m_tot       {:.4}", s.m_second / mt);
    say!("E_d/E_0         {:.4}", s.cracking_energy / s.energy);
    say!(
        "energy error    {:.2e} of E_0",
        s.energy_balance.error / s.energy
    );
    say!(
        "simulated       {:.2} ms in {} steps",
        s.duration * 1e3,
        s.steps
    );
    say!(
        "broken sides    {} radial, {} transverse, {} oblique (α = {}°)",
        s.cracks.radial,
        s.cracks.transverse,
        s.cracks.oblique,
        s.cracks.class_angle_deg
    );
    if let Some(p) = &s.crack_paths {
        say!(
            "crack paths     radial {} ({:.0} cm), transverse {} ({:.0} cm), oblique {} ({:.0} cm); \
             zone of {} cm: {} sides",
            p.radial.count,
            p.radial.length,
            p.transverse.count,
            p.transverse.length,
            p.oblique.count,
            p.oblique.length,
            p.options.zone_radius,
            p.zone.n_sides
        );
    }
    if let Some(p) = &s.platens {
        let strength = match (p.strength, p.strength_formula.as_deref()) {
            (Some(v), Some(f)) => format!("; {f} strength {v:.3e} Ba"),
            _ => String::new(),
        };
        let modulus = p
            .modulus
            .map_or(String::new(), |e| format!("; E from the slope {e:.3e} Ba"));
        let stroke = match p.mode.as_str() {
            "tension" => "an extension",
            _ => "a closure",
        };
        say!(
            "platens         peak {:.3e} dyne at {stroke} of {:.3e} cm ({}){strength}{modulus}",
            p.peak_force,
            p.closure_at_peak,
            if p.failed {
                "failed"
            } else {
                "not failed: the run ended first"
            }
        );
    }
    say!(
        "wall time       {:.1} s ({:.2e} polygon-steps/s)",
        s.wall_seconds,
        s.polygon_steps_per_second
    );
    if let Some(t) = s.stage_seconds.filter(|t| t.total() > 0.0) {
        let shares: Vec<String> = t
            .named()
            .iter()
            .map(|(name, v)| format!("{name} {:.0}%", 100.0 * v / t.total()))
            .collect();
        say!("stages          {}", shares.join(", "));
    }
    if let Some(c) = s.bed_counts {
        say!(
            "bonded overlap  bed {} pairs, exact clip {} ({:.2}%)",
            c.bed,
            c.clip,
            100.0 * c.clip as f64 / (c.bed + c.clip).max(1) as f64
        );
    }
    Ok(())
}
