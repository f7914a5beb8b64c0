//! The plate's measured side of a heel strike: the ground reaction's impulse over short windows
//! after contact, the heel-strike transient, the loading rate; and the body mass from the plates.
//!
//! Impulses integrate the analog-rate force (piecewise linear between samples, so the trapezoid
//! rule with partial first and last intervals: the contact time is fractional).

use std::collections::BTreeMap;

use serde::Serialize;

use super::c3d::Trial;
use super::plates::PlateSeries;
use super::strikes::{CONTACT_THRESHOLD_N, Detection, Strike, StrikeSearch, is_unit_horizontal};

/// The windows after contact over which the impulse is integrated, ms. 1 ms is the paper's
/// quantity (its "impulse" is the force × its 1 ms sample); 5–20 ms span the heel pad's
/// compression, over which a rigid impact's impulse is delivered to a soft heel; 50 ms covers
/// the loading response's start and matches the independent reading quoted in DESIGN.md.
pub const WINDOWS_MS: [u32; 5] = [1, 5, 10, 20, 50];

/// The heel-strike transient is looked for within this time after contact, s.
pub const TRANSIENT_SEARCH_S: f64 = 0.06;

/// A local maximum counts as a peak only if the force falls back by this fraction of it before
/// rising past it: well above the plates' newton-level noise on a peak of hundreds of newtons.
pub const PEAK_MIN_DIP_FRACTION: f64 = 0.03;

/// The impact transient must reach this many body weights (excludes wobbles at the threshold).
pub const TRANSIENT_MIN_BW: f64 = 0.1;

/// The weight-acceptance peak (used for the loading rate where there is no transient) must reach
/// this many body weights.
pub const FIRST_PEAK_MIN_BW: f64 = 0.5;

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;

/// A plate strike's measured side.
#[derive(Debug, Clone, Serialize)]
pub struct Measured {
    /// Impulse of the ground reaction on the subject over `[contact, contact + w]` for each of
    /// [`WINDOWS_MS`] (keys `"1ms"` … `"50ms"`), `[forward, up]`, N·s. The `"1ms"` value is the
    /// paper's measured quantity (force × 1 ms, including the ≈ 1 N·s a standing weight gives).
    pub impulse_n_s: BTreeMap<String, [f64; 2]>,
    /// The heel-strike transient (impact peak) of the vertical force, N; `None` where the force
    /// rises without a peak and dip in the first [`TRANSIENT_SEARCH_S`] (common in walking).
    pub transient_peak_n: Option<f64>,
    /// Time of the transient, s from the first stored frame; `None` with the peak.
    pub transient_time_s: Option<f64>,
    /// The peak the loading rate is taken on: the transient if there is one, else the first
    /// (weight-acceptance) peak of the stance, N.
    pub first_peak_n: f64,
    /// Time of that peak, s.
    pub first_peak_time_s: f64,
    /// Mean slope of the vertical force between 20 % and 80 % of `first_peak_n`, body weights
    /// per second.
    pub loading_rate_bw_per_s: f64,
}

/// The force of a series at time `t` (linear between samples), N.
fn at(values: &[[f64; 3]], rate: f64, t: f64) -> [f64; 3] {
    let x = t * rate;
    let k = (x.floor() as usize).min(values.len() - 2);
    let w = x - k as f64;
    std::array::from_fn(|i| values[k][i] * (1.0 - w) + values[k + 1][i] * w)
}

/// The impulse of the ground reaction over `[from_s, to_s]` (lab frame, N·s): the integral of
/// the force, linear between analog samples. Errors if the interval leaves the plate's data.
pub fn impulse_n_s(
    series: &PlateSeries,
    trial: &Trial,
    from_s: f64,
    to_s: f64,
) -> Result<[f64; 3], String> {
    let rate = trial.analog_rate_hz;
    let f = &series.force_n;
    let last_s = f.len().saturating_sub(1) as f64 / rate;
    if f.len() < 2 || from_s < 0.0 || to_s > last_s || from_s > to_s {
        return Err(format!(
            "plate {}: {from_s:.4}–{to_s:.4} s is outside the plate's data (0–{last_s:.4} s)",
            series.plate + 1
        ));
    }
    let trapezoid = |a: [f64; 3], b: [f64; 3], dt: f64| -> [f64; 3] {
        std::array::from_fn(|i| 0.5 * (a[i] + b[i]) * dt)
    };
    let add = |s: &mut [f64; 3], d: [f64; 3]| (0..3).for_each(|i| s[i] += d[i]);
    let (first, last) = (
        (from_s * rate).ceil() as usize,
        (to_s * rate).floor() as usize,
    );
    let (f_from, f_to) = (at(f, rate, from_s), at(f, rate, to_s));
    if first > last {
        return Ok(trapezoid(f_from, f_to, to_s - from_s));
    }
    let mut sum = trapezoid(f_from, f[first], first as f64 / rate - from_s);
    for k in first..last {
        add(&mut sum, trapezoid(f[k], f[k + 1], 1.0 / rate));
    }
    add(
        &mut sum,
        trapezoid(f[last], f_to, to_s - last as f64 / rate),
    );
    Ok(sum)
}

