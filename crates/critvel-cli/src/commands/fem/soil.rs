//! What `critvel fem` writes about the soil (thesis §7.2.1, fig. 7.1-7.7): the stress points'
//! histories and stress paths, the octahedral strains along the track and with depth, the
//! equivalent-linear iteration, and the per-element fields for ParaView.
//!
//! Stresses are written **compression positive** (soil mechanics: every component is minus the
//! continuum-mechanics stress of the model); strains as the model gives them (extension
//! positive, engineering shears); p (eq. 2.9) compression positive, q (eq. 2.13) >= 0. They are
//! the train's part (the model is linear and starts from rest); with `fem.gravity` the
//! self-weight state's p and q are added in their own columns.

use std::path::Path;

use anyhow::Result;
use critvel_core::methods::fem::equivalent_linear::{
    EquivalentLinearMode, FemEquivalentLinearResult,
};
use critvel_core::methods::fem::soil_record::{measured_elements, PointRecord, SoilRecord};
use critvel_core::methods::fem::stress::{centre_strain, hooke};
use critvel_core::methods::fem::track_model::TrackModel;
use critvel_core::physics::soil::strain::{deviator_q, mean_stress_p, octahedral_shear_strain};
use serde::Serialize;

use crate::output::csv_file::CsvFile;
use crate::output::plot::{Curve, LineChart, COLORS};
use crate::output::vtk::{self, Field};
use critvel_case::fem::FemCase;

/// The stress (Pa, compression positive) of a point at sample `n`.
fn stress(p: &PointRecord, n: usize) -> [f64; 6] {
    hooke(p.strains[n], p.moduli.0, p.moduli.1).map(|s| -s)
}

/// Per stress point, the self-weight stress (Pa, compression positive) of its element.
pub(super) fn gravity_stresses(
    record: &SoilRecord,
    model: &TrackModel,
    u: &[f64],
) -> Vec<[f64; 6]> {
    let g = model.track.soil().grid();
    record
        .points
        .iter()
        .map(|p| {
            let [i, j, k] = p.element;
            hooke(centre_strain(g, u, i, j, k), p.moduli.0, p.moduli.1).map(|s| -s)
        })
        .collect()
}

/// `stress_points.csv` (long format: one row per point and sample) and the two figures.
pub(super) fn stress_points(
    dir: &Path,
    fem: &FemCase,
    record: &SoilRecord,
    gravity: Option<&[[f64; 6]]>,
) -> Result<()> {
    if record.points.is_empty() {
        return Ok(());
    }
    let mut header: Vec<String> = ["point", "time_s"].map(String::from).to_vec();
    header.extend(["s_xx", "s_yy", "s_zz", "s_xy", "s_yz", "s_zx"].map(|c| format!("{c}_pa")));
    header.extend(["e_xx", "e_yy", "e_zz", "g_xy", "g_yz", "g_zx"].map(String::from));
    header.extend(["p_pa", "q_pa", "octahedral_shear_strain"].map(String::from));
    if gravity.is_some() {
        header.extend(["p_total_pa", "q_total_pa"].map(String::from));
    }
    let mut csv = CsvFile::create(&dir.join("stress_points.csv"), header)?.text_columns(&["point"]);
    for (pi, p) in record.points.iter().enumerate() {
        for (n, t) in record.times.iter().enumerate() {
            let s = stress(p, n);
            let mut row = vec![p.name.clone(), format!("{t:.6}")];
            row.extend(s.iter().map(|v| format!("{v:.6e}")));
            row.extend(p.strains[n].iter().map(|v| format!("{v:.6e}")));
            // p of compression-positive stresses: mean_stress_p takes tension positive.
            let tension = s.map(|v| -v);
            row.push(format!("{:.6e}", mean_stress_p(tension)));
            row.push(format!("{:.6e}", deviator_q(s)));
            row.push(format!("{:.6e}", octahedral_shear_strain(p.strains[n])));
            if let Some(g) = gravity {
                let total: [f64; 6] = std::array::from_fn(|c| s[c] + g[pi][c]);
                row.push(format!("{:.6e}", -mean_stress_p(total)));
                row.push(format!("{:.6e}", deviator_q(total)));
            }
            csv.row(row)?;
        }
    }
    csv.finish()?;
    figures(dir, fem, record)
}

