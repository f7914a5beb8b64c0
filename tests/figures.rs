//! The closed-form figures: the command writes every PNG and SVG, the PNGs have the sizes the
//! figures ask for, bad output folders are errors, and the data behind the belt-mass figure
//! behaves as physics says it must (an inertial belt tends to the driven belt as m_B grows).

use heelstrike::figures::{self, Figure};
use heelstrike::impulse::Law;
use heelstrike::scenario::Scenario;
use heelstrike::study::{belt_mass, belt_mass_study, log_spaced, speed_sweep};
use std::path::{Path, PathBuf};
use std::process::Command;

fn scenarios() -> (Scenario, Scenario) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    (
        Scenario::load(&root.join("gaits/paper_ground.toml")).expect("ground scenario"),
        Scenario::load(&root.join("gaits/paper_treadmill.toml")).expect("treadmill scenario"),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Width and height from a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

#[test]
fn figures_command_writes_every_png_and_svg() {
    let out = scratch("figures_command");
    // From a folder without output/paper/walking (the built-in scenarios): no walk figures.
    std::fs::create_dir_all(&out).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(&out)
        .args(["figures"])
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run heelstrike figures");
    assert!(status.success());
    let (ground, treadmill) = scenarios();
    let expected: Vec<(String, (u32, u32))> = vec![
        (
            "fig6_ellipsoids".into(),
            figures::ellipsoids::EllipsoidFigure::new(
                &ground,
                &heelstrike::impulse::analyse(&ground),
            )
            .size(),
        ),
        (
            "fig7_arrows".into(),
            figures::arrows::ArrowFigure::new(&ground, &treadmill).size(),
        ),
        (
            "fig8_speed_closed_form".into(),
            figures::speed::SpeedFigure::new(&ground, &treadmill)
                .expect("sweep")
                .size(),
        ),
        (
            "belt_mass_ratio".into(),
            figures::belt_mass::BeltMassFigure::new(&ground, &treadmill)
                .expect("study")
                .size(),
        ),
    ];
    for (stem, size) in expected {
        let png = std::fs::read(out.join(format!("{stem}.png"))).expect("png written");
        assert!(png.len() > 10_000, "{stem}.png is only {} bytes", png.len());
        assert_eq!(png_size(&png), size, "{stem}.png size");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).expect("svg written");
        assert!(svg.starts_with("<svg"), "{stem}.svg is an SVG document");
        assert!(svg.contains("<text"), "{stem}.svg has text");
        assert!(svg.trim_end().ends_with("</svg>"), "{stem}.svg is complete");
    }
}

#[test]
fn library_returns_the_files_it_wrote() {
    let (ground, treadmill) = scenarios();
    let out = scratch("figures_library");
    let files = figures::closed_form_figures(&ground, &treadmill, &out).expect("figures");
    assert_eq!(files.len(), 9, "four figures twice, and figures.json");
    for f in &files {
        assert!(
            std::fs::metadata(f).expect("exists").len() > 0,
            "{}",
            f.display()
        );
    }
}

#[test]
fn an_output_path_that_is_a_file_is_an_error_not_a_panic() {
    let (ground, treadmill) = scenarios();
    let dir = scratch("figures_blocked");
    std::fs::create_dir_all(&dir).unwrap();
    let blocker = dir.join("not_a_folder");
    std::fs::write(&blocker, "x").unwrap();
    let err = figures::closed_form_figures(&ground, &treadmill, &blocker).unwrap_err();
    assert!(err.to_string().contains("not_a_folder"), "{err}");
}

#[test]
fn inertial_belt_tends_to_the_driven_belt_as_its_mass_grows() {
    let (ground, treadmill) = scenarios();
    let masses = log_spaced(5.0, 1e6, 40);
    let laws = [Law::Paper, Law::Stick, Law::Engine];
    let joints = ["support_knee", "support_ankle"];
    let study = belt_mass_study(&ground, &treadmill, &masses, &laws, &joints).expect("study");
    for c in &study.ratios {
        let gap: Vec<f64> = c.ratio.iter().map(|r| (r - c.driven).abs()).collect();
        // The gap to the limit shrinks monotonically and closes like 1/m_B.
        assert!(
            gap.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)),
            "{} {}: gap not monotone: {gap:?}",
            c.law.name(),
            c.joint
        );
        assert!(
            gap[gap.len() - 1] < 1e-4 * gap[0],
            "{} {}: at 10⁶ kg the ratio {} is not at the driven belt's {}",
            c.law.name(),
            c.joint,
            c.ratio[c.ratio.len() - 1],
            c.driven
        );
        // The driven belt differs from the ground only through e: its ratio is below 1 when the
        // treadmill's e is lower; so a crossing of 1 exists whenever the light belt starts above.
        assert!(treadmill.restitution < ground.restitution && c.driven < 1.0);
        if c.ratio[0] > 1.0 {
            let m = c.first_crossing_kg.expect("a crossing");
            let at = belt_mass::joint_impulse(&belt_mass::on_belt(&treadmill, m), c.law, c.joint)
                .unwrap()
                / c.ground_n_s;
            assert!(
                (at - 1.0).abs() < 1e-6,
                "ratio at the crossing {m} kg is {at}"
            );
        }
    }
}

#[test]
fn driven_belt_with_the_ground_restitution_equals_the_ground() {
    // Galilean invariance: a belt at constant speed with the same e is the ground.
    let (ground, mut treadmill) = scenarios();
    treadmill.restitution = ground.restitution;
    for law in [Law::Paper, Law::Stick, Law::Engine] {
        for joint in ["support_knee", "support_ankle"] {
            let g = belt_mass::joint_impulse(&ground, law, joint).unwrap();
            let t = belt_mass::joint_impulse(&belt_mass::on_driven_belt(&treadmill), law, joint)
                .unwrap();
            assert!(
                (g - t).abs() <= 1e-12 * g,
                "{} {joint}: {g} vs {t}",
                law.name()
            );
        }
    }
}

#[test]
fn speed_sweep_grows_with_speed_and_matches_between_ground_and_equal_e_belt() {
    let (ground, mut treadmill) = scenarios();
    let speeds = [0.8, 1.2, 1.6];
    let g = speed_sweep(&ground, &speeds, &[Law::Paper]).unwrap();
    let heel = g.series(Law::Paper, "front_heel").unwrap();
    assert!(heel.windows(2).all(|w| w[1] > w[0]), "{heel:?}");
    treadmill.restitution = ground.restitution;
    let t = speed_sweep(&treadmill, &speeds, &[Law::Paper]).unwrap();
    for site in heelstrike::study::SITES {
        let (a, b) = (
            g.series(Law::Paper, site).unwrap(),
            t.series(Law::Paper, site).unwrap(),
        );
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-12 * x.max(1e-12), "{site}: {x} vs {y}");
        }
    }
}

#[test]
fn bad_study_input_is_an_error() {
    let (ground, treadmill) = scenarios();
    assert!(belt_mass_study(&ground, &treadmill, &[], &[Law::Paper], &["support_knee"]).is_err());
    assert!(
        belt_mass_study(
            &ground,
            &treadmill,
            &[10.0, 5.0],
            &[Law::Paper],
            &["support_knee"]
        )
        .is_err()
    );
    assert!(
        belt_mass_study(
            &ground,
            &treadmill,
            &[-1.0],
            &[Law::Paper],
            &["support_knee"]
        )
        .is_err()
    );
    assert!(belt_mass_study(&ground, &treadmill, &[5.0], &[Law::Paper], &["elbow"]).is_err());
    assert!(speed_sweep(&ground, &[f64::NAN], &[Law::Paper]).is_err());
}
