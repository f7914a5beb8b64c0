//! Second contacts: after a heel strike the striking foot may leave the surface and land again
//! while its leg is in stance. Each landing is an impact of its own, analysed like the first
//! (`second_impacts.jsonl`, `run.json`'s `second_impacts`; docs/walking.md, "Second contacts").
//!
//! The rules, from the walks measured there:
//! - the striking foot is watched from its strike for [`LONGEST_DELAY_S`] while its leg is in
//!   stance;
//! - one step in which neither its heel nor its ball carried a normal impulse makes it
//!   unloaded (the measured flights last 1–4 steps of 0.5 ms; the landings after one step carry
//!   0.6–1.05 N·s: no flutter to be ignored);
//! - the next step in which it carries load again is a later impact (numbered: second, third,
//!   …), unless the heel was not moving towards the surface before it ([`is_flutter`]): that
//!   contact is a flutter, counted and not analysed (no approach, no impact);
//! - the walk's steps are not changed: each landing is stepped again at the strike settings
//!   (with the impact alignment of a first strike) in a fork of the world before the walk's
//!   landing step, and analysed there with its own pair of forks (`sim::walk`).

use super::strike::{Impact, StrikeRecord};
use super::summary::{SITE_AGREEMENT_TOLERANCE, internal_within, median};
use crate::impulse::{JOINTS, Law};
use serde::Serialize;
use std::collections::BTreeMap;

/// How long after its strike a foot is watched for later contacts, s. The measured ones come
/// 0.5–12 ms after the strike; a free rebound at e = 0.8 would land after 2·e·v/g ≈ 65–95 ms;
/// the end of stance (the ball chattering as the heel rises) comes after 0.42 s.
pub const LONGEST_DELAY_S: f64 = 0.15;

/// Whether a contact whose heel moved at `heel_velocity_y` (m/s, up +, relative to the surface)
/// before its step is a flutter: the heel was not approaching, so there is no impact to analyse.
pub fn is_flutter(heel_velocity_y: f64) -> bool {
    heel_velocity_y >= 0.0
}

/// The watch over a struck foot, step by step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactWatch {
    /// Index of the strike watched.
    pub first_index: usize,
    /// Pre-impact time of the strike, s.
    pub first_time_s: f64,
    /// Impacts so far (1: the strike itself).
    pub impacts: usize,
    /// Steps the foot has been unloaded since it last carried load.
    pub unloaded_steps: usize,
}

impl ContactWatch {
    /// The watch of strike `first_index` whose pre-impact state is at `first_time_s`.
    pub fn new(first_index: usize, first_time_s: f64) -> ContactWatch {
        ContactWatch {
            first_index,
            first_time_s,
            impacts: 1,
            unloaded_steps: 0,
        }
    }

    /// Whether the watch is over at `time_s`.
    pub fn expired(&self, time_s: f64) -> bool {
        time_s > self.first_time_s + LONGEST_DELAY_S
    }

    /// Takes in whether the foot carried load in the last step; a landing after at least one
    /// unloaded step is returned with the number it has as an impact (2: the second), which it
    /// takes when [`ContactWatch::count`]ed (a flutter is not).
    pub fn step(&mut self, loaded: bool) -> Option<Impact> {
        if !loaded {
            self.unloaded_steps += 1;
            return None;
        }
        if self.unloaded_steps == 0 {
            return None;
        }
        self.unloaded_steps = 0;
        Some(Impact(self.impacts + 1))
    }

    /// Counts the landing just returned by [`ContactWatch::step`] as an impact.
    pub fn count(&mut self) {
        self.impacts += 1;
    }
}

/// Later contacts a walk saw but did not analyse.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Unanalysed {
    /// Landings whose heel was not approaching the surface ([`is_flutter`]).
    pub flutters: usize,
    /// Landings with no fork kept before the walk's step (no unloaded foot near the surface).
    pub no_fork: usize,
    /// Landings the foot did not make when stepped again at the strike settings.
    pub not_landed: usize,
    /// Of the analysed later impacts, those whose walk step was longer than dt (a coarse step):
    /// stepped again at the strike settings straight after the walk's longer steps.
    pub restepped: usize,
    /// Largest heel contact impulse of a flutter's step (weight and torques in), N·s.
    pub flutter_heel_impulse_max_n_s: f64,
}

