//! Reading the output folder of an earlier run for `critvel compare`: its kind (from the
//! `method` of its summary.json), its receivers, a receiver's history (receivers.csv) and its
//! peaks against speed (peaks.csv). Every error names the folder and the file or key.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use serde_json::Value;

use crate::commands::{daf, fem};
use critvel_case::limited;
use critvel_case::sites::csv_error;

/// What wrote a folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// `critvel fem` at one speed: summary.json with its receivers, receivers.csv.
    Fem,
    /// `critvel fem` with `[fem] speeds`: peaks.csv at the top.
    FemSpeeds,
    /// `critvel daf`: peaks.csv.
    Daf,
}

impl Kind {
    /// The kind whose summary.json has this `method`.
    fn of_method(method: &str) -> Option<Self> {
        [
            (fem::METHOD, Self::Fem),
            (fem::SPEEDS_METHOD, Self::FemSpeeds),
            (daf::METHOD, Self::Daf),
        ]
        .into_iter()
        .find_map(|(m, k)| (m == method).then_some(k))
    }

    /// The kind's name in summary.json: "fem", "fem-speeds", "daf".
    pub(super) fn name(self) -> &'static str {
        match self {
            Self::Fem => "fem",
            Self::FemSpeeds => "fem-speeds",
            Self::Daf => "daf",
        }
    }

    /// The kind in words, for messages: "a critvel daf run".
    pub(super) fn describe(self) -> &'static str {
        match self {
            Self::Fem => "a critvel fem run at one speed",
            Self::FemSpeeds => "a critvel fem run over several speeds ([fem] speeds)",
            Self::Daf => "a critvel daf run",
        }
    }

    /// The kind in words, plural, for the report: "critvel daf runs".
    pub(super) fn plural(self) -> &'static str {
        match self {
            Self::Fem => "critvel fem runs at one speed",
            Self::FemSpeeds => "critvel fem runs over several speeds",
            Self::Daf => "critvel daf runs",
        }
    }

    /// Whether the folder holds peaks against speed (peaks.csv) rather than histories.
    pub(super) fn by_speed(self) -> bool {
        !matches!(self, Self::Fem)
    }
}

/// A receiver as summary.json lists it: its name and where it is (`Rail { x: 25.0 }`).
pub(super) struct Receiver {
    pub name: String,
    pub location: String,
}

impl Receiver {
    /// The kind of place: the word before the coordinates ("Rail", "Sleeper", "Ground").
    pub(super) fn place(&self) -> &str {
        self.location
            .split(|c: char| !c.is_alphanumeric())
            .next()
            .unwrap_or("")
    }
}

/// One speed of a peaks.csv: m/s, m, m (downward positive).
pub(super) struct Peak {
    pub speed: f64,
    pub max_downward: f64,
    pub max_upward: f64,
}

/// The output folder of an earlier run, its summary.json read.
pub(super) struct Folder {
    /// As given on the command line.
    pub path: PathBuf,
    pub kind: Kind,
    /// The case's title, when it has one.
    pub title: Option<String>,
    summary: Value,
}

