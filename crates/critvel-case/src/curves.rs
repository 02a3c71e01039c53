//! `[[modulus_curves]]`: the named modulus-reduction and damping curves of the equivalent-linear
//! method, mapped onto the core's [`ModulusCurve`]. Strains are dimensionless (1e-4 = 0.01 %),
//! damping ratios fractions; the keys are documented in `docs/case-files.md`.

use anyhow::{anyhow, bail, Result};
use critvel_core::error::ParameterError;
use critvel_core::methods::equivalent_linear::{EquivalentLinearSettings, IterationStart};
use critvel_core::physics::soil::modulus_reduction::{DarendeliInputs, ModulusCurve};
use critvel_core::physics::soil::strain::DEFAULT_STRAIN_RATIO;
use serde::{Deserialize, Serialize};

use super::choice;

/// One `[[modulus_curves]]` entry, as written in the case file.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModulusCurveEntry {
    /// The name layers refer to, unique.
    pub name: String,
    /// One of [`MODELS`].
    pub model: String,
    /// (strain, G/G_max) points (`table`), each two numbers (checked: a list of three would
    /// otherwise lose its third silently).
    pub g_ratio: Option<Vec<Vec<f64>>>,
    /// (strain, damping ratio) points (`table`, optional), each two numbers.
    pub damping_ratio: Option<Vec<Vec<f64>>>,
    /// gamma_ref (-), G/G_max = 0.5 there (`hyperbolic`).
    pub reference_strain: Option<f64>,
    /// xi_max (fraction) (`hyperbolic`, optional).
    pub max_damping: Option<f64>,
    /// PI (%) (`darendeli`, `ishibashi-zhang`).
    pub plasticity_index: Option<f64>,
    /// OCR (-) (`darendeli`, optional, default 1).
    pub ocr: Option<f64>,
    /// sigma'_m (Pa) (`darendeli`, `ishibashi-zhang`).
    pub mean_effective_stress: Option<f64>,
    /// Loading frequency (Hz) (`darendeli`, optional, default 1).
    pub frequency: Option<f64>,
    /// Number of loading cycles (`darendeli`, optional, default 10).
    pub cycles: Option<f64>,
}

/// The models and the keys each accepts (besides `name` and `model`), required ones first.
const MODELS: &[(&str, &[&str])] = &[
    ("table", &["g_ratio", "damping_ratio"]),
    ("hyperbolic", &["reference_strain", "max_damping"]),
    (
        "darendeli",
        &[
            "plasticity_index",
            "mean_effective_stress",
            "ocr",
            "frequency",
            "cycles",
        ],
    ),
    (
        "ishibashi-zhang",
        &["plasticity_index", "mean_effective_stress"],
    ),
];

impl ModulusCurveEntry {
    /// The model keys given in the entry.
    fn given_keys(&self) -> Vec<&'static str> {
        [
            ("g_ratio", self.g_ratio.is_some()),
            ("damping_ratio", self.damping_ratio.is_some()),
            ("reference_strain", self.reference_strain.is_some()),
            ("max_damping", self.max_damping.is_some()),
            ("plasticity_index", self.plasticity_index.is_some()),
            ("ocr", self.ocr.is_some()),
            (
                "mean_effective_stress",
                self.mean_effective_stress.is_some(),
            ),
            ("frequency", self.frequency.is_some()),
            ("cycles", self.cycles.is_some()),
        ]
        .into_iter()
        .filter_map(|(key, given)| given.then_some(key))
        .collect()
    }
}

