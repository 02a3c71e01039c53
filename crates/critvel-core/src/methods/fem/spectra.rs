//! The receivers' amplitude spectra of a passage (thesis §6.7.1, fig. 6.15-6.16): every
//! receiver's displacement history and, when recorded, its velocity history through the
//! single-sided amplitude spectrum of [`AmplitudeSpectrum`] (no window, no detrending:
//! docs/fem.md, "Spectra"), from 0 Hz up to a highest frequency (or the Nyquist frequency of
//! the sampling, if lower).

use crate::error::ParameterError;
use crate::numerics::spectrum::AmplitudeSpectrum;

/// The spectra of a run's receivers.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceiverSpectra {
    /// The samples of each history and their interval (s).
    pub samples: usize,
    pub interval: f64,
    /// The bin spacing 1 / (samples x interval) and the Nyquist frequency 1 / (2 interval)
    /// (Hz).
    pub frequency_step: f64,
    pub nyquist: f64,
    /// The frequencies (Hz), from 0 in steps of `frequency_step`.
    pub frequencies: Vec<f64>,
    /// Per receiver, the amplitudes (m) of its displacement at `frequencies`.
    pub displacement: Vec<Vec<f64>>,
    /// Per receiver, the amplitudes (m/s) of its velocity; empty without velocities.
    pub velocity: Vec<Vec<f64>>,
}

impl ReceiverSpectra {
    /// The spectra up to `highest` (Hz) of displacement `histories` (m) and `velocities`
    /// (m/s; empty or one per displacement history), all sampled every `interval` seconds.
    pub fn new(
        interval: f64,
        highest: f64,
        histories: &[Vec<f64>],
        velocities: &[Vec<f64>],
    ) -> Result<Self, ParameterError> {
        let samples = histories.first().map_or(0, Vec::len);
        let plan = AmplitudeSpectrum::new(samples, interval)?;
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_pure_sine_peaks_at_its_frequency_and_amplitude() {
        // A receiver moving as 0.1 mm sin(2 pi 12 Hz t) (velocity 2 pi 12 Hz x 0.1 mm cos),
        // sampled every 1 ms for 2 s: 24 whole periods, 0.5 Hz bins, so the sine falls on a bin
        // and the single-sided amplitude is exact to rounding.
        let (a, f, dt, n) = (1e-4, 12.0, 1e-3, 2000);
        let t = |i: usize| i as f64 * dt;
        let u: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f * t(i)).sin()).collect();
        let v: Vec<f64> = (0..n)
            .map(|i| 2.0 * PI * f * a * (2.0 * PI * f * t(i)).cos())
            .collect();
        let s = ReceiverSpectra::new(dt, 50.0, &[u], &[v]).unwrap();
        assert_eq!(s.frequencies.len(), 101, "0 to 50 Hz in 0.5 Hz");
        assert_eq!(s.frequencies[100], 50.0);
        for (amplitudes, want) in [(&s.displacement[0], a), (&s.velocity[0], 2.0 * PI * f * a)] {
            let (at, peak) = s.peak(amplitudes).unwrap();
            assert_eq!(at, f);
            assert!((peak / want - 1.0).abs() < 1e-12, "{peak} against {want}");
        }
    }
}
