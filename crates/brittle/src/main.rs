//! The `brittle` command line. User mistakes exit with status 2 and a message
//! naming the key or flag, the value and what is allowed.

use brittle::analysis::EcEstimator;
use brittle::config::Config;
use brittle::cracks::paths::PathOptions;
use brittle::output::RunOptions;
use brittle::render::{RenderOptions, render};
use brittle::run::{RunError, default_out, run};
use brittle::sim::Simulation;
use brittle::sweep::{Outcome, Plan, PlanChanges, Shard, sweep};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// `println!` for the summaries printed once the work is written: if stdout
/// has been closed (`brittle analyze DIR | head -1`), end quietly with
/// status 0 instead of panicking, as the outputs are complete.
macro_rules! say {
    ($($arg:tt)*) => {
        if let Err(e) = writeln!(std::io::stdout(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            panic!("writing to stdout: {e}");
        }
    };
}

/// `eprintln!` that cannot panic: a message to a closed stderr
/// (`brittle run 2>&-`) is dropped, and the exit status still tells.
macro_rules! complain {
    ($($arg:tt)*) => {
        let _ = writeln!(std::io::stderr(), $($arg)*);
    };
}

#[derive(Parser)]
#[command(
    name = "brittle",
    version,
    about = "Fragmentation of a brittle disc by a projectile: 2D polygon–beam DEM (Behera, Kun, McNamara, Herrmann). Units: cgs."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// One impact simulation. With no flags: the paper's set-up (R = 20 cm,
    /// E_0 = 1.6e8 erg, seed 1).
    Run(RunArgs),
    /// Many runs (radii × energies × seeds) in parallel, resumable: start the
    /// same command again to finish what is missing.
    Sweep(SweepArgs),
    /// The paper's statistics and figures from a sweep folder: DIR/analysis/
    /// (summary.json, report.md, Figs. 3–9 as PNG, SVG and CSV).
    Analyze(AnalyzeArgs),
    /// Whether sweeps made with another setting (a time step, a build, an
    /// option) agree with a reference sweep of the same plan: per energy,
    /// paired Wilcoxon tests by seed and a KS test of the fragment masses,
    /// Holm-corrected; E_c, β and τ side by side with their intervals.
    /// Writes compare.md, tests.csv and fig_mmax_m2.{png,svg,csv}.
    Compare(CompareArgs),
    /// Pictures from a finished run's snapshots: numbered PNG frames
    /// (`RUN/frames/`, for ffmpeg) and/or an animated GIF (`RUN/animation.gif`).
    Render(RenderArgs),
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct SweepArgs {
    /// Sweep folder: DIR/runs/<run>/, DIR/runs.csv, DIR/plan.toml (the latest
    /// command's plan). Runs already finished there are kept (the sweep resumes
    /// or extends); one made with a different configuration is refused (exit 2).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// A TOML plan (keys radii, energies or speeds or strain_rates, seeds, scale_energy_with_mass, reference_radius, [[limits]], [config]); flags override it.
    #[arg(long, value_name = "FILE")]
    plan: Option<PathBuf>,
    /// A named plan: `paper` (R = 20, 30 cm; 14 energies 0.5–6e8 erg dense near 1.6e8, scaled by (R/20)²; 20 seeds),
    /// `scaling` (the same specific energies at R = 10, 15, 20, 30, 40, 60 cm; 20 seeds, 10 at R = 40,
    /// 6 at R = 60 and there only 1.2–2.4e8 erg × (R/20)²) or `quick` (R = 10 cm, 6 energies, 3 seeds, 3 ms: a smoke test).
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
    /// Disc radii in cm.
    #[arg(long, value_name = "CM,CM,...", value_delimiter = ',')]
    radii: Vec<f64>,
    /// Projectile energies in erg.
    #[arg(long, value_name = "ERG,ERG,...", value_delimiter = ',')]
    energies: Vec<f64>,
    /// Energies as a range MIN:MAX:N (linear) or MIN:MAX:N:log, in erg.
    #[arg(long, value_name = "RANGE")]
    energy_range: Option<String>,
    /// Instead of energies: speeds in cm/s, the plate's `impact_speed` or the
    /// collision's `collision_speed` (E_0 then follows run by run from m_tot;
    /// run folders R<radius>_v<speed>_seed<seed>, _V<speed>_ for a collision).
    #[arg(long, value_name = "CM/S,CM/S,...", value_delimiter = ',')]
    speeds: Vec<f64>,
    /// Instead of energies: the explosion's strain rates `strain_rate` in 1/s
    /// (run folders R<radius>_rate<ε̇>_seed<seed>).
    #[arg(long, value_name = "1/S,1/S,...", value_delimiter = ',')]
    strain_rates: Vec<f64>,
    /// Seeds 1..=N.
    #[arg(long, value_name = "N")]
    seeds: Option<u64>,
    /// Explicit seeds.
    #[arg(long, value_name = "S,S,...", value_delimiter = ',')]
    seed_list: Vec<u64>,
    /// Scale every energy by (R/R₀)² (R₀ the first radius): the same specific energies for every radius.
    #[arg(long)]
    scale_energy_with_mass: bool,
    /// With energy scaling: the radius R₀ in cm the energies are given for
    /// [default: the first radius; 20 for `--preset paper`].
    #[arg(long, value_name = "CM")]
    reference_radius: Option<f64>,
    /// TOML configuration shared by all runs.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Override any configuration key for the whole sweep (TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Runs at once [default: all cores]. Results do not depend on it.
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Worker threads per run (the sweep's parallelism is its runs; results do not depend on it).
    #[arg(long, value_name = "N", default_value_t = 1)]
    threads: usize,
    /// Run only part K of N of the sweep (e.g. one task of a cluster job array).
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Lean run folders: only config.toml, summary.json and fragments.csv
    /// (what `brittle analyze` reads; ~10–150 kB a run instead of ~2 MB).
    #[arg(long)]
    lean: bool,
    /// Each run writes a checkpoint every DT seconds of simulated time; a sweep started again
    /// goes on with its killed runs from their last checkpoints (see `brittle run --checkpoint-every`).
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    checkpoint_every: Option<f64>,
    /// Run nothing: print how many of the sweep's runs are finished in --out,
    /// per radius, and estimate the time the rest takes (from the finished
    /// runs' wall times; by R³ for a radius with none yet). Writes nothing.
    #[arg(long)]
    status: bool,
    /// Add runs to a sweep folder even though this build's arithmetic
    /// differs from that of the runs already there (DIR/fingerprint.toml
    /// records both). Without it such a sweep is refused (exit 2): its runs
    /// would not be comparable bit for bit with the folder's.
    #[arg(long)]
    allow_mixed_builds: bool,
    /// Find E_c by itself: the energies are a coarse grid, then energies are
    /// added around the peaks of m_2/m_tot and M2/M1 (and seeds where the
    /// scatter is largest), round by round, until each peak's 95% bootstrap
    /// interval is within ±--locate-width of it or --locate-max-runs runs are
    /// spent at a radius. The plan's [locate] table, or its defaults when the
    /// plan has none. The rounds are a pure function of the finished runs
    /// (a killed or sharded locate takes the same decisions); DIR/locate.toml
    /// records them.
    #[arg(long)]
    locate: bool,
    /// The locate's goal: each peak's 95% interval within ± this fraction of
    /// its estimate [default: 0.05]. Implies --locate.
    #[arg(long, value_name = "FRACTION")]
    locate_width: Option<f64>,
    /// The locate's budget: at most N runs per radius, the grid's included
    /// [default: 400]. Implies --locate.
    #[arg(long, value_name = "N")]
    locate_max_runs: Option<usize>,
    /// The locate's estimate of each peak's position: the least-squares
    /// parabola in ln E_0 through the top above half its maximum (`fit`),
    /// the three-point parabola (`parabola`, analyze's default) or the centre
    /// of the top (`top-centre`) [default: fit]. Implies --locate.
    #[arg(long, value_enum, value_name = "ESTIMATOR")]
    locate_estimator: Option<EcArg>,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct AnalyzeArgs {
    /// The sweep folder (runs/ inside it; runs.csv is rebuilt from them).
    dir: PathBuf,
    /// How E_c is located on m_2(E_0) for β, τ and the figures at E_c: the
    /// parabola through the top three points (the paper's reading), the
    /// centre of the top of the curve (above 3/4 of its maximum), which a flat
    /// top does not throw about, or the least-squares parabola in ln E_0
    /// through every point of the top above half its maximum (the estimate
    /// that narrows on a fine grid of many runs). All three are reported.
    #[arg(long, value_enum, default_value_t = EcArg::Parabola)]
    ec: EcArg,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct CompareArgs {
    /// The reference sweep folder.
    reference: PathBuf,
    /// The sweep folders to compare with it; runs are paired by radius,
    /// energy and seed (those in both).
    #[arg(required = true)]
    others: Vec<PathBuf>,
    /// Output folder [default: FIRST_OTHER/compare].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Family-wise significance level α of the Holm-corrected tests, in (0, 1).
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
}

/// `--ec` values.
#[derive(Clone, Copy, ValueEnum)]
enum EcArg {
    Parabola,
    TopCentre,
    Fit,
}

impl EcArg {
    fn estimator(self) -> EcEstimator {
        match self {
            EcArg::Parabola => EcEstimator::Parabola,
            EcArg::TopCentre => EcEstimator::TopCentre,
            EcArg::Fit => EcEstimator::Fit,
        }
    }
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct RenderArgs {
    /// The run folder (made with --snapshots or --snapshot-every).
    run: PathBuf,
    /// Write RUN/animation.gif.
    #[arg(long)]
    gif: bool,
    /// Write RUN/frames/frame_NNNN.png (the default when --gif is absent).
    #[arg(long)]
    frames: bool,
    /// Also write SVG frames.
    #[arg(long)]
    svg: bool,
    /// GIF frame duration in hundredths of a second.
    #[arg(long, default_value_t = 10, value_name = "CS")]
    delay: u16,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct RunArgs {
    /// TOML configuration; every key of `brittle run --print-config` may appear; flags override it.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Disc radius R in cm [default: 20].
    #[arg(long, value_name = "CM", allow_hyphen_values = true)]
    radius: Option<f64>,
    /// Projectile energy E_0 in erg [default: 1.6e8].
    #[arg(long, value_name = "ERG", allow_hyphen_values = true)]
    energy: Option<f64>,
    /// Random seed of the lattice [default: 1].
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Simulated time in s [default: the stop rule: ≥ 5e-4 s/cm × R and 4 ms without a break].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Run folder [default: runs/R<radius>_E<energy>_seed<seed>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Replace an existing run folder (only a run folder: anything in it that
    /// a run does not write, a file of yours, a sweep's runs/, is refused).
    #[arg(long)]
    force: bool,
    /// Override any configuration key, e.g. `--set damping_ratio=0.3 --set beam_model="timoshenko"` (TOML values).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Print the fully resolved configuration (every key, its value) and exit.
    #[arg(long)]
    print_config: bool,
    /// Snapshots at these simulated times in s, e.g. 0.25e-3,1.5e-3,2.25e-3,5.4e-3 (the paper's Fig. 1a–d):
    /// snapshots/snapshot_NNNN.png (strain of every intact beam) and snapshots/states.csv.
    #[arg(
        long,
        value_name = "S,S,...",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    snapshots: Vec<f64>,
    /// A snapshot every DT seconds from t = 0.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    snapshot_every: Option<f64>,
    /// Also write SVG snapshots.
    #[arg(long)]
    svg: bool,
    /// Write a ParaView time series, vtk/series.pvd, at the snapshot times (every 2.5e-4 s if none are given).
    #[arg(long)]
    vtk: bool,
    /// Worker threads of the time step [default: all cores]. Results are bit-identical for any number.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Crack classes: radial within this angle of the line from the impact point, transverse within it of perpendicular (degrees).
    #[arg(
        long,
        default_value_t = 30.0,
        value_name = "DEG",
        allow_hyphen_values = true
    )]
    crack_angle_deg: f64,
    /// Crack paths: broken sides within this distance of the impact point are the
    /// comminution zone, counted apart (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().zone_radius, allow_hyphen_values = true)]
    crack_zone: f64,
    /// Crack paths: a path goes on through a junction along the branch that turns least,
    /// if by at most this (degrees).
    #[arg(long, value_name = "DEG", default_value_t = PathOptions::default().max_turn_deg, allow_hyphen_values = true)]
    crack_turn_deg: f64,
    /// Crack paths: shorter paths (along the path) are not counted (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().min_length, allow_hyphen_values = true)]
    crack_min_length: f64,
    /// Crack paths: a branch's direction at a junction is taken over this length of it (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().direction_length, allow_hyphen_values = true)]
    crack_direction_length: f64,
    /// Write a checkpoint every DT seconds of simulated time (to .checkpoint in the run's
    /// temporary folder). If the process dies, the same command, a sweep, or --resume
    /// goes on from the last one, and the run folder comes out byte-identical.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    checkpoint_every: Option<f64>,
    /// Go on with the killed run of folder DIR (or of its temporary .DIR.tmp-PID) from its
    /// last checkpoint, with the configuration and outputs it was started with.
    #[arg(
        long,
        value_name = "DIR",
        conflicts_with_all = ["config", "radius", "energy", "seed", "duration", "out", "force", "set",
                              "print_config", "snapshots", "snapshot_every", "svg", "vtk", "crack_angle_deg",
                              "crack_zone", "crack_turn_deg", "crack_min_length", "crack_direction_length"]
    )]
    resume: Option<PathBuf>,
}

/// The configuration of `--config FILE`, or `default` without one.
fn load_config(config: Option<&PathBuf>, default: Config) -> Result<Config, RunError> {
    match config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                RunError::Input(format!(
                    "invalid `--config` = {}: must be a readable TOML file ({e})",
                    path.display()
                ))
            })?;
            let cfg = Config::from_toml(&text).map_err(|e| {
                RunError::Input(format!(
                    "in {}: {}",
                    path.display(),
                    brittle::config::plain_words(&e.to_string())
                ))
            })?;
            // A run folder's config.toml from before a key existed meant
            // that key's only choice then; as input it takes today's default.
            let missing = brittle::config::undated_keys(&text);
            if let Some(note) =
                brittle::config::dated_keys_note(&missing, |k, v| format!("--set {k}=\"{v}\""))
            {
                complain!("note: {}: {note}", path.display());
            }
            Ok(cfg)
        }
        None => Ok(default),
    }
}

