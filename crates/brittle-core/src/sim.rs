//! The simulation state and the time step, read top to bottom as its stages:
//! predict → world vertices → neighbours (rebuilt past the skin) → beam forces →
//! contact forces → correct → breaking → energy ledger. With several threads
//! each runs these stages on its own range of polygons (`sim/domain.rs`); the
//! force pass is `sim/forces.rs`.

use crate::beam::{Beams, BreakMode, breaks};
use crate::bed::{BedCounts, SharedSide};
use crate::bodies::Bodies;
use crate::config::{
    BondedOverlap, BreakMoment, Config, ConfigError, Integrator, Loading, TimeStep,
};
use crate::contact::{ContactLaw, ContactPower, MIN_AREA_FRACTION, TOUCH_FRACTION};
use crate::fragments::{Fragment, UnionFind, find_fragments};
use crate::geometry::{cross, to_world};
use crate::integrator::{
    Derivatives, GEAR_VELOCITY_DEPENDENT, Gear, correct_dofs, predict_dofs, split_derivatives,
    verlet_drift_dofs, verlet_kick_dofs,
};
use crate::lattice::Lattice;
use crate::loading::plate::PlateForce;
use crate::loading::platens::{
    ENERGY_EVERY, PlatenEnergy, PlatenForce, PlatenProgress, PlatenResult, PlatenRow,
};
use crate::loading::{Boundary, Setup};
use crate::neighbors::NeighborList;
use crate::timestep::{CriticalStep, critical_step};
use domain::{Adjacency, Domain, balanced_bounds, for_each_work};
use forces::ForceInputs;
use glam::DVec2;
use std::sync::Arc;
use std::time::Instant;

mod breaking;
mod domain;
mod forces;
mod ledger;
mod slots;
mod stages;

use breaking::test_breaks;
pub use ledger::{EnergyBalance, Ledger};
use stages::Clock;
pub use stages::StageSeconds;

/// One broken beam.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BreakEvent {
    /// Beam id.
    pub beam: usize,
    /// Simulated time of the break (s): the end of the step that removed
    /// the beam, or under `break_moment = "crossing"` the rule's crossing,
    /// within half a step of it.
    pub time: f64,
    /// Strain ε at the break (1).
    pub strain: f64,
    /// The end angle of larger magnitude at the break (rad).
    pub theta: f64,
    /// Which term of the rule dominated.
    pub mode: BreakMode,
    /// Elastic energy U_b released (erg): the beam's at its removal, or
    /// under `"crossing"` that less the kinetic energy of the impulse back to
    /// the crossing (the energy at the crossing).
    pub energy: f64,
}

/// The state of every polygon and beam at one moment: what a snapshot shows.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct State {
    /// Simulated time (s).
    pub time: f64,
    /// Centres of mass (cm).
    pub x: Vec<DVec2>,
    /// Rotations since t = 0 (rad).
    pub phi: Vec<f64>,
    /// Velocities (cm/s).
    pub v: Vec<DVec2>,
    /// Angular velocities (rad/s).
    pub omega: Vec<f64>,
    /// Whether each beam is intact.
    pub intact: Vec<bool>,
}

/// What of a simulation changes as it runs. With the configuration, which
/// rebuilds the rest (lattice, bodies, beams' constants, projectile, Δt),
/// it is all a restart needs to go on bit for bit ([`Simulation::save`],
/// [`Simulation::resume`]): the per-step buffers are recomputed by the next
/// predictor, the contact-pair hints only save time, and the domain bounds
/// change no bit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SavedSim {
    /// The integrator that made `r` (Gear's six derivatives, or Verlet's
    /// x, v, a with r3…r5 zero): a state is resumed only by the same one.
    pub integrator: Integrator,
    /// Derivatives 0..=5 of x, y, φ of every polygon.
    pub r: [Vec<f64>; 6],
    /// Whether each beam is intact.
    pub intact: Vec<bool>,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Broken beams in order of breaking.
    pub breaks: Vec<BreakEvent>,
    /// Energy ledger, with the last step's contact power.
    pub ledger: Ledger,
    /// The neighbour list: positions at its last build (cm), its pairs, and
    /// the number of builds.
    pub anchor: Vec<DVec2>,
    /// Candidate pairs of the neighbour list.
    pub pairs: Vec<(u32, u32)>,
    /// Neighbour-list builds so far.
    pub builds: u64,
    /// The force on the plate so far (plate loading; empty otherwise).
    pub plate_force: Vec<PlateForce>,
    /// The force on the platens so far (platens loading; empty otherwise,
    /// and in states saved before the loading existed).
    #[serde(default)]
    pub platen_force: Vec<PlatenForce>,
    /// The platen test's energy samples so far (empty otherwise).
    #[serde(default)]
    pub platen_energy: Vec<PlatenEnergy>,
}

/// A run that went numerically wrong ([`Simulation::check_health`]).
#[derive(Debug, thiserror::Error)]
#[error(
    "numerical blow-up at t = {time:e} s: {what} (worst polygon {polygon}); \
     time_step = {time_step:e} s is too large here (the disc's critical step is \
     {critical_time_step:.3e} s); a step that would be safe: time_step = {safe_time_step:.2e}"
)]
pub struct BlowUp {
    /// Simulated time (s).
    pub time: f64,
    /// The polygon where it shows: the first non-finite, or the one with
    /// the most kinetic energy.
    pub polygon: usize,
    /// What went wrong, with its numbers.
    pub what: String,
    /// The run's Δt (s).
    pub time_step: f64,
    /// Δt_crit of the disc (s).
    pub critical_time_step: f64,
    /// A step that would be safe (s): the integrator's default safety ×
    /// Δt_crit (its default `"auto"` step) if the run's step is larger, else a
    /// quarter of the run's step (a blow-up below the critical step comes
    /// from elsewhere: round-off at absurd moduli, an absurd energy).
    pub safe_time_step: f64,
}

/// A whole simulation.
///
/// Its state is read through accessors ([`Self::cfg`], [`Self::bodies`],
/// [`Self::time`], …) and changed only by the ways in that keep its
/// invariants: [`Self::new`], [`Self::resume`], [`Self::step`],
/// [`Self::set_velocities`].
pub struct Simulation {
    /// The resolved configuration.
    cfg: Config,
    /// The disc before impact (kept for the outputs).
    lattice: Lattice,
    /// Polygon properties.
    bodies: Bodies,
    /// Beams.
    beams: Beams,
    /// Gear state of x, y, φ of every polygon.
    gear: Gear,
    /// What the loading set up: E_0, the projectile's polygons, the
    /// boundary, the control parameters ([`crate::loading`]). Its
    /// `velocities` are in the Gear state, not kept here.
    loading: Setup,
    /// The force on the plate at every step it was touched (plate loading).
    plate_force: Vec<PlateForce>,
    /// The force on the platens at every step (platens loading).
    platen_force: Vec<PlatenForce>,
    /// The platen test's energies every [`ENERGY_EVERY`] steps.
    platen_energy: Vec<PlatenEnergy>,
    /// The platen test's peak so far and its stretch below the stop
    /// fraction ([`PlatenProgress::of`] the record).
    platen_progress: PlatenProgress,
    /// Simulated time (s).
    time: f64,
    /// Steps taken.
    steps: u64,
    /// Broken beams in order of breaking.
    breaks: Vec<BreakEvent>,
    /// Energy ledger.
    ledger: Ledger,
    /// Initial kinetic energy (erg): E_0 by construction.
    initial_energy: f64,
    /// Candidate contact pairs.
    neighbors: NeighborList,
    /// The disc's critical time step ([`crate::timestep`]); the step taken
    /// is `gear.dt`.
    critical: CriticalStep,
    law: ContactLaw,
    /// For each candidate pair (neighbour-list order), the intact beam that
    /// joins it, or [`NO_BEAM`] (for `bonded_contact = "no-friction"` and
    /// `bonded_overlap = "bed"`); redone when the list is rebuilt or a beam
    /// breaks.
    pair_beam: Vec<u32>,
    /// With `bonded_overlap = "bed"`, each beam's shared side as vertices of
    /// its two polygons ([`crate::bed`]); `None` where the side is not a
    /// side of both (such pairs are clipped exactly). Empty otherwise.
    bonded_sides: Vec<Option<SharedSide>>,
    /// What the bed decided in the steps this process took.
    bed_counts: BedCounts,
    /// The stop rule's shortest run (s): `min_duration_per_radius` × the
    /// specimen's extent, once (an outline's extent is a pass over its
    /// vertices, not for every step).
    min_duration: f64,
    /// Worker threads of the step (results do not depend on their number).
    threads: usize,
    /// Their pool; unused with one thread, which runs the step on the caller.
    pool: Arc<rayon::ThreadPool>,
    /// One domain per thread: its polygons, the beams and pairs that touch
    /// them, their slots and forces (see [`domain`]).
    domains: Vec<Domain>,
    /// For each polygon, its beams (static).
    beam_adj: Adjacency,
    /// The beams that break in this step (tested at the corrected state),
    /// ascending, until [`Self::break_beams`] removes them.
    new_breaks: Vec<BreakEvent>,
    /// The polygon ranges of the predictor's parallel region, one per
    /// thread (see [`predict_bounds`]).
    predict_bounds: Vec<usize>,
    /// World vertices at the predicted state (cm), polygon by polygon.
    world: Vec<DVec2>,
    /// Centres at the predicted state (cm).
    pos: Vec<DVec2>,
    /// Angles at the predicted state (rad).
    pred_phi: Vec<f64>,
    /// r1 at the predicted state: v_x, v_y (cm/s), ω (rad/s) per polygon.
    pred_rate: Vec<f64>,
    /// Time per stage of the steps this process took (wall-clock, never in
    /// a result; the force pass's stages in the domains until each step's
    /// end).
    stage_seconds: StageSeconds,
}

