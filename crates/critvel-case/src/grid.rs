//! A grid of values in a case file, `[frequencies]` and each `[[study.sweep]]`: explicit
//! `values`, or an even range `min`, `max`, `count`, read by one set of rules. Values are finite
//! (and > 0 where the quantity must be) and strictly increasing, a range has min < max and
//! 2-100000 points; the two forms do not mix.

use anyhow::{bail, Result};
use critvel_core::methods::dispersion::linear_grid;

use super::positive;

/// The most points of a range.
pub const MAX_COUNT: usize = 100_000;

/// A grid as written in its table: `values`, or `min`, `max` and `count`.
#[derive(Debug, Clone, Copy, Default)]
pub struct GridKeys<'a> {
    pub values: Option<&'a [f64]>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub count: Option<usize>,
}

/// What the values of a grid are.
#[derive(Debug, Clone, Copy)]
pub struct GridRules {
    /// Their unit in messages ("Hz"), or "" when the grid has none of its own.
    pub unit: &'static str,
    /// Whether every value must be > 0 (else any finite number).
    pub positive: bool,
    /// (min, max, count) for the range keys the table leaves out; `None`: a range needs all
    /// three.
    pub defaults: Option<(f64, f64, usize)>,
}

impl GridRules {
    /// `v` with the unit, for messages.
    fn show(&self, v: f64) -> String {
        if self.unit.is_empty() {
            v.to_string()
        } else {
            format!("{v} {}", self.unit)
        }
    }

    /// `v` checked: finite, and > 0 where the rules say so; errors name `key`.
    fn check(&self, key: &str, v: f64) -> Result<f64> {
        if self.positive {
            positive(key, v)
        } else if v.is_finite() {
            Ok(v)
        } else {
            bail!("{key} = {v}: must be a finite number")
        }
    }
}

/// The grid of the table `key` (named in every error): the values as given, or the range's
/// evenly spaced points from min to max.
pub fn grid(key: &str, keys: &GridKeys<'_>, rules: &GridRules) -> Result<Vec<f64>> {
    let range_given = keys.min.is_some() || keys.max.is_some() || keys.count.is_some();
    if let Some(values) = keys.values {
        if range_given {
            bail!("{key}: give either values = [...] or min, max and count, not both");
        }
        if values.is_empty() {
            let unit = if rules.unit.is_empty() {
                String::new()
            } else {
                format!(" ({})", rules.unit)
            };
            bail!("{key}.values is empty: give at least one value{unit}");
        }
        for (i, &v) in values.iter().enumerate() {
            rules.check(&format!("{key}.values[{}]", i + 1), v)?;
        }
        if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
            bail!(
                "{key}.values must be strictly increasing: {} is followed by {}",
                rules.show(w[0]),
                rules.show(w[1])
            );
        }
        return Ok(values.to_vec());
    }
    let (min, max, count) = match (keys.min, keys.max, keys.count, rules.defaults) {
        (Some(min), Some(max), Some(count), _) => (min, max, count),
        (min, max, count, Some((dmin, dmax, dcount))) => (
            min.unwrap_or(dmin),
            max.unwrap_or(dmax),
            count.unwrap_or(dcount),
        ),
        (_, _, _, None) => bail!("{key}: give either values = [...] or min, max and count"),
    };
    let min = rules.check(&format!("{key}.min"), min)?;
    let max = rules.check(&format!("{key}.max"), max)?;
    if max <= min {
        bail!("{key}.max = {max} must be greater than {key}.min = {min} (the range is empty or inverted)");
    }
    if count < 2 {
        bail!("{key}.count = {count}: must be at least 2");
    }
    if count > MAX_COUNT {
        bail!("{key}.count = {count}: must be at most {MAX_COUNT}");
    }
    Ok(linear_grid(min, max, count))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ANY: GridRules = GridRules {
        unit: "",
        positive: false,
        defaults: None,
    };

    fn error(keys: GridKeys<'_>, rules: &GridRules) -> String {
        format!("{:#}", grid("g", &keys, rules).unwrap_err())
    }

    #[test]
    fn values_or_a_range() {
        let values = [0.0, 2.5];
        let keys = GridKeys {
            values: Some(&values),
            ..Default::default()
        };
        assert_eq!(grid("g", &keys, &ANY).unwrap(), values);
        let range = GridKeys {
            min: Some(1.0),
            max: Some(2.0),
            count: Some(3),
            ..Default::default()
        };
        assert_eq!(grid("g", &range, &ANY).unwrap(), [1.0, 1.5, 2.0]);
        let defaults = GridRules {
            defaults: Some((1.0, 3.0, 5)),
            ..ANY
        };
        let only_max = GridKeys {
            max: Some(2.0),
            ..Default::default()
        };
        assert_eq!(grid("g", &only_max, &defaults).unwrap().len(), 5);
        assert_eq!(grid("g", &GridKeys::default(), &defaults).unwrap()[4], 3.0);
    }

    #[test]
    fn the_rules_name_the_key() {
        let e = error(
            GridKeys {
                values: Some(&[1.0]),
                count: Some(3),
                ..Default::default()
            },
            &ANY,
        );
        assert!(e.contains("g: give either values"), "{e}");
        let e = error(
            GridKeys {
                min: Some(1.0),
                max: Some(2.0),
                ..Default::default()
            },
            &ANY,
        );
        assert!(
            e.contains("g: give either values = [...] or min, max and count"),
            "{e}"
        );
        let e = error(
            GridKeys {
                values: Some(&[1.0, 1.0]),
                ..Default::default()
            },
            &ANY,
        );
        assert!(e.contains("strictly increasing: 1 is followed by 1"), "{e}");
        let e = error(
            GridKeys {
                values: Some(&[1.0, f64::INFINITY]),
                ..Default::default()
            },
            &ANY,
        );
        assert!(
            e.contains("g.values[2] = inf: must be a finite number"),
            "{e}"
        );
        let hz = GridRules {
            unit: "Hz",
            positive: true,
            defaults: None,
        };
        let e = error(
            GridKeys {
                values: Some(&[0.0]),
                ..Default::default()
            },
            &hz,
        );
        assert!(
            e.contains("g.values[1] = 0: must be a finite number > 0"),
            "{e}"
        );
        let e = error(
            GridKeys {
                min: Some(1.0),
                max: Some(2.0),
                count: Some(MAX_COUNT + 1),
                ..Default::default()
            },
            &hz,
        );
        assert!(
            e.contains("g.count = 100001: must be at most 100000"),
            "{e}"
        );
    }
}
