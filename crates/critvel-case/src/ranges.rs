//! The range of every numeric case-file key, enforced when the case file is read: a value
//! outside it is refused with the key (as the file writes it), the value and the range, before
//! any computation. The quantities and their ranges are the core's trusted domain
//! ([`critvel_core::domain`], with the reasons); this table maps the keys onto them. It is
//! docs/input-ranges.md ([`markdown`] writes it; a test keeps the two equal).

use anyhow::Result;
use critvel_core::domain::{
    fem_range, range as r, Bound, Range, DAMPING_PER_LENGTH, DENSITY, FEM, FREQUENCY,
    HYSTERETIC_DAMPING, ITERATIONS, LAYER_THICKNESS, MODULUS, POINT_COUNT, POISSON, POSITION,
    RATIO, SHEAR_WAVE_SPEED, SPEED, SPEED_KMH, STRAIN, STRAIN_RATIO, TOLERANCE, TRACK,
    TRACK_LENGTH,
};

/// The values a key takes: one range for every number under it, or (arrays of pairs such as
/// `g_ratio = [[strain, ratio], ...]`) one range per position in the innermost array.
#[derive(Debug, Clone, Copy)]
pub enum Values {
    All(Range),
    Columns(&'static [Range]),
    /// A sweep's values: the range of the key its `parameter` names (checked where the sweep
    /// is read, which knows the parameter).
    Swept,
}

/// Every other numeric key, by its path: `[]` stands for any entry of an array (of tables or
/// of numbers). The `[track]` keys are the core's [`TRACK`], the `[fem]` keys its [`FEM`] but
/// for the two the case file alone has.
const KEYS: &[(&str, Values)] = &[
    ("line_speed", Values::All(SPEED)),
    ("line_speed_kmh", Values::All(SPEED_KMH)),
    // [soil]
    ("soil.modes", Values::All(r(1.0, 20.0, "-"))),
    ("soil.layers[].thickness", Values::All(LAYER_THICKNESS)),
    ("soil.layers[].youngs_modulus", Values::All(MODULUS)),
    (
        "soil.layers[].shear_wave_speed",
        Values::All(SHEAR_WAVE_SPEED),
    ),
    ("soil.layers[].poisson_ratio", Values::All(POISSON)),
    ("soil.layers[].density", Values::All(DENSITY)),
    ("soil.layers[].damping", Values::All(HYSTERETIC_DAMPING)),
    // [frequencies]
    ("frequencies.min", Values::All(FREQUENCY)),
    ("frequencies.max", Values::All(FREQUENCY)),
    ("frequencies.count", Values::All(POINT_COUNT)),
    ("frequencies.values[]", Values::All(FREQUENCY)),
    // [train]
    ("train.bogie_spacing", Values::All(r(0.5, 100.0, "m"))),
    ("train.coach_length", Values::All(r(1.0, 100.0, "m"))),
    ("train.axles[].position", Values::All(r(0.0, 1e4, "m"))),
    ("train.axles[].load", Values::All(r(1.0, 1e7, "N"))),
    // [study]
    ("study.count", Values::All(r(1.0, 1e6, "-"))),
    ("study.seed", Values::All(r(0.0, i64::MAX as f64, "-"))),
    ("study.sweep[].values[]", Values::Swept),
    ("study.sweep[].min", Values::Swept),
    ("study.sweep[].max", Values::Swept),
    ("study.sweep[].count", Values::All(POINT_COUNT)),
    ("study.site.correlation", Values::All(RATIO)),
    (
        "study.site.layers[].thickness",
        Values::All(LAYER_THICKNESS),
    ),
    (
        "study.site.layers[].thickness.mean",
        Values::All(LAYER_THICKNESS),
    ),
    (
        "study.site.layers[].thickness.sd",
        Values::All(r(0.0, 1e3, "m")),
    ),
    ("study.site.layers[].youngs_modulus", Values::All(MODULUS)),
    (
        "study.site.layers[].youngs_modulus.mean",
        Values::All(MODULUS),
    ),
    (
        "study.site.layers[].youngs_modulus.sd",
        Values::All(r(0.0, 1e12, "Pa")),
    ),
    ("study.site.layers[].poisson_ratio", Values::All(POISSON)),
    (
        "study.site.layers[].poisson_ratio.mean",
        Values::All(POISSON),
    ),
    (
        "study.site.layers[].poisson_ratio.sd",
        Values::All(r(0.0, 0.5, "-")),
    ),
    ("study.site.layers[].density", Values::All(DENSITY)),
    ("study.site.layers[].density.mean", Values::All(DENSITY)),
    (
        "study.site.layers[].density.sd",
        Values::All(r(0.0, 3e4, "kg/m3")),
    ),
    // [screen]
    ("screen.line_speed", Values::All(SPEED)),
    ("screen.line_speed_kmh", Values::All(SPEED_KMH)),
    // [daf]
    ("daf.speeds[]", Values::All(SPEED)),
    ("daf.plot_speeds[]", Values::All(SPEED)),
    ("daf.layers_per_wavelength", Values::All(r(4.0, 20.0, "-"))),
    ("daf.contact_half_width", Values::All(TRACK_LENGTH)),
    ("daf.window_length", Values::All(r(10.0, 1e5, "m"))),
    ("daf.max_wavenumber", Values::All(r(1e-2, 1e3, "rad/m"))),
    (
        "daf.modulus_factors[].from_speed",
        Values::All(r(0.0, 1e3, "m/s")),
    ),
    (
        "daf.modulus_factors[].factors[]",
        Values::All(r(1e-3, 1e3, "-")),
    ),
    ("daf.equivalent_linear.tolerance", Values::All(TOLERANCE)),
    (
        "daf.equivalent_linear.max_iterations",
        Values::All(ITERATIONS),
    ),
    (
        "daf.equivalent_linear.strain_ratio",
        Values::All(STRAIN_RATIO),
    ),
    (
        "daf.equivalent_linear.depths_per_layer",
        Values::All(r(1.0, 50.0, "-")),
    ),
    ("daf.receivers[].y", Values::All(r(-1e3, 1e3, "m"))),
    ("daf.receivers[].z", Values::All(r(0.0, 1e3, "m"))),
    ("daf.field.speed", Values::All(SPEED)),
    ("daf.field.extent", Values::All(r(0.1, 1e3, "m"))),
    ("daf.field.count", Values::All(r(2.0, 201.0, "-"))),
    ("daf.field.x_range[]", Values::All(POSITION)),
    // [foundation]
    (
        "foundation.stiffness",
        Values::All(r(1.0, 1e12, "N/m per m")),
    ),
    (
        "foundation.viscous_damping",
        Values::All(DAMPING_PER_LENGTH),
    ),
    // [[modulus_curves]]
    (
        "modulus_curves[].g_ratio[][]",
        Values::Columns(&[STRAIN, RATIO]),
    ),
    (
        "modulus_curves[].damping_ratio[][]",
        Values::Columns(&[STRAIN, HYSTERETIC_DAMPING]),
    ),
    ("modulus_curves[].reference_strain", Values::All(STRAIN)),
    (
        "modulus_curves[].max_damping",
        Values::All(HYSTERETIC_DAMPING),
    ),
    (
        "modulus_curves[].plasticity_index",
        Values::All(r(0.0, 300.0, "%")),
    ),
    ("modulus_curves[].ocr", Values::All(r(1.0, 100.0, "-"))),
    (
        "modulus_curves[].mean_effective_stress",
        Values::All(r(1.0, 1e8, "Pa")),
    ),
    (
        "modulus_curves[].frequency",
        Values::All(r(0.033, 1e4, "Hz")),
    ),
    ("modulus_curves[].cycles", Values::All(r(1.0, 1e7, "-"))),
    // [fem]: the keys of the case alone (those of the core's FemSpec are domain::FEM)
    ("fem.speeds[]", Values::All(SPEED)),
    ("fem.checkpoint_minutes", Values::All(r(1e-3, 1e5, "min"))),
];

/// The entry of `pattern` (as the tables write it), if there is one.
fn entry(pattern: &str) -> Option<Values> {
    if let Some(track_key) = pattern.strip_prefix("track.") {
        return critvel_core::domain::track_range(track_key).map(Values::All);
    }
    let fem = pattern.strip_prefix("fem.").and_then(fem_range);
    fem.map(Values::All)
        .or_else(|| KEYS.iter().find(|(k, _)| *k == pattern).map(|(_, v)| *v))
}

/// The range of the numeric `[track]` key `key` (a sweep's `parameter`).
pub fn track_key(key: &str) -> Option<Range> {
    match entry(&format!("track.{key}")) {
        Some(Values::All(range)) => Some(range),
        _ => None,
    }
}

/// The range of the key `pattern` (`soil.layers[].density`), for values read from elsewhere
/// than the case file (a sites file's columns, a sweep's values).
pub fn of(pattern: &str) -> Option<Range> {
    match entry(pattern) {
        Some(Values::All(range)) => Some(range),
        _ => None,
    }
}

/// One step of the path to a value: a key, or an array entry (counted from 0).
enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// The key as messages write it (`soil.layers[2].density`, entries counted from 1) and as the
/// tables write it (`soil.layers[].density`, `tracks[]` read as `track`).
fn names(path: &[Step]) -> (String, String) {
    let (mut shown, mut pattern) = (String::new(), String::new());
    for step in path {
        match step {
            Step::Key(key) => {
                if !shown.is_empty() {
                    shown.push('.');
                    pattern.push('.');
                }
                shown.push_str(key);
                pattern.push_str(key);
            }
            Step::Index(i) => {
                shown.push_str(&format!("[{}]", i + 1));
                pattern.push_str("[]");
            }
        }
    }
    if let Some(rest) = pattern.strip_prefix("tracks[]") {
        pattern = format!("track{rest}");
    }
    (shown, pattern)
}

/// Checks every number of the case file `text` (already known to parse) against its range.
/// A number whose key has no entry is left to the key's own checks (an unknown key is refused
/// when the file is read; the tests keep every known key in the tables).
pub fn check(text: &str) -> Result<()> {
    let Ok(table) = text.parse::<toml::Table>() else {
        return Ok(());
    };
    let mut path = Vec::new();
    for (key, value) in &table {
        path.push(Step::Key(key));
        check_value(value, &mut path, &mut |_, _| {})?;
        path.pop();
    }
    Ok(())
}

/// Every numeric key of the case file `text` as the tables write it, each with whether the
/// tables have an entry for it (for the test that keeps the tables complete).
#[cfg(test)]
fn numeric_keys(text: &str) -> Vec<(String, bool)> {
    let table: toml::Table = text.parse().expect("a valid case file");
    let mut found = Vec::new();
    let mut path = Vec::new();
    for (key, value) in &table {
        path.push(Step::Key(key));
        // Only the keys are collected: a value out of range is not this function's business.
        let _ = check_value(value, &mut path, &mut |pattern, known| {
            found.push((pattern.to_string(), known));
        });
        path.pop();
    }
    found
}

/// Checks the numbers under `value` at `path`, telling `seen` each numeric key's pattern and
/// whether it has an entry.
fn check_value<'a>(
    value: &'a toml::Value,
    path: &mut Vec<Step<'a>>,
    seen: &mut dyn FnMut(&str, bool),
) -> Result<()> {
    match value {
        toml::Value::Table(table) => {
            for (key, inner) in table {
                path.push(Step::Key(key));
                check_value(inner, path, seen)?;
                path.pop();
            }
        }
        toml::Value::Array(array) => {
            for (i, inner) in array.iter().enumerate() {
                path.push(Step::Index(i));
                check_value(inner, path, seen)?;
                path.pop();
            }
        }
        toml::Value::Integer(_) | toml::Value::Float(_) => {
            let number = match value {
                toml::Value::Integer(i) => *i as f64,
                toml::Value::Float(f) => *f,
                _ => unreachable!("matched a number"),
            };
            let (shown, pattern) = names(path);
            let found = entry(&pattern);
            let range = match found {
                Some(Values::All(range)) => Some(range),
                Some(Values::Columns(columns)) => match path.last() {
                    Some(Step::Index(i)) => columns.get(*i).copied(),
                    _ => None,
                },
                Some(Values::Swept) | None => None,
            };
            seen(&pattern, found.is_some());
            if let Some(range) = range {
                range.check(&shown, number)?;
            }
        }
        _ => {}
    }
    Ok(())
}