impl Simulation {
    /// Build the body, the beams and the loading of `cfg` (validated here).
    pub fn new(cfg: &Config) -> Result<Simulation, ConfigError> {
        cfg.validate()?;
        Simulation::with_lattice(cfg, crate::loading::body(cfg))
    }

    /// A simulation of the polygons and shared sides of `lattice` (a generated
    /// disc, or a hand-built set of cells in tests), with the loading of `cfg`.
    pub fn with_lattice(cfg: &Config, lattice: Lattice) -> Result<Simulation, ConfigError> {
        enough_polygons(cfg, &lattice)?;
        let bodies = Bodies::from_lattice(&lattice, cfg);
        let mut beams = Beams::from_lattice(&lattice, cfg);
        let mut loading = crate::loading::set_up(cfg, &lattice, &bodies, &mut beams)?;
        let v = std::mem::take(&mut loading.velocities);
        let n = bodies.len();
        let (x, vel, inv) = initial_dofs(&bodies, &v, loading.grips.iter().flatten().copied());
        let critical = critical_step(&bodies, &beams, cfg);
        let dt = chosen_time_step(cfg, &critical)?;
        let gear = Gear::new(x, vel, inv, dt, GEAR_VELOCITY_DEPENDENT);
        let law = ContactLaw {
            modulus_thickness: cfg.grain_modulus * cfg.thickness,
            damping_ratio: cfg.damping_ratio,
            tangential_damping: cfg.tangential_damping,
            friction: cfg.friction,
            min_area: MIN_AREA_FRACTION * cfg.cell_size * cfg.cell_size,
            touch_tolerance: TOUCH_FRACTION * cfg.cell_size,
        };
        let beams_len = beams.len();
        let (beam_i, beam_j) = (beams.i.clone(), beams.j.clone());
        let mut sim = Simulation {
            cfg: cfg.clone(),
            lattice,
            min_duration: cfg.least_duration(),
            threads: 1,
            pool: Arc::new(pool(1)),
            domains: Vec::new(),
            beam_adj: Adjacency::build(0, n, (0..beams_len).map(|b| (beam_i[b], beam_j[b]))),
            new_breaks: Vec::new(),
            predict_bounds: vec![0, n],
            world: bodies.verts.clone(),
            pos: bodies.x0.clone(),
            pred_phi: vec![0.0; n],
            pred_rate: vec![0.0; 3 * n],
            bodies,
            beams,
            gear,
            loading,
            plate_force: Vec::new(),
            platen_force: Vec::new(),
            platen_energy: Vec::new(),
            platen_progress: PlatenProgress::default(),
            time: 0.0,
            steps: 0,
            breaks: Vec::new(),
            ledger: Ledger::default(),
            initial_energy: 0.0,
            neighbors: NeighborList::new(cfg.neighbor_skin),
            critical,
            law,
            pair_beam: Vec::new(),
            bonded_sides: Vec::new(),
            bed_counts: BedCounts::default(),
            stage_seconds: StageSeconds::default(),
        };
        if cfg.bonded_overlap == BondedOverlap::Bed {
            sim.bonded_sides = sim.find_bonded_sides();
        }
        sim.set_domains(&[0, n]);
        sim.initial_energy = sim.energy_balance().kinetic;
        Ok(sim)
    }

    /// What changes as the simulation runs ([`SavedSim`]).
    pub fn save(&self) -> SavedSim {
        SavedSim {
            integrator: self.cfg.integrator,
            r: self.gear.r.clone(),
            intact: self.beams.intact.clone(),
            time: self.time,
            steps: self.steps,
            breaks: self.breaks.clone(),
            ledger: self.ledger,
            anchor: self.neighbors.anchor().to_vec(),
            pairs: self.neighbors.pairs.clone(),
            builds: self.neighbors.builds,
            plate_force: self.plate_force.clone(),
            platen_force: self.platen_force.clone(),
            platen_energy: self.platen_energy.clone(),
        }
    }

    /// The simulation of `cfg` at the moment `saved` was taken from it: the
    /// same next step, bit for bit, as the simulation that was saved. An
    /// error (what does not fit) if `saved` is not of a simulation of `cfg`.
    pub fn resume(cfg: &Config, saved: SavedSim) -> Result<Simulation, ResumeError> {
        let mut sim = Simulation::new(cfg)?;
        sim.restore(saved)?;
        Ok(sim)
    }

    /// Put this simulation in the state `saved` (of [`Self::save`], perhaps
    /// changed: a prescribed displacement, beams marked broken): its
    /// derivatives, beams, clock, breaks, ledger and neighbour list. The
    /// lattice and configuration stay. An error, and nothing changed, if
    /// `saved` is of another integrator or does not fit this disc (its
    /// arrays' lengths, a break of an intact or absent beam, a pair out of
    /// range).
    pub fn restore(&mut self, saved: SavedSim) -> Result<(), ResumeError> {
        if saved.integrator != self.cfg.integrator {
            return Err(ResumeError::Integrator {
                saved: saved.integrator.name(),
                asked: self.cfg.integrator.name(),
            });
        }
        let (n, nb) = (self.bodies.len(), self.beams.len());
        let fits = saved.r.iter().all(|v| v.len() == 3 * n)
            && saved.intact.len() == nb
            && (saved.builds == 0 || saved.anchor.len() == n)
            && saved
                .breaks
                .iter()
                .all(|e| e.beam < nb && !saved.intact[e.beam])
            && saved.pairs.iter().all(|&(i, j)| i < j && (j as usize) < n);
        if !fits {
            return Err(ResumeError::OtherDisc {
                polygons: n,
                beams: nb,
            });
        }
        self.gear.r = saved.r;
        self.beams.intact = saved.intact;
        self.time = saved.time;
        self.steps = saved.steps;
        self.breaks = saved.breaks;
        self.ledger = saved.ledger;
        self.plate_force = saved.plate_force;
        self.platen_progress =
            PlatenProgress::of(&saved.platen_force, self.cfg.platen_stop_fraction());
        self.platen_force = saved.platen_force;
        self.platen_energy = saved.platen_energy;
        self.neighbors
            .restore(saved.anchor, saved.pairs, saved.builds);
        self.mark_bonded_pairs();
        for d in &mut self.domains {
            d.set_pairs(&self.neighbors.pairs);
        }
        Ok(())
    }

