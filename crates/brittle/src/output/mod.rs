//! The run folder of SPEC.md: `config.toml`, `summary.json`, `polygons.csv`,
//! `vertices.csv`, `beams.csv`, `fragments.csv`, `crack.png`. Every writer
//! takes the folder to write into; [`crate::run`] makes that folder under a
//! temporary name and renames it when everything is written.

pub mod image;
pub mod plots;
pub mod read;
pub mod scene;
pub mod text;
pub mod vtk;

use crate::bed::BedCounts;
use crate::config::{Control, Integrator};
use crate::cracks::paths::{BrokenSide, PathSummary, Paths, cumulative_length};
use crate::cracks::{Crack, CrackClass, CrackSummary};
use crate::files::write_atomic;
use crate::fragments::{Fragment, moments};
use crate::loading::plate::PlateForce;
use crate::loading::{Boundary, Parameters};
use crate::options::RunOptions;
use crate::result::RunResult;
use crate::sim::{EnergyBalance, Simulation, StageSeconds, State};
use plotters::style::RGBColor;
use serde::Serialize;
use std::io;
use std::path::Path;

/// One disc of a collision: its fragments' statistics, as the run's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct DiscSummary {
    /// Its mass (g).
    pub total_mass: f64,
    /// Its fragments (single polygons included).
    pub n_fragments: usize,
    /// Its largest fragment's mass (g).
    pub m_max: f64,
    /// Its second-largest (g); 0 with one fragment.
    pub m_second: f64,
    /// M1 of its fragments, the largest excluded (g).
    #[serde(rename = "M1")]
    pub m1: f64,
    /// M2 of its fragments, the largest excluded (g²).
    #[serde(rename = "M2")]
    pub m2: f64,
    /// Its fragments' mean velocity along x, mass-weighted (cm/s).
    pub vx: f64,
    /// E_d of its broken beams (erg).
    pub cracking_energy: f64,
}

impl DiscSummary {
    /// The fragments of `frags` (largest first) whose polygons are in `range`.
    fn of(sim: &Simulation, frags: &[Fragment], range: std::ops::Range<usize>) -> DiscSummary {
        let mine: Vec<&Fragment> = frags
            .iter()
            .filter(|f| range.contains(&f.polygons[0]))
            .collect();
        let masses: Vec<f64> = mine.iter().map(|f| f.mass).collect();
        let (m1, m2) = moments(&masses);
        let total_mass: f64 = masses.iter().sum();
        DiscSummary {
            total_mass,
            n_fragments: mine.len(),
            m_max: masses.first().copied().unwrap_or(0.0),
            m_second: masses.get(1).copied().unwrap_or(0.0),
            m1,
            m2,
            vx: mine.iter().map(|f| f.mass * f.v.x).sum::<f64>() / total_mass,
            cracking_energy: sim
                .breaks()
                .iter()
                .filter(|e| range.contains(&(sim.beams().i[e.beam] as usize)))
                .fold(0.0, |a, e| a + e.energy),
        }
    }
}

/// Width of the time bins of `plate_force.csv` (s): 10 µs resolves the
/// rise of the impact force (a wave crosses a 1 cm polygon in ~70 µs) in
/// ~1,000 rows per run instead of one per step.
pub const PLATE_FORCE_BIN: f64 = 1e-5;

/// One row of `plate_force.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlateForceRow {
    /// Start of the bin (s).
    pub time: f64,
    /// The mean force on the plate over the bin (dyne, along +x): the
    /// impulse of its steps, Σ F Δt, over [`PLATE_FORCE_BIN`], so that the
    /// rows' Σ force × bin is the impulse the plate gave.
    pub force: f64,
    /// The most polygons touching the plate at once in the bin.
    pub contacts: u32,
}

