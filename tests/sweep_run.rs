//! Running sweeps with stand-in runners: bit-identical summaries whatever the thread count,
//! failed and panicking runs recorded while the others complete, `.partial` folders never taken
//! as finished, resume, the CSV and JSON readable with their documented columns, and the
//! parallel overhead.

mod sweep_common;

use heelstrike::error::Error;
use heelstrike::impulse::JOINTS;
use heelstrike::sweep::row::{RowStatus, SummaryRow};
use heelstrike::sweep::{Progress, Stat, run_sweep};
use std::path::Path;
use sweep_common::{StandIn, assert_same_summary, read, samples, small_grid, temp_dir};

/// The columns as docs/sweeps.md documents them.
fn documented_columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "id",
        "surface",
        "speed_m_per_s",
        "belt_mass_kg",
        "restitution",
        "duration_s",
        "law",
        "status",
        "cause",
        "fall_time_s",
        "strikes",
    ]
    .map(String::from)
    .to_vec();
    for site in [
        "external",
        "external_normal",
        "external_tangential",
        "support_contact",
        "support_ankle",
        "support_knee",
        "support_hip",
        "front_hip",
        "front_knee",
        "front_ankle",
    ] {
        c.push(format!("{site}_mean_n_s"));
        c.push(format!("{site}_std_n_s"));
    }
    for name in [
        "heel_error_max_fraction",
        "start_up_strikes",
        "external_right_median_n_s",
        "external_left_median_n_s",
        "external_asymmetry_fraction",
    ] {
        c.push(name.into());
    }
    c
}

fn csv_rows(dir: &Path) -> Vec<csv::StringRecord> {
    let mut reader = csv::Reader::from_path(dir.join("summary.csv")).expect("summary.csv");
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, documented_columns());
    assert_eq!(heelstrike::sweep::row::header(), documented_columns());
    let records: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("a CSV row")).collect();
    // The typed row's id, status and cause are the cells under those names.
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    for record in &records {
        let cells: Vec<String> = record.iter().map(String::from).collect();
        let row = SummaryRow::from_record(Path::new("summary.csv"), &cells).unwrap();
        assert_eq!(row.id, cells[at("id")]);
        assert_eq!(row.status.name(), cells[at("status")]);
        assert_eq!(row.cause, cells[at("cause")]);
        assert_eq!(row.record(), cells);
    }
    records
}

fn run_dirs(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn summary_is_bit_identical_for_one_and_two_threads() {
    let grid = small_grid();
    let (a, b) = (temp_dir("jobs1"), temp_dir("jobs2"));
    let ra = run_sweep(&grid, &StandIn::sleeping(2), &a, 1, None, Progress::Quiet).unwrap();
    let rb = run_sweep(&grid, &StandIn::sleeping(2), &b, 2, None, Progress::Quiet).unwrap();
    assert_eq!((ra.runs, ra.ran, ra.resumed), (16, 16, 0));
    assert_eq!((rb.runs, rb.ran, rb.resumed), (16, 16, 0));
    assert_same_summary(&a, &b);
    assert_eq!(run_dirs(&a), run_dirs(&b));
    assert_eq!(run_dirs(&a).len(), 16);
    // Grid order: rows come run by run in the grid's order, laws in the runner's order.
    let ids: Vec<String> = grid.runs().unwrap().into_iter().map(|r| r.id).collect();
    let rows = csv_rows(&a);
    assert_eq!(rows.len(), 32);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(&row[0], ids[i / 2]);
        assert_eq!(&row[6], ["stick", "engine"][i % 2]);
    }
}