/// `cfg` with every `--set KEY=VALUE` applied in order.
fn apply_sets(mut cfg: Config, sets: &[String]) -> Result<Config, RunError> {
    for kv in sets {
        let (k, v) = kv
            .split_once('=')
            .filter(|(k, _)| !k.trim().is_empty())
            .ok_or_else(|| {
                RunError::Input(format!(
                    "invalid `--set` = {kv}: must be KEY=VALUE, KEY a configuration key"
                ))
            })?;
        let value: toml::Value = format!("v = {v}")
            .parse::<toml::Table>()
            .ok()
            .and_then(|mut t| t.remove("v"))
            .ok_or_else(|| RunError::Input(format!("invalid `--set {k}` = {v}: must be a TOML value (quote strings: \"timoshenko\")")))?;
        cfg = cfg.with_key(k.trim(), Some(value)).map_err(|e| {
            RunError::Input(format!(
                "invalid `--set {kv}`: {}",
                brittle::config::plain_words(e.message())
            ))
        })?;
    }
    Ok(cfg)
}

fn resolve(args: &RunArgs) -> Result<Config, RunError> {
    let mut cfg = apply_sets(
        load_config(args.config.as_ref(), Config::default())?,
        &args.set,
    )?;
    if let Some(v) = args.radius {
        cfg.radius = v;
    }
    if let Some(v) = args.energy {
        cfg.energy = v;
    }
    if let Some(v) = args.seed {
        cfg.seed = v;
    }
    if let Some(v) = args.duration {
        cfg.duration = Some(v);
    }
    cfg.validate().map_err(|e| {
        let flag = match e.key.as_str() {
            k @ ("radius" | "energy" | "seed" | "duration") => format!(" (--{k})"),
            _ => String::new(),
        };
        RunError::Input(format!(
            "invalid `{}`{flag} = {}: must be {}",
            e.key, e.value, e.allowed
        ))
    })?;
    Ok(cfg)
}

