//! `heelstrike tune`: a bad recipe is an error naming the file, the field and the value (and a
//! non-zero exit, no panic); each objective term is zero when its target is met and grows as the
//! walk moves away from it; a tiny seeded search gives the same best parameters with 1 and 2
//! threads and writes the command that made it into the best gait's header.

use heelstrike::error::Error;
use heelstrike::gait::Gait;
use heelstrike::gait::path::GaitValue;
use heelstrike::jobs::tune::{TuneOptions, tune};
use heelstrike::sim::setup::StepSettings;
use heelstrike::tune::Recipe;
use heelstrike::tune::objective::{MISSING, Observed, human_cadence, term};
use heelstrike::tune::recipe::TuneScenario;
use heelstrike::tune::target::{Target, TargetKind};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-tune-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A recipe of two parameters, one 2 s scenario and three targets; `edit` changes its text.
fn recipe_text(edit: &dyn Fn(String) -> String) -> String {
    edit(
        r#"description = "test"
[search]
population = 4
generations = 2
sigma = 0.2

[[parameters]]
path = "states.early_s"
min = 0.22
max = 0.36

[[parameters]]
path = "gains.ankle.kd"
min = 20.0
max = 40.0

[[scenarios]]
surface = "ground"
speed_m_per_s = 1.2
duration_s = 2.0

[targets]
speed = { weight = 1.0 }
cadence = { weight = 2.0 }
fall = { weight = 100.0 }
"#
        .to_string(),
    )
}

/// The gait the test recipe loads against and searches from: the default of fc2214d, whose
/// `states.early_s` and `gains.ankle.kd` are plain values (today's default gives both over speed,
/// so a recipe frees their table points instead).
const TEST_GAIT: &str = "gaits/tune/knee_1p4_start.toml";

fn start() -> Gait {
    Gait::load(Path::new(TEST_GAIT)).unwrap()
}

/// Loads the edited recipe; returns the error's field, value and file.
fn load_error(name: &str, edit: &dyn Fn(String) -> String) -> (String, String, Error) {
    let dir = temp(name);
    let file = dir.join("recipe.toml");
    std::fs::write(&file, recipe_text(edit)).unwrap();
    let e = Recipe::load(&file, &start()).expect_err(name);
    let text = e.to_string();
    assert!(text.contains(&file.display().to_string()), "{name}: {text}");
    match &e {
        Error::Invalid { field, value, .. } => (field.clone(), value.clone(), e),
        other => panic!("{name}: not an Invalid error: {other}"),
    }
}

#[test]
fn the_test_recipe_itself_loads() {
    let dir = temp("good");
    let file = dir.join("recipe.toml");
    std::fs::write(&file, recipe_text(&|s| s)).unwrap();
    let r = Recipe::load(&file, &start()).unwrap();
    assert_eq!(r.parameters.len(), 2);
    assert_eq!(r.targets.len(), 3);
    assert_eq!(r.scenarios[0].step_name, "default");
}

/// The second stage's recipe walks Winter bodies of 1.50 to 2.00 m besides the paper's body.
#[test]
fn the_any_body_recipe_spans_the_heights() {
    let start = Gait::load(Path::new("gaits/tune/any_body_start.toml")).unwrap();
    assert!(start.body.is_some() && start.states.by_speed.is_some());
    let r = Recipe::load(Path::new("gaits/tune/any_body.toml"), &start).unwrap();
    let heights: Vec<f64> = r
        .scenarios
        .iter()
        .filter_map(|s| s.body.map(|b| b.height_m))
        .collect();
    let (lo, hi) = heights
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &h| (a.min(h), b.max(h)));
    assert!(heights.len() >= 3 && lo <= 1.5 && hi >= 2.0, "{heights:?}");
    assert!(r.scenarios.iter().any(|s| s.body.is_none()));
    assert!(
        r.scenarios
            .iter()
            .any(|s| s.label().contains("winter 1.5 m"))
    );
}

/// The double-support stages load against their starts (each start's value inside every
/// bound), score the torques after the start-up, and free the push-off phase.
#[test]
fn the_double_support_recipes_load_against_their_starts() {
    for (recipe, start) in [
        (
            "gaits/tune/double_support.toml",
            "gaits/tune/double_support_start.toml",
        ),
        (
            "gaits/tune/symmetric.toml",
            "gaits/tune/double_support_best.toml",
        ),
        (
            "gaits/tune/stiff_contact.toml",
            "gaits/tune/symmetric_best.toml",
        ),
    ] {
        let start = Gait::load(Path::new(start)).unwrap();
        assert!(start.states.push_off_s > 0.0 && start.states.push_off.is_some());
        let r = Recipe::load(Path::new(recipe), &start).unwrap();
        let kinds: Vec<TargetKind> = r.targets.iter().map(|t| t.kind).collect();
        assert!(kinds.contains(&TargetKind::SettledTorque), "{recipe}");
        assert!(!kinds.contains(&TargetKind::Torque), "{recipe}");
        assert!(
            r.parameters.iter().any(|p| p.path == "states.push_off_s"),
            "{recipe}"
        );
    }
}

/// The first-peak stages (the thirty-second and thirty-third) and the torque stage (the
/// thirty-fourth) load against their start, which is the twenty-ninth's best with today's
/// `[start]`, and free only the points of one speed: 1.0 m/s (index 1), 1.6 m/s (index 4).
#[test]
fn the_first_peak_and_torque_recipes_load_against_their_start() {
    let start = load("gaits/tune/first_peak_1p0_start.toml");
    let mut best = load("gaits/tune/swing_plantarflex2_best.toml");
    let mut copy = start.clone();
    (copy.start, best.start) = (None, None);
    best.description.clone_from(&copy.description);
    assert_eq!(copy, best, "the twenty-ninth's best but for [start]");
    let band = start.start.expect("a [start]");
    assert_eq!((band.speeds_m_per_s, band.ramp_s), ([0.9, 1.05], 2.0));
    for (recipe, point) in [
        ("gaits/tune/first_peak_1p0.toml", "[1][1]"),
        ("gaits/tune/first_peak_1p0b.toml", "[1][1]"),
        ("gaits/tune/torque_1p6.toml", "[4][1]"),
    ] {
        let r = Recipe::load(Path::new(recipe), &start).unwrap();
        assert_eq!(r.parameters.len(), 16, "{recipe}");
        for p in &r.parameters {
            assert!(p.path.ends_with(point), "{recipe}: {}", p.path);
        }
    }
}

/// The speed-table stages (the seventeenth and eighteenth) start from the stage before's best
/// with a point added to each table at the value the table gave there: at every speed the
/// start walks as that best did, and every value but the tables is the same.
#[test]
fn a_table_point_added_at_the_tables_value_changes_no_speed() {
    for (before, start, added) in [
        (
            "gaits/tune/stance_ankle_best.toml",
            "gaits/tune/fast_tables_start.toml",
            1.4,
        ),
        (
            "gaits/tune/fast_tables_best.toml",
            "gaits/tune/slow_tables_start.toml",
            1.0,
        ),
    ] {
        let mut a = Gait::load(Path::new(before)).unwrap();
        let mut b = Gait::load(Path::new(start)).unwrap();
        let (ta, tb) = (
            a.states.by_speed.take().unwrap(),
            b.states.by_speed.take().unwrap(),
        );
        for table in [&tb.time_scale, &tb.swing_hip_offset_deg] {
            assert!(
                table.as_ref().unwrap().iter().any(|p| p[0] == added),
                "{start}"
            );
        }
        for k in 0..=24 {
            let v = 0.6 + 0.05 * k as f64;
            let (ka, ha) = ta.at(v);
            let (kb, hb) = tb.at(v);
            assert!(
                (ka - kb).abs() < 1e-12 && (ha - hb).abs() < 1e-12,
                "{start} at {v}"
            );
        }
        b.description = a.description.clone();
        assert_eq!(a, b, "{start}");
    }
}

