//! A run's configuration from the command line: `--config FILE`, then each
//! `--set KEY=VALUE` in order, then the named flags, validated as a whole.

use super::args::RunArgs;
use brittle::config::Config;
use brittle::run::RunError;
use std::io::Write;
use std::path::PathBuf;

/// The configuration of `--config FILE`, or `default` without one.
pub(crate) fn load_config(config: Option<&PathBuf>, default: Config) -> Result<Config, RunError> {
    match config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                RunError::Input(format!(
                    "invalid `--config` = {}: must be a readable TOML file ({e})",
                    path.display()
                ))
            })?;
            // A run folder's own config.toml (its summary.json beside it) is
            // the run it made: keys it does not name mean what they meant
            // when it was written (Config::from_written_toml), so that
            // `--config DIR/config.toml` repeats the run, old or new.
            let written = path
                .parent()
                .is_some_and(|d| d.join("summary.json").is_file());
            let parse = if written {
                Config::from_written_toml
            } else {
                Config::from_toml
            };
            let cfg = parse(&text).map_err(|e| {
                RunError::Input(format!(
                    "in {}: {}",
                    path.display(),
                    brittle::config::plain_words(&e.to_string())
                ))
            })?;
            if written {
                let dated = brittle::config::dated_in_written(&text);
                if !dated.is_empty() {
                    complain!(
                        "note: {}: a run folder's config.toml from before {} existed, read as \
                         it was made: {}",
                        path.display(),
                        dated
                            .iter()
                            .map(|d| format!("`{}`", d.key))
                            .collect::<Vec<_>>()
                            .join(" and "),
                        dated
                            .iter()
                            .map(|d| format!("{} = {}", d.key, d.then))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
                return Ok(cfg);
            }
            // Input a user wrote without a dated key takes today's default.
            let missing = brittle::config::undated_keys(&text);
            if let Some(note) =
                brittle::config::dated_keys_note(&missing, |k, v| format!("--set {k}={v}"))
            {
                complain!("note: {}: {note}", path.display());
            }
            Ok(cfg)
        }
        None => Ok(default),
    }
}

/// `cfg` with every `--set KEY=VALUE` applied in order.
pub(crate) fn apply_sets(mut cfg: Config, sets: &[String]) -> Result<Config, RunError> {
    for kv in sets {
        let (k, v) = kv
            .split_once('=')
            .filter(|(k, _)| !k.trim().is_empty())
            .ok_or_else(|| {
                RunError::Input(format!(
                    "invalid `--set` = {kv}: must be KEY=VALUE, KEY a configuration key"
                ))
            })?;
        let value = brittle::config::toml_value(v).ok_or_else(|| {
            RunError::Input(format!(
                "invalid `--set {k}` = {v}: must be a TOML value (quote strings: \"timoshenko\")"
            ))
        })?;
        cfg = cfg.with_key(k.trim(), Some(value)).map_err(|e| {
            RunError::Input(format!(
                "invalid `--set {kv}`: {}",
                brittle::config::plain_words(e.message())
            ))
        })?;
    }
    Ok(cfg)
}

pub(crate) fn resolve(args: &RunArgs) -> Result<Config, RunError> {
    let mut cfg = apply_sets(
        load_config(args.config.as_ref(), Config::default())?,
        &args.set,
    )?;
    if let Some(v) = args.radius {
        cfg.radius = v;
    }
    if let Some(v) = args.energy {
        cfg.energy = v;
    }
    if let Some(v) = args.seed {
        cfg.seed = v;
    }
    if let Some(v) = args.duration {
        cfg.duration = Some(v);
    }
    if let Some(path) = &args.outline {
        cfg.outline = Some(read_geojson_outline(path)?);
        cfg.specimen = brittle::config::Specimen::Polygon;
    }
    cfg.validate().map_err(|e| {
        let flag = match (e.key.as_str(), &args.outline) {
            (k @ ("radius" | "energy" | "seed" | "duration"), _) => format!(" (--{k})"),
            ("outline", Some(path)) => format!(" (--outline {})", path.display()),
            _ => String::new(),
        };
        RunError::Input(format!(
            "invalid `{}`{flag} = {}: must be {}",
            e.key, e.value, e.allowed
        ))
    })?;
    Ok(cfg)
}

/// The rings of a GeoJSON Polygon (RFC 7946's structure, read as plane
/// coordinates in cm): a Polygon geometry, or a Feature or a
/// FeatureCollection holding exactly one; each ring closed (its last
/// position its first, as RFC 7946 §3.1.6 asks), and the rings an outline
/// ([`brittle_core::outline::Outline::new`]: no ring crossing itself or
/// another, the holes inside the outer ring), each refusal naming the file.
pub(crate) fn read_geojson_outline(path: &std::path::Path) -> Result<Vec<Vec<[f64; 2]>>, RunError> {
    let bad = |why: String| RunError::Corrupt {
        path: path.to_path_buf(),
        line: None,
        why,
    };
    let text = std::fs::read_to_string(path).map_err(|source| RunError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let mut geometry = &value;
    loop {
        match geometry["type"].as_str() {
            Some("Polygon") => break,
            Some("Feature") => geometry = &geometry["geometry"],
            Some("FeatureCollection") => match geometry["features"].as_array().map(Vec::as_slice) {
                Some([one]) => geometry = one,
                _ => {
                    return Err(bad(
                        "a FeatureCollection of exactly one Polygon feature".into()
                    ));
                }
            },
            other => {
                return Err(bad(format!(
                    "a GeoJSON Polygon (or a Feature of one), not type {}",
                    other.map_or("(none)".to_string(), |t| format!("\"{t}\""))
                )));
            }
        }
    }
    let rings = geometry["coordinates"]
        .as_array()
        .ok_or_else(|| bad("a Polygon's \"coordinates\": an array of rings".into()))?;
    let rings: Vec<Vec<[f64; 2]>> = rings
        .iter()
        .enumerate()
        .map(|(r, ring)| {
            ring.as_array()
                .ok_or_else(|| bad(format!("ring {r}: an array of [x, y] positions")))?
                .iter()
                .map(|p| match p.as_array().map(Vec::as_slice) {
                    Some([x, y, ..]) => match (x.as_f64(), y.as_f64()) {
                        (Some(x), Some(y)) => Ok([x, y]),
                        _ => Err(bad(format!("ring {r}: numeric positions [x, y] (cm)"))),
                    },
                    _ => Err(bad(format!("ring {r}: positions [x, y] (cm)"))),
                })
                .collect()
        })
        .collect::<Result<_, _>>()?;
    for (r, ring) in rings.iter().enumerate() {
        if ring.len() < 4 || ring.first() != ring.last() {
            return Err(bad(format!(
                "ring {r} is not closed: a GeoJSON ring has at least 4 positions and ends at its \
                 first (RFC 7946 §3.1.6)"
            )));
        }
    }
    brittle_core::outline::Outline::new(&rings).map_err(bad)?;
    Ok(rings)
}
