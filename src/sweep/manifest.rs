//! `sweep.json`: what a sweep folder holds (runner, grid, shard), so that a restart resumes only
//! the same sweep and `merge` joins only shards of one grid.

use super::grid::SweepGrid;
use super::shard::Shard;
use crate::error::{Error, Result, read_text};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The manifest's file name, in the sweep folder.
pub const MANIFEST: &str = "sweep.json";

/// What a sweep folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The runner's [`super::Runner::describe`].
    pub runner: String,
    /// The whole grid (all shards).
    pub grid: SweepGrid,
    /// The shard this folder runs; `None` for the whole grid (or a merge).
    pub shard: Option<Shard>,
    /// Ids of the runs this folder is for, in grid order.
    pub runs: Vec<String>,
}

impl Manifest {
    /// The manifest as written (pretty JSON, newline-terminated).
    pub fn text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serialises") + "\n"
    }

    /// Reads `dir/sweep.json`.
    pub fn load(dir: &Path) -> Result<Manifest> {
        let file = dir.join(MANIFEST);
        if !file.is_file() {
            return Err(Error::Parse {
                file: dir.to_path_buf(),
                message: format!("not a sweep folder (no {MANIFEST})"),
            });
        }
        let text = read_text(&file)?;
        serde_json::from_str(&text).map_err(|e| Error::Parse {
            file,
            message: e.to_string(),
        })
    }

    /// Writes `dir/sweep.json`, or, if the folder already has one, checks that it is this one
    /// (a folder holds one sweep; a restart with the same arguments resumes it).
    pub fn claim(&self, dir: &Path) -> Result<()> {
        let file = dir.join(MANIFEST);
        let text = self.text();
        match std::fs::read_to_string(&file) {
            Ok(existing) if existing == text => Ok(()),
            Ok(_) => Err(Error::Argument {
                argument: "out".into(),
                value: dir.display().to_string(),
                reason: format!(
                    "holds another sweep (a different runner, grid or shard: see {}); \
                     use another folder, or the same arguments to resume it",
                    file.display()
                ),
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                super::table::write_atomic(&file, text.as_bytes())
            }
            Err(source) => Err(Error::Read { file, source }),
        }
    }
}

/// Whether a sweep folder of other inputs is moved aside and kept, or replaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Superseded {
    /// Moved to `<out>.replaced-<k>` and deleted by [`remove_replaced`] once the new sweep has
    /// finished (so a killed run loses nothing the restart needs: the new runs resume in `out`).
    Replace,
    /// Moved to `<out>.superseded-<k>` and kept (`--keep-superseded`).
    Keep,
}

/// Before a sweep into `out`: if `out` holds a sweep that `is_superseded` (given its manifest,
/// `None` when unreadable), moves it aside as `policy` says and tells stderr. Returns where it
/// went; `None` if `out` holds no sweep, or one that is not superseded.
pub fn set_aside(
    out: &Path,
    is_superseded: impl Fn(Option<&Manifest>) -> bool,
    policy: Superseded,
) -> Result<Option<std::path::PathBuf>> {
    if !out.join(MANIFEST).exists() || !is_superseded(Manifest::load(out).ok().as_ref()) {
        return Ok(None);
    }
    let name = out
        .file_name()
        .map_or_else(|| "sweep".into(), |n| n.to_string_lossy().into_owned());
    let kind = match policy {
        Superseded::Replace => "replaced",
        Superseded::Keep => "superseded",
    };
    let aside = (1..)
        .map(|k| out.with_file_name(format!("{name}.{kind}-{k}")))
        .find(|p| !p.exists())
        .expect("a free name");
    std::fs::rename(out, &aside).map_err(|source| Error::Write {
        file: aside.clone(),
        source,
    })?;
    match policy {
        Superseded::Replace => eprintln!(
            "{} held runs of another version or other inputs: replacing them (moved to {}, \
             deleted once the new runs have finished; --keep-superseded keeps them)",
            out.display(),
            aside.display()
        ),
        Superseded::Keep => eprintln!(
            "{} held runs of another version or other inputs: moved to {} (kept)",
            out.display(),
            aside.display()
        ),
    }
    Ok(Some(aside))
}

/// After a sweep into `out` has finished: deletes the `<out>.replaced-<k>` folders that
/// [`set_aside`] left (this invocation's, or a killed one's), telling stderr.
pub fn remove_replaced(out: &Path) -> Result<()> {
    let (Some(parent), Some(name)) = (out.parent(), out.file_name()) else {
        return Ok(());
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let prefix = format!("{}.replaced-", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(parent) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name().to_string_lossy().into_owned();
        let replaced = file_name
            .strip_prefix(&prefix)
            .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
        if replaced && entry.path().is_dir() {
            std::fs::remove_dir_all(entry.path()).map_err(|source| Error::Write {
                file: entry.path(),
                source,
            })?;
            eprintln!("deleted {} (replaced runs)", entry.path().display());
        }
    }
    Ok(())
}
