//! `analysis/report.md`: the figures and the table quantity | paper | measured.

use super::*;
use std::fmt::Write as _;

/// "value [lo, hi]", or "value" without an interval, or "—", each number
/// written by `num`.
fn fmt_interval_with(i: Option<Interval>, num: impl Fn(f64) -> String) -> String {
    match i {
        None => "—".into(),
        Some(Interval {
            value,
            lo: Some(lo),
            hi: Some(hi),
        }) => format!("{} [{}, {}]", num(value), num(lo), num(hi)),
        Some(i) => num(i.value),
    }
}

/// [`fmt_interval_with`] in scientific notation with `digits` decimals.
fn fmt_interval(i: Option<Interval>, digits: usize) -> String {
    fmt_interval_with(i, |x| format!("{x:.digits$e}"))
}

/// [`fmt_interval_with`] with two decimals.
pub(super) fn fmt_plain(i: Option<Interval>) -> String {
    fmt_interval_with(i, |x| format!("{x:.2}"))
}

/// The paper's numbers for a radius (MODEL §3.1), as printed in the report.
struct Paper {
    radius: f64,
    ec: &'static str,
    ec_specific: &'static str,
    beta: &'static str,
    tau: &'static str,
}

const PAPER: [Paper; 2] = [
    Paper {
        radius: 20.0,
        ec: "1.6e8",
        ec_specific: "2.55e4",
        beta: "0.49",
        tau: "1.93",
    },
    Paper {
        radius: 30.0,
        ec: "3.3e8",
        ec_specific: "2.33e4",
        beta: "0.45",
        tau: "1.92",
    },
];

