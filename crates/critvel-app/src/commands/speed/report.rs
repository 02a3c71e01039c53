//! Text report of `critvel speed` (stdout), section by section: the result, the crossings, the
//! soil layers and the line speed.

use std::fmt::Write as _;
use std::path::Path;

use critvel_core::methods::dispersion::{DispersionResult, PERMISSIBLE_FRACTION};

use super::kmh;
use super::summary::{LayerJson, LineSpeedJson, SpeedSummary};
use critvel_case::Case;

/// The text report of the dispersion result `r` of `case` (its summary `summary`), the outputs
/// in `out`.
pub(super) fn report(
    case: &Case,
    r: &DispersionResult,
    summary: &SpeedSummary<'_>,
    out: &Path,
) -> String {
    let mut s = String::new();
    let title = case.raw.title.as_deref().unwrap_or("");
    let _ = writeln!(
        s,
        "critvel speed: dispersion method (thesis ch. 4)  {title}"
    );
    critical_speed(&mut s, r);
    crossings(&mut s, r);
    layers(&mut s, &summary.layers);
    if let Some(ls) = &summary.line_speed {
        line_speed(&mut s, ls);
    }
    let _ = writeln!(
        s,
        "\n  wrote {}/{{summary.json, dispersion.csv, dispersion.png, dispersion.svg}}",
        out.display()
    );
    s
}

/// The critical speed, its frequency and the permissible speed (or why there is none), the
/// rescan note and the warnings.
fn critical_speed(s: &mut String, r: &DispersionResult) {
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
            if let Some(why) = r.no_crossing() {
                let _ = writeln!(s, "  NO CRITICAL SPEED: {why}");
            }
        }
    }
    if r.rescanned {
        let _ = writeln!(
            s,
            "  note: the followed soil curves failed the check at the critical crossing and were \
             recomputed by full scans"
        );
    }
    for w in r.warnings() {
        let _ = writeln!(s, "  WARNING: {w}");
    }
}

/// The table of every crossing of a track branch with a soil mode.
fn crossings(s: &mut String, r: &DispersionResult) {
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
}

/// The table of the soil layers: thickness, depth, moduli, wave speeds and first resonances.
fn layers(s: &mut String, layers: &[LayerJson]) {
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
    let cell = |v: Option<f64>, w: usize, p: usize| {
        v.map_or(format!("{:>w$}", "-"), |v| format!("{v:>w$.p$}"))
    };
    for l in layers {
        let m = &l.material;
        let _ = writeln!(
            s,
            "    {:>5} {} {} {:>9.1} {:>6.3} {:>7.0} {:>8.1} {:>8.1} {:>8.1} {} {}",
            l.layer,
            cell(l.thickness, 7, 2),
            cell(Some(l.depth_top), 8, 2),
            m.youngs_modulus / 1e6,
            m.poisson_ratio,
            m.density,
            m.p_wave_speed,
            m.shear_wave_speed,
            m.rayleigh_wave_speed,
            cell(l.resonance_s_hz, 8, 2),
            cell(l.resonance_p_hz, 8, 2),
        );
    }
}

/// The line speed: its ground Mach ratio and track condition, the Mach cone and the verdict
/// against the permissible speed.
fn line_speed(s: &mut String, ls: &LineSpeedJson) {
    let _ = writeln!(
        s,
        "\n  line speed {:.2} m/s ({:.1} km/h): ground Mach ratio {:.3} (top-layer V_R {:.1} m/s, eq. 2.15) -> {} (Table 2.3)",
        ls.speed,
        ls.speed_kmh,
        ls.ground_mach_ratio,
        ls.top_layer_rayleigh_speed,
        ls.track_condition,
    );
    if let Some(a) = ls.mach_half_angle_deg {
        let _ = writeln!(s, "    Mach cone half-angle {a:.1} deg (eq. 2.16)");
    }
    if let (Some(ratio), Some(ok)) = (ls.ratio_to_critical_speed, ls.within_permissible_speed) {
        let verdict = if ok { "within" } else { "ABOVE" };
        let _ = writeln!(
            s,
            "    {:.0} % of the critical speed: {verdict} the permissible 70 %",
            100.0 * ratio
        );
    }
}
