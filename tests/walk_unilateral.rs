//! The `unilateral` law in walks: its input read off the engine is the engine's state (every
//! point velocity and the kinetic energy; with the support pinned it is the `engine` law), every
//! strike record carries both walking laws at every site, the settled strikes of a ground walk
//! at 1.2 m/s meet the target (every site within 5 % of `unilateral` for ≥ 95 %, the
//! heel within 2 %), the laws' conditions hold on what the records show, and a law that fails
//! leaves a `null` and a reason while the walk and its summary go on.
//!
//! `print_walk_tables` (ignored) prints docs/engine.md's "Every joint in walks" tables from the
//! runs a folder holds (see there).

use heelstrike::crosscheck::initial::pre_impact_velocity;
use heelstrike::engine::{EngineSettings, FootPoint, SegmentId, SurfaceSpec, World};
use heelstrike::impulse::unilateral::{Contact, FloatingBody};
use heelstrike::impulse::{JOINTS, Law, Role};
use heelstrike::posture::Side;
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::sim::setup::{StepSettings, WalkArgs, walk_options};
use heelstrike::sim::state::posture_of;
use heelstrike::sim::strike::{ClosedForm, Laws, Strike};
use heelstrike::sim::summary::{SettledCrossCheck, StartUp};
use heelstrike::sim::support::{
    LawInput, LawModes, SupportOutcome, SupportState, UNILATERAL, UNILATERAL_RIGID, WalkingLaws,
    stop_of,
};
use heelstrike::sim::walk::walk;
use heelstrike::sim::{StrikeRecord, WalkOutcome};
use nalgebra::{DVector, Vector2};
use std::path::Path;
use std::sync::OnceLock;

/// An 8 s walk on the ground at 1.2 m/s (the start-up rule leaves out the first 4 s: about
/// nine settled strikes remain), shared by the tests.
fn ground_walk() -> &'static WalkOutcome {
    static WALK: OnceLock<WalkOutcome> = OnceLock::new();
    WALK.get_or_init(|| {
        let args = WalkArgs::default_walk(Surface::Ground, 8.0, 1.2);
        let options = walk_options(&args).expect("options");
        walk(&options, None).expect("walks")
    })
}

fn scenario() -> Scenario {
    Scenario::load(Path::new("gaits/default_strike.toml")).expect("the default scenario loads")
}

/// The default strike's body in the engine on `surface`, at the support-pinned chain's
/// minimum-energy velocity field for the scenario's heel velocity (support ball at rest).
fn pinned_world(s: &Scenario, surface: Surface, belt_speed: f64) -> World {
    let spec = SurfaceSpec {
        kind: surface,
        belt_speed_m_per_s: belt_speed,
        restitution: s.restitution,
        friction: s.friction,
    };
    let settings = EngineSettings::default();
    let mut world = World::new(&s.model, &s.posture, s.front, &spec, &settings).expect("builds");
    let v_surface = Vector2::new(belt_speed, 0.0);
    let qd = pre_impact_velocity(&world, s.relative_heel_velocity(), v_surface).expect("solves");
    world.set_generalized_velocity(&qd).expect("sets");
    world
}

