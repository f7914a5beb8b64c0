//! One heel strike of a walk: the closed-form analysis at the engine's pre-impact state and the
//! engine's own impulse over the impact window, side by side.

use super::support::{LawModes, SupportOutcome, SupportState, WalkingLaws};
use crate::impulse::{ImpactSystem, JOINTS, Law, Regime, evaluate_law, measure::stack_measure};
use crate::log::ImpactLaws;
use crate::model::Model;
use crate::posture::{Posture, PostureAngle, Side};
use crate::scenario::Surface;
use nalgebra::Vector2;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// A strike agrees with the closed form when its engine heel impulse is within this fraction of
/// the `engine` law's (2 %: the walking targets in docs/walking.md).
pub const AGREEMENT_TOLERANCE: f64 = 0.02;

/// Fraction of the impact step after which a heel contact begins late enough for rapier to cut
/// its friction short (its last substep at 4 substeps; docs/engine.md).
const LATE_CONTACT_FRACTION: f64 = 0.75;

/// The engine's pre-impact state of a strike, taken before the step in which the heel first
/// carried load.
#[derive(Debug, Clone, Copy)]
pub struct PreImpact {
    /// s.
    pub time_s: f64,
    /// The striking leg.
    pub front: Side,
    /// Posture with `front` as the striking leg.
    pub posture: Posture,
    /// Striking heel velocity relative to the surface, m/s.
    pub heel_velocity: Vector2<f64>,
    /// Linear momentum of every segment, `SegmentId::ALL` order, world frame, N·s; zeros when no
    /// unloaded foot was within 5 mm of the surface (no strike can follow such a state).
    pub segment_momentum: [Vector2<f64>; 7],
    /// Whether the support foot's heel and ball were loaded in the step before.
    pub support_heel_loaded: bool,
    pub support_ball_loaded: bool,
    /// Height of the striking heel's contact sphere above the surface, m.
    pub heel_gap_m: f64,
    /// What the `unilateral` law needs of the engine's state (None under the same condition as
    /// the zero momenta: no strike can follow).
    pub support: Option<SupportState>,
}

/// One law's prediction at a strike.
#[derive(Debug, Clone, Serialize)]
pub struct LawRecord {
    /// External heel impulse on the body [x, y], world frame, N·s.
    #[serde(rename = "external_n_s")]
    pub external: [f64; 2],
    /// Its magnitude, N·s.
    #[serde(rename = "external_magnitude_n_s")]
    pub magnitude: f64,
    pub regime: Regime,
    /// Internal impulse magnitude per joint (`JOINTS` names), N·s.
    #[serde(rename = "internal_magnitude_n_s")]
    pub internal: BTreeMap<String, f64>,
}

/// The laws of a strike record by name; a law that failed at the strike is `null` in the file
/// (its reason in the record's `law_failures`).
#[derive(Debug, Clone, Default)]
pub struct Laws {
    pub resolved: BTreeMap<String, LawRecord>,
    /// Names of the laws that failed.
    pub failed: Vec<String>,
}

impl std::ops::Deref for Laws {
    type Target = BTreeMap<String, LawRecord>;
    fn deref(&self) -> &Self::Target {
        &self.resolved
    }
}

impl<'a> IntoIterator for &'a Laws {
    type Item = (&'a String, &'a LawRecord);
    type IntoIter = std::collections::btree_map::Iter<'a, String, LawRecord>;
    fn into_iter(self) -> Self::IntoIter {
        self.resolved.iter()
    }
}

impl Serialize for Laws {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.resolved.len() + self.failed.len()))?;
        for (name, law) in &self.resolved {
            map.serialize_entry(name, law)?;
        }
        for name in &self.failed {
            map.serialize_entry(name, &Option::<LawRecord>::None)?;
        }
        map.end()
    }
}

/// Which points of the striking foot carried load in the first step of a strike. The closed
/// form models a heel impact; a `ball` first contact is a toe strike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstContact {
    Heel,
    Ball,
    Both,
}

impl FirstContact {
    /// From whether the heel and the ball carried load (neither counts as `Ball`: no heel).
    pub fn of(heel_loaded: bool, ball_loaded: bool) -> FirstContact {
        match (heel_loaded, ball_loaded) {
            (true, true) => FirstContact::Both,
            (true, false) => FirstContact::Heel,
            (false, _) => FirstContact::Ball,
        }
    }

