//! Pictures: the right size, not blank (pixel statistics), for a disc with no
//! breaks, with all beams broken, and in a real run with snapshots.

use crate::common::small_impact;
use brittle::beam::BreakMode;
use brittle::config::Config;
use brittle::cracks::paths::{PathOptions, Paths, crack_paths};
use brittle::cracks::{broken_sides, impact_point};
use brittle::options::RunOptions;
use brittle::output::image::{BAR_PANEL, SIZE, crack_scene, snapshot_scene};
use brittle::run::run;
use brittle::sim::{BreakEvent, Simulation};

/// Decode a PNG into (width, height, RGBA pixels).
fn decode(bytes: &[u8]) -> (u32, u32, Vec<[u8; 4]>) {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; dec.output_buffer_size().unwrap()];
    let info = dec.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|c| match ch {
            4 => [c[0], c[1], c[2], c[3]],
            3 => [c[0], c[1], c[2], 255],
            _ => panic!("unexpected PNG colour type"),
        })
        .collect();
    (info.width, info.height, px)
}

fn non_white(px: &[[u8; 4]]) -> f64 {
    px.iter()
        .filter(|p| p[0] < 250 || p[1] < 250 || p[2] < 250)
        .count() as f64
        / px.len() as f64
}

fn count(px: &[[u8; 4]], f: impl Fn(&[u8; 4]) -> bool) -> usize {
    px.iter().filter(|p| f(p)).count()
}

fn small() -> Simulation {
    Simulation::new(&Config {
        radius: 6.0,
        ..Config::default()
    })
    .unwrap()
}

#[test]
fn crack_picture_of_an_unbroken_disc() {
    let sim = small();
    let (frags, frag_of) = sim.fragments();
    assert_eq!(frags.len(), 1);
    let (w, h, px) = decode(&crack_scene(&sim, &frag_of, frags.len(), &Paths::default()).to_png());
    assert_eq!((w, h), (SIZE, SIZE));
    // The disc fills π/4 of its square view of half-width 1.04 R: 0.726.
    let f = non_white(&px);
    assert!((f - 0.726).abs() < 0.03, "non-white fraction {f}");
    // One fragment: one colour, no dark crack pixels.
    assert_eq!(count(&px, |p| p[0] < 40 && p[1] < 40 && p[2] < 40), 0);
}

#[test]
fn crack_picture_with_every_beam_broken() {
    let mut sim = small();
    let mut saved = sim.save();
    for b in 0..sim.beams().len() {
        saved.intact[b] = false;
        saved.breaks.push(BreakEvent {
            beam: b,
            time: 0.0,
            strain: 0.0,
            theta: 0.0,
            mode: BreakMode::Stretching,
            energy: 0.0,
        });
    }
    sim.restore(saved).unwrap();
    let (frags, frag_of) = sim.fragments();
    assert_eq!(frags.len(), sim.n_polygons());
    // Without paths: grey fill and dark cracks, no saturated colours but
    // the legend's three lines.
    let scene = crack_scene(&sim, &frag_of, frags.len(), &Paths::default());
    let (_, _, px) = decode(&scene.to_png());
    let saturated = |px: &[[u8; 4]]| {
        count(px, |p| {
            p.iter().take(3).max().unwrap() - p.iter().take(3).min().unwrap() > 40
        })
    };
    assert!(saturated(&px) < 3 * 40 * 8, "{}", saturated(&px));
    let dark = count(&px, |p| p[0] < 60 && p[1] < 60 && p[2] < 60) as f64 / px.len() as f64;
    assert!(dark > 0.05, "cracks should cover the disc: {dark}");
    assert_eq!(
        scene.to_svg().matches("<line").count(),
        sim.beams().len() + 3,
        "a line per broken side and three in the legend"
    );
    // With the paths: their sides take their class's colour.
    let sides = broken_sides(&sim);
    let paths = crack_paths(
        &sides,
        impact_point(&sim),
        30f64.to_radians(),
        &PathOptions::default(),
    );
    assert!(!paths.paths.is_empty());
    let (_, _, px) = decode(&crack_scene(&sim, &frag_of, frags.len(), &paths).to_png());
    assert!(saturated(&px) > 10_000, "{}", saturated(&px));
    // A snapshot without beams draws no strain colours.
    let mut state = sim.state();
    state.intact.iter_mut().for_each(|b| *b = false);
    let (w, _, px) = decode(&snapshot_scene(&sim, &state).to_png());
    assert_eq!(w, SIZE + BAR_PANEL);
    let disc_only: Vec<_> = px
        .chunks(w as usize)
        .flat_map(|row| row[..SIZE as usize].to_vec())
        .collect();
    let strained = count(&disc_only, |p| {
        (p[0] as i32 - p[2] as i32).abs() > 60 && p[1] < 200
    });
    assert!(
        strained < 200,
        "no beams, yet {strained} strain-coloured pixels (the text is grey/black)"
    );
}

