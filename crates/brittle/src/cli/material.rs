//! `brittle material`: the lattice's elastic constants over seeds, printed
//! as a table (and written as JSON when asked).

use super::args::MaterialArgs;
use super::config::{apply_sets, load_config};
use brittle::analysis::Interval;
use brittle::config::{Config, ConfigError};
use brittle::files::write_atomic;
use brittle::material::{
    Material, MeanConstants, Strength, StrengthTest, TensileStrength, measure, strength,
};
use brittle::run::RunError;
use std::io::Write;

/// `brittle material`: measure, print, and write the JSON when asked.
pub(crate) fn cmd_material(args: MaterialArgs) -> Result<(), RunError> {
    let cfg = material_config(&args)?;
    check_flags(&args)?;
    let seeds: Vec<u64> = (1..=args.seeds).collect();
    let m = measure(&cfg, &seeds)?;
    print_constants(&m)?;
    if let Some(target) = args.target_young {
        print_young_inverse(&m, target)?;
    }
    let strengths = if args.strengths {
        measure_strengths(&cfg, &seeds, &StrengthTest::ALL)?
    } else if args.target_strength.is_some() {
        measure_strengths(&cfg, &seeds, &[StrengthTest::Tension])?
    } else {
        vec![]
    };
    if args.strengths {
        print_strengths(&strengths)?;
    }
    let tension = strengths.iter().find(|s| s.test == StrengthTest::Tension);
    if let (Some(target), Some(t)) = (args.target_strength, tension) {
        print_strength(&cfg, &m, args.target_young, target, t)?;
    }
    if let Some(path) = &args.json {
        let tension = tension.filter(|_| args.target_strength.is_some());
        write_json(path, &m, tension, args.strengths.then_some(&strengths[..]))?;
    }
    Ok(())
}

/// The strengths of `tests` over `seeds`, with a progress bar over every
/// seed's test (on a terminal).
fn measure_strengths(
    cfg: &Config,
    seeds: &[u64],
    tests: &[StrengthTest],
) -> Result<Vec<Strength>, RunError> {
    let bar = super::run::progress_bar((seeds.len() * tests.len()) as u64);
    let out = tests
        .iter()
        .map(|&test| {
            bar.set_message(format!("{} tests", test.name()));
            strength(cfg, seeds, test, &|| bar.inc(1))
        })
        .collect();
    bar.finish_and_clear();
    out
}

/// Each strength's mean over seeds with its interval.
fn print_strengths(strengths: &[Strength]) -> Result<(), RunError> {
    say!("strengths       mean over seeds, 95% bootstrap interval:");
    for s in strengths {
        let (what, formula) = match s.test {
            StrengthTest::Tension => ("tension", "σ_t = F/(H h)"),
            StrengthTest::Brazilian => ("Brazilian", "σ_t = 2F/(π D h)"),
            StrengthTest::Compression => ("compression", "σ_c = F/(H h)"),
        };
        let specimen = match s.size.as_slice() {
            [r] => format!("disc R = {r} cm"),
            [w, h] => format!("rectangle {w} × {h} cm"),
            _ => String::new(),
        };
        say!(
            "  {what:<12}{formula:<17}{} Ba ({specimen}, {} cm/s, {} seeds)",
            with_interval(s.strength),
            s.speed,
            s.per_seed.len()
        );
    }
    Ok(())
}

/// The configuration measured: the file's, the `--set`s, and `--radius`
/// (a disc's only), validated with the flag named.
fn material_config(args: &MaterialArgs) -> Result<Config, RunError> {
    let mut cfg = apply_sets(
        load_config(args.config.as_ref(), Config::default())?,
        &args.set,
    )?;
    if let Some(r) = args.radius {
        if !matches!(cfg.specimen, brittle::config::Specimen::Disc) {
            return Err(RunError::Usage(ConfigError {
                key: "--radius".into(),
                value: r.to_string(),
                allowed: format!(
                    "no --radius for specimen = \"{}\" (its size is its own keys)",
                    cfg.specimen.name()
                ),
            }));
        }
        cfg.radius = r;
    }
    cfg.validate().map_err(|e| {
        let flag = if e.key == "radius" { " (--radius)" } else { "" };
        RunError::Input(format!(
            "invalid `{}`{flag} = {}: must be {}",
            e.key, e.value, e.allowed
        ))
    })?;
    Ok(cfg)
}

/// The flags' own values: at least one seed, a `--json` that would not
/// replace a file unasked, positive finite targets.
fn check_flags(args: &MaterialArgs) -> Result<(), RunError> {
    let refuse = |key: &str, value: String, allowed: &str| {
        Err(RunError::Usage(ConfigError {
            key: key.into(),
            value,
            allowed: allowed.into(),
        }))
    };
    if args.seeds == 0 {
        return refuse("--seeds", "0".into(), "at least 1 seed");
    }
    if let Some(path) = &args.json
        && path.exists()
        && !args.force
    {
        return refuse(
            "--json",
            path.display().to_string(),
            "a file that does not exist yet (or --force to replace it)",
        );
    }
    if let Some(e) = args.target_young
        && !(e.is_finite() && e > 0.0)
    {
        return refuse("--target-young", e.to_string(), "a finite modulus > 0 (Ba)");
    }
    if let Some(s) = args.target_strength
        && !(s.is_finite() && s > 0.0)
    {
        return refuse(
            "--target-strength",
            s.to_string(),
            "a finite strength > 0 (Ba)",
        );
    }
    Ok(())
}

