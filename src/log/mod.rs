//! MCAP logs of a run: JSON messages on JSON-schema channels, zstd-compressed chunks, summary and
//! indexes, log time = simulated time in ns. Opens in Foxglove as is.
//!
//! - [`writer`]: [`McapLog`], which writes `NAME.mcap.tmp` and renames it to `NAME.mcap` only
//!   when finished, so a killed run never leaves a file that looks complete;
//! - [`topic`]: the six channels, their schema names and vendored schema files;
//! - [`joints`], [`contacts`], [`force_plate`], [`impact`]: our channels' messages;
//! - [`foxglove`]: the Foxglove message types logged on `/scene` and `/tf`;
//! - [`scene`], [`tf`]: builders from a stick figure, a surface and arrows to those messages;
//! - [`time`]: seconds → log time and Foxglove timestamps;
//! - [`trial`]: the log of a measured trial (markers, fitted figure, plates, strikes).

pub mod contacts;
pub mod force_plate;
pub mod foxglove;
pub mod impact;
pub mod joints;
pub mod json;
pub mod scene;
pub mod tf;
pub mod time;
pub mod topic;
pub mod trial;
pub mod writer;

pub use contacts::{ContactPoint, ContactsMessage};
pub use force_plate::ForcePlateMessage;
pub use impact::{ImpactLaws, ImpactMessage, Impulse, JointImpulses, LawImpulses};
pub use joints::{JointState, JointsMessage};
pub use scene::{ArrowKind, SceneArrow, SceneStyle, StickFigure, SurfaceView, scene_update};
pub use tf::{BodyFrame, frame_transforms};
pub use topic::{LogMessage, Topic, TrialTopic};
pub use trial::{TrialLogInput, write_trial_log};
pub use writer::McapLog;
