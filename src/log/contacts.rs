//! `/contacts`: the force at every foot contact point (heel and ball of each foot).

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One contact point of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Whether the point touches the surface this step.
    pub active: bool,
    /// Force of the surface on the foot, world x (along the surface), N.
    pub force_x: f64,
    /// Force of the surface on the foot, world y (normal), N.
    pub force_y: f64,
    /// Point position, world, m.
    pub x: f64,
    pub y: f64,
}

/// Every foot contact point at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactsMessage {
    pub heel_r: ContactPoint,
    pub ball_r: ContactPoint,
    pub heel_l: ContactPoint,
    pub ball_l: ContactPoint,
}

impl LogMessage for ContactsMessage {
    const TOPIC: Topic = Topic::Contacts;

    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        super::json::contacts(out, self);
        Ok(())
    }
}
