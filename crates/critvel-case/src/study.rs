//! The `[study]` section: random-profile studies and sensitivity sweeps (thesis §4.4).

use anyhow::{bail, Result};
use critvel_core::methods::study::stochastic_site::{
    DrawLimits, Property, StochasticLayer, StochasticSite,
};
use serde::{Deserialize, Serialize};

use super::grid::{grid, GridKeys, GridRules};
use super::TrackSection;

/// `[study]` as written in the case file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Number of random profiles (default 1000).
    pub count: Option<usize>,
    /// Seed of the random profiles (default 42).
    pub seed: Option<u64>,
    /// Sweeps: one parameter over a list or range each.
    pub sweep: Option<Vec<SweepSection>>,
    /// A stochastic site instead of the thesis' random profiles.
    pub site: Option<SiteSection>,
    /// A profiles file (sites-file format, e.g. an earlier study's `profiles.csv`, path
    /// relative to the case file) instead of generated profiles.
    pub profiles: Option<String>,
}

/// `[study.site]`: layers with distributed properties.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SiteSection {
    /// Correlation of each property between layers, in [0, 1] (default 0).
    pub correlation: Option<f64>,
    /// Layers top to bottom; the last, without thickness, is the half-space.
    pub layers: Vec<SiteLayer>,
}

/// One `[[study.site.layers]]` entry: each property a number or a distribution table.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SiteLayer {
    pub thickness: Option<PropertyEntry>,
    pub youngs_modulus: PropertyEntry,
    pub poisson_ratio: PropertyEntry,
    pub density: PropertyEntry,
}

/// A number, or `{ mean = ..., sd = ..., distribution = "normal" | "lognormal" }`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum PropertyEntry {
    Fixed(f64),
    Distributed(Distributed),
}

/// A distributed property.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Distributed {
    pub mean: f64,
    pub sd: f64,
    /// "normal" (default) or "lognormal".
    pub distribution: Option<String>,
}

impl PropertyEntry {
    fn resolve(&self, key: &str) -> Result<Property> {
        Ok(match self {
            Self::Fixed(v) => Property::Fixed(*v),
            Self::Distributed(d) => match d.distribution.as_deref() {
                None | Some("normal") => Property::Normal {
                    mean: d.mean,
                    sd: d.sd,
                },
                Some("lognormal") => Property::LogNormal {
                    mean: d.mean,
                    sd: d.sd,
                },
                Some(other) => {
                    bail!("{key}.distribution = \"{other}\": must be \"normal\" or \"lognormal\"")
                }
            },
        })
    }
}

impl SiteSection {
    /// The validated stochastic site; errors name the key (`study.site.layers[2].density`).
    pub fn resolve(&self) -> Result<StochasticSite> {
        let n = self.layers.len();
        if n == 0 {
            bail!("study.site.layers is empty: give at least the half-space");
        }
        let mut layers = Vec::with_capacity(n);
        for (i, l) in self.layers.iter().enumerate() {
            let key = format!("study.site.layers[{}]", i + 1);
            let last = i + 1 == n;
            let thickness = match (&l.thickness, last) {
                (Some(_), true) => {
                    bail!("{key}: the last layer is the half-space and must not give a thickness")
                }
                (None, false) => bail!(
                    "{key} has no thickness: only the last layer (the half-space) may omit it"
                ),
                (t, _) => t
                    .as_ref()
                    .map(|t| t.resolve(&format!("{key}.thickness")))
                    .transpose()?,
            };
            layers.push(StochasticLayer {
                thickness,
                youngs_modulus: l.youngs_modulus.resolve(&format!("{key}.youngs_modulus"))?,
                poisson_ratio: l.poisson_ratio.resolve(&format!("{key}.poisson_ratio"))?,
                density: l.density.resolve(&format!("{key}.density"))?,
            });
        }
        // Each draw lies in the input ranges of a deterministic soil layer (docs/input-ranges.md):
        // a draw outside is rejected and drawn again, so that every profile of the study is
        // one a case file could give.
        let range = |key: &str| {
            let r = super::ranges::of(key).expect("a soil.layers[] range");
            [r.min, r.max]
        };
        let site = StochasticSite {
            layers,
            correlation: self.correlation.unwrap_or(0.0),
            limits: DrawLimits {
                youngs_modulus: range("soil.layers[].youngs_modulus"),
                density: range("soil.layers[].density"),
                thickness: range("soil.layers[].thickness"),
            },
        };
        site.validate()
            .map_err(|e| anyhow::anyhow!("study.site: {e}"))?;
        Ok(site)
    }
}

