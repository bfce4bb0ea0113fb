//! The run's pictures, built as [`Scene`]s and written as PNG (and SVG):
//!
//! * `crack.png`: the fragments put back at their initial positions, one
//!   tint per fragment (single polygons grey), each crack drawn as the
//!   Voronoi side shared by the two polygons of a broken beam, coloured by
//!   the class of its crack path (dark in the comminution zone and in short
//!   chains), with a legend (the paper's Fig. 1e, 2);
//! * snapshots: the disc as it is at a time, polygons at their current
//!   positions, intact beams coloured by their strain on a diverging map
//!   centred at zero, projectile polygons dark (the paper's Fig. 1a–d).

use super::scene::{Rgb, Scene, Shape};
use super::text::Anchor;
use crate::config::Loading;
use crate::cracks::CrackClass;
use crate::cracks::paths::{Paths, totals};
use crate::geometry::to_world;
use crate::loading::Boundary;
use crate::sim::{Simulation, State};
use glam::DVec2;

/// Side of the disc's square view in pixels.
pub const SIZE: u32 = 1000;
/// Width of the colour-bar panel of snapshots (px).
pub const BAR_PANEL: u32 = 170;

const GREY: Rgb = [170, 170, 170];
const CRACK: Rgb = [20, 20, 20];
const PROJECTILE: Rgb = [30, 30, 30];
/// Colours of the crack classes, by [`CrackClass`] order: radial red,
/// transverse blue, oblique green.
pub const CLASS_COLORS: [Rgb; 3] = [[200, 30, 30], [30, 60, 200], [20, 150, 60]];

/// World (cm, y up) to pixels (y down): a square of half-width `half` (cm)
/// around `centre` mapped onto `size` px.
#[derive(Clone, Copy, Debug)]
struct View {
    centre: DVec2,
    half: f64,
    scale: f64,
}

impl View {
    /// The square around the body at t = 0 (one disc, or a collision's
    /// two), widened by `margin` (1: the body's extent).
    fn around(sim: &Simulation, margin: f64, size: u32) -> View {
        let b = sim.bodies();
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in (0..b.len()).flat_map(|k| b.initial_verts(k)) {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let half = margin * 0.5 * (hi - lo).max_element();
        View {
            centre: 0.5 * (lo + hi),
            half,
            scale: size as f64 / (2.0 * half),
        }
    }

    fn px(&self, p: DVec2) -> (f32, f32) {
        let p = p - self.centre;
        (
            ((p.x + self.half) * self.scale) as f32,
            ((self.half - p.y) * self.scale) as f32,
        )
    }

    /// The plate x ≥ `line_x` as a band to the right edge of the view.
    fn plate(&self, line_x: f64) -> Shape {
        let (x, _) = self.px(DVec2::new(line_x, 0.0));
        let size = (2.0 * self.half * self.scale) as f32;
        Shape::Rect {
            xywh: (x, 0.0, (size - x).max(0.0), size),
            fill: [150, 150, 160],
        }
    }
}

/// A distinct, saturated colour for fragment rank `k` (golden-angle hues).
pub fn fragment_color(k: usize) -> Rgb {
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
    [
        ((r + m) * 255.0) as u8,
        ((g + m) * 255.0) as u8,
        ((b + m) * 255.0) as u8,
    ]
}

/// Diverging blue–grey–red map (after Moreland's cool-warm) of `s` ∈ [−1, 1];
/// values beyond saturate.
pub fn diverging(s: f64) -> Rgb {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (-1.0, [59.0, 76.0, 192.0]),
        (-0.5, [141.0, 176.0, 254.0]),
        (0.0, [221.0, 221.0, 221.0]),
        (0.5, [244.0, 154.0, 123.0]),
        (1.0, [180.0, 4.0, 38.0]),
    ];
    let s = s.clamp(-1.0, 1.0);
    let k = STOPS.iter().position(|(t, _)| s <= *t).unwrap_or(4).max(1);
    let ((t0, c0), (t1, c1)) = (STOPS[k - 1], STOPS[k]);
    let f = (s - t0) / (t1 - t0);
    [0, 1, 2].map(|i| (c0[i] + f * (c1[i] - c0[i])).round() as u8)
}

