//! The main job's walking part: the paper's comparison from walks on the ground, the driven belt
//! and inertial belts, every heel strike analysed, summarised per surface with the treadmill ÷
//! ground ratios at the support knee and ankle.

use super::grid::{SurfaceKind, SweepGrid};
use super::manifest::{MANIFEST, Manifest};
use super::progress::Progress;
use super::run::run_sweep;
use super::runner::Runner;
use super::walking::{MEASURED, WalkRunner};
use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

/// Speeds of the main job's walks, m/s (the default gait walks 0.8–1.4 m/s).
pub const PAPER_SPEEDS_M_PER_S: [f64; 4] = [0.8, 1.0, 1.2, 1.4];
/// Belt masses of the main job's inertial belts, kg.
pub const PAPER_BELT_MASSES_KG: [f64; 2] = [20.0, 200.0];
/// Simulated time of each walk, s.
pub const PAPER_WALK_S: f64 = 20.0;

/// The main job's walks always go to the same folder: one left by another version, gait or model
/// is renamed to `<out>.superseded-<k>` (nothing is deleted) and the walks start afresh; a
/// folder of this same sweep is resumed.
fn set_aside_other_sweep(out: &Path, runner: &str, grid: &SweepGrid) -> Result<()> {
    if !out.join(MANIFEST).exists() {
        return Ok(());
    }
    // An unreadable manifest is another sweep too.
    if let Ok(m) = Manifest::load(out)
        && m.runner == runner
        && &m.grid == grid
        && m.shard.is_none()
    {
        return Ok(());
    }
    let name = out
        .file_name()
        .map_or_else(|| "walking".into(), |n| n.to_string_lossy().into_owned());
    let aside = (1..)
        .map(|k| out.with_file_name(format!("{name}.superseded-{k}")))
        .find(|p| !p.exists())
        .expect("a free name");
    std::fs::rename(out, &aside).map_err(|source| Error::Write {
        file: aside.clone(),
        source,
    })?;
    eprintln!(
        "{} held walks of another version, gait or model; moved to {}",
        out.display(),
        aside.display()
    );
    Ok(())
}

