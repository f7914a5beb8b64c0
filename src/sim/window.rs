//! A strike's impact window: the engine's contact impulses summed from the impact step on, the
//! impulsive part of the strike measured cleanly in a pair of forks ([`clean_impulse`]), and at
//! the window's close the strike's one, complete record.

use super::state::segment_momenta;
use super::strike::{ClosedForm, EngineImpact, FirstContact, Impact, PreImpact, StrikeRecord};
use super::support::WalkingLaws;
use super::walk::WalkOptions;
use crate::crosscheck::roles::internal_impulses;
use crate::engine::{FootPoint, SegmentId, World};
use crate::posture::Side;
use nalgebra::Vector2;

/// How a step of the walk was taken, so that a fork of the world before it can take it again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepKind {
    /// [`World::step`] at the world's stepping.
    Regular,
    /// [`World::step_short`] of this length, s.
    Short(f64),
    /// [`World::step_impact`] of this length, s.
    Impact(f64),
}

impl StepKind {
    /// Takes the step in `world`.
    pub fn take(self, world: &mut World) {
        match self {
            StepKind::Regular => world.step(),
            StepKind::Short(dt_s) => world.step_short(dt_s),
            StepKind::Impact(dt_s) => world.step_impact(dt_s),
        }
    }
}

/// The world before a strike's impact step, as a walk kept it ([`crate::sim::walk::walk_forks`]).
pub struct StrikeFork {
    /// Index of the strike in the run (its `strikes.jsonl` record).
    pub index: usize,
    /// The world before the impact step, that step's actuation set.
    pub before: World,
    /// How the impact step was taken.
    pub first: StepKind,
    /// The striking leg.
    pub front: Side,
}

impl StrikeFork {
    /// The impulsive part after each step of a window of `steps` steps ([`clean_impulse_steps`]).
    pub fn clean_steps(&self, steps: usize) -> Vec<CleanImpulse> {
        clean_impulse_steps(&self.before, self.first, self.front, steps)
    }
}

/// The impulsive part of a strike (external and internal impulses on the body, world frame,
/// N·s): what the impact adds to the engine's momentum changes and contact impulses, the
/// non-impulsive forces (gravity, joint torques, the support's weight-bearing) taken out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CleanImpulse {
    /// Contact impulse on the striking heel.
    pub heel: Vector2<f64>,
    /// Contact impulse on the whole striking foot (heel and ball).
    pub front_foot: Vector2<f64>,
    /// Contact impulse on the support foot, read from its contacts.
    pub support: Vector2<f64>,
    /// Internal impulse at every site (`JOINTS` order) on the outer segment, by impulsive
    /// Newton–Euler on the segments' momentum differences; its `support_contact` is the support
    /// impulse by the momentum balance (a second route to `support`).
    pub internal: [Vector2<f64>; 7],
    /// Length of the window the pair was stepped over, s.
    pub window_s: f64,
    /// The inertial belt's drive impulse on the belt over the window, strike − reference, N·s
    /// along x (0 elsewhere): the drive's response to the impact's change of belt speed.
    pub belt_drive: f64,
    /// The reference's contact impulse on the support foot's heel and ball over the window
    /// ([`FootPoint::ALL`] order): the support's standing load with no impact, N·s.
    pub support_reference_points: [Vector2<f64>; 2],
}

/// The striking heel's contact impulse over the impact step `first` taken from `before` with the
/// joints passive: every held joint torque and damper off for that step, as the closed form has
/// the joints at an impact, N·s. As walked, the step's torques act through the stopped heel too
/// (τ·Δt over the heel's lever: 0.23 N·s at the ankle's 170 N·m over 0.1 ms); this is the impact
/// alone, a second route to the engine's side of the cross-check.
pub fn passive_heel_impulse(before: &World, first: StepKind, front: Side) -> Vector2<f64> {
    let mut world = before.fork();
    for segment in SegmentId::ALL {
        world.set_joint_torque(segment, 0.0);
        world.set_joint_damping(segment, 0.0);
    }
    first.take(&mut world);
    world.contact_impulse(front, FootPoint::Heel).on_body
}

/// The sums of one world of the pair over the window.
struct PairSide {
    world: World,
    heel: Vector2<f64>,
    front_foot: Vector2<f64>,
    /// On the support foot's heel and ball ([`FootPoint::ALL`] order).
    support_points: [Vector2<f64>; 2],
    drive: f64,
}

