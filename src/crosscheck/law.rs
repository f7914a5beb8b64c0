//! The `unilateral` law built for the cross-check's impact, from the engine's pre-impact state.
//!
//! The striking heel is a new unilateral Coulomb contact with the scenario's μ and e; the support
//! ball a loaded (not new) unilateral contact with the support's μ, or a pin when the engine pins
//! it; any other foot point on the surface a loaded unilateral contact; every joint at a stop of
//! its range a unilateral limit. The state is the engine's: its posture, its trunk COM and its
//! generalized velocity mapped onto the floating body's coordinates (both count a joint as
//! child angle − parent angle, the trunk as the free root with its COM velocity).

use super::experiment::{TOUCH_TOLERANCE_M, Xy};
use super::initial::pre_impact_velocity;
use crate::engine::{EngineSettings, FootPoint, SegmentId, SupportHold, World};
use crate::error::{Error, Result};
use crate::impulse::unilateral::body::{BELT_X, TRUNK_ANGLE, TRUNK_X, TRUNK_Y};
use crate::impulse::unilateral::{
    Contact, ContactMode, Coordinates, FloatingJoint, FloatingState, Limit, LimitMode, Options,
    Stop, Unilateral, unilateral,
};
use crate::impulse::{JOINTS, Role};
use crate::posture::Side;
use crate::scenario::Scenario;
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;

/// A joint this close to an end of its range (rad) is at that stop.
pub const AT_STOP_RAD: f64 = 1e-3;

/// The engine segment of a chain role for a striking leg `front`.
fn segment(role: Role, front: Side) -> SegmentId {
    super::roles::chain(front)[role as usize]
}

/// The engine's pre-impact state of `world` (velocity `qd`, engine coordinates) as the floating
/// body's state, for the posture of `scenario`.
pub fn floating_state(
    world: &World,
    scenario: &Scenario,
    qd: &nalgebra::DVector<f64>,
) -> FloatingState {
    let layout = world.layout();
    let mut velocity = Coordinates::zeros();
    velocity[TRUNK_X] = qd[0];
    velocity[TRUNK_Y] = qd[1];
    velocity[TRUNK_ANGLE] = qd[2];
    for joint in FloatingJoint::ALL {
        let dof = layout
            .joint_of(segment(joint.child(), scenario.front))
            .expect("every leg segment has a joint");
        velocity[joint.coordinate()] = qd[dof];
    }
    if let Some(belt) = layout.belt {
        velocity[BELT_X] = qd[belt];
    }
    FloatingState {
        posture: scenario.posture,
        trunk_com: world.com_world(SegmentId::Trunk),
        velocity,
    }
}

/// The contacts of the impact: the striking heel (new), the support ball (pinned under
/// [`SupportHold::Pin`], else loaded), and every other foot point on the surface (loaded).
pub fn contacts(world: &World, scenario: &Scenario, hold: SupportHold) -> Vec<Contact> {
    let model = &scenario.model;
    let (mu, e) = (scenario.friction, scenario.restitution);
    let front = scenario.front;
    let mut out = vec![Contact::unilateral(
        Role::FrontFoot,
        model.heel_local(),
        mu,
        e,
        true,
    )];
    out.push(match hold {
        SupportHold::Pin => Contact::pinned(Role::SupportFoot, model.ball_local()),
        SupportHold::Surface => {
            Contact::unilateral(Role::SupportFoot, model.ball_local(), mu, e, false)
        }
        SupportHold::Friction(ball_mu) => {
            Contact::unilateral(Role::SupportFoot, model.ball_local(), ball_mu, e, false)
        }
    });
    let others = [
        (Role::SupportFoot, front.other(), FootPoint::Heel),
        (Role::FrontFoot, front, FootPoint::Ball),
    ];
    for (role, side, point) in others {
        if world.contact_sphere_lowest_point(side, point).y.abs() <= TOUCH_TOLERANCE_M {
            let local = match point {
                FootPoint::Heel => model.heel_local(),
                FootPoint::Ball => model.ball_local(),
            };
            out.push(Contact::unilateral(role, local, mu, e, false));
        }
    }
    out
}

/// Every joint within [`AT_STOP_RAD`] of (or past) an end of its range, as a limit at that stop.
pub fn limits(scenario: &Scenario) -> Vec<Limit> {
    let angles = FloatingJoint::angles(&scenario.posture);
    FloatingJoint::ALL
        .iter()
        .zip(angles)
        .filter_map(|(&joint, q)| {
            let [lo, hi] = joint.range(&scenario.model);
            if q - lo < AT_STOP_RAD {
                Some(Limit {
                    joint,
                    stop: Stop::Lower,
                })
            } else if hi - q < AT_STOP_RAD {
                Some(Limit {
                    joint,
                    stop: Stop::Upper,
                })
            } else {
                None
            }
        })
        .collect()
}

