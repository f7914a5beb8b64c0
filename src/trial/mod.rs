//! Real gait trials: a C3D file read into markers, analog channels, force plates and events, all
//! on one clock (`time_s`: seconds from the first stored frame), in the lab frame, in SI units,
//! and every heel strike in it analysed.
//!
//! - [`c3d`]: [`read`] a file into a [`Trial`] (markers, analog, plate parameters, events);
//! - [`plates`]: each plate's force, moment and centre of pressure at the analog rate
//!   ([`PlateSeries`]), computed from the channels and the plate parameters as the C3D format
//!   defines them;
//! - [`markers`]: the [`MarkerMap`] (which labels are which landmark);
//! - [`filter`]: the zero-lag Butterworth low-pass of the marker paths;
//! - [`kinematics`]: markers → the sagittal 7-link posture, angles and segment lengths;
//! - [`strikes`]: heel strikes from the plates, the file's events and the heel paths, merged
//!   into one strike per foot contact ([`find_strikes`]);
//! - [`measured`]: a plate strike's impulses over 1–50 ms, transient and loading rate
//!   ([`measure`]), and the body mass from the plates;
//! - [`report`]: a trial's strikes analysed ([`report::analyse`]: the subject's body, the closed
//!   form at each strike, the measured side), the `trial.json` contract;
//! - [`table`]: measured against predicted heel impulses, as a table and a CSV;
//! - [`beside`]: the trials' heel strikes beside the simulated walks' (the main job's table);
//! - `params`: the few parameters read directly from the file's parameter section.

pub mod beside;
pub mod c3d;
pub mod filter;
pub mod kinematics;
pub mod markers;
pub mod measured;
mod params;
pub mod plates;
pub mod render;
pub mod report;
pub mod strikes;
pub mod table;

pub use c3d::{Event, Marker, Plate, PlateKind, Trial, read};
pub use filter::{Filter, LowPass};
pub use kinematics::{Kinematics, MeasuredLengths, SideKinematics, kinematics};
pub use markers::MarkerMap;
pub use measured::{Measured, WINDOWS_MS, body_mass_from_plates, measure};
pub use plates::{PlateSeries, plate_series};
pub use strikes::{Detection, FootPaths, Strike, StrikeSearch, find_strikes};
