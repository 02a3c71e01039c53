//! `critvel study`: random-profile studies and sensitivity sweeps with the dispersion method
//! (thesis §4.4). Every profile runs through every track (the baseline) and through every
//! value of every sweep, on the same profiles.

mod figures;
mod report;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use critvel_core::methods::dispersion::{Crossing, DispersionOptions};
use critvel_core::methods::study::random_profiles::{ProfileDistribution, Sample};
use critvel_core::methods::study::statistics::{summarize, Summary};
use critvel_core::methods::study::{critical_speeds, StudyError};
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::soil::Profile;
use critvel_core::physics::track::Track;
use rayon::prelude::*;

use crate::output::csv_file::{cell, CsvFile};
use crate::output::emit_summary;
use crate::output::out_dir::OutDir;
use crate::Report;
use critvel_case::study::{Study, SOIL_POISSON};
use critvel_case::{track, track_kind_has_key, Case};
use critvel_core::progress::{Stopped, Watch};

/// One run of all profiles: a track, possibly with a swept parameter.
pub struct Variant {
    /// Track name.
    pub track: String,
    /// Swept parameter, `None` for the baseline.
    pub parameter: Option<String>,
    /// Its value.
    pub value: Option<f64>,
    /// Critical crossing (or the reason there is none) per profile.
    pub outcomes: Vec<Result<Crossing, StudyError>>,
}

impl Variant {
    fn speeds(&self) -> Vec<f64> {
        self.outcomes
            .iter()
            .filter_map(|o| o.as_ref().ok())
            .map(|c| c.speed)
            .collect()
    }

    fn frequencies(&self) -> Vec<f64> {
        self.outcomes
            .iter()
            .filter_map(|o| o.as_ref().ok())
            .map(|c| c.frequency)
            .collect()
    }

    /// Critical-frequency statistics of the profiles with a crossing.
    pub fn frequency_summary(&self) -> Option<Summary> {
        summarize(&self.frequencies())
    }

    /// Speed statistics of the profiles with a crossing.
    pub fn speed_summary(&self) -> Option<Summary> {
        summarize(&self.speeds())
    }
}

/// One planned run: a track (possibly with a swept key set) over a soil set.
struct Plan {
    track_name: String,
    sweep: Option<(String, f64)>,
    track: Track,
    /// Index into the soil sets: 0 = the study's profiles, k > 0 = a soil-sweep value.
    soil: usize,
}

/// The runs of a study (the baseline per track, then each sweep value for each track that has
/// the swept key) and the soil sets they run on: the study's profiles first, then one modified
/// copy per soil-sweep value (shared by all tracks).
fn plan(
    case: &Case,
    study: &Study,
    profiles: &[Profile],
) -> Result<(Vec<Plan>, Vec<Vec<Profile>>)> {
    let mut soils: Vec<Vec<Profile>> = vec![profiles.to_vec()];
    let raw_tracks: Vec<_> = match (&case.raw.track, &case.raw.tracks) {
        (Some(t), _) => vec![t.clone()],
        (None, Some(ts)) => ts.clone(),
        (None, None) => Vec::new(),
    };
    let mut out: Vec<Plan> = case
        .tracks
        .iter()
        .map(|named| Plan {
            track_name: named.name.clone(),
            sweep: None,
            track: named.track.clone(),
            soil: 0,
        })
        .collect();
    for sweep in &study.sweeps {
        let mut used = false;
        // A soil sweep: one modified copy of the profiles per value, for every track.
        let first_soil = soils.len();
        if sweep.parameter == SOIL_POISSON {
            for &v in &sweep.values {
                let p = profiles
                    .iter()
                    .map(|p| p.with_poisson_ratio(v))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| anyhow!("study sweep {SOIL_POISSON}: {e}"))?;
                soils.push(p);
            }
        }
        for (named, raw) in case.tracks.iter().zip(&raw_tracks) {
            let soil = sweep.parameter == SOIL_POISSON;
            // A key the track's kind does not have (ballast_height on a slab) skips the track.
            if !soil && !track_kind_has_key(&raw.kind, &sweep.parameter) {
                continue;
            }
            used = true;
            for (j, &v) in sweep.values.iter().enumerate() {
                let (track, soil_set) = if soil {
                    (named.track.clone(), first_soil + j)
                } else {
                    let mut section = raw.clone();
                    section.set(&sweep.parameter, v).map_err(|e| anyhow!(e))?;
                    if [
                        "slab_height",
                        "slab_youngs_modulus",
                        "slab_density",
                        "half_width",
                    ]
                    .contains(&sweep.parameter.as_str())
                    {
                        // A rectangular-slab key: EI_s and m_s follow from it.
                        section.slab_bending_stiffness = None;
                        section.slab_mass = None;
                    }
                    let table = format!(
                        "study sweep {} = {v} on track \"{}\"",
                        sweep.parameter, named.name
                    );
                    (track(&table, &section)?, 0)
                };
                out.push(Plan {
                    track_name: named.name.clone(),
                    sweep: Some((sweep.parameter.clone(), v)),
                    track,
                    soil: soil_set,
                });
            }
        }
        if !used {
            anyhow::bail!(
                "study sweep parameter {} is not a key of any of the case's tracks",
                sweep.parameter
            );
        }
    }
    Ok((out, soils))
}

