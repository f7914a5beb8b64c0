//! A gait's gains and clamps scaled to the body (`[body]`, `gait::scaling`), checked by
//! similarity: two Winter bodies of one height differ only in mass (every segment's mass and
//! inertia in proportion), and with every torque, gain and clamp in the same proportion their
//! equations of motion are the same equations. So their walks must be the same walk: strike
//! times, heel velocities and postures agree, and every impulse is in the ratio of the masses.
//! Without the scaling the lighter body walks a different walk.
//!
//! "The same" is not to rounding: over the strikes of 2 s the 55 and 110 kg walks of the default
//! gait (started at 1.05 m/s and ramped, its `[start]`) part by 1.2e-6 s in strike time,
//! 1.7e-6 m/s in heel velocity, 4.1e-5° in posture and 2.7e-5 of the heel impulse (the default
//! of 71ea60f: 1.2e-6 s, 2.6e-6 m/s, 4.9e-5°, 3.4e-5; on its earlier coarse steps, 4 substeps of 4 sweeps:
//! 1.1e-5 s, 5.9e-5 m/s, 9.0e-4°, 9.5e-5; the earlier default gait on rapier's 60 Hz contacts:
//! 3.2e-6 s, 2.1e-6 m/s, 1.9e-4°, 3.7e-5), while a 1e-13 change of one gain moved the strike
//! times by ≤ 2.4e-14 s. With the gains as written the same two bodies do not even strike alike
//! (3 strikes against 6 in the 2 s; with the earlier steps they parted by 0.27 s, 7.3 m/s, 37°).
//! Something in the engine has an absolute scale; rapier's multibody step checks its implicit
//! update against an energy margin of 1e-2 × the kinetic energy + 1e-8 J, whose 1e-8 J does not
//! scale with the body (it weighs most where the kinetic energy is small, as at the start from
//! rest; the walks part by 8e-6 s already at their first strike), and how far a
//! walk carries such a difference depends on the gait and the contacts: the same gait on rapier's
//! 60 Hz contacts parts by 2.5e-6 s. The bounds are the measured parting with a margin of about
//! 2, and the unscaled pair must strike differently or be at least 1000 times further apart.

use heelstrike::gait::{BodyScale, Gait, ReferenceBody};
use heelstrike::model::{Model, winter_model};
use heelstrike::scenario::Surface;
use heelstrike::sim::WalkOutcome;
use heelstrike::sim::setup::{WalkArgs, walk_options_on};
use heelstrike::sim::walk::walk;
use std::path::Path;

/// A 2 s walk at 1.2 m/s on the ground of `model` with `gait` (its own scaling applied).
fn walk_of(gait: &Gait, model: Model) -> WalkOutcome {
    let args = WalkArgs::default_walk(Surface::Ground, 2.0, 1.2);
    let mut options = walk_options_on(&args, model, "a Winter body").expect("options");
    options.gait = gait.clone();
    walk(&options, None).expect("walks")
}

/// The default gait with the paper's body as its reference.
fn referenced_gait() -> Gait {
    let mut gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
    let so2008 = Model::load(Path::new("models/so2008.toml")).expect("model");
    gait.body = Some(ReferenceBody::of(&so2008));
    gait
}

/// The largest difference between two walks over their common strikes: strike time (s),
/// heel velocity (m/s), posture (degrees) and heel impulse ÷ `impulse_ratio` (a fraction of
/// the impulse's magnitude); `None`
/// when the strike counts differ.
fn parting(a: &WalkOutcome, b: &WalkOutcome, impulse_ratio: f64) -> Option<[f64; 4]> {
    if a.strikes.len() != b.strikes.len() {
        return None;
    }
    let mut out = [0.0f64; 4];
    for (x, y) in a.strikes.iter().zip(&b.strikes) {
        out[0] = out[0].max((x.time_s - y.time_s).abs());
        for k in 0..2 {
            out[1] = out[1].max((x.heel_velocity_m_per_s[k] - y.heel_velocity_m_per_s[k]).abs());
            let scaled = y.engine_heel_impulse[k] / impulse_ratio;
            let size = x.engine_heel_impulse[0].hypot(x.engine_heel_impulse[1]);
            out[3] = out[3].max((x.engine_heel_impulse[k] - scaled).abs() / size);
        }
        for (name, p) in &x.posture_deg {
            out[2] = out[2].max((p - y.posture_deg[name]).abs());
        }
    }
    Some(out)
}

#[test]
fn bodies_that_differ_only_in_mass_walk_the_same_walk() {
    let gait = referenced_gait();
    let walk_at = |g: &Gait, mass: f64| walk_of(g, winter_model(1.81, mass).expect("body"));
    let (light, heavy) = (walk_at(&gait, 55.0), walk_at(&gait, 110.0));
    let scale = heavy.summary.settings.body_scale.expect("scaled");
    let light_scale = light.summary.settings.body_scale.expect("scaled");
    assert!((scale.stiffness / light_scale.stiffness - 2.0).abs() < 1e-12);
    assert!((scale.torso / light_scale.torso - 2.0).abs() < 1e-12);
    assert_eq!(scale.placement, light_scale.placement);
    assert!(light.strikes.len() >= 3, "{} strikes", light.strikes.len());
    let scaled = parting(&light, &heavy, 2.0).expect("the same strikes");
    println!("scaled pair parts by {scaled:?}");
    // Measured: 1.2e-6 s, 1.7e-6 m/s, 4.1e-5°, 2.7e-5 (see the module doc).
    let bounds = [3e-6, 5e-6, 1e-4, 7e-5];
    for (i, (x, bound)) in scaled.iter().zip(bounds).enumerate() {
        assert!(*x < bound, "quantity {i}: the walks part by {x}");
    }
    // The same bodies with the gains as written: the light body, driven twice as hard for its
    // mass, walks another walk, parting by far more than the scaled pair.
    let mut unscaled = gait.clone();
    unscaled.body = None;
    let (a, b) = (walk_at(&unscaled, 55.0), walk_at(&unscaled, 110.0));
    assert!(a.summary.settings.body_scale.is_none());
    let p = parting(&a, &b, 2.0);
    println!(
        "unscaled pair parts by {p:?} ({} and {} strikes)",
        a.strikes.len(),
        b.strikes.len()
    );
    if let Some(p) = p {
        assert!(
            p[0] > 1000.0 * scaled[0] && p[1] > 1000.0 * scaled[1],
            "unscaled {p:?} vs scaled {scaled:?}"
        );
    }
}

/// The scale a run reports is the one between the gait's reference and the body.
#[test]
fn a_run_reports_the_scale_it_walked_with() {
    let gait = referenced_gait();
    let body = winter_model(1.6, 50.0).expect("body");
    let want = BodyScale::between(&gait.body.unwrap(), &ReferenceBody::of(&body));
    let w = walk_of(&gait, body);
    assert_eq!(w.summary.settings.body_scale, Some(want));
    assert!(want.stiffness < 0.6 && want.placement > 1.0, "{want:?}");
}
