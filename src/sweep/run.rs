//! Running a sweep: every run of the grid (or of one shard) on a pool of threads, each into its
//! own folder, with the summary rewritten after every run.
//!
//! Layout of a sweep folder:
//!
//! ```text
//! sweep.json          what the folder holds: runner, grid, shard, run ids
//! summary.csv         one row per run and law, grid order (rewritten atomically after each run)
//! summary.json        the same rows as JSON
//! timing.json         wall times (not part of the summary, which has none)
//! runs/<id>/          a finished run: the runner's files, rows.csv, timing.json
//! runs/<id>.partial/  a run in flight, or one a kill interrupted (never counted as finished)
//! ```
//!
//! Crash safety: a run is written into `runs/<id>.partial/` and renamed to `runs/<id>/` only after
//! its `rows.csv` is written, and the summary files are replaced by rename, so a killed sweep
//! leaves finished runs whole and no unfinished folder under a finished name. The summary is
//! rewritten after each run is renamed, so at a kill it may lack the run(s) being recorded at
//! that instant (and `summary.json`, replaced just after `summary.csv`, one run more); their
//! rows are in their folders and a restart puts them back. Summaries over
//! [`SUMMARY_ALWAYS_BYTES`] are rewritten less often, at most about 5 % of the wall time (a
//! sweep of thousands of runs would otherwise spend its time rewriting them); the final one is
//! always written. Guarded against a killed process, not against power loss (nothing is
//! fsynced). One sweep process per folder at a time.

use super::grid::{RunSpec, SweepGrid};
use super::manifest::Manifest;
use super::progress::{Progress, Reporter};
use super::row::{RowStatus, SummaryRow};
use super::runner::Runner;
use super::shard::Shard;
use super::table::{ROWS_CSV, csv_text, read_rows, write_atomic, write_summary};
use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The folder holding one folder per run.
pub const RUNS_DIR: &str = "runs";
/// Suffix of a run folder in flight.
pub const PARTIAL_SUFFIX: &str = ".partial";
/// Wall times, in the sweep folder and in each run folder.
pub const TIMING_JSON: &str = "timing.json";

/// What a sweep did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// Runs in this sweep (or shard).
    pub runs: usize,
    /// Runs found complete in the folder and skipped.
    pub resumed: usize,
    /// Runs run now.
    pub ran: usize,
    /// Failed runs (id, message), grid order, resumed ones included.
    pub failed: Vec<(String, String)>,
    /// Runs whose walker fell (id, cause), grid order.
    pub fell: Vec<(String, String)>,
    /// Wall time of this invocation, s.
    pub wall_s: f64,
}

/// The folder of finished run `id`.
pub fn run_folder(out_dir: &Path, id: &str) -> PathBuf {
    out_dir.join(RUNS_DIR).join(id)
}

/// The folder of run `id` while in flight.
pub fn partial_folder(out_dir: &Path, id: &str) -> PathBuf {
    out_dir.join(RUNS_DIR).join(format!("{id}{PARTIAL_SUFFIX}"))
}

/// The rows of run `id` if its folder is complete: `runs/<id>/rows.csv` reads back, every row
/// is for `id`, and the run did not fail (failed runs are run again on resume). `None` otherwise.
pub fn complete_rows(out_dir: &Path, id: &str) -> Option<Vec<SummaryRow>> {
    let rows = read_rows(&run_folder(out_dir, id).join(ROWS_CSV)).ok()?;
    let ok = !rows.is_empty()
        && rows
            .iter()
            .all(|r| r.id == id && r.status != RowStatus::Failed);
    ok.then_some(rows)
}

fn io_error(file: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        file: file.to_path_buf(),
        source,
    }
}

fn remove_dir_if_present(dir: &Path) -> Result<()> {
    match std::fs::remove_dir_all(dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(io_error(dir)(e)),
        _ => Ok(()),
    }
}

