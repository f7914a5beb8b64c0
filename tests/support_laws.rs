//! The treadmill ÷ ground study by support law (`study::support`, the main job's
//! `support_laws.txt`) on the paper's cases and over the belt-speed study's speeds.
//!
//! Invariants pinned here:
//! - the pinned columns are the closed form's own T/G (`analyse` of the two scenario files, the
//!   `engine` law and the paper's law), site by site, to rounding;
//! - the unilateral columns obey the law's conditions: the ball's total normal impulse, standing
//!   and impulsive, ≥ 0 and complementary to its normal velocity after, inside its friction cone,
//!   the heel pushing and leaving, no contact approaching, both Newton–Euler routes equal;
//! - without a standing impulse the ball never pulls (the pinned law's support does here);
//! - every number docs/support.md cites is what the study produces.

use heelstrike::figures::numbers::{FiguresJson, check, citations};
use heelstrike::impulse::{JOINTS, analyse};
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::study::speed::{SITES, at_speed};
use heelstrike::study::support::{
    BELT_MASSES_KG, SupportLaw, standing_impulse, study_speeds, support_numbers, support_study,
    support_table, unilateral_impact,
};
use nalgebra::Vector2;
use std::path::Path;

fn paper() -> (Scenario, Scenario) {
    let load = |f: &str| Scenario::load(Path::new(f)).expect("scenario loads");
    (
        load("gaits/paper_ground.toml"),
        load("gaits/paper_treadmill.toml"),
    )
}

const SPEEDS: [f64; 3] = [0.8, 1.2, 1.6];

#[test]
fn pinned_columns_are_the_closed_forms_own_ratio() {
    let (ground, treadmill) = paper();
    let study = support_study(&ground, &treadmill, &SPEEDS).expect("study");
    assert_eq!(
        study.paper.len(),
        4,
        "the file's driven belt and three inertial belts"
    );
    let g = analyse(&ground);
    for case in &study.paper {
        let t = analyse(&Scenario {
            surface: case.surface,
            ..treadmill.clone()
        });
        for (law, name) in [
            (SupportLaw::EnginePinned, "engine"),
            (SupportLaw::PaperPinned, "paper"),
        ] {
            let r = case.law(law);
            let (gl, tl) = (&g.laws[name], &t.laws[name]);
            let norm = |a: [f64; 2]| Vector2::new(a[0], a[1]).norm();
            let expected: Vec<f64> =
                std::iter::once(norm(tl.external.vector) / norm(gl.external.vector))
                    .chain(
                        JOINTS
                            .iter()
                            .map(|j| tl.internal[*j].magnitude / gl.internal[*j].magnitude),
                    )
                    .collect();
            for (k, site) in SITES.iter().enumerate() {
                assert!(
                    (r.ratio(k) - expected[k]).abs() < 1e-12 * expected[k].abs(),
                    "{:?} {name} {site}: {} vs {}",
                    case.surface,
                    r.ratio(k),
                    expected[k]
                );
            }
        }
    }
}

#[test]
fn unilateral_columns_obey_the_laws_conditions() {
    let (ground, treadmill) = paper();
    let mut cases = vec![ground.clone(), treadmill.clone()];
    for mass_kg in BELT_MASSES_KG {
        cases.push(Scenario {
            surface: Surface::BeltInertial { mass_kg },
            ..treadmill.clone()
        });
    }
    for v in SPEEDS {
        for sc in cases.clone().iter().take(5) {
            cases.push(at_speed(sc, v).expect("at speed"));
        }
    }
    for sc in &cases {
        for standing in [Vector2::zeros(), standing_impulse(sc)] {
            let u = unilateral_impact(sc, standing).expect("resolves");
            let what = format!(
                "{} v {:?} standing {}",
                sc.file.display(),
                sc.heel_velocity,
                standing.y
            );
            let scale = u.front_external.norm() + standing.norm();
            let tol = 1e-9 * scale;
            let (heel, ball) = (u.contacts()[0], u.contacts()[1]);
            assert!(heel.impulse.y > 0.0, "{what}: the heel pushes");
            assert!(heel.velocity_after.y > -1e-9, "{what}: the heel leaves");
            let total = ball.standing + ball.impulse;
            assert!(total.y >= -tol, "{what}: the ball pulls, {total}");
            assert!(
                total.x.abs() <= sc.friction * total.y + tol,
                "{what}: outside the cone, {total}"
            );
            let v_n = ball.velocity_after.y;
            assert!(v_n > -1e-9, "{what}: the ball sinks, {v_n}");
            assert!(
                (total.y * v_n).abs() < 1e-9 * scale,
                "{what}: complementarity, {} × {v_n}",
                total.y
            );
            for (a, b) in u.internal.iter().zip(&u.internal_from_support) {
                assert!((a - b).norm() < tol, "{what}: routes {a} vs {b}");
            }
            assert!(u.residual < 1e-9, "{what}: residual {}", u.residual);
        }
    }
}

/// The pinned support pulls the ball down on the paper's cases; the unilateral one cannot and
/// lets go: its support contact carries nothing without a standing impulse.
#[test]
fn the_pin_pulls_where_the_unilateral_ball_lets_go() {
    let (ground, treadmill) = paper();
    for sc in [&ground, &treadmill] {
        let pinned = analyse(sc).laws["engine"].internal["support_contact"].vector;
        assert!(pinned[1] < 0.0, "the pin pulls: {pinned:?}");
        let u = unilateral_impact(sc, Vector2::zeros()).expect("resolves");
        assert!(u.support_contact.norm() < 1e-12, "{}", u.support_contact);
        assert!(u.contacts()[1].velocity_after.y > 0.0, "the ball lifts");
    }
}

#[test]
fn every_number_docs_support_cites_is_the_studys() {
    let (ground, treadmill) = paper();
    let study = support_study(&ground, &treadmill, &study_speeds()).expect("study");
    print!("{}", support_table(&study));
    let all = FiguresJson::from([("support_laws".to_string(), support_numbers(&study, &ground))]);
    let text = std::fs::read_to_string("docs/support.md").expect("docs/support.md");
    let cited = citations(&text);
    assert!(cited.len() >= 10, "{} citations", cited.len());
    let failures: Vec<String> = cited
        .iter()
        .filter_map(|c| {
            check(c, &all)
                .err()
                .map(|e| format!("line {}: {}: {e}", c.line, c.key))
        })
        .collect();
    assert!(failures.is_empty(), "stale:\n{}", failures.join("\n"));
}
