//! The figures of `brittle analyze` (the paper's Figs. 3–9), each as PNG and
//! SVG with the CSV of the numbers it shows beside it.

use super::report::fmt_plain;
use super::*;
use crate::files::write_atomic;
use crate::output::plots::{
    LineChart, RGBColor, Series, Style, palette, panels_to_png, panels_to_svg, symmetric,
};

/// Points (x, y) of a curve, x ascending.
type Curve = Vec<(f64, f64)>;

/// `points` cut where x jumps by more than the factor `max_ratio` (an empty
/// bin), so that a line is not drawn across bins that hold nothing.
fn split_at_gaps(points: &[(f64, f64)], max_ratio: f64) -> Vec<Curve> {
    let mut parts: Vec<Curve> = Vec::new();
    for (k, p) in points.iter().enumerate() {
        if k == 0 || p.0 > points[k - 1].0 * max_ratio {
            parts.push(vec![]);
        }
        parts.last_mut().expect("pushed above").push(*p);
    }
    parts
}

/// Bins of [`velocity_densities`].
const VELOCITY_BINS: usize = 40;

/// Probability densities n(v_x), n(v_y) of fragment velocities (s/cm):
/// `nb` equal bins over ±v_99, where v_99 is the 99th percentile of
/// max(|v_x|, |v_y|), so that a few fast fragments from the impact site do
/// not squeeze the bulk into a bin or two. Normalised by all fragments, so
/// ∫ n dv over the bins is the fraction inside ±v_99 (≥ 0.99). Bin centres
/// (cm/s) with the densities; both empty without fragments.
fn velocity_densities(vx: &[f64], vy: &[f64], nb: usize) -> (Curve, Curve) {
    let mut speeds: Vec<f64> = vx
        .iter()
        .zip(vy)
        .map(|(x, y)| x.abs().max(y.abs()))
        .collect();
    if speeds.is_empty() {
        return (vec![], vec![]);
    }
    speeds.sort_by(f64::total_cmp);
    let vmax = stats::quantile(&speeds, 0.99).unwrap_or(0.0).max(1e-9);
    let w = 2.0 * vmax / nb as f64;
    let density = |v: &[f64]| -> Curve {
        let mut c = vec![0usize; nb];
        for x in v {
            let b = ((x + vmax) / w).floor();
            if b >= 0.0 && (b as usize) < nb {
                c[b as usize] += 1;
            } else if *x == vmax {
                c[nb - 1] += 1;
            }
        }
        (0..nb)
            .map(|b| {
                (
                    -vmax + (b as f64 + 0.5) * w,
                    c[b] as f64 / (v.len() as f64 * w),
                )
            })
            .collect()
    };
    (density(vx), density(vy))
}

/// `name.png`, `name.svg` (the panels, `columns` to a row) and `name.csv`
/// (the numbers they show; a non-finite value is an empty field) in `dir`,
/// each written through a temporary name.
pub(super) fn write_chart(
    dir: &Path,
    name: &str,
    panels: &[LineChart],
    columns: usize,
    csv_header: &[&str],
    rows: &[Vec<f64>],
) -> std::io::Result<()> {
    let png = panels_to_png(panels, columns)?;
    write_atomic(&dir.join(format!("{name}.png")), &png)?;
    let svg = panels_to_svg(panels, columns)?;
    write_atomic(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(csv_header).map_err(std::io::Error::other)?;
    for r in rows {
        w.write_record(r.iter().map(|v| {
            if v.is_finite() {
                v.to_string()
            } else {
                String::new()
            }
        }))
        .map_err(std::io::Error::other)?;
    }
    let csv = w.into_inner().map_err(|e| e.into_error())?;
    write_atomic(&dir.join(format!("{name}.csv")), &csv)
}

fn chart(
    title: &str,
    x: &str,
    y: &str,
    log_x: bool,
    log_y: bool,
    series: Vec<Series>,
) -> LineChart {
    LineChart {
        title: title.into(),
        x_label: x.into(),
        y_label: y.into(),
        series,
        log_x,
        log_y,
    }
}

/// Up to `n` energies spread over the grid, always including the one nearest `ec`.
fn some_energies(groups: &[(f64, Vec<&Run>)], ec: Option<f64>, n: usize) -> Vec<usize> {
    let m = groups.len();
    let mut pick: Vec<usize> = (0..n.min(m))
        .map(|k| {
            if n > 1 {
                k * (m - 1) / (n - 1).max(1)
            } else {
                0
            }
        })
        .collect();
    if let Some(ec) = ec
        && let Some(k) = (0..m).min_by(|&a, &b| {
            (groups[a].0 - ec)
                .abs()
                .total_cmp(&(groups[b].0 - ec).abs())
        })
    {
        pick.push(k);
    }
    pick.sort_unstable();
    pick.dedup();
    pick
}

/// Panels to a row in the figures with one panel per radius; more radii
/// wrap to further rows. (Fig. 7 has a row per radius: its n(v_x), n(v_y).)
const PANEL_COLUMNS: usize = 2;

/// The colour of the fits drawn over data (black; the data take the others).
const FIT_COLOR: RGBColor = RGBColor(0, 0, 0);

/// The colour of the `n`-th energy of a panel: the palette without its black,
/// which is [`FIT_COLOR`].
fn energy_color(n: usize) -> RGBColor {
    const NOT_BLACK: [usize; 7] = [0, 1, 2, 3, 4, 5, 7];
    palette(NOT_BLACK[n % NOT_BLACK.len()])
}

/// Every figure of `brittle analyze`, each as PNG, SVG and CSV. Figs. 3, 6,
/// 7 and 9 have one panel per radius (Fig. 7 two: n(v_x), n(v_y)), as the
/// paper shows them for one disc at a time; Figs. 4, 5 and 8 compare the
/// radii on one plot.
pub(super) fn write_figures(out: &Path, runs: &[Run], a: &Analysis) -> std::io::Result<()> {
    fig3_largest_fragments(out, a)?;
    fig4_average_fragment_mass(out, a)?;
    fig5_order_parameter(out, a)?;
    fig6_mass_distribution(out, runs, a)?;
    fig7_velocity_distributions(out, runs, a)?;
    fig8_cracking_efficiency(out, a)?;
    fig9_energy_distribution(out, runs, a)?;
    fig13_runs_per_energy(out, a)?;
    write_crack_figure(out, a)?;
    match &a.finite_size {
        Some(fs) => write_finite_size_figures(out, runs, a, fs),
        None => Ok(()),
    }
}

/// The runs of one sweep point: its E_0 (erg) and its runs.
type EnergyGroup<'a> = (f64, Vec<&'a Run>);