/// `analysis/report.md`: the figures and the table quantity | paper | measured.
pub fn report(a: &Analysis) -> String {
    let mut s = String::from("# brittle: analysis of a sweep\n\n");
    if let Some(k) = a.observed_at {
        let _ = writeln!(
            s,
            "> **Read at t = {k:e} s/cm × R**, from each run's observation then \
             (`observe_per_radius`, `brittle analyze --observed-at`): fragments, m_max, m_2, \
             M1, M2, broken beams and E_d are those of that time. The fragments' velocities \
             then are not kept (the v_x > 0 fraction is NaN), nor are the crack paths (no \
             crack section, no figures); the energy-ledger error, the runs the cap stopped and \
             the projectile are the runs' ends'.\n"
        );
    }
    if let Some(radii) = &a.only_radii {
        let listed: Vec<String> = radii.iter().map(|r| format!("{r}")).collect();
        let _ = writeln!(
            s,
            "> **Only the runs at R = {} cm** (`brittle analyze --radii`); the folder has \
             runs at other radii too, which this analysis and its finite-size scaling leave out.\n",
            listed.join(", ")
        );
    }
    let listed = if a.located {
        "its located rounds have so far"
    } else {
        "the plan lists"
    };
    let failed = match a.n_failed {
        0 => String::new(),
        f => format!(
            " and {f} failed (a numerical blow-up each, recorded in `runs/*.failed.json`, \
             left out)"
        ),
    };
    let planned = match a.n_planned {
        Some(n) if a.unfinished() => format!(
            "{failed} of the {n} {listed}: **the sweep is unfinished**, and these are interim \
             figures (see the runs column per energy)"
        ),
        Some(n) => format!("{failed} of the {n} {listed}"),
        None => String::new(),
    };
    let made_by = match a.arithmetic.as_slice() {
        [] => String::new(),
        [one] => format!(", made by one arithmetic (fingerprint `{one}`)"),
        many => format!(
            ", made by builds of {} different arithmetics (fingerprints {}: runs not comparable bit for bit)",
            many.len(),
            many.iter()
                .map(|f| format!("`{f}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let drawn = match a.resampling {
        super::Resampling::Seeds => {
            "seeds, each drawn seed bringing its runs at every energy (`--bootstrap seeds`)"
        }
        super::Resampling::Runs => {
            "runs, each energy's drawn apart from the others' (`--bootstrap runs`)"
        }
    };
    let _ = writeln!(
        s,
        "{} finished runs{planned}{made_by}; analysed by brittle {}. Intervals are 95% bootstrap intervals over {drawn} (or over fragments, for τ).\n",
        a.n_runs, a.version
    );
    let _ = writeln!(
        s,
        "E_c is located three ways: the vertex of the parabola through the grid maximum and its two \
         neighbours; the centre of the top (the centroid of the curve above {} of its maximum), \
         which a flat top cannot throw from end to end; and the vertex of the least-squares \
         parabola in ln E_0 through every point above {} of the maximum, each weighted by its \
         runs (the fit of the top, which narrows as runs are added on a fine grid). β, τ and the \
         fractions near E_c use the one marked \"used below\" (chosen by `brittle analyze --ec`).\n",
        TOP_LEVEL, FIT_LEVEL
    );
    s.push_str("| quantity | R (cm) | paper | measured |\n|---|---|---|---|\n");
    for r in &a.radii {
        s.push_str(&summary_rows(a, r));
    }
    s.push_str(&per_energy_section(a));
    if a.observed_at.is_none() {
        s.push_str(&figures_section());
        s.push_str(&crack_section(a));
    }
    if let Some(fs) = &a.finite_size {
        s.push_str(&finite_size_section(fs, drawn));
    }
    s
}

/// The summary table's rows of radius `r`: E_c by each estimator, the flat
/// top, β, τ three ways, the cracking efficiency, the ledger, the
/// projectile and the fraction moving forward, beside the paper's numbers.
fn summary_rows(a: &Analysis, r: &RadiusResult) -> String {
    // The paper's numbers are of the projectile.
    let paper = PAPER
        .iter()
        .find(|p| p.radius == r.radius && r.loading == "projectile");
    [
        ec_rows(a, r, paper),
        exponent_rows(r, paper),
        run_rows(r, paper),
    ]
    .concat()
}

/// The summary's E_c rows: each estimator on each observable, the flat top,
/// E_c/m_tot, and E_c of the control for a sweep of another control.
fn ec_rows(a: &Analysis, r: &RadiusResult, paper: Option<&Paper>) -> String {
    let mut s = String::new();
    let pick = |f: fn(&Paper) -> &'static str| paper.map_or("—", f);
    let paper_ec = pick(|p| p.ec);
    let chosen = |how: EcEstimator| {
        if how == a.ec_estimator {
            ", used below"
        } else {
            ""
        }
    };
    let edge = r
        .ec_caveat()
        .map_or(String::new(), |why| format!(" — {why}"));
    for (name, est) in [("m_2", r.ec_m2), ("M2/M1", r.ec_mbar)] {
        for (how, label) in [
            (EcEstimator::Parabola, "3-point parabola"),
            (EcEstimator::TopCentre, "centre of the top"),
            (EcEstimator::Fit, "fit of the top"),
        ] {
            let _ = writeln!(
                s,
                "| E_c (erg), peak of {name}, {label}{} | {} | {paper_ec} | {}{edge} |",
                if name == "m_2" { chosen(how) } else { "" },
                r.radius,
                fmt_interval(est.by(how), 2),
            );
        }
    }
    let _ = writeln!(
        s,
        "| grid energies where m_2 is within one s.e. of its maximum (erg) | {} | — | {} |",
        r.radius,
        match r.m2_flat_top() {
            Some((lo, hi)) =>
                format!("{lo:.3e} – {hi:.3e}: a flat top, E_c not pinned closer by m_2"),
            None => format!("{:.3e} alone", r.m2_top_span.0),
        }
    );
    let _ = writeln!(
        s,
        "| E_c/m_tot (erg/g) | {} | {} | {} |",
        r.radius,
        pick(|p| p.ec_specific),
        r.ec_specific.map_or("—".into(), |v| format!("{v:.3e}"))
    );
    if let Some(c) = &r.critical_control {
        let _ = writeln!(
            s,
            "| E_c as the {} | {} | — | {} |",
            c.name,
            r.radius,
            fmt_interval(Some(c.value), 3)
        );
    }
    s
}

/// The summary's exponent rows: β and τ by its three estimators.
fn exponent_rows(r: &RadiusResult, paper: Option<&Paper>) -> String {
    let mut s = String::new();
    let pick = |f: fn(&Paper) -> &'static str| paper.map_or("—", f);
    let (paper_beta, paper_tau) = (pick(|p| p.beta), pick(|p| p.tau));
    let _ = writeln!(
        s,
        "| β | {} | {paper_beta} | {} |",
        r.radius,
        match (r.beta, r.ec_beta) {
            (Some(b), Some(c)) => format!("{} (E_c = {c:.3e})", fmt_plain(Some(b))),
            _ => format!("— ({})", r.beta_note.unwrap_or("E_c not found")),
        }
    );
    let _ = writeln!(
        s,
        "| τ, least squares on F(m) | {} | {paper_tau} | {} |",
        r.radius,
        r.tau_lsq.map_or("—".into(), |v| format!("{v:.2}"))
    );
    let _ = writeln!(
        s,
        "| τ, maximum likelihood | {} | {paper_tau} | {} (x_min = {} g) |",
        r.radius,
        fmt_plain(r.tau_mle),
        r.tau_mle_xmin.map_or("—".into(), |v| format!("{v:.3}"))
    );
    let _ = writeln!(
        s,
        "| τ, maximum likelihood above x_min = 2ρha² (interval over seeds) | {} | {paper_tau} | {} (x_min = {:.3} g) |",
        r.radius,
        fmt_plain(r.tau_mle_fixed),
        r.tau_lsq_range.0
    );
    s
}

/// The summary's rows about the runs themselves: E_d/E_0, the ledger, the
/// projectile's mass, the fragments flying on.
fn run_rows(r: &RadiusResult, paper: Option<&Paper>) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| max E_d/E_0 (at E_0) | {} | {} | {} |",
        r.radius,
        paper.map_or("—", |_| "0.42 (at E_c)"),
        r.max_cracking_efficiency
            .map_or("—".into(), |(v, e)| format!("{v:.3} (at {e:.2e} erg)"))
    );
    let _ = writeln!(
        s,
        "| energy ledger, largest \\|error\\|/E_0 of a run | {} | — | {:.1e} |",
        r.radius, r.max_ledger_error
    );
    let _ = writeln!(
        s,
        "| runs stopped at their max_duration, not by the quiet rule | {} | — | {} of {} |",
        r.radius,
        r.stopped_at_cap,
        r.points.iter().map(|p| p.n_runs).sum::<usize>()
    );
    let (lo, mid, hi) = r.projectile_mass;
    if r.loading == "projectile" {
        let _ = writeln!(
            s,
            "| projectile mass M_p (g), smallest / median / largest of the runs | {} | — | {lo:.1} / {mid:.1} / {hi:.1} |",
            r.radius
        );
    }
    let frac = r.points.iter().min_by(|x, y| {
        (x.energy - r.ec.map_or(0.0, |e| e.value))
            .abs()
            .total_cmp(&(y.energy - r.ec.map_or(0.0, |e| e.value)).abs())
    });
    let _ = writeln!(
        s,
        "| fraction of fragments with v_x > 0 near E_c | {} | {} | {} |",
        r.radius,
        paper.map_or("—", |_| "most"),
        frac.map_or("—".into(), |p| format!(
            "{:.2}",
            p.fraction_vx_positive.mean
        ))
    );
    s
}

/// The per-energy table of every radius.
fn per_energy_section(a: &Analysis) -> String {
    let mut s = String::new();
    s.push_str("\n## Per energy\n\nτ three ways from the fragments pooled over the energy's runs: maximum likelihood with x_min chosen by the KS distance (CSN), maximum likelihood above a fixed x_min of two cells' mass 2ρha², and least squares on the log-binned density from 2ρha² to 5% of m_tot.\n\n| R (cm) | E_0 (erg) | runs | m_max/m_tot | m_2/m_tot | (M2/M1)/m_tot | fragments | E_d/E_0 | v_x > 0 | τ (MLE) | τ (MLE, x_min 2ρha²) | τ (LSQ) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in &a.radii {
        for p in &r.points {
            let e = |x: Estimate| format!("{:.3} ± {:.3}", x.mean, x.stderr);
            let tau = |t: Option<f64>| t.map_or("—".into(), |t| format!("{t:.2}"));

            let _ = writeln!(
                s,
                "| {} | {:.3e}{} | {} | {} | {} | {:.2e} | {:.1} | {} | {} | {} | {} | {} |",
                r.radius,
                p.energy,
                p.given.map_or(String::new(), |g| format!(
                    " (mean; {} = {} {})",
                    g.key, g.value, g.unit
                )),
                p.n_runs,
                e(p.m_max_frac),
                e(p.m_second_frac),
                p.m2_over_m1.mean / p.total_mass,
                p.n_fragments.mean,
                e(p.cracking_efficiency),
                e(p.fraction_vx_positive),
                tau(p.tau_mle),
                tau(p.tau_mle_fixed),
                tau(p.tau_lsq),
            );
        }
    }
    s
}
/// The figures' section: each figure's caption and picture.
fn figures_section() -> String {
    let mut s = String::new();
    s.push_str(
        "\n## Figures\n\nEach figure has its numbers beside it in a CSV of the same name.\n\n",
    );
    for (f, cap) in [
        (
            "fig3_largest_fragments",
            "Fig. 3: m_max/m_tot and m_2/m_tot against E_0, a panel per radius",
        ),
        (
            "fig4_average_fragment_mass",
            "Fig. 4: M2/M1 against E_0/m_tot",
        ),
        (
            "fig5_order_parameter",
            "Fig. 5: m_max/m_tot against E_0 − E_c, log-log, with the fit",
        ),
        (
            "fig6_mass_distribution",
            "Fig. 6: F(m) at several energies, with the fit at E_c, a panel per radius",
        ),
        (
            "fig7_velocity_distributions",
            "Fig. 7: n(v_x) and n(v_y), a row per radius",
        ),
        (
            "fig8_cracking_efficiency",
            "Fig. 8: E_d/E_0 against E_0/m_tot",
        ),
        (
            "fig9_energy_distribution",
            "Fig. 9: F(E) of fragment energies, a panel per radius",
        ),
        (
            "fig13_runs_per_energy",
            "Fig. 13 (not the paper's): finished runs per energy against E_0/m_tot, a curve per radius, E_c marked: where the sweep spent its runs",
        ),
    ] {
        let _ = writeln!(s, "### {cap}\n\n![{cap}]({f}.png)\n");
    }
    s
}

/// The report's section on crack paths (issue 21), for the energies whose
/// runs record them; a line saying so when none does.
fn crack_section(a: &Analysis) -> String {
    let mut s = String::from("\n## Crack paths\n\n");
    let with: usize = a
        .radii
        .iter()
        .flat_map(|r| &r.points)
        .filter_map(|p| p.crack_paths.as_ref().map(|c| c.n_runs))
        .sum();
    if with == 0 {
        s.push_str(
            "No run records crack paths (summary.json `crack_paths`, written by builds \
             since issue 21): no Fig. 12.\n",
        );
        return s;
    }
    s.push_str(
        "Per run, the total length of the radial, transverse and oblique crack paths \
         (cm, mean ± s.e. over seeds), the ratio of the mean radial to the mean transverse \
         length (95% bootstrap interval over seeds), and the median formation time of each \
         class's paths (ms, over the runs with paths of the class).\n\n\
         | R (cm) | E_0 (erg) | runs | radial (cm) | transverse (cm) | oblique (cm) | radial/transverse | t radial (ms) | t transverse (ms) | t oblique (ms) |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    let e = |x: Estimate, scale: f64| format!("{:.1} ± {:.1}", x.mean * scale, x.stderr * scale);
    let t = |(x, n): (Estimate, usize)| match n {
        0 => "—".to_string(),
        _ => format!("{:.2} ± {:.2}", x.mean * 1e3, x.stderr * 1e3),
    };
    for r in &a.radii {
        for p in &r.points {
            let Some(c) = &p.crack_paths else { continue };
            let _ = writeln!(
                s,
                "| {} | {:.3e} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.radius,
                p.energy,
                c.n_runs,
                e(c.radial_length, 1.0),
                e(c.transverse_length, 1.0),
                e(c.oblique_length, 1.0),
                fmt_plain(c.radial_to_transverse),
                t(c.radial_time),
                t(c.transverse_time),
                t(c.oblique_time),
            );
        }
    }
    let cap = "Fig. 12: crack path length and formation time per class against E_0";
    let _ = writeln!(s, "\n### {cap}\n\n![{cap}](fig12_crack_classes.png)");
    s
}

/// The report's section on finite-size scaling: the peaks per radius, the
/// power laws, the collapse, τ(R), Figs. 10 and 11.
/// ν from a power law w ∝ R^s of the peak's width, s = −1/ν: its value
/// and interval, or `None` where s's interval reaches 0 or above (no
/// upper bound on ν).
fn nu_of_width(s: Interval) -> Option<Interval> {
    let (lo, hi) = (s.lo?, s.hi?);
    (hi < 0.0 && s.value < 0.0).then(|| Interval {
        value: -1.0 / s.value,
        lo: Some(-1.0 / lo),
        hi: Some(-1.0 / hi),
    })
}

/// The name of a peaked observable in the report.
fn observable_label(o: &scaling::ObservableScaling) -> &'static str {
    if o.name == "m2_frac" {
        "m_2/m_tot"
    } else {
        "M2/M1"
    }
}

/// The shift of e_c with size, and each exponent against the scenarios the
/// transition could follow ([`scaling::CLASSES`]).
fn shift_and_class_section(fs: &scaling::SizeScaling) -> String {
    let mut s = String::from(
        "\nThe shift of the pseudo-critical point, e_c(L) = e_c^∞ + A L^(−1/ν), fitted \
         with e_c^∞ free (at least four radii; intervals from the same replicates):\n\n\
         | observable | ν from the shift | e_c^∞ (erg/g) | A | ν from the FWHM |\n\
         |---|---|---|---|---|\n",
    );
    for o in [&fs.m2_frac, &fs.m2_over_m1] {
        let (nu, ec, amp) = match &o.shift_law {
            Some(l) => (
                format!(
                    "{} ({} radii{})",
                    fmt_plain(Some(l.nu)),
                    l.n_radii,
                    if l.at_search_edge {
                        "; at an end of its range: not determined"
                    } else {
                        ""
                    }
                ),
                fmt_interval(Some(l.e_c_inf), 3),
                format!("{:.3e}", l.amplitude),
            ),
            None => ("—".into(), "—".into(), "—".into()),
        };
        let nu_w = o
            .width_law
            .and_then(|w| nu_of_width(w.exponent))
            .map_or("— (unbounded)".into(), |i| fmt_plain(Some(i)));
        let _ = writeln!(
            s,
            "| {} | {nu} | {ec} | {amp} | {nu_w} |",
            observable_label(o)
        );
    }
    s + &class_section(fs)
}

/// Each exponent against the universality classes: inside or outside its
/// interval.
fn class_section(fs: &scaling::SizeScaling) -> String {
    let mut s = String::from(
        "\nEach exponent against the classes (\"inside\": the class's value is inside \
         the 95% interval; the data exclude a class only where it is outside). \
         β/ν is −s of m_max/m_tot at e_c(L) ∝ L^s (read on the mean curve at the \
         peak of m_2) and of the m_2/m_tot peak height, γ/ν the s of the M2/M1 peak \
         height (M2/M1 in cell masses ρha², L = R/a; in grams and R the exponents \
         are the same):\n\n| exponent | measured |",
    );
    for c in &scaling::CLASSES {
        let _ = write!(s, " {} |", c.name);
    }
    s.push_str("\n|---|---|---|---|---|\n");
    let negate = |i: Interval| Interval {
        value: -i.value,
        lo: i.hi.map(|x| -x),
        hi: i.lo.map(|x| -x),
    };
    // (what, measured, the scenario's value of it)
    type Row<'a> = (&'a str, Option<Interval>, fn(&scaling::Class) -> f64);
    let rows: [Row; 6] = [
        (
            "ν (shift of m_2's peak)",
            fs.m2_frac.shift_law.map(|l| l.nu),
            |c| c.nu,
        ),
        (
            "ν (shift of M2/M1's peak)",
            fs.m2_over_m1.shift_law.map(|l| l.nu),
            |c| c.nu,
        ),
        (
            "ν (FWHM of m_2)",
            fs.m2_frac.width_law.and_then(|w| nu_of_width(w.exponent)),
            |c| c.nu,
        ),
        (
            "β/ν (m_max/m_tot at e_c(L))",
            fs.m_max_at_ec
                .as_ref()
                .and_then(|a| a.law)
                .map(|l| negate(l.exponent)),
            |c| c.beta_nu,
        ),
        (
            "β/ν (m_2/m_tot peak height)",
            fs.m2_frac.height_law.map(|h| negate(h.exponent)),
            |c| c.beta_nu,
        ),
        (
            "γ/ν (M2/M1 peak height)",
            fs.m2_over_m1.height_law.map(|h| h.exponent),
            |c| c.gamma_nu,
        ),
    ];
    for (what, measured, exponent) in rows {
        let _ = write!(s, "| {what} | {} |", fmt_plain(measured));
        for c in &scaling::CLASSES {
            let v = exponent(c);
            let verdict = match measured.and_then(|i| Some((i.lo?, i.hi?))) {
                Some((lo, hi)) if lo <= v && v <= hi => format!("{v:.3}: inside"),
                Some(_) => format!("{v:.3}: **excluded**"),
                None => format!("{v:.3}: —"),
            };
            let _ = write!(s, " {verdict} |");
        }
        s.push('\n');
    }
    s
}

