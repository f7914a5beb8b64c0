//! What the walk figures read from a walking sweep folder (`heelstrike paper`'s
//! `output/paper/walking/`, or `heelstrike sweep --runner walk`): the runs of `sweep.json`, each
//! run's heel strikes from `strikes.jsonl`, and its force-platform samples from the MCAP log's
//! `/force_plate` channel.

use crate::engine::EngineSettings;
use crate::error::{Error, Result, read_text};
use crate::log::{ForcePlateMessage, LogMessage};
use crate::model::Model;
use crate::sim::summary::StartUp;
use crate::sweep::RunSpec;
use crate::sweep::manifest::Manifest;
use crate::sweep::walking::is_heel_strike;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The body's weight m·|g|, N, with the engine's gravity.
pub fn body_weight_n(model: &Model) -> f64 {
    model.total_mass() * EngineSettings::default().gravity_m_per_s2.norm()
}

/// One law's prediction in a `strikes.jsonl` line (the fields the figures use).
#[derive(Debug, Clone, Deserialize)]
pub struct StrikeLaw {
    /// External heel impulse magnitude, N·s.
    #[serde(rename = "external_magnitude_n_s", alias = "magnitude")]
    pub magnitude: f64,
    /// Internal impulse magnitude per joint (`impulse::JOINTS` names), N·s.
    #[serde(rename = "internal_magnitude_n_s", alias = "internal")]
    pub internal: BTreeMap<String, f64>,
}

/// One line of `strikes.jsonl` (the fields the figures use).
#[derive(Debug, Clone, Deserialize)]
pub struct Strike {
    /// Index of the strike in the run (from 0).
    pub index: usize,
    /// Time of the pre-impact state, s; the impact is the next engine step.
    pub time_s: f64,
    /// `first` for a heel strike, `second` … for the heel landing again after a bounce (absent
    /// in files written before second contacts were recorded: all first).
    #[serde(default)]
    pub impact: Option<String>,
    /// `right` or `left`.
    pub foot: String,
    /// `heel`, `ball` or `both`.
    pub first_contact: String,
    /// A law that failed at the strike is `null` in the file and left out here.
    #[serde(deserialize_with = "resolved_laws")]
    pub laws: BTreeMap<String, StrikeLaw>,
    /// The engine's heel contact impulse over the impact window [x, y], N·s.
    #[serde(rename = "engine_heel_impulse_n_s", alias = "engine_heel_impulse")]
    pub engine_heel_impulse: [f64; 2],
}

impl Strike {
    /// Whether this is a heel strike's first impact (not a landing after a bounce).
    pub fn is_first_impact(&self) -> bool {
        self.impact.as_deref().is_none_or(|i| i == "first")
    }
}

/// The laws of a strike line without the `null`s of the laws that failed there.
fn resolved_laws<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<BTreeMap<String, StrikeLaw>, D::Error> {
    let all: BTreeMap<String, Option<StrikeLaw>> = serde::Deserialize::deserialize(d)?;
    Ok(all
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect())
}

/// One finished walking run of a sweep folder.
#[derive(Debug, Clone)]
pub struct WalkRun {
    pub spec: RunSpec,
    /// `runs/<id>/`.
    pub dir: PathBuf,
    /// Every strike of `strikes.jsonl`, in order (toe strikes included).
    pub strikes: Vec<Strike>,
}

impl WalkRun {
    /// The settled heel strikes (first impacts with first contact `heel` or `both`, after the
    /// start-up of [`StartUp::DEFAULT`]), the ones the sweep summarises.
    pub fn settled_heel_strikes(&self) -> impl Iterator<Item = &Strike> {
        self.strikes.iter().filter(|s| {
            is_heel_strike(&s.first_contact)
                && s.is_first_impact()
                && StartUp::DEFAULT.is_settled(s.index, s.time_s)
        })
    }

    /// `run.mcap` of the run (it may be missing).
    pub fn mcap(&self) -> PathBuf {
        self.dir.join("run.mcap")
    }
}

/// Reads `strikes.jsonl`.
pub fn read_strikes(file: &Path) -> Result<Vec<Strike>> {
    read_text(file)?
        .lines()
        .filter(|l| !l.trim().is_empty())
        .enumerate()
        .map(|(n, line)| {
            serde_json::from_str(line).map_err(|e| Error::Parse {
                file: file.to_path_buf(),
                message: format!("line {}: {e}", n + 1),
            })
        })
        .collect()
}

