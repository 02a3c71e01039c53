//! The mesh generator of the half model (thesis §6.5.1): a structured grid built from the
//! layers, no external mesher needed.
//!
//! - x (along the track): uniform elements of `x_element` over `length`, which it must
//!   divide;
//! - y (across, 0 = symmetry plane under the track centre): uniform elements of `y_element`
//!   over `fine_width` (the track), then growing by `stretch` to `width`; every face of a
//!   region and every `y_breaks` coordinate (e.g. the rail) is a node;
//! - z (depth): layer by layer, top first; in each layer the elements start at the size of the
//!   element above (or the layer's own `element_size` at the top), grow by `stretch` and never
//!   exceed the layer's `element_size` (0.2 m track, 0.6 m soil in the thesis), with every layer
//!   interface and every `z_breaks` depth (the tops and feet of columns) on a node: a break
//!   cuts its layer into two parts meshed alike.
//!
//! Materials: each element takes its layer's material, or that of the region (a box with its
//! own material: sleepers, columns, slabs, transitions) that contains its centre. Regions may
//! not overlap and must lie inside the mesh; along x their faces should fall on the uniform
//! element edges (a sleeper of 0.2 m on 0.2 m elements), across they are nodes. Columns
//! ([`super::columns`]) are regions whose faces are nodes on all three axes: their layouts
//! are checked to fall on the element edges along x, their depths are `z_breaks`.

use super::grid::{Axis, Grid};
use crate::error::{positive, ParameterError, Short};

/// One layer, top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerMesh {
    /// Thickness (m).
    pub thickness: f64,
    /// Largest element size in the layer (m).
    pub element_size: f64,
    /// Index of the layer's material.
    pub material: u16,
}

/// A box region with its own material.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// Name, for messages.
    pub name: String,
    /// Lower and upper corners (m): x along, y across, z depth.
    pub min: [f64; 3],
    pub max: [f64; 3],
    /// Index of its material.
    pub material: u16,
}

/// What to mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSpec {
    /// Track length meshed (m) and element size along it (m).
    pub length: f64,
    pub x_element: f64,
    /// Half width (m), the finely meshed part (m) and its element size (m).
    pub width: f64,
    pub fine_width: f64,
    pub y_element: f64,
    /// Largest element size across (m) where the grading ends (the resolution of the far
    /// field; infinity for none).
    pub y_element_max: f64,
    /// Coordinates across that must be nodes (m), e.g. the rail.
    pub y_breaks: Vec<f64>,
    /// Depths that must be nodes (m), e.g. the tops and feet of columns.
    pub z_breaks: Vec<f64>,
    /// Geometric growth of the element size with depth and width (the thesis: 1.2).
    pub stretch: f64,
    pub layers: Vec<LayerMesh>,
    pub regions: Vec<Region>,
}

/// The most elements along one axis.
pub const MAX_PER_AXIS: f64 = 1e5;

/// The most elements of a model (about 150 bytes each in the solver: about 3 GB).
pub const MAX_ELEMENTS: usize = 20_000_000;

/// Bounds on the element counts of the three axes before any is built: at most
/// [`MAX_PER_AXIS`] each (an element size of 1e-300 m would otherwise exhaust the memory),
/// and `y_element` within the width.
fn check_axis_sizes(spec: &MeshSpec, along: f64) -> Result<(), ParameterError> {
    let too_many = |key: &str, value: f64, count: f64, what: &str| {
        ParameterError::new(
            key,
            value,
            format!("gives {count:.3e} elements {what}, more than {MAX_PER_AXIS:.0}: use larger elements"),
        )
    };
    if along > MAX_PER_AXIS {
        return Err(too_many(
            "x_element",
            spec.x_element,
            along,
            "along the track",
        ));
    }
    if spec.y_element > spec.width {
        return Err(ParameterError::new(
            "y_element",
            spec.y_element,
            format!("must not exceed the width {} m", Short(spec.width)),
        ));
    }
    let across = spec.width / spec.y_element;
    if across > MAX_PER_AXIS {
        return Err(too_many("y_element", spec.y_element, across, "across"));
    }
    // In depth an element is at least the smallest element size of its layer and those above.
    let (mut smallest, mut deep) = (f64::INFINITY, 0.0);
    for (i, l) in spec.layers.iter().enumerate() {
        let loc = format!("layers[{}]", i + 1);
        positive("thickness", l.thickness).map_err(|e| e.within(&loc))?;
        positive("element_size", l.element_size).map_err(|e| e.within(&loc))?;
        smallest = smallest.min(l.element_size);
        deep += l.thickness / smallest;
        if deep > MAX_PER_AXIS {
            return Err(too_many(
                &format!("{loc}.element_size"),
                l.element_size,
                deep,
                "in depth",
            ));
        }
    }
    Ok(())
}