    /// The name written in `strikes.jsonl`: `heel`, `ball` or `both`.
    pub fn name(self) -> &'static str {
        match self {
            FirstContact::Heel => "heel",
            FirstContact::Ball => "ball",
            FirstContact::Both => "both",
        }
    }

    /// Whether the heel landed (alone or with the ball): the impact the closed form models.
    pub fn is_heel_strike(self) -> bool {
        self != FirstContact::Ball
    }
}

/// One line of `strikes.jsonl`.
#[derive(Debug, Clone, Serialize)]
pub struct StrikeRecord {
    /// Index of the strike in the run.
    pub index: usize,
    /// Time of the pre-impact state, s.
    pub time_s: f64,
    /// `right` or `left`.
    pub foot: Side,
    pub surface: Surface,
    /// Striking heel velocity relative to the surface before impact, m/s.
    #[serde(rename = "heel_velocity_relative_m_per_s")]
    pub heel_velocity_m_per_s: [f64; 2],
    /// Clinical angles at the pre-impact state, degrees.
    pub posture_deg: BTreeMap<String, f64>,
    /// Which support-foot points carried load just before (the closed form pins the ball).
    pub support_heel_loaded: bool,
    pub support_ball_loaded: bool,
    /// Height of the striking heel's contact sphere above the surface before the impact step, m:
    /// where in the step the engine's contact begins (the closed form's impact is instantaneous).
    pub heel_gap_m: f64,
    /// Closed form, by law: the pinned laws of the run and the walking laws `unilateral` and
    /// `unilateral_rigid` (`sim::support`), `null` where one failed.
    pub laws: Laws,
    /// Why a law is `null` in `laws`, by name.
    pub law_failures: BTreeMap<String, String>,
    /// Which points of the striking foot carried load in the first step.
    pub first_contact: FirstContact,
    /// Whether the engine's impulses below are the impulsive part measured in forks (strike −
    /// reference without the striking foot's contacts, `sim::window::clean_impulse`); false: no
    /// fork was taken before the impact step and they are the window's sums (the `_raw` values).
    #[serde(rename = "engine_impulse_clean")]
    pub engine_clean: bool,
    /// Engine heel contact impulse of the impact, [x, y], world frame, N·s.
    #[serde(rename = "engine_heel_impulse_n_s")]
    pub engine_heel_impulse: [f64; 2],
    /// Engine contact impulse of the impact on the support foot (heel + ball) [x, y], world
    /// frame, N·s. The closed form pins the support point; this shows what the engine's support
    /// carried.
    #[serde(rename = "engine_support_impulse_n_s")]
    pub engine_support_impulse: [f64; 2],
    /// The heel and support contact impulses summed over the impact window, non-impulsive
    /// forces included, [x, y], N·s.
    #[serde(rename = "engine_heel_impulse_raw_n_s")]
    pub engine_heel_impulse_raw: [f64; 2],
    #[serde(rename = "engine_support_impulse_raw_n_s")]
    pub engine_support_impulse_raw: [f64; 2],
    /// The heel's contact impulse over the impact step taken again with the joints passive (the
    /// held joint torques and dampers off for that step, as the closed form has them), [x, y],
    /// N·s; null without a fork. The walk's heel impulse exceeds it by what the actuation pressed
    /// through the heel in the step: nothing to speak of at a first impact, ~10 % at a later one,
    /// whose stance ankle is near its clamp (docs/walking.md, "Second contacts").
    #[serde(rename = "engine_heel_impulse_passive_n_s")]
    pub engine_heel_impulse_passive: Option<[f64; 2]>,
    /// |passive heel impulse − `engine` law| / |`engine` law|, a fraction (NaN without either).
    #[serde(rename = "heel_error_passive_fraction")]
    pub engine_law_error_passive: f64,
    /// Steps in the impact window.
    pub window_steps: usize,
    /// Length of the impact step (the first of the window), s.
    pub impact_step_s: f64,
    /// |engine − `engine` law| / |`engine` law| of the heel impulse vector, a fraction (NaN
    /// without the `engine` law in the run).
    #[serde(rename = "heel_error_fraction")]
    pub engine_law_error: f64,
    /// |raw heel impulse − `engine` law| / |`engine` law|, a fraction (NaN without the law).
    #[serde(rename = "heel_error_raw_fraction")]
    pub engine_law_error_raw: f64,
    /// The engine's internal impulse magnitude per site (`JOINTS` names), N·s: impulsive
    /// Newton–Euler on the segments' momentum differences, strike − reference.
    #[serde(rename = "engine_internal_magnitude_n_s")]
    pub engine_internal: BTreeMap<String, f64>,
    /// The same from the segments' momentum changes over the window, each segment's weight
    /// taken out, joint torques and the support's weight-bearing still in, N·s.
    #[serde(rename = "engine_internal_raw_magnitude_n_s")]
    pub engine_internal_raw: BTreeMap<String, f64>,
    /// |engine − `engine` law| / |`engine` law| of the internal impulse vector per site, a
    /// fraction.
    #[serde(rename = "internal_error_fraction")]
    pub engine_internal_error: BTreeMap<String, f64>,
    /// The same for the raw internal impulses, a fraction.
    #[serde(rename = "internal_error_raw_fraction")]
    pub engine_internal_error_raw: BTreeMap<String, f64>,
    /// The engine's internal impulse vectors, `JOINTS` order, N·s (for the `/impacts` log).
    #[serde(skip)]
    pub engine_internal_vectors: [Vector2<f64>; 7],
    /// Every law's external and internal impulse vectors (for the `/impacts` log).
    #[serde(skip)]
    pub closed_form: ImpactLaws,
    /// Impulse measure of the whole stack (eq 25).
    pub impulse_measure: f64,
    /// |engine − `unilateral`| / |`unilateral`| of the heel impulse vector, a fraction (NaN,
    /// `null`, where the law failed).
    #[serde(rename = "heel_error_unilateral_fraction")]
    pub unilateral_error: f64,
    /// The same of the internal impulse vector per site (empty where the law failed).
    #[serde(rename = "internal_error_unilateral_fraction")]
    pub unilateral_internal_error: BTreeMap<String, f64>,
    /// The walking laws' contact modes, limits and standing impulses, by law.
    pub unilateral_modes: BTreeMap<String, LawModes>,
    /// The walking laws' heel and internal impulse vectors (`JOINTS` order), N·s, by law (for
    /// the `/impacts` log and the summaries).
    #[serde(skip)]
    pub walking_vectors: BTreeMap<String, (Vector2<f64>, [Vector2<f64>; 7])>,
    /// Which contact of its strike this impact is: `first` (the heel strike), `second`, …
    pub impact: Impact,
    /// Index of the strike a later impact follows (null for a first impact).
    pub first_strike_index: Option<usize>,
    /// A later impact only: length of the walk's step that held the landing, s. Longer than dt
    /// (a coarse step), the landing was stepped again at the strike settings in a fork, straight
    /// after the walk's longer steps (`sim::second`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walk_step_s: Option<f64>,
}

