//! The sleepers of the 3D track model (thesis §6.5.1), in one of two ways:
//!
//! - **embedded** (the thesis' model): the elements whose centres lie in a sleeper's box (its
//!   width along x, its half length from the symmetry plane, its height from the top of the
//!   ballast) move as one body, with the sleeper's half mass spread over them (their material
//!   is the ballast's with the density that gives that mass): rigid in translation, or
//!   pitching and bending as a beam ([`super::sleeper_beam`], `bending = "beam"`). A concrete
//!   sleeper is two orders of magnitude stiffer than the ballast: as hexahedra it would force
//!   the whole mesh onto its step; as a body on a few coordinates its stiffness enters
//!   through its own bending modes only.
//! - **flexible**: a massive footprint on the ballast top with no stiffness, the pad's force
//!   shared by the footprint's nodes by area and their mean displacement read (the strip of
//!   the semi-analytical model, eq. 4.3).

use super::grid::Grid;
use super::mesh::Region;
use super::model::{FemMaterial, VOID};
use super::sleeper_beam::SleeperBeam;
use crate::error::{positive, ParameterError};

/// How the sleepers are modelled (`[fem.sleepers] kind`: "embedded" or "flexible").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SleeperKind {
    /// Rigid bodies embedded in the top of the ballast (the thesis' 3D model, §6.5): the
    /// elements in the sleeper's box, bonded to the ballast around them.
    #[default]
    Embedded,
    /// A massive footprint on the ballast top with no stiffness: the pad's force spread
    /// uniformly over the sleeper's area and its displacement averaged there, the
    /// assumption of the semi-analytical model (eq. 4.3); for comparisons with it.
    Flexible,
}

/// What holds an embedded sleeper's sides (docs/fem.md "The sleepers' sides";
/// `[fem.sleepers] sides`: "free" or "bonded").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SleeperSides {
    /// Nothing: the ballast beside the sleepers over their height (the crib between them,
    /// the shoulder beyond their ends) is left out, so that a sleeper carries its load
    /// through its base only. A granular crib holds a sleeper's vertical side by friction
    /// under its self-weight's lateral stress, about 1 kPa at 0.1 m depth, against a base
    /// pressure of about 100 kPa under an axle: bonded, the crib's elements would instead tie
    /// neighbouring sleepers together in shear.
    #[default]
    Free,
    /// Bonded to the crib and shoulder ballast, the thesis' one-section track (§6.5.1).
    Bonded,
}

/// The sleepers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperSpec {
    pub kind: SleeperKind,
    /// What holds embedded sleepers' sides (flexible ones have none).
    pub sides: SleeperSides,
    /// Width along the track (m), half length from the track centre (m), height (m).
    pub width: f64,
    pub half_length: f64,
    pub height: f64,
    /// Mass of a whole sleeper (kg): the half model carries half.
    pub mass: f64,
    /// An embedded sleeper's bending and pitch ([`super::sleeper_beam`]); None: rigid in
    /// translation (and always for flexible sleepers).
    pub beam: Option<SleeperBeam>,
}

