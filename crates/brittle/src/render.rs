//! `brittle render RUN`: pictures from a finished run's snapshot data. The
//! static disc is rebuilt from `config.toml` (a run is a pure function of its
//! configuration), the beams' break times come from `beams.csv`, and the states
//! from `snapshots/states.csv`; frames are written as numbered PNGs (for
//! ffmpeg) and/or an animated GIF.

use crate::config::{Config, ConfigError};
use crate::error::RunError;
use crate::output::image::snapshot_scene;
use crate::output::write_snapshot_images;
use crate::sim::{Simulation, State};
use glam::DVec2;
use std::path::{Path, PathBuf};

/// What to render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Write `animation.gif`.
    pub gif: bool,
    /// Write `frames/frame_NNNN.png`.
    pub frames: bool,
    /// Also write `frames/frame_NNNN.svg`.
    pub svg: bool,
    /// Hundredths of a second per GIF frame.
    pub gif_delay: u16,
}

fn usage(key: &str, value: &Path, allowed: &str) -> RunError {
    RunError::Usage(ConfigError {
        key: key.into(),
        value: value.display().to_string(),
        allowed: allowed.into(),
    })
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |source| RunError::Io {
        path: path.into(),
        source,
    }
}

/// A CSV of the run folder that does not read: the file and its line.
fn csv_io(path: &Path) -> impl Fn(csv::Error) -> RunError + '_ {
    move |e| RunError::Corrupt {
        path: path.into(),
        line: e.position().map(|p| p.line()),
        why: e.to_string(),
    }
}

/// A record of a run folder's CSV whose field is not what it must be.
fn bad_field(path: &Path, rec: &csv::StringRecord, why: &str) -> RunError {
    RunError::Corrupt {
        path: path.into(),
        line: rec.position().map(|p| p.line()),
        why: why.into(),
    }
}

/// The run's static disc and its snapshot states.
pub fn load(run: &Path) -> Result<(Simulation, Vec<State>), RunError> {
    let cfg_path = run.join("config.toml");
    let text = std::fs::read_to_string(&cfg_path)
        .map_err(|_| usage("RUN", run, "a run folder with config.toml"))?;
    let cfg = Config::from_written_toml(&text).map_err(|e| {
        usage(
            "RUN",
            &cfg_path,
            &format!(
                "a valid configuration ({})",
                crate::config::plain_words(e.message())
            ),
        )
    })?;
    let sim = Simulation::new(&cfg)?;
    // Break times of the beams.
    let beams_path = run.join("beams.csv");
    let mut t_break = vec![f64::INFINITY; sim.beams().len()];
    let mut rd = csv::Reader::from_path(&beams_path).map_err(csv_io(&beams_path))?;
    let h = rd.headers().map_err(csv_io(&beams_path))?.clone();
    let col = |name: &str| h.iter().position(|c| c == name);
    let (c_id, c_t) = (col("id"), col("t_break"));
    let (Some(c_id), Some(c_t)) = (c_id, c_t) else {
        return Err(usage("RUN", &beams_path, "a beams.csv with id and t_break"));
    };
    for rec in rd.records() {
        let rec = rec.map_err(csv_io(&beams_path))?;
        let id: usize = rec[c_id]
            .parse()
            .map_err(|_| bad_field(&beams_path, &rec, "beam ids must be numbers"))?;
        if !rec[c_t].is_empty() && id < t_break.len() {
            t_break[id] = rec[c_t]
                .parse()
                .map_err(|_| bad_field(&beams_path, &rec, "t_break must be a number"))?;
        }
    }
    // Snapshot states.
    let states_path = run.join("snapshots").join("states.csv");
    if !states_path.exists() {
        return Err(usage(
            "RUN",
            run,
            "a run with snapshots (run it with --snapshots or --snapshot-every)",
        ));
    }
    let n = sim.n_polygons();
    let mut states: Vec<State> = Vec::new();
    let mut rd = csv::Reader::from_path(&states_path).map_err(csv_io(&states_path))?;
    for rec in rd.records() {
        let rec = rec.map_err(csv_io(&states_path))?;
        let f = |k: usize| {
            rec.get(k)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or_else(|| {
                    bad_field(
                        &states_path,
                        &rec,
                        "every field of a state must be a number",
                    )
                })
        };
        let snap = f(0)? as usize;
        if snap == states.len() {
            let time = f(1)?;
            let intact = t_break.iter().map(|&t| t > time).collect();
            states.push(State {
                time,
                x: Vec::with_capacity(n),
                phi: Vec::with_capacity(n),
                v: Vec::with_capacity(n),
                omega: Vec::with_capacity(n),
                intact,
            });
        }
        let st = states
            .last_mut()
            .ok_or_else(|| usage("RUN", &states_path, "snapshots numbered from 0"))?;
        st.x.push(DVec2::new(f(3)?, f(4)?));
        st.phi.push(f(5)?);
        st.v.push(DVec2::new(f(6)?, f(7)?));
        st.omega.push(f(8)?);
    }
    if states.iter().any(|s| s.x.len() != n) {
        return Err(usage(
            "RUN",
            &states_path,
            "one row per polygon in every snapshot",
        ));
    }
    Ok((sim, states))
}

