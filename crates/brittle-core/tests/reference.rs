//! Reference cases (`tests/reference/*.toml`, written by its `generate.py`
//! from MODEL.md's equations by hand, in plain Python): a bonded pair and a
//! three-polygon contact cluster with the forces, torques and energies they
//! must give, each within the case's own `epsilon`, as LAMMPS keeps its
//! force-style reference files. Each case: the polygons and shared sides as
//! a hand-built lattice, moved to its state, then one step from rest: the
//! predicted state is the state itself (every rate is zero), and the
//! corrector leaves r2 = F/m, so m r2 is the force the step saw.

use brittle_core::config::{Config, ProjectileMass};
use brittle_core::geometry::{LabeledPolygon, area_centroid};
use brittle_core::lattice::{Cell, Lattice, SURFACE, Side};
use brittle_core::sim::Simulation;
use glam::DVec2;
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    epsilon: f64,
    config: toml::Table,
    polygon: Vec<Polygon>,
    #[serde(default)]
    side: Vec<SideSpec>,
    state: State,
    expected: Expected,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Polygon {
    vertices: Vec<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SideSpec {
    i: usize,
    j: usize,
    a: [f64; 2],
    b: [f64; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    moves: Vec<[f64; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Expected {
    forces: Vec<[f64; 3]>,
    beam_elastic: f64,
}

fn v(p: [f64; 2]) -> DVec2 {
    DVec2::new(p[0], p[1])
}

/// The case's polygons as lattice cells, each edge that is a listed side
/// labelled with the polygon across it.
fn lattice(case: &Case) -> Lattice {
    let same = |p: DVec2, q: DVec2| (p - q).length() < 1e-12;
    let cells = case
        .polygon
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let verts: Vec<DVec2> = p.vertices.iter().map(|&q| v(q)).collect();
            let n = verts.len();
            let labels = (0..n)
                .map(|e| {
                    let (p, q) = (verts[e], verts[(e + 1) % n]);
                    case.side
                        .iter()
                        .find_map(|s| {
                            let on = (same(p, v(s.a)) && same(q, v(s.b)))
                                || (same(p, v(s.b)) && same(q, v(s.a)));
                            match () {
                                _ if on && s.i == k => Some(s.j as u32),
                                _ if on && s.j == k => Some(s.i as u32),
                                _ => None,
                            }
                        })
                        .unwrap_or(SURFACE)
                })
                .collect();
            let (area, centroid) = area_centroid(&verts);
            Cell {
                generator: centroid,
                polygon: LabeledPolygon { verts, labels },
                area,
                centroid,
            }
        })
        .collect();
    Lattice {
        cells,
        sides: case
            .side
            .iter()
            .map(|s| Side {
                i: s.i,
                j: s.j,
                a: v(s.a),
                b: v(s.b),
            })
            .collect(),
        center: DVec2::ZERO,
        surface: vec![],
        discarded_area: 0.0,
        discarded: 0,
        discs: vec![0, case.polygon.len()],
    }
}

fn check(path: &Path) {
    let name = path.file_name().unwrap().to_string_lossy();
    let case: Case = toml::from_str(&std::fs::read_to_string(path).unwrap())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    // No projectile: nothing moves but what the case moves.
    let mut table = case.config.clone();
    table.insert("projectile_mass".into(), "shells".into());
    table.insert("projectile_shells".into(), 0.into());
    let cfg = Config::from_table(table).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(cfg.projectile_mass, ProjectileMass::Shells);
    let mut sim = Simulation::with_lattice(&cfg, lattice(&case)).unwrap();
    let n = sim.n_polygons();
    assert_eq!(n, case.state.moves.len(), "{name}");
    // The case's displacement, the state at rest otherwise.
    let mut saved = sim.save();
    for r in saved.r.iter_mut().skip(1) {
        r.fill(0.0);
    }
    for (k, m) in case.state.moves.iter().enumerate() {
        for d in 0..3 {
            saved.r[0][3 * k + d] += m[d];
        }
    }
    sim.restore(saved).unwrap();
    // Relative to the expected energy: an expected 0 must be exactly 0.
    let beam = sim.beam_energy();
    assert!(
        (beam - case.expected.beam_elastic).abs()
            <= case.epsilon * case.expected.beam_elastic.abs(),
        "{name}: beam energy {beam} erg, expected {}",
        case.expected.beam_elastic
    );
    sim.step();
    assert!(sim.breaks().is_empty(), "{name}: a beam broke");
    let got: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let a = &sim.gear().r[2];
            [
                a[3 * k] * sim.bodies().mass[k],
                a[3 * k + 1] * sim.bodies().mass[k],
                a[3 * k + 2] * sim.bodies().inertia[k],
            ]
        })
        .collect();
    // Each case's epsilon is relative to its largest force and torque.
    let big = |d: std::ops::Range<usize>| {
        case.expected
            .forces
            .iter()
            .flat_map(|f| d.clone().map(move |i| f[i].abs()))
            .fold(0.0, f64::max)
    };
    let (f_scale, t_scale) = (big(0..2), big(2..3));
    for k in 0..n {
        for d in 0..3 {
            let scale = if d < 2 { f_scale } else { t_scale };
            let (g, e) = (got[k][d], case.expected.forces[k][d]);
            assert!(
                (g - e).abs() <= case.epsilon * scale,
                "{name}: polygon {k}, component {d}: {g} against {e} (ε {} of {scale})",
                case.epsilon
            );
        }
    }
}

#[test]
fn every_reference_case_gives_its_forces_torques_and_energies() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 2, "no reference cases in {}", dir.display());
    for path in &cases {
        check(path);
    }
}

/// Without a beam there is no ω_max to bound the step: `time_step = "auto"`
/// is refused, naming the key, rather than stepping with Δt = ∞.
#[test]
fn a_beamless_set_of_polygons_needs_a_fixed_step() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/contact_cluster.toml");
    let case: Case = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut table = case.config.clone();
    table.remove("time_step");
    let cfg = Config::from_table(table).unwrap();
    let err = Simulation::with_lattice(&cfg, lattice(&case))
        .err()
        .unwrap();
    assert_eq!(err.key, "time_step");
    assert!(err.allowed.contains("no beam"), "{err}");
}
