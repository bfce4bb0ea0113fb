//! The run folder: SPEC's files, columns and keys; files that agree with each
//! other; and bit-for-bit determinism.

use crate::common::small_impact;
use brittle::config::Config;
use brittle::options::RunOptions;
use brittle::run::run;
use std::collections::BTreeMap;
use std::path::Path;

fn read_csv(path: &Path) -> (Vec<String>, Vec<BTreeMap<String, String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect();
    (header, rows)
}

fn num(row: &BTreeMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

fn starts_with(header: &[String], spec: &str) {
    let want: Vec<&str> = spec.split(", ").collect();
    let got: Vec<&str> = header.iter().map(|s| s.as_str()).take(want.len()).collect();
    assert_eq!(got, want);
}

#[test]
fn folder_has_spec_files_that_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let cfg = Config {
        duration: Some(1e-3),
        ..small_impact()
    };
    run(&cfg, &RunOptions::default(), &out, false, &mut |_| {}).unwrap();
    for f in [
        "config.toml",
        "summary.json",
        "polygons.csv",
        "vertices.csv",
        "beams.csv",
        "fragments.csv",
        "crack.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Nothing temporary left beside the folder.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);

    let (ph, polys) = read_csv(&out.join("polygons.csv"));
    starts_with(
        &ph,
        "id, fragment, mass, area, gx, gy, x0, y0, x, y, vx, vy, omega, projectile",
    );
    let (vh, verts) = read_csv(&out.join("vertices.csv"));
    starts_with(&vh, "polygon, x, y");
    let (bh, beams) = read_csv(&out.join("beams.csv"));
    starts_with(
        &bh,
        "id, i, j, length, width, broken, t_break, strain_break, theta_break, energy_break",
    );
    let (fh, frags) = read_csv(&out.join("fragments.csv"));
    starts_with(&fh, "id, n_polygons, mass, x, y, vx, vy, kinetic_energy");
    // Crack paths (SPEC): one row per path; every broken side is in one
    // path, the comminution zone, or a chain too short to count.
    let (ch, paths) = read_csv(&out.join("cracks.csv"));
    starts_with(
        &ch,
        "id, class, length, n_sides, chord, angle_deg, t_first, t_median, t_last",
    );
    let (sh, sides) = read_csv(&out.join("crack_sides.csv"));
    starts_with(
        &sh,
        "beam, time, x, y, angle, class, mode, energy, x_a, y_a, x_b, y_b, part, path",
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sides.len() as u64, summary["n_broken"].as_u64().unwrap());
    let in_paths: usize = paths
        .iter()
        .map(|r| r["n_sides"].parse::<usize>().unwrap())
        .sum();
    let part = |p: &str| sides.iter().filter(|r| r["part"] == p).count();
    assert_eq!(part("path"), in_paths);
    assert_eq!(part("path") + part("zone") + part("short"), sides.len());
    // The classifier is a pure function of the folder's files: from
    // beams.csv, polygons.csv and fragments.csv it finds what the run did.
    let input = brittle::output::read::read_crack_input(&out)
        .unwrap()
        .unwrap();
    let options = brittle::cracks::paths::PathOptions::default();
    let from_files = input.summary(&input.paths(30.0, &options), 30.0, options);
    let written = brittle::output::read::read_summary(&out)
        .unwrap()
        .crack_paths
        .unwrap();
    assert_eq!(from_files, written);
    assert_eq!(input.sides.len(), sides.len());
    assert!(
        written.zone.n_sides > 0
            && written.radial.count + written.transverse.count + written.oblique.count > 0,
        "{written:?}"
    );
    let cp = &summary["crack_paths"];
    assert_eq!(
        cp["zone"]["n_sides"].as_u64().unwrap() as usize,
        part("zone")
    );
    for class in ["radial", "transverse", "oblique"] {
        let rows: Vec<_> = paths.iter().filter(|r| r["class"] == class).collect();
        assert_eq!(cp[class]["count"].as_u64().unwrap() as usize, rows.len());
        let length: f64 = rows
            .iter()
            .map(|r| r["length"].parse::<f64>().unwrap())
            .sum();
        assert!((cp[class]["length"].as_f64().unwrap() - length).abs() <= 1e-9 * length.max(1.0));
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "version",
        "seed",
        "radius",
        "energy",
        "thickness",
        "total_mass",
        "projectile_mass",
        "n_polygons",
        "n_beams",
        "n_broken",
        "n_fragments",
        "m_max",
        "m_second",
        "M1",
        "M2",
        "cracking_energy",
        "duration",
        "steps",
        "wall_seconds",
    ] {
        assert!(s.get(key).is_some(), "summary lacks {key}");
    }
    for key in [
        "kinetic",
        "beam_elastic",
        "contact_elastic",
        "cracking",
        "damping",
        "error",
    ] {
        assert!(
            s["energy_balance"].get(key).is_some(),
            "energy_balance lacks {key}"
        );
    }

    // Fragments are the components of intact beams: recompute by depth-first search.
    let n = polys.len();
    let mut adj = vec![Vec::new(); n];
    let mut broken = 0;
    let mut e_d = 0.0;
    for b in &beams {
        if b["broken"] == "true" {
            broken += 1;
            e_d += num(b, "energy_break");
            assert!(!b["t_break"].is_empty());
        } else {
            assert_eq!(b["broken"], "false");
            assert!(b["energy_break"].is_empty() && b["t_break"].is_empty());
            let (i, j) = (num(b, "i") as usize, num(b, "j") as usize);
            adj[i].push(j);
            adj[j].push(i);
        }
    }
    assert!(broken > 0, "the test wants broken beams");
    let mut comp = vec![usize::MAX; n];
    let mut n_comp = 0;
    for start in 0..n {
        if comp[start] != usize::MAX {
            continue;
        }
        let mut stack = vec![start];
        comp[start] = n_comp;
        while let Some(k) = stack.pop() {
            for &m in &adj[k] {
                if comp[m] == usize::MAX {
                    comp[m] = n_comp;
                    stack.push(m);
                }
            }
        }
        n_comp += 1;
    }
    assert_eq!(frags.len(), n_comp);
    // Same partition: polygons share a fragment id iff they share a component.
    let mut frag_of_comp = BTreeMap::new();
    for (k, p) in polys.iter().enumerate() {
        let f = num(p, "fragment") as usize;
        assert_eq!(*frag_of_comp.entry(comp[k]).or_insert(f), f);
    }
    assert_eq!(frag_of_comp.len(), frags.len());
    // Masses add up.
    let total: f64 = polys.iter().map(|p| num(p, "mass")).sum();
    let frag_total: f64 = frags.iter().map(|f| num(f, "mass")).sum();
    assert!((total - frag_total).abs() < 1e-9 * total);
    assert!((s["total_mass"].as_f64().unwrap() - total).abs() < 1e-9 * total);
    for (id, f) in frags.iter().enumerate() {
        let m: f64 = polys
            .iter()
            .filter(|p| num(p, "fragment") as usize == id)
            .map(|p| num(p, "mass"))
            .sum();
        assert!((m - num(f, "mass")).abs() < 1e-9 * m);
    }
    // Largest first; M1, M2 exclude the largest.
    let masses: Vec<f64> = frags.iter().map(|f| num(f, "mass")).collect();
    assert!(masses.windows(2).all(|w| w[0] >= w[1]));
    assert_eq!(s["m_max"].as_f64().unwrap(), masses[0]);
    let m1: f64 = masses[1..].iter().sum();
    let m2: f64 = masses[1..].iter().map(|m| m * m).sum();
    assert!((s["M1"].as_f64().unwrap() - m1).abs() <= 1e-9 * m1.max(1.0));
    assert!((s["M2"].as_f64().unwrap() - m2).abs() <= 1e-9 * m2.max(1.0));
    // E_d is the sum of energy_break.
    assert_eq!(s["n_broken"].as_u64().unwrap(), broken);
    let cracking = s["cracking_energy"].as_f64().unwrap();
    assert!((cracking - e_d).abs() <= 1e-9 * e_d);
    // Vertices: each polygon's, in CCW order, with the polygon's area.
    for (k, p) in polys.iter().enumerate() {
        let v: Vec<(f64, f64)> = verts
            .iter()
            .filter(|r| num(r, "polygon") as usize == k)
            .map(|r| (num(r, "x"), num(r, "y")))
            .collect();
        let a: f64 = (0..v.len())
            .map(|m| v[m].0 * v[(m + 1) % v.len()].1 - v[(m + 1) % v.len()].0 * v[m].1)
            .sum::<f64>()
            / 2.0;
        assert!(
            (a - num(p, "area")).abs() < 1e-9,
            "polygon {k}: {a} vs {}",
            num(p, "area")
        );
    }
    // config.toml repeats the run's configuration, resolved: the step's
    // safety written out, so that it still says what ran when a default
    // changes.
    let text = std::fs::read_to_string(out.join("config.toml")).unwrap();
    let again = Config::from_toml(&text).unwrap();
    assert_eq!(again, cfg.resolved());
    assert!(text.contains("time_step_safety"), "{text}");
}

#[test]
fn same_seed_gives_byte_identical_folders() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config {
        duration: Some(3e-4),
        ..small_impact()
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&cfg, &RunOptions::default(), &a, false, &mut |_| {}).unwrap();
    run(&cfg, &RunOptions::default(), &b, false, &mut |_| {}).unwrap();
    for f in [
        "config.toml",
        "polygons.csv",
        "vertices.csv",
        "beams.csv",
        "fragments.csv",
        "crack.png",
    ] {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    let strip = |p: &Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap())
                .unwrap();
        let o = v.as_object_mut().unwrap();
        for key in crate::common::CLOCK_KEYS {
            o.remove(key);
        }
        v
    };
    assert_eq!(strip(&a), strip(&b));
    // And another seed gives another disc.
    let c = dir.path().join("c");
    run(
        &Config { seed: 2, ..cfg },
        &RunOptions::default(),
        &c,
        false,
        &mut |_| {},
    )
    .unwrap();
    assert!(
        std::fs::read(a.join("vertices.csv")).unwrap()
            != std::fs::read(c.join("vertices.csv")).unwrap()
    );
}

#[test]
fn one_and_two_threads_give_byte_identical_folders() {
    let dir = tempfile::tempdir().unwrap();
    // R = 10 cm: ~1,300 candidate pairs and ~900 beams, several tasks of 256.
    let cfg = Config {
        radius: 10.0,
        energy: 4e7,
        duration: Some(5e-4),
        ..Config::default()
    };
    let mut folders = Vec::new();
    for threads in [1, 2, 3] {
        let out = dir.path().join(format!("t{threads}"));
        let opts = RunOptions {
            threads,
            snapshots: vec![2.5e-4],
            vtk: true,
            ..RunOptions::default()
        };
        let s = run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
        assert!(s.n_broken > 0);
        folders.push(out);
    }
    for f in [
        "polygons.csv",
        "beams.csv",
        "fragments.csv",
        "cracks.csv",
        "crack_sides.csv",
        "cracks_time.csv",
        "snapshots/states.csv",
        "vtk/polygons_0000.vtp",
    ] {
        let a = std::fs::read(folders[0].join(f)).unwrap();
        for other in &folders[1..] {
            assert!(
                a == std::fs::read(other.join(f)).unwrap(),
                "{f} differs between thread counts"
            );
        }
    }
}
