//! The receivers' amplitude spectra of `critvel fem` with `[fem.output] spectra = true`
//! (computed by the core's [`ReceiverSpectra`]), written as spectra.csv and spectra.png/svg
//! ([`super::figures::spectra`]).

use std::path::Path;

use anyhow::{Context, Result};
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::spectra::ReceiverSpectra;
use critvel_core::methods::fem::track_model::TrackModel;

use super::figures;
use crate::output::csv_file::CsvFile;
use critvel_case::fem::FemCase;

/// The spectra of `result`'s histories on `model` (sampled every `record_every` soil steps),
/// up to `[fem.output]`'s highest frequency, when the case asks for them.
pub(super) fn of(
    fem: &FemCase,
    model: &TrackModel,
    result: &PassageResult,
) -> Result<Option<ReceiverSpectra>> {
    let Some(highest) = fem.run.spectra else {
        return Ok(None);
    };
    let interval = model.track.soil().time_step() * fem.run.record_every as f64;
    ReceiverSpectra::new(interval, highest, &result.histories, &result.velocities)
        .context("the receivers' spectra")
        .map(Some)
}

/// Writes spectra.csv and spectra.png/svg into `dir`.
pub(super) fn write(spectra: &ReceiverSpectra, fem: &FemCase, dir: &Path) -> Result<()> {
    let names: Vec<&str> = fem.run.receivers.iter().map(|(n, _)| n.as_str()).collect();
    csv(spectra, &names, &dir.join("spectra.csv"))?;
    figures::spectra(fem, spectra, dir)
}

/// `spectra.csv`, wide format as receivers.csv: the frequency (Hz), then one column
/// `<name>_m` per receiver (the amplitude of its displacement, m) and, with velocities,
/// one column `<name>_m_s` per receiver (the amplitude of its velocity, m/s).
fn csv(spectra: &ReceiverSpectra, names: &[&str], path: &Path) -> Result<()> {
    let names = || names.iter();
    let header = std::iter::once("frequency_hz".to_string())
        .chain(names().map(|name| format!("{name}_m")))
        .chain(
            names()
                .take(spectra.velocity.len())
                .map(|name| format!("{name}_m_s")),
        );
    let mut csv = CsvFile::create(path, header)?;
    for (k, f) in spectra.frequencies.iter().enumerate() {
        let row = std::iter::once(format!("{f:.6}")).chain(
            spectra
                .displacement
                .iter()
                .chain(&spectra.velocity)
                .map(|a| format!("{:.6e}", a[k])),
        );
        csv.row(row)?;
    }
    csv.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectra_csv_has_a_column_per_receiver_and_quantity_to_seven_digits() {
        // The spectra themselves are tested in the core (`methods::fem::spectra`, a pure sine
        // to 1e-12); here the file: the header, the frequencies and the amplitudes as written.
        let spectra = ReceiverSpectra {
            samples: 4,
            interval: 0.5,
            frequency_step: 0.5,
            nyquist: 1.0,
            frequencies: vec![0.0, 0.5, 1.0],
            displacement: vec![vec![1.0e-4, 2.345_678_9e-4, 0.0]],
            velocity: vec![vec![3.0e-3, 1.0e-3, 7.0e-5]],
        };
        let dir = std::env::temp_dir().join(format!("critvel-spectra-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("spectra.csv");
        csv(&spectra, &["sine"], &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(
            text,
            "frequency_hz,sine_m,sine_m_s\n\
             0.000000,1.000000e-4,3.000000e-3\n\
             0.500000,2.345679e-4,1.000000e-3\n\
             1.000000,0.000000e0,7.000000e-5\n"
        );
    }
}
