//! The impulse sites of a heel strike: the external impulse at the front heel and the seven
//! internal-impulse sites of the support-rooted chain. Their names (`front_heel`,
//! `support_contact`, …) are the keys of every output; they are written here once.

/// Where an impulse acts: the striking heel (external) or a joint of the support-rooted chain
/// (internal; each the inboard joint of one [`crate::impulse::Role`], in chain order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Site {
    FrontHeel,
    SupportContact,
    SupportAnkle,
    SupportKnee,
    SupportHip,
    FrontHip,
    FrontKnee,
    FrontAnkle,
}

impl Site {
    /// Every site: the front heel, then the joints in chain order.
    pub const ALL: [Site; 8] = [
        Site::FrontHeel,
        Site::SupportContact,
        Site::SupportAnkle,
        Site::SupportKnee,
        Site::SupportHip,
        Site::FrontHip,
        Site::FrontKnee,
        Site::FrontAnkle,
    ];

    /// The seven internal-impulse sites, in chain order: [`Site::ALL`] without the heel.
    pub const JOINTS: [Site; 7] = {
        let mut joints = [Site::FrontHeel; 7];
        let mut k = 0;
        while k < 7 {
            joints[k] = Site::ALL[k + 1];
            k += 1;
        }
        joints
    };

    /// The site's name in files and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Site::FrontHeel => "front_heel",
            Site::SupportContact => "support_contact",
            Site::SupportAnkle => "support_ankle",
            Site::SupportKnee => "support_knee",
            Site::SupportHip => "support_hip",
            Site::FrontHip => "front_hip",
            Site::FrontKnee => "front_knee",
            Site::FrontAnkle => "front_ankle",
        }
    }

    /// The site of a name, if it is one.
    pub fn named(name: &str) -> Option<Site> {
        Site::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The site's label in figures.
    pub const fn label(self) -> &'static str {
        match self {
            Site::FrontHeel => "front heel (external)",
            Site::SupportContact => "support ball (contact)",
            Site::SupportAnkle => "support ankle",
            Site::SupportKnee => "support knee",
            Site::SupportHip => "support hip",
            Site::FrontHip => "front hip",
            Site::FrontKnee => "front knee",
            Site::FrontAnkle => "front ankle",
        }
    }

    /// Index among [`Site::JOINTS`] (`None` for the front heel).
    pub fn joint_index(self) -> Option<usize> {
        Site::JOINTS.iter().position(|&s| s == self)
    }
}

/// Names of [`Site::JOINTS`], in chain order: the keys of every per-joint output.
pub const JOINT_NAMES: [&str; 7] = {
    let mut names = [""; 7];
    let mut k = 0;
    while k < 7 {
        names[k] = Site::JOINTS[k].name();
        k += 1;
    }
    names
};

/// Names of [`Site::ALL`].
pub const SITE_NAMES: [&str; 8] = {
    let mut names = [""; 8];
    let mut k = 0;
    while k < 8 {
        names[k] = Site::ALL[k].name();
        k += 1;
    }
    names
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_follow_the_arrays() {
        for (k, s) in Site::ALL.into_iter().enumerate() {
            assert_eq!(Site::named(s.name()), Some(s));
            assert_eq!(SITE_NAMES[k], s.name());
        }
        for (k, s) in Site::JOINTS.into_iter().enumerate() {
            assert_eq!(JOINT_NAMES[k], s.name());
            assert_eq!(s.joint_index(), Some(k));
        }
        assert_eq!(Site::FrontHeel.joint_index(), None);
        assert_eq!(Site::named("knee"), None);
    }
}
