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

/// One channel of a trial log (`super::trial`): the walk logs' `/scene` and `/tf`, and the
/// trial's own joint angles, plates and strikes. Apart from [`Topic`], whose six channels every
/// [`super::McapLog`] registers: the walk logs' `/joints` carries rates and torques a trial has
/// not measured, and their `/force_plate` one sagittal total, not each plate in 3-D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TrialTopic {
    /// `foxglove.SceneUpdate`: markers, the fitted figure, the ground and the plate forces.
    Scene,
    /// `foxglove.FrameTransforms`: the sagittal frame `world` in the lab.
    Tf,
    /// Clinical joint angles at each marker frame (the angle keys of [`Topic::Joints`]).
    Joints,
    /// Force and centre of pressure of every plate at each analog sample.
    Plates,
    /// One message per heel strike, at its time.
    Strikes,
}

impl TrialTopic {
    /// Every channel, in registration order.
    pub const ALL: [TrialTopic; 5] = [
        TrialTopic::Scene,
        TrialTopic::Tf,
        TrialTopic::Joints,
        TrialTopic::Plates,
        TrialTopic::Strikes,
    ];

    /// The topic name, e.g. `/plates`.
    pub fn name(self) -> &'static str {
        match self {
            TrialTopic::Scene => Topic::Scene.name(),
            TrialTopic::Tf => Topic::Tf.name(),
            TrialTopic::Joints => Topic::Joints.name(),
            TrialTopic::Plates => "/plates",
            TrialTopic::Strikes => "/strikes",
        }
    }

    /// The schema name (the JSON schema's `title`).
    pub fn schema_name(self) -> &'static str {
        match self {
            TrialTopic::Scene => Topic::Scene.schema_name(),
            TrialTopic::Tf => Topic::Tf.schema_name(),
            TrialTopic::Joints => "heelstrike.TrialJoints",
            TrialTopic::Plates => "heelstrike.TrialPlates",
            TrialTopic::Strikes => "heelstrike.TrialStrike",
        }
    }

    /// The schema file, relative to the repository root.
    pub fn schema_file(self) -> &'static str {
        match self {
            TrialTopic::Scene => Topic::Scene.schema_file(),
            TrialTopic::Tf => Topic::Tf.schema_file(),
            TrialTopic::Joints => "schemas/heelstrike/TrialJoints.json",
            TrialTopic::Plates => "schemas/heelstrike/TrialPlates.json",
            TrialTopic::Strikes => "schemas/heelstrike/TrialStrike.json",
        }
    }

    /// The schema file's bytes, compiled in.
    pub fn schema(self) -> &'static [u8] {
        match self {
            TrialTopic::Scene => Topic::Scene.schema(),
            TrialTopic::Tf => Topic::Tf.schema(),
            TrialTopic::Joints => include_bytes!("../../schemas/heelstrike/TrialJoints.json"),
            TrialTopic::Plates => include_bytes!("../../schemas/heelstrike/TrialPlates.json"),
            TrialTopic::Strikes => include_bytes!("../../schemas/heelstrike/TrialStrike.json"),
        }
    }

    /// Position in [`TrialTopic::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}
