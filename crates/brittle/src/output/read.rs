//! Reading a run folder back: `summary.json`, `config.toml` and
//! `fragments.csv`, each checked, with errors that name the file and the
//! line ([`RunError::Corrupt`]). A sweep counts a run as finished only if
//! [`check_run_folder`] passes: a folder whose files do not parse (a
//! truncated summary, a NaN mass) is damaged, and runs again.

use super::Summary;
use crate::beam::BreakMode;
use crate::config::Config;
use crate::cracks::paths::{BrokenSide, CrackInput};
use crate::error::RunError;
use glam::DVec2;
use std::path::Path;

/// One fragment, as read from a run's `fragments.csv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frag {
    /// Mass (g).
    pub mass: f64,
    /// Centre-of-mass velocity (cm/s).
    pub vx: f64,
    /// Centre-of-mass velocity (cm/s).
    pub vy: f64,
    /// ½ m V² (erg).
    pub energy: f64,
    /// A collision's disc it belongs to (0 or 1); `None` for one disc.
    pub disc: Option<u8>,
}

fn corrupt(path: &Path, line: Option<u64>, why: impl Into<String>) -> RunError {
    RunError::Corrupt {
        path: path.into(),
        line,
        why: why.into(),
    }
}

/// A CSV error of the file `path` as a damaged file, naming its line.
fn csv_corrupt(path: &Path, e: csv::Error) -> RunError {
    let line = e.position().map(|p| p.line());
    corrupt(path, line, e.to_string())
}

/// The CSV file `path` opened, with the index of each of `columns` in its
/// header; a missing column is a damaged file, named.
fn open_columns<const N: usize>(
    path: &Path,
    columns: [&str; N],
) -> Result<(csv::Reader<std::fs::File>, csv::StringRecord, [usize; N]), RunError> {
    let mut rd = csv::Reader::from_path(path).map_err(|e| csv_corrupt(path, e))?;
    let h = rd.headers().map_err(|e| csv_corrupt(path, e))?.clone();
    let mut at = [0; N];
    for (k, name) in at.iter_mut().zip(columns) {
        *k = h
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| corrupt(path, Some(1), format!("no column `{name}`")))?;
    }
    Ok((rd, h, at))
}

/// The run folder `dir`'s `summary.json`.
pub fn read_summary(dir: &Path) -> Result<Summary, RunError> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| corrupt(&path, None, e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| {
        corrupt(
            &path,
            Some(e.line() as u64),
            format!("not a run's summary ({e})"),
        )
    })
}

/// Whether two observation times per radius (s/cm) are the same one: a
/// value read back from summary.json and from observations.csv, or typed
/// as `--observed-at`, may differ from the written one in its last digit.
pub fn same_observation(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The fragment masses (g, largest first) of the run folder `dir`'s
/// `observations.csv` at `time_per_radius` (s/cm, the value its
/// summary.json's observation names), each finite and > 0; empty if the
/// file has no rows at that time.
pub fn read_observed_masses(dir: &Path, time_per_radius: f64) -> Result<Vec<f64>, RunError> {
    let path = dir.join("observations.csv");
    let (mut rd, _, [ck, cm]) = open_columns(&path, ["time_per_radius", "mass"])?;
    let mut masses = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| csv_corrupt(&path, e))?;
        let line = rec.position().map(|p| p.line());
        let field = |k: usize| rec.get(k).and_then(|v| v.trim().parse::<f64>().ok());
        let (Some(k), Some(m)) = (field(ck), field(cm)) else {
            return Err(corrupt(&path, line, "a time or mass that is not a number"));
        };
        if same_observation(k, time_per_radius) {
            if !(m.is_finite() && m > 0.0) {
                return Err(corrupt(
                    &path,
                    line,
                    format!("mass {m}: not a finite mass > 0 g"),
                ));
            }
            masses.push(m);
        }
    }
    Ok(masses)
}

/// The run folder `dir`'s `fragments.csv`: at least one fragment (a run
/// always has one, the disc itself), every mass finite and > 0, every
/// velocity and energy finite.
pub fn read_fragments(dir: &Path) -> Result<Vec<Frag>, RunError> {
    let path = dir.join("fragments.csv");
    let (mut rd, h, [cm, cx, cy, ce]) =
        open_columns(&path, ["mass", "vx", "vy", "kinetic_energy"])?;
    let cd = h.iter().position(|c| c == "disc");
    let mut frags = Vec::new();
    for rec in rd.records() {
        let rec = rec.map_err(|e| csv_corrupt(&path, e))?;
        let line = rec.position().map(|p| p.line());
        let field = |k: usize, name: &str| {
            rec.get(k)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    corrupt(
                        &path,
                        line,
                        format!(
                            "`{name}` = {:?}: must be a finite number",
                            rec.get(k).unwrap_or("")
                        ),
                    )
                })
        };
        let mass = field(cm, "mass")?;
        if mass <= 0.0 {
            return Err(corrupt(
                &path,
                line,
                format!("`mass` = {mass}: must be > 0 g"),
            ));
        }
        let disc = match cd {
            None => None,
            Some(k) => match rec.get(k).map(str::trim) {
                Some("0") => Some(0),
                Some("1") => Some(1),
                other => {
                    return Err(corrupt(
                        &path,
                        line,
                        format!("`disc` = {:?}: must be 0 or 1", other.unwrap_or("")),
                    ));
                }
            },
        };
        frags.push(Frag {
            mass,
            vx: field(cx, "vx")?,
            vy: field(cy, "vy")?,
            energy: field(ce, "kinetic_energy")?,
            disc,
        });
    }
    if frags.is_empty() {
        return Err(corrupt(
            &path,
            None,
            "no fragments (a run has at least one)",
        ));
    }
    Ok(frags)
}