/// The force record of the steps (`dt` s each) in bins of
/// [`PLATE_FORCE_BIN`]; bins without contact are left out.
pub fn plate_force_bins(steps: &[PlateForce], dt: f64) -> Vec<PlateForceRow> {
    let mut rows: Vec<(u64, PlateForceRow)> = Vec::new();
    for f in steps {
        // The step ending at `time` covers (time − dt, time]: its bin is
        // that of its middle.
        let k = ((f.time - 0.5 * dt) / PLATE_FORCE_BIN).floor() as u64;
        match rows.last_mut() {
            Some((last, row)) if *last == k => {
                row.force += f.force * dt / PLATE_FORCE_BIN;
                row.contacts = row.contacts.max(f.contacts);
            }
            _ => rows.push((
                k,
                PlateForceRow {
                    time: k as f64 * PLATE_FORCE_BIN,
                    force: f.force * dt / PLATE_FORCE_BIN,
                    contacts: f.contacts,
                },
            )),
        }
    }
    rows.into_iter().map(|(_, r)| r).collect()
}

/// The loading of summaries written before loadings.
fn projectile() -> String {
    "projectile".into()
}

/// The run's scalars, as written to `summary.json`. Units: cgs.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Summary {
    /// `brittle` version.
    pub version: String,
    /// Random seed.
    pub seed: u64,
    /// Disc radius R (cm).
    pub radius: f64,
    /// Input energy E_0 (erg): `energy`, or what the loading's speed key
    /// gave ([`crate::loading::Setup::energy`]); for a platen test, the
    /// platens' work over the test.
    pub energy: f64,
    /// The loading: `"projectile"`, `"plate"`, `"collision"` or
    /// `"explosion"` (summaries written before loadings: the projectile).
    #[serde(default = "projectile")]
    pub loading: String,
    /// What the run was given its input by: `energy` (left out), or the
    /// loading's speed key (`impact_speed`, `collision_speed`,
    /// `strain_rate`), whose value is among the parameters below.
    #[serde(default, skip_serializing_if = "Control::is_energy")]
    pub control: Control,
    /// The loading's resolved control parameters (speeds, angle, strain
    /// rate; each only for its loading).
    #[serde(flatten)]
    pub loading_parameters: Parameters,
    /// The point (cm, at t = 0) crack classes are measured from; absent in
    /// summaries written before loadings (the projectile's centre polygon).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub impact_point: Option<[f64; 2]>,
    /// Slab thickness h (cm).
    pub thickness: f64,
    /// Mass of all polygons kept, m_tot (g).
    pub total_mass: f64,
    /// Projectile mass M_p (g); 0 for the other loadings.
    pub projectile_mass: f64,
    /// Projectile speed v₀ (cm/s); 0 for the other loadings.
    pub projectile_speed: f64,
    /// Number of projectile polygons.
    pub n_projectile: usize,
    /// Number of polygons.
    pub n_polygons: usize,
    /// Number of beams at t = 0.
    pub n_beams: usize,
    /// Number of broken beams.
    pub n_broken: usize,
    /// Number of fragments (single polygons included).
    pub n_fragments: usize,
    /// Largest fragment mass (g).
    pub m_max: f64,
    /// Second-largest fragment mass (g); 0 with one fragment.
    pub m_second: f64,
    /// M1 = Σ m_i − m_max (g).
    #[serde(rename = "M1")]
    pub m1: f64,
    /// M2 = Σ m_i² − m_max² (g²).
    #[serde(rename = "M2")]
    pub m2: f64,
    /// E_d = Σ energy_break (erg).
    pub cracking_energy: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// Time steps.
    pub steps: u64,
    /// The time step Δt taken (s): `time_step`, or its `"auto"` value.
    #[serde(default)]
    pub time_step: f64,
    /// The disc's critical step Δt_crit (s): the integrator's stability
    /// bound over the disc's highest natural frequency ([`crate::timestep`]).
    #[serde(default)]
    pub time_step_critical: f64,
    /// The time integrator, `"gear"` or `"verlet"` (a summary written before
    /// the key existed was made by Gear).
    #[serde(default)]
    pub integrator: Integrator,
    /// Δt/Δt_crit (1): `time_step_safety` when `time_step = "auto"`.
    #[serde(default)]
    pub time_step_safety: f64,
    /// Time of the last break (s); null without breaks.
    pub last_break_time: Option<f64>,
    /// Mass discarded as slivers when cutting the disc (g).
    pub discarded_mass: f64,
    /// Energy balance at the end (erg).
    pub energy_balance: EnergyBalance,
    /// Total linear momentum at the end (g cm/s).
    pub momentum: [f64; 2],
    /// A collision's two discs apart (the first disc's, then the second's):
    /// each fragment lies in one, as no beam joins them. Absent for the
    /// other loadings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discs: Option<Vec<DiscSummary>>,
    /// The fragments at the times of `observe_per_radius` (× R) the run
    /// reached, earliest first; absent without that key.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub observations: Vec<Observation>,
    /// Neighbour-list rebuilds.
    pub neighbor_builds: u64,
    /// Crack classes, modes and timing, per broken side.
    pub cracks: CrackSummary,
    /// The macroscopic crack paths ([`crate::cracks::paths`]); absent in
    /// summaries written before them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crack_paths: Option<PathSummary>,
    /// Snapshots taken.
    pub n_snapshots: usize,
    /// Wall-clock time of the simulation (s).
    pub wall_seconds: f64,
    /// Polygon-steps per wall-clock second.
    pub polygon_steps_per_second: f64,
    /// Wall-clock time per stage of the step ([`StageSeconds`]: the force
    /// pass's stages summed over the threads); absent in summaries written
    /// before it. Like `wall_seconds`, not a result: it differs run to run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage_seconds: Option<StageSeconds>,
    /// A platen test's result (`loading = "platens"`; absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platens: Option<crate::loading::platens::PlatenResult>,
    /// With `bonded_overlap = "bed"`: the bonded pairs within reach, summed
    /// over the steps, that the bed decided (`bed`) and that it left to the
    /// exact clip (`clip`), in the steps of the process that finished the
    /// run; absent under `"clip"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bed_counts: Option<BedCounts>,
}