/// The power laws, the collapse, the shift and each exponent against the
/// scenarios, over one set of radii.
fn scaling_section(fs: &scaling::SizeScaling) -> String {
    let mut s = String::new();
    s.push_str(
        "\nPower laws in the linear size L = R/a (least squares in log–log; intervals \
         from the same bootstrap replicates):\n\n\
         | observable | height ∝ L^s | FWHM ∝ L^s | collapse a | collapse b | e_c^∞ (erg/g) | spread |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for o in [&fs.m2_frac, &fs.m2_over_m1] {
        let law = |l: &Option<scaling::PowerLaw>| match l {
            Some(l) => format!("{} ({} radii)", fmt_plain(Some(l.exponent)), l.n_radii),
            None => "—".into(),
        };
        let (a, b, ec, spread) = match &o.collapse {
            Some(c) => (
                fmt_plain(Some(c.a)),
                fmt_plain(Some(c.b)),
                fmt_interval(Some(c.e_c_inf), 3),
                format!(
                    "{:.2} ({} terms{})",
                    c.spread,
                    c.n_terms,
                    if c.at_search_edge {
                        "; at the edge of the search box: not determined"
                    } else {
                        ""
                    }
                ),
            ),
            None => ("—".into(), "—".into(), "—".into(), "—".into()),
        };
        let name = observable_label(o);
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {a} | {b} | {ec} | {spread} |",
            law(&o.height_law),
            law(&o.width_law),
        );
    }
    s.push_str(&shift_and_class_section(fs));
    s.push_str(&class_collapse_section(fs));
    s
}

