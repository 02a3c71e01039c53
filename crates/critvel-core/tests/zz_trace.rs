mod common;
use common::*;
use critvel_core::numerics::roots::brent;
use critvel_core::physics::soil::dispersion::{FastDelta, ModeSearch, SecularFunction};
#[test]
fn trace() {
    let p = seven_layers();
    let f = FastDelta::new(&p);
    let s = ModeSearch::default();
    for fr in [5.0, 20.0, 50.0] {
        let roots = s.modes_at(&f, fr).unwrap();
        let omega = 2.0 * std::f64::consts::PI * fr;
        for &r in &roots {
            let (a, b) = (r * (1.0 - 2e-3), r * (1.0 + 2e-3));
            let mut n = 0;
            let mut xs = vec![];
            let root = brent(|c| { n += 1; let v = f.value(c, omega); xs.push((c / r - 1.0, v)); v }, a, b, f.value(a, omega), f.value(b, omega), 1e-12 * b).unwrap();
            println!("{fr} Hz root {r} -> {root} in {n} evals fa {:e} fb {:e}", f.value(a, omega), f.value(b, omega));
            for (x, v) in xs { println!("   {x:+.3e} {v:+.6e}"); }
        }
    }
}