#[test]
fn snapshots_show_strain_and_the_projectile() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let cfg = Config {
        duration: Some(3e-4),
        ..small_impact()
    };
    let opts = RunOptions {
        snapshots: vec![0.0, 3e-4],
        svg: true,
        ..RunOptions::default()
    };
    let s = run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
    assert_eq!(s.n_snapshots, 2);
    let snap = out.join("snapshots");
    for n in 0..2 {
        assert!(snap.join(format!("snapshot_{n:04}.svg")).is_file());
    }
    let (w, h, px) = decode(&std::fs::read(snap.join("snapshot_0001.png")).unwrap());
    assert_eq!((w, h), (SIZE + BAR_PANEL, SIZE));
    let disc: Vec<_> = px
        .chunks(w as usize)
        .flat_map(|row| row[..SIZE as usize].to_vec())
        .collect();
    let f = non_white(&disc);
    // Disc of radius R in a view of half-width 1.2 R: π/(4·1.44) ≈ 0.545.
    assert!((f - 0.545).abs() < 0.06, "non-white fraction {f}");
    // Under impact: beams in tension (red) and compression (blue), projectile dark.
    // Reddish and bluish pixels; the polygons are neutral grey, so any tint is a beam.
    let red = count(&disc, |p| p[0] as i32 - p[2] as i32 > 25);
    // Compression is faint: the overlap force (E_p = 10 E_b) keeps compressive
    // strains ~20× smaller than tensile ones.
    let blue = count(&disc, |p| p[2] as i32 - p[0] as i32 > 6);
    let dark = count(&disc, |p| p[0] < 50 && p[1] < 50 && p[2] < 50);
    assert!(
        red > 50 && blue > 50 && dark > 100,
        "red {red}, blue {blue}, dark {dark}"
    );
    // At t = 0 the disc is unstrained: no strongly coloured beams.
    let (_, _, px0) = decode(&std::fs::read(snap.join("snapshot_0000.png")).unwrap());
    let disc0: Vec<_> = px0
        .chunks(w as usize)
        .flat_map(|row| row[..SIZE as usize].to_vec())
        .collect();
    assert_eq!(count(&disc0, |p| (p[0] as i32 - p[2] as i32).abs() > 25), 0);
    // The breaks-per-time chart exists with its numbers beside it.
    let (cw, ch, cpx) = decode(&std::fs::read(out.join("cracks_time.png")).unwrap());
    assert_eq!((cw, ch), (900, 600));
    assert!(non_white(&cpx) > 0.01);
    assert!(out.join("cracks_time.csv").is_file() && out.join("cracks_time.svg").is_file());
}

#[test]
fn render_makes_frames_and_a_gif() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let cfg = Config {
        radius: 5.0,
        energy: 1e7,
        duration: Some(2e-4),
        ..Config::default()
    };
    let opts = RunOptions {
        snapshot_every: Some(1e-4),
        ..RunOptions::default()
    };
    run(&cfg, &opts, &out, false, &mut |_| {}).unwrap();
    let r = brittle::render::RenderOptions {
        gif: true,
        frames: true,
        svg: false,
        gif_delay: 10,
    };
    let written = brittle::render::render(&out, &r).unwrap();
    // Snapshots at 0, 1e-4, 2e-4 s: three frames and the GIF.
    assert_eq!(written.len(), 4);
    let gif = std::fs::read(out.join("animation.gif")).unwrap();
    assert_eq!(&gif[..6], b"GIF89a");
    // Re-rendered frames equal the run's own snapshots.
    for n in 0..3 {
        let a = std::fs::read(out.join(format!("frames/frame_{n:04}.png"))).unwrap();
        let b = std::fs::read(out.join(format!("snapshots/snapshot_{n:04}.png"))).unwrap();
        assert!(a == b, "frame {n} differs from the snapshot");
    }
    // Rendered again: the same frames and GIF replace the old ones whole,
    // and no temporary name is left in the run folder.
    let frames = brittle::render::RenderOptions { gif: false, ..r };
    assert_eq!(
        brittle::render::render(&out, &frames).unwrap(),
        written[..3]
    );
    assert_eq!(std::fs::read(out.join("animation.gif")).unwrap(), gif);
    let hidden: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "left in the run folder: {hidden:?}");
    // One a killed render would leave is the run folder's own.
    std::fs::create_dir(out.join(".frames.part-99")).unwrap();
    assert_eq!(brittle::output::foreign_entry(&out).unwrap(), None);
}