/// The fragments at one earlier time of a run (`observe_per_radius`): what
/// summary.json's scalars would have been had the run ended then (a run of
/// `duration` = `time` breaks the same beams up to it).
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Observation {
    /// The time (s): `observe_per_radius` × the specimen's extent.
    pub time: f64,
    /// The same in units of the extent (s/cm): the `observe_per_radius` entry.
    pub time_per_radius: f64,
    /// Beams broken by then.
    pub n_broken: usize,
    /// Fragments then (single polygons included).
    pub n_fragments: usize,
    /// Largest fragment mass then (g).
    pub m_max: f64,
    /// Second-largest fragment mass then (g); 0 with one fragment.
    pub m_second: f64,
    /// M1 = Σ m_i − m_max then (g).
    #[serde(rename = "M1")]
    pub m1: f64,
    /// M2 = Σ m_i² − m_max² then (g²).
    #[serde(rename = "M2")]
    pub m2: f64,
    /// E_d then: Σ energy_break of the beams broken by then (erg).
    pub cracking_energy: f64,
    /// The fragment masses then (g), largest first: observations.csv's rows,
    /// not summary.json's.
    #[serde(skip)]
    pub masses: Vec<f64>,
}

/// One row of observations.csv: a fragment at one observation time.
#[derive(Serialize)]
struct ObservationRow {
    time_per_radius: f64,
    time: f64,
    rank: usize,
    mass: f64,
}

impl Observation {
    /// The run's observations: one per `observe_per_radius` time it reached
    /// (within half a step of its end).
    pub fn all_of(sim: &Simulation) -> Vec<Observation> {
        let cfg = sim.cfg();
        let until = sim.time() + 0.5 * sim.time_step();
        let per_radius = cfg.observe_per_radius.iter();
        per_radius
            .zip(cfg.observation_times())
            .filter(|&(_, t)| t <= until)
            .map(|(&k, t)| {
                let masses = sim.fragment_masses_at(t);
                let (m1, m2) = moments(&masses);
                let before = sim.broken_by(t);
                Observation {
                    time: t,
                    time_per_radius: k,
                    n_broken: before.clone().count(),
                    n_fragments: masses.len(),
                    m_max: masses.first().copied().unwrap_or(0.0),
                    m_second: masses.get(1).copied().unwrap_or(0.0),
                    m1,
                    m2,
                    cracking_energy: before.fold(0.0, |a, b| a + b.energy),
                    masses,
                }
            })
            .collect()
    }
}