/// Render the run's snapshots; returns the files written.
pub fn render(run: &Path, opts: &RenderOptions) -> Result<Vec<PathBuf>, RunError> {
    let (sim, states) = load(run)?;
    let mut written = Vec::new();
    if opts.frames {
        // Drawn into a temporary folder beside the run's own and swapped in
        // whole: `frames/` is the old set or the whole new one, never half.
        // Named as a file being written (`.NAME.part-PID`), so that one left
        // by a killed render is still the run folder's own (`foreign_entry`).
        let dir = run.join("frames");
        let tmp = run.join(format!(".frames.part-{}", std::process::id()));
        let drawn = (|| {
            std::fs::create_dir_all(&tmp)?;
            write_snapshot_images(&tmp, &sim, &states, opts.svg)?;
            // Snapshot images are named snapshot_NNNN; frames are frame_NNNN.
            let mut names = Vec::new();
            for n in 0..states.len() {
                for ext in ["png", "svg"] {
                    let from = tmp.join(format!("snapshot_{n:04}.{ext}"));
                    if from.exists() {
                        let name = format!("frame_{n:04}.{ext}");
                        std::fs::rename(&from, tmp.join(&name))?;
                        names.push(name);
                    }
                }
            }
            crate::files::swap_in(&tmp, &dir)?;
            Ok(names)
        })();
        if drawn.is_err() {
            let _ = std::fs::remove_dir_all(&tmp);
        }
        written.extend(drawn.map_err(io(&dir))?.into_iter().map(|n| dir.join(n)));
    }
    if opts.gif {
        let path = run.join("animation.gif");
        let gif_err = |e: gif::EncodingError| RunError::Io {
            path: path.clone(),
            source: std::io::Error::other(e),
        };
        // Encoded in memory, then written through a temporary name
        // (`files::write_atomic`).
        let mut enc: Option<gif::Encoder<Vec<u8>>> = None;
        for state in &states {
            let pm = snapshot_scene(&sim, state).to_pixmap();
            let (w, h) = (pm.width() as u16, pm.height() as u16);
            if enc.is_none() {
                let mut e = gif::Encoder::new(Vec::new(), w, h, &[]).map_err(gif_err)?;
                e.set_repeat(gif::Repeat::Infinite).map_err(gif_err)?;
                enc = Some(e);
            }
            // The background is opaque white, so premultiplied RGBA is plain RGBA.
            let mut rgba = pm.data().to_vec();
            let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 20);
            frame.delay = opts.gif_delay;
            enc.as_mut()
                .expect("encoder")
                .write_frame(&frame)
                .map_err(gif_err)?;
        }
        let bytes = match enc {
            Some(e) => e.into_inner().map_err(gif_err)?,
            None => Vec::new(),
        };
        crate::files::write_atomic(&path, &bytes).map_err(io(&path))?;
        written.push(path);
    }
    Ok(written)
}
