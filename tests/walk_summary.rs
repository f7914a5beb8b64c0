//! Walk statistics use settled strikes only: the start-up that a summary states is left out,
//! left and right are reported apart, and a left/right heel-impulse gap above 5 % is flagged —
//! on synthetic strike lists, on the sweep's rows, and on a real walk by two routes
//! (`run.json`'s medians and the sweep's per-side medians of the same strikes).

use heelstrike::posture::Side;
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{StepSettings, WalkArgs, walk_options};
use heelstrike::sim::summary::{SITE_AGREEMENT_TOLERANCE, Settled, StartUp, StrikeSample};
use heelstrike::sim::walk;
use heelstrike::sweep::grid::{RunSpec, SurfaceKind};
use heelstrike::sweep::row::SummaryRow;
use heelstrike::sweep::walking::{MEASURED, summarise};
use heelstrike::sweep::{LawSummary, RowStatus, RunOutcome, RunStatus, Stat};
use std::path::Path;

/// Strike `index` at 0.45 s a step, alternating right and left from the right.
fn strike(index: usize, impulse: f64, heel: [f64; 2], knee: f64) -> StrikeSample {
    StrikeSample {
        index,
        time_s: 0.45 * (index + 1) as f64,
        foot: if index.is_multiple_of(2) {
            Side::Right
        } else {
            Side::Left
        },
        heel_first: true,
        heel_impulse_n_s: impulse,
        heel_velocity_m_per_s: heel,
        knee_deg: knee,
    }
}

/// 30 strikes; the right heel takes `right` N·s, the left `left` N·s once settled.
fn steady(right: f64, left: f64) -> Vec<StrikeSample> {
    (0..30_usize)
        .map(|i| {
            let j = if i.is_multiple_of(2) { right } else { left };
            strike(i, j, [0.6, -0.2], 5.0)
        })
        .collect()
}

#[test]
fn extreme_start_up_strikes_are_left_out() {
    let rule = StartUp::DEFAULT;
    let mut strikes = steady(4.0, 4.0);
    // From rest: the heel lands fast, far forward, on a bent knee, with a big impulse.
    for s in strikes.iter_mut().filter(|s| s.time_s < rule.min_time_s) {
        s.heel_impulse_n_s = 40.0;
        s.heel_velocity_m_per_s = [2.5, -1.5];
        s.knee_deg = 35.0;
    }
    let start_up = strikes
        .iter()
        .filter(|s| s.time_s < rule.min_time_s)
        .count();
    assert!(start_up >= rule.min_strikes, "the start-up is by time here");
    let settled = Settled::of(&strikes, rule);
    assert_eq!(settled.start_up_strikes, start_up);
    assert_eq!(settled.both.strikes, 30 - start_up);
    assert!(settled.settled_from_s.unwrap() >= rule.min_time_s);
    assert_eq!(settled.both.heel_impulse_median_n_s, 4.0);
    assert_eq!(settled.both.heel_velocity_median_m_per_s, [0.6, -0.2]);
    assert_eq!(settled.both.knee_at_contact_median_deg, 5.0);
    // The same list with no start-up: the extremes pull the median (the check bites).
    let none = StartUp {
        min_time_s: 0.0,
        min_strikes: 0,
    };
    let pooled = Settled::of(&strikes, none);
    assert_eq!(pooled.start_up_strikes, 0);
    assert_eq!(pooled.both.strikes, 30);
}

#[test]
fn the_minimum_strike_count_holds_when_strikes_come_late() {
    // Strikes 3 s apart: by time only the first would be start-up; the rule keeps four out.
    let strikes: Vec<StrikeSample> = (0..10)
        .map(|i| StrikeSample {
            time_s: 3.0 * i as f64 + 0.5,
            ..strike(i, 4.0, [0.5, -0.2], 3.0)
        })
        .collect();
    let settled = Settled::of(&strikes, StartUp::DEFAULT);
    assert_eq!(settled.start_up_strikes, StartUp::DEFAULT.min_strikes);
    assert_eq!(settled.settled_from_s, Some(12.5));
}

#[test]
fn symmetric_and_asymmetric_lists_are_flagged_correctly() {
    let symmetric = Settled::of(&steady(4.0, 4.1), StartUp::DEFAULT);
    assert!(!symmetric.asymmetric, "{symmetric:?}");
    assert!((symmetric.heel_impulse_asymmetry_fraction - 0.1 / 4.05).abs() < 1e-12);
    // The issue's 20 kg belt at 0.8 m/s: left 3.4 N·s, right 6.3 N·s.
    let lopsided = Settled::of(&steady(6.3, 3.4), StartUp::DEFAULT);
    assert!(lopsided.asymmetric);
    assert_eq!(lopsided.right.heel_impulse_median_n_s, 6.3);
    assert_eq!(lopsided.left.heel_impulse_median_n_s, 3.4);
    assert!((lopsided.heel_impulse_asymmetry_fraction - 2.9 / 4.85).abs() < 1e-12);
    // Either side of the 5 % limit.
    assert!(!Settled::of(&steady(4.0, 4.0 * 1.049), StartUp::DEFAULT).asymmetric);
    assert!(Settled::of(&steady(4.0, 4.0 * 1.052), StartUp::DEFAULT).asymmetric);
    // A toe strike counts but gives no heel numbers.
    let mut toe = steady(4.0, 4.0);
    toe[20].heel_first = false;
    toe[20].heel_impulse_n_s = 50.0;
    let s = Settled::of(&toe, StartUp::DEFAULT);
    assert_eq!(s.right.strikes, s.right.heel_first + 1);
    assert_eq!(s.right.heel_impulse_median_n_s, 4.0);
}

