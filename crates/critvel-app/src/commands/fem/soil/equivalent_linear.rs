//! The equivalent-linear iteration of the soil (eq. 6.19): per run and layer its summary, for
//! `equivalent_linear.csv`, summary.json and the report.

use std::path::Path;

use anyhow::Result;
use critvel_core::methods::fem::equivalent_linear::{
    EquivalentLinearMode, FemEquivalentLinearResult,
};
use serde::Serialize;

use crate::output::csv_file::CsvFile;
use critvel_case::fem::FemCase;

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
pub(in crate::commands::fem) fn iteration_rows(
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
pub(in crate::commands::fem) fn equivalent_linear_csv(
    dir: &Path,
    rows: &[LayerIterationJson],
) -> Result<()> {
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

/// The mode's name in reports.
pub(in crate::commands::fem) fn mode_name(mode: EquivalentLinearMode) -> &'static str {
    match mode {
        EquivalentLinearMode::Layer => "layer",
        EquivalentLinearMode::Element => "element",
    }
}
