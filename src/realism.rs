//! Gait realism: joint angles normalised over gait cycles (heel strike to heel strike) and compared
//! with Winter's normal gait (`gaits/reference/winter_normal_gait.csv`).

use crate::error::{Error, Result, read_text};
use serde::Serialize;
use std::path::Path;

/// Percent points of a normalised cycle: 0, 2, …, 100.
pub const CYCLE_POINTS: usize = 51;

/// Where Winter's reference is read (a built-in default: [`crate::builtin`]).
pub const REFERENCE_FILE: &str = "gaits/reference/winter_normal_gait.csv";

/// Winter's reference curves at 0, 2, …, 100 % of the cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Clinical degrees.
    pub hip_deg: Vec<f64>,
    pub knee_deg: Vec<f64>,
    pub ankle_deg: Vec<f64>,
    /// Vertical ground reaction force, N per kg of body mass.
    pub grf_y_n_per_kg: Vec<f64>,
}

impl Reference {
    /// Reads the reference CSV (comment lines start with `#`).
    pub fn load(file: &Path) -> Result<Reference> {
        let text = read_text(file)?;
        let bad = |line: usize, why: &str| Error::Parse {
            file: file.to_path_buf(),
            message: format!("line {line}: {why}"),
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| bad(1, "no header"))?;
        let columns: Vec<&str> = header.split(',').map(str::trim).collect();
        let col = |name: &str| {
            columns
                .iter()
                .position(|c| *c == name)
                .ok_or_else(|| bad(1, &format!("no column `{name}`")))
        };
        let (ip, ih, ik, ia, ig) = (
            col("percent_cycle")?,
            col("hip_deg")?,
            col("knee_deg")?,
            col("ankle_deg")?,
            col("grf_y_n_per_kg")?,
        );
        let mut r = Reference {
            hip_deg: vec![],
            knee_deg: vec![],
            ankle_deg: vec![],
            grf_y_n_per_kg: vec![],
        };
        for (n, line) in lines {
            let cells: Vec<f64> = line
                .split(',')
                .map(|c| c.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|e| bad(n + 1, &format!("not a number: {e}")))?;
            let expected = 2.0 * r.hip_deg.len() as f64;
            if (cells[ip] - expected).abs() > 1e-9 {
                return Err(bad(
                    n + 1,
                    &format!("percent_cycle {} where {expected} was expected", cells[ip]),
                ));
            }
            r.hip_deg.push(cells[ih]);
            r.knee_deg.push(cells[ik]);
            r.ankle_deg.push(cells[ia]);
            r.grf_y_n_per_kg.push(cells[ig]);
        }
        if r.hip_deg.len() != CYCLE_POINTS {
            return Err(bad(
                0,
                &format!("{} rows, expected {CYCLE_POINTS}", r.hip_deg.len()),
            ));
        }
        Ok(r)
    }
}

/// Resamples one signal over each cycle [strikes[i], strikes[i+1]] at 0, 2, …, 100 % and averages
/// over the cycles. `times` increasing; returns `None` with fewer than one full cycle.
pub fn normalise(times: &[f64], values: &[f64], strikes: &[f64]) -> Option<Vec<f64>> {
    let (first, last) = (*times.first()?, *times.last()?);
    let cycles: Vec<(f64, f64)> = strikes
        .windows(2)
        .map(|w| (w[0], w[1]))
        .filter(|&(a, b)| a >= first && b <= last)
        .collect();
    if cycles.is_empty() {
        return None;
    }
    let mut mean = vec![0.0; CYCLE_POINTS];
    for &(a, b) in &cycles {
        for (k, m) in mean.iter_mut().enumerate() {
            let t = a + (b - a) * k as f64 / (CYCLE_POINTS - 1) as f64;
            *m += interpolate(times, values, t) / cycles.len() as f64;
        }
    }
    Some(mean)
}

fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let i = times.partition_point(|&x| x <= t).clamp(1, times.len() - 1);
    let (t0, t1) = (times[i - 1], times[i]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    values[i - 1] + (values[i] - values[i - 1]) * w.clamp(0.0, 1.0)
}

/// RMS difference and Pearson correlation of two curves of equal length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Agreement {
    /// Same unit as the curves (degrees in `run.json`, hence its name there).
    #[serde(rename = "rms_deg")]
    pub rms: f64,
    pub correlation: f64,
}