/// The `unilateral` law for the impact of `scenario` with the support held by `hold`, from the
/// engine's pre-impact state (built at `settings`, gravity off).
pub fn unilateral_law(
    scenario: &Scenario,
    settings: &EngineSettings,
    hold: SupportHold,
) -> Result<Unilateral> {
    let settings = EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        support: hold,
        ..*settings
    };
    let world = World::from_scenario(scenario, &settings)?;
    let qd = pre_impact_velocity(
        &world,
        scenario.relative_heel_velocity(),
        scenario.belt_velocity,
    )?;
    let state = floating_state(&world, scenario, &qd);
    let options = Options {
        belt_speed_m_per_s: scenario.belt_velocity.x,
        ..Options::on(scenario.surface)
    };
    unilateral(
        &scenario.model,
        &state,
        &contacts(&world, scenario, hold),
        &limits(scenario),
        &options,
    )
    .map_err(|error| match error {
        Error::Impact { what, reason } => Error::Impact {
            what: format!("{} (unilateral law of the cross-check)", what),
            reason,
        },
        other => other,
    })
}

/// The `unilateral` law's values at one impact, laid out for the report.
#[derive(Debug, Clone, Serialize)]
pub struct LawReport {
    /// How the support ball is held: `unilateral` or `pinned`.
    pub support: String,
    /// The striking heel's impulse on the body (x tangential, y normal), N·s.
    #[serde(rename = "heel_impulse_n_s")]
    pub heel_impulse: Xy,
    /// The heel's velocity relative to the surface after the impact, m/s.
    #[serde(rename = "heel_velocity_after_relative_m_per_s")]
    pub heel_velocity_after_relative: Xy,
    /// The support ball's velocity relative to the surface after the impact, m/s.
    #[serde(rename = "support_ball_velocity_after_relative_m_per_s")]
    pub support_ball_velocity_after_relative: Xy,
    /// Internal impulse at every site (`support_contact` … `front_ankle`), on the outer segment
    /// of the support-rooted chain, N·s.
    #[serde(rename = "internal_n_s")]
    pub internal: BTreeMap<String, Xy>,
    /// Each contact's inelastic mode (`heel`, `support_ball`, …).
    pub modes: BTreeMap<String, String>,
    /// Each limit's joint, stop and inelastic mode.
    pub limits: Vec<String>,
    /// Whether the settle stage ran.
    pub settled: bool,
    /// Largest complementarity residual, N·s.
    #[serde(rename = "residual_n_s")]
    pub residual: f64,
}

impl LawReport {
    /// The report of `law` (contacts as [`contacts`] orders them: heel, support ball, others).
    pub fn of(law: &Unilateral, pinned: bool) -> LawReport {
        let c = law.contacts();
        let xy = |v: Vector2<f64>| [v.x, v.y];
        let mut internal: BTreeMap<String, Xy> = JOINTS
            .iter()
            .zip(law.internal)
            .map(|(joint, f)| (joint.to_string(), xy(f)))
            .collect();
        internal.insert("support_contact".into(), xy(law.support_contact));
        let names = ["heel", "support_ball", "other_1", "other_2"];
        let modes = c
            .iter()
            .zip(names)
            .map(|(contact, name)| (name.to_string(), mode_name(contact.mode).to_string()))
            .collect();
        let limits = law
            .limits()
            .iter()
            .map(|l| {
                format!(
                    "{} {:?} stop: {}",
                    l.limit.joint.name(),
                    l.limit.stop,
                    if l.mode == LimitMode::Active {
                        "active"
                    } else {
                        "free"
                    }
                )
            })
            .collect();
        LawReport {
            support: if pinned { "pinned" } else { "unilateral" }.into(),
            heel_impulse: xy(c[0].impulse),
            heel_velocity_after_relative: xy(c[0].velocity_after),
            support_ball_velocity_after_relative: xy(c[1].velocity_after),
            internal,
            modes,
            limits,
            settled: law.settle_mode.is_some(),
            residual: law.residual,
        }
    }
}

/// A contact mode's name in the report.
pub fn mode_name(mode: ContactMode) -> &'static str {
    match mode {
        ContactMode::Separate => "separate",
        ContactMode::Stick => "stick",
        ContactMode::SlideForward => "slide forward",
        ContactMode::SlideBackward => "slide backward",
        ContactMode::Frictionless => "frictionless",
        ContactMode::Pinned => "pinned",
    }
}
