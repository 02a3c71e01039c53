//! `screen`: the dispersion method for many sites under one or more tracks against a line
//! speed (thesis §4.5), the computation of `critvel screen` (`critvel_core::methods::screening`).

use std::path::PathBuf;

use critvel_case::sites::{self, Site, SiteColumns, Stiffness};
use critvel_core::error::positive;
use critvel_core::methods::screening::{screen, Row, Status};
use critvel_core::physics::track::Track;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::inputs::{self, values, Floats};
use crate::watch::{watched, ProgressArg};
use crate::{errors, track};

/// The sites: a sites file (CSV), or the columns of a table (numpy arrays by column name,
/// `site_id` a list of str; NaN for an empty cell).
#[derive(FromPyObject)]
pub enum SitesArg<'py> {
    File(PathBuf),
    Columns(Bound<'py, PyDict>),
}

/// A float column of `table`, if it has it.
fn column<'py>(table: &Bound<'py, PyDict>, name: &str) -> PyResult<Option<Floats<'py>>> {
    match table.get_item(name)? {
        Some(c) => Ok(Some(c.extract::<Floats<'py>>()?)),
        None => Ok(None),
    }
}

/// The sites of a table of columns, by the sites file's rules.
fn sites_of_columns(table: &Bound<'_, PyDict>) -> PyResult<Vec<Site>> {
    let required = |name: &str| {
        column(table, name)?.ok_or_else(|| errors::input(format!("missing column \"{name}\"")))
    };
    let ids: Vec<String> = table
        .get_item("site_id")?
        .ok_or_else(|| errors::input("missing column \"site_id\""))?
        .extract()?;
    let (stiffness, stiffness_values) = match (
        column(table, "youngs_modulus")?,
        column(table, "shear_wave_speed")?,
    ) {
        (Some(e), None) => (Stiffness::YoungsModulus, e),
        (None, Some(v)) => (Stiffness::ShearWaveSpeed, v),
        (Some(_), Some(_)) => {
            return Err(errors::input(
                "give either the column \"youngs_modulus\" or \"shear_wave_speed\", not both",
            ))
        }
        (None, None) => {
            return Err(errors::input(
                "missing column \"youngs_modulus\" (Pa) or \"shear_wave_speed\" (m/s)",
            ))
        }
    };
    let (layer, thickness) = (required("layer")?, required("thickness")?);
    let (poisson_ratio, density) = (required("poisson_ratio")?, required("density")?);
    let (chainage, damping) = (column(table, "chainage")?, column(table, "damping")?);
    // Read in place (the GIL is held until the sites are built).
    let (layer, thickness) = (values(&layer)?, values(&thickness)?);
    let stiffness_values = values(&stiffness_values)?;
    let (poisson_ratio, density) = (values(&poisson_ratio)?, values(&density)?);
    let chainage = chainage.as_ref().map(|c| values(c)).transpose()?;
    let damping = damping.as_ref().map(|c| values(c)).transpose()?;
    sites::from_columns(&SiteColumns {
        site_id: &ids,
        layer: &layer,
        thickness: &thickness,
        stiffness,
        stiffness_values: &stiffness_values,
        poisson_ratio: &poisson_ratio,
        density: &density,
        chainage: chainage.as_deref(),
        damping: damping.as_deref(),
    })
    .map_err(|e| errors::command(&e))
}

/// The screening (the `critvel screen` computation) of `sites` under `tracks` (`(name, track)`
/// pairs) against `line_speed` (m/s) on the grid `frequencies` (Hz): a dict of columns, one
/// row per site and track (site by site, tracks in order), named as in `screening.csv`.
#[pyfunction]
#[pyo3(signature = (sites, tracks, *, line_speed, frequencies=None, formulation="fast-delta", progress=ProgressArg::default()))]
pub fn screen_sites<'py>(
    py: Python<'py>,
    sites: SitesArg<'py>,
    tracks: Vec<(String, Bound<'py, PyAny>)>,
    line_speed: f64,
    frequencies: Option<Floats<'py>>,
    formulation: &str,
    progress: ProgressArg,
) -> PyResult<Bound<'py, PyDict>> {
    let line_speed = positive("line_speed", line_speed).map_err(|e| errors::parameter(&e))?;
    if tracks.is_empty() {
        return Err(errors::input("give at least one track"));
    }
    let mut named: Vec<(String, Track)> = Vec::with_capacity(tracks.len());
    for (i, (name, t)) in tracks.iter().enumerate() {
        if named.iter().any(|(n, _)| n == name) {
            return Err(errors::input(format!(
                "tracks[{}]: the track name \"{name}\" is used twice: give each track its own name",
                i + 1
            )));
        }
        named.push((name.clone(), track::extract(t)?.1));
    }
    let formulation = inputs::formulation(formulation)?;
    let frequencies = inputs::frequencies(frequencies.as_ref())?;
    let sites = match sites {
        SitesArg::File(path) => {
            let sites_path = path.clone();
            py.detach(move || sites::read(&sites_path))
                .map_err(|e| errors::command(&e))?
        }
        SitesArg::Columns(table) => sites_of_columns(&table)?,
    };
    let (sites, rows) = watched(py, progress, move |w| {
        let soils: Vec<_> = sites.iter().map(Site::soil).collect();
        let tracks: Vec<&Track> = named.iter().map(|(_, t)| t).collect();
        let rows = screen(&soils, &tracks, &frequencies, formulation, line_speed, w);
        (sites, rows)
    })?;
    let rows = rows.map_err(|e| errors::stopped(&e))?;
    let table = PyDict::new(py);
    let floats = |f: &dyn Fn(&Row) -> Option<f64>| {
        PyArray1::from_vec(py, rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect())
    };
    let ids: Vec<&str> = rows.iter().map(|r| sites[r.site].id.as_str()).collect();
    table.set_item("site_id", ids)?;
    table.set_item("critical_speed", floats(&|r| r.critical.map(|c| c.speed)))?;
    table.set_item(
        "critical_frequency",
        floats(&|r| r.critical.map(|c| c.frequency)),
    )?;
    table.set_item("permissible_speed", floats(&|r| r.permissible_speed))?;
    let passed: Vec<bool> = rows.iter().map(|r| r.status() == Status::Passed).collect();
    table.set_item("pass", PyArray1::from_vec(py, passed))?;
    let names: Vec<&str> = rows.iter().map(|r| tracks[r.track].0.as_str()).collect();
    table.set_item("track", names)?;
    table.set_item("chainage_m", floats(&|r| sites[r.site].chainage))?;
    table.set_item("margin_m_s", floats(&|r| r.margin))?;
    let reasons: Vec<Option<String>> = rows
        .iter()
        .map(|r| r.failure.as_ref().map(ToString::to_string))
        .collect();
    table.set_item("reason", reasons)?;
    Ok(table)
}
