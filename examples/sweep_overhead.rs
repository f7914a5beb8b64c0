//! Measures a sweep's parallel overhead against the issue's target, wall time ≤ 1.5 × (sum of
//! single-run times ÷ threads), with a stand-in runner that sleeps (`sleep`) or keeps a core busy
//! (`spin`) for a fixed time per run.
//!
//! ```sh
//! cargo run --release --example sweep_overhead -- [sleep|spin] [ms per run] [runs] [jobs]
//! ```
//!
//! Defaults: `sleep 50 40 2`. Writes into a temporary folder and removes it.

use heelstrike::error::Result;
use heelstrike::sweep::{
    LawSummary, Progress, RunOutcome, RunSpec, RunStatus, Runner, Stat, SurfaceKind, SweepGrid,
    run_sweep,
};
use std::path::Path;
use std::time::{Duration, Instant};

struct Fixed {
    spin: bool,
    time: Duration,
}

impl Runner for Fixed {
    fn describe(&self) -> String {
        format!("fixed spin={} time={:?}", self.spin, self.time)
    }

    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome> {
        let start = Instant::now();
        if self.spin {
            let mut x = 0u64;
            while start.elapsed() < self.time {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
            }
        } else {
            std::thread::sleep(self.time);
        }
        let _ = std::fs::write(dir.join("run.txt"), &spec.id);
        let s = Stat::single(spec.speed_m_per_s);
        Ok(RunOutcome {
            status: RunStatus::Completed,
            laws: vec![LawSummary {
                law: "stand_in".into(),
                strikes: 1,
                external: s,
                external_normal: s,
                external_tangential: s,
                joints: [s; 7],
                cross_check_error: None,
            }],
            note: String::new(),
        })
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or(default.to_string());
    let spin = arg(0, "sleep") == "spin";
    let ms: u64 = arg(1, "50").parse().expect("ms per run");
    let runs: usize = arg(2, "40").parse().expect("number of runs");
    let jobs: usize = arg(3, "2").parse().expect("jobs");
    let grid = SweepGrid {
        speeds_m_per_s: (1..=runs).map(|i| i as f64 * 0.01).collect(),
        surfaces: vec![SurfaceKind::Ground],
        belt_masses_kg: vec![],
        restitutions: None,
        duration_s: 1.0,
    };
    let dir = std::env::temp_dir().join(format!("heelstrike-overhead-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let runner = Fixed {
        spin,
        time: Duration::from_millis(ms),
    };
    let report = run_sweep(&grid, &runner, &dir, jobs, None, Progress::Quiet)?;
    let timing: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("timing.json")).unwrap()).unwrap();
    let sum = timing["sum_of_run_wall_s"].as_f64().unwrap();
    let ideal = sum / jobs as f64;
    println!(
        "{} runs × {ms} ms ({}), {jobs} threads: wall {:.3} s, sum of runs {:.3} s, \
         sum ÷ threads {:.3} s, ratio {:.3} (target ≤ 1.5)",
        report.ran,
        if spin { "spin" } else { "sleep" },
        report.wall_s,
        sum,
        ideal,
        report.wall_s / ideal
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}