/// The grid and each element's material.
pub fn build(spec: &MeshSpec) -> Result<(Grid, Vec<u16>), ParameterError> {
    positive("length", spec.length)?;
    positive("x_element", spec.x_element)?;
    positive("width", spec.width)?;
    positive("y_element", spec.y_element)?;
    if spec.layers.is_empty() {
        return Err(ParameterError::new(
            "layers",
            0.0,
            "the mesh needs at least one layer",
        ));
    }
    let along = spec.length / spec.x_element;
    if (along - along.round()).abs() > 1e-6 * along.max(1.0) {
        return Err(ParameterError::new(
            "x_element",
            spec.x_element,
            format!(
                "must divide the length {} m into whole elements ({along:.3} here)",
                spec.length
            ),
        ));
    }
    check_axis_sizes(spec, along)?;
    let nx = along.round().max(1.0) as usize;
    let x = Axis::uniform(0.0, spec.length, nx)?;
    let y = across(spec)?;
    let z = depth(spec)?;
    let grid = Grid { x, y, z };
    let elements = grid.element_count();
    if elements > MAX_ELEMENTS {
        return Err(ParameterError::new(
            "x_element",
            spec.x_element,
            format!(
                "with the other element sizes gives {elements} elements ({} along, {} across, {} deep), more than {MAX_ELEMENTS} (about 3 GB): use larger elements or a smaller model",
                grid.x.elements(),
                grid.y.elements(),
                grid.z.elements()
            ),
        ));
    }
    check_regions(spec, &grid)?;
    let [ex, ey, ez] = grid.shape();
    let mut material = vec![0u16; grid.element_count()];
    // Layer of each z element, by its centre.
    let tops: Vec<f64> = spec
        .layers
        .iter()
        .scan(0.0, |d, l| {
            let top = *d;
            *d += l.thickness;
            Some(top)
        })
        .collect();
    for k in 0..ez {
        let zc = 0.5 * (grid.z.nodes()[k] + grid.z.nodes()[k + 1]);
        let layer = tops.partition_point(|&t| t <= zc).max(1) - 1;
        for j in 0..ey {
            let yc = 0.5 * (grid.y.nodes()[j] + grid.y.nodes()[j + 1]);
            for i in 0..ex {
                let xc = 0.5 * (grid.x.nodes()[i] + grid.x.nodes()[i + 1]);
                let c = [xc, yc, zc];
                let m = spec
                    .regions
                    .iter()
                    .find(|r| (0..3).all(|a| c[a] > r.min[a] && c[a] < r.max[a]))
                    .map_or(spec.layers[layer].material, |r| r.material);
                material[grid.element(i, j, k)] = m;
            }
        }
    }
    Ok((grid, material))
}

