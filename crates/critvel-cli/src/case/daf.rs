//! Case-file tables of `critvel daf` (the semi-analytical method, thesis ch. 5): `[daf]`,
//! `[foundation]` and the train keys of `[train]`, turned into the core's objects.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::moving_load::WavenumberGrid;
use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
use critvel_core::methods::semi_analytical::SpeedCase;
use critvel_core::physics::foundation::{Foundation, SoilFoundation, WinklerFoundation};
use critvel_core::physics::soil::thin_layer::ThinLayerSoil;
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::track::Track;
use critvel_core::physics::train::{Axle, Train};
use serde::{Deserialize, Serialize};

use super::{positive, Case, NamedTrack};

/// `[daf]`: the speeds and the numerical settings.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DafSection {
    /// Train speeds (m/s), at least one, each > 0.
    pub speeds: Vec<f64>,
    /// Thin sublayers per wavelength (thesis eq. 5.2, Delta_gamma), 4-20, default 8.
    pub layers_per_wavelength: Option<f64>,
    /// Half-width b (m) of the strip through which the track loads the soil (eq. 4.3).
    pub contact_half_width: Option<f64>,
    /// Length (m) of the periodic moving-frame window, 2 pi / dk (default: automatic).
    pub window_length: Option<f64>,
    /// Largest wavenumber (rad/m) of the FFT (default: automatic).
    pub max_wavenumber: Option<f64>,
    /// Speeds (m/s, from `speeds`) whose time histories are plotted (default: up to six).
    pub plot_speeds: Option<Vec<f64>>,
    /// Per-speed modulus factors of the soil layers (the thesis' reduction above 38.9 m/s).
    pub modulus_factors: Option<Vec<ModulusFactorEntry>>,
}

/// One `[[daf.modulus_factors]]` entry: from `from_speed` (m/s) on (until the next entry),
/// each soil layer's Young's modulus is multiplied by its factor (top first, the half-space
/// last).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModulusFactorEntry {
    pub from_speed: f64,
    pub factors: Vec<f64>,
}

/// `[foundation]`: a Winkler bed instead of `[[soil.layers]]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FoundationSection {
    /// "winkler".
    pub kind: String,
    /// N/m per m.
    pub stiffness: Option<f64>,
    /// N s/m per m (default 0).
    pub viscous_damping: Option<f64>,
}

/// One `axles` entry of `[train]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AxleEntry {
    /// Distance behind the front of the train (m).
    pub position: f64,
    /// Axle load (N).
    pub load: f64,
}

/// A validated `critvel daf` case.
pub struct DafCase {
    pub track: NamedTrack,
    pub train: Train,
    /// How the train was given ("X2000 (built in)", "3 axles from the case file", ...).
    pub train_label: String,
    /// The ground at the original moduli (the quasi-static reference).
    pub reference: Foundation,
    /// One entry per speed, with the ground at that speed.
    pub cases: Vec<SpeedCase>,
    /// The modulus factors applied at each speed (empty without `modulus_factors`).
    pub factors: Vec<Vec<f64>>,
    pub grid: WavenumberGrid,
    /// Whether the grid was chosen automatically (no override given).
    pub grid_automatic: bool,
    /// Speeds whose histories are plotted.
    pub plot_speeds: Vec<f64>,
    /// The soil profile at the original moduli (none for a Winkler bed).
    pub profile: Option<Profile>,
    /// Contact half-width (m), for a soil.
    pub contact_half_width: Option<f64>,
    pub layers_per_wavelength: f64,
    /// Notes on what was adjusted or assumed.
    pub warnings: Vec<String>,
}

