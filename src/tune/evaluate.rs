//! One candidate: the gait its parameter values make, walked through every scenario of the
//! recipe and scored.

use super::objective::{Observed, term};
use super::recipe::{Recipe, TuneScenario};
use super::target::TargetKind;
use crate::error::Result;
use crate::gait::Gait;
use crate::gait::path::GaitValue;
use crate::model::winter_model;
use crate::sim::setup::{WalkArgs, walk_options, walk_options_on};
use crate::sim::{WalkOptions, walk};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One scenario of a candidate: what the walk showed and each target's weighted term.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioScore {
    /// E.g. `ground 1.20 m/s 12 s default`.
    pub scenario: String,
    pub observed: Observed,
    /// Target name → weight × term.
    pub terms: BTreeMap<&'static str, f64>,
}

/// A scored candidate.
#[derive(Debug, Clone, Serialize)]
pub struct Candidate {
    /// Parameter values, the recipe's order.
    pub values: Vec<f64>,
    /// Σ over scenarios and targets of weight × term, plus the out-of-bounds penalty.
    pub score: f64,
    /// Distance of the search point outside the bounds, squared, × [`BOUNDS_PENALTY`].
    pub bounds_penalty: f64,
    pub scenarios: Vec<ScenarioScore>,
    /// Why the gait could not walk (an invalid combination of values); `None` when it walked.
    pub invalid: Option<String>,
}

/// Weight of the squared distance (in ranges) of a search point outside its bounds.
pub const BOUNDS_PENALTY: f64 = 100.0;

impl Candidate {
    /// Target name → weighted term summed over the scenarios.
    pub fn totals(&self) -> BTreeMap<&'static str, f64> {
        let mut out = BTreeMap::new();
        for s in &self.scenarios {
            for (name, x) in &s.terms {
                *out.entry(*name).or_insert(0.0) += x;
            }
        }
        out
    }
}

/// Walks candidates: the start gait's fields, the recipe, and the walk options of each scenario.
pub struct Evaluator {
    pub recipe: Recipe,
    start: GaitValue,
    options: Vec<WalkOptions>,
}

impl TuneScenario {
    /// A short label for outputs.
    pub fn label(&self) -> String {
        let surface = match self.surface {
            crate::scenario::Surface::BeltInertial { mass_kg } => {
                format!("belt_inertial {mass_kg} kg")
            }
            s => s.name().to_string(),
        };
        let body = self.body.map_or(String::new(), |b| {
            format!(" winter {} m {} kg", b.height_m, b.mass_kg)
        });
        format!(
            "{surface} {:.2} m/s {} s {}{body}",
            self.speed_m_per_s, self.duration_s, self.step_name
        )
    }
}

impl Evaluator {
    /// Loads the model and builds each scenario's walk options with the start gait.
    pub fn new(recipe: Recipe, gait_file: &Path, model_file: &Path) -> Result<Evaluator> {
        let options = recipe
            .scenarios
            .iter()
            .map(|s| {
                let args = WalkArgs {
                    speed_m_per_s: Some(s.speed_m_per_s),
                    restitution: s.restitution,
                    step: s.step,
                    ..WalkArgs::new(gait_file, model_file, s.surface, s.duration_s)
                };
                match s.body {
                    Some(b) => walk_options_on(
                        &args,
                        winter_model(b.height_m, b.mass_kg)?,
                        &format!("the Winter body of {} m, {} kg", b.height_m, b.mass_kg),
                    ),
                    None => walk_options(&args),
                }
            })
            .collect::<Result<Vec<_>>>()?;
        let start = GaitValue::of(&options[0].gait);
        Ok(Evaluator {
            recipe,
            start,
            options,
        })
    }

    /// The start gait's value of every parameter.
    pub fn start_values(&self) -> Vec<f64> {
        let p = &self.recipe.parameters;
        p.iter()
            .map(|p| self.start.get(&p.path).expect("checked"))
            .collect()
    }

    /// The gait with the parameters at `values`, checked.
    pub fn gait(&self, values: &[f64]) -> std::result::Result<Gait, String> {
        let mut g = self.start.clone();
        for (p, &x) in self.recipe.parameters.iter().zip(values) {
            g.set(&p.path, x).expect("checked");
        }
        let gait = g.gait()?;
        gait.validate(&self.recipe.file)
            .map_err(|e| e.to_string())?;
        Ok(gait)
    }

    /// Walks `values` through every scenario and scores it.
    pub fn evaluate(&self, values: &[f64], bounds_penalty: f64) -> Candidate {
        let gait = self.gait(values);
        let scenarios: Vec<ScenarioScore> = self
            .recipe
            .scenarios
            .iter()
            .zip(&self.options)
            .map(|(s, o)| {
                let observed = match &gait {
                    Ok(g) => self.walk(o, g, s),
                    Err(_) => Observed::failed(s.speed_m_per_s, s.duration_s),
                };
                let terms = self
                    .recipe
                    .targets
                    .iter()
                    .filter(|t| s.targets.as_ref().is_none_or(|k| k.contains(&t.kind)))
                    .map(|t| (t.kind.name(), t.weight * term(t, &observed)))
                    .collect();
                ScenarioScore {
                    scenario: s.label(),
                    observed,
                    terms,
                }
            })
            .collect();
        let score = scenarios.iter().flat_map(|s| s.terms.values()).sum::<f64>() + bounds_penalty;
        Candidate {
            values: values.to_vec(),
            score,
            bounds_penalty,
            scenarios,
            invalid: gait.err(),
        }
    }

    fn walk(&self, o: &WalkOptions, gait: &Gait, s: &TuneScenario) -> Observed {
        let options = WalkOptions {
            gait: gait.clone(),
            mcap: false,
            trace: false,
            ..o.clone()
        };
        // The torque clamps the walk ran with: the gait's at its speed, scaled to the body.
        match (walk(&options, None), options.walked_gait()) {
            (Ok(outcome), Ok(walked)) => Observed::of(&outcome.summary, &walked),
            _ => Observed::failed(s.speed_m_per_s, s.duration_s),
        }
    }

    /// Every target name of the recipe, in output order.
    pub fn target_names(&self) -> Vec<&'static str> {
        TargetKind::ALL
            .iter()
            .filter(|k| self.recipe.targets.iter().any(|t| t.kind == **k))
            .map(|k| k.name())
            .collect()
    }
}
