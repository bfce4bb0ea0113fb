//! Exact checkpoint/restart of a run (issue 22).
//!
//! With `checkpoint_every` ([`RunOptions`], `brittle run --checkpoint-every
//! DT`), a run writes the whole of its changing state every DT of simulated
//! time to [`FILE`] in its temporary folder `.NAME.tmp-PID/`, atomically (a
//! temporary name, fsync, rename). If the process dies, the next run of NAME
//! (the same `brittle run`, a sweep resuming, or `brittle run --resume`)
//! finds that dead temporary, takes it over and goes on from the
//! checkpoint. The finished folder is byte-identical to that of a run never
//! interrupted, on any number of threads, but for the wall-clock fields of
//! summary.json (`wall_seconds` is the sum over the pieces, and the rate
//! follows it).
//!
//! What is saved: the simulation's changing state ([`SavedSim`]: the Gear
//! derivatives, the beams' states and the break log, the neighbour list
//! and the energy ledger), the snapshots taken so far and the snapshot
//! schedule, the resolved configuration and the output options. The rest is
//! rebuilt from the configuration, which fixes it bit for bit.
//!
//! The file is [`Header`] then [`Checkpoint`], each in postcard's stable
//! binary format (f64 as its 8 bytes). The header holds the format version
//! and the arithmetic fingerprint of the build ([`crate::fingerprint`]): a
//! checkpoint is taken up only by a build that computes exactly like the one
//! that wrote it, and only by a run of the same configuration and outputs.

use crate::config::{Config, ConfigError};
use crate::error::RunError;
use crate::files::write_atomic;
use crate::options::{RunOptions, Schedule};
use crate::sim::{SavedSim, Simulation, State};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The checkpoint's name in a run's temporary folder.
pub const FILE: &str = ".checkpoint";

/// The version of the file's layout; a file of another is refused. Any
/// change to what [`Checkpoint`] serialises (its fields, or those of
/// [`SavedSim`], [`State`], [`RunOptions`], [`Schedule`] and what they hold)
/// must raise it: `tests::the_layout_is_pinned` fails until it is. Formats 1
/// (before the crack-path options), 2 (before the plate's force record), 3
/// (before the integrator was recorded), 4 (before the platens' force
/// record and work) and 5 (before their energy samples: a development
/// build's, never released) are refused.
pub const FORMAT: u32 = 6;

/// What says whether this build may go on from a checkpoint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`FORMAT`] of the build that wrote it.
    pub format: u32,
    /// The version of the build that wrote it.
    pub version: String,
    /// Its arithmetic fingerprint for the run's configuration.
    pub arithmetic: String,
}

impl Header {
    /// This build's header for runs of `cfg` (costs a short reference run,
    /// ~0.2 s: [`crate::fingerprint::arithmetic`]).
    pub fn of(cfg: &Config) -> Result<Header, ConfigError> {
        Ok(Header {
            format: FORMAT,
            version: crate::VERSION.into(),
            arithmetic: crate::fingerprint::arithmetic(cfg)?,
        })
    }

    /// Why a checkpoint of this header's format is refused, if it is not
    /// this build's [`FORMAT`] (empty otherwise).
    pub fn format_refusal(&self) -> String {
        if self.format == FORMAT {
            return String::new();
        }
        format!(
            "its format is {}, this build reads format {FORMAT}",
            self.format
        )
    }

    /// Why this build (header `mine`) may not go on from a checkpoint with
    /// this header, if it may not.
    pub fn refusal(&self, mine: &Header) -> Option<String> {
        if self.format != mine.format {
            return Some(self.format_refusal());
        }
        (self.arithmetic != mine.arithmetic).then(|| {
            format!(
                "it was written by a build with arithmetic fingerprint {} (brittle {}), and \
                 this build's is {}: it would not go on bit for bit",
                self.arithmetic, self.version, mine.arithmetic
            )
        })
    }
}

/// A run at one moment: all it needs to go on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The resolved configuration (TOML, as in config.toml).
    pub config: String,
    /// The output options ([`RunOptions::outputs`]).
    pub outputs: RunOptions,
    /// The simulation's changing state.
    pub sim: SavedSim,
    /// The snapshots taken so far.
    pub states: Vec<State>,
    /// The snapshot schedule.
    pub schedule: Schedule,
    /// Simulated time of the next checkpoint (s).
    pub next_at: f64,
    /// The interval between checkpoints (s), which `brittle run --resume`
    /// keeps unless told another.
    pub every: f64,
    /// Wall-clock time of the run so far (s).
    pub wall_seconds: f64,
}

impl Checkpoint {
    /// The configuration it was taken from.
    pub fn config(&self) -> Result<Config, Unusable> {
        Config::from_written_toml(&self.config).map_err(Unusable::Config)
    }

    /// The simulation it holds, ready for its next step.
    pub fn simulation(&self) -> Result<Simulation, Unusable> {
        Ok(Simulation::resume(&self.config()?, self.sim.clone())?)
    }
}

