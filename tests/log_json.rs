//! The 1 kHz log messages' own JSON writer gives the bytes serde_json gives, for any values
//! (including non-finite ones, which both write as `null`).

use heelstrike::log::{
    ContactPoint, ContactsMessage, ForcePlateMessage, JointState, JointsMessage, LogMessage,
};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn same_bytes<M: LogMessage>(m: &M) {
    let mut fast = Vec::new();
    m.write_json(&mut fast).unwrap();
    assert_eq!(
        String::from_utf8(fast).unwrap(),
        serde_json::to_string(m).unwrap()
    );
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        -1e4..1e4f64,
        Just(0.0),
        Just(-0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
    ]
}

fn joint() -> impl Strategy<Value = JointState> {
    (value(), value(), value()).prop_map(|(angle, velocity, torque)| JointState {
        angle,
        velocity,
        torque,
    })
}

fn point() -> impl Strategy<Value = ContactPoint> {
    (any::<bool>(), value(), value()).prop_map(|(active, force_x, force_y)| ContactPoint {
        active,
        force_x,
        force_y,
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        rng_seed: RngSeed::Fixed(17),
        ..ProptestConfig::default()
    })]

    #[test]
    fn joints_match_serde(j in proptest::array::uniform6(joint()), lean in value()) {
        same_bytes(&JointsMessage {
            hip_r: j[0], knee_r: j[1], ankle_r: j[2], hip_l: j[3], knee_l: j[4], ankle_l: j[5],
            trunk_lean: lean,
        });
    }

    #[test]
    fn contacts_match_serde(c in proptest::array::uniform4(point())) {
        same_bytes(&ContactsMessage { heel_r: c[0], ball_r: c[1], heel_l: c[2], ball_l: c[3] });
    }

    #[test]
    fn force_plate_matches_serde(v in proptest::array::uniform4(value()), loaded in any::<bool>()) {
        same_bytes(&ForcePlateMessage {
            force_x: v[0], force_y: v[1], loaded, cop_x: v[2], sample_period: v[3],
        });
    }
}
