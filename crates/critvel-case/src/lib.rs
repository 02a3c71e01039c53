//! Case files: the TOML input of every `critvel` subcommand (SI units) and the CSV sites files,
//! parsed strictly (unknown keys are errors, files above a size limit are refused) and turned
//! into validated specs of `critvel-core`. Every error names the key and the value. The keys
//! are documented in `docs/case-files.md`. The command line and the Python package read case
//! files through this crate alone.

pub mod curves;
pub mod daf;
pub mod fem;
pub mod grid;
pub mod limited;
pub mod ranges;
pub mod screen;
pub mod sites;

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use critvel_core::physics::soil::dispersion::Formulation;
use critvel_core::physics::soil::modulus_reduction::ModulusCurve;
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::track::{BallastedTrack, BeamTrack, SlabTrack, Track};
use serde::{Deserialize, Serialize};

use grid::{grid, GridKeys, GridRules};

pub mod study;
mod subcommand;
mod toml_key;

pub use subcommand::Subcommand;

/// The raw case file, as written by the user.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Free text shown in reports and plots.
    pub title: Option<String>,
    /// Line (train) speed, m/s.
    pub line_speed: Option<f64>,
    /// Line (train) speed, km/h (instead of `line_speed`).
    pub line_speed_kmh: Option<f64>,
    /// The soil profile and the mode-search settings (the profile is required by `speed`).
    pub soil: Option<SoilSection>,
    /// One track ...
    pub track: Option<TrackSection>,
    /// ... or several, each with a `name` (for `study` and `screen`).
    pub tracks: Option<Vec<TrackSection>>,
    pub frequencies: Option<FrequencySection>,
    pub train: Option<TrainSection>,
    /// Random-profile study and sweeps (`critvel study`).
    pub study: Option<study::StudySection>,
    /// Sites file and line speed of `critvel screen`.
    pub screen: Option<screen::ScreenSection>,
    /// Speeds and numerical settings of `critvel daf`.
    pub daf: Option<daf::DafSection>,
    /// A Winkler bed instead of the soil (`critvel daf`).
    pub foundation: Option<daf::FoundationSection>,
    /// The 3D finite-element model (`critvel fem`).
    pub fem: Option<fem::FemSection>,
    /// Named modulus-reduction and damping curves of the equivalent-linear method.
    pub modulus_curves: Option<Vec<curves::ModulusCurveEntry>>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SoilSection {
    /// Layers top to bottom; the last one, without `thickness`, is the half-space.
    #[serde(default)]
    pub layers: Vec<LayerEntry>,
    /// Number of Rayleigh modes to compute (fundamental + higher), default 3.
    pub modes: Option<usize>,
    /// Secular function: "fast-delta" (default) or "compound".
    pub formulation: Option<String>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LayerEntry {
    pub name: Option<String>,
    pub thickness: Option<f64>,
    pub youngs_modulus: Option<f64>,
    pub shear_wave_speed: Option<f64>,
    pub poisson_ratio: f64,
    pub density: f64,
    pub damping: Option<f64>,
    /// Name of the layer's `[[modulus_curves]]` entry (equivalent-linear soil).
    pub modulus_curve: Option<String>,
}

/// One `slab_layers` entry: a layer of the composite slab, 2b wide.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SlabLayerEntry {
    /// m.
    pub height: f64,
    /// Pa.
    pub youngs_modulus: f64,
    /// kg/m3.
    pub density: f64,
}

/// The track kinds, in the order the error messages list them.
const TRACK_KINDS: [&str; 3] = ["ballasted", "slab", "beam"];

