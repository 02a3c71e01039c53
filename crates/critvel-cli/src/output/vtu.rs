//! VTK XML files for ParaView: the 3D model's structured grid as an unstructured grid of
//! hexahedra (`.vtu`), one horizontal node plane as quads (`.vtu`), and a time-series collection
//! (`.pvd`).
//!
//! The model's grid is rectilinear: node coordinates `x` (nx + 1 values), `y` (ny + 1) and `z`
//! (nz + 1), with z the depth (positive downward, 0 at the ground surface). Node (i, j, k) has
//! index `i + (nx + 1) * (j + (ny + 1) * k)` and element (i, j, k) index `i + nx * (j + ny * k)`;
//! points and cells are written in that order, so model arrays are written as they are.
//!
//! Points are written in VTK's right-handed frame with the vertical axis pointing **up**: the
//! node at model coordinates (x, y, z) is written as (x, y, -z), so ParaView shows the ground
//! surface on top and depth as negative elevation. Because that mirror image reverses
//! orientation, each hexahedron lists its deeper node layer first (VTK's "bottom" quad,
//! counter-clockwise seen from above), then the shallower layer: every cell has a positive volume
//! in ParaView.
//!
//! Encoding: `UnstructuredGrid` version 1.0, little-endian, UInt64 headers, all arrays raw in one
//! `AppendedData` block (each preceded by its byte count); Float64 points and fields, Int64
//! connectivity and offsets, UInt8 cell types.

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

/// VTK cell type of a four-node quadrilateral.
const VTK_QUAD: u8 = 9;
/// VTK cell type of an eight-node hexahedron.
const VTK_HEXAHEDRON: u8 = 12;
/// An element's local nodes (a = ix + 2 iy + 4 iz) in VTK_HEXAHEDRON order in the written frame
/// (z up): the deeper layer (iz = 1) counter-clockwise seen from above, then the shallower one.
const HEX_ORDER: [usize; 8] = [4, 5, 7, 6, 0, 1, 3, 2];
/// A quad's corners (ix, iy), counter-clockwise seen from above (normal pointing up).
const QUAD_ORDER: [(usize, usize); 4] = [(0, 0), (1, 0), (1, 1), (0, 1)];
/// Buffer size of the file writer.
const BUFFER: usize = 1 << 20;

/// Writes the whole structured volume as an unstructured grid of hexahedra (.vtu), point fields
/// ((nx+1)(ny+1)(nz+1) points) and cell fields (nx·ny·nz cells), in the model's node and element
/// index order. Points are written as (x, y, -z): z is depth, and ParaView's vertical axis points
/// up, so the ground surface (z = 0) is on top.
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
        points,
        cells,
        point_data: fields(path, "point", points, point_fields)?,
        cell_data: fields(path, "cell", cells, cell_fields)?,
        geometry: [
            Array::float("Points", 3, Data::VolumePoints { x, y, z }),
            Array::int("connectivity", Data::HexConnectivity { nx, ny, nz }),
            Array::int("offsets", Data::Offsets { cells, nodes: 8 }),
            Array::types(Data::Types {
                cells,
                code: VTK_HEXAHEDRON,
            }),
        ],
    };
    write_piece(path, &piece)
}