/// `run.json`'s `second_impacts`: the later impacts of a walk's strikes, summarised like the
/// first (medians over the heel-first ones; NaN, `null`, for none).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SecondImpacts {
    /// Later impacts analysed (every contact after the first).
    pub count: usize,
    /// Of them, per contact (`second`, `third`, …, in that order).
    pub by_contact: BTreeMap<Impact, usize>,
    /// Of them, the ones the heel began (first contact `heel` or `both`).
    pub heel_first: usize,
    /// Strikes followed by at least one later impact, and the first impacts analysed.
    pub strikes_with_later_impacts: usize,
    pub first_impacts: usize,
    #[serde(flatten)]
    pub unanalysed: Unanalysed,
    /// Pre-impact time after the strike's, s.
    pub delay_median_s: f64,
    pub delay_min_s: f64,
    pub delay_max_s: f64,
    /// Downward heel velocity relative to the surface before the impact, m/s.
    pub approach_speed_median_m_per_s: f64,
    /// The same over the first impacts, for comparison, m/s.
    pub first_approach_speed_median_m_per_s: f64,
    /// Magnitude of the engine's heel impulse (the impulsive part), N·s.
    pub heel_impulse_median_n_s: f64,
    /// Magnitude of the `engine` law's heel impulse, N·s.
    pub engine_law_heel_impulse_median_n_s: f64,
    /// The same engine heel impulse over the first impacts, for comparison, N·s.
    pub first_heel_impulse_median_n_s: f64,
    /// |engine − `engine` law| / |`engine` law| of the heel impulse, a fraction.
    pub heel_error_median_fraction: f64,
    /// Heel-first later impacts within 2 % of the `engine` law.
    pub within_2_percent: usize,
    /// The same two over the heel-first later impacts the walk itself stepped at the strike
    /// settings (not stepped again after a coarse step).
    pub walk_stepped: usize,
    pub walk_stepped_within_2_percent: usize,
    pub walk_stepped_heel_error_median_fraction: f64,
    /// Of the heel-first later impacts, those begun in an aligned impact step (shorter than dt):
    /// their count, and their heel error as walked and with the joints passive over the impact
    /// step (`engine_heel_impulse_passive_n_s`), medians, fractions.
    pub aligned: usize,
    pub aligned_heel_error_median_fraction: f64,
    pub aligned_passive_heel_error_median_fraction: f64,
    /// Median |engine − `engine` law| / |`engine` law| of the internal impulse, per site, a
    /// fraction.
    #[serde(rename = "internal_error_median_fraction")]
    pub internal_error_median: BTreeMap<String, f64>,
    /// Share within 5 % of the `engine` law, per site, a fraction.
    #[serde(rename = "internal_within_5_percent_fraction")]
    pub internal_within_5_percent: BTreeMap<String, f64>,
}

/// Magnitude of a record's `engine` law heel impulse, N·s (NaN without the law).
fn law_heel(s: &StrikeRecord) -> f64 {
    s.laws
        .get(Law::Engine.name())
        .map_or(f64::NAN, |l| l.magnitude)
}

/// Each later impact's pre-impact time after its strike's, s.
fn delays_after_strike(first: &[StrikeRecord], later: &[StrikeRecord]) -> Vec<f64> {
    let first_time = |s: &StrikeRecord| {
        let i = s.first_strike_index?;
        first
            .iter()
            .find(|f| f.index == i)
            .map(|f| s.time_s - f.time_s)
    };
    later.iter().filter_map(first_time).collect()
}

/// Median |engine − `engine` law| / |`engine` law| of the internal impulse per site over
/// `records`, a fraction (sites without a finite median left out).
fn internal_error_medians(records: &[&StrikeRecord]) -> BTreeMap<String, f64> {
    JOINTS
        .iter()
        .map(|&j| {
            let errors = records
                .iter()
                .map(|s| s.engine_internal_error.get(j).copied().unwrap_or(f64::NAN))
                .collect();
            (j.to_string(), median(errors))
        })
        .filter(|(_, e)| e.is_finite())
        .collect()
}

