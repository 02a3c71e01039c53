//! `summary.json` of `critvel speed`: every number of the report, machine readable, with the
//! resolved input and the provenance (tool, version, threads, wall time).

use std::path::Path;

use critvel_core::methods::dispersion::{Crossing, DispersionResult, PERMISSIBLE_FRACTION};
use critvel_core::methods::indicators::{
    ground_mach_ratio, layer_resonance, mach_half_angle, resonant_train_track_velocity,
    TrackCondition,
};
use critvel_core::physics::soil::{Material, Profile};
use critvel_core::physics::track::{BallastedTrack, BeamTrack, SlabTrack, Track};
use serde::Serialize;

use super::kmh;
use crate::output::Provenance;
use critvel_case::{Case, CaseFile};
use critvel_core::numerics::span;

/// `summary.json` of `critvel speed`.
#[derive(Serialize)]
pub(super) struct SpeedSummary<'a> {
    /// What ran, on what, for how long.
    pub provenance: Provenance,
    /// The case file, as given on the command line.
    pub case_file: String,
    pub title: &'a Option<String>,
    /// The critical speed (m/s, km/h) and frequency (Hz); null without a crossing.
    pub critical_speed: Option<f64>,
    pub critical_speed_kmh: Option<f64>,
    pub critical_frequency: Option<f64>,
    /// 70 % of the critical speed (m/s, km/h).
    pub permissible_speed: Option<f64>,
    pub permissible_speed_kmh: Option<f64>,
    /// The permissible fraction of the critical speed (0.7).
    pub permissible_fraction: f64,
    /// Every crossing of a track branch with a soil mode.
    pub intersections: Vec<CrossingJson>,
    /// Why there is no critical speed; null when there is one.
    pub message: Option<String>,
    pub warnings: Vec<String>,
    /// Whether the followed soil curves were recomputed by full scans.
    pub soil_curves_rescanned: bool,
    /// The line speed against the ground and the critical speed; null without a line speed.
    pub line_speed: Option<LineSpeedJson>,
    pub layers: Vec<LayerJson>,
    pub curves: CurvesJson,
    pub input: SpeedInput<'a>,
}

/// One crossing: speed (m/s, km/h), frequency (Hz), soil mode and track branch (0 first).
#[derive(Serialize)]
pub(super) struct CrossingJson {
    pub speed: f64,
    pub speed_kmh: f64,
    pub frequency: f64,
    pub soil_mode: usize,
    pub track_branch: usize,
}

impl From<&Crossing> for CrossingJson {
    fn from(c: &Crossing) -> Self {
        Self {
            speed: c.speed,
            speed_kmh: kmh(c.speed),
            frequency: c.frequency,
            soil_mode: c.soil_mode,
            track_branch: c.track_branch,
        }
    }
}

/// A material's constants (Pa, -, kg/m3, -) and wave speeds (m/s).
#[derive(Serialize)]
pub(crate) struct MaterialJson {
    pub youngs_modulus: f64,
    pub shear_modulus: f64,
    pub poisson_ratio: f64,
    pub density: f64,
    pub damping: f64,
    pub p_wave_speed: f64,
    pub shear_wave_speed: f64,
    pub rayleigh_wave_speed: f64,
}

impl From<&Material> for MaterialJson {
    fn from(m: &Material) -> Self {
        Self {
            youngs_modulus: m.youngs_modulus,
            shear_modulus: m.shear_modulus(),
            poisson_ratio: m.poisson_ratio,
            density: m.density,
            damping: m.damping,
            p_wave_speed: m.p_wave_speed(),
            shear_wave_speed: m.shear_wave_speed(),
            rayleigh_wave_speed: m.rayleigh_wave_speed(),
        }
    }
}

/// One soil layer, or the half-space (the last entry).
#[derive(Serialize)]
pub(crate) struct LayerJson {
    /// 1 at the top.
    pub layer: usize,
    /// Its `name` in the case file.
    pub name: Option<String>,
    /// m; null for the half-space.
    pub thickness: Option<f64>,
    /// Depth of its top (m).
    pub depth_top: f64,
    #[serde(flatten)]
    pub material: MaterialJson,
    /// The first quarter-wavelength resonances of the S and P waves (Hz, eq. 2.17); a layer
    /// only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resonance_s_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resonance_p_hz: Option<f64>,
    /// V_RTT of those resonances (m/s, eq. 2.18); a layer only, with a bogie spacing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub v_rtt_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub v_rtt_p: Option<f64>,
    /// Written (true) for the half-space only.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub half_space: bool,
}