/// 0.50, 0.55, …, 1.90 m/s, each the double nearest its decimal (as `--speed` parses it).
fn speeds() -> impl Iterator<Item = f64> {
    (0..=28).map(|k| (50 + 5 * k) as f64 / 100.0)
}

/// The twenty-first search's start is the default of the time (the eighteenth search's best)
/// with seven fields given over speed: at and beyond 1.0 and 1.4 m/s a walk's gait is that
/// default's, to the bit; at 1.2 m/s only the two points set by hand differ.
#[test]
fn the_winter_tables_start_is_the_default_away_from_1_2_m_per_s() {
    let default = load("gaits/tune/slow_tables_best.toml");
    let start = load("gaits/tune/winter_tables_start.toml");
    assert_eq!(start.states.by_speed.as_ref().unwrap().fields.len(), 7);
    for v in speeds().filter(|&v| v <= 1.0 + 1e-9 || v >= 1.4 - 1e-9) {
        assert_eq!(walked(&start, v), walked(&default, v), "at {v} m/s");
    }
    let mut at_1p2 = walked(&start, 1.2);
    assert_eq!(at_1p2.states.early.swing_hip_deg, 19.0);
    assert_eq!(at_1p2.states.push_off_s, 0.05);
    at_1p2.states.early.swing_hip_deg = default.states.early.swing_hip_deg;
    at_1p2.states.push_off_s = default.states.push_off_s;
    assert_eq!(at_1p2, walked(&default, 1.2));
}

/// The twenty-eighth search's start is the default of its day (the twenty-seventh search's
/// best with a `[start]`) with five more fields given over speed at their values: at and beyond
/// 1.0 and 1.4 m/s a walk's gait is that default's, to the bit; at 1.2 m/s only the three
/// swing-ankle points set by hand differ.
#[test]
fn the_swing_plantarflex_start_is_the_default_away_from_1_2_m_per_s() {
    let start = load("gaits/tune/swing_plantarflex_start.toml");
    let mut default = load("gaits/tune/walks_1p0_best.toml");
    default.start = start.start;
    assert_eq!(start.start.unwrap().speeds_m_per_s, [0.9, 1.2]);
    let fields = |g: &Gait| g.states.by_speed.as_ref().unwrap().fields.len();
    assert_eq!(fields(&start), fields(&default) + 5);
    for v in speeds().filter(|&v| v <= 1.0 + 1e-9 || v >= 1.4 - 1e-9) {
        assert_eq!(walked(&start, v), walked(&default, v), "at {v} m/s");
    }
    let mut at_1p2 = walked(&start, 1.2);
    let set_by_hand = [(0, -20.0), (1, -16.0), (2, -4.0)];
    let curve = &mut at_1p2.states.curves.as_mut().unwrap().swing_ankle_deg;
    // The default's swing-ankle curve as written; its lift-off point's table holds the same
    // value at 1.2 m/s.
    let default_curve = default
        .states
        .curves
        .as_ref()
        .unwrap()
        .swing_ankle_deg
        .as_ref();
    for (k, value) in set_by_hand {
        let point = &mut curve.as_mut().unwrap()[k];
        assert_eq!(point[1], value);
        point[1] = default_curve.unwrap()[k][1];
    }
    assert_eq!(at_1p2, walked(&default, 1.2));
}

/// The thirtieth search's start is the twenty-ninth search's best (its start band ending at
/// 1.1 m/s, as it was tried as a default) with the 1.4 m/s point of each table set to the
/// table's 1.2 m/s value: at and below 1.2 m/s and at and above 1.6 m/s a walk's gait is that
/// gait's, to the bit, and at 1.4 m/s it is its gait of 1.2 m/s.
#[test]
fn the_1_4_m_per_s_start_walks_the_gait_of_1_2_m_per_s_there() {
    let start = load("gaits/tune/swing_plantarflex_1p4_start.toml");
    // Made from the twenty-ninth search's best with its start band ending at 1.1 m/s.
    let mut default = load("gaits/tune/swing_plantarflex2_best.toml");
    assert_eq!(start.start.unwrap().speeds_m_per_s, [0.9, 1.1]);
    default.start = start.start;
    for v in speeds().filter(|&v| v <= 1.2 + 1e-9 || v >= 1.6 - 1e-9) {
        assert_eq!(walked(&start, v), walked(&default, v), "at {v} m/s");
    }
    assert_eq!(walked(&start, 1.4), walked(&default, 1.2));
    assert_ne!(walked(&start, 1.4), walked(&default, 1.4));
}

/// The gait a walk at `v` runs, without its description: its fields read at `v` (the field
/// tables dropped) and its speed tables one point each, their values at `v`. Two gaits walk
/// alike at `v` when these are equal.
fn walked(g: &Gait, v: f64) -> Gait {
    let mut g = g.at_speed(v).unwrap();
    g.description.clear();
    let tables = g.states.by_speed.as_mut().unwrap();
    let (k, hip_rad) = tables.at(v);
    tables.fields.clear();
    tables.time_scale = Some(vec![[1.0, k]]);
    tables.swing_hip_offset_deg = Some(vec![[1.0, hip_rad.to_degrees()]]);
    g
}

fn load(path: &str) -> Gait {
    Gait::load(Path::new(path)).unwrap()
}

/// Each search start made with field tables walks as the gait it was made from at every speed,
/// to the bit: the twenty-second's (four fields tabled at their values), the twenty-third to
/// twenty-fifth's (more fields, and for the twenty-fifth a point added to each table at the
/// value it holds) and the twenty-seventh's (0.8 and 1.0 m/s points added).
#[test]
fn field_table_starts_walk_as_the_gait_they_were_made_from() {
    let fields = |g: &Gait| g.states.by_speed.as_ref().unwrap().fields.len();
    for (start, from, added) in [
        ("fast_torque_start", "slow_tables_best", 4),
        ("fast_torque2_start", "fast_torque_best", 4),
        ("slow_fields_start", "fast_torque_best", 4),
        ("winter_1p4_start", "fast_torque_best", 5),
        ("walks_1p0_start", "walks_1p4_best", 0),
    ] {
        let (start, from) = (
            load(&format!("gaits/tune/{start}.toml")),
            load(&format!("gaits/tune/{from}.toml")),
        );
        assert_eq!(fields(&start), fields(&from) + added);
        for v in speeds() {
            assert_eq!(walked(&start, v), walked(&from, v), "at {v} m/s");
        }
    }
}

/// The thirty-fifth stage's recipe loads against its start, the default of fc2214d as it is
/// (the thirty-fourth's best with the thirty-first's 1.4 m/s points), and frees only 1.4 m/s
/// points (index 3).
#[test]
fn the_knee_recipe_loads_against_its_start() {
    let start = load("gaits/tune/knee_1p4_start.toml");
    let (torque, knee) = (
        load("gaits/tune/torque_1p6_best.toml"),
        load("gaits/tune/swing_plantarflex_1p4b_best.toml"),
    );
    let mut bare = start.clone();
    bare.start = None;
    for v in speeds().filter(|&v| v <= 1.2 + 1e-9) {
        assert_eq!(walked(&start, v), walked(&torque, v), "at {v} m/s");
    }
    let mut at_1_4 = knee.clone();
    at_1_4.start = None;
    assert_eq!(walked(&bare, 1.4), walked(&at_1_4, 1.4));
    let r = Recipe::load(Path::new("gaits/tune/knee_1p4.toml"), &start).unwrap();
    assert_eq!(r.parameters.len(), 15, "the thirty-first's fifteen");
    for p in &r.parameters {
        assert!(p.path.ends_with("[3][1]"), "{}", p.path);
    }
}

