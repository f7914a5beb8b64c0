//! The cross-check as text: one table per time step, then the convergence over time steps.

use super::check::{CrossCheck, Entry};
use std::fmt::Write;

/// Formats the cross-check for the terminal.
pub fn crosscheck_table(c: &CrossCheck) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}  surface {}  e = {}  mu = {}  heel rel {:?} m/s",
        c.scenario,
        c.surface.name(),
        c.restitution,
        c.friction,
        c.heel_velocity_relative_m_per_s
    );
    let m = &c.method;
    let _ = writeln!(
        out,
        "support: {}; window {} steps; {} substeps, {} PGS + {} relax sweeps; gravity {}",
        m.support_hold,
        m.window_steps,
        m.substeps,
        m.pgs_iterations,
        m.relax_iterations,
        m.gravity.split(' ').next().unwrap_or("")
    );
    write_law(&mut out, c);
    for e in &c.entries {
        write_entry(&mut out, e);
    }
    write_convergence(&mut out, c, "", |e| &e.comparison);
    write_convergence(&mut out, c, " against the other law", |e| {
        &e.comparison_other
    });
    let _ = writeln!(out);
    for n in &c.notes {
        let _ = writeln!(out, "note: {n}");
    }
    out
}

/// One time step's table: each compared quantity, the unilateral support and the drive.
fn write_entry(out: &mut String, e: &Entry) {
    let _ = writeln!(
        out,
        "\ndt = {} ms (window {:.2} ms)",
        e.dt_s * 1e3,
        e.engine.window_s * 1e3
    );
    let _ = writeln!(
        out,
        "{:<44}{:>13}{:>13}{:>12}",
        "quantity", "closed form", "engine", "rel. error"
    );
    for r in &e.comparison {
        let _ = writeln!(
            out,
            "{:<44}{:>13.5}{:>13.5}{:>11.3}%",
            r.quantity,
            r.closed_form,
            r.engine,
            100.0 * r.relative_error
        );
    }
    if let Some(u) = &e.unilateral_support {
        let _ = writeln!(
            out,
            "unilateral support (μ = {}): heel [{:.5}, {:.5}] N·s, support [{:.5}, {:.5}] \
                 N·s, ball v after [{:.5}, {:.5}] m/s{}{}{}",
            u.support_friction,
            u.heel_impulse[0],
            u.heel_impulse[1],
            u.support_impulse[0],
            u.support_impulse[1],
            u.support_ball_velocity_after_relative[0],
            u.support_ball_velocity_after_relative[1],
            if u.lifts { " — the ball lifts" } else { "" },
            if u.slides { " — the ball slides" } else { "" },
            if u.sinks {
                " — the ball sinks (no consistent contact solution)"
            } else {
                ""
            }
        );
    }
    if e.engine.drive_impulse != 0.0 {
        let _ = writeln!(
            out,
            "belt drive impulse over the window: {:.5} N·s (from the step after the impact on)",
            e.engine.drive_impulse
        );
    }
}

/// The `unilateral` law's modes and its pinned case against the `engine` law.
fn write_law(out: &mut String, c: &CrossCheck) {
    let u = &c.unilateral_law;
    let modes: Vec<String> = u.modes.iter().map(|(k, m)| format!("{k} {m}")).collect();
    let _ = writeln!(
        out,
        "unilateral law ({} support): {}{}{}; ball v after [{:.5}, {:.5}] m/s",
        u.support,
        modes.join(", "),
        if u.limits.is_empty() {
            String::new()
        } else {
            format!("; limits: {}", u.limits.join(", "))
        },
        if u.settled { "; settle stage ran" } else { "" },
        u.support_ball_velocity_after_relative[0],
        u.support_ball_velocity_after_relative[1],
    );
    let _ = writeln!(
        out,
        "unilateral with the support pinned vs the engine law: {:.1e} of the largest impulse",
        c.unilateral_pinned_vs_engine_law
    );
}

/// The relative error (%) of each quantity of `rows` at every time step.
fn write_convergence(
    out: &mut String,
    c: &CrossCheck,
    title: &str,
    rows: impl Fn(&Entry) -> &Vec<super::compare::Row>,
) {
    if let Some(first) = c.entries.first() {
        let _ = writeln!(out, "\nconvergence{title}: relative error (%) by time step");
        let _ = write!(out, "{:<44}", "quantity");
        for e in &c.entries {
            let _ = write!(out, "{:>10}", format!("{} ms", e.dt_s * 1e3));
        }
        let _ = writeln!(out);
        for (i, r) in rows(first).iter().enumerate() {
            let _ = write!(out, "{:<44}", r.quantity);
            for e in &c.entries {
                let _ = write!(out, "{:>10.3}", 100.0 * rows(e)[i].relative_error);
            }
            let _ = writeln!(out);
        }
    }
}