    /// The resolved configuration.
    pub fn cfg(&self) -> &Config {
        &self.cfg
    }

    /// The disc before impact (kept for the outputs).
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// The polygons' properties (masses, inertias, body-frame vertices).
    pub fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    /// The beams, intact and broken.
    pub fn beams(&self) -> &Beams {
        &self.beams
    }

    /// The integrator's state of x, y, φ of every polygon (its `dt` the
    /// step taken, s).
    pub fn gear(&self) -> &Gear {
        &self.gear
    }

    /// What the loading set up: E_0, the projectile's polygons, the
    /// boundary, the control parameters ([`crate::loading`]).
    pub fn loading(&self) -> &Setup {
        &self.loading
    }

    /// The force on the plate at every step it was touched (plate loading).
    pub fn plate_force(&self) -> &[PlateForce] {
        &self.plate_force
    }

    /// The force on the platens at every step (platens loading).
    pub fn platen_force(&self) -> &[PlatenForce] {
        &self.platen_force
    }

    /// A platen test's record in bins and what it measured (platens
    /// loading; `None` otherwise). It failed if the stop rule ended it.
    pub fn platen_test(&self) -> Option<(Vec<PlatenRow>, PlatenResult)> {
        if self.cfg.loading != Loading::Platens {
            return None;
        }
        let rows = crate::loading::platens::bins(
            &self.platen_force,
            self.gear.dt,
            self.cfg.platen_speed(),
        );
        let failed = self.cfg.fixed_duration().is_none()
            && self.finished()
            && self.time < self.cfg.max_duration - 0.5 * self.gear.dt;
        // The length the closure strains: between the platens, the
        // specimen's extent along x; between grips, their rows' centroids.
        let row_x = |row: &[usize]| {
            row.iter().map(|&k| self.bodies.x0[k].x).sum::<f64>() / row.len() as f64
        };
        let gauge = match &self.loading.grips {
            [left, right] if !left.is_empty() && !right.is_empty() => row_x(right) - row_x(left),
            _ => match self.loading.boundary {
                Boundary::Platens([l, r]) => r.line_x - l.line_x,
                _ => 0.0,
            },
        };
        let result = PlatenResult::of(&rows, &self.platen_energy, &self.cfg, gauge, failed);
        Some((rows, result))
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Broken beams in order of breaking.
    pub fn breaks(&self) -> &[BreakEvent] {
        &self.breaks
    }

    /// The energy ledger.
    pub fn ledger(&self) -> &Ledger {
        &self.ledger
    }

    /// Initial kinetic energy (erg): E_0 by construction.
    pub fn initial_energy(&self) -> f64 {
        self.initial_energy
    }

    /// The energy put in so far (erg): E_0, plus the work of driven
    /// platens ([`crate::loading::platens`]), which is all of it there.
    pub fn input_energy(&self) -> f64 {
        self.initial_energy + self.ledger.platen_work
    }

    /// The candidate contact pairs.
    pub fn neighbors(&self) -> &NeighborList {
        &self.neighbors
    }

    /// The disc's critical time step ([`crate::timestep`]).
    pub fn critical(&self) -> &CriticalStep {
        &self.critical
    }

    /// Number of polygons.
    pub fn n_polygons(&self) -> usize {
        self.bodies.len()
    }

    /// The time step Δt taken (s): `time_step`, or its `"auto"` value.
    pub fn time_step(&self) -> f64 {
        self.gear.dt
    }

    /// What a user should know before the run: a fixed step above the
    /// critical one, or a projectile that strains its beams past ε_max in
    /// one step (v₀ Δt > ε_max a: the impact is not resolved in time).
    pub fn warnings(&self) -> Vec<String> {
        let (dt, c) = (self.time_step(), &self.cfg);
        let mut w = Vec::new();
        if dt > self.critical.time_step {
            w.push(format!(
                "time_step = {dt:e} s exceeds this disc's critical step {:.3e} s \
                 (ω_max = {:.3e} rad/s at polygon {}): expect the run to blow up",
                self.critical.time_step, self.critical.omega_max, self.critical.polygon
            ));
        }
        let per_step = self.loading.max_speed * dt;
        if per_step > c.strain_max * c.cell_size {
            let who = match c.loading {
                crate::config::Loading::Projectile => "the projectile",
                _ => "the fastest polygon",
            };
            w.push(format!(
                "{who} moves {per_step:.3e} cm per step (v_0 = {:.3e} cm/s, \
                 time_step = {dt:e} s), more than strain_max × cell_size = {:.3e} cm: \
                 its beams break within one step, unresolved; lower energy or time_step",
                self.loading.max_speed,
                c.strain_max * c.cell_size
            ));
        }
        let least = self.loading.contact_delay + self.min_duration;
        if c.fixed_duration().is_none() && c.loading != Loading::Platens && least >= c.max_duration
        {
            w.push(format!(
                "the stop rule's least duration here ({least:e} s: min_duration_per_radius × \
                 the specimen's extent, from the impact) is not below max_duration = {:e} s, \
                 so the run stops at max_duration whether or not it is still breaking; \
                 raise max_duration (e.g. to {:e} s)",
                c.max_duration,
                2.5 * least
            ));
        }
        w
    }

    /// Use `threads` worker threads for the step (default 1). Results are
    /// bit-identical for any number: every beam and pair writes its own slot,
    /// and each polygon sums its slots in a fixed order.
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
        self.pool = Arc::new(pool(self.threads));
        self.predict_bounds = predict_bounds(&self.bodies, self.threads);
        // Balanced by the work estimate now, or at the first neighbour-list
        // build if there was none yet; then by time.
        if self.neighbors.builds > 0 {
            self.move_bounds(&self.work_estimate());
        } else {
            self.set_domains(&balanced_bounds(
                &vec![1.0; self.bodies.len()],
                self.threads,
            ));
        }
    }

    /// Run `f` with the step's thread pool entered once: a loop of steps
    /// inside it avoids handing every step over to the pool's threads.
    pub fn in_pool<R: Send>(&mut self, f: impl FnOnce(&mut Simulation) -> R + Send) -> R {
        if self.threads == 1 {
            return f(self);
        }
        let pool = Arc::clone(&self.pool);
        pool.install(|| f(self))
    }

    /// Advance by one time step Δt.
    ///
    /// ```
    /// use brittle_core::config::Config;
    /// use brittle_core::sim::Simulation;
    ///
    /// // R = 5 cm (≈ 80 polygons) at the paper's specific energy.
    /// let cfg = Config { radius: 5.0, energy: 1.0e7, ..Config::default() };
    /// let mut sim = Simulation::new(&cfg).unwrap();
    /// let dt = sim.time_step();
    /// for _ in 0..200 {
    ///     sim.step();
    /// }
    /// assert_eq!(sim.steps(), 200);
    /// assert!((sim.time() - 200.0 * dt).abs() <= 1e-9 * sim.time());
    /// // The projectile has struck: beams near the impact point broke.
    /// assert!(!sim.breaks().is_empty());
    /// ```
    pub fn step(&mut self) {
        if self.threads == 1 || self.pool.current_thread_index().is_some() {
            self.stages();
        } else {
            let pool = Arc::clone(&self.pool);
            pool.install(|| self.stages());
        }
    }

    /// The stages of one step, in order: two parallel regions, each followed
    /// by a short serial part; each stage timed ([`StageSeconds`]).
    fn stages(&mut self) {
        let mut clock = Clock::start();
        self.predict_world();
        clock.lap(&mut self.stage_seconds.predict);
        self.update_neighbors();
        clock.lap(&mut self.stage_seconds.neighbors);
        self.forces_and_correct();
        self.finish_step();
    }

    /// The time per stage of the steps this process took ([`StageSeconds`]).
    pub fn stage_seconds(&self) -> StageSeconds {
        self.stage_seconds
    }

    /// With `bonded_overlap = "bed"`, how often the bed decided a bonded pair
    /// within reach and how often it left it to the exact clip, in the steps
    /// this process took; `None` under `"clip"`.
    pub fn bed_counts(&self) -> Option<BedCounts> {
        (self.cfg.bonded_overlap == BondedOverlap::Bed).then_some(self.bed_counts)
    }