/// Which contact of a strike an impact is, from 1 (the first impact, the heel strike): after a
/// first impact the foot may leave the surface and land again (`sim::second`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Impact(pub usize);

impl Impact {
    /// The first impact of a strike: the heel strike.
    pub const FIRST: Impact = Impact(1);

    /// The name written in `strikes.jsonl`: `first`, `second`, `third`, …, then `5th`, `6th`, ….
    pub fn name(self) -> String {
        match self.0 {
            1 => "first".into(),
            2 => "second".into(),
            3 => "third".into(),
            4 => "fourth".into(),
            n => format!("{n}th"),
        }
    }
}

impl Serialize for Impact {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.name())
    }
}

/// What the closed form needs of a strike.
pub struct Strike<'a> {
    /// Clinical angles, the striking leg as the front one, rad.
    pub posture: &'a Posture,
    /// Striking heel velocity relative to the surface, m/s.
    pub heel_velocity: Vector2<f64>,
    pub surface: Surface,
    /// Coefficient of restitution of the heel contact, in [0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient of the heel contact.
    pub friction: f64,
}

/// The closed-form side of a strike: every law at the engine's pre-impact state.
pub struct ClosedForm {
    /// The requested laws, by name.
    pub laws: BTreeMap<String, LawRecord>,
    /// Every law's external and internal impulse vectors.
    pub all: ImpactLaws,
    /// The `engine` law's internal impulse vectors, `JOINTS` order, N·s.
    pub engine_law_internal: [Vector2<f64>; 7],
    /// Impulse measure of the whole stack (eq 25).
    pub impulse_measure: f64,
}