/// The runs of one radius, grouped by energy ascending.
fn energy_groups(runs: &[Run], radius: f64) -> Vec<EnergyGroup<'_>> {
    let rs: Vec<&Run> = runs.iter().filter(|r| r.row.radius == radius).collect();
    by_energy(&rs)
}

/// `what` of the panel of radius `r`.
fn panel_title(what: &str, r: f64) -> String {
    format!("{what}, R = {r} cm")
}

/// Mean ± s.e. of one observable of each energy point, as a series.
fn point_series(
    label: String,
    color: RGBColor,
    res: &RadiusResult,
    f: &dyn Fn(&EnergyPoint) -> (f64, f64, f64),
) -> Series {
    let (points, y_err) = res
        .points
        .iter()
        .map(|p| {
            let (x, y, e) = f(p);
            ((x, y), (e, e))
        })
        .unzip();
    Series {
        label,
        color,
        style: Style::LinePoints,
        points,
        y_err,
    }
}

/// Fig. 3: m_max/m_tot and m_2/m_tot against E_0, E_c by both estimators.
fn fig3_largest_fragments(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut panels, mut rows) = (vec![], vec![]);
    for res in &a.radii {
        let r = res.radius;
        let mut s = vec![
            point_series("m_max/m_tot".into(), palette(0), res, &|p| {
                (p.energy, p.m_max_frac.mean, p.m_max_frac.stderr)
            }),
            point_series("m_2/m_tot".into(), palette(1), res, &|p| {
                (p.energy, p.m_second_frac.mean, p.m_second_frac.stderr)
            }),
        ];
        // E_c by each estimator, as vertical lines across the fractions.
        for (how, name, color) in [
            (EcEstimator::Parabola, "3-point parabola", FIT_COLOR),
            (EcEstimator::TopCentre, "centre of the top", palette(2)),
            (EcEstimator::Fit, "fit of the top", palette(3)),
        ] {
            if let Some(ec) = res.ec_m2.by(how) {
                s.push(Series {
                    label: format!("E_c = {:.3e} erg, {name}", ec.value),
                    color,
                    style: Style::Line,
                    points: vec![(ec.value, 0.0), (ec.value, 1.0)],
                    y_err: vec![],
                });
            }
        }
        rows.extend(res.points.iter().map(|p| {
            vec![
                r,
                p.energy,
                p.m_max_frac.mean,
                p.m_max_frac.stderr,
                p.m_second_frac.mean,
                p.m_second_frac.stderr,
            ]
        }));
        panels.push(chart(
            &panel_title("m_max and m_2 (mean ± s.e. over seeds)", r),
            "input energy E_0 (erg)",
            "fragment mass / total mass (1)",
            false,
            false,
            s,
        ));
    }
    write_chart(
        out,
        "fig3_largest_fragments",
        &panels,
        PANEL_COLUMNS,
        &[
            "radius",
            "energy",
            "m_max_frac",
            "m_max_frac_se",
            "m_second_frac",
            "m_second_frac_se",
        ],
        &rows,
    )
}

