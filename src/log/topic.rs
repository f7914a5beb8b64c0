//! The channels of a run log: topic, schema name and schema file of each.

use serde::Serialize;

/// One channel of a run log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topic {
    /// Angle, velocity and applied torque of every joint.
    Joints,
    /// Force at every foot contact point.
    Contacts,
    /// Total ground reaction force and centre of pressure, the paper's force platform.
    ForcePlate,
    /// One message per heel strike: closed-form laws, engine values, internal impulses.
    Impacts,
    /// `foxglove.SceneUpdate`: stick figure, surface, impulse and force arrows.
    Scene,
    /// `foxglove.FrameTransforms`: the segment frames.
    Tf,
}

impl Topic {
    /// Every channel, in registration order.
    pub const ALL: [Topic; 6] = [
        Topic::Joints,
        Topic::Contacts,
        Topic::ForcePlate,
        Topic::Impacts,
        Topic::Scene,
        Topic::Tf,
    ];

    /// The topic name, e.g. `/joints`.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Joints => "/joints",
            Topic::Contacts => "/contacts",
            Topic::ForcePlate => "/force_plate",
            Topic::Impacts => "/impacts",
            Topic::Scene => "/scene",
            Topic::Tf => "/tf",
        }
    }

    /// The schema name (the JSON schema's `title`).
    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Joints => "heelstrike.Joints",
            Topic::Contacts => "heelstrike.Contacts",
            Topic::ForcePlate => "heelstrike.ForcePlate",
            Topic::Impacts => "heelstrike.Impact",
            Topic::Scene => "foxglove.SceneUpdate",
            Topic::Tf => "foxglove.FrameTransforms",
        }
    }

    /// The schema file, relative to the repository root.
    pub fn schema_file(self) -> &'static str {
        match self {
            Topic::Joints => "schemas/heelstrike/Joints.json",
            Topic::Contacts => "schemas/heelstrike/Contacts.json",
            Topic::ForcePlate => "schemas/heelstrike/ForcePlate.json",
            Topic::Impacts => "schemas/heelstrike/Impact.json",
            Topic::Scene => "schemas/foxglove/SceneUpdate.json",
            Topic::Tf => "schemas/foxglove/FrameTransforms.json",
        }
    }

    /// The schema file's bytes, compiled in.
    pub fn schema(self) -> &'static [u8] {
        match self {
            Topic::Joints => include_bytes!("../../schemas/heelstrike/Joints.json"),
            Topic::Contacts => include_bytes!("../../schemas/heelstrike/Contacts.json"),
            Topic::ForcePlate => include_bytes!("../../schemas/heelstrike/ForcePlate.json"),
            Topic::Impacts => include_bytes!("../../schemas/heelstrike/Impact.json"),
            Topic::Scene => include_bytes!("../../schemas/foxglove/SceneUpdate.json"),
            Topic::Tf => include_bytes!("../../schemas/foxglove/FrameTransforms.json"),
        }
    }

    /// Position in [`Topic::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

/// A message type with its channel: what [`super::McapLog::write`] accepts.
pub trait LogMessage: Serialize {
    /// The channel messages of this type go to.
    const TOPIC: Topic;

    /// Appends the message's JSON to `out` (the bytes of `serde_json::to_writer`).
    fn write_json(&self, out: &mut Vec<u8>) -> serde_json::Result<()> {
        serde_json::to_writer(out, self)
    }
}
