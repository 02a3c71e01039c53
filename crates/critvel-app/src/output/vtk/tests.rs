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
            let count = u64::from_le_bytes(block[offset..offset + 8].try_into().unwrap()) as usize;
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