/// Fig. 4: (M2/M1)/m_tot against the specific energy, a curve per radius.
fn fig4_average_fragment_mass(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut series, mut rows) = (vec![], vec![]);
    for (k, res) in a.radii.iter().enumerate() {
        let r = res.radius;
        series.push(point_series(format!("R = {r} cm"), palette(k), res, &|p| {
            (
                p.energy / p.total_mass,
                p.m2_over_m1.mean / p.total_mass,
                p.m2_over_m1.stderr / p.total_mass,
            )
        }));
        rows.extend(res.points.iter().map(|p| {
            vec![
                r,
                p.energy / p.total_mass,
                p.m2_over_m1.mean / p.total_mass,
                p.m2_over_m1.stderr / p.total_mass,
            ]
        }));
    }
    write_chart(
        out,
        "fig4_average_fragment_mass",
        &[chart(
            "Average fragment mass M2/M1 (mean ± s.e. over seeds)",
            "specific energy E_0/m_tot (erg/g)",
            "(M2/M1) / m_tot (1)",
            false,
            false,
            series,
        )],
        1,
        &["radius", "specific_energy", "mbar_frac", "mbar_frac_se"],
        &rows,
    )
}

/// Fig. 5: m_max/m_tot against E_0 − E_c over the energies of the β fit,
/// with the fit.
fn fig5_order_parameter(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut series, mut rows) = (vec![], vec![]);
    for (k, res) in a.radii.iter().enumerate() {
        let r = res.radius;
        let Some(line) = &res.beta_line else {
            continue;
        };
        // The fitted energies and the fit itself, the same line as β.
        let c = line.ec;
        let fitted: Vec<&EnergyPoint> = res
            .points
            .iter()
            .filter(|p| line.energies.contains(&p.energy))
            .collect();
        series.push(Series {
            label: format!("R = {r} cm"),
            color: palette(k),
            style: Style::Points,
            y_err: symmetric(fitted.iter().map(|p| p.m_max_frac.stderr)),
            points: fitted
                .iter()
                .map(|p| (p.energy - c, p.m_max_frac.mean))
                .collect(),
        });
        series.push(Series {
            label: format!("fit β = {:.2}, E_c = {:.3e} erg", line.beta, c),
            color: palette(k),
            style: Style::Line,
            y_err: vec![],
            points: line.energies.iter().map(|&e| (e - c, line.at(e))).collect(),
        });
        rows.extend(fitted.iter().map(|p| {
            vec![
                r,
                c,
                p.energy - c,
                p.m_max_frac.mean,
                p.m_max_frac.stderr,
                line.at(p.energy),
            ]
        }));
    }
    write_chart(
        out,
        "fig5_order_parameter",
        &[chart(
            "m_max/m_tot above E_c",
            "E_0 − E_c (erg)",
            "m_max / m_tot (1)",
            true,
            true,
            series,
        )],
        1,
        &[
            "radius",
            "ec",
            "e_minus_ec",
            "m_max_frac",
            "m_max_frac_se",
            "m_max_frac_fit",
        ],
        &rows,
    )
}

/// The log-binned density of `values` (one energy `e` of radius `r`) as
/// series, one per run of filled bins (no line across empty ones), and its
/// rows (radius, energy, x, density).
fn density_series(
    values: &[f64],
    (r, e): (f64, f64),
    label: &str,
    color: RGBColor,
    series: &mut Vec<Series>,
    rows: &mut Vec<Vec<f64>>,
) {
    let (bins, _) = log_binned_density(values, DENSITY_BINS_PER_DECADE);
    rows.extend(bins.iter().map(|(x, f)| vec![r, e, *x, *f]));
    let step = 10f64.powf(1.0 / DENSITY_BINS_PER_DECADE as f64);
    for (m, part) in split_at_gaps(&bins, 1.01 * step).into_iter().enumerate() {
        series.push(Series {
            label: if m == 0 { label.into() } else { String::new() },
            color,
            style: Style::LinePoints,
            y_err: vec![],
            points: part,
        });
    }
}

/// The energies a per-radius distribution shows (up to 4, E_c's among
/// them), each with its legend label and colour.
fn shown_energies<'g, 'r>(
    groups: &'g [EnergyGroup<'r>],
    res: &RadiusResult,
) -> Vec<(&'g EnergyGroup<'r>, String, RGBColor)> {
    some_energies(groups, res.ec.map(|e| e.value), 4)
        .into_iter()
        .enumerate()
        .map(|(n, g)| {
            let e = groups[g].0;
            (&groups[g], format!("E_0 = {e:.2e} erg"), energy_color(n))
        })
        .collect()
}

