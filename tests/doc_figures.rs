//! Every number a document cites from `figures.json` (`4.18 N·s <!-- figures.json: KEY -->`,
//! `docs/figures.md`, "Citing a figure") is what the code produces today, to the printed
//! precision. The test regenerates what the documents cite: the closed-form figures and the
//! support-law study (`support_laws`, as the main job records it) from the paper's two cases, and the main job's walks (the same sweep as `cargo run --release`: 20 s on
//! the ground, the driven belt and 20 and 200 kg belts at 0.8–1.4 m/s) with their figures.

use heelstrike::figures::numbers::{self, Citation, FiguresJson, check, citations};
use heelstrike::figures::{closed_form_figures, walk_figures, walks::body_weight_n};
use heelstrike::model::Model;
use heelstrike::scenario::Scenario;
use heelstrike::study::support::{study_speeds, support_numbers, support_study};
use heelstrike::sweep::manifest::Superseded;
use heelstrike::sweep::paper::walking_comparison;
use std::path::{Path, PathBuf};

/// The documents that cite figures, with the fewest citations each must hold.
const DOCUMENTS: [(&str, usize); 5] = [
    ("docs/figures.md", 40),
    ("README.md", 3),
    ("docs/trials.md", 17),
    ("docs/optimise.md", 30),
    ("docs/support.md", 40),
];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The figures' numbers as the main job makes them, in `out`.
fn regenerate(out: &Path) -> FiguresJson {
    let ground = Scenario::load(Path::new("gaits/paper_ground.toml")).expect("ground");
    let treadmill = Scenario::load(Path::new("gaits/paper_treadmill.toml")).expect("treadmill");
    let figures = out.join("figures");
    closed_form_figures(&ground, &treadmill, &figures).expect("closed-form figures");
    let support = support_study(&ground, &treadmill, &study_speeds()).expect("support study");
    numbers::record(&figures, "support_laws", support_numbers(&support, &ground))
        .expect("support_laws numbers");
    let (gait, model) = (
        Path::new("gaits/walk.toml"),
        Path::new("models/so2008.toml"),
    );
    let walking = out.join("walking");
    let jobs = std::thread::available_parallelism().map_or(2, |n| n.get());
    walking_comparison(gait, model, &walking, jobs, Superseded::Replace)
        .expect("the main job's walks");
    let weight = body_weight_n(&Model::load(model).expect("model"));
    walk_figures(&walking, weight, &figures).expect("walk figures");
    let mut all = numbers::read(&figures).expect("figures.json");
    all.extend(trial_numbers(&out.join("trials")));
    all.extend(optimise_numbers(&out.join("optimise")));
    all
}

/// Every numeric leaf of `value` under its dotted path (list items by index).
fn flatten(value: &serde_json::Value, path: String, into: &mut numbers::Numbers) {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match value {
        serde_json::Value::Number(n) => into.put(path, n.as_f64().expect("a number")),
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                flatten(v, join(k), into);
            }
        }
        serde_json::Value::Array(items) => {
            for (k, v) in items.iter().enumerate() {
                flatten(v, join(&k.to_string()), into);
            }
        }
        _ => {}
    }
}

/// The numbers docs/optimise.md quotes, as `heelstrike optimise` writes them: the default
/// problem with `--surfaces` and the shipped trials (`optimise_optimum`, `optimise_surfaces`,
/// `optimise_trials`), and the walker (`--keep walking_speed`, `optimise_walker`).
fn optimise_numbers(out: &Path) -> FiguresJson {
    use heelstrike::jobs::optimise::{OptimiseOptions, run};
    let read = |file: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(file).expect("optimiser output"))
            .expect("json")
    };
    let default = OptimiseOptions {
        surfaces: true,
        trials: heelstrike::builtin::SHIPPED_TRIALS
            .map(PathBuf::from)
            .to_vec(),
        out: out.join("default"),
        ..OptimiseOptions::default()
    };
    let walker = OptimiseOptions {
        keep: "walking_speed".into(),
        out: out.join("walker"),
        ..OptimiseOptions::default()
    };
    run(&default).expect("the default optimisation");
    run(&walker).expect("the walker's optimisation");
    let mut all = FiguresJson::new();
    for (stem, file) in [
        ("optimise_optimum", out.join("default/optimum.json")),
        ("optimise_surfaces", out.join("default/surfaces.json")),
        ("optimise_trials", out.join("default/trials.json")),
        ("optimise_walker", out.join("walker/optimum.json")),
    ] {
        let mut doc = read(&file);
        if let Some(map) = doc.as_object_mut() {
            map.remove("analysis");
        }
        let mut n = numbers::Numbers::default();
        flatten(&doc, String::new(), &mut n);
        all.insert(stem.to_string(), n);
    }
    all
}

