//! Charts (plotters): PNG through an RGB buffer encoded with `png`, and SVG.
//! One chart type: series of lines and/or markers on linear or logarithmic
//! axes, with labelled axes (units in the labels) and a legend.

use super::text::register_plot_font;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
pub use plotters::style::RGBColor;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A line through the points.
    Line,
    /// Markers only.
    Points,
    /// Both.
    LinePoints,
}

/// One series: legend label, colour, style, points.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Line and/or markers.
    pub style: Style,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Vertical error bars: at each point, how far the bar reaches below
    /// and above it (y units), drawn from y − below to y + above with caps
    /// where that span is positive; empty for none. A side is negative
    /// only for an interval that leaves out its own point (a percentile
    /// bootstrap's can): the bar is then the interval, beside the marker.
    /// [`symmetric`] makes them from half-widths (a standard error),
    /// [`Series::interval_bar`] from an interval's ends.
    pub y_err: Vec<(f64, f64)>,
}

/// Error bars of half-widths `half` (a standard error: y ± half).
pub fn symmetric(half: impl IntoIterator<Item = f64>) -> Vec<(f64, f64)> {
    half.into_iter().map(|h| (h, h)).collect()
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            color,
            style: Style::Line,
            points,
            y_err: vec![],
        }
    }

    /// The bar of the interval [lo, hi] of the value y: its extents below
    /// and above y (none on a side without an end), so that the bar spans
    /// the interval as it is, asymmetric, or beside y if it leaves y out.
    pub fn interval_bar(y: f64, lo: Option<f64>, hi: Option<f64>) -> (f64, f64) {
        let below = lo.map_or(0.0, |lo| y - lo);
        let above = hi.map_or(0.0, |hi| hi - y);
        (below, above)
    }

    /// The ends (lo, hi) of the bar at point k, if it has one to draw: a
    /// positive span, and on a logarithmic axis a positive lower end.
    fn bar_ends(&self, k: usize, log_y: bool) -> Option<(f64, f64)> {
        let (x, y) = *self.points.get(k)?;
        let (below, above) = *self.y_err.get(k)?;
        let (lo, hi) = (y - below, y + above);
        let ok = x.is_finite() && lo.is_finite() && hi.is_finite() && hi > lo;
        (ok && (!log_y || lo > 0.0)).then_some((lo, hi))
    }
}

/// A chart of series with labelled axes.
pub struct LineChart {
    /// Caption above the plot.
    pub title: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
    /// Logarithmic y axis.
    pub log_y: bool,
}

const SIZE: (u32, u32) = (900, 600);

/// Colours for series k = 0, 1, … (colour-blind-safe, Okabe–Ito).
pub fn palette(k: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
        RGBColor(240, 228, 66),
    ];
    P[k % P.len()]
}

/// Tick label: plain for moderate magnitudes, scientific otherwise, no float noise.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        let e = a.log10().floor();
        let m = format!("{:.1}", v / 10f64.powf(e));
        format!("{}e{e}", m.trim_end_matches(".0"))
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Tick values of a logarithmic axis over `lo..hi` (> 0): the densest of
/// 1…9, {1, 2, 5}, {1, 3}, 1 × 10^k (then every 2nd, 5th, 10th decade) whose
/// closest pair is at least `min_gap` decades apart, so that the labels do not
/// run together; at least two ticks whenever the range holds two.
pub fn log_ticks(lo: f64, hi: f64, min_gap: f64) -> Vec<f64> {
    const SETS: [&[f64]; 4] = [
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        &[1.0, 2.0, 5.0],
        &[1.0, 3.0],
        &[1.0],
    ];
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return vec![];
    }
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let in_range = |v: &f64| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12);
    let of_set = |set: &[f64], every: i32| -> Vec<f64> {
        (k0..=k1)
            .filter(|k| k.rem_euclid(every) == 0)
            .flat_map(|k| set.iter().map(move |m| m * 10f64.powi(k)))
            .filter(in_range)
            .collect()
    };
    // Closest pair of each set, in decades: log10(10/9), log10 2, log10 3.
    let gaps = [(10.0f64 / 9.0).log10(), 2f64.log10(), 3f64.log10()];
    let mut best = of_set(SETS[0], 1);
    if best.len() < 2 {
        // Less than one step of 1…9 × 10^k: evenly spaced round values.
        let raw = (hi - lo) / 4.0;
        let p = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * p)
            .find(|st| *st >= raw)
            .unwrap_or(10.0 * p);
        let first = (lo / step).ceil() as i64;
        return (first..)
            .map(|n| n as f64 * step)
            .take_while(|v| *v <= hi)
            .collect();
    }
    for (set, gap) in SETS[..3].iter().zip(gaps) {
        let ticks = of_set(set, 1);
        if ticks.len() < 2 {
            return best;
        }
        best = ticks;
        if gap >= min_gap {
            return best;
        }
    }
    for every in [1, 2, 5, 10, 20, 50] {
        let ticks = of_set(SETS[3], every);
        if ticks.len() < 2 {
            return best;
        }
        best = ticks;
        if every as f64 >= min_gap {
            return best;
        }
    }
    best
}

