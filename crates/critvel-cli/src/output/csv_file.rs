//! CSV tables, written with `csv::Writer`: a field is quoted only where it needs it (a comma, a
//! quote, a line break), a quote inside a quoted field is doubled, and every line ends in "\n".
//! Numbers are formatted by the caller and written as text, so each table keeps its own format.

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A CSV file being written: a header row, then [`CsvFile::row`] per record, all of the same
/// length, then [`CsvFile::finish`].
pub struct CsvFile {
    writer: csv::Writer<File>,
    /// The file, for errors.
    path: PathBuf,
}

impl CsvFile {
    /// Creates (or truncates) the file at `path` and writes the header row.
    pub fn create<I, T>(path: &Path, header: I) -> Result<Self>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        let writer = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_path(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        let mut file = Self {
            writer,
            path: path.to_path_buf(),
        };
        file.row(header)?;
        Ok(file)
    }

    /// Writes one record (as many fields as the header).
    pub fn row<I, T>(&mut self, fields: I) -> Result<()>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        self.writer
            .write_record(fields)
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
/// number, no exponent: `0.5`, `0.0000001`, `NaN`), or an empty cell for `None`.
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
}
