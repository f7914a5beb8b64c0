//! The targets a tuning recipe can weight, each with the issue 14 numbers as its defaults.

use std::collections::BTreeMap;

/// What a target scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum TargetKind {
    /// Cadence against √(60 v / 0.0063) steps/min (Grieve: step length ÷ cadence ≈ 0.0063 m·min).
    Cadence,
    /// Median vertical heel velocity at contact in a band, scaled with speed above a speed.
    HeelVerticalVelocity,
    /// Median knee flexion at contact in a band.
    KneeAtContact,
    /// Share of settled strikes that land heel first.
    HeelFirst,
    /// Vertical GRF first and second peak and valley in the speed-dependent bands.
    Grf,
    /// Peak joint torques per kg under limits, and not riding the gait's torque clamps.
    Torque,
    /// The same after the start-up: peaks of 10 ms means per kg under limits, and the share of
    /// the settled time spent on a clamp under a fraction.
    SettledTorque,
    /// Left and right median heel impulses within a fraction of each other.
    Symmetry,
    /// Mean speed within a fraction of the target.
    Speed,
    /// On a treadmill, the drift of the COM on the deck (world frame), scaled to a run length,
    /// within a distance.
    Drift,
    /// Share of the walk's strikes whose heel impulse is within 2 % of the `engine` law (the
    /// per-strike cross-check).
    CrossCheck,
    /// Winter RMS and correlation at hip, knee and ankle, at speeds in a range.
    Winter,
    /// A fall (or a walk that could not run), by how early.
    Fall,
}

impl TargetKind {
    /// Every target, in the order of the terms in the outputs.
    pub const ALL: [TargetKind; 13] = [
        TargetKind::Cadence,
        TargetKind::HeelVerticalVelocity,
        TargetKind::KneeAtContact,
        TargetKind::HeelFirst,
        TargetKind::Grf,
        TargetKind::Torque,
        TargetKind::SettledTorque,
        TargetKind::Symmetry,
        TargetKind::Speed,
        TargetKind::Drift,
        TargetKind::CrossCheck,
        TargetKind::Winter,
        TargetKind::Fall,
    ];

    /// Settings that are a tolerance, a limit the term is relative to, or a length of time: a
    /// term divides by them, so a recipe must give them > 0.
    pub const POSITIVE_SETTINGS: [&'static str; 8] = [
        "tolerance_fraction",
        "max_fraction",
        "scaled_above_m_per_s",
        "hip_n_m_per_kg",
        "knee_n_m_per_kg",
        "ankle_n_m_per_kg",
        "max_m",
        "scaled_to_s",
    ];

    /// Settings that are a fraction of a whole (of the strikes, of the time, of a clamp): a recipe
    /// must give them in [0, 1].
    pub const SHARE_SETTINGS: [&'static str; 3] =
        ["min_fraction", "clamp_fraction", "max_at_clamp_fraction"];

    /// The name in recipes and outputs.
    pub fn name(self) -> &'static str {
        match self {
            TargetKind::Cadence => "cadence",
            TargetKind::HeelVerticalVelocity => "heel_vertical_velocity",
            TargetKind::KneeAtContact => "knee_at_contact",
            TargetKind::HeelFirst => "heel_first",
            TargetKind::Grf => "grf",
            TargetKind::Torque => "torque",
            TargetKind::SettledTorque => "settled_torque",
            TargetKind::Symmetry => "symmetry",
            TargetKind::Speed => "speed",
            TargetKind::Drift => "drift",
            TargetKind::CrossCheck => "cross_check",
            TargetKind::Winter => "winter",
            TargetKind::Fall => "fall",
        }
    }

    /// The target named `name`.
    pub fn from_name(name: &str) -> Option<TargetKind> {
        TargetKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The target's settings beside `weight`, with their defaults (issue 14, "Numbers to reach").
    pub fn defaults(self) -> &'static [(&'static str, f64)] {
        match self {
            TargetKind::Cadence => &[("tolerance_fraction", 0.08)],
            TargetKind::HeelVerticalVelocity => &[
                ("min_m_per_s", -0.30),
                ("max_m_per_s", -0.05),
                ("scaled_above_m_per_s", 1.2),
            ],
            TargetKind::KneeAtContact => &[("min_deg", 0.0), ("max_deg", 10.0)],
            TargetKind::HeelFirst => &[("min_fraction", 0.95)],
            TargetKind::Grf => &[],
            TargetKind::Torque => &[
                ("hip_n_m_per_kg", 1.8),
                ("knee_n_m_per_kg", 1.5),
                ("ankle_n_m_per_kg", 2.0),
                ("clamp_fraction", 0.98),
            ],
            TargetKind::SettledTorque => &[
                ("hip_n_m_per_kg", 1.8),
                ("knee_n_m_per_kg", 1.5),
                ("ankle_n_m_per_kg", 2.0),
                ("max_at_clamp_fraction", 0.01),
            ],
            TargetKind::Symmetry => &[("max_fraction", 0.05)],
            TargetKind::Speed => &[("tolerance_fraction", 0.02)],
            // The 0.3 m over its 60 s runs.
            TargetKind::Drift => &[("max_m", 0.3), ("scaled_to_s", 60.0)],
            TargetKind::CrossCheck => &[("min_fraction", 0.95)],
            TargetKind::Winter => &[
                ("max_rms_deg", 6.0),
                ("min_r", 0.90),
                ("min_speed_m_per_s", 1.15),
                ("max_speed_m_per_s", 1.45),
            ],
            TargetKind::Fall => &[],
        }
    }
}

/// A weighted target with its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    pub kind: TargetKind,
    /// > 0.
    pub weight: f64,
    /// Every setting of [`TargetKind::defaults`], the recipe's value where it gives one.
    pub settings: BTreeMap<&'static str, f64>,
}

impl Target {
    /// The target with its default settings.
    pub fn new(kind: TargetKind, weight: f64) -> Target {
        Target {
            kind,
            weight,
            settings: kind.defaults().iter().copied().collect(),
        }
    }

    /// The setting `name` (one of [`TargetKind::defaults`]).
    pub fn get(&self, name: &str) -> f64 {
        self.settings[name]
    }
}