/// The log-binned densities of `pick` over the fragments at the energies a
/// panel shows, as its series; their numbers go to `rows`.
fn distribution_series(
    groups: &[EnergyGroup<'_>],
    res: &RadiusResult,
    pick: fn(&Frag) -> f64,
    rows: &mut Vec<Vec<f64>>,
) -> Vec<Series> {
    let mut series = vec![];
    for ((e, grs), label, color) in shown_energies(groups, res) {
        let values: Vec<f64> = grs.iter().flat_map(|r| r.frags.iter().map(pick)).collect();
        density_series(&values, (res.radius, *e), &label, color, &mut series, rows);
    }
    series
}

/// Fig. 6: the fragment mass density F(m) at a few energies per radius,
/// with the least-squares line of τ at E_c.
fn fig6_mass_distribution(out: &Path, runs: &[Run], a: &Analysis) -> std::io::Result<()> {
    let (mut panels, mut rows) = (vec![], vec![]);
    for res in &a.radii {
        let r = res.radius;
        let groups = energy_groups(runs, r);
        let mut series = distribution_series(&groups, res, |f| f.mass, &mut rows);
        if let (Some(t), Some(e)) = (res.tau_lsq, res.tau_energy) {
            // The least-squares line at E_c over its fit range.
            let masses: Vec<f64> = groups
                .iter()
                .find(|g| g.0 == e)
                .map(|g| {
                    g.1.iter()
                        .flat_map(|r| r.frags.iter().map(|f| f.mass))
                        .collect()
                })
                .unwrap_or_default();
            let (bins, _) = log_binned_density(&masses, DENSITY_BINS_PER_DECADE);
            let (lo, hi) = res.tau_lsq_range;
            let fit_pts: Vec<(f64, f64)> = bins
                .iter()
                .filter(|(m, _)| *m >= lo && *m <= hi)
                .copied()
                .collect();
            if fit_pts.len() >= 2 {
                let x: Vec<f64> = fit_pts.iter().map(|p| p.0.ln()).collect();
                let y: Vec<f64> = fit_pts.iter().map(|p| p.1.ln()).collect();
                let (a0, _, _) = linear_fit(&x, &y);
                series.push(Series::line(
                    format!("fit τ = {t:.2} at E_c"),
                    FIT_COLOR,
                    fit_pts
                        .iter()
                        .map(|p| (p.0, (a0 - t * p.0.ln()).exp()))
                        .collect(),
                ));
            }
        }
        panels.push(chart(
            &panel_title("Fragment mass distribution", r),
            "fragment mass m (g)",
            "F(m) (1/g)",
            true,
            true,
            series,
        ));
    }
    write_chart(
        out,
        "fig6_mass_distribution",
        &panels,
        PANEL_COLUMNS,
        &["radius", "energy", "mass", "density"],
        &rows,
    )
}

/// Fig. 7: the probability densities n(v_x), n(v_y) of the fragments'
/// velocities at a few energies, two panels per radius.
fn fig7_velocity_distributions(out: &Path, runs: &[Run], a: &Analysis) -> std::io::Result<()> {
    let (mut panels, mut rows) = (vec![], vec![]);
    for res in &a.radii {
        let r = res.radius;
        let groups = energy_groups(runs, r);
        let (mut sx, mut sy) = (vec![], vec![]);
        for ((e, grs), label, color) in shown_energies(&groups, res) {
            let pick = |v: fn(&Frag) -> f64| -> Vec<f64> {
                grs.iter().flat_map(|r| r.frags.iter().map(v)).collect()
            };
            let (hx, hy) = velocity_densities(&pick(|f| f.vx), &pick(|f| f.vy), VELOCITY_BINS);
            rows.extend((0..hx.len()).map(|b| vec![r, *e, hx[b].0, hx[b].1, hy[b].1]));
            for (s, points, label) in [(&mut sx, hx, label.clone()), (&mut sy, hy, label)] {
                s.push(Series {
                    label,
                    color,
                    style: Style::LinePoints,
                    y_err: vec![],
                    points,
                });
            }
        }
        for (v, series) in [("v_x", sx), ("v_y", sy)] {
            panels.push(chart(
                &panel_title(&format!("Fragment velocities n({v})"), r),
                &format!("{v} (cm/s)"),
                &format!("probability density n({v}) (s/cm)"),
                false,
                false,
                series,
            ));
        }
    }
    write_chart(
        out,
        "fig7_velocity_distributions",
        &panels,
        2, // n(v_x), n(v_y): a row per radius
        &["radius", "energy", "velocity", "n_vx", "n_vy"],
        &rows,
    )
}

/// Fig. 13 (not the paper's): the finished runs at each energy against the
/// specific energy, a curve per radius, and each radius's E_c (the
/// estimator analyze uses) as a marker on its curve: where a sweep, a
/// locating one above all, spent its runs.
fn fig13_runs_per_energy(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut series, mut rows) = (vec![], vec![]);
    for (k, res) in a.radii.iter().enumerate() {
        let r = res.radius;
        let points: Vec<(f64, f64)> = res
            .points
            .iter()
            .map(|p| (p.energy / p.total_mass, p.n_runs as f64))
            .collect();
        if let Some(ec) = res.ec {
            let most = points.iter().map(|p| p.1).fold(0.0, f64::max);
            series.push(Series {
                label: format!(
                    "R = {r} cm: E_c/m_tot = {:.3e} erg/g",
                    ec.value / res.total_mass
                ),
                color: palette(k),
                style: Style::Points,
                points: vec![(ec.value / res.total_mass, most)],
                y_err: vec![],
            });
        }
        rows.extend(points.iter().map(|&(e, n)| vec![r, e, n]));
        series.push(Series {
            label: format!("R = {r} cm"),
            color: palette(k),
            style: Style::LinePoints,
            points,
            y_err: vec![],
        });
    }
    write_chart(
        out,
        "fig13_runs_per_energy",
        &[chart(
            "Runs per energy (markers: E_c, at the curve's most runs)",
            "specific energy E_0/m_tot (erg/g)",
            "finished runs",
            true,
            false,
            series,
        )],
        1,
        &["radius", "specific_energy", "runs"],
        &rows,
    )
}