    /// Each beam's shared side as vertices of its polygons at t = 0, its ends
    /// within 1e-9 of the larger polygon's size of a vertex of both.
    fn find_bonded_sides(&self) -> Vec<Option<SharedSide>> {
        let b = &self.bodies;
        let world = |k: usize| -> Vec<DVec2> {
            b.verts[b.start[k]..b.start[k + 1]]
                .iter()
                .map(|v| *v + b.x0[k])
                .collect()
        };
        (0..self.beams.len())
            .map(|n| {
                let (i, j) = (self.beams.i[n] as usize, self.beams.j[n] as usize);
                let tol = 1e-9 * b.radius_bound[i].max(b.radius_bound[j]);
                SharedSide::find(&world(i), &world(j), self.beams.side[n], tol)
            })
            .collect()
    }

    /// Rebuild the neighbour list if a polygon moved past the skin; then
    /// mark the bonded pairs and share the pairs among the domains.
    fn update_neighbors(&mut self) {
        if self.neighbors.update(&self.pos, &self.bodies.radius_bound) {
            self.mark_bonded_pairs();
            self.share_pairs();
        }
    }

    /// The serial end of a step: the breaks across domain boundaries, the
    /// contact power, the clock, the domain balance, the breaks, the ledger.
    fn finish_step(&mut self) {
        // The force pass's stages, as the domains timed them (their order
        // is fixed; the sums are wall-clock, never in a result).
        for d in &mut self.domains {
            self.stage_seconds
                .add_times(&std::mem::take(&mut d.stage_seconds));
            self.bed_counts += std::mem::take(&mut d.bed_counts);
        }
        let mut clock = Clock::start();
        self.collect_breaks();
        clock.lap(&mut self.stage_seconds.breaks);
        let power = self.contact_power();
        self.time = self.end_of_step();
        self.steps += 1;
        self.record_wall_force();
        if self.domains.len() > 1 && self.steps.is_multiple_of(BALANCE_EVERY) {
            self.balance_by_time();
        }
        clock.lap(&mut self.stage_seconds.ledger);
        self.break_beams();
        clock.lap(&mut self.stage_seconds.breaks);
        self.account(power);
        if self.cfg.break_moment == BreakMoment::Crossing && !self.new_breaks.is_empty() {
            // The impulses back to the crossings changed the step-end
            // velocities between Verlet's two half kicks: this step's half of
            // the contacts' trapezoid is at the velocities before them (the
            // first half kick's), the next step's at those after (its own).
            self.ledger.last_power = self.contact_power_at_step_end();
        }
        // A platen test's energies, once the step's breaks and contact work
        // are booked.
        if self.cfg.loading == Loading::Platens && self.steps.is_multiple_of(ENERGY_EVERY) {
            self.record_platen_energy();
        }
        clock.lap(&mut self.stage_seconds.ledger);
        self.stage_seconds.steps += 1;
    }

    /// The simulated time at the end of the step being taken (s): when its
    /// breaks happen.
    fn end_of_step(&self) -> f64 {
        (self.steps + 1) as f64 * self.gear.dt
    }

    /// Centre of mass (cm) and angle (rad) of polygon `k` in the current Gear state.
    #[inline]
    fn centre(&self, k: usize) -> (DVec2, f64) {
        centre_in(&self.gear.r[0], k)
    }

    /// First parallel region: each thread predicts a range of polygons and
    /// places them (world vertices, centres, and copies of the predicted
    /// angles and rates that the force pass reads while the corrector changes
    /// the state). The ranges are not the domains: this work is the same for
    /// every polygon, so they split the vertices evenly ([`predict_bounds`]),
    /// while the domains split the force pass's time.
    fn predict_world(&mut self) {
        let (dt, b, scheme) = (self.gear.dt, &self.bodies, self.cfg.integrator);
        let mut rest = (
            self.gear.r.each_mut().map(|v| v.as_mut_slice()),
            &mut self.pos[..],
            &mut self.world[..],
            &mut self.pred_phi[..],
            &mut self.pred_rate[..],
        );
        let work = self.predict_bounds.windows(2).map(|w| {
            let (lo, hi) = (w[0], w[1]);
            let n = hi - lo;
            let nv = b.start[hi] - b.start[lo];
            let (r, r_rest) = split_derivatives(std::mem::take(&mut rest.0), 3 * n);
            let (pos, pos_rest) = std::mem::take(&mut rest.1).split_at_mut(n);
            let (world, world_rest) = std::mem::take(&mut rest.2).split_at_mut(nv);
            let (phi, phi_rest) = std::mem::take(&mut rest.3).split_at_mut(n);
            let (rate, rate_rest) = std::mem::take(&mut rest.4).split_at_mut(3 * n);
            rest = (r_rest, pos_rest, world_rest, phi_rest, rate_rest);
            (lo, r, pos, world, phi, rate)
        });
        for_each_work(
            self.predict_bounds.len() > 2,
            work,
            |(lo, mut r, pos, world, phi, rate)| {
                match scheme {
                    Integrator::Gear => {
                        predict_dofs(dt, &mut r);
                        rate.copy_from_slice(r[1]);
                    }
                    Integrator::Verlet => verlet_drift_dofs(dt, &mut r, rate),
                }
                update_world(b, lo, &r, pos, world);
                for (phi, q) in phi.iter_mut().zip(r[0].chunks_exact(3)) {
                    *phi = q[2];
                }
            },
        );
    }

    /// Second parallel region: every domain computes the beams and pairs
    /// that touch it at the predicted state, sums its polygons' forces,
    /// corrects them and tests its beams near breaking at the corrected
    /// state (those across a domain boundary: [`Self::collect_breaks`]).
    fn forces_and_correct(&mut self) {
        let inputs = ForceInputs {
            cfg: &self.cfg,
            law: &self.law,
            bodies: &self.bodies,
            beams: &self.beams,
            pos: &self.pos,
            phi: &self.pred_phi,
            rate: &self.pred_rate,
            world: &self.world,
            pairs: &self.neighbors.pairs,
            pair_beam: &self.pair_beam,
            bonded_sides: &self.bonded_sides,
            boundary: &self.loading.boundary,
            time: self.end_of_step(),
        };
        let (dt, c, inv_mass) = (self.gear.dt, &self.gear.c, &self.gear.inv_mass[..]);
        let time = self.end_of_step();
        let (breaking, scheme) = (self.cfg.breaking, self.cfg.integrator);
        let mut rest = self.gear.r.each_mut().map(|v| v.as_mut_slice());
        let parallel = self.domains.len() > 1;
        let work = self.domains.iter_mut().map(|d| {
            let (r, r_rest) = split_derivatives(std::mem::take(&mut rest), 3 * (d.hi - d.lo));
            rest = r_rest;
            (d, r)
        });
        for_each_work(parallel, work, |(d, mut r)| {
            let start = parallel.then(Instant::now);
            let mut clock = Clock::start();
            let mut t = StageSeconds::default();
            inputs.beam_forces(d);
            clock.lap(&mut t.beams);
            inputs.contact_forces(d);
            clock.lap(&mut t.contacts);
            inputs.gather_forces(d);
            clock.lap(&mut t.gather);
            inputs.boundary_forces(d);
            clock.lap(&mut t.contacts);
            let inv_mass = &inv_mass[3 * d.lo..3 * d.hi];
            match scheme {
                Integrator::Gear => correct_dofs(dt, c, &mut r, inv_mass, &d.force),
                Integrator::Verlet => verlet_kick_dofs(dt, &mut r, inv_mass, &d.force),
            }
            clock.lap(&mut t.correct);
            d.breaks.clear();
            d.across.clear();
            if breaking {
                test_breaks(&inputs, d, [&r[0][..], &r[1][..], &r[2][..]], dt, time);
            }
            clock.lap(&mut t.breaks);
            d.stage_seconds.add_times(&t);
            if let Some(start) = start {
                d.busy += start.elapsed().as_secs_f64();
            }
        });
    }