/// Writes one horizontal node plane k (e.g. k = 0: the ground surface) as quads (.vtu,
/// VTK_QUAD = 9), with point fields given for that plane only ((nx+1)*(ny+1) points, x fastest).
/// `depth` is the plane's z; points are written as (x, y, -depth), vertical axis up, as in
/// [`write_volume`], so the plane overlays the volume.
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
    let (nx, ny) = (x.len() - 1, y.len() - 1);
    let points = x.len() * y.len();
    let cells = nx * ny;
    let piece = Piece {
        points,
        cells,
        point_data: fields(path, "point", points, point_fields)?,
        cell_data: Vec::new(),
        geometry: [
            Array::float(
                "Points",
                3,
                Data::PlanePoints {
                    x,
                    y,
                    elevation: 0.0 - depth,
                },
            ),
            Array::int("connectivity", Data::QuadConnectivity { nx, ny }),
            Array::int("offsets", Data::Offsets { cells, nodes: 4 }),
            Array::types(Data::Types {
                cells,
                code: VTK_QUAD,
            }),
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

/// One data set: its point and cell fields, then its geometry (points, connectivity, offsets,
/// types). Arrays are laid out in the appended block in that order.
struct Piece<'a> {
    points: usize,
    cells: usize,
    point_data: Vec<Array<'a>>,
    cell_data: Vec<Array<'a>>,
    geometry: [Array<'a>; 4],
}

/// One DataArray: its XML attributes and how to produce its values.
struct Array<'a> {
    name: &'a str,
    /// VTK type name: Float64, Int64 or UInt8.
    vtk_type: &'static str,
    components: usize,
    data: Data<'a>,
}

/// The values of an array, produced while writing (geometry is never stored twice).
enum Data<'a> {
    /// Values given by the caller.
    Values(&'a [f64]),
    /// (x, y, -z) of every node of a volume, x fastest.
    VolumePoints {
        x: &'a [f64],
        y: &'a [f64],
        z: &'a [f64],
    },
    /// (x, y, elevation) of every node of a plane, x fastest.
    PlanePoints {
        x: &'a [f64],
        y: &'a [f64],
        elevation: f64,
    },
    /// Eight nodes per hexahedron, in VTK order.
    HexConnectivity { nx: usize, ny: usize, nz: usize },
    /// Four nodes per quad, in VTK order.
    QuadConnectivity { nx: usize, ny: usize },
    /// End of each cell's node list in the connectivity.
    Offsets { cells: usize, nodes: usize },
    /// The same cell type for every cell.
    Types { cells: usize, code: u8 },
}

impl<'a> Array<'a> {
    fn float(name: &'a str, components: usize, data: Data<'a>) -> Self {
        Array {
            name,
            vtk_type: "Float64",
            components,
            data,
        }
    }

    fn int(name: &'a str, data: Data<'a>) -> Self {
        Array {
            name,
            vtk_type: "Int64",
            components: 1,
            data,
        }
    }

    fn types(data: Data<'a>) -> Self {
        Array {
            name: "types",
            vtk_type: "UInt8",
            components: 1,
            data,
        }
    }

    /// Size of the raw values in bytes.
    fn bytes(&self) -> u64 {
        let n = match self.data {
            Data::Values(v) => v.len() * 8,
            Data::VolumePoints { x, y, z } => x.len() * y.len() * z.len() * 3 * 8,
            Data::PlanePoints { x, y, .. } => x.len() * y.len() * 3 * 8,
            Data::HexConnectivity { nx, ny, nz } => nx * ny * nz * 8 * 8,
            Data::QuadConnectivity { nx, ny } => nx * ny * 4 * 8,
            Data::Offsets { cells, .. } => cells * 8,
            Data::Types { cells, .. } => cells,
        };
        n as u64
    }

    /// Writes the raw values, little-endian.
    fn write_values(&self, w: &mut impl Write) -> io::Result<()> {
        match self.data {
            Data::Values(v) => {
                for value in v {
                    w.write_all(&value.to_le_bytes())?;
                }
            }
            Data::VolumePoints { x, y, z } => {
                for &zk in z {
                    // 0 - z, not -z: the ground surface gets +0.0, not -0.0.
                    let elevation = (0.0 - zk).to_le_bytes();
                    for &yj in y {
                        let yj = yj.to_le_bytes();
                        for &xi in x {
                            w.write_all(&xi.to_le_bytes())?;
                            w.write_all(&yj)?;
                            w.write_all(&elevation)?;
                        }
                    }
                }
            }
            Data::PlanePoints { x, y, elevation } => {
                let elevation = elevation.to_le_bytes();
                for &yj in y {
                    let yj = yj.to_le_bytes();
                    for &xi in x {
                        w.write_all(&xi.to_le_bytes())?;
                        w.write_all(&yj)?;
                        w.write_all(&elevation)?;
                    }
                }
            }
            Data::HexConnectivity { nx, ny, nz } => {
                let node = |i: usize, j: usize, k: usize| i + (nx + 1) * (j + (ny + 1) * k);
                for k in 0..nz {
                    for j in 0..ny {
                        for i in 0..nx {
                            for a in HEX_ORDER {
                                let n = node(i + (a & 1), j + ((a >> 1) & 1), k + (a >> 2));
                                w.write_all(&(n as i64).to_le_bytes())?;
                            }
                        }
                    }
                }
            }
            Data::QuadConnectivity { nx, ny } => {
                for j in 0..ny {
                    for i in 0..nx {
                        for (ix, iy) in QUAD_ORDER {
                            let n = i + ix + (nx + 1) * (j + iy);
                            w.write_all(&(n as i64).to_le_bytes())?;
                        }
                    }
                }
            }
            Data::Offsets { cells, nodes } => {
                for c in 1..=cells {
                    w.write_all(&((c * nodes) as i64).to_le_bytes())?;
                }
            }
            Data::Types { cells, code } => {
                let chunk = [code; 4096];
                let mut left = cells;
                while left > 0 {
                    let n = left.min(chunk.len());
                    w.write_all(&chunk[..n])?;
                    left -= n;
                }
            }
        }
        Ok(())
    }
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

/// Writes `piece` as a .vtu file: the XML header with each array's offset into the appended
/// block, then the block itself.
fn write_piece(path: &Path, piece: &Piece) -> Result<()> {
    let sections: [(&str, &[Array]); 4] = [
        ("PointData", &piece.point_data),
        ("CellData", &piece.cell_data),
        ("Points", &piece.geometry[..1]),
        ("Cells", &piece.geometry[1..]),
    ];
    let mut xml = format!(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
         \x20 <UnstructuredGrid>\n\
         \x20   <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
        piece.points, piece.cells
    );
    let mut offset = 0u64;
    for (section, arrays) in sections {
        xml.push_str(&format!("      <{section}>\n"));
        for a in arrays {
            xml.push_str(&format!(
                "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>\n",
                a.vtk_type,
                escape(a.name),
                a.components
            ));
            offset += 8 + a.bytes();
        }
        xml.push_str(&format!("      </{section}>\n"));
    }
    xml.push_str("    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _");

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
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A file in the temp directory, unique to this process and test, removed when dropped.
    struct Temp(PathBuf);

    impl Temp {
        fn new(name: &str) -> Self {
            Temp(std::env::temp_dir().join(format!("critvel-vtu-{}-{name}", std::process::id())))
        }
    }

    impl Drop for Temp {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    /// One DataArray of a written file: its attributes and raw values.
    struct Parsed {
        name: String,
        vtk_type: String,
        components: usize,
        offset: usize,
        raw: Vec<u8>,
    }

    /// The value of attribute `name` in an XML tag.
    fn attr(tag: &str, name: &str) -> String {
        let key = format!(" {name}=\"");
        let start = tag
            .find(&key)
            .unwrap_or_else(|| panic!("no {name} in {tag}"))
            + key.len();
        let end = start + tag[start..].find('"').unwrap();
        tag[start..end].to_string()
    }

    /// Splits a .vtu file into its XML header and arrays, checking that every offset points at
    /// a UInt64 byte count and that the arrays fill the appended block exactly.
    fn parse(bytes: &[u8]) -> (String, Vec<Parsed>) {
        let open = b"<AppendedData encoding=\"raw\">";
        let at = bytes
            .windows(open.len())
            .position(|w| w == open)
            .expect("no AppendedData");
        let marker = at + bytes[at..].iter().position(|&b| b == b'_').unwrap();
        let header = String::from_utf8(bytes[..marker].to_vec()).unwrap();
        assert!(header.contains(
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        ));
        let block = &bytes[marker + 1..];
        let tail = b"\n  </AppendedData>\n</VTKFile>\n";
        assert!(block.ends_with(tail));
        let block = &block[..block.len() - tail.len()];
        let mut arrays = Vec::new();
        let mut end = 0;
        for piece in header.split("<DataArray").skip(1) {
            let tag = &piece[..piece.find("/>").unwrap()];
            assert_eq!(attr(tag, "format"), "appended");
            let offset: usize = attr(tag, "offset").parse().unwrap();
            assert_eq!(offset, end, "arrays must follow each other");
            let count = u64::from_le_bytes(block[offset..offset + 8].try_into().unwrap()) as usize;
            let raw = block[offset + 8..offset + 8 + count].to_vec();
            end = offset + 8 + count;
            arrays.push(Parsed {
                name: attr(tag, "Name"),
                vtk_type: attr(tag, "type"),
                components: attr(tag, "NumberOfComponents").parse().unwrap(),
                offset,
                raw,
            });
        }
        assert_eq!(end, block.len(), "appended block has trailing bytes");
        (header, arrays)
    }

    fn find<'p>(arrays: &'p [Parsed], name: &str) -> &'p Parsed {
        arrays.iter().find(|a| a.name == name).unwrap()
    }

    fn f64s(raw: &[u8]) -> Vec<f64> {
        raw.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    fn i64s(raw: &[u8]) -> Vec<i64> {
        raw.chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }

    /// Checks each array's type, components and byte count against `expected` (name, type,
    /// components, values).
    fn check_sizes(arrays: &[Parsed], expected: &[(&str, &str, usize, usize)]) {
        assert_eq!(arrays.len(), expected.len());
        for &(name, vtk_type, components, values) in expected {
            let a = find(arrays, name);
            assert_eq!(a.vtk_type, vtk_type, "{name}");
            assert_eq!(a.components, components, "{name}");
            let size = if vtk_type == "UInt8" { 1 } else { 8 };
            assert_eq!(a.raw.len(), values * size, "{name} at offset {}", a.offset);
        }
    }

    #[test]
    fn volume_of_two_hexahedra() {
        let file = Temp::new("volume.vtu");
        let (x, y, z) = ([0.0, 1.0, 3.0], [0.0, 2.0], [0.0, 1.5]);
        let temperature: Vec<f64> = (0..12).map(f64::from).collect();
        let displacement: Vec<f64> = (0..36).map(|v| f64::from(v) * 0.5).collect();
        let stress = [10.0, 20.0];
        write_volume(
            &file.0,
            &x,
            &y,
            &z,
            &[
                Field {
                    name: "T",
                    components: 1,
                    values: &temperature,
                },
                Field {
                    name: "u <m>",
                    components: 3,
                    values: &displacement,
                },
            ],
            &[Field {
                name: "stress",
                components: 1,
                values: &stress,
            }],
        )
        .unwrap();
        let (header, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert!(header.contains("NumberOfPoints=\"12\" NumberOfCells=\"2\""));
        assert!(header.contains("Name=\"u &lt;m&gt;\""));
        let arrays_named: Vec<&str> = arrays.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(
            arrays_named,
            [
                "T",
                "u &lt;m&gt;",
                "stress",
                "Points",
                "connectivity",
                "offsets",
                "types"
            ]
        );
        check_sizes(
            &arrays,
            &[
                ("T", "Float64", 1, 12),
                ("u &lt;m&gt;", "Float64", 3, 36),
                ("stress", "Float64", 1, 2),
                ("Points", "Float64", 3, 36),
                ("connectivity", "Int64", 1, 16),
                ("offsets", "Int64", 1, 2),
                ("types", "UInt8", 1, 2),
            ],
        );
        assert_eq!(f64s(&find(&arrays, "T").raw), temperature);
        assert_eq!(f64s(&find(&arrays, "u &lt;m&gt;").raw), displacement);
        assert_eq!(f64s(&find(&arrays, "stress").raw), stress);

        let points = f64s(&find(&arrays, "Points").raw);
        let point = |n: usize| [points[3 * n], points[3 * n + 1], points[3 * n + 2]];
        assert_eq!(point(0), [0.0, 0.0, 0.0]);
        assert!(point(0)[2].is_sign_positive(), "ground surface at +0.0");
        assert_eq!(point(5), [3.0, 2.0, 0.0]);
        assert_eq!(point(6), [0.0, 0.0, -1.5], "depth written as -z");
        assert_eq!(point(11), [3.0, 2.0, -1.5]);

        let connectivity = i64s(&find(&arrays, "connectivity").raw);
        assert_eq!(connectivity[..8], [6, 7, 10, 9, 0, 1, 4, 3]);
        assert_eq!(connectivity[8..], [7, 8, 11, 10, 1, 2, 5, 4]);
        assert_eq!(i64s(&find(&arrays, "offsets").raw), [8, 16]);
        assert_eq!(find(&arrays, "types").raw, [12, 12]);

        // Both hexahedra have a positive volume in the written (z up) frame.
        for cell in connectivity.chunks(8) {
            let p = |a: usize| point(cell[a] as usize);
            let edge = |a: usize| [0, 1, 2].map(|c| p(a)[c] - p(0)[c]);
            let (e1, e3, e4) = (edge(1), edge(3), edge(4));
            let cross = [
                e1[1] * e3[2] - e1[2] * e3[1],
                e1[2] * e3[0] - e1[0] * e3[2],
                e1[0] * e3[1] - e1[1] * e3[0],
            ];
            let volume: f64 = (0..3).map(|c| cross[c] * e4[c]).sum();
            assert!(volume > 0.0, "{cell:?}: {volume}");
        }
    }

    #[test]
    fn plane_with_a_vector_field() {
        let file = Temp::new("plane.vtu");
        let (x, y) = ([0.0, 1.0, 2.0], [0.0, 1.0, 3.0]);
        let velocity: Vec<f64> = (0..27).map(|v| f64::from(v) - 13.0).collect();
        write_plane(
            &file.0,
            &x,
            &y,
            2.5,
            &[Field {
                name: "velocity",
                components: 3,
                values: &velocity,
            }],
        )
        .unwrap();
        let (header, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert!(header.contains("NumberOfPoints=\"9\" NumberOfCells=\"4\""));
        check_sizes(
            &arrays,
            &[
                ("velocity", "Float64", 3, 27),
                ("Points", "Float64", 3, 27),
                ("connectivity", "Int64", 1, 16),
                ("offsets", "Int64", 1, 4),
                ("types", "UInt8", 1, 4),
            ],
        );
        assert_eq!(f64s(&find(&arrays, "velocity").raw), velocity);
        let points = f64s(&find(&arrays, "Points").raw);
        assert_eq!(points[..6], [0.0, 0.0, -2.5, 1.0, 0.0, -2.5]);
        assert_eq!(points[3 * 5..3 * 6], [2.0, 1.0, -2.5]);
        assert!(points.chunks(3).all(|p| p[2] == -2.5));
        let connectivity = i64s(&find(&arrays, "connectivity").raw);
        assert_eq!(
            connectivity,
            [0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6, 4, 5, 8, 7]
        );
        assert_eq!(i64s(&find(&arrays, "offsets").raw), [4, 8, 12, 16]);
        assert_eq!(find(&arrays, "types").raw, [9; 4]);
    }

    #[test]
    fn collection_lists_times_and_files() {
        let file = Temp::new("series.pvd");
        let entries = [
            (0.0, "step_0000.vtu".to_string()),
            (0.25, "step_0001.vtu".to_string()),
            (1e-7, "a&b.vtu".to_string()),
        ];
        write_collection(&file.0, &entries).unwrap();
        let text = std::fs::read_to_string(&file.0).unwrap();
        assert!(text.contains("<VTKFile type=\"Collection\""), "{text}");
        let sets: Vec<&str> = text.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(sets.len(), 3, "{text}");
        for (line, (time, name)) in sets.iter().zip(&entries) {
            assert_eq!(attr(line, "timestep").parse::<f64>().unwrap(), *time);
            assert_eq!(attr(line, "file"), escape(name));
        }
        assert_eq!(attr(sets[2], "file"), "a&amp;b.vtu");
        let err = write_collection(&file.0, &[(f64::NAN, "x.vtu".to_string())]).unwrap_err();
        assert!(format!("{err:#}").contains("x.vtu"), "{err:#}");
    }

    #[test]
    fn bad_inputs_are_named() {
        let file = Temp::new("bad.vtu");
        let (x, y, z) = ([0.0, 1.0, 3.0], [0.0, 2.0], [0.0, 1.5]);
        let short = [0.0; 11];
        let field = |name, values| Field {
            name,
            components: 1,
            values,
        };
        let e = write_volume(&file.0, &x, &y, &z, &[field("temperature", &short)], &[]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(
            e.contains("point field \"temperature\" has 11 values, expected 12"),
            "{e}"
        );
        assert!(e.contains(&file.0.display().to_string()), "{e}");
        let e = write_volume(&file.0, &x, &y, &z, &[], &[field("stress", &short)]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(
            e.contains("cell field \"stress\" has 11 values, expected 2"),
            "{e}"
        );
        let e = write_plane(&file.0, &x, &y, 0.0, &[field("w", &short)]);
        assert!(format!("{:#}", e.unwrap_err()).contains("\"w\""));
        let e = write_volume(&file.0, &x, &[0.0], &z, &[], &[]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(e.contains("axis y has 1 coordinate(s)"), "{e}");
        let e = write_volume(&file.0, &x, &y, &[0.0, 2.0, 2.0], &[], &[]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(e.contains("axis z coordinates must increase"), "{e}");
        assert!(!file.0.exists(), "nothing written on bad input");
    }
}
