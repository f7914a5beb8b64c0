//! Every bad input is an error, not a panic, and the message names the file, the field and the
//! value (or, for a posture, what is wrong and by how much). Checked through `Model::load`,
//! `Scenario::load` and the `heelstrike` binary (non-zero exit, message on stderr, no panic text).
//!
//! Files are written to a fresh folder under the system temp dir.

use heelstrike::model::Model;
use heelstrike::posture::Posture;
use heelstrike::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A new, empty folder for one test's files.
fn temp_dir() -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "heelstrike-bad-input-{}-{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let file = dir.join(name);
    std::fs::write(&file, text).expect("write test file");
    file
}

/// `text` with `from` (which must occur exactly once) replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

fn model_text() -> String {
    std::fs::read_to_string(repo("models/so2008.toml")).expect("model file")
}

/// Asserts that `message` contains every one of `parts`.
fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(
            message.contains(part),
            "message does not mention `{part}`:\n{message}"
        );
    }
}

/// Loads an edited model and returns the error message, which must name the file.
fn model_error(from: &str, to: &str) -> String {
    let dir = temp_dir();
    let file = write(&dir, "model.toml", &edit(&model_text(), from, to));
    let err = Model::load(&file).expect_err("the edited model must be rejected");
    let message = err.to_string();
    assert_mentions(&message, &[&file.display().to_string()]);
    message
}

#[test]
fn the_shipped_model_loads() {
    let model = Model::load(&repo("models/so2008.toml")).expect("so2008 loads");
    assert!((model.total_mass() - 82.0).abs() < 1e-9);
}

#[test]
fn model_missing_and_unknown_fields() {
    let m = model_error("inertia_kg_m2 = 0.0510\n", "");
    assert_mentions(&m, &["missing field", "inertia_kg_m2"]);
    let m = model_error("[shank]\n", "[shank]\ncolour = 3\n");
    assert_mentions(&m, &["unknown field", "colour"]);
    let m = model_error("height_m = 1.81\n", "height = 1.81\n");
    assert_mentions(&m, &["height"]);
}

#[test]
fn model_non_positive_values() {
    let m = model_error("length_m = 0.443", "length_m = 0.0");
    assert_mentions(&m, &["`thigh.length_m` = 0", "> 0"]);
    let m = model_error("mass_kg = 3.527", "mass_kg = -3.527");
    assert_mentions(&m, &["`shank.mass_kg` = -3.527"]);
    let m = model_error("inertia_kg_m2 = 0.1000", "inertia_kg_m2 = 0.0");
    assert_mentions(&m, &["`trunk.inertia_kg_m2` = 0"]);
    let m = model_error("length_m = 0.2 ", "length_m = -0.2 ");
    assert_mentions(&m, &["`foot.length_m` = -0.2"]);
    let m = model_error("height_m = 1.81", "height_m = 0");
    assert_mentions(&m, &["`height_m` = 0"]);
}

#[test]
fn model_com_outside_its_segment() {
    let m = model_error(
        "com_fraction = 0.433    # from the hip",
        "com_fraction = 1.2",
    );
    assert_mentions(&m, &["`thigh.com_fraction` = 1.2", "[0, 1]"]);
    let m = model_error("com_fraction = 0.5 ", "com_fraction = -0.1 ");
    assert_mentions(&m, &["`foot.com_fraction` = -0.1"]);
}

#[test]
fn model_nan_and_infinity() {
    let m = model_error("mass_kg = 8.201", "mass_kg = nan");
    assert_mentions(&m, &["`thigh.mass_kg` = NaN"]);
    let m = model_error("inertia_kg_m2 = 0.0011", "inertia_kg_m2 = inf");
    assert_mentions(&m, &["`foot.inertia_kg_m2` = inf"]);
    let m = model_error("length_m = 0.521", "length_m = -inf");
    assert_mentions(&m, &["`trunk.length_m` = -inf"]);
    let m = model_error("com_fraction = 0.626", "com_fraction = nan");
    assert_mentions(&m, &["`trunk.com_fraction` = NaN"]);
}

#[test]
fn model_ankle_at_or_above_foot_length() {
    let m = model_error("ankle_height_m = 0.0706", "ankle_height_m = 0.25");
    assert_mentions(&m, &["`foot.ankle_height_m` = 0.25", "foot.length_m = 0.2"]);
    let m = model_error("ankle_height_m = 0.0706", "ankle_height_m = 0.2");
    assert_mentions(&m, &["`foot.ankle_height_m` = 0.2"]);
}

