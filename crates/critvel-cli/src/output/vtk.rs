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
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A file in the temp directory, unique to this process and test, removed when dropped.
    struct Temp(PathBuf);

    impl Temp {
        fn new(name: &str) -> Self {
            Temp(std::env::temp_dir().join(format!("critvel-vtk-{}-{name}", std::process::id())))
        }
    }

    impl Drop for Temp {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    /// One DataArray of a written file: its section, attributes and values.
    struct Parsed {
        section: String,
        name: String,
        components: usize,
        values: Vec<f64>,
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

    /// Splits a .vtr file into its XML header, its extent and its arrays, checking that the
    /// whole extent is the piece's, that every offset points at a UInt64 byte count, that the
    /// arrays fill the appended block exactly and that the coordinates increase and match the
    /// extent.
    fn parse(bytes: &[u8]) -> (String, [usize; 3], Vec<Parsed>) {
        let open = b"<AppendedData encoding=\"raw\">";
        let at = bytes
            .windows(open.len())
            .position(|w| w == open)
            .expect("no AppendedData");
        let marker = at + bytes[at..].iter().position(|&b| b == b'_').unwrap();
        let header = String::from_utf8(bytes[..marker].to_vec()).unwrap();
        assert!(header.contains(
            "<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        ));
        let whole = attr(&header, "WholeExtent");
        assert_eq!(attr(&header, "Extent"), whole, "one piece, the whole grid");
        let e: Vec<usize> = whole.split(' ').map(|v| v.parse().unwrap()).collect();
        assert_eq!((e.len(), e[0], e[2], e[4]), (6, 0, 0, 0), "{whole}");
        let extent = [e[1], e[3], e[5]];
        let block = &bytes[marker + 1..];
        let tail = b"\n  </AppendedData>\n</VTKFile>\n";
        assert!(block.ends_with(tail));
        let block = &block[..block.len() - tail.len()];
        let mut arrays = Vec::new();
        let mut end = 0;
        let mut section = String::new();
        for line in header.lines() {
            let line = line.trim();
            if let Some(s) = line.strip_prefix("<DataArray") {
                let tag = &s[..s.find("/>").unwrap()];
                assert_eq!(attr(tag, "format"), "appended");
                assert_eq!(attr(tag, "type"), "Float64");
                let offset: usize = attr(tag, "offset").parse().unwrap();
                assert_eq!(offset, end, "arrays must follow each other");
                let count =
                    u64::from_le_bytes(block[offset..offset + 8].try_into().unwrap()) as usize;
                let values = block[offset + 8..offset + 8 + count]
                    .chunks_exact(8)
                    .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                    .collect();
                end = offset + 8 + count;
                arrays.push(Parsed {
                    section: section.clone(),
                    name: attr(tag, "Name"),
                    components: attr(tag, "NumberOfComponents").parse().unwrap(),
                    values,
                });
            } else if let Some(s) = line.strip_prefix('<') {
                if !s.starts_with('/') && !s.starts_with('?') && s.ends_with('>') {
                    section = s.trim_end_matches('>').to_string();
                }
            }
        }
        assert_eq!(end, block.len(), "appended block has trailing bytes");
        let coordinates: Vec<&Parsed> = arrays
            .iter()
            .filter(|a| a.section == "Coordinates")
            .collect();
        let names: Vec<&str> = coordinates.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(names, ["x", "y", "z"]);
        for (a, n) in coordinates.iter().zip(extent) {
            assert_eq!(a.values.len(), n + 1, "{} against the extent", a.name);
            assert!(
                a.values.windows(2).all(|w| w[1] > w[0]),
                "{} increases",
                a.name
            );
        }
        (header, extent, arrays)
    }

    fn find<'p>(arrays: &'p [Parsed], section: &str, name: &str) -> &'p Parsed {
        arrays
            .iter()
            .find(|a| a.section == section && a.name == name)
            .unwrap_or_else(|| panic!("no {section} array {name}"))
    }

    #[test]
    fn volume_of_two_cells() {
        let file = Temp::new("volume.vtr");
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
        let (header, extent, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert_eq!(extent, [2, 1, 1]);
        assert!(header.contains("Name=\"u &lt;m&gt;\""));
        let named: Vec<(&str, &str, usize)> = arrays
            .iter()
            .map(|a| (a.section.as_str(), a.name.as_str(), a.components))
            .collect();
        assert_eq!(
            named,
            [
                ("PointData", "T", 1),
                ("PointData", "u &lt;m&gt;", 3),
                ("CellData", "stress", 1),
                ("Coordinates", "x", 1),
                ("Coordinates", "y", 1),
                ("Coordinates", "z", 1),
            ]
        );
        assert_eq!(find(&arrays, "Coordinates", "x").values, x);
        assert_eq!(find(&arrays, "Coordinates", "y").values, y);
        let elevation = &find(&arrays, "Coordinates", "z").values;
        assert_eq!(
            *elevation,
            [-1.5, 0.0],
            "depth written as -z, deepest first"
        );
        assert!(elevation[1].is_sign_positive(), "ground surface at +0.0");
        // Node plane k = 1 (depth 1.5, nodes 6-11) comes first, then the surface (0-5).
        let t = &find(&arrays, "PointData", "T").values;
        assert_eq!(t[..6], temperature[6..]);
        assert_eq!(t[6..], temperature[..6]);
        let u = &find(&arrays, "PointData", "u &lt;m&gt;").values;
        assert_eq!(u[..18], displacement[18..]);
        assert_eq!(u[18..], displacement[..18]);
        // One element layer: cells as given.
        assert_eq!(find(&arrays, "CellData", "stress").values, stress);
    }

    #[test]
    fn volume_element_layers_are_written_deepest_first() {
        let file = Temp::new("layers.vtr");
        let (x, y, z) = ([0.0, 1.0], [0.0, 1.0], [0.0, 1.0, 3.0, 6.0]);
        let layer: Vec<f64> = vec![0.0, 1.0, 2.0];
        let depth: Vec<f64> = (0..16).map(|n| z[n / 4]).collect();
        write_volume(
            &file.0,
            &x,
            &y,
            &z,
            &[Field {
                name: "depth",
                components: 1,
                values: &depth,
            }],
            &[Field {
                name: "layer",
                components: 1,
                values: &layer,
            }],
        )
        .unwrap();
        let (_, extent, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert_eq!(extent, [1, 1, 3]);
        let elevation = &find(&arrays, "Coordinates", "z").values;
        assert_eq!(*elevation, [-6.0, -3.0, -1.0, 0.0]);
        // Every point's field is its own depth: VTK point (i, j, k) at elevation[k].
        let d = &find(&arrays, "PointData", "depth").values;
        for (n, v) in d.iter().enumerate() {
            assert_eq!(-v, elevation[n / 4], "point {n}");
        }
        assert_eq!(find(&arrays, "CellData", "layer").values, [2.0, 1.0, 0.0]);
    }

    #[test]
    fn plane_with_a_vector_field() {
        let file = Temp::new("plane.vtr");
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
        let (_, extent, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert_eq!(extent, [2, 2, 0]);
        assert_eq!(arrays.len(), 4);
        let v = find(&arrays, "PointData", "velocity");
        assert_eq!((v.components, &v.values), (3, &velocity));
        assert_eq!(find(&arrays, "Coordinates", "x").values, x);
        assert_eq!(find(&arrays, "Coordinates", "y").values, y);
        assert_eq!(find(&arrays, "Coordinates", "z").values, [-2.5]);
    }

    #[test]
    fn long_arrays_cross_the_conversion_chunks() {
        let file = Temp::new("long.vtr");
        let x: Vec<f64> = (0..=2 * CHUNK).map(|i| i as f64).collect();
        let y = [0.0, 1.0];
        let w: Vec<f64> = (0..x.len() * 2).map(|v| v as f64 * 0.25).collect();
        write_plane(
            &file.0,
            &x,
            &y,
            0.0,
            &[Field {
                name: "w",
                components: 1,
                values: &w,
            }],
        )
        .unwrap();
        let (_, extent, arrays) = parse(&std::fs::read(&file.0).unwrap());
        assert_eq!(extent, [2 * CHUNK, 1, 0]);
        assert_eq!(find(&arrays, "PointData", "w").values, w);
        assert_eq!(find(&arrays, "Coordinates", "x").values, x);
    }

    #[test]
    fn collection_lists_times_and_files() {
        let file = Temp::new("series.pvd");
        let entries = [
            (0.0, "step_0000.vtr".to_string()),
            (0.25, "step_0001.vtr".to_string()),
            (1e-7, "a&b.vtr".to_string()),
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
        assert_eq!(attr(sets[2], "file"), "a&amp;b.vtr");
        let err = write_collection(&file.0, &[(f64::NAN, "x.vtr".to_string())]).unwrap_err();
        assert!(format!("{err:#}").contains("x.vtr"), "{err:#}");
    }

    #[test]
    fn bad_inputs_are_named() {
        let file = Temp::new("bad.vtr");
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
        let e = write_plane(&file.0, &x, &y, f64::NAN, &[]);
        assert!(format!("{:#}", e.unwrap_err()).contains("depth NaN is not finite"));
        let e = write_volume(&file.0, &x, &[0.0], &z, &[], &[]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(e.contains("axis y has 1 coordinate(s)"), "{e}");
        let e = write_volume(&file.0, &x, &y, &[0.0, 2.0, 2.0], &[], &[]);
        let e = format!("{:#}", e.unwrap_err());
        assert!(e.contains("axis z coordinates must increase"), "{e}");
        assert!(!file.0.exists(), "nothing written on bad input");
    }
}
