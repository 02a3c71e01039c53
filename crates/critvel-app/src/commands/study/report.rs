//! The text report of `critvel study` (stdout), section by section: the profiles, the table of
//! the variants' critical speeds and, with a line speed, the probabilities below it.

use std::fmt::Write as _;
use std::path::Path;

use critvel_core::methods::dispersion::PERMISSIBLE_FRACTION;
use critvel_core::methods::study::random_profiles::{Rejection, Sample};
use critvel_core::methods::study::statistics::Summary;

use super::{probability_below, Variant};
use critvel_case::study::Study;
use critvel_case::Case;

/// The text report of the study: the profiles, the table of the variants' critical speeds and,
/// with a line speed, the probability of each variant being too slow for it.
pub(super) fn report(
    case: &Case,
    study: &Study,
    samples: &[Sample],
    variants: &[Variant],
    out: &Path,
) -> String {
    let mut s = String::new();
    profiles_drawn(&mut s, study, samples);
    speeds_table(&mut s, variants);
    if let Some(v) = case.line_speed {
        below_line_speed(&mut s, v, variants);
    }
    let _ = writeln!(s, "\n  wrote {}/{{summary.json, results.csv, profiles.csv, histogram.png/svg, sweep-*.png/svg}}", out.display());
    s
}

/// Where the profiles come from, how many draws were rejected, and a warning where more draws
/// fell outside the input ranges than were kept.
fn profiles_drawn(s: &mut String, study: &Study, samples: &[Sample]) {
    let rejected: usize = samples.iter().map(|x| x.rejected.len()).sum();
    let what = match (&study.profiles, &study.site) {
        (Some(file), _) => format!("profiles from {file}"),
        (None, Some(_)) => "profiles of the stochastic site".to_string(),
        (None, None) => "random profiles (thesis 4.4)".to_string(),
    };
    let _ = writeln!(
        s,
        "critvel study: {} {what} (seed {}), {rejected} draws rejected",
        samples.len(),
        study.seed
    );
    let outside = samples
        .iter()
        .flat_map(|x| &x.rejected)
        .filter(|r| **r == Rejection::OutsideLimits)
        .count();
    if outside > samples.len() {
        let _ = writeln!(
            s,
            "  warning: {outside} draws fell outside the input ranges of a soil layer, more than the \
             {} kept: the site's distributions reach far beyond them (check each mean and sd of \
             study.site.layers), and the profiles follow the distributions truncated to the ranges",
            samples.len()
        );
    }
}

/// Per variant (track, swept parameter and value): the profiles with a critical speed and its
/// statistics (m/s).
fn speeds_table(s: &mut String, variants: &[Variant]) {
    let _ = writeln!(
        s,
        "  {:<14} {:<22} {:>10} {:>7} {:>9} {:>8} {:>8} {:>8} {:>8}",
        "track", "parameter", "value", "found", "mean m/s", "sd", "p5", "p50", "p95"
    );
    for v in variants {
        let st = v.speed_summary();
        let cell = |f: fn(&Summary) -> f64| {
            st.as_ref()
                .map_or("-".to_string(), |x| format!("{:.2}", f(x)))
        };
        let _ = writeln!(
            s,
            "  {:<14} {:<22} {:>10} {:>7} {:>9} {:>8} {:>8} {:>8} {:>8}",
            v.track,
            v.parameter.as_deref().unwrap_or("baseline"),
            v.value.map_or("-".to_string(), |x| format!("{x}")),
            v.outcomes.iter().filter(|o| o.is_ok()).count(),
            cell(|x| x.mean),
            cell(|x| x.sd),
            cell(|x| x.p5),
            cell(|x| x.p50),
            cell(|x| x.p95),
        );
    }
}

/// The critical speed the line speed `v` (m/s) needs (70 % rule) and per variant the
/// probability of a profile's critical speed being below it.
fn below_line_speed(s: &mut String, v: f64, variants: &[Variant]) {
    let required = v / PERMISSIBLE_FRACTION;
    let _ = writeln!(s, "\n  line speed {v:.2} m/s needs a critical speed of at least {required:.2} m/s (70 % rule):");
    for var in variants {
        if let Some(p) = probability_below(var, required) {
            let label = var.parameter.as_deref().map_or(String::new(), |p| {
                format!(" {p} = {}", var.value.unwrap_or(f64::NAN))
            });
            let _ = writeln!(
                s,
                "    {}{label}: P(critical speed below it) = {:.1} %",
                var.track,
                100.0 * p
            );
        }
    }
}