#[test]
fn csv_and_json_read_back_with_the_runner_values() {
    let grid = small_grid();
    let dir = temp_dir("readback");
    let fall_id = grid.runs().unwrap()[5].id.clone();
    let runner = StandIn {
        fall: Some(fall_id.clone()),
        ..StandIn::default()
    };
    run_sweep(&grid, &runner, &dir, 2, None, Progress::Quiet).unwrap();
    let specs = grid.runs().unwrap();
    let rows = csv_rows(&dir);
    for (i, record) in rows.iter().enumerate() {
        let cells: Vec<String> = record.iter().map(String::from).collect();
        let row = SummaryRow::from_record(Path::new("summary.csv"), &cells).unwrap();
        let spec = &specs[i / 2];
        let law = i % 2;
        assert_eq!(row.id, spec.id);
        assert_eq!(row.surface, spec.surface_kind());
        assert_eq!(row.speed_m_per_s, spec.speed_m_per_s);
        assert_eq!(row.belt_mass_kg, spec.belt_mass_kg());
        assert_eq!(row.restitution, spec.restitution);
        assert_eq!(row.duration_s, 2.0);
        assert_eq!(row.strikes, Some(5));
        // Exactly the bits the runner computed.
        assert_eq!(row.external, Stat::of(&samples(spec, law, 7)));
        for (j, name) in JOINTS.iter().enumerate() {
            assert_eq!(row.joints[j], Stat::of(&samples(spec, law, j)), "{name}");
        }
        assert!(row.joints[2].unwrap().std > 0.0);
        assert_eq!(
            row.heel_error_max_fraction,
            (law == 1).then_some(0.01 * spec.speed_m_per_s)
        );
        if spec.id == fall_id {
            assert_eq!(row.status, RowStatus::Fell);
            assert_eq!(row.cause, "trunk below 0.5 m");
            assert_eq!(row.fall_time_s, Some(1.25));
        } else {
            assert_eq!(row.status, RowStatus::Completed);
            assert_eq!(row.fall_time_s, None);
        }
        // Empty cells where there is nothing: no belt mass off the inertial belt, no
        // cross-check under the first law.
        assert_eq!(cells[3].is_empty(), spec.belt_mass_kg().is_none());
        assert_eq!(cells[31].is_empty(), law == 0);
    }
    // summary.json: the same rows, the same keys, null for empty cells.
    let json: serde_json::Value = serde_json::from_slice(&read(&dir.join("summary.json"))).unwrap();
    let json = json.as_array().unwrap();
    assert_eq!(json.len(), rows.len());
    for (obj, record) in json.iter().zip(&rows) {
        let obj = obj.as_object().unwrap();
        let keys: Vec<&String> = obj.keys().collect();
        let mut expected = documented_columns();
        expected.sort();
        assert_eq!(keys, expected.iter().collect::<Vec<_>>());
        assert_eq!(obj["id"], record[0]);
        assert_eq!(
            obj["speed_m_per_s"].as_f64().unwrap().to_string(),
            &record[2]
        );
        assert_eq!(obj["belt_mass_kg"].is_null(), record[3].is_empty());
        assert_eq!(obj["strikes"], 5);
    }
}

#[test]
fn failed_and_panicking_runs_are_listed_and_the_sweep_goes_on() {
    let grid = small_grid();
    let specs = grid.runs().unwrap();
    let (bad, worse) = (specs[3].id.clone(), specs[10].id.clone());
    let runner = StandIn {
        fail: Some(bad.clone()),
        panic: Some(worse.clone()),
        ..StandIn::default()
    };
    let dir = temp_dir("failures");
    let report = run_sweep(&grid, &runner, &dir, 2, None, Progress::Quiet).unwrap();
    assert_eq!(report.ran, 16);
    assert_eq!(report.failed.len(), 2);
    assert_eq!(report.failed[0].0, bad);
    assert!(
        report.failed[0].1.contains("stand-in failure for"),
        "{:?}",
        report.failed
    );
    assert_eq!(report.failed[1].0, worse);
    assert!(
        report.failed[1].1.contains("panicked: stand-in panic for"),
        "{:?}",
        report.failed
    );
    let rows = csv_rows(&dir);
    // 14 runs × 2 laws + 2 failed runs × 1 row.
    assert_eq!(rows.len(), 30);
    for row in &rows {
        let failed = row[0] == bad || row[0] == worse;
        assert_eq!(&row[7], if failed { "failed" } else { "completed" });
        if failed {
            assert!(row[8].contains(&row[0]), "cause names the run: {}", &row[8]);
            assert_eq!(&row[6], "");
            assert_eq!(&row[10], "");
        }
    }
    // The failed runs keep what they wrote, in a finished folder.
    for id in [&bad, &worse] {
        assert!(dir.join("runs").join(id).join("strikes.jsonl").exists());
        assert!(dir.join("runs").join(id).join("rows.csv").exists());
    }
    assert!(run_dirs(&dir).iter().all(|d| !d.ends_with(".partial")));
}

