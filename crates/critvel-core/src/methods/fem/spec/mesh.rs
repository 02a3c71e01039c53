//! The mesh of a 3D run from `[fem.mesh]`, `[[fem.layers]]`, `[[fem.regions]]` and
//! `[[fem.columns]]`: each layer's, region's and column layout's material checked against the
//! resolution rule, the column layouts placed as regions with every face on a node, the
//! element along the track dividing the model's length, the grading between 1 and 3.

use super::materials::resolves;
use super::{finite, FemSpec};
use crate::error::{positive, ParameterError};
use crate::methods::fem::columns::{overlap, ColumnBounds};
use crate::methods::fem::error::FemError;
use crate::methods::fem::mesh::{LayerMesh, MeshSpec, Region};
use crate::methods::fem::model::{FemMaterial, VOID};
use crate::methods::fem::sleepers::SleeperKind;

/// The mesh description and what it refers to.
pub(super) struct MeshedLayers {
    pub mesh: MeshSpec,
    /// The layers' materials (in layer order), then the regions'.
    pub materials: Vec<FemMaterial>,
    /// Layer names (top first) for reports.
    pub layer_names: Vec<String>,
}

/// The mesh, the materials of its layers and regions (each checked against the
/// resolution rule) and the layers' names.
pub(super) fn mesh_and_materials(
    spec: &FemSpec,
    frequencies: [f64; 2],
    resolution: (f64, f64),
) -> Result<MeshedLayers, FemError> {
    if spec.layers.is_empty() {
        return Err(FemError::input(
            "fem.layers",
            "is empty: give the meshed layers, top (ballast) to the base, each with thickness and element_size",
        ));
    }
    let m = &spec.mesh;
    // The far field across is meshed up to this size (default: the largest layer's).
    let largest = spec
        .layers
        .iter()
        .map(|l| l.element_size)
        .fold(0.0, f64::max);
    let y_element_max = m.y_element_max.unwrap_or(largest);
    let mut materials = Vec::new();
    let (layers, layer_names) =
        layers(spec, y_element_max, &mut materials, frequencies, resolution)?;
    let regions = regions(spec, &mut materials, frequencies, resolution)?;
    let mut mesh = MeshSpec {
        length: positive("fem.mesh.length", m.length)?,
        x_element: positive("fem.mesh.x_element", m.x_element)?,
        width: positive("fem.mesh.width", m.width)?,
        fine_width: positive("fem.mesh.fine_width", m.fine_width.unwrap_or(3.0))?,
        y_element: positive("fem.mesh.y_element", m.y_element)?,
        y_element_max: positive("fem.mesh.y_element_max", y_element_max)?,
        y_breaks: Vec::new(),
        z_breaks: Vec::new(),
        stretch: m.stretch.unwrap_or(1.2),
        layers,
        regions,
    };
    check_grid(&mesh)?;
    let (columns, z_breaks) = columns(spec, &mesh, &mut materials, frequencies, resolution)?;
    mesh.regions.extend(columns);
    mesh.z_breaks = z_breaks;
    Ok(MeshedLayers {
        mesh,
        materials,
        layer_names,
    })
}

/// The meshed layers (their materials appended to `materials`, each checked against the
/// resolution rule with the element sizes that mesh it) and their names for reports.
fn layers(
    spec: &FemSpec,
    y_element_max: f64,
    materials: &mut Vec<FemMaterial>,
    frequencies: [f64; 2],
    (max_frequency, per_wavelength): (f64, f64),
) -> Result<(Vec<LayerMesh>, Vec<String>), FemError> {
    let m = &spec.mesh;
    let mut layers = Vec::new();
    let mut layer_names = Vec::new();
    for (i, l) in spec.layers.iter().enumerate() {
        let loc = format!("fem.layers[{}]", i + 1);
        positive(&format!("{loc}.thickness"), l.thickness)?;
        positive(&format!("{loc}.element_size"), l.element_size)?;
        let material = l
            .material
            .material(&loc, frequencies, spec.stiffness_damping)?;
        let name = l.name.clone().unwrap_or_else(|| loc.clone());
        let sizes = [
            (format!("{loc}.element_size"), l.element_size),
            ("fem.mesh.x_element".to_string(), m.x_element),
            ("fem.mesh.y_element".to_string(), m.y_element),
            ("fem.mesh.y_element_max".to_string(), y_element_max),
        ];
        resolves(&name, &material, &sizes, max_frequency, per_wavelength)?;
        materials.push(material);
        layers.push(LayerMesh {
            thickness: l.thickness,
            element_size: l.element_size,
            material: i as u16,
        });
        layer_names.push(l.name.clone().unwrap_or_else(|| format!("layer {}", i + 1)));
    }
    Ok((layers, layer_names))
}