impl Summary {
    /// The value of [`Summary::control`]: E_0 (erg), a speed (cm/s) or a
    /// strain rate (1/s); NaN if the summary lacks the parameter.
    pub fn control_value(&self) -> f64 {
        let p = &self.loading_parameters;
        match self.control {
            Control::Energy => Some(self.energy),
            Control::ImpactSpeed => p.impact_speed,
            Control::CollisionSpeed => p.collision_speed,
            Control::StrainRate => p.strain_rate,
        }
        .unwrap_or(f64::NAN)
    }

    /// The summary of a finished simulation that took `wall_seconds`,
    /// but for a platen test's `platens`, which [`crate::result::RunResult::of`]
    /// fills in with the binned record it is measured from.
    pub fn of(
        sim: &Simulation,
        frags: &[Fragment],
        cracks: CrackSummary,
        crack_paths: PathSummary,
        n_snapshots: usize,
        wall_seconds: f64,
    ) -> Summary {
        let masses: Vec<f64> = frags.iter().map(|f| f.mass).collect();
        let (m1, m2) = moments(&masses);
        let (p, _) = sim.momentum();
        let cfg = sim.cfg();
        let discarded_mass = sim.lattice().discarded_area * cfg.density * cfg.thickness;
        Summary {
            version: crate::VERSION.into(),
            seed: cfg.seed,
            radius: cfg.radius,
            // A platen test's input is the platens' work, which the setup
            // cannot know.
            energy: match cfg.loading {
                crate::config::Loading::Platens => sim.input_energy(),
                _ => sim.loading().energy,
            },
            loading: cfg.loading.name().into(),
            control: cfg.control().0,
            loading_parameters: sim.loading().parameters,
            impact_point: Some(sim.loading().impact_point.to_array()),
            thickness: cfg.thickness,
            total_mass: sim.bodies().total_mass(),
            projectile_mass: sim.loading().projectile_mass,
            projectile_speed: match cfg.loading {
                crate::config::Loading::Projectile => sim.loading().max_speed,
                _ => 0.0,
            },
            n_projectile: sim.loading().projectile.len(),
            n_polygons: sim.n_polygons(),
            n_beams: sim.beams().len(),
            n_broken: sim.breaks().len(),
            n_fragments: frags.len(),
            m_max: masses.first().copied().unwrap_or(0.0),
            m_second: masses.get(1).copied().unwrap_or(0.0),
            m1,
            m2,
            cracking_energy: sim.breaks().iter().fold(0.0, |a, b| a + b.energy),
            duration: sim.time(),
            steps: sim.steps(),
            time_step: sim.time_step(),
            time_step_critical: sim.critical().time_step,
            integrator: sim.cfg().integrator,
            time_step_safety: sim.time_step() / sim.critical().time_step,
            last_break_time: sim.last_break_time(),
            discarded_mass,
            energy_balance: sim.energy_balance(),
            momentum: [p.x, p.y],
            discs: sim.loading().parameters.second_disc_from.map(|split| {
                let n = sim.n_polygons();
                vec![
                    DiscSummary::of(sim, frags, 0..split),
                    DiscSummary::of(sim, frags, split..n),
                ]
            }),
            observations: Observation::all_of(sim),
            neighbor_builds: sim.neighbors().builds,
            cracks,
            crack_paths: Some(crack_paths),
            n_snapshots,
            wall_seconds,
            polygon_steps_per_second: sim.n_polygons() as f64 * sim.steps() as f64
                / wall_seconds.max(1e-9),
            stage_seconds: Some(sim.stage_seconds()),
            bed_counts: sim.bed_counts(),
            // The platen test's result: RunResult::of sets it, with the
            // binned record it is measured from.
            platens: None,
        }
    }
}

#[derive(Serialize)]
struct PolygonRow {
    id: usize,
    fragment: usize,
    mass: f64,
    area: f64,
    gx: f64,
    gy: f64,
    x0: f64,
    y0: f64,
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
    omega: f64,
    projectile: bool,
    phi: f64,
}

#[derive(Serialize)]
struct VertexRow {
    polygon: usize,
    x: f64,
    y: f64,
}

#[derive(Serialize)]
struct BeamRow {
    id: usize,
    i: u32,
    j: u32,
    length: f64,
    width: f64,
    broken: bool,
    t_break: Option<f64>,
    strain_break: Option<f64>,
    theta_break: Option<f64>,
    energy_break: Option<f64>,
    mode_break: Option<crate::beam::BreakMode>,
    side_x0: f64,
    side_y0: f64,
    side_x1: f64,
    side_y1: f64,
}

