//! A picture as a list of primitives in pixel coordinates (y down), drawn by
//! two back ends: tiny-skia for PNG, hand-written SVG. Every figure of a run
//! (crack pattern, strain snapshots) is built once as a [`Scene`].

use super::text::{Anchor, draw_text};
use std::fmt::Write;
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// An RGB colour.
pub type Rgb = [u8; 3];

/// One drawing primitive.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A filled polygon, optionally outlined.
    Polygon {
        /// Vertices (px).
        pts: Vec<(f32, f32)>,
        /// Fill colour.
        fill: Rgb,
        /// Outline colour and width (px).
        stroke: Option<(Rgb, f32)>,
    },
    /// A straight segment.
    Line {
        /// Start (px).
        a: (f32, f32),
        /// End (px).
        b: (f32, f32),
        /// Colour.
        color: Rgb,
        /// Width (px).
        width: f32,
    },
    /// An axis-aligned filled rectangle.
    Rect {
        /// Left, top, width, height (px).
        xywh: (f32, f32, f32, f32),
        /// Fill colour.
        fill: Rgb,
    },
    /// A line of text, baseline at y.
    Text {
        /// Anchor point (px).
        at: (f32, f32),
        /// Font size (px).
        size: f32,
        /// Horizontal anchor.
        anchor: Anchor,
        /// Colour.
        color: Rgb,
        /// The text.
        text: String,
    },
}

/// A picture of `width × height` px on a white background.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// Primitives, drawn in order.
    pub shapes: Vec<Shape>,
}

fn color(c: Rgb) -> Color {
    Color::from_rgba8(c[0], c[1], c[2], 255)
}

/// A polygon's outline: its own, or a hairline in the fill colour that closes
/// the anti-aliasing seams between neighbours.
fn outline(fill: Rgb, stroke: Option<(Rgb, f32)>) -> (Rgb, f32) {
    stroke.unwrap_or((fill, 0.6))
}

fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

impl Scene {
    /// An empty scene.
    pub fn new(width: u32, height: u32) -> Scene {
        Scene {
            width,
            height,
            shapes: Vec::new(),
        }
    }

    /// Rasterise (anti-aliased).
    pub fn to_pixmap(&self) -> Pixmap {
        let mut pm = Pixmap::new(self.width, self.height).expect("non-zero size");
        pm.fill(Color::WHITE);
        let mut paint = Paint {
            anti_alias: true,
            ..Paint::default()
        };
        let id = Transform::identity();
        for s in &self.shapes {
            match s {
                Shape::Polygon { pts, fill, stroke } => {
                    let mut pb = PathBuilder::new();
                    pb.move_to(pts[0].0, pts[0].1);
                    for p in &pts[1..] {
                        pb.line_to(p.0, p.1);
                    }
                    pb.close();
                    let Some(path) = pb.finish() else { continue };
                    paint.set_color(color(*fill));
                    pm.fill_path(&path, &paint, FillRule::Winding, id, None);
                    let (c, w) = outline(*fill, *stroke);
                    paint.set_color(color(c));
                    pm.stroke_path(
                        &path,
                        &paint,
                        &Stroke {
                            width: w,
                            ..Stroke::default()
                        },
                        id,
                        None,
                    );
                }
                Shape::Line {
                    a,
                    b,
                    color: c,
                    width,
                } => {
                    let mut pb = PathBuilder::new();
                    pb.move_to(a.0, a.1);
                    pb.line_to(b.0, b.1);
                    let Some(path) = pb.finish() else { continue };
                    paint.set_color(color(*c));
                    pm.stroke_path(
                        &path,
                        &paint,
                        &Stroke {
                            width: *width,
                            ..Stroke::default()
                        },
                        id,
                        None,
                    );
                }
                Shape::Rect {
                    xywh: (x, y, w, h),
                    fill,
                } => {
                    if let Some(r) = Rect::from_xywh(*x, *y, *w, *h) {
                        paint.set_color(color(*fill));
                        pm.fill_rect(r, &paint, id, None);
                    }
                }
                Shape::Text {
                    at,
                    size,
                    anchor,
                    color: c,
                    text,
                } => draw_text(&mut pm, text, at.0, at.1, *size, *anchor, *c),
            }
        }
        pm
    }

    /// PNG bytes.
    pub fn to_png(&self) -> Vec<u8> {
        self.to_pixmap()
            .encode_png()
            .expect("PNG encoding of a valid pixmap")
    }

    /// SVG text.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
            w = self.width,
            h = self.height
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        for sh in &self.shapes {
            match sh {
                Shape::Polygon { pts, fill, stroke } => {
                    let p: Vec<String> =
                        pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
                    let (sc, sw) = outline(*fill, *stroke);
                    let _ = writeln!(
                        s,
                        r#"<polygon points="{}" fill="{}" stroke="{}" stroke-width="{sw}"/>"#,
                        p.join(" "),
                        hex(*fill),
                        hex(sc)
                    );
                }
                Shape::Line {
                    a,
                    b,
                    color: c,
                    width,
                } => {
                    let _ = writeln!(
                        s,
                        r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="{width}"/>"#,
                        a.0,
                        a.1,
                        b.0,
                        b.1,
                        hex(*c)
                    );
                }
                Shape::Rect {
                    xywh: (x, y, w, h),
                    fill,
                } => {
                    let _ = writeln!(
                        s,
                        r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{}"/>"#,
                        hex(*fill)
                    );
                }
                Shape::Text {
                    at,
                    size,
                    anchor,
                    color: c,
                    text,
                } => {
                    let a = match anchor {
                        Anchor::Left => "start",
                        Anchor::Center => "middle",
                        Anchor::Right => "end",
                    };
                    let esc = text
                        .replace('&', "&amp;")
                        .replace('<', "&lt;")
                        .replace('>', "&gt;");
                    let _ = writeln!(
                        s,
                        r#"<text x="{:.2}" y="{:.2}" font-family="DejaVu Sans, sans-serif" font-size="{size}" text-anchor="{a}" fill="{}">{esc}</text>"#,
                        at.0,
                        at.1,
                        hex(*c)
                    );
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }
}
