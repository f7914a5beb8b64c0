//! A tuning recipe (`gaits/tune/*.toml`): the free gait parameters with bounds, the scenarios
//! every candidate walks, the weighted targets and the search settings. Read and checked once;
//! every error names the recipe file, the field and the value.

use super::target::{Target, TargetKind};
use crate::error::{Error, Result, read_text};
use crate::gait::Gait;
use crate::gait::path::{self, GaitValue};
use crate::scenario::{Surface, SurfaceKind};
use crate::sim::setup::StepSettings;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecipeFile {
    #[serde(default)]
    description: String,
    /// Natural frequency of the contacts' softness in every scenario, Hz (without it, the
    /// walks' `WALK_CONTACT_FREQUENCY_HZ`): the searches made on rapier's 60 Hz contacts say so.
    contact_hz: Option<f64>,
    /// Coarse steps (`M,S,R`, as `simulate --coarse`) of the scenarios at the default steps
    /// (without it, the default preset's): the searches made before the default preset's
    /// coarse steps changed say theirs.
    default_coarse: Option<String>,
    /// A fixed touchdown margin of every scenario's steps, m (`StepSettings::touchdown_margin_m`;
    /// without it, the presets' lookahead): the searches made before the presets changed say
    /// theirs, 0.005.
    touchdown_margin_m: Option<f64>,
    /// Contact spheres centred as the start placement has each foot in every scenario
    /// (`StepSettings::spheres_at_start_placement`; without it, on the sole): the searches
    /// made before the spheres moved say `true`.
    #[serde(default)]
    spheres_at_start_placement: bool,
    search: Search,
    #[serde(default)]
    parameters: Vec<Parameter>,
    #[serde(default)]
    scenarios: Vec<ScenarioFile>,
    #[serde(default)]
    targets: BTreeMap<String, toml::Table>,
}

/// The search settings (`[search]`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Search {
    /// How candidates are proposed (without it, CMA-ES).
    #[serde(default)]
    pub method: Method,
    /// CMA-ES candidates per generation, 2 to 1000; not given with `coordinate`.
    pub population: Option<usize>,
    /// Generations (CMA-ES) or sweeps (`coordinate`), 1 to 100 000 (`--generations`
    /// overrides).
    pub generations: usize,
    /// CMA-ES's initial step, or `coordinate`'s fixed step, as a fraction of every parameter's
    /// range, in (0, 1].
    #[serde(default = "default_sigma")]
    pub sigma: f64,
}

/// The search method (`search.method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// CMA-ES (the `cmaes` crate): a population of candidates per generation, seeded.
    #[default]
    CmaEs,
    /// A greedy coordinate (compass) search: each sweep steps one parameter at a time by
    /// ± `sigma` of its range, walks both candidates and keeps the better if it beats the
    /// current gait. Deterministic (the seed has no effect).
    Coordinate,
}

fn default_sigma() -> f64 {
    0.2
}

/// A free parameter (`[[parameters]]`): a gait-file field path and its bounds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// E.g. `states.early_s`, `gains.knee.kd`, `states.curves.stance_knee_deg[1][1]`.
    pub path: String,
    pub min: f64,
    pub max: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    surface: String,
    belt_mass_kg: Option<f64>,
    speed_m_per_s: f64,
    duration_s: f64,
    #[serde(default = "default_step")]
    step: String,
    restitution: Option<f64>,
    body: Option<WinterBody>,
    /// The recipe's targets this scenario is scored on (without it, all of them).
    targets: Option<Vec<String>>,
}

/// A body made from Winter's table for a scenario (`body = { height_m, mass_kg }`), as
/// `heelstrike winter-model` makes it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WinterBody {
    pub height_m: f64,
    pub mass_kg: f64,
}

fn default_step() -> String {
    "default".into()
}

/// One walk every candidate takes.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneScenario {
    pub surface: Surface,
    /// m/s.
    pub speed_m_per_s: f64,
    /// s.
    pub duration_s: f64,
    /// `default`, `fast` or `fastest`.
    pub step_name: String,
    pub step: StepSettings,
    /// `None`: the paper's value for the surface.
    pub restitution: Option<f64>,
    /// `None`: the search's model (`--model`).
    pub body: Option<WinterBody>,
    /// The targets the scenario is scored on; `None`: every target of the recipe.
    pub targets: Option<Vec<TargetKind>>,
}

