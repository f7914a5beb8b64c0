//! Shared by the sweep tests: stand-in runners and temporary folders.
#![allow(dead_code)]

use heelstrike::error::{Error, Result};
use heelstrike::sweep::{
    LawSummary, RunOutcome, RunSpec, RunStatus, Runner, Stat, SurfaceKind, SweepGrid,
};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

/// A new, empty folder under the system temp dir, removed when dropped unless the test failed.
pub struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

pub fn temp_dir(tag: &str) -> TempDir {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "heelstrike-sweep-{tag}-{}-{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    TempDir(dir)
}

/// 2 speeds × (ground, driven belt, inertial belt at 2 masses) × 2 restitutions = 16 runs.
pub fn small_grid() -> SweepGrid {
    SweepGrid {
        speeds_m_per_s: vec![1.0, 1.4],
        surfaces: SurfaceKind::ALL.to_vec(),
        belt_masses_kg: vec![20.0, 200.0],
        restitutions: Some(vec![0.0, 0.68]),
        duration_s: 2.0,
        trials: Vec::new(),
    }
}

/// A stand-in for a walking runner: sleeps, writes a file, and returns a deterministic outcome
/// computed from the spec (several "strikes", two laws). It fails for `fail`, panics for `panic`,
/// reports a fall for `fall`, and logs every id it runs.
#[derive(Default)]
pub struct StandIn {
    /// Sleep per run; each run sleeps `sleep × (1 + index % 3)` so completions interleave.
    pub sleep: Duration,
    pub fail: Option<String>,
    pub panic: Option<String>,
    pub fall: Option<String>,
    pub ran: Mutex<Vec<String>>,
}

impl StandIn {
    pub fn sleeping(ms: u64) -> StandIn {
        StandIn {
            sleep: Duration::from_millis(ms),
            ..StandIn::default()
        }
    }

    pub fn ran(&self) -> Vec<String> {
        let mut v = self.ran.lock().unwrap().clone();
        v.sort();
        v
    }
}

/// The impulse samples the stand-in reports for a spec and law, N·s.
pub fn samples(spec: &RunSpec, law: usize, site: usize) -> Vec<f64> {
    (0..5)
        .map(|k| {
            let base = spec.speed_m_per_s * (1.0 + spec.restitution) * (1.0 + site as f64 / 7.0);
            base * (1.0 + 0.01 * k as f64) / (1.0 + law as f64)
                + spec.belt_mass_kg().unwrap_or(0.0) * 1e-3
        })
        .collect()
}

impl Runner for StandIn {
    fn describe(&self) -> String {
        "stand-in".into()
    }

    fn run(&self, spec: &RunSpec, dir: &Path) -> Result<RunOutcome> {
        self.ran.lock().unwrap().push(spec.id.clone());
        std::thread::sleep(self.sleep * (1 + (spec.index % 3) as u32));
        std::fs::write(dir.join("strikes.jsonl"), format!("{}\n", spec.id)).map_err(|source| {
            Error::Write {
                file: dir.join("strikes.jsonl"),
                source,
            }
        })?;
        if self.fail.as_deref() == Some(spec.id.as_str()) {
            return Err(Error::Engine(format!("stand-in failure for {}", spec.id)));
        }
        if self.panic.as_deref() == Some(spec.id.as_str()) {
            panic!("stand-in panic for {}", spec.id);
        }
        let laws = ["stick", "engine"]
            .iter()
            .enumerate()
            .map(|(l, name)| LawSummary {
                law: name.to_string(),
                strikes: 5,
                external: Stat::of(&samples(spec, l, 7)).unwrap(),
                external_normal: Stat::of(&samples(spec, l, 8)).unwrap(),
                external_tangential: Stat::of(&samples(spec, l, 9)).unwrap(),
                joints: std::array::from_fn(|j| Stat::of(&samples(spec, l, j)).unwrap()),
                heel_error_max_fraction: (l == 1).then_some(0.01 * spec.speed_m_per_s),
                sides: None,
            })
            .collect();
        let status = if self.fall.as_deref() == Some(spec.id.as_str()) {
            RunStatus::Fell {
                cause: "trunk below 0.5 m".into(),
                time_s: 1.25,
            }
        } else {
            RunStatus::Completed
        };
        Ok(RunOutcome {
            status,
            laws,
            note: String::new(),
            measured: None,
        })
    }
}

pub fn read(file: &Path) -> Vec<u8> {
    std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

/// Asserts that two sweep folders have byte-identical summaries.
pub fn assert_same_summary(a: &Path, b: &Path) {
    for name in ["summary.csv", "summary.json"] {
        let (x, y) = (read(&a.join(name)), read(&b.join(name)));
        assert!(
            x == y,
            "{name} differs between {} and {}:\n{}\n---\n{}",
            a.display(),
            b.display(),
            String::from_utf8_lossy(&x),
            String::from_utf8_lossy(&y)
        );
    }
}
