//! `summary.json` of `critvel speed`: every number of the report, machine readable, with the
//! resolved input, tool version and wall time.

use std::path::Path;

use critvel_core::methods::dispersion::{Crossing, DispersionResult, PERMISSIBLE_FRACTION};
use critvel_core::methods::indicators::{
    ground_mach_ratio, layer_resonance, mach_half_angle, resonant_train_track_velocity,
    TrackCondition,
};
use critvel_core::physics::soil::{Material, Profile};
use critvel_core::physics::track::Track;
use serde_json::{json, Value};

use super::{kmh, range};
use crate::case::Case;
use crate::output::json_number;

fn crossing_json(c: &Crossing) -> Value {
    json!({
        "speed": json_number(c.speed),
        "speed_kmh": json_number(kmh(c.speed)),
        "frequency": json_number(c.frequency),
        "soil_mode": c.soil_mode,
        "track_branch": c.track_branch,
    })
}

fn material_json(m: &Material) -> Value {
    json!({
        "youngs_modulus": m.youngs_modulus,
        "shear_modulus": m.shear_modulus(),
        "poisson_ratio": m.poisson_ratio,
        "density": m.density,
        "damping": m.damping,
        "p_wave_speed": m.p_wave_speed(),
        "shear_wave_speed": m.shear_wave_speed(),
        "rayleigh_wave_speed": m.rayleigh_wave_speed(),
    })
}

/// Per-layer table: depth, material, wave speeds, quarter-wavelength resonances (eq. 2.17) and
/// V_RTT (eq. 2.18) when a bogie spacing is given.
/// The `name` of layer `i` (0-based) in the case file.
fn layer_name(case: &Case, i: usize) -> Option<String> {
    case.raw
        .soil
        .as_ref()
        .and_then(|s| s.layers.get(i))
        .and_then(|l| l.name.clone())
}

pub(crate) fn layers_json(case: &Case, profile: &Profile) -> Vec<Value> {
    let mut depth = 0.0;
    let mut out = Vec::new();
    for (i, l) in profile.layers().iter().enumerate() {
        let mut v = material_json(&l.material);
        let fs = layer_resonance(l.material.shear_wave_speed(), l.thickness, 1);
        let fp = layer_resonance(l.material.p_wave_speed(), l.thickness, 1);
        v["layer"] = json!(i + 1);
        v["name"] = json!(layer_name(case, i));
        v["thickness"] = json!(l.thickness);
        v["depth_top"] = json!(depth);
        v["resonance_s_hz"] = json!(fs);
        v["resonance_p_hz"] = json!(fp);
        if let Some(lp) = case.bogie_spacing {
            v["v_rtt_s"] = json!(resonant_train_track_velocity(lp, fs));
            v["v_rtt_p"] = json!(resonant_train_track_velocity(lp, fp));
        }
        depth += l.thickness;
        out.push(v);
    }
    let n = out.len();
    let mut hs = material_json(profile.half_space_material());
    hs["layer"] = json!(n + 1);
    hs["name"] = json!(layer_name(case, n));
    hs["thickness"] = Value::Null;
    hs["depth_top"] = json!(depth);
    hs["half_space"] = json!(true);
    out.push(hs);
    out
}

fn line_speed_json(case: &Case, profile: &Profile, critical: Option<&Crossing>) -> Value {
    let Some(v) = case.line_speed else {
        return Value::Null;
    };
    let top = profile
        .materials()
        .next()
        .expect("a profile has a material");
    let vr = top.rayleigh_wave_speed();
    let gm = ground_mach_ratio(v, vr);
    json!({
        "speed": v,
        "speed_kmh": kmh(v),
        "top_layer_rayleigh_speed": vr,
        "ground_mach_ratio": gm,
        "track_condition": TrackCondition::from_mach_ratio(gm).label(),
        "mach_half_angle_deg": mach_half_angle(gm).map(f64::to_degrees),
        "ratio_to_critical_speed": critical.map(|c| v / c.speed),
        "within_permissible_speed": critical.map(|c| v <= PERMISSIBLE_FRACTION * c.speed),
    })
}

fn curve_ranges(r: &DispersionResult) -> Value {
    let track = range(r.track.iter().filter_map(|t| t[0]));
    let freq_of = |sel: &dyn Fn(usize) -> bool| {
        range(
            r.frequencies
                .iter()
                .enumerate()
                .filter(|(i, _)| sel(*i))
                .map(|(_, f)| *f),
        )
    };
    let mut modes = Vec::new();
    for (m, mode) in r.soil.iter().enumerate() {
        let v = range(mode.iter().flatten().copied());
        modes.push(json!({
            "soil_mode": m,
            "phase_velocity_range": v.map(|(a, b)| [a, b]),
            "frequency_range": freq_of(&|i| mode[i].is_some()).map(|(a, b)| [a, b]),
        }));
    }
    json!({
        "track_phase_velocity_range": track.map(|(a, b)| [a, b]),
        "track_frequency_range": freq_of(&|i| r.track[i][0].is_some()).map(|(a, b)| [a, b]),
        "track_stop_band_points": r.track.iter().filter(|t| t[0].is_none()).count(),
        "soil_modes": modes,
    })
}