/// A checked recipe.
#[derive(Debug, Clone, PartialEq)]
pub struct Recipe {
    pub file: PathBuf,
    pub description: String,
    pub search: Search,
    pub parameters: Vec<Parameter>,
    pub scenarios: Vec<TuneScenario>,
    pub targets: Vec<Target>,
}

impl Recipe {
    /// Reads `file` and checks it, the parameter paths and bounds against `gait` (the start).
    pub fn load(file: &Path, gait: &Gait) -> Result<Recipe> {
        let text = read_text(file)?;
        let raw: RecipeFile = toml::from_str(&text).map_err(|e| {
            crate::input::parse_error(file, &text, "a tuning recipe", e.to_string())
        })?;
        check_search(file, &raw.search)?;
        check_parameters(file, &raw.parameters, gait)?;
        if raw.scenarios.is_empty() {
            return Err(Error::invalid(
                file,
                "scenarios",
                "[]",
                "give at least one scenario",
            ));
        }
        let mut scenarios = raw
            .scenarios
            .iter()
            .enumerate()
            .map(|(i, s)| scenario(file, i, s))
            .collect::<Result<Vec<_>>>()?;
        if let Some(hz) = raw.contact_hz {
            let range = crate::input::CONTACT_FREQUENCY_HZ;
            crate::input::require_in(file, "contact_hz", hz, &range, "Hz")?;
            for s in &mut scenarios {
                s.step.contact_frequency_hz = hz;
            }
        }
        if let Some(text) = &raw.default_coarse {
            use crate::sim::setup::{COARSE_FORMAT, Coarse};
            let coarse: Coarse = text.parse().map_err(|_| {
                Error::invalid(
                    file,
                    "default_coarse",
                    text,
                    format!("must be {COARSE_FORMAT}"),
                )
            })?;
            for s in scenarios.iter_mut().filter(|s| s.step_name == "default") {
                s.step.coarse = Some(coarse);
            }
        }
        if let Some(margin) = raw.touchdown_margin_m {
            let range = crate::input::TOUCHDOWN_MARGIN_M;
            crate::input::require_in(file, "touchdown_margin_m", margin, &range, "m")?;
            for s in &mut scenarios {
                s.step.touchdown_margin_m = Some(margin);
            }
        }
        for s in &mut scenarios {
            s.step.spheres_at_start_placement = raw.spheres_at_start_placement;
        }
        let targets = raw
            .targets
            .iter()
            .map(|(name, table)| target(file, name, table))
            .collect::<Result<Vec<_>>>()?;
        if targets.is_empty() {
            return Err(Error::invalid(
                file,
                "targets",
                "{}",
                "give at least one target",
            ));
        }
        for (i, (s, raw_s)) in scenarios.iter_mut().zip(&raw.scenarios).enumerate() {
            s.targets = scenario_targets(file, i, raw_s.targets.as_deref(), &targets)?;
        }
        Ok(Recipe {
            file: file.to_path_buf(),
            description: raw.description,
            search: raw.search,
            parameters: raw.parameters,
            scenarios,
            targets,
        })
    }
}

fn check_search(file: &Path, s: &Search) -> Result<()> {
    match (s.method, s.population) {
        (Method::CmaEs, Some(p)) if (2..=1000).contains(&p) => {}
        (Method::CmaEs, p) => {
            let p = p.map_or("(none)".to_string(), |p| p.to_string());
            return Err(Error::invalid(
                file,
                "search.population",
                p,
                "CMA-ES needs one in [2, 1000]",
            ));
        }
        (Method::Coordinate, None) => {}
        (Method::Coordinate, Some(p)) => {
            return Err(Error::invalid(
                file,
                "search.population",
                p,
                "only for CMA-ES: a coordinate search walks two candidates per parameter",
            ));
        }
    }
    if !(1..=100_000).contains(&s.generations) {
        let why = "must be in [1, 100000]";
        return Err(Error::invalid(
            file,
            "search.generations",
            s.generations,
            why,
        ));
    }
    if !(s.sigma > 0.0 && s.sigma <= 1.0) {
        return Err(Error::invalid(
            file,
            "search.sigma",
            s.sigma,
            "must be in (0, 1]",
        ));
    }
    Ok(())
}

