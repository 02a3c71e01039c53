//! VTK XML files for ParaView: the 3D model's grid, or one horizontal node plane of it, as a
//! rectilinear grid (`.vtr`), and a time-series collection (`.pvd`).
//!
//! The model's grid is rectilinear: node coordinates `x` (nx + 1 values), `y` (ny + 1) and `z`
//! (nz + 1), with z the depth (positive downward, 0 at the ground surface). Node (i, j, k) has
//! index `i + (nx + 1) * (j + (ny + 1) * k)` and element (i, j, k) index `i + nx * (j + ny * k)`.
//! A `.vtr` file holds only the three coordinate arrays besides the fields: no points, no
//! connectivity, no cell types.
//!
//! The grid is written in VTK's right-handed frame with the vertical axis pointing **up**: the
//! node at model coordinates (x, y, z) is at (x, y, -z), so ParaView shows the ground surface on
//! top and depth as negative elevation. VTK wants every coordinate array increasing, so the
//! written z coordinates run from the deepest node plane (-z_nz) up to the surface (+0.0), and
//! the point and cell fields are written plane by plane in that order: the model's node plane k
//! is VTK's plane nz - k, its element layer k VTK's layer nz - 1 - k. Within a plane the order is
//! the model's (x fastest, then y), as VTK's.
//!
//! Encoding: `RectilinearGrid` version 1.0, little-endian, UInt64 headers, all arrays raw
//! Float64 in one `AppendedData` block (each preceded by its byte count).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::{bail, Context, Result};

/// A named field on points or cells: `components` values per point/cell (1 scalar, 3 vector),
/// stored contiguously (all components of point/cell 0, then of point/cell 1, ...).
pub struct Field<'a> {
    /// The array's name in ParaView.
    pub name: &'a str,
    /// Values per point or cell: 1 for a scalar, 3 for a vector.
    pub components: usize,
    /// `components` values per point or cell, in node or element index order.
    pub values: &'a [f64],
}

/// Buffer size of the file writer.
const BUFFER: usize = 1 << 16;
/// Values converted to bytes at a time.
const CHUNK: usize = 1024;

/// Writes the whole volume as a rectilinear grid (.vtr): point fields ((nx+1)(ny+1)(nz+1)
/// points) and cell fields (nx·ny·nz cells), given in the model's node and element index order.
/// The grid is written with the vertical axis up (elevation -z, the ground surface z = 0 on top),
/// its planes from the deepest up (see the module's documentation).
pub fn write_volume(
    path: &Path,
    x: &[f64],
    y: &[f64],
    z: &[f64],
    point_fields: &[Field],
    cell_fields: &[Field],
) -> Result<()> {
    check_axis(path, "x", x)?;
    check_axis(path, "y", y)?;
    check_axis(path, "z", z)?;
    let (nx, ny, nz) = (x.len() - 1, y.len() - 1, z.len() - 1);
    let points = x.len() * y.len() * z.len();
    let cells = nx * ny * nz;
    let piece = Piece {
        extent: [nx, ny, nz],
        point_data: reversed(
            fields(path, "point", points, point_fields)?,
            x.len() * y.len(),
        ),
        cell_data: reversed(fields(path, "cell", cells, cell_fields)?, nx * ny),
        coordinates: [
            Array::float("x", 1, Data::Values(x)),
            Array::float("y", 1, Data::Values(y)),
            Array::float("z", 1, Data::Elevations(z)),
        ],
    };
    write_piece(path, &piece)
}

/// Writes one horizontal node plane (e.g. the ground surface) as a rectilinear grid (.vtr) of
/// zero thickness (extent 0..0 in z), with point fields given for that plane only
/// ((nx+1)*(ny+1) points, x fastest). `depth` is the plane's z; it is written at elevation
/// -depth, vertical axis up, as in [`write_volume`], so the plane overlays the volume.
pub fn write_plane(
    path: &Path,
    x: &[f64],
    y: &[f64],
    depth: f64,
    point_fields: &[Field],
) -> Result<()> {
    check_axis(path, "x", x)?;
    check_axis(path, "y", y)?;
    if !depth.is_finite() {
        bail!("{}: plane depth {depth} is not finite", path.display());
    }
    let depth = [depth];
    let piece = Piece {
        extent: [x.len() - 1, y.len() - 1, 0],
        point_data: fields(path, "point", x.len() * y.len(), point_fields)?,
        cell_data: Vec::new(),
        coordinates: [
            Array::float("x", 1, Data::Values(x)),
            Array::float("y", 1, Data::Values(y)),
            Array::float("z", 1, Data::Elevations(&depth)),
        ],
    };
    write_piece(path, &piece)
}