    /// The force on the plate in this step (its contacts in polygon
    /// order), kept if it was touched; or on each platen, kept every step,
    /// and the platens' work.
    fn record_wall_force(&mut self) {
        if !self.loading.grips[0].is_empty() {
            self.record_grip_force();
            return;
        }
        let walls = self.loading.boundary.walls();
        if walls.is_empty() {
            return;
        }
        // Per wall: the force on it (minus its forces on the polygons), in
        // polygon order; and the power of its forces on them, F · u.
        let (mut force, mut power, mut contacts) = ([DVec2::ZERO; 2], 0.0, 0);
        for d in &self.domains {
            for c in &d.boundary {
                force[c.wall as usize] -= c.force;
                power += c.force.x * walls[c.wall as usize].velocity;
                contacts += 1;
            }
        }
        match self.loading.boundary {
            Boundary::Plate(_) => {
                if contacts > 0 {
                    self.plate_force.push(PlateForce {
                        time: self.time,
                        force: force[0].x,
                        contacts,
                    });
                }
            }
            Boundary::Platens(_) => {
                let f = PlatenForce {
                    time: self.time,
                    left: -force[0].x,
                    right: force[1].x,
                    contacts,
                };
                self.record_platen(f, power);
            }
            Boundary::Free => {}
        }
    }

    /// A platen test's energies now ([`PlatenEnergy`]).
    fn record_platen_energy(&mut self) {
        let e = self.energy_balance();
        let u = self.cfg.platen_speed();
        let grips: f64 = self
            .loading
            .grips
            .iter()
            .flatten()
            .map(|&k| 0.5 * self.bodies.mass[k] * u * u)
            .sum();
        self.platen_energy.push(PlatenEnergy {
            time: self.time,
            kinetic: e.kinetic - grips,
            elastic: e.beam_elastic + e.contact_elastic,
        });
    }

    /// A tension test's grips: the force on each (dyne, positive in
    /// tension) is what its polygons' beams and contacts pull them back
    /// with along x, summed in polygon order; the grips' power is the force
    /// they apply, minus that, times their polygons' x velocity (∓u, unless
    /// a caller set it otherwise).
    fn record_grip_force(&mut self) {
        let force_x = |k: usize| {
            let d = self
                .domains
                .iter()
                .find(|d| (d.lo..d.hi).contains(&k))
                .expect("every polygon is in a domain");
            d.force[3 * (k - d.lo)]
        };
        let sum = |end: &[usize]| end.iter().fold(0.0, |s, &k| s + force_x(k));
        let (left, right) = (sum(&self.loading.grips[0]), -sum(&self.loading.grips[1]));
        let f = PlatenForce {
            time: self.time,
            left,
            right,
            contacts: (self.loading.grips[0].len() + self.loading.grips[1].len()) as u32,
        };
        let r1 = &self.gear.r[1];
        let power = self
            .loading
            .grips
            .iter()
            .flatten()
            .fold(0.0, |p, &k| p - force_x(k) * r1[3 * k]);
        self.record_platen(f, power);
    }

    /// A platen test's step: its force record, the stop rule's progress,
    /// and the platens' (or grips') power `power` (erg/s) into their work
    /// by the trapezoid rule.
    fn record_platen(&mut self, f: PlatenForce, power: f64) {
        self.platen_progress
            .record(&f, self.cfg.platen_stop_fraction());
        self.platen_force.push(f);
        let l = &mut self.ledger;
        l.platen_work += 0.5 * self.gear.dt * (l.last_platen_power + power);
        l.last_platen_power = power;
    }

    /// Find the intact beam joining each candidate pair, from the beams of
    /// their first polygon (a handful each): done only when the list
    /// changes, not per pair per step.
    fn mark_bonded_pairs(&mut self) {
        self.pair_beam.clear();
        for &(i, j) in &self.neighbors.pairs {
            self.pair_beam.push(self.beam_joining(i, j));
        }
    }

    /// After breaks, the pairs whose beam broke: the next intact beam
    /// joining them, if any. What [`Self::mark_bonded_pairs`] would give,
    /// since beams only break: a pair's first intact beam that is still
    /// intact is still its first. One pass over the marks instead of a
    /// search of every pair's beams (≈ 15% of a step with breaks).
    fn unmark_broken_pairs(&mut self) {
        for n in 0..self.pair_beam.len() {
            let b = self.pair_beam[n];
            if b != NO_BEAM && !self.beams.intact[b as usize] {
                let (i, j) = self.neighbors.pairs[n];
                self.pair_beam[n] = self.beam_joining(i, j);
            }
        }
    }

    /// The first intact beam (by polygon `i`'s beams) joining `i` and `j`,
    /// or [`NO_BEAM`].
    fn beam_joining(&self, i: u32, j: u32) -> u32 {
        let beams = &self.beams;
        self.beam_adj
            .of(i as usize)
            .find(|&(b, _)| beams.intact[b] && (beams.i[b] == j || beams.j[b] == j))
            .map_or(NO_BEAM, |(b, _)| b as u32)
    }

    /// Give every polygon a new velocity, as a loading does at t = 0: `v`
    /// holds v_x, v_y (cm/s) and ω (rad/s) of each polygon in turn (3 n
    /// values). E_0 ([`Self::initial_energy`]) grows by the change of
    /// kinetic energy, the work of whatever gave it, so the energy ledger
    /// stays balanced. The acceleration (the forces at this state) is kept;
    /// the third to fifth Gear derivatives, which belong to the old motion,
    /// are reset (all zero at t = 0 anyway). An error names `velocities`
    /// when `v` is not 3 n finite numbers, and nothing changes then.
    pub fn set_velocities(&mut self, v: &[f64]) -> Result<(), ConfigError> {
        let n = self.bodies.len();
        if v.len() != 3 * n || v.iter().any(|x| !x.is_finite()) {
            return Err(ConfigError {
                key: "velocities".into(),
                value: format!("{} values", v.len()),
                allowed: format!(
                    "3 finite numbers (v_x, v_y cm/s, ω rad/s) for each of the {n} polygons"
                ),
            });
        }
        let kinetic = |s: &Simulation| s.energy_balance().kinetic;
        let before = kinetic(self);
        self.gear.r[1].copy_from_slice(v);
        for r in self.gear.r.iter_mut().skip(3) {
            r.fill(0.0);
        }
        self.initial_energy += kinetic(self) - before;
        Ok(())
    }

    /// Velocity (cm/s) and angular velocity (rad/s) of polygon `k`.
    pub fn velocity(&self, k: usize) -> (DVec2, f64) {
        let r = &self.gear.r[1];
        (DVec2::new(r[3 * k], r[3 * k + 1]), r[3 * k + 2])
    }

    /// Centre (cm) and rotation (rad) of polygon `k`.
    pub fn position(&self, k: usize) -> (DVec2, f64) {
        self.centre(k)
    }

    /// The state now.
    pub fn state(&self) -> State {
        let n = self.bodies.len();
        let (x, phi): (Vec<DVec2>, Vec<f64>) = (0..n).map(|k| self.centre(k)).unzip();
        let (v, omega): (Vec<DVec2>, Vec<f64>) = (0..n).map(|k| self.velocity(k)).unzip();
        State {
            time: self.time,
            x,
            phi,
            v,
            omega,
            intact: self.beams.intact.clone(),
        }
    }

    /// Time of the last break (s), if any.
    pub fn last_break_time(&self) -> Option<f64> {
        self.breaks.last().map(|b| b.time)
    }

    /// Whether the run is over: a fixed `duration`, or the stop rule of MODEL §1.10.
    pub fn finished(&self) -> bool {
        let c = &self.cfg;
        let eps = 0.5 * self.gear.dt;
        match c.fixed_duration() {
            Some(d) => self.time >= d - eps,
            None => {
                if c.reached_cap(self.time, self.gear.dt) {
                    return true;
                }
                if c.loading == Loading::Platens {
                    // Failed: a beam broke and the load has stayed below
                    // the stop fraction of its peak for quiet_time.
                    let below = self.platen_progress.below_since;
                    return !self.breaks.is_empty()
                        && below.is_some_and(|t| self.time - t >= c.quiet_time - eps);
                }
                // From the moment the impact can begin (0 but for a gap
                // to close: the plate's offset, the discs' gap).
                let t0 = self.loading.contact_delay;
                let quiet =
                    self.time - self.last_break_time().unwrap_or(0.0).max(t0) >= c.quiet_time - eps;
                self.time >= t0 + self.min_duration - eps && quiet
            }
        }
    }