/// The finished runs of the sweep folder `dir` that have strike records, in grid order. Runs not
/// (yet) finished, failed or closed-form runs are left out.
pub fn load_runs(dir: &Path) -> Result<Vec<WalkRun>> {
    let manifest = Manifest::load(dir)?;
    let mut runs = Vec::new();
    for spec in manifest.grid.runs()? {
        if !manifest.runs.contains(&spec.id) {
            continue;
        }
        let run_dir = dir.join("runs").join(&spec.id);
        let file = run_dir.join("strikes.jsonl");
        if !file.is_file() {
            continue;
        }
        runs.push(WalkRun {
            strikes: read_strikes(&file)?,
            spec,
            dir: run_dir,
        });
    }
    Ok(runs)
}

/// A run's force-platform trace: one sample per `/force_plate` message.
#[derive(Debug, Clone, Default)]
pub struct PlateTrace {
    /// Sample times (log time), s.
    pub time_s: Vec<f64>,
    /// Total force of the surface on the body, world x, N.
    pub force_x_n: Vec<f64>,
    /// Total force of the surface on the body, world y, N.
    pub force_y_n: Vec<f64>,
}

/// Reads the `/force_plate` channel of an MCAP log; `Ok(None)` if the file does not exist (a
/// walk run with `--no-mcap`).
pub fn read_force_plate(file: &Path) -> Result<Option<PlateTrace>> {
    let bytes = match std::fs::read(file) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => {
            return Err(Error::Read {
                file: file.to_path_buf(),
                source,
            });
        }
    };
    let bad = |e: &dyn std::fmt::Display| Error::Parse {
        file: file.to_path_buf(),
        message: e.to_string(),
    };
    let topic = ForcePlateMessage::TOPIC.name();
    let mut trace = PlateTrace::default();
    for message in mcap::MessageStream::new(&bytes).map_err(|e| bad(&e))? {
        let m = message.map_err(|e| bad(&e))?;
        if m.channel.topic != topic {
            continue;
        }
        let sample: ForcePlateMessage = serde_json::from_slice(&m.data).map_err(|e| bad(&e))?;
        trace.time_s.push(m.log_time as f64 * 1e-9);
        trace.force_x_n.push(sample.force_x);
        trace.force_y_n.push(sample.force_y);
    }
    Ok(Some(trace))
}

impl PlateTrace {
    /// Mean vertical force over the whole gait cycles between the first and the last of
    /// `cycle_starts` (strikes of one foot, s), N; `None` without a whole cycle. Over whole cycles
    /// of steady walking the body's vertical momentum returns, so this is the body weight.
    pub fn mean_vertical_over_cycles(&self, cycle_starts: &[f64]) -> Option<f64> {
        let (&t0, &t1) = (cycle_starts.first()?, cycle_starts.last()?);
        let inside: Vec<f64> = self
            .time_s
            .iter()
            .zip(&self.force_y_n)
            .filter(|(t, _)| **t > t0 && **t <= t1)
            .map(|(_, f)| *f)
            .collect();
        (!inside.is_empty() && t1 > t0).then(|| inside.iter().sum::<f64>() / inside.len() as f64)
    }

    /// The samples of a 1 ms channel in the window `from_ms`…`to_ms` around `strike_s` (s), one
    /// per 1 ms bin: bin k (ms, `from_ms` < k ≤ `to_ms`) holds the sample nearest to k ms after
    /// the strike (the samples are 1 ms apart but, after the short steps the walk takes at a
    /// strike, not on a whole ms), as (x, y) force, N. `None` if the trace does not cover the
    /// window whole.
    pub fn window(&self, strike_s: f64, from_ms: i32, to_ms: i32) -> Option<Vec<[f64; 2]>> {
        let t = &self.time_s;
        let out: Vec<[f64; 2]> = ((from_ms + 1)..=to_ms)
            .map(|k| {
                let target = strike_s + f64::from(k) * 1e-3;
                let after = t.partition_point(|&x| x < target);
                let nearest = [after.checked_sub(1), (after < t.len()).then_some(after)]
                    .into_iter()
                    .flatten()
                    .min_by(|&a, &b| (t[a] - target).abs().total_cmp(&(t[b] - target).abs()));
                match nearest {
                    Some(i) if (t[i] - target).abs() <= 1e-3 => {
                        [self.force_x_n[i], self.force_y_n[i]]
                    }
                    _ => [f64::NAN; 2],
                }
            })
            .collect();
        out.iter().all(|f| f[1].is_finite()).then_some(out)
    }
}
