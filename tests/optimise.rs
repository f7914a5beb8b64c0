use heelstrike::jobs::optimise::{OptimiseOptions, problem_of};
use heelstrike::scenario::Scenario;
use std::path::Path;

#[test]
fn debug_scan() {
    let o = OptimiseOptions::default();
    let s = Scenario::load(Path::new("gaits/paper_ground.toml")).unwrap();
    let p = problem_of(&o, s).unwrap();
    let x0 = [0.5113814702173167, 0.24434609527920614, -0.09639482257222093];
    for k in -10..=10 {
        let mut x = x0.to_vec();
        x[0] += k as f64 * 2e-10;
        // solve ankle so ball on the surface by bisection on x[2]
        let ball = |x: &[f64]| p.posture_at(x).map(|q| q.points(&p.scenario.model).front_ball.y).unwrap();
        let (mut a, mut b) = (x[2] - 1e-6, x[2] + 1e-6);
        for _ in 0..100 { let m = 0.5*(a+b); let mut y = x.clone(); y[2]=m; if ball(&y) * { let mut z = x.clone(); z[2]=a; ball(&z)} > 0.0 { a = m } else { b = m } }
        x[2] = 0.5*(a+b);
        let q = p.posture_at(&x).unwrap();
        println!("{k} hip {:.12} value {:.15} feas {:?}", x[0], p.value_of(&q), p.feasible_value(&x).err().map(|e| e.reason));
    }
}
