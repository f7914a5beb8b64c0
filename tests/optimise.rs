//! The heel-strike optimiser (`heelstrike optimise`, docs/optimise.md), by what an optimum must
//! satisfy: no worse than the best of 10 000 random feasible postures in the same bounds (fixed
//! seed), its Karush–Kuhn–Tucker conditions (projected gradient below 1e-6 relative,
//! multipliers ≥ 0) and no better feasible point in a small box around it, invariance to the
//! weights' scale and to the frame of a driven belt, the walker's fit reproducing the scenario,
//! agreement of the objective with the dynamic-size reference closed form, the subjects' plate
//! strikes never below their optimum, the output contract and every bad input named.

use heelstrike::impulse::{ImpactSystem, Site, evaluate_law_reference};
use heelstrike::jobs::optimise::{OptimiseOptions, on_surface, problem_of};
use heelstrike::optimise::problem::site_index;
use heelstrike::optimise::subjects::beside_trials;
use heelstrike::optimise::{Keep, Measure, Problem, SearchResult, SearchSettings, search};
use heelstrike::scenario::{Scenario, SurfaceKind};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn options(args: &[&str]) -> OptimiseOptions {
    use clap::Parser;
    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        options: OptimiseOptions,
    }
    let mut argv = vec!["optimise"];
    argv.extend_from_slice(args);
    Cli::try_parse_from(argv).expect("options parse").options
}

fn problem(args: &[&str]) -> Problem {
    let o = options(args);
    let scenario = Scenario::load(&repo(&o.scenario.display().to_string())).expect("scenario");
    problem_of(&o, scenario).expect("problem")
}

fn optimum(p: &Problem) -> SearchResult {
    search(p, &SearchSettings::default()).expect("a feasible optimum")
}

/// The problems the tests run: the default, the eq (25) measure, the walker at a held speed
/// minimising the support knee, and six varied angles.
const CASES: [&[&str]; 4] = [
    &[],
    &["--measure", "measure"],
    &["--keep", "walking_speed", "--minimise", "support_knee"],
    &[
        "--vary",
        "trunk_lean,front_hip,front_knee,front_ankle,support_hip,support_knee",
    ],
];

fn uniform(rng: &mut Xoshiro256PlusPlus, [lo, hi]: [f64; 2]) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    lo + u * (hi - lo)
}

/// The best of `count` random feasible postures (free angles uniform in the bounds, the solved
/// angle closing the heel) and how many draws it took.
fn best_random(p: &Problem, count: usize, seed: u64) -> (f64, usize) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let bounds = p.free_bounds();
    let (mut best, mut feasible, mut draws) = (f64::INFINITY, 0, 0);
    while feasible < count {
        draws += 1;
        assert!(
            draws < 100 * count,
            "too few feasible postures in the bounds"
        );
        let x: Vec<f64> = bounds.iter().map(|&b| uniform(&mut rng, b)).collect();
        if let Ok((_, v)) = p.feasible_value(&x) {
            feasible += 1;
            best = best.min(v);
        }
    }
    (best, draws)
}

#[test]
fn no_worse_than_the_best_of_ten_thousand_random_feasible_postures() {
    for args in CASES {
        let p = problem(args);
        let r = optimum(&p);
        let (best, draws) = best_random(&p, 10_000, 2008);
        assert!(
            r.value <= best,
            "{args:?}: optimum {} above the best random {best} ({draws} draws)",
            r.value
        );
    }
}

#[test]
fn first_order_conditions_and_no_better_point_nearby() {
    for args in CASES {
        let p = problem(args);
        let r = optimum(&p);
        let fo = &r.first_order;
        assert!(
            fo.projected_relative < 1e-6,
            "{args:?}: projected gradient {}",
            fo.projected_relative
        );
        for (name, lambda) in &fo.constraints {
            assert!(*lambda >= 0.0, "{args:?}: multiplier of {name} is {lambda}");
        }
        // Second route: no feasible point within 1e-3 rad of the optimum is lower. A first-order
        // stationary point polished to 1e-11 relative can gain at most ~1e-14 over such a box.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(16);
        let bounds = p.free_bounds();
        let mut tried = 0;
        for _ in 0..4000 {
            let x: Vec<f64> = r
                .x
                .iter()
                .zip(&bounds)
                .map(|(&c, &[lo, hi])| uniform(&mut rng, [(c - 1e-3).max(lo), (c + 1e-3).min(hi)]))
                .collect();
            if let Ok((_, v)) = p.feasible_value(&x) {
                tried += 1;
                assert!(
                    v >= r.value * (1.0 - 1e-10),
                    "{args:?}: {v} below the optimum {} at {x:?}",
                    r.value
                );
            }
        }
        assert!(
            tried > 100,
            "{args:?}: only {tried} feasible points near the optimum"
        );
    }
}

