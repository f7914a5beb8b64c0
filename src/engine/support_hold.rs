//! How the support foot's ball is held during an impact.

/// How the support (rear) foot's ball is held on the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupportHold {
    /// An ordinary unilateral contact with the surface's friction coefficient.
    Surface,
    /// An ordinary unilateral contact with its own friction coefficient (e.g. large enough that
    /// the ball cannot slide). It cannot pull: where the closed form's bilateral pin pulls the
    /// ball down, this contact lets it lift.
    Friction(f64),
    /// A revolute joint at the ball to the surface body (or to a body moving with a driven
    /// belt): bilateral, as the closed form holds it. The ball's collider is disabled, so the
    /// pin alone carries the support impulse.
    Pin,
}
