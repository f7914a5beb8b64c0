//! The trial's comparison of measured and predicted heel impulses: the terminal table and its CSV.
//!
//! The closed form is an instantaneous rigid impact; a force plate under a heel pad sees the same
//! momentum change spread over milliseconds, plus the weight the leg takes up. So each plate
//! strike is shown against every window (1, 5, 10, 20, 50 ms): docs/trials.md says which window
//! a rigid impulse should be read against, and why.

use super::measured::WINDOWS_MS;
use super::report::{TrialReport, TrialStrike};
use std::fmt::Write;

/// The laws in table order.
const LAWS: [&str; 5] = ["paper", "normal", "stick", "coulomb", "engine"];

/// The terminal table: the trial's summary, every strike, then per plate strike the measured
/// vertical and forward impulse by window beside every law's prediction (at `restitution` and
/// at e = 0).
pub fn comparison_table(r: &TrialReport) -> String {
    let mut s = String::new();
    let opt = |v: Option<f64>, d: usize| v.map_or("n/a".to_string(), |v| format!("{v:.d$}"));
    let _ = writeln!(
        s,
        "{}: {:.1} kg ({}), speed {} m/s, cadence {} steps/min, markers {} Hz, analog {} Hz, \
         filter {} order {} at {} Hz",
        r.file.display(),
        r.subject.mass_kg,
        mass_source_name(r),
        opt(r.speed_m_per_s, 2),
        opt(r.cadence_steps_per_min, 1),
        r.marker_rate_hz,
        r.analog_rate_hz,
        r.filter.kind,
        r.filter.order,
        r.filter.cutoff_hz
    );
    strikes_table(&mut s, r);
    for strike in r.strikes.iter().filter(|s| s.measured.is_some()) {
        plate_table(&mut s, r, strike);
    }
    for line in r.disagreements.iter() {
        let _ = writeln!(s, "disagreement: {line}");
    }
    for line in r.skipped.iter() {
        let _ = writeln!(s, "skipped: {line}");
    }
    s
}

fn mass_source_name(r: &TrialReport) -> &'static str {
    match r.subject.mass_source {
        super::report::MassSource::File => "file",
        super::report::MassSource::Argument => "argument",
        super::report::MassSource::Plates => "plates",
    }
}

/// Every strike: time, foot, how found, heel velocity, front-leg angles, paper-law impulse.
fn strikes_table(s: &mut String, r: &TrialReport) {
    let _ = writeln!(
        s,
        "\n  time s  foot   found by    plate  heel v fwd, up m/s   hip°   knee°  ankle°  \
         paper law up N·s (e={})",
        r.restitution
    );
    for k in &r.strikes {
        let angle = |name: &str| k.posture_deg.get(name).copied().unwrap_or(f64::NAN);
        let paper = k.laws.get("paper").map_or(f64::NAN, |l| l.external[1]);
        let _ = writeln!(
            s,
            "  {:6.3}  {:5}  {:10}  {:>5}  {:+6.2}, {:+6.2}       {:5.1}  {:5.1}  {:5.1}   {:.2}",
            k.time_s,
            k.foot.name(),
            k.detected_by.name(),
            k.plate.map_or("-".into(), |p| (p + 1).to_string()),
            k.heel_velocity_m_per_s[0],
            k.heel_velocity_m_per_s[1],
            angle("front_hip_deg"),
            angle("front_knee_deg"),
            angle("front_ankle_deg"),
            paper
        );
    }
}

/// One plate strike: measured by window, predicted by law.
fn plate_table(s: &mut String, r: &TrialReport, k: &TrialStrike) {
    let Some(m) = &k.measured else { return };
    let _ = writeln!(
        s,
        "\n  plate {} · {} heel at {:.4} s: measured impulse on the subject (N·s)",
        k.plate.map_or(0, |p| p + 1),
        k.foot.name(),
        k.time_s
    );
    let _ = write!(s, "    window      ");
    for w in WINDOWS_MS {
        let _ = write!(s, "{:>8}", format!("{w} ms"));
    }
    let _ = writeln!(s);
    for (axis, i) in [("up", 1), ("forward", 0)] {
        let _ = write!(s, "    {axis:<12}");
        for w in WINDOWS_MS {
            let v = m
                .impulse_n_s
                .get(&format!("{w}ms"))
                .map_or(f64::NAN, |v| v[i]);
            let _ = write!(s, "{v:8.2}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(
        s,
        "    closed form (N·s)   up e={:<4}  fwd e={:<4}  up e=0  fwd e=0",
        r.restitution, r.restitution
    );
    for law in LAWS {
        let (Some(a), Some(b)) = (k.laws.get(law), k.laws_inelastic.get(law)) else {
            continue;
        };
        let _ = writeln!(
            s,
            "    {law:<18} {:8.2}  {:9.2}  {:6.2}  {:7.2}",
            a.external[1], a.external[0], b.external[1], b.external[0]
        );
    }
}

/// The CSV: one row per plate strike, law and restitution, with the prediction and the measured
/// impulse for every window, N·s (numbers in Rust's shortest round-trip form; an empty cell where
/// a window is missing).
pub fn comparison_csv(r: &TrialReport) -> String {
    let mut header: Vec<String> = [
        "file",
        "time_s",
        "foot",
        "plate",
        "law",
        "restitution",
        "predicted_forward_n_s",
        "predicted_up_n_s",
    ]
    .map(String::from)
    .to_vec();
    for w in WINDOWS_MS {
        header.push(format!("measured_{w}ms_forward_n_s"));
        header.push(format!("measured_{w}ms_up_n_s"));
    }
    let mut out = csv::Writer::from_writer(Vec::new());
    let _ = out.write_record(&header);
    for k in r.strikes.iter() {
        let Some(m) = &k.measured else { continue };
        for (e, laws) in [(r.restitution, &k.laws), (0.0, &k.laws_inelastic)] {
            for (law, rec) in laws.iter() {
                let mut row = vec![
                    r.file.display().to_string(),
                    k.time_s.to_string(),
                    k.foot.name().to_string(),
                    k.plate.map_or(String::new(), |p| p.to_string()),
                    law.clone(),
                    e.to_string(),
                    rec.external[0].to_string(),
                    rec.external[1].to_string(),
                ];
                for w in WINDOWS_MS {
                    match m.impulse_n_s.get(&format!("{w}ms")) {
                        Some(v) => row.extend([v[0].to_string(), v[1].to_string()]),
                        None => row.extend([String::new(), String::new()]),
                    }
                }
                let _ = out.write_record(&row);
            }
        }
    }
    let bytes = out.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}
