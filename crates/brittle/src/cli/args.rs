//! The command line's flags and subcommands (clap): every flag with its unit
//! and default, as `brittle <command> --help` prints them.

use brittle::analysis::{EcEstimator, Resampling};
use brittle::cracks::paths::PathOptions;
use brittle::sweep::Shard;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "brittle",
    version,
    about = "Fragmentation of a brittle disc by a projectile: 2D polygon–beam DEM (Behera, Kun, McNamara, Herrmann). Units: cgs."
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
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
    /// The lattice as an elastic material: E, ν, shear and bulk moduli and
    /// wave speeds in plane stress over seeds, from a static solve of each
    /// specimen (sides open: beams only, as in tension; pressed: beams and
    /// contact beds, as in compression), means with 95% bootstrap intervals.
    Material(MaterialArgs),
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct MaterialArgs {
    /// TOML configuration (the run's keys; the lattice and material ones
    /// matter: radius, cell_size, disorder, beam_modulus, grain_modulus,
    /// density, thickness, beam_model, ...).
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<PathBuf>,
    /// The specimen's radius R (cm) [default: the configuration's, 20].
    #[arg(long, value_name = "CM", allow_hyphen_values = true)]
    pub(crate) radius: Option<f64>,
    /// Seeds 1..=N, one specimen each.
    #[arg(long, value_name = "N", default_value_t = 10)]
    pub(crate) seeds: u64,
    /// Override one configuration key (TOML value), repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// Also write the result as JSON to FILE (refused if it exists, unless --force).
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Replace an existing --json file.
    #[arg(long)]
    pub(crate) force: bool,
    /// The inverse: the beam modulus E_b (and the contact modulus E_p, by
    /// the same factor) that give this Young's modulus E in tension (Ba).
    /// The lattice's C is proportional to the moduli at a fixed E_p/E_b, so
    /// ν and the pressed/open ratio stay as measured.
    #[arg(long, value_name = "BA")]
    pub(crate) target_young: Option<f64>,
    /// The inverse of the strength: strain_max and theta_max, scaled
    /// together, that give this direct tensile strength σ_t (Ba), measured
    /// by a tension test of each seed (the configuration's rectangle, or a
    /// 20 × 10 cm one; grips at platen_speed, or 5 cm/s). σ_t is
    /// proportional to the two thresholds together (docs/MATERIAL.md); with
    /// --target-young too, at the moduli that give that E.
    #[arg(long, value_name = "BA")]
    pub(crate) target_strength: Option<f64>,
    /// Also measure the strengths (Ba) by platen tests of each seed, run to
    /// failure: direct tension and uniaxial compression of the
    /// configuration's rectangle (or a 20 × 10 cm one of its lattice), and
    /// the Brazilian test of its disc (or of an R = 20 cm one); platens or
    /// grips at platen_speed, or 5 cm/s. Tens of seconds a seed for the
    /// Brazilian test of an R = 20 cm disc.
    #[arg(long)]
    pub(crate) strengths: bool,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct SweepArgs {
    /// Sweep folder: DIR/runs/<run>/, DIR/runs.csv, DIR/plan.toml (the latest
    /// command's plan). Runs already finished there are kept (the sweep resumes
    /// or extends); one made with a different configuration is refused (exit 2).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: PathBuf,
    /// A TOML plan (keys radii, energies or speeds or strain_rates, seeds, scale_energy_with_mass, reference_radius, [[limits]], [config]); flags override it.
    #[arg(long, value_name = "FILE")]
    pub(crate) plan: Option<PathBuf>,
    /// A named plan: `paper` (R = 20, 30 cm; 14 energies 0.5–6e8 erg dense near 1.6e8, scaled by (R/20)²; 20 seeds),
    /// `scaling` (the same specific energies at R = 10, 15, 20, 30, 40, 60 cm; 20 seeds, 10 at R = 40,
    /// 6 at R = 60 and there only 1.2–2.4e8 erg × (R/20)²) or `quick` (R = 10 cm, 6 energies, 3 seeds, 3 ms: a smoke test).
    #[arg(long, value_name = "NAME")]
    pub(crate) preset: Option<String>,
    /// Disc radii in cm.
    #[arg(long, value_name = "CM,CM,...", value_delimiter = ',')]
    pub(crate) radii: Vec<f64>,
    /// Projectile energies in erg.
    #[arg(long, value_name = "ERG,ERG,...", value_delimiter = ',')]
    pub(crate) energies: Vec<f64>,
    /// Energies as a range MIN:MAX:N (linear) or MIN:MAX:N:log, in erg.
    #[arg(long, value_name = "RANGE")]
    pub(crate) energy_range: Option<String>,
    /// Instead of energies: speeds in cm/s, the plate's `impact_speed` or the
    /// collision's `collision_speed` (E_0 then follows run by run from m_tot;
    /// run folders R<radius>_v<speed>_seed<seed>, _V<speed>_ for a collision).
    #[arg(long, value_name = "CM/S,CM/S,...", value_delimiter = ',')]
    pub(crate) speeds: Vec<f64>,
    /// Instead of energies: the explosion's strain rates `strain_rate` in 1/s
    /// (run folders R<radius>_rate<ε̇>_seed<seed>).
    #[arg(long, value_name = "1/S,1/S,...", value_delimiter = ',')]
    pub(crate) strain_rates: Vec<f64>,
    /// Seeds 1..=N.
    #[arg(long, value_name = "N")]
    pub(crate) seeds: Option<u64>,
    /// Explicit seeds.
    #[arg(long, value_name = "S,S,...", value_delimiter = ',')]
    pub(crate) seed_list: Vec<u64>,
    /// Scale every energy by (R/R₀)² (R₀ the first radius): the same specific energies for every radius.
    #[arg(long)]
    pub(crate) scale_energy_with_mass: bool,
    /// With energy scaling: the radius R₀ in cm the energies are given for
    /// [default: the first radius; 20 for `--preset paper`].
    #[arg(long, value_name = "CM")]
    pub(crate) reference_radius: Option<f64>,
    /// TOML configuration shared by all runs.
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<PathBuf>,
    /// Override any configuration key for the whole sweep (TOML value).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// Runs at once [default: all cores]. Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub(crate) jobs: Option<usize>,
    /// Worker threads per run (the sweep's parallelism is its runs; results do not depend on it).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub(crate) threads: usize,
    /// Run only part K of N of the sweep (e.g. one task of a cluster job array).
    #[arg(long, value_name = "K/N")]
    pub(crate) shard: Option<Shard>,
    /// Lean run folders: only config.toml, summary.json and fragments.csv
    /// (what `brittle analyze` reads; ~10–150 kB a run instead of ~2 MB).
    #[arg(long)]
    pub(crate) lean: bool,
    /// Each run writes a checkpoint every DT seconds of simulated time; a sweep started again
    /// goes on with its killed runs from their last checkpoints (see `brittle run --checkpoint-every`).
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub(crate) checkpoint_every: Option<f64>,
    /// Run nothing: print how many of the sweep's runs are finished in --out,
    /// per radius, and estimate the time the rest takes (from the finished
    /// runs' wall times; by R³ for a radius with none yet). Writes nothing.
    #[arg(long)]
    pub(crate) status: bool,
    /// Add runs to a sweep folder even though this build's arithmetic
    /// differs from that of the runs already there (DIR/fingerprint.toml
    /// records both). Without it such a sweep is refused (exit 2): its runs
    /// would not be comparable bit for bit with the folder's.
    #[arg(long)]
    pub(crate) allow_mixed_builds: bool,
    /// Find E_c by itself: the energies are a coarse grid, then energies are
    /// added around the peaks of m_2/m_tot and M2/M1 (and seeds where the
    /// scatter is largest), round by round, until each peak's 95% bootstrap
    /// interval is within ±--locate-width of it or --locate-max-runs runs are
    /// spent at a radius. The plan's [locate] table, or its defaults when the
    /// plan has none. The rounds are a pure function of the finished runs
    /// (a killed or sharded locate takes the same decisions); DIR/locate.toml
    /// records them.
    #[arg(long)]
    pub(crate) locate: bool,
    /// The locate's goal: each peak's 95% interval within ± this fraction of
    /// its estimate [default: 0.05]. Implies --locate.
    #[arg(long, value_name = "FRACTION")]
    pub(crate) locate_width: Option<f64>,
    /// The locate's budget: at most N runs per radius, the grid's included
    /// [default: 400]. Implies --locate.
    #[arg(long, value_name = "N")]
    pub(crate) locate_max_runs: Option<usize>,
    /// The locate's estimate of each peak's position: the least-squares
    /// parabola in ln E_0 through the top above half its maximum (`fit`),
    /// the three-point parabola (`parabola`, analyze's default) or the centre
    /// of the top (`top-centre`) [default: fit]. Implies --locate.
    #[arg(long, value_enum, value_name = "ESTIMATOR")]
    pub(crate) locate_estimator: Option<EcArg>,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct AnalyzeArgs {
    /// The sweep folder (runs/ inside it; runs.csv is rebuilt from them).
    pub(crate) dir: PathBuf,
    /// How E_c is located on m_2(E_0) for β, τ and the figures at E_c: the
    /// parabola through the top three points (the paper's reading), the
    /// centre of the top of the curve (above 3/4 of its maximum), which a flat
    /// top does not throw about, or the least-squares parabola in ln E_0
    /// through every point of the top above half its maximum (the estimate
    /// that narrows on a fine grid of many runs). All three are reported.
    #[arg(long, value_enum, default_value_t = EcArg::Parabola)]
    pub(crate) ec: EcArg,
    /// Analyse the runs as they were at K × R (s/cm), one of the times of
    /// their `observe_per_radius`, not at their ends: written to
    /// DIR/analysis-at-K/ (summary.json, report.md; no figures, as the
    /// fragments' velocities then are not kept). A run without that
    /// observation is refused, naming it.
    #[arg(long, value_name = "K")]
    pub(crate) observed_at: Option<f64>,
    /// Only the runs at these radii (cm, comma-separated; each must have
    /// finished runs): for a sweep still running at its largest radius, or
    /// the scaling without some sizes. Written to DIR/analysis-R10-R20-R30/
    /// (DIR/analysis-at-K-R10-R20-R30/ with --observed-at).
    #[arg(long, value_delimiter = ',', value_name = "R,...")]
    pub(crate) radii: Vec<f64>,
    /// How every bootstrap interval's replicates are drawn: `seeds` draws
    /// seeds with replacement, each bringing its runs at every energy (a
    /// seed's lattice carries over from energy to energy, so the seeds are
    /// the independent units); `runs` draws each energy's runs apart (the
    /// resampling before session 32, and the locate's stop rule), written
    /// to DIR/analysis-by-runs/ (or the folder above with -by-runs).
    #[arg(long, value_enum, default_value_t = BootstrapArg::Seeds)]
    pub(crate) bootstrap: BootstrapArg,
}

/// `--bootstrap` values.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum BootstrapArg {
    Seeds,
    Runs,
}

impl BootstrapArg {
    pub(crate) fn resampling(self) -> Resampling {
        match self {
            BootstrapArg::Seeds => Resampling::Seeds,
            BootstrapArg::Runs => Resampling::Runs,
        }
    }
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct CompareArgs {
    /// The reference sweep folder.
    pub(crate) reference: PathBuf,
    /// The sweep folders to compare with it; runs are paired by radius,
    /// energy and seed (those in both).
    #[arg(required = true)]
    pub(crate) others: Vec<PathBuf>,
    /// Output folder [default: FIRST_OTHER/compare].
    #[arg(long, value_name = "DIR")]
    pub(crate) out: Option<PathBuf>,
    /// Family-wise significance level α of the Holm-corrected tests, in (0, 1).
    #[arg(long, default_value_t = 0.05)]
    pub(crate) alpha: f64,
}

/// `--ec` values.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum EcArg {
    Parabola,
    TopCentre,
    Fit,
}

impl EcArg {
    pub(crate) fn estimator(self) -> EcEstimator {
        match self {
            EcArg::Parabola => EcEstimator::Parabola,
            EcArg::TopCentre => EcEstimator::TopCentre,
            EcArg::Fit => EcEstimator::Fit,
        }
    }
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct RenderArgs {
    /// The run folder (made with --snapshots or --snapshot-every).
    pub(crate) run: PathBuf,
    /// Write RUN/animation.gif.
    #[arg(long)]
    pub(crate) gif: bool,
    /// Write RUN/frames/frame_NNNN.png (the default when --gif is absent).
    #[arg(long)]
    pub(crate) frames: bool,
    /// Also write SVG frames.
    #[arg(long)]
    pub(crate) svg: bool,
    /// GIF frame duration in hundredths of a second.
    #[arg(long, default_value_t = 10, value_name = "CS")]
    pub(crate) delay: u16,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
pub(crate) struct RunArgs {
    /// TOML configuration; every key of `brittle run --print-config` may appear; flags override it.
    #[arg(long, value_name = "FILE")]
    pub(crate) config: Option<PathBuf>,
    /// Disc radius R in cm [default: 20].
    #[arg(long, value_name = "CM", allow_hyphen_values = true)]
    pub(crate) radius: Option<f64>,
    /// Projectile energy E_0 in erg [default: 1.6e8].
    #[arg(long, value_name = "ERG", allow_hyphen_values = true)]
    pub(crate) energy: Option<f64>,
    /// Random seed of the lattice [default: 1].
    #[arg(long, value_name = "N")]
    pub(crate) seed: Option<u64>,
    /// Simulated time in s [default: the stop rule: ≥ 5e-4 s/cm × R and 4 ms without a break].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub(crate) duration: Option<f64>,
    /// Run folder [default: runs/R<radius>_E<energy>_seed<seed>].
    #[arg(long, value_name = "DIR")]
    pub(crate) out: Option<PathBuf>,
    /// Replace an existing run folder (only a run folder: anything in it that
    /// a run does not write, a file of yours, a sweep's runs/, is refused).
    #[arg(long)]
    pub(crate) force: bool,
    /// The specimen's outline from a GeoJSON file (a Polygon geometry, or a
    /// Feature or a FeatureCollection of one, coordinates in cm: the outer
    /// ring, then its holes, each closed as RFC 7946 asks): sets specimen =
    /// "polygon" and `outline`.
    #[arg(long, value_name = "FILE")]
    pub(crate) outline: Option<PathBuf>,
    /// Override any configuration key, e.g. `--set damping_ratio=0.3 --set beam_model="timoshenko"` (TOML values).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<String>,
    /// Print the fully resolved configuration (every key, its value) and exit.
    #[arg(long)]
    pub(crate) print_config: bool,
    /// Snapshots at these simulated times in s, e.g. 0.25e-3,1.5e-3,2.25e-3,5.4e-3 (the paper's Fig. 1a–d):
    /// snapshots/snapshot_NNNN.png (strain of every intact beam) and snapshots/states.csv.
    #[arg(
        long,
        value_name = "S,S,...",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub(crate) snapshots: Vec<f64>,
    /// A snapshot every DT seconds from t = 0.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub(crate) snapshot_every: Option<f64>,
    /// Also write SVG snapshots.
    #[arg(long)]
    pub(crate) svg: bool,
    /// Write a ParaView time series, vtk/series.pvd, at the snapshot times (every 2.5e-4 s if none are given).
    #[arg(long)]
    pub(crate) vtk: bool,
    /// Worker threads of the time step [default: all cores]. Results are bit-identical for any number.
    #[arg(long, value_name = "N")]
    pub(crate) threads: Option<usize>,
    /// Crack classes: radial within this angle of the line from the impact point, transverse within it of perpendicular (degrees).
    #[arg(
        long,
        default_value_t = 30.0,
        value_name = "DEG",
        allow_hyphen_values = true
    )]
    pub(crate) crack_angle_deg: f64,
    /// Crack paths: broken sides within this distance of the impact point are the
    /// comminution zone, counted apart (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().zone_radius, allow_hyphen_values = true)]
    pub(crate) crack_zone: f64,
    /// Crack paths: a path goes on through a junction along the branch that turns least,
    /// if by at most this (degrees).
    #[arg(long, value_name = "DEG", default_value_t = PathOptions::default().max_turn_deg, allow_hyphen_values = true)]
    pub(crate) crack_turn_deg: f64,
    /// Crack paths: shorter paths (along the path) are not counted (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().min_length, allow_hyphen_values = true)]
    pub(crate) crack_min_length: f64,
    /// Crack paths: a branch's direction at a junction is taken over this length of it (cm).
    #[arg(long, value_name = "CM", default_value_t = PathOptions::default().direction_length, allow_hyphen_values = true)]
    pub(crate) crack_direction_length: f64,
    /// Write a checkpoint every DT seconds of simulated time (to .checkpoint in the run's
    /// temporary folder). If the process dies, the same command, a sweep, or --resume
    /// goes on from the last one, and the run folder comes out byte-identical.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub(crate) checkpoint_every: Option<f64>,
    /// Go on with the killed run of folder DIR (or of its temporary .DIR.tmp-PID) from its
    /// last checkpoint, with the configuration and outputs it was started with.
    #[arg(
        long,
        value_name = "DIR",
        conflicts_with_all = ["config", "radius", "energy", "seed", "duration", "out", "force", "set",
                              "print_config", "snapshots", "snapshot_every", "svg", "vtk", "crack_angle_deg",
                              "crack_zone", "crack_turn_deg", "crack_min_length", "crack_direction_length"]
    )]
    pub(crate) resume: Option<PathBuf>,
}
