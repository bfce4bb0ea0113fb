//! Crash-safe files: every file and folder brittle writes goes through a
//! temporary name, is flushed to the disk and renamed, so that after a crash
//! or a power loss the old file (or folder) or the whole new one is there,
//! never half of one. Run folders' own names and locks are [`crate::run`]'s.

use std::io;
use std::path::Path;

/// Write a file through a temporary name beside it (`.NAME.part-PID`, so
/// that two processes never share one, and not the `.NAME.tmp-PID` of a run
/// folder being written), flushed to the disk, then renamed
/// and the folder flushed: after a crash or a power loss `path` is the old
/// file or the whole new one. The temporary is removed if anything fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.part-{}", std::process::id()));
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        io::Write::write_all(&mut f, bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written?;
    sync_dir(parent_of(path))
}

/// The folder `path` lies in ("." for a bare name).
pub fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Flush a folder's entries (names, renames) to the disk.
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    std::fs::File::open(dir)?.sync_all()
}

/// Flush every file and folder under `dir` (and `dir` itself) to the disk,
/// before `dir` is renamed to its final name.
pub fn sync_tree(dir: &Path) -> io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            sync_tree(&path)?;
        } else {
            std::fs::File::open(&path)?.sync_all()?;
        }
    }
    sync_dir(dir)
}

/// Put the finished folder `tmp` (flushed first, [`sync_tree`]) in place of
/// the existing folder `out`: `out` renamed aside, `tmp` renamed in, the
/// old one deleted, so that at every moment `out` is one whole folder.
pub fn swap_in(tmp: &Path, out: &Path) -> io::Result<()> {
    let name = out
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let aside = out.with_file_name(format!(".{name}.old-{}", std::process::id()));
    sync_tree(tmp)?;
    if out.exists() && !out.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::AlreadyExists,
            format!("{} is a file, not a folder to replace", out.display()),
        ));
    }
    let existed = out.exists();
    if existed {
        std::fs::rename(out, &aside)?;
    }
    std::fs::rename(tmp, out)?;
    sync_dir(parent_of(out))?;
    if existed {
        std::fs::remove_dir_all(&aside)?;
    }
    Ok(())
}