fn progress_bar(total_steps: u64) -> ProgressBar {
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

fn cmd_run(args: RunArgs) -> Result<(), RunError> {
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
    print_run_summary(&out, &summary?);
    Ok(())
}

/// What `brittle run` runs: the configuration, the folder and the options,
/// from a checkpoint (`--resume`) or from the flags; `None` when
/// `--print-config` printed the configuration instead.
fn run_inputs(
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
fn print_run_summary(out: &Path, s: &brittle::output::Summary) {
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
}

fn cmd_compare(args: CompareArgs) -> Result<(), RunError> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(RunError::Usage(brittle::config::ConfigError {
            key: "--alpha".into(),
            value: args.alpha.to_string(),
            allowed: "a level in (0, 1)".into(),
        }));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.others[0].join("compare"));
    let comparisons =
        brittle::analysis::compare::compare(&args.reference, &args.others, &out, args.alpha)?;
    for c in &comparisons {
        say!(
            "{} against {}: {} of {} tests reject at a family-wise {} (Holm)",
            c.other,
            c.reference,
            c.rejected,
            c.tests.len(),
            c.alpha
        );
        for r in &c.radii {
            let overlaps: Vec<String> = r
                .quantities
                .iter()
                .map(|q| {
                    let o = match q.overlap() {
                        Some(true) => "overlap",
                        Some(false) => "DISJOINT",
                        None => "n/a",
                    };
                    format!("{} {o}", q.name)
                })
                .collect();
            say!(
                "  R = {} cm, {} pairs: {}; run time {:.2} h vs {:.2} h",
                r.radius,
                r.pairs,
                overlaps.join(", "),
                r.wall_seconds.0 / 3600.0,
                r.wall_seconds.1 / 3600.0
            );
        }
    }
    say!("report          {}", out.join("compare.md").display());
    Ok(())
}

