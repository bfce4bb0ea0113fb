//! `brittle compare`, `brittle analyze` and `brittle render`: the commands
//! that read finished runs and sweeps.

use super::args::{AnalyzeArgs, CompareArgs, RenderArgs};
use brittle::render::{RenderOptions, render};
use brittle::run::RunError;
use std::io::Write;

pub(crate) fn cmd_compare(args: CompareArgs) -> Result<(), RunError> {
    if !(args.alpha > 0.0 && args.alpha < 1.0) {
        return Err(RunError::Usage(brittle::config::ConfigError {
            key: "--alpha".into(),
            value: args.alpha.to_string(),
            allowed: "a level in (0, 1)".into(),
        }));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.others[0].join("compare"));
    let comparisons =
        brittle::analysis::compare::compare(&args.reference, &args.others, &out, args.alpha)?;
    for c in &comparisons {
        say!(
            "{} against {}: {} of {} tests reject at a family-wise {} (Holm)",
            c.other,
            c.reference,
            c.rejected,
            c.tests.len(),
            c.alpha
        );
        for r in &c.radii {
            let overlaps: Vec<String> = r
                .quantities
                .iter()
                .map(|q| {
                    let o = match q.overlap() {
                        Some(true) => "overlap",
                        Some(false) => "DISJOINT",
                        None => "n/a",
                    };
                    format!("{} {o}", q.name)
                })
                .collect();
            say!(
                "  R = {} cm, {} pairs: {}; run time {:.2} h vs {:.2} h",
                r.radius,
                r.pairs,
                overlaps.join(", "),
                r.wall_seconds.0 / 3600.0,
                r.wall_seconds.1 / 3600.0
            );
        }
    }
    say!("report          {}", out.join("compare.md").display());
    Ok(())
}

pub(crate) fn cmd_analyze(args: AnalyzeArgs) -> Result<(), RunError> {
    let ec_from = args.ec.estimator();
    let opts = brittle::analysis::AnalyzeOptions {
        ec_from,
        observed_at: args.observed_at,
        radii: args.radii.clone(),
        resampling: args.bootstrap.resampling(),
    };
    let (a, out) = brittle::analysis::analyze(&args.dir, &opts)?;
    let failed = match a.n_failed {
        0 => String::new(),
        f => format!(" and {f} failed"),
    };
    let planned = match a.n_planned {
        Some(n) if a.unfinished() => {
            format!("{failed} of {n} planned (unfinished sweep: interim figures)")
        }
        Some(n) => format!("{failed} of {n} planned"),
        None => String::new(),
    };
    let at = args.observed_at.map_or(String::new(), |k| {
        format!(" as they were at {k:e} s/cm × R")
    });
    say!(
        "analysed        {} runs{at}{planned}; {}",
        a.n_runs,
        out.display()
    );
    for r in &a.radii {
        let erg = |i: Option<brittle::analysis::Interval>| {
            i.map_or("—".to_string(), |e| format!("{:.3e} erg", e.value))
        };
        let ec = format!(
            "{} (parabola), {} (centre of the top), {} (fit of the top)",
            erg(r.ec_m2.parabola),
            erg(r.ec_m2.top_centre),
            erg(r.ec_m2.fit)
        );
        let beta = r
            .beta
            .map_or("—".to_string(), |b| format!("{:.2}", b.value));
        let tau = r
            .tau_mle
            .map_or("—".to_string(), |t| format!("{:.2}", t.value));
        let edge = r
            .ec_caveat()
            .map_or(String::new(), |why| format!(" ({why})"));
        let flat = r.m2_flat_top().map_or(String::new(), |(lo, hi)| {
            format!("; m_2 flat within its errors over {lo:.3e}–{hi:.3e} erg")
        });
        say!(
            "R = {:>5} cm    E_c {ec}{edge}, β {beta}, τ (MLE) {tau}{flat}",
            r.radius
        );
    }
    if let Some(fs) = &a.finite_size {
        for (o, name) in [
            (&fs.sizes.m2_frac, "m_2/m_tot"),
            (&fs.sizes.m2_over_m1, "M2/M1"),
        ] {
            let exp = |l: &Option<brittle::analysis::scaling::PowerLaw>| {
                l.map_or("—".to_string(), |l| format!("R^{:.2}", l.exponent.value))
            };
            let collapse = o.collapse.map_or("no collapse".to_string(), |c| {
                format!(
                    "collapse a {:.2}, b {:.2}, e_c^∞ {:.3e} erg/g, spread {:.2}{}",
                    c.a.value,
                    c.b.value,
                    c.e_c_inf.value,
                    c.spread,
                    if c.at_search_edge {
                        " (at the search edge)"
                    } else {
                        ""
                    }
                )
            });
            say!(
                "finite size     {name}: height {}, width {}, {collapse}",
                exp(&o.height_law),
                exp(&o.width_law)
            );
        }
    }
    Ok(())
}

pub(crate) fn cmd_render(args: RenderArgs) -> Result<(), RunError> {
    let opts = RenderOptions {
        gif: args.gif,
        frames: args.frames || !args.gif,
        svg: args.svg,
        gif_delay: args.delay,
    };
    let written = render(&args.run, &opts)?;
    let frames = written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .count();
    if frames > 0 {
        say!("{frames} frames in {}", args.run.join("frames").display());
    }
    for gif in written
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "gif"))
    {
        say!("{}", gif.display());
    }
    Ok(())
}