/// The `critvel daf` case of `case`.
pub fn daf_case(case: &Case) -> Result<DafCase> {
    let section = case
        .raw
        .daf
        .as_ref()
        .ok_or_else(|| anyhow!("critvel daf needs a [daf] table with speeds = [...] (m/s)"))?;
    let speeds = speeds(&section.speeds)?;
    let track = case.require_single_track("daf")?.clone();
    let train = train(case, "daf")?;
    let (train, train_label) = train;
    let per_wavelength = section
        .layers_per_wavelength
        .unwrap_or(ThinLayerSoil::DEFAULT_PER_WAVELENGTH);
    let mut warnings = Vec::new();
    let (reference, profile, contact) = match (&case.raw.foundation, &case.profile) {
        (Some(_), Some(_)) => bail!(
            "give either [[soil.layers]] or [foundation], not both: [foundation] replaces the soil by a Winkler bed"
        ),
        (None, None) => bail!(
            "critvel daf needs the ground: give [[soil.layers]] (the last one, without thickness, is the half-space) or a [foundation] table with kind = \"winkler\""
        ),
        (Some(f), None) => {
            undamped_critical(f, &track.track, &speeds)?;
            if section.contact_half_width.is_some() {
                bail!("daf.contact_half_width is the width of the strip on a soil; a Winkler bed has none");
            }
            if section.modulus_factors.is_some() {
                bail!("daf.modulus_factors scales soil layers; a Winkler bed has none");
            }
            if let Some(n) = section.layers_per_wavelength {
                bail!("daf.layers_per_wavelength = {n}: it sets the thin sublayers of a soil; a Winkler bed has none");
            }
            (winkler(f)?, None, None)
        }
        (None, Some(p)) => {
            let b = contact_half_width(section, &track.track)?;
            (soil(p, b, per_wavelength)?, Some(p.clone()), Some(b))
        }
    };
    let factor_table = match (&section.modulus_factors, &profile) {
        (Some(entries), Some(p)) => modulus_factors(entries, p)?,
        _ => Vec::new(),
    };
    let mut cases = Vec::with_capacity(speeds.len());
    let mut factors = Vec::new();
    for &speed in &speeds {
        let applied = factor_table
            .iter()
            .rev()
            .find(|(from, _)| *from <= speed)
            .map(|(_, f)| f.clone());
        let foundation = match (&applied, &profile, contact) {
            (Some(f), Some(p), Some(b)) => soil(&scaled(p, f)?, b, per_wavelength)?,
            _ => reference.clone(),
        };
        if !factor_table.is_empty() {
            let n = profile.as_ref().map_or(0, |p| p.layers().len() + 1);
            factors.push(applied.unwrap_or_else(|| vec![1.0; n]));
        }
        cases.push(SpeedCase { speed, foundation });
    }
    let overrides = GridOverrides {
        window_length: section.window_length,
        max_wavenumber: section.max_wavenumber,
    };
    let grid = automatic_grid(&train, &track.track, &reference, overrides)
        .map_err(|e| anyhow!("daf: {e}"))?;
    let grid_automatic = overrides == GridOverrides::default();
    let plot_speeds = plot_speeds(section.plot_speeds.as_deref(), &speeds, &mut warnings)?;
    Ok(DafCase {
        track,
        train,
        train_label,
        reference,
        cases,
        factors,
        grid,
        grid_automatic,
        plot_speeds,
        profile,
        contact_half_width: contact,
        layers_per_wavelength: per_wavelength,
        warnings,
    })
}

fn speeds(values: &[f64]) -> Result<Vec<f64>> {
    if values.is_empty() {
        bail!("daf.speeds is empty: give at least one train speed (m/s)");
    }
    for (i, &v) in values.iter().enumerate() {
        positive(&format!("daf.speeds[{}]", i + 1), v)?;
    }
    Ok(values.to_vec())
}