/// Every path names a number of the gait, once, and not one the gait gives over speed; bounds
/// finite, min < max, the start value within them, and the gait valid at each bound.
fn check_parameters(file: &Path, parameters: &[Parameter], gait: &Gait) -> Result<()> {
    if parameters.is_empty() {
        return Err(Error::invalid(
            file,
            "parameters",
            "[]",
            "give at least one parameter",
        ));
    }
    let value = GaitValue::of(gait);
    for (i, p) in parameters.iter().enumerate() {
        let field = |f: &str| format!("parameters[{i}].{f}");
        let Some(start) = value.get(&p.path) else {
            let why = "not a number field of the gait (a path like `gains.knee.kd` or \
                       `states.curves.stance_knee_deg[1][1]`)";
            return Err(Error::invalid(file, field("path"), &p.path, why));
        };
        if parameters[..i].iter().any(|q| path::same(&q.path, &p.path)) {
            return Err(Error::invalid(file, field("path"), &p.path, "given twice"));
        }
        let mut tables = gait.states.by_speed.iter().flat_map(|b| &b.fields);
        if let Some(k) = tables.position(|t| path::same(&t.path, &p.path)) {
            let why = format!(
                "the gait gives this field over speed (states.by_speed.fields[{k}]), which a walk \
                 reads in its place: free the table's points (states.by_speed.fields[{k}].table[j][1])"
            );
            return Err(Error::invalid(file, field("path"), &p.path, why));
        }
        for (name, x) in [("min", p.min), ("max", p.max)] {
            if !x.is_finite() {
                return Err(Error::invalid(file, field(name), x, "must be finite"));
            }
        }
        if p.min >= p.max {
            let why = format!("must be below max = {} (bounds reversed or empty)", p.max);
            return Err(Error::invalid(file, field("min"), p.min, why));
        }
        if start < p.min || start > p.max {
            let why = format!(
                "the start gait's {} = {start} lies outside [{}, {}]",
                p.path, p.min, p.max
            );
            return Err(Error::invalid(file, field("min"), p.min, why));
        }
        for (name, x) in [("min", p.min), ("max", p.max)] {
            let mut at = value.clone();
            at.set(&p.path, x).expect("the path was found");
            let valid = at.gait().and_then(|g| {
                g.validate(file).map_err(|e| match e {
                    Error::Invalid { field, reason, .. } => format!("{field} {reason}"),
                    e => e.to_string(),
                })
            });
            if let Err(e) = valid {
                let why = format!("outside the parameter's valid range ({e})");
                return Err(Error::invalid(file, field(name), x, why));
            }
        }
    }
    Ok(())
}

fn scenario(file: &Path, i: usize, s: &ScenarioFile) -> Result<TuneScenario> {
    let field = |f: &str| format!("scenarios[{i}].{f}");
    let kind = SurfaceKind::from_name(&s.surface).ok_or_else(|| {
        let why = "must be ground, belt_kinematic or belt_inertial";
        Error::invalid(file, field("surface"), &s.surface, why)
    })?;
    let surface = match (kind, s.belt_mass_kg) {
        (SurfaceKind::BeltInertial, Some(m)) if m.is_finite() && m > 0.0 => {
            Surface::BeltInertial { mass_kg: m }
        }
        (SurfaceKind::BeltInertial, m) => {
            let m = m.map_or("(none)".to_string(), |m| m.to_string());
            return Err(Error::invalid(
                file,
                field("belt_mass_kg"),
                m,
                "belt_inertial needs a mass > 0, kg",
            ));
        }
        (_, Some(m)) => {
            return Err(Error::invalid(
                file,
                field("belt_mass_kg"),
                m,
                "only for belt_inertial",
            ));
        }
        (SurfaceKind::Ground, None) => Surface::Ground,
        (SurfaceKind::BeltKinematic, None) => Surface::BeltKinematic,
    };
    let step = match s.step.as_str() {
        "default" => StepSettings::DEFAULT,
        "fast" => StepSettings::FAST,
        "fastest" => StepSettings::FASTEST,
        other => {
            return Err(Error::invalid(
                file,
                field("step"),
                other,
                "must be default, fast or fastest",
            ));
        }
    };
    let range = |name: &str, x: f64, lo: f64, hi: f64| {
        if x.is_finite() && (lo..=hi).contains(&x) {
            Ok(())
        } else {
            Err(Error::invalid(
                file,
                field(name),
                x,
                format!("must be in [{lo}, {hi}]"),
            ))
        }
    };
    range("speed_m_per_s", s.speed_m_per_s, 0.05, 10.0)?;
    range("duration_s", s.duration_s, 0.001, 3600.0)?;
    if let Some(e) = s.restitution {
        range("restitution", e, 0.0, 1.0)?;
    }
    if let Some(b) = s.body {
        check_body(file, i, b)?;
    }
    Ok(TuneScenario {
        body: s.body,
        surface,
        speed_m_per_s: s.speed_m_per_s,
        duration_s: s.duration_s,
        step_name: s.step.clone(),
        step,
        restitution: s.restitution,
        targets: None,
    })
}