impl ClosedForm {
    /// Every law (the record keeps `laws`, the `/impacts` log all of them) at `pre`.
    pub fn at(
        pre: &PreImpact,
        model: &Model,
        surface: Surface,
        restitution: f64,
        friction: f64,
        laws: &[Law],
    ) -> ClosedForm {
        let strike = Strike {
            posture: &pre.posture,
            heel_velocity: pre.heel_velocity,
            surface,
            restitution,
            friction,
        };
        ClosedForm::of(model, &strike, laws)
    }

    /// Every law for `model` at a strike given by its posture and heel velocity (a measured
    /// strike, or an engine's pre-impact state through [`ClosedForm::at`]).
    pub fn of(model: &Model, strike: &Strike, laws: &[Law]) -> ClosedForm {
        let (restitution, friction) = (strike.restitution, strike.friction);
        let system = ImpactSystem::new(model, strike.posture, strike.surface);
        let outcomes = Law::ALL
            .map(|law| evaluate_law(&system, law, strike.heel_velocity, restitution, friction));
        let outcome = |law: Law| {
            let k = Law::ALL.iter().position(|&l| l == law).expect("a law");
            outcomes[k].clone()
        };
        let record = |law: Law| {
            let out = outcome(law);
            let f = out.external.vector;
            let internal = JOINTS.iter().zip(&out.internal);
            LawRecord {
                external: [f.x, f.y],
                magnitude: f.norm(),
                regime: out.external.regime,
                internal: internal.map(|(j, v)| (j.to_string(), v.norm())).collect(),
            }
        };
        ClosedForm {
            laws: laws
                .iter()
                .map(|&law| (law.name().to_string(), record(law)))
                .collect(),
            all: ImpactLaws::from_outcomes(outcome),
            engine_law_internal: outcome(Law::Engine).internal,
            impulse_measure: stack_measure(&system.internal_map),
        }
    }
}

/// The engine's side of a strike, over its impact window.
pub struct EngineImpact {
    pub first_contact: FirstContact,
    /// Whether the impulses are the impulsive part (else the window's sums).
    pub clean: bool,
    /// Heel contact impulse [x, y], N·s.
    pub heel_impulse: Vector2<f64>,
    /// Contact impulse on the support foot (heel + ball), N·s.
    pub support_impulse: Vector2<f64>,
    /// Internal impulse vectors, `JOINTS` order, N·s.
    pub internal: [Vector2<f64>; 7],
    /// The same three summed over the window, non-impulsive forces included.
    pub heel_impulse_raw: Vector2<f64>,
    pub support_impulse_raw: Vector2<f64>,
    pub internal_raw: [Vector2<f64>; 7],
    /// The heel's contact impulse over the impact step with the joints passive, N·s (None
    /// without a fork).
    pub heel_impulse_passive: Option<Vector2<f64>>,
    /// Steps in the window.
    pub window_steps: usize,
    /// Length of the impact step (the first of the window), s.
    pub impact_step_s: f64,
}

impl StrikeRecord {
    /// Strike `index` of a run: its pre-impact state, both sides, and the engine's errors
    /// against the `engine` law (when the run has it).
    pub fn new(
        index: usize,
        pre: &PreImpact,
        surface: Surface,
        closed: ClosedForm,
        engine: EngineImpact,
        walking: Option<WalkingLaws>,
    ) -> StrikeRecord {
        let posture_deg = posture_degrees(pre.posture);
        let heel = engine.heel_impulse;
        let (law_error, internal_error) = engine_law_errors(&closed, heel, &engine.internal);
        let (law_error_raw, internal_error_raw) =
            engine_law_errors(&closed, engine.heel_impulse_raw, &engine.internal_raw);
        let law_error_passive = engine
            .heel_impulse_passive
            .map_or(f64::NAN, |h| engine_law_heel_error(&closed, h));
        let pair = |v: Vector2<f64>| [v.x, v.y];
        let mut laws = Laws {
            resolved: closed.laws,
            failed: Vec::new(),
        };
        let walking = WalkingParts::of(walking.as_ref(), &mut laws);
        let (unilateral_error, unilateral_internal_error) = walking.errors(heel, &engine.internal);
        StrikeRecord {
            index,
            time_s: pre.time_s,
            foot: pre.front,
            surface,
            heel_velocity_m_per_s: [pre.heel_velocity.x, pre.heel_velocity.y],
            posture_deg,
            support_heel_loaded: pre.support_heel_loaded,
            support_ball_loaded: pre.support_ball_loaded,
            heel_gap_m: pre.heel_gap_m,
            laws,
            law_failures: walking.failures,
            first_contact: engine.first_contact,
            engine_clean: engine.clean,
            engine_heel_impulse: pair(heel),
            engine_support_impulse: pair(engine.support_impulse),
            engine_heel_impulse_raw: pair(engine.heel_impulse_raw),
            engine_support_impulse_raw: pair(engine.support_impulse_raw),
            engine_heel_impulse_passive: engine.heel_impulse_passive.map(pair),
            engine_law_error_passive: law_error_passive,
            window_steps: engine.window_steps,
            impact_step_s: engine.impact_step_s,
            engine_law_error: law_error,
            engine_law_error_raw: law_error_raw,
            engine_internal: by_site(&|k| engine.internal[k].norm()),
            engine_internal_raw: by_site(&|k| engine.internal_raw[k].norm()),
            engine_internal_error: internal_error,
            engine_internal_error_raw: internal_error_raw,
            engine_internal_vectors: engine.internal,
            closed_form: closed.all,
            impulse_measure: closed.impulse_measure,
            impact: Impact::FIRST,
            first_strike_index: None,
            walk_step_s: None,
            unilateral_error,
            unilateral_internal_error,
            unilateral_modes: walking.modes,
            walking_vectors: walking.vectors,
        }
    }
}

