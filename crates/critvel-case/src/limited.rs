//! Input files read with a size limit: an endless or enormous file (`/dev/zero`, a path to the
//! wrong file) is an error naming the file and the limit, not an exhausted memory.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest case file read (bytes): a case file is a page of keys.
pub const CASE_FILE: u64 = 16 << 20;

/// The largest sites or profiles file read (bytes): about eight times a 100 000-site line of
/// five layers each.
pub const TABLE_FILE: u64 = 256 << 20;

/// A reader that fails once more than `limit` bytes have come through it.
pub struct Limited<R> {
    inner: R,
    left: u64,
    limit: u64,
}

impl<R: Read> Read for Limited<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        // One byte beyond the limit is enough to tell a file that is too large.
        let room = buf
            .len()
            .min(usize::try_from(self.left + 1).unwrap_or(usize::MAX));
        let n = self.inner.read(&mut buf[..room])?;
        if n as u64 > self.left {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "the file is larger than {} MiB, more than any input of this kind needs",
                    self.limit >> 20
                ),
            ));
        }
        self.left -= n as u64;
        Ok(n)
    }
}

/// Opens `path` for reading at most `limit` bytes.
pub fn open(path: &Path, limit: u64) -> io::Result<Limited<File>> {
    Ok(Limited {
        inner: File::open(path)?,
        left: limit,
        limit,
    })
}

/// The whole text of `path`, at most `limit` bytes.
pub fn read_to_string(path: &Path, limit: u64) -> io::Result<String> {
    let mut text = String::new();
    open(path, limit)?.read_to_string(&mut text)?;
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reading_stops_one_byte_past_the_limit() {
        let mut r = Limited {
            inner: io::repeat(b'x'),
            left: 10,
            limit: 10,
        };
        let mut out = Vec::new();
        let err = r.read_to_end(&mut out).unwrap_err();
        assert!(err.to_string().contains("larger than 0 MiB"), "{err}");
        assert!(out.len() <= 10, "{}", out.len());
        let mut ok = Limited {
            inner: &b"0123456789"[..],
            left: 10,
            limit: 10,
        };
        let mut text = String::new();
        ok.read_to_string(&mut text).unwrap();
        assert_eq!(text, "0123456789");
    }
}