impl LineChart {
    /// Whether (x, y) can be drawn on the chart's axes: finite, and positive
    /// on a logarithmic one.
    fn in_view(&self, x: f64, y: f64) -> bool {
        x.is_finite() && y.is_finite() && (!self.log_x || x > 0.0) && (!self.log_y || y > 0.0)
    }

    /// Data bounds of the points usable on the axes (positive where logarithmic).
    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        // Every point, and the ends of its error bar, should be in view.
        let ends = self.series.iter().flat_map(|s| {
            s.points.iter().enumerate().flat_map(|(k, &(x, y))| {
                let (lo, hi) = s.bar_ends(k, self.log_y).unwrap_or((y, y));
                [(x, y), (x, lo), (x, hi)]
            })
        });
        for (x, y) in ends {
            if self.in_view(x, y) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        let pad = |lo: f64, hi: f64, log: bool| -> (f64, f64) {
            if !lo.is_finite() {
                return if log { (1.0, 10.0) } else { (0.0, 1.0) };
            }
            if log {
                let (lo, hi) = if hi > lo {
                    (lo, hi)
                } else {
                    (lo / 2.0, hi * 2.0)
                };
                (lo / 1.3, hi * 1.3)
            } else {
                let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
                (lo - 0.05 * span, hi + 0.05 * span)
            }
        };
        (pad(x0, x1, self.log_x), pad(y0, y1, self.log_y))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let ((x0, x1), (y0, y1)) = self.bounds();
        // Room per label, as a fraction of the plot area: ~60 px of ~780 for
        // an x label such as "2.5e7", ~25 px of ~450 for a y label.
        let decades = |lo: f64, hi: f64| (hi / lo).log10();
        let log_x = || {
            let ticks = log_ticks(x0, x1, decades(x0, x1) * 60.0 / 780.0);
            (x0..x1).log_scale().with_key_points(ticks)
        };
        let log_y = || {
            let ticks = log_ticks(y0, y1, decades(y0, y1) * 25.0 / 450.0);
            (y0..y1).log_scale().with_key_points(ticks)
        };
        let b = ((x0, x1), (y0, y1));
        match (self.log_x, self.log_y) {
            (false, false) => self.draw_on(root, x0..x1, y0..y1, b),
            (true, false) => self.draw_on(root, log_x(), y0..y1, b),
            (false, true) => self.draw_on(root, x0..x1, log_y(), b),
            (true, true) => self.draw_on(root, log_x(), log_y(), b),
        }
    }

