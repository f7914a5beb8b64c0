//! Second contacts: with e = 0.9 a struck heel leaves the surface and lands again within a few
//! milliseconds; each landing is an impact analysed like the first (`sim::second`). A plastic
//! heel (e = 0) has no rebound and lands once; the later impacts' records balance momentum like
//! the first's; and watching for them leaves the first impacts' records as they were.

use heelstrike::impulse::Law;
use heelstrike::scenario::Surface;
use heelstrike::sim::second::LONGEST_DELAY_S;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::strike::{AGREEMENT_TOLERANCE, Impact};
use heelstrike::sim::walk::walk_first_impacts_only;
use heelstrike::sim::{StrikeRecord, WalkOptions, WalkOutcome, walk};
use nalgebra::Vector2;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The default gait at [`SPEED_M_PER_S`] on `surface`.
fn options(surface: Surface, restitution: Option<f64>, duration_s: f64) -> WalkOptions {
    let mut args = WalkArgs::default_walk(surface, duration_s, SPEED_M_PER_S);
    args.restitution = restitution;
    walk_options(&args).expect("options")
}

/// The default gait bounces most at its fastest, where its heel comes down at 0.38 m/s (median
/// of a 60 s walk; 0.29 m/s at 1.2 m/s).
const SPEED_M_PER_S: f64 = 1.6;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-second-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn heel(s: &StrikeRecord) -> f64 {
    let [x, y] = s.engine_heel_impulse;
    x.hypot(y)
}

/// Every later impact follows a first impact of the same foot, within the watch, numbered on
/// from 2 without gaps.
fn check_numbering(o: &WalkOutcome, dt_s: f64) -> Vec<f64> {
    let mut last: BTreeMap<usize, usize> = BTreeMap::new();
    let mut delays = Vec::new();
    for s in &o.second_impacts {
        let first = s
            .first_strike_index
            .expect("a later impact names its strike");
        assert_eq!(s.index, first);
        let f = o
            .strikes
            .iter()
            .find(|f| f.index == first)
            .expect("its strike");
        assert_eq!((f.impact, f.first_strike_index), (Impact::FIRST, None));
        assert_eq!(s.foot, f.foot);
        let n = last.entry(first).or_insert(1);
        assert_eq!(
            s.impact,
            Impact(*n + 1),
            "strike {first}: numbered in order"
        );
        *n += 1;
        let delay = s.time_s - f.time_s;
        assert!(
            delay >= dt_s && delay <= LONGEST_DELAY_S,
            "strike {first}: {delay} s"
        );
        delays.push(delay);
    }
    delays
}