#[derive(Serialize)]
struct CrackLengthRow {
    time: f64,
    radial: f64,
    transverse: f64,
    oblique: f64,
}

/// A row of cracks.csv: one macroscopic crack path.
#[derive(Serialize)]
struct PathRow {
    id: usize,
    class: CrackClass,
    length: f64,
    n_sides: usize,
    chord: f64,
    angle_deg: f64,
    t_first: f64,
    t_median: f64,
    t_last: f64,
    bending_fraction: f64,
    x_start: f64,
    y_start: f64,
    x_end: f64,
    y_end: f64,
}

/// A row of crack_sides.csv: one broken side, with the path it belongs to.
#[derive(Serialize)]
struct SideRow {
    beam: usize,
    time: f64,
    x: f64,
    y: f64,
    angle: f64,
    class: CrackClass,
    mode: crate::beam::BreakMode,
    energy: f64,
    x_a: f64,
    y_a: f64,
    x_b: f64,
    y_b: f64,
    /// `path`, `zone` (comminution zone) or `short` (a chain under min_length).
    part: &'static str,
    /// The path's id, empty otherwise.
    path: Option<usize>,
}

#[derive(Serialize)]
struct FragmentRow {
    id: usize,
    n_polygons: usize,
    mass: f64,
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
    kinetic_energy: f64,
    internal_kinetic_energy: f64,
    /// A collision's disc (0 or 1); no column for one disc.
    #[serde(skip_serializing_if = "Option::is_none")]
    disc: Option<u8>,
}

fn csv_err(e: csv::Error) -> io::Error {
    io::Error::other(e)
}

fn write_csv<T: Serialize>(path: &Path, rows: impl Iterator<Item = T>) -> io::Result<()> {
    let mut w = csv::Writer::from_path(path).map_err(csv_err)?;
    for r in rows {
        w.serialize(r).map_err(csv_err)?;
    }
    w.flush()
}

/// The files of a lean run folder: all that `brittle analyze` reads.
/// With `observe_per_radius`, `observations.csv` too, which is written
/// before the lean folder's end and checked by
/// [`read::check_run_folder`].
pub const LEAN_FILES: [&str; 3] = ["config.toml", "summary.json", "fragments.csv"];

/// Every name a run folder may hold: the files and folders [`write_run`]
/// writes, what `brittle render` adds (`frames/`, `animation.gif`), and the
/// checkpoint of a run under way. `--force` replaces a folder only if it holds
/// nothing else ([`foreign_entry`]).
pub const RUN_FOLDER_NAMES: [&str; 22] = [
    "config.toml",
    "summary.json",
    "fragments.csv",
    "observations.csv",
    "plate_force.csv",
    "platens.csv",
    "polygons.csv",
    "vertices.csv",
    "beams.csv",
    "crack.png",
    "crack.svg",
    "cracks.csv",
    "crack_sides.csv",
    "cracks_time.csv",
    "cracks_time.png",
    "cracks_time.svg",
    "snapshots",
    "vtk",
    "frames",
    "animation.gif",
    "animation.gif.tmp",
    ".checkpoint",
];

/// The first entry of the folder `dir` (by name) that no run folder holds,
/// if any: a user's own file, a sweep's `runs/`, … Temporaries of files
/// being written (`.NAME.part-PID`, [`crate::files::write_atomic`]) of run
/// files are a run folder's too.
pub fn foreign_entry(dir: &Path) -> io::Result<Option<String>> {
    let mut names: Vec<String> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<io::Result<_>>()?;
    names.sort();
    let ours = |n: &str| {
        RUN_FOLDER_NAMES.contains(&n)
            || n.strip_prefix('.')
                .and_then(|n| n.rsplit_once(".part-"))
                .is_some_and(|(f, pid)| {
                    RUN_FOLDER_NAMES.contains(&f) && pid.chars().all(|c| c.is_ascii_digit())
                })
    };
    Ok(names.into_iter().find(|n| !ours(n)))
}