    /// Check for a numerical blow-up (a pass over the polygons and beams,
    /// meant for every few hundred steps; the same verdict for any thread
    /// count, as the state is): the state is finite, the energy ledger's
    /// error is within `max_energy_error` × E_0, and no polygon has more
    /// kinetic energy than E_0 (1 + `max_energy_error`), all the energy there
    /// is (its speed bound √(2 E_0 (1 + max_energy_error) / m)).
    pub fn check_health(&self) -> Result<(), BlowUp> {
        let blow_up = |polygon: usize, what: String| {
            let dt = self.gear.dt;
            let crit = self.critical.time_step;
            let auto = self.cfg.integrator.default_safety() * crit;
            Err(BlowUp {
                time: self.time,
                polygon,
                what,
                time_step: dt,
                critical_time_step: crit,
                safe_time_step: if dt > auto { auto } else { 0.25 * dt },
            })
        };
        let per_dof = [&self.gear.r[0], &self.gear.r[1], &self.gear.r[2]];
        if let Some(d) = per_dof
            .iter()
            .find_map(|r| r.iter().position(|v| !v.is_finite()))
        {
            return blow_up(d / 3, "the state became non-finite".into());
        }
        let (mut worst, mut worst_kinetic) = (0, 0.0);
        for k in 0..self.bodies.len() {
            let (v, w) = self.velocity(k);
            let kinetic = 0.5 * self.bodies.mass[k] * v.length_squared()
                + 0.5 * self.bodies.inertia[k] * w * w;
            if kinetic > worst_kinetic {
                (worst, worst_kinetic) = (k, kinetic);
            }
        }
        let (e0, tol) = (self.input_energy(), self.cfg.max_energy_error);
        let error = self.energy_balance().error;
        if !error.is_finite() || error.abs() > tol * e0 {
            return blow_up(
                worst,
                format!(
                    "the energy ledger's error reached {:.3e} E_0 (max_energy_error = {tol})",
                    error / e0
                ),
            );
        }
        if worst_kinetic > (1.0 + tol) * e0 {
            let speed = self.velocity(worst).0.length();
            return blow_up(
                worst,
                format!(
                    "polygon {worst} has kinetic energy {:.3e} E_0 (speed {speed:.3e} cm/s), \
                     more than the E_0 (1 + max_energy_error) there is",
                    worst_kinetic / e0
                ),
            );
        }
        Ok(())
    }

    /// Fragments now, and the fragment id of every polygon.
    pub fn fragments(&self) -> (Vec<Fragment>, Vec<usize>) {
        let n = self.bodies.len();
        let (mut x, mut v, mut w) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        for k in 0..n {
            x.push(self.centre(k).0);
            let (vk, wk) = self.velocity(k);
            v.push(vk);
            w.push(wk);
        }
        let bonds = (0..self.beams.len())
            .filter(|&b| self.beams.intact[b])
            .map(|b| (self.beams.i[b] as usize, self.beams.j[b] as usize));
        find_fragments(&self.bodies.mass, &self.bodies.inertia, &x, &v, &w, bonds)
    }

    /// The breaks up to the step that reached `t` (s), in the order they
    /// came: those before t + Δt/2, which a run of `duration = t` takes
    /// (it ends at the first step at or past t − Δt/2). Under
    /// `break_moment = "crossing"` a break's time is its crossing, within
    /// half a step of the step that removed it, so a break of that last
    /// step can fall on either side.
    pub fn broken_by(&self, t: f64) -> impl Iterator<Item = &BreakEvent> + Clone {
        let until = t + 0.5 * self.gear.dt;
        // Filtered, not cut: under "crossing" one step's crossings are not
        // in time order.
        self.breaks.iter().filter(move |b| b.time < until)
    }

    /// The fragment masses (g, largest first) at an earlier time `t` (s):
    /// the components of the beams intact then, those intact now and those
    /// that broke after the step that reached `t` (a break within half a
    /// step of `t` counts as before it, as [`Simulation::finished`] ends a
    /// run of `duration = t` there). At `t` = now, the masses of
    /// [`Simulation::fragments`]. Beams never mend, so the past is the
    /// present with the later breaks undone.
    pub fn fragment_masses_at(&self, t: f64) -> Vec<f64> {
        let n = self.bodies.len();
        let mut intact_then = self.beams.intact.clone();
        let until = t + 0.5 * self.gear.dt;
        // The complement of broken_by(t): the breaks after it, undone.
        for b in self.breaks.iter().filter(|b| b.time >= until) {
            intact_then[b.beam] = true;
        }
        let mut uf = UnionFind::new(n);
        for b in (0..self.beams.len()).filter(|&b| intact_then[b]) {
            uf.union(self.beams.i[b] as usize, self.beams.j[b] as usize);
        }
        let mut mass = vec![0.0; n];
        for k in 0..n {
            let root = uf.find(k);
            mass[root] += self.bodies.mass[k];
        }
        // Summed in polygon order per component, as `find_fragments` does.
        let mut masses: Vec<f64> = (0..n)
            .filter(|&k| uf.find(k) == k)
            .map(|k| mass[k])
            .collect();
        masses.sort_by(|a, b| b.total_cmp(a));
        masses
    }
}

/// World vertices and centres of polygons `lo..` from their (predicted)
/// state `r`; `world` starts at the first vertex of polygon `lo`.
#[inline(never)] // a stage of the step: keep it visible in profiles
fn update_world(
    b: &Bodies,
    lo: usize,
    r: &Derivatives<'_>,
    pos: &mut [DVec2],
    world: &mut [DVec2],
) {
    let base = b.start[lo];
    // Slices and zips rather than indices: no bounds check per vertex.
    let ends = b.start[lo..].windows(2);
    for ((pos, q), se) in pos.iter_mut().zip(r[0].chunks_exact(3)).zip(ends) {
        let x = DVec2::new(q[0], q[1]);
        // libm, not the platform's sin/cos: the same bits on every machine.
        let (s, c) = libm::sincos(q[2]);
        *pos = x;
        let (lo, hi) = (se[0], se[1]);
        for (w, v) in world[lo - base..hi - base].iter_mut().zip(&b.verts[lo..hi]) {
            *w = to_world(*v, c, s, x);
        }
    }
}

/// Centre of mass (cm) and angle (rad) of the `k`-th polygon of `r0`, the
/// positions (x, y, φ per polygon) of the Gear state or of a part of it.
#[inline]
fn centre_in(r0: &[f64], k: usize) -> (DVec2, f64) {
    (DVec2::new(r0[3 * k], r0[3 * k + 1]), r0[3 * k + 2])
}

/// A specimen too small for two polygons of `cell_size` is refused, naming
/// its size key.
fn enough_polygons(cfg: &Config, lattice: &Lattice) -> Result<(), ConfigError> {
    if lattice.cells.len() >= 2 {
        return Ok(());
    }
    let key = match cfg.specimen {
        crate::config::Specimen::Disc | crate::config::Specimen::Ring => "radius",
        crate::config::Specimen::Rectangle => "width",
        crate::config::Specimen::Polygon => "outline",
    };
    Err(ConfigError {
        key: key.into(),
        value: format!("a specimen of extent {} cm", cfg.extent()),
        allowed: "large enough for at least two polygons of cell_size".into(),
    })
}

/// The integrator's degrees of freedom at t = 0, x, y, φ per polygon: the
/// positions, the velocities `v` (cm/s, no rotation) and 1/m, 1/m, 1/J. A
/// tension test's `grips` drive their polygons' x: infinite mass along it,
/// so no force changes their velocity.
fn initial_dofs(
    bodies: &Bodies,
    v: &[DVec2],
    grips: impl Iterator<Item = usize>,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = bodies.len();
    let mut x = Vec::with_capacity(3 * n);
    let mut vel = Vec::with_capacity(3 * n);
    let mut inv = Vec::with_capacity(3 * n);
    for k in 0..n {
        x.extend([bodies.x0[k].x, bodies.x0[k].y, 0.0]);
        vel.extend([v[k].x, v[k].y, 0.0]);
        inv.extend([
            1.0 / bodies.mass[k],
            1.0 / bodies.mass[k],
            1.0 / bodies.inertia[k],
        ]);
    }
    for k in grips {
        inv[3 * k] = 0.0;
    }
    (x, vel, inv)
}

