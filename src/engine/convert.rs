//! The one glam ⇄ nalgebra boundary: rapier's rigid-body math is glam (`DVec2`), everything outside
//! the engine is nalgebra. The conversions are nalgebra's own `From` impls (`convert-glam033`).

use nalgebra::Vector2;
use rapier2d_f64::math::Vector;

/// A rapier (glam) vector as nalgebra.
pub fn to_na(v: Vector) -> Vector2<f64> {
    Vector2::from(v)
}

/// A nalgebra vector as rapier (glam).
pub fn to_glam(v: Vector2<f64>) -> Vector {
    Vector::from(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_components() {
        let v = Vector2::new(1.25, -3.5);
        let g = to_glam(v);
        assert_eq!((g.x, g.y), (1.25, -3.5));
        assert_eq!(to_na(g), v);
    }
}
