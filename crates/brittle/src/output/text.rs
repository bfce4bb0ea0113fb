//! Text on raster images: the bundled DejaVu Sans (assets/, Bitstream Vera
//! licence) rasterised with ab_glyph onto tiny-skia pixmaps, and registered
//! with plotters for charts. No system fonts are needed.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use tiny_skia::{Pixmap, PremultipliedColorU8};

/// DejaVu Sans, regular.
pub static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

fn font() -> FontRef<'static> {
    FontRef::try_from_slice(FONT_BYTES).expect("the bundled font parses")
}

/// Horizontal anchor of a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// `x` is the left end.
    Left,
    /// `x` is the centre.
    Center,
    /// `x` is the right end.
    Right,
}

/// Width of `text` at `size` px.
pub fn text_width(text: &str, size: f32) -> f32 {
    let f = font();
    let s = f.as_scaled(PxScale::from(size));
    text.chars().map(|c| s.h_advance(f.glyph_id(c))).sum()
}

/// Draw `text` in the colour `rgb` with its baseline at `y` (px).
pub fn draw_text(
    pm: &mut Pixmap,
    text: &str,
    x: f32,
    y: f32,
    size: f32,
    anchor: Anchor,
    rgb: [u8; 3],
) {
    let f = font();
    let scaled = f.as_scaled(PxScale::from(size));
    let width = text_width(text, size);
    let mut pen = match anchor {
        Anchor::Left => x,
        Anchor::Center => x - 0.5 * width,
        Anchor::Right => x - width,
    };
    let (w, h) = (pm.width() as i32, pm.height() as i32);
    let pixels = pm.pixels_mut();
    for c in text.chars() {
        let id = f.glyph_id(c);
        let glyph = id.with_scale_and_position(size, point(pen, y));
        pen += scaled.h_advance(id);
        let Some(outline) = f.outline_glyph(glyph) else {
            continue;
        };
        let b = outline.px_bounds();
        outline.draw(|gx, gy, cov| {
            let (px, py) = (b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32);
            if px < 0 || py < 0 || px >= w || py >= h {
                return;
            }
            let p = &mut pixels[(py * w + px) as usize];
            let a = cov.clamp(0.0, 1.0);
            let mix = |dst: u8, src: u8| (src as f32 * a + dst as f32 * (1.0 - a)).round() as u8;
            let alpha = (255.0 * a + p.alpha() as f32 * (1.0 - a)).round() as u8;
            let (r, g, bl) = (
                mix(p.red(), rgb[0]),
                mix(p.green(), rgb[1]),
                mix(p.blue(), rgb[2]),
            );
            // Premultiplied: colour channels never exceed alpha.
            *p = PremultipliedColorU8::from_rgba(r.min(alpha), g.min(alpha), bl.min(alpha), alpha)
                .expect("premultiplied");
        });
    }
}

/// Register the bundled font as plotters' "sans-serif" (once per process).
pub fn register_plot_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            FONT_BYTES,
        )
        .is_err()
        {
            panic!("the bundled font registers with plotters");
        }
    });
}