    /// Where the legend goes within the view `((x0, x1), (y0, y1))`: the
    /// corner whose legend box (its size estimated from the labels: 20 px a
    /// row, 9 px a character, of a plot area of about 780 × 450 px) hides
    /// the fewest markers, bar ends and points along the lines; the upper
    /// right on a tie, then the upper left, lower right, lower left.
    fn legend_corner(&self, ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64))) -> SeriesLabelPosition {
        let labels: Vec<&str> = self
            .series
            .iter()
            .map(|s| s.label.as_str())
            .filter(|l| !l.is_empty())
            .collect();
        let widest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
        let w = ((widest as f64 * 9.0 + 50.0) / 780.0).min(1.0);
        let h = ((labels.len() as f64 * 20.0 + 12.0) / 450.0).min(1.0);
        let frac = |v: f64, lo: f64, hi: f64, log: bool| {
            if log {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        // Every place something is drawn, in fractions of the view.
        let mut drawn: Vec<(f64, f64)> = vec![];
        for s in &self.series {
            let at = |&(x, y): &(f64, f64)| {
                self.in_view(x, y)
                    .then(|| (frac(x, x0, x1, self.log_x), frac(y, y0, y1, self.log_y)))
            };
            let pts: Vec<(f64, f64)> = s.points.iter().filter_map(at).collect();
            drawn.extend(&pts);
            for (k, &(x, _)) in s.points.iter().enumerate() {
                if let Some((lo, hi)) = s.bar_ends(k, self.log_y) {
                    drawn.extend(at(&(x, lo)));
                    drawn.extend(at(&(x, hi)));
                }
            }
            if s.style != Style::Points {
                for pair in pts.windows(2) {
                    let ((ua, va), (ub, vb)) = (pair[0], pair[1]);
                    drawn.extend((1..20).map(|i| {
                        let t = f64::from(i) / 20.0;
                        (ua + t * (ub - ua), va + t * (vb - va))
                    }));
                }
            }
        }
        let hidden = |right: bool, upper: bool| {
            drawn
                .iter()
                .filter(|&&(u, v)| {
                    (if right { u >= 1.0 - w } else { u <= w })
                        && (if upper { v >= 1.0 - h } else { v <= h })
                })
                .count()
        };
        [
            (SeriesLabelPosition::UpperRight, hidden(true, true)),
            (SeriesLabelPosition::UpperLeft, hidden(false, true)),
            (SeriesLabelPosition::LowerRight, hidden(true, false)),
            (SeriesLabelPosition::LowerLeft, hidden(false, false)),
        ]
        .into_iter()
        .min_by_key(|&(_, n)| n)
        .map_or(SeriesLabelPosition::UpperRight, |(p, _)| p)
    }

    fn draw_on<DB, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        x: X,
        y: Y,
        bounds: ((f64, f64), (f64, f64)),
    ) -> Result<(), String>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(x, y)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_label_formatter(&|v| tick(*v))
            .y_label_formatter(&|v| tick(*v))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(e)?;
        let usable = |p: &&(f64, f64)| self.in_view(p.0, p.1);
        for s in &self.series {
            let color = s.color;
            // The bar's middle is only mapped, not drawn: the marker's value,
            // kept inside the bar so that it maps on a logarithmic axis too.
            let bars = (0..s.points.len()).filter_map(|k| {
                let (x, y) = s.points[k];
                let (lo, hi) = s.bar_ends(k, self.log_y)?;
                let mid = y.clamp(lo, hi);
                usable(&&(x, hi))
                    .then(|| ErrorBar::new_vertical(x, lo, mid, hi, color.stroke_width(1), 8))
            });
            chart.draw_series(bars).map_err(e)?;
            let pts: Vec<(f64, f64)> = s.points.iter().filter(usable).copied().collect();
            let markers = || pts.iter().map(|p| Circle::new(*p, 4, color.filled()));
            // The legend shows what the series draws: a dot, or a line.
            if s.style == Style::Points {
                let anno = chart.draw_series(markers()).map_err(e)?;
                if !s.label.is_empty() {
                    anno.label(&s.label)
                        .legend(move |(x, y)| Circle::new((x + 12, y), 4, color.filled()));
                }
            } else {
                if s.style == Style::LinePoints {
                    chart.draw_series(markers()).map_err(e)?;
                }
                let anno = chart
                    .draw_series(LineSeries::new(pts.iter().copied(), color.stroke_width(2)))
                    .map_err(e)?;
                if !s.label.is_empty() {
                    anno.label(&s.label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(3))
                    });
                }
            }
        }
        if self.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.9))
                .border_style(BLACK)
                .label_font(("sans-serif", 16))
                .position(self.legend_corner(bounds))
                .draw()
                .map_err(e)?;
        }
        Ok(())
    }

    /// PNG bytes.
    pub fn to_png(&self) -> std::io::Result<Vec<u8>> {
        panels_to_png(std::slice::from_ref(self), 1)
    }

    /// SVG text.
    pub fn to_svg(&self) -> std::io::Result<String> {
        panels_to_svg(std::slice::from_ref(self), 1)
    }
}