fn cmd_analyze(args: AnalyzeArgs) -> Result<(), RunError> {
    let ec_from = args.ec.estimator();
    let a = brittle::analysis::analyze(&args.dir, ec_from)?;
    let planned = match a.n_planned {
        Some(n) if n > a.n_runs => format!(" of {n} planned (unfinished sweep: interim figures)"),
        _ => String::new(),
    };
    say!(
        "analysed        {} runs{planned}; {}",
        a.n_runs,
        args.dir.join("analysis").display()
    );
    for r in &a.radii {
        let erg = |i: Option<brittle::analysis::Interval>| {
            i.map_or("—".to_string(), |e| format!("{:.3e} erg", e.value))
        };
        let ec = format!(
            "{} (parabola), {} (centre of the top), {} (fit of the top)",
            erg(r.ec_m2.parabola),
            erg(r.ec_m2.top_centre),
            erg(r.ec_m2.fit)
        );
        let beta = r
            .beta
            .map_or("—".to_string(), |b| format!("{:.2}", b.value));
        let tau = r
            .tau_mle
            .map_or("—".to_string(), |t| format!("{:.2}", t.value));
        let edge = r
            .ec_caveat()
            .map_or(String::new(), |why| format!(" ({why})"));
        let flat = r.m2_flat_top().map_or(String::new(), |(lo, hi)| {
            format!("; m_2 flat within its errors over {lo:.3e}–{hi:.3e} erg")
        });
        say!(
            "R = {:>5} cm    E_c {ec}{edge}, β {beta}, τ (MLE) {tau}{flat}",
            r.radius
        );
    }
    if let Some(fs) = &a.finite_size {
        for (o, name) in [(&fs.m2_frac, "m_2/m_tot"), (&fs.m2_over_m1, "M2/M1")] {
            let exp = |l: &Option<brittle::analysis::scaling::PowerLaw>| {
                l.map_or("—".to_string(), |l| format!("R^{:.2}", l.exponent.value))
            };
            let collapse = o.collapse.map_or("no collapse".to_string(), |c| {
                format!(
                    "collapse a {:.2}, b {:.2}, e_c^∞ {:.3e} erg/g, spread {:.2}{}",
                    c.a.value,
                    c.b.value,
                    c.e_c_inf.value,
                    c.spread,
                    if c.at_search_edge {
                        " (at the search edge)"
                    } else {
                        ""
                    }
                )
            });
            say!(
                "finite size     {name}: height {}, width {}, {collapse}",
                exp(&o.height_law),
                exp(&o.width_law)
            );
        }
    }
    Ok(())
}

