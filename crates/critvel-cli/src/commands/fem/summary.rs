//! `summary.json` and the text report of `critvel fem`.

use std::fmt::Write as _;
use std::path::Path;

use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::sleepers::SleeperKind;
use critvel_core::methods::fem::track_model::TrackModel;
use serde_json::{json, Value};

use super::snapshots::Snapshots;
use super::{Run, RunStats};
use crate::case::Case;
use crate::output::json_number;

/// The largest downward value and the largest rise of a history (m, >= 0).
fn peaks(h: &[f64]) -> (f64, f64) {
    h.iter()
        .fold((0.0_f64, 0.0_f64), |(d, u), &v| (d.max(v), u.max(-v)))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Soil element updates per second of the time loop.
fn updates_per_second(model: &TrackModel, result: &PassageResult, stats: &RunStats) -> f64 {
    model.elements as f64 * result.steps as f64 / stats.stepping.max(1e-9)
}

pub(super) fn summary(case_path: &Path, case: &Case, run: &Run, snaps: &Snapshots) -> Value {
    let Run {
        fem,
        model,
        result,
        stats,
        gravity,
    } = run;
    let soil = model.track.soil();
    let g = soil.grid();
    let [ex, ey, ez] = g.shape();
    let receivers: Vec<Value> = fem
        .run
        .receivers
        .iter()
        .zip(&result.histories)
        .map(|((name, r), h)| {
            let (down, up) = peaks(h);
            json!({
                "name": name,
                "location": format!("{r:?}"),
                "max_downward": json_number(down),
                "max_upward": json_number(up),
            })
        })
        .collect();
    let e = &result.energy;
    let files = |list: &[(f64, String)]| -> Vec<Value> {
        list.iter()
            .map(|(t, f)| json!({ "time": t, "file": f }))
            .collect()
    };
    json!({
        "title": case.raw.title,
        "case": case_path.display().to_string(),
        "method": "3D finite elements, explicit (thesis ch. 6)",
        "train": fem.train_label,
        "speed": fem.run.passage.speed,
        "max_downward": json_number(result.max_downward),
        "max_downward_x": result.max_downward_x,
        "max_upward": json_number(result.max_upward),
        "max_upward_x": result.max_upward_x,
        "time_step": soil.time_step(),
        "stable_time_step": soil.stable_step(),
        "rail_time_step": model.track.rail().time_steps().1,
        "substeps": model.track.substeps(),
        "steps": result.steps,
        "duration": fem.run.passage.duration,
        "elements": model.elements,
        "mesh": { "elements_x": ex, "elements_y": ey, "elements_z": ez, "nodes": g.node_count() },
        "sleepers": if model.sleepers.is_some() { json!(model.pad_x.len()) } else { Value::Null },
        "sleeper_kind": match model.sleepers {
            Some(SleeperKind::Embedded) => json!("embedded"),
            Some(SleeperKind::Flexible) => json!("flexible"),
            None => Value::Null,
        },
        "wall_time": stats.setup + stats.stepping,
        "setup_time": stats.setup,
        "stepping_time": stats.stepping,
        "element_updates_per_second": updates_per_second(model, result, stats),
        "threads": rayon::current_num_threads(),
        "peak_memory_bytes": stats.peak_memory,
        "energy": {
            "work_by_loads": e.work,
            "kinetic_at_end": e.kinetic,
            "strain_at_end": e.strain,
            "dissipated_and_radiated": e.dissipated(),
        },
        "vehicles": if fem.run.passage.vehicles.is_empty() {
            json!("moving constant loads")
        } else {
            // No contact range when no wheel got wholly onto the model within the run.
            let (lo, hi) = result.contact.map_or((Value::Null, Value::Null), |(lo, hi)| (json!(lo), json!(hi)));
            json!({
                "model": "quarter car per wheel with Hertz contact (eq. 6.17-6.18)",
                "contact_force_min": lo,
                "contact_force_max": hi,
                "loss_of_contact": result.contact.map(|(lo, _)| lo <= 0.0),
            })
        },
        "self_weight": gravity.as_ref().map(|s| json!({
            "file": "gravity.vtu",
            "rail_settlement_mean": mean(&s.rail),
            "largest_settlement": s.displacement.iter().skip(2).step_by(3).copied().fold(0.0, f64::max),
            "iterations": s.iterations,
            "residual": s.residual,
        })),
        "receivers": receivers,
        "surface_snapshots": files(&snaps.series),
        "volume_snapshots": files(&snaps.volumes),
        "contour_time": snaps.contour.as_ref().map(|c| c.time),
        "mesh_resolution": {
            "max_frequency": fem.run.max_frequency,
            "elements_per_wavelength": fem.run.elements_per_wavelength,
        },
    })
}

pub(super) fn report(case: &Case, run: &Run, out: &Path) -> String {
    let Run {
        fem,
        model,
        result,
        stats,
        gravity,
    } = run;
    let soil = model.track.soil();
    let g = soil.grid();
    let [ex, ey, ez] = g.shape();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "critvel fem: {}",
        case.raw.title.as_deref().unwrap_or("3D finite-element run")
    );
    let _ = writeln!(
        s,
        "  train: {} at {:.2} m/s ({:.0} km/h), {:.3} s simulated",
        fem.train_label,
        fem.run.passage.speed,
        3.6 * fem.run.passage.speed,
        fem.run.passage.duration
    );
    let _ = writeln!(
        s,
        "  mesh: {ex} x {ey} x {ez} = {} hexahedra, {} nodes; layers: {}",
        model.elements,
        g.node_count(),
        fem.run.layer_names.join(", ")
    );
    let _ = writeln!(
        s,
        "  time step: soil {:.3e} s (stable {:.3e} s), rail {:.3e} s x {} substeps; {} steps",
        soil.time_step(),
        soil.stable_step(),
        model.track.rail().time_steps().1,
        model.track.substeps(),
        result.steps
    );
    let _ = writeln!(
        s,
        "  rail: largest deflection {:.3} mm at x = {:.1} m, largest rise {:.3} mm at x = {:.1} m",
        result.max_downward * 1e3,
        result.max_downward_x,
        result.max_upward * 1e3,
        result.max_upward_x
    );
    for ((name, _), h) in fem.run.receivers.iter().zip(&result.histories) {
        let (down, up) = peaks(h);
        let _ = writeln!(
            s,
            "  receiver {name}: down {:.3} mm, up {:.3} mm",
            down * 1e3,
            up * 1e3
        );
    }
    if let Some((lo, hi)) = result.contact {
        let _ = writeln!(
            s,
            "  quarter cars: contact force {:.1} to {:.1} kN on the model{}",
            lo / 1e3,
            hi / 1e3,
            if lo <= 0.0 {
                " (a wheel lost contact)"
            } else {
                ""
            }
        );
    }
    if let Some(g) = gravity {
        let _ = writeln!(
            s,
            "  self-weight (gravity.vtu): rail settles {:.3} mm on average ({} CG iterations); the train's displacements above are relative to it",
            mean(&g.rail) * 1e3,
            g.iterations
        );
    }
    let e = &result.energy;
    let _ = writeln!(
        s,
        "  energy (half model): work by the loads {:.4e} J, stored at the end {:.4e} J, dissipated and radiated {:.4e} J",
        e.work,
        e.kinetic + e.strain,
        e.dissipated()
    );
    let memory = stats.peak_memory.map_or(String::new(), |b| {
        format!(", peak memory {:.0} MB", b as f64 / 1e6)
    });
    let _ = writeln!(
        s,
        "  wall time {:.1} s (set-up {:.1} s), {:.2e} element updates/s on {} threads{memory}",
        stats.setup + stats.stepping,
        stats.setup,
        updates_per_second(model, result, stats),
        rayon::current_num_threads()
    );
    let _ = writeln!(s, "  outputs in {}", out.display());
    s
}
