//! Impulse measure (eq 25) and the belted impulse ellipsoids (eq 24).

use nalgebra::{Matrix2, Vector2};

/// Eq (25) for one joint: w = sqrt(det(SⱼᵀSⱼ)) = |det Sⱼ| for a 2 × 2 block (dimensionless),
/// computed as |det Sⱼ|: the square root of det(SⱼᵀSⱼ) loses digits when Sⱼ is nearly singular.
pub fn joint_measure(s: &Matrix2<f64>) -> f64 {
    s.determinant().abs()
}

/// Eq (25) for the whole stack of joints: w = sqrt(det(SᵀS)) with S the (2·joints × 2) stack.
pub fn stack_measure(blocks: &[Matrix2<f64>]) -> f64 {
    // SᵀS = Σⱼ SⱼᵀSⱼ, summed row by row of the stack.
    let mut sts = Matrix2::zeros();
    for b in blocks {
        for row in 0..2 {
            let r = b.row(row);
            sts += r.transpose() * r;
        }
    }
    sts.determinant().max(0.0).sqrt()
}

/// Eq (24): boundary of the belted ellipsoid of the external impulse for a unit normal task
/// velocity, F(d) = (1 + e) d / (dᵀ K d) for unit directions d at `samples` equal angles
/// (N·s per m/s). The joint ellipsoids are these points mapped by Sⱼ.
pub fn heel_ellipsoid(k: &Matrix2<f64>, e: f64, samples: usize) -> Vec<Vector2<f64>> {
    (0..samples)
        .map(|i| {
            let phi = std::f64::consts::TAU * i as f64 / samples as f64;
            let d = Vector2::new(phi.cos(), phi.sin());
            d * ((1.0 + e) / d.dot(&(k * d)))
        })
        .collect()
}
