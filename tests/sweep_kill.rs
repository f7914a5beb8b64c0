//! Killing a sweep mid-way (SIGKILL to the real binary): every finished run's folder and row are
//! intact, no unfinished run has a finished-looking folder, and a restart completes the sweep
//! with the summary of an uninterrupted one.
//!
//! Deterministic in what it checks, whatever the instant of the kill: the runs are slowed down
//! (`--delay-ms`, a testing knob that only sleeps) so the kill lands after a couple of runs have
//! finished and while others are in flight, and every assertion holds at any instant.

mod sweep_common;

use heelstrike::sweep::SummaryRow;
use heelstrike::sweep::table::read_rows;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use sweep_common::{assert_same_summary, temp_dir};

const ARGS: [&str; 6] = [
    "sweep",
    "--speeds",
    "0.8,1.0,1.2,1.4,1.6",
    "--surfaces",
    "ground,belt_kinematic",
    "--jobs=2",
];

fn sweep(out: &Path, delay_ms: u64) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(ARGS)
        .arg(format!("--delay-ms={delay_ms}"))
        .arg("--out")
        .arg(out)
        .stderr(Stdio::null())
        .spawn()
        .expect("start heelstrike")
}

/// Finished run folders (no `.partial` suffix), and the partial ones.
fn folders(out: &Path) -> (Vec<PathBuf>, Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(out.join("runs")) else {
        return (vec![], vec![]);
    };
    let mut all: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    all.sort();
    all.into_iter()
        .partition(|p| !p.to_string_lossy().ends_with(".partial"))
}

#[test]
fn a_killed_sweep_leaves_finished_runs_intact_and_resumes() {
    let root = temp_dir("kill");
    let out = root.join("killed");
    let mut child = sweep(&out, 150);
    let start = Instant::now();
    while folders(&out).0.len() < 2 {
        assert!(start.elapsed() < Duration::from_secs(60), "no run finished");
        assert!(
            child.try_wait().unwrap().is_none(),
            "sweep ended before the kill"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();

    let (finished, partial) = folders(&out);
    assert!(finished.len() < 10, "the kill came after the end");
    for dir in &finished {
        let id = dir.file_name().unwrap().to_string_lossy().into_owned();
        for name in ["rows.csv", "timing.json", "closed_form.json"] {
            assert!(dir.join(name).exists(), "{} lacks {name}", dir.display());
        }
        let rows = read_rows(&dir.join("rows.csv")).unwrap();
        assert_eq!(rows.len(), 5);
        assert!(rows.iter().all(|r| r.id == id));
    }
    // Whatever a partial folder holds, it is not under a finished name and not in the summary.
    let summary = read_rows(&out.join("summary.csv")).unwrap();
    let mut in_summary: Vec<String> = summary.iter().map(|r| r.id.clone()).collect();
    in_summary.dedup();
    for id in &in_summary {
        let dir = out.join("runs").join(id);
        assert!(
            finished.contains(&dir),
            "{id} is in the summary but not finished"
        );
        let rows = read_rows(&dir.join("rows.csv")).unwrap();
        let listed: Vec<&SummaryRow> = summary.iter().filter(|r| &r.id == id).collect();
        assert_eq!(
            listed,
            rows.iter().collect::<Vec<_>>(),
            "{id}: summary row != folder row"
        );
    }
    for p in &partial {
        let id = p
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replace(".partial", "");
        assert!(
            !in_summary.contains(&id),
            "{id} in flight but in the summary"
        );
    }
    // At most the runs being recorded at the kill (≤ jobs) are finished but not yet summarised.
    assert!(finished.len() - in_summary.len() <= 2);
    // summary.json is whole too; it is replaced just after summary.csv, so a kill between the
    // two leaves it at most one run behind.
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let mut in_json: Vec<String> = json
        .as_array()
        .unwrap()
        .iter()
        .map(|row| row["id"].as_str().unwrap().to_string())
        .collect();
    in_json.dedup();
    assert!(in_json.iter().all(|id| in_summary.contains(id)));
    assert!(in_summary.len() - in_json.len() <= 1);

    // Restart: completes, and the summary is that of an uninterrupted sweep.
    assert!(sweep(&out, 0).wait().unwrap().success());
    let (finished, partial) = folders(&out);
    assert_eq!((finished.len(), partial.len()), (10, 0));
    let fresh = root.join("fresh");
    assert!(sweep(&fresh, 0).wait().unwrap().success());
    assert_same_summary(&fresh, &out);
}