/// Runs the study on `case`, writes the outputs into `out` and returns the report.
pub fn run(case_path: &Path, case: &Case, mut out: OutDir, watch: &dyn Watch) -> Result<Report> {
    let start = Instant::now();
    let (study, samples) = study_and_samples(case_path, case)?;
    let profiles: Vec<Profile> = samples.iter().map(|s| s.profile.clone()).collect();
    let variants = variants(case, &study, &profiles, watch)?;
    let wall = start.elapsed().as_secs_f64();

    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    write_outputs(&dir, &study, &variants, &profiles)?;
    let summary = summary::summary(case_path, case, &study, &samples, &variants, wall);
    emit_summary(out, &summary, || {
        report::report(case, &study, &samples, &variants, &shown)
    })
}

/// The case's `[study]` and its profiles (from its file, its stochastic site or the thesis'
/// distribution), after the checks that the case is a study.
fn study_and_samples(case_path: &Path, case: &Case) -> Result<(Study, Vec<Sample>)> {
    let study = case
        .raw
        .study
        .as_ref()
        .ok_or_else(|| anyhow!("critvel study needs a [study] section (count, seed, sweeps)"))?
        .resolve()?;
    if case.tracks.is_empty() {
        anyhow::bail!("critvel study needs a track: give [track] or [[tracks]]");
    }
    if case.profile.is_some() {
        anyhow::bail!(
            "critvel study draws its own random profiles: remove [[soil.layers]] from the case"
        );
    }
    let samples: Vec<Sample> = match (&study.profiles, &study.site) {
        (Some(file), _) => read_profiles(&case_path.parent().unwrap_or(Path::new(".")).join(file))?,
        (None, Some(site)) => site.generate(study.count, study.seed).context("study")?,
        (None, None) => ProfileDistribution::default()
            .generate(study.count, study.seed)
            .context("study")?,
    };
    Ok((study, samples))
}

/// Every planned run over its profiles: the critical crossing of each (fundamental mode only),
/// one soil computation per profile and soil set, shared by all the runs on that set.
fn variants(
    case: &Case,
    study: &Study,
    profiles: &[Profile],
    watch: &dyn Watch,
) -> Result<Vec<Variant>> {
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        formulation: case.formulation,
    };
    let (runs, soils) = plan(case, study, profiles)?;
    watch.start("study", runs.len() as u64 * profiles.len() as u64);
    let mut outcomes: Vec<Option<Vec<Result<Crossing, StudyError>>>> = vec![None; runs.len()];
    for (k, soil) in soils.iter().enumerate() {
        Stopped::check(watch)?;
        let members: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].soil == k).collect();
        let tracks: Vec<Track> = members.iter().map(|&i| runs[i].track.clone()).collect();
        for (i, o) in
            members
                .iter()
                .zip(critical_speeds(soil, &tracks, &case.frequencies, &options))
        {
            outcomes[*i] = Some(o);
        }
        watch.advance((members.len() * soil.len()) as u64);
    }
    let variants = runs
        .into_iter()
        .zip(outcomes)
        .map(|(p, o)| Variant {
            track: p.track_name,
            parameter: p.sweep.as_ref().map(|s| s.0.clone()),
            value: p.sweep.map(|s| s.1),
            outcomes: o.unwrap_or_default(),
        })
        .collect();
    watch.finish();
    Ok(variants)
}