impl PairSide {
    /// On the whole support foot.
    fn support(&self) -> Vector2<f64> {
        self.support_points[0] + self.support_points[1]
    }

    fn step(&mut self, kind: StepKind, front: Side) {
        kind.take(&mut self.world);
        self.heel += self.world.contact_impulse(front, FootPoint::Heel).on_body;
        self.front_foot += foot_impulse(&self.world, front);
        for (k, p) in FootPoint::ALL.into_iter().enumerate() {
            self.support_points[k] += self.world.contact_impulse(front.other(), p).on_body;
        }
        self.drive += self.world.last_drive_impulse();
    }
}

/// The impulsive part of a strike after each step of a window of `steps` steps (at least one),
/// the first `first` (the walk's impact step), the rest regular steps. `before` is the world
/// before the impact step with that step's actuation set; it is forked into the strike as it
/// happened and a reference with the striking foot's contacts off, both stepped with the same
/// joint torques, held over the window. Gravity, the torques and the support's weight-bearing
/// act alike in both and cancel in the difference (strike − reference) of every segment's
/// momentum and of the support's contact impulse, exactly, whatever the window; what remains is
/// the impact's own (docs/engine.md, "The impulsive part of a walking strike").
pub fn clean_impulse_steps(
    before: &World,
    first: StepKind,
    front: Side,
    steps: usize,
) -> Vec<CleanImpulse> {
    let side = |world: World| PairSide {
        world,
        heel: Vector2::zeros(),
        front_foot: Vector2::zeros(),
        support_points: [Vector2::zeros(); 2],
        drive: 0.0,
    };
    let mut strike = side(before.fork());
    let mut reference = side(before.fork());
    for point in FootPoint::ALL {
        reference.world.set_contact_enabled(front, point, false);
    }
    let start_s = before.time_s();
    let mut out = Vec::with_capacity(steps.max(1));
    for k in 0..steps.max(1) {
        let kind = if k == 0 { first } else { StepKind::Regular };
        strike.step(kind, front);
        reference.step(kind, front);
        let (a, b) = (
            segment_momenta(&strike.world),
            segment_momenta(&reference.world),
        );
        let change: [Vector2<f64>; 7] = std::array::from_fn(|i| a[i] - b[i]);
        let front_foot = strike.front_foot - reference.front_foot;
        out.push(CleanImpulse {
            heel: strike.heel - reference.heel,
            front_foot,
            support: strike.support() - reference.support(),
            internal: internal_impulses(&change, front, front_foot),
            window_s: strike.world.time_s() - start_s,
            belt_drive: strike.drive - reference.drive,
            support_reference_points: reference.support_points,
        });
    }
    out
}

/// The impulsive part of a strike over a window of `steps` steps ([`clean_impulse_steps`]).
pub fn clean_impulse(before: &World, first: StepKind, front: Side, steps: usize) -> CleanImpulse {
    *clean_impulse_steps(before, first, front, steps)
        .last()
        .expect("at least one step")
}

/// Contact impulse of the last step on a foot's heel and ball together, on the body, N·s.
fn foot_impulse(world: &World, side: Side) -> Vector2<f64> {
    FootPoint::ALL
        .iter()
        .map(|&p| world.contact_impulse(side, p).on_body)
        .sum()
}

/// The engine's side of a strike, summed over its impact window, with what the record needs
/// of the state before it.
pub(super) struct ImpactWindow {
    /// Index of the strike in the run.
    pub index: usize,
    /// The pre-impact state (the striking leg is `pre.front`).
    pub pre: PreImpact,
    /// Which points of the striking foot carried load in the impact step.
    pub first_contact: FirstContact,
    /// Length of the impact step, s.
    pub impact_step_s: f64,
    /// Contact impulses on the striking heel, the whole striking foot and the support foot, N·s.
    heel: Vector2<f64>,
    front_foot: Vector2<f64>,
    support: Vector2<f64>,
    /// Steps summed so far.
    pub steps: usize,
    /// The impulsive part over the window, measured in forks taken before the impact step
    /// (None when no fork was taken there: the record then falls back to the sums).
    clean: Option<CleanImpulse>,
    /// The heel's impulse over the impact step with the joints passive (None without a fork).
    passive_heel: Option<Vector2<f64>>,
    /// Which contact of its strike the impact is, and the index of the strike a later one
    /// follows (`later`).
    pub impact: Impact,
    pub first_strike_index: Option<usize>,
}