fn relative(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// The law's state is the engine's: every foot point's velocity relative to the surface from
/// the law's Jacobians equals the engine's, on the ground, a driven and an inertial belt, and
/// the body's kinetic energy is the engine's.
#[test]
fn the_floating_state_is_the_engines() {
    let s = scenario();
    for (surface, belt) in [
        (Surface::Ground, 0.0),
        (Surface::BeltKinematic, -1.2),
        (Surface::BeltInertial { mass_kg: 20.0 }, -1.2),
    ] {
        let world = pinned_world(&s, surface, belt);
        let front = s.front;
        let posture = posture_of(&world, front);
        let state = SupportState::read(&world, front, &posture);
        let body = FloatingBody::new(&s.model, &state.state, surface).expect("body");
        let qd = DVector::from_column_slice(world.generalized_velocity().as_slice());
        let v_surface = world.surface_velocity();
        for (k, side) in [front, front.other()].into_iter().enumerate() {
            let role = [Role::FrontFoot, Role::SupportFoot][k];
            for (p, point) in FootPoint::ALL.into_iter().enumerate() {
                let local = state.points_local[k][p];
                let j = world.point_jacobian(SegmentId::Foot(side), local);
                let engine = &j * &qd;
                let engine = Vector2::new(engine[0], engine[1]) - v_surface;
                let world_point = body.point(role, local);
                let ours = body.point_jacobian(role, world_point) * state.state.velocity
                    - Vector2::new(
                        if belt != 0.0 {
                            state.state.velocity[0]
                        } else {
                            0.0
                        },
                        0.0,
                    )
                    - Vector2::new(state.belt_speed_m_per_s, 0.0);
                assert!(
                    (ours - engine).norm() < 1e-12,
                    "{surface:?} {side:?} {point:?}: {ours} vs {engine}"
                );
                let lowest = world.contact_sphere_lowest_point(side, point);
                assert!((world_point - lowest).norm() < 1e-12, "the touching point");
            }
        }
        if surface == Surface::Ground {
            let m = world.mass_matrix();
            let engine = 0.5 * qd.dot(&(&m * &qd));
            let ours = body.kinetic_energy(&state.state.velocity);
            assert!(
                (ours - engine).abs() < 1e-12 * engine,
                "{ours} vs {engine} J"
            );
        }
    }
}

/// With the support ball pinned and the engine's velocity field the pinned chain's, the law on
/// the state read off the engine is the `engine` law on the posture and heel velocity a strike
/// record holds, to rounding.
#[test]
fn pinned_support_read_off_the_engine_is_the_engine_law() {
    let s = scenario();
    for (surface, belt) in [
        (Surface::Ground, 0.0),
        (Surface::BeltKinematic, -1.2),
        (Surface::BeltInertial { mass_kg: 20.0 }, -1.2),
        (Surface::BeltInertial { mass_kg: 200.0 }, -1.2),
    ] {
        let world = pinned_world(&s, surface, belt);
        let posture = posture_of(&world, s.front);
        let state = SupportState::read(&world, s.front, &posture);
        let mut input = LawInput::new(&state, surface, (s.friction, s.restitution), 1e-4, None);
        assert_eq!(
            input.contacts.len(),
            1,
            "at rest no support point is loaded"
        );
        let ball = state.points_local[1][1];
        input
            .contacts
            .push(Contact::pinned(Role::SupportFoot, ball));
        let out = input.evaluate(&s.model, &state.state).expect("resolves");
        let heel_velocity =
            heelstrike::sim::state::foot_point_velocity(&world, s.front, FootPoint::Heel);
        let closed = ClosedForm::of(
            &s.model,
            &Strike {
                posture: &posture,
                heel_velocity,
                surface,
                restitution: s.restitution,
                friction: s.friction,
            },
            &[Law::Engine],
        );
        let law = &closed.laws[Law::Engine.name()];
        let heel = Vector2::new(law.external[0], law.external[1]);
        let what = format!("{surface:?}");
        assert!(
            relative(out.contacts()[0].impulse, heel) < 1e-12,
            "heel {what}"
        );
        for (k, site) in JOINTS.iter().enumerate() {
            let c = closed.engine_law_internal[k];
            let ours = out.internal[k];
            assert!(relative(ours, c) < 1e-12, "{what} {site}: {ours} vs {c}");
        }
    }
}

/// The support points' standing impulses summed [x, y], N·s.
fn standing_total(modes: &LawModes) -> Vector2<f64> {
    modes
        .standing
        .values()
        .fold(Vector2::zeros(), |a, p| a + Vector2::new(p[0], p[1]))
}

fn settled(outcome: &WalkOutcome) -> Vec<&StrikeRecord> {
    outcome
        .strikes
        .iter()
        .filter(|s| s.first_contact.is_heel_strike() && s.index >= 4 && s.time_s >= 4.0)
        .collect()
}

#[test]
fn every_record_carries_both_walking_laws_at_every_site() {
    let outcome = ground_walk();
    let records = settled(outcome);
    assert!(records.len() >= 6, "{} settled strikes", records.len());
    for s in &outcome.strikes {
        for name in [UNILATERAL, UNILATERAL_RIGID] {
            let law = s.laws.get(name).unwrap_or_else(|| {
                panic!("strike {} has no {name}: {:?}", s.index, s.law_failures)
            });
            for j in JOINTS {
                let v = law.internal[j];
                assert!(v.is_finite(), "strike {} {name} {j}", s.index);
            }
            assert!(s.unilateral_modes.contains_key(name));
        }
        for j in JOINTS {
            assert!(s.unilateral_internal_error[j].is_finite());
        }
        let line = serde_json::to_value(s).expect("serialises");
        assert!(line["laws"][UNILATERAL]["internal_magnitude_n_s"]["support_contact"].is_number());
        assert!(line["heel_error_unilateral_fraction"].is_number());
    }
}

/// The law's conditions on what the records show: a support point never pulls on its total
/// (standing + impulsive) and stays in its cone; without a standing impulse (the rigid limit)
/// the support impulse itself only pushes.
#[test]
fn support_impulses_meet_the_contact_conditions() {
    let outcome = ground_walk();
    let mu = 0.8;
    for s in &outcome.strikes {
        let uni = &s.unilateral_modes[UNILATERAL];
        let [sx, sy] = uni.support_impulse;
        let standing = standing_total(uni);
        let [rx, ry] = uni.reference_support;
        let total = standing + Vector2::new(sx + rx, sy + ry);
        let scale = standing.norm().max(1e-3);
        assert!(total.y >= -1e-9 * scale, "strike {}: {total}", s.index);
        assert!(
            total.x.abs() <= mu * total.y + 1e-9 * scale,
            "cone, strike {}",
            s.index
        );
        let rigid = &s.unilateral_modes[UNILATERAL_RIGID].support_impulse;
        assert!(rigid[1] >= -1e-12, "the rigid support pushes: {rigid:?}");
        assert!(rigid[0].abs() <= mu * rigid[1] + 1e-12, "cone: {rigid:?}");
    }
}

/// The target on the ground at 1.2 m/s: every site within 5 % of `unilateral` for at
/// least 95 % of the settled strikes, the heel within 2 %.
#[test]
fn ground_walk_meets_the_five_percent_target() {
    let c = &ground_walk().summary.settled_cross_check;
    let a = &c.laws[UNILATERAL];
    assert!(a.strikes >= 6 && a.failed == 0, "{a:?}");
    assert!(a.heel_within_2_percent_fraction >= 0.95, "heel {a:?}");
    for j in JOINTS {
        let f = a.internal_within_5_percent_fraction[j];
        assert!(f >= 0.95, "{j}: {f}");
    }
}

/// At 1.6 m/s the push-off loads the support ball up to its friction cone at the impact. With
/// the standing impulse the engine's reference fork measured over the window, the law lets the
/// ball slide exactly at the strikes where the engine's own support impulse (standing + clean)
/// reaches the cone (|t| = μ·n: the engine's ball slides too) and holds it where the engine's
/// stays inside; every site meets the target. (With the step before's force × the window as the
/// standing impulse instead, the law let the ball slide where the engine held it: the support
/// contact 70 % within 5 %, docs/engine.md.)
#[test]
fn a_push_off_load_on_the_cone_slides_where_the_engines_does() {
    let args = WalkArgs::default_walk(Surface::Ground, 10.0, 1.6);
    let options = walk_options(&args).expect("options");
    let walked = walk(&options, None).expect("walks");
    let mu = options.friction;
    let records = settled(&walked);
    let mut on_cone = 0;
    for s in &records {
        let uni = &s.unilateral_modes[UNILATERAL];
        let standing = standing_total(uni);
        let [ex, ey] = s.engine_support_impulse;
        let engine = standing + Vector2::new(ex, ey);
        let engine_slides = engine.x.abs() >= mu * engine.y * (1.0 - 1e-6);
        assert_eq!(
            uni.support == SupportOutcome::Slides,
            engine_slides,
            "strike {}: the engine's support t/n = {:.6} (μ = {mu}), the law's {:?}",
            s.index,
            engine.x / engine.y,
            uni.support
        );
        on_cone += usize::from(engine_slides);
    }
    println!("{on_cone} of {} settled strikes on the cone", records.len());
    let a = &walked.summary.settled_cross_check.laws[UNILATERAL];
    assert!(a.strikes >= 8 && a.failed == 0, "{a:?}");
    for j in JOINTS {
        let f = a.internal_within_5_percent_fraction[j];
        assert!(f >= 0.95, "{j}: {f}");
    }
}

/// Rapier's own contact softness leaves the engine's support behind the rigid law by a floor of
/// normal impulse, the same at every strike whatever its size, which a slow walk's gentle strike
/// (0.03–0.1 N·s at the support contact at 0.8 m/s) feels most; the walks' 120 Hz contacts
/// remove most of it (docs/engine.md, "Contact stiffness"). The same 10 s walk on the driven belt
/// at 0.8 m/s at both, the floor as the median of law − engine over the settled strikes, N·s
/// (measured 0.0030–0.0046 at 60 Hz, 0.00045–0.0007 at 120 Hz; as a fraction of the support
/// impulse it moves with the walk's support, which the two contacts and the gaits make differ:
/// at 120 Hz it is the median relative error, about 1 %).
#[test]
fn stiffer_contacts_bring_the_slow_walks_support_to_the_law() {
    let support_floor = |hz: f64| {
        let mut args = WalkArgs::default_walk(Surface::BeltKinematic, 10.0, 0.8);
        args.step.contact_frequency_hz = hz;
        let walked = walk(&walk_options(&args).expect("options"), None).expect("walks");
        let a = &walked.summary.settled_cross_check.laws[UNILATERAL];
        assert!(a.strikes >= 6 && a.failed == 0, "{hz} Hz: {a:?}");
        let mut behind: Vec<f64> = walked
            .strikes
            .iter()
            .filter(|s| StartUp::DEFAULT.is_settled(s.index, s.time_s))
            .map(|s| {
                let law = s.laws[UNILATERAL].internal["support_contact"];
                law - s.engine_internal["support_contact"]
            })
            .collect();
        behind.sort_by(f64::total_cmp);
        let relative = a.internal_error_median_fraction["support_contact"];
        let support = a.impulse_median_n_s["support_contact"];
        (behind[behind.len() / 2], relative, support)
    };
    let ((soft, _, _), (stiff, stiff_relative, stiff_support)) =
        (support_floor(60.0), support_floor(120.0));
    println!(
        "support contact behind the law, median: 60 Hz {soft:.5} N·s, 120 Hz {stiff:.5} N·s \
         ({stiff_relative:.5} of the law's, median support impulse {stiff_support:.5} N·s)"
    );
    assert!(stiff > 0.0 && stiff < 0.001, "120 Hz: {stiff} N·s");
    // At 120 Hz the floor is the error: its share of the support's impulse is the median
    // relative error, whatever the gait's support impulse (0.03–0.1 N·s at 0.8 m/s).
    let share = stiff / stiff_support;
    assert!(
        (stiff_relative - share).abs() < 0.2 * share,
        "120 Hz: median error {stiff_relative}, floor ÷ support {share}"
    );
    assert!(stiff < soft / 3.0, "60 Hz {soft}, 120 Hz {stiff} N·s");
}

/// A law that fails is `null` in the record with its reason, and the summary counts it.
#[test]
fn a_failing_law_leaves_null_and_the_summary_goes_on() {
    let s = scenario();
    let world = pinned_world(&s, Surface::Ground, 0.0);
    let posture = posture_of(&world, s.front);
    let mut state = SupportState::read(&world, s.front, &posture);
    state.state.velocity[5] = f64::NAN;
    let laws = WalkingLaws::at(
        &s.model,
        &state,
        Surface::Ground,
        (0.8, 0.8),
        (1e-4, 6e-4),
        0.0,
    );
    for (name, result) in &laws.laws {
        let reason = result
            .as_ref()
            .err()
            .unwrap_or_else(|| panic!("{name} resolves"));
        assert!(reason.contains("not finite"), "{reason}");
    }
    let failed = Laws {
        failed: vec![UNILATERAL.to_string()],
        ..Laws::default()
    };
    let json = serde_json::to_value(&failed).expect("serialises");
    assert!(json[UNILATERAL].is_null(), "{json}");
    // Records whose walking laws failed: the summary counts them and still has its sites.
    let mut records = ground_walk().strikes.clone();
    for r in &mut records {
        r.walking_vectors.clear();
    }
    let c = SettledCrossCheck::of(&records);
    let a = &c.laws[UNILATERAL];
    assert_eq!((a.strikes, a.failed), (0, c.strikes));
    assert!(c.laws[Law::Engine.name()].strikes == c.strikes);
}

/// A joint is at a stop within the tolerance and only when not moving away from it.
#[test]
fn stops_need_the_joint_there_and_not_leaving() {
    let range = [-0.1, 2.0];
    assert!(stop_of(-0.1, 0.0, range).is_some());
    assert!(stop_of(-0.1005, -1.0, range).is_some());
    assert!(stop_of(-0.1, 0.5, range).is_none(), "leaving its stop");
    assert!(stop_of(-0.09, 0.0, range).is_none(), "0.6° off");
    assert!(stop_of(2.0, 0.1, range).is_some());
    assert!(stop_of(1.0, 0.0, range).is_none());
}

/// Prints docs/engine.md's "Every joint in walks" tables from the `run.json` files of the runs
/// under `$WALK_RUNS` (default `output/walks`): `ground_0.8`, …, `belt_inertial_200_1.2`.
#[test]
#[ignore]
fn print_walk_tables() {
    let dir = std::env::var("WALK_RUNS").unwrap_or_else(|_| "output/walks".into());
    let runs = [
        "ground_0.8",
        "ground_1.2",
        "ground_1.6",
        "belt_kinematic_0.8",
        "belt_kinematic_1.2",
        "belt_kinematic_1.6",
        "belt_inertial_20_1.2",
        "belt_inertial_200_1.2",
    ];
    let read = |run: &str| -> serde_json::Value {
        let file = Path::new(&dir).join(run).join("run.json");
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file:?}: {e}"));
        serde_json::from_str(&text).expect("run.json parses")
    };
    let all: Vec<serde_json::Value> = runs.iter().map(|r| read(r)).collect();
    let pct = |v: &serde_json::Value| {
        v.as_f64()
            .map_or("–".into(), |x| format!("{:.0} %", 100.0 * x))
    };
    println!("| site | {} |", runs.join(" | "));
    println!("|---|{}", "---|".repeat(runs.len()));
    let c = |r: &serde_json::Value| r["settled_cross_check"]["laws"][UNILATERAL].clone();
    let row = |name: &str, f: &dyn Fn(&serde_json::Value) -> String| {
        let cells: Vec<String> = all.iter().map(|r| f(&c(r))).collect();
        println!("| {name} | {} |", cells.join(" | "));
    };
    row("strikes", &|a| a["strikes"].to_string());
    row("heel (2 %)", &|a| pct(&a["heel_within_2_percent_fraction"]));
    for j in JOINTS {
        row(j, &|a| pct(&a["internal_within_5_percent_fraction"][j]));
    }
    for law in [UNILATERAL, UNILATERAL_RIGID] {
        let support: Vec<String> = all
            .iter()
            .map(|r| r["settled_cross_check"]["laws"][law]["support"].to_string())
            .collect();
        println!("{law} support: {}", support.join(" | "));
    }
    // Treadmill ÷ ground at 1.2 m/s.
    let ground = &all[1];
    println!(
        "\n| ratio at 1.2 m/s | site | engine law | unilateral | unilateral_rigid | engine (clean) |"
    );
    println!("|---|---|---|---|---|---|");
    for (k, name) in [(4, "driven belt"), (6, "20 kg belt"), (7, "200 kg belt")] {
        for site in ["front_heel", "support_knee", "support_ankle"] {
            let m = |r: &serde_json::Value, law: Option<&str>| {
                let c = &r["settled_cross_check"];
                match law {
                    Some(l) => c["laws"][l]["impulse_median_n_s"][site].as_f64(),
                    None => c["engine_impulse_median_n_s"][site].as_f64(),
                }
                .unwrap_or(f64::NAN)
            };
            let ratio = |law| format!("{:.3}", m(&all[k], law) / m(ground, law));
            println!(
                "| {name} ÷ ground | {site} | {} | {} | {} | {} |",
                ratio(Some("engine")),
                ratio(Some(UNILATERAL)),
                ratio(Some(UNILATERAL_RIGID)),
                ratio(None)
            );
        }
    }
}