/// Fig. 8: E_d/E_0 against the specific energy, a curve per radius.
fn fig8_cracking_efficiency(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut series, mut rows) = (vec![], vec![]);
    for (k, res) in a.radii.iter().enumerate() {
        let r = res.radius;
        series.push(point_series(format!("R = {r} cm"), palette(k), res, &|p| {
            (
                p.energy / p.total_mass,
                p.cracking_efficiency.mean,
                p.cracking_efficiency.stderr,
            )
        }));
        rows.extend(res.points.iter().map(|p| {
            vec![
                r,
                p.energy / p.total_mass,
                p.cracking_efficiency.mean,
                p.cracking_efficiency.stderr,
            ]
        }));
    }
    write_chart(
        out,
        "fig8_cracking_efficiency",
        &[chart(
            "Energy spent on cracking (mean ± s.e. over seeds)",
            "specific energy E_0/m_tot (erg/g)",
            "E_d / E_0 (1)",
            false,
            false,
            series,
        )],
        1,
        &["radius", "specific_energy", "ed_frac", "ed_frac_se"],
        &rows,
    )
}

/// Fig. 9: the fragment kinetic energy density F(E) at a few energies per
/// radius.
fn fig9_energy_distribution(out: &Path, runs: &[Run], a: &Analysis) -> std::io::Result<()> {
    let (mut panels, mut rows) = (vec![], vec![]);
    for res in &a.radii {
        let r = res.radius;
        let groups = energy_groups(runs, r);
        let series = distribution_series(&groups, res, |f| f.energy, &mut rows);
        panels.push(chart(
            &panel_title("Fragment kinetic energy distribution", r),
            "fragment energy E (erg)",
            "F(E) (1/erg)",
            true,
            true,
            series,
        ));
    }
    write_chart(
        out,
        "fig9_energy_distribution",
        &panels,
        PANEL_COLUMNS,
        &["radius", "energy", "fragment_energy", "density"],
        &rows,
    )
}

/// The line c L^s over the sizes `rs` (L = R/a).
fn power_law_points(law: &scaling::PowerLaw, rs: &[f64]) -> Curve {
    rs.iter()
        .map(|&r| (r, law.prefactor * r.powf(law.exponent.value)))
        .collect()
}

/// Fig. 10 (peak heights, widths and positions against R, log–log, with
/// the power-law fits) and Fig. 11 (the raw curves and the collapsed ones).
fn write_finite_size_figures(
    out: &Path,
    runs: &[Run],
    a: &Analysis,
    fs: &scaling::FiniteSize,
) -> std::io::Result<()> {
    write_fig10(out, fs)?;
    write_fig11(out, runs, a, fs)
}

/// The two observables of the finite-size figures, with their names and
/// units.
fn finite_size_observables(
    fs: &scaling::FiniteSize,
) -> [(&scaling::ObservableScaling, &'static str, &'static str); 2] {
    [
        (&fs.sizes.m2_frac, "m_2/m_tot", "(1)"),
        (&fs.sizes.m2_over_m1, "M2/M1", "(cell masses ρha²)"),
    ]
}

/// Fig. 10: each peak's height, full width at half maximum and position
/// against L, with their power laws and the shift law (or, with fewer
/// radii than it needs, the collapse's e_c^∞); bars are the 95% intervals,
/// asymmetric as they are.
fn write_fig10(out: &Path, fs: &scaling::FiniteSize) -> std::io::Result<()> {
    let (head, rows) = fig10_table(fs);
    let head: Vec<&str> = head.iter().map(String::as_str).collect();
    write_chart(out, "fig10_finite_size", &fig10_panels(fs), 2, &head, &rows)
}

