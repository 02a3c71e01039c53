//! The coupled half model of thesis §6.2 built from one description: the layered mesh
//! ([`super::mesh`]), one rail ([`super::beam::RailBeam`], the half model carries one of the
//! two) on railpads every sleeper spacing, the railpads on sleepers embedded in the ballast as
//! rigid bodies (or, without sleepers, on single ballast-top nodes), fixed or absorbing base,
//! Lysmer dashpots on the far side and both ends, a roller symmetry plane under the track
//! centre, the rail subcycled in the soil's step ([`super::coupled`]).
//!
//! Sleepers: the elements whose centres lie in a sleeper's box (its width along x, its half
//! length from the symmetry plane, its height from the top of the ballast) move as one rigid
//! body in translation, with the sleeper's half mass spread over them (their material is the
//! ballast's with the density that gives that mass). A concrete sleeper is two orders of
//! magnitude stiffer than the ballast: as hexahedra it would force the whole mesh onto its
//! step (SPEC §5); rigid, it adds no stiffness and lowers no step. Its bending and rotations
//! are neglected.

use super::beam::RailBeam;
use super::coupled::{CoupledTrack, PadSupport, Railpad};
use super::explicit::{Explicit, Face, Faces, FemMaterial, Model, VOID};
use super::grid::Grid;
use super::mesh::{self, MeshSpec, Region};
use super::statics::solve_static;
use super::vehicle::GRAVITY;
use crate::error::{non_negative, positive, ParameterError};

/// The rail of the half model (one rail).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailSpec {
    /// Bending stiffness of one rail (N m2) and its mass (kg/m).
    pub bending_stiffness: f64,
    pub mass: f64,
    /// Rail element length (m); the railpad spacing must be a multiple of it.
    pub element_length: f64,
    /// Distance of the rail from the track centre (m), a node across.
    pub y: f64,
}

/// The railpads (one per sleeper under the rail).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PadSpec {
    /// Stiffness (N/m) and damping (N s/m) of one pad.
    pub stiffness: f64,
    pub damping: f64,
    /// Sleeper spacing (m) and the position of the first pad (m from the model's start).
    pub spacing: f64,
    pub first: f64,
}

/// How the sleepers are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SleeperKind {
    /// Rigid bodies embedded in the top of the ballast (the thesis' 3D model, §6.5): the
    /// elements in the sleeper's box, bonded to the ballast around them.
    Embedded,
    /// A massive footprint on the ballast top with no stiffness: the pad's force spread
    /// uniformly over the sleeper's area and its displacement averaged there, the
    /// assumption of the semi-analytical model (eq. 4.3); for comparisons with it.
    Flexible,
}

/// The sleepers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperSpec {
    pub kind: SleeperKind,
    /// Width along the track (m), half length from the track centre (m), height (m).
    pub width: f64,
    pub half_length: f64,
    pub height: f64,
    /// Mass of a whole sleeper (kg): the half model carries half.
    pub mass: f64,
}

/// Everything the coupled model needs.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackModelSpec {
    /// The mesh (its `regions` hold the user's inclusions; the sleepers are added here).
    pub mesh: MeshSpec,
    /// The materials the mesh's layers and regions refer to.
    pub materials: Vec<FemMaterial>,
    /// The base: `Fixed` (the thesis) or `Absorbing`.
    pub base: Face,
    /// Both ends and the far side: `Absorbing` (Lysmer dashpots) or `Fixed` (with a mesh
    /// graded far enough that its reflections arrive late, or a closed check).
    pub sides: Face,
    pub rail: RailSpec,
    pub pads: PadSpec,
    pub sleepers: Option<SleeperSpec>,
    /// Safety factor on the stable steps, in (0, 1].
    pub safety: f64,
    /// Rail substeps per soil step (default: the fewest within the rail's stable step).
    pub substeps: Option<usize>,
    /// The soil's step given by hand (s); an error above the stable step.
    pub time_step: Option<f64>,
    /// The stiffest wheel contact on the rail (N/m, linearised Hertz; 0 for constant loads),
    /// for the rail's stable step.
    pub wheel_stiffness: f64,
}