/// `f` of every site, by its `JOINTS` name.
fn by_site(f: &dyn Fn(usize) -> f64) -> BTreeMap<String, f64> {
    (0..JOINTS.len())
        .map(|k| (JOINTS[k].to_string(), f(k)))
        .collect()
}

/// |engine − `engine` law| / |`engine` law| of the heel impulse `heel` (N·s), a fraction; NaN
/// without the law.
fn engine_law_heel_error(closed: &ClosedForm, heel: Vector2<f64>) -> f64 {
    closed.laws.get(Law::Engine.name()).map_or(f64::NAN, |law| {
        let c = Vector2::new(law.external[0], law.external[1]);
        (heel - c).norm() / c.norm()
    })
}

/// [`engine_law_heel_error`] of `heel` and, per site, the same of the internal impulses
/// `internal` (N·s, `JOINTS` order), fractions; NaN and none without the law.
fn engine_law_errors(
    closed: &ClosedForm,
    heel: Vector2<f64>,
    internal: &[Vector2<f64>; 7],
) -> (f64, BTreeMap<String, f64>) {
    if !closed.laws.contains_key(Law::Engine.name()) {
        return (f64::NAN, BTreeMap::new());
    }
    let site = |k: usize| {
        let c = closed.engine_law_internal[k];
        (internal[k] - c).norm() / c.norm()
    };
    (engine_law_heel_error(closed, heel), by_site(&site))
}

/// Clinical angles of `posture` by field name, degrees.
fn posture_degrees(mut posture: Posture) -> BTreeMap<String, f64> {
    PostureAngle::ALL
        .into_iter()
        .map(|a| (a.field().to_string(), posture.angle_mut(a).to_degrees()))
        .collect()
}

/// The walking laws' parts of a record.
struct WalkingParts {
    failures: BTreeMap<String, String>,
    modes: BTreeMap<String, LawModes>,
    vectors: BTreeMap<String, (Vector2<f64>, [Vector2<f64>; 7])>,
}

impl WalkingParts {
    /// The parts of `walking`, its resolved laws added to `laws` and its failures listed there.
    fn of(walking: Option<&WalkingLaws>, laws: &mut Laws) -> WalkingParts {
        let mut out = WalkingParts {
            failures: BTreeMap::new(),
            modes: BTreeMap::new(),
            vectors: BTreeMap::new(),
        };
        for (name, result) in walking.iter().flat_map(|w| &w.laws) {
            let name = name.to_string();
            match result {
                Ok(law) => {
                    laws.resolved.insert(name.clone(), law.record.clone());
                    out.modes.insert(name.clone(), law.modes.clone());
                    out.vectors.insert(name, (law.heel, law.internal));
                }
                Err(reason) => {
                    laws.failed.push(name.clone());
                    out.failures.insert(name, reason.clone());
                }
            }
        }
        out
    }