impl ImpactWindow {
    /// Opens the window of strike `index` after its impact step (the last step of `world`,
    /// taken from `pre`) and adds that step; measures the impulsive part over the impact step
    /// and `steps` more from `before`, the world before the impact step and how that step was
    /// taken.
    pub fn open(
        index: usize,
        pre: &PreImpact,
        world: &World,
        before: Option<&(World, StepKind)>,
        steps: usize,
    ) -> ImpactWindow {
        let front = pre.front;
        // The support's share of the impact arrives in the step after the impact step (rapier's
        // restitution pass does not re-solve the support), so the pair runs that step too.
        let clean = before.map(|(w, kind)| clean_impulse(w, *kind, front, 1 + steps));
        let passive_heel = before.map(|(w, kind)| passive_heel_impulse(w, *kind, front));
        let loaded = |p| world.contact_impulse(front, p).normal > 0.0;
        let mut window = ImpactWindow {
            index,
            pre: *pre,
            first_contact: FirstContact::of(loaded(FootPoint::Heel), loaded(FootPoint::Ball)),
            impact_step_s: world.last_step_s(),
            heel: Vector2::zeros(),
            front_foot: Vector2::zeros(),
            support: Vector2::zeros(),
            steps: 0,
            clean,
            passive_heel,
            impact: Impact::FIRST,
            first_strike_index: None,
        };
        window.add_step(world);
        window
    }

    /// The window as that of a later contact `impact` of strike `first` (whose index it keeps:
    /// the record's `index` is the strike's).
    pub fn later(mut self, impact: Impact, first: usize) -> ImpactWindow {
        self.impact = impact;
        self.first_strike_index = Some(first);
        self
    }

    /// Adds the contact impulses of the step just taken.
    pub fn add_step(&mut self, world: &World) {
        let front = self.pre.front;
        self.heel += world.contact_impulse(front, FootPoint::Heel).on_body;
        self.front_foot += foot_impulse(world, front);
        self.support += foot_impulse(world, front.other());
        self.steps += 1;
    }

    /// The strike's record: the closed form at the pre-impact state; the engine's impulsive part
    /// ([`clean_impulse`]) and, as `raw`, the window's sums: the heel and support contact
    /// impulses and the internal impulse at every site by impulsive Newton–Euler on the
    /// segments' momentum changes (each segment's weight over the window taken out; joint
    /// torques carry no linear impulse, the support's weight-bearing stays in).
    pub fn close(&self, world: &World, o: &WalkOptions) -> StrikeRecord {
        let pre = &self.pre;
        let elapsed = world.time_s() - pre.time_s;
        let gravity = world.settings().gravity_m_per_s2;
        let now = segment_momenta(world);
        let change: [Vector2<f64>; 7] = std::array::from_fn(|i| {
            let mass = world.model().inertial(SegmentId::ALL[i].kind()).mass;
            now[i] - pre.segment_momentum[i] - mass * gravity * elapsed
        });
        let closed = ClosedForm::at(pre, &o.model, o.surface, o.restitution, o.friction, &o.laws);
        let raw = internal_impulses(&change, pre.front, self.front_foot);
        let clean = self.clean.as_ref();
        let engine = EngineImpact {
            first_contact: self.first_contact,
            clean: clean.is_some(),
            heel_impulse: clean.map_or(self.heel, |c| c.heel),
            support_impulse: clean.map_or(self.support, |c| c.support),
            internal: clean.map_or(raw, |c| c.internal),
            heel_impulse_raw: self.heel,
            support_impulse_raw: self.support,
            internal_raw: raw,
            heel_impulse_passive: self.passive_heel,
            window_steps: self.steps,
            impact_step_s: self.impact_step_s,
        };
        let window_s = clean.map_or(elapsed, |c| c.window_s);
        let walking = pre.support.as_ref().map(|s| {
            let mut s = *s;
            s.window_support_impulse = clean.map(|c| c.support_reference_points);
            let s = &s;
            let mu_e = (o.friction, o.restitution);
            let drive = clean.map_or(0.0, |c| c.belt_drive);
            WalkingLaws::at(
                &o.model,
                s,
                o.surface,
                mu_e,
                (self.impact_step_s, window_s),
                drive,
            )
        });
        let mut record = StrikeRecord::new(self.index, pre, o.surface, closed, engine, walking);
        record.impact = self.impact;
        record.first_strike_index = self.first_strike_index;
        record
    }
}
