//! `crack.png`: the fragments put back at their initial positions, one colour
//! per fragment (single polygons grey), each crack drawn dark as the Voronoi
//! side shared by the two polygons of a broken beam (the paper's Fig. 1e, 2).

use crate::sim::Simulation;
use glam::DVec2;
use std::io;
use std::path::Path;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// Image side in pixels.
pub const SIZE: u32 = 1000;

/// A distinct, saturated colour for fragment rank `k` (golden-angle hues).
fn fragment_color(k: usize) -> Color {
    let h = (k as f64 * 0.618_033_988_749_895).fract() * 6.0;
    let (s, v) = (
        0.55 + 0.35 * ((k * 7 % 5) as f64 / 4.0),
        0.95 - 0.25 * ((k * 3 % 4) as f64 / 3.0),
    );
    let c = v * s;
    let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    Color::from_rgba((r + m) as f32, (g + m) as f32, (b + m) as f32, 1.0).expect("in range")
}

/// Render the crack pattern of `sim` (fragment id of each polygon in `frag_of`)
/// to a PNG at `path`.
pub fn write_crack_png(
    path: &Path,
    sim: &Simulation,
    frag_of: &[usize],
    n_fragments: usize,
) -> io::Result<()> {
    let png = render_crack(sim, frag_of, n_fragments)
        .encode_png()
        .map_err(io::Error::other)?;
    std::fs::write(path, png)
}

/// The crack pattern as a pixmap of [`SIZE`]².
pub fn render_crack(sim: &Simulation, frag_of: &[usize], n_fragments: usize) -> Pixmap {
    let mut pm = Pixmap::new(SIZE, SIZE).expect("non-zero size");
    pm.fill(Color::WHITE);
    let r = sim.cfg.radius * 1.04;
    let scale = SIZE as f64 / (2.0 * r);
    let px = |p: DVec2| ((p.x + r) * scale) as f32;
    let py = |p: DVec2| ((r - p.y) * scale) as f32;
    let mut size = vec![0usize; n_fragments];
    frag_of.iter().for_each(|&f| size[f] += 1);
    let b = &sim.bodies;
    let mut paint = Paint {
        anti_alias: true,
        ..Paint::default()
    };
    for k in 0..b.len() {
        let mut pb = PathBuilder::new();
        for (n, v) in b.initial_verts(k).enumerate() {
            if n == 0 {
                pb.move_to(px(v), py(v));
            } else {
                pb.line_to(px(v), py(v));
            }
        }
        pb.close();
        let Some(path) = pb.finish() else { continue };
        let f = frag_of[k];
        let color = if size[f] > 1 {
            fragment_color(f)
        } else {
            Color::from_rgba8(170, 170, 170, 255)
        };
        paint.set_color(color);
        pm.fill_path(
            &path,
            &paint,
            FillRule::Winding,
            Transform::identity(),
            None,
        );
        // A hairline in the fill colour closes the anti-aliasing seams.
        pm.stroke_path(
            &path,
            &paint,
            &Stroke {
                width: 0.6,
                ..Stroke::default()
            },
            Transform::identity(),
            None,
        );
    }
    let mut cracks = PathBuilder::new();
    for e in &sim.breaks {
        let [a, c] = sim.beams.side[e.beam];
        cracks.move_to(px(a), py(a));
        cracks.line_to(px(c), py(c));
    }
    if let Some(path) = cracks.finish() {
        paint.set_color_rgba8(20, 20, 20, 255);
        let stroke = Stroke {
            width: (0.12 * scale * sim.cfg.cell_size).clamp(1.0, 4.0) as f32,
            ..Stroke::default()
        };
        pm.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
    pm
}
