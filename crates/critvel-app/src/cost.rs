//! Cost estimates before a run: the time and memory a case will take, estimated from its
//! sizes before anything large is allocated, and a clear refusal, naming the keys that drive
//! it, when the time is beyond `--max-minutes` (default [`DEFAULT_MAX_MINUTES`]) or the
//! memory beyond what the machine has free; `--force` runs it anyway. The rates are measured
//! on the reference machine (docs/performance.md, "Cost estimates"): the shipped examples'
//! estimates are within a factor of 2 of their measured runs there (`tests/estimates.rs`
//! checks it on the small ones on the machine that runs it), and an unusual case's run within 3
//! times its estimate.
//!
//! `speed` and `screen` need no estimate: their sizes are bounded by the input ranges (at most
//! 100 000 frequencies and 20 modes) and by the sites file's size limit.

use anyhow::{bail, Result};
use critvel_core::methods::fem::cost::Cost;
use critvel_core::methods::fem::Precision;

use crate::Subcommand;
use critvel_case::fem::fem_cases;
use critvel_case::{daf::daf_case, study::SOIL_POISSON, Case};

/// Estimated minutes beyond which a run is refused unless `--force`.
pub const DEFAULT_MAX_MINUTES: f64 = 60.0;

/// The 3D element kernel's updates per second on one core, by precision, and the rail's
/// element updates per second (one thread: the rail steps on one), fitted on 2026-12-25 (AMD
/// EPYC VM, both cores, quiet) to the time loops of `examples/fem-quick.toml` and
/// `examples/ledsgard-3d-reduced.toml` in both precisions (step time = elements / (rate x
/// cores) + rail elements x substeps / rail rate; single 48.8 M, double 33.3 M, the rail
/// 2.8e7 either way) and of the thesis-sized `ledsgard-3d-51ms-thesis.toml` (44 M single) and
/// `ledsgard-3d-51ms.toml` (35 M single, beam sleepers), rounded down so that the larger
/// models are met (docs/performance.md, "Cost estimates").
const ELEMENT_UPDATES_PER_CORE_SECOND_SINGLE: f64 = 40e6;
const ELEMENT_UPDATES_PER_CORE_SECOND_DOUBLE: f64 = 27e6;
const RAIL_UPDATES_PER_SECOND: f64 = 2.8e7;

/// The element kernel's updates per second on one core in `precision`.
fn element_rate(precision: Precision) -> f64 {
    match precision {
        Precision::Single => ELEMENT_UPDATES_PER_CORE_SECOND_SINGLE,
        Precision::Double => ELEMENT_UPDATES_PER_CORE_SECOND_DOUBLE,
    }
}

/// Seconds of a 3D passage besides its time loop: building the model, the outputs (CSV,
/// figures, VTK): 0.1-0.2 s for the small test case of 6 400 elements, 0.3 s for the 337 507 of
/// `ledsgard-3d-51ms.toml`.
const FEM_PASSAGE_SECONDS: f64 = 0.2;

/// Seconds of one core per unit of [`critvel_core::methods::semi_analytical::spec::DafWork`]
/// (panels x sublayers of one k_eq evaluation per speed, which stands for the evaluations of
/// the speed's ray table): `examples/ledsgard.toml` (30 speeds) measured 4.3 s on two cores.
const DAF_CORE_SECONDS_PER_WORK: f64 = 3.3e-5;

/// Seconds of one core per profile and frequency of the soil's dispersion curve, and per
/// profile, frequency and track of the crossing (`examples/study-thesis.toml`: 1000 profiles
/// on 11 soil sets, 58 variants, 200 frequencies in 1.9 s on two cores).
const STUDY_CORE_SECONDS_PER_SOIL_POINT: f64 = 2e-6;
const STUDY_CORE_SECONDS_PER_TRACK_POINT: f64 = 1e-7;

/// Memory of one results row of a study (bytes, with its share of the outputs).
const STUDY_BYTES_PER_ROW: f64 = 200.0;

/// What may be spent on a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Longest estimate (minutes) run without `force`.
    pub max_minutes: f64,
    /// Run whatever the estimates say.
    pub force: bool,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_minutes: DEFAULT_MAX_MINUTES,
            force: false,
        }
    }
}

/// A run's estimated cost.
struct Estimate {
    /// Wall time (s) on this machine's cores.
    seconds: f64,
    /// Peak memory (bytes).
    bytes: f64,
    /// How the estimate is made up, with the numbers.
    detail: String,
    /// What to change to make it smaller: the keys that drive it.
    keys: String,
}

