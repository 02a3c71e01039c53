//! `summary.json` of `critvel study`: the profiles, the rejected draws and, per variant (a
//! track, possibly with a swept parameter), the statistics of the critical speeds (m/s) and
//! frequencies (Hz).

use std::collections::BTreeMap;
use std::path::Path;

use critvel_core::methods::dispersion::PERMISSIBLE_FRACTION;
use critvel_core::methods::study::random_profiles::Sample;
use critvel_core::methods::study::statistics::Summary;
use serde::Serialize;

use super::{probability_below, Variant};
use crate::output::Provenance;
use critvel_case::study::Study;
use critvel_case::Case;

/// `summary.json` of `critvel study`.
#[derive(Serialize)]
pub(super) struct StudySummary<'a> {
    /// What ran, on what, for how long.
    pub provenance: Provenance,
    /// The case file, as given on the command line.
    pub case_file: String,
    /// Profiles run.
    pub count: usize,
    pub seed: u64,
    /// Rejected random draws, by reason.
    pub rejected_draws: BTreeMap<&'static str, usize>,
    /// Where the profiles come from: the profiles file, "stochastic site" or "thesis 4.4
    /// random profiles".
    pub profiles: String,
    /// m/s; null without a line speed.
    pub line_speed: Option<f64>,
    /// The critical speed (m/s) the line speed needs: line speed / 0.7.
    pub required_critical_speed: Option<f64>,
    pub variants: Vec<VariantJson<'a>>,
}

/// One variant: its track, swept parameter (`baseline` when none) and value, how many
/// profiles have a crossing and how many not, and the statistics of those with one.
#[derive(Serialize)]
pub(super) struct VariantJson<'a> {
    pub track: &'a str,
    pub parameter: &'a str,
    pub value: Option<f64>,
    pub found: usize,
    pub failures: usize,
    /// m/s; null when no profile has a crossing.
    pub critical_speed: Option<Summary>,
    /// Hz; null when no profile has a crossing.
    pub critical_frequency: Option<Summary>,
    /// The fraction of the profiles with a crossing whose critical speed is below the
    /// required one; null without a line speed or a crossing.
    pub probability_below_required: Option<f64>,
}

pub(super) fn summary<'a>(
    case_path: &Path,
    case: &Case,
    study: &Study,
    samples: &[Sample],
    variants: &'a [Variant],
    wall: f64,
) -> StudySummary<'a> {
    // A line speed v is permissible where v <= 0.7 v_cr, i.e. v_cr >= v / 0.7.
    let required = case.line_speed.map(|v| v / PERMISSIBLE_FRACTION);
    let mut rejected_draws = BTreeMap::new();
    for r in samples.iter().flat_map(|s| &s.rejected) {
        *rejected_draws.entry(r.label()).or_default() += 1;
    }
    StudySummary {
        provenance: Provenance::new("study", wall),
        case_file: case_path.display().to_string(),
        count: samples.len(),
        seed: study.seed,
        rejected_draws,
        profiles: match (&study.profiles, &study.site) {
            (Some(file), _) => file.clone(),
            (None, Some(_)) => "stochastic site".to_string(),
            (None, None) => "thesis 4.4 random profiles".to_string(),
        },
        line_speed: case.line_speed,
        required_critical_speed: required,
        variants: variants
            .iter()
            .map(|v| VariantJson {
                track: &v.track,
                parameter: v.parameter.as_deref().unwrap_or("baseline"),
                value: v.value,
                found: v.outcomes.iter().filter(|o| o.is_ok()).count(),
                failures: v.outcomes.iter().filter(|o| o.is_err()).count(),
                critical_speed: v.speed_summary(),
                critical_frequency: v.frequency_summary(),
                probability_below_required: required.and_then(|r| probability_below(v, r)),
            })
            .collect(),
    }
}