#[test]
fn a_sweep_row_carries_and_flags_the_side_split() {
    let spec = RunSpec {
        index: 0,
        id: "r".into(),
        surface: Surface::Ground,
        speed_m_per_s: 1.2,
        restitution: 0.8,
        duration_s: 10.0,
        trial: None,
    };
    assert_eq!(spec.surface_kind(), SurfaceKind::Ground);
    let stat = Stat::single(4.0);
    let law = |right: f64, left: f64| LawSummary {
        law: MEASURED.into(),
        strikes: 10,
        external: stat,
        external_normal: stat,
        external_tangential: stat,
        joints: [stat; 7],
        heel_error_max_fraction: None,
        sides: Some(heelstrike::sweep::runner::SideSplit {
            start_up_strikes: 8,
            right_median_n_s: right,
            left_median_n_s: left,
        }),
    };
    let outcome = RunOutcome {
        status: RunStatus::Completed,
        laws: vec![law(4.0, 4.1), law(6.3, 3.4)],
        note: String::new(),
        measured: None,
    };
    let rows = SummaryRow::of_outcome(&spec, &outcome);
    assert!(!rows[0].asymmetric() && rows[1].asymmetric());
    assert_eq!(rows[1].start_up_strikes, Some(8));
    let header = heelstrike::sweep::row::header();
    for row in &rows {
        let cells = row.record();
        let at = |name: &str| &cells[header.iter().position(|h| h == name).unwrap()];
        let a: f64 = at("external_asymmetry_fraction").parse().unwrap();
        assert_eq!(Some(a), row.external_asymmetry_fraction());
        assert_eq!(at("start_up_strikes"), "8");
        let back = SummaryRow::from_record(Path::new("rows.csv"), &cells).unwrap();
        assert_eq!(&back, row);
        assert_eq!(back.status, RowStatus::Completed);
    }
}

#[test]
fn a_short_walk_states_its_start_up_and_its_sides() {
    let mut args = WalkArgs::default_walk(Surface::Ground, 8.0, 1.2);
    args.step = StepSettings::FAST;
    let options = walk_options(&args).expect("options");
    let dir = std::env::temp_dir().join(format!("heelstrike-summary-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let outcome = walk(&options, Some(&dir)).expect("a walk");
    let s = &outcome.summary;
    let settled = &s.settled;
    assert_eq!(settled.start_up, StartUp::DEFAULT);
    assert!(settled.start_up_strikes >= StartUp::DEFAULT.min_strikes);
    assert_eq!(settled.start_up_strikes + settled.both.strikes, s.strikes);
    assert_eq!(
        settled.right.strikes + settled.left.strikes,
        settled.both.strikes
    );
    assert!(settled.settled_from_s.unwrap() >= StartUp::DEFAULT.min_time_s);
    // Cadence from the settled strikes alone: one step per settled interval.
    let steps = settled.both.strikes as f64 - 1.0;
    assert!(s.cadence_steps_per_min > 60.0 * steps / 8.0, "{s:?}");
    // run.json says it in words a reader finds.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    let start_up = &json["settled"]["start_up"];
    assert_eq!(start_up["min_time_s"], 4.0);
    assert_eq!(start_up["min_strikes"], 4);
    assert_eq!(
        json["settled"]["start_up_strikes"],
        settled.start_up_strikes
    );
    // Two routes to each side's median heel impulse: run.json's and the sweep row's.
    let laws = summarise(&outcome.strikes, &options.laws, StartUp::DEFAULT);
    let measured = laws.iter().find(|l| l.law == MEASURED).unwrap();
    let sides = measured.sides.unwrap();
    assert_eq!(measured.strikes, settled.both.heel_first);
    assert_eq!(sides.start_up_strikes, settled.start_up_strikes);
    assert_eq!(
        sides.right_median_n_s,
        settled.right.heel_impulse_median_n_s
    );
    assert_eq!(sides.left_median_n_s, settled.left.heel_impulse_median_n_s);
    assert!(sides.right_median_n_s > 1.0 && sides.left_median_n_s > 1.0);
    // The per-site share within 5 % of the law, counted again from the strike records.
    assert_eq!(s.internal_within_5_percent.len(), 7);
    for (site, share) in &s.internal_within_5_percent {
        let errors: Vec<f64> = outcome
            .strikes
            .iter()
            .filter(|r| r.first_contact.is_heel_strike())
            .filter_map(|r| r.engine_internal_error.get(site.as_str()).copied())
            .filter(|e| e.is_finite())
            .collect();
        let within = errors
            .iter()
            .filter(|&&e| e <= SITE_AGREEMENT_TOLERANCE)
            .count();
        assert_eq!(*share, within as f64 / errors.len() as f64, "{site}");
        assert_eq!(json["internal_within_5_percent_fraction"][site], *share);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