fn cmd_render(args: RenderArgs) -> Result<(), RunError> {
    let opts = RenderOptions {
        gif: args.gif,
        frames: args.frames || !args.gif,
        svg: args.svg,
        gif_delay: args.delay,
    };
    let written = render(&args.run, &opts)?;
    let frames = written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .count();
    if frames > 0 {
        say!("{frames} frames in {}", args.run.join("frames").display());
    }
    for gif in written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "gif"))
    {
        say!("{}", gif.display());
    }
    Ok(())
}

fn resolve_plan(args: &SweepArgs) -> Result<Plan, RunError> {
    let mut plan = Plan::from_source(args.plan.as_deref(), args.preset.as_deref())?;
    plan.config = apply_sets(load_config(args.config.as_ref(), plan.config)?, &args.set)?;
    plan.with_changes(&PlanChanges {
        radii: args.radii.clone(),
        energies: args.energies.clone(),
        energy_range: args.energy_range.clone(),
        speeds: args.speeds.clone(),
        strain_rates: args.strain_rates.clone(),
        seed_count: args.seeds,
        seeds: args.seed_list.clone(),
        scale_energy_with_mass: args.scale_energy_with_mass,
        reference_radius: args.reference_radius,
        locate: args.locate,
        locate_width: args.locate_width,
        locate_max_runs: args.locate_max_runs,
        locate_estimator: args.locate_estimator.map(EcArg::estimator),
    })
}

