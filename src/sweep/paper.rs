//! The main job's walking part: the paper's comparison from walks on the ground, the driven belt
//! and inertial belts, every heel strike analysed, summarised per surface with the treadmill ÷
//! ground ratios at the support knee and ankle.

use super::grid::{SurfaceKind, SweepGrid};
use super::manifest::{Manifest, Superseded, remove_replaced, set_aside};
use super::progress::Progress;
use super::row::SummaryRow;
use super::run::{SweepReport, run_sweep};
use super::runner::Runner;
use super::table::{SUMMARY_CSV, read_rows};
use super::walking::{MEASURED, WalkRunner};
use crate::error::Result;
use crate::impulse::JOINTS;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Speeds of the main job's walks, m/s (the default gait walks 0.8–1.4 m/s).
pub const PAPER_SPEEDS_M_PER_S: [f64; 4] = [0.8, 1.0, 1.2, 1.4];
/// Belt masses of the main job's inertial belts, kg.
pub const PAPER_BELT_MASSES_KG: [f64; 2] = [20.0, 200.0];
/// Simulated time of each walk, s.
pub const PAPER_WALK_S: f64 = 20.0;

/// The main job's walks always go to the same folder: one left by another version, gait or model
/// (or any other sweep) is replaced, or moved aside and kept ([`Superseded`]); a folder of this
/// same sweep is resumed.
fn set_aside_other_sweep(
    out: &Path,
    runner: &str,
    grid: &SweepGrid,
    policy: Superseded,
) -> Result<Option<PathBuf>> {
    // An unreadable manifest is another sweep too.
    let other = |m: Option<&Manifest>| {
        !m.is_some_and(|m| m.runner == runner && &m.grid == grid && m.shard.is_none())
    };
    set_aside(out, other, policy)
}

/// The main job's walking grid: [`PAPER_SPEEDS_M_PER_S`] on the ground, the driven belt and
/// inertial belts of [`PAPER_BELT_MASSES_KG`], [`PAPER_WALK_S`] each.
pub fn paper_grid() -> SweepGrid {
    SweepGrid {
        speeds_m_per_s: PAPER_SPEEDS_M_PER_S.to_vec(),
        surfaces: SurfaceKind::ALL.to_vec(),
        belt_masses_kg: PAPER_BELT_MASSES_KG.to_vec(),
        restitutions: None,
        duration_s: PAPER_WALK_S,
    }
}

/// Runs the walks into `out` (a sweep folder; resumable; walks of other inputs replaced or kept
/// as `policy` says) and returns the comparison table and the sweep's report.
pub fn walking_comparison(
    gait: &Path,
    model: &Path,
    out: &Path,
    jobs: usize,
    policy: Superseded,
) -> Result<(String, SweepReport)> {
    let grid = paper_grid();
    let runner = WalkRunner::new(gait, model);
    runner.check(&grid.runs()?)?;
    set_aside_other_sweep(out, &runner.describe(), &grid, policy)?;
    let report = run_sweep(&grid, &runner, out, jobs, None, Progress::Auto)?;
    remove_replaced(out)?;
    let summary = out.join(SUMMARY_CSV);
    let rows = read_rows(&summary)?;
    Ok((comparison_table(&rows, &report, &summary), report))
}

/// One line of the comparison: a run's values under one law, N·s.
struct Line {
    status: &'static str,
    strikes: String,
    external: Option<f64>,
    knee: Option<f64>,
    ankle: Option<f64>,
    error: Option<f64>,
}

/// (surface label, speed) → line, ordered as the labels' text.
type Lines = BTreeMap<(String, String), Line>;

impl Line {
    fn of(row: &SummaryRow) -> Line {
        let joint = |name: &str| {
            let j = JOINTS.iter().position(|&n| n == name).expect("a site");
            row.joints[j].map(|s| s.mean)
        };
        Line {
            status: row.status.name(),
            strikes: row.strikes.map(|n| n.to_string()).unwrap_or_default(),
            external: row.external.map(|s| s.mean),
            knee: joint("support_knee"),
            ankle: joint("support_ankle"),
            error: row.cross_check_error,
        }
    }
}

