//! `merge`: joins the summaries of shard folders (or any sweep folders of one grid) into one,
//! byte-for-byte the summary the unsharded sweep writes.

use super::grid::{RunSpec, SweepGrid};
use super::manifest::{MANIFEST, Manifest};
use super::row::{RowStatus, SummaryRow};
use super::table::{SUMMARY_CSV, read_rows, write_atomic, write_summary};
use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Provenance of a merge, in the output folder.
pub const MERGE_JSON: &str = "merge.json";

/// The `cause` of a run that is in the grid but in none of the merged folders.
pub const MISSING_NOTE: &str = "in none of the merged folders";

/// What a merge found.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Runs in the grid.
    pub runs: usize,
    /// Runs found in some folder.
    pub present: usize,
    /// Ids of the runs found in none (listed in the summary with status `missing`), grid order.
    pub missing: Vec<String>,
    /// Runs found in more than one folder with identical rows (kept once).
    pub identical_duplicates: usize,
}

/// Whether two runs' rows have the same cells (numbers compared as written, so `-0` ≠ `0`).
fn same_cells(a: &[SummaryRow], b: &[SummaryRow]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.record() == y.record())
}

fn grid_text(grid: &SweepGrid) -> String {
    serde_json::to_string(grid).expect("a grid serialises")
}

/// Merges the sweep folders `dirs` into `out`: reads each folder's `sweep.json` (all must have the
/// same runner and grid) and `summary.csv`, and writes `out/summary.csv`, `summary.json`,
/// `sweep.json` (shard: none) and `merge.json` (where each run came from).
///
/// A run found in several folders with identical rows is kept once; with different rows it is a
/// conflict, and the merge fails naming every conflicting run and both files, writing nothing. A
/// run found in no folder gets one row with status `missing`. Only `summary.csv` is read: resume a
/// killed shard before merging it. Run folders are not copied (`merge.json` says where they are).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeReport> {
    let Some(first) = dirs.first() else {
        return Err(Error::Argument {
            argument: "dirs".into(),
            value: "(none)".into(),
            reason: "name at least one sweep folder to merge".into(),
        });
    };
    let reference = Manifest::load(first)?;
    check_out_is_new(dirs, out)?;
    let runs = reference.grid.runs()?;
    let index: BTreeMap<&str, usize> = runs.iter().map(|s| (s.id.as_str(), s.index)).collect();
    let mut found = Found::default();
    for dir in dirs {
        check_same_sweep(dir, first, &reference)?;
        found.add(dir, rows_by_run(dir, &index)?, &runs);
    }
    if !found.conflicts.is_empty() {
        return Err(conflict_error(dirs, &found.conflicts));
    }
    let (records, missing, sources) = assemble(&runs, &found);
    write_merged(out, &reference, &runs, &records)?;
    let provenance = serde_json::json!({
        "merged": dirs,
        "runs": sources,
        "missing": missing,
        "identical_duplicates": found.identical,
    });
    let text = serde_json::to_string_pretty(&provenance).expect("provenance serialises") + "\n";
    write_atomic(&out.join(MERGE_JSON), text.as_bytes())?;
    Ok(MergeReport {
        runs: runs.len(),
        present: found.rows.len(),
        missing,
        identical_duplicates: found.identical,
    })
}

/// `out` must not be one of the folders merged.
fn check_out_is_new(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let out_canonical = std::fs::canonicalize(out).ok();
    for dir in dirs {
        if out_canonical.is_some() && std::fs::canonicalize(dir).ok() == out_canonical {
            return Err(Error::Argument {
                argument: "out".into(),
                value: out.display().to_string(),
                reason: "is also one of the folders to merge; merge into a new folder".into(),
            });
        }
    }
    Ok(())
}

/// `dir`'s manifest has the runner and grid of `reference` (read from `first`).
fn check_same_sweep(dir: &Path, first: &Path, reference: &Manifest) -> Result<()> {
    let manifest = Manifest::load(dir)?;
    let file = dir.join(MANIFEST);
    if manifest.runner != reference.runner {
        return Err(Error::invalid(
            &file,
            "runner",
            format!("\"{}\"", manifest.runner),
            format!(
                "differs from {}: \"{}\"",
                first.join(MANIFEST).display(),
                reference.runner
            ),
        ));
    }
    if grid_text(&manifest.grid) != grid_text(&reference.grid) {
        return Err(Error::invalid(
            &file,
            "grid",
            grid_text(&manifest.grid),
            format!(
                "differs from {}: {}",
                first.join(MANIFEST).display(),
                grid_text(&reference.grid)
            ),
        ));
    }
    Ok(())
}