#[test]
fn the_seed_reproduces_the_optimum_and_the_weights_scale_it() {
    let p = problem(&[]);
    let (a, b) = (optimum(&p), optimum(&p));
    assert_eq!(a.x, b.x);
    assert_eq!(a.value, b.value);
    let mut doubled = p.clone();
    for (_, w) in &mut doubled.objective.sites {
        *w *= 2.0;
    }
    let d = optimum(&doubled);
    assert!((d.value - 2.0 * a.value).abs() <= 1e-12 * a.value);
    for (x, y) in d.x.iter().zip(&a.x) {
        assert!(
            (x - y).abs() < 1e-9,
            "weights ×2 moved the optimum: {x} vs {y}"
        );
    }
}

#[test]
fn a_driven_belt_at_the_grounds_restitution_has_the_grounds_optimum() {
    // A kinematic belt only moves the frame: with the same heel velocity relative to the surface
    // and the same e, the closed form and hence the optimum are the ground's.
    let o = options(&[]);
    let ground = Scenario::load(&repo("gaits/paper_ground.toml")).expect("scenario");
    let mut belt = on_surface(&ground, SurfaceKind::BeltKinematic, 20.0);
    belt.restitution = ground.restitution;
    let (g, b) = (
        optimum(&problem_of(&o, ground).expect("problem")),
        optimum(&problem_of(&o, belt).expect("problem")),
    );
    assert!((g.value - b.value).abs() <= 1e-12 * g.value);
    for (x, y) in g.x.iter().zip(&b.x) {
        assert!((x - y).abs() < 1e-9);
    }
}

#[test]
fn the_walker_reproduces_the_scenarios_heel_velocity_at_its_posture() {
    let p = problem(&["--keep", "walking_speed"]);
    let Keep::WalkingSpeed { speed_m_per_s, .. } = p.keep else {
        panic!("walking speed expected");
    };
    assert!(speed_m_per_s > 0.0);
    let v = p.relative_heel_velocity(&p.scenario.posture);
    let given = p.scenario.relative_heel_velocity();
    assert!((v - given).norm() < 1e-12, "{v:?} vs {given:?}");
}

#[test]
fn the_objective_equals_the_reference_closed_form_at_the_optimum() {
    for args in [&[][..], &["--law", "paper"], &["--law", "coulomb"]] {
        let p = problem(args);
        let r = optimum(&p);
        let s = p.scenario_at(&r.posture);
        let system = ImpactSystem::reference(&s.model, &r.posture, s.surface);
        let out = evaluate_law_reference(
            &system,
            p.objective.law,
            s.relative_heel_velocity(),
            s.restitution,
            s.friction,
        );
        let value: f64 = p
            .objective
            .sites
            .iter()
            .map(|&(site, w)| {
                w * match site.joint_index() {
                    None => out.external.vector.norm(),
                    Some(k) => out.internal[k].norm(),
                }
            })
            .sum();
        assert!(
            (value - r.value).abs() <= 1e-12 * r.value,
            "{args:?}: reference {value} vs {}",
            r.value
        );
        assert_eq!(p.objective.measure, Measure::Impulse);
        let sites = p.site_values(&r.posture);
        assert!((sites[site_index(Site::FrontHeel)] - out.external.vector.norm()).abs() < 1e-12);
    }
}

#[test]
fn measured_subjects_are_never_below_their_optimum() {
    let p = problem(&[]);
    let files: Vec<PathBuf> = ["Walk1.c3d", "gait-pig.c3d", "gait-raw.c3d"]
        .iter()
        .map(|f| repo(&format!("gaits/trials/{f}")))
        .collect();
    let report = beside_trials(&p, &files, &SearchSettings::default()).expect("trials");
    assert_eq!(report.strikes.len(), 6, "skipped: {:?}", report.skipped);
    for s in &report.strikes {
        assert!(s.projected_gradient_relative < 1e-6, "{s:?}");
        if s.outside_bounds.is_empty() {
            assert!(s.subject_value >= s.optimum_value, "{s:?}");
        }
    }
}

