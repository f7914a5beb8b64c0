//! `/joints`: angle, angular rate and applied torque of every joint, by anatomical name, so that
//! message paths such as `/joints.knee_r.angle_deg` work in Foxglove's Plot panel. Every key
//! names its unit (serde renames of the fields).

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One joint. Clinical convention (hip flexion +, knee flexion +, ankle dorsiflexion +).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    /// Clinical angle, degrees (`angle_deg`).
    #[serde(rename = "angle_deg")]
    pub angle: f64,
    /// Angular rate, degrees per second, + in the direction of + angle (`rate_deg_per_s`).
    #[serde(rename = "rate_deg_per_s")]
    pub velocity: f64,
    /// Torque applied by the controller, N·m, + in the direction of + angle (`torque_n_m`).
    #[serde(rename = "torque_n_m")]
    pub torque: f64,
}

/// Every joint at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointsMessage {
    pub hip_r: JointState,
    pub knee_r: JointState,
    pub ankle_r: JointState,
    pub hip_l: JointState,
    pub knee_l: JointState,
    pub ankle_l: JointState,
    /// Trunk pitch from vertical, forward lean +, degrees (the trunk has no joint to the world;
    /// `trunk_lean_deg`).
    #[serde(rename = "trunk_lean_deg")]
    pub trunk_lean: f64,
}

impl LogMessage for JointsMessage {
    const TOPIC: Topic = Topic::Joints;

    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        super::json::joints(out, self);
        Ok(())
    }
}
