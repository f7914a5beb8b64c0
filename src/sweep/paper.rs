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
use crate::impulse::Site;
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
        trials: Vec::new(),
    }
}

/// Runs the walks into `out` (a sweep folder; resumable; walks of other inputs replaced or kept
/// as `policy` says) and returns the comparison table and the sweep's report. The caller checks
/// the gait and model first (`Runner::check` on [`paper_grid`]'s runs, as `jobs::paper::run`
/// does before anything is computed), so that bad inputs are one error, not every run failed.
pub fn walking_comparison(
    gait: &Path,
    model: &Path,
    out: &Path,
    jobs: usize,
    policy: Superseded,
) -> Result<(String, SweepReport)> {
    let grid = paper_grid();
    let runner = WalkRunner::new(gait, model);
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

/// Where a run sits in the table: ground (the reference) first, then the driven belt, then the
/// inertial belts by mass; by speed within each.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Key {
    surface: SurfaceKind,
    belt_mass_kg: Option<f64>,
    speed_m_per_s: f64,
}

impl Key {
    fn of(row: &SummaryRow) -> Key {
        Key {
            surface: row.surface,
            belt_mass_kg: row.belt_mass_kg,
            speed_m_per_s: row.speed_m_per_s,
        }
    }

    fn order(&self, other: &Key) -> std::cmp::Ordering {
        let rank = |k: &Key| SurfaceKind::ALL.iter().position(|&s| s == k.surface);
        let mass = |k: &Key| k.belt_mass_kg.unwrap_or(0.0);
        rank(self)
            .cmp(&rank(other))
            .then(mass(self).total_cmp(&mass(other)))
            .then(self.speed_m_per_s.total_cmp(&other.speed_m_per_s))
    }

    /// The surface's label: `ground`, `belt_kinematic`, `belt_inertial 20 kg`.
    fn label(&self) -> String {
        match self.belt_mass_kg {
            None => self.surface.name().to_string(),
            Some(mass) => format!("{} {mass} kg", self.surface.name()),
        }
    }

    /// The ground run at the same speed.
    fn ground(&self) -> Key {
        Key {
            surface: SurfaceKind::Ground,
            belt_mass_kg: None,
            speed_m_per_s: self.speed_m_per_s,
        }
    }
}

/// The table's lines, in [`Key::order`].
type Lines = Vec<(Key, Line)>;

fn find<'a>(lines: &'a Lines, key: &Key) -> Option<&'a Line> {
    lines.iter().find(|(k, _)| k == key).map(|(_, l)| l)
}

impl Line {
    fn of(row: &SummaryRow) -> Line {
        let joint = |site: Site| {
            let j = site.joint_index().expect("a joint");
            row.joints[j].map(|s| s.mean)
        };
        Line {
            status: row.status.name(),
            strikes: row
                .strikes
                .map(|n| format!("{n}{}", if row.asymmetric() { "*" } else { "" }))
                .unwrap_or_default(),
            external: row.external.map(|s| s.mean),
            knee: joint(Site::SupportKnee),
            ankle: joint(Site::SupportAnkle),
            error: row.heel_error_max_fraction,
        }
    }
}

/// The `engine` law's lines (and those of runs without laws), and the engine's own
/// ([`MEASURED`]), each in [`Key::order`].
fn lines(rows: &[SummaryRow]) -> (Lines, Lines) {
    let (mut law, mut measured) = (Lines::new(), Lines::new());
    for row in rows {
        let table = match row.law.as_str() {
            "engine" | "" => &mut law,
            MEASURED => &mut measured,
            _ => continue,
        };
        table.push((Key::of(row), Line::of(row)));
    }
    law.sort_by(|a, b| a.0.order(&b.0));
    measured.sort_by(|a, b| a.0.order(&b.0));
    (law, measured)
}

/// The table's column widths: surface, speed, status, strikes, a law/engine pair of impulses,
/// a law/engine pair of ratios, max err.
const WIDTHS: [usize; 7] = [22, 7, 11, 8, 16, 14, 9];

/// One line of the table from its cells: the first four, then three impulse pairs, two ratio
/// pairs and max err; pairs are (law, engine) and right-aligned in two halves.
fn table_line(
    head: [&str; 4],
    impulses: [[String; 2]; 3],
    ratios: [[String; 2]; 2],
    err: &str,
) -> String {
    let w = WIDTHS;
    let pair = |p: &[String; 2], width: usize| {
        let half = width / 2;
        format!("{:>half$}{:>half$}", p[0], p[1])
    };
    let mut t = format!(
        "{:<a$}{:>b$}{:>c$}{:>d$}",
        head[0],
        head[1],
        head[2],
        head[3],
        a = w[0],
        b = w[1],
        c = w[2],
        d = w[3]
    );
    for p in &impulses {
        t += &pair(p, w[4]);
    }
    for p in &ratios {
        t += &pair(p, w[5]);
    }
    t + &format!("{err:>e$}", e = w[6])
}