/// The thirty-sixth to thirty-eighth stages start from the default of fc2214d with its eight
/// PD gains given over speed at their values: it walks as that default at every speed, to the
/// bit, and each recipe frees the points of one speed only, the gains' among them. The
/// thirty-ninth's start is that one with the swing hip's ramp at 1.6 m/s set to 0.1 s.
#[test]
fn the_gains_start_walks_as_the_default_it_was_made_from() {
    let start = load("gaits/tune/gains_1p6_start.toml");
    let mut ramp = load("gaits/tune/ramp_1p6_start.toml");
    let tables = ramp.states.by_speed.as_mut().unwrap();
    assert_eq!(tables.fields[0].path, "states.swing_hip_ramp_s");
    assert_eq!(tables.fields[0].table[4], [1.6, 0.1]);
    tables.fields[0].table[4][1] = start.states.by_speed.as_ref().unwrap().fields[0].table[4][1];
    ramp.description.clone_from(&start.description);
    assert_eq!(ramp, start);
    let from = load("gaits/tune/knee_1p4_start.toml");
    let fields = |g: &Gait| g.states.by_speed.as_ref().unwrap().fields.len();
    assert_eq!(fields(&start), fields(&from) + 8);
    assert_eq!(start.start, from.start);
    // The thirty-sixth's best moved its points at 1.6 m/s only.
    let best = load("gaits/tune/gains_1p6_best.toml");
    for v in speeds() {
        assert_eq!(walked(&start, v), walked(&from, v), "at {v} m/s");
        if v <= 1.4 + 1e-9 {
            assert_eq!(walked(&best, v), walked(&start, v), "at {v} m/s");
        }
    }
    for (recipe, point, count) in [
        ("gains_1p6", "[4][1]", 10),
        ("slow_0p8", "[0][1]", 24),
        ("gains_1p2", "[2][1]", 23),
        ("ramp_1p6", "[4][1]", 24),
    ] {
        let file = format!("gaits/tune/{recipe}.toml");
        let r = Recipe::load(Path::new(&file), &start).unwrap();
        assert_eq!(r.parameters.len(), count, "{recipe}");
        for p in &r.parameters {
            assert!(p.path.ends_with(point), "{recipe}: {}", p.path);
        }
        let gains = (14..22).map(|k| format!("states.by_speed.fields[{k}].table{point}"));
        for g in gains {
            assert!(r.parameters.iter().any(|p| p.path == g), "{recipe}: {g}");
        }
    }
}

/// The gait a walk at `v` (up to 1.4 m/s, or from 1.6 m/s on) runs with the default of
/// e48ec1b: the default of fc2214d's, with the swing hip's ramp set by hand to 0.1 s and the
/// knee's gains the thirty-sixth search's best's from 1.6 m/s on (between 1.4 and 1.6 m/s the
/// tables interpolate the two).
fn default_of_e48ec1b(v: f64) -> Gait {
    let mut before = load("gaits/tune/knee_1p4_start.toml");
    before.start = None;
    let mut g = walked(&before, v);
    if v >= 1.6 - 1e-9 {
        g.states.swing_hip_ramp_s = 0.1;
        g.gains.knee = walked(&load("gaits/tune/gains_1p6_best.toml"), v)
            .gains
            .knee;
    }
    g
}

/// The fortieth and forty-first stages' start is the default of e48ec1b (it walks as that
/// gait up to 1.4 m/s and from 1.6 m/s on, its `[start]` that of fc2214d), and their recipes
/// free the 1.6 m/s points of the speed tables and of the sixteen fields only.
#[test]
fn the_fortieth_recipes_load_against_their_start() {
    let mut start = load("gaits/tune/torque_1p6b_start.toml");
    let band = start.start.take();
    assert_eq!(band, load("gaits/tune/knee_1p4_start.toml").start);
    for v in speeds().filter(|&v| v <= 1.4 + 1e-9 || v >= 1.6 - 1e-9) {
        assert_eq!(walked(&start, v), default_of_e48ec1b(v), "at {v} m/s");
    }
    start.start = band;
    for recipe in ["gaits/tune/torque_1p6b.toml", "gaits/tune/torque_1p6c.toml"] {
        let r = Recipe::load(Path::new(recipe), &start).unwrap();
        assert_eq!(r.parameters.len(), 18, "{recipe}");
        for p in &r.parameters {
            assert!(p.path.ends_with("[4][1]"), "{recipe}: {}", p.path);
        }
    }
}

/// A coordinate-search recipe of the thirty-three points of one speed (each parameter's path
/// ends with `point`, e.g. `[3][1]` for 1.4 m/s), loaded against `start`.
fn coordinate_recipe(file: &str, start: &Gait, point: &str) -> Recipe {
    let r = Recipe::load(Path::new(file), start).unwrap();
    assert_eq!(
        r.search.method,
        heelstrike::tune::recipe::Method::Coordinate,
        "{file}"
    );
    assert_eq!(r.parameters.len(), 33, "{file}");
    for p in &r.parameters {
        assert!(p.path.ends_with(point), "{file}: {}", p.path);
    }
    r
}

/// Every scenario of `r` is scored on falling alone, or (where `scored` says so) on more.
fn scored_where(r: &Recipe, scored: impl Fn(&TuneScenario) -> bool) {
    for s in &r.scenarios {
        let fall_only = s.targets == Some(vec![TargetKind::Fall]);
        assert_eq!(fall_only, !scored(s), "{}: {}", r.file.display(), s.label());
    }
}

