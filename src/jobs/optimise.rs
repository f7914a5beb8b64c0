//! `heelstrike optimise`: the heel-strike posture that minimises the impulses at chosen sites
//! (docs/optimise.md).

use super::{check_out_folder, write_json};
use crate::error::{Error, Result};
use crate::optimise::spec;
use crate::optimise::subjects::{self, beside_trials};
use crate::optimise::{
    DEFAULT_BOUNDS, Objective, OptimumReport, Problem, SearchSettings, StrikeBounds, report, search,
};
use crate::scenario::{Scenario, SurfaceKind, default_restitution};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Every joint site: the default `--minimise`.
pub const ALL_JOINTS: &str =
    "support_contact,support_ankle,support_knee,support_hip,front_hip,front_knee,front_ankle";

/// `heelstrike optimise`: the posture that spares the joints.
#[derive(Debug, Clone, clap::Args)]
pub struct OptimiseOptions {
    /// Scenario file (gaits/*.toml): the starting posture, surface, velocities, e, μ.
    #[arg(default_value = "gaits/paper_ground.toml")]
    pub scenario: PathBuf,
    /// Sites to minimise, comma-separated, each optionally SITE:WEIGHT.
    #[arg(long, default_value = ALL_JOINTS)]
    pub minimise: String,
    /// `impulse` (magnitude under the law, N·s) or `measure` (eq 25).
    #[arg(long, default_value = "impulse")]
    pub measure: String,
    /// Contact law of the impulses (the engine's law: the one the walks use).
    #[arg(long, default_value = "engine")]
    pub law: String,
    /// Angles that move, comma-separated (one of them is solved to keep the heel down).
    #[arg(long, default_value = "trunk_lean,front_hip,front_knee,front_ankle")]
    pub vary: String,
    /// The angle solved for closure [default: the scenario's solved angle].
    #[arg(long)]
    pub solve: Option<String>,
    /// Bounds file.
    #[arg(long, default_value = DEFAULT_BOUNDS)]
    pub bounds: PathBuf,
    /// What is held fixed: `heel_velocity` (as given) or `walking_speed`.
    #[arg(long, default_value = "heel_velocity")]
    pub keep: String,
    /// Seed of the first swarm.
    #[arg(long, default_value_t = 16)]
    pub seed: u64,
    /// Swarms (independent starts), 1 to 64.
    #[arg(long, default_value_t = 4, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub starts: usize,
    /// Particles per swarm, 2 to 1000.
    #[arg(long, default_value_t = 24, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=1000))]
    pub particles: usize,
    /// Iterations per swarm, 1 to 10000.
    #[arg(long, default_value_t = 60, value_parser = clap::builder::RangedU64ValueParser::<u64>::new().range(1..=10000))]
    pub iterations: u64,
    /// Also optimise on the ground, the driven belt and the inertial belt (surfaces.json).
    #[arg(long)]
    pub surfaces: bool,
    /// Belt mass of the inertial belt of `--surfaces` when the scenario gives none, kg.
    #[arg(long, default_value_t = 20.0, value_parser = crate::input::belt_mass_arg)]
    pub belt_mass: f64,
    /// C3D trials whose plate strikes are placed beside the optimum (trials.json); the shipped
    /// ones are gaits/trials/*.c3d.
    #[arg(long, num_args = 1..)]
    pub trials: Vec<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "output/optimise")]
    pub out: PathBuf,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        super::defaults("optimise")
    }
}

impl OptimiseOptions {
    /// The search settings of these options.
    pub fn settings(&self) -> SearchSettings {
        SearchSettings {
            seed: self.seed,
            starts: self.starts,
            particles: self.particles,
            iterations: self.iterations,
        }
    }

    /// The command line that these options stand for.
    pub fn command(&self) -> String {
        let mut c = format!(
            "heelstrike optimise {} --minimise {} --measure {} --law {} --vary {} --bounds {} \
             --keep {} --seed {} --starts {} --particles {} --iterations {}",
            self.scenario.display(),
            self.minimise,
            self.measure,
            self.law,
            self.vary,
            self.bounds.display(),
            self.keep,
            self.seed,
            self.starts,
            self.particles,
            self.iterations
        );
        if let Some(s) = &self.solve {
            c += &format!(" --solve {s}");
        }
        if self.surfaces {
            c += &format!(" --surfaces --belt-mass {}", self.belt_mass);
        }
        if !self.trials.is_empty() {
            let files: Vec<String> = self
                .trials
                .iter()
                .map(|f| f.display().to_string())
                .collect();
            c += &format!(" --trials {}", files.join(" "));
        }
        c + &format!(" --out {}", self.out.display())
    }
}

/// The checked problem of these options on `scenario`.
pub fn problem_of(o: &OptimiseOptions, scenario: Scenario) -> Result<Problem> {
    let measure = spec::parse_measure(&o.measure)?;
    let objective = Objective {
        sites: spec::parse_sites(&o.minimise, measure)?,
        law: spec::parse_law(&o.law)?,
        measure,
    };
    let vary = spec::parse_angles(&o.vary)?;
    let solve = match &o.solve {
        None => None,
        Some(name) => Some(spec::angle_named(name).ok_or_else(|| Error::Argument {
            argument: "solve".into(),
            value: name.clone(),
            reason: "not an angle (trunk_lean, front_hip, … support_ankle)".into(),
        })?),
    };
    let bounds = StrikeBounds::load(&o.bounds, &scenario.model)?;
    let keep = spec::parse_keep(&o.keep, &scenario)?;
    spec::problem(scenario, objective, keep, &vary, solve, bounds)
}