/// The `sweep --status` report.
fn print_status(status: &[brittle::sweep::RadiusStatus], out: &Path, workers: usize) {
    use brittle::sweep::human_duration;
    say!("sweep folder    {}", out.display());
    let (mut planned, mut finished) = (0, 0);
    for s in status {
        let ran = if s.finished > 0 {
            format!(" ({} of run time)", human_duration(s.wall_seconds))
        } else {
            String::new()
        };
        let rest = match s.seconds_left {
            _ if s.finished == s.planned => String::new(),
            Some(t) => format!(
                "; {} left, ≈ {} of run time{}",
                s.planned - s.finished,
                human_duration(t),
                if s.finished == 0 {
                    " (scaled by R³)"
                } else {
                    ""
                }
            ),
            None => format!("; {} left", s.planned - s.finished),
        };
        let label = format!("R = {} cm", s.radius);
        say!(
            "{label:<16}{} of {} runs finished{ran}{rest}",
            s.finished,
            s.planned
        );
        for d in &s.damaged {
            say!("                damaged, not finished (a sweep runs it again): {d}");
        }
        planned += s.planned;
        finished += s.finished;
    }
    let left = brittle::sweep::time_left(status, 1).zip(brittle::sweep::time_left(status, workers));
    match left {
        Some((run_time, wall)) if finished < planned => say!(
            "all             {finished} of {planned}; ≈ {} of run time, ≈ {} with {workers} at once (--jobs)",
            human_duration(run_time),
            human_duration(wall)
        ),
        _ => say!("all             {finished} of {planned}"),
    }
}

/// The `sweep --status` line on the folder's arithmetic.
fn print_fingerprint(check: &brittle::sweep::FingerprintCheck) {
    use brittle::sweep::FingerprintCheck::*;
    match check {
        Same(mine) => {
            say!("arithmetic      {mine}: this build's, the same as the folder's runs")
        }
        Differs(mine, rec) => say!(
            "arithmetic      this build's {mine} DIFFERS from the folder's {} (brittle {}): \
             a sweep here is refused without --allow-mixed-builds",
            rec.arithmetic,
            rec.version
        ),
        Unrecorded(mine) => {
            say!("arithmetic      {mine} (this build's); the folder records none yet")
        }
    }
}

/// What became of a sweep's run, in the words of its progress line.
fn outcome_text(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Ran => "done".to_string(),
        Outcome::Resumed(t) => format!(
            "done (went on from its checkpoint at t = {:.4} ms)",
            t * 1e3
        ),
        Outcome::Redone(why) => format!("done again (its folder was damaged: {why})"),
        Outcome::Skipped => "already finished".to_string(),
        Outcome::Busy => "running in another process, left to it".to_string(),
        Outcome::Failed(e) => format!("FAILED: {e}"),
    }
}