#[derive(Serialize)]
struct StateRow {
    snapshot: usize,
    time: f64,
    polygon: usize,
    x: f64,
    y: f64,
    phi: f64,
    vx: f64,
    vy: f64,
    omega: f64,
}

/// Write the snapshot pictures (`snapshot_NNNN.png`, and `.svg` if `svg`) of
/// `states` into `dir`.
pub fn write_snapshot_images(
    dir: &Path,
    sim: &Simulation,
    states: &[State],
    svg: bool,
) -> io::Result<()> {
    for (n, state) in states.iter().enumerate() {
        let scene = image::snapshot_scene(sim, state);
        write_atomic(&dir.join(format!("snapshot_{n:04}.png")), &scene.to_png())?;
        if svg {
            write_atomic(
                &dir.join(format!("snapshot_{n:04}.svg")),
                scene.to_svg().as_bytes(),
            )?;
        }
    }
    Ok(())
}

/// Write every file of the run folder of `sim` into `dir` (which must
/// exist) from its `result` ([`RunResult::of`]), with the snapshots `states`
/// taken during the run; with `opts.lean` only [`LEAN_FILES`], which come
/// first. One function per file (or picture); nothing is computed here that
/// the result does not hold but the files' own rows.
pub fn write_run(
    dir: &Path,
    sim: &Simulation,
    result: &RunResult,
    opts: &RunOptions,
    states: &[State],
) -> io::Result<()> {
    let RunResult {
        fragments: frags,
        fragment_of: frag_of,
        cracks: crack_list,
        crack_input: input,
        paths,
        platen_rows,
        summary,
    } = result;
    let sides = &input.sides;
    // Resolved: every default that depends on another key written out
    // (`time_step_safety`), so that the file says what ran even after a
    // default changes.
    std::fs::write(dir.join("config.toml"), sim.cfg().resolved().to_toml())?;
    let mut json = serde_json::to_string_pretty(summary).map_err(io::Error::other)?;
    json.push('\n');
    std::fs::write(dir.join("summary.json"), json)?;
    write_fragments_csv(dir, sim, frags)?;
    if !summary.observations.is_empty() {
        write_observations_csv(dir, &summary.observations)?;
    }
    if opts.lean {
        return Ok(());
    }
    if matches!(sim.loading().boundary, Boundary::Plate(_)) {
        write_csv(
            &dir.join("plate_force.csv"),
            plate_force_bins(sim.plate_force(), sim.time_step()).into_iter(),
        )?;
    }
    if let Some(rows) = platen_rows {
        write_csv(&dir.join("platens.csv"), rows.iter())?;
    }
    write_polygons_csv(dir, sim, frag_of)?;
    write_vertices_csv(dir, sim)?;
    write_beams_csv(dir, sim)?;
    write_crack_picture(dir, sim, frag_of, frags.len(), paths)?;
    write_cracks_csv(dir, paths)?;
    write_crack_sides_csv(dir, crack_list, sides, paths)?;
    write_crack_lengths(dir, sim, opts, sides, paths)?;
    if !states.is_empty() {
        write_snapshots(dir, sim, opts, states)?;
    }
    if opts.vtk {
        let v = dir.join("vtk");
        std::fs::create_dir_all(&v)?;
        vtk::write_series(&v, sim, states, paths)?;
    }
    Ok(())
}

/// fragments.csv: one row per fragment (mass g, centre cm, velocity cm/s,
/// energies erg; `disc` for a collision).
fn write_fragments_csv(dir: &Path, sim: &Simulation, frags: &[Fragment]) -> io::Result<()> {
    let split = sim.loading().parameters.second_disc_from;
    write_csv(
        &dir.join("fragments.csv"),
        frags.iter().enumerate().map(|(id, f)| FragmentRow {
            id,
            n_polygons: f.polygons.len(),
            mass: f.mass,
            x: f.x.x,
            y: f.x.y,
            vx: f.v.x,
            vy: f.v.y,
            kinetic_energy: f.kinetic_energy,
            internal_kinetic_energy: f.internal_kinetic_energy,
            disc: split.map(|s| u8::from(f.polygons[0] >= s)),
        }),
    )
}