/// Writes one vertical plane y = `y` (a section along the track) as a rectilinear grid (.vtr) of
/// zero thickness (extent 0..0 in y), with point fields given for that plane only ((nx+1)*(nz+1)
/// points, x fastest, depths increasing), vertical axis up as in [`write_volume`].
pub fn write_section(
    path: &Path,
    x: &[f64],
    y: f64,
    z: &[f64],
    point_fields: &[Field],
) -> Result<()> {
    check_axis(path, "x", x)?;
    check_axis(path, "z", z)?;
    if !y.is_finite() {
        bail!("{}: section position {y} is not finite", path.display());
    }
    let y = [y];
    let piece = Piece {
        extent: [x.len() - 1, 0, z.len() - 1],
        point_data: reversed(
            fields(path, "point", x.len() * z.len(), point_fields)?,
            x.len(),
        ),
        cell_data: Vec::new(),
        coordinates: [
            Array::float("x", 1, Data::Values(x)),
            Array::float("y", 1, Data::Values(&y)),
            Array::float("z", 1, Data::Elevations(z)),
        ],
    };
    write_piece(path, &piece)
}

/// Writes a ParaView collection (.pvd) listing (time, file name relative to the .pvd) pairs, so
/// ParaView plays a time series.
pub fn write_collection(path: &Path, entries: &[(f64, String)]) -> Result<()> {
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
         \x20 <Collection>\n",
    );
    for (time, file) in entries {
        if !time.is_finite() {
            bail!("{}: time {time} of {file} is not finite", path.display());
        }
        if file.is_empty() {
            bail!("{}: empty file name at time {time}", path.display());
        }
        xml.push_str(&format!(
            "    <DataSet timestep=\"{time:?}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
            escape(file)
        ));
    }
    xml.push_str("  </Collection>\n</VTKFile>\n");
    super::write_file(path, &xml)
}

/// One data set: its extent (the last node index along x, y, z), its point and cell fields,
/// then its coordinates. Arrays are laid out in the appended block in that order.
struct Piece<'a> {
    extent: [usize; 3],
    point_data: Vec<Array<'a>>,
    cell_data: Vec<Array<'a>>,
    coordinates: [Array<'a>; 3],
}

/// One Float64 DataArray: its XML attributes and how to produce its values.
struct Array<'a> {
    name: &'a str,
    components: usize,
    data: Data<'a>,
}