/// The forty-second and forty-third searches' start (the forty-fourth's is the forty-third's best)
/// is the default of ad09337 with fifteen more
/// fields given over speed at their values: it walks as that default (up to 1.4 m/s and from
/// 1.6 m/s on, where [`default_of_e48ec1b`] says it), with its `[start]`. Their recipes are
/// coordinate searches of the 1.2 m/s, and the 1.6 m/s, points of every table, with the walks
/// that pass 1.2 m/s at their start, and the bodies, scored on falling only.
#[test]
fn the_coordinate_recipes_load_against_their_start() {
    let mut start = load("gaits/tune/coordinate_start.toml");
    assert_eq!(start.states.by_speed.as_ref().unwrap().fields.len(), 31);
    let band = start.start.take();
    assert_eq!(band, load("gaits/tune/knee_1p4_start.toml").start);
    for v in speeds().filter(|&v| v <= 1.4 + 1e-9 || v >= 1.6 - 1e-9) {
        assert_eq!(walked(&start, v), default_of_e48ec1b(v), "at {v} m/s");
    }
    start.start = band;
    let r = coordinate_recipe("gaits/tune/coordinate_1p2.toml", &start, "[2][1]");
    scored_where(&r, |s| s.speed_m_per_s == 1.2 && s.body.is_none());
    let r = coordinate_recipe("gaits/tune/coordinate_1p6.toml", &start, "[4][1]");
    assert!(r.scenarios.iter().all(|s| s.speed_m_per_s == 1.6));
    scored_where(&r, |s| s.body.is_none());
    // The forty-fourth: the 1.4 m/s points, from the forty-third's best (today's default), the
    // walks at 1.6 m/s and the bodies scored on falling only; its best moved 1.4 m/s points only.
    let mut from = load("gaits/tune/coordinate_1p6_best.toml");
    let r = coordinate_recipe("gaits/tune/coordinate_1p4.toml", &from, "[3][1]");
    scored_where(&r, |s| s.speed_m_per_s == 1.4 && s.body.is_none());
    let mut best = load("gaits/tune/coordinate_1p4_best.toml");
    let r = coordinate_recipe("gaits/tune/coordinate_1p4b.toml", &best, "[3][1]");
    // The forty-fifth: as the forty-fourth, but with bodies at 1.4 m/s scored on more than
    // falling.
    let scored_bodies = r
        .scenarios
        .iter()
        .filter(|s| s.body.is_some() && s.speed_m_per_s == 1.4)
        .inspect(|s| {
            let t = s.targets.as_ref().unwrap();
            assert!(
                t.contains(&TargetKind::Fall) && t.len() > 1,
                "{}",
                s.label()
            );
        })
        .count();
    assert_eq!(scored_bodies, 3);
    // Its continuation: the same, with the grid's sixteen walks at 1.6 m/s on falling.
    let c = coordinate_recipe("gaits/tune/coordinate_1p4c.toml", &best, "[3][1]");
    let at_1_6: Vec<_> = c
        .scenarios
        .iter()
        .filter(|s| s.speed_m_per_s == 1.6 && s.body.is_none())
        .collect();
    assert_eq!(at_1_6.len(), 16);
    assert!(
        at_1_6
            .iter()
            .all(|s| s.targets == Some(vec![TargetKind::Fall]))
    );
    assert_eq!(c.scenarios.len(), r.scenarios.len() - 3 + 16);
    assert_eq!(best.start.take(), from.start.take());
    for v in speeds().filter(|&v| v <= 1.2 + 1e-9 || v >= 1.6 - 1e-9) {
        assert_eq!(walked(&best, v), walked(&from, v), "at {v} m/s");
    }
    assert_ne!(walked(&best, 1.4), walked(&from, 1.4));
    // The forty-sixth: the 0.8 m/s points, from today's default, at 0.8 m/s only.
    let r = coordinate_recipe("gaits/tune/coordinate_0p8.toml", &from, "[0][1]");
    assert!(r.scenarios.iter().all(|s| s.speed_m_per_s == 0.8));
    scored_where(&r, |s| s.body.is_none());
    // Its best moved 0.8 m/s points only; the forty-seventh starts there, its bodies scored on
    // every target.
    let mut best = load("gaits/tune/coordinate_0p8_best.toml");
    let r = coordinate_recipe("gaits/tune/coordinate_0p8b.toml", &best, "[0][1]");
    let bodies: Vec<_> = r.scenarios.iter().filter(|s| s.body.is_some()).collect();
    assert_eq!(bodies.len(), 3);
    assert!(
        bodies
            .iter()
            .all(|s| s.targets.is_none() && s.speed_m_per_s == 0.8)
    );
    assert_eq!(best.start.take(), load("gaits/walk.toml").start);
    for v in speeds().filter(|&v| v >= 1.0 - 1e-9) {
        assert_eq!(walked(&best, v), walked(&from, v), "at {v} m/s");
    }
    assert_ne!(walked(&best, 0.8), walked(&from, 0.8));
    // The forty-eighth: the 1.0 m/s points, from the forty-seventh's best, scored at 1.0 m/s
    // (the bodies too), and on falling at the speeds whose start reads them.
    let r = coordinate_recipe("gaits/tune/coordinate_1p0.toml", &best, "[1][1]");
    scored_where(&r, |s| s.speed_m_per_s == 1.0);
    // Those at 1.0 m/s, the bodies with them, on every target.
    assert!(
        r.scenarios
            .iter()
            .all(|s| s.speed_m_per_s != 1.0 || s.targets.is_none())
    );
    for v in [0.8, 1.2, 1.4, 1.6] {
        assert!(r.scenarios.iter().any(|s| s.speed_m_per_s == v), "{v} m/s");
    }
    // Its best and its continuation's (the 1.5 m body at 1.4 m/s held too) moved 1.0 m/s
    // points only.
    let mut first = load("gaits/tune/coordinate_1p0_best.toml");
    let c = coordinate_recipe("gaits/tune/coordinate_1p0b.toml", &first, "[1][1]");
    assert_eq!(c.scenarios.len(), r.scenarios.len() + 1);
    assert!(c.scenarios.iter().any(|s| s.speed_m_per_s == 1.4
        && s.body.as_ref().is_some_and(|b| b.height_m == 1.5)
        && s.targets == Some(vec![TargetKind::Fall])));
    let mut then = load("gaits/tune/coordinate_1p0b_best.toml");
    let mut start = load("gaits/tune/coordinate_0p8b_best.toml");
    (start.start, first.start, then.start) = (None, None, None);
    for v in speeds().filter(|&v| v <= 0.8 + 1e-9 || v >= 1.2 - 1e-9) {
        assert_eq!(walked(&first, v), walked(&start, v), "at {v} m/s");
        assert_eq!(walked(&then, v), walked(&start, v), "at {v} m/s");
    }
    assert_ne!(walked(&first, 1.0), walked(&start, 1.0));
    assert_ne!(walked(&then, 1.0), walked(&first, 1.0));
}

/// Each default made by a search of table points walks as the one before it wherever its
/// search held the points: the twenty-second's best (1.6 m/s points) as the eighteenth's up to
/// 1.4 m/s, the twenty-sixth's (1.4 m/s) as the twenty-second's up to 1.2 m/s and from 1.6 m/s,
/// the twenty-seventh's (1.0 m/s) as the twenty-sixth's up to 0.8 m/s and from 1.2 m/s, the
/// twenty-ninth's (1.2 m/s, from the twenty-eighth's) as the twenty-seventh's up to 1.0 m/s and
/// from 1.4 m/s, the thirty-second's best (1.0 m/s, not shipped) as its start up to 0.8 m/s and
/// from 1.2 m/s, the thirty-fourth's (1.6 m/s) as its start (the default of fa512fa) up to
/// 1.4 m/s, the default of fc2214d (the thirty-fourth's best with the thirty-first's 1.4 m/s
/// points copied in by hand) as the thirty-fourth's up to 1.2 m/s and as the thirty-first's at
/// 1.4 m/s, the default of ad09337 as that of fc2214d up to 1.4 m/s and, but for three values
/// set by hand, from 1.6 m/s, the default of 69aa0dd, the forty-third's best (1.6 m/s), as the
/// default of ad09337 up to 1.4 m/s, and today's default, the forty-seventh's best (0.8 m/s), as
/// the default of 69aa0dd from 1.0 m/s.
/// `[start]`s are compared apart (the default of fa512fa's was written in by hand after the
/// twenty-ninth search).
#[test]
fn each_tables_default_walks_as_the_one_before_away_from_its_points() {
    // (after, before, and the speeds between which the search moved points: held outside).
    let steps = [
        (
            "gaits/tune/fast_torque_best.toml",
            "gaits/tune/slow_tables_best.toml",
            1.4,
            9.0,
        ),
        (
            "gaits/tune/walks_1p4_best.toml",
            "gaits/tune/fast_torque_best.toml",
            1.2,
            1.6,
        ),
        (
            "gaits/tune/walks_1p0_best.toml",
            "gaits/tune/walks_1p4_best.toml",
            0.8,
            1.2,
        ),
        (
            "gaits/tune/swing_plantarflex2_best.toml",
            "gaits/tune/walks_1p0_best.toml",
            1.0,
            1.4,
        ),
        (
            "gaits/tune/first_peak_1p0_best.toml",
            "gaits/tune/first_peak_1p0_start.toml",
            0.8,
            1.2,
        ),
        (
            "gaits/tune/torque_1p6_best.toml",
            "gaits/tune/first_peak_1p0_start.toml",
            1.4,
            9.0,
        ),
        (
            "gaits/tune/coordinate_1p6_best.toml",
            "gaits/tune/torque_1p6_best.toml",
            1.2,
            9.0,
        ),
        (
            "gaits/tune/coordinate_1p6_best.toml",
            "gaits/tune/knee_1p4_start.toml",
            1.4,
            9.0,
        ),
        (
            "gaits/walk.toml",
            "gaits/tune/coordinate_1p6_best.toml",
            0.0,
            1.0,
        ),
    ];
    for (after, before, lo, hi) in steps {
        let held = |v: f64| v <= lo + 1e-9 || v >= hi - 1e-9;
        let (mut a, mut b) = (load(after), load(before));
        (a.start, b.start) = (None, None);
        let mut compared = 0;
        for v in speeds().filter(|&v| held(v)) {
            assert_eq!(walked(&a, v), walked(&b, v), "{after} at {v} m/s");
            compared += 1;
        }
        assert!(compared >= 6, "{after}: {compared} speeds");
    }
    // At 1.4 m/s the default is the thirty-first's best (its 1.4 m/s points, copied by hand).
    let (mut default, mut at_1_4) = (
        load("gaits/walk.toml"),
        load("gaits/tune/swing_plantarflex_1p4b_best.toml"),
    );
    let start = default.start.take().unwrap();
    assert_eq!((start.speeds_m_per_s, start.ramp_s), ([0.9, 1.05], 2.0));
    at_1_4.start = None;
    assert_eq!(walked(&default, 1.4), walked(&at_1_4, 1.4));
    // It is the forty-seventh search's best; the forty-sixth and forty-seventh moved only
    // 0.8 m/s points of the forty-third's best, whose start walks as the default of ad09337 and
    // which moved only 1.6 m/s points: at 1.0-1.4 m/s it is that default.
    let mut best = load("gaits/tune/coordinate_0p8b_best.toml");
    assert_eq!(best.start.take(), Some(start));
    for v in speeds() {
        assert_eq!(walked(&default, v), walked(&best, v), "at {v} m/s");
    }
    for v in speeds().filter(|&v| (1.0 - 1e-9..=1.4 + 1e-9).contains(&v)) {
        assert_eq!(walked(&default, v), default_of_e48ec1b(v), "at {v} m/s");
    }
    assert_ne!(walked(&default, 1.6), default_of_e48ec1b(1.6));
    assert_ne!(walked(&default, 0.8), default_of_e48ec1b(0.8));
}