/// `stress_paths.png/svg` (q against p per point, fig. 7.5) and `stress_histories.png/svg`
/// (the normal and the shear stresses against time per point, fig. 7.1-7.4).
fn figures(dir: &Path, fem: &FemCase, record: &SoilRecord) -> Result<()> {
    let speed = fem.run.passage.speed;
    let kpa = 1e-3;
    let range = |values: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = values.fold((0.0_f64, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
        let pad = 0.08 * (hi - lo).max(1e-9);
        (lo - pad, hi + pad)
    };
    let mut paths = Vec::new();
    let mut histories = Vec::new();
    let t_end = record.times.last().copied().unwrap_or(1.0).max(1e-6);
    for p in &record.points {
        let n = p.strains.len();
        let pq: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let s = stress(p, i);
                (mean_stress_p(s.map(|v| -v)) * kpa, deviator_q(s) * kpa)
            })
            .collect();
        paths.push(LineChart {
            title: format!("{}: stress path, {speed:.1} m/s", p.name),
            x_label: "dp, mean stress (kPa, compression +)".into(),
            y_label: "dq, deviator stress (kPa)".into(),
            x_range: range(&mut pq.iter().map(|v| v.0)),
            y_range: range(&mut pq.iter().map(|v| v.1)),
            curves: vec![Curve {
                label: format!("z = {:.2} m", p.centre[2]),
                points: pq.iter().map(|&(a, b)| (a, Some(b))).collect(),
                color: COLORS[0],
                dashed: false,
                width: 2,
            }],
            levels: vec![],
            markers: vec![],
            legend_upper: true,
        });
        for (first, what, names) in [
            (0, "normal", ["s11 (xx)", "s22 (yy)", "s33 (zz)"]),
            (3, "shear", ["s12 (xy)", "s23 (yz)", "s13 (zx)"]),
        ] {
            let series: Vec<Vec<f64>> = (0..3)
                .map(|c| (0..n).map(|i| stress(p, i)[first + c] * kpa).collect())
                .collect();
            histories.push(LineChart {
                title: format!("{}: {what} stresses, {speed:.1} m/s", p.name),
                x_label: "time (s)".into(),
                y_label: "stress (kPa, compression +)".into(),
                x_range: (0.0, t_end),
                y_range: range(&mut series.iter().flatten().copied()),
                curves: series
                    .iter()
                    .zip(names)
                    .enumerate()
                    .map(|(c, (v, label))| Curve {
                        label: label.into(),
                        points: record
                            .times
                            .iter()
                            .zip(v)
                            .map(|(&t, &s)| (t, Some(s)))
                            .collect(),
                        color: COLORS[c],
                        dashed: false,
                        width: 2,
                    })
                    .collect(),
                levels: vec![],
                markers: vec![],
                legend_upper: true,
            });
        }
    }
    LineChart::write_grid(
        &paths,
        paths.len().min(2),
        &dir.join("stress_paths.png"),
        &dir.join("stress_paths.svg"),
    )?;
    LineChart::write_grid(
        &histories,
        2,
        &dir.join("stress_histories.png"),
        &dir.join("stress_histories.svg"),
    )
}

/// `strains_along.csv` and `.png/svg`: the octahedral strain along the track at each depth
/// at the record's instant (fig. 7.6).
pub(super) fn strains_along(dir: &Path, fem: &FemCase, record: &SoilRecord) -> Result<()> {
    let Some(time) = record.along_time else {
        return Ok(());
    };
    let mut csv = CsvFile::create(
        &dir.join("strains_along.csv"),
        [
            "depth_m",
            "element_depth_m",
            "x_m",
            "octahedral_shear_strain",
        ],
    )?;
    for line in &record.along {
        for (x, g) in line.x.iter().zip(&line.strain) {
            csv.row([
                format!("{:.4}", line.depth),
                format!("{:.4}", line.element_depth),
                format!("{x:.4}"),
                format!("{g:.6e}"),
            ])?;
        }
    }
    csv.finish()?;
    let top = record
        .along
        .iter()
        .flat_map(|l| l.strain.iter())
        .fold(0.0_f64, |a, &b| a.max(b));
    let length = fem.run.spec.mesh.length;
    LineChart {
        title: format!(
            "octahedral shear strain along the track at t = {time:.2} s, {:.1} m/s",
            fem.run.passage.speed
        ),
        x_label: "distance along the track (m)".into(),
        y_label: "octahedral shear strain (1e-3)".into(),
        x_range: (0.0, length),
        y_range: (0.0, 1.08 * top.max(1e-12) * 1e3),
        curves: record
            .along
            .iter()
            .enumerate()
            .map(|(c, l)| Curve {
                label: format!("depth {:.2} m", l.element_depth),
                points: l
                    .x
                    .iter()
                    .zip(&l.strain)
                    .map(|(&x, &g)| (x, Some(g * 1e3)))
                    .collect(),
                color: COLORS[c % COLORS.len()],
                dashed: c >= COLORS.len(),
                width: 2,
            })
            .collect(),
        levels: vec![],
        markers: vec![],
        legend_upper: true,
    }
    .write(
        &dir.join("strains_along.png"),
        &dir.join("strains_along.svg"),
    )
}

/// One row of `strains_depth.csv`: an element row's depth and its largest strains.
pub(in crate::commands) struct DepthRow {
    pub depth: f64,
    pub layer: String,
    pub under_rail: f64,
    pub under_centre: f64,
}