/// The `engine` law's lines (and those of runs without laws), and the engine's own
/// ([`MEASURED`]).
fn lines(rows: &[SummaryRow]) -> (Lines, Lines) {
    let (mut law, mut measured) = (Lines::new(), Lines::new());
    for row in rows {
        let table = match row.law.as_str() {
            "engine" | "" => &mut law,
            MEASURED => &mut measured,
            _ => continue,
        };
        let surface = match row.belt_mass_kg {
            None => row.surface.name().to_string(),
            Some(mass) => format!("{} {mass} kg", row.surface.name()),
        };
        table.insert((surface, row.speed_m_per_s.to_string()), Line::of(row));
    }
    (law, measured)
}

/// The comparison table of the walks' summary rows.
fn comparison_table(rows: &[SummaryRow], report: &SweepReport, summary: &Path) -> String {
    let (law, measured) = lines(rows);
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
    for (key, line) in &law {
        let ground = ("ground".to_string(), key.1.clone());
        let pair = |f: fn(&Line) -> Option<f64>| {
            let show = |x: Option<f64>| x.map_or("–".into(), |x| format!("{x:.3}"));
            let own = measured.get(key).and_then(f);
            format!("{}/{}", show(f(line)), show(own))
        };
        let ratio = |f: fn(&Line) -> Option<f64>| {
            let of = |x: Option<&Line>, g: Option<&Line>| match (g.and_then(f), x.and_then(f)) {
                (Some(g), Some(x)) if g > 0.0 => format!("{:.2}", x / g),
                _ => "–".into(),
            };
            let law_ratio = of(Some(line), law.get(&ground));
            format!(
                "{law_ratio}/{}",
                of(measured.get(key), measured.get(&ground))
            )
        };
        let _ = writeln!(
            t,
            "{:<22}{:>6}{:>10}{:>8}{:>16}{:>16}{:>16}{:>14}{:>14}{:>9}",
            key.0,
            key.1,
            line.status,
            line.strikes,
            pair(|l| l.external),
            pair(|l| l.knee),
            pair(|l| l.ankle),
            ratio(|l| l.knee),
            ratio(|l| l.ankle),
            line.error
                .map_or("–".into(), |x| format!("{:.1}%", 100.0 * x))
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
    t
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

    /// A folder of the same sweep stays (it is resumed); one of another sweep is moved aside,
    /// whole: kept as `walking.superseded-<k>` (the next free name for a second), or, replaced,
    /// as `walking.replaced-<k>`, which [`remove_replaced`] deletes.
    #[test]
    fn another_sweeps_folder_is_set_aside_then_kept_or_deleted() {
        use super::super::manifest::MANIFEST;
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
        let keep = Superseded::Keep;
        write("this");
        assert_eq!(
            set_aside_other_sweep(&out, "this", &grid(), keep).unwrap(),
            None
        );
        assert!(
            out.join("kept.txt").exists(),
            "the same sweep is resumed in place"
        );
        for k in 1..=2 {
            write("older");
            let aside = root.join(format!("walking.superseded-{k}"));
            let moved = set_aside_other_sweep(&out, "this", &grid(), keep).unwrap();
            assert_eq!(moved.as_ref(), Some(&aside));
            assert!(!out.exists());
            assert_eq!(
                std::fs::read_to_string(aside.join("kept.txt")).unwrap(),
                "older"
            );
        }
        write("older");
        let moved = set_aside_other_sweep(&out, "this", &grid(), Superseded::Replace).unwrap();
        let replaced = root.join("walking.replaced-1");
        assert_eq!(moved.as_ref(), Some(&replaced));
        assert!(
            replaced.join("kept.txt").exists(),
            "kept until the new runs finish"
        );
        remove_replaced(&out).unwrap();
        assert!(!replaced.exists(), "replaced runs are deleted");
        assert!(root.join("walking.superseded-2").exists(), "kept ones stay");
        let _ = std::fs::remove_dir_all(&root);
    }
}