/// results.csv, profiles.csv, histogram.png/svg and per sweep its speed and frequency figures,
/// into `dir`. The files do not depend on each other: they are written in parallel (and each
/// plot draws its PNG and SVG in parallel); the first failure in this order is reported.
fn write_outputs(
    dir: &Path,
    study: &Study,
    variants: &[Variant],
    profiles: &[Profile],
) -> Result<()> {
    let mut writes: Vec<Box<dyn FnOnce() -> Result<()> + Send + '_>> = vec![
        Box::new(|| results_csv(&dir.join("results.csv"), variants)),
        Box::new(|| profiles_csv(&dir.join("profiles.csv"), profiles)),
        Box::new(|| {
            figures::histogram(
                variants,
                &dir.join("histogram.png"),
                &dir.join("histogram.svg"),
            )
        }),
    ];
    let quantities = [
        (
            "",
            figures::Quantity {
                label: "Critical speed (m/s)",
                stats: Variant::speed_summary,
            },
        ),
        (
            "-frequency",
            figures::Quantity {
                label: "Critical frequency (Hz)",
                stats: Variant::frequency_summary,
            },
        ),
    ];
    for sweep in &study.sweeps {
        for (suffix, quantity) in &quantities {
            let stem = format!("sweep-{}{suffix}", sweep.parameter.replace('.', "-"));
            let (png, svg) = (
                dir.join(format!("{stem}.png")),
                dir.join(format!("{stem}.svg")),
            );
            writes.push(Box::new(move || {
                figures::sweep(variants, &sweep.parameter, quantity, &png, &svg)
            }));
        }
    }
    let written: Vec<Result<()>> = writes.into_par_iter().map(|write| write()).collect();
    written.into_iter().collect::<Result<()>>()
}

/// Profiles from a sites-format file (every site must be valid).
fn read_profiles(path: &Path) -> Result<Vec<Sample>> {
    critvel_case::sites::read(path)?
        .into_iter()
        .map(|site| match site.soil {
            Ok(profile) => Ok(Sample {
                profile,
                rejected: Vec::new(),
            }),
            Err(why) => Err(anyhow!(
                "study.profiles {}: site {}: {why}",
                path.display(),
                site.id
            )),
        })
        .collect()
}

/// `profiles.csv`: the profiles in the sites-file format (one row per layer, numbered from 1
/// at the top; m, Pa, -, kg/m3; an empty thickness for the half-space).
fn profiles_csv(path: &Path, profiles: &[Profile]) -> Result<()> {
    let mut csv = CsvFile::create(
        path,
        [
            "site_id",
            "layer",
            "thickness",
            "youngs_modulus",
            "poisson_ratio",
            "density",
        ],
    )?;
    for (i, p) in profiles.iter().enumerate() {
        let thicknesses = p
            .layers()
            .iter()
            .map(|l| Some(l.thickness))
            .chain(std::iter::once(None));
        for (j, (m, h)) in p.materials().zip(thicknesses).enumerate() {
            csv.row([
                (i + 1).to_string(),
                (j + 1).to_string(),
                cell(h),
                cell(Some(m.youngs_modulus)),
                cell(Some(m.poisson_ratio)),
                cell(Some(m.density)),
            ])?;
        }
    }
    csv.finish()
}

/// `results.csv`: one row per profile (numbered from 1) and variant: the track, the swept
/// parameter (`baseline` when none) and its value, the critical speed (m/s) and frequency (Hz),
/// or empty cells and the reason when there is no crossing.
fn results_csv(path: &Path, variants: &[Variant]) -> Result<()> {
    let mut csv = CsvFile::create(
        path,
        [
            "profile",
            "track",
            "parameter",
            "value",
            "critical_speed",
            "critical_frequency",
            "reason",
        ],
    )?
    .text_columns(&["track", "parameter", "reason"]);
    for v in variants {
        let value = cell(v.value);
        let parameter = v.parameter.as_deref().unwrap_or("baseline");
        for (i, o) in v.outcomes.iter().enumerate() {
            let (speed, frequency, reason) = match o {
                Ok(c) => (cell(Some(c.speed)), cell(Some(c.frequency)), String::new()),
                Err(why) => (String::new(), String::new(), why.to_string()),
            };
            csv.row([
                &(i + 1).to_string(),
                &v.track,
                parameter,
                &value,
                &speed,
                &frequency,
                &reason,
            ])?;
        }
    }
    csv.finish()
}

/// Fraction of the profiles whose critical speed is below `required` (m/s), among those with a
/// crossing; `None` without any.
pub(crate) fn probability_below(v: &Variant, required: f64) -> Option<f64> {
    let speeds = v.speeds();
    (!speeds.is_empty())
        .then(|| speeds.iter().filter(|&&s| s < required).count() as f64 / speeds.len() as f64)
}
