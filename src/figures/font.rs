//! The one typeface of every figure: DejaVu Sans, vendored under `assets/fonts/` (Bitstream Vera
//! licence beside it) and compiled in, so text renders the same on any machine, with or without
//! system fonts.

use crate::error::{Error, Result};
use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The family name every figure asks for.
pub const FAMILY: &str = "sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the vendored font as [`FAMILY`] (once per process).
pub fn ensure_registered() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Figure {
            file: "assets/fonts/DejaVuSans.ttf".into(),
            reason: "the vendored font could not be parsed".into(),
        })
    }
}