/// One `[[study.sweep]]`: the parameter and its values, `values` or `min`, `max`, `count`
/// (read by [`super::grid::grid`]).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// A numeric `[track]` key (`ballast_height`, `slab_height`, `railpad_stiffness`, ...) or
    /// `soil.poisson_ratio` (every layer and the half-space).
    pub parameter: String,
    pub values: Option<Vec<f64>>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub count: Option<usize>,
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct Study {
    pub count: usize,
    pub seed: u64,
    pub sweeps: Vec<Sweep>,
    /// The stochastic site, or `None` for the thesis' random profiles.
    pub site: Option<StochasticSite>,
    /// A profiles file to read instead of generating (relative to the case file).
    pub profiles: Option<String>,
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub parameter: String,
    pub values: Vec<f64>,
}

/// The values of a sweep: in the swept key's unit, any finite numbers (the track or soil checks
/// each value), no defaults.
const SWEEP_GRID: GridRules = GridRules {
    unit: "",
    positive: false,
    defaults: None,
};

/// The soil parameter a sweep may name.
pub const SOIL_POISSON: &str = "soil.poisson_ratio";

impl StudySection {
    /// Validates the section.
    pub fn resolve(&self) -> Result<Study> {
        let count = self.count.unwrap_or(1000);
        if !(1..=1_000_000).contains(&count) {
            bail!("study.count = {count}: must be between 1 and 1000000");
        }
        let mut sweeps = Vec::new();
        for (i, s) in self.sweep.iter().flatten().enumerate() {
            let key = format!("study.sweep[{}]", i + 1);
            if s.parameter != SOIL_POISSON
                && TrackSection::default().set(&s.parameter, 1.0).is_err()
            {
                bail!(
                    "{key}.parameter = \"{}\": must be a numeric [track] key (e.g. ballast_height, slab_height, \
                     railpad_stiffness) or \"{SOIL_POISSON}\"",
                    s.parameter
                );
            }
            let keys = GridKeys {
                values: s.values.as_deref(),
                min: s.min,
                max: s.max,
                count: s.count,
            };
            let mut values = grid(&key, &keys, &SWEEP_GRID)?;
            // The swept key's own range (docs/input-ranges.md) holds for every value.
            let range = if s.parameter == SOIL_POISSON {
                super::ranges::of("soil.layers[].poisson_ratio")
            } else {
                super::ranges::track_key(&s.parameter)
            }
            .expect("every sweepable key has a range");
            for (j, v) in values.iter().enumerate() {
                let name = match &s.values {
                    Some(_) => format!("{key}.values[{}]", j + 1),
                    None => format!("{key} point {} ({})", j + 1, s.parameter),
                };
                range.check(&name, *v)?;
            }
            if s.values.is_none() {
                // A range's points rounded to 12 significant digits: 0.3, not
                // 0.30000000000000004 (in results.csv, the summary and the plots).
                for v in &mut values {
                    *v = format!("{v:.11e}").parse().unwrap_or(*v);
                }
            }
            sweeps.push(Sweep {
                parameter: s.parameter.clone(),
                values,
            });
        }
        let site = self.site.as_ref().map(SiteSection::resolve).transpose()?;
        if site.is_some() && self.profiles.is_some() {
            bail!("study: give either [study.site] or study.profiles, not both");
        }
        Ok(Study {
            count,
            seed: self.seed.unwrap_or(42),
            sweeps,
            site,
            profiles: self.profiles.clone(),
        })
    }
}