/// The specimen, each seed's constants, and their means with intervals.
fn print_constants(m: &Material) -> Result<(), RunError> {
    let size = match m.size.as_slice() {
        [w, h] => format!("{w} × {h} cm"),
        [r] => format!("R = {r} cm"),
        _ => String::new(),
    };
    say!(
        "specimen        {} {size}, a = {} cm, ξ = {}, E_b = {:e} Ba, E_p = {:e} Ba, ρ = {} g/cm³; {} seeds",
        m.specimen,
        m.cell_size,
        m.disorder,
        m.beam_modulus,
        m.grain_modulus,
        m.density,
        m.seeds.len()
    );
    say!("seed  polygons  E open (Ba)  ν open   E pressed (Ba)  ν pressed  Zener open");
    for s in &m.seeds {
        say!(
            "{:>4}  {:>8}  {:>11.4e}  {:>6.4}  {:>14.4e}  {:>9.4}  {:>10.4}",
            s.seed,
            s.polygons,
            s.open.young,
            s.open.poisson,
            s.pressed.young,
            s.pressed.poisson,
            s.open.zener
        );
    }
    let row = |name: &str, m: &MeanConstants| -> Vec<String> {
        let i = with_interval;
        vec![
            format!("{name:<8}E {} Ba", i(m.young)),
            format!("{:<8}ν {}", "", i(m.poisson)),
            format!("{:<8}μ {} Ba, K {} Ba", "", i(m.shear), i(m.bulk)),
            format!(
                "{:<8}c_p {} cm/s, c_s {} cm/s",
                "",
                i(m.p_wave_speed),
                i(m.s_wave_speed)
            ),
            format!("{:<8}Zener ratio {}", "", i(m.zener)),
        ]
    };
    say!("means over seeds, 95% bootstrap intervals (plane stress):");
    for line in row("open", &m.open)
        .into_iter()
        .chain(row("pressed", &m.pressed))
    {
        say!("  {line}");
    }
    Ok(())
}

/// The moduli that give Young's modulus `target` (Ba) in tension: C ∝
/// (E_b, E_p) at a fixed ratio, so one factor on both.
fn print_young_inverse(m: &Material, target: f64) -> Result<(), RunError> {
    let factor = target / m.open.young.value;
    say!(
        "inverse         E = {target:e} Ba in tension: beam_modulus = {:.4e} Ba, grain_modulus = {:.4e} Ba (× {factor:.4e}; ν open {:.4}, E pressed {:.4e} Ba)",
        m.beam_modulus * factor,
        m.grain_modulus * factor,
        m.open.poisson.value,
        m.pressed.young.value * factor
    );
    Ok(())
}

/// The measured tensile strength and the thresholds that give `target`
/// (Ba), at the moduli of `--target-young` when it is given.
fn print_strength(
    cfg: &Config,
    m: &Material,
    target_young: Option<f64>,
    target: f64,
    t: &TensileStrength,
) -> Result<(), RunError> {
    let i = &t.strength;
    // σ_t ∝ the moduli (stresses at fixed strains) and ∝ ε_max, θ_max
    // together (the rule is homogeneous in the strains and angles).
    let moduli = target_young.map_or(1.0, |e| e / m.open.young.value);
    let scale = target / (moduli * i.value);
    say!(
        "tension         σ_t = {} Ba (rectangle {} × {} cm, grips at {} cm/s, {} seeds){}",
        with_interval(*i),
        t.size[0],
        t.size[1],
        t.speed,
        t.per_seed.len(),
        if moduli != 1.0 {
            format!("; × {moduli:.4e} at the moduli of --target-young")
        } else {
            String::new()
        }
    );
    say!(
        "inverse         σ_t = {target:e} Ba: strain_max = {:.4e}, theta_max = {:.4e} rad (× {scale:.4e} both)",
        cfg.strain_max * scale,
        cfg.theta_max * scale
    );
    Ok(())
}

/// `--json`: the material and, when asked, the tensile strength of
/// `--target-strength` and the strengths of `--strengths`, one object,
/// written atomically.
fn write_json(
    path: &std::path::Path,
    m: &Material,
    tensile: Option<&TensileStrength>,
    strengths: Option<&[Strength]>,
) -> Result<(), RunError> {
    #[derive(serde::Serialize)]
    struct WithStrength<'a> {
        #[serde(flatten)]
        material: &'a Material,
        #[serde(skip_serializing_if = "Option::is_none")]
        tensile_strength: Option<&'a TensileStrength>,
        #[serde(skip_serializing_if = "Option::is_none")]
        strengths: Option<&'a [Strength]>,
    }
    let out = WithStrength {
        material: m,
        tensile_strength: tensile,
        strengths,
    };
    let text = serde_json::to_string_pretty(&out).expect("a material serialises");
    write_atomic(path, text.as_bytes()).map_err(|source| RunError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    say!("written         {}", path.display());
    Ok(())
}

/// A mean and, when it has one, its interval: "v [lo, hi]", 5 digits.
fn with_interval(v: Interval) -> String {
    match (v.lo, v.hi) {
        (Some(lo), Some(hi)) => format!("{:.4e} [{lo:.4e}, {hi:.4e}]", v.value),
        _ => format!("{:.4e}", v.value),
    }
}
