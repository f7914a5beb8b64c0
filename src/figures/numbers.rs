//! `figures.json`: the numbers each figure shows, written beside the figures by the code that draws
//! them, so that a document can cite a figure's number instead of typing it
//! (`docs/figures.md`, "Citing a figure"; `tests/doc_figures.rs` checks every citation).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The file, in the figures' folder.
pub const FILE: &str = "figures.json";

/// One figure's numbers.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Numbers {
    /// The numbers a reader would quote, by dotted key; the key or the figure names the unit.
    pub key: BTreeMap<String, f64>,
    /// Every plotted series, as drawn.
    pub series: Vec<Series>,
}

/// One plotted series: its panel and label, and its points (units in `x_unit`, `y_unit`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Series {
    pub panel: String,
    pub label: String,
    pub x_unit: String,
    pub y_unit: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// ± 1 s.d. bars, where the figure draws them.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sd: Option<Vec<f64>>,
}

impl Numbers {
    /// Records `value` under `key` if it is finite (a figure draws nothing for NaN).
    pub fn put(&mut self, key: impl Into<String>, value: f64) {
        if value.is_finite() {
            self.key.insert(key.into(), value);
        }
    }
}

/// The figures' numbers of `figures.json`, by figure stem.
pub type FiguresJson = BTreeMap<String, Numbers>;

/// Reads `dir/figures.json`; empty if there is none.
pub fn read(dir: &Path) -> Result<FiguresJson> {
    let file = dir.join(FILE);
    if !file.is_file() {
        return Ok(FiguresJson::new());
    }
    let text = std::fs::read_to_string(&file).map_err(|source| Error::Read {
        file: file.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| Error::Figure {
        file,
        reason: format!("not a figures.json: {e}"),
    })
}

/// Puts `numbers` under `stem` in `dir/figures.json` (the other figures' entries kept; an
/// unreadable file is replaced); returns the file.
pub fn record(dir: &Path, stem: &str, numbers: Numbers) -> Result<PathBuf> {
    let mut all = read(dir).unwrap_or_default();
    all.insert(stem.to_string(), numbers);
    let file = dir.join(FILE);
    let text = serde_json::to_string_pretty(&all).map_err(|e| Error::Figure {
        file: file.clone(),
        reason: e.to_string(),
    })?;
    std::fs::write(&file, text + "\n").map_err(|source| Error::Write {
        file: file.clone(),
        source,
    })?;
    Ok(file)
}

/// A series from points `(x, y)`.
pub fn series(
    panel: &str,
    label: &str,
    units: (&str, &str),
    points: impl IntoIterator<Item = (f64, f64)>,
) -> Series {
    let (x, y) = points.into_iter().unzip();
    Series {
        panel: panel.into(),
        label: label.into(),
        x_unit: units.0.into(),
        y_unit: units.1.into(),
        x,
        y,
        sd: None,
    }
}

/// A key's slug of a surface: `ground`, `driven_belt`, `belt_20kg`.
pub fn surface_key(surface: crate::scenario::Surface) -> String {
    use crate::scenario::Surface;
    match surface {
        Surface::Ground => "ground".into(),
        Surface::BeltKinematic => "driven_belt".into(),
        Surface::BeltInertial { mass_kg } => format!("belt_{mass_kg:.0}kg"),
    }
}