#[test]
fn resume_skips_finished_runs_and_reruns_the_rest() {
    let grid = small_grid();
    let specs = grid.runs().unwrap();
    let full = temp_dir("full");
    run_sweep(&grid, &StandIn::default(), &full, 2, None, Progress::Quiet).unwrap();

    // A sweep that failed one run, had another folder lost, and was killed with one run in
    // flight whose `.partial` folder already holds a complete-looking rows.csv.
    let dir = temp_dir("resume");
    let failing = StandIn {
        fail: Some(specs[0].id.clone()),
        ..StandIn::default()
    };
    run_sweep(&grid, &failing, &dir, 2, None, Progress::Quiet).unwrap();
    let runs = dir.join("runs");
    std::fs::remove_dir_all(runs.join(&specs[7].id)).unwrap();
    let interrupted = runs.join(format!("{}.partial", specs[12].id));
    std::fs::rename(runs.join(&specs[12].id), &interrupted).unwrap();
    assert!(interrupted.join("rows.csv").exists());
    // A temporary summary a kill left behind is cleared.
    std::fs::write(dir.join("summary.csv.tmp-1"), "half a summary").unwrap();
    // A folder without its rows is not finished either.
    std::fs::remove_file(runs.join(&specs[14].id).join("rows.csv")).unwrap();

    let runner = StandIn::default();
    let report = run_sweep(&grid, &runner, &dir, 2, None, Progress::Quiet).unwrap();
    let mut expected = vec![
        specs[0].id.clone(),
        specs[7].id.clone(),
        specs[12].id.clone(),
        specs[14].id.clone(),
    ];
    expected.sort();
    assert_eq!(runner.ran(), expected);
    assert_eq!((report.resumed, report.ran), (12, 4));
    assert!(report.failed.is_empty());
    assert!(!interrupted.exists());
    assert!(!dir.join("summary.csv.tmp-1").exists());
    assert_same_summary(&full, &dir);

    // Once complete, a restart runs nothing and changes nothing.
    let runner = StandIn::default();
    let report = run_sweep(&grid, &runner, &dir, 1, None, Progress::Quiet).unwrap();
    assert!(runner.ran().is_empty());
    assert_eq!(report.resumed, 16);
    assert_same_summary(&full, &dir);
}

#[test]
fn a_folder_holds_one_sweep() {
    let grid = small_grid();
    let dir = temp_dir("manifest");
    run_sweep(&grid, &StandIn::default(), &dir, 1, None, Progress::Quiet).unwrap();
    let other = heelstrike::sweep::SweepGrid {
        duration_s: 3.0,
        ..small_grid()
    };
    for result in [
        run_sweep(&other, &StandIn::default(), &dir, 1, None, Progress::Quiet),
        run_sweep(
            &grid,
            &StandIn::default(),
            &dir,
            1,
            Some(heelstrike::sweep::Shard::new(1, 2).unwrap()),
            Progress::Quiet,
        ),
    ] {
        match result {
            Err(Error::Argument {
                argument, reason, ..
            }) => {
                assert_eq!(argument, "out");
                assert!(reason.contains("sweep.json"), "{reason}");
            }
            other => panic!("expected an `out` argument error, got {other:?}"),
        }
    }
    match run_sweep(&grid, &StandIn::default(), &dir, 0, None, Progress::Quiet) {
        Err(Error::Argument { argument, .. }) => assert_eq!(argument, "jobs"),
        other => panic!("expected a `jobs` argument error, got {other:?}"),
    }
}
