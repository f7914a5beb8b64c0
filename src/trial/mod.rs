//! Real gait trials: a C3D file read into markers, analog channels, force plates and events, all
//! on one clock (`time_s`: seconds from the first stored frame), in the lab frame, in SI units.
//!
//! - [`c3d`]: [`read`] a file into a [`Trial`] (markers, analog, plate parameters, events);
//! - [`plates`]: each plate's force, moment and centre of pressure at the analog rate
//!   ([`PlateSeries`]), computed from the channels and the plate parameters as the C3D format
//!   defines them;
//! - `params`: the few parameters read directly from the file's parameter section.

pub mod c3d;
mod params;
pub mod plates;

pub use c3d::{Event, Marker, Plate, PlateKind, Trial, read};
pub use plates::{PlateSeries, plate_series};