/// The y axis: fine over [0, fine_width] with every break and region face a node, graded
/// beyond.
fn across(spec: &MeshSpec) -> Result<Axis, ParameterError> {
    let fine = spec.fine_width.clamp(spec.y_element, spec.width);
    let mut breaks: Vec<f64> = vec![0.0, fine];
    breaks.extend(
        spec.y_breaks
            .iter()
            .copied()
            .filter(|&y| y > 0.0 && y < fine),
    );
    for r in &spec.regions {
        breaks.extend(
            [r.min[1], r.max[1]]
                .into_iter()
                .filter(|&y| y > 0.0 && y < fine),
        );
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut nodes = vec![0.0];
    for w in breaks.windows(2) {
        // (A tolerance: 2.1 - 1.7 = 0.4000000000000001 must not take three 0.2 m elements.)
        let n = ((w[1] - w[0]) / spec.y_element - 1e-9).ceil().max(1.0) as usize;
        nodes.extend((1..=n).map(|i| w[0] + (w[1] - w[0]) * i as f64 / n as f64));
    }
    if spec.width > fine + 1e-9 {
        let rest = Axis::graded(
            fine,
            0.0,
            spec.y_element,
            spec.width - fine,
            spec.stretch,
            spec.y_element_max,
        )?;
        nodes.extend(&rest.nodes()[1..]);
    }
    Axis::new(nodes)
}

/// The z axis, layer by layer (see the module docs).
fn depth(spec: &MeshSpec) -> Result<Axis, ParameterError> {
    if !(1.0..=3.0).contains(&spec.stretch) {
        return Err(ParameterError::new(
            "stretch",
            spec.stretch,
            "must be between 1 and 3 (the thesis grades by 1.2)",
        ));
    }
    let mut nodes = vec![0.0];
    let mut size: Option<f64> = None;
    let mut top = 0.0;
    // The layers, each cut at the breaks inside it into parts meshed alike: (thickness,
    // element size).
    let mut parts = Vec::new();
    for (i, l) in spec.layers.iter().enumerate() {
        let loc = format!("layers[{}]", i + 1);
        positive("thickness", l.thickness).map_err(|e| e.within(&loc))?;
        positive("element_size", l.element_size).map_err(|e| e.within(&loc))?;
        let bottom = top + l.thickness;
        let mut cuts: Vec<f64> = spec
            .z_breaks
            .iter()
            .copied()
            .filter(|&z| z > top + 1e-9 && z < bottom - 1e-9)
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let mut from = top;
        for z in cuts.into_iter().chain([bottom]) {
            parts.push((z - from, l.element_size));
            from = z;
        }
        top = bottom;
    }
    top = 0.0;
    for (thickness, element_size) in parts {
        // Sizes growing from the one above, capped by the layer's.
        let mut sizes = Vec::new();
        let mut h = size.map_or(element_size, |s| (s * spec.stretch).min(element_size));
        let mut total = 0.0;
        while total < thickness - 1e-9 {
            sizes.push(h);
            total += h;
            h = (h * spec.stretch).min(element_size);
        }
        // Fit the layer exactly: drop an overshooting last element when the others, stretched
        // to fill the layer, stay within the layer's size; then scale.
        if let Some(&last) = sizes.last() {
            let rest = total - last;
            let largest = sizes[..sizes.len() - 1]
                .iter()
                .fold(0.0_f64, |a, &b| a.max(b));
            if rest > 0.0
                && total - thickness > 0.5 * last
                && largest * thickness / rest <= element_size * (1.0 + 1e-9)
            {
                sizes.pop();
                total = rest;
            }
        }
        let scale = thickness / total;
        let mut z = top;
        for s in &sizes {
            z += s * scale;
            nodes.push(z);
        }
        let n = nodes.len();
        nodes[n - 1] = top + thickness;
        top += thickness;
        size = sizes.last().map(|s| s * scale);
    }
    Axis::new(nodes)
}

fn check_regions(spec: &MeshSpec, grid: &Grid) -> Result<(), ParameterError> {
    let ends = [
        grid.x.nodes()[grid.x.elements()],
        grid.y.nodes()[grid.y.elements()],
        grid.z.nodes()[grid.z.elements()],
    ];
    for (i, r) in spec.regions.iter().enumerate() {
        for a in 0..3 {
            let proper = r.min[a] < r.max[a] && r.min[a].is_finite() && r.max[a].is_finite();
            if !proper || r.min[a] < -1e-9 || r.max[a] > ends[a] + 1e-9 {
                return Err(ParameterError::new(
                    "regions",
                    i as f64 + 1.0,
                    format!(
                        "region \"{}\" must be a box inside the mesh (0..{:.2}, 0..{:.2}, 0..{:.2} m)",
                        r.name, ends[0], ends[1], ends[2]
                    ),
                ));
            }
        }
        for s in &spec.regions[..i] {
            if (0..3).all(|a| r.min[a] < s.max[a] - 1e-9 && s.min[a] < r.max[a] - 1e-9) {
                return Err(ParameterError::new(
                    "regions",
                    i as f64 + 1.0,
                    format!("region \"{}\" overlaps region \"{}\"", r.name, s.name),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
