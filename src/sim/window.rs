//! A strike's impact window: the engine's contact impulses summed from the impact step on, and
//! at its close the strike's one, complete record.

use super::state::segment_momenta;
use super::strike::{ClosedForm, EngineImpact, FirstContact, PreImpact, StrikeRecord};
use super::walk::WalkOptions;
use crate::crosscheck::roles::internal_impulses;
use crate::engine::{FootPoint, SegmentId, World};
use crate::posture::Side;
use nalgebra::Vector2;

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
}

impl ImpactWindow {
    /// Opens the window of strike `index` after its impact step (the last step of `world`,
    /// taken from `pre`) and adds that step.
    pub fn open(index: usize, pre: &PreImpact, world: &World) -> ImpactWindow {
        let front = pre.front;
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
        };
        window.add_step(world);
        window
    }

    /// Adds the contact impulses of the step just taken.
    pub fn add_step(&mut self, world: &World) {
        let front = self.pre.front;
        self.heel += world.contact_impulse(front, FootPoint::Heel).on_body;
        self.front_foot += foot_impulse(world, front);
        self.support += foot_impulse(world, front.other());
        self.steps += 1;
    }

    /// The strike's record: the closed form at the pre-impact state; the engine's heel and
    /// support impulses and its internal impulse at every site by impulsive Newton–Euler on the
    /// segments' momentum changes (each segment's weight over the window taken out; joint
    /// torques carry no linear impulse).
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
        let engine = EngineImpact {
            first_contact: self.first_contact,
            heel_impulse: self.heel,
            support_impulse: self.support,
            internal: internal_impulses(&change, pre.front, self.front_foot),
            window_steps: self.steps,
            impact_step_s: self.impact_step_s,
        };
        StrikeRecord::new(self.index, pre, o.surface, closed, engine)
    }
}