/// Optimises `problem`, timing the search.
pub fn optimise_problem(
    problem: &Problem,
    settings: &SearchSettings,
    command: String,
) -> Result<OptimumReport> {
    let began = std::time::Instant::now();
    let result = search(problem, settings)?;
    let seconds = began.elapsed().as_secs_f64();
    Ok(report(problem, &result, settings, seconds, command))
}

/// One surface's optimum in `surfaces.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SurfaceOptimum {
    pub restitution: f64,
    pub belt_velocity_m_per_s: [f64; 2],
    pub start_value: f64,
    pub optimum_value: f64,
    pub optimum_posture_deg: BTreeMap<String, f64>,
    /// Largest |angle − the ground optimum's angle| over the varied angles, degrees.
    pub differs_from_ground_deg: f64,
    pub projected_gradient_relative: f64,
}

/// `scenario` moved onto `kind`: the same heel velocity relative to the surface, the belt (if
/// any) at −v_rel,x so the heel's world x velocity is 0 as in the paper's treadmill case, and
/// the paper's restitution of that surface; the inertial belt weighs the scenario's belt mass
/// or `belt_mass_kg`.
pub fn on_surface(scenario: &Scenario, kind: SurfaceKind, belt_mass_kg: f64) -> Scenario {
    let mut s = scenario.clone();
    let v_rel = scenario.relative_heel_velocity();
    let mass = scenario.surface.belt_mass_kg().unwrap_or(belt_mass_kg);
    s.surface = kind.surface(Some(mass)).expect("a mass is given");
    s.belt_velocity = match kind {
        SurfaceKind::Ground => Vector2::zeros(),
        _ => Vector2::new(-v_rel.x, 0.0),
    };
    s.heel_velocity = v_rel + s.belt_velocity;
    s.restitution = default_restitution(s.surface);
    s
}

/// Runs the optimisation and writes `optimum.json`, `optimum_impulse.json`, the figures and (with
/// `--surfaces`) `surfaces.json` into `--out`; lists the files on stderr.
pub fn run(o: &OptimiseOptions) -> Result<()> {
    check_out_folder("out", &o.out)?;
    let scenario = Scenario::load(&o.scenario)?;
    let problem = problem_of(o, scenario.clone())?;
    let report = optimise_problem(&problem, &o.settings(), o.command())?;
    std::fs::create_dir_all(&o.out).map_err(|source| Error::Write {
        file: o.out.clone(),
        source,
    })?;
    let mut files = vec![
        o.out.join("optimum.json"),
        o.out.join("optimum_impulse.json"),
    ];
    write_json(&files[0], &report)?;
    write_json(&files[1], &report.analysis)?;
    files.extend(crate::figures::optimise::optimum_figures(
        &problem, &report, &o.out,
    )?);
    if o.surfaces {
        let file = o.out.join("surfaces.json");
        write_json(&file, &surfaces(o, &scenario)?)?;
        files.push(file);
    }
    if !o.trials.is_empty() {
        let subjects = beside_trials(&problem, &o.trials, &o.settings())?;
        let file = o.out.join("trials.json");
        write_json(&file, &subjects)?;
        files.push(file);
        print!("{}", subjects::table(&subjects, &report.objective.unit));
    }
    eprintln!(
        "optimise: {} {} → {} {} ({} evaluations, {:.3} s; projected gradient {:.1e} relative)",
        report.objective.measure,
        fmt(report.start.value),
        fmt(report.optimum.value),
        report.objective.unit,
        report.search.evaluations,
        report.search.seconds,
        report.first_order.projected_gradient_relative
    );
    for file in files {
        eprintln!("wrote {}", file.display());
    }
    Ok(())
}

fn fmt(v: f64) -> String {
    format!("{v:.4}")
}

/// The optimum on the ground, the driven belt and the inertial belt.
fn surfaces(o: &OptimiseOptions, scenario: &Scenario) -> Result<BTreeMap<String, SurfaceOptimum>> {
    let mut out = BTreeMap::new();
    let mut ground: Option<BTreeMap<String, f64>> = None;
    for kind in SurfaceKind::ALL {
        let s = on_surface(scenario, kind, o.belt_mass);
        let (restitution, belt) = (s.restitution, [s.belt_velocity.x, s.belt_velocity.y]);
        let problem = problem_of(o, s)?;
        let r = optimise_problem(&problem, &o.settings(), o.command())?;
        let posture = r.optimum.posture_deg.clone();
        let reference = ground.get_or_insert_with(|| posture.clone());
        let differs = r
            .varied
            .iter()
            .filter_map(|name| spec::angle_named(name))
            .map(|a| (posture[a.field()] - reference[a.field()]).abs())
            .fold(0.0, f64::max);
        out.insert(
            kind.name().to_string(),
            SurfaceOptimum {
                restitution,
                belt_velocity_m_per_s: belt,
                start_value: r.start.value,
                optimum_value: r.optimum.value,
                optimum_posture_deg: posture,
                differs_from_ground_deg: differs,
                projected_gradient_relative: r.first_order.projected_gradient_relative,
            },
        );
    }
    Ok(out)
}