/// The validated curves of `entries`, with their names, in order.
///
/// Errors name the entry and the key, counted from 1 (`modulus_curves[2].plasticity_index = -1:
/// must be a finite number >= 0`): an unknown model, a key the model does not take, a missing
/// key, a value out of range, an empty or repeated name.
pub fn modulus_curves(entries: &[ModulusCurveEntry]) -> Result<Vec<(String, ModulusCurve)>> {
    let mut curves: Vec<(String, ModulusCurve)> = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let table = format!("modulus_curves[{}]", i + 1);
        if entry.name.trim().is_empty() {
            bail!("{table}.name is empty: give the curve a name for the layers to refer to");
        }
        if curve(&curves, &entry.name, "").is_ok() {
            let first = curves
                .iter()
                .position(|(n, _)| *n == entry.name)
                .unwrap_or(0);
            bail!(
                "{table}.name = \"{}\": the name is already used by modulus_curves[{}]; give each curve its own name",
                entry.name,
                first + 1
            );
        }
        let parsed = one_curve(&table, entry)?;
        curves.push((entry.name.clone(), parsed));
    }
    Ok(curves)
}

/// The iteration's settings of `[<table>]` (`daf.equivalent_linear` or
/// `fem.equivalent_linear`), each key at its default where not given; errors name the table.
pub fn iteration_settings(
    table: &str,
    tolerance: Option<f64>,
    max_iterations: Option<usize>,
    strain_ratio: Option<f64>,
) -> Result<EquivalentLinearSettings> {
    EquivalentLinearSettings::new(
        tolerance.unwrap_or(EquivalentLinearSettings::DEFAULT_TOLERANCE),
        max_iterations.unwrap_or(EquivalentLinearSettings::DEFAULT_MAX_ITERATIONS),
        strain_ratio.unwrap_or(DEFAULT_STRAIN_RATIO),
    )
    .map_err(|err| anyhow!("{}", err.within(table)))
}

/// `start` of `[<table>]`: "previous_speed" (the default) or "small_strain".
pub fn iteration_start(table: &str, given: Option<&str>) -> Result<IterationStart> {
    choice(
        &format!("{table}.start"),
        given,
        IterationStart::default(),
        &[
            ("previous_speed", IterationStart::PreviousSpeed),
            ("small_strain", IterationStart::SmallStrain),
        ],
    )
}

/// The curve named `name` among `curves` (from [`modulus_curves`]); the error names `key` (the
/// referring key, e.g. `soil.layers[2].modulus_curve`) and lists the known names.
pub fn curve<'a>(
    curves: &'a [(String, ModulusCurve)],
    name: &str,
    key: &str,
) -> Result<&'a ModulusCurve> {
    curves
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, c)| c)
        .ok_or_else(|| {
            if curves.is_empty() {
                anyhow!("{key} = \"{name}\": no [[modulus_curves]] are given; define one with this name")
            } else {
                let known: Vec<String> = curves.iter().map(|(n, _)| format!("\"{n}\"")).collect();
                anyhow!(
                    "{key} = \"{name}\": no [[modulus_curves]] entry has this name (known: {})",
                    known.join(", ")
                )
            }
        })
}