/// The `name` of layer `i` (0-based) in the case file.
fn layer_name(case: &Case, i: usize) -> Option<String> {
    case.raw
        .soil
        .as_ref()
        .and_then(|s| s.layers.get(i))
        .and_then(|l| l.name.clone())
}

/// Per-layer table: depth, material, wave speeds, quarter-wavelength resonances (eq. 2.17) and
/// V_RTT (eq. 2.18) when a bogie spacing is given; the half-space last.
pub(crate) fn layers_json(case: &Case, profile: &Profile) -> Vec<LayerJson> {
    let mut depth = 0.0;
    let mut out = Vec::new();
    for (i, l) in profile.layers().iter().enumerate() {
        let fs = layer_resonance(l.material.shear_wave_speed(), l.thickness, 1);
        let fp = layer_resonance(l.material.p_wave_speed(), l.thickness, 1);
        let v_rtt = |f| {
            case.bogie_spacing
                .map(|lp| resonant_train_track_velocity(lp, f))
        };
        out.push(LayerJson {
            layer: i + 1,
            name: layer_name(case, i),
            thickness: Some(l.thickness),
            depth_top: depth,
            material: (&l.material).into(),
            resonance_s_hz: Some(fs),
            resonance_p_hz: Some(fp),
            v_rtt_s: v_rtt(fs),
            v_rtt_p: v_rtt(fp),
            half_space: false,
        });
        depth += l.thickness;
    }
    let n = out.len();
    out.push(LayerJson {
        layer: n + 1,
        name: layer_name(case, n),
        thickness: None,
        depth_top: depth,
        material: profile.half_space_material().into(),
        resonance_s_hz: None,
        resonance_p_hz: None,
        v_rtt_s: None,
        v_rtt_p: None,
        half_space: true,
    });
    out
}

/// The line speed (m/s, km/h) against the top layer's Rayleigh wave (eq. 2.15-2.16, Table 2.3)
/// and the critical speed.
#[derive(Serialize)]
pub(super) struct LineSpeedJson {
    pub speed: f64,
    pub speed_kmh: f64,
    /// m/s.
    pub top_layer_rayleigh_speed: f64,
    pub ground_mach_ratio: f64,
    /// Table 2.3: "sub-critical", "critical", ...
    pub track_condition: &'static str,
    /// Degrees; null below the Rayleigh speed.
    pub mach_half_angle_deg: Option<f64>,
    /// Line speed / critical speed; null without a critical speed.
    pub ratio_to_critical_speed: Option<f64>,
    /// Line speed <= 70 % of the critical speed; null without a critical speed.
    pub within_permissible_speed: Option<bool>,
}

fn line_speed_json(
    case: &Case,
    profile: &Profile,
    critical: Option<&Crossing>,
) -> Option<LineSpeedJson> {
    let v = case.line_speed?;
    let top = profile
        .materials()
        .next()
        .expect("a profile has a material");
    let vr = top.rayleigh_wave_speed();
    let gm = ground_mach_ratio(v, vr);
    Some(LineSpeedJson {
        speed: v,
        speed_kmh: kmh(v),
        top_layer_rayleigh_speed: vr,
        ground_mach_ratio: gm,
        track_condition: TrackCondition::from_mach_ratio(gm).label(),
        mach_half_angle_deg: mach_half_angle(gm).map(f64::to_degrees),
        ratio_to_critical_speed: critical.map(|c| v / c.speed),
        within_permissible_speed: critical.map(|c| v <= PERMISSIBLE_FRACTION * c.speed),
    })
}

/// The ranges of the curves on the grid: phase velocities (m/s) and frequencies (Hz), as
/// [min, max], null where a curve has no point.
#[derive(Serialize)]
pub(super) struct CurvesJson {
    pub track_phase_velocity_range: Option<[f64; 2]>,
    pub track_frequency_range: Option<[f64; 2]>,
    /// Grid frequencies without a track curve (its stop band).
    pub track_stop_band_points: usize,
    pub soil_modes: Vec<ModeCurveJson>,
}

/// The ranges of one soil mode's curve.
#[derive(Serialize)]
pub(super) struct ModeCurveJson {
    /// 0 = fundamental.
    pub soil_mode: usize,
    pub phase_velocity_range: Option<[f64; 2]>,
    pub frequency_range: Option<[f64; 2]>,
}