/// Check a run folder for what `brittle analyze` reads: its summary and
/// configuration parse, and `fragments.csv` reads ([`read_fragments`])
/// with as many fragments as the summary counts, and so does
/// `observations.csv` at each of the summary's observations, if it has any. Returns the summary and
/// the fragments.
pub fn check_run_folder(dir: &Path) -> Result<(Summary, Vec<Frag>), RunError> {
    let summary = read_summary(dir)?;
    let cfg = dir.join("config.toml");
    let text = std::fs::read_to_string(&cfg).map_err(|e| corrupt(&cfg, None, e.to_string()))?;
    Config::from_written_toml(&text).map_err(|e| {
        let line = e
            .span()
            .map(|s| 1 + text[..s.start].matches('\n').count() as u64);
        corrupt(&cfg, line, e.message())
    })?;
    for o in &summary.observations {
        let masses = read_observed_masses(dir, o.time_per_radius)?;
        if masses.len() != o.n_fragments {
            return Err(corrupt(
                &dir.join("observations.csv"),
                None,
                format!(
                    "{} fragments at {} s/cm, but summary.json counts {}",
                    masses.len(),
                    o.time_per_radius,
                    o.n_fragments
                ),
            ));
        }
    }
    let frags = read_fragments(dir)?;
    if frags.len() != summary.n_fragments {
        return Err(corrupt(
            &dir.join("fragments.csv"),
            None,
            format!(
                "{} fragments, but summary.json counts {}",
                frags.len(),
                summary.n_fragments
            ),
        ));
    }
    Ok((summary, frags))
}

/// Rows of a run's CSV file `name` as `T` (columns by header; others
/// ignored), errors naming the file and the line.
fn read_rows<T: serde::de::DeserializeOwned>(dir: &Path, name: &str) -> Result<Vec<T>, RunError> {
    let path = dir.join(name);
    csv::Reader::from_path(&path)
        .map_err(|e| csv_corrupt(&path, e))?
        .deserialize()
        .map(|r| r.map_err(|e| csv_corrupt(&path, e)))
        .collect()
}

/// What the crack-path classifier needs of a full run folder (its
/// beams.csv, polygons.csv and fragments.csv): the broken sides in order of
/// breaking, the impact point, and where the single-polygon fragments
/// were at t = 0 with their masses. `None` for a lean folder.
pub fn read_crack_input(dir: &Path) -> Result<Option<CrackInput>, RunError> {
    #[derive(serde::Deserialize)]
    struct Beam {
        id: usize,
        t_break: Option<f64>,
        mode_break: Option<BreakMode>,
        side_x0: f64,
        side_y0: f64,
        side_x1: f64,
        side_y1: f64,
    }
    #[derive(serde::Deserialize)]
    struct Polygon {
        id: usize,
        fragment: usize,
        mass: f64,
        x0: f64,
        y0: f64,
        projectile: bool,
    }
    #[derive(serde::Deserialize)]
    struct Fragment {
        n_polygons: usize,
    }
    if !dir.join("beams.csv").is_file() {
        return Ok(None);
    }
    let mut broken: Vec<(f64, usize, BrokenSide)> = Vec::new();
    for b in read_rows::<Beam>(dir, "beams.csv")? {
        if let (Some(time), Some(mode)) = (b.t_break, b.mode_break) {
            let side = BrokenSide {
                a: DVec2::new(b.side_x0, b.side_y0),
                b: DVec2::new(b.side_x1, b.side_y1),
                time,
                mode,
            };
            broken.push((time, b.id, side));
        }
    }
    // The order of the run's break log: by step, then by beam id.
    broken.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    let polygons = read_rows::<Polygon>(dir, "polygons.csv")?;
    let fragments = read_rows::<Fragment>(dir, "fragments.csv")?;
    // The projectile's centre: the projectile polygon of largest x at t = 0
    // (ties: the lowest id), as crate::impact chooses it.
    let centre = polygons
        .iter()
        .filter(|p| p.projectile)
        .max_by(|p, q| p.x0.total_cmp(&q.x0).then(q.id.cmp(&p.id)))
        .ok_or_else(|| corrupt(&dir.join("polygons.csv"), None, "no projectile polygon"))?;
    let single = |p: &Polygon| fragments.get(p.fragment).is_some_and(|f| f.n_polygons == 1);
    Ok(Some(CrackInput {
        sides: broken.into_iter().map(|b| b.2).collect(),
        impact: DVec2::new(centre.x0, centre.y0),
        singles: polygons
            .iter()
            .filter(|p| single(p))
            .map(|p| (DVec2::new(p.x0, p.y0), p.mass))
            .collect(),
    }))
}