/// Δt (s): the fixed one, or `time_step_safety` × Δt_crit; refused when
/// there is none (no beam bounds it) or when the run would take more than
/// `max_steps` steps.
fn chosen_time_step(cfg: &Config, critical: &CriticalStep) -> Result<f64, ConfigError> {
    let dt = match cfg.time_step {
        TimeStep::Fixed(dt) => dt,
        TimeStep::Auto => cfg.time_step_safety() * critical.time_step,
    };
    // A set of polygons with no beam (a hand-built one; a generated disc
    // always has beams) has no ω_max, so no automatic step.
    if !(dt.is_finite() && dt > 0.0) {
        return Err(ConfigError {
            key: "time_step".into(),
            value: "\"auto\"".into(),
            allowed: format!(
                "a fixed step in s here: the automatic one is {dt:e} s (no beam to bound it)"
            ),
        });
    }
    let longest = cfg.fixed_duration().unwrap_or(cfg.max_duration);
    let steps = (longest / dt).ceil();
    if steps > cfg.max_steps {
        return Err(ConfigError {
            key: "time_step".into(),
            value: match cfg.time_step {
                TimeStep::Auto => format!("\"auto\" ({dt:e} s)"),
                TimeStep::Fixed(_) => format!("{dt:e}"),
            },
            allowed: format!(
                "a step for which the run's {longest:e} s (duration or max_duration) takes \
                 at most max_steps = {:e} steps; this one takes {steps:e} (Δt_crit = {:e} s \
                 follows density, the moduli and cell_size; raise max_steps to run it anyway)",
                cfg.max_steps, critical.time_step
            ),
        });
    }
    Ok(dt)
}

/// Polygon ranges for the predictor, one per thread, with about the same
/// number of vertices plus two per polygon (its degrees of freedom and its
/// sin/cos) in each: a split of work that is the same at every step.
fn predict_bounds(bodies: &Bodies, threads: usize) -> Vec<usize> {
    let weight: Vec<f64> = bodies
        .start
        .windows(2)
        .map(|w| (w[1] - w[0] + 2) as f64)
        .collect();
    balanced_bounds(&weight, threads)
}

/// Why a saved state cannot go on under a configuration
/// ([`Simulation::resume`]).
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// The state was made by another integrator: its rates do not mean the
    /// same (Gear's scaled derivatives, Verlet's velocities).
    #[error(
        "it was made by integrator = \"{saved}\" and the configuration asks for \"{asked}\" \
         (their states do not mean the same: set integrator = \"{saved}\" to go on)"
    )]
    Integrator {
        /// The integrator that made it.
        saved: &'static str,
        /// The configuration's.
        asked: &'static str,
    },
    /// The configuration itself is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The state is of another disc.
    #[error("its state is not of this configuration's disc ({polygons} polygons, {beams} beams)")]
    OtherDisc {
        /// The configuration's disc's polygons.
        polygons: usize,
        /// And beams.
        beams: usize,
    },
}

/// Steps between moves of the domain bounds by measured time (with several
/// threads).
const BALANCE_EVERY: u64 = 500;

/// A candidate pair that no intact beam joins (in `pair_beam`).
pub(crate) const NO_BEAM: u32 = u32::MAX;

/// A rayon pool of `threads` workers.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .expect("a thread pool")
}

#[cfg(test)]
mod tests {
    use super::breaking::{End, break_test};
    use super::*;

    /// R = 6 cm at the paper's specific energy near E_c: ~110 polygons.
    fn small_disc() -> Config {
        Config {
            radius: 6.0,
            energy: 1.6e8 * (6.0f64 / 20.0).powi(2),
            ..Config::default()
        }
    }

    /// Moving the domain bounds at any moment, to any split, changes no bit:
    /// a seven-domain run whose bounds are moved every 100 steps to a
    /// pseudo-random split stays identical to a one-domain run through the
    /// impact, the first breaks and neighbour-list rebuilds. With seven
    /// domains on ~110 polygons, 4 of the 27 breaks are of beams across a
    /// domain boundary (tested after the parallel region), so dropping or
    /// misordering those fails here too.
    #[test]
    fn moving_domain_bounds_changes_no_bit() {
        for integrator in [Integrator::Gear, Integrator::Verlet] {
            moving_domain_bounds_changes_no_bit_with(Config {
                integrator,
                ..small_disc()
            });
        }
        moving_domain_bounds_changes_no_bit_with(Config {
            bonded_overlap: BondedOverlap::Bed,
            ..small_disc()
        });
    }

    fn moving_domain_bounds_changes_no_bit_with(cfg: Config) {
        let mut one = Simulation::new(&cfg).unwrap();
        let mut seven = Simulation::new(&cfg).unwrap();
        seven.set_threads(7);
        let mut state = 12345u64;
        for step in 1..=3000 {
            one.step();
            seven.step();
            if step % 100 == 0 {
                let weight: Vec<f64> = (0..seven.n_polygons())
                    .map(|_| {
                        state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                        1.0 + (state >> 33) as f64 / (1u64 << 31) as f64 * 20.0
                    })
                    .collect();
                let before: Vec<usize> = seven.domains.iter().map(|d| d.hi).collect();
                seven.move_bounds(&weight);
                let after: Vec<usize> = seven.domains.iter().map(|d| d.hi).collect();
                assert_eq!(after.len(), 7);
                assert!(step > 100 || before != after, "the bounds should move");
            }
        }
        assert!(!one.breaks.is_empty() && one.neighbors.builds > 1);
        assert_eq!(one.state(), seven.state());
        assert_eq!(one.gear.r, seven.gear.r);
        assert_eq!(one.breaks, seven.breaks);
        assert_eq!(one.ledger, seven.ledger);
        assert_eq!(one.bed_counts(), seven.bed_counts());
    }

    /// The stop rule's cap acts only in [`Simulation::finished`]: a run
    /// that ends by the quiet rule before either of two caps takes the same
    /// steps under both, bit for bit (what a sweep relies on when it counts
    /// such a run for a radius given a cap of its own).
    #[test]
    fn a_cap_the_run_ends_before_changes_no_bit() {
        let run = |max_duration: f64| {
            let mut sim = Simulation::new(&Config {
                max_duration,
                ..small_disc()
            })
            .unwrap();
            while !sim.finished() {
                sim.step();
            }
            sim
        };
        let (short, long) = (run(0.05), run(0.5));
        assert!(
            short.time() < 0.05 - short.time_step() && !short.breaks.is_empty(),
            "ended by the quiet rule at {} s",
            short.time()
        );
        assert_eq!((short.steps(), short.time()), (long.steps(), long.time()));
        assert_eq!(short.state(), long.state());
        assert_eq!(short.breaks, long.breaks);
        assert_eq!(short.ledger, long.ledger);
        // A cap it reaches stops it there.
        let capped = run(0.5 * short.time());
        assert!(capped.time() < short.time() && capped.steps() < short.steps());
        // A cap at or below the rule's least duration (3 ms at R = 6 cm) is
        // said when the run starts.
        let cut_short = |max_duration| {
            Simulation::new(&Config {
                max_duration,
                ..small_disc()
            })
            .unwrap()
            .warnings()
            .iter()
            .any(|w| w.contains("least duration"))
        };
        assert!(cut_short(3e-3) && !cut_short(0.05));
    }