pub(super) fn summary(
    case_path: &Path,
    case: &Case,
    profile: &Profile,
    track: &Track,
    r: &DispersionResult,
    wall: f64,
) -> Value {
    let crit = r.critical();
    let message = match &crit {
        Some(_) => Value::Null,
        None => json!(no_crossing_message(r)),
    };
    json!({
        "tool": {"name": "critvel", "version": env!("CARGO_PKG_VERSION"), "command": "speed"},
        "case_file": case_path.display().to_string(),
        "title": case.raw.title,
        "critical_speed": crit.map(|c| c.speed),
        "critical_speed_kmh": crit.map(|c| kmh(c.speed)),
        "critical_frequency": crit.map(|c| c.frequency),
        "permissible_speed": crit.map(|c| PERMISSIBLE_FRACTION * c.speed),
        "permissible_speed_kmh": crit.map(|c| kmh(PERMISSIBLE_FRACTION * c.speed)),
        "permissible_fraction": PERMISSIBLE_FRACTION,
        "intersections": r.crossings.iter().map(crossing_json).collect::<Vec<_>>(),
        "message": message,
        "warnings": warnings(r),
        "soil_curves_rescanned": r.rescanned,
        "line_speed": line_speed_json(case, profile, crit.as_ref()),
        "layers": layers_json(case, profile),
        "curves": curve_ranges(r),
        "input": {
            "case": case.raw,
            "track_resolved": track_json(track),
            "frequency_count": r.frequencies.len(),
            "frequency_min": r.frequencies.first(),
            "frequency_max": r.frequencies.last(),
            "soil_modes": case.modes,
            "formulation": format!("{:?}", case.formulation),
        },
        "wall_time_s": wall,
    })
}

/// Numerical conditions the user must know about (not errors: the outputs are still valid).
pub(crate) fn warnings(r: &DispersionResult) -> Vec<String> {
    let mut w = Vec::new();
    let untrapped = r.untrapped_frequencies();
    if let (Some(a), Some(b)) = (untrapped.first(), untrapped.last()) {
        w.push(format!(
            "the fundamental soil mode is not trapped (faster than the half-space shear wave, it leaks) at {} of {} \
             grid frequencies, between {a} and {b} Hz: no soil curve and no crossing there",
            untrapped.len(),
            r.frequencies.len()
        ));
    }
    for u in &r.unlocated {
        w.push(format!(
            "a crossing of track branch {} with soil mode {} lies between {} and {} Hz but could not be \
             located (a curve ends inside the interval): refine [frequencies]",
            u.track_branch, u.soil_mode, u.frequency_range.0, u.frequency_range.1
        ));
    }
    w
}

/// The resolved track parameters (SI units), as in `input.track_resolved`.
pub(crate) fn track_json(t: &Track) -> Value {
    match t {
        Track::Ballasted(b) => json!({
            "kind": "ballasted",
            "rail_bending_stiffness": b.rail_bending_stiffness, "rail_mass": b.rail_mass,
            "railpad_stiffness": b.railpad_stiffness, "railpad_damping": b.railpad_damping,
            "sleeper_mass": b.sleeper_mass, "ballast_height": b.ballast_height,
            "ballast_youngs_modulus": b.ballast_youngs_modulus, "ballast_density": b.ballast_density,
            "half_width": b.half_width, "ballast_alpha": b.ballast_alpha,
            "foundation_stiffness": b.foundation_stiffness, "ballast_damping": b.ballast_damping,
        }),
        Track::Slab(s) => json!({
            "kind": "slab",
            "rail_bending_stiffness": s.rail_bending_stiffness, "rail_mass": s.rail_mass,
            "railpad_stiffness": s.railpad_stiffness, "railpad_damping": s.railpad_damping,
            "slab_bending_stiffness": s.slab_bending_stiffness, "slab_mass": s.slab_mass,
            "foundation_stiffness": s.foundation_stiffness,
        }),
        Track::Beam(b) => json!({
            "kind": "beam",
            "rail_bending_stiffness": b.rail_bending_stiffness, "rail_mass": b.rail_mass,
            "foundation_stiffness": b.foundation_stiffness,
        }),
    }
}

fn fmt_range(v: Option<(f64, f64)>) -> String {
    v.map_or("none".into(), |(a, b)| format!("{a:.1}-{b:.1} m/s"))
}

pub(crate) fn no_crossing_message(r: &DispersionResult) -> String {
    let track = range(r.track.iter().filter_map(|t| t[0]));
    let soil = range(r.soil[0].iter().flatten().copied());
    format!(
        "no crossing of the track curve with the fundamental soil mode between {} and {} Hz: \
         track phase velocity {}, soil fundamental mode {}; widen [frequencies]",
        r.frequencies[0],
        r.frequencies[r.frequencies.len() - 1],
        fmt_range(track),
        fmt_range(soil),
    )
}
