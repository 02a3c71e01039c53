//! `summary.json` and the text report of `critvel daf`.

use std::fmt::Write as _;
use std::path::Path;

use critvel_core::methods::semi_analytical::{DafCurve, SpeedResponse, LEAD, QUASI_STATIC_SPEED};
use critvel_core::physics::foundation::Foundation;
use serde_json::{json, Value};

use super::MethodOne;
use crate::case::daf::DafCase;
use crate::case::Case;
use crate::commands::speed::summary::{layers_json, track_json};
use crate::output::json_number;

/// The response with the largest value of `key`.
pub(super) fn largest(curve: &DafCurve, key: impl Fn(&SpeedResponse) -> f64) -> &SpeedResponse {
    curve
        .speeds
        .iter()
        .max_by(|a, b| key(a).total_cmp(&key(b)))
        .expect("at least one speed")
}

pub(super) fn summary(
    case_path: &Path,
    case: &Case,
    daf: &DafCase,
    curve: &DafCurve,
    method_one: &MethodOne,
    wall: f64,
) -> Value {
    let down = largest(curve, |r| r.max_downward);
    let up = largest(curve, |r| r.max_upward);
    let rows: Vec<Value> = curve
        .speeds
        .iter()
        .zip(curve.daf())
        .enumerate()
        .map(|(i, (r, d))| {
            let mut v = json!({
                "speed": r.speed,
                "max_downward": json_number(r.max_downward),
                "max_upward": json_number(r.max_upward),
                "daf": json_number(d),
                "ground_evaluations": r.ground_evaluations,
            });
            if let Some(f) = daf.factors.get(i) {
                v["modulus_factors"] = json!(f);
            }
            v
        })
        .collect();
    let ground = match &daf.reference {
        Foundation::Winkler(w) => json!({
            "kind": "winkler",
            "stiffness": w.stiffness,
            "viscous_damping": w.viscous_damping,
        }),
        Foundation::Soil(_) => json!({
            "kind": "soil",
            "contact_half_width": daf.contact_half_width,
            "layers_per_wavelength": daf.layers_per_wavelength,
            "layers": daf.profile.as_ref().map(|p| layers_json(case, p)),
        }),
    };
    let (c1, f1, note) = match method_one {
        Ok(Some((c, f))) => (json!(c), json!(f), Value::Null),
        Ok(None) => (
            Value::Null,
            Value::Null,
            json!("the track and soil dispersion curves do not cross in the frequency range"),
        ),
        Err(why) => (Value::Null, Value::Null, json!(why)),
    };
    let g = curve.grid;
    json!({
        "title": case.raw.title,
        "case": case_path.display().to_string(),
        "method": "semi-analytical (thesis ch. 5)",
        "speed_of_max_downward": down.speed,
        "max_downward": json_number(down.max_downward),
        "speed_of_max_upward": up.speed,
        "max_upward": json_number(up.max_upward),
        "quasi_static_max_downward": json_number(curve.reference.max_downward),
        "quasi_static_speed": QUASI_STATIC_SPEED,
        "daf": rows,
        "dispersion_critical_speed": c1,
        "dispersion_critical_frequency": f1,
        "dispersion_note": note,
        "train": {
            "description": daf.train_label,
            "axles": daf.train.axles().len(),
            "length": daf.train.length(),
            "total_load": daf.train.total_load(),
        },
        "track": track_json(&daf.track.track),
        "ground": ground,
        "wavenumber_grid": {
            "automatic": daf.grid_automatic,
            "points": g.n,
            "step": g.dk,
            "window_length": g.window_length(),
            "max_wavenumber": g.max_wavenumber(),
            "output_spacing": g.spacing(),
        },
        "history_start": format!("time 0: the train front {LEAD} m before the observation point"),
        "units": {
            "speed": "m/s", "displacement": "m (downward positive; max_upward is the largest rise above rest)",
            "time": "s", "wavenumber": "rad/m", "frequency": "Hz",
        },
        "wall_time_s": wall,
    })
}

pub(super) fn report(
    case: &Case,
    daf: &DafCase,
    curve: &DafCurve,
    method_one: &MethodOne,
    out: &Path,
    wall: f64,
) -> String {
    let mut s = String::new();
    if let Some(t) = &case.raw.title {
        let _ = writeln!(s, "{t}");
    }
    let _ = writeln!(
        s,
        "Semi-analytical model (thesis ch. 5): {} on a {} track, {}",
        daf.train_label,
        daf.track.name,
        match &daf.reference {
            Foundation::Winkler(_) => "Winkler bed".to_string(),
            Foundation::Soil(_) => format!(
                "thin-layer soil ({} layers over a half-space)",
                daf.profile.as_ref().map_or(0, |p| p.layers().len())
            ),
        }
    );
    let g = curve.grid;
    let _ = writeln!(
        s,
        "Wavenumber grid ({}): {} points, dk = {:.5} rad/m (window {:.0} m), up to {:.1} rad/m",
        if daf.grid_automatic {
            "automatic"
        } else {
            "from the case file"
        },
        g.n,
        g.dk,
        g.window_length(),
        g.max_wavenumber()
    );
    let _ = writeln!(
        s,
        "Quasi-static peak: {:.3} mm\n",
        curve.reference.max_downward * 1e3
    );
    let _ = writeln!(s, "  speed (m/s)  down (mm)  up (mm)    DAF");
    for (r, d) in curve.speeds.iter().zip(curve.daf()) {
        let _ = writeln!(
            s,
            "  {:>11.2}  {:>9.3}  {:>7.3}  {:>5.3}",
            r.speed,
            r.max_downward * 1e3,
            r.max_upward * 1e3,
            d
        );
    }
    let down = largest(curve, |r| r.max_downward);
    let up = largest(curve, |r| r.max_upward);
    let _ = writeln!(
        s,
        "\nLargest settlement {:.3} mm at {} m/s; largest uplift {:.3} mm at {} m/s",
        down.max_downward * 1e3,
        down.speed,
        up.max_upward * 1e3,
        up.speed
    );
    match method_one {
        Ok(Some((c, f))) => {
            let how = if daf.profile.is_some() {
                "Dispersion method (ch. 4) on the same track and soil"
            } else {
                "Beam on a Winkler bed, closed form"
            };
            let _ = writeln!(s, "{how}: critical speed {c:.2} m/s at {f:.2} Hz");
        }
        Ok(None) => {
            let _ = writeln!(
                s,
                "Dispersion method (ch. 4): no crossing in the frequency range"
            );
        }
        Err(why) => {
            let _ = writeln!(s, "Dispersion method (ch. 4): not applicable ({why})");
        }
    }
    let _ = writeln!(
        s,
        "Outputs in {}: histories.csv, peaks.csv, summary.json, histories.png/svg, peaks.png/svg ({wall:.1} s)",
        out.display()
    );
    s
}