fn polygon_pts(view: &View, verts: impl Iterator<Item = DVec2>) -> Vec<(f32, f32)> {
    verts.map(|v| view.px(v)).collect()
}

/// The crack pattern: fragment `frag_of[k]` of each polygon, `n_fragments` in all.
pub fn crack_scene(
    sim: &Simulation,
    frag_of: &[usize],
    n_fragments: usize,
    paths: &Paths,
) -> Scene {
    let view = View::around(sim, 1.04, SIZE);
    let mut scene = Scene::new(SIZE, SIZE);
    if let Boundary::Plate(p) = sim.loading().boundary {
        scene.shapes.push(view.plate(p.line_x));
    }
    let mut size = vec![0usize; n_fragments];
    frag_of.iter().for_each(|&f| size[f] += 1);
    let b = sim.bodies();
    // Fragments in lighter tints, so the crack paths' colours stand out.
    let tint = |c: Rgb| c.map(|v| (v as u16 + 2 * 255).div_ceil(3) as u8);
    for k in 0..b.len() {
        let f = frag_of[k];
        let fill = if size[f] > 1 {
            tint(fragment_color(f))
        } else {
            GREY
        };
        scene.shapes.push(Shape::Polygon {
            pts: polygon_pts(&view, b.initial_verts(k)),
            fill,
            stroke: None,
        });
    }
    // Each broken side: the colour of its path's class; dark in the
    // comminution zone and in chains too short to count.
    let mut color = vec![CRACK; sim.breaks().len()];
    for p in &paths.paths {
        p.sides
            .iter()
            .for_each(|&k| color[k] = CLASS_COLORS[p.class as usize]);
    }
    let width = (0.12 * view.scale * sim.cfg().cell_size).clamp(1.0, 4.0) as f32;
    for (n, e) in sim.breaks().iter().enumerate() {
        let [a, c] = sim.beams().side[e.beam];
        let on_path = color[n] != CRACK;
        scene.shapes.push(Shape::Line {
            a: view.px(a),
            b: view.px(c),
            color: color[n],
            width: if on_path { 1.5 * width } else { width },
        });
    }
    if !sim.breaks().is_empty() {
        let legend = [
            (CrackClass::Radial, "radial"),
            (CrackClass::Transverse, "transverse"),
            (CrackClass::Oblique, "oblique"),
        ];
        for (row, (class, name)) in legend.into_iter().enumerate() {
            let y = 30.0 + 26.0 * row as f32;
            scene.shapes.push(Shape::Line {
                a: (16.0, y - 6.0),
                b: (48.0, y - 6.0),
                color: CLASS_COLORS[class as usize],
                width: 5.0,
            });
            scene.shapes.push(Shape::Text {
                at: (56.0, y),
                size: 18.0,
                anchor: Anchor::Left,
                color: [60, 60, 60],
                text: {
                    let t = totals(&paths.paths, class);
                    format!("{name}: {} paths, {:.0} cm", t.count, t.length)
                },
            });
        }
        scene.shapes.push(Shape::Text {
            at: (16.0, 30.0 + 26.0 * 3.0),
            size: 16.0,
            anchor: Anchor::Left,
            color: [90, 90, 90],
            text: "dark: comminution zone and short chains".into(),
        });
    }
    scene
}