/// The values of an array, produced while writing.
#[derive(Clone, Copy)]
enum Data<'a> {
    /// Values given by the caller, written as they are.
    Values(&'a [f64]),
    /// Values in planes of `plane` values each, written last plane first.
    ReversedPlanes { values: &'a [f64], plane: usize },
    /// The elevations -z of increasing depths z, written deepest first (increasing).
    Elevations(&'a [f64]),
}

impl<'a> Array<'a> {
    fn float(name: &'a str, components: usize, data: Data<'a>) -> Self {
        Array {
            name,
            components,
            data,
        }
    }

    /// Size of the raw values in bytes.
    fn bytes(&self) -> u64 {
        let n = match self.data {
            Data::Values(v) | Data::ReversedPlanes { values: v, .. } | Data::Elevations(v) => {
                v.len()
            }
        };
        8 * n as u64
    }

    /// Writes the raw values, little-endian.
    fn write_values(&self, w: &mut impl Write) -> io::Result<()> {
        match self.data {
            Data::Values(v) => put(w, v.iter().copied()),
            Data::ReversedPlanes { values, plane } => {
                for p in values.chunks(plane.max(1)).rev() {
                    put(w, p.iter().copied())?;
                }
                Ok(())
            }
            // 0 - z, not -z: the ground surface gets +0.0, not -0.0.
            Data::Elevations(z) => put(w, z.iter().rev().map(|&z| 0.0 - z)),
        }
    }
}

/// `arrays` (of values in planes of `plane` points or cells) written last plane first.
fn reversed(arrays: Vec<Array<'_>>, plane: usize) -> Vec<Array<'_>> {
    arrays
        .into_iter()
        .map(|a| match a.data {
            Data::Values(values) => Array {
                data: Data::ReversedPlanes {
                    values,
                    plane: plane * a.components,
                },
                ..a
            },
            _ => a,
        })
        .collect()
}

/// Writes `values` as little-endian Float64, [`CHUNK`] at a time.
fn put(w: &mut impl Write, values: impl Iterator<Item = f64>) -> io::Result<()> {
    let mut buf = [0u8; 8 * CHUNK];
    let mut n = 0;
    for v in values {
        buf[8 * n..8 * n + 8].copy_from_slice(&v.to_le_bytes());
        n += 1;
        if n == CHUNK {
            w.write_all(&buf)?;
            n = 0;
        }
    }
    w.write_all(&buf[..8 * n])
}

/// Checks that an axis has at least 2 finite, strictly increasing coordinates.
fn check_axis(path: &Path, axis: &str, c: &[f64]) -> Result<()> {
    if c.len() < 2 {
        bail!(
            "{}: axis {axis} has {} coordinate(s), at least 2 are needed",
            path.display(),
            c.len()
        );
    }
    if let Some(v) = c.iter().find(|v| !v.is_finite()) {
        bail!(
            "{}: axis {axis} has a non-finite coordinate {v}",
            path.display()
        );
    }
    if let Some(i) = (1..c.len()).find(|&i| c[i] <= c[i - 1]) {
        bail!(
            "{}: axis {axis} coordinates must increase strictly, but {axis}[{}] = {} and {axis}[{i}] = {}",
            path.display(),
            i - 1,
            c[i - 1],
            c[i]
        );
    }
    Ok(())
}

/// Checks `given` fields on `count` points or cells (`on`) and turns them into arrays.
fn fields<'a>(path: &Path, on: &str, count: usize, given: &[Field<'a>]) -> Result<Vec<Array<'a>>> {
    let mut arrays = Vec::with_capacity(given.len());
    for (n, f) in given.iter().enumerate() {
        if f.name.is_empty() {
            bail!(
                "{}: {on} field number {} has no name",
                path.display(),
                n + 1
            );
        }
        if given[..n].iter().any(|g| g.name == f.name) {
            bail!("{}: {on} field \"{}\" given twice", path.display(), f.name);
        }
        if f.components == 0 {
            bail!(
                "{}: {on} field \"{}\" has 0 components",
                path.display(),
                f.name
            );
        }
        let expected = count * f.components;
        if f.values.len() != expected {
            bail!(
                "{}: {on} field \"{}\" has {} values, expected {expected} ({count} {on}s x {} components)",
                path.display(),
                f.name,
                f.values.len(),
                f.components
            );
        }
        arrays.push(Array::float(f.name, f.components, Data::Values(f.values)));
    }
    Ok(arrays)
}

/// Writes `piece` as a .vtr file: the XML header with each array's offset into the appended
/// block, then the block itself.
fn write_piece(path: &Path, piece: &Piece) -> Result<()> {
    let sections: [(&str, &[Array]); 3] = [
        ("PointData", &piece.point_data),
        ("CellData", &piece.cell_data),
        ("Coordinates", &piece.coordinates),
    ];
    let [ex, ey, ez] = piece.extent;
    let extent = format!("0 {ex} 0 {ey} 0 {ez}");
    let mut xml = format!(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
         \x20 <RectilinearGrid WholeExtent=\"{extent}\">\n\
         \x20   <Piece Extent=\"{extent}\">\n"
    );
    let mut offset = 0u64;
    for (section, arrays) in sections {
        xml.push_str(&format!("      <{section}>\n"));
        for a in arrays {
            xml.push_str(&format!(
                "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>\n",
                escape(a.name),
                a.components
            ));
            offset += 8 + a.bytes();
        }
        xml.push_str(&format!("      </{section}>\n"));
    }
    xml.push_str("    </Piece>\n  </RectilinearGrid>\n  <AppendedData encoding=\"raw\">\n   _");

    let file = File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::with_capacity(BUFFER, file);
    let mut write = || -> io::Result<()> {
        w.write_all(xml.as_bytes())?;
        for (_, arrays) in sections {
            for a in arrays {
                w.write_all(&a.bytes().to_le_bytes())?;
                a.write_values(&mut w)?;
            }
        }
        w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")?;
        w.flush()
    };
    write().with_context(|| format!("cannot write {}", path.display()))
}

/// Escapes text for an XML attribute value.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests;
