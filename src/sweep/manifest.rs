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
