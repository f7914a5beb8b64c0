//! Postures and settings the engine cannot set up are errors with a message, not panics.

use heelstrike::crosscheck::{CrossCheckOptions, crosscheck, measure};
use heelstrike::engine::{EngineSettings, SurfaceSpec, World};
use heelstrike::error::Error;
use heelstrike::scenario::{Scenario, Surface};
use std::path::Path;

fn ground() -> Scenario {
    Scenario::load(Path::new("gaits/paper_ground.toml")).expect("scenario loads")
}

fn engine_message<T>(result: Result<T, Error>) -> String {
    match result {
        Err(Error::Engine(message)) => message,
        Err(other) => panic!("expected an engine error, got {other}"),
        Ok(_) => panic!("expected an engine error, got a world"),
    }
}

#[test]
fn a_foot_through_the_surface_is_an_error() {
    let sc = ground();
    let mut posture = sc.posture;
    // Plantarflexing the front foot about its ankle puts its ball under the surface.
    posture.front_ankle = (-30f64).to_radians();
    let message = engine_message(World::new(
        &sc.model,
        &posture,
        sc.front,
        &SurfaceSpec::of(&sc),
        &EngineSettings::default(),
    ));
    assert!(message.contains("below the surface"), "{message}");
    assert!(message.contains("front_ball"), "{message}");
}

#[test]
fn a_joint_outside_its_range_is_an_error() {
    let sc = ground();
    let mut posture = sc.posture;
    posture.front_hip = 125f64.to_radians();
    let message = engine_message(World::new(
        &sc.model,
        &posture,
        sc.front,
        &SurfaceSpec::of(&sc),
        &EngineSettings::default(),
    ));
    assert!(message.contains("front_hip_deg"), "{message}");
}

#[test]
fn impossible_settings_and_surfaces_are_errors() {
    let sc = ground();
    let zero_dt = EngineSettings {
        dt_s: 0.0,
        ..Default::default()
    };
    let message = engine_message(World::from_scenario(&sc, &zero_dt));
    assert!(message.contains("time step 0 s"), "{message}");
    let no_sweeps = EngineSettings {
        substeps: 0,
        ..Default::default()
    };
    let message = engine_message(World::from_scenario(&sc, &no_sweeps));
    assert!(message.contains("solver substep"), "{message}");
    let mut massless_belt = sc.clone();
    massless_belt.surface = Surface::BeltInertial { mass_kg: 0.0 };
    let message = engine_message(World::from_scenario(
        &massless_belt,
        &EngineSettings::default(),
    ));
    assert!(message.contains("belt mass 0 kg"), "{message}");
    let mut moving_ground = SurfaceSpec::of(&sc);
    moving_ground.belt_speed_m_per_s = 1.0;
    let message = engine_message(World::new(
        &sc.model,
        &sc.posture,
        sc.front,
        &moving_ground,
        &EngineSettings::default(),
    ));
    assert!(message.contains("the ground cannot move"), "{message}");
}

#[test]
fn a_heel_off_the_surface_cannot_be_cross_checked() {
    let mut sc = ground();
    // Lift the body's heel: a less dorsiflexed support ankle tilts the body back about the ball.
    sc.posture.support_ankle -= 2f64.to_radians();
    let message = engine_message(measure(&sc, &EngineSettings::default(), 2));
    assert!(message.contains("must touch"), "{message}");
}

#[test]
fn an_empty_or_absurd_time_step_list_is_an_argument_error() {
    let sc = ground();
    for dts in [vec![], vec![-1e-3], vec![f64::NAN], vec![1.0]] {
        let options = CrossCheckOptions {
            dts_s: dts.clone(),
            ..Default::default()
        };
        match crosscheck(&sc, &options) {
            Err(Error::Argument { argument, .. }) => assert_eq!(argument, "dt"),
            other => panic!("{dts:?}: expected an argument error, got {:?}", other.err()),
        }
    }
}
