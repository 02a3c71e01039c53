//! `critvel speed`: critical speed by the dispersion method (thesis ch. 4).

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use critvel_core::methods::dispersion::{
    critical_speed, Crossing, DispersionOptions, DispersionResult, PERMISSIBLE_FRACTION,
};
use critvel_core::methods::indicators::{
    ground_mach_ratio, layer_resonance, mach_half_angle, resonant_train_track_velocity,
    TrackCondition,
};
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::soil::Material;
use critvel_core::physics::track::Track;
use plotters::style::RGBColor;
use serde_json::{json, Value};

use crate::case::Case;
use crate::output::plot::{Curve, Level, LineChart, Marker};
use crate::output::{csv_table, json_number, write_file};

/// Outcome of the command for the exit code.
pub enum Outcome {
    /// A critical speed was found.
    Found,
    /// No crossing in the frequency range (outputs written, exit code non-zero).
    NoCrossing,
}

/// Runs the dispersion method on `case`, writes the outputs into `out`, prints the report
/// (or the JSON summary when `json` is set) on stdout.
pub fn run(case_path: &Path, case: &Case, out: &Path, json: bool) -> Result<Outcome> {
    let start = Instant::now();
    let options = DispersionOptions {
        search: ModeSearch {
            modes: case.modes,
            ..Default::default()
        },
        formulation: case.formulation,
    };
    let result = critical_speed(&case.profile, &case.track, &case.frequencies, &options)?;
    let wall = start.elapsed().as_secs_f64();

    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create output folder {}: {e}", out.display()))?;
    write_file(
        &out.join("dispersion.csv"),
        &dispersion_csv(&result, &case.track),
    )?;
    plot(
        case,
        &result,
        &out.join("dispersion.png"),
        &out.join("dispersion.svg"),
    )?;
    let summary = summary(case_path, case, &result, wall);
    write_file(
        &out.join("summary.json"),
        &serde_json::to_string_pretty(&summary)?,
    )?;

    if json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", report(case, &result, &summary, out));
    }
    Ok(if result.critical().is_some() {
        Outcome::Found
    } else {
        Outcome::NoCrossing
    })
}

fn dispersion_csv(r: &DispersionResult, track: &Track) -> String {
    let mut header = vec![
        "frequency_hz".to_string(),
        "track_phase_velocity".to_string(),
    ];
    header.extend((0..r.soil.len()).map(|m| format!("soil_mode_{m}")));
    let second_branch = track.branch_count() > 1;
    if second_branch {
        header.push("track_phase_velocity_branch_1".to_string());
    }
    let rows = r.frequencies.iter().enumerate().map(|(i, &f)| {
        let mut row = vec![Some(f), r.track[i][0]];
        row.extend(r.soil.iter().map(|mode| mode[i]));
        if second_branch {
            row.push(r.track[i][1]);
        }
        row
    });
    csv_table(&header, rows)
}

fn kmh(v: f64) -> f64 {
    v * 3.6
}

fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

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
fn layers_json(case: &Case) -> Vec<Value> {
    let mut depth = 0.0;
    let mut out = Vec::new();
    for (i, l) in case.profile.layers().iter().enumerate() {
        let mut v = material_json(&l.material);
        let fs = layer_resonance(l.material.shear_wave_speed(), l.thickness, 1);
        let fp = layer_resonance(l.material.p_wave_speed(), l.thickness, 1);
        v["layer"] = json!(i + 1);
        v["name"] = json!(case.raw.soil.layers[i].name);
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
    let mut hs = material_json(case.profile.half_space_material());
    hs["layer"] = json!(n + 1);
    hs["name"] = json!(case.raw.soil.layers[n].name);
    hs["thickness"] = Value::Null;
    hs["depth_top"] = json!(depth);
    hs["half_space"] = json!(true);
    out.push(hs);
    out
}

fn line_speed_json(case: &Case, critical: Option<&Crossing>) -> Value {
    let Some(v) = case.line_speed else {
        return Value::Null;
    };
    let top = case
        .profile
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

fn summary(case_path: &Path, case: &Case, r: &DispersionResult, wall: f64) -> Value {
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
        "line_speed": line_speed_json(case, crit.as_ref()),
        "layers": layers_json(case),
        "curves": curve_ranges(r),
        "input": {
            "case": case.raw,
            "track_resolved": track_json(&case.track),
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
fn warnings(r: &DispersionResult) -> Vec<String> {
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

fn track_json(t: &Track) -> Value {
    match t {
        Track::Ballasted(b) => json!({
            "kind": "ballasted",
            "rail_bending_stiffness": b.rail_bending_stiffness, "rail_mass": b.rail_mass,
            "railpad_stiffness": b.railpad_stiffness, "railpad_damping": b.railpad_damping,
            "sleeper_mass": b.sleeper_mass, "ballast_height": b.ballast_height,
            "ballast_youngs_modulus": b.ballast_youngs_modulus, "ballast_density": b.ballast_density,
            "half_width": b.half_width, "ballast_alpha": b.ballast_alpha,
            "foundation_stiffness": b.foundation_stiffness,
        }),
        Track::Slab(s) => json!({
            "kind": "slab",
            "rail_bending_stiffness": s.rail_bending_stiffness, "rail_mass": s.rail_mass,
            "railpad_stiffness": s.railpad_stiffness, "railpad_damping": s.railpad_damping,
            "slab_bending_stiffness": s.slab_bending_stiffness, "slab_mass": s.slab_mass,
            "foundation_stiffness": s.foundation_stiffness,
        }),
    }
}

fn fmt_range(v: Option<(f64, f64)>) -> String {
    v.map_or("none".into(), |(a, b)| format!("{a:.1}-{b:.1} m/s"))
}

fn no_crossing_message(r: &DispersionResult) -> String {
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

fn report(case: &Case, r: &DispersionResult, summary: &Value, out: &Path) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let title = case.raw.title.as_deref().unwrap_or("");
    let _ = writeln!(
        s,
        "critvel speed: dispersion method (thesis ch. 4)  {title}"
    );
    match r.critical() {
        Some(c) => {
            let p = PERMISSIBLE_FRACTION * c.speed;
            let _ = writeln!(
                s,
                "  critical speed     {:8.2} m/s  ({:6.1} km/h) at {:.2} Hz",
                c.speed,
                kmh(c.speed),
                c.frequency
            );
            let _ = writeln!(
                s,
                "  permissible (70 %) {:8.2} m/s  ({:6.1} km/h)",
                p,
                kmh(p)
            );
        }
        None => {
            let _ = writeln!(s, "  NO CRITICAL SPEED: {}", no_crossing_message(r));
        }
    }
    for w in warnings(r) {
        let _ = writeln!(s, "  WARNING: {w}");
    }
    let _ = writeln!(s, "\n  crossings (track branch x soil mode):");
    let _ = writeln!(
        s,
        "    {:>10} {:>9} {:>10} {:>6} {:>7}",
        "speed m/s", "km/h", "freq Hz", "mode", "branch"
    );
    for c in &r.crossings {
        let _ = writeln!(
            s,
            "    {:>10.2} {:>9.1} {:>10.3} {:>6} {:>7}",
            c.speed,
            kmh(c.speed),
            c.frequency,
            c.soil_mode,
            c.track_branch
        );
    }
    if r.crossings.is_empty() {
        let _ = writeln!(s, "    none");
    }
    let _ = writeln!(
        s,
        "\n  soil layers (V_R exact; f1 = V (2n-1)/(4H), n = 1, eq. 2.17):"
    );
    let _ = writeln!(
        s,
        "    {:>5} {:>7} {:>8} {:>9} {:>6} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "layer",
        "h m",
        "top m",
        "E MPa",
        "nu",
        "rho",
        "Vp m/s",
        "Vs m/s",
        "VR m/s",
        "f1(S) Hz",
        "f1(P) Hz"
    );
    for l in summary["layers"].as_array().into_iter().flatten() {
        let num = |k: &str| l[k].as_f64();
        let cell = |k: &str, w: usize, p: usize| {
            num(k).map_or(format!("{:>w$}", "-"), |v| format!("{v:>w$.p$}"))
        };
        let _ = writeln!(
            s,
            "    {:>5} {} {} {:>9.1} {:>6.3} {:>7.0} {:>8.1} {:>8.1} {:>8.1} {} {}",
            l["layer"].as_u64().unwrap_or(0),
            cell("thickness", 7, 2),
            cell("depth_top", 8, 2),
            num("youngs_modulus").unwrap_or(0.0) / 1e6,
            num("poisson_ratio").unwrap_or(0.0),
            num("density").unwrap_or(0.0),
            num("p_wave_speed").unwrap_or(0.0),
            num("shear_wave_speed").unwrap_or(0.0),
            num("rayleigh_wave_speed").unwrap_or(0.0),
            cell("resonance_s_hz", 8, 2),
            cell("resonance_p_hz", 8, 2),
        );
    }
    let ls = &summary["line_speed"];
    if !ls.is_null() {
        let _ = writeln!(
            s,
            "\n  line speed {:.2} m/s ({:.1} km/h): ground Mach ratio {:.3} (top-layer V_R {:.1} m/s, eq. 2.15) -> {} (Table 2.3)",
            ls["speed"].as_f64().unwrap_or(0.0),
            ls["speed_kmh"].as_f64().unwrap_or(0.0),
            ls["ground_mach_ratio"].as_f64().unwrap_or(0.0),
            ls["top_layer_rayleigh_speed"].as_f64().unwrap_or(0.0),
            ls["track_condition"].as_str().unwrap_or(""),
        );
        if let Some(a) = ls["mach_half_angle_deg"].as_f64() {
            let _ = writeln!(s, "    Mach cone half-angle {a:.1} deg (eq. 2.16)");
        }
        if let (Some(ratio), Some(ok)) = (
            ls["ratio_to_critical_speed"].as_f64(),
            ls["within_permissible_speed"].as_bool(),
        ) {
            let verdict = if ok { "within" } else { "ABOVE" };
            let _ = writeln!(
                s,
                "    {:.0} % of the critical speed: {verdict} the permissible 70 %",
                100.0 * ratio
            );
        }
    }
    let _ = writeln!(
        s,
        "\n  wrote {}/{{summary.json, dispersion.csv, dispersion.png, dispersion.svg}}",
        out.display()
    );
    s
}

const TRACK_COLOR: RGBColor = RGBColor(0, 70, 160);
const MODE_COLORS: [RGBColor; 4] = [
    RGBColor(200, 90, 0),
    RGBColor(0, 140, 70),
    RGBColor(130, 60, 160),
    RGBColor(120, 120, 120),
];

fn plot(case: &Case, r: &DispersionResult, png: &Path, svg: &Path) -> Result<()> {
    let fmax = r.frequencies[r.frequencies.len() - 1];
    let fmin = r.frequencies[0];
    let soil_max = r
        .soil
        .iter()
        .flatten()
        .flatten()
        .fold(0.0_f64, |a, &b| a.max(b));
    let ymax = (soil_max * 1.5).max(r.critical().map_or(0.0, |c| c.speed * 1.5));
    let mut curves = vec![Curve {
        label: match case.track {
            Track::Ballasted(_) => "ballasted track (eq. 4.1)".into(),
            Track::Slab(_) => "slab track (eq. 4.2)".into(),
        },
        points: r
            .frequencies
            .iter()
            .zip(&r.track)
            .map(|(&f, t)| (f, t[0]))
            .collect(),
        color: TRACK_COLOR,
        dashed: false,
        width: 3,
    }];
    if r.track.iter().any(|t| t[1].is_some()) {
        curves.push(Curve {
            label: "track, rail-on-pad branch".into(),
            points: r
                .frequencies
                .iter()
                .zip(&r.track)
                .map(|(&f, t)| (f, t[1]))
                .collect(),
            color: TRACK_COLOR,
            dashed: true,
            width: 2,
        });
    }
    for (m, mode) in r.soil.iter().enumerate() {
        if mode.iter().all(Option::is_none) {
            continue;
        }
        curves.push(Curve {
            label: if m == 0 {
                "soil, fundamental Rayleigh mode".into()
            } else {
                format!("soil, Rayleigh mode {m}")
            },
            points: r
                .frequencies
                .iter()
                .zip(mode)
                .map(|(&f, c)| (f, *c))
                .collect(),
            color: MODE_COLORS[m.min(MODE_COLORS.len() - 1)],
            dashed: m > 0,
            width: if m == 0 { 3 } else { 2 },
        });
    }
    let mut levels = Vec::new();
    let mut markers = Vec::new();
    if let Some(c) = r.critical() {
        markers.push(Marker {
            label: format!(
                "critical {:.1} m/s ({:.0} km/h), {:.1} Hz",
                c.speed,
                kmh(c.speed),
                c.frequency
            ),
            x: c.frequency,
            y: c.speed,
        });
        levels.push(Level {
            label: format!(
                "permissible 70 %: {:.1} m/s",
                PERMISSIBLE_FRACTION * c.speed
            ),
            y: PERMISSIBLE_FRACTION * c.speed,
            color: RGBColor(200, 0, 0),
        });
    }
    if let Some(v) = case.line_speed {
        levels.push(Level {
            label: format!("line speed {:.1} m/s ({:.0} km/h)", v, kmh(v)),
            y: v,
            color: RGBColor(60, 60, 60),
        });
    }
    let title = match case.raw.title.as_deref() {
        Some(t) => format!("Dispersion curves: {t}"),
        None => "Dispersion curves: track and layered soil".into(),
    };
    LineChart {
        title,
        x_label: "Frequency (Hz)".into(),
        y_label: "Phase velocity (m/s)".into(),
        x_range: (0.0_f64.min(fmin), fmax),
        y_range: (0.0, ymax),
        curves,
        levels,
        markers,
    }
    .write(png, svg)
}