/// Every shipped recipe names the steps it was searched on: the contacts (rapier's 60 Hz for
/// the first four stages, the walks' 120 Hz since), the default scenarios' coarse steps (1 ms of
/// 4 substeps of 4 sweeps until the sixth stage; the seventh's are today's preset) and the fixed
/// 5 mm touchdown margin of their day, in every scenario (fast scenarios keep the fast preset's
/// coarse steps); the eighth to thirty-first, on today's steps, the presets' touchdown
/// lookahead; all but the eleventh to thirty-first, the contact spheres centred at the start
/// placement. Each loads against its start (the first stage's, `walk_before.toml`, is not in
/// the repository: a gait without field tables stands in).
#[test]
fn recipes_carry_the_contacts_and_steps_they_were_searched_on() {
    let earlier = Some((2, 4, 4));
    let today = StepSettings::DEFAULT
        .coarse
        .map(|c| (c.multiple, c.substeps, c.relax_iterations));
    // In stage order: from the eleventh (`cross_check`) on, the spheres sit on the sole.
    let stages = [
        (
            "realism",
            "gaits/tune/slow_tables_best.toml",
            60.0,
            earlier,
            Some(0.005),
        ),
        (
            "any_body",
            "gaits/tune/any_body_start.toml",
            60.0,
            earlier,
            Some(0.005),
        ),
        (
            "double_support",
            "gaits/tune/double_support_start.toml",
            60.0,
            earlier,
            Some(0.005),
        ),
        (
            "symmetric",
            "gaits/tune/double_support_best.toml",
            60.0,
            earlier,
            Some(0.005),
        ),
        (
            "stiff_contact",
            "gaits/tune/symmetric_best.toml",
            120.0,
            earlier,
            Some(0.005),
        ),
        (
            "long_push_off",
            "gaits/tune/long_push_off_start.toml",
            120.0,
            earlier,
            Some(0.005),
        ),
        (
            "fast_knee",
            "gaits/tune/long_push_off_best.toml",
            120.0,
            today,
            Some(0.005),
        ),
        (
            "soft_swing",
            "gaits/tune/soft_swing_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "soft_drift",
            "gaits/tune/soft_swing_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_ramp",
            "gaits/tune/swing_ramp_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "cross_check",
            "gaits/tune/swing_ramp_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_ankle_curve",
            "gaits/tune/swing_ankle_curve_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_ankle_only",
            "gaits/tune/swing_ankle_curve_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_ankle_symmetric",
            "gaits/tune/swing_ankle_only_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "stance_ankle",
            "gaits/tune/swing_ankle_only_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "winter_hip_knee",
            "gaits/tune/stance_ankle_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "fast_tables",
            "gaits/tune/fast_tables_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "slow_tables",
            "gaits/tune/slow_tables_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "winter_swing",
            "gaits/tune/slow_tables_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "body_speeds",
            "gaits/tune/slow_tables_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "winter_tables",
            "gaits/tune/winter_tables_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "fast_torque",
            "gaits/tune/fast_torque_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "fast_torque2",
            "gaits/tune/fast_torque2_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "slow_fields",
            "gaits/tune/slow_fields_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "winter_1p4",
            "gaits/tune/winter_1p4_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "walks_1p4",
            "gaits/tune/winter_1p4_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "walks_1p0",
            "gaits/tune/walks_1p0_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_plantarflex",
            "gaits/tune/swing_plantarflex_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_plantarflex2",
            "gaits/tune/swing_plantarflex_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_plantarflex_1p4",
            "gaits/tune/swing_plantarflex_1p4_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "swing_plantarflex_1p4b",
            "gaits/tune/swing_plantarflex_1p4_best.toml",
            120.0,
            today,
            None,
        ),
        (
            "gains_1p6",
            "gaits/tune/gains_1p6_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "slow_0p8",
            "gaits/tune/gains_1p6_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "gains_1p2",
            "gaits/tune/gains_1p6_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "ramp_1p6",
            "gaits/tune/ramp_1p6_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "torque_1p6b",
            "gaits/tune/torque_1p6b_start.toml",
            120.0,
            today,
            None,
        ),
        (
            "torque_1p6c",
            "gaits/tune/torque_1p6b_start.toml",
            120.0,
            today,
            None,
        ),
    ];
    let first_on_sole = stages
        .iter()
        .position(|stage| stage.0 == "cross_check")
        .unwrap();
    for (k, (recipe, start, hz, default_coarse, margin)) in stages.into_iter().enumerate() {
        let start = Gait::load(Path::new(start)).unwrap();
        let file = format!("gaits/tune/{recipe}.toml");
        let r = Recipe::load(Path::new(&file), &start).unwrap();
        for s in &r.scenarios {
            assert_eq!(s.step.contact_frequency_hz, hz, "{recipe}");
            assert_eq!(s.step.touchdown_margin_m, margin, "{recipe}");
            // Every stage until the spheres sat on the sole.
            assert_eq!(
                s.step.spheres_at_start_placement,
                k < first_on_sole,
                "{recipe}"
            );
            let coarse = s.step.coarse.unwrap();
            match s.step_name.as_str() {
                "default" => assert_eq!(
                    Some((coarse.multiple, coarse.substeps, coarse.relax_iterations)),
                    default_coarse,
                    "{recipe}"
                ),
                _ => assert_eq!(Some(coarse), StepSettings::FAST.coarse, "{recipe}"),
            }
        }
    }
    assert_eq!(StepSettings::DEFAULT.touchdown_margin_m, None);
}

/// The newest recipe over every speed loads against its start and weights every target of
/// issue 14 at the issue's settings (the earlier ones predate some targets, and stay as they
/// were searched; the sixteenth and nineteenth aim Winter's RMS lower, the seventeenth,
/// eighteenth and twentieth leave out 1.2 m/s or one side of it).
#[test]
fn the_newest_recipe_states_every_target() {
    let start = Gait::load(Path::new("gaits/tune/swing_ankle_only_best.toml")).unwrap();
    let r = Recipe::load(Path::new("gaits/tune/stance_ankle.toml"), &start).unwrap();
    // The torques are weighted as the whole run's raw peaks or as the settled 10 ms peaks.
    let torques = [TargetKind::Torque, TargetKind::SettledTorque];
    for kind in TargetKind::ALL {
        let weighted = |k: TargetKind| r.targets.iter().any(|t| t.kind == k);
        let stated = if torques.contains(&kind) {
            torques.into_iter().any(weighted)
        } else {
            weighted(kind)
        };
        assert!(stated, "{}", kind.name());
    }
    let speeds: Vec<f64> = r.scenarios.iter().map(|s| s.speed_m_per_s).collect();
    assert!(speeds.contains(&0.8) && speeds.contains(&1.6));
    // The settings it writes out are the defaults (the issue's numbers).
    for t in &r.targets {
        assert_eq!(
            t,
            &Target {
                weight: t.weight,
                ..Target::new(t.kind, 1.0)
            },
            "{:?}",
            t.kind
        );
    }
}