#[test]
fn a_bouncing_heel_lands_again_within_milliseconds() {
    // e 0.9 on both: at 0.8 a later impact follows 2 of 26 strikes in 12 s on the ground and
    // none on the driven belt.
    for (surface, name) in [
        (Surface::Ground, "ground"),
        (Surface::BeltKinematic, "belt"),
    ] {
        let o = options(surface, Some(0.9), 10.0);
        let dir = out_dir(name);
        let outcome = walk(&o, Some(&dir)).expect("walks");
        assert!(outcome.strikes.len() >= 10, "{name}");
        let delays = check_numbering(&outcome, o.step.dt_s);
        // Measured over 10 s at 1.6 m/s, e 0.9: after 11 and 9 of 21 strikes on the ground and
        // on the belt, 1.1 ms later: the leg drives the rebounding foot back, long before a
        // free flight (2·e·v/g ≈ 60 ms) would end.
        assert!(delays.len() >= 3, "{name}: {} later impacts", delays.len());
        let longest = delays.iter().copied().fold(0.0, f64::max);
        let mut sorted = delays.clone();
        sorted.sort_by(f64::total_cmp);
        assert!(sorted[sorted.len() / 2] < 0.005, "{name}: {sorted:?} s");
        // The file holds the same records, and the summary counts them.
        let text = std::fs::read_to_string(dir.join("second_impacts.jsonl")).expect("file");
        assert_eq!(text.lines().count(), outcome.second_impacts.len());
        for line in text.lines() {
            let v: serde_json::Value = serde_json::from_str(line).expect("JSON");
            assert_ne!(v["impact"], "first");
            assert!(v["first_strike_index"].is_u64());
        }
        let run: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
        let block = &run["second_impacts"];
        assert_eq!(block["count"].as_u64(), Some(delays.len() as u64));
        let median = block["delay_median_s"].as_f64().unwrap();
        assert!(median > 0.0 && median <= longest);
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_plastic_heel_lands_once() {
    // e = 0: the heel leaves the impact with no normal velocity, nothing to lift it off.
    for surface in [Surface::Ground, Surface::BeltKinematic] {
        let outcome = walk(&options(surface, Some(0.0), 6.0), None).expect("walks");
        assert!(outcome.strikes.len() >= 10);
        let s = &outcome.summary.second_impacts;
        assert_eq!(
            (outcome.second_impacts.len(), s.count, s.unanalysed.flutters),
            (0, 0, 0),
            "{}",
            surface.name()
        );
    }
}

#[test]
fn a_later_impact_balances_momentum_like_the_first() {
    // Every step at the strike settings: each landing is the walk's own step. At e 0.9, as the
    // paper's 0.8 gives too few landings since the spheres sit on the sole (2 in 6 s).
    let mut o = options(Surface::Ground, Some(0.9), 6.0);
    o.step.coarse = None;
    let outcome = walk(&o, None).expect("walks");
    assert!(!outcome.second_impacts.is_empty());
    let u = outcome.summary.second_impacts.unanalysed;
    assert_eq!((u.restepped, u.not_landed, u.no_fork), (0, 0, 0));
    for s in &outcome.second_impacts {
        assert!(
            s.walk_step_s
                .is_some_and(|w| w <= o.step.dt_s * (1.0 + 1e-9))
        );
    }
    for s in outcome.strikes.iter().chain(&outcome.second_impacts) {
        assert!(
            s.engine_clean,
            "{} {:?}: a fork before its step",
            s.index, s.impact
        );
        // Two routes to the support impulse: its contacts, and the segments' momentum balance.
        let [x, y] = s.engine_support_impulse;
        let balance = s.engine_internal["support_contact"];
        let gap = (x.hypot(y) - balance).abs();
        assert!(
            gap < 0.005 * heel(s),
            "{} {:?}: support {:.4} vs {balance:.4} N·s",
            s.index,
            s.impact,
            x.hypot(y)
        );
    }
    // The first impacts agree with the `engine` law as before.
    let first_within = outcome
        .strikes
        .iter()
        .filter(|s| s.engine_law_error <= AGREEMENT_TOLERANCE)
        .count();
    assert!(first_within as f64 >= 0.95 * outcome.strikes.len() as f64);
    // Two routes to the heel's impact: as walked, and the impact step taken again with the
    // joints passive (held torques and dampers off for it, as the closed form has them). At a
    // first impact the joint torques are small and the two agree (measured within 0.08 %).
    for s in &outcome.strikes {
        let passive = passive_heel(s);
        let gap = (passive - vector(s.engine_heel_impulse)).norm();
        assert!(gap < 0.005 * heel(s), "{}: {gap} N·s", s.index);
    }
    // A later impact begun in an aligned impact step is an impact as the closed form has it once
    // the joints are passive: measured within 1.7 % of the `engine` law at 1.6 m/s (first
    // impacts 1.2 %). As walked its heel impulse is ~10 % larger, up to 2.2 times: the stance
    // ankle, pushed to 120–170 N·m by the first impact, presses the heel through the step
    // (τ·Δt over the heel's lever; docs/walking.md, "Second contacts").
    let dt = o.step.dt_s;
    let (aligned, regular): (Vec<&StrikeRecord>, Vec<&StrikeRecord>) = outcome
        .second_impacts
        .iter()
        .partition(|s| s.began_in_aligned_step(dt));
    assert!(
        aligned.len() >= 3,
        "{} aligned later impacts",
        aligned.len()
    );
    for s in &aligned {
        assert!(
            s.engine_law_error_passive <= AGREEMENT_TOLERANCE,
            "{} {:?}: passive {} (as walked {})",
            s.index,
            s.impact,
            s.engine_law_error_passive,
            s.engine_law_error
        );
    }
    // One that lands within a regular step is the leg putting the foot down: with the joints
    // passive the heel does not reach the surface in that step (measured: no impulse at all),
    // and its engine impulse is above the law's, which scales with the approach; with the heel
    // barely moving (< 0.05 m/s) several times the law's.
    for s in &regular {
        let passive = passive_heel(s).norm();
        assert!(passive < 0.01 * heel(s), "{}: {passive} N·s", s.index);
        let law = s.laws[Law::Engine.name()].magnitude;
        assert!(heel(s) > law, "{}: {} vs {law} N·s", s.index, heel(s));
        if -s.heel_velocity_m_per_s[1] < 0.05 {
            assert!(heel(s) > 2.0 * law, "{}: {} vs {law} N·s", s.index, heel(s));
        }
    }
}

fn vector([x, y]: [f64; 2]) -> Vector2<f64> {
    Vector2::new(x, y)
}

fn passive_heel(s: &StrikeRecord) -> Vector2<f64> {
    vector(
        s.engine_heel_impulse_passive
            .expect("a fork before the impact step"),
    )
}

#[test]
fn watching_for_later_contacts_leaves_the_first_impacts_as_they_were() {
    // The watch steps the landings again in forks and changes no step of the walk: the first
    // impacts' lines are those of the walk without it, but for the two new fields, at the
    // default steps and with every step at the strike settings (at e 0.9, for landings to watch).
    for coarse in [true, false] {
        let mut o = options(Surface::Ground, Some(0.9), 4.0);
        if !coarse {
            o.step.coarse = None;
        }
        same_first_impacts(&o, coarse);
    }
}

fn same_first_impacts(o: &WalkOptions, coarse: bool) {
    let (a, b) = (
        out_dir(&format!("watched-{coarse}")),
        out_dir(&format!("unwatched-{coarse}")),
    );
    let watched = walk(o, Some(&a)).expect("walks");
    walk_first_impacts_only(o, Some(&b)).expect("walks");
    assert!(!watched.second_impacts.is_empty());
    let lines = |dir: &Path| -> Vec<serde_json::Value> {
        let text = std::fs::read_to_string(dir.join("strikes.jsonl")).expect("strikes");
        text.lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).expect("JSON");
                assert_eq!(v["impact"], "first");
                assert!(v["first_strike_index"].is_null());
                let m = v.as_object_mut().unwrap();
                m.remove("impact");
                m.remove("first_strike_index");
                v
            })
            .collect()
    };
    let (la, lb) = (lines(&a), lines(&b));
    assert!(la.len() >= 6);
    assert_eq!(la, lb);
    let unwatched = std::fs::read_to_string(b.join("second_impacts.jsonl")).unwrap();
    assert!(unwatched.is_empty());
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d);
    }
}
