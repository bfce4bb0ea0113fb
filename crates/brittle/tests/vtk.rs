//! The ParaView series read back by VTK's own reader (Python `vtk`, installed
//! by `.ci/run`): counts and values must match the run folder.

use crate::common::{python_has, small_impact};
use brittle::config::Config;
use brittle::options::RunOptions;
use brittle::run::run;
use std::process::Command;

#[test]
fn series_reads_back_with_vtk() {
    if !python_has("vtk", "BRITTLE_REQUIRE_VTK") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let cfg = Config {
        duration: Some(6e-4),
        ..small_impact()
    };
    // A zone and a least length for this small disc's few cracks, so that
    // it has paths of every kind of side: in a path, in the zone, short.
    let opts = RunOptions {
        snapshots: vec![3e-4, 6e-4],
        vtk: true,
        crack_paths: brittle::cracks::paths::PathOptions {
            zone_radius: 1.0,
            min_length: 1.0,
            ..Default::default()
        },
        ..RunOptions::default()
    };
    let summary = run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/read_vtk.py");
    let res = Command::new("python3")
        .arg(script)
        .arg(out.join("vtk/series.pvd"))
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let sets: Vec<serde_json::Value> = serde_json::from_slice(&res.stdout).unwrap();
    assert_eq!(
        sets.len(),
        7,
        "two snapshots × three parts, and the crack paths"
    );

    let mut polys = csv::Reader::from_path(out.join("polygons.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = polys.records().map(|r| r.unwrap()).collect();
    let mut beams = csv::Reader::from_path(out.join("beams.csv")).unwrap();
    let t_break: Vec<Option<f64>> = beams
        .records()
        .map(|r| r.unwrap()[6].parse().ok())
        .collect();
    let mut vertices = csv::Reader::from_path(out.join("vertices.csv")).unwrap();
    let n_vertices = vertices.records().count();

    // crack_sides.csv's `path` (empty: no path) of each broken side, in
    // order of breaking; cracks.csv's id, class and length of each path.
    let mut sides = csv::Reader::from_path(out.join("crack_sides.csv")).unwrap();
    let col = sides
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "path")
        .unwrap();
    let side_path: Vec<i64> = sides
        .records()
        .map(|r| r.unwrap()[col].parse().unwrap_or(-1))
        .collect();
    let mut cracks = csv::Reader::from_path(out.join("cracks.csv")).unwrap();
    let h = cracks.headers().unwrap().clone();
    let at = |name: &str| h.iter().position(|c| c == name).unwrap();
    let paths: Vec<(i64, String, f64)> = cracks
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[at("id")].parse().unwrap(),
                r[at("class")].to_string(),
                r[at("length")].parse().unwrap(),
            )
        })
        .collect();
    let code = |class: &str| {
        ["radial", "transverse", "oblique"]
            .iter()
            .position(|c| *c == class)
            .unwrap() as i64
    };
    assert!(!paths.is_empty(), "the test wants crack paths");
    assert!(side_path.contains(&-1), "and sides in none");

    for set in &sets {
        if set["name"] == "crack_paths" {
            // One polyline per path, in id order, with cracks.csv's class;
            // its length summed from the points VTK read is the path's.
            assert_eq!(set["lines"].as_u64().unwrap() as usize, paths.len());
            let a = &set["arrays"];
            for (k, (id, class, length)) in paths.iter().enumerate() {
                assert_eq!(a["id"][k].as_i64().unwrap(), *id);
                assert_eq!(a["class"][k].as_i64().unwrap(), code(class));
                assert!((a["length"][k].as_f64().unwrap() - length).abs() <= 1e-12 * length);
                let drawn = set["line_lengths"][k].as_f64().unwrap();
                assert!(
                    (drawn - length).abs() <= 1e-9 * length,
                    "path {id}: {drawn} against {length}"
                );
            }
            continue;
        }
        let t = set["time"].as_f64().unwrap();
        let broken_by_t = t_break
            .iter()
            .filter(|b| b.is_some_and(|b| b <= t + 1e-12))
            .count();
        match set["name"].as_str().unwrap() {
            "polygons" => {
                assert_eq!(set["polys"].as_u64().unwrap() as usize, summary.n_polygons);
                assert_eq!(set["points"].as_u64().unwrap() as usize, n_vertices);
                let a = &set["arrays"];
                assert_eq!(a["velocity"].as_array().unwrap().len(), summary.n_polygons);
                if (t - 6e-4).abs() < 1e-12 {
                    // The last snapshot is the end state: it must equal polygons.csv.
                    for (k, row) in rows.iter().enumerate() {
                        assert_eq!(
                            a["fragment"][k].as_i64().unwrap(),
                            row[1].parse::<i64>().unwrap()
                        );
                        // We write shortest round-trip decimals; VTK's ASCII parser
                        // can land one ulp away, so compare to a few ulps.
                        let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs();
                        assert!(close(
                            a["velocity"][k][0].as_f64().unwrap(),
                            row[10].parse().unwrap()
                        ));
                        assert!(close(
                            a["angular_velocity"][k].as_f64().unwrap(),
                            row[12].parse().unwrap()
                        ));
                        assert_eq!(
                            a["projectile"][k].as_u64().unwrap() == 1,
                            &row[13] == "true"
                        );
                    }
                }
            }
            "beams" => {
                assert_eq!(set["lines"].as_u64().unwrap() as usize, summary.n_beams);
                let broken: u64 = set["arrays"]["broken"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_u64().unwrap())
                    .sum();
                assert_eq!(broken as usize, broken_by_t);
                assert_eq!(
                    set["arrays"]["broken"].as_array().unwrap().len(),
                    summary.n_beams
                );
                assert_eq!(
                    set["arrays"]["strain"].as_array().unwrap().len(),
                    summary.n_beams
                );
            }
            "cracks" => {
                assert_eq!(set["lines"].as_u64().unwrap() as usize, broken_by_t);
                assert_eq!(set["points"].as_u64().unwrap() as usize, 2 * broken_by_t);
                // Each side's path and its class, as crack_sides.csv and
                // cracks.csv say (−1: the zone or a short chain).
                let a = &set["arrays"];
                for k in 0..broken_by_t {
                    let path = a["path"][k].as_i64().unwrap();
                    assert_eq!(path, side_path[k]);
                    let class = a["class"][k].as_i64().unwrap();
                    let want = usize::try_from(path).map_or(-1, |p| code(&paths[p].1));
                    assert_eq!(class, want);
                }
            }
            other => panic!("unexpected part {other}"),
        }
    }
    assert!(summary.n_broken > 0, "the test wants cracks");
}