/// The `sweep --status` report of a locate: per radius, its round, the
/// peaks' intervals against the goal, and what it runs next.
fn print_locate_status(
    plan: &Plan,
    locations: &[brittle::sweep::locate::Location],
    out: &Path,
    workers: usize,
) {
    use brittle::sweep::human_duration;
    let goal = plan.locate.as_ref().map_or(0.0, |l| l.width);
    say!("sweep folder    {}", out.display());
    let all: Vec<brittle::sweep::Job> = locations
        .iter()
        .flat_map(|l| l.rounds.iter().flat_map(|r| r.jobs(l.radius)))
        .collect();
    let status = brittle::sweep::status(&all, out, brittle::sweep::Check::Summary);
    for l in locations {
        let round = l.rounds.len() - 1;
        let why = &l.rounds[round].why;
        say!(
            "{:<16}round {round} ({why}); {} of at most {} runs spent",
            format!("R = {} cm", l.radius),
            l.spent,
            l.budget
        );
        for p in &l.peaks {
            let line = match (p.ec, p.half_width) {
                (Some(i), Some(w)) => format!(
                    "E_c = {:.4e} erg [{:.4e}, {:.4e}], ±{:.1}% (goal ±{:.1}%){}",
                    i.value,
                    i.lo.unwrap_or(f64::NAN),
                    i.hi.unwrap_or(f64::NAN),
                    100.0 * w,
                    100.0 * goal,
                    match (p.narrow, p.grid_fine) {
                        (true, _) => ": located",
                        (false, false) => ": the grid around it still coarse",
                        (false, true) => "",
                    }
                ),
                _ => "not located yet".into(),
            };
            say!("                {:<10} {line}", p.observable.label());
        }
        match &l.done {
            Some(why) => say!("                done: {why}"),
            None => {
                let mut energies: Vec<f64> = l.pending.iter().map(|j| j.value).collect();
                energies.dedup();
                let list: Vec<String> = energies.iter().map(|e| format!("{e:e}")).collect();
                let left = status
                    .iter()
                    .find(|s| s.radius == l.radius)
                    .and_then(|s| s.seconds_left)
                    .map_or(String::new(), |t| {
                        format!(", ≈ {} of run time", human_duration(t))
                    });
                say!(
                    "                next: {} runs of this round at {} erg{left}",
                    l.pending.len(),
                    list.join(", ")
                );
            }
        }
    }
    let left = brittle::sweep::time_left(&status, workers);
    if let Some(t) = left.filter(|_| locations.iter().any(|l| l.done.is_none())) {
        say!(
            "this round      ≈ {} with {workers} at once (--jobs); later rounds are decided by its results",
            human_duration(t)
        );
    }
}

/// `brittle sweep` with a `[locate]`: round by round until E_c is located.
fn cmd_locate(
    args: &SweepArgs,
    plan: &Plan,
    workers: usize,
    run_opts: &RunOptions,
) -> Result<(), RunError> {
    use brittle::sweep::locate::{Location, locate_sweep, locations};
    let locate = plan.locate.as_ref().expect("a locate plan");
    if args.status {
        print_locate_status(
            plan,
            &locations(plan, locate, &args.out),
            &args.out,
            workers,
        );
        print_fingerprint(&brittle::sweep::fingerprint_check(plan, &args.out)?);
        return Ok(());
    }
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let terminal = std::io::stderr().is_terminal();
    // A run held by another process is named once, not at every look.
    let told_busy = std::sync::Mutex::new(Vec::<String>::new());
    let report = |job: &brittle::sweep::Job, outcome: &Outcome, done: usize, total: usize| {
        if matches!(outcome, Outcome::Busy) {
            let mut told = told_busy.lock().expect("no worker panicked");
            if told.contains(&job.name()) {
                return;
            }
            told.push(job.name());
        }
        if terminal {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            bar.set_message(format!("{} {}", job.name(), outcome_text(outcome)));
        } else {
            complain!("[{done}/{total}] {} {}", job.name(), outcome_text(outcome));
        }
    };
    let on_round = |locations: &[Location]| {
        for l in locations.iter().filter(|l| !l.pending.is_empty()) {
            let round = l.rounds.len() - 1;
            let text = format!(
                "R = {} cm, round {round}: {} runs ({})",
                l.radius,
                l.pending.len(),
                l.rounds[round].why
            );
            if terminal {
                bar.println(text);
            } else {
                complain!("{text}");
            }
        }
    };
    let located = locate_sweep(
        plan,
        &args.out,
        workers,
        run_opts,
        args.shard,
        args.allow_mixed_builds,
        &report,
        &on_round,
    )?;
    bar.finish_and_clear();
    print_locate_status(plan, &located.locations, &args.out, workers);
    say!(
        "locate.toml     {}",
        args.out.join(brittle::sweep::locate::LOCATE_FILE).display()
    );
    let failed: Vec<_> = located
        .outcomes
        .iter()
        .filter(|(_, o)| matches!(o, Outcome::Failed(_)))
        .collect();
    for (job, o) in &failed {
        if let Outcome::Failed(e) = o {
            complain!("failed: {}: {e}", job.name());
        }
    }
    if !failed.is_empty() {
        // Every failure a locate goes on past is a blow-up (others stop it).
        return Err(RunError::RunsFailed {
            failed: failed.len(),
            blow_ups: true,
        });
    }
    Ok(())
}