/// The main job's every-joint table reads a run's `run.json` and lists a run without one.
#[test]
fn every_joint_table_reads_run_json() {
    let dir = std::env::temp_dir().join(format!("walk_unilateral_table_{}", std::process::id()));
    let run = dir.join("ground");
    std::fs::create_dir_all(&run).expect("folder");
    let summary = &ground_walk().summary;
    std::fs::write(
        run.join("run.json"),
        serde_json::to_string(summary).expect("serialises"),
    )
    .expect("writes");
    let runs = [
        ("ground".to_string(), run.clone()),
        ("missing".to_string(), dir.join("missing")),
    ];
    let table = heelstrike::report::walks_every_joint(&runs);
    let a = &summary.settled_cross_check.laws[UNILATERAL];
    let line = table
        .lines()
        .find(|l| l.starts_with("ground"))
        .expect("a line");
    let share = format!(
        "{:.0}",
        100.0 * a.internal_within_5_percent_fraction["support_knee"]
    );
    assert!(line.contains(&format!("/{share}/")), "{line}");
    assert!(
        table
            .lines()
            .any(|l| l.starts_with("missing") && l.contains("no settled"))
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// In walks the engine's support ball is not at rest before a strike (it creeps, see
/// docs/engine.md) and the spheres touch off the model points. The pinned law on the engine's
/// own state at the model points differs from the record's `engine` law (the same points, the
/// ball taken at rest) only through the creep: under 0.1 % at the heel (measured 0.05 %); at
/// the touching points it differs by the points (about 1 %, the `engine` law's misfit to the
/// engine in walks). Both are printed.
#[test]
fn pinned_support_in_walks_differs_by_the_creep() {
    let args = WalkArgs::default_walk(Surface::Ground, 6.0, 1.2);
    let o = walk_options(&args).expect("options");
    let (outcome, forks) = heelstrike::sim::walk::walk_forks(&o).expect("walks");
    let (mut raw, mut touching) = (Vec::new(), Vec::new());
    for f in &forks {
        let record = &outcome.strikes[f.index];
        let posture = posture_of(&f.before, f.front);
        let s = SupportState::read(&f.before, f.front, &posture);
        let law = &record.laws[Law::Engine.name()];
        let engine_heel = Vector2::new(law.external[0], law.external[1]);
        for (points, out) in [(false, &mut raw), (true, &mut touching)] {
            let (heel, ball) = match points {
                true => (s.points_local[0][0], s.points_local[1][1]),
                false => (o.model.heel_local(), o.model.ball_local()),
            };
            let contacts = [
                Contact::unilateral(Role::FrontFoot, heel, o.friction, o.restitution, true),
                Contact::pinned(Role::SupportFoot, ball),
            ];
            let input = LawInput {
                contacts: contacts.to_vec(),
                names: Vec::new(),
                limits: Vec::new(),
                options: heelstrike::impulse::unilateral::Options::on(o.surface),
            };
            let r = input.evaluate(&o.model, &s.state).expect("resolves");
            out.push(relative(r.contacts()[0].impulse, engine_heel));
        }
    }
    raw.sort_by(f64::total_cmp);
    touching.sort_by(f64::total_cmp);
    let med = |v: &[f64]| 100.0 * v[v.len() / 2];
    println!(
        "pinned law on the engine's state vs the record's engine law, heel: model points median \
         {:.3} % (max {:.3} %), touching points median {:.3} % (max {:.3} %), {} strikes",
        med(&raw),
        100.0 * raw[raw.len() - 1],
        med(&touching),
        100.0 * touching[touching.len() - 1],
        raw.len()
    );
    assert!(raw.len() >= 3 && touching.iter().all(|e| e.is_finite()));
    assert!(raw[raw.len() - 1] < 1e-3, "the creep's share: {raw:?}");
}

/// The heel errors against the `engine` law of a 6 s ground walk at 1.2 m/s, right strikes and
/// left strikes, each sorted; and at every strike, the distance of both feet's touching points
/// from where a sphere centred `r` above its model point on the sole touches at the foot's
/// angle θ, (−r·sin θ, r·(1 − cos θ)) from the model point, m.
fn heel_errors_by_side(step: StepSettings) -> ([Vec<f64>; 2], Vec<f64>) {
    let args = WalkArgs {
        step,
        ..WalkArgs::default_walk(Surface::Ground, 6.0, 1.2)
    };
    let o = walk_options(&args).expect("options");
    let r = o.engine().contact_radius_m;
    let (outcome, forks) = heelstrike::sim::walk::walk_forks(&o).expect("walks");
    let (mut by_side, mut off_sole) = ([Vec::new(), Vec::new()], Vec::new());
    for f in &forks {
        let record = &outcome.strikes[f.index];
        by_side[usize::from(f.front == Side::Left)].push(record.engine_law_error);
        let s = SupportState::read(&f.before, f.front, &posture_of(&f.before, f.front));
        let feet = [
            (f.front, s.points_local[0][0], o.model.heel_local()),
            (f.front.other(), s.points_local[1][1], o.model.ball_local()),
        ];
        for (side, touching, model_point) in feet {
            let theta = f.before.segment_angle(SegmentId::Foot(side));
            let on_sole = model_point + r * Vector2::new(-theta.sin(), 1.0 - theta.cos());
            off_sole.push((touching - on_sole).norm());
        }
    }
    by_side.iter_mut().for_each(|v| v.sort_by(f64::total_cmp));
    (by_side, off_sole)
}

/// The walks' contact spheres sit on the sole: at every strike both feet touch where a sphere
/// centred on the sole does at the foot's angle, and left and right strikes are as far from the
/// `engine` law (which puts the contacts at the model points) as each other. Centred as the
/// start placement had each foot (the rule until 2026-12-24) the feet touch at different
/// points, and the left strikes were the farther.
#[test]
fn both_feet_touch_alike_with_the_spheres_on_the_sole() {
    let med = |v: &Vec<f64>| 100.0 * v[v.len() / 2];
    let ([right, left], off_sole) = heel_errors_by_side(StepSettings::DEFAULT);
    println!(
        "spheres on the sole: heel error median right {:.3} %, left {:.3} % ({} and {} strikes)",
        med(&right),
        med(&left),
        right.len(),
        left.len()
    );
    assert!(right.len() >= 4 && left.len() >= 4);
    assert!(off_sole.iter().all(|d| *d < 1e-9), "{off_sole:?}");
    assert!((med(&right) - med(&left)).abs() < 0.2, "{right:?} {left:?}");
    let legacy = StepSettings {
        spheres_at_start_placement: true,
        ..StepSettings::DEFAULT
    };
    let ([right, left], off_sole) = heel_errors_by_side(legacy);
    println!(
        "spheres at the start placement: heel error median right {:.3} %, left {:.3} %",
        med(&right),
        med(&left)
    );
    assert!(off_sole.iter().any(|d| *d > 1e-5), "{off_sole:?}");
    assert!(med(&left) - med(&right) > 0.5, "{right:?} {left:?}");
}

/// A strike outside 2 % of the `engine` law while the engine follows the `unilateral` law is
/// named by what that law did with the support. On the spheres of the start placement the
/// tenth search's best (`gaits/tune/swing_ramp_best.toml`) at e = 0 has every left strike
/// outside (2.07 % against the right's 0.48 % over 20 s), the support held: the cause is the
/// contact points. On the sole the same walk has none outside.
#[test]
fn strikes_off_by_their_contact_points_are_named_so() {
    let walk_with = |spheres_at_start_placement: bool| {
        let args = WalkArgs {
            gait: Path::new("gaits/tune/swing_ramp_best.toml"),
            restitution: Some(0.0),
            step: StepSettings {
                spheres_at_start_placement,
                ..StepSettings::DEFAULT
            },
            ..WalkArgs::default_walk(Surface::Ground, 8.0, 1.2)
        };
        walk(&walk_options(&args).expect("options"), None).expect("walks")
    };
    let legacy = walk_with(true);
    let outside = &legacy.summary.strikes_outside_2_percent;
    println!(
        "spheres at the start placement: {} of {} strikes outside 2 %",
        outside.len(),
        legacy.summary.strikes
    );
    assert!(outside.len() >= 3, "{outside:?}");
    for d in outside {
        assert_eq!(d.foot, Side::Left, "{d:?}");
        assert!(d.cause.starts_with("the contact points"), "{d:?}");
    }
    let sole = walk_with(false);
    assert_eq!(
        sole.summary.strikes_within_2_percent, sole.summary.strikes,
        "{:?}",
        sole.summary.strikes_outside_2_percent
    );
}