/// Checks the estimated cost of running `command` on `case` against `budget`.
pub fn check(command: Subcommand, case: &Case, budget: Budget) -> Result<()> {
    if budget.force {
        return Ok(());
    }
    let estimate = match command {
        Subcommand::Fem => fem(case)?,
        Subcommand::Daf => daf(case)?,
        Subcommand::Study => study(case)?,
        Subcommand::Speed | Subcommand::Screen => None,
    };
    let Some(e) = estimate else {
        return Ok(());
    };
    if e.seconds > 60.0 * budget.max_minutes {
        bail!(
            "this run is estimated at {}, more than --max-minutes {}\n  \
             the estimate: {}\n  \
             to make it smaller: {}\n  \
             or give --force to run it anyway (docs/case-files.md#cost-limits)",
            duration(e.seconds),
            budget.max_minutes,
            e.detail,
            e.keys
        );
    }
    if let Some(free) = available_memory() {
        if e.bytes > 0.9 * free {
            bail!(
                "this run needs about {} of memory, more than the {} this machine has free\n  \
                 the estimate: {}\n  \
                 to make it smaller: {}\n  \
                 or give --force to try it anyway (docs/case-files.md#cost-limits)",
                bytes(e.bytes),
                bytes(free),
                e.detail,
                e.keys
            );
        }
    }
    Ok(())
}

fn cores() -> f64 {
    rayon::current_num_threads().max(1) as f64
}

/// The 3D run: every speed, every run of its equivalent-linear iteration, elements x steps.
fn fem(case: &Case) -> Result<Option<Estimate>> {
    fem_on(case, cores())
}

/// [`fem`] on `cores` cores.
fn fem_on(case: &Case, cores: f64) -> Result<Option<Estimate>> {
    let cases = fem_cases(case)?;
    let (mut seconds, mut updates, mut most_bytes, mut passes_total) = (0.0, 0.0, 0.0_f64, 0.0);
    // The largest passage, for the message.
    let mut largest: Option<Cost> = None;
    for (i, fem) in cases.iter().enumerate() {
        let (cost, most) = fem.run.cost()?;
        // The speeds are in increasing order: the first is a chain's lowest.
        let passes = match fem.run.equivalent_linear {
            Some(e) => e.start.estimated_runs(most, i == 0),
            None => most as f64,
        };
        seconds += passes
            * (cost.element_updates() / (element_rate(cost.precision) * cores)
                + cost.rail_updates() / RAIL_UPDATES_PER_SECOND
                + FEM_PASSAGE_SECONDS);
        updates += passes * cost.element_updates();
        most_bytes = most_bytes.max(cost.bytes);
        passes_total += passes;
        if largest.is_none_or(|l| cost.element_updates() > l.element_updates()) {
            largest = Some(cost);
        }
    }
    let Some(cost) = largest else {
        return Ok(None);
    };
    Ok(Some(Estimate {
        seconds,
        bytes: most_bytes,
        detail: format!(
            "{} passage{} of up to {} elements ({} along, {} across, {} deep) x \
             {} soil steps of {} s, {} element updates at {} M per second on each of {} cores \
             ({} precision); the rail: {} elements x {} substeps per soil step at {} M per second",
            short(passes_total),
            if passes_total == 1.0 { "" } else { "s" },
            cost.elements,
            cost.shape[0],
            cost.shape[1],
            cost.shape[2],
            short(cost.steps),
            short(cost.time_step),
            short(updates),
            element_rate(cost.precision) / 1e6,
            cores,
            cost.precision.name(),
            cost.rail_elements,
            cost.substeps,
            RAIL_UPDATES_PER_SECOND / 1e6
        ),
        keys: "larger elements (fem.mesh.x_element, fem.mesh.y_element, \
               fem.layers[].element_size, fem.rail.element_length), a smaller model (fem.mesh.length, fem.mesh.width, \
               fem.layers[].thickness), a shorter fem.duration, a longer step (the stiffest, \
               lightest material sets it: youngs_modulus, density, poisson_ratio near 0.5) or \
               fewer fem.speeds / fem.equivalent_linear.max_iterations"
            .to_string(),
    }))
}

