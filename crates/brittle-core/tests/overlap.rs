//! The exact overlap of two convex polygons (`geometry::overlap`) against
//! GEOS (Python `shapely`, installed by `.ci/run`), an independent
//! implementation of polygon intersection: area, centroid and contact line on
//! random pairs and on Voronoi neighbours pressed slightly together.

use crate::common::{python_has, python_json};
use brittle_core::config::Config;
use brittle_core::geometry::{area, overlap};
use brittle_core::lattice::{Lattice, SURFACE};
use brittle_core::rng::{Purpose, Stream};
use glam::DVec2;

/// A random convex polygon: 3–9 sorted random angles on a circle.
fn random_convex(rng: &mut Stream, centre: DVec2) -> Vec<DVec2> {
    loop {
        let n = 3 + (rng.uniform() * 7.0) as usize;
        let r = 0.3 + 1.7 * rng.uniform();
        let mut ang: Vec<f64> = (0..n)
            .map(|_| rng.uniform() * std::f64::consts::TAU)
            .collect();
        ang.sort_by(f64::total_cmp);
        ang.dedup_by(|a, b| (*a - *b).abs() < 0.05);
        let p: Vec<DVec2> = ang
            .iter()
            .map(|a| centre + r * DVec2::new(a.cos(), a.sin()))
            .collect();
        // Three points or more, not all within a half circle's sliver.
        if p.len() >= 3 && area(&p) > 0.01 * r * r {
            return p;
        }
    }
}

fn geos(pairs: &[(Vec<DVec2>, Vec<DVec2>)]) -> Vec<[f64; 4]> {
    let pt = |v: &DVec2| [v.x, v.y];
    let input: Vec<_> = pairs
        .iter()
        .map(|(a, b)| {
            [
                a.iter().map(pt).collect::<Vec<_>>(),
                b.iter().map(pt).collect(),
            ]
        })
        .collect();
    python_json("overlap_check.py", &serde_json::json!(input))
}

#[test]
fn overlap_matches_geos() {
    if !python_has("shapely", "BRITTLE_REQUIRE_SHAPELY") {
        return;
    }
    let mut rng = Stream::new(7, Purpose::LatticePoints);
    let mut pairs = Vec::new();
    for _ in 0..400 {
        let a = random_convex(&mut rng, DVec2::ZERO);
        let c = DVec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * 4.0;
        pairs.push((a, random_convex(&mut rng, c)));
    }
    // Voronoi neighbours, the case of the bonded solid: cell j pushed into
    // cell i along the line of their centroids by 0.1–1% of a cell.
    let cfg = Config {
        radius: 6.0,
        ..Config::default()
    };
    let lat = Lattice::generate(&cfg);
    for ci in lat.cells.iter().take(60) {
        for &j in ci.polygon.labels.iter().filter(|&&l| l != SURFACE) {
            let cj = &lat.cells[j as usize];
            let push = (ci.centroid - cj.centroid).normalize() * (1e-3 + 9e-3 * rng.uniform());
            let moved: Vec<DVec2> = cj.polygon.verts.iter().map(|v| *v + push).collect();
            pairs.push((ci.polygon.verts.clone(), moved));
        }
    }
    let reference = geos(&pairs);
    let (mut n_overlap, mut n_line) = (0, 0);
    let (mut worst_area, mut worst_centroid, mut worst_line) = (0.0f64, 0.0f64, 0.0f64);
    for ((a, b), r) in pairs.iter().zip(&reference) {
        let [g_area, gx, gy, g_line] = *r;
        // Both round coordinates of size ≤ 4 cm in a different order; a sum of
        // ~20 products of such coordinates carries ~20·16·1.1e-16 ≈ 4e-14 cm²
        // of rounding: allow 1e-13 of the pair's area (seen: 2e-16).
        let scale = area(a) + area(b);
        match overlap(a, b, 0.0) {
            None => assert!(g_area <= 1e-13 * scale, "GEOS finds {g_area} cm², we none"),
            Some(ov) => {
                n_overlap += 1;
                worst_area = worst_area.max((ov.area - g_area).abs() / scale);
                worst_centroid = worst_centroid.max(ov.centroid.distance(DVec2::new(gx, gy)));
                assert!(
                    (ov.area - g_area).abs() <= 1e-13 * scale,
                    "area {} against GEOS {g_area}",
                    ov.area
                );
                // The centroid of a tiny overlap is ill-conditioned: compare
                // it to within the rounding of its area relative to its size.
                let tol = 1e-13 * scale / ov.area.max(1e-300) * 4.0;
                assert!(
                    ov.centroid.distance(DVec2::new(gx, gy)) <= tol.max(1e-12),
                    "centroid {} against GEOS ({gx}, {gy})",
                    ov.centroid
                );
                if ov.line_length > 0.0 {
                    n_line += 1;
                    worst_line = worst_line.max((ov.line_length - g_line).abs());
                    assert!(
                        (ov.line_length - g_line).abs() <= 1e-12,
                        "contact line {} against GEOS {g_line}",
                        ov.line_length
                    );
                }
            }
        }
    }
    eprintln!(
        "{} pairs, {n_overlap} overlapping, {n_line} with a contact line; largest \
         differences from GEOS: area {worst_area:.1e} of the pair's, centroid \
         {worst_centroid:.1e} cm, line {worst_line:.1e} cm",
        pairs.len()
    );
    assert!(
        n_overlap > 200 && n_line > 200,
        "{n_overlap} overlaps, {n_line} lines"
    );
}