/// observations.csv: one row per fragment per observation time
/// (`observe_per_radius`): `time_per_radius` (s/cm), `time` (s), `rank`
/// (0 = the largest then) and `mass` (g).
fn write_observations_csv(dir: &Path, observations: &[Observation]) -> io::Result<()> {
    write_csv(
        &dir.join("observations.csv"),
        observations.iter().flat_map(|o| {
            o.masses
                .iter()
                .enumerate()
                .map(|(rank, &mass)| ObservationRow {
                    time_per_radius: o.time_per_radius,
                    time: o.time,
                    rank,
                    mass,
                })
        }),
    )
}

/// polygons.csv: one row per polygon, its fragment, place and motion at the end.
fn write_polygons_csv(dir: &Path, sim: &Simulation, frag_of: &[usize]) -> io::Result<()> {
    let b = sim.bodies();
    let mut is_p = vec![false; b.len()];
    sim.loading()
        .projectile
        .iter()
        .for_each(|&k| is_p[k] = true);
    write_csv(
        &dir.join("polygons.csv"),
        (0..b.len()).map(|k| {
            let ((x, phi), (v, omega)) = (sim.position(k), sim.velocity(k));
            PolygonRow {
                id: k,
                fragment: frag_of[k],
                mass: b.mass[k],
                area: b.area[k],
                gx: b.generator[k].x,
                gy: b.generator[k].y,
                x0: b.x0[k].x,
                y0: b.x0[k].y,
                x: x.x,
                y: x.y,
                vx: v.x,
                vy: v.y,
                omega,
                projectile: is_p[k],
                phi,
            }
        }),
    )
}

/// vertices.csv: every polygon's vertices at t = 0 (cm).
fn write_vertices_csv(dir: &Path, sim: &Simulation) -> io::Result<()> {
    let b = sim.bodies();
    write_csv(
        &dir.join("vertices.csv"),
        (0..b.len()).flat_map(|k| {
            b.initial_verts(k).map(move |v| VertexRow {
                polygon: k,
                x: v.x,
                y: v.y,
            })
        }),
    )
}

/// beams.csv: one row per beam, with its break (time, strain, angle, energy, mode).
fn write_beams_csv(dir: &Path, sim: &Simulation) -> io::Result<()> {
    let mut event = vec![None; sim.beams().len()];
    for e in sim.breaks() {
        event[e.beam] = Some(*e);
    }
    let bm = sim.beams();
    write_csv(
        &dir.join("beams.csv"),
        (0..bm.len()).map(|k| {
            let e = event[k];
            BeamRow {
                id: k,
                i: bm.i[k],
                j: bm.j[k],
                length: bm.l0[k],
                width: bm.width[k],
                broken: !bm.intact[k],
                t_break: e.map(|e| e.time),
                strain_break: e.map(|e| e.strain),
                theta_break: e.map(|e| e.theta),
                energy_break: e.map(|e| e.energy),
                mode_break: e.map(|e| e.mode),
                side_x0: bm.side[k][0].x,
                side_y0: bm.side[k][0].y,
                side_x1: bm.side[k][1].x,
                side_y1: bm.side[k][1].y,
            }
        }),
    )
}

/// crack.png and crack.svg: the final crack pattern.
fn write_crack_picture(
    dir: &Path,
    sim: &Simulation,
    frag_of: &[usize],
    n_fragments: usize,
    paths: &Paths,
) -> io::Result<()> {
    let crack_scene = image::crack_scene(sim, frag_of, n_fragments, paths);
    std::fs::write(dir.join("crack.png"), crack_scene.to_png())?;
    std::fs::write(dir.join("crack.svg"), crack_scene.to_svg())?;
    Ok(())
}

/// cracks.csv: one row per macroscopic crack path.
fn write_cracks_csv(dir: &Path, paths: &Paths) -> io::Result<()> {
    write_csv(
        &dir.join("cracks.csv"),
        paths.paths.iter().map(|p| PathRow {
            id: p.id,
            class: p.class,
            length: p.length,
            n_sides: p.sides.len(),
            chord: p.chord,
            angle_deg: p.angle.to_degrees(),
            t_first: p.t_first,
            t_median: p.t_median,
            t_last: p.t_last,
            bending_fraction: p.bending_fraction,
            x_start: p.start.x,
            y_start: p.start.y,
            x_end: p.end.x,
            y_end: p.end.y,
        }),
    )
}

