//! `/joints`: angle, velocity and applied torque of every joint, by anatomical name, so that
//! message paths such as `/joints.knee_r.angle` work in Foxglove's Plot panel.

use super::topic::{LogMessage, Topic};
use serde::{Deserialize, Serialize};

/// One joint. Clinical convention (hip flexion +, knee flexion +, ankle dorsiflexion +).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    /// Clinical angle, degrees.
    pub angle: f64,
    /// Angular velocity, degrees per second, + in the direction of + angle.
    pub velocity: f64,
    /// Torque applied by the controller, N·m, + in the direction of + angle.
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
    /// Trunk pitch from vertical, forward lean +, degrees (the trunk has no joint to the world).
    pub trunk_lean: f64,
}

impl LogMessage for JointsMessage {
    const TOPIC: Topic = Topic::Joints;

    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        super::json::joints(out, self);
        Ok(())
    }
}