/// Declares [`TrackSection`] from one table of its physical keys, each with its doc comment
/// and the kinds that accept it (numeric keys first, then the others with their type), and
/// derives from the same table [`TRACK_KEYS`], [`TrackSection::given_keys`] and
/// [`TrackSection::set`].
macro_rules! track_section {
    (
        numeric { $( $(#[$doc:meta])* $key:ident: [$($kind:literal),+], )* }
        other { $( $(#[$other_doc:meta])* $other:ident: $ty:ty, [$($other_kind:literal),+], )* }
    ) => {
        /// `[track]` or one `[[tracks]]` entry, as written in the case file.
        #[derive(Debug, Clone, Default, Deserialize, Serialize)]
        #[serde(deny_unknown_fields)]
        pub struct TrackSection {
            /// Label of the track in reports (default: its kind).
            pub name: Option<String>,
            /// One of [`TRACK_KINDS`].
            pub kind: String,
            $( $(#[$doc])* pub $key: Option<f64>, )*
            $( $(#[$other_doc])* pub $other: Option<$ty>, )*
        }

        /// Every physical key of [`TrackSection`] (all but `name` and `kind`), in declaration
        /// order, with the kinds that accept it.
        const TRACK_KEYS: &[(&str, &[&str])] = &[
            $( (stringify!($key), &[$($kind),+]), )*
            $( (stringify!($other), &[$($other_kind),+]), )*
        ];

        impl TrackSection {
            /// The physical keys given in the table, in declaration order.
            fn given_keys(&self) -> Vec<&'static str> {
                let mut keys = Vec::new();
                $( if self.$key.is_some() { keys.push(stringify!($key)); } )*
                $( if self.$other.is_some() { keys.push(stringify!($other)); } )*
                keys
            }

            /// Sets the numeric key `key` to `value` (for sweeps); an error for other keys.
            pub fn set(&mut self, key: &str, value: f64) -> Result<(), String> {
                let slot = match key {
                    $( stringify!($key) => &mut self.$key, )*
                    other => return Err(format!("{other} is not a numeric track key")),
                };
                *slot = Some(value);
                Ok(())
            }
        }
    };
}

track_section! {
    numeric {
        /// EI_r of both rails (N m2).
        rail_bending_stiffness: ["ballasted", "slab", "beam"],
        /// m_r of both rails (kg/m).
        rail_mass: ["ballasted", "slab", "beam"],
        /// k_p (N/m per m).
        railpad_stiffness: ["ballasted", "slab"],
        /// c_p (N s/m per m), default 0.
        railpad_damping: ["ballasted", "slab"],
        /// b: the track (slab) is 2b wide (m).
        half_width: ["ballasted", "slab"],
        /// Constant spring under the ballast / slab / beam (N/m per m), default 0.
        foundation_stiffness: ["ballasted", "slab", "beam"],
        /// m_s, the sleepers as a distributed mass (kg/m).
        sleeper_mass: ["ballasted"],
        /// h_b (m).
        ballast_height: ["ballasted"],
        /// E_b (Pa).
        ballast_youngs_modulus: ["ballasted"],
        /// rho_b (kg/m3).
        ballast_density: ["ballasted"],
        /// Load-spread factor alpha (-): the ballast column's area per metre is 2 b alpha;
        /// default [`BallastedTrack::DEFAULT_ALPHA`].
        ballast_alpha: ["ballasted"],
        /// Hysteretic damping ratio xi_b of the ballast (-), default 0.
        ballast_damping: ["ballasted"],
        /// h of a rectangular slab (m).
        slab_height: ["slab"],
        /// E_s of a rectangular slab (Pa).
        slab_youngs_modulus: ["slab"],
        /// rho_s of a rectangular slab (kg/m3).
        slab_density: ["slab"],
        /// EI_s (N m2), overriding the rectangular slab's.
        slab_bending_stiffness: ["slab"],
        /// m_s (kg/m), overriding the rectangular slab's.
        slab_mass: ["slab"],
    }
    other {
        /// Bonded slab layers, top to bottom, instead of the rectangular slab keys.
        slab_layers: Vec<SlabLayerEntry>, ["slab"],
    }
}

/// Whether a track of `kind` has the key `key` (false for an unknown kind or key).
pub fn track_kind_has_key(kind: &str, key: &str) -> bool {
    TRACK_KEYS
        .iter()
        .any(|(k, kinds)| *k == key && kinds.contains(&kind))
}

/// `[frequencies]`: the frequency grid (Hz) of the dispersion curves, `values` or `min`, `max`,
/// `count` (read by [`grid::grid`]).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencySection {
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub count: Option<usize>,
    pub values: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrainSection {
    /// Centre-to-centre distance of the double bogie (m), the loading wavelength of eq. 2.18.
    pub bogie_spacing: Option<f64>,
    /// A built-in train (`critvel daf`): "x2000".
    pub builtin: Option<String>,
    /// Carriage length of the built-in X2000 (m, default 24.95).
    pub coach_length: Option<f64>,
    /// The axles (`critvel daf`), instead of `builtin`.
    pub axles: Option<Vec<daf::AxleEntry>>,
    /// Run the train the other way (axle list flipped), default false.
    pub reversed: Option<bool>,
}

/// Default frequency grid (Hz): min, max, count.
pub const DEFAULT_GRID: (f64, f64, usize) = (0.5, 60.0, 200);

/// A track with its label.
#[derive(Debug, Clone)]
pub struct NamedTrack {
    pub name: String,
    pub track: Track,
}

/// A validated case: physical objects ready for the methods.
#[derive(Debug, Clone)]
pub struct Case {
    pub raw: CaseFile,
    /// The soil profile, when the case gives `[[soil.layers]]`.
    pub profile: Option<Profile>,
    /// The tracks, from `[track]` or `[[tracks]]`, in file order.
    pub tracks: Vec<NamedTrack>,
    pub frequencies: Vec<f64>,
    pub modes: usize,
    pub formulation: Formulation,
    /// Line speed, m/s.
    pub line_speed: Option<f64>,
    pub bogie_spacing: Option<f64>,
    /// Each soil layer's modulus-reduction curve (the half-space last), when it names one.
    pub layer_curves: Vec<Option<ModulusCurve>>,
    /// The `[[modulus_curves]]`, by name.
    pub curves: Vec<(String, ModulusCurve)>,
}

impl Case {
    /// The files a run of this case reads, as `(key, path)`: the case file (`case_path`) and
    /// every file it names (`screen.sites`, `study.profiles`), resolved against its folder.
    /// None of them may lie inside the output folder, which a run replaces as a whole.
    pub fn input_files(&self, case_path: &Path) -> Vec<(&'static str, PathBuf)> {
        let folder = case_path.parent().unwrap_or(Path::new(""));
        let mut files = vec![("case file", case_path.to_path_buf())];
        if let Some(screen) = &self.raw.screen {
            files.push(("screen.sites", folder.join(&screen.sites)));
        }
        if let Some(profiles) = self.raw.study.as_ref().and_then(|s| s.profiles.as_ref()) {
            files.push(("study.profiles", folder.join(profiles)));
        }
        files
    }

    /// Reads and validates the case file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let text = limited::read_to_string(path, limited::CASE_FILE)
            .with_context(|| format!("cannot read case file {}", path.display()))?;
        Self::parse(&text).with_context(|| format!("in case file {}", path.display()))
    }

    /// Parses and validates case-file text.
    pub fn parse(text: &str) -> Result<Self> {
        let raw: CaseFile = toml::from_str(text).map_err(|e| toml_key::error(text, &e))?;
        ranges::check(text)?;
        let soil = raw.soil.as_ref();
        let profile = match soil.map(|s| s.layers.as_slice()) {
            Some(layers) if !layers.is_empty() => Some(profile(layers)?),
            _ => None,
        };
        let tracks = tracks(raw.track.as_ref(), raw.tracks.as_deref())?;
        let frequencies = frequencies(raw.frequencies.as_ref())?;
        let known = curves::modulus_curves(raw.modulus_curves.as_deref().unwrap_or_default())?;
        let layer_curves = soil
            .map(|s| s.layers.as_slice())
            .unwrap_or_default()
            .iter()
            .enumerate()
            .map(|(i, l)| {
                l.modulus_curve
                    .as_deref()
                    .map(|name| {
                        let key = format!("soil.layers[{}].modulus_curve", i + 1);
                        curves::curve(&known, name, &key).cloned()
                    })
                    .transpose()
            })
            .collect::<Result<Vec<_>>>()?;
        let modes = soil.and_then(|s| s.modes).unwrap_or(3);
        if !(1..=20).contains(&modes) {
            bail!("soil.modes = {modes}: must be between 1 and 20");
        }
        let formulation = match soil.and_then(|s| s.formulation.as_deref()) {
            None | Some("fast-delta") => Formulation::FastDelta,
            Some("compound") => Formulation::Compound,
            Some(other) => {
                bail!("soil.formulation = \"{other}\": must be \"fast-delta\" or \"compound\"")
            }
        };
        let line_speed = match (raw.line_speed, raw.line_speed_kmh) {
            (Some(_), Some(_)) => bail!("give either line_speed (m/s) or line_speed_kmh, not both"),
            (Some(v), None) => Some(positive("line_speed", v)?),
            (None, Some(v)) => Some(positive("line_speed_kmh", v)? / 3.6),
            (None, None) => None,
        };
        let bogie_spacing = match raw.train.as_ref().and_then(|t| t.bogie_spacing) {
            Some(v) => Some(positive("train.bogie_spacing", v)?),
            None => None,
        };
        Ok(Self {
            raw,
            profile,
            tracks,
            frequencies,
            modes,
            formulation,
            line_speed,
            bogie_spacing,
            layer_curves,
            curves: known,
        })
    }
}

impl Case {
    /// The soil profile, required by `command`.
    pub fn require_profile(&self, command: &str) -> Result<&Profile> {
        self.profile.as_ref().ok_or_else(|| {
            anyhow!("critvel {command} needs a soil profile: give [[soil.layers]] (the last one, without thickness, is the half-space)")
        })
    }

    /// The single track, required by `command`.
    pub fn require_single_track(&self, command: &str) -> Result<&NamedTrack> {
        match self.tracks.as_slice() {
            [t] => Ok(t),
            [] => bail!("critvel {command} needs a track: give a [track] table"),
            many => bail!(
                "critvel {command} takes one track, the case gives {} in [[tracks]]",
                many.len()
            ),
        }
    }
}

fn positive(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{key} = {v}: must be a finite number > 0")
    }
}

fn profile(entries: &[LayerEntry]) -> Result<Profile> {
    if entries.is_empty() {
        bail!("soil.layers is empty: give at least the half-space (a [[soil.layers]] entry without thickness)");
    }
    let n = entries.len();
    let mut layers = Vec::with_capacity(n);
    let mut half_space = None;
    for (i, e) in entries.iter().enumerate() {
        let loc = format!("soil.layers[{}]", i + 1);
        let material = match (e.youngs_modulus, e.shear_wave_speed) {
            (Some(_), Some(_)) => {
                bail!("{loc}: give either youngs_modulus or shear_wave_speed, not both")
            }
            (None, None) => {
                bail!("{loc}: youngs_modulus (Pa) or shear_wave_speed (m/s) is required")
            }
            (Some(em), None) => {
                Material::new(em, e.poisson_ratio, e.density, e.damping.unwrap_or(0.0))
            }
            (None, Some(vs)) => Material::from_shear_wave_speed(
                vs,
                e.poisson_ratio,
                e.density,
                e.damping.unwrap_or(0.0),
            ),
        }
        .map_err(|err| err.within(&loc))?;
        match (e.thickness, i + 1 == n) {
            (Some(h), false) => layers.push(Layer::new(h, material).map_err(|err| err.within(&loc))?),
            (None, true) => half_space = Some(material),
            (None, false) => bail!(
                "{loc} has no thickness: only the last [[soil.layers]] entry (the half-space) may omit it"
            ),
            (Some(h), true) => bail!(
                "{loc}: thickness = {h} on the last layer: the last [[soil.layers]] entry is the half-space and \
                 must not give a thickness (add a half-space entry below it)"
            ),
        }
    }
    Ok(Profile::new(
        layers,
        half_space.expect("the last entry is the half-space"),
    ))
}

fn tracks(one: Option<&TrackSection>, many: Option<&[TrackSection]>) -> Result<Vec<NamedTrack>> {
    let sections: Vec<(String, &TrackSection)> = match (one, many) {
        (Some(_), Some(_)) => bail!("give either [track] or [[tracks]], not both"),
        (Some(t), None) => vec![("track".to_string(), t)],
        (None, Some(ts)) => ts
            .iter()
            .enumerate()
            .map(|(i, t)| (format!("tracks[{}]", i + 1), t))
            .collect(),
        (None, None) => Vec::new(),
    };
    let mut out: Vec<NamedTrack> = Vec::with_capacity(sections.len());
    for (key, t) in sections {
        let name = t.name.clone().unwrap_or_else(|| t.kind.clone());
        if out.iter().any(|o| o.name == name) {
            bail!("{key}: the track name \"{name}\" is used twice: give each track its own name");
        }
        out.push(NamedTrack {
            track: track(&key, t)?,
            name,
        });
    }
    Ok(out)
}

/// A validated track from its table (`table` names it in errors).
pub fn track(table: &str, t: &TrackSection) -> Result<Track> {
    let Some(kind) = TRACK_KINDS.iter().find(|k| **k == t.kind) else {
        let names: Vec<String> = TRACK_KINDS.iter().map(|k| format!("\"{k}\"")).collect();
        let (last, rest) = names.split_last().expect("at least one track kind");
        bail!(
            "{table}.kind = \"{}\": must be {} or {last}",
            t.kind,
            rest.join(", ")
        );
    };
    if let Some(key) = t
        .given_keys()
        .into_iter()
        .find(|key| !track_kind_has_key(kind, key))
    {
        bail!("{table}.{key} is not a key of a {kind} track");
    }
    let req = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| anyhow!("{table}.{key} is missing (required for kind = \"{kind}\")"))
    };
    let prefixed = |e: critvel_core::ParameterError| e.within(table);
    match *kind {
        "ballasted" => {
            let b = BallastedTrack {
                rail_bending_stiffness: req("rail_bending_stiffness", t.rail_bending_stiffness)?,
                rail_mass: req("rail_mass", t.rail_mass)?,
                railpad_stiffness: req("railpad_stiffness", t.railpad_stiffness)?,
                railpad_damping: t.railpad_damping.unwrap_or(0.0),
                sleeper_mass: req("sleeper_mass", t.sleeper_mass)?,
                ballast_height: req("ballast_height", t.ballast_height)?,
                ballast_youngs_modulus: req("ballast_youngs_modulus", t.ballast_youngs_modulus)?,
                ballast_density: req("ballast_density", t.ballast_density)?,
                half_width: req("half_width", t.half_width)?,
                ballast_alpha: t.ballast_alpha.unwrap_or(BallastedTrack::DEFAULT_ALPHA),
                foundation_stiffness: t.foundation_stiffness.unwrap_or(0.0),
                ballast_damping: t.ballast_damping.unwrap_or(0.0),
            };
            b.validate().map_err(prefixed)?;
            Ok(Track::Ballasted(b))
        }
        "slab" => {
            let (ei_slab, m_slab) = slab_section(table, t, &req)?;
            let s = SlabTrack {
                rail_bending_stiffness: req("rail_bending_stiffness", t.rail_bending_stiffness)?,
                rail_mass: req("rail_mass", t.rail_mass)?,
                railpad_stiffness: req("railpad_stiffness", t.railpad_stiffness)?,
                railpad_damping: t.railpad_damping.unwrap_or(0.0),
                slab_bending_stiffness: ei_slab,
                slab_mass: m_slab,
                foundation_stiffness: t.foundation_stiffness.unwrap_or(0.0),
            };
            s.validate().map_err(prefixed)?;
            if let Some(b) = t.half_width {
                positive(&format!("{table}.half_width"), b)?;
            }
            Ok(Track::Slab(s))
        }
        "beam" => {
            let b = BeamTrack {
                rail_bending_stiffness: req("rail_bending_stiffness", t.rail_bending_stiffness)?,
                rail_mass: req("rail_mass", t.rail_mass)?,
                foundation_stiffness: t.foundation_stiffness.unwrap_or(0.0),
            };
            b.validate().map_err(prefixed)?;
            Ok(Track::Beam(b))
        }
        other => unreachable!("track kind {other} is in TRACK_KINDS but has no constructor"),
    }
}

/// The slab's (EI_s, m_s) from `slab_layers`, or from the rectangular-slab keys where
/// `slab_bending_stiffness` / `slab_mass` do not give them.
fn slab_section(
    table: &str,
    t: &TrackSection,
    req: &dyn Fn(&str, Option<f64>) -> Result<f64>,
) -> Result<(f64, f64)> {
    let half_width = || {
        positive(
            &format!("{table}.half_width"),
            req("half_width", t.half_width)?,
        )
    };
    if let Some(entries) = &t.slab_layers {
        let rectangular = [
            ("slab_height", t.slab_height),
            ("slab_youngs_modulus", t.slab_youngs_modulus),
            ("slab_density", t.slab_density),
            ("slab_bending_stiffness", t.slab_bending_stiffness),
            ("slab_mass", t.slab_mass),
        ];
        if let Some((key, _)) = rectangular.iter().find(|(_, v)| v.is_some()) {
            bail!("{table}: give either slab_layers or {key}, not both (slab_layers defines the whole slab)");
        }
        if entries.is_empty() {
            bail!("{table}.slab_layers is empty: give at least one {{ height, youngs_modulus, density }}");
        }
        let mut layers = Vec::with_capacity(entries.len());
        for (i, l) in entries.iter().enumerate() {
            let key = |name: &str| format!("{table}.slab_layers[{}].{name}", i + 1);
            layers.push((
                positive(&key("height"), l.height)?,
                positive(&key("youngs_modulus"), l.youngs_modulus)?,
                positive(&key("density"), l.density)?,
            ));
        }
        return Ok(SlabTrack::layered_slab(&layers, half_width()?));
    }
    let (ei_rect, m_rect) = if t.slab_bending_stiffness.is_none() || t.slab_mass.is_none() {
        let e = positive(
            &format!("{table}.slab_youngs_modulus"),
            req("slab_youngs_modulus", t.slab_youngs_modulus)?,
        )?;
        let rho = positive(
            &format!("{table}.slab_density"),
            req("slab_density", t.slab_density)?,
        )?;
        let h = positive(
            &format!("{table}.slab_height"),
            req("slab_height", t.slab_height)?,
        )?;
        SlabTrack::rectangular_slab(e, rho, h, half_width()?)
    } else {
        (f64::NAN, f64::NAN)
    };
    Ok((
        t.slab_bending_stiffness.unwrap_or(ei_rect),
        t.slab_mass.unwrap_or(m_rect),
    ))
}

/// The frequency grid (Hz, each > 0) of `[frequencies]`, [`DEFAULT_GRID`] for the keys it
/// leaves out (or without the table).
fn frequencies(section: Option<&FrequencySection>) -> Result<Vec<f64>> {
    let keys = section.map_or_else(GridKeys::default, |s| GridKeys {
        values: s.values.as_deref(),
        min: s.min,
        max: s.max,
        count: s.count,
    });
    let rules = GridRules {
        unit: "Hz",
        positive: true,
        defaults: Some(DEFAULT_GRID),
    };
    grid("frequencies", &keys, &rules)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_track_key_names_known_kinds() {
        for (key, kinds) in TRACK_KEYS {
            for kind in *kinds {
                assert!(TRACK_KINDS.contains(kind), "{key}: unknown kind {kind}");
            }
        }
        assert!(track_kind_has_key("slab", "slab_layers"));
        assert!(!track_kind_has_key("beam", "railpad_stiffness"));
        let mut t = TrackSection::default();
        t.set("ballast_height", 0.3).unwrap();
        assert_eq!(t.given_keys(), ["ballast_height"]);
        assert!(t.set("slab_layers", 1.0).is_err());
    }
}
