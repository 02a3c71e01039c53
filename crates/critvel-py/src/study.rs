//! `study`: random profiles (thesis §4.4) or a stochastic site through one or more tracks.
//! Profile i is drawn from its own stream (seed, i), so any subset of the sample indices gives
//! the same profiles as the whole study: the partitions of a Dask computation agree with the
//! serial run bit for bit.

use critvel_case::study::SiteSection;
use critvel_core::methods::dispersion::{Crossing, DispersionOptions};
use critvel_core::methods::study::random_profiles::{ProfileDistribution, Sample};
use critvel_core::methods::study::stochastic_site::StochasticSite;
use critvel_core::methods::study::{critical_speeds, StudyError};
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::track::Track;
use critvel_core::progress::Watch as _;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::inputs::{self, Floats};
use crate::watch::{watched, ProgressArg};
use crate::{errors, track};

/// Samples computed between two progress points.
const CHUNK: usize = 64;

/// Where the profiles come from.
enum Source {
    Thesis(ProfileDistribution),
    Site(StochasticSite),
}

impl Source {
    /// The thesis' distribution, or the stochastic site of `site` (the JSON of a
    /// `[study.site]`).
    fn from_site(site: Option<&str>) -> PyResult<Self> {
        match site {
            None => Ok(Source::Thesis(ProfileDistribution::default())),
            Some(json) => {
                let section: SiteSection = serde_json::from_str(json)
                    .map_err(|e| errors::input(format!("study.site: {e}")))?;
                Ok(Source::Site(
                    section.resolve().map_err(|e| errors::command(&e))?,
                ))
            }
        }
    }

    fn sample(&self, seed: u64, index: usize) -> Result<Sample, StudyError> {
        match self {
            Self::Thesis(d) => d.sample(seed, index),
            Self::Site(s) => s.sample(seed, index),
        }
    }
}

/// The study of `tracks` (`(name, track)` pairs) over the profiles `samples` (indices; or
/// 0..count) drawn from `seed`: the thesis' random profiles, or the stochastic site `site`
/// (the JSON of a case file's `[study.site]`). One row per sample and track (sample by sample,
/// tracks in order): `sample`, `track`, `critical_speed` (m/s), `critical_frequency` (Hz),
/// `reason` (None, or why there is no critical speed), `layers` (finite layers of the profile)
/// and `rejected` (draws rejected before it).
#[pyfunction]
#[pyo3(signature = (tracks, *, count=None, samples=None, seed=42, site=None, frequencies=None, formulation="fast-delta", progress=ProgressArg::default()))]
#[allow(clippy::too_many_arguments)]
pub fn study_profiles<'py>(
    py: Python<'py>,
    tracks: Vec<(String, Bound<'py, PyAny>)>,
    count: Option<usize>,
    samples: Option<PyReadonlyArray1<'py, i64>>,
    seed: u64,
    site: Option<&str>,
    frequencies: Option<Floats<'py>>,
    formulation: &str,
    progress: ProgressArg,
) -> PyResult<Bound<'py, PyDict>> {
    let indices = sample_indices(count, samples.as_ref())?;
    let source = Source::from_site(site)?;
    let names: Vec<String> = tracks.iter().map(|(n, _)| n.clone()).collect();
    let tracks: Vec<Track> = tracks
        .iter()
        .map(|(_, t)| Ok(track::extract(t)?.1))
        .collect::<PyResult<_>>()?;
    if tracks.is_empty() {
        return Err(errors::input("give at least one track"));
    }
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        formulation: inputs::formulation(formulation)?,
    };
    let frequencies = inputs::frequencies(frequencies.as_ref())?;
    let computed = watched(py, progress, |w| {
        w.start("study", indices.len() as u64);
        let mut rows = Vec::with_capacity(indices.len());
        for chunk in indices.chunks(CHUNK) {
            if w.stop_requested() {
                break;
            }
            rows.extend(sample_rows(
                &source,
                seed,
                chunk,
                &tracks,
                &frequencies,
                &options,
            )?);
            w.advance(chunk.len() as u64);
        }
        Ok::<_, StudyError>(rows)
    })?
    .map_err(|e| errors::study(&e))?;
    table(py, &indices, &names, &computed)
}