/// Removes temporary files a killed sweep left in `out_dir` (`*.tmp-<pid>`, see
/// [`write_atomic`]); those inside run folders go with their `.partial` folder.
fn remove_stale_temporaries(out_dir: &Path) {
    let Ok(entries) = std::fs::read_dir(out_dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        if name.to_string_lossy().contains(".tmp-") && entry.path().is_file() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

fn wall_json(wall: Duration) -> String {
    serde_json::json!({ "wall_s": wall.as_secs_f64() }).to_string() + "\n"
}

fn read_wall(dir: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(TIMING_JSON)).ok()?;
    serde_json::from_str::<serde_json::Value>(&text).ok()?["wall_s"].as_f64()
}

/// Runs one spec into its partial folder, records its rows, and renames the folder finished.
fn run_one<R: Runner + ?Sized>(
    runner: &R,
    spec: &RunSpec,
    out_dir: &Path,
) -> Result<(Vec<SummaryRow>, Duration)> {
    let partial = partial_folder(out_dir, &spec.id);
    remove_dir_if_present(&partial)?;
    std::fs::create_dir_all(&partial).map_err(io_error(&partial))?;
    let start = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| runner.run(spec, &partial)));
    let wall = start.elapsed();
    let rows = match result {
        Ok(Ok(outcome)) => SummaryRow::of_outcome(spec, &outcome),
        Ok(Err(e)) => vec![SummaryRow::failed(spec, e.to_string())],
        Err(payload) => vec![SummaryRow::failed(
            spec,
            format!("panicked: {}", panic_message(&*payload)),
        )],
    };
    std::fs::create_dir_all(&partial).map_err(io_error(&partial))?;
    write_atomic(&partial.join(ROWS_CSV), &csv_text(&rows))?;
    write_atomic(&partial.join(TIMING_JSON), wall_json(wall).as_bytes())?;
    let done = run_folder(out_dir, &spec.id);
    remove_dir_if_present(&done)?;
    std::fs::rename(&partial, &done).map_err(io_error(&done))?;
    Ok((rows, wall))
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Summaries up to this size (bytes, CSV + JSON) are rewritten after every run.
pub const SUMMARY_ALWAYS_BYTES: usize = 1 << 20;
/// Larger ones are rewritten after a run only if at least this many times the last rewrite's
/// duration has passed since it, which keeps rewriting under about 5 % of the wall time.
pub const SUMMARY_PACING: u32 = 20;

struct State {
    records: BTreeMap<usize, Vec<SummaryRow>>,
    reporter: Reporter,
    error: Option<Error>,
    /// Size of the last summary written, bytes; its duration; when it ended; whether rows have
    /// been added since.
    last_bytes: usize,
    last_cost: Duration,
    last_end: Instant,
    dirty: bool,
}

impl State {
    /// Rewrites the summary if it is small or enough time has passed (see
    /// [`SUMMARY_ALWAYS_BYTES`]); always if `force`.
    fn write_summary(&mut self, out_dir: &Path, force: bool) -> Result<()> {
        let due = self.last_bytes <= SUMMARY_ALWAYS_BYTES
            || self.last_end.elapsed() >= self.last_cost * SUMMARY_PACING;
        if !(force || due) {
            self.dirty = true;
            return Ok(());
        }
        let start = Instant::now();
        self.last_bytes = write_summary(out_dir, self.records.values().flatten())?;
        self.last_end = Instant::now();
        self.last_cost = self.last_end - start;
        self.dirty = false;
        Ok(())
    }
}

/// Runs a sweep into `out_dir`: every run of `grid` (or of `shard`), `jobs` at a time on a
/// rayon pool, each into its own folder, rewriting `summary.csv` and `summary.json` after each
/// run (paced for very large summaries, see [`SUMMARY_ALWAYS_BYTES`]) from all rows so far, in
/// grid order (so the summary does not depend on completion order or
/// thread count).
///
/// **Resume:** runs whose folder is complete (see [`complete_rows`]) are skipped; failed runs and
/// `.partial` folders are run again. The folder's `sweep.json` must match (same runner
/// description, grid and shard), else [`Error::Argument`] for `out`.
///
/// The runner's inputs are checked first ([`Runner::check`]). A run that fails or panics is
/// recorded as failed and the sweep goes on; `Err` is returned only for bad arguments or inputs,
/// or when the sweep's own files cannot be written (runs in flight then
/// finish and are recorded; no new ones start).
pub fn run_sweep<R: Runner + ?Sized>(
    grid: &SweepGrid,
    runner: &R,
    out_dir: &Path,
    jobs: usize,
    shard: Option<Shard>,
    progress: Progress,
) -> Result<SweepReport> {
    let start = Instant::now();
    if jobs == 0 {
        return Err(Error::Argument {
            argument: "jobs".into(),
            value: "0".into(),
            reason: "must be at least 1".into(),
        });
    }
    let mine: Vec<RunSpec> = grid
        .runs()?
        .into_iter()
        .filter(|s| shard.is_none_or(|sh| sh.contains(s.index)))
        .collect();
    runner.check(&mine)?;
    claim_folder(grid, runner, out_dir, shard, &mine)?;
    let (records, mut walls, todo) = resume(out_dir, &mine);
    let resumed = mine.len() - todo.len();
    let mut state = State {
        records,
        reporter: Reporter::new(progress, mine.len(), resumed),
        error: None,
        last_bytes: 0,
        last_cost: Duration::ZERO,
        last_end: Instant::now(),
        dirty: false,
    };
    state.write_summary(out_dir, true)?;
    let (mut state, new_walls) = run_pool(runner, &todo, out_dir, jobs, state)?;
    state.reporter.close();
    if state.dirty {
        state.write_summary(out_dir, true)?;
    }
    let ran = new_walls.len();
    walls.extend(new_walls);
    let wall_s = start.elapsed().as_secs_f64();
    write_timing(out_dir, &mine, &walls, jobs, wall_s)?;
    if let Some(e) = state.error {
        return Err(e);
    }
    let (failed, fell) = failed_and_fell(&state.records);
    Ok(SweepReport {
        runs: mine.len(),
        resumed,
        ran,
        failed,
        fell,
        wall_s,
    })
}