/// Fig. 10's panels: the two peak heights, the widths, the positions.
fn fig10_panels(fs: &scaling::FiniteSize) -> Vec<LineChart> {
    let obs = finite_size_observables(fs);
    let law_label = |what: &str, l: &scaling::PowerLaw| {
        format!("{what} ∝ L^s, s = {}", fmt_plain(Some(l.exponent)))
    };
    let peaks = |o: &scaling::ObservableScaling,
                 color: RGBColor,
                 label: &str,
                 f: fn(&scaling::RadiusPeak) -> Option<Interval>| {
        let pts: Vec<(Interval, f64)> = o
            .per_radius
            .iter()
            .filter_map(|p| f(p).map(|i| (i, p.size)))
            .collect();
        Series {
            label: label.into(),
            color,
            style: Style::Points,
            points: pts.iter().map(|(i, r)| (*r, i.value)).collect(),
            y_err: pts
                .iter()
                .map(|(i, _)| Series::interval_bar(i.value, i.lo, i.hi))
                .collect(),
        }
    };
    let rs: Vec<f64> = fs.sizes.sizes.clone();
    let mut panels = vec![];
    for (k, (o, name, unit)) in obs.iter().enumerate() {
        let mut s = vec![peaks(o, palette(k), &format!("{name} at the peak"), |p| {
            Some(p.height)
        })];
        if let Some(l) = &o.height_law {
            s.push(Series::line(
                law_label("height", l),
                FIT_COLOR,
                power_law_points(l, &rs),
            ));
        }
        panels.push(chart(
            &format!("Peak height of {name} (bars: 95% bootstrap interval)"),
            "linear size L = R/a (cells)",
            &format!("peak of {name} {unit}"),
            true,
            true,
            s,
        ));
    }
    let mut widths = vec![];
    let mut positions = vec![];
    for (k, (o, name, _)) in obs.iter().enumerate() {
        widths.push(peaks(o, palette(k), &format!("FWHM of {name}"), |p| p.fwhm));
        if let Some(l) = &o.width_law {
            widths.push(Series::line(
                law_label(&format!("{name}: width"), l),
                palette(k),
                power_law_points(l, &rs),
            ));
        }
        positions.push(peaks(o, palette(k), &format!("peak of {name}"), |p| {
            Some(p.position)
        }));
        // The shift law e_c(L) = e_c^∞ + A L^(−1/ν) where it was fitted
        // (four radii or more), else the collapse's e_c^∞.
        if let Some(l) = &o.shift_law {
            let (lo, hi) = (rs[0], rs[rs.len() - 1]);
            let at = |size: f64| l.e_c_inf.value + l.amplitude * size.powf(-1.0 / l.nu.value);
            positions.push(Series::line(
                format!(
                    "{name}: shift law, ν = {:.2}{}, e_c^∞ = {:.3e} erg/g",
                    l.nu.value,
                    if l.at_search_edge {
                        " (its search's end)"
                    } else {
                        ""
                    },
                    l.e_c_inf.value
                ),
                palette(k),
                (0..=40)
                    .map(|i| lo * (hi / lo).powf(f64::from(i) / 40.0))
                    .map(|size| (size, at(size)))
                    .collect(),
            ));
        } else if let Some(c) = &o.collapse {
            positions.push(Series::line(
                format!("{name}: e_c^∞ of the collapse"),
                palette(k),
                vec![
                    (rs[0], c.e_c_inf.value),
                    (rs[rs.len() - 1], c.e_c_inf.value),
                ],
            ));
        }
    }
    panels.push(chart(
        "Full width at half maximum",
        "linear size L = R/a (cells)",
        "FWHM in E_0/m_tot (erg/g)",
        true,
        true,
        widths,
    ));
    panels.push(chart(
        "Peak position e_c(L)",
        "linear size L = R/a (cells)",
        "e_c = E_0/m_tot at the peak (erg/g)",
        true,
        false,
        positions,
    ));
    panels
}

/// Fig. 10's numbers: a row per radius, each observable's peak position,
/// height and width with their intervals.
fn fig10_table(fs: &scaling::FiniteSize) -> (Vec<String>, Vec<Vec<f64>>) {
    let row = |p: &scaling::RadiusPeak| {
        let i = |v: Option<Interval>| {
            [
                v.map_or(f64::NAN, |v| v.value),
                v.and_then(|v| v.lo).unwrap_or(f64::NAN),
                v.and_then(|v| v.hi).unwrap_or(f64::NAN),
            ]
        };
        [i(Some(p.position)), i(Some(p.height)), i(p.fwhm)].concat()
    };
    let rows10: Vec<Vec<f64>> = fs
        .sizes
        .m2_frac
        .per_radius
        .iter()
        .zip(&fs.sizes.m2_over_m1.per_radius)
        .map(|(m, b)| [vec![m.radius, m.size], row(m), row(b)].concat())
        .collect();
    let mut head10 = vec!["radius".to_string(), "size".to_string()];
    for o in ["m2_frac", "mbar_cells"] {
        for q in ["position", "height", "fwhm"] {
            for e in ["", "_lo", "_hi"] {
                head10.push(format!("{o}_{q}{e}"));
            }
        }
    }
    (head10, rows10)
}