/// The shipped trials' figures' numbers as the main job makes them (`trials/<name>/figures/`),
/// each figure's stem prefixed by the trial's name with `-` as `_` (`gait_pig_trial_summary`).
fn trial_numbers(out: &Path) -> FiguresJson {
    use heelstrike::jobs::trial::{TrialOutputs, write_trial};
    use heelstrike::trial::report::{TrialSettings, analyse};
    let settings = TrialSettings::defaults().expect("settings");
    let mut all = FiguresJson::new();
    for file in heelstrike::builtin::SHIPPED_TRIALS {
        let stem = Path::new(file)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .replace('-', "_");
        let dir = out.join(&stem);
        let analysis = analyse(Path::new(file), &settings).expect("a shipped trial");
        let outputs = TrialOutputs {
            mcap: false,
            figures: true,
        };
        write_trial(&analysis, &dir, outputs).expect("the trial's files");
        for (figure, n) in numbers::read(&dir.join("figures")).expect("figures.json") {
            all.insert(format!("{stem}_{figure}"), n);
        }
    }
    all
}

#[test]
fn every_cited_figure_is_what_the_code_produces() {
    let out = scratch("doc_figures");
    let all = regenerate(&out);
    let mut failures = Vec::new();
    for (doc, fewest) in DOCUMENTS {
        let text = std::fs::read_to_string(doc).expect("document");
        let cited = citations(&text);
        assert!(
            cited.len() >= fewest,
            "{doc}: {} citations, expected at least {fewest}",
            cited.len()
        );
        for c in &cited {
            if let Err(why) = check(c, &all) {
                failures.push(format!("{doc}:{}: `{}`: {why}", c.line, c.key));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    assert!(
        failures.is_empty(),
        "stale figures:\n{}",
        failures.join("\n")
    );
}

#[test]
fn a_citation_is_the_last_number_before_its_marker() {
    let text = "heel 4.18 N·s <!-- figures.json: a.x --> and | −0.67 BW at 8 ms \
                <!-- figures.json: a.y --> | 1.13 × <!-- figures.json: a.z -->\nnone <!-- figures.json: a.w -->";
    let c = citations(text);
    let printed: Vec<&str> = c.iter().map(|c| c.printed.as_str()).collect();
    assert_eq!(printed, ["4.18", "8", "1.13", ""]);
    assert_eq!(c[3].line, 2);
    assert_eq!(c[0].key, "a.x");
}

/// A value that rounds to zero matches `0.00` and `−0.00` alike.
fn fig_zero(all: &FiguresJson) {
    let mut all = all.clone();
    all.get_mut("f").unwrap().put("tiny", -1e-4);
    for printed in ["0.00", "−0.00", "-0.00"] {
        let c = Citation {
            line: 1,
            printed: printed.into(),
            key: "f.tiny".into(),
        };
        assert!(check(&c, &all).is_ok(), "{printed}");
    }
}

#[test]
fn a_stale_or_unknown_citation_fails_and_a_rounded_one_passes() {
    let mut fig = numbers::Numbers::default();
    fig.put("ground.heel", 4.182_037);
    fig.put("ground.min", -0.674);
    let all = FiguresJson::from([("f".to_string(), fig)]);
    let cite = |printed: &str, key: &str| Citation {
        line: 1,
        printed: printed.into(),
        key: key.into(),
    };
    assert!(check(&cite("4.18", "f.ground.heel"), &all).is_ok());
    assert!(check(&cite("4.2", "f.ground.heel"), &all).is_ok());
    assert!(check(&cite("−0.67", "f.ground.min"), &all).is_ok());
    assert!(check(&cite("0.67", "f.ground.min"), &all).is_err());
    fig_zero(&all);
    let stale = check(&cite("6.94", "f.ground.heel"), &all).unwrap_err();
    assert!(stale.contains("4.18"), "{stale}");
    assert!(check(&cite("4.18", "f.ground.toe"), &all).is_err());
    assert!(check(&cite("4.18", "g.ground.heel"), &all).is_err());
    assert!(check(&cite("", "f.ground.heel"), &all).is_err());
}
