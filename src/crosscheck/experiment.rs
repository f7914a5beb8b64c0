//! One impact in the engine, measured: the scenario's posture and pre-impact velocity, gravity
//! off, the heel touching the surface at the start.
//!
//! Rapier resolves the impact in the first step (inelastic solve, then the end-of-step
//! restitution pass) and the support hold takes up the restitution pass's effect on the support
//! ball in the second: the impact window is those `n` steps. Over the window the body also moves
//! under non-impulsive forces (the Coriolis and centripetal forces of its velocity field, and
//! the support hold's and surface's reaction to them), which the closed form leaves out and which
//! grow with the window's length. Every measured quantity Q (cumulative contact impulses, segment
//! momenta, point velocities) is therefore read after `n` and after `n + 1` steps and extrapolated
//! back to the impact instant with its own post-impact rate of change:
//! Q(0⁺) = Q(n) − n·[Q(n + 1) − Q(n)]. The jump Q(0⁺) − Q(0) is the impact's effect, the quantity
//! the closed form describes. The uncorrected window values are kept in `raw`.

use super::initial::pre_impact_velocity;
use super::roles::{internal_impulses, internal_impulses_from_support};
use crate::engine::{EngineSettings, FootPoint, SegmentId, SupportHold, World};
use crate::error::{Error, Result};
use crate::impulse::JOINTS;
use crate::posture::Side;
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;

/// How far (m) the heel and the support ball may start from the surface.
pub const TOUCH_TOLERANCE_M: f64 = 1e-9;

/// A 2-vector in JSON, world frame.
pub type Xy = [f64; 2];

fn xy(v: Vector2<f64>) -> Xy {
    [v.x, v.y]
}

/// What the engine did over the impact window, world frame, impulses on the body.
#[derive(Debug, Clone, Serialize)]
pub struct EngineMeasurement {
    /// Heel contact impulse of the impact, N·s.
    #[serde(rename = "heel_impulse_n_s")]
    pub heel_impulse: Xy,
    /// Impulse on the support ball, N·s.
    #[serde(rename = "support_impulse_n_s")]
    pub support_impulse: Xy,
    /// How `support_impulse` was obtained: `contact` (integrated contact impulse) or
    /// `momentum balance` (pinned support: total body momentum change − heel impulse).
    pub support_impulse_source: String,
    /// With a contact support (both external impulses read from the contacts): total body
    /// momentum change − heel impulse − support impulse, the engine's linear-momentum error, N·s.
    #[serde(rename = "momentum_residual_n_s")]
    pub momentum_residual: Option<Xy>,
    /// Heel velocity at the start of the impact step, m/s.
    #[serde(rename = "heel_velocity_before_m_per_s")]
    pub heel_velocity_before: Xy,
    /// Heel velocity just after the impact, m/s.
    #[serde(rename = "heel_velocity_after_m_per_s")]
    pub heel_velocity_after: Xy,
    /// The same relative to the surface under it, m/s.
    #[serde(rename = "heel_velocity_after_relative_m_per_s")]
    pub heel_velocity_after_relative: Xy,
    /// Support ball velocity relative to its surface just after the impact, m/s (a positive
    /// normal part: the ball lifted).
    #[serde(rename = "support_ball_velocity_after_relative_m_per_s")]
    pub support_ball_velocity_after_relative: Xy,
    /// Internal impulse at each joint (the inner segment on the outer one) by impulsive
    /// Newton–Euler from the segments' momentum changes, N·s.
    #[serde(rename = "internal_n_s")]
    pub internal: BTreeMap<String, Xy>,
    /// The same from the support contact's impulse outwards (the second route; with the pin the
    /// support impulse is the momentum balance and both routes are one), N·s.
    #[serde(rename = "internal_from_support_n_s")]
    pub internal_from_support: BTreeMap<String, Xy>,
    /// Momentum change of every segment (anatomical name), N·s.
    #[serde(rename = "segment_momentum_change_n_s")]
    pub segment_momentum_change: BTreeMap<String, Xy>,
    /// Belt drive impulse over the window (inertial belt), N·s. The drive is explicit: it acts
    /// from the step after the impact on, never in the impact step.
    #[serde(rename = "drive_impulse_n_s")]
    pub drive_impulse: f64,
    /// Heel contact impulse in each step (the window and the step after it), N·s.
    #[serde(rename = "heel_impulse_per_step_n_s")]
    pub heel_impulse_per_step: Vec<Xy>,
    /// Window length: steps, and s.
    pub window_steps: usize,
    pub window_s: f64,
    /// The same quantities over the window without the extrapolation to the impact instant.
    pub raw: RawWindow,
}

