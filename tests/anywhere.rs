//! The built binary runs its defaults from an empty folder (the built-in inputs), and its exit
//! codes say whether what was asked completed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh empty folder for one test.
fn empty_folder(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("heelstrike-anywhere-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the binary in `dir` with `args`.
fn heelstrike(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `impulse` of the built-in paper ground scenario, from an empty folder: the table of the
/// default body (its model found through the scenario's `../models/so2008.toml`).
#[test]
fn impulse_of_the_built_in_scenario_runs_from_an_empty_folder() {
    let dir = empty_folder("impulse");
    let o = heelstrike(&dir, &["impulse", "gaits/paper_ground.toml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("model so2008") && out.contains("external impulse"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 7 s walk from an empty folder (past the summary's 4 s start-up): built-in gait, body and
/// start posture, and the realism block from the built-in Winter reference (a missing file used
/// to drop it silently).
#[test]
fn simulate_runs_from_an_empty_folder_with_its_realism_block() {
    let dir = empty_folder("simulate");
    let o = heelstrike(&dir, &["simulate", "--duration", "7", "--no-mcap"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let run: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("output/simulate/run.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(run["status"], "completed");
    let realism = &run["realism"];
    assert!(realism["cycles"].as_u64().unwrap() >= 1, "{realism}");
    for joint in ["hip", "knee", "ankle"] {
        let r = realism["joints"][joint]["correlation"].as_f64().unwrap();
        assert!(r.is_finite() && r > 0.0, "{joint}: r = {r}");
    }
    assert!(!dir.join("output/simulate/run.mcap").exists(), "--no-mcap");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The main job's closed-form part, `figures` with the built-in scenarios, from an empty folder:
/// the closed-form figures are drawn and the walk figures skipped, saying why.
#[test]
fn closed_form_figures_run_from_an_empty_folder() {
    let dir = empty_folder("figures");
    let o = heelstrike(&dir, &["figures", "--out", "figs"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("skipped the walk figures"), "{err}");
    assert!(dir.join("figs/fig6_ellipsoids.png").is_file(), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A walk that does not complete (no friction: the walker falls) exits 3 and says so, its
/// records written.
#[test]
fn a_fallen_walk_exits_3() {
    let dir = empty_folder("fell");
    let o = heelstrike(
        &dir,
        &[
            "simulate",
            "--duration",
            "3",
            "--friction",
            "0",
            "--no-mcap",
        ],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("the walker fell at"), "{err}");
    assert!(dir.join("output/simulate/run.json").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A walking sweep with a missing gait file stops before any run (exit 1, naming the file)
/// and writes no sweep folder.
#[test]
fn a_sweep_checks_its_gait_before_any_run() {
    let dir = empty_folder("sweep-gait");
    let args = [
        "sweep",
        "--runner",
        "walk",
        "--gait",
        "nope.toml",
        "--speeds",
        "1.2",
    ];
    let o = heelstrike(&dir, &args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("nope.toml: cannot read"), "{err}");
    assert!(!dir.join("output/sweep").exists(), "no folder claimed");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `figures --walks` refuses a folder that does not exist and a closed-form sweep, naming what
/// is missing, and draws nothing.
#[test]
fn figures_refuse_walks_that_are_not_there() {
    let dir = empty_folder("walks");
    let o = heelstrike(&dir, &["figures", "--walks", "nope", "--out", "figs"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`walks` = nope: does not exist"),
        "{}",
        stderr(&o)
    );
    let sweep = [
        "sweep",
        "--speeds",
        "1.2",
        "--surfaces",
        "ground",
        "--out",
        "cf",
    ];
    assert!(heelstrike(&dir, &sweep).status.success());
    let o = heelstrike(&dir, &["figures", "--walks", "cf", "--out", "figs"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("a `closed_form` sweep, not walks"),
        "{}",
        stderr(&o)
    );
    assert!(!dir.join("figs").exists(), "nothing drawn");
    let _ = std::fs::remove_dir_all(&dir);
}

/// An output folder under a file is refused naming the file; `winter-model --out` says what it
/// wrote.
#[test]
fn output_paths_are_named() {
    let dir = empty_folder("out");
    std::fs::write(dir.join("f"), "").unwrap();
    let o = heelstrike(&dir, &["sweep", "--speeds", "1.2", "--out", "f/x"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("f is a file, not a folder"),
        "{}",
        stderr(&o)
    );
    let args = [
        "winter-model",
        "--height",
        "1.8",
        "--mass",
        "80",
        "--out",
        "m.toml",
    ];
    let o = heelstrike(&dir, &args);
    assert!(o.status.success());
    assert!(stderr(&o).contains("wrote m.toml"), "{}", stderr(&o));
    assert!(dir.join("m.toml").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A walking sweep resumed with `--no-mcap` is the same sweep (its runs are kept), and its new
/// runs have no log; a sweep of the same grid on an edited gait replaces the old runs.
#[test]
fn no_mcap_keeps_the_sweep_and_an_edited_gait_replaces_it() {
    let dir = empty_folder("replace");
    let base = [
        "sweep",
        "--runner",
        "walk",
        "--surfaces",
        "ground",
        "--duration",
        "1",
    ];
    let with = |extra: &[&'static str]| [&base[..], extra].concat();
    let o = heelstrike(&dir, &with(&["--speeds", "1.2"]));
    assert!(o.status.success(), "{}", stderr(&o));
    let first = dir.join("output/sweep/runs/ground-v1.20-e0.80");
    assert!(first.join("run.mcap").is_file());
    let o = heelstrike(&dir, &with(&["--speeds", "1.2", "--no-mcap"]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 resumed"), "{}", stderr(&o));
    assert!(first.join("run.mcap").is_file(), "resumed, not re-run");
    std::fs::create_dir_all(dir.join("gaits")).unwrap();
    let gait = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/walk.toml"));
    std::fs::write(
        dir.join("gaits/walk.toml"),
        format!("# edited\n{}", gait.unwrap()),
    )
    .unwrap();
    let o = heelstrike(&dir, &with(&["--speeds", "1.2", "--no-mcap"]));
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("replacing them") && err.contains("deleted"),
        "{err}"
    );
    assert!(!first.join("run.mcap").exists(), "re-run without a log");
    assert!(first.join("rows.csv").is_file());
    assert!(!dir.join("output/sweep.replaced-1").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
