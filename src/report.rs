//! Plain-text tables for the terminal.

use crate::impulse::analysis::Analysis;
use crate::impulse::{JOINTS, Law, Regime, analyse};
use crate::scenario::{Scenario, Surface};
use std::fmt::Write;

/// The `impulse` command's table: external impulse per law, internal impulse per joint per law,
/// impulse measures and self-checks.
pub fn analysis_table(a: &Analysis) -> String {
    let laws: Vec<&String> = Law::ALL
        .iter()
        .map(|l| l.name().to_string())
        .filter_map(|n| a.laws.get_key_value(&n).map(|(k, _)| k))
        .collect();
    let mut out = analysis_header(a);
    out += &external_rows(a, &laws);
    out += &internal_rows(a, &laws);
    out += &measure_and_checks(a);
    out
}

/// The scenario in two lines: file, model, surface, e, μ, velocities, the solved angle.
fn analysis_header(a: &Analysis) -> String {
    let mut out = String::new();
    let s = &a.scenario;
    let _ = writeln!(
        out,
        "{}  model {}  front {:?}  surface {}  e = {}  mu = {}",
        s.file,
        s.model,
        s.front,
        s.surface.name(),
        s.restitution,
        s.friction
    );
    if let Surface::BeltInertial { mass_kg } = s.surface {
        let _ = writeln!(out, "belt mass {mass_kg} kg");
    }
    let _ = writeln!(
        out,
        "heel velocity {:?} m/s, belt {:?} m/s, relative {:?} m/s{}",
        s.heel_velocity_m_per_s,
        s.belt_velocity_m_per_s,
        s.heel_velocity_relative_m_per_s,
        s.solved
            .as_ref()
            .map(|f| format!("; solved {f} = {:.2}°", s.posture_deg[f]))
            .unwrap_or_default()
    );
    out
}

/// The regime of a law as the table shows it (one word, no wider than a column).
fn regime_label(regime: Regime) -> &'static str {
    match regime {
        Regime::NotApplicable => "n/a",
        Regime::Stick => "stick",
        Regime::Slide => "slide",
        Regime::IllPosed => "ill-posed",
    }
}

/// The external heel impulse, the regime, the heel velocity after impact and the kinetic
/// energies, one column per law.
fn external_rows(a: &Analysis, laws: &[&String]) -> String {
    let mut out = format!("\n{:<28}", "external impulse (N·s)");
    for l in laws {
        let _ = write!(out, " {l:>11}");
    }
    let _ = writeln!(out);
    type Pick = fn(&crate::impulse::analysis::LawResult) -> String;
    let rows: [(&str, Pick); 8] = [
        ("normal F_n", |r| format!("{:.4}", r.external.normal)),
        ("tangential F_t", |r| {
            format!("{:.4}", r.external.tangential)
        }),
        ("magnitude |F|", |r| format!("{:.4}", r.external.magnitude)),
        ("regime", |r| regime_label(r.regime).to_string()),
        ("heel v_x after rel (m/s)", |r| {
            format!("{:.4}", r.heel_velocity_after_relative[0])
        }),
        ("heel v_y after rel (m/s)", |r| {
            format!("{:.4}", r.heel_velocity_after_relative[1])
        }),
        ("KE before (J)", |r| {
            format!("{:.4}", r.kinetic_energy_before)
        }),
        ("KE after (J)", |r| format!("{:.4}", r.kinetic_energy_after)),
    ];
    for (label, pick) in rows {
        let _ = write!(out, "{label:<28}");
        for l in laws {
            // A space before every cell, so no two cells ever run together.
            let _ = write!(out, " {:>11}", pick(&a.laws[*l]));
        }
        let _ = writeln!(out);
    }
    out
}

/// The internal impulse at each joint, one column per law, and its vector under the first law.
fn internal_rows(a: &Analysis, laws: &[&String]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\ninternal impulse |F| (N·s)    [x, y] under the first law"
    );
    for j in JOINTS {
        let _ = write!(out, "{:<28}", format!("{j} ({})", a.joint_names[j]));
        for l in laws {
            let _ = write!(out, " {:>11.4}", a.laws[*l].internal[j].magnitude);
        }
        if let Some(first) = laws.first() {
            let v = a.laws[*first].internal[j].vector;
            let _ = write!(out, "   [{:.4}, {:.4}]", v[0], v[1]);
        }
        let _ = writeln!(out);
    }
    out
}

/// The impulse measures (eq 25) and the self-checks.
fn measure_and_checks(a: &Analysis) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "\nimpulse measure w (eq 25)");
    for j in JOINTS {
        let _ = writeln!(out, "  {:<26}{:>10.4}", j, a.impulse_measure.joints[j]);
    }
    let _ = writeln!(
        out,
        "  {:<26}{:>10.4}",
        "whole stack", a.impulse_measure.stack
    );
    let c = &a.checks;
    let _ = writeln!(
        out,
        "\nchecks: momentum residual {:.1e}, S vs Newton–Euler {:.1e}, joint moment residual {:.1e} N·m·s",
        c.momentum_residual, c.internal_routes_difference, c.joint_moment_residual
    );
    out
}