/// The rows of `dir`'s summary, by run index (`index`: id → index); every row must be of a run
/// of the grid.
fn rows_by_run(
    dir: &Path,
    index: &BTreeMap<&str, usize>,
) -> Result<BTreeMap<usize, Vec<SummaryRow>>> {
    let summary = dir.join(SUMMARY_CSV);
    let mut by_run: BTreeMap<usize, Vec<SummaryRow>> = BTreeMap::new();
    for row in read_rows(&summary)? {
        let Some(&i) = index.get(row.id.as_str()) else {
            return Err(Error::invalid(
                &summary,
                "id",
                &row.id,
                format!("not a run of the grid in {}", dir.join(MANIFEST).display()),
            ));
        };
        by_run.entry(i).or_default().push(row);
    }
    Ok(by_run)
}

/// The rows found so far: per run, its rows and the folder they came from.
#[derive(Default)]
struct Found<'a> {
    rows: BTreeMap<usize, (Vec<SummaryRow>, &'a PathBuf)>,
    /// Runs with different rows in two folders: `id (file vs file)`.
    conflicts: Vec<String>,
    /// Runs found again with the same rows.
    identical: usize,
}

impl<'a> Found<'a> {
    fn add(
        &mut self,
        dir: &'a PathBuf,
        by_run: BTreeMap<usize, Vec<SummaryRow>>,
        runs: &[RunSpec],
    ) {
        for (i, rows) in by_run {
            match self.rows.get(&i) {
                None => {
                    self.rows.insert(i, (rows, dir));
                }
                Some((existing, _)) if same_cells(existing, &rows) => self.identical += 1,
                Some((_, other)) => self.conflicts.push(format!(
                    "{} ({} vs {})",
                    runs[i].id,
                    other.join(SUMMARY_CSV).display(),
                    dir.join(SUMMARY_CSV).display()
                )),
            }
        }
    }
}

fn conflict_error(dirs: &[PathBuf], conflicts: &[String]) -> Error {
    Error::Argument {
        argument: "dirs".into(),
        value: dirs
            .iter()
            .map(|d| d.display().to_string())
            .collect::<Vec<_>>()
            .join(" "),
        reason: format!(
            "{} run(s) have different rows in two folders: {}; nothing written",
            conflicts.len(),
            conflicts.join("; ")
        ),
    }
}

/// The merged rows in grid order (a `missing` row for a run found nowhere), the missing ids, and
/// where each found run came from.
fn assemble(
    runs: &[RunSpec],
    found: &Found,
) -> (Vec<SummaryRow>, Vec<String>, Vec<serde_json::Value>) {
    let mut records: Vec<SummaryRow> = Vec::new();
    let mut missing = Vec::new();
    let mut sources = Vec::new();
    for spec in runs {
        match found.rows.get(&spec.index) {
            Some((rows, dir)) => {
                records.extend(rows.iter().cloned());
                sources.push(serde_json::json!({
                    "id": spec.id,
                    "folder": dir.join(super::run::RUNS_DIR).join(&spec.id),
                }));
            }
            None => {
                records.push(SummaryRow::bare(spec, RowStatus::Missing, MISSING_NOTE));
                missing.push(spec.id.clone());
            }
        }
    }
    (records, missing, sources)
}

/// The merged folder's `sweep.json` (whole grid, no shard) and summary.
fn write_merged(
    out: &Path,
    reference: &Manifest,
    runs: &[RunSpec],
    records: &[SummaryRow],
) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|source| Error::Write {
        file: out.to_path_buf(),
        source,
    })?;
    Manifest {
        runner: reference.runner.clone(),
        grid: reference.grid.clone(),
        shard: None,
        runs: runs.iter().map(|s| s.id.clone()).collect(),
    }
    .claim(out)?;
    write_summary(out, records.iter())?;
    Ok(())
}
