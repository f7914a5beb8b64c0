//! Real gait trials: a C3D file read into markers, analog channels, force plates and events, all
//! on one clock (`time_s`: seconds from the first stored frame), in the lab frame, in SI units.
//!
//! - [`c3d`]: [`read`] a file into a [`Trial`] (markers, analog, plate parameters, events);
//! - [`plates`]: each plate's force, moment and centre of pressure at the analog rate
//!   ([`PlateSeries`]), computed from the channels and the plate parameters as the C3D format
//!   defines them;
//! - [`markers`]: the [`MarkerMap`] (which labels are which landmark);
//! - [`filter`]: the zero-lag Butterworth low-pass of the marker paths;
//! - [`kinematics`]: markers → the sagittal 7-link posture, angles and segment lengths;
//! - `params`: the few parameters read directly from the file's parameter section.

pub mod c3d;
pub mod filter;
pub mod kinematics;
pub mod markers;
mod params;
pub mod plates;

pub use c3d::{Event, Marker, Plate, PlateKind, Trial, read};
pub use filter::{Filter, LowPass};
pub use kinematics::{Kinematics, MeasuredLengths, SideKinematics, kinematics};
pub use markers::MarkerMap;
pub use plates::{PlateSeries, plate_series};