/// The snapshot's colour bar of beam strain, ±`strain_max` (1), with its
/// ticks, unit and which colour is which, right of the picture.
fn push_strain_bar(shapes: &mut Vec<Shape>, strain_max: f64) {
    let (x0, y0, bw, bh) = (SIZE as f32 + 40.0, 140.0f32, 28.0f32, SIZE as f32 - 280.0);
    let strips = 120;
    for k in 0..strips {
        let s = 1.0 - 2.0 * (k as f64 + 0.5) / strips as f64;
        let y = y0 + bh * k as f32 / strips as f32;
        shapes.push(Shape::Rect {
            xywh: (x0, y, bw, bh / strips as f32 + 0.5),
            fill: diverging(s),
        });
    }
    let black = [0, 0, 0];
    for (s, label) in [
        (1.0, format!("+{:.3}", strain_max)),
        (0.0, "0".into()),
        (-1.0, format!("−{:.3}", strain_max)),
    ] {
        let y = y0 + bh * (1.0 - s as f32) / 2.0;
        shapes.push(Shape::Line {
            a: (x0 + bw, y),
            b: (x0 + bw + 6.0, y),
            color: black,
            width: 1.5,
        });
        shapes.push(Shape::Text {
            at: (x0 + bw + 10.0, y + 6.0),
            size: 17.0,
            anchor: Anchor::Left,
            color: black,
            text: label,
        });
    }
    let title = |y: f32, text: &str| Shape::Text {
        at: (x0 + bw / 2.0, y),
        size: 18.0,
        anchor: Anchor::Center,
        color: black,
        text: text.into(),
    };
    shapes.push(title(y0 - 40.0, "beam strain ε"));
    shapes.push(title(y0 - 16.0, "(dimensionless)"));
    shapes.push(title(y0 + bh + 30.0, "tension: red"));
    shapes.push(title(y0 + bh + 52.0, "compression: blue"));
}

/// The disc at the moment of `state`.
pub fn snapshot_scene(sim: &Simulation, state: &State) -> Scene {
    let cfg = sim.cfg();
    let view = View::around(sim, 1.2, SIZE);
    let mut scene = Scene::new(SIZE + BAR_PANEL, SIZE);
    if let Boundary::Plate(p) = sim.loading().boundary {
        scene.shapes.push(view.plate(p.line_x));
    }
    let b = sim.bodies();
    let mut is_p = vec![false; b.len()];
    sim.loading()
        .projectile
        .iter()
        .for_each(|&k| is_p[k] = true);
    for k in 0..b.len() {
        let (s, c) = state.phi[k].sin_cos();
        let pts = polygon_pts(
            &view,
            b.body_verts(k)
                .iter()
                .map(|v| to_world(*v, c, s, state.x[k])),
        );
        let fill = if is_p[k] { PROJECTILE } else { [240, 240, 240] };
        scene.shapes.push(Shape::Polygon {
            pts,
            fill,
            stroke: Some(([185, 185, 185], 0.5)),
        });
    }
    let width = (0.15 * view.scale * cfg.cell_size).clamp(1.0, 5.0) as f32;
    let bm = sim.beams();
    for n in 0..bm.len() {
        if !state.intact[n] {
            continue;
        }
        let (i, j) = (bm.i[n] as usize, bm.j[n] as usize);
        let strain = bm
            .kinematics(n, state.x[i], state.x[j], state.phi[i], state.phi[j])
            .strain;
        let color = diverging(strain / cfg.strain_max);
        scene.shapes.push(Shape::Line {
            a: view.px(state.x[i]),
            b: view.px(state.x[j]),
            color,
            width,
        });
    }
    push_strain_bar(&mut scene.shapes, cfg.strain_max);
    let black = [0, 0, 0];
    scene.shapes.push(Shape::Text {
        at: (20.0, 36.0),
        size: 26.0,
        anchor: Anchor::Left,
        color: black,
        text: format!("t = {:.3} ms", state.time * 1e3),
    });
    scene.shapes.push(Shape::Text {
        at: (20.0, 64.0),
        size: 18.0,
        anchor: Anchor::Left,
        color: [90, 90, 90],
        text: format!(
            "R = {} cm, E₀ = {:e} erg, seed {}; {}",
            cfg.radius,
            sim.loading().energy,
            cfg.seed,
            match cfg.loading {
                Loading::Projectile => "projectile dark".to_string(),
                other => format!("{} loading", other.name()),
            }
        ),
    });
    scene
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diverging_map_is_centred_and_saturates() {
        assert_eq!(diverging(0.0), [221, 221, 221]);
        assert_eq!(diverging(1.0), [180, 4, 38]);
        assert_eq!(diverging(7.0), [180, 4, 38]);
        assert_eq!(diverging(-1.0), [59, 76, 192]);
        // Tension reddens, compression blues.
        assert!(diverging(0.3)[0] > diverging(0.3)[2] && diverging(-0.3)[2] > diverging(-0.3)[0]);
    }
}
