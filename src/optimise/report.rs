//! `optimum.json`: the objective, the bounds, the start and the optimum, the improvement per site,
//! the sensitivities at both, the first-order check, the search and the full analysis.

use super::problem::{Keep, Problem, site_index};
use super::refine::GRADIENT_STEP_RAD;
use super::search::{SearchResult, SearchSettings};
use super::spec::angle_name;
use crate::impulse::{Analysis, Site, analyse};
use crate::posture::{Posture, PostureAngle};
use serde::Serialize;
use std::collections::BTreeMap;

/// What was minimised.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectiveEcho {
    /// Weight of each site.
    pub sites: BTreeMap<String, f64>,
    pub law: String,
    /// `impulse` (magnitude, N·s) or `measure` (eq 25, dimensionless).
    pub measure: String,
    pub unit: String,
}

/// One posture and its objective.
#[derive(Debug, Clone, Serialize)]
pub struct PostureValue {
    /// All seven clinical angles, degrees (scenario names).
    pub posture_deg: BTreeMap<String, f64>,
    /// The objective, N·s (or dimensionless for the measure).
    pub value: f64,
    /// Heel velocity relative to the surface used there, m/s.
    pub heel_velocity_relative_m_per_s: [f64; 2],
    /// Each site's magnitude (or measure) there.
    pub sites: BTreeMap<String, f64>,
}

/// One site from start to optimum.
#[derive(Debug, Clone, Serialize)]
pub struct Improvement {
    pub start: f64,
    pub optimum: f64,
    /// optimum − start.
    pub change: f64,
    /// 100 · change / start.
    pub change_percent: f64,
}

/// The first-order check of the optimum.
#[derive(Debug, Clone, Serialize)]
pub struct FirstOrderEcho {
    /// max |projected gradient| / objective, per rad.
    pub projected_gradient_relative: f64,
    /// The objective's gradient, per degree.
    pub gradient_per_deg: BTreeMap<String, f64>,
    /// `angle: lower|upper` for each free angle held by a bound.
    pub active_bounds: BTreeMap<String, String>,
    /// Active constraints beyond the box (a point on the surface, the solved angle on a bound)
    /// with their multipliers (objective per m or per rad).
    pub active_constraints: BTreeMap<String, f64>,
    pub step_rad: f64,
}

/// How the optimum was found.
#[derive(Debug, Clone, Serialize)]
pub struct SearchEcho {
    pub method: String,
    pub seed: u64,
    pub starts: usize,
    pub particles: usize,
    pub iterations: u64,
    /// The refined objective from each start.
    pub start_values: Vec<f64>,
    pub evaluations: usize,
    pub seconds: f64,
}

/// The document written to `optimum.json`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimumReport {
    pub command: String,
    pub objective: ObjectiveEcho,
    /// `heel_velocity` or `walking_speed`, with the fitted walker.
    pub keep: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walking_speed_m_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub leg_rate_rad_per_s: Option<f64>,
    /// The angles the search moved, and the one solved for closure.
    pub varied: Vec<String>,
    pub solved: String,
    /// [lower, upper] of each varied angle, degrees.
    pub bounds_deg: BTreeMap<String, [f64; 2]>,
    pub start: PostureValue,
    pub optimum: PostureValue,
    /// By site: start, optimum, change.
    pub improvement: BTreeMap<String, Improvement>,
    /// d (site magnitude) / d angle by site, then angle, per degree, at the start and optimum.
    pub sensitivities_per_deg: BTreeMap<String, BTreeMap<String, BTreeMap<String, f64>>>,
    pub first_order: FirstOrderEcho,
    pub search: SearchEcho,
    /// The `impulse --json` document at the optimum.
    pub analysis: Analysis,
}

/// All seven angles of `p`, degrees.
pub fn posture_deg(p: &Posture) -> BTreeMap<String, f64> {
    let mut q = *p;
    PostureAngle::ALL
        .into_iter()
        .map(|a| (a.field().to_string(), q.angle_mut(a).to_degrees()))
        .collect()
}

fn posture_value(problem: &Problem, p: &Posture) -> PostureValue {
    let v = problem.relative_heel_velocity(p);
    let sites = problem.site_values(p);
    PostureValue {
        posture_deg: posture_deg(p),
        value: problem.value_of(p),
        heel_velocity_relative_m_per_s: [v.x, v.y],
        sites: Site::ALL
            .into_iter()
            .map(|s| (s.name().to_string(), sites[site_index(s)]))
            .collect(),
    }
}

