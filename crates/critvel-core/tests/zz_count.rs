mod common;
use common::*;
use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
use critvel_core::physics::soil::dispersion::{modes::CNT, FastDelta, ModeSearch};
use std::sync::atomic::Ordering;
fn dump(name: &str) {
    let v: Vec<u64> = CNT.iter().map(|c| c.swap(0, Ordering::Relaxed)).collect();
    println!("{name}: total {} modes_at {} scan_evals {} fallback {} brent {} bracket {} try_follow {} partial {}", v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
}
#[test]
fn count() {
    let grid = linear_grid(0.5, 60.0, 200);
    let r = critical_speed(&seven_layers(), &table41_ballasted(), &grid, &DispersionOptions::default()).unwrap();
    println!("{:?}", r.crossings);
    dump("crit 7");
    let r = critical_speed(&profile3(), &table41_ballasted(), &grid, &DispersionOptions::default()).unwrap();
    println!("{:?}", r.crossings);
    dump("crit p3");
    let s = ModeSearch { modes: 1, ..Default::default() };
    let c = s.curves(&FastDelta::new(&seven_layers()), &linear_grid(0.5, 60.0, 100)).unwrap();
    println!("{:?}", &c[0][..5]);
    dump("fund 7");
    let s = ModeSearch::default();
    let c = s.curves(&FastDelta::new(&seven_layers()), &grid).unwrap();
    println!("{:?}", c.iter().map(|m| m.iter().filter(|x| x.is_some()).count()).collect::<Vec<_>>());
    dump("curves3 7");
}
