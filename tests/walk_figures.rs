//! The figures drawn from walks (Fig 8 from the strike records, Fig 10 from the MCAP force
//! platform), on a short walking sweep: the files are written, the numbers behind Fig 8 are those
//! of `strikes.jsonl` and of the sweep summary, and the force-platform trace behaves as physics
//! says (whole cycles carry the body weight, the trace peaks after the strike, the impact sample
//! is the engine's contact impulse of the impact step).

use heelstrike::figures::force_plate::{ForcePlateFigure, PlateSeries, WINDOW_MS};
use heelstrike::figures::speed_walks::{LAW, PANELS, WalkSpeedFigure};
use heelstrike::figures::walks::{body_weight_n, load_runs};
use heelstrike::figures::{self, Figure};
use heelstrike::model::Model;
use heelstrike::sim::summary::StartUp;
use heelstrike::sweep::walking::WalkRunner;
use heelstrike::sweep::{Progress, SurfaceKind, SweepGrid, run_sweep};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn weight_n() -> f64 {
    body_weight_n(&Model::load(&root().join("models/so2008.toml")).expect("model"))
}

/// A short walking sweep (7 s: past the summary's 4 s start-up; two speeds, ground / driven belt /
/// 20 kg belt), run once.
fn walks() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("walk_figures_sweep");
        let grid = SweepGrid {
            speeds_m_per_s: vec![1.0, 1.2],
            surfaces: vec![
                SurfaceKind::Ground,
                SurfaceKind::BeltKinematic,
                SurfaceKind::BeltInertial,
            ],
            belt_masses_kg: vec![20.0],
            restitutions: None,
            duration_s: 7.0,
            trials: Vec::new(),
        };
        let runner = WalkRunner::new(
            &root().join("gaits/walk.toml"),
            &root().join("models/so2008.toml"),
        );
        let report = run_sweep(&grid, &runner, &dir, 2, None, Progress::Quiet).expect("sweep");
        assert!(report.failed.is_empty(), "{:?}", report.failed);
        assert!(report.fell.is_empty(), "{:?}", report.fell);
        dir
    })
}

/// Mean and population s.d.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (
        m,
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n).sqrt(),
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-12)
}

#[test]
fn walk_figures_are_written_as_png_and_svg() {
    let out = scratch("walk_figures_files");
    let files = figures::walk_figures(walks(), weight_n(), &out).expect("figures");
    assert_eq!(files.len(), 5, "two figures twice, and figures.json");
    for stem in ["fig8_speed_walks", "fig10_force_plate"] {
        let png = std::fs::read(out.join(format!("{stem}.png"))).expect("png");
        assert!(png.len() > 10_000, "{stem}.png is only {} bytes", png.len());
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).expect("svg");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("<text"), "{stem}.svg has text");
    }
}

#[test]
fn the_figures_command_draws_the_walk_figures_from_a_walks_folder() {
    let out = scratch("walk_figures_command");
    let status = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(root())
        .args(["figures", "--walks"])
        .arg(walks())
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run heelstrike figures");
    assert!(status.success());
    for file in [
        "fig8_speed_closed_form.png",
        "fig8_speed_walks.svg",
        "fig10_force_plate.png",
    ] {
        assert!(
            std::fs::metadata(out.join(file)).expect(file).len() > 0,
            "{file}"
        );
    }
}