/// The `[[fem.regions]]` boxes (finite corners), their materials appended to `materials`
/// (checked against the resolution rule), void ones of [`VOID`].
fn regions(
    spec: &FemSpec,
    materials: &mut Vec<FemMaterial>,
    frequencies: [f64; 2],
    (max_frequency, per_wavelength): (f64, f64),
) -> Result<Vec<Region>, FemError> {
    let m = &spec.mesh;
    let mut regions = Vec::new();
    for (i, r) in spec.regions.iter().enumerate() {
        let loc = format!("fem.regions[{}]", i + 1);
        for a in 0..3 {
            finite(&format!("{loc}.min[{}]", a + 1), r.min[a])?;
            finite(&format!("{loc}.max[{}]", a + 1), r.max[a])?;
        }
        let index = match &r.material {
            None => VOID,
            Some(keys) => {
                let material = keys.material(&loc, frequencies, spec.stiffness_damping)?;
                let name = r.name.clone().unwrap_or_else(|| loc.clone());
                let sizes = [
                    ("fem.mesh.x_element".to_string(), m.x_element),
                    ("fem.mesh.y_element".to_string(), m.y_element),
                ];
                resolves(&name, &material, &sizes, max_frequency, per_wavelength)?;
                materials.push(material);
                (materials.len() - 1) as u16
            }
        };
        regions.push(Region {
            name: r
                .name
                .clone()
                .unwrap_or_else(|| format!("region {}", i + 1)),
            min: r.min,
            max: r.max,
            material: index,
        });
    }
    Ok(regions)
}

/// The element along the track divides the model's length; the grading lies in [1, 3].
fn check_grid(mesh: &MeshSpec) -> Result<(), FemError> {
    let along = mesh.length / mesh.x_element;
    if (along - along.round()).abs() > 1e-6 * along.max(1.0) {
        return Err(ParameterError::new(
            "fem.mesh.x_element",
            mesh.x_element,
            format!(
                "must divide fem.mesh.length = {} m into whole elements ({along:.3} here)",
                mesh.length
            ),
        )
        .into());
    }
    if !(1.0..=3.0).contains(&mesh.stretch) {
        return Err(ParameterError::new(
            "fem.mesh.stretch",
            mesh.stretch,
            "must be between 1 and 3 (the thesis grades by 1.2)",
        )
        .into());
    }
    Ok(())
}

/// The regions of the column layouts (`[[fem.columns]]`), their materials appended to
/// `materials`, and the depths of their heads and feet (nodes of the mesh). Each layout is
/// placed by [`ColumnLayout::placed`](crate::methods::fem::columns::ColumnLayout::placed);
/// its boxes must not overlap a `[[fem.regions]]` box or another layout's. `mesh` is the
/// checked mesh without them.
fn columns(
    spec: &FemSpec,
    mesh: &MeshSpec,
    materials: &mut Vec<FemMaterial>,
    frequencies: [f64; 2],
    (max_frequency, per_wavelength): (f64, f64),
) -> Result<(Vec<Region>, Vec<f64>), FemError> {
    let m = mesh;
    // The width within which region faces across are nodes (as `mesh::build` takes it).
    let fine_width = m.fine_width.min(m.width).max(m.y_element);
    let (track_half_width, sleeper_height) = match &spec.sleepers {
        Some(s) => (
            s.half_length,
            match s.kind {
                SleeperKind::Embedded => s.height.unwrap_or(0.0),
                SleeperKind::Flexible => 0.0,
            },
        ),
        None => (spec.rail.y.unwrap_or(0.75), 0.0),
    };
    let bounds = ColumnBounds {
        length: m.length,
        depth: m.layers.iter().map(|l| l.thickness).sum(),
        x_element: m.x_element,
        fine_width,
        track_half_width,
        sleeper_height,
    };
    let mut regions: Vec<(String, Region)> = Vec::new();
    let mut z_breaks = Vec::new();
    for (n, c) in spec.columns.iter().enumerate() {
        let loc = format!("fem.columns[{}]", n + 1);
        let name = c
            .name
            .clone()
            .unwrap_or_else(|| format!("columns {}", n + 1));
        let material = c
            .material
            .material(&loc, frequencies, spec.stiffness_damping)?;
        let sizes = [
            ("fem.mesh.x_element".to_string(), m.x_element),
            ("fem.mesh.y_element".to_string(), m.y_element),
        ];
        resolves(&name, &material, &sizes, max_frequency, per_wavelength)?;
        materials.push(material);
        let index = (materials.len() - 1) as u16;
        let boxes = c.layout.placed(&loc, &bounds)?;
        for b in boxes {
            let clash = spec
                .regions
                .iter()
                .enumerate()
                .find(|(_, r)| overlap((&b.min, &b.max), (&r.min, &r.max)))
                .map(|(i, r)| {
                    r.name
                        .clone()
                        .unwrap_or_else(|| format!("fem.regions[{}]", i + 1))
                })
                .or_else(|| {
                    regions
                        .iter()
                        .find(|(_, r)| overlap((&b.min, &b.max), (&r.min, &r.max)))
                        .map(|(owner, r)| format!("the {} ({owner})", r.name))
                });
            if let Some(other) = clash {
                let (key, value) = b.along[0];
                return Err(ParameterError::new(
                    &format!("{loc}.{key}"),
                    value,
                    format!(
                        "puts the {} (x = {:.3} to {:.3} m) over {other}: column layouts must not overlap each other or the regions",
                        b.part, b.min[0], b.max[0]
                    ),
                )
                .into());
            }
            z_breaks.extend([b.min[2], b.max[2]]);
            regions.push((
                loc.clone(),
                Region {
                    name: format!("{} of {name}", b.part),
                    min: b.min,
                    max: b.max,
                    material: index,
                },
            ));
        }
    }
    Ok((regions.into_iter().map(|(_, r)| r).collect(), z_breaks))
}