/// crack_sides.csv: one row per broken side, with the path it belongs to.
fn write_crack_sides_csv(
    dir: &Path,
    crack_list: &[Crack],
    sides: &[BrokenSide],
    paths: &Paths,
) -> io::Result<()> {
    let part = paths.parts(sides.len());
    write_csv(
        &dir.join("crack_sides.csv"),
        crack_list
            .iter()
            .zip(sides)
            .zip(&part)
            .map(|((c, s), &part)| SideRow {
                beam: c.beam,
                time: c.time,
                x: c.x,
                y: c.y,
                angle: c.angle,
                class: c.class,
                mode: c.mode,
                energy: c.energy,
                x_a: s.a.x,
                y_a: s.a.y,
                x_b: s.b.x,
                y_b: s.b.y,
                part: part.name(),
                path: part.path(),
            }),
    )
}

/// cracks_time.csv and its chart (PNG, SVG): the cumulative crack length
/// of each class against time.
fn write_crack_lengths(
    dir: &Path,
    sim: &Simulation,
    opts: &RunOptions,
    sides: &[BrokenSide],
    paths: &Paths,
) -> io::Result<()> {
    let t_end = sim.time().max(sim.time_step());
    let times: Vec<f64> = (0..=100).map(|k| t_end * k as f64 / 100.0).collect();
    let lengths = cumulative_length(&paths.paths, sides, &times);
    write_csv(
        &dir.join("cracks_time.csv"),
        times.iter().zip(&lengths).map(|(&time, l)| CrackLengthRow {
            time,
            radial: l[0],
            transverse: l[1],
            oblique: l[2],
        }),
    )?;
    let series = |label: &str, color: RGBColor, class: usize| plots::Series {
        label: label.into(),
        color,
        style: plots::Style::Line,
        y_err: vec![],
        points: times
            .iter()
            .zip(&lengths)
            .map(|(t, l)| (t * 1e3, l[class]))
            .collect(),
    };
    let chart = plots::LineChart {
        title: format!(
            "Crack length by class (α = {}°, zone {} cm apart)",
            opts.crack_angle_deg, opts.crack_paths.zone_radius
        ),
        x_label: "time t (ms)".into(),
        y_label: "cumulative crack length (cm)".into(),
        series: vec![
            series("radial", RGBColor(200, 30, 30), 0),
            series("transverse", RGBColor(30, 60, 200), 1),
            series("oblique", RGBColor(20, 150, 60), 2),
        ],
        log_x: false,
        log_y: false,
    };
    std::fs::write(dir.join("cracks_time.png"), chart.to_png()?)?;
    std::fs::write(dir.join("cracks_time.svg"), chart.to_svg()?)?;
    Ok(())
}

/// snapshots/: the pictures of the snapshots and states.csv.
fn write_snapshots(
    dir: &Path,
    sim: &Simulation,
    opts: &RunOptions,
    states: &[State],
) -> io::Result<()> {
    let snap = dir.join("snapshots");
    std::fs::create_dir_all(&snap)?;
    write_snapshot_images(&snap, sim, states, opts.svg)?;
    write_csv(
        &snap.join("states.csv"),
        states.iter().enumerate().flat_map(|(n, st)| {
            (0..st.x.len()).map(move |k| StateRow {
                snapshot: n,
                time: st.time,
                polygon: k,
                x: st.x[k].x,
                y: st.x[k].y,
                phi: st.phi[k],
                vx: st.v[k].x,
                vy: st.v[k].y,
                omega: st.omega[k],
            })
        }),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lean_folders_take_no_snapshots() {
        let lean = RunOptions {
            lean: true,
            ..RunOptions::default()
        };
        assert!(lean.validate().is_ok());
        for opts in [
            RunOptions {
                vtk: true,
                ..lean.clone()
            },
            RunOptions {
                snapshots: vec![1e-3],
                ..lean.clone()
            },
            RunOptions {
                snapshot_every: Some(1e-3),
                ..lean.clone()
            },
        ] {
            assert_eq!(opts.validate().unwrap_err().key, "--lean");
        }
    }
}