/// The collapse at each scenario's exponents, e_c^∞ alone fitted, against
/// the free optimum's spread.
fn class_collapse_section(fs: &scaling::SizeScaling) -> String {
    let mut s = String::from(
        "\nThe collapse at each scenario's exponents (a = β/ν for m_2/m_tot, −γ/ν for \
         M2/M1; b = 1/ν; e_c^∞ alone fitted): its spread against the free optimum's \
         (a spread several times the optimum's: the scenario's exponents do not \
         collapse these curves).\n\n| observable | free optimum |",
    );
    for c in &scaling::CLASSES {
        let _ = write!(s, " {} |", c.name);
    }
    s.push_str("\n|---|---|---|---|---|\n");
    for o in [&fs.m2_frac, &fs.m2_over_m1] {
        let free = o
            .collapse
            .as_ref()
            .map_or("—".into(), |c| format!("{:.2}", c.spread));
        let _ = write!(s, "| {} | {free} |", observable_label(o));
        for c in &scaling::CLASSES {
            match o.class_collapses.iter().find(|k| k.class == c.name) {
                Some(k) => {
                    let _ = write!(s, " {:.2} (e_c^∞ {:.3e}) |", k.spread, k.e_c_inf);
                }
                None => s.push_str(" — |"),
            }
        }
        s.push('\n');
    }
    s
}

