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
    use std::f64::consts::PI;

    #[test]
    fn a_pure_sine_receiver_peaks_at_its_frequency_and_amplitude_in_spectra_csv() {
        // A receiver moving as 0.1 mm sin(2 pi 12 Hz t) (velocity 2 pi 12 Hz x 0.1 mm cos),
        // sampled every 1 ms for 2 s: 24 whole periods, 0.5 Hz bins (the spectra themselves
        // are tested in the core, `methods::fem::spectra`: here the file).
        let (a, f, dt, n) = (1e-4, 12.0, 1e-3, 2000);
        let t = |i: usize| i as f64 * dt;
        let u: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f * t(i)).sin()).collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 2.0 * PI * f * a * (2.0 * PI * f * t(i)).cos())
            .collect();
        let spectra = ReceiverSpectra::new(dt, 50.0, &[u], &[v]).unwrap();
        assert_eq!(spectra.frequencies.len(), 101, "0 to 50 Hz in 0.5 Hz");
        let dir = std::env::temp_dir().join(format!("critvel-spectra-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("spectra.csv");
        csv(&spectra, &["sine"], &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("frequency_hz,sine_m,sine_m_s"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.last().unwrap()[0], 50.0);
        for (column, amplitude) in [(1, a), (2, 2.0 * PI * f * a)] {
            let top = rows
                .iter()
                .max_by(|p, q| p[column].total_cmp(&q[column]))
                .unwrap();
            assert_eq!(top[0], f, "column {column} peaks at {} Hz", top[0]);
            // The CSV's 7 significant digits; the FFT itself is exact to 1e-12 here.
            assert!(
                (top[column] / amplitude - 1.0).abs() < 1e-6,
                "column {column}: {} against {amplitude}",
                top[column]
            );
        }
    }
}