/// The train of `[train]`: `builtin = "x2000"` (optionally `coach_length`) or `axles`, and
/// `reversed`.
pub fn train(case: &Case, command: &str) -> Result<(Train, String)> {
    let section = case.raw.train.as_ref().ok_or_else(|| {
        anyhow!("critvel {command} needs a [train] table: builtin = \"x2000\" or axles = [{{ position = 0.0, load = 100e3 }}, ...]")
    })?;
    let (train, label) = match (&section.builtin, &section.axles) {
        (Some(_), Some(_)) => bail!("train: give either builtin or axles, not both"),
        (None, None) => bail!(
            "train needs builtin = \"x2000\" or axles = [{{ position = 0.0, load = 100e3 }}, ...] (m behind the front, N)"
        ),
        (Some(name), None) => match name.as_str() {
            "x2000" => match section.coach_length {
                None => (Train::x2000(), "X2000 (built in, thesis Table 5.2)".to_string()),
                Some(l) => (
                    Train::x2000_with_coach_length(positive("train.coach_length", l)?)
                        .map_err(|e| anyhow!("{}", e.within("train")))?,
                    format!("X2000 (built in) with {l} m carriages"),
                ),
            },
            other => bail!("train.builtin = \"{other}\": the built-in train is \"x2000\""),
        },
        (None, Some(axles)) => {
            if section.coach_length.is_some() {
                bail!("train.coach_length scales the built-in X2000; it does not apply to an axles list");
            }
            if axles.is_empty() {
                bail!("train.axles is empty: give at least one axle, axles = [{{ position = 0.0, load = 100e3 }}, ...] (m behind the front, N)");
            }
            for (i, a) in axles.iter().enumerate() {
                positive(&format!("train.axles[{}].load", i + 1), a.load)?;
                if !(a.position.is_finite() && a.position >= 0.0) {
                    bail!(
                        "train.axles[{}].position = {}: must be a finite number >= 0 (m behind the front)",
                        i + 1,
                        a.position
                    );
                }
            }
            let list = axles
                .iter()
                .map(|a| Axle {
                    position: a.position,
                    load: a.load,
                })
                .collect();
            let t = Train::new(list).map_err(|e| anyhow!("{}", e.within("train.axles")))?;
            let n = t.axles().len();
            (t, format!("{n} axle{} from the case file", if n == 1 { "" } else { "s" }))
        }
    };
    if section.reversed.unwrap_or(false) {
        Ok((train.reversed(), format!("{label}, reversed")))
    } else {
        Ok((train, label))
    }
}

/// A bare beam on an undamped Winkler bed has real poles at and above its critical speed
/// sqrt(2 sqrt(k EI) / m): no steady response exists there, and the FFT would return numbers
/// that depend on where its bins fall. Such speeds are errors.
fn undamped_critical(f: &FoundationSection, track: &Track, speeds: &[f64]) -> Result<()> {
    let (Track::Beam(b), Some(k)) = (track, f.stiffness) else {
        return Ok(());
    };
    if f.viscous_damping.unwrap_or(0.0) > 0.0 || k.is_nan() || k <= 0.0 {
        return Ok(());
    }
    let c_cr = critvel_core::analytical::winkler_critical_speed(
        k + b.foundation_stiffness,
        b.rail_bending_stiffness,
        b.rail_mass,
    );
    if let Some((i, &v)) = speeds.iter().enumerate().find(|(_, &v)| v >= 0.999 * c_cr) {
        bail!(
            "daf.speeds[{}] = {v} m/s: an undamped beam on a Winkler bed has no steady response at or above its critical speed {c_cr:.2} m/s; give foundation.viscous_damping > 0 or lower speeds",
            i + 1
        );
    }
    Ok(())
}

fn winkler(f: &FoundationSection) -> Result<Foundation> {
    if f.kind != "winkler" {
        bail!(
            "foundation.kind = \"{}\": must be \"winkler\" (for a soil give [[soil.layers]] instead)",
            f.kind
        );
    }
    let k = f
        .stiffness
        .ok_or_else(|| anyhow!("foundation.stiffness is missing (N/m per m)"))?;
    let w = WinklerFoundation::new(k, f.viscous_damping.unwrap_or(0.0))
        .map_err(|e| anyhow!("{}", e.within("foundation")))?;
    Ok(Foundation::Winkler(w))
}

