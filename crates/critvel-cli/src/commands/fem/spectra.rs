//! The receivers' amplitude spectra of `critvel fem` (thesis §6.7.1, fig. 6.15-6.16), with
//! `[fem.output] spectra = true`: every receiver's displacement history and, with
//! `velocities = true`, its velocity history through the single-sided amplitude spectrum of
//! [`AmplitudeSpectrum`] (no window, no detrending: docs/fem.md, "Spectra"), written as
//! spectra.csv and spectra.png/svg ([`super::figures::spectra`]).

use std::path::Path;

use anyhow::{anyhow, Result};
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::track_model::TrackModel;
use critvel_core::numerics::spectrum::AmplitudeSpectrum;

use super::figures;
use crate::output::csv_file::CsvFile;
use critvel_case::fem::FemCase;

/// The spectra of a run's receivers, from 0 Hz up to the case's highest frequency (or the
/// Nyquist frequency of the sampling, if lower).
pub(in crate::commands) struct Spectra {
    /// The samples of each history and their interval (s): the soil's step times
    /// `record_every`.
    pub samples: usize,
    pub interval: f64,
    /// The bin spacing 1 / (samples x interval) and the Nyquist frequency 1 / (2 interval)
    /// (Hz).
    pub frequency_step: f64,
    pub nyquist: f64,
    /// The frequencies written (Hz), from 0 in steps of `frequency_step`.
    pub frequencies: Vec<f64>,
    /// Per receiver, the amplitudes (m) of its displacement at `frequencies`.
    pub displacement: Vec<Vec<f64>>,
    /// Per receiver, the amplitudes (m/s) of its velocity; empty without velocities.
    pub velocity: Vec<Vec<f64>>,
}

impl Spectra {
    /// The spectra of `result`'s histories on `model` (its soil step), when the case asks for
    /// them.
    pub fn of(fem: &FemCase, model: &TrackModel, result: &PassageResult) -> Result<Option<Self>> {
        let Some(highest) = fem.run.spectra else {
            return Ok(None);
        };
        let interval = model.track.soil().time_step() * fem.run.record_every as f64;
        Self::new(interval, highest, &result.histories, &result.velocities).map(Some)
    }

    /// The spectra up to `highest` (Hz) of displacement `histories` (m) and `velocities`
    /// (m/s; empty or one per displacement history), all sampled every `interval` seconds.
    fn new(
        interval: f64,
        highest: f64,
        histories: &[Vec<f64>],
        velocities: &[Vec<f64>],
    ) -> Result<Self> {
        let samples = histories.first().map_or(0, Vec::len);
        let plan = AmplitudeSpectrum::new(samples, interval)
            .map_err(|e| anyhow!("the receivers' spectra: {e}"))?;
        // The bins up to the highest frequency asked for; a bin within 1e-9 of a bin spacing
        // above it (rounding of k df) is kept.
        let step = plan.frequency_step();
        let bins = plan
            .bins()
            .min((highest / step * (1.0 + 1e-9)).floor() as usize + 1);
        let amplitudes = |histories: &[Vec<f64>]| -> Vec<Vec<f64>> {
            histories
                .iter()
                .map(|h| {
                    let mut a = plan.amplitudes(h);
                    a.truncate(bins);
                    a
                })
                .collect()
        };
        Ok(Self {
            samples,
            interval,
            frequency_step: step,
            nyquist: plan.nyquist(),
            frequencies: (0..bins).map(|k| plan.frequency(k)).collect(),
            displacement: amplitudes(histories),
            velocity: amplitudes(velocities),
        })
    }

    /// The largest amplitude above 0 Hz (the mean left out) of `amplitudes` and its frequency
    /// (Hz); None when no bin lies above 0 Hz.
    pub fn peak(&self, amplitudes: &[f64]) -> Option<(f64, f64)> {
        amplitudes
            .iter()
            .enumerate()
            .skip(1)
            .fold(None, |best: Option<(usize, f64)>, (k, &a)| match best {
                Some((_, b)) if b >= a => best,
                _ => Some((k, a)),
            })
            .map(|(k, a)| (self.frequencies[k], a))
    }

    /// Writes spectra.csv and spectra.png/svg into `dir`.
    pub fn write(&self, fem: &FemCase, dir: &Path) -> Result<()> {
        let names: Vec<&str> = fem.run.receivers.iter().map(|(n, _)| n.as_str()).collect();
        self.csv(&names, &dir.join("spectra.csv"))?;
        figures::spectra(fem, self, dir)
    }

    /// `spectra.csv`, wide format as receivers.csv: the frequency (Hz), then one column
    /// `<name>_m` per receiver (the amplitude of its displacement, m) and, with velocities,
    /// one column `<name>_m_s` per receiver (the amplitude of its velocity, m/s).
    fn csv(&self, names: &[&str], path: &Path) -> Result<()> {
        let names = || names.iter();
        let header = std::iter::once("frequency_hz".to_string())
            .chain(names().map(|name| format!("{name}_m")))
            .chain(
                names()
                    .take(self.velocity.len())
                    .map(|name| format!("{name}_m_s")),
            );
        let mut csv = CsvFile::create(path, header)?;
        for (k, f) in self.frequencies.iter().enumerate() {
            let row = std::iter::once(format!("{f:.6}")).chain(
                self.displacement
                    .iter()
                    .chain(&self.velocity)
                    .map(|a| format!("{:.6e}", a[k])),
            );
            csv.row(row)?;
        }
        csv.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_pure_sine_receiver_peaks_at_its_frequency_and_amplitude_in_spectra_csv() {
        // A receiver moving as 0.1 mm sin(2 pi 12 Hz t) (velocity 2 pi 12 Hz x 0.1 mm cos),
        // sampled every 1 ms for 2 s: 24 whole periods, 0.5 Hz bins.
        let (a, f, dt, n) = (1e-4, 12.0, 1e-3, 2000);
        let t = |i: usize| i as f64 * dt;
        let u: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f * t(i)).sin()).collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 2.0 * PI * f * a * (2.0 * PI * f * t(i)).cos())
            .collect();
        let spectra = Spectra::new(dt, 50.0, &[u], &[v]).unwrap();
        assert_eq!(spectra.frequencies.len(), 101, "0 to 50 Hz in 0.5 Hz");
        let dir = std::env::temp_dir().join(format!("critvel-spectra-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("spectra.csv");
        spectra.csv(&["sine"], &path).unwrap();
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
        assert_eq!(
            spectra.peak(&spectra.displacement[0]),
            Some((f, spectra.displacement[0][24]))
        );
    }
}
