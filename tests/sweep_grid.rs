//! The sweep grid: run order, ids, shards, and every bad argument as an `Error::Argument` that
//! names the argument and the value (through the library and the `heelstrike` binary).

use heelstrike::error::Error;
use heelstrike::scenario::Surface;
use heelstrike::sweep::{Shard, SurfaceKind, SweepGrid};
use std::process::Command;

fn default_grid() -> SweepGrid {
    SweepGrid {
        speeds_m_per_s: vec![0.8, 1.0, 1.2, 1.4, 1.6],
        surfaces: SurfaceKind::ALL.to_vec(),
        belt_masses_kg: vec![5.0, 20.0, 50.0, 200.0],
        restitutions: None,
        duration_s: 60.0,
        trials: Vec::new(),
    }
}

#[test]
fn runs_come_in_grid_order_with_stable_ids() {
    let runs = default_grid().runs().unwrap();
    assert_eq!(runs.len(), 5 + 5 + 4 * 5);
    let ids: Vec<&str> = runs.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(
        &ids[..6],
        [
            "ground-v0.80-e0.80",
            "ground-v1.00-e0.80",
            "ground-v1.20-e0.80",
            "ground-v1.40-e0.80",
            "ground-v1.60-e0.80",
            "belt_kinematic-v0.80-e0.68",
        ]
    );
    assert_eq!(ids[10], "belt_inertial-m5kg-v0.80-e0.68");
    assert_eq!(ids[17], "belt_inertial-m20kg-v1.20-e0.68");
    assert_eq!(ids[29], "belt_inertial-m200kg-v1.60-e0.68");
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r.index, i);
        assert!(
            r.id.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "._-".contains(c)),
            "{} is not filesystem-safe",
            r.id
        );
        assert_eq!(r.duration_s, 60.0);
    }
    let r = &runs[17];
    assert_eq!(r.surface, Surface::BeltInertial { mass_kg: 20.0 });
    assert_eq!((r.speed_m_per_s, r.restitution), (1.2, 0.68));
    assert_eq!(r.belt_mass_kg(), Some(20.0));
    assert_eq!(runs[0].restitution, 0.8);
    assert_eq!(runs[0].belt_mass_kg(), None);
    // Same grid, same list.
    assert_eq!(default_grid().runs().unwrap(), runs);
}

#[test]
fn ids_stay_distinct_for_values_that_round_alike() {
    let grid = SweepGrid {
        speeds_m_per_s: vec![1.2, 1.201, 1.25],
        surfaces: vec![SurfaceKind::BeltInertial, SurfaceKind::Ground],
        belt_masses_kg: vec![20.0, 20.5],
        restitutions: Some(vec![0.0, 0.675, 1.0]),
        duration_s: 1.0,
        trials: Vec::new(),
    };
    let runs = grid.runs().unwrap();
    assert_eq!(runs.len(), 2 * 3 * 3 + 3 * 3);
    let mut ids: Vec<&str> = runs.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids[0], "belt_inertial-m20kg-v1.20-e0.00");
    assert!(ids.contains(&"belt_inertial-m20.5kg-v1.201-e0.675"));
    assert!(ids.contains(&"ground-v1.25-e1.00"));
    // Surfaces in the order given.
    assert!(
        runs[..18]
            .iter()
            .all(|r| r.surface_kind() == SurfaceKind::BeltInertial)
    );
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), runs.len());
}

fn argument_error(grid: SweepGrid, argument: &str, value: &str) {
    match grid.runs() {
        Err(Error::Argument {
            argument: a,
            value: v,
            reason,
        }) => {
            assert_eq!(a, argument, "reason: {reason}");
            assert!(
                v.contains(value),
                "value `{v}` should contain `{value}` ({reason})"
            );
        }
        other => panic!("expected an argument error for {argument}, got {other:?}"),
    }
}