/// Compares two curves.
pub fn agreement(simulated: &[f64], reference: &[f64]) -> Agreement {
    let n = simulated.len() as f64;
    let rms = (simulated
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let ma = simulated.iter().sum::<f64>() / n;
    let mb = reference.iter().sum::<f64>() / n;
    let cov: f64 = simulated
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - ma) * (b - mb))
        .sum();
    let va: f64 = simulated.iter().map(|a| (a - ma).powi(2)).sum();
    let vb: f64 = reference.iter().map(|b| (b - mb).powi(2)).sum();
    Agreement {
        rms,
        correlation: cov / (va * vb).sqrt(),
    }
}

/// The shape of the vertical ground reaction force over a stance, mean over stances, body weights.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct GrfShape {
    pub stances: usize,
    /// Largest 10 ms mean in the first half of the stance (the impact transient, the first 20 ms
    /// after the strike, excluded), BW.
    pub first_peak_bw: f64,
    /// Smallest 10 ms mean between the two peaks, BW.
    pub valley_bw: f64,
    /// Largest 10 ms mean in the second half, BW.
    pub second_peak_bw: f64,
    /// Stances whose valley lies below both peaks (the two humps of walking).
    pub two_humped: usize,
    /// Mean stance duration, heel strike to lift-off, s.
    pub stance_s: f64,
}

/// Impact transient left out after every strike of either foot, s.
const TRANSIENT_S: f64 = 0.02;
/// The foot has lifted off when it carries nothing for this long (a swing, not a bounce or a brief
/// loss of contact within the stance), s.
const LIFT_OFF_S: f64 = 0.05;
/// The force is compared as means over bins of this length (a force plate's low-pass), s.
const BIN_S: f64 = 0.01;

/// Summarises one foot's vertical force (`trace`: time, N, one entry per step) over each stance
/// that begins at one of its strikes (`own`), leaving out the impact transients (20 ms after every
/// strike in `all`). A stance ends at lift-off: the first zero force that lasts [`LIFT_OFF_S`]; a
/// shorter loss of contact (a bounce, the forefoot slapping down) stays within it. The peaks and
/// the valley are taken on 10 ms means, so a single-step contact spike counts with its impulse,
/// not its height.
pub fn grf_shape(
    trace: &[(f64, f64)],
    own: &[f64],
    all: &[f64],
    weight_n: f64,
) -> Option<GrfShape> {
    let in_transient = |t: f64| all.iter().any(|&s| t >= s && t < s + TRANSIENT_S);
    let mut shapes = Vec::new();
    for &t0 in own {
        let start = trace.partition_point(|(t, _)| *t < t0);
        let mut end = None;
        let mut zero_since = None;
        for &(t, f) in &trace[start..] {
            if f > 0.0 {
                zero_since = None;
            } else {
                let z = *zero_since.get_or_insert(t);
                if t - z >= LIFT_OFF_S {
                    end = Some(z);
                    break;
                }
            }
        }
        let Some(t1) = end else { continue };
        let bins = ((t1 - t0) / BIN_S).floor() as usize;
        if bins < 6 {
            continue;
        }
        // 10 ms means; a bin touching an impact transient is left out.
        let means: Vec<Option<f64>> = (0..bins)
            .map(|k| {
                let (a, b) = (t0 + k as f64 * BIN_S, t0 + (k + 1) as f64 * BIN_S);
                let part: Vec<&(f64, f64)> = trace[start..]
                    .iter()
                    .skip_while(|(t, _)| *t < a)
                    .take_while(|(t, _)| *t < b)
                    .collect();
                if part.is_empty() || part.iter().any(|(t, _)| in_transient(*t)) {
                    None
                } else {
                    Some(part.iter().map(|p| p.1).sum::<f64>() / part.len() as f64)
                }
            })
            .collect();
        let mid = bins / 2;
        let max_at = |range: std::ops::Range<usize>| {
            range
                .filter_map(|k| means[k].map(|f| (k, f)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
        };
        let (Some((i1, p1)), Some((i2, p2))) = (max_at(0..mid), max_at(mid..bins)) else {
            continue;
        };
        let valley = (i1..=i2)
            .filter_map(|k| means[k])
            .fold(f64::INFINITY, f64::min);
        shapes.push((p1 / weight_n, valley / weight_n, p2 / weight_n, t1 - t0));
    }
    if shapes.is_empty() {
        return None;
    }
    let n = shapes.len() as f64;
    let mean = |f: fn(&(f64, f64, f64, f64)) -> f64| shapes.iter().map(f).sum::<f64>() / n;
    Some(GrfShape {
        stances: shapes.len(),
        first_peak_bw: mean(|s| s.0),
        valley_bw: mean(|s| s.1),
        second_peak_bw: mean(|s| s.2),
        two_humped: shapes
            .iter()
            .filter(|s| s.1 < 0.97 * s.0 && s.1 < 0.97 * s.2)
            .count(),
        stance_s: mean(|s| s.3),
    })
}