fn curve_ranges(r: &DispersionResult) -> CurvesJson {
    let pair = |v: Option<(f64, f64)>| v.map(|(a, b)| [a, b]);
    let freq_of = |sel: &dyn Fn(usize) -> bool| {
        pair(span(
            r.frequencies
                .iter()
                .enumerate()
                .filter(|(i, _)| sel(*i))
                .map(|(_, f)| *f),
        ))
    };
    let soil_modes = r
        .soil
        .iter()
        .enumerate()
        .map(|(m, mode)| ModeCurveJson {
            soil_mode: m,
            phase_velocity_range: pair(span(mode.iter().flatten().copied())),
            frequency_range: freq_of(&|i| mode[i].is_some()),
        })
        .collect();
    CurvesJson {
        track_phase_velocity_range: pair(span(r.track.iter().filter_map(|t| t[0]))),
        track_frequency_range: freq_of(&|i| r.track[i][0].is_some()),
        track_stop_band_points: r.track.iter().filter(|t| t[0].is_none()).count(),
        soil_modes,
    }
}

/// The resolved input of `critvel speed`.
#[derive(Serialize)]
pub(super) struct SpeedInput<'a> {
    /// The case file as read.
    pub case: &'a CaseFile,
    pub track_resolved: TrackJson<'a>,
    /// The frequency grid: points, lowest and highest (Hz).
    pub frequency_count: usize,
    pub frequency_min: Option<f64>,
    pub frequency_max: Option<f64>,
    /// Soil modes computed.
    pub soil_modes: usize,
    /// The secular function ("FastDelta" or "Compound").
    pub formulation: String,
}

pub(super) fn summary<'a>(
    case_path: &Path,
    case: &'a Case,
    profile: &Profile,
    track: &'a Track,
    r: &DispersionResult,
    wall: f64,
) -> SpeedSummary<'a> {
    let crit = r.critical();
    SpeedSummary {
        provenance: Provenance::new("speed", wall),
        case_file: case_path.display().to_string(),
        title: &case.raw.title,
        critical_speed: crit.map(|c| c.speed),
        critical_speed_kmh: crit.map(|c| kmh(c.speed)),
        critical_frequency: crit.map(|c| c.frequency),
        permissible_speed: crit.map(|c| PERMISSIBLE_FRACTION * c.speed),
        permissible_speed_kmh: crit.map(|c| kmh(PERMISSIBLE_FRACTION * c.speed)),
        permissible_fraction: PERMISSIBLE_FRACTION,
        intersections: r.crossings.iter().map(CrossingJson::from).collect(),
        message: r.no_crossing().map(|n| n.to_string()),
        warnings: r.warnings().iter().map(ToString::to_string).collect(),
        soil_curves_rescanned: r.rescanned,
        line_speed: line_speed_json(case, profile, crit.as_ref()),
        layers: layers_json(case, profile),
        curves: curve_ranges(r),
        input: SpeedInput {
            case: &case.raw,
            track_resolved: track.into(),
            frequency_count: r.frequencies.len(),
            frequency_min: r.frequencies.first().copied(),
            frequency_max: r.frequencies.last().copied(),
            soil_modes: case.modes,
            formulation: format!("{:?}", case.formulation),
        },
    }
}

/// The resolved track: its `kind` and its parameters (SI units, under the case-file keys), as
/// in `input.track_resolved`.
#[derive(Serialize)]
pub(crate) struct TrackJson<'a> {
    /// "ballasted", "slab" or "beam", as the case file's `kind`.
    pub kind: &'static str,
    #[serde(flatten)]
    parameters: TrackParameters<'a>,
}

/// The parameters of each kind of track.
#[derive(Serialize)]
#[serde(untagged)]
enum TrackParameters<'a> {
    Ballasted(&'a BallastedTrack),
    Slab(&'a SlabTrack),
    Beam(&'a BeamTrack),
}

impl<'a> From<&'a Track> for TrackJson<'a> {
    fn from(t: &'a Track) -> Self {
        let (kind, parameters) = match t {
            Track::Ballasted(b) => ("ballasted", TrackParameters::Ballasted(b)),
            Track::Slab(s) => ("slab", TrackParameters::Slab(s)),
            Track::Beam(b) => ("beam", TrackParameters::Beam(b)),
        };
        Self { kind, parameters }
    }
}