/// The contact that starts at `contact_time_s`: its first sample above [`CONTACT_THRESHOLD_N`]
/// and the time the force falls back through the threshold (the data's end if it never does).
pub fn contact_span(
    series: &PlateSeries,
    trial: &Trial,
    contact_time_s: f64,
) -> Result<(usize, f64), String> {
    let rate = trial.analog_rate_hz;
    let fz = |k: usize| series.force_n[k][2];
    let start = (contact_time_s * rate).ceil() as usize;
    if start >= series.force_n.len() || fz(start) <= CONTACT_THRESHOLD_N {
        return Err(format!(
            "plate {}: no contact at {contact_time_s:.4} s (vertical force not above {} N)",
            series.plate + 1,
            CONTACT_THRESHOLD_N
        ));
    }
    let end = (start..series.force_n.len()).find(|&k| fz(k) <= CONTACT_THRESHOLD_N);
    let end_s = match end {
        Some(k) => {
            let (before, after) = (fz(k - 1), fz(k));
            (k as f64 - 1.0 + (before - CONTACT_THRESHOLD_N) / (before - after)) / rate
        }
        None => (series.force_n.len() - 1) as f64 / rate,
    };
    Ok((start, end_s))
}

/// The measured side of the plate strike at `contact_time_s` on `series`: the windowed impulses
/// (forward along the unit horizontal `progression`, and up), the transient and the loading rate
/// (in units of `body_weight_n`). Errors name the plate and the window that runs past the data
/// or past the end of the contact (a second contact follows, or the plate unloads); a second
/// foot landing on a still-loaded plate is not seen here.
pub fn measure(
    series: &PlateSeries,
    trial: &Trial,
    contact_time_s: f64,
    progression: [f64; 3],
    body_weight_n: f64,
) -> Result<Measured, String> {
    if !(body_weight_n.is_finite() && body_weight_n > 0.0) {
        return Err(format!("body weight = {body_weight_n} N: must be positive"));
    }
    if !is_unit_horizontal(progression) {
        return Err(format!(
            "progression {progression:?}: must be a unit horizontal vector"
        ));
    }
    let (start, end_s) = contact_span(series, trial, contact_time_s)?;
    let mut impulses = BTreeMap::new();
    for w in WINDOWS_MS {
        let to_s = contact_time_s + f64::from(w) * 1e-3;
        if to_s > end_s {
            return Err(format!(
                "plate {}: the {w}ms window ({contact_time_s:.4}–{to_s:.4} s) runs past the end \
                 of the contact at {end_s:.4} s",
                series.plate + 1
            ));
        }
        let j = impulse_n_s(series, trial, contact_time_s, to_s)?;
        let forward = j[0] * progression[0] + j[1] * progression[1] + j[2] * progression[2];
        impulses.insert(format!("{w}ms"), [forward, j[2]]);
    }
    let fz: Vec<f64> = series.force_n.iter().map(|f| f[2]).collect();
    let rate = trial.analog_rate_hz;
    let end = ((end_s * rate).floor() as usize).min(fz.len() - 1);
    let search_end = (start + (TRANSIENT_SEARCH_S * rate).round() as usize).min(end);
    let transient = first_peak(
        &fz,
        start,
        search_end,
        end,
        TRANSIENT_MIN_BW * body_weight_n,
    );
    let peak = transient
        .or_else(|| first_peak(&fz, start, end, end, FIRST_PEAK_MIN_BW * body_weight_n))
        .ok_or_else(|| {
            format!(
                "plate {}: the stance from {contact_time_s:.4} s has no first peak above {} body \
                 weights (no loading rate)",
                series.plate + 1,
                FIRST_PEAK_MIN_BW
            )
        })?;
    let rise_s = level_time_s(&fz, peak, 0.8, rate) - level_time_s(&fz, peak, 0.2, rate);
    Ok(Measured {
        impulse_n_s: impulses,
        transient_peak_n: transient.map(|k| fz[k]),
        transient_time_s: transient.map(|k| trial.analog_time_s(k)),
        first_peak_n: fz[peak],
        first_peak_time_s: trial.analog_time_s(peak),
        loading_rate_bw_per_s: 0.6 * fz[peak] / rise_s / body_weight_n,
    })
}

/// The first sample in `from..to` that is a local maximum of at least `min_n` and after which
/// the force falls by [`PEAK_MIN_DIP_FRACTION`] of it before rising past it (looked for up to
/// sample `limit`).
fn first_peak(fz: &[f64], from: usize, to: usize, limit: usize, min_n: f64) -> Option<usize> {
    (from.max(1)..to.min(fz.len() - 1)).find(|&k| {
        let peak = fz[k];
        if peak < min_n || peak < fz[k - 1] || peak <= fz[k + 1] {
            return false;
        }
        let floor = peak * (1.0 - PEAK_MIN_DIP_FRACTION);
        fz[k + 1..=limit.min(fz.len() - 1)]
            .iter()
            .take_while(|&&f| f <= peak)
            .any(|&f| f <= floor)
    })
}

