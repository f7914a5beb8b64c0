//! The settled joint torques of a walk (`sim::torque`): the 10 ms-mean peak is at most the raw
//! peak, which is at most the clamp (torques are explicit, clamped at the gait's limits, with
//! explicit damping); raising the clamps ten-fold leaves no time on them; and the clamps a walk
//! reports are the gait's scaled to the body.

use heelstrike::gait::{Gait, ReferenceBody};
use heelstrike::model::Model;
use heelstrike::scenario::Surface;
use heelstrike::sim::WalkOutcome;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::torque::JointValues;
use heelstrike::sim::walk::walk;
use std::path::Path;

fn joints(v: &JointValues) -> [f64; 3] {
    [v.hip, v.knee, v.ankle]
}

fn default_walk(edit: impl Fn(&mut Gait)) -> WalkOutcome {
    let mut options = walk_options(&WalkArgs::default_walk(Surface::Ground, 8.0, 1.2)).unwrap();
    edit(&mut options.gait);
    walk(&options, None).unwrap()
}

#[test]
fn settled_peaks_lie_under_the_clamps_and_clamps_out_of_reach_are_never_met() {
    let w = default_walk(|_| {});
    let t = w.summary.settled_torque.expect("settled strikes");
    assert_eq!(Some(t.from_s), w.summary.settled.settled_from_s);
    let whole = &w.summary.peak_joint_torque_n_m;
    let whole = [whole.hip, whole.knee, whole.ankle];
    for (j, whole) in whole.into_iter().enumerate() {
        let (mean, raw, clamp) = (
            joints(&t.peak_10ms_n_m)[j],
            joints(&t.peak_n_m)[j],
            joints(&t.clamp_n_m)[j],
        );
        assert!(
            mean > 0.0 && mean <= raw + 1e-9,
            "joint {j}: {mean} vs {raw}"
        );
        assert!(
            raw <= clamp * (1.0 + 1e-12),
            "joint {j}: {raw} above {clamp}"
        );
        assert!(
            raw <= whole + 1e-9,
            "the settled peak is within the whole run's"
        );
        let f = joints(&t.at_clamp_fraction)[j];
        assert!((0.0..=1.0).contains(&f), "{f}");
    }
    let free = default_walk(|g| {
        g.torque_limits.hip_n_m *= 10.0;
        g.torque_limits.knee_n_m *= 10.0;
        g.torque_limits.ankle_n_m *= 10.0;
    });
    let t = free.summary.settled_torque.expect("settled strikes");
    assert_eq!(joints(&t.at_clamp_fraction), [0.0; 3]);
}

#[test]
fn the_clamps_reported_are_the_gaits_scaled_to_the_body() {
    // The paper's body against a reference 5 % lighter: every clamp 5 % higher.
    let mut gait = Gait::load(Path::new("gaits/walk.toml")).unwrap();
    let so2008 = Model::load(Path::new("models/so2008.toml")).unwrap();
    let mut reference = ReferenceBody::of(&so2008);
    reference.mass_kg /= 1.05;
    gait.body = Some(reference);
    let scaled = gait.for_body(&so2008);
    let l = &scaled.torque_limits;
    assert!((l.knee_n_m / gait.torque_limits.knee_n_m - 1.05).abs() < 1e-12);
    let mut options = walk_options(&WalkArgs::default_walk(Surface::Ground, 6.0, 1.2)).unwrap();
    options.gait = gait;
    let w = walk(&options, None).unwrap();
    let t = w.summary.settled_torque.expect("settled strikes");
    assert_eq!(joints(&t.clamp_n_m), [l.hip_n_m, l.knee_n_m, l.ankle_n_m]);
    assert_eq!(w.summary.settings.body_mass_kg, so2008.total_mass());
}