/// The largest octahedral strain over the passage and the measured zone, per element depth,
/// in the element column under the rail and under the track centre (fig. 7.7).
pub(super) fn depth_profile(
    fem: &FemCase,
    model: &TrackModel,
    record: &SoilRecord,
) -> Vec<DepthRow> {
    if record.element_max.is_empty() {
        return Vec::new();
    }
    let g = model.track.soil().grid();
    let zone = measured_elements(g, fem.run.spec.mesh.length, fem.run.passage.ramp);
    let rail =
        g.y.nodes()
            .partition_point(|&y| y <= fem.run.spec.rail.y)
            .clamp(1, g.y.elements())
            - 1;
    let z = g.z.nodes();
    let mut top = 0.0;
    let layers: Vec<(f64, &String)> = fem
        .run
        .spec
        .mesh
        .layers
        .iter()
        .zip(&fem.run.layer_names)
        .map(|(l, name)| {
            top += l.thickness;
            (top, name)
        })
        .collect();
    (0..g.z.elements())
        .map(|k| {
            let column = |j: usize| {
                zone.clone()
                    .map(|i| record.element_max[g.element(i, j, k)])
                    .fold(0.0, f64::max)
            };
            let depth = 0.5 * (z[k] + z[k + 1]);
            DepthRow {
                depth,
                layer: layers
                    .iter()
                    .find(|(bottom, _)| depth < *bottom)
                    .map_or_else(String::new, |(_, n)| (*n).clone()),
                under_rail: column(rail),
                under_centre: column(0),
            }
        })
        .collect()
}

/// `strains_depth.csv` and `.png/svg`.
pub(super) fn strains_depth(dir: &Path, fem: &FemCase, rows: &[DepthRow]) -> Result<()> {
    if rows.is_empty() {
        return Ok(());
    }
    let mut csv = CsvFile::create(
        &dir.join("strains_depth.csv"),
        [
            "depth_m",
            "layer",
            "max_octahedral_strain_under_rail",
            "max_octahedral_strain_under_centre",
        ],
    )?
    .text_columns(&["layer"]);
    for r in rows {
        csv.row([
            format!("{:.4}", r.depth),
            r.layer.clone(),
            format!("{:.6e}", r.under_rail),
            format!("{:.6e}", r.under_centre),
        ])?;
    }
    csv.finish()?;
    let top = rows
        .iter()
        .map(|r| r.under_rail.max(r.under_centre))
        .fold(0.0, f64::max);
    let deepest = rows.last().map_or(1.0, |r| r.depth);
    LineChart {
        title: format!(
            "largest octahedral shear strain with depth, {:.1} m/s",
            fem.run.passage.speed
        ),
        x_label: "octahedral shear strain (1e-3)".into(),
        y_label: "elevation below the top of the model (m)".into(),
        x_range: (0.0, 1.08 * top.max(1e-12) * 1e3),
        y_range: (-1.02 * deepest, 0.0),
        curves: [("under the rail", 0usize), ("under the track centre", 1)]
            .iter()
            .map(|&(label, c)| Curve {
                label: label.into(),
                points: rows
                    .iter()
                    .map(|r| {
                        let v = if c == 0 { r.under_rail } else { r.under_centre };
                        (v * 1e3, Some(-r.depth))
                    })
                    .collect(),
                color: COLORS[c],
                dashed: c == 1,
                width: 2,
            })
            .collect(),
        levels: vec![],
        markers: vec![],
        legend_upper: false,
    }
    .write(
        &dir.join("strains_depth.png"),
        &dir.join("strains_depth.svg"),
    )
}

/// One layer's summary of one run of the iteration.
#[derive(Debug, Clone, Serialize)]
pub(in crate::commands) struct LayerIterationJson {
    pub iteration: usize,
    pub layer: String,
    /// Parts of the layer (1 in layer mode, its rows in element mode).
    pub parts: usize,
    /// The largest octahedral strain of the run in the layer and R times it (-).
    pub max_octahedral_strain: f64,
    pub effective_strain: f64,
    /// G/G_max and damping ratio the run used: mean over the parts, and the extremes.
    pub g_ratio: f64,
    pub g_ratio_min: f64,
    pub g_ratio_max: f64,
    pub damping_ratio: f64,
    /// The largest relative change of G/G_max the run proposes.
    pub change: f64,
    /// The highest frequency (Hz) the mesh resolves in the layer at the run's smallest
    /// G/G_max (the resolution rule of `fem.max_frequency` with `elements_per_wavelength`:
    /// the shear wavelength shrinks as sqrt(G/G_max)).
    pub resolved_frequency: f64,
}

