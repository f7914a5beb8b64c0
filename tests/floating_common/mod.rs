//! The body floating at the default strike posture: no gravity, no foot contacts, so only the
//! joints act (shared by the joint-damping and joint-limit tests).

use heelstrike::engine::{EngineSettings, FootPoint, SupportHold, World};
use heelstrike::posture::Side;
use heelstrike::scenario::Scenario;
use nalgebra::Vector2;
use std::path::Path;

/// `gaits/paper_ground.toml`'s posture with `settings`' step values, gravity off and every foot
/// contact disabled.
pub fn floating_world(settings: EngineSettings) -> World {
    let sc = Scenario::load(Path::new("gaits/paper_ground.toml")).expect("scenario");
    let settings = EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        support: SupportHold::Surface,
        ..settings
    };
    let mut w = World::from_scenario(&sc, &settings).expect("world");
    for side in [Side::Right, Side::Left] {
        for p in FootPoint::ALL {
            w.set_contact_enabled(side, p, false);
        }
    }
    w
}