/// The strip half-width: `daf.contact_half_width`, else the ballast's effective half-width
/// b alpha (ballasted) or b (slab); a bare beam on a soil needs it given.
fn contact_half_width(section: &DafSection, track: &Track) -> Result<f64> {
    if let Some(b) = section.contact_half_width {
        return positive("daf.contact_half_width", b);
    }
    match track {
        Track::Ballasted(t) => Ok(t.half_width * t.ballast_alpha),
        Track::Slab(_) | Track::Beam(_) => bail!(
            "daf.contact_half_width is missing: give the half-width (m) of the strip through which the track loads the soil (for a slab, usually track.half_width)"
        ),
    }
}

fn soil(profile: &Profile, b: f64, per_wavelength: f64) -> Result<Foundation> {
    let tls =
        ThinLayerSoil::new(profile, per_wavelength).map_err(|e| anyhow!("{}", e.within("daf")))?;
    let s = SoilFoundation::new(tls, b).map_err(|e| anyhow!("{}", e.within("daf")))?;
    Ok(Foundation::Soil(s))
}

/// Validated modulus-factor entries: (from_speed, factors), ascending in speed.
fn modulus_factors(entries: &[ModulusFactorEntry], p: &Profile) -> Result<Vec<(f64, Vec<f64>)>> {
    let n = p.layers().len() + 1;
    let mut out: Vec<(f64, Vec<f64>)> = Vec::new();
    for (i, e) in entries.iter().enumerate() {
        let key = format!("daf.modulus_factors[{}]", i + 1);
        let from = positive(&format!("{key}.from_speed"), e.from_speed)?;
        if e.factors.len() != n {
            bail!(
                "{key}.factors has {} values: give one per soil layer, the half-space included ({n})",
                e.factors.len()
            );
        }
        for (j, &f) in e.factors.iter().enumerate() {
            positive(&format!("{key}.factors[{}]", j + 1), f)?;
        }
        if let Some((prev, _)) = out.last() {
            if from <= *prev {
                bail!("{key}.from_speed = {from} m/s: entries must be in increasing speed (the previous one starts at {prev} m/s)");
            }
        }
        out.push((from, e.factors.clone()));
    }
    Ok(out)
}

/// The profile with each material's Young's modulus multiplied by its factor.
fn scaled(p: &Profile, factors: &[f64]) -> Result<Profile> {
    let scale = |m: &Material, f: f64| {
        Material::new(m.youngs_modulus * f, m.poisson_ratio, m.density, m.damping)
            .map_err(|e| anyhow!("{}", e.within("daf.modulus_factors")))
    };
    let layers = p
        .layers()
        .iter()
        .zip(factors)
        .map(|(l, &f)| Ok(Layer::new(l.thickness, scale(&l.material, f)?)?))
        .collect::<Result<Vec<_>>>()?;
    Ok(Profile::new(
        layers,
        scale(p.half_space_material(), factors[factors.len() - 1])?,
    ))
}

/// The speeds to plot: those given (each must be one of `speeds`; at most 12), else up to six
/// spread over the list. The command adds the speed of the largest settlement.
fn plot_speeds(
    given: Option<&[f64]>,
    speeds: &[f64],
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>> {
    if let Some(list) = given {
        let mut chosen = Vec::new();
        for (i, v) in list.iter().enumerate() {
            // The listed speed itself, so that the plot finds its response exactly.
            match speeds.iter().find(|s| (*s - v).abs() < 1e-9) {
                Some(&s) => chosen.push(s),
                None => bail!(
                    "daf.plot_speeds[{}] = {v} m/s is not one of daf.speeds",
                    i + 1
                ),
            }
        }
        if chosen.len() > 12 {
            warnings.push(format!(
                "daf.plot_speeds has {} speeds: only the first 12 are plotted",
                chosen.len()
            ));
        }
        chosen.truncate(12);
        return Ok(chosen);
    }
    let mut sorted = speeds.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    let n = sorted.len();
    if n <= 6 {
        return Ok(sorted);
    }
    Ok((0..6).map(|i| sorted[i * (n - 1) / 5]).collect())
}