/// Why a checkpoint that was read cannot be resumed.
#[derive(Debug, thiserror::Error)]
pub enum Unusable {
    /// Its configuration does not parse.
    #[error("its configuration: {0}")]
    Config(toml::de::Error),
    /// Its state does not go on under its configuration.
    #[error(transparent)]
    Resume(#[from] brittle_core::sim::ResumeError),
}

/// Write `ck` with `header` to `dir/`[`FILE`], atomically.
pub fn write(dir: &Path, header: &Header, ck: &Checkpoint) -> std::io::Result<()> {
    let mut bytes = postcard::to_stdvec(header).map_err(std::io::Error::other)?;
    bytes.extend(postcard::to_stdvec(ck).map_err(std::io::Error::other)?);
    write_atomic(&dir.join(FILE), &bytes)
}

/// The header of the checkpoint `path`, and its body if its format is this
/// build's ([`FORMAT`]; another format's body is not decoded).
/// A file that cannot be read is [`RunError::Read`], one that is not a
/// checkpoint [`RunError::Corrupt`].
pub fn read(path: &Path) -> Result<(Header, Option<Checkpoint>), RunError> {
    let bytes = std::fs::read(path).map_err(|source| RunError::Read {
        path: path.into(),
        source,
    })?;
    let corrupt = |why: String| RunError::Corrupt {
        path: path.into(),
        line: None,
        why: format!("not a readable checkpoint: {why}"),
    };
    let (header, rest) = postcard::take_from_bytes::<Header>(&bytes)
        .map_err(|e| corrupt(format!("its header does not decode ({e})")))?;
    if header.format != FORMAT {
        return Ok((header, None));
    }
    let (ck, tail) = postcard::take_from_bytes::<Checkpoint>(rest)
        .map_err(|e| corrupt(format!("its state does not decode ({e})")))?;
    if !tail.is_empty() {
        return Err(corrupt(format!("{} bytes after its end", tail.len())));
    }
    Ok((header, Some(ck)))
}

/// A checkpoint file as read: its header, and its body if of this format.
pub type Read = Result<(Header, Option<Checkpoint>), RunError>;

/// The dead temporaries of run folder `name` in `parent` that hold a
/// checkpoint, newest state first (most steps; unreadable ones last). The
/// caller holds NAME's lock, so their writers are dead.
pub fn candidates(parent: &Path, name: &str) -> std::io::Result<Vec<(PathBuf, Read)>> {
    let prefix = format!(".{name}.tmp-");
    let mut found = Vec::new();
    if !parent.is_dir() {
        return Ok(found);
    }
    for entry in std::fs::read_dir(parent)? {
        let entry = entry?;
        let file = entry.path().join(FILE);
        if entry.file_name().to_string_lossy().starts_with(&prefix) && file.is_file() {
            found.push((entry.path(), read(&file)));
        }
    }
    let steps = |r: &Read| match r {
        Ok((_, Some(ck))) => ck.sim.steps as i128,
        Ok((_, None)) => -1,
        Err(_) => -2,
    };
    found.sort_by(|a, b| steps(&b.1).cmp(&steps(&a.1)).then(a.0.cmp(&b.0)));
    Ok(found)
}

/// Remove what a killed writer left of checkpoints in `dir`: the partial
/// files of [`write()`] (`..checkpoint.part-PID`), and with `all` the
/// checkpoint itself.
pub fn remove(dir: &Path, all: bool) -> std::io::Result<()> {
    let partial = format!(".{FILE}.part-");
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with(&partial) || (all && name == FILE) {
            std::fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}

/// Whether `dir` holds a checkpoint.
pub fn has_checkpoint(dir: &Path) -> bool {
    dir.join(FILE).is_file()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::BreakMode;
    use crate::sim::{BreakEvent, Ledger};
    use glam::DVec2;

    /// A checkpoint of hand-made values: its bytes depend on the layout
    /// only, not on the physics.
    fn example() -> Checkpoint {
        let opts = RunOptions {
            snapshots: vec![1e-3],
            ..RunOptions::default()
        };
        Checkpoint {
            config: "seed = 1\n".into(),
            outputs: opts.outputs(),
            sim: SavedSim {
                integrator: crate::config::Integrator::Verlet,
                r: std::array::from_fn(|d| vec![d as f64, 0.5]),
                intact: vec![true, false],
                time: 2e-6,
                steps: 2,
                breaks: vec![BreakEvent {
                    beam: 1,
                    time: 1e-6,
                    strain: 0.03,
                    theta: 0.01,
                    mode: BreakMode::Bending,
                    energy: 7.0,
                }],
                ledger: Ledger::default(),
                anchor: vec![DVec2::new(1.0, 2.0)],
                pairs: vec![(0, 1)],
                builds: 1,
                plate_force: vec![crate::loading::plate::PlateForce {
                    time: 1e-6,
                    force: 2.5e7,
                    contacts: 3,
                }],
                platen_force: vec![crate::loading::platens::PlatenForce {
                    time: 2e-6,
                    left: 1.5e7,
                    right: 1.25e7,
                    contacts: 4,
                }],
                platen_energy: vec![crate::loading::platens::PlatenEnergy {
                    time: 2e-6,
                    kinetic: 3.0,
                    elastic: 40.0,
                }],
            },
            states: vec![],
            schedule: opts.schedule(1e-6),
            next_at: 4e-6,
            every: 2e-6,
            wall_seconds: 0.25,
        }
    }

    #[test]
    fn the_layout_is_pinned() {
        let bytes = postcard::to_stdvec(&example()).unwrap();
        // FNV-1a of the bytes: a changed layout changes it. If this fails,
        // raise FORMAT (old checkpoints are then refused by name rather
        // than misread) and put the new hash and format here.
        let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
        assert_eq!(
            (FORMAT, bytes.len(), hash),
            (6, 423, 0x7a1f_a5c9_1e4e_ccda),
            "{hash:#x}"
        );
    }

    #[test]
    fn a_checkpoint_reads_back_as_written() {
        let dir = tempfile::tempdir().unwrap();
        let header = Header {
            format: FORMAT,
            version: "x".into(),
            arithmetic: "0000000000000000".into(),
        };
        write(dir.path(), &header, &example()).unwrap();
        let (h, ck) = read(&dir.path().join(FILE)).unwrap();
        assert_eq!((h, ck), (header, Some(example())));
        assert!(has_checkpoint(dir.path()));
        remove(dir.path(), true).unwrap();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
