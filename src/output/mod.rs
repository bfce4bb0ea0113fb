//! The run folder of SPEC.md: `config.toml`, `summary.json`, `polygons.csv`,
//! `vertices.csv`, `beams.csv`, `fragments.csv`, `crack.png`. Every writer
//! takes the folder to write into; [`crate::run`] makes that folder under a
//! temporary name and renames it when everything is written.

pub mod image;

use crate::fragments::{Fragment, moments};
use crate::sim::{EnergyBalance, Simulation};
use serde::Serialize;
use std::io;
use std::path::Path;

/// The run's scalars, as written to `summary.json`. Units: cgs.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// `brittle` version.
    pub version: String,
    /// Random seed.
    pub seed: u64,
    /// Disc radius R (cm).
    pub radius: f64,
    /// Projectile energy E_0 (erg).
    pub energy: f64,
    /// Slab thickness h (cm).
    pub thickness: f64,
    /// Mass of all polygons kept, m_tot (g).
    pub total_mass: f64,
    /// Projectile mass M_p (g).
    pub projectile_mass: f64,
    /// Projectile speed v₀ (cm/s).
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
    /// Time of the last break (s); null without breaks.
    pub last_break_time: Option<f64>,
    /// Mass discarded as slivers when cutting the disc (g).
    pub discarded_mass: f64,
    /// Energy balance at the end (erg).
    pub energy_balance: EnergyBalance,
    /// Total linear momentum at the end (g cm/s).
    pub momentum: [f64; 2],
    /// Neighbour-list rebuilds.
    pub neighbor_builds: u64,
    /// Wall-clock time of the simulation (s).
    pub wall_seconds: f64,
    /// Polygon-steps per wall-clock second.
    pub polygon_steps_per_second: f64,
}

impl Summary {
    /// The summary of a finished simulation that took `wall_seconds`.
    pub fn of(sim: &Simulation, frags: &[Fragment], wall_seconds: f64) -> Summary {
        let masses: Vec<f64> = frags.iter().map(|f| f.mass).collect();
        let (m1, m2) = moments(&masses);
        let (p, _) = sim.momentum();
        let cfg = &sim.cfg;
        let discarded_mass = sim.lattice.discarded_area * cfg.density * cfg.thickness;
        Summary {
            version: crate::VERSION.into(),
            seed: cfg.seed,
            radius: cfg.radius,
            energy: cfg.energy,
            thickness: cfg.thickness,
            total_mass: sim.bodies.total_mass(),
            projectile_mass: sim.projectile_mass,
            projectile_speed: sim.projectile_speed,
            n_projectile: sim.projectile.len(),
            n_polygons: sim.n_polygons(),
            n_beams: sim.beams.len(),
            n_broken: sim.breaks.len(),
            n_fragments: frags.len(),
            m_max: masses.first().copied().unwrap_or(0.0),
            m_second: masses.get(1).copied().unwrap_or(0.0),
            m1,
            m2,
            cracking_energy: sim.breaks.iter().map(|b| b.energy).sum(),
            duration: sim.time,
            steps: sim.steps,
            last_break_time: sim.last_break_time(),
            discarded_mass,
            energy_balance: sim.energy_balance(),
            momentum: [p.x, p.y],
            neighbor_builds: sim.neighbors.builds,
            wall_seconds,
            polygon_steps_per_second: sim.n_polygons() as f64 * sim.steps as f64
                / wall_seconds.max(1e-9),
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

/// Write every file of the run folder into `dir` (which must exist).
pub fn write_run(dir: &Path, sim: &Simulation, wall_seconds: f64) -> io::Result<Summary> {
    let (frags, frag_of) = sim.fragments();
    let summary = Summary::of(sim, &frags, wall_seconds);
    std::fs::write(dir.join("config.toml"), sim.cfg.to_toml())?;
    let mut json = serde_json::to_string_pretty(&summary).map_err(io::Error::other)?;
    json.push('\n');
    std::fs::write(dir.join("summary.json"), json)?;

    let b = &sim.bodies;
    let mut is_p = vec![false; b.len()];
    sim.projectile.iter().for_each(|&k| is_p[k] = true);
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
    )?;
    write_csv(
        &dir.join("vertices.csv"),
        (0..b.len()).flat_map(|k| {
            b.initial_verts(k).map(move |v| VertexRow {
                polygon: k,
                x: v.x,
                y: v.y,
            })
        }),
    )?;
    let mut event = vec![None; sim.beams.len()];
    for e in &sim.breaks {
        event[e.beam] = Some(*e);
    }
    let bm = &sim.beams;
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
    )?;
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
        }),
    )?;
    image::write_crack_png(&dir.join("crack.png"), sim, &frag_of, frags.len())?;
    Ok(summary)
}