/// The quantities read after each step (world frame): cumulative contact and drive impulses,
/// segment momenta and point velocities.
#[derive(Debug, Clone)]
struct Sample {
    /// Cumulative heel contact impulse, N·s.
    heel: Vector2<f64>,
    /// Cumulative support-ball contact impulse, N·s.
    support_contact: Vector2<f64>,
    /// Cumulative drive impulse, N·s.
    drive: f64,
    /// Linear momentum of every segment, [`SegmentId::ALL`] order, N·s.
    momentum: [Vector2<f64>; 7],
    /// Heel, support ball and surface velocities, m/s.
    heel_velocity: Vector2<f64>,
    ball_velocity: Vector2<f64>,
    surface_velocity: Vector2<f64>,
}

impl Sample {
    fn read(world: &World, heel: Vector2<f64>, support_contact: Vector2<f64>, drive: f64) -> Self {
        let front = world.front();
        let model = world.model();
        let qd = world.generalized_velocity();
        let point = |side, local| {
            let v = world.point_jacobian(SegmentId::Foot(side), local) * &qd;
            Vector2::new(v[0], v[1])
        };
        Sample {
            heel,
            support_contact,
            drive,
            momentum: SegmentId::ALL.map(|s| {
                let v = world.com_jacobian(s) * &qd;
                Vector2::new(v[0], v[1]) * model.inertial(s.kind()).mass
            }),
            heel_velocity: point(front, model.heel_local()),
            ball_velocity: point(front.other(), model.ball_local()),
            surface_velocity: world.surface_velocity(),
        }
    }

    /// a + s·(b − a), field by field.
    fn lerp(a: &Sample, b: &Sample, s: f64) -> Sample {
        let l = |x: Vector2<f64>, y: Vector2<f64>| x + (y - x) * s;
        Sample {
            heel: l(a.heel, b.heel),
            support_contact: l(a.support_contact, b.support_contact),
            drive: a.drive + (b.drive - a.drive) * s,
            momentum: std::array::from_fn(|i| l(a.momentum[i], b.momentum[i])),
            heel_velocity: l(a.heel_velocity, b.heel_velocity),
            ball_velocity: l(a.ball_velocity, b.ball_velocity),
            surface_velocity: l(a.surface_velocity, b.surface_velocity),
        }
    }

    fn total_momentum(&self) -> Vector2<f64> {
        self.momentum.iter().sum()
    }
}

/// The window values, uncorrected (after `n` steps, minus the start).
#[derive(Debug, Clone, Serialize)]
pub struct RawWindow {
    #[serde(rename = "heel_impulse_n_s")]
    pub heel_impulse: Xy,
    #[serde(rename = "support_impulse_n_s")]
    pub support_impulse: Xy,
    #[serde(rename = "heel_velocity_after_m_per_s")]
    pub heel_velocity_after: Xy,
}

/// Runs the impact of `scenario` with `settings` (gravity is forced off) over `window_steps`
/// steps, plus one to read the post-impact rates, and measures it.
pub fn measure(
    scenario: &Scenario,
    settings: &EngineSettings,
    window_steps: usize,
) -> Result<EngineMeasurement> {
    if window_steps == 0 {
        return Err(Error::Argument {
            argument: "window".into(),
            value: "0".into(),
            reason: "the impact window needs at least one step".into(),
        });
    }
    let settings = EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        ..*settings
    };
    let mut world = World::from_scenario(scenario, &settings)?;
    let qd = pre_impact_velocity(
        &world,
        scenario.relative_heel_velocity(),
        scenario.belt_velocity,
    )?;
    world.set_generalized_velocity(&qd)?;
    check_touching(&world, scenario.front)?;
    let (heel_per_step, samples) = run_window(&mut world, window_steps)?;
    Ok(EngineMeasurement::of(
        scenario,
        &settings,
        &samples,
        heel_per_step,
        window_steps,
    ))
}

/// The front heel and the support ball must start on the surface (within
/// [`TOUCH_TOLERANCE_M`]).
fn check_touching(world: &World, front: Side) -> Result<()> {
    for (side, point) in [(front, FootPoint::Heel), (front.other(), FootPoint::Ball)] {
        let y = world.contact_sphere_lowest_point(side, point).y;
        if y.abs() > TOUCH_TOLERANCE_M {
            return Err(Error::Engine(format!(
                "the {} must touch the surface at the start: it is {y:e} m from it",
                if point == FootPoint::Heel {
                    "front heel"
                } else {
                    "support ball"
                }
            )));
        }
    }
    Ok(())
}

