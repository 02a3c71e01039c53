//! The coupled half model of thesis §6.2 built from one description: the layered mesh
//! ([`super::mesh`]), one rail ([`super::beam::RailBeam`], the half model carries one of the
//! two) on railpads every sleeper spacing, the railpads on sleepers ([`super::sleepers`]:
//! embedded rigid bodies or flexible footprints) or, without sleepers, on single ballast-top
//! nodes, fixed or absorbing base, Lysmer dashpots on the far side and both ends, a roller
//! symmetry plane under the track centre, the rail subcycled in the soil's step
//! ([`super::coupled`]).

use super::beam::RailBeam;
use super::constraints::BodyShape;
use super::coupled::{CoupledTrack, PadSupport, Railpad};
use super::error::FemError;
use super::explicit::{Explicit, Precision};
use super::grid::Grid;
use super::mesh::{self, MeshSpec};
use super::model::{Face, Faces, FemMaterial, Model, VOID};
use super::sleeper_beam;
use super::sleepers::{self, SleeperKind, SleeperSides, SleeperSpec};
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
    /// Materials given element by element over the mesh's (the softened soil of the
    /// equivalent-linear iteration); none by default.
    pub overrides: MaterialOverrides,
    /// The element kernel's arithmetic.
    pub precision: Precision,
}

/// Materials set element by element on top of the mesh's layers and regions: appended to the
/// model's materials (after the sleepers'), each listed element taking one of them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MaterialOverrides {
    pub materials: Vec<FemMaterial>,
    /// (element in [`super::grid::Grid::element`] order, index into `materials`).
    pub elements: Vec<(usize, u16)>,
}

/// The built model.
pub struct TrackModel {
    pub track: CoupledTrack,
    /// x of each railpad (m), in the order of the pads.
    pub pad_x: Vec<f64>,
    /// The sleepers the pads rest on (None: single nodes).
    pub sleepers: Option<SleeperSpec>,
    /// Number of hexahedra.
    pub elements: usize,
    /// Each element's material: an index into the spec's materials (then the sleepers'), or
    /// [`super::model::VOID`].
    pub element_material: Vec<u16>,
    /// Rail mass (kg/m) and railpad stiffness (N/m), for the self-weight state.
    pub rail_mass: f64,
    pub pad_stiffness: f64,
}

/// The model before the solver: the railpads' positions, the grid, the materials (the
/// sleepers' added) and each element's, and the elements of each embedded sleeper.
struct Layout {
    pad_x: Vec<f64>,
    grid: Grid,
    materials: Vec<FemMaterial>,
    element_material: Vec<u16>,
    sleeper_elements: Vec<Vec<[usize; 3]>>,
}

/// The grid and each element's material (an index into the spec's materials, then the
/// sleepers', or [`VOID`]) of the model [`build`] makes, without the overrides and without
/// building the solver.
pub fn element_layout(spec: &TrackModelSpec) -> Result<(Grid, Vec<u16>), FemError> {
    let l = layout(spec)?;
    Ok((l.grid, l.element_material))
}

fn layout(spec: &TrackModelSpec) -> Result<Layout, FemError> {
    let pad_x = pad_positions(spec)?;
    let mut mesh_spec = spec.mesh.clone();
    mesh_spec.y_breaks.push(spec.rail.y);
    let mut materials = spec.materials.clone();
    let embedded = spec.sleepers.filter(|s| s.kind == SleeperKind::Embedded);
    if let Some(s) = &spec.sleepers {
        s.check(spec.rail.y, mesh_spec.layers[0].thickness)?;
    }
    if let Some(s) = &embedded {
        let ballast = mesh_spec.layers[0].material as usize;
        materials.push(sleepers::embedded_material(&materials[ballast]));
        let material = (materials.len() - 1) as u16;
        let regions = sleepers::embedded_regions(s, &pad_x, spec.mesh.length, material);
        mesh_spec.regions.extend(regions);
    }
    let (grid, mut element_material) = mesh::build(&mesh_spec)?;
    if let Some(s) = embedded.filter(|s| s.sides == SleeperSides::Free) {
        let ballast = mesh_spec.layers[0].material;
        sleepers::clear_beside(&grid, &mut element_material, ballast, s.height);
    }
    // Elements of each embedded sleeper and the sleeper material's density.
    let mut sleeper_elements = vec![Vec::new(); pad_x.len()];
    if let Some(s) = &embedded {
        let material = (materials.len() - 1) as u16;
        let embedded = sleepers::embedded_elements(s, &grid, &element_material, material, &pad_x)?;
        sleeper_elements = embedded.elements;
        materials
            .last_mut()
            .expect("the sleepers' material")
            .elastic
            .density = embedded.density;
    }
    Ok(Layout {
        pad_x,
        grid,
        materials,
        element_material,
        sleeper_elements,
    })
}

