//! Implicit joint damping (`World::set_joint_damping`, rapier's multibody DOF damping): the torque
//! the world reports for a damped joint is the torque the joint applied. Two routes from the same
//! state must agree: a step with the damper, and a step with the damper's reported torque applied
//! as an explicit torque instead. A damper far beyond explicit stability stays stable.

use heelstrike::engine::{EngineSettings, SegmentId, World};
use heelstrike::posture::Side;
use nalgebra::DVector;

const DAMPED: [SegmentId; 4] = [
    SegmentId::Shank(Side::Right),
    SegmentId::Foot(Side::Right),
    SegmentId::Shank(Side::Left),
    SegmentId::Foot(Side::Left),
];

mod floating_common;

/// The default strike posture without gravity or contacts (only the joints act), every
/// coordinate moving.
fn floating_world(dt_s: f64, substeps: usize) -> World {
    let mut w = floating_common::floating_world(EngineSettings {
        dt_s,
        substeps,
        ..Default::default()
    });
    // Every coordinate moving: trunk drifting and turning, each joint at its own rate.
    let n = w.layout().dof();
    let qd = DVector::from_fn(n, |i, _| 0.7 * (1.3 * i as f64 + 0.4).sin());
    w.set_generalized_velocity(&qd).expect("velocity");
    w
}

/// The generalized-velocity difference after one step between the damped world and the world
/// driven by the damper's reported torque as an explicit torque.
fn two_routes_difference(dt_s: f64, substeps: usize) -> f64 {
    let mut damped = floating_world(dt_s, substeps);
    let mut explicit = floating_world(dt_s, substeps);
    for (k, &s) in DAMPED.iter().enumerate() {
        damped.set_joint_damping(s, 20.0 + 5.0 * k as f64);
    }
    damped.step();
    for &s in &DAMPED {
        let tau = damped.joint_torque(s);
        assert!(tau.abs() > 1.0, "{}: damper torque {tau} N·m", s.name());
        explicit.set_joint_torque(s, tau);
    }
    explicit.step();
    for &s in &DAMPED {
        assert_eq!(explicit.joint_torque(s), damped.joint_torque(s));
    }
    (damped.generalized_velocity() - explicit.generalized_velocity()).amax()
}

/// With one substep the damper's torque is constant over the step, so the routes agree to
/// rounding.
#[test]
fn reported_damping_torque_is_the_applied_torque() {
    for dt in [5e-4, 2e-3] {
        let diff = two_routes_difference(dt, 1);
        assert!(diff < 1e-12, "dt {dt}: velocities differ by {diff:e} rad/s");
    }
}

/// With substeps the damper's torque varies within the step and the reported torque is its mean
/// (the impulse −d·Δq is exact); holding the mean constant differs at second order in the step.
#[test]
fn reported_damping_torque_is_the_step_mean_with_substeps() {
    let long = two_routes_difference(2e-3, 2);
    let short = two_routes_difference(1e-3, 2);
    assert!(long > 0.0 && long < 1e-3, "2 ms: {long:e}");
    assert!(
        short < 0.35 * long,
        "halving the step: {long:e} → {short:e} (second order: ÷ 4)"
    );
}

/// d = 1000 N·m·s/rad on a free foot (2·I/d ≈ 0.03 ms for an explicit damper) at 2 ms steps: the
/// joint rates collapse and kinetic energy is taken out, not put in.
#[test]
fn stiff_damper_is_stable_at_long_steps() {
    let mut w = floating_world(2e-3, 1);
    for &s in &DAMPED {
        w.set_joint_damping(s, 1000.0);
    }
    let layout = w.layout().clone();
    let rates = |w: &World| -> f64 {
        let qd = w.generalized_velocity();
        DAMPED
            .iter()
            .map(|&s| qd[layout.joint_of(s).expect("joint")].abs())
            .fold(0.0, f64::max)
    };
    let energy = |w: &World| {
        let qd = w.generalized_velocity();
        0.5 * (qd.transpose() * w.mass_matrix() * &qd)[(0, 0)]
    };
    let (r0, e0) = (rates(&w), energy(&w));
    let mut e_max: f64 = 0.0;
    for _ in 0..50 {
        w.step();
        e_max = e_max.max(energy(&w));
    }
    let r = rates(&w);
    assert!(r < 0.01 * r0, "damped joint rates {r0} → {r} rad/s");
    assert!(e_max < e0, "kinetic energy {e0} J rose to {e_max} J");
}
