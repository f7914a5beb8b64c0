//! Joint limits enabled only near their stops (`EngineSettings::limits_near_only`, the `--fast`
//! preset): a joint driven into its stop, or thrown at it, is stopped as with every limit on,
//! and a walk goes no farther past any joint range than with every limit on.

use heelstrike::engine::{EngineSettings, SegmentId, World};
use heelstrike::posture::Side;
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{StepSettings, WalkArgs, walk_options};
use heelstrike::sim::walk;
use nalgebra::DVector;
use std::path::Path;

const KNEE: SegmentId = SegmentId::Shank(Side::Right);
const HIP: SegmentId = SegmentId::Thigh(Side::Right);

mod floating_common;

/// The default strike posture at rest without gravity or contacts, at `--fast`'s coarse steps
/// (1.5 ms of 2 substeps of 1 relax sweep): only the joints act.
fn floating_world(limits_near_only: bool) -> World {
    floating_common::floating_world(EngineSettings {
        dt_s: 1.5e-3,
        substeps: 2,
        relax_iterations: 1,
        limits_near_only,
        ..Default::default()
    })
}

/// Runs `steps` steps and returns the largest excursion of the right knee past its limit (rad)
/// and the final generalized velocity.
fn run(w: &mut World, steps: usize) -> (f64, DVector<f64>) {
    let mut past: f64 = 0.0;
    for _ in 0..steps {
        w.step();
        past = past.max(w.limit_excursions()[KNEE.index()]);
    }
    (past, w.generalized_velocity())
}

/// The right knee (3.97° flexed, 9° from its 5° hyperextension stop) pushed towards extension by
/// 30 N·m for 0.3 s: it reaches the stop and stays there, with the limit enabled while it is on
/// the stop; far from its stops the hip's limit is off. The motion is the same as with every
/// limit on, bit for bit (a limit row away from its stop carries zero impulse).
#[test]
fn a_knee_driven_into_its_stop_is_stopped() {
    let mut results = Vec::new();
    for near in [false, true] {
        let mut w = floating_world(near);
        w.set_joint_torque(KNEE, 30.0);
        w.step();
        let enabled = w.limits_enabled();
        assert!(enabled[KNEE.index()] || near, "every limit on");
        assert_eq!(enabled[HIP.index()], !near, "the hip is 49° from its stop");
        assert!(!enabled[SegmentId::Trunk.index()]);
        let (past, qd) = run(&mut w, 200);
        assert!(
            past > 0.0 && past < 0.01,
            "near only {near}: knee {past:e} rad past its stop"
        );
        assert!(
            w.limits_enabled()[KNEE.index()],
            "near only {near}: the knee is on its stop"
        );
        results.push((past, qd));
    }
    assert_eq!(results[0].0, results[1].0);
    assert_eq!(results[0].1, results[1].1);
}

/// The right knee thrown at its stop at 20 rad/s (13 mm of foot travel a step): the limit is
/// off at first (0.16 rad away, more than 0.05 rad + 20 rad/s × 1.5 ms), comes on before the
/// stop and stops the knee as every limit on does.
#[test]
fn a_knee_thrown_at_its_stop_is_stopped() {
    let mut results = Vec::new();
    for near in [false, true] {
        let mut w = floating_world(near);
        let dof = w.layout().joint_of(KNEE).expect("the knee is a joint");
        let mut qd = w.generalized_velocity();
        qd[dof] = 20.0;
        w.set_generalized_velocity(&qd).expect("velocity");
        w.step();
        assert_eq!(w.limits_enabled()[KNEE.index()], !near);
        let (past, qd) = run(&mut w, 40);
        assert!(
            past > 0.0 && past < 0.05,
            "near only {near}: knee {past:e} rad past its stop"
        );
        assert!(
            qd[dof] < 1.0,
            "near only {near}: knee still at {} rad/s",
            qd[dof]
        );
        results.push((past, qd));
    }
    assert_eq!(results[0].0, results[1].0);
    assert_eq!(results[0].1, results[1].1);
}

fn ground_walk(duration_s: f64, step: StepSettings) -> WalkArgs<'static> {
    let mut a = WalkArgs::new(
        Path::new("gaits/walk.toml"),
        Path::new("models/so2008.toml"),
        Surface::Ground,
        duration_s,
    );
    a.step = step;
    a
}

/// `--fast` and `--fastest` reach the engine with limits near their stops only; the default
/// keeps every limit on.
#[test]
fn the_fast_presets_reach_the_engine_with_limits_near_their_stops_only() {
    for (step, near) in [
        (StepSettings::FAST, true),
        (StepSettings::FASTEST, true),
        (StepSettings::DEFAULT, false),
    ] {
        let options = walk_options(&ground_walk(1.0, step)).expect("options");
        assert_eq!(options.engine().limits_near_only, near);
    }
}

/// 10 s of `--fast` on the ground at 1.2 m/s with every limit on and with limits near their
/// stops only: no joint goes farther past its range with limits near only (only the knee goes
/// past at all, by under 1 mrad at the ends of steps), and the strikes are the same.
#[test]
fn a_fast_walk_with_limits_near_only_keeps_every_joint_in_range() {
    let outcomes: Vec<_> = [false, true]
        .into_iter()
        .map(|near| {
            let step = StepSettings {
                limits_near_only: near,
                ..StepSettings::FAST
            };
            walk(
                &walk_options(&ground_walk(10.0, step)).expect("options"),
                None,
            )
            .expect("runs")
        })
        .collect();
    let (always, near) = (&outcomes[0], &outcomes[1]);
    assert_eq!(near.summary.status, always.summary.status);
    let (a, n) = (always.limit_excursion_rad, near.limit_excursion_rad);
    for (joint, a, n) in [
        ("hip", a.hip, n.hip),
        ("knee", a.knee, n.knee),
        ("ankle", a.ankle, n.ankle),
    ] {
        assert!(
            n <= a,
            "{joint}: {n:e} rad past its range, {a:e} with every limit on"
        );
        assert!(n < 0.01, "{joint}: {n:e} rad past its range");
    }
    assert_eq!(near.strikes.len(), always.strikes.len());
    for (s, t) in near.strikes.iter().zip(&always.strikes) {
        assert_eq!(s.time_s, t.time_s);
        assert_eq!(s.engine_heel_impulse, t.engine_heel_impulse);
    }
}