/// d (site value) / d angle for every site and free angle at `x`, per degree (central
/// differences through the closing solve); sites whose differences fail are left out.
pub fn sensitivities(problem: &Problem, x: &[f64]) -> BTreeMap<String, BTreeMap<String, f64>> {
    let h = GRADIENT_STEP_RAD;
    let mut out: BTreeMap<String, BTreeMap<String, f64>> = BTreeMap::new();
    for (i, &which) in problem.free.iter().enumerate() {
        let at = |d: f64| {
            let mut y = x.to_vec();
            y[i] += d;
            problem.posture_at(&y).ok().map(|p| problem.site_values(&p))
        };
        let (Some(plus), Some(minus)) = (at(h), at(-h)) else {
            continue;
        };
        for site in Site::ALL {
            let k = site_index(site);
            let per_rad = (plus[k] - minus[k]) / (2.0 * h);
            out.entry(site.name().to_string())
                .or_default()
                .insert(angle_name(which).to_string(), per_rad.to_radians());
        }
    }
    out
}

/// The report of a finished search; `start` is the scenario's posture, `seconds` the search's
/// time and `command` the command line that made it.
pub fn report(
    problem: &Problem,
    result: &SearchResult,
    settings: &SearchSettings,
    seconds: f64,
    command: String,
) -> OptimumReport {
    let start_posture = problem.scenario.posture;
    let start = posture_value(problem, &start_posture);
    let optimum = posture_value(problem, &result.posture);
    let improvement = Site::ALL
        .into_iter()
        .map(|s| {
            let (a, b) = (start.sites[s.name()], optimum.sites[s.name()]);
            let imp = Improvement {
                start: a,
                optimum: b,
                change: b - a,
                change_percent: 100.0 * (b - a) / a,
            };
            (s.name().to_string(), imp)
        })
        .collect();
    let mut sens = BTreeMap::new();
    sens.insert(
        "start".to_string(),
        sensitivities(problem, &problem.free_values(&start_posture)),
    );
    sens.insert("optimum".to_string(), sensitivities(problem, &result.x));
    let (speed, rate) = match problem.keep {
        Keep::HeelVelocity => (None, None),
        Keep::WalkingSpeed {
            speed_m_per_s,
            leg_rate_rad_per_s,
        } => (Some(speed_m_per_s), Some(leg_rate_rad_per_s)),
    };
    OptimumReport {
        command,
        objective: objective_echo(problem),
        keep: problem.keep.name().into(),
        walking_speed_m_per_s: speed,
        leg_rate_rad_per_s: rate,
        varied: problem
            .varied()
            .map(|a| angle_name(a).to_string())
            .collect(),
        solved: angle_name(problem.solved).into(),
        bounds_deg: problem
            .varied()
            .map(|a| {
                let [lo, hi] = problem.bounds.of(a);
                (a.field().to_string(), [lo.to_degrees(), hi.to_degrees()])
            })
            .collect(),
        start,
        optimum,
        improvement,
        sensitivities_per_deg: sens,
        first_order: first_order_echo(problem, result),
        search: SearchEcho {
            method: "argmin particle swarm, then projected Newton (central differences)".into(),
            seed: settings.seed,
            starts: settings.starts,
            particles: settings.particles,
            iterations: settings.iterations,
            start_values: result.start_values.clone(),
            evaluations: result.evaluations,
            seconds,
        },
        analysis: analyse(&problem.scenario_at(&result.posture)),
    }
}

fn objective_echo(problem: &Problem) -> ObjectiveEcho {
    let o = &problem.objective;
    ObjectiveEcho {
        sites: o
            .sites
            .iter()
            .map(|(s, w)| (s.name().to_string(), *w))
            .collect(),
        law: o.law.name().into(),
        measure: o.measure.name().into(),
        unit: o.measure.unit().into(),
    }
}

fn first_order_echo(problem: &Problem, result: &SearchResult) -> FirstOrderEcho {
    let fo = &result.first_order;
    FirstOrderEcho {
        projected_gradient_relative: fo.projected_relative,
        gradient_per_deg: problem
            .free
            .iter()
            .zip(&fo.gradient)
            .map(|(a, g)| (angle_name(*a).to_string(), g.to_radians()))
            .collect(),
        active_bounds: fo
            .active
            .iter()
            .map(|(a, side)| (angle_name(*a).to_string(), side.to_string()))
            .collect(),
        active_constraints: fo.constraints.iter().cloned().collect(),
        step_rad: GRADIENT_STEP_RAD,
    }
}
