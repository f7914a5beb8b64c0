//! The two contact points of a foot.

/// One of the two contact points of a foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FootPoint {
    Heel,
    Ball,
}

impl FootPoint {
    /// Both points.
    pub const ALL: [FootPoint; 2] = [FootPoint::Heel, FootPoint::Ball];

    /// Report name.
    pub fn name(self) -> &'static str {
        match self {
            FootPoint::Heel => "heel",
            FootPoint::Ball => "ball",
        }
    }
}