impl SecondImpacts {
    /// The summary of the later impacts `later` of the first impacts `first`.
    /// `dt_s` is the walk's strike time step.
    pub fn of(
        first: &[StrikeRecord],
        later: &[StrikeRecord],
        unanalysed: Unanalysed,
        dt_s: f64,
    ) -> Self {
        let heel: Vec<&StrikeRecord> = later
            .iter()
            .filter(|s| s.first_contact.is_heel_strike())
            .collect();
        // The walk's own landing steps: an aligned impact step or a step of dt.
        let own: Vec<&StrikeRecord> = heel
            .iter()
            .copied()
            .filter(|s| {
                s.walk_step_s
                    .is_none_or(|w| w <= 1.5 * s.impact_step_s.max(dt_s))
            })
            .collect();
        let aligned: Vec<&StrikeRecord> = heel
            .iter()
            .copied()
            .filter(|s| s.began_in_aligned_step(dt_s))
            .collect();
        let first_heel: Vec<&StrikeRecord> = first
            .iter()
            .filter(|s| s.first_contact.is_heel_strike())
            .collect();
        let m = |v: &[&StrikeRecord], f: &dyn Fn(&StrikeRecord) -> f64| {
            median(v.iter().map(|s| f(s)).collect())
        };
        let delays = delays_after_strike(first, later);
        let mut by_contact = BTreeMap::new();
        for s in later {
            *by_contact.entry(s.impact).or_insert(0) += 1;
        }
        let mut strikes: Vec<usize> = later.iter().filter_map(|s| s.first_strike_index).collect();
        strikes.dedup();
        SecondImpacts {
            count: later.len(),
            by_contact,
            heel_first: heel.len(),
            strikes_with_later_impacts: strikes.len(),
            first_impacts: first.len(),
            unanalysed,
            delay_median_s: median(delays.clone()),
            delay_min_s: delays.iter().copied().reduce(f64::min).unwrap_or(f64::NAN),
            delay_max_s: delays.iter().copied().reduce(f64::max).unwrap_or(f64::NAN),
            approach_speed_median_m_per_s: m(&heel, &|s| -s.heel_velocity_m_per_s[1]),
            first_approach_speed_median_m_per_s: m(&first_heel, &|s| -s.heel_velocity_m_per_s[1]),
            heel_impulse_median_n_s: m(&heel, &StrikeRecord::engine_heel_impulse_magnitude_n_s),
            engine_law_heel_impulse_median_n_s: m(&heel, &law_heel),
            first_heel_impulse_median_n_s: m(
                &first_heel,
                &StrikeRecord::engine_heel_impulse_magnitude_n_s,
            ),
            heel_error_median_fraction: m(&heel, &|s| s.engine_law_error),
            within_2_percent: heel
                .iter()
                .filter(|s| s.engine_law_error <= super::strike::AGREEMENT_TOLERANCE)
                .count(),
            walk_stepped: own.len(),
            walk_stepped_within_2_percent: own
                .iter()
                .filter(|s| s.engine_law_error <= super::strike::AGREEMENT_TOLERANCE)
                .count(),
            walk_stepped_heel_error_median_fraction: m(&own, &|s| s.engine_law_error),
            aligned: aligned.len(),
            aligned_heel_error_median_fraction: m(&aligned, &|s| s.engine_law_error),
            aligned_passive_heel_error_median_fraction: m(&aligned, &|s| {
                s.engine_law_error_passive
            }),
            internal_error_median: internal_error_medians(&heel),
            internal_within_5_percent: internal_within(later, SITE_AGREEMENT_TOLERANCE),
        }
    }

    /// The terminal report's lines (one when there are none), medians.
    pub fn report(&self) -> String {
        let u = self.unanalysed;
        if self.count == 0 {
            return format!(
                "  second impacts: none ({} flutters, {} not analysed)\n",
                u.flutters,
                u.no_fork + u.not_landed
            );
        }
        let contacts: Vec<String> = self
            .by_contact
            .iter()
            .map(|(impact, n)| format!("{n} {}", impact.name()))
            .collect();
        let mut out = format!(
            "  second impacts: {} ({}) after {} of {} strikes, {:.1} ms after the strike \
             (median, {:.1}–{:.1}), {} stepped again after a coarse step; {} flutters, {} not \
             analysed\n",
            self.count,
            contacts.join(", "),
            self.strikes_with_later_impacts,
            self.first_impacts,
            1e3 * self.delay_median_s,
            1e3 * self.delay_min_s,
            1e3 * self.delay_max_s,
            u.restepped,
            u.flutters,
            u.no_fork + u.not_landed,
        );
        out += &format!(
            "  second impacts: heel approaching at {:.2} m/s (first impacts {:.2}), heel impulse \
             {:.2} N·s engine, {:.2} engine law (first impacts {:.2}), {} of {} heel-first \
             within 2 % ({} of the {} the walk stepped at the strike settings)\n",
            self.approach_speed_median_m_per_s,
            self.first_approach_speed_median_m_per_s,
            self.heel_impulse_median_n_s,
            self.engine_law_heel_impulse_median_n_s,
            self.first_heel_impulse_median_n_s,
            self.within_2_percent,
            self.heel_first,
            self.walk_stepped_within_2_percent,
            self.walk_stepped,
        );
        if self.aligned > 0 {
            out += &format!(
                "  second impacts in an aligned impact step: {}, heel {:.1} % off the engine law \
                 as walked, {:.1} % with the joints passive over the step (medians)\n",
                self.aligned,
                100.0 * self.aligned_heel_error_median_fraction,
                100.0 * self.aligned_passive_heel_error_median_fraction,
            );
        }
        let sites: Vec<String> = self
            .internal_error_median
            .iter()
            .map(|(j, e)| {
                let w = self.internal_within_5_percent.get(j).copied();
                format!(
                    "{j} {:.1} % ({:.0} %)",
                    100.0 * e,
                    100.0 * w.unwrap_or(f64::NAN)
                )
            })
            .collect();
        if !sites.is_empty() {
            out += &format!(
                "  second impacts, engine vs law (median; within 5 %): {}\n",
                sites.join(", ")
            );
        }
        out
    }
}