/// Steps through the window and one step more: the heel impulse of each step (N·s) and a sample
/// before the first step and after each. Errors if the heel carried no impulse in the first.
fn run_window(world: &mut World, window_steps: usize) -> Result<(Vec<Vector2<f64>>, Vec<Sample>)> {
    let front = world.front();
    let support = front.other();
    let mut heel_per_step = Vec::new();
    let mut samples = vec![Sample::read(world, Vector2::zeros(), Vector2::zeros(), 0.0)];
    for _ in 0..=window_steps {
        world.step();
        let h = world.contact_impulse(front, FootPoint::Heel).on_body;
        heel_per_step.push(h);
        let last = samples.last().expect("a sample");
        let (heel, ball, drive) = (
            last.heel + h,
            last.support_contact + world.contact_impulse(support, FootPoint::Ball).on_body,
            last.drive + world.last_drive_impulse(),
        );
        samples.push(Sample::read(world, heel, ball, drive));
    }
    let first = heel_per_step[0];
    if first.y <= 0.0 {
        return Err(Error::Engine(format!(
            "no impact: the heel carried no normal impulse in the first step ({first:?} N·s); \
             it should touch the surface at the start"
        )));
    }
    Ok((heel_per_step, samples))
}

impl EngineMeasurement {
    /// The impact's effect from the window's `samples` (before, after each step), each quantity
    /// extrapolated back to the impact instant.
    fn of(
        scenario: &Scenario,
        settings: &EngineSettings,
        samples: &[Sample],
        heel_per_step: Vec<Vector2<f64>>,
        window_steps: usize,
    ) -> EngineMeasurement {
        let before = &samples[0];
        let end = &samples[window_steps];
        let next = &samples[window_steps + 1];
        // Q(0⁺) = Q(n) − n·(Q(n+1) − Q(n)).
        let after = Sample::lerp(end, next, -(window_steps as f64));
        let heel_impulse = after.heel - before.heel;
        let delta: [Vector2<f64>; 7] =
            std::array::from_fn(|i| after.momentum[i] - before.momentum[i]);
        let total = after.total_momentum() - before.total_momentum();
        let contact_support = after.support_contact - before.support_contact;
        let (support_impulse, raw_support, source, momentum_residual) = match settings.support {
            SupportHold::Pin => (
                total - heel_impulse,
                end.total_momentum() - before.total_momentum() - end.heel,
                "momentum balance",
                None,
            ),
            SupportHold::Surface | SupportHold::Friction(_) => (
                contact_support,
                end.support_contact,
                "contact",
                Some(xy(total - heel_impulse - contact_support)),
            ),
        };
        let internal = JOINTS
            .iter()
            .zip(internal_impulses(&delta, scenario.front, heel_impulse))
            .map(|(joint, f)| (joint.to_string(), xy(f)))
            .collect();
        let internal_from_support = JOINTS
            .iter()
            .zip(internal_impulses_from_support(
                &delta,
                scenario.front,
                support_impulse,
            ))
            .map(|(joint, f)| (joint.to_string(), xy(f)))
            .collect();
        let momentum_change = SegmentId::ALL
            .iter()
            .map(|s| (s.name(), xy(delta[s.index()])))
            .collect();
        // The drive is known exactly and is not part of the impact: the extrapolation above
        // assumed the drive's post-impact rate from the impact instant on, so its extrapolated
        // impulse is returned to the belt.
        let mut surface_after = after.surface_velocity;
        if let Surface::BeltInertial { mass_kg } = scenario.surface {
            surface_after.x += after.drive / mass_kg;
        }
        EngineMeasurement {
            heel_impulse: xy(heel_impulse),
            support_impulse: xy(support_impulse),
            support_impulse_source: source.into(),
            momentum_residual,
            heel_velocity_before: xy(before.heel_velocity),
            heel_velocity_after: xy(after.heel_velocity),
            heel_velocity_after_relative: xy(after.heel_velocity - surface_after),
            support_ball_velocity_after_relative: xy(after.ball_velocity - surface_after),
            internal,
            internal_from_support,
            segment_momentum_change: momentum_change,
            drive_impulse: end.drive,
            heel_impulse_per_step: heel_per_step.iter().map(|v| xy(*v)).collect(),
            window_steps,
            window_s: window_steps as f64 * settings.dt_s,
            raw: RawWindow {
                heel_impulse: xy(end.heel),
                support_impulse: xy(raw_support),
                heel_velocity_after: xy(end.heel_velocity),
            },
        }
    }
}