fn cmd_sweep(args: SweepArgs) -> Result<(), RunError> {
    let plan = resolve_plan(&args)?;
    let mut jobs = plan.jobs();
    if let Some(shard) = args.shard {
        jobs = shard.select(jobs);
    }
    let workers = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if workers == 0 {
        return Err(RunError::Usage(brittle::config::ConfigError {
            key: "--jobs".into(),
            value: "0".into(),
            allowed: "at least 1".into(),
        }));
    }
    let run_opts = RunOptions {
        threads: args.threads,
        lean: args.lean,
        checkpoint_every: args.checkpoint_every,
        ..RunOptions::default()
    };
    run_opts.validate()?;
    if plan.locate.is_some() {
        return cmd_locate(&args, &plan, workers, &run_opts);
    }
    if args.status {
        plan.validate()?;
        print_status(
            &brittle::sweep::status(&jobs, &args.out, brittle::sweep::Check::Whole),
            &args.out,
            workers,
        );
        print_fingerprint(&brittle::sweep::fingerprint_check(&plan, &args.out)?);
        return Ok(());
    }
    let bar = ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let terminal = std::io::stderr().is_terminal();
    // Our own estimate, not indicatif's (which would take the runs found
    // finished at the start for speed): `--status`'s, from the median run
    // time of the folder's runs, renewed as each run finishes.
    let report = |job: &brittle::sweep::Job, outcome: &Outcome, done: usize, total: usize| {
        let what = outcome_text(outcome);
        let left = match outcome {
            Outcome::Ran | Outcome::Resumed(_) | Outcome::Redone(_) if done < total => {
                brittle::sweep::time_left(
                    &brittle::sweep::status(&jobs, &args.out, brittle::sweep::Check::Summary),
                    workers,
                )
            }
            _ => None,
        };
        let left = match left {
            Some(t) => format!(" (about {} left)", brittle::sweep::human_duration(t)),
            None => String::new(),
        };
        if terminal {
            bar.set_position(done as u64);
            bar.set_message(format!("{} {what}{left}", job.name()));
        } else {
            // A closed stderr (its reader gone) must not stop the sweep.
            complain!("[{done}/{total}] {} {what}{left}", job.name());
        }
    };
    let outcomes = sweep(
        &plan,
        &jobs,
        &args.out,
        workers,
        &run_opts,
        args.allow_mixed_builds,
        &report,
    )?;
    bar.finish_and_clear();
    let failed: Vec<_> = jobs
        .iter()
        .zip(&outcomes)
        .filter(|(_, o)| matches!(o, Outcome::Failed(_)))
        .collect();
    let count = |f: fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
    let ran = count(|o| matches!(o, Outcome::Ran | Outcome::Resumed(_) | Outcome::Redone(_)));
    let busy = count(|o| matches!(o, Outcome::Busy));
    say!("sweep folder    {}", args.out.display());
    say!(
        "runs            {} in this sweep: {ran} run now, {} already finished, {busy} running in \
         another process, {} failed",
        jobs.len(),
        jobs.len() - ran - busy - failed.len(),
        failed.len()
    );
    say!(
        "runs.csv        {} finished runs",
        brittle::sweep::finished_runs(&args.out).map_or(0, |r| r.len())
    );
    for (job, o) in &failed {
        if let Outcome::Failed(e) = o {
            complain!("failed: {}: {e}", job.name());
        }
    }
    if !failed.is_empty() {
        // 3 when every failure was a numerical blow-up (recorded in runs.csv).
        let blow_ups = failed
            .iter()
            .all(|(_, o)| matches!(o, Outcome::Failed(RunError::BlowUp(_))));
        return Err(RunError::RunsFailed {
            failed: failed.len(),
            blow_ups,
        });
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => cmd_run(args),
        Command::Render(args) => cmd_render(args),
        Command::Sweep(args) => cmd_sweep(args),
        Command::Analyze(args) => cmd_analyze(args),
        Command::Compare(args) => cmd_compare(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            complain!("error: {e}");
            ExitCode::from(e.exit_status())
        }
    }
}