/// When the force last rose through `fraction` of its value at sample `peak`, before it
/// (interpolated between samples), s.
fn level_time_s(fz: &[f64], peak: usize, fraction: f64, rate: f64) -> f64 {
    let level = fraction * fz[peak];
    let below = (0..peak).rev().find(|&k| fz[k] <= level).unwrap_or(0);
    let (a, b) = (fz[below], fz[below + 1]);
    let w = if b > a {
        ((level - a) / (b - a)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (below as f64 + w) / rate
}

/// A whole stance on a plate: it starts at a plate strike and unloads before the data end.
fn whole_stance(strike: &Strike, plates: &[PlateSeries], trial: &Trial) -> Option<(f64, f64, f64)> {
    let series = plates.iter().find(|s| Some(s.plate) == strike.plate)?;
    let (_, end_s) = contact_span(series, trial, strike.time_s).ok()?;
    let data_end_s = (series.force_n.len() - 1) as f64 / trial.analog_rate_hz;
    if end_s >= data_end_s {
        return None;
    }
    let impulse = impulse_n_s(series, trial, strike.time_s, end_s).ok()?[2];
    Some((strike.time_s, end_s, impulse))
}

/// The stride from plate strike `a` to the next strike of the same foot, s, and how it was
/// timed: by the same source at both ends where `a` has a time from the next one's source
/// (a kinematic estimate's lead then cancels), else from the plate's time.
fn stride_between(a: &Strike, next: &Strike) -> (f64, String) {
    let same_source = a
        .also_found
        .iter()
        .find(|o| o.detected_by == next.detected_by && next.detected_by != Detection::Plate);
    let source = |d: Detection| match d {
        Detection::Plate => "plate",
        Detection::Event => "event",
        Detection::Kinematics => "kinematic",
    };
    match same_source {
        Some(o) => (
            next.time_s - o.time_s,
            format!(
                "{} strike {:.4} s to the next {0} strike {:.4} s",
                source(next.detected_by),
                o.time_s,
                next.time_s
            ),
        ),
        None => (
            next.time_s - a.time_s,
            format!(
                "plate strike to the next {} strike {:.4} s",
                source(next.detected_by),
                next.time_s
            ),
        ),
    }
}

/// Body mass from the plates (kg, and how it was found), for files without
/// `PROCESSING:Bodymass`. Over one stride of steady walking the body's vertical momentum
/// returns, so the two feet's vertical impulses over the stride equal the weight × the stride
/// time T; with each foot's stances alike stride to stride, the part of the other foot's
/// stances inside the stride adds up to one whole stance, so W = (J_A + J_B) / T, with J_A, J_B
/// one whole stance of each foot (two plates struck in succession by the two feet) and T from
/// foot A's plate strike to its next strike (any source), or twice the step time where the next
/// strike is not known (then the steps are assumed equal). A single stance's mean force is not
/// the weight (it misses the other foot's share in double support).
pub fn body_mass_from_plates(
    trial: &Trial,
    plates: &[PlateSeries],
    strikes: &StrikeSearch,
) -> Option<(f64, String)> {
    let all = &strikes.strikes;
    for (i, a) in all.iter().enumerate() {
        let Some(b) = all[i + 1..]
            .iter()
            .find(|s| s.detected_by == Detection::Plate)
        else {
            continue;
        };
        if a.detected_by != Detection::Plate || a.foot == b.foot || a.plate == b.plate {
            continue;
        }
        let next_of_a = all[i + 1..]
            .iter()
            .find(|s| s.foot == a.foot && s.time_s > b.time_s);
        if all[i + 1..]
            .iter()
            .take_while(|s| s.time_s < b.time_s)
            .any(|s| s.foot == a.foot)
        {
            continue;
        }
        let (Some((ta, _, ja)), Some((tb, _, jb))) = (
            whole_stance(a, plates, trial),
            whole_stance(b, plates, trial),
        ) else {
            continue;
        };
        let step_s = tb - ta;
        // A next strike far from two steps means strikes were missed between: not a stride.
        let stride = next_of_a
            .map(|next| stride_between(a, next))
            .filter(|(stride_s, _)| (1.5 * step_s..=2.5 * step_s).contains(stride_s));
        let (stride_s, how) = match stride {
            Some((stride_s, how)) => (stride_s, how),
            None => (
                2.0 * step_s,
                "twice the step time (next strike not known; steps assumed equal)".into(),
            ),
        };
        let weight_n = (ja + jb) / stride_s;
        let mass_kg = weight_n / G;
        let description = format!(
            "plates: (one whole stance's vertical impulse of each foot, {ja:.1} N·s on plate {} \
             and {jb:.1} N·s on plate {}) / the stride time {stride_s:.4} s ({how}) = \
             {weight_n:.0} N, {mass_kg:.1} kg; assumes steady walking \
             (each foot's stances alike from stride to stride)",
            a.plate.map_or(0, |p| p + 1),
            b.plate.map_or(0, |p| p + 1),
        );
        return Some((mass_kg, description));
    }
    None
}