#[test]
fn fig8_from_walks_is_the_mean_and_spread_of_the_strike_records_and_of_the_summary() {
    let runs = load_runs(walks()).expect("runs");
    assert_eq!(runs.len(), 6);
    let figure = WalkSpeedFigure::new(&runs);
    assert_eq!(figure.series.len(), 3, "ground, driven belt, 20 kg belt");
    let summary = std::fs::read_to_string(walks().join("summary.csv")).expect("summary");
    let mut lines = summary.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let mut checked = 0;
    for run in &runs {
        // Independently: straight from the JSON lines.
        let text = std::fs::read_to_string(run.dir.join("strikes.jsonl")).expect("strikes");
        let records: Vec<serde_json::Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).expect("JSON"))
            .filter(|v: &serde_json::Value| v["first_contact"] != "ball")
            .collect();
        assert!(
            records.len() >= 4,
            "{}: {} strikes",
            run.spec.id,
            records.len()
        );
        let series = figure
            .series
            .iter()
            .find(|s| s.surface == run.spec.surface)
            .expect("series");
        let point = series.at(run.spec.speed_m_per_s).expect("point");
        // The figure and the summary are over the settled strikes only (after the start-up).
        let is_settled = |r: &serde_json::Value| {
            let index = r["index"].as_u64().expect("index") as usize;
            StartUp::DEFAULT.is_settled(index, r["time_s"].as_f64().expect("time"))
        };
        let settled_count = records.iter().filter(|r| is_settled(r)).count();
        assert!(settled_count < records.len(), "the start-up is left out");
        assert_eq!(point.strikes, settled_count);
        let row: Vec<&str> = summary
            .lines()
            .find(|l| l.starts_with(&format!("{},", run.spec.id)) && l.contains(",engine,"))
            .expect("engine row")
            .split(',')
            .collect();
        for site in PANELS.iter().flatten() {
            let values: Vec<f64> = records
                .iter()
                .map(|r| {
                    let law = &r["laws"][LAW.name()];
                    if *site == "front_heel" {
                        law["external_magnitude_n_s"].as_f64()
                    } else {
                        law["internal_magnitude_n_s"][site].as_f64()
                    }
                    .expect("a number")
                })
                .collect();
            let settled: Vec<f64> = records
                .iter()
                .zip(&values)
                .filter(|(r, _)| is_settled(r))
                .map(|(_, v)| *v)
                .collect();
            assert!(!settled.is_empty(), "{}: no settled strike", run.spec.id);
            let (m, sd) = mean_sd(&settled);
            let stat = point.sites[*site];
            assert!(
                close(stat.mean, m),
                "{} {site}: {} vs {m}",
                run.spec.id,
                stat.mean
            );
            assert!(
                close(stat.std, sd),
                "{} {site}: {} vs {sd}",
                run.spec.id,
                stat.std
            );
            let column = if *site == "front_heel" {
                "external".to_string()
            } else {
                site.to_string()
            };
            let from_summary: f64 = row[col(&format!("{column}_mean_n_s"))].parse().unwrap();
            assert!(close(m, from_summary), "{} {site}", run.spec.id);
            checked += 1;
        }
        // The engine's own heel impulse follows the `engine` law it implements (the summary's
        // largest per-strike error is a few per cent at most on these walks).
        let own = point.engine_heel.mean;
        let law = point.sites["front_heel"].mean;
        assert!(
            (own - law).abs() < 0.1 * law,
            "{}: {own} vs {law}",
            run.spec.id
        );
    }
    assert_eq!(checked, 6 * 8);
}