/// Pixel size of `n` panels laid out `columns` to a row (each of one
/// chart's size), with the number of rows and columns.
fn grid(n: usize, columns: usize) -> ((u32, u32), (usize, usize)) {
    let cols = columns.clamp(1, n.max(1));
    let rows = n.div_ceil(cols).max(1);
    ((SIZE.0 * cols as u32, SIZE.1 * rows as u32), (rows, cols))
}

/// Draw `panels` row by row, `columns` to a row, on a white ground.
fn draw_panels<DB: DrawingBackend>(
    panels: &[LineChart],
    columns: usize,
    root: &DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (_, shape) = grid(panels.len(), columns);
    for (chart, area) in panels.iter().zip(root.split_evenly(shape)) {
        chart.draw(&area)?;
    }
    root.present().map_err(e)
}

/// PNG bytes of charts side by side, `columns` to a row (one figure with
/// several panels, e.g. one per disc radius).
pub fn panels_to_png(panels: &[LineChart], columns: usize) -> std::io::Result<Vec<u8>> {
    register_plot_font();
    let (size, _) = grid(panels.len(), columns);
    let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        draw_panels(panels, columns, &root).map_err(std::io::Error::other)?;
    }
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, size.0, size.1);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(&rgb).map_err(std::io::Error::other)?;
    w.finish().map_err(std::io::Error::other)?;
    Ok(out)
}