/// The soil's model of a spec, with the pad positions and the embedded sleepers' elements of
/// its layout.
pub(super) struct SoilModel {
    pub model: Model,
    pub pad_x: Vec<f64>,
    pub sleeper_elements: Vec<Vec<[usize; 3]>>,
}

/// The soil's model of `spec` (mesh, materials with the overrides applied, faces).
pub(super) fn soil_model(spec: &TrackModelSpec) -> Result<SoilModel, FemError> {
    let Layout {
        pad_x,
        grid,
        mut materials,
        element_material,
        sleeper_elements,
    } = layout(spec)?;
    let element_material = apply_overrides(&spec.overrides, &mut materials, element_material)?;
    let side = spec.sides;
    let model = Model {
        grid,
        materials,
        element_material,
        faces: Faces {
            x_min: side,
            x_max: side,
            y_min: Face::Roller,
            y_max: side,
            z_min: Face::Free,
            z_max: spec.base,
        },
    };
    Ok(SoilModel {
        model,
        pad_x,
        sleeper_elements,
    })
}

/// Builds the model: mesh, materials, sleepers, rail, railpads and the time steps.
pub fn build(spec: &TrackModelSpec) -> Result<TrackModel, FemError> {
    let SoilModel {
        model,
        pad_x,
        sleeper_elements,
    } = soil_model(spec)?;
    let (grid, element_material) = (model.grid.clone(), model.element_material.clone());
    let mut soil = Explicit::new(&model, spec.safety)?;
    soil.set_precision(spec.precision);
    let supports = pad_supports(
        spec,
        &mut soil,
        &element_material,
        &pad_x,
        &sleeper_elements,
    )?;
    // After the bodies, whose own stiffness may lower the stable step.
    if let Some(dt) = spec.time_step {
        soil.set_time_step(dt)?;
    }
    let p = &spec.pads;
    let pads: Vec<Railpad> = pad_x
        .iter()
        .zip(supports)
        .map(|(&x, support)| Railpad {
            rail_node: (x / spec.rail.element_length).round() as usize,
            support,
            stiffness: p.stiffness,
            damping: p.damping,
        })
        .collect();
    let (rail, substeps) = rail_and_substeps(spec, &mut soil, &pads)?;
    let track = CoupledTrack::new(soil, rail, pads, substeps).map_err(|e| match (&spec.sleepers, e) {
        (Some(s), FemError::SharedFootprint { .. }) => ParameterError::new(
            "sleepers.width",
            s.width,
            "flexible sleepers' footprints share ballast-top nodes: make them narrower than the spacing by at least one element",
        )
        .into(),
        (_, e) => e,
    })?;
    Ok(TrackModel {
        track,
        pad_x,
        sleepers: spec.sleepers,
        elements: grid.element_count(),
        element_material,
        rail_mass: spec.rail.mass,
        pad_stiffness: p.stiffness,
    })
}

/// The elements' materials with `overrides` applied (their materials appended to
/// `materials`); an error when the materials would not fit the element index.
fn apply_overrides(
    overrides: &MaterialOverrides,
    materials: &mut Vec<FemMaterial>,
    mut element_material: Vec<u16>,
) -> Result<Vec<u16>, ParameterError> {
    let base = materials.len();
    let total = base + overrides.materials.len();
    if total >= VOID as usize {
        return Err(ParameterError::new(
            "materials",
            total as f64,
            format!("are too many for one model (at most {})", VOID - 1),
        ));
    }
    materials.extend_from_slice(&overrides.materials);
    for &(e, m) in &overrides.elements {
        let (Some(slot), true) = (
            element_material.get_mut(e),
            (m as usize) < overrides.materials.len(),
        ) else {
            return Err(ParameterError::new(
                "overrides.elements",
                e as f64,
                "names an element or a material that does not exist",
            ));
        };
        *slot = (base + m as usize) as u16;
    }
    Ok(element_material)
}

/// The railpads' positions x (m): from the first, every spacing, within the model; the rail
/// and pad keys checked, and a rail node at every pad.
fn pad_positions(spec: &TrackModelSpec) -> Result<Vec<f64>, ParameterError> {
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
    Ok(pad_x)
}

