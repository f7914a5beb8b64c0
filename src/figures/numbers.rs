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

/// The marker of a citation in a document: `4.18 N·s <!-- figures.json: KEY -->` cites the last
/// number before the marker on its line (after any earlier marker or table bar), KEY being
/// `stem.key` of `figures.json`.
pub const MARKER: &str = "<!-- figures.json:";

/// One citation in a document.
#[derive(Debug, Clone, PartialEq)]
pub struct Citation {
    /// Line number, from 1.
    pub line: usize,
    /// The number as printed (`4.18`, `−0.67`).
    pub printed: String,
    /// `stem.key`, e.g. `fig8_speed_walks.ground.1.20.front_heel.mean`.
    pub key: String,
}

/// Every citation of `text`; a marker without a number before it is returned with `printed`
/// empty.
pub fn citations(text: &str) -> Vec<Citation> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let mut from = 0;
        while let Some(at) = line[from..].find(MARKER).map(|i| from + i) {
            let rest = &line[at + MARKER.len()..];
            let Some(end) = rest.find("-->") else { break };
            let before = &line[from..at];
            let before = &before[before.rfind('|').map_or(0, |i| i + 1)..];
            out.push(Citation {
                line: k + 1,
                printed: last_number(before),
                key: rest[..end].trim().to_string(),
            });
            from = at + MARKER.len() + end + 3;
        }
    }
    out
}

/// The last number in `text` (digits with an optional decimal point and a leading `−` or `-`
/// sign); empty if there is none.
fn last_number(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let Some(last) = chars.iter().rposition(char::is_ascii_digit) else {
        return String::new();
    };
    let mut first = last;
    while first > 0 && (chars[first - 1].is_ascii_digit() || chars[first - 1] == '.') {
        first -= 1;
    }
    if first > 0 && matches!(chars[first - 1], '−' | '-') {
        let sign_alone = first < 2 || !chars[first - 2].is_alphanumeric();
        if sign_alone {
            first -= 1;
        }
    }
    chars[first..=last].iter().collect()
}

/// Checks one citation against `all`: the key exists and its value, printed with the citation's
/// decimals, is the printed number. The error says what the code produces.
pub fn check(c: &Citation, all: &FiguresJson) -> std::result::Result<(), String> {
    let (stem, key) = c.key.split_once('.').unwrap_or((&c.key, ""));
    let value = all
        .get(stem)
        .ok_or_else(|| format!("no figure `{stem}` in figures.json"))?
        .key
        .get(key)
        .ok_or_else(|| format!("figure `{stem}` has no number `{key}`"))?;
    let printed = c.printed.replace('−', "-");
    if printed.is_empty() {
        return Err("no number before the citation".into());
    }
    let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
    let unsigned_zero = |s: &str| {
        let digits = s.trim_start_matches(['-', '+']);
        if digits.chars().all(|ch| ch == '0' || ch == '.') {
            digits.to_string()
        } else {
            s.trim_start_matches('+').to_string()
        }
    };
    let produced = unsigned_zero(&format!("{value:.decimals$}"));
    if produced == unsigned_zero(&printed) {
        Ok(())
    } else {
        Err(format!(
            "printed {}, the code produces {produced}",
            c.printed
        ))
    }
}