/// Per run and layer, the iteration's summary (`equivalent_linear.csv` and summary.json).
pub(super) fn iteration_rows(
    fem: &FemCase,
    eql: &FemEquivalentLinearResult,
) -> Vec<LayerIterationJson> {
    let mut rows = Vec::new();
    let mut layers: Vec<usize> = eql.parts.iter().map(|p| p.layer).collect();
    layers.dedup();
    layers.sort_unstable();
    layers.dedup();
    for (n, it) in eql.result.iterations.iter().enumerate() {
        for &layer in &layers {
            let chosen: Vec<usize> = (0..eql.parts.len())
                .filter(|&p| eql.parts[p].layer == layer)
                .collect();
            let count = chosen.len() as f64;
            let g = |p: usize| it.states[p].modulus_factor;
            let g_min = chosen.iter().map(|&p| g(p)).fold(f64::INFINITY, f64::min);
            let mesh = &fem.run.spec.mesh;
            let size = [
                mesh.layers[layer].element_size,
                mesh.x_element,
                mesh.y_element,
                mesh.y_element_max,
            ]
            .into_iter()
            .fold(0.0, f64::max);
            let shear_speed =
                fem.run.spec.materials[layer].elastic.shear_wave_speed() * g_min.sqrt();
            rows.push(LayerIterationJson {
                iteration: n + 1,
                layer: fem.run.layer_names[layer].clone(),
                parts: chosen.len(),
                max_octahedral_strain: chosen
                    .iter()
                    .map(|&p| it.layers[p].max_strain)
                    .fold(0.0, f64::max),
                effective_strain: chosen
                    .iter()
                    .map(|&p| it.layers[p].effective_strain)
                    .fold(0.0, f64::max),
                g_ratio: chosen.iter().map(|&p| g(p)).sum::<f64>() / count,
                g_ratio_min: g_min,
                g_ratio_max: chosen.iter().map(|&p| g(p)).fold(0.0, f64::max),
                damping_ratio: chosen.iter().map(|&p| it.states[p].damping).sum::<f64>() / count,
                change: chosen
                    .iter()
                    .map(|&p| it.layers[p].change)
                    .fold(0.0, f64::max),
                resolved_frequency: shear_speed / (fem.run.elements_per_wavelength * size),
            });
        }
    }
    rows
}

/// `equivalent_linear.csv`.
pub(super) fn equivalent_linear_csv(dir: &Path, rows: &[LayerIterationJson]) -> Result<()> {
    let mut csv = CsvFile::create(
        &dir.join("equivalent_linear.csv"),
        [
            "iteration",
            "layer",
            "parts",
            "max_octahedral_strain",
            "effective_strain",
            "g_ratio",
            "g_ratio_min",
            "g_ratio_max",
            "damping_ratio",
            "change",
        ],
    )?
    .text_columns(&["layer"]);
    for r in rows {
        csv.row([
            r.iteration.to_string(),
            r.layer.clone(),
            r.parts.to_string(),
            format!("{:.6e}", r.max_octahedral_strain),
            format!("{:.6e}", r.effective_strain),
            format!("{:.6}", r.g_ratio),
            format!("{:.6}", r.g_ratio_min),
            format!("{:.6}", r.g_ratio_max),
            format!("{:.6}", r.damping_ratio),
            format!("{:.6}", r.change),
        ])?;
    }
    csv.finish()
}

/// `soil.vtr`: the volume with the per-element largest octahedral strain and, with the
/// iteration, G/G_max and the damping ratio as cell fields.
pub(super) fn soil_volume(
    dir: &Path,
    model: &TrackModel,
    record: &SoilRecord,
    eql: Option<&FemEquivalentLinearResult>,
) -> Result<()> {
    if record.element_max.is_empty() {
        return Ok(());
    }
    let g = model.track.soil().grid();
    let material: Vec<f64> = model.element_material.iter().map(|&m| m as f64).collect();
    let mut cells = vec![
        Field {
            name: "max_octahedral_strain",
            components: 1,
            values: &record.element_max,
        },
        Field {
            name: "material",
            components: 1,
            values: &material,
        },
    ];
    let damping: Vec<f64>;
    if let Some(e) = eql {
        damping = e.element_damping.iter().map(|d| d.unwrap_or(0.0)).collect();
        cells.push(Field {
            name: "g_ratio",
            components: 1,
            values: &e.element_g_ratio,
        });
        cells.push(Field {
            name: "damping_ratio",
            components: 1,
            values: &damping,
        });
    }
    vtk::write_volume(
        &dir.join("soil.vtr"),
        g.x.nodes(),
        g.y.nodes(),
        g.z.nodes(),
        &[],
        &cells,
    )
}

/// The mode's name in reports.
pub(super) fn mode_name(mode: EquivalentLinearMode) -> &'static str {
    match mode {
        EquivalentLinearMode::Layer => "layer",
        EquivalentLinearMode::Element => "element",
    }
}
