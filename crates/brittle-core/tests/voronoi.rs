//! The lattice's Voronoi cells against Qhull (Python `scipy.spatial.Voronoi`,
//! installed by `.ci/run`), an independent construction from the same
//! generator points: areas, centroids and neighbours of the interior cells.

use crate::common::{python_has, python_json};
use brittle_core::config::Config;
use brittle_core::lattice::{Lattice, SURFACE};

#[test]
fn voronoi_cells_match_qhull() {
    if !python_has("scipy", "BRITTLE_REQUIRE_SCIPY") {
        return;
    }
    let cfg = Config {
        radius: 12.0,
        ..Config::default()
    };
    let lat = Lattice::generate(&cfg);
    let a = cfg.cell_size;
    // Interior: no surface cut, and every Voronoi neighbour is a cell of the disc.
    let interior: Vec<usize> = (0..lat.cells.len())
        .filter(|&k| (lat.cells[k].generator - lat.center).length() < cfg.radius - 3.0 * a)
        .collect();
    assert!(interior.len() > 100, "{} interior cells", interior.len());
    let pt = |v: glam::DVec2| [v.x, v.y];
    let input = serde_json::json!({
        "generators": lat.cells.iter().map(|c| pt(c.generator)).collect::<Vec<_>>(),
        "cells": lat.cells.iter()
            .map(|c| c.polygon.verts.iter().map(|v| pt(*v)).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
        "neighbours": lat.cells.iter()
            .map(|c| c.polygon.labels.iter().copied().filter(|&l| l != SURFACE).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
        "interior": interior,
        "min_side": cfg.min_side_fraction * a,
    });
    let r: serde_json::Value = python_json("voronoi_check.py", &input);
    eprintln!("{r}");
    assert_eq!(r["n_interior"], interior.len());
    assert_eq!(r["neighbour_mismatches"], 0);
    // Our cells drop edges shorter than t = min_side_fraction·a, which moves
    // a vertex by < t: area by < t·(cell perimeter ≈ 4a) per dropped edge,
    // i.e. a relative 4·min_side_fraction for a cell of area ≈ a²; the rest
    // is round-off (1e-13 of a²).
    let area_bound = 4.0 * cfg.min_side_fraction + 1e-12;
    assert!(
        r["max_rel_area"].as_f64().unwrap() < area_bound,
        "areas differ: {r}"
    );
    assert!(
        r["max_centroid"].as_f64().unwrap() < area_bound * a,
        "centroids differ: {r}"
    );
}
