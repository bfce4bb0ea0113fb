//! Test fixtures shared by the tests of `brittle-core` and `brittle`: small
//! hand-built lattices, a quick configuration, and the bridge to the
//! independent Python libraries the tests compare with (scipy, shapely,
//! VTK). A dev-dependency only; nothing here is part of the model.

use brittle_core::config::Config;
use brittle_core::geometry::LabeledPolygon;
use brittle_core::lattice::{Cell, Lattice, SURFACE, Side};
use glam::DVec2;
use std::path::Path;

/// Two unit squares, \[0,1\]² and \[1,2\]×\[0,1\], bonded across x = 1.
pub fn bonded_squares() -> Lattice {
    let square = |x0: f64, neighbour_edge: usize, neighbour: u32| {
        let mut p =
            LabeledPolygon::rectangle(DVec2::new(x0, 0.0), DVec2::new(x0 + 1.0, 1.0), SURFACE);
        p.labels[neighbour_edge] = neighbour;
        let centroid = DVec2::new(x0 + 0.5, 0.5);
        Cell {
            generator: centroid,
            polygon: p,
            area: 1.0,
            centroid,
        }
    };
    // Rectangle edges: 0 bottom, 1 right, 2 top, 3 left.
    Lattice {
        cells: vec![square(0.0, 1, 1), square(1.0, 3, 0)],
        sides: vec![Side {
            i: 0,
            j: 1,
            a: DVec2::new(1.0, 0.0),
            b: DVec2::new(1.0, 1.0),
        }],
        center: DVec2::new(1.0, 0.5),
        surface: vec![],
        discarded_area: 0.0,
        discarded: 0,
        discs: vec![0, 2],
    }
}

/// A small, short impact for tests: R = 6 cm, specific energy of the paper's E_c.
pub fn small_impact() -> Config {
    let radius: f64 = 6.0;
    Config {
        radius,
        energy: 1.6e8 * (radius / 20.0).powi(2),
        duration: Some(5e-4),
        ..Config::default()
    }
}

/// Whether `python3` can import `module`. When it cannot: a panic if the
/// environment variable `require` is set (CI sets it: a missing install must
/// fail there, not skip), else a SKIPPED line that `cargo test` shows, and
/// `false`.
pub fn python_has(module: &str, require: &str) -> bool {
    let ok = std::process::Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        assert!(
            std::env::var_os(require).is_none(),
            "{require} is set but `python3 -c 'import {module}'` fails: pip install {module}"
        );
        // Straight to the process's stderr, past the test harness's capture
        // (which takes `eprintln!`): `cargo test` shows the line even when
        // the test passes, so a comparison that did not run is seen.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr().lock(),
            "SKIPPED: a comparison with an independent library: needs the Python package \
             {module} (python3 -m pip install {module}; CI sets {require}=1)"
        );
    }
    ok
}

/// Run the Python script `script` with `input` as JSON on stdin; its
/// stdout, parsed as JSON. Panics with the script's stderr if it fails.
pub fn python_json<T: serde::de::DeserializeOwned>(script: &Path, input: &serde_json::Value) -> T {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new("python3")
        .arg(script)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        script.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}