/// A valid scenario (the paper's ground case on Winter's posture) naming the shipped model.
fn scenario_text() -> String {
    format!(
        r#"model = "{}"
front = "right"

[posture]
trunk_lean_deg = "solve"
front_hip_deg = 19.33
front_knee_deg = 3.97
front_ankle_deg = 0.02
support_hip_deg = -10.61
support_knee_deg = 13.86
support_ankle_deg = 7.20

[impact]
surface = "ground"
heel_velocity_m_per_s = [1.2, -0.15]
belt_velocity_m_per_s = [0.0, 0.0]
restitution = 0.8
friction = 0.8
laws = ["paper", "normal", "stick", "coulomb", "engine"]
"#,
        repo("models/so2008.toml")
            .display()
            .to_string()
            .replace('\\', "/")
    )
}

/// Writes a scenario with the given edits (each `from` occurring once) and returns its path.
fn scenario_file(edits: &[(&str, &str)]) -> PathBuf {
    let mut text = scenario_text();
    for (from, to) in edits {
        text = edit(&text, from, to);
    }
    write(&temp_dir(), "scenario.toml", &text)
}

/// Loads an edited scenario and returns the error message, which must name the file.
fn scenario_error(edits: &[(&str, &str)]) -> String {
    let file = scenario_file(edits);
    let err = Scenario::load(&file).expect_err("the edited scenario must be rejected");
    let message = err.to_string();
    assert_mentions(&message, &[&file.display().to_string()]);
    message
}

#[test]
fn the_base_scenario_loads() {
    let s = Scenario::load(&scenario_file(&[])).expect("the base scenario is valid");
    assert!(s.posture.points(&s.model).front_heel.y.abs() <= 1e-9);
}

