//! ParaView time series: a `.pvd` collection of VTK XML PolyData (`.vtp`)
//! files, three parts per snapshot — the polygons (cell data: fragment id,
//! velocity, angular velocity, projectile flag), the beams as lines between
//! centres (strain, broken flag), and the cracks as lines (the shared sides of
//! broken beams, carried with the first polygon; cell data: break time, the
//! crack path each belongs to and its class) — and, apart from the series,
//! `crack_paths.vtp`: the run's crack paths as polylines through the sides'
//! vertices at t = 0 (cell data: id, class, length, times, bending share).
//! Classes as integers: 0 radial, 1 transverse, 2 oblique, −1 no path (the
//! comminution zone, a short chain). ASCII format, hand-written: the format
//! is simple and stable, and ParaView, VTK and meshio read it.

use crate::cracks::CrackClass;
use crate::cracks::paths::Paths;
use crate::fragments::find_fragments;
use crate::geometry::to_world;
use crate::sim::{Simulation, State};
use glam::DVec2;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Cell data arrays of one piece.
enum Cells {
    Int(&'static str, Vec<i64>),
    UInt8(&'static str, Vec<u8>),
    Float(&'static str, Vec<f64>),
    Vector(&'static str, Vec<DVec2>),
}

fn join<T: std::fmt::Display>(v: impl IntoIterator<Item = T>) -> String {
    let mut s = String::new();
    for (k, x) in v.into_iter().enumerate() {
        if k > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{x}");
    }
    s
}

/// One PolyData piece of `cells` (each a list of point ids) as polygons
/// (`polys`) or lines.
fn piece(points: &[DVec2], cells: &[Vec<usize>], polys: bool, data: &[Cells]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n",
    );
    let (np, nl) = if polys {
        (cells.len(), 0)
    } else {
        (0, cells.len())
    };
    let _ = writeln!(
        s,
        "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{nl}\" NumberOfStrips=\"0\" NumberOfPolys=\"{np}\">",
        points.len()
    );
    let _ = writeln!(
        s,
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n</Points>",
        join(points.iter().map(|p| format!("{} {} 0", p.x, p.y)))
    );
    let tag = if polys { "Polys" } else { "Lines" };
    let mut offsets = Vec::with_capacity(cells.len());
    let mut total = 0;
    for c in cells {
        total += c.len();
        offsets.push(total);
    }
    let _ = writeln!(
        s,
        "<{tag}>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray>\n</{tag}>",
        join(cells.iter().flatten()),
        join(offsets)
    );
    s.push_str("<CellData>\n");
    for d in data {
        let (ty, name, comps, values) = match d {
            Cells::Int(n, v) => ("Int64", n, 1, join(v)),
            Cells::UInt8(n, v) => ("UInt8", n, 1, join(v)),
            Cells::Float(n, v) => ("Float64", n, 1, join(v)),
            Cells::Vector(n, v) => (
                "Float64",
                n,
                3,
                join(v.iter().map(|p| format!("{} {} 0", p.x, p.y))),
            ),
        };
        let _ = writeln!(
            s,
            "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"ascii\">{values}</DataArray>"
        );
    }
    s.push_str("</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    s
}

/// The three `.vtp` texts (polygons, beams, cracks) of one state.
pub fn state_pieces(sim: &Simulation, state: &State, paths: &Paths) -> [String; 3] {
    let b = sim.bodies();
    let bm = sim.beams();
    let bonds = (0..bm.len())
        .filter(|&n| state.intact[n])
        .map(|n| (bm.i[n] as usize, bm.j[n] as usize));
    let (_, frag_of) = find_fragments(&b.mass, &b.inertia, &state.x, &state.v, &state.omega, bonds);
    let mut is_p = vec![0u8; b.len()];
    sim.loading().projectile.iter().for_each(|&k| is_p[k] = 1);

    let mut points = Vec::with_capacity(b.verts.len());
    let mut cells = Vec::with_capacity(b.len());
    for k in 0..b.len() {
        let (s, c) = state.phi[k].sin_cos();
        let first = points.len();
        points.extend(
            b.body_verts(k)
                .iter()
                .map(|v| to_world(*v, c, s, state.x[k])),
        );
        cells.push((first..points.len()).collect());
    }
    let polygons = piece(
        &points,
        &cells,
        true,
        &[
            Cells::Int("fragment", frag_of.iter().map(|&f| f as i64).collect()),
            Cells::Vector("velocity", state.v.clone()),
            Cells::Float("angular_velocity", state.omega.clone()),
            Cells::UInt8("projectile", is_p),
        ],
    );

    let lines: Vec<Vec<usize>> = (0..bm.len())
        .map(|n| vec![bm.i[n] as usize, bm.j[n] as usize])
        .collect();
    let strain = (0..bm.len())
        .map(|n| {
            let (i, j) = (bm.i[n] as usize, bm.j[n] as usize);
            bm.kinematics(n, state.x[i], state.x[j], state.phi[i], state.phi[j])
                .strain
        })
        .collect();
    let broken = state.intact.iter().map(|&t| u8::from(!t)).collect();
    let beams = piece(
        &state.x,
        &lines,
        false,
        &[
            Cells::Float("strain", strain),
            Cells::UInt8("broken", broken),
        ],
    );

    let mut crack_pts = Vec::new();
    let mut crack_cells = Vec::new();
    let (mut t_break, mut path, mut class) = (Vec::new(), Vec::new(), Vec::new());
    let parts = paths.parts(sim.breaks().len());
    for (e, part) in sim.breaks().iter().zip(&parts) {
        // Broken by this state's moment (a break at its crossing can be
        // timed a little after the step end that removed it).
        if state.intact[e.beam] {
            continue;
        }
        let i = bm.i[e.beam] as usize;
        let (s, c) = state.phi[i].sin_cos();
        for p in sim.beams().side[e.beam] {
            crack_pts.push(to_world(p - b.x0[i], c, s, state.x[i]));
        }
        crack_cells.push(vec![crack_pts.len() - 2, crack_pts.len() - 1]);
        t_break.push(e.time);
        let id = part.path();
        path.push(id.map_or(-1, |id| id as i64));
        class.push(id.map_or(-1, |id| class_code(paths.paths[id].class)));
    }
    let cracks = piece(
        &crack_pts,
        &crack_cells,
        false,
        &[
            Cells::Float("t_break", t_break),
            Cells::Int("path", path),
            Cells::Int("class", class),
        ],
    );
    [polygons, beams, cracks]
}

/// A crack class as the integer of the `class` cell data.
fn class_code(class: CrackClass) -> i64 {
    match class {
        CrackClass::Radial => 0,
        CrackClass::Transverse => 1,
        CrackClass::Oblique => 2,
    }
}

/// The crack paths as polylines through their vertices at t = 0, with
/// their id, class, length (cm), first, median and last break (s) and the
/// share of their breaks dominated by bending as cell data.
fn paths_piece(paths: &Paths) -> String {
    let mut points = Vec::new();
    let mut cells = Vec::new();
    for p in &paths.paths {
        let first = points.len();
        points.extend(&p.vertices);
        cells.push((first..points.len()).collect());
    }
    let col = |f: &dyn Fn(&crate::cracks::paths::CrackPath) -> f64| -> Vec<f64> {
        paths.paths.iter().map(f).collect()
    };
    piece(
        &points,
        &cells,
        false,
        &[
            Cells::Int("id", paths.paths.iter().map(|p| p.id as i64).collect()),
            Cells::Int(
                "class",
                paths.paths.iter().map(|p| class_code(p.class)).collect(),
            ),
            Cells::Float("length", col(&|p| p.length)),
            Cells::Float("t_first", col(&|p| p.t_first)),
            Cells::Float("t_median", col(&|p| p.t_median)),
            Cells::Float("t_last", col(&|p| p.t_last)),
            Cells::Float("bending_fraction", col(&|p| p.bending_fraction)),
        ],
    )
}

/// Write the series of `states` into the folder `dir` (which must exist):
/// `series.pvd` plus `polygons_NNNN.vtp`, `beams_NNNN.vtp`, `cracks_NNNN.vtp`,
/// and the run's crack `paths` as `crack_paths.vtp`.
pub fn write_series(
    dir: &Path,
    sim: &Simulation,
    states: &[State],
    paths: &Paths,
) -> io::Result<()> {
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (n, state) in states.iter().enumerate() {
        for (part, (name, text)) in ["polygons", "beams", "cracks"]
            .iter()
            .zip(state_pieces(sim, state, paths))
            .enumerate()
        {
            let file = format!("{name}_{n:04}.vtp");
            std::fs::write(dir.join(&file), text)?;
            let _ = writeln!(
                pvd,
                "<DataSet timestep=\"{}\" group=\"\" part=\"{part}\" name=\"{name}\" file=\"{file}\"/>",
                state.time
            );
        }
    }
    pvd.push_str("</Collection>\n</VTKFile>\n");
    std::fs::write(dir.join("crack_paths.vtp"), paths_piece(paths))?;
    std::fs::write(dir.join("series.pvd"), pvd)
}
