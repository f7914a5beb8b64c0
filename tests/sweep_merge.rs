//! Shards and `merge`: shards of a grid merged give the unsharded sweep's summary byte for byte;
//! a shard left out shows as missing rows; conflicting duplicates and mismatched grids are
//! errors that name the run and the files.

mod sweep_common;

use heelstrike::error::Error;
use heelstrike::sweep::{Progress, Shard, SweepGrid, merge, run_sweep};
use std::path::PathBuf;
use std::process::Command;
use sweep_common::{StandIn, TempDir, assert_same_summary, read, small_grid, temp_dir};

fn sharded(grid: &SweepGrid, n: usize, tag: &str) -> (TempDir, Vec<PathBuf>) {
    let root = temp_dir(tag);
    let shards = (1..=n)
        .map(|k| {
            let dir = root.join(format!("shard-{k}"));
            let report = run_sweep(
                grid,
                &StandIn::sleeping(1),
                &dir,
                1 + k % 2,
                Some(Shard::new(k, n).unwrap()),
                Progress::Quiet,
            )
            .unwrap();
            let expected = (0..grid.runs().unwrap().len())
                .filter(|i| i % n == k - 1)
                .count();
            assert_eq!(report.runs, expected);
            dir
        })
        .collect();
    (root, shards)
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let grid = small_grid();
    let whole = temp_dir("whole");
    run_sweep(
        &grid,
        &StandIn::sleeping(1),
        &whole,
        2,
        None,
        Progress::Quiet,
    )
    .unwrap();
    for n in [1, 3, 5, 20] {
        let (root, shards) = sharded(&grid, n, "shards");
        // Shards given in any order.
        let mut dirs = shards.clone();
        dirs.reverse();
        let out = root.join("all");
        let report = merge(&dirs, &out).unwrap();
        assert_eq!((report.runs, report.present), (16, 16));
        assert!(report.missing.is_empty());
        assert_same_summary(&whole, &out);
        // The same shard twice is a harmless duplicate; merging again into `out` is allowed.
        let mut twice = shards.clone();
        twice.push(shards[0].clone());
        let report = merge(&twice, &out).unwrap();
        assert!(report.identical_duplicates > 0);
        assert_same_summary(&whole, &out);
    }
}

#[test]
fn a_shard_left_out_is_listed_as_missing() {
    let grid = small_grid();
    let (root, shards) = sharded(&grid, 4, "missing");
    let out = root.join("all");
    let report = merge(&shards[..3], &out).unwrap();
    let expected: Vec<String> = grid
        .runs()
        .unwrap()
        .into_iter()
        .filter(|r| r.index % 4 == 3)
        .map(|r| r.id)
        .collect();
    assert_eq!(report.missing, expected);
    assert_eq!(report.present, 12);
    let mut reader = csv::Reader::from_path(out.join("summary.csv")).unwrap();
    let missing: Vec<String> = reader
        .records()
        .map(|r| r.unwrap())
        .filter(|r| &r[7] == "missing")
        .map(|r| r[0].to_string())
        .collect();
    assert_eq!(missing, expected);
    let provenance: serde_json::Value =
        serde_json::from_slice(&read(&out.join("merge.json"))).unwrap();
    assert_eq!(provenance["missing"].as_array().unwrap().len(), 4);
}

#[test]
fn conflicting_duplicates_and_other_grids_are_errors() {
    let grid = small_grid();
    let (root, shards) = sharded(&grid, 2, "conflict");
    // A copy of shard 1 with one number changed.
    let copy = root.join("shard-1-copy");
    std::fs::create_dir_all(&copy).unwrap();
    for name in ["sweep.json", "summary.csv"] {
        std::fs::copy(shards[0].join(name), copy.join(name)).unwrap();
    }
    let text = std::fs::read_to_string(copy.join("summary.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let id = lines[3].split(',').next().unwrap().to_string();
    lines[3] = lines[3].replacen(",5,", ",4,", 1);
    std::fs::write(copy.join("summary.csv"), lines.join("\n") + "\n").unwrap();
    let out = root.join("all");
    match merge(&[shards[0].clone(), shards[1].clone(), copy.clone()], &out) {
        Err(Error::Argument {
            argument, reason, ..
        }) => {
            assert_eq!(argument, "dirs");
            assert!(reason.contains(&id), "{reason}");
            assert!(reason.contains("shard-1-copy"), "{reason}");
        }
        other => panic!("expected a conflict, got {other:?}"),
    }
    assert!(
        !out.join("summary.csv").exists(),
        "nothing written on a conflict"
    );

    // A shard of another grid.
    let other_grid = SweepGrid {
        speeds_m_per_s: vec![1.0, 1.5],
        ..small_grid()
    };
    let other = root.join("other");
    run_sweep(
        &other_grid,
        &StandIn::default(),
        &other,
        1,
        Some(Shard::new(2, 2).unwrap()),
        Progress::Quiet,
    )
    .unwrap();
    match merge(&[shards[0].clone(), other], &out) {
        Err(Error::Invalid { field, .. }) => assert_eq!(field, "grid"),
        other => panic!("expected a grid mismatch, got {other:?}"),
    }
    match merge(&[], &out) {
        Err(Error::Argument { argument, .. }) => assert_eq!(argument, "dirs"),
        other => panic!("expected an argument error, got {other:?}"),
    }
}

/// The binary's `--shard` and `merge`, on the closed-form runner.
#[test]
fn binary_shards_and_merge() {
    let root = temp_dir("binary");
    let sweep = |extra: &[&str], out: &PathBuf| {
        let output = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "sweep",
                "--speeds",
                "1.0,1.2",
                "--belt-mass",
                "20",
                "--jobs",
                "2",
            ])
            .args(extra)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(output.status.success(), "{stderr}");
        assert!(stderr.contains("closed_form_only"), "{stderr}");
        stderr
    };
    let whole = root.join("whole");
    sweep(&[], &whole);
    let shards: Vec<PathBuf> = (1..=3).map(|k| root.join(format!("shard-{k}"))).collect();
    for (k, dir) in shards.iter().enumerate() {
        sweep(&["--shard", &format!("{}/3", k + 1)], dir);
    }
    let out = root.join("all");
    let output = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .arg("merge")
        .args(&shards)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_same_summary(&whole, &out);
    let text = String::from_utf8(read(&whole.join("summary.csv"))).unwrap();
    // 2 speeds × 3 surfaces × 5 laws, each labelled closed-form only.
    assert_eq!(text.lines().count(), 1 + 30);
    assert!(
        text.lines()
            .skip(1)
            .all(|l| l.contains(",closed_form_only,"))
    );
}
