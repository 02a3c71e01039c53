//! `[track]` and `[[tracks]]`: the track tables of a case file (one table of keys with the
//! kinds that accept each), validated into the core's ballasted, slab and beam tracks.

use anyhow::{anyhow, bail, Result};
use critvel_core::physics::track::{BallastedTrack, BeamTrack, SlabTrack, Track};
use serde::{Deserialize, Serialize};

use crate::positive;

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

/// A track with its label.
#[derive(Debug, Clone)]
pub struct NamedTrack {
    pub name: String,
    pub track: Track,
}

pub(crate) fn tracks(
    one: Option<&TrackSection>,
    many: Option<&[TrackSection]>,
) -> Result<Vec<NamedTrack>> {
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

#[cfg(test)]
mod tests;