/// Runs the walks into `out` (a sweep folder; resumable) and returns the comparison table.
pub fn walking_comparison(gait: &Path, model: &Path, out: &Path, jobs: usize) -> Result<String> {
    let grid = SweepGrid {
        speeds_m_per_s: PAPER_SPEEDS_M_PER_S.to_vec(),
        surfaces: vec![
            SurfaceKind::Ground,
            SurfaceKind::BeltKinematic,
            SurfaceKind::BeltInertial,
        ],
        belt_masses_kg: PAPER_BELT_MASSES_KG.to_vec(),
        restitutions: None,
        duration_s: PAPER_WALK_S,
    };
    let runner = WalkRunner::new(gait, model);
    set_aside_other_sweep(out, &runner.describe(), &grid)?;
    let report = run_sweep(&grid, &runner, out, jobs, None, Progress::Auto)?;
    let summary = out.join("summary.csv");
    let mut reader = csv::Reader::from_path(&summary).map_err(|e| Error::Parse {
        file: summary.clone(),
        message: e.to_string(),
    })?;
    let headers = reader
        .headers()
        .map_err(|e| Error::Parse {
            file: summary.clone(),
            message: e.to_string(),
        })?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = [
        "surface",
        "speed_m_per_s",
        "belt_mass_kg",
        "law",
        "status",
        "strikes",
        "external_mean_n_s",
        "support_knee_mean_n_s",
        "support_ankle_mean_n_s",
        "cross_check_error",
    ];
    let idx: Vec<usize> = need
        .iter()
        .map(|n| {
            col(n).ok_or_else(|| Error::Parse {
                file: summary.clone(),
                message: format!("no column `{n}`"),
            })
        })
        .collect::<Result<_>>()?;
    // (surface label, speed) → (status, strikes, ext, knee, ankle, error) for the `engine` law,
    // and the same of the engine's own impulses (`measured`).
    let mut rows: BTreeMap<(String, String), [String; 6]> = BTreeMap::new();
    let mut measured: BTreeMap<(String, String), [String; 6]> = BTreeMap::new();
    for record in reader.records() {
        let r = record.map_err(|e| Error::Parse {
            file: summary.clone(),
            message: e.to_string(),
        })?;
        let get = |k: usize| r.get(idx[k]).unwrap_or("").to_string();
        let table = match get(3).as_str() {
            "engine" | "" => &mut rows,
            MEASURED => &mut measured,
            _ => continue,
        };
        let surface = match get(2).as_str() {
            "" => get(0),
            mass => format!("{} {mass} kg", get(0)),
        };
        table.insert((surface, get(1)), [4, 5, 6, 7, 8, 9].map(get));
    }
    let number = |s: &str| s.parse::<f64>().ok();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Walking, {PAPER_WALK_S} s per run, every heel strike analysed: closed form (law `engine`, \
         the one the engine follows) / the engine's own (heel contact impulse; joints from the \
         segments' momentum changes); impulse magnitudes are means over a run's heel strikes, N·s"
    );
    let _ = writeln!(
        t,
        "{:<22}{:>6}{:>10}{:>8}{:>16}{:>16}{:>16}{:>14}{:>14}{:>9}",
        "surface",
        "speed",
        "status",
        "strikes",
        "heel law/eng",
        "s.knee law/eng",
        "s.ankle law/eng",
        "knee T/G",
        "ankle T/G",
        "max err"
    );
    for ((surface, speed), v) in &rows {
        let key = (surface.clone(), speed.clone());
        let ground_key = ("ground".to_string(), speed.clone());
        let own = measured.get(&key);
        let value = |row: Option<&[String; 6]>, k: usize| row.and_then(|r| number(&r[k]));
        let pair = |k: usize| {
            let show = |x: Option<f64>| x.map_or("–".into(), |x| format!("{x:.3}"));
            format!("{}/{}", show(value(Some(v), k)), show(value(own, k)))
        };
        let ratio = |k: usize| {
            let of = |row: Option<&[String; 6]>, ground: Option<&[String; 6]>| match (
                value(ground, k),
                value(row, k),
            ) {
                (Some(g), Some(x)) if g > 0.0 => format!("{:.2}", x / g),
                _ => "–".into(),
            };
            format!(
                "{}/{}",
                of(Some(v), rows.get(&ground_key)),
                of(own, measured.get(&ground_key))
            )
        };
        let _ = writeln!(
            t,
            "{:<22}{:>6}{:>10}{:>8}{:>16}{:>16}{:>16}{:>14}{:>14}{:>9}",
            surface,
            speed,
            v[0],
            v[1],
            pair(2),
            pair(3),
            pair(4),
            ratio(3),
            ratio(4),
            number(&v[5]).map_or("–".into(), |x| format!("{:.1}%", 100.0 * x))
        );
    }
    let _ = writeln!(
        t,
        "{} runs, {} fell, {} failed; per-run, per-law rows in {}",
        report.runs,
        report.fell.len(),
        report.failed.len(),
        summary.display()
    );
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> SweepGrid {
        SweepGrid {
            speeds_m_per_s: vec![1.2],
            surfaces: vec![SurfaceKind::Ground],
            belt_masses_kg: vec![],
            restitutions: None,
            duration_s: 1.0,
        }
    }

    /// A folder of the same sweep stays (it is resumed); one of another sweep is renamed aside,
    /// whole, and a second stale folder gets the next free name.
    #[test]
    fn another_sweeps_folder_is_set_aside_not_deleted() {
        let root = std::env::temp_dir().join(format!("heelstrike-aside-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let out = root.join("walking");
        let write = |runner: &str| {
            std::fs::create_dir_all(&out).unwrap();
            let m = Manifest {
                runner: runner.into(),
                grid: grid(),
                shard: None,
                runs: vec![],
            };
            std::fs::write(out.join(MANIFEST), m.text()).unwrap();
            std::fs::write(out.join("kept.txt"), runner).unwrap();
        };
        write("this");
        set_aside_other_sweep(&out, "this", &grid()).unwrap();
        assert!(
            out.join("kept.txt").exists(),
            "the same sweep is resumed in place"
        );
        for k in 1..=2 {
            write("older");
            set_aside_other_sweep(&out, "this", &grid()).unwrap();
            assert!(!out.exists());
            let aside = root.join(format!("walking.superseded-{k}"));
            assert_eq!(
                std::fs::read_to_string(aside.join("kept.txt")).unwrap(),
                "older"
            );
        }
        let _ = std::fs::remove_dir_all(&root);
    }
}
