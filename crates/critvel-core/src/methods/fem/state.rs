//! The evolving state of a run as bytes, for checkpoints: a run stopped at a step boundary and
//! continued from its saved state gives the same result bit for bit as one that never stopped.
//!
//! Only what a step changes is saved (displacements, velocities, clocks, the passage's
//! results so far); everything else is rebuilt from the run's description, which the caller
//! must check is the same (`critvel fem --resume` compares a fingerprint of the case).
//! Numbers are written little-endian, an f64 as its raw bits, a list as its length then its
//! items; [`StateReader`] checks lengths against the model it restores, so a state of another
//! model is an error, not a silent mix.

/// A state that cannot be read back: truncated, or not of this model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct StateError(pub String);

/// Writes a state.
#[derive(Debug, Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    /// An f64 as its raw bits (NaN payloads and signed zeros kept).
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// A list of f64: its length, then the numbers.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        self.bytes.reserve(8 * v.len());
        for &x in v {
            self.f64(x);
        }
    }

    /// A text: its length in bytes, then its UTF-8 bytes.
    pub fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.bytes.extend_from_slice(s.as_bytes());
    }

    /// The bytes written.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads a state written by [`StateWriter`], in the same order.
#[derive(Debug)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], StateError> {
        if self.bytes.len() < n {
            return Err(StateError(format!("the state ends inside {what}")));
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    pub fn u64(&mut self, what: &str) -> Result<u64, StateError> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    pub fn f64(&mut self, what: &str) -> Result<f64, StateError> {
        self.u64(what).map(f64::from_bits)
    }

    /// A list's length, which must be `expected` (the model's): an error naming `what`.
    pub fn count(&mut self, what: &str, expected: usize) -> Result<usize, StateError> {
        let n = self.u64(what)?;
        if n != expected as u64 {
            return Err(StateError(format!(
                "{what}: the state holds {n}, this run has {expected}"
            )));
        }
        Ok(expected)
    }

    /// A list of f64 of any length.
    pub fn f64s(&mut self, what: &str) -> Result<Vec<f64>, StateError> {
        let n = self.u64(what)?;
        if n > (self.bytes.len() / 8) as u64 {
            return Err(StateError(format!("the state ends inside {what}")));
        }
        (0..n).map(|_| self.f64(what)).collect()
    }

    /// A list of f64 into `out`, whose length it must have.
    pub fn f64s_into(&mut self, what: &str, out: &mut [f64]) -> Result<(), StateError> {
        self.count(what, out.len())?;
        for x in out {
            *x = self.f64(what)?;
        }
        Ok(())
    }

    pub fn str(&mut self, what: &str) -> Result<String, StateError> {
        let n = self.u64(what)?;
        if n > self.bytes.len() as u64 {
            return Err(StateError(format!("the state ends inside {what}")));
        }
        let b = self.take(n as usize, what)?;
        String::from_utf8(b.to_vec()).map_err(|_| StateError(format!("{what} is not UTF-8")))
    }

    /// Checks that everything was read.
    pub fn finish(self) -> Result<(), StateError> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err(StateError(format!(
                "{} bytes follow the end of the state",
                self.bytes.len()
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_texts_read_back_bit_for_bit_and_errors_name_the_item() {
        let mut w = StateWriter::new();
        w.u64(7);
        w.f64(-0.0);
        w.f64s(&[f64::NAN, 1e-300, f64::INFINITY]);
        w.str("surface/surface_000001.vtr");
        let bytes = w.into_bytes();
        let mut r = StateReader::new(&bytes);
        assert_eq!(r.u64("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap().to_bits(), (-0.0_f64).to_bits());
        let mut v = [0.0; 3];
        r.f64s_into("c", &mut v).unwrap();
        assert!(v[0].is_nan() && v[1] == 1e-300 && v[2] == f64::INFINITY);
        assert_eq!(r.str("d").unwrap(), "surface/surface_000001.vtr");
        r.finish().unwrap();
        let mut short = StateReader::new(&bytes[..20]);
        short.u64("a").unwrap();
        short.f64("b").unwrap();
        let e = short.f64s("the soil's displacements").unwrap_err();
        assert!(e.0.contains("the soil's displacements"), "{e}");
        let mut r = StateReader::new(&bytes[16..]);
        let e = r.f64s_into("rail", &mut [0.0; 2]).unwrap_err();
        assert!(e.0.contains("holds 3, this run has 2"), "{e}");
    }
}