impl Folder {
    /// Reads `path`'s summary.json and tells its kind; refuses a folder that is missing, that
    /// critvel daf or fem did not write, or that holds an interrupted run.
    pub(super) fn open(path: &Path) -> Result<Self> {
        let shown = path.display();
        match std::fs::metadata(path) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                bail!("folder {shown} does not exist")
            }
            Err(e) => bail!("folder {shown}: {e}"),
            Ok(m) if !m.is_dir() => {
                bail!("{shown} is not a folder: give the --out folder of a critvel daf or fem run")
            }
            Ok(_) => {}
        }
        let file = path.join("summary.json");
        if !file.is_file() {
            bail!(
                "folder {shown} has no summary.json: it is not the output folder of a critvel run"
            );
        }
        let text = limited::read_to_string(&file, limited::TABLE_FILE)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let summary: Value = serde_json::from_str(&text)
            .with_context(|| format!("{}: not a JSON summary", file.display()))?;
        wrong_type(&file, &summary, "method", "text", Value::is_string)?;
        let Some(method) = summary.get("method").and_then(Value::as_str) else {
            let by = summary
                .pointer("/provenance/command")
                .and_then(Value::as_str)
                .map_or(String::new(), |c| {
                    format!(" (it was written by critvel {c})")
                });
            bail!(
                "{}: no \"method\" key{by}: compare reads the folders of critvel daf and critvel fem runs",
                file.display()
            );
        };
        let kind = Kind::of_method(method).ok_or_else(|| {
            anyhow!(
                "{}: method \"{method}\" is not one of critvel daf or critvel fem: compare reads \
                 the folders of those runs",
                file.display()
            )
        })?;
        if kind != Kind::Daf {
            wrong_type(
                &file,
                &summary,
                "complete",
                "true or false",
                Value::is_boolean,
            )?;
            match summary.get("complete").and_then(Value::as_bool) {
                Some(true) => {}
                Some(false) => bail!(
                    "folder {shown} holds an interrupted run (summary.json: \"complete\": false, \
                     {}): compare reads complete runs only; continue it with critvel fem \
                     --resume, or run it again",
                    summary
                        .get("partial")
                        .and_then(Value::as_str)
                        .unwrap_or("no reason given")
                ),
                None => bail!(
                    "{}: no \"complete\" key (true or false): not a critvel fem summary",
                    file.display()
                ),
            }
        }
        let title = summary
            .get("title")
            .and_then(Value::as_str)
            .map(str::to_string);
        Ok(Self {
            path: path.to_path_buf(),
            kind,
            title,
            summary,
        })
    }

    /// The folder's name (its last component, or the path as given).
    pub(super) fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    }

    /// The receivers summary.json lists (a single-speed fem folder), in order.
    pub(super) fn receivers(&self) -> Result<Vec<Receiver>> {
        let bad = |what: &str| anyhow!("{}: {what}", self.path.join("summary.json").display());
        wrong_type(
            &self.path.join("summary.json"),
            &self.summary,
            "receivers",
            "a list",
            Value::is_array,
        )?;
        let list = self
            .summary
            .get("receivers")
            .and_then(Value::as_array)
            .ok_or_else(|| bad("no \"receivers\" list"))?;
        list.iter()
            .enumerate()
            .map(|(i, r)| {
                let text = |key: &str| {
                    r.get(key)
                        .and_then(Value::as_str)
                        .map(str::to_string)
                        .ok_or_else(|| bad(&format!("receivers[{i}] has no \"{key}\" text")))
                };
                Ok(Receiver {
                    name: text("name")?,
                    location: text("location")?,
                })
            })
            .collect()
    }

    /// The displacement history of `receiver` from receivers.csv: (time s, displacement m,
    /// downward positive), in the file's order.
    pub(super) fn history(&self, receiver: &str) -> Result<Vec<(f64, f64)>> {
        let column = format!("{receiver}_m");
        let rows = self.table("receivers.csv", &["time_s", &column])?;
        Ok(rows.into_iter().map(|r| (r[0], r[1])).collect())
    }

    /// The peaks against speed from peaks.csv (a daf or fem speeds folder), in the file's order.
    pub(super) fn peaks(&self) -> Result<Vec<Peak>> {
        let rows = self.table("peaks.csv", &["speed", "max_downward", "max_upward"])?;
        Ok(rows
            .into_iter()
            .map(|r| Peak {
                speed: r[0],
                max_downward: r[1],
                max_upward: r[2],
            })
            .collect())
    }

    /// The columns `columns` of the CSV file `name` of the folder, as finite numbers, one row
    /// per line; at least one row.
    fn table(&self, name: &str, columns: &[&str]) -> Result<Vec<Vec<f64>>> {
        let path = self.path.join(name);
        if !path.is_file() {
            bail!(
                "folder {} has no {name}, which {} writes",
                self.path.display(),
                self.kind.describe()
            );
        }
        let file = limited::open(&path, limited::TABLE_FILE)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let within = || format!("in {}", path.display());
        let mut reader = csv::ReaderBuilder::new().from_reader(file);
        let header = reader
            .headers()
            .map_err(csv_error)
            .with_context(within)?
            .clone();
        let index: Vec<usize> = columns
            .iter()
            .map(|c| {
                header.iter().position(|h| h == *c).ok_or_else(|| {
                    let have: Vec<&str> = header.iter().collect();
                    anyhow!(
                        "{} has no column {c} (its columns: {})",
                        path.display(),
                        have.join(", ")
                    )
                })
            })
            .collect::<Result<_>>()?;
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.map_err(csv_error).with_context(within)?;
            let line = record.position().map_or(0, csv::Position::line);
            let row = index
                .iter()
                .map(|&i| {
                    let cell = record.get(i).unwrap_or("");
                    match cell.trim().parse::<f64>() {
                        Ok(v) if v.is_finite() => Ok(v),
                        _ => Err(anyhow!(
                            "{}: line {line}, column {}: \"{cell}\" is not a finite number",
                            path.display(),
                            &header[i]
                        )),
                    }
                })
                .collect::<Result<Vec<f64>>>()?;
            rows.push(row);
        }
        if rows.is_empty() {
            bail!("{} has no rows", path.display());
        }
        Ok(rows)
    }
}

/// An error when `summary` has `key` with a value of another type than `wanted` (`is` tells),
/// naming the key and the value as written (a missing key is the caller's message).
fn wrong_type(
    file: &Path,
    summary: &Value,
    key: &str,
    wanted: &str,
    is: impl Fn(&Value) -> bool,
) -> Result<()> {
    match summary.get(key) {
        Some(v) if !is(v) => {
            let kind = match v {
                Value::Null => "null",
                Value::Bool(_) => "true or false",
                Value::Number(_) => "a number",
                Value::String(_) => "text",
                Value::Array(_) => "a list",
                Value::Object(_) => "a table",
            };
            bail!(
                "{}: \"{key}\" = {v} is {kind}, not {wanted}: not a critvel daf or fem summary",
                file.display()
            )
        }
        _ => Ok(()),
    }
}