/// Makes the folder and claims it for this sweep (see [`Manifest::claim`]).
fn claim_folder<R: Runner + ?Sized>(
    grid: &SweepGrid,
    runner: &R,
    out_dir: &Path,
    shard: Option<Shard>,
    mine: &[RunSpec],
) -> Result<()> {
    let runs_dir = out_dir.join(RUNS_DIR);
    std::fs::create_dir_all(&runs_dir).map_err(io_error(&runs_dir))?;
    remove_stale_temporaries(out_dir);
    Manifest {
        runner: runner.describe(),
        grid: grid.clone(),
        shard,
        runs: mine.iter().map(|s| s.id.clone()).collect(),
    }
    .claim(out_dir)
}

/// Wall time of a run, s, and whether it was resumed; by run index.
type Walls = BTreeMap<usize, (f64, bool)>;

/// The rows and wall times of the runs already complete in the folder, and the runs to do.
fn resume<'a>(
    out_dir: &Path,
    mine: &'a [RunSpec],
) -> (BTreeMap<usize, Vec<SummaryRow>>, Walls, Vec<&'a RunSpec>) {
    let mut records = BTreeMap::new();
    let mut walls = Walls::new();
    let mut todo = Vec::new();
    for spec in mine {
        match complete_rows(out_dir, &spec.id) {
            Some(r) => {
                records.insert(spec.index, r);
                if let Some(w) = read_wall(&run_folder(out_dir, &spec.id)) {
                    walls.insert(spec.index, (w, true));
                }
            }
            None => todo.push(spec),
        }
    }
    (records, walls, todo)
}

/// Runs `todo` on `jobs` threads, each taking the next run in grid order until none are left
/// (or an error stops them); returns the state and the new runs' wall times.
fn run_pool<R: Runner + ?Sized>(
    runner: &R,
    todo: &[&RunSpec],
    out_dir: &Path,
    jobs: usize,
    state: State,
) -> Result<(State, Walls)> {
    let state = Mutex::new(state);
    let new_walls = Mutex::new(Walls::new());
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("sweep-{i}"))
        .build()
        .map_err(|e| Error::Argument {
            argument: "jobs".into(),
            value: jobs.to_string(),
            reason: format!("cannot start that many threads: {e}"),
        })?;
    pool.broadcast(|_| {
        while !stop.load(Ordering::SeqCst) {
            let i = next.fetch_add(1, Ordering::SeqCst);
            let Some(spec) = todo.get(i) else { break };
            let outcome = run_one(runner, spec, out_dir).and_then(|(rows, wall)| {
                let status = rows[0].status.name();
                lock(&new_walls).insert(spec.index, (wall.as_secs_f64(), false));
                let mut s = lock(&state);
                s.records.insert(spec.index, rows);
                s.write_summary(out_dir, false)?;
                s.reporter.finished(&spec.id, status, wall);
                Ok(())
            });
            if let Err(e) = outcome {
                stop.store(true, Ordering::SeqCst);
                lock(&state).error.get_or_insert(e);
            }
        }
    });
    let state = state.into_inner().unwrap_or_else(|p| p.into_inner());
    let new_walls = new_walls.into_inner().unwrap_or_else(|p| p.into_inner());
    Ok((state, new_walls))
}

/// The failed and the fallen runs, (id, cause), grid order.
type Listed = Vec<(String, String)>;

fn failed_and_fell(records: &BTreeMap<usize, Vec<SummaryRow>>) -> (Listed, Listed) {
    let mut failed = Vec::new();
    let mut fell = Vec::new();
    for rows in records.values() {
        let first = &rows[0];
        let listed = (first.id.clone(), first.cause.clone());
        match first.status {
            RowStatus::Failed => failed.push(listed),
            RowStatus::Fell => fell.push(listed),
            _ => {}
        }
    }
    (failed, fell)
}

/// `timing.json`: this invocation's wall time, the threads, and each run's wall time (s).
fn write_timing(
    out_dir: &Path,
    mine: &[RunSpec],
    walls: &Walls,
    jobs: usize,
    wall_s: f64,
) -> Result<()> {
    let runs: Vec<serde_json::Value> = mine
        .iter()
        .filter_map(|s| {
            walls.get(&s.index).map(
                |(w, resumed)| serde_json::json!({ "id": s.id, "wall_s": w, "resumed": resumed }),
            )
        })
        .collect();
    let sum: f64 = walls.values().filter(|(_, r)| !r).map(|(w, _)| w).sum();
    let value = serde_json::json!({
        "jobs": jobs,
        "wall_s": wall_s,
        "sum_of_run_wall_s": sum,
        "runs": runs,
    });
    let text = serde_json::to_string_pretty(&value).expect("timing serialises") + "\n";
    write_atomic(&out_dir.join(TIMING_JSON), text.as_bytes())
}
