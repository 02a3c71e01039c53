//! CSV tables, written with `csv::Writer`: a field is quoted only where it needs it (a comma, a
//! quote, a line break), a quote inside a quoted field is doubled, and every line ends in "\n".
//! Numbers are formatted by the caller and written as text, so each table keeps its own format.

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::finite::{non_finite_text, NumericalFailure};

/// A CSV file being written: a header row, then [`CsvFile::row`] per record, all of the same
/// length, then [`CsvFile::finish`]. Every field of a numeric column (all but those named by
/// [`CsvFile::text_columns`]) that reads as NaN or an infinity is refused: the row is not
/// written and the error is a [`NumericalFailure`] naming the file, the column and the row.
pub struct CsvFile {
    writer: csv::Writer<File>,
    /// The file, for errors.
    path: PathBuf,
    /// The header, for errors.
    columns: Vec<String>,
    /// Per column, whether it holds text (not checked for non-finite numbers).
    text: Vec<bool>,
    /// Data rows written so far.
    rows: usize,
}

impl CsvFile {
    /// Creates (or truncates) the file at `path` and writes the header row.
    pub fn create<I, T>(path: &Path, header: I) -> Result<Self>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let mut writer = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_path(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        let columns: Vec<String> = header
            .into_iter()
            .map(|c| String::from_utf8_lossy(c.as_ref()).into_owned())
            .collect();
        writer
            .write_record(&columns)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
            text: vec![false; columns.len()],
            columns,
            rows: 0,
        })
    }

    /// Marks the columns named `names` as text: their fields are written as they are (a site
    /// or track name may read "NaN").
    pub fn text_columns(mut self, names: &[&str]) -> Self {
        for (column, text) in self.columns.iter().zip(&mut self.text) {
            *text |= names.contains(&column.as_str());
        }
        self
    }

    /// Writes one record (as many fields as the header).
    pub fn row<I, T>(&mut self, fields: I) -> Result<()>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let fields: Vec<T> = fields.into_iter().collect();
        self.rows += 1;
        for (i, field) in fields.iter().enumerate() {
            let field = field.as_ref();
            if !self.text.get(i).copied().unwrap_or(false) && non_finite_text(field) {
                return Err(NumericalFailure(format!(
                    "{}: column {}, row {}: {}",
                    // The file's name: its folder is the run's temporary one, removed now.
                    self.path
                        .file_name()
                        .map_or(self.path.display().to_string(), |n| {
                            n.to_string_lossy().into_owned()
                        }),
                    self.columns.get(i).map_or("?", String::as_str),
                    self.rows,
                    String::from_utf8_lossy(field)
                ))
                .into());
            }
        }
        self.writer
            .write_record(&fields)
            .with_context(|| format!("cannot write {}", self.path.display()))
    }

    /// Flushes the rest of the table to the file.
    pub fn finish(mut self) -> Result<()> {
        self.writer
            .flush()
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
}

/// A number as the plain tables write it (the shortest decimal that reads back as the same
/// number, no exponent: `0.5`, `0.0000001`), or an empty cell for `None` (a NaN it would
/// write as `NaN`, which [`CsvFile::row`] refuses).
pub fn cell(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_only_fields_that_need_it_and_ends_lines_in_newline() {
        let dir = std::env::temp_dir().join(format!("critvel-csv-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let mut csv =
            CsvFile::create(&path, ["time_s", "a,b_m", "say \"hi\"_m", "two\nlines"]).unwrap();
        csv.row([
            cell(Some(0.5)),
            cell(None),
            cell(Some(1e-7)),
            "x".to_string(),
        ])
        .unwrap();
        csv.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            text,
            "time_s,\"a,b_m\",\"say \"\"hi\"\"_m\",\"two\nlines\"\n0.5,,0.0000001,x\n"
        );
    }

    #[test]
    fn refuses_a_non_finite_number_naming_the_file_column_and_row_but_not_in_text_columns() {
        let dir = std::env::temp_dir().join(format!("critvel-csv-nan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let mut csv = CsvFile::create(&path, ["site_id", "speed", "daf"])
            .unwrap()
            .text_columns(&["site_id"]);
        csv.row(["NaN".to_string(), cell(Some(1.0)), cell(None)])
            .unwrap();
        let e = csv
            .row(["a".to_string(), "2".to_string(), format!("{:.5}", f64::NAN)])
            .unwrap_err();
        let inf = csv
            .row(["b".to_string(), cell(Some(f64::INFINITY)), String::new()])
            .unwrap_err();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(e.downcast_ref::<NumericalFailure>().is_some());
        let e = e.to_string();
        assert!(e.contains("t.csv: column daf, row 2: NaN"), "{e}");
        assert!(
            inf.to_string().contains("column speed, row 3: inf"),
            "{inf}"
        );
    }
}