    /// The engine's heel impulse and internal impulses (`JOINTS` order) against `unilateral`:
    /// |engine − law| / |law| of the heel and of every site (NaN and none without the law).
    fn errors(
        &self,
        heel: Vector2<f64>,
        internal: &[Vector2<f64>; 7],
    ) -> (f64, BTreeMap<String, f64>) {
        match self.vectors.get(super::support::UNILATERAL) {
            Some((h, law)) => (
                (heel - h).norm() / h.norm(),
                JOINTS
                    .iter()
                    .enumerate()
                    .map(|(k, j)| (j.to_string(), (internal[k] - law[k]).norm() / law[k].norm()))
                    .collect(),
            ),
            None => (f64::NAN, BTreeMap::new()),
        }
    }
}

/// A strike outside the agreement tolerance, with the reason found for it.
#[derive(Debug, Clone, Serialize)]
pub struct Disagreement {
    pub index: usize,
    pub time_s: f64,
    pub foot: Side,
    /// |engine − `engine` law| / |`engine` law| of the heel impulse, a fraction.
    #[serde(rename = "heel_error_fraction")]
    pub error: f64,
    pub cause: &'static str,
}

impl StrikeRecord {
    /// Whether the impact began in an aligned impact step (shorter than the walk's strike step
    /// `dt_s`, s), not inside a regular step.
    pub fn began_in_aligned_step(&self, dt_s: f64) -> bool {
        self.impact_step_s < 0.5 * dt_s
    }

    /// Magnitude of the engine's heel contact impulse of the impact, N·s.
    pub fn engine_heel_impulse_magnitude_n_s(&self) -> f64 {
        let [x, y] = self.engine_heel_impulse;
        x.hypot(y)
    }

    /// Why the engine's heel impulse departs from the `engine` law by more than
    /// [`AGREEMENT_TOLERANCE`], from what the record shows of the engine's impact; None when it
    /// agrees. `friction` is the contacts' μ.
    pub fn disagreement(&self, friction: f64) -> Option<Disagreement> {
        // Not evaluated (no `engine` law in the run) or within the tolerance.
        let engine = self.laws.get(Law::Engine.name())?;
        if self.engine_law_error.is_nan() || self.engine_law_error <= AGREEMENT_TOLERANCE {
            return None;
        }
        let [support_t, support_n] = self.engine_support_impulse_raw;
        let touch_fraction =
            self.heel_gap_m / (-self.heel_velocity_m_per_s[1] * self.impact_step_s);
        // The `unilateral` law takes the support as the engine has it (stick, slide or lift)
        // and the contacts at the spheres' touching points: where the engine follows it, what
        // it did with the support says why the pinned `engine` law differs.
        let unilateral_support = (self.unilateral_error <= AGREEMENT_TOLERANCE)
            .then(|| self.unilateral_modes.get(super::support::UNILATERAL))
            .flatten()
            .map(|m| m.support);
        let cause = if self.first_contact == FirstContact::Ball {
            "toe strike: the ball landed first and the heel carried no impulse in the impact step"
        } else if let Some(support) = unilateral_support {
            match support {
                SupportOutcome::Held => {
                    "the contact points: the engine is within 2 % of the `unilateral` law, which \
                     holds the support and takes the spheres' touching points (the `engine` law \
                     takes the model points)"
                }
                SupportOutcome::Slides => {
                    "the support foot slid during the impact: the engine is within 2 % of the \
                     `unilateral` law, which lets it (the closed form pins it)"
                }
                SupportOutcome::PartlyLifts | SupportOutcome::Lifts => {
                    "the support foot lifted during the impact: the engine is within 2 % of the \
                     `unilateral` law, which lets it (the closed form pins it)"
                }
            }
        } else if support_n <= 0.0 {
            "the support foot left the surface during the impact (the closed form pins it)"
        } else if support_t.abs() >= 0.99 * friction * support_n {
            "the support foot slid during the impact, |F_t| = μ·F_n (the closed form pins it)"
        } else if touch_fraction > LATE_CONTACT_FRACTION {
            "the heel touched in the last part of its step, where the engine cuts friction short"
        } else if engine.regime == Regime::Slide {
            "the heel slides: rapier's friction sweep converges by μ·|K_nt|/K_nn per relax sweep"
        } else {
            "not identified"
        };
        Some(Disagreement {
            index: self.index,
            time_s: self.time_s,
            foot: self.foot,
            error: self.engine_law_error,
            cause,
        })
    }
}
