//! The single-impact cross-check with the support ball on a unilateral contact, against the
//! `unilateral` law built for the same impact (gravity off, the default posture of
//! gaits/paper_ground.toml).
//!
//! Invariants pinned here:
//! - a sliding heel (the paper's (1.2, −0.15) m/s) and a sticking heel ((0.3, −0.15) m/s), μ = 0.8,
//!   e = 0.8: at 0.1 ms the heel impulse, the support contact and every joint within 1 % of the law
//!   by the route from the support contact outwards; the route from the heel inwards differs from
//!   it at every site by exactly the engine's linear-momentum residual of the impact step;
//! - the errors shrink with dt from 1 ms to 0.1 ms (first order);
//! - with the support pinned, the rows against the `engine` law and against `unilateral` with a
//!   pinned support are the same rows;
//! - the law's state from the engine's coordinates is the closed form's pinned chain state.

use heelstrike::crosscheck::check::{CrossCheck, Entry};
use heelstrike::crosscheck::compare::Row;
use heelstrike::crosscheck::initial::pre_impact_velocity;
use heelstrike::crosscheck::law::floating_state;
use heelstrike::crosscheck::{CrossCheckOptions, crosscheck};
use heelstrike::engine::{EngineSettings, SupportHold, World};
use heelstrike::impulse::unilateral::FloatingState;
use heelstrike::impulse::{FastSystem, JOINTS};
use heelstrike::scenario::Scenario;
use nalgebra::Vector2;
use std::path::Path;

const GROUND: &str = "gaits/paper_ground.toml";
const DTS: [f64; 4] = [1e-3, 5e-4, 2.5e-4, 1e-4];

fn scenario(heel_relative: Option<[f64; 2]>) -> Scenario {
    let mut s = Scenario::load(Path::new(GROUND)).expect("scenario loads");
    if let Some([x, y]) = heel_relative {
        s.heel_velocity = s.belt_velocity + Vector2::new(x, y);
    }
    s
}

/// The sliding heel (the paper's ground case) and the sticking one.
fn heels() -> [(&'static str, Scenario, &'static str); 2] {
    [
        ("sliding", scenario(None), "slide forward"),
        ("sticking", scenario(Some([0.3, -0.15])), "stick"),
    ]
}

fn check(sc: &Scenario, support: SupportHold, dts: &[f64]) -> CrossCheck {
    crosscheck(
        sc,
        &CrossCheckOptions {
            dts_s: dts.to_vec(),
            settings: EngineSettings {
                support,
                ..CrossCheckOptions::default().settings
            },
            ..Default::default()
        },
    )
    .expect("cross-check runs")
}

fn row<'a>(e: &'a Entry, quantity: &str) -> &'a Row {
    e.comparison
        .iter()
        .find(|r| r.quantity == quantity)
        .unwrap_or_else(|| panic!("row {quantity}"))
}