/// The DAF curve: the work of its k_eq evaluations.
fn daf(case: &Case) -> Result<Option<Estimate>> {
    let daf = daf_case(case)?;
    let work = daf.run.work();
    if work.total == 0.0 {
        return Ok(None);
    }
    let seconds = DAF_CORE_SECONDS_PER_WORK * work.total / cores();
    Ok(Some(Estimate {
        seconds,
        bytes: 0.0,
        detail: format!(
            "{} speeds; the costliest, {} m/s, integrates k_eq over {} panels across the \
             track, each solve with {} thin sublayers; the ground's points (daf.receivers, \
             daf.field) {:.0} % of the work",
            daf.run.cases.len(),
            short(work.speed),
            work.panels,
            work.sublayers,
            100.0 * work.ground / work.total
        ),
        keys: "the sublayers grow with the thickness over the shear wavelength of each soil \
               layer (soil.layers[].thickness, a low youngs_modulus or shear_wave_speed, \
               daf.layers_per_wavelength), the panels with the contact strip's width \
               (daf.contact_half_width, track.half_width x track.ballast_alpha) and the \
               largest wavenumber (daf.max_wavenumber); the work with the number of daf.speeds \
               and daf.equivalent_linear.max_iterations, and with the ground's points (their \
               distance across the track: daf.field.extent, daf.receivers[].y)"
            .to_string(),
    }))
}

/// The study: every profile's dispersion curve on each soil set, and each variant's crossing.
fn study(case: &Case) -> Result<Option<Estimate>> {
    let Some(section) = &case.raw.study else {
        return Ok(None);
    };
    if section.profiles.is_some() {
        // The profiles come from a file whose size is limited (critvel_case::limited).
        return Ok(None);
    }
    let study = section.resolve()?;
    let (mut soil_sets, mut track_values) = (1.0, 0.0);
    for sweep in &study.sweeps {
        if sweep.parameter == SOIL_POISSON {
            soil_sets += sweep.values.len() as f64;
        } else {
            track_values += sweep.values.len() as f64;
        }
    }
    let tracks = case.tracks.len().max(1) as f64;
    let variants = tracks * (soil_sets + track_values);
    let profiles = study.count as f64;
    let frequencies = case.frequencies.len() as f64;
    let seconds = profiles
        * frequencies
        * (soil_sets * STUDY_CORE_SECONDS_PER_SOIL_POINT
            + variants * STUDY_CORE_SECONDS_PER_TRACK_POINT)
        / cores();
    Ok(Some(Estimate {
        seconds,
        bytes: profiles * variants * STUDY_BYTES_PER_ROW,
        detail: format!(
            "{} profiles x {} variants = {} critical speeds on {} frequencies",
            short(profiles),
            short(variants),
            short(profiles * variants),
            short(frequencies)
        ),
        keys: "fewer profiles (study.count), sweep values ([[study.sweep]] values or count), \
               tracks or frequencies (frequencies.count)"
            .to_string(),
    }))
}

/// Memory this machine has free (bytes), when it says (Linux: MemAvailable).
fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// A number in short form: 3 significant digits.
fn short(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:.2e}")
    } else {
        format!("{}", (v * 1000.0).round() / 1000.0)
    }
}

/// A duration as a person reads it.
pub(crate) fn duration(seconds: f64) -> String {
    let (value, unit) = match seconds {
        s if s < 120.0 => (s, "s"),
        s if s < 7200.0 => (s / 60.0, "minutes"),
        s if s < 2.0 * 86400.0 => (s / 3600.0, "hours"),
        s if s < 2.0 * 365.0 * 86400.0 => (s / 86400.0, "days"),
        s => (s / (365.0 * 86400.0), "years"),
    };
    format!("about {} {unit}", short((value * 10.0).round() / 10.0))
}

/// A memory size as a person reads it.
fn bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_and_sizes_read_as_a_person_writes_them() {
        assert_eq!(duration(30.0), "about 30 s");
        assert_eq!(duration(3.0 * 3600.0), "about 3 hours");
        assert_eq!(duration(3.0 * 86400.0), "about 3 days");
        assert_eq!(duration(1e10), "about 317.1 years");
        assert_eq!(bytes(2.7e9), "2.7 GB");
        assert_eq!(short(6.98e9), "6.98e9");
    }

    /// Every `critvel fem` example runs without `--force` on the reference machine's two
    /// cores (docs/performance.md): its estimate is within the default `--max-minutes`.
    #[test]
    fn every_fem_example_is_inside_the_default_budget() {
        let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
        let mut checked = 0;
        for file in std::fs::read_dir(folder).unwrap() {
            let path = file.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            if path.extension().is_none_or(|e| e != "toml") || !text.contains("\n[fem]") {
                continue;
            }
            let case = Case::load(&path).unwrap();
            let e = fem_on(&case, 2.0).unwrap().unwrap();
            assert!(
                e.seconds <= 60.0 * DEFAULT_MAX_MINUTES,
                "{}: estimated at {} on two cores",
                path.display(),
                duration(e.seconds)
            );
            checked += 1;
        }
        assert!(checked >= 5, "{checked} fem examples found");
    }
}