/// SVG text of charts side by side, as [`panels_to_png`].
pub fn panels_to_svg(panels: &[LineChart], columns: usize) -> std::io::Result<String> {
    register_plot_font();
    let (size, _) = grid(panels.len(), columns);
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        draw_panels(panels, columns, &root).map_err(std::io::Error::other)?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chart of `series` without title or axis labels, both axes
    /// logarithmic or both linear.
    fn untitled(series: Vec<Series>, log: bool) -> LineChart {
        LineChart {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series,
            log_x: log,
            log_y: log,
        }
    }

    #[test]
    fn the_view_holds_every_error_bar() {
        let mut s = Series::line("", palette(0), vec![(1.0, 0.5), (2.0, 0.6)]);
        s.y_err = symmetric([0.3, 0.1]);
        let chart = untitled(vec![s], false);
        let (_, (y0, y1)) = chart.bounds();
        assert!(y0 < 0.2 && y1 > 0.8, "{y0} {y1}");
        assert!(chart.to_svg().unwrap().contains("<svg"));
    }

    /// An asymmetric bar is drawn as it is: the view holds its two ends,
    /// not the larger side mirrored.
    #[test]
    fn an_asymmetric_bar_reaches_its_own_ends() {
        let mut s = Series::line("", palette(0), vec![(1.0, 1.0), (2.0, 1.0)]);
        s.style = Style::Points;
        s.y_err = vec![
            Series::interval_bar(1.0, Some(0.9), Some(3.0)),
            Series::interval_bar(1.0, None, Some(1.5)),
        ];
        assert_eq!(s.y_err, vec![(0.09999999999999998, 2.0), (0.0, 0.5)]);
        // An interval that leaves its point out is drawn where it is.
        assert_eq!(
            Series::interval_bar(1.0, Some(1.25), Some(2.0)),
            (-0.25, 1.0)
        );
        let chart = untitled(vec![s], false);
        let (_, (y0, y1)) = chart.bounds();
        // The data span 0.9–3.0; 5% padding on each side.
        assert!((y0 - (0.9 - 0.105)).abs() < 1e-12, "{y0}");
        assert!((y1 - (3.0 + 0.105)).abs() < 1e-12, "{y1}");
    }

    /// The legend goes to the corner that hides the fewest points.
    #[test]
    fn the_legend_avoids_the_data() {
        // One series of points and five more labels, as a figure of six
        // radii has: a legend box of about 0.17 × 0.29 of the view.
        let chart = |pts: Vec<(f64, f64)>| {
            let mut series = vec![Series {
                label: "R = 10 cm".into(),
                color: palette(0),
                style: Style::Points,
                points: pts,
                y_err: vec![],
            }];
            series.extend((1..6).map(|k| Series::line(format!("R = {k}0 cm"), palette(k), vec![])));
            untitled(series, true)
        };
        let corner = |c: &LineChart| format!("{:?}", c.legend_corner(c.bounds()));
        // Rising data fill the upper right and the lower left.
        let rising = chart(
            (1..=20)
                .map(|k| (f64::from(k), f64::from(k).powi(2)))
                .collect(),
        );
        assert_eq!(corner(&rising), "UpperLeft");
        // Falling data leave the upper right free.
        let falling = chart(
            (1..=20)
                .map(|k| (f64::from(k), 1.0 / f64::from(k)))
                .collect(),
        );
        assert_eq!(corner(&falling), "UpperRight");
        // Points only near the top: a lower corner.
        let top = chart(vec![
            (1.0, 10.0),
            (10.0, 10.0),
            (5.0, 9.0),
            (2.0, 9.5),
            (1.0, 1.0),
        ]);
        assert_eq!(corner(&top), "LowerRight");
    }

    #[test]
    fn panels_fill_rows_of_the_given_width() {
        let panel = |title: &str| LineChart {
            title: title.into(),
            x_label: "x (cm)".into(),
            y_label: "y (1)".into(),
            series: vec![Series::line("a", palette(0), vec![(1.0, 1.0), (2.0, 3.0)])],
            log_x: false,
            log_y: false,
        };
        let three = [panel("first"), panel("second"), panel("third")];
        // Three panels, two to a row: two rows of two chart widths.
        let png = panels_to_png(&three, 2).unwrap();
        let header = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap()
            .info()
            .clone();
        assert_eq!((header.width, header.height), (2 * SIZE.0, 2 * SIZE.1));
        let svg = panels_to_svg(&three, 2).unwrap();
        assert!(["first", "second", "third"].iter().all(|t| svg.contains(t)));
        assert!(
            svg.contains(&format!("width=\"{}\"", 2 * SIZE.0)),
            "{}",
            &svg[..200]
        );
        // More columns than panels: one row, as wide as the panels.
        assert_eq!(grid(3, 5), ((3 * SIZE.0, SIZE.1), (1, 3)));
        assert_eq!(grid(1, 1), (SIZE, (1, 1)));
    }

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(1e8), "1e8");
        assert_eq!(tick(1.6e8), "1.6e8");
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(250.0), "250");
        assert_eq!(tick(2e-5), "2e-5");
        assert_eq!(tick(-3e-4), "-3e-4");
        assert_eq!(tick(2.5e7), "2.5e7");
    }

    #[test]
    fn log_ticks_thin_out_with_the_range() {
        let close = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x / y - 1.0).abs() < 1e-12)
        };
        // Two decades, room for a label every 0.15 decade: 1, 2, 5.
        let t = log_ticks(6e6, 6e8, 0.15);
        assert!(close(&t, &[1e7, 2e7, 5e7, 1e8, 2e8, 5e8]), "{t:?}");
        // Half a decade, plenty of room: every mantissa.
        let t = log_ticks(2.5e7, 8.5e7, 0.04);
        assert!(close(&t, &[3e7, 4e7, 5e7, 6e7, 7e7, 8e7]), "{t:?}");
        // Twelve decades and little room: every second decade.
        let t = log_ticks(1e-10, 1e2, 1.5);
        assert!(
            close(&t, &[1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0, 1e2]),
            "{t:?}"
        );
        // Never fewer than two when the range holds two of 1…9 × 10^k.
        let t = log_ticks(3.5e7, 1.8e8, 0.5);
        assert!(close(&t, &[5e7, 1e8]), "{t:?}");
        // Within one step of 1…9 × 10^k: round values, evenly spaced.
        let t = log_ticks(3.1, 3.9, 0.01);
        assert!(close(&t, &[3.2, 3.4, 3.6, 3.8]), "{t:?}");
    }
}