/// Belt masses of the closed-form paper comparison, kg.
pub const PAPER_BELT_MASSES_KG: [f64; 4] = [5.0, 20.0, 50.0, 200.0];

/// The paper's comparison from the closed form alone: ground vs driven belt vs inertial belts, every
/// joint, under the paper's law and the consistent `stick` and `engine` laws, with the
/// treadmill/ground ratios at the support knee and ankle.
pub fn paper_comparison(ground: &Scenario, treadmill: &Scenario) -> String {
    // The table's laws are computed whatever laws the scenario files list.
    let needed = [Law::Paper, Law::Stick, Law::Engine];
    let (ground, treadmill) = (&ground.with_laws(&needed), &treadmill.with_laws(&needed));
    let mut cases: Vec<(String, Analysis)> = vec![
        ("ground".into(), analyse(ground)),
        ("driven belt".into(), analyse(treadmill)),
    ];
    for mass in PAPER_BELT_MASSES_KG {
        let mut s = treadmill.clone();
        s.surface = Surface::BeltInertial { mass_kg: mass };
        cases.push((format!("belt {mass:.0} kg"), analyse(&s)));
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Closed-form heel-strike impulses, model {}, {} posture\n\
         ground: heel {:?} m/s, e = {}; treadmill: heel {:?} m/s, belt {:?} m/s, e = {}",
        ground.model.name,
        ground.file.display(),
        ground.heel_velocity.as_slice(),
        ground.restitution,
        treadmill.heel_velocity.as_slice(),
        treadmill.belt_velocity.as_slice(),
        treadmill.restitution
    );
    for law in needed {
        let _ = writeln!(out, "\nlaw `{}`: impulse magnitude, N·s", law.name());
        let _ = write!(out, "{:<18}", "site");
        for (name, _) in &cases {
            let _ = write!(out, "{name:>13}");
        }
        let _ = writeln!(out);
        let _ = write!(out, "{:<18}", "front_heel (ext)");
        for (_, a) in &cases {
            let _ = write!(out, "{:>13.4}", a.laws[law.name()].external.magnitude);
        }
        let _ = writeln!(out);
        for j in JOINTS {
            let _ = write!(out, "{j:<18}");
            for (_, a) in &cases {
                let _ = write!(out, "{:>13.4}", a.laws[law.name()].internal[j].magnitude);
            }
            let _ = writeln!(out);
        }
        for j in ["support_knee", "support_ankle"] {
            let _ = write!(out, "{:<18}", format!("{j} T/G"));
            let g = cases[0].1.laws[law.name()].internal[j].magnitude;
            for (_, a) in &cases {
                let _ = write!(
                    out,
                    "{:>13.3}",
                    a.laws[law.name()].internal[j].magnitude / g
                );
            }
            let _ = writeln!(out);
        }
    }
    let _ = writeln!(
        out,
        "\nT/G = treadmill ÷ ground. The driven belt differs from the ground only through e \
         (Galilean invariance); a finite belt mass adds mobility under the support foot."
    );
    out
}

/// The laws of [`walks_every_joint`], in its column order.
const WALK_LAWS: [&str; 3] = ["engine", "unilateral", "unilateral_rigid"];

/// The main job's table of every joint in its walks: per run (`(id, folder)`), its settled heel
/// strikes' share within 5 % of each law at every site (the heel within 2 %), from the run's
/// `run.json` (`settled_cross_check`); a run without one is listed as such.
pub fn walks_every_joint(runs: &[(String, std::path::PathBuf)]) -> String {
    let mut out = String::from(
        "Every joint in the walks: settled heel strikes within 5 % of each law per site \
         (heel: within 2 %), engine / unilateral / unilateral_rigid\n\n",
    );
    let _ = write!(out, "{:<36}{:>8}{:>17}", "run", "strikes", "heel");
    for j in JOINTS {
        let _ = write!(out, "{j:>17}");
    }
    let _ = writeln!(out);
    for (id, dir) in runs {
        let file = dir.join("run.json");
        let block = std::fs::read_to_string(&file)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .map(|v| v["settled_cross_check"].clone())
            .filter(|c| c.is_object());
        let Some(c) = block else {
            let _ = writeln!(
                out,
                "{id:<36}  (no settled_cross_check in {})",
                file.display()
            );
            continue;
        };
        let cell = |key: &str, site: Option<&str>| -> String {
            let shares: Vec<String> = WALK_LAWS
                .iter()
                .map(|law| {
                    let a = &c["laws"][law];
                    let v = match site {
                        Some(j) => &a[key][j],
                        None => &a[key],
                    };
                    v.as_f64()
                        .map_or("–".into(), |x| format!("{:.0}", 100.0 * x))
                })
                .collect();
            shares.join("/")
        };
        let _ = write!(
            out,
            "{id:<36}{:>8}{:>17}",
            c["strikes"],
            cell("heel_within_2_percent_fraction", None)
        );
        for j in JOINTS {
            let _ = write!(
                out,
                "{:>17}",
                cell("internal_within_5_percent_fraction", Some(j))
            );
        }
        let _ = writeln!(out);
    }
    out
}