#[test]
fn fig10_force_platform_carries_the_body_weight_and_peaks_after_the_strike() {
    let runs = load_runs(walks()).expect("runs");
    let figure = ForcePlateFigure::new(&runs, weight_n()).expect("figure");
    assert_eq!(figure.speed_m_per_s, 1.2);
    assert_eq!(figure.series.len(), 3);
    assert!(figure.without_log.is_empty());
    let bins = PlateSeries::bins_ms();
    let at = |ms: i32| bins.iter().position(|&b| b == ms).expect("bin");
    for s in &figure.series {
        assert!(
            s.windows.len() >= 3,
            "{:?}: {} windows",
            s.surface,
            s.windows.len()
        );
        assert_eq!(s.mean_bw.len(), bins.len());
        // Over whole gait cycles the vertical momentum returns: the mean force is the weight.
        let cycle = s.cycle_mean_bw.expect("whole cycles");
        assert!(
            (cycle - 1.0).abs() < 0.03,
            "{:?}: cycle mean {cycle} BW",
            s.surface
        );
        // Before the strike one foot carries about the weight.
        let before: Vec<f64> = (at(-40)..=at(-5)).map(|b| s.mean_bw[b][1]).collect();
        let (pre, _) = mean_sd(&before);
        assert!(
            (0.6..1.4).contains(&pre),
            "{:?}: {pre} BW before",
            s.surface
        );
        // The trace peaks after the strike, within its first 20 ms, well above the weight.
        let (peak_bin, peak) = s
            .mean_bw
            .iter()
            .enumerate()
            .map(|(b, f)| (b, f[1]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("bins");
        assert!(
            bins[peak_bin] > 0 && bins[peak_bin] <= 20,
            "{:?}: peak at {} ms",
            s.surface,
            bins[peak_bin]
        );
        assert!(peak > 2.0 * pre, "{:?}: peak {peak} vs {pre} BW", s.surface);
    }
    assert_eq!(WINDOW_MS, (-50, 150));
}

#[test]
fn every_impact_is_in_the_force_platform_trace() {
    // A sample is the contact impulse summed over its 1 ms (its mean force × its period, the period
    // being the time since the previous sample): the one whose period holds a strike's impact
    // step carries at least that step's heel and support impulse (the other steps of the period
    // only add load), and its force is far above body weight.
    let runs = load_runs(walks()).expect("runs");
    let mut seen = 0;
    for run in &runs {
        let bytes = std::fs::read(run.mcap()).expect("run.mcap");
        let mut plate: Vec<(u64, f64)> = Vec::new();
        for message in mcap::MessageStream::new(&bytes).expect("MCAP") {
            let m = message.expect("message");
            if m.channel.topic == "/force_plate" {
                let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
                let period = v["sample_period_s"].as_f64().expect("sample_period_s");
                if let Some(&(previous_ns, _)) = plate.last() {
                    let since_s = (m.log_time - previous_ns) as f64 * 1e-9;
                    assert!(
                        (period - since_s).abs() < 2e-9,
                        "period {period} s = time since the previous sample {since_s} s"
                    );
                }
                let impulse = v["force_y_n"].as_f64().expect("force_y_n") * period;
                plate.push((m.log_time, impulse));
            }
        }
        let text = std::fs::read_to_string(run.dir.join("strikes.jsonl")).expect("strikes");
        for line in text.lines() {
            let r: serde_json::Value = serde_json::from_str(line).expect("JSON");
            if r["first_contact"] != "heel" {
                continue;
            }
            let end_s = r["time_s"].as_f64().unwrap() + r["impact_step_s"].as_f64().unwrap();
            let end_ns = (end_s * 1e9).round() as u64;
            let Some(&(_, impulse)) = plate.iter().find(|(t, _)| *t + 1 >= end_ns) else {
                continue;
            };
            // The impact step's contact sums (the records' `_raw`; the plain fields are the
            // impact's own part).
            let impact = r["engine_heel_impulse_raw_n_s"][1].as_f64().unwrap()
                + r["engine_support_impulse_raw_n_s"][1].as_f64().unwrap();
            assert!(
                impulse >= impact - 1e-9,
                "{} at {end_ns} ns: sample {impulse} N·s < impact step {impact} N·s",
                run.spec.id
            );
            seen += 1;
        }
    }
    assert!(seen >= 10, "only {seen} strikes");
}

#[test]
fn fig10_without_logs_says_so_instead_of_failing() {
    let mut runs = load_runs(walks()).expect("runs");
    let empty = scratch("walk_figures_no_logs");
    std::fs::create_dir_all(&empty).unwrap();
    for r in &mut runs {
        r.dir = empty.clone();
    }
    let figure = ForcePlateFigure::new(&runs, weight_n()).expect("no logs is not an error");
    assert!(figure.series.is_empty());
    assert_eq!(figure.without_log.len(), 3, "the three runs at 1.2 m/s");
    let files = figures::render(&figure, &empty).expect("drawn");
    assert!(
        files
            .iter()
            .all(|f| std::fs::metadata(f).unwrap().len() > 0)
    );
    let svg = std::fs::read_to_string(empty.join(format!("{}.svg", figure.stem()))).unwrap();
    assert!(
        svg.contains("no force-platform data"),
        "the figure says why"
    );
}