    /// `duration_per_radius` is `duration` = it × R, step for step; and the
    /// fragments an observation reads at an earlier time are those of a run
    /// that ended then (a different path: the state's intact beams there
    /// against the later breaks undone here).
    #[test]
    fn the_fragments_at_an_earlier_time_are_those_of_a_run_that_ended_then() {
        let run = |cfg: Config| {
            let mut sim = Simulation::new(&cfg).unwrap();
            while !sim.finished() {
                sim.step();
            }
            sim
        };
        let masses =
            |sim: &Simulation| -> Vec<f64> { sim.fragments().0.iter().map(|f| f.mass).collect() };
        // 0.5 ms/cm × 6 cm = 3 ms; half of it, 1.5 ms.
        let long = run(Config {
            duration_per_radius: Some(5e-4),
            ..small_disc()
        });
        let same = run(Config {
            duration: Some(3e-3),
            ..small_disc()
        });
        assert_eq!((long.steps(), long.time()), (same.steps(), same.time()));
        assert_eq!(long.breaks, same.breaks);
        let short = run(Config {
            duration: Some(1.5e-3),
            ..small_disc()
        });
        let later = long.breaks.iter().filter(|b| b.time > short.time()).count();
        let (then, now) = (masses(&short), masses(&long));
        assert!(
            later > 0 && !short.breaks.is_empty() && then != now,
            "{later} breaks after {} s; fragments {} then, {} now",
            short.time(),
            then.len(),
            now.len()
        );
        assert_eq!(long.fragment_masses_at(short.time()), then);
        // At t itself, off the step grid, as observe_per_radius asks.
        assert_ne!(short.time(), 1.5e-3);
        assert_eq!(long.fragment_masses_at(1.5e-3), then);
        assert_eq!(long.fragment_masses_at(long.time()), now);
        // The breaks by then are the shorter run's, energies and all.
        let by: Vec<&BreakEvent> = long.broken_by(1.5e-3).collect();
        assert_eq!(by, short.breaks.iter().collect::<Vec<_>>());
        // Before the first break, the whole lattice (less what is not
        // joined to it) is as it was: the masses of t = 0.
        let first = long.breaks[0].time;
        let start = run(Config {
            duration: Some(0.5 * first),
            ..small_disc()
        });
        assert_eq!(long.fragment_masses_at(0.5 * first), masses(&start));
    }

    /// `duration_per_radius` is refused with `duration`, and when not > 0;
    /// `observe_per_radius` when not ascending.
    #[test]
    fn the_run_length_per_radius_is_one_way_to_set_the_length() {
        let refused = |cfg: Config| cfg.validate().err().map(|e| e.key);
        assert_eq!(
            refused(Config {
                duration: Some(1e-3),
                duration_per_radius: Some(1e-3),
                ..small_disc()
            }),
            Some("duration_per_radius".into())
        );
        for k in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
            assert_eq!(
                refused(Config {
                    duration_per_radius: Some(k),
                    ..small_disc()
                }),
                Some("duration_per_radius".into()),
                "{k}"
            );
        }
        for list in [vec![1e-3, 5e-4], vec![0.0], vec![1e-3, 1e-3]] {
            assert_eq!(
                refused(Config {
                    observe_per_radius: list.clone(),
                    ..small_disc()
                }),
                Some("observe_per_radius".into()),
                "{list:?}"
            );
        }
        // After a fixed end: it would be left out of every run.
        assert_eq!(
            refused(Config {
                duration_per_radius: Some(1e-3),
                observe_per_radius: vec![5e-4, 1.5e-3],
                ..small_disc()
            }),
            Some("observe_per_radius".into())
        );
        let fine = Config {
            duration_per_radius: Some(1e-3),
            observe_per_radius: vec![2.5e-4, 5e-4, 1e-3],
            ..small_disc()
        };
        assert_eq!(refused(fine.clone()), None);
        assert_eq!(fine.fixed_duration(), Some(1e-3 * 6.0));
        assert_eq!(
            fine.observation_times(),
            vec![2.5e-4 * 6.0, 5e-4 * 6.0, 1e-3 * 6.0]
        );
        assert!(!fine.reached_cap(1.0, 1e-7));
    }

    /// After every step with breaks, the pairs' marks kept by
    /// [`Simulation::unmark_broken_pairs`] are those a full
    /// [`Simulation::mark_bonded_pairs`] gives, through a violent impact.
    #[test]
    fn unmarking_broken_pairs_is_a_full_mark() {
        let cfg = Config {
            energy: 4.0 * small_disc().energy,
            ..small_disc()
        };
        let mut sim = Simulation::new(&cfg).unwrap();
        let mut steps_with_breaks = 0;
        for _ in 0..2500 {
            let before = sim.breaks.len();
            sim.step();
            if sim.breaks.len() > before {
                steps_with_breaks += 1;
                let kept = sim.pair_beam.clone();
                sim.mark_bonded_pairs();
                assert_eq!(kept, sim.pair_beam, "step {}", sim.steps);
            }
        }
        assert!(steps_with_breaks > 20, "{steps_with_breaks}");
    }

    /// The stage timers cover the step: with one thread their sum is the
    /// wall time of the steps but for the few instructions between a stage's
    /// end and the next one's start (never more than it; at least half, as
    /// the force pass alone is ~85% and a preemption of this process on a
    /// loaded machine may fall between two stages: 87% was seen once with
    /// six runs on two cores), every
    /// stage that does work in every step has run, and each step is counted
    /// once; with seven domains the force pass's stages are summed over the
    /// threads, and the results are the one-thread run's.
    #[test]
    fn stage_timers_cover_the_step_and_change_no_bit() {
        let cfg = small_disc();
        let mut one = Simulation::new(&cfg).unwrap();
        let start = Instant::now();
        for _ in 0..400 {
            one.step();
        }
        let wall = start.elapsed().as_secs_f64();
        let t = one.stage_seconds();
        assert_eq!(t.steps, 400);
        assert!(t.total() <= wall, "{t:?} against {wall} s");
        assert!(t.total() >= 0.5 * wall, "{t:?} against {wall} s");
        for (name, v) in t.named() {
            assert!(v > 0.0, "{name}: {t:?}");
        }
        let mut seven = Simulation::new(&cfg).unwrap();
        seven.set_threads(7);
        for _ in 0..400 {
            seven.step();
        }
        assert_eq!(seven.stage_seconds().steps, 400);
        assert_eq!(one.gear.r, seven.gear.r);
        assert_eq!(one.ledger, seven.ledger);
    }

    /// The screen of the breaking test (only beams whose rule value at the
    /// predicted state exceeds [`forces::SCREEN`] are tested at the corrected
    /// state) misses no break: at every step of a violent impact the beams
    /// the screened test breaks are exactly those the full rule, applied to
    /// every intact beam at the corrected state, would break. On two threads,
    /// so that beams across a domain boundary are among them.
    #[test]
    fn the_screened_break_test_is_the_full_rule() {
        let cfg = Config {
            energy: 4.0 * small_disc().energy,
            ..small_disc()
        };
        let mut sim = Simulation::new(&cfg).unwrap();
        sim.set_threads(2);
        let (mut breaks, mut steps_with_breaks) = (0, 0);
        for _ in 0..2500 {
            sim.in_pool(|sim| {
                sim.predict_world();
                sim.update_neighbors();
                sim.forces_and_correct();
                sim.collect_breaks();
            });
            let time = sim.end_of_step();
            let r = [&sim.gear.r[0][..], &sim.gear.r[1][..], &sim.gear.r[2][..]];
            let full: Vec<usize> = (0..sim.beams.len())
                .filter(|&b| sim.beams.intact[b])
                .filter(|&b| {
                    let (i, j) = (sim.beams.i[b] as usize, sim.beams.j[b] as usize);
                    let (ei, ej) = (End::of(r, i), End::of(r, j));
                    break_test(&sim.beams, &sim.cfg, b, ei, ej, sim.gear.dt, time).is_some()
                })
                .collect();
            let screened: Vec<usize> = sim.new_breaks.iter().map(|e| e.beam).collect();
            assert_eq!(screened, full, "step {}", sim.steps + 1);
            breaks += full.len();
            steps_with_breaks += usize::from(!full.is_empty());
            sim.in_pool(|sim| sim.finish_step());
        }
        assert!(breaks > 100 && steps_with_breaks > 20, "{breaks} breaks");
    }
}