fn finite_size_section(fs: &scaling::FiniteSize, drawn: &str) -> String {
    let located = match fs.peak_by {
        scaling::PeakBy::Parabola => "the three-point parabola",
        scaling::PeakBy::Fit => {
            "the fit of the top: the least-squares parabola in ln e through the points \
             above half the maximum, each weighted by its runs (`--ec fit`)"
        }
    };
    let mut s = format!(
        "\n## Finite-size scaling\n\n\
         Each curve against the specific energy e = E_0/m_tot (erg/g); the peak's \
         position ({located}), height (its value there) and full width \
         at half maximum, each with its 95% bootstrap interval over {drawn} \
         (docs/SCALING.md says how each is measured).\n\n\
         | R (cm) | L = R/a | e_c by m_2 (erg/g) | peak of m_2/m_tot | FWHM of m_2 (erg/g) \
         | e_c by M2/M1 (erg/g) | peak of M2/M1 (ρha²) | FWHM of M2/M1 (erg/g) \
         | m_max/m_tot at e_c | τ at E_c: MLE / MLE above 2 m_cell / least squares |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (i, (m, b)) in fs
        .sizes
        .m2_frac
        .per_radius
        .iter()
        .zip(&fs.sizes.m2_over_m1.per_radius)
        .enumerate()
    {
        let tau = match fs.tau.iter().find(|t| t.radius == m.radius) {
            Some(t) => format!(
                "{} / {} / {}",
                fmt_plain(Some(t.tau)),
                fmt_plain(t.tau_mle_fixed),
                t.tau_lsq.map_or("—".into(), |x| format!("{x:.2}"))
            ),
            None => "—".into(),
        };
        let m_max = fs
            .sizes
            .m_max_at_ec
            .as_ref()
            .and_then(|a| a.per_radius.get(i))
            .map(|p| p.1);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {tau} |",
            m.radius,
            m.size,
            fmt_interval(Some(m.position), 2),
            fmt_interval(Some(m.height), 2),
            fmt_interval(m.fwhm, 2),
            fmt_interval(Some(b.position), 2),
            fmt_interval(Some(b.height), 2),
            fmt_interval(b.fwhm, 2),
            fmt_plain(m_max),
        );
    }
    s.push_str(&scaling_section(&fs.sizes));
    if let Some(w) = &fs.without_smallest {
        let _ = write!(
            s,
            "\n### Without the smallest radius (R ≥ {} cm)\n\nThe same fits over {} radii: \
             where an exponent moves beyond its interval, the smallest disc is outside the \
             scaling regime (corrections to scaling).\n",
            w.radii[0],
            w.radii.len()
        );
        s.push_str(&scaling_section(w));
    }
    s.push_str(
        "\nThe collapse plots y · L^a against (e − e_c^∞) L^b over each curve's points \
         above a quarter of its maximum; its spread is the mean squared distance of a \
         point from the other curves in units of their combined standard error \
         (about 1: one curve within the errors).\n\n",
    );
    for (f, cap) in [
        (
            "fig10_finite_size",
            "Fig. 10: peak heights, widths and positions against L = R/a, log-log, with the fits",
        ),
        (
            "fig11_collapse",
            "Fig. 11: the curves against e, and collapsed, a row per observable",
        ),
    ] {
        let _ = writeln!(s, "### {cap}\n\n![{cap}]({f}.png)\n");
    }
    s
}