/// The curve of one entry, `table` being its location (`modulus_curves[2]`).
fn one_curve(table: &str, entry: &ModulusCurveEntry) -> Result<ModulusCurve> {
    let model = entry.model.as_str();
    let Some((_, keys)) = MODELS.iter().find(|(m, _)| *m == model) else {
        let names: Vec<String> = MODELS.iter().map(|(m, _)| format!("\"{m}\"")).collect();
        if model == "vucetic-dobry" {
            bail!(
                "{table}.model = \"vucetic-dobry\": the Vucetic & Dobry (1991) curves are not built in (no checkable tabulation of the published figure was found); give them as model = \"table\" read off the figure, or use {}",
                names.join(", ")
            );
        }
        bail!(
            "{table}.model = \"{model}\": must be one of {}",
            names.join(", ")
        );
    };
    if let Some(key) = entry.given_keys().into_iter().find(|k| !keys.contains(k)) {
        bail!(
            "{table}.{key} is not a key of model = \"{model}\" (its keys: {})",
            keys.join(", ")
        );
    }
    let require = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| anyhow!("{table}.{key} is missing (required for model = \"{model}\")"))
    };
    let located = |e: ParameterError| anyhow!("{table}.{e}");
    // Each point exactly two numbers, printed as written otherwise.
    let pairs = |key: &str, what: &str, v: &[Vec<f64>]| -> Result<Vec<(f64, f64)>> {
        v.iter()
            .enumerate()
            .map(|(i, p)| match p.as_slice() {
                &[strain, value] => Ok((strain, value)),
                _ => Err(anyhow!(
                    "{table}.{key}[{}] = {}: a point is two numbers, [strain, {what}]",
                    i + 1,
                    ParameterError::list(p)
                )),
            })
            .collect()
    };
    match model {
        "table" => {
            let g = entry.g_ratio.as_deref().ok_or_else(|| {
                anyhow!("{table}.g_ratio is missing (required for model = \"table\"): give [[strain, G/G_max], ...]")
            })?;
            let g = pairs("g_ratio", "G/G_max", g)?;
            let d = entry
                .damping_ratio
                .as_deref()
                .map(|d| pairs("damping_ratio", "damping ratio", d))
                .transpose()?;
            ModulusCurve::table(&g, d.as_deref()).map_err(located)
        }
        "hyperbolic" => ModulusCurve::hyperbolic(
            require("reference_strain", entry.reference_strain)?,
            entry.max_damping,
        )
        .map_err(located),
        "darendeli" => ModulusCurve::darendeli(DarendeliInputs {
            plasticity_index: require("plasticity_index", entry.plasticity_index)?,
            ocr: entry.ocr.unwrap_or(1.0),
            mean_effective_stress: require("mean_effective_stress", entry.mean_effective_stress)?,
            frequency: entry
                .frequency
                .unwrap_or(DarendeliInputs::DEFAULT_FREQUENCY),
            cycles: entry.cycles.unwrap_or(DarendeliInputs::DEFAULT_CYCLES),
        })
        .map_err(located),
        _ => ModulusCurve::ishibashi_zhang(
            require("plasticity_index", entry.plasticity_index)?,
            require("mean_effective_stress", entry.mean_effective_stress)?,
        )
        .map_err(located),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct File {
        modulus_curves: Vec<ModulusCurveEntry>,
    }

    fn parse(text: &str) -> Result<Vec<(String, ModulusCurve)>> {
        let file: File = toml::from_str(text).map_err(|e| anyhow!("{e}"))?;
        modulus_curves(&file.modulus_curves)
    }

    fn error(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    const CURVES: &str = r#"
        [[modulus_curves]]
        name = "organic clay"
        model = "darendeli"
        plasticity_index = 50.0
        ocr = 1.0
        mean_effective_stress = 20e3

        [[modulus_curves]]
        name = "crust"
        model = "table"
        g_ratio = [[1e-6, 1.0], [1e-4, 0.75], [1e-3, 0.3]]
        damping_ratio = [[1e-6, 0.02], [1e-3, 0.15]]

        [[modulus_curves]]
        name = "marine clay"
        model = "hyperbolic"
        reference_strain = 3e-4

        [[modulus_curves]]
        name = "sand"
        model = "ishibashi-zhang"
        plasticity_index = 0
        mean_effective_stress = 50e3
    "#;

    #[test]
    fn every_model_parses_and_is_found_by_name() {
        let curves = parse(CURVES).unwrap();
        let names: Vec<&str> = curves.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["organic clay", "crust", "marine clay", "sand"]);
        let crust = curve(&curves, "crust", "soil.layers[1].modulus_curve").unwrap();
        assert!((crust.g_ratio(1e-4) - 0.75).abs() < 1e-12);
        assert!((crust.damping(1e-3, 0.0) - 0.15).abs() < 1e-12);
        let hyperbolic = curve(&curves, "marine clay", "k").unwrap();
        assert_eq!(hyperbolic.g_ratio(3e-4), 0.5);
        let e = curve(&curves, "peat", "soil.layers[3].modulus_curve")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "soil.layers[3].modulus_curve = \"peat\": no [[modulus_curves]] entry has this name (known: \"organic clay\", \"crust\", \"marine clay\", \"sand\")"
        );
        let e = curve(&[], "peat", "k").unwrap_err().to_string();
        assert!(e.contains("no [[modulus_curves]] are given"), "{e}");
    }

    #[test]
    fn values_out_of_range_name_the_entry_and_key() {
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 3e-4
            [[modulus_curves]]
            name = "b"
            model = "darendeli"
            plasticity_index = -1
            mean_effective_stress = 20e3
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[2].plasticity_index = -1: must be a finite number >= 0"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0], [1e-4, 1.2]]
            "#,
        );
        assert!(e.starts_with("modulus_curves[1].g_ratio[2] = 1.2: "), "{e}");
        // Issue 29: a point of three numbers was accepted, its third ignored; an empty list
        // was printed as the number 0.
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0], [1e-4, 0.75, 3.0]]
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[1].g_ratio[2] = [0.0001, 0.75, 3]: a point is two numbers, [strain, G/G_max]"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            damping_ratio = [[1e-6]]
            "#,
        );
        assert!(
            e.starts_with("modulus_curves[1].damping_ratio[1] = [1e-6]: a point is two numbers"),
            "{e}"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = []
            "#,
        );
        assert!(e.starts_with("modulus_curves[1].g_ratio = []: "), "{e}");
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            damping_ratio = [[1e-6, 5.0]]
            "#,
        );
        assert!(
            e.starts_with("modulus_curves[1].damping_ratio[1] = 5: "),
            "{e}"
        );
        assert!(e.contains("not percent"), "{e}");
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 0
            "#,
        );
        assert!(
            e.starts_with("modulus_curves[1].reference_strain = 0: "),
            "{e}"
        );
    }

    #[test]
    fn keys_of_other_models_and_missing_keys_are_refused() {
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 3e-4
            ocr = 2.0
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[1].ocr is not a key of model = \"hyperbolic\" (its keys: reference_strain, max_damping)"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "darendeli"
            plasticity_index = 20
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[1].mean_effective_stress is missing (required for model = \"darendeli\")"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            "#,
        );
        assert!(e.starts_with("modulus_curves[1].g_ratio is missing"), "{e}");
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            fudge = 1
            "#,
        );
        assert!(e.contains("unknown field `fudge`"), "{e}");
    }

    #[test]
    fn a_case_file_with_a_bad_curve_does_not_load() {
        let e = super::super::Case::parse("[[modulus_curves]]\nname = \"a\"\nmodel = \"table\"\n")
            .err()
            .unwrap()
            .to_string();
        assert!(e.starts_with("modulus_curves[1].g_ratio is missing"), "{e}");
        let e = super::super::Case::parse(
            "[[modulus_curves]]\nname = \"a\"\nmodel = \"darendeli\"\nplasticity_index = \"high\"\n",
        )
        .err()
        .unwrap()
        .to_string();
        assert!(e.starts_with("modulus_curves[1].plasticity_index: "), "{e}");
        assert!(super::super::Case::parse(CURVES).is_ok());
    }

    #[test]
    fn models_and_names_are_checked() {
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "seed-idriss"
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[1].model = \"seed-idriss\": must be one of \"table\", \"hyperbolic\", \"darendeli\", \"ishibashi-zhang\""
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = "a"
            model = "vucetic-dobry"
            plasticity_index = 30
            "#,
        );
        assert!(e.contains("not built in"), "{e}");
        let e = error(
            r#"
            [[modulus_curves]]
            name = "clay"
            model = "hyperbolic"
            reference_strain = 3e-4
            [[modulus_curves]]
            name = "clay"
            model = "hyperbolic"
            reference_strain = 5e-4
            "#,
        );
        assert_eq!(
            e,
            "modulus_curves[2].name = \"clay\": the name is already used by modulus_curves[1]; give each curve its own name"
        );
        let e = error(
            r#"
            [[modulus_curves]]
            name = " "
            model = "hyperbolic"
            reference_strain = 3e-4
            "#,
        );
        assert!(e.starts_with("modulus_curves[1].name is empty"), "{e}");
    }
}