/// docs/input-ranges.md: the tables as Markdown.
pub fn markdown() -> String {
    let mut text = String::from(
        "# Input ranges\n\n\
         <!-- Written by `crates/critvel-case/src/ranges.rs` (`markdown`); the test \
         `docs_input_ranges_md_is_the_table` keeps this file equal to it: regenerate with \
         `CRITVEL_WRITE_DOCS=1 cargo test -p critvel-case docs_input_ranges`. -->\n\n\
         Every numeric key of a case file must lie in the closed range below; a value outside \
         is refused when the file is read, with the key, the value and the range \
         (exit code 1). The ranges are those of a physically meaningful railway case, widened \
         generously; inside them every command gives a finite result, reports a numerical \
         failure, or refuses a run its cost estimate finds too large (see \
         [case-files.md](case-files.md#cost-limits)). The keys' own rules (for example \
         `poisson_ratio` < 0.5, `min` < `max`, a point inside the mesh) apply as well; \
         docs/case-files.md gives them.\n\n\
         `[]` stands for every entry of an array; `[[a, b], ...]` tables give one range per \
         column. The `[track]` keys apply to every `[[tracks]]` entry and to the values of a \
         `[[study.sweep]]` that names them; `soil.poisson_ratio` sweeps take \
         `soil.layers[].poisson_ratio`'s. The sites and profiles files' columns take the \
         `soil.layers[]` ranges. The library holds its own input objects to the same ranges \
         (`critvel_core::domain`): the Python package's `Layer`, `HalfSpace` and tracks, \
         the semi-analytical spec's soil, track and speeds, and the 3D run's spec (every \
         `[fem]` key but `speeds` and `checkpoint_minutes`).\n\n\
         | key | unit | min | max |\n|---|---|---|---|\n",
    );
    let row = |key: &str, unit: &str, min: &str, max: &str| {
        format!("| `{key}` | {unit} | {min} | {max} |\n")
    };
    let ranged = |key: &str, range: &Range| {
        row(
            key,
            range.unit,
            &Bound(range.min).to_string(),
            &Bound(range.max).to_string(),
        )
    };
    for (key, values) in TRACK
        .iter()
        .map(|(k, r)| (format!("track.{k}"), Values::All(*r)))
        .chain(KEYS.iter().map(|(k, v)| (k.to_string(), *v)))
        .chain(
            FEM.iter()
                .map(|(k, r)| (format!("fem.{k}"), Values::All(*r))),
        )
    {
        match values {
            Values::All(range) => text.push_str(&ranged(&key, &range)),
            Values::Columns(columns) => {
                for (i, range) in columns.iter().enumerate() {
                    text.push_str(&ranged(&format!("{key} column {}", i + 1), range));
                }
            }
            Values::Swept => {
                let same = "the swept key's";
                text.push_str(&row(&key, same, same, same));
            }
        }
    }
    text
}

#[cfg(test)]
mod tests;