#[test]
fn scenario_unknown_surface_and_law() {
    let m = scenario_error(&[(r#"surface = "ground""#, r#"surface = "ice""#)]);
    assert_mentions(&m, &["impact.surface", "\"ice\"", "belt_inertial"]);
    let m = scenario_error(&[(r#""engine"]"#, r#""engine", "magic"]"#)]);
    assert_mentions(&m, &["impact.laws", "\"magic\"", "unknown law"]);
    let m = scenario_error(&[("friction = 0.8\n", "friction = 0.8\nspeed = 3\n")]);
    assert_mentions(&m, &["unknown field", "speed"]);
    let m = scenario_error(&[("restitution = 0.8\n", "")]);
    assert_mentions(&m, &["missing field", "restitution"]);
}

#[test]
fn scenario_solve_words() {
    let m = scenario_error(&[("support_ankle_deg = 7.20", r#"support_ankle_deg = "solve""#)]);
    assert_mentions(
        &m,
        &[
            "posture.support_ankle_deg",
            "only one angle",
            "trunk_lean_deg",
        ],
    );
    let m = scenario_error(&[("front_knee_deg = 3.97", r#"front_knee_deg = "straight""#)]);
    assert_mentions(&m, &["posture.front_knee_deg", "\"straight\"", "\"solve\""]);
    let m = scenario_error(&[("front_hip_deg = 19.33", "front_hip_deg = 200.0")]);
    assert_mentions(&m, &["posture.front_hip_deg", "200"]);
    let m = scenario_error(&[("front_hip_deg = 19.33", "front_hip_deg = nan")]);
    assert_mentions(&m, &["posture.front_hip_deg", "NaN"]);
}

#[test]
fn scenario_belt_mass() {
    let inertial = (r#"surface = "ground""#, r#"surface = "belt_inertial""#);
    let m = scenario_error(&[inertial]);
    assert_mentions(&m, &["impact.belt_mass_kg", "missing", "belt_inertial"]);
    for bad in ["0.0", "-5.0", "nan", "inf"] {
        let mass = format!("friction = 0.8\nbelt_mass_kg = {bad}");
        let m = scenario_error(&[inertial, ("friction = 0.8", &mass)]);
        let shown = bad.trim_end_matches(".0").replace("nan", "NaN");
        assert_mentions(&m, &[&format!("`impact.belt_mass_kg` = {shown}")]);
    }
}

#[test]
fn scenario_restitution_and_friction_ranges() {
    for bad in ["1.5", "-0.1", "nan"] {
        let m = scenario_error(&[("restitution = 0.8", &format!("restitution = {bad}"))]);
        let shown = bad.replace("nan", "NaN");
        assert_mentions(&m, &[&format!("`impact.restitution` = {shown}"), "[0, 1]"]);
    }
    for bad in ["-0.2", "inf"] {
        let m = scenario_error(&[("friction = 0.8", &format!("friction = {bad}"))]);
        assert_mentions(&m, &[&format!("`impact.friction` = {bad}")]);
    }
}

#[test]
fn scenario_velocities() {
    for heel in ["[1.2, 0.1]", "[1.2, 0.0]"] {
        let m = scenario_error(&[(
            "heel_velocity_m_per_s = [1.2, -0.15]",
            &format!("heel_velocity_m_per_s = {heel}"),
        )]);
        assert_mentions(&m, &["impact.heel_velocity_m_per_s", "approach"]);
    }
    let m = scenario_error(&[(
        "heel_velocity_m_per_s = [1.2, -0.15]",
        "heel_velocity_m_per_s = [inf, -0.15]",
    )]);
    assert_mentions(&m, &["impact.heel_velocity_m_per_s", "inf", "finite"]);
    let m = scenario_error(&[
        (r#"surface = "ground""#, r#"surface = "belt_kinematic""#),
        (
            "belt_velocity_m_per_s = [0.0, 0.0]",
            "belt_velocity_m_per_s = [-1.2, 0.1]",
        ),
    ]);
    assert_mentions(
        &m,
        &["impact.belt_velocity_m_per_s", "[-1.2, 0.1]", "y component"],
    );
    let m = scenario_error(&[(
        "belt_velocity_m_per_s = [0.0, 0.0]",
        "belt_velocity_m_per_s = [-1.2, 0.0]",
    )]);
    assert_mentions(&m, &["impact.belt_velocity_m_per_s", "[-1.2, 0]", "ground"]);
}

#[test]
fn scenario_model_file_missing_or_bad() {
    let m = scenario_error(&[(
        &format!("model = \"{}\"", repo("models/so2008.toml").display()),
        "model = \"no/such/model.toml\"",
    )]);
    assert_mentions(&m, &["model", "\"no/such/model.toml\"", "no such file"]);
    // A bad model named by a scenario: the message names the model file.
    let dir = temp_dir();
    let model = write(
        &dir,
        "bad_model.toml",
        &edit(&model_text(), "mass_kg = 8.201", "mass_kg = 0"),
    );
    let scenario = write(
        &dir,
        "scenario.toml",
        &edit(
            &scenario_text(),
            &format!("model = \"{}\"", repo("models/so2008.toml").display()),
            "model = \"bad_model.toml\"",
        ),
    );
    let m = Scenario::load(&scenario)
        .expect_err("bad model")
        .to_string();
    assert_mentions(&m, &[&model.display().to_string(), "`thigh.mass_kg` = 0"]);
}

/// The number printed just before `unit` in `message` (e.g. "0.1234 m above").
fn number_before(message: &str, unit: &str) -> f64 {
    let end = message
        .find(unit)
        .unwrap_or_else(|| panic!("no `{unit}` in {message}"));
    let head = message[..end].trim_end();
    let start = head
        .rfind(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .map_or(0, |i| i + 1);
    head[start..].parse().expect("a number")
}

#[test]
fn posture_that_cannot_be_closed_says_by_how_much() {
    // Front thigh horizontal: no front ankle angle brings the heel down to the surface.
    let m = scenario_error(&[
        (r#"trunk_lean_deg = "solve""#, "trunk_lean_deg = 0.0"),
        ("front_hip_deg = 19.33", "front_hip_deg = 90.0"),
        ("front_ankle_deg = 0.02", r#"front_ankle_deg = "solve""#),
    ]);
    assert_mentions(&m, &["cannot be closed", "front_ankle_deg", "above"]);
    let reported = number_before(&m, " m above");
    // The closest the heel gets, found here by a fine scan of the ankle angle.
    let model = Model::load(&repo("models/so2008.toml")).expect("model");
    let r = |d: f64| d.to_radians();
    let lowest = (-9000..=9000)
        .map(|i| {
            let p = Posture {
                trunk_lean: 0.0,
                front_hip: r(90.0),
                front_knee: r(3.97),
                front_ankle: r(i as f64 / 100.0),
                support_hip: r(-10.61),
                support_knee: r(13.86),
                support_ankle: r(7.20),
            };
            p.points(&model).front_heel.y
        })
        .fold(f64::INFINITY, f64::min);
    assert!(lowest > 0.1, "the heel stays well above: {lowest}");
    assert!(
        (reported - lowest).abs() <= 1e-3,
        "reported {reported} m, lowest {lowest} m"
    );

    // No angle to solve and the heel off the surface: says how far.
    let m = scenario_error(&[(r#"trunk_lean_deg = "solve""#, "trunk_lean_deg = 0.0")]);
    let p = Posture {
        trunk_lean: 0.0,
        front_hip: r(19.33),
        front_knee: r(3.97),
        front_ankle: r(0.02),
        support_hip: r(-10.61),
        support_knee: r(13.86),
        support_ankle: r(7.20),
    };
    let height = p.points(&model).front_heel.y;
    assert!(
        height.abs() > 0.01,
        "this posture leaves the heel off: {height}"
    );
    let side = if height > 0.0 { " m above" } else { " m below" };
    assert_mentions(&m, &["front heel", side, "\"solve\""]);
    let reported = number_before(&m, side);
    assert!(
        (reported - height.abs()).abs() <= 6e-5,
        "reported {reported}, heel at {height} m"
    );
}

#[test]
fn posture_through_the_surface_names_the_point_and_depth() {
    // Support foot rotated toes-down about the ball (foot angle +10.53°): its heel goes under.
    let m = scenario_error(&[
        (r#"trunk_lean_deg = "solve""#, "trunk_lean_deg = 0.0"),
        ("support_ankle_deg = 7.20", "support_ankle_deg = 35.0"),
        ("front_knee_deg = 3.97", r#"front_knee_deg = "solve""#),
    ]);
    assert_mentions(&m, &["posture", "support_heel", "below the surface"]);
    let model = Model::load(&repo("models/so2008.toml")).expect("model");
    // Hand geometry: heel − ball in the foot frame is (−0.05 − √(0.2² − h²), 0), h = 0.0706;
    // rotated by the foot angle θ = 0 + (−10.61) − 13.86 + 35 degrees, its height is
    // −sin θ · (0.05 + √(0.2² − h²)).
    let theta = (-10.61f64 - 13.86 + 35.0).to_radians();
    let f = &model.foot;
    let span = f.heel_behind_ankle_m + (f.length_m.powi(2) - f.ankle_height_m.powi(2)).sqrt();
    let depth = theta.sin() * span;
    let reported = number_before(&m, " m below");
    assert!(
        (reported - depth).abs() <= 6e-5,
        "reported {reported}, expected {depth:.5}"
    );
}

#[test]
fn binary_reports_bad_input_without_panicking() {
    let bin = env!("CARGO_BIN_EXE_heelstrike");
    let bad = scenario_file(&[("restitution = 0.8", "restitution = 1.5")]);
    let unclosable = scenario_file(&[
        (r#"trunk_lean_deg = "solve""#, "trunk_lean_deg = 0.0"),
        ("front_hip_deg = 19.33", "front_hip_deg = 90.0"),
        ("front_ankle_deg = 0.02", r#"front_ankle_deg = "solve""#),
    ]);
    let missing = temp_dir().join("absent.toml");
    let cases: [(&Path, &[&str]); 3] = [
        (&bad, &["impact.restitution", "1.5"]),
        (&unclosable, &["cannot be closed"]),
        (&missing, &["cannot read"]),
    ];
    for (file, parts) in cases {
        let out = Command::new(bin)
            .arg("impulse")
            .arg(file)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run heelstrike");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "exit status {:?}", out.status);
        assert!(!stderr.contains("panicked"), "panic: {stderr}");
        assert_mentions(&stderr, &[&file.display().to_string()]);
        assert_mentions(&stderr, parts);
        assert!(out.stdout.is_empty(), "no table on error");
    }
    // And a good scenario runs.
    let out = Command::new(bin)
        .arg("impulse")
        .arg(scenario_file(&[]))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run heelstrike");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// One bad command line: its arguments (`{S}` is a valid scenario, `{D}` a fresh folder) and
/// what the message must name (the argument or file, the field, the value).
struct Case {
    args: &'static [&'static str],
    names: &'static [&'static str],
}

/// Every command's malformed and absurd inputs: each exits non-zero, without a panic, with a
/// message naming what is wrong.
const CASES: &[Case] = &[
    // Negative numbers after a flag are values, and the range check says what is wrong.
    Case {
        args: &[
            "simulate",
            "--surface",
            "belt_inertial",
            "--belt-mass",
            "-20",
        ],
        names: &["--belt-mass", "-20", "[0.01, 1000000000] kg"],
    },
    Case {
        args: &["simulate", "--speed", "-1"],
        names: &["--speed", "-1", "m/s"],
    },
    Case {
        args: &["simulate", "--speed", "0"],
        names: &["--speed", "'0'"],
    },
    Case {
        args: &["simulate", "--speed", "1e9"],
        names: &["--speed", "1e9"],
    },
    Case {
        args: &["simulate", "--duration", "1e12"],
        names: &["--duration", "1e12", "3600"],
    },
    Case {
        args: &["simulate", "--duration", "nan"],
        names: &["--duration", "nan"],
    },
    Case {
        args: &["simulate", "--duration", "-5"],
        names: &["--duration", "-5"],
    },
    Case {
        args: &["simulate", "--dt", "0"],
        names: &["--dt", "'0'"],
    },
    Case {
        args: &["simulate", "--dt", "inf"],
        names: &["--dt", "inf"],
    },
    Case {
        args: &["simulate", "--substeps", "0"],
        names: &["--substeps", "'0'"],
    },
    Case {
        args: &["simulate", "--relax", "1000000"],
        names: &["--relax", "1000000"],
    },
    Case {
        args: &["simulate", "--contact-hz", "0"],
        names: &["--contact-hz", "'0'"],
    },
    Case {
        args: &["simulate", "--contact-hz", "nan"],
        names: &["--contact-hz", "nan"],
    },
    Case {
        args: &["simulate", "--touchdown-margin", "0.5"],
        names: &["--touchdown-margin", "0.5"],
    },
    Case {
        args: &["simulate", "--window-steps", "-3"],
        names: &["--window-steps", "-3"],
    },
    Case {
        args: &["simulate", "--restitution", "1.5"],
        names: &["--restitution", "1.5", "[0, 1]"],
    },
    Case {
        args: &["simulate", "--restitution", "-0.1"],
        names: &["--restitution", "-0.1"],
    },
    Case {
        args: &["simulate", "--friction", "-0.2"],
        names: &["--friction", "-0.2"],
    },
    Case {
        args: &["simulate", "--coarse", "0,1,1"],
        names: &["coarse", "0,1,1"],
    },
    Case {
        args: &["simulate", "--gait", ""],
        names: &["--gait"],
    },
    Case {
        args: &["simulate", "--gait", "gaits/paper_ground.toml"],
        names: &["gaits/paper_ground.toml", "a scenario", "not a gait"],
    },
    Case {
        args: &["simulate", "--model", "gaits/walk.toml"],
        names: &["gaits/walk.toml", "a gait", "not a body model"],
    },
    Case {
        args: &["simulate", "--gait", "gaits"],
        names: &["gaits", "cannot read"],
    },
    Case {
        args: &["simulate", "--out", ""],
        names: &["--out"],
    },
    Case {
        args: &["impulse", ""],
        names: &["SCENARIO"],
    },
    Case {
        args: &["impulse", "gaits/walk.toml"],
        names: &["gaits/walk.toml", "a gait", "not a scenario"],
    },
    Case {
        args: &["impulse", "models/so2008.toml"],
        names: &["models/so2008.toml", "a body model", "not a scenario"],
    },
    Case {
        args: &["impulse", "gaits"],
        names: &["gaits", "cannot read"],
    },
    Case {
        args: &["impulse", "{S}", "--json", ""],
        names: &["--json"],
    },
    Case {
        args: &["crosscheck", "{S}", "--dt", "-1"],
        names: &["--dt", "-1"],
    },
    Case {
        args: &["crosscheck", "{S}", "--dt", "1e-3,0"],
        names: &["--dt", "'0'"],
    },
    Case {
        args: &["crosscheck", "{S}", "--contact-hz", "-60"],
        names: &["--contact-hz", "-60"],
    },
    Case {
        args: &["crosscheck", "{S}", "--window-steps", "1000000000"],
        names: &["--window-steps", "1000000000"],
    },
    Case {
        args: &["crosscheck", "{S}", "--substeps", "0"],
        names: &["--substeps", "'0'"],
    },
    Case {
        args: &["crosscheck", "{S}", "--relax", "-1"],
        names: &["--relax", "-1"],
    },
    Case {
        args: &["winter-model", "--height", "175", "--mass", "70"],
        names: &["--height", "175", "metres"],
    },
    Case {
        args: &["winter-model", "--height", "-1.75", "--mass", "70"],
        names: &["--height", "-1.75"],
    },
    Case {
        args: &["winter-model", "--height", "1.75", "--mass", "1e300"],
        names: &["--mass", "1e300", "[10, 300] kg"],
    },
    Case {
        args: &["winter-model", "--height", "1.75", "--mass", "nan"],
        names: &["--mass", "nan"],
    },
    Case {
        args: &[
            "winter-model",
            "--height",
            "1.75",
            "--mass",
            "70",
            "--out",
            "",
        ],
        names: &["--out"],
    },
    Case {
        args: &["sweep", "--jobs", "0", "--out", "{D}"],
        names: &["--jobs", "'0'"],
    },
    Case {
        args: &["sweep", "--jobs", "-4", "--out", "{D}"],
        names: &["--jobs", "-4"],
    },
    Case {
        args: &["sweep", "--shard", "0/0", "--out", "{D}"],
        names: &["shard", "0/0"],
    },
    Case {
        args: &["sweep", "--shard", "3/2", "--out", "{D}"],
        names: &["shard", "3/2"],
    },
    Case {
        args: &["sweep", "--speeds", "1.2,-1", "--out", "{D}"],
        names: &["--speeds", "-1"],
    },
    Case {
        args: &["sweep", "--speeds", "1e9", "--out", "{D}"],
        names: &["--speeds", "1e9"],
    },
    Case {
        args: &["sweep", "--belt-mass", "-20", "--out", "{D}"],
        names: &["--belt-mass", "-20"],
    },
    Case {
        args: &["sweep", "--restitution", "2", "--out", "{D}"],
        names: &["--restitution", "'2'"],
    },
    Case {
        args: &["sweep", "--duration", "1e12", "--out", "{D}"],
        names: &["--duration", "1e12"],
    },
    Case {
        args: &["sweep", "--surfaces", "ice", "--out", "{D}"],
        names: &["surfaces", "ice"],
    },
    Case {
        args: &["sweep", "--scenario", "gaits/walk.toml", "--out", "{D}"],
        names: &["gaits/walk.toml", "not a scenario"],
    },
    Case {
        args: &["merge", "gaits", "--out", "{D}"],
        names: &["gaits", "not a sweep folder"],
    },
    // The main job checks its walks' inputs before it computes anything.
    Case {
        args: &["paper", "--gait", "no-such-gait.toml", "--out", "{D}"],
        names: &["no-such-gait.toml", "cannot read"],
    },
    // A binary file where a scenario is expected.
    Case {
        args: &["impulse", "assets/fonts/DejaVuSans.ttf"],
        names: &["assets/fonts/DejaVuSans.ttf", "not a text file"],
    },
    Case {
        args: &["figures", "--ground", "gaits/walk.toml", "--out", "{D}"],
        names: &["gaits/walk.toml", "not a scenario"],
    },
    Case {
        args: &["figures", "--treadmill", "", "--out", "{D}"],
        names: &["--treadmill"],
    },
    Case {
        args: &["paper", "--ground", "models/so2008.toml", "--out", "{D}"],
        names: &["models/so2008.toml", "not a scenario"],
    },
    Case {
        args: &["paper", "--treadmill", "{E}", "--out", "{D}"],
        names: &["the file is empty"],
    },
    Case {
        args: &["paper", "--ground", "{X}", "--out", "{D}"],
        names: &["heel_velocity_m_per_s", "exactly 2 numbers, found 3"],
    },
];

#[test]
fn every_command_rejects_bad_input_by_name() {
    let bin = env!("CARGO_BIN_EXE_heelstrike");
    let dir = temp_dir();
    let scenario = scenario_file(&[]).display().to_string();
    let empty = write(&dir, "empty.toml", "").display().to_string();
    let extra = scenario_file(&[(
        "heel_velocity_m_per_s = [1.2, -0.15]",
        "heel_velocity_m_per_s = [1.2, -0.15, 7.0]",
    )])
    .display()
    .to_string();
    for (i, case) in CASES.iter().enumerate() {
        let out_dir = dir.join(format!("out-{i}")).display().to_string();
        let args: Vec<String> = case
            .args
            .iter()
            .map(|a| match *a {
                "{S}" => scenario.clone(),
                "{D}" => out_dir.clone(),
                "{E}" => empty.clone(),
                "{X}" => extra.clone(),
                a => a.to_string(),
            })
            .collect();
        let out = Command::new(bin)
            .args(&args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run heelstrike");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
        let shown = if case.args.contains(&"{E}") {
            &empty
        } else {
            ""
        };
        assert_mentions(&stderr, &[shown]);
        assert_mentions(&stderr, case.names);
    }
}

#[test]
fn scenario_numbers_out_of_range_are_named() {
    let heel = "heel_velocity_m_per_s = [1.2, -0.15]";
    let cases: [(&str, &str, &[&str]); 8] = [
        (
            heel,
            "heel_velocity_m_per_s = [1e300, -1e300]",
            &["impact.heel_velocity_m_per_s", "1e300", "±20 m/s"],
        ),
        (
            heel,
            "heel_velocity_m_per_s = [1.2]",
            &["heel_velocity_m_per_s", "exactly 2 numbers, found 1"],
        ),
        (
            heel,
            "heel_velocity_m_per_s = [1.2, nan]",
            &["impact.heel_velocity_m_per_s", "NaN"],
        ),
        (
            "friction = 0.8",
            "friction = 1e9",
            &["`impact.friction` = 1000000000", "[0, 10]"],
        ),
        (
            r#"laws = ["paper", "normal", "stick", "coulomb", "engine"]"#,
            r#"laws = ["paper", "paper"]"#,
            &["impact.laws", "\"paper\"", "twice"],
        ),
        (
            "restitution = 0.8",
            "restitution = \"high\"",
            &["restitution", "invalid type"],
        ),
        (
            "front_knee_deg = 3.97",
            "front_knee_deg = -60.0",
            &["`posture.front_knee_deg` = -60.00°", "joint range"],
        ),
        (
            "model = \"",
            "model = \"\" #",
            &["`model`", "must name a model file"],
        ),
    ];
    for (from, to, parts) in cases {
        let m = scenario_error(&[(from, to)]);
        assert_mentions(&m, parts);
    }
    let belt = [
        (r#"surface = "ground""#, r#"surface = "belt_inertial""#),
        ("friction = 0.8", "friction = 0.8\nbelt_mass_kg = 1e300"),
    ];
    assert_mentions(
        &scenario_error(&belt),
        &["`impact.belt_mass_kg` = 1e300", "kg"],
    );
}

#[test]
fn implausible_bodies_are_named() {
    let cases: [(&str, &str, &[&str]); 6] = [
        (
            "height_m = 1.81",
            "height_m = 181",
            &["`height_m` = 181", "metres"],
        ),
        (
            "mass_kg = 8.201",
            "mass_kg = 1e300",
            &["mass_kg", "[10, 300] kg"],
        ),
        (
            "length_m = 0.443",
            "length_m = 3.0",
            &["`thigh.length_m` = 3", "longer than the body"],
        ),
        (
            "inertia_kg_m2 = 0.1000",
            "inertia_kg_m2 = 500.0",
            &["`trunk.inertia_kg_m2` = 500", "mass × length²"],
        ),
        (
            "hip_deg = [",
            "hip_deg = [0.0, ",
            &["hip_deg", "exactly 2 numbers, found 3"],
        ),
        (
            "hip_deg = [-30.0",
            "hip_deg = [nan",
            &["`joint_limits.hip_deg` = [NaN, 120]"],
        ),
    ];
    for (from, to, parts) in cases {
        assert_mentions(&model_error(from, to), parts);
    }
}

#[test]
fn a_scenario_without_the_paper_laws_still_makes_the_paper_table() {
    let file = scenario_file(&[(
        r#"laws = ["paper", "normal", "stick", "coulomb", "engine"]"#,
        r#"laws = ["normal"]"#,
    )]);
    let s = Scenario::load(&file).expect("a one-law scenario is valid");
    let table = heelstrike::report::paper_comparison(&s, &s);
    assert!(
        table.contains("law `paper`") && table.contains("law `engine`"),
        "{table}"
    );
}