fn heelstrike(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("run heelstrike");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (out.status.code().unwrap_or(-1), err)
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-optimise-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join(name);
    std::fs::write(&file, text).expect("write");
    file
}

fn bounds_with(from: &str, to: &str, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo("gaits/strike_bounds.toml")).expect("bounds");
    assert_eq!(text.matches(from).count(), 1, "{from}");
    temp_file(name, &text.replacen(from, to, 1))
}

#[test]
fn bad_input_is_named() {
    let out = std::env::temp_dir().join(format!("heelstrike-optimise-out-{}", std::process::id()));
    let out = out.display().to_string();
    let wide = bounds_with(
        "front_knee_deg = [-5.0, 14.0]",
        "front_knee_deg = [-30.0, 14.0]",
        "wide.toml",
    );
    let narrow = bounds_with(
        "front_hip_deg = [9.3, 29.3]",
        "front_hip_deg = [-15.0, -14.0]",
        "empty.toml",
    );
    let approach = bounds_with(
        "heel_approach_m_per_s = [0.05, 0.30]",
        "heel_approach_m_per_s = [0.3, 0.05]",
        "approach.toml",
    );
    let cases: [(Vec<&str>, &[&str]); 6] = [
        (
            vec!["--bounds", wide.to_str().unwrap()],
            &["wide.toml", "bounds.front_knee_deg", "-30", "joint range"],
        ),
        (
            vec!["--vary", "front_hip,front_knee,front_hip"],
            &["vary", "front_hip", "named twice"],
        ),
        (
            vec!["--minimise", "front_elbow"],
            &["minimise", "front_elbow", "not a site"],
        ),
        (
            vec!["--vary", "front_wrist"],
            &["vary", "front_wrist", "not an angle"],
        ),
        (
            vec!["--bounds", narrow.to_str().unwrap()],
            &["empty.toml", "no feasible posture"],
        ),
        (
            vec!["--bounds", approach.to_str().unwrap()],
            &["approach.toml", "heel_approach_m_per_s", "[0.3, 0.05]"],
        ),
    ];
    for (args, parts) in cases {
        let mut argv = vec!["optimise", "--out", out.as_str()];
        argv.extend(args.iter().copied());
        let (code, err) = heelstrike(&argv);
        assert_ne!(code, 0, "{argv:?} succeeded");
        for part in parts {
            assert!(err.contains(part), "{argv:?}: `{part}` not in:\n{err}");
        }
    }
}

#[test]
fn optimum_json_holds_the_contract() {
    let dir = std::env::temp_dir().join(format!("heelstrike-optimise-json-{}", std::process::id()));
    let dir_s = dir.display().to_string();
    let (code, err) = heelstrike(&["optimise", "--surfaces", "--out", &dir_s]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("optimum.json")).expect("json"))
            .expect("parse");
    for key in ["sites", "law", "measure"] {
        assert!(doc["objective"].get(key).is_some(), "objective.{key}");
    }
    for angle in [
        "trunk_lean_deg",
        "front_hip_deg",
        "front_knee_deg",
        "front_ankle_deg",
    ] {
        let b = doc["bounds_deg"][angle].as_array().expect(angle);
        assert!(b[0].as_f64() < b[1].as_f64());
    }
    for which in ["start", "optimum"] {
        assert_eq!(doc[which]["posture_deg"].as_object().expect(which).len(), 7);
        assert!(doc[which]["value"].as_f64().is_some());
    }
    assert!(doc["optimum"]["value"].as_f64() <= doc["start"]["value"].as_f64());
    assert!(
        doc["command"]
            .as_str()
            .expect("command")
            .contains("--seed 16")
    );
    // The analysis is the `impulse --json` document of the optimal strike.
    let alone: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("optimum_impulse.json")).expect("analysis"),
    )
    .expect("parse");
    assert_eq!(doc["analysis"], alone);
    let surfaces: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("surfaces.json")).expect("json"))
            .expect("parse");
    for kind in ["ground", "belt_kinematic", "belt_inertial"] {
        assert!(
            surfaces[kind]["projected_gradient_relative"].as_f64() < Some(1e-6),
            "{kind}"
        );
    }
    for figure in ["optimise_contour.png", "optimise_sticks.png"] {
        assert!(dir.join(figure).is_file(), "{figure}");
    }
}
