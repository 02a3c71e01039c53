mod common;
use common::*;
use critvel_core::physics::soil::dispersion::{FastDelta, SecularFunction};
#[test]
fn trace2() {
    let p = seven_layers();
    let f = FastDelta::new(&p);
    let omega = 2.0 * std::f64::consts::PI * 20.0;
    let r = 74.07435955934533;
    for d in [-1e-6, -1e-9, 1e-9, 1e-6] {
        std::env::set_var("FD_DEBUG", "1");
        let v = f.value(r * (1.0 + d), omega);
        std::env::remove_var("FD_DEBUG");
        eprintln!("d {d:e} F {v:e}");
    }
}
