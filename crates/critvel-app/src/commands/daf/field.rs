//! `[daf.field]`: the ground's displacement on a plane at one speed (thesis fig. 4.8-4.9), as
//! field.csv, field.vtr (ParaView) and field.png/svg.

use std::path::Path;

use anyhow::Result;
use critvel_core::methods::semi_analytical::field::{Plane, PlaneField};

use crate::output::contour::Contour;
use crate::output::csv_file::CsvFile;
use crate::output::vtk::{self, Field};
use critvel_case::daf::DafCase;
use critvel_case::Case;

/// Writes the plane's files into `dir`.
pub(super) fn write(case: &Case, daf: &DafCase, field: &PlaneField, dir: &Path) -> Result<()> {
    let surface = matches!(field.plane.plane, Plane::Surface { .. });
    field_csv(field, surface, &dir.join("field.csv"))?;
    field_vtr(field, surface, &dir.join("field.vtr"))?;
    picture(case, daf, field, surface, dir)
}

/// `field.csv`: per point of the plane (x fastest) its position and displacement (m).
fn field_csv(field: &PlaneField, surface: bool, path: &Path) -> Result<()> {
    let nx = field.x.len();
    let mut csv = CsvFile::create(path, ["x_m", "y_m", "depth_m", "u_x_m", "u_y_m", "u_z_m"])?;
    for (j, &a) in field.across.iter().enumerate() {
        let (y, depth) = if surface { (a, 0.0) } else { (0.0, a) };
        for (i, &x) in field.x.iter().enumerate() {
            let n = j * nx + i;
            let [ux, uy, uz] = [0, 1, 2].map(|c| field.displacement[c][n]);
            csv.row([
                format!("{x:.4}"),
                format!("{y:.4}"),
                format!("{depth:.4}"),
                format!("{ux:.6e}"),
                format!("{uy:.6e}"),
                format!("{uz:.6e}"),
            ])?;
        }
    }
    csv.finish()
}

/// `field.vtr` (ParaView): the displacement vector and the settlement on the plane.
fn field_vtr(field: &PlaneField, surface: bool, path: &Path) -> Result<()> {
    // VTK's frame is z up: (u_x, u_y, -u_z).
    let vector: Vec<f64> = (0..field.displacement[0].len())
        .flat_map(|n| {
            [
                field.displacement[0][n],
                field.displacement[1][n],
                -field.displacement[2][n],
            ]
        })
        .collect();
    let fields = [
        Field {
            name: "displacement",
            components: 3,
            values: &vector,
        },
        Field {
            name: "settlement",
            components: 1,
            values: &field.displacement[2],
        },
    ];
    if surface {
        vtk::write_plane(path, &field.x, &field.across, 0.0, &fields)
    } else {
        vtk::write_section(path, &field.x, 0.0, &field.across, &fields)
    }
}

/// `field.png/svg`: the settlement (mm) as a contour, elevations for the section (depth down),
/// the surface mirrored about the track centre; the axles marked at the surface.
fn picture(
    case: &Case,
    daf: &DafCase,
    field: &PlaneField,
    surface: bool,
    dir: &Path,
) -> Result<()> {
    let nx = field.x.len();
    let mm: Vec<f64> = field.displacement[2].iter().map(|u| u * 1e3).collect();
    let (across, values, y_label): (Vec<f64>, Vec<f64>, &str) = if surface {
        (
            field.across.clone(),
            mm,
            "distance from the track centre (m)",
        )
    } else {
        // Contour wants increasing coordinates: elevation -depth, deepest row first.
        let rows: Vec<f64> = mm.chunks(nx).rev().flatten().copied().collect();
        (
            field.across.iter().rev().map(|d| -d).collect(),
            rows,
            "elevation below the ground surface (m)",
        )
    };
    let speed = field.plane.speed;
    let title = format!(
        "{}: ground {} at {speed} m/s ({:.0} km/h), in the frame of the train",
        case.raw.title.as_deref().unwrap_or("critvel daf"),
        if surface {
            "surface"
        } else {
            "section under the track"
        },
        3.6 * speed
    );
    let top = if surface {
        0.0
    } else {
        across[across.len() - 1]
    };
    Contour {
        title,
        x_label: "distance ahead of the train's front (m)".into(),
        y_label: y_label.into(),
        colorbar_label: "vertical displacement, downward + (mm)".into(),
        x: &field.x,
        y: &across,
        values: &values,
        mirror: surface,
        markers: daf
            .spec
            .train
            .axles()
            .iter()
            .filter(|a| (field.x[0]..=field.x[nx - 1]).contains(&-a.position))
            .map(|a| (-a.position, top, String::new()))
            .collect(),
    }
    .write(&dir.join("field.png"), &dir.join("field.svg"))
}