/// The header: the pairs' names over their (law, engine) columns. ASCII only, so any terminal
/// shows it.
fn table_header() -> String {
    let w = WIDTHS;
    let groups = ["heel", "support knee", "support ankle"];
    let mut top = " ".repeat(w[..4].iter().sum());
    for g in groups {
        top += &format!("{g:>width$}", width = w[4]);
    }
    for g in ["knee T/G", "ankle T/G"] {
        top += &format!("{g:>width$}", width = w[5]);
    }
    let names = || ["law".to_string(), "engine".to_string()];
    let bottom = table_line(
        ["surface", "speed", "status", "strikes"],
        [names(), names(), names()],
        [names(), names()],
        "max err",
    );
    format!("{}\n{bottom}\n", top.trim_end())
}

/// The comparison table of the walks' summary rows.
fn comparison_table(rows: &[SummaryRow], report: &SweepReport, summary: &Path) -> String {
    let (law, measured) = lines(rows);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Walking, {PAPER_WALK_S} s per run, every heel strike analysed; impulse magnitudes in N*s, \
         means over a run's settled heel strikes (after its start-up, start_up_strikes in \
         summary.csv); speed in m/s"
    );
    t += &table_header();
    let show = |x: Option<f64>| x.map_or("-".into(), |x| format!("{x:.3}"));
    let ratio = |x: Option<&Line>, g: Option<&Line>, f: fn(&Line) -> Option<f64>| match (
        g.and_then(f),
        x.and_then(f),
    ) {
        (Some(g), Some(x)) if g > 0.0 => format!("{:.2}", x / g),
        _ => "-".into(),
    };
    for (key, line) in &law {
        let own = find(&measured, key);
        let pair = |f: fn(&Line) -> Option<f64>| [show(f(line)), show(own.and_then(f))];
        let ground = key.ground();
        let ratios = |f: fn(&Line) -> Option<f64>| {
            [
                ratio(Some(line), find(&law, &ground), f),
                ratio(own, find(&measured, &ground), f),
            ]
        };
        let err = line
            .error
            .map_or("-".into(), |x| format!("{:.1} %", 100.0 * x));
        let speed = format!("{:.2}", key.speed_m_per_s);
        let _ = writeln!(
            t,
            "{}",
            table_line(
                [&key.label(), &speed, line.status, &line.strikes],
                [pair(|l| l.external), pair(|l| l.knee), pair(|l| l.ankle)],
                [ratios(|l| l.knee), ratios(|l| l.ankle)],
                &err,
            )
        );
    }
    t += TABLE_NOTES;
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

/// What the walking table's columns are, printed under it.
const TABLE_NOTES: &str = "\
law: the closed form under law `engine` (the one the engine follows) at the engine's pre-impact \
state; engine: the engine's own (heel contact impulse; joints from the segments' momentum changes)
T/G: treadmill / ground at the same speed (1.00 on the ground)
max err: the largest over a run's heel strikes of |engine heel impulse - law's| / |law's|, in % \
(heel_error_max_fraction in summary.csv, a fraction)
*: left and right median heel impulses more than 5 % apart (external_asymmetry_fraction)
";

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
            trials: Vec::new(),
        }
    }

    /// The walking table: ground (the reference) first, then the driven and inertial belts;
    /// speeds with two decimals; law and engine columns under each impulse; the footnote
    /// defines max err; nothing but ASCII.
    #[test]
    fn the_walking_table_puts_ground_first_in_ascii() {
        use crate::sweep::row::RowStatus;
        use crate::sweep::runner::Stat;
        let mut rows = Vec::new();
        for (k, spec) in paper_grid().runs().unwrap().into_iter().enumerate().rev() {
            for (law, scale) in [("engine", 1.0), (MEASURED, 0.9)] {
                let mut row = SummaryRow::bare(&spec, RowStatus::Completed, "");
                row.law = law.to_string();
                row.strikes = Some(40);
                let heel = scale * (1.0 + k as f64 / 100.0);
                row.external = Some(Stat::single(heel));
                row.heel_error_max_fraction = (law == "engine").then_some(0.013);
                rows.push(row);
            }
        }
        let report = SweepReport {
            runs: 16,
            resumed: 0,
            ran: 16,
            failed: vec![],
            fell: vec![],
            wall_s: 1.0,
        };
        let t = comparison_table(&rows, &report, Path::new("summary.csv"));
        assert!(t.is_ascii(), "{t}");
        let body: Vec<&str> = t.lines().skip(3).take(16).collect();
        assert!(
            body[0].starts_with("ground ") && body[0].contains(" 0.80 "),
            "{t}"
        );
        assert!(body[1].contains(" 1.00 "), "{t}");
        assert!(body[4].starts_with("belt_kinematic "), "{t}");
        assert!(body[8].starts_with("belt_inertial 20 kg "), "{t}");
        assert!(body[15].starts_with("belt_inertial 200 kg ") && body[15].contains(" 1.40 "));
        assert!(t.lines().nth(2).unwrap().contains("law  engine"), "{t}");
        assert!(body[0].ends_with("1.3 %"), "{t}");
        assert!(
            t.contains("max err: the largest over a run's heel strikes"),
            "{t}"
        );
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