#[test]
fn bad_grids_name_the_argument_and_value() {
    let g = default_grid;
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![],
            ..g()
        },
        "speeds",
        "empty",
    );
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![1.0, -1.2],
            ..g()
        },
        "speeds",
        "-1.2",
    );
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![0.0],
            ..g()
        },
        "speeds",
        "0",
    );
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![f64::NAN],
            ..g()
        },
        "speeds",
        "NaN",
    );
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![f64::INFINITY],
            ..g()
        },
        "speeds",
        "inf",
    );
    argument_error(
        SweepGrid {
            speeds_m_per_s: vec![1.2, 1.4, 1.2],
            ..g()
        },
        "speeds",
        "1.2,1.4,1.2",
    );
    argument_error(
        SweepGrid {
            surfaces: vec![],
            ..g()
        },
        "surfaces",
        "empty",
    );
    argument_error(
        SweepGrid {
            surfaces: vec![SurfaceKind::Ground, SurfaceKind::Ground],
            ..g()
        },
        "surfaces",
        "ground",
    );
    argument_error(
        SweepGrid {
            belt_masses_kg: vec![],
            ..g()
        },
        "belt-mass",
        "empty",
    );
    argument_error(
        SweepGrid {
            belt_masses_kg: vec![20.0, 0.0],
            ..g()
        },
        "belt-mass",
        "0",
    );
    argument_error(
        SweepGrid {
            belt_masses_kg: vec![20.0, 20.0],
            ..g()
        },
        "belt-mass",
        "20,20",
    );
    argument_error(
        SweepGrid {
            surfaces: vec![SurfaceKind::Ground],
            ..g()
        },
        "belt-mass",
        "5,20,50,200",
    );
    argument_error(
        SweepGrid {
            restitutions: Some(vec![]),
            ..g()
        },
        "restitution",
        "empty",
    );
    argument_error(
        SweepGrid {
            restitutions: Some(vec![1.5]),
            ..g()
        },
        "restitution",
        "1.5",
    );
    argument_error(
        SweepGrid {
            restitutions: Some(vec![-0.1]),
            ..g()
        },
        "restitution",
        "-0.1",
    );
    argument_error(
        SweepGrid {
            restitutions: Some(vec![0.5, 0.5]),
            ..g()
        },
        "restitution",
        "0.5,0.5",
    );
    argument_error(
        SweepGrid {
            duration_s: 0.0,
            ..g()
        },
        "duration",
        "0",
    );
    argument_error(
        SweepGrid {
            duration_s: f64::NAN,
            ..g()
        },
        "duration",
        "NaN",
    );
    // A plastic heel is allowed.
    assert!(
        SweepGrid {
            restitutions: Some(vec![0.0]),
            ..g()
        }
        .runs()
        .is_ok()
    );
}

#[test]
fn shards_partition_the_grid() {
    let runs = default_grid().runs().unwrap();
    let n = 7;
    let mut seen = vec![0; runs.len()];
    for k in 1..=n {
        let shard = Shard::parse(&format!("{k}/{n}")).unwrap();
        assert_eq!(shard.to_string(), format!("{k}/{n}"));
        for r in &runs {
            if shard.contains(r.index) {
                seen[r.index] += 1;
                assert_eq!(r.index % n, k - 1);
            }
        }
    }
    assert!(seen.iter().all(|&c| c == 1));
    for bad in ["0/3", "4/3", "1/0", "a/b", "3", "1/2/3", "-1/3"] {
        match Shard::parse(bad) {
            Err(Error::Argument {
                argument, value, ..
            }) => {
                assert_eq!((argument.as_str(), value.as_str()), ("shard", bad));
            }
            other => panic!("{bad}: expected an argument error, got {other:?}"),
        }
    }
}

/// The binary: a bad argument is a message on stderr naming it, a non-zero exit, no panic.
#[test]
fn binary_rejects_bad_arguments() {
    let out = std::env::temp_dir().join(format!("heelstrike-sweep-args-{}", std::process::id()));
    let cases: [(&[&str], &str); 7] = [
        (&["--speeds", "1.2,1.2"], "argument `speeds` = 1.2,1.2"),
        (
            &["--speeds", "-1"],
            "invalid value '-1' for '--speeds <SPEEDS>'",
        ),
        (&["--surfaces", "sand"], "argument `surfaces` = sand"),
        (
            &["--surfaces", "ground", "--belt-mass", "20"],
            "argument `belt-mass` = 20",
        ),
        (
            &["--restitution", "2"],
            "invalid value '2' for '--restitution <RESTITUTION>'",
        ),
        (&["--shard", "9/8"], "argument `shard` = 9/8"),
        (&["--jobs", "0"], "invalid value '0' for '--jobs <JOBS>'"),
    ];
    for (args, expected) in cases {
        let output = Command::new(env!("CARGO_BIN_EXE_heelstrike"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .arg("sweep")
            .args(args)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run heelstrike");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} should fail");
        assert!(stderr.contains(expected), "{args:?}: stderr was {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