/// What each railpad rests on: an embedded sleeper's nodes (a rigid body), a flexible
/// sleeper's footprint on the ballast top (its mass added to the footprint's nodes), or,
/// without sleepers, the ballast-top node under the rail (a one-node body).
fn pad_supports(
    spec: &TrackModelSpec,
    soil: &mut Explicit,
    element_material: &[u16],
    pad_x: &[f64],
    sleeper_elements: &[Vec<[usize; 3]>],
) -> Result<Vec<PadSupport>, FemError> {
    let grid = soil.grid().clone();
    let r = &spec.rail;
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
    let ex = grid.shape()[0];
    let mut supports = Vec::with_capacity(pad_x.len());
    for (n, &x) in pad_x.iter().enumerate() {
        if let Some(s) = spec.sleepers.filter(|s| s.kind == SleeperKind::Flexible) {
            let footprint = sleepers::footprint(&grid, element_material, x, &s)?;
            for &(node, w) in &footprint {
                soil.add_nodal_mass(node, 0.5 * s.mass * w)?;
            }
            supports.push(PadSupport::Footprint(footprint));
            continue;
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
                )
                .into());
            }
            vec![grid.node(i, j_rail, 0)]
        };
        let shape = match spec.sleepers.and_then(|s| s.beam.map(|b| (s, b))) {
            Some((s, beam)) => {
                let (nx, ny) = (grid.x.nodes().len(), grid.y.nodes().len());
                let at = |node: usize| {
                    let (i, j, k) = (node % nx, (node / nx) % ny, node / (nx * ny));
                    [grid.x.nodes()[i], grid.y.nodes()[j], grid.z.nodes()[k]]
                };
                let (width, height) = (s.width, s.height);
                sleeper_beam::body_shape(&beam, nodes, at, x, s.half_length, width, height, r.y)
            }
            None => BodyShape::translation(nodes),
        };
        let body = soil.add_body(shape).map_err(|e| match (&spec.sleepers, e) {
            (Some(s), FemError::BodyNode { .. }) => ParameterError::new(
                "sleepers.width",
                s.width,
                "the sleepers touch (neighbours share nodes): make them narrower than the spacing by at least one element",
            )
            .into(),
            (_, e) => e,
        })?;
        supports.push(PadSupport::Body(body));
    }
    Ok(supports)
}

/// The rail of `spec` as a free beam of `elements` elements (no bed, no pads yet).
pub(super) fn rail_beam(
    spec: &TrackModelSpec,
    elements: usize,
) -> Result<RailBeam, ParameterError> {
    let r = &spec.rail;
    RailBeam::new(
        elements,
        r.element_length,
        r.bending_stiffness,
        r.mass,
        0.0,
        0.0,
        spec.safety,
    )
}

/// The rail beam on its railpads and the number of rail substeps per soil step: the soil
/// keeps its step, lowered to the railpads' resonance step where that is shorter
/// ([`CoupledTrack::resonance_step`]); the rail takes the smallest number of equal substeps
/// within its own stable step, unless the spec fixes the number.
fn rail_and_substeps(
    spec: &TrackModelSpec,
    soil: &mut Explicit,
    pads: &[Railpad],
) -> Result<(RailBeam, usize), ParameterError> {
    let r = &spec.rail;
    // The rail spans whole elements from x = 0, ending at most one element before the end
    // (where the loads have left through the lead-in).
    let rail_elements = (spec.mesh.length / r.element_length + 1e-9).floor() as usize;
    let mut rail = rail_beam(spec, rail_elements)?;
    // The railpads (and a wheel standing on a pad's node) on their supports, which move with
    // the rail's step as masses on their own springs in the soil.
    CoupledTrack::fit_rail_step(&mut rail, soil, pads, spec.wheel_stiffness, spec.safety);
    let resonance = CoupledTrack::resonance_step(soil, &rail, pads);
    let resonates = |key: &str, value: f64, dt: f64| {
        ParameterError::new(
            key,
            value,
            format!(
                "a soil step of {dt:.3e} s exceeds {resonance:.3e} s, where the railpads on their supports resonate with the rail's substeps and the run would be unstable (docs/fem.md \"The rail's substeps\")"
            ),
        )
    };
    if let Some(dt) = spec.time_step.filter(|&dt| dt > resonance) {
        return Err(resonates("time_step", dt, dt));
    }
    if spec.substeps.is_none() && soil.time_step() > spec.safety * resonance {
        soil.set_time_step(spec.safety * resonance)?;
    }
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
            if m as f64 * rail_dt > resonance {
                return Err(resonates("substeps", m as f64, m as f64 * rail_dt));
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
    let least = CoupledTrack::least_pad_damping(soil, pads, substeps as f64 * rail.time_steps().1);
    if spec.pads.damping < least {
        return Err(ParameterError::new(
            "railpads.damping",
            spec.pads.damping,
            format!(
                "railpads on supports this light (single nodes of a fine mesh) ring faster than a soil step resolves, and below {least:.0} N s/m (5 % of critical on the lightest) the rail's modes that move them resonate with the soil's step (docs/fem.md \"The rail's substeps\"): give the pads at least that, or rest them on sleepers"
            ),
        ));
    }
    Ok((rail, substeps))
}