impl SleeperSpec {
    /// Checks the sleepers against the rail at `rail_y` (m from the centre) and the ballast
    /// (the top layer) of `ballast_thickness` (m).
    pub(crate) fn check(&self, rail_y: f64, ballast_thickness: f64) -> Result<(), ParameterError> {
        positive("sleepers.width", self.width)?;
        positive("sleepers.half_length", self.half_length)?;
        positive("sleepers.mass", self.mass)?;
        if self.half_length <= rail_y {
            return Err(ParameterError::new(
                "sleepers.half_length",
                self.half_length,
                format!("must reach beyond the rail at {rail_y} m"),
            ));
        }
        if let Some(beam) = &self.beam {
            if self.kind == SleeperKind::Flexible {
                return Err(ParameterError::new(
                    "sleepers.youngs_modulus",
                    beam.youngs_modulus,
                    "is for embedded sleepers: a flexible one has no stiffness",
                ));
            }
            beam.check()?;
        }
        if self.kind == SleeperKind::Embedded {
            positive("sleepers.height", self.height)?;
            if self.height > ballast_thickness + 1e-9 {
                return Err(ParameterError::new(
                    "sleepers.height",
                    self.height,
                    format!(
                        "must not exceed the top layer (the ballast, {ballast_thickness} m): the sleepers are embedded in it"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The material of embedded sleepers' elements from the ballast's: every node of its
/// elements is in a rigid body, so their stiffness never acts; a millionth of the ballast's
/// keeps them out of the stable step. A concrete sleeper does not carry the ballast's
/// damping. The density is set once the elements are known ([`embedded_elements`]).
pub(crate) fn embedded_material(ballast: &FemMaterial) -> FemMaterial {
    let mut sleeper = *ballast;
    sleeper.elastic.youngs_modulus *= 1e-6;
    sleeper.alpha = 0.0;
    sleeper.beta = 0.0;
    sleeper
}

/// The mesh regions of embedded sleepers centred on `pad_x` (m) in a model of `length` (m),
/// of element material `material`.
pub(crate) fn embedded_regions(
    s: &SleeperSpec,
    pad_x: &[f64],
    length: f64,
    material: u16,
) -> Vec<Region> {
    pad_x
        .iter()
        .enumerate()
        .map(|(i, &x)| Region {
            name: format!("sleeper {}", i + 1),
            min: [(x - 0.5 * s.width).max(0.0), 0.0, 0.0],
            max: [(x + 0.5 * s.width).min(length), s.half_length, s.height],
            material,
        })
        .collect()
}

/// Leaves out the ballast beside free-sided embedded sleepers: every element of the ballast's
/// material `ballast` whose centre lies above the sleepers' base (depth `height`, m) becomes
/// [`VOID`], the crib between the sleepers and the shoulder beyond their ends; the sleepers'
/// own elements and every other material stay.
pub(crate) fn clear_beside(grid: &Grid, element_material: &mut [u16], ballast: u16, height: f64) {
    let [ex, ey, ez] = grid.shape();
    for k in 0..ez {
        let zc = 0.5 * (grid.z.nodes()[k] + grid.z.nodes()[k + 1]);
        if zc >= height {
            break;
        }
        for j in 0..ey {
            for i in 0..ex {
                let e = grid.element(i, j, k);
                if element_material[e] == ballast {
                    element_material[e] = VOID;
                }
            }
        }
    }
}

/// The embedded sleepers as the mesh holds them.
pub(crate) struct EmbeddedSleepers {
    /// The elements (i, j, k) of each sleeper, in the order of the pads.
    pub elements: Vec<Vec<[usize; 3]>>,
    /// The density (kg/m3) of the sleeper material that gives each the half mass of a
    /// sleeper.
    pub density: f64,
}

/// The embedded sleepers: the sleeper material's elements grouped by the nearest pad. An
/// error if a sleeper holds no element or the sleepers hold different numbers.
pub(crate) fn embedded_elements(
    s: &SleeperSpec,
    grid: &Grid,
    element_material: &[u16],
    material: u16,
    pad_x: &[f64],
) -> Result<EmbeddedSleepers, ParameterError> {
    let [ex, ey, ez] = grid.shape();
    let mut elements: Vec<Vec<[usize; 3]>> = vec![Vec::new(); pad_x.len()];
    for k in 0..ez {
        for j in 0..ey {
            for i in 0..ex {
                if element_material[grid.element(i, j, k)] != material {
                    continue;
                }
                let xc = 0.5 * (grid.x.nodes()[i] + grid.x.nodes()[i + 1]);
                let n = pad_x
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - xc).abs().total_cmp(&(b.1 - xc).abs()))
                    .map(|(n, _)| n)
                    .unwrap_or(0);
                elements[n].push([i, j, k]);
            }
        }
    }
    let volume = |els: &Vec<[usize; 3]>| -> f64 {
        els.iter()
            .map(|&[i, j, k]| grid.x.size(i) * grid.y.size(j) * grid.z.size(k))
            .sum()
    };
    let volumes: Vec<f64> = elements.iter().map(volume).collect();
    let smallest = volumes.iter().copied().fold(f64::INFINITY, f64::min);
    let largest = volumes.iter().copied().fold(0.0, f64::max);
    if smallest <= 0.0 {
        return Err(ParameterError::new(
            "sleepers.width",
            s.width,
            format!(
                "a sleeper's box holds no element centre: a sleeper takes the elements whose centres it contains, so put the sleepers (fem.railpads.first, spacing) on element centres of the {} m elements along the track, or make them wider",
                grid.x.size(0)
            ),
        ));
    }
    if largest > smallest * (1.0 + 1e-9) {
        return Err(ParameterError::new(
            "sleepers.width",
            s.width,
            "the sleepers take different numbers of elements: put the sleeper spacing and the first sleeper on the element grid along the track",
        ));
    }
    Ok(EmbeddedSleepers {
        elements,
        density: 0.5 * s.mass / smallest,
    })
}

/// The ballast-top nodes under a flexible sleeper at `x` and their weights, the shares of the
/// sleeper's area [x - w/2, x + w/2] x [0, half_length] that each node's tributary rectangle
/// covers (sum 1).
pub(crate) fn footprint(
    grid: &Grid,
    element_material: &[u16],
    x: f64,
    s: &SleeperSpec,
) -> Result<Vec<(usize, f64)>, ParameterError> {
    // The length of [lo, hi] that each node's tributary interval covers, per axis.
    let shares = |nodes: &[f64], lo: f64, hi: f64| -> Vec<(usize, f64)> {
        (0..nodes.len())
            .filter_map(|i| {
                let left = if i == 0 {
                    nodes[0]
                } else {
                    0.5 * (nodes[i - 1] + nodes[i])
                };
                let right = if i + 1 == nodes.len() {
                    nodes[i]
                } else {
                    0.5 * (nodes[i] + nodes[i + 1])
                };
                let covered = right.min(hi) - left.max(lo);
                (covered > 1e-9).then_some((i, covered))
            })
            .collect()
    };
    let along = shares(grid.x.nodes(), x - 0.5 * s.width, x + 0.5 * s.width);
    let across = shares(grid.y.nodes(), 0.0, s.half_length);
    let covered_x: f64 = along.iter().map(|a| a.1).sum();
    let covered_y: f64 = across.iter().map(|a| a.1).sum();
    if covered_x < s.width * (1.0 - 1e-9) {
        return Err(ParameterError::new(
            "railpads.first",
            x,
            format!(
                "a flexible sleeper there ({} m wide) crosses the model's end: keep the first and last sleepers inside the model",
                s.width
            ),
        ));
    }
    if covered_y < s.half_length * (1.0 - 1e-9) {
        return Err(ParameterError::new(
            "sleepers.half_length",
            s.half_length,
            "reaches beyond the model's width",
        ));
    }
    // Every footprint node must carry ballast (not only void, where nodes are held at rest).
    let [ex, ey, _] = grid.shape();
    let solid = |i: usize, j: usize| {
        (i.saturating_sub(1)..=i.min(ex - 1)).any(|ie| {
            (j.saturating_sub(1)..=j.min(ey - 1))
                .any(|je| element_material[grid.element(ie, je, 0)] != VOID)
        })
    };
    if let Some(&(j, _)) = across
        .iter()
        .find(|&&(j, _)| along.iter().any(|&(i, _)| !solid(i, j)))
    {
        return Err(ParameterError::new(
            "sleepers.half_length",
            s.half_length,
            format!(
                "a flexible sleeper reaches void at y = {} m: keep it on the ballast",
                grid.y.nodes()[j]
            ),
        ));
    }
    let total = covered_x * covered_y;
    Ok(along
        .iter()
        .flat_map(|&(i, a)| {
            across
                .iter()
                .map(move |&(j, b)| (grid.node(i, j, 0), a * b / total))
        })
        .collect())
}