#[test]
fn bad_recipes_name_the_file_the_field_and_the_value() {
    type Edit = Box<dyn Fn(String) -> String>;
    let body = |b: &'static str| -> Edit {
        Box::new(move |s| {
            s.replace(
                "duration_s = 2.0\n",
                &format!("duration_s = 2.0\nbody = {b}\n"),
            )
        })
    };
    let cases: [(&str, Edit, &str, &str); 21] = [
        (
            "body-height-in-cm",
            body("{ height_m = 175.0, mass_kg = 70.0 }"),
            "scenarios[0].body.height_m",
            "175",
        ),
        (
            "body-no-mass",
            body("{ height_m = 1.75, mass_kg = -70.0 }"),
            "scenarios[0].body.mass_kg",
            "-70",
        ),
        (
            "unknown-path",
            Box::new(|s| s.replace("gains.ankle.kd", "gains.ankle.kx")),
            "parameters[1].path",
            "gains.ankle.kx",
        ),
        (
            "reversed",
            Box::new(|s| s.replace("min = 20.0\nmax = 40.0", "min = 40.0\nmax = 20.0")),
            "parameters[1].min",
            "40",
        ),
        (
            "invalid-range",
            Box::new(|s| s.replace("min = 20.0", "min = -5.0")),
            "parameters[1].min",
            "-5",
        ),
        (
            "start-outside",
            Box::new(|s| s.replace("min = 0.22\nmax = 0.36", "min = 0.35\nmax = 0.36")),
            "parameters[0].min",
            "0.35",
        ),
        (
            "unknown-target",
            Box::new(|s| s.replace("cadence = {", "cadense = {")),
            "targets.cadense",
            "cadense",
        ),
        (
            "zero-weight",
            Box::new(|s| s.replace("cadence = { weight = 2.0 }", "cadence = { weight = 0.0 }")),
            "targets.cadence.weight",
            "0",
        ),
        (
            "drift-limit-zero",
            Box::new(|s| {
                s.replace(
                    "speed = { weight = 1.0 }",
                    "speed = { weight = 1.0 }\ndrift = { weight = 1.0, max_m = 0.0 }",
                )
            }),
            "targets.drift.max_m",
            "0",
        ),
        (
            "drift-scale-zero",
            Box::new(|s| {
                s.replace(
                    "speed = { weight = 1.0 }",
                    "speed = { weight = 1.0 }\ndrift = { weight = 1.0, scaled_to_s = 0.0 }",
                )
            }),
            "targets.drift.scaled_to_s",
            "0",
        ),
        (
            "cross-check-share-in-percent",
            Box::new(|s| {
                s.replace(
                    "speed = { weight = 1.0 }",
                    "speed = { weight = 1.0 }\ncross_check = { weight = 1.0, min_fraction = 95.0 }",
                )
            }),
            "targets.cross_check.min_fraction",
            "95",
        ),
        (
            "negative-weight",
            Box::new(|s| s.replace("speed = { weight = 1.0 }", "speed = { weight = -1.0 }")),
            "targets.speed.weight",
            "-1",
        ),
        (
            "contact-stiffness-zero",
            Box::new(|s| {
                s.replace(
                    "description = \"test\"",
                    "description = \"test\"\ncontact_hz = 0.0",
                )
            }),
            "contact_hz",
            "0",
        ),
        (
            "touchdown-margin-zero",
            Box::new(|s| {
                s.replace(
                    "description = \"test\"",
                    "description = \"test\"\ntouchdown_margin_m = 0.0",
                )
            }),
            "touchdown_margin_m",
            "0",
        ),
        (
            "coarse-steps-two-numbers",
            Box::new(|s| {
                s.replace(
                    "description = \"test\"",
                    "description = \"test\"\ndefault_coarse = \"2,4\"",
                )
            }),
            "default_coarse",
            "2,4",
        ),
        (
            "coordinate-with-population",
            Box::new(|s| s.replace("population = 4", "method = \"coordinate\"\npopulation = 4")),
            "search.population",
            "4",
        ),
        (
            "cma-es-without-population",
            Box::new(|s| s.replace("population = 4\n", "")),
            "search.population",
            "(none)",
        ),
        (
            "scenario-target-not-in-the-recipe",
            Box::new(|s| {
                s.replace(
                    "duration_s = 2.0\n",
                    "duration_s = 2.0\ntargets = [\"grf\"]\n",
                )
            }),
            "scenarios[0].targets",
            "grf",
        ),
        (
            "scenario-targets-empty",
            Box::new(|s| s.replace("duration_s = 2.0\n", "duration_s = 2.0\ntargets = []\n")),
            "scenarios[0].targets",
            "[]",
        ),
        (
            "scenario-target-twice",
            Box::new(|s| {
                s.replace(
                    "duration_s = 2.0\n",
                    "duration_s = 2.0\ntargets = [\"fall\", \"fall\"]\n",
                )
            }),
            "scenarios[0].targets",
            "fall",
        ),
        (
            "no-scenarios",
            Box::new(|s| {
                let a = s.find("[[scenarios]]").unwrap();
                let b = s.find("[targets]").unwrap();
                format!("{}{}", &s[..a], &s[b..])
            }),
            "scenarios",
            "[]",
        ),
    ];
    for (name, edit, field, value) in cases {
        let (f, v, e) = load_error(name, &*edit);
        assert_eq!(f, field, "{name}: {e}");
        assert_eq!(v, value, "{name}: {e}");
    }
}

/// A recipe cannot free a field that the gait gives over speed (a walk reads the table in its
/// place); it frees the table's points instead.
#[test]
fn a_field_given_over_speed_is_tuned_by_its_table_points() {
    use heelstrike::gait::params::FieldTable;
    let mut gait = start();
    gait.states.by_speed.as_mut().unwrap().fields = vec![FieldTable {
        path: "states.early_s".into(),
        table: vec![[1.0, 0.24], [1.2, 0.25]],
    }];
    let dir = temp("field-table");
    let file = dir.join("recipe.toml");
    std::fs::write(&file, recipe_text(&|s| s)).unwrap();
    let text = Recipe::load(&file, &gait)
        .expect_err("frees a tabled field")
        .to_string();
    for part in [
        "parameters[0].path",
        "states.early_s",
        "states.by_speed.fields[0]",
    ] {
        assert!(text.contains(part), "{part:?} not in {text}");
    }
    let table_point = |s: String| {
        s.replace(
            "path = \"states.early_s\"\nmin = 0.22",
            "path = \"states.by_speed.fields[0].table[1][1]\"\nmin = 0.22",
        )
    };
    std::fs::write(&file, recipe_text(&table_point)).unwrap();
    let recipe = Recipe::load(&file, &gait).expect("a table point is a parameter");
    assert_eq!(
        recipe.parameters[0].path,
        "states.by_speed.fields[0].table[1][1]"
    );
}