/// Fig. 11: the raw curves against specific energy and the collapsed ones,
/// a row per observable.
fn write_fig11(
    out: &Path,
    runs: &[Run],
    a: &Analysis,
    fs: &scaling::FiniteSize,
) -> std::io::Result<()> {
    let obs = finite_size_observables(fs);
    let mut panels = vec![];
    let mut rows11: Vec<Vec<f64>> = vec![];
    // The curves of the radii the scaling used.
    let used: Vec<RadiusResult> = a
        .radii
        .iter()
        .filter(|r| fs.sizes.radii.contains(&r.radius))
        .cloned()
        .collect();
    let fs_curves = [
        size_curves(runs, &used, Run::m2_frac, RadiusResult::one),
        size_curves(runs, &used, Run::mbar, RadiusResult::in_cells),
    ];
    let collapsed: Vec<Option<scaling::Collapsed>> = obs
        .iter()
        .zip(&fs_curves)
        .map(|((o, _, _), cs)| o.collapse.map(|c| scaling::collapsed(cs, &c)))
        .collect();
    for (k, (o, name, unit)) in obs.iter().enumerate() {
        panels.extend(fig11_row(o, name, unit, &fs_curves[k], &collapsed[k]));
    }
    // The CSV: a row per (radius, energy), both observables (the same runs).
    for (j, c) in fs_curves[0].iter().enumerate() {
        let means: Vec<(Vec<f64>, Vec<f64>)> = fs_curves.iter().map(|cs| cs[j].means()).collect();
        for (i, e) in c.e.iter().enumerate() {
            let mut row = vec![c.radius, *e];
            for (k, (m, se)) in means.iter().enumerate() {
                let (x, y) = collapsed[k]
                    .as_ref()
                    .and_then(|cc| cc[j][i])
                    .unwrap_or((f64::NAN, f64::NAN));
                row.extend([m[i], se[i], x, y]);
            }
            rows11.push(row);
        }
    }
    write_chart(
        out,
        "fig11_collapse",
        &panels,
        2,
        &[
            "radius",
            "specific_energy",
            "m2_frac",
            "m2_frac_se",
            "m2_frac_collapsed_x",
            "m2_frac_collapsed_y",
            "mbar_cells",
            "mbar_cells_se",
            "mbar_cells_collapsed_x",
            "mbar_cells_collapsed_y",
        ],
        &rows11,
    )
}

/// A row of Fig. 11 for one observable: its raw curves against specific
/// energy, and the same collapsed (or a panel saying no collapse was found).
fn fig11_row(
    o: &scaling::ObservableScaling,
    name: &str,
    unit: &str,
    cs: &[scaling::SizeCurve],
    collapsed: &Option<scaling::Collapsed>,
) -> [LineChart; 2] {
    let raw: Vec<Series> = cs
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let (m, se) = c.means();
            Series {
                label: format!("R = {} cm", c.radius),
                color: energy_color(j),
                style: Style::LinePoints,
                points: c.e.iter().copied().zip(m).collect(),
                y_err: symmetric(se),
            }
        })
        .collect();
    let title = match &o.collapse {
        Some(c) => format!(
            "Collapse: a = {:.2}, b = {:.2}, e_c^∞ = {:.3e} erg/g, spread {:.2}",
            c.a.value, c.b.value, c.e_c_inf.value, c.spread
        ),
        None => "No collapse found".into(),
    };
    let series = collapsed
        .iter()
        .flatten()
        .zip(cs)
        .enumerate()
        .map(|(j, (pts, c))| Series {
            label: format!("R = {} cm", c.radius),
            color: energy_color(j),
            style: Style::LinePoints,
            points: pts.iter().flatten().copied().collect(),
            y_err: vec![],
        })
        .collect();
    [
        chart(
            &format!("{name} against specific energy (mean ± s.e.)"),
            "e = E_0/m_tot (erg/g)",
            &format!("{name} {unit}"),
            true,
            false,
            raw,
        ),
        chart(
            &title,
            "(e − e_c^∞) L^b",
            &format!("{name} · L^a"),
            false,
            false,
            series,
        ),
    ]
}

/// A class's value at an energy (mean, s.e.), if it has one: the `usize`
/// is the class, 0 radial, 1 transverse, 2 oblique.
type ClassValue<'a> = &'a dyn Fn(&CrackPoint, usize) -> Option<(f64, f64)>;

/// The crack classes of Fig. 12, in the order of [`crack_length`] and
/// [`crack_time`].
const CRACK_CLASSES: [(&str, RGBColor); 3] = [
    ("radial", RGBColor(200, 30, 30)),
    ("transverse", RGBColor(30, 60, 200)),
    ("oblique", RGBColor(20, 150, 60)),
];

/// The total length of class `k`'s paths per run (cm).
fn crack_length(c: &CrackPoint, k: usize) -> Estimate {
    [c.radial_length, c.transverse_length, c.oblique_length][k]
}

/// The median formation time of class `k`'s paths (s) and how many runs have one.
fn crack_time(c: &CrackPoint, k: usize) -> (Estimate, usize) {
    [c.radial_time, c.transverse_time, c.oblique_time][k]
}

/// Fig. 12's two panels of one radius: the classes' lengths and their
/// formation times against E_0.
fn crack_panels(radius: f64, pts: &[(f64, &CrackPoint)]) -> [LineChart; 2] {
    let series = |f: ClassValue, scale: f64| {
        CRACK_CLASSES
            .iter()
            .enumerate()
            .map(|(k, (name, color))| {
                let (points, se): (Vec<(f64, f64)>, Vec<f64>) = pts
                    .iter()
                    .filter_map(|(e, c)| f(c, k).map(|(m, se)| ((*e, m * scale), se * scale)))
                    .unzip();
                Series {
                    label: (*name).into(),
                    color: *color,
                    style: Style::LinePoints,
                    points,
                    y_err: symmetric(se),
                }
            })
            .collect::<Vec<_>>()
    };
    let title = |t: &str| format!("{t}, R = {radius} cm (mean ± s.e. over seeds)");
    [
        chart(
            &title("Crack paths: length per run"),
            "input energy E_0 (erg)",
            "total length of the class's paths (cm)",
            false,
            false,
            series(
                &|c, k| Some((crack_length(c, k).mean, crack_length(c, k).stderr)),
                1.0,
            ),
        ),
        chart(
            &title("Crack paths: formation time"),
            "input energy E_0 (erg)",
            "median break time of the class's paths (ms)",
            false,
            false,
            series(
                &|c, k| {
                    let (t, n) = crack_time(c, k);
                    (n > 0).then_some((t.mean, t.stderr))
                },
                1e3,
            ),
        ),
    ]
}