fn v(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

#[test]
fn both_heels_at_0_1_ms_are_within_1_percent_of_unilateral_at_every_joint() {
    for (name, sc, heel_mode) in heels() {
        let c = check(&sc, SupportHold::Surface, &[1e-4]);
        let law = &c.unilateral_law;
        assert_eq!(law.support, "unilateral");
        assert_eq!(law.modes["heel"], heel_mode, "{name}");
        // On this posture the unilateral ball lifts: the pin would have to pull it down.
        assert_eq!(law.modes["support_ball"], "separate", "{name}");
        assert!(law.residual < 1e-9, "{name}: residual {}", law.residual);
        let e = &c.entries[0];
        for q in ["heel F (unilateral)", "support impulse (unilateral)"] {
            let r = row(e, q);
            assert!(
                r.relative_error.abs() < 1e-2,
                "{name}: {q} {:.3} %",
                100.0 * r.relative_error
            );
        }
        for joint in JOINTS {
            let r = row(e, &format!("{joint} from support (unilateral)"));
            assert!(
                r.relative_error < 1e-2,
                "{name}: {joint} {:.3} %",
                100.0 * r.relative_error
            );
        }
        // The engine's support contact carried nothing, as the law's.
        assert!(v(e.engine.support_impulse).norm() < 1e-9, "{name}");
    }
}

/// The two Newton–Euler routes differ at every site by the momentum the engine's impact step
/// created (body momentum change − heel impulse − support impulse): the route from the heel
/// inwards puts all of it on the support side, where the impulses are small.
#[test]
fn the_routes_differ_by_the_engines_momentum_residual() {
    for (name, sc, _) in heels() {
        let c = check(&sc, SupportHold::Surface, &[1e-3, 1e-4]);
        for e in &c.entries {
            let r = v(e.engine.momentum_residual.expect("a contact support"));
            for joint in JOINTS {
                let d = v(e.engine.internal[joint]) - v(e.engine.internal_from_support[joint]);
                assert!(
                    (d - r).norm() < 1e-12,
                    "{name} {joint} dt {}: {d} vs {r}",
                    e.dt_s
                );
            }
        }
        let [coarse, fine] = [0, 1].map(|i| v(c.entries[i].engine.momentum_residual.unwrap()));
        assert!(
            fine.norm() < 0.25 * coarse.norm(),
            "{name}: residual {} at 1 ms, {} at 0.1 ms",
            coarse.norm(),
            fine.norm()
        );
    }
}

#[test]
fn errors_shrink_with_the_time_step() {
    for (name, sc, _) in heels() {
        let c = check(&sc, SupportHold::Surface, &DTS);
        let worst = |e: &Entry, suffix: &str| {
            JOINTS
                .iter()
                .map(|j| row(e, &format!("{j}{suffix}")).relative_error)
                .fold(0.0, f64::max)
        };
        let inwards = |e: &Entry| {
            JOINTS
                .iter()
                .map(|j| row(e, &format!("internal {j} (unilateral)")).relative_error)
                .fold(0.0, f64::max)
        };
        let outward: Vec<f64> = c
            .entries
            .iter()
            .map(|e| worst(e, " from support (unilateral)"))
            .collect();
        let inward: Vec<f64> = c.entries.iter().map(inwards).collect();
        for series in [&outward, &inward] {
            assert!(
                series.windows(2).all(|w| w[1] < w[0]),
                "{name}: not shrinking {series:?}"
            );
            // First order: ten times smaller dt, at least five times smaller error.
            assert!(series[3] < 0.2 * series[0], "{name}: {series:?}");
        }
        let heel: Vec<f64> = c
            .entries
            .iter()
            .map(|e| row(e, "heel F (unilateral)").relative_error)
            .collect();
        assert!(heel[3] < heel[0], "{name}: heel {heel:?}");
    }
}

/// With the pin, the rows against `unilateral` with a pinned support are the rows against the
/// `engine` law: the law reduces to it.
#[test]
fn pinned_support_rows_equal_against_engine_and_unilateral_pinned() {
    for (name, sc, _) in heels() {
        let c = check(&sc, SupportHold::Pin, &[5e-4]);
        assert!(
            c.unilateral_pinned_vs_engine_law < 1e-12,
            "{name}: {}",
            c.unilateral_pinned_vs_engine_law
        );
        assert_eq!(c.unilateral_law.support, "pinned");
        let e = &c.entries[0];
        let mut matched = 0;
        for other in &e.comparison_other {
            let Some(rest) = other.quantity.strip_suffix(" (unilateral, pinned)") else {
                continue;
            };
            let own = e
                .comparison
                .iter()
                .find(|r| r.quantity == format!("{rest} (engine law)"));
            if let Some(own) = own {
                assert!(
                    (own.closed_form - other.closed_form).abs() < 1e-12 * own.closed_form.abs()
                        && (own.relative_error - other.relative_error).abs() < 1e-9,
                    "{name}: {own:?} vs {other:?}"
                );
                matched += 1;
            }
        }
        // Heel F_n, F_t, F, v_t after, the support impulse and the seven sites.
        assert!(matched >= 12, "{name}: {matched} rows matched");
    }
}

/// The law's state read from the engine's coordinates is the closed form's support-pinned chain
/// state (two routes to the same velocity field).
#[test]
fn the_engine_state_is_the_pinned_chain_state() {
    for (name, sc, _) in heels() {
        let settings = CrossCheckOptions::default().settings;
        let world = World::from_scenario(&sc, &settings).expect("world");
        let qd = pre_impact_velocity(&world, sc.relative_heel_velocity(), sc.belt_velocity)
            .expect("velocity");
        let ours = floating_state(&world, &sc, &qd);
        let system = FastSystem::new(&sc.model, &sc.posture, sc.surface);
        let chain = system.pre_impact_velocity(sc.relative_heel_velocity());
        let theirs =
            FloatingState::pinned(&sc.model, &sc.posture, chain.as_slice()).expect("pinned");
        let scale = theirs.velocity.amax();
        assert!(
            (ours.velocity - theirs.velocity).amax() < 1e-9 * scale,
            "{name}: {} vs {}",
            ours.velocity.transpose(),
            theirs.velocity.transpose()
        );
    }
}