/// The sample indices: `count` of them from 0, the given `samples`, or 0..1000.
fn sample_indices(
    count: Option<usize>,
    samples: Option<&PyReadonlyArray1<'_, i64>>,
) -> PyResult<Vec<usize>> {
    match (count, samples) {
        (Some(_), Some(_)) => Err(errors::input("give either count or samples, not both")),
        (Some(n), None) if !(1..=1_000_000).contains(&n) => Err(errors::input(format!(
            "count = {n}: must be between 1 and 1000000"
        ))),
        (Some(n), None) => Ok((0..n).collect()),
        (None, Some(s)) => s
            .as_array()
            .iter()
            .map(|&i| {
                usize::try_from(i).map_err(|_| {
                    errors::input(format!("samples: {i} is not a sample index (>= 0)"))
                })
            })
            .collect(),
        (None, None) => Ok((0..1000).collect()),
    }
}

/// One sample's profile: its finite layers, the draws rejected before it, and per track its
/// critical crossing or why there is none.
struct SampleRow {
    layers: usize,
    rejected: usize,
    outcomes: Vec<Result<Crossing, StudyError>>,
}

/// The samples `chunk` drawn from `source` (in parallel) through every track.
fn sample_rows(
    source: &Source,
    seed: u64,
    chunk: &[usize],
    tracks: &[Track],
    frequencies: &[f64],
    options: &DispersionOptions,
) -> Result<Vec<SampleRow>, StudyError> {
    let drawn: Vec<Sample> = chunk
        .par_iter()
        .map(|&i| source.sample(seed, i))
        .collect::<Result<_, _>>()?;
    let profiles: Vec<_> = drawn.iter().map(|s| s.profile.clone()).collect();
    let by_track = critical_speeds(&profiles, tracks, frequencies, options);
    Ok(drawn
        .iter()
        .enumerate()
        .map(|(k, s)| SampleRow {
            layers: s.profile.layers().len(),
            rejected: s.rejected.len(),
            outcomes: by_track.iter().map(|t| t[k].clone()).collect(),
        })
        .collect())
}

/// The table: one row per sample (`indices`) and track (`names`), as NumPy columns (critical
/// speed and frequency NaN where there is none) and lists.
fn table<'py>(
    py: Python<'py>,
    indices: &[usize],
    names: &[String],
    computed: &[SampleRow],
) -> PyResult<Bound<'py, PyDict>> {
    let n = computed.len() * names.len();
    let (mut sample, mut track, mut speed, mut frequency, mut reason, mut layers, mut rejected) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for (&index, row) in indices.iter().zip(computed) {
        for (name, o) in names.iter().zip(&row.outcomes) {
            sample.push(index as i64);
            track.push(name.as_str());
            layers.push(row.layers as i64);
            rejected.push(row.rejected as i64);
            match o {
                Ok(c) => {
                    speed.push(c.speed);
                    frequency.push(c.frequency);
                    reason.push(None);
                }
                Err(e) => {
                    speed.push(f64::NAN);
                    frequency.push(f64::NAN);
                    reason.push(Some(e.to_string()));
                }
            }
        }
    }
    let table = PyDict::new(py);
    table.set_item("sample", PyArray1::from_vec(py, sample))?;
    table.set_item("track", track)?;
    table.set_item("critical_speed", PyArray1::from_vec(py, speed))?;
    table.set_item("critical_frequency", PyArray1::from_vec(py, frequency))?;
    table.set_item("reason", reason)?;
    table.set_item("layers", PyArray1::from_vec(py, layers))?;
    table.set_item("rejected", PyArray1::from_vec(py, rejected))?;
    Ok(table)
}