/// A scenario's `targets` (`None`: every target of the recipe): at least one, each a target of
/// the recipe, none twice.
fn scenario_targets(
    file: &Path,
    i: usize,
    names: Option<&[String]>,
    targets: &[Target],
) -> Result<Option<Vec<TargetKind>>> {
    let Some(names) = names else {
        return Ok(None);
    };
    let field = format!("scenarios[{i}].targets");
    if names.is_empty() {
        let why = "name at least one of the recipe's targets, or leave it out for all";
        return Err(Error::invalid(file, field, "[]", why));
    }
    let mut kinds = Vec::new();
    for name in names {
        let kind = TargetKind::from_name(name).filter(|k| targets.iter().any(|t| t.kind == *k));
        let Some(kind) = kind else {
            let known: Vec<&str> = targets.iter().map(|t| t.kind.name()).collect();
            let why = format!("not a target of the recipe (it has: {})", known.join(", "));
            return Err(Error::invalid(file, field, name, why));
        };
        if kinds.contains(&kind) {
            return Err(Error::invalid(file, field, name, "named twice"));
        }
        kinds.push(kind);
    }
    Ok(Some(kinds))
}

/// A scenario's Winter body can be made: its height and mass within `winter-model`'s ranges.
fn check_body(file: &Path, i: usize, b: WinterBody) -> Result<()> {
    crate::model::winter_model(b.height_m, b.mass_kg).map_err(|e| match e {
        Error::Argument {
            argument,
            value,
            reason,
        } => {
            let name = if argument == "height" {
                "height_m"
            } else {
                "mass_kg"
            };
            Error::invalid(file, format!("scenarios[{i}].body.{name}"), value, reason)
        }
        e => e,
    })?;
    Ok(())
}

/// The target `targets.<name>`: a known name, `weight` > 0, and only its own settings.
fn target(file: &Path, name: &str, table: &toml::Table) -> Result<Target> {
    let field = |f: &str| format!("targets.{name}.{f}");
    let kind = TargetKind::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = TargetKind::ALL.iter().map(|k| k.name()).collect();
        let why = format!("unknown target; known: {}", known.join(", "));
        Error::invalid(file, format!("targets.{name}"), name, why)
    })?;
    let number = |key: &str, v: &toml::Value| match v {
        toml::Value::Float(x) => Ok(*x),
        toml::Value::Integer(i) => Ok(*i as f64),
        other => Err(Error::invalid(file, field(key), other, "must be a number")),
    };
    let weight = match table.get("weight") {
        Some(v) => number("weight", v)?,
        None => {
            return Err(Error::invalid(
                file,
                field("weight"),
                "(none)",
                "give a weight > 0",
            ));
        }
    };
    if !(weight.is_finite() && weight > 0.0) {
        return Err(Error::invalid(file, field("weight"), weight, "must be > 0"));
    }
    let mut t = Target::new(kind, weight);
    for (key, v) in table.iter().filter(|(k, _)| *k != "weight") {
        let Some((known, _)) = kind.defaults().iter().find(|(k, _)| k == key) else {
            let names: Vec<&str> = kind.defaults().iter().map(|(k, _)| *k).collect();
            let why = format!(
                "not a setting of `{name}` (it has: weight {})",
                names.join(" ")
            );
            return Err(Error::invalid(file, field(key), key, why));
        };
        let x = number(key, v)?;
        if !x.is_finite() {
            return Err(Error::invalid(file, field(key), x, "must be finite"));
        }
        if TargetKind::POSITIVE_SETTINGS.contains(known) && x <= 0.0 {
            return Err(Error::invalid(file, field(key), x, "must be > 0"));
        }
        if TargetKind::SHARE_SETTINGS.contains(known) && !(0.0..=1.0).contains(&x) {
            return Err(Error::invalid(file, field(key), x, "must be in [0, 1]"));
        }
        t.settings.insert(known, x);
    }
    Ok(t)
}