#[test]
fn a_bad_recipe_exits_non_zero_with_the_message() {
    let dir = temp("cli");
    let file = dir.join("recipe.toml");
    std::fs::write(&file, recipe_text(&|s| s.replace("speed = {", "sped = {"))).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .args(["tune", file.to_str().unwrap(), "--gait", TEST_GAIT, "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("targets.sped") && err.contains("unknown target"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

/// A walk at 1.2 m/s that meets every target of issue 14.
fn human() -> Observed {
    Observed {
        speed_m_per_s: 1.2,
        duration_s: 60.0,
        fall_time_s: None,
        mean_speed_m_per_s: 1.2,
        drift_m: 0.1,
        cadence_steps_per_min: human_cadence(1.2),
        settled_strikes: 100,
        heel_first_fraction: 1.0,
        heel_vertical_median_m_per_s: -0.15,
        knee_at_contact_median_deg: 4.0,
        grf_bw: [1.15, 0.72, 1.12],
        torque_n_m_per_kg: [1.0, 0.8, 1.5],
        torque_of_limit: [0.4, 0.4, 0.7],
        settled_torque_n_m_per_kg: [0.9, 0.7, 1.4],
        settled_at_clamp_fraction: [0.0, 0.0, 0.0],
        heel_impulse_asymmetry_fraction: 0.02,
        cross_check_fraction: 0.97,
        winter: [[4.0, 0.96], [5.0, 0.95], [5.5, 0.92]],
    }
}

/// Each target with a worse and a still worse walk.
fn worse(kind: TargetKind, o: &mut Observed, k: f64) {
    match kind {
        TargetKind::Cadence => o.cadence_steps_per_min = human_cadence(1.2) * (1.08 + 0.05 * k),
        TargetKind::HeelVerticalVelocity => o.heel_vertical_median_m_per_s = -0.30 - 0.1 * k,
        TargetKind::KneeAtContact => o.knee_at_contact_median_deg = 10.0 + 5.0 * k,
        TargetKind::HeelFirst => o.heel_first_fraction = 0.95 - 0.1 * k,
        TargetKind::Grf => o.grf_bw[1] = 0.6 - 0.1 * k,
        TargetKind::Torque => o.torque_n_m_per_kg[2] = 2.0 + 0.3 * k,
        TargetKind::SettledTorque => o.settled_torque_n_m_per_kg[0] = 1.8 + 0.3 * k,
        TargetKind::Symmetry => o.heel_impulse_asymmetry_fraction = 0.05 + 0.05 * k,
        TargetKind::Speed => o.mean_speed_m_per_s = 1.2 * (0.98 - 0.02 * k),
        TargetKind::Drift => o.drift_m = -0.3 - 0.1 * k,
        TargetKind::CrossCheck => o.cross_check_fraction = 0.95 - 0.1 * k,
        TargetKind::Winter => o.winter[1] = [6.0 + k, 0.95],
        TargetKind::Fall => o.fall_time_s = Some(50.0 - 20.0 * k),
    }
}

#[test]
fn every_term_is_zero_when_met_and_grows_away_from_its_target() {
    for kind in TargetKind::ALL {
        let t = Target::new(kind, 1.0);
        assert_eq!(term(&t, &human()), 0.0, "{}", kind.name());
        let mut prev = 0.0;
        for k in [1.0, 2.0, 3.0] {
            let mut o = human();
            worse(kind, &mut o, k);
            let x = term(&t, &o);
            assert!(
                x > prev,
                "{}: term {x} at step {k} after {prev}",
                kind.name()
            );
            prev = x;
        }
    }
}

#[test]
fn terms_read_their_settings_and_their_scales() {
    // Cadence 16 % high with the default 8 % tolerance: one tolerance outside.
    let mut o = human();
    o.cadence_steps_per_min = 1.16 * human_cadence(1.2);
    let cadence = Target::new(TargetKind::Cadence, 1.0);
    assert!((term(&cadence, &o) - 1.0).abs() < 1e-12);
    // Human cadence at the issue's speeds: 87, 107, 123 steps/min.
    for (v, c) in [(0.8, 87.0), (1.2, 107.0), (1.6, 123.0)] {
        assert!((human_cadence(v) - c).abs() < 1.0, "{v} m/s");
    }
    // Heel velocity scaled with speed above 1.2 m/s: -0.36 m/s meets the band at 1.6 m/s.
    let heel = Target::new(TargetKind::HeelVerticalVelocity, 1.0);
    o = human();
    o.heel_vertical_median_m_per_s = -0.36;
    assert!(term(&heel, &o) > 0.0);
    o.speed_m_per_s = 1.6;
    assert_eq!(term(&heel, &o), 0.0);
    // Drift is scaled to 60 s: 0.2 m in 30 s is 0.4 m, a third of the 0.3 m over it; either way.
    let drift = Target::new(TargetKind::Drift, 1.0);
    o = human();
    o.duration_s = 30.0;
    for d in [0.2, -0.2] {
        o.drift_m = d;
        assert!((term(&drift, &o) - 1.0 / 3.0).abs() < 1e-12, "{d} m");
    }
    o.drift_m = 0.14;
    assert_eq!(term(&drift, &o), 0.0);
    // A walk longer than 60 s is not scaled down.
    o.duration_s = 120.0;
    o.drift_m = 0.4;
    assert!((term(&drift, &o) - 1.0 / 3.0).abs() < 1e-12);
    // Cross-check: 85 % of strikes within 2 % is two of the 5 % tolerances under 95 %; all of
    // them within meets it.
    let cross_check = Target::new(TargetKind::CrossCheck, 1.0);
    o = human();
    o.cross_check_fraction = 0.85;
    assert!((term(&cross_check, &o) - 2.0).abs() < 1e-12);
    o.cross_check_fraction = 1.0;
    assert_eq!(term(&cross_check, &o), 0.0);
    // Winter counts only at its speeds.
    let winter = Target::new(TargetKind::Winter, 1.0);
    o = human();
    o.winter[0] = [20.0, 0.5];
    assert!(term(&winter, &o) > 0.0);
    o.speed_m_per_s = 0.8;
    assert_eq!(term(&winter, &o), 0.0);
    // A number the walk did not give costs MISSING; riding a clamp costs up to 1 per joint.
    o = human();
    o.knee_at_contact_median_deg = f64::NAN;
    assert_eq!(
        term(&Target::new(TargetKind::KneeAtContact, 1.0), &o),
        MISSING
    );
    o = human();
    o.torque_of_limit = [1.0, 1.0, 1.0];
    assert!((term(&Target::new(TargetKind::Torque, 1.0), &o) - 3.0).abs() < 1e-9);
    // Settled: the hip's 10 ms peak at twice its limit costs 1; 1.5 % of the time on the ankle's
    // clamp, half a percent over the allowed 1 %, costs 0.5; all the time on a clamp at most 1.
    let settled = Target::new(TargetKind::SettledTorque, 1.0);
    o = human();
    o.settled_torque_n_m_per_kg[0] = 3.6;
    o.settled_at_clamp_fraction[2] = 0.015;
    assert!((term(&settled, &o) - 1.5).abs() < 1e-9);
    o.settled_at_clamp_fraction = [1.0, 1.0, 1.0];
    assert!((term(&settled, &o) - 4.0).abs() < 1e-9);
    // A failed candidate is a fall at 0 s: the largest fall term.
    let fall = Target::new(TargetKind::Fall, 1.0);
    assert_eq!(term(&fall, &Observed::failed(1.2, 10.0)), 2.0);
}

#[test]
fn gait_paths_read_and_write_nested_fields() {
    let gait = start();
    let mut v = GaitValue::of(&gait);
    assert_eq!(v.get("gains.knee.kd"), Some(gait.gains.knee.kd));
    let curves = gait.states.curves.as_ref().unwrap();
    assert_eq!(
        v.get("states.curves.stance_knee_deg[1][1]"),
        Some(curves.stance_knee_deg[1][1])
    );
    let tables = gait.states.by_speed.as_ref().unwrap();
    assert_eq!(
        v.get("states.by_speed.time_scale[2][1]"),
        Some(tables.time_scale.as_ref().unwrap()[2][1])
    );
    assert_eq!(v.get("gains.knee"), None, "a table is not a number");
    assert_eq!(v.get("states.curves.stance_knee_deg[9][1]"), None);
    v.set("states.curves.stance_knee_deg[1][1]", 8.5).unwrap();
    let g = v.gait().unwrap();
    assert_eq!(g.states.curves.unwrap().stance_knee_deg[1][1], 8.5);
}

fn options(out: &Path, jobs: usize, seed: u64, recipe: &Path) -> TuneOptions {
    TuneOptions {
        recipe: recipe.to_path_buf(),
        gait: TEST_GAIT.into(),
        model: "models/so2008.toml".into(),
        seed,
        jobs: Some(jobs),
        generations: None,
        out: Some(out.to_path_buf()),
    }
}

#[test]
fn a_tiny_search_is_the_same_with_one_and_two_threads() {
    let dir = temp("search");
    let recipe = dir.join("tiny.toml");
    std::fs::write(&recipe, recipe_text(&|s| s)).unwrap();
    let one = tune(&options(&dir.join("one"), 1, 7, &recipe)).unwrap();
    let two = tune(&options(&dir.join("two"), 2, 7, &recipe)).unwrap();
    assert_eq!(
        one.generations.len(),
        3,
        "the start gait and two generations"
    );
    assert_eq!(
        one.generations[0].best.values,
        one.generations[0].best.values
    );
    assert!(
        one.best.score <= one.generations[0].best.score,
        "never worse than the start"
    );
    assert_eq!(one.best.values, two.best.values);
    assert_eq!(one.best.score, two.best.score);
    let csv = |d: &str| std::fs::read_to_string(dir.join(d).join("generations.csv")).unwrap();
    assert_eq!(csv("one"), csv("two"));
    assert_eq!(
        csv("one").lines().count(),
        4,
        "a header, the start and two generations"
    );
    // Another seed draws other candidates.
    let other = tune(&options(&dir.join("other"), 2, 8, &recipe)).unwrap();
    assert_ne!(
        other.generations[1].best.values,
        one.generations[1].best.values
    );
    // The best gait: its header says the command and seed; it loads with the best values.
    let file = dir.join("one").join("best_gait.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let first = text.lines().next().unwrap();
    let expected = format!(
        "# Made by: heelstrike tune {} --gait {TEST_GAIT} --model models/so2008.toml \
         --seed 7 --generations 2",
        recipe.display()
    );
    assert_eq!(first, expected);
    let gait = Gait::load(&file).unwrap();
    assert_eq!(gait.states.early_s, one.best.values[0]);
    assert_eq!(gait.gains.ankle.kd, one.best.values[1]);
    // best.json: its score is the sum of its terms.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("one").join("best.json")).unwrap())
            .unwrap();
    let total: f64 = json["totals"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_f64().unwrap())
        .sum();
    let score = json["score"].as_f64().unwrap();
    let penalty = json["candidate"]["bounds_penalty"].as_f64().unwrap();
    assert!((total + penalty - score).abs() < 1e-9 * score.max(1.0));
}

/// The test recipe as a coordinate search, stepping by 5 % of each range.
fn coordinate(recipe: String) -> String {
    recipe
        .replace("population = 4\n", "method = \"coordinate\"\n")
        .replace("sigma = 0.2", "sigma = 0.05")
}

/// A coordinate search: the same with 1 and 2 threads; every sweep keeps or lowers the score;
/// the best differs from the start by whole steps (5 % of a range) of each parameter, inside its
/// bounds; walking the best's values again scores the same; a scenario given `targets` is scored
/// on those alone; an unknown method is refused, naming the file.
#[test]
fn a_tiny_coordinate_search_moves_by_whole_steps() {
    let dir = temp("coordinate");
    let recipe = dir.join("coordinate.toml");
    let text = coordinate(recipe_text(&|s| {
        s.replace(
            "[targets]",
            "[[scenarios]]\nsurface = \"belt_kinematic\"\nspeed_m_per_s = 1.2\n\
             duration_s = 2.0\ntargets = [\"fall\"]\n\n[targets]",
        )
    }));
    std::fs::write(&recipe, &text).unwrap();
    let one = tune(&options(&dir.join("one"), 1, 7, &recipe)).unwrap();
    let two = tune(&options(&dir.join("two"), 2, 7, &recipe)).unwrap();
    assert_eq!(one.best.values, two.best.values);
    assert_eq!(one.best.score, two.best.score);
    let sweeps = &one.generations;
    assert!(sweeps.len() >= 2 && sweeps.len() <= 3, "{}", sweeps.len());
    for w in sweeps.windows(2) {
        assert!(w[1].best_so_far <= w[0].best_so_far);
    }
    assert_eq!(one.best.score, sweeps.last().unwrap().best_so_far);
    let r = Recipe::load(&recipe, &start()).unwrap();
    let start_values = [start().states.early_s, start().gains.ankle.kd];
    assert_ne!(one.best.values, start_values, "the search moved");
    for ((p, &x), x0) in r.parameters.iter().zip(&one.best.values).zip(start_values) {
        assert!((p.min..=p.max).contains(&x), "{}: {x}", p.path);
        let steps = (x - x0) / (0.05 * (p.max - p.min));
        let at_bound = x == p.min || x == p.max;
        assert!(
            at_bound || (steps - steps.round()).abs() < 1e-9,
            "{}: {steps}",
            p.path
        );
    }
    let evaluator =
        heelstrike::tune::Evaluator::new(r, Path::new(TEST_GAIT), Path::new("models/so2008.toml"))
            .unwrap();
    let again = evaluator.evaluate(&one.best.values, 0.0);
    assert_eq!(again.score, one.best.score);
    let names = |k: usize| again.scenarios[k].terms.keys().copied().collect::<Vec<_>>();
    assert_eq!(names(0), ["cadence", "fall", "speed"]);
    assert_eq!(names(1), ["fall"]);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, text.replace("\"coordinate\"", "\"annealing\"")).unwrap();
    let e = Recipe::load(&bad, &start()).unwrap_err().to_string();
    assert!(
        e.contains(&bad.display().to_string()) && e.contains("annealing"),
        "{e}"
    );
}

/// A coordinate search keeps no state beyond its current gait, so one continued from its best
/// gait (`--gait best_gait.toml`) is the longer search: one sweep, then one more from its best,
/// ends where two sweeps do.
#[test]
fn a_coordinate_search_continued_from_its_best_is_the_longer_search() {
    let dir = temp("continued");
    let recipe = dir.join("coordinate.toml");
    let text = coordinate(recipe_text(&|s| s));
    std::fs::write(&recipe, text).unwrap();
    let at = |sweeps: usize, gait: PathBuf, out: &str| TuneOptions {
        gait,
        generations: Some(sweeps),
        ..options(&dir.join(out), 2, 1, &recipe)
    };
    let two = tune(&at(2, TEST_GAIT.into(), "two")).unwrap();
    let one = tune(&at(1, TEST_GAIT.into(), "one")).unwrap();
    let then = tune(&at(1, dir.join("one").join("best_gait.toml"), "then")).unwrap();
    assert_eq!(then.generations[0].best.score, one.best.score);
    assert_eq!(then.best.values, two.best.values);
    assert_eq!(then.best.score, two.best.score);
}

/// A coordinate search reports each parameter as it tries it: every sweep reports each
/// parameter once, in the recipe's order; the current score after a parameter is the lower of
/// its two moves where one was kept and unchanged where none was; and a sweep's last report is
/// the score the sweep ends on.
#[test]
fn a_coordinate_search_reports_every_parameter_it_tries() {
    use heelstrike::tune::{Evaluator, Progress, SearchRun, search};
    let dir = temp("progress");
    let recipe = dir.join("coordinate.toml");
    std::fs::write(&recipe, coordinate(recipe_text(&|s| s))).unwrap();
    let r = Recipe::load(&recipe, &start()).unwrap();
    let n = r.parameters.len();
    let evaluator =
        Evaluator::new(r, Path::new(TEST_GAIT), Path::new("models/so2008.toml")).unwrap();
    let run = SearchRun {
        seed: 1,
        jobs: 2,
        generations: 2,
    };
    let mut steps = Vec::new();
    let mut sweeps = Vec::new();
    let searched = search(&evaluator, &run, |p| {
        match p {
            Progress::Step(s) => steps.push(s.clone()),
            Progress::Generation(g) => sweeps.push((g.index, g.best_so_far, steps.len())),
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(sweeps.len(), searched.generations.len());
    let mut current = sweeps[0].1;
    for (i, s) in steps.iter().enumerate() {
        assert_eq!((s.sweep, s.parameter), (i / n + 1, i % n), "{s:?}");
        let best_move = [s.up, s.down]
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min);
        if s.kept {
            assert!(
                best_move < current && s.current == best_move,
                "{s:?} after {current}"
            );
        } else {
            assert!(
                best_move >= current && s.current == current,
                "{s:?} after {current}"
            );
        }
        current = s.current;
    }
    for &(index, best_so_far, reported) in &sweeps[1..] {
        assert_eq!(reported, index * n, "sweep {index} reported each parameter");
        assert_eq!(steps[reported - 1].current, best_so_far);
    }
}
