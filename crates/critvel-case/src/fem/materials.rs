//! The materials of `[[fem.layers]]`, `[[fem.regions]]` and `[[fem.columns]]`: the elastic
//! keys and the damping (a ratio, or Rayleigh's coefficients), and the layers that take theirs
//! from a `[[soil.layers]]` entry by name.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::spec::{Damping, FemLayer, FemRegion, MaterialSpec};
use serde::{Deserialize, Serialize};

use crate::{curves, Case};

/// A material: elastic constants and damping (a ratio, or Rayleigh alpha and beta).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialKeys {
    pub youngs_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub density: Option<f64>,
    /// Damping ratio at the `damping_frequencies` (eq. 6.8-6.9).
    pub damping: Option<f64>,
    /// Rayleigh coefficients (1/s, s) instead of `damping`.
    pub rayleigh_alpha: Option<f64>,
    pub rayleigh_beta: Option<f64>,
}

/// One `[[fem.layers]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FemLayerEntry {
    pub name: Option<String>,
    /// The `[[soil.layers]]` entry of this name gives the material (E, nu, rho, its damping
    /// ratio) and the thickness; keys given here override them.
    pub soil: Option<String>,
    /// m.
    pub thickness: Option<f64>,
    /// Largest element size in the layer (m).
    pub element_size: f64,
    /// The `[[modulus_curves]]` entry of the layer for `[fem.equivalent_linear]`; a layer
    /// given by `soil` takes that layer's curve unless this names another.
    pub modulus_curve: Option<String>,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// One `[[fem.regions]]` entry: a box (m) with its own material, or `void = true`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionEntry {
    pub name: Option<String>,
    /// Corners [x, y, z] (m).
    pub min: [f64; 3],
    pub max: [f64; 3],
    /// Empty space (air beside an embankment).
    pub void: Option<bool>,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// The material of `keys` at `loc`: the three elastic keys required, a damping ratio or
/// Rayleigh's coefficients (a missing one is 0), not both.
pub(super) fn material(loc: &str, keys: &MaterialKeys) -> Result<MaterialSpec> {
    let req = |key: &str, v: Option<f64>| v.ok_or_else(|| anyhow!("{loc}.{key} is missing"));
    let damping = match (keys.damping, keys.rayleigh_alpha, keys.rayleigh_beta) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            bail!("{loc}: give either damping (a ratio) or rayleigh_alpha and rayleigh_beta, not both")
        }
        (Some(xi), None, None) => Damping::Ratio(xi),
        (None, alpha, beta) => Damping::Rayleigh {
            alpha: alpha.unwrap_or(0.0),
            beta: beta.unwrap_or(0.0),
        },
    };
    Ok(MaterialSpec {
        youngs_modulus: req("youngs_modulus", keys.youngs_modulus)?,
        poisson_ratio: req("poisson_ratio", keys.poisson_ratio)?,
        density: req("density", keys.density)?,
        damping,
    })
}

/// The layer entry at `loc`, its material and thickness from the `[[soil.layers]]` entry it
/// names (`soil`) where it does not give them.
pub(super) fn layer(case: &Case, loc: &str, l: &FemLayerEntry) -> Result<FemLayer> {
    let named_curve = match &l.modulus_curve {
        Some(name) => {
            Some(curves::curve(&case.curves, name, &format!("{loc}.modulus_curve"))?.clone())
        }
        None => None,
    };
    let Some(name) = &l.soil else {
        let thickness = l
            .thickness
            .ok_or_else(|| anyhow!("{loc}.thickness is missing"))?;
        return Ok(FemLayer {
            name: l.name.clone(),
            thickness,
            element_size: l.element_size,
            material: material(loc, &l.material)?,
            modulus_curve: named_curve,
        });
    };
    let entries = case
        .raw
        .soil
        .as_ref()
        .map_or(&[][..], |s| s.layers.as_slice());
    let index = entries
        .iter()
        .position(|e| e.name.as_deref() == Some(name.as_str()))
        .ok_or_else(|| {
            anyhow!("{loc}.soil = \"{name}\": no [[soil.layers]] entry has this name")
        })?;
    let profile = case.require_profile("fem")?;
    let soil = match profile.layers().get(index) {
        Some(layer) => (Some(layer.thickness), layer.material),
        None => (None, *profile.half_space_material()),
    };
    let from_soil = MaterialSpec::from_soil(&soil.1);
    let m = &l.material;
    let mut keys = MaterialKeys {
        youngs_modulus: m.youngs_modulus.or(Some(from_soil.youngs_modulus)),
        poisson_ratio: m.poisson_ratio.or(Some(from_soil.poisson_ratio)),
        density: m.density.or(Some(from_soil.density)),
        ..m.clone()
    };
    if m.damping.is_none() && m.rayleigh_alpha.is_none() && m.rayleigh_beta.is_none() {
        keys.damping = Some(soil.1.damping);
    }
    let thickness = l.thickness.or(soil.0).ok_or_else(|| {
        anyhow!("{loc}.thickness is missing: the soil layer \"{name}\" is the half-space, give the meshed thickness")
    })?;
    Ok(FemLayer {
        name: l.name.clone().or_else(|| Some(name.clone())),
        thickness,
        element_size: l.element_size,
        material: material(loc, &keys)?,
        modulus_curve: named_curve.or_else(|| case.layer_curves.get(index).cloned().flatten()),
    })
}

/// `[[fem.regions]]`: boxes of their own material, or void.
pub(super) fn regions(entries: &[RegionEntry]) -> Result<Vec<FemRegion>> {
    entries
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let loc = format!("fem.regions[{}]", i + 1);
            let material = if r.void.unwrap_or(false) {
                let g = &r.material;
                let keys = [
                    g.youngs_modulus,
                    g.poisson_ratio,
                    g.density,
                    g.damping,
                    g.rayleigh_alpha,
                    g.rayleigh_beta,
                ];
                if keys.iter().any(Option::is_some) {
                    bail!("{loc}: a void region has no material keys (youngs_modulus, poisson_ratio, density, damping, rayleigh_alpha, rayleigh_beta)");
                }
                None
            } else {
                Some(material(&loc, &r.material)?)
            };
            Ok(FemRegion {
                name: r.name.clone(),
                min: r.min,
                max: r.max,
                material,
            })
        })
        .collect::<Result<_>>()
}
