//! `/contacts`: the mean force over each sample period at every foot contact point (heel and
//! ball of each foot). The points' positions are not repeated here: they are fixed in the foot
//! frames of `/tf` and drawn on `/scene`.

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One contact point of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactPoint {
    /// Whether the point touched the surface in any step of the period.
    pub active: bool,
    /// Mean force of the surface on the foot, world x (along the surface), N (`force_x_n`).
    #[serde(rename = "force_x_n")]
    pub force_x: f64,
    /// Mean force of the surface on the foot, world y (normal), N (`force_y_n`).
    #[serde(rename = "force_y_n")]
    pub force_y: f64,
}

/// Every foot contact point over one sample period.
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