/// Fig. 12's CSV row of one radius and energy.
fn crack_row(radius: f64, e: f64, c: &CrackPoint) -> Vec<f64> {
    let ratio = c.radial_to_transverse;
    let mut row = vec![radius, e, c.n_runs as f64];
    for k in 0..3 {
        row.extend([crack_length(c, k).mean, crack_length(c, k).stderr]);
    }
    row.extend([
        ratio.map_or(f64::NAN, |r| r.value),
        ratio.and_then(|r| r.lo).unwrap_or(f64::NAN),
        ratio.and_then(|r| r.hi).unwrap_or(f64::NAN),
    ]);
    for k in 0..3 {
        let (t, n) = crack_time(c, k);
        row.extend([t.mean, t.stderr, n as f64]);
    }
    row
}

/// Fig. 12 (issue 21), for the radii whose runs record crack paths: per
/// radius, the total length of the radial, transverse and oblique paths of
/// a run against E_0, and their median formation time against E_0 (mean ±
/// s.e. over seeds). Not written when no run records crack paths.
fn write_crack_figure(out: &Path, a: &Analysis) -> std::io::Result<()> {
    let (mut panels, mut rows) = (Vec::new(), Vec::new());
    for res in &a.radii {
        let pts: Vec<(f64, &CrackPoint)> = res
            .points
            .iter()
            .filter_map(|p| p.crack_paths.as_ref().map(|c| (p.energy, c)))
            .collect();
        if pts.is_empty() {
            continue;
        }
        panels.extend(crack_panels(res.radius, &pts));
        rows.extend(pts.iter().map(|(e, c)| crack_row(res.radius, *e, c)));
    }
    if panels.is_empty() {
        return Ok(());
    }
    write_chart(
        out,
        "fig12_crack_classes",
        &panels,
        2,
        &[
            "radius",
            "energy",
            "n_runs",
            "radial_length",
            "radial_length_se",
            "transverse_length",
            "transverse_length_se",
            "oblique_length",
            "oblique_length_se",
            "radial_to_transverse",
            "radial_to_transverse_lo",
            "radial_to_transverse_hi",
            "radial_time",
            "radial_time_se",
            "radial_time_n",
            "transverse_time",
            "transverse_time_se",
            "transverse_time_n",
            "oblique_time",
            "oblique_time_se",
            "oblique_time_n",
        ],
        &rows,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_split_at_empty_bins() {
        let pts = [(1.0, 5.0), (2.0, 4.0), (4.0, 3.0), (32.0, 1.0), (64.0, 0.5)];
        let parts = split_at_gaps(&pts, 2.01);
        assert_eq!(parts, vec![pts[..3].to_vec(), pts[3..].to_vec()]);
        assert!(split_at_gaps(&[], 2.0).is_empty());
    }

    #[test]
    fn velocity_densities_integrate_to_the_fraction_inside() {
        // 1000 fragments, v_x uniform on (−100, 100) cm/s, v_y = 0, and ten
        // fast ones at v_x = 5000: the range is the 99th percentile (≈ 100),
        // not 5000, and ∫ n(v_x) dv = 1000/1010.
        let mut vx: Vec<f64> = (0..1000).map(|k| -100.0 + 0.2 * (k as f64 + 0.5)).collect();
        vx.extend([5000.0; 10]);
        let vy = vec![0.0; vx.len()];
        let (nx, ny) = velocity_densities(&vx, &vy, 20);
        let w = nx[1].0 - nx[0].0;
        assert!(
            (nx[19].0 + 0.5 * w - 100.0).abs() < 1.0,
            "range {}",
            nx[19].0
        );
        let integral = |n: &[(f64, f64)]| n.iter().map(|b| b.1 * w).sum::<f64>();
        assert!(
            (integral(&nx) - 1000.0 / 1010.0).abs() < 2e-3,
            "{}",
            integral(&nx)
        );
        // All v_y = 0: one bin holds everything, and the integral is 1.
        assert!((integral(&ny) - 1.0).abs() < 1e-12);
        // Uniform: every bin near (1000/1010)/200 s/cm, the density inside.
        for b in &nx {
            assert!((b.1 * 1010.0 * 200.0 / 1000.0 - 1.0).abs() < 0.05, "{b:?}");
        }
        assert_eq!(velocity_densities(&[], &[], 5), (vec![], vec![]));
    }
}