/// The built model.
pub struct TrackModel {
    pub track: CoupledTrack,
    /// x of each railpad (m), in the order of the pads.
    pub pad_x: Vec<f64>,
    /// The kind of sleepers the pads rest on (None: single nodes).
    pub sleepers: Option<SleeperKind>,
    /// Number of hexahedra.
    pub elements: usize,
    /// Each element's material: an index into the spec's materials (then the sleepers'), or
    /// [`super::explicit::VOID`].
    pub element_material: Vec<u16>,
    /// Rail mass (kg/m) and railpad stiffness (N/m), for the self-weight state.
    pub rail_mass: f64,
    pub pad_stiffness: f64,
}

/// The static state under self-weight (the gravity preload).
#[derive(Debug, Clone, PartialEq)]
pub struct SelfWeight {
    /// Soil displacements (m, 3 per node, z downward).
    pub displacement: Vec<f64>,
    /// The rail's settlement at each railpad (m): its sleeper's plus the pad's compression
    /// under the rail's weight.
    pub rail: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

/// The static equilibrium of the model under its own weight (soil, sleepers, the rail's
/// weight shared equally by the railpads), by conjugate gradients on the constrained system
/// ([`super::statics::solve_static`]) to the relative residual `tolerance`. The model is
/// linear: a train's response does not depend on this state and the dynamic run starts from
/// rest; the total displacement is this plus the train's.
pub fn self_weight(model: &TrackModel, tolerance: f64) -> Result<SelfWeight, ParameterError> {
    let soil = model.track.soil();
    let mut load: Vec<f64> = soil
        .masses()
        .iter()
        .flat_map(|&m| [0.0, 0.0, m * GRAVITY])
        .collect();
    let pads = model.track.pads();
    let per_pad = model.rail_mass * GRAVITY * model.track.rail().length() / pads.len() as f64;
    for p in pads {
        for (d, w) in p.support.dofs(soil) {
            load[d] += w * per_pad;
        }
    }
    let s = solve_static(soil, &load, tolerance, 100_000)?;
    let rail = pads
        .iter()
        .map(|p| {
            let support: f64 = p
                .support
                .dofs(soil)
                .iter()
                .map(|&(d, w)| w * s.displacement[d])
                .sum();
            support + per_pad / model.pad_stiffness
        })
        .collect();
    Ok(SelfWeight {
        displacement: s.displacement,
        rail,
        iterations: s.iterations,
        residual: s.residual,
    })
}

/// The ballast-top nodes under a flexible sleeper at `x` and their weights, the shares of the
/// sleeper's area [x - w/2, x + w/2] x [0, half_length] that each node's tributary rectangle
/// covers (sum 1).
fn footprint(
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

/// Builds the model: mesh, materials, sleepers, rail, railpads and the time steps.
pub fn build(spec: &TrackModelSpec) -> Result<TrackModel, ParameterError> {
    let r = &spec.rail;
    let p = &spec.pads;
    positive("rail.element_length", r.element_length)?;
    positive("railpads.spacing", p.spacing)?;
    non_negative("railpads.first", p.first)?;
    positive("railpads.stiffness", p.stiffness)?;
    non_negative("railpads.damping", p.damping)?;
    let length = spec.mesh.length;
    let on_grid = |x: f64, h: f64| ((x / h).round() * h - x).abs() < 1e-6 * h.max(1.0);
    if !on_grid(p.spacing, r.element_length) || !on_grid(p.first, r.element_length) {
        return Err(ParameterError::new(
            "rail.element_length",
            r.element_length,
            format!(
                "must divide the sleeper spacing {} m and the first sleeper's position {} m (a rail node at every railpad)",
                p.spacing, p.first
            ),
        ));
    }
    let pad_x: Vec<f64> = (0..)
        .map(|i| p.first + i as f64 * p.spacing)
        .take_while(|&x| x <= length + 1e-9)
        .collect();
    if pad_x.len() < 2 {
        return Err(ParameterError::new(
            "mesh.length",
            length,
            "holds fewer than two sleepers",
        ));
    }
    let mut mesh_spec = spec.mesh.clone();
    mesh_spec.y_breaks.push(r.y);
    let mut materials = spec.materials.clone();
    let ballast = mesh_spec.layers[0].material as usize;
    let embedded = spec.sleepers.filter(|s| s.kind == SleeperKind::Embedded);
    if let Some(s) = &spec.sleepers {
        positive("sleepers.width", s.width)?;
        positive("sleepers.half_length", s.half_length)?;
        positive("sleepers.mass", s.mass)?;
        if s.half_length <= r.y {
            return Err(ParameterError::new(
                "sleepers.half_length",
                s.half_length,
                format!("must reach beyond the rail at {} m", r.y),
            ));
        }
    }
    if let Some(s) = &embedded {
        positive("sleepers.height", s.height)?;
        if s.height > mesh_spec.layers[0].thickness + 1e-9 {
            return Err(ParameterError::new(
                "sleepers.height",
                s.height,
                format!(
                    "must not exceed the top layer (the ballast, {} m): the sleepers are embedded in it",
                    mesh_spec.layers[0].thickness
                ),
            ));
        }
        // The sleepers' material: every node of its elements is in a rigid body, so their
        // stiffness never acts; a millionth of the ballast's keeps them out of the stable
        // step. The density (set after meshing) gives the sleeper's mass.
        let mut sleeper = materials[ballast];
        sleeper.elastic.youngs_modulus *= 1e-6;
        // A concrete sleeper does not carry the ballast's damping.
        sleeper.alpha = 0.0;
        sleeper.beta = 0.0;
        materials.push(sleeper);
        let material = (materials.len() - 1) as u16;
        for (i, &x) in pad_x.iter().enumerate() {
            mesh_spec.regions.push(Region {
                name: format!("sleeper {}", i + 1),
                min: [(x - 0.5 * s.width).max(0.0), 0.0, 0.0],
                max: [(x + 0.5 * s.width).min(length), s.half_length, s.height],
                material,
            });
        }
    }
    let (grid, element_material) = mesh::build(&mesh_spec)?;
    let [ex, ey, ez] = grid.shape();
    // Elements of each sleeper (by region order) and the sleeper material's density.
    let mut sleeper_elements: Vec<Vec<[usize; 3]>> = vec![Vec::new(); pad_x.len()];
    if let Some(s) = &embedded {
        let material = (materials.len() - 1) as u16;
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
                    sleeper_elements[n].push([i, j, k]);
                }
            }
        }
        let volume = |els: &Vec<[usize; 3]>| -> f64 {
            els.iter()
                .map(|&[i, j, k]| grid.x.size(i) * grid.y.size(j) * grid.z.size(k))
                .sum()
        };
        let volumes: Vec<f64> = sleeper_elements.iter().map(volume).collect();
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
        let last = materials.len() - 1;
        materials[last].elastic.density = 0.5 * s.mass / smallest;
    }
    let side = spec.sides;
    let model = Model {
        grid: grid.clone(),
        materials,
        element_material: element_material.clone(),
        faces: Faces {
            x_min: side,
            x_max: side,
            y_min: Face::Roller,
            y_max: side,
            z_min: Face::Free,
            z_max: spec.base,
        },
    };
    let mut soil = Explicit::new(&model, spec.safety)?;
    if let Some(dt) = spec.time_step {
        soil.set_time_step(dt)?;
    }
    // The bodies under the pads: the sleepers' nodes, or the ballast-top node under the rail.
    let j_rail = grid
        .y
        .nodes()
        .iter()
        .position(|&y| (y - r.y).abs() < 1e-9)
        .ok_or_else(|| {
            ParameterError::new(
                "rail.y",
                r.y,
                "is not a node across the mesh: the rail must lie within mesh.fine_width",
            )
        })?;
    // What the pads rest on: the embedded sleepers' nodes (rigid bodies), a flexible
    // sleeper's footprint on the ballast top, or the ballast-top node under the rail.
    let mut supports = Vec::with_capacity(pad_x.len());
    for (n, &x) in pad_x.iter().enumerate() {
        match &spec.sleepers {
            Some(s) if s.kind == SleeperKind::Flexible => {
                let footprint = footprint(&grid, &element_material, x, s)?;
                for &(node, w) in &footprint {
                    soil.add_nodal_mass(node, 0.5 * s.mass * w)?;
                }
                supports.push(PadSupport::Footprint(footprint));
                continue;
            }
            _ => {}
        }
        let nodes = if spec.sleepers.is_some() {
            let mut nodes: Vec<usize> = sleeper_elements[n]
                .iter()
                .flat_map(|&[i, j, k]| grid.element_nodes(i, j, k))
                .collect();
            nodes.sort_unstable();
            nodes.dedup();
            nodes
        } else {
            let i = (x / grid.x.size(0)).round() as usize;
            if (grid.x.nodes()[i.min(ex)] - x).abs() > 1e-6 {
                return Err(ParameterError::new(
                    "mesh.x_element",
                    grid.x.size(0),
                    format!(
                        "must divide the sleeper positions (a node under the railpad at {x} m)"
                    ),
                ));
            }
            vec![grid.node(i, j_rail, 0)]
        };
        let body = soil.add_rigid_body(nodes).map_err(|e| match &spec.sleepers {
            Some(s) => ParameterError::new(
                "sleepers.width",
                s.width,
                "the sleepers touch (neighbours share nodes): make them narrower than the spacing by at least one element",
            ),
            None => e,
        })?;
        supports.push(PadSupport::Body(body));
    }
    // The rail spans whole elements from x = 0, ending at most one element before the end
    // (where the loads have left through the lead-in).
    let rail_elements = (length / r.element_length + 1e-9).floor() as usize;
    let mut rail = RailBeam::new(
        rail_elements,
        r.element_length,
        r.bending_stiffness,
        r.mass,
        0.0,
        0.0,
        spec.safety,
    )?;
    // The railpads (and a wheel standing on a pad's node) stiffen the rail's nodes.
    rail.support_nodes(p.stiffness + spec.wheel_stiffness, p.damping, spec.safety);
    let pads: Vec<Railpad> = pad_x
        .iter()
        .zip(supports)
        .map(|(&x, support)| Railpad {
            rail_node: (x / r.element_length).round() as usize,
            support,
            stiffness: p.stiffness,
            damping: p.damping,
        })
        .collect();
    // The soil keeps its step; the rail takes the smallest number of equal substeps within
    // its own stable step, unless the user fixed the number.
    let soil_dt = soil.time_step();
    let rail_dt = rail.time_steps().1;
    let substeps = match spec.substeps {
        Some(m) => {
            if m == 0 {
                return Err(ParameterError::new(
                    "substeps",
                    0.0,
                    "the rail needs at least one step per soil step",
                ));
            }
            let largest = (soil_dt / rail_dt).floor().max(1.0) as usize;
            if m > largest {
                return Err(ParameterError::new(
                    "substeps",
                    m as f64,
                    format!(
                        "at most {largest}: {m} rail steps of its stable {rail_dt:.3e} s exceed the soil's step {soil_dt:.3e} s"
                    ),
                ));
            }
            m
        }
        None => {
            let m = (soil_dt / rail_dt).ceil() as usize;
            // Within rounding below the soil's step, which `CoupledTrack` checks.
            rail.set_time_step(soil_dt / m as f64 * (1.0 - 1e-12))?;
            m
        }
    };
    let track = CoupledTrack::new(soil, rail, pads, substeps).map_err(|e| match &spec.sleepers {
        Some(s) if s.kind == SleeperKind::Flexible && e.name == "railpads.footprint" => ParameterError::new(
            "sleepers.width",
            s.width,
            "flexible sleepers' footprints share ballast-top nodes: make them narrower than the spacing by at least one element",
        ),
        _ => e,
    })?;
    Ok(TrackModel {
        track,
        pad_x,
        sleepers: spec.sleepers.map(|s| s.kind),
        elements: grid.element_count(),
        element_material,
        rail_mass: r.mass,
        pad_stiffness: p.stiffness,
    })
}
