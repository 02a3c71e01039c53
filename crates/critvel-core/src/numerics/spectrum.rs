//! The single-sided amplitude spectrum of a uniformly sampled real history: the frequency
//! plots of the receivers' displacement and velocity (thesis §6.7.1, fig. 6.15-6.16: "Fourier
//! transform was applied ... the values of the signals were then plotted in absolute values
//! against the frequency").
//!
//! For N samples x_n at the interval dt, X_k = sum_n x_n exp(-2 pi i k n / N) (the discrete
//! Fourier transform, no window, no detrending) at the frequencies f_k = k / (N dt),
//! k = 0 .. N / 2 (rounded down), and
//!
//! ```text
//! A_0 = |X_0| / N,   A_k = 2 |X_k| / N (0 < k < N / 2),   A_{N/2} = |X_{N/2}| / N (N even)
//! ```
//!
//! so that a sine of amplitude A whose record holds a whole number of periods peaks at A at its
//! frequency, and a constant c gives A_0 = |c|. Between the bins the peak of a sine falls to
//! no less than 2 A / pi (0.64 A, half a bin off: the rectangular window's scalloping). The
//! units are those of the history (m, m/s). For a transient such as a train passage the
//! magnitude of its Fourier transform is |X(f_k)| = dt |X_k| = A_k N dt / 2 (k > 0): the
//! amplitudes scale with 1 / (N dt), the record's length (docs/fem.md, "Spectra").

use std::sync::Arc;

use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use crate::error::{positive, ParameterError};

/// The amplitude spectrum of histories of one length and sampling interval: one FFT plan for
/// all of them.
pub struct AmplitudeSpectrum {
    samples: usize,
    interval: f64,
    fft: Arc<dyn Fft<f64>>,
}

impl AmplitudeSpectrum {
    /// The spectrum of histories of `samples` values (>= 1) taken every `interval` seconds
    /// (finite, > 0).
    pub fn new(samples: usize, interval: f64) -> Result<Self, ParameterError> {
        positive("sampling interval", interval)?;
        if samples == 0 {
            return Err(ParameterError::new(
                "samples",
                0.0,
                "a spectrum needs at least one sample",
            ));
        }
        Ok(Self {
            samples,
            interval,
            fft: FftPlanner::new().plan_fft_forward(samples),
        })
    }

    /// The bin spacing 1 / (N dt) (Hz).
    pub fn frequency_step(&self) -> f64 {
        1.0 / (self.samples as f64 * self.interval)
    }

    /// The Nyquist frequency 1 / (2 dt) (Hz): the highest a sampled history holds.
    pub fn nyquist(&self) -> f64 {
        0.5 / self.interval
    }

    /// The bins k = 0 .. N / 2: N / 2 + 1 (N rounded down to even, then halved).
    pub fn bins(&self) -> usize {
        self.samples / 2 + 1
    }

    /// The frequency f_k = k / (N dt) of bin `k` (Hz).
    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.frequency_step()
    }

    /// The single-sided amplitudes A_k of `history` (the module's formula, in the history's
    /// unit), one per bin.
    ///
    /// # Panics
    /// If `history` does not hold the `samples` values this spectrum was made for.
    pub fn amplitudes(&self, history: &[f64]) -> Vec<f64> {
        assert_eq!(
            history.len(),
            self.samples,
            "the history's length is not the spectrum's"
        );
        let n = self.samples;
        let mut x: Vec<Complex64> = history.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        self.fft.process(&mut x);
        (0..self.bins())
            .map(|k| {
                let once = k == 0 || 2 * k == n;
                x[k].norm() * if once { 1.0 } else { 2.0 } / n as f64
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sampled(n: usize, dt: f64, f: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..n).map(|i| f(i as f64 * dt)).collect()
    }

    /// The largest bin (index, amplitude), the mean excluded.
    fn peak(a: &[f64]) -> (usize, f64) {
        a.iter()
            .enumerate()
            .skip(1)
            .fold((0, 0.0), |b, (k, &v)| if v > b.1 { (k, v) } else { b })
    }

    #[test]
    fn a_sine_of_whole_periods_peaks_at_its_amplitude_and_frequency() {
        // 2.5 mm at 7.5 Hz sampled at 1 kHz for 2 s: 15 whole periods, bin 15 of 0.5 Hz.
        let (n, dt, a, f) = (2000, 1e-3, 2.5e-3, 7.5);
        let s = AmplitudeSpectrum::new(n, dt).unwrap();
        assert_eq!(s.frequency_step(), 0.5);
        assert_eq!(s.bins(), 1001);
        let amp = s.amplitudes(&sampled(n, dt, |t| a * (2.0 * PI * f * t + 0.3).sin()));
        let (k, top) = peak(&amp);
        assert_eq!(s.frequency(k), f);
        // Exact but for rounding: an FFT of 2000 points loses about 1e-13 of the peak.
        assert!((top / a - 1.0).abs() < 1e-12, "{top} against {a}");
        // No leakage elsewhere: every other bin is rounding.
        let rest = amp.iter().enumerate().filter(|&(i, _)| i != k);
        assert!(rest.map(|(_, &v)| v).fold(0.0, f64::max) < 1e-12 * a);
    }

    #[test]
    fn the_mean_and_the_nyquist_bin_are_counted_once() {
        let (n, dt) = (64, 0.01);
        let s = AmplitudeSpectrum::new(n, dt).unwrap();
        assert_eq!(s.nyquist(), 50.0);
        // c + b cos(pi n): the mean c and a cosine at the Nyquist frequency, amplitude b.
        let x: Vec<f64> = (0..n).map(|i| 0.7 - 0.2 * (PI * i as f64).cos()).collect();
        let amp = s.amplitudes(&x);
        assert!((amp[0] - 0.7).abs() < 1e-14 && (amp[n / 2] - 0.2).abs() < 1e-14);
        assert!(amp[1..n / 2].iter().all(|&v| v < 1e-14));
        // An odd count has no Nyquist bin: k runs to (n - 1) / 2.
        assert_eq!(AmplitudeSpectrum::new(65, dt).unwrap().bins(), 33);
    }

    #[test]
    fn a_sine_between_the_bins_peaks_within_half_a_bin_and_above_two_over_pi() {
        // 10.25 Hz on 0.5 Hz bins: half a bin off, the worst case of the rectangular window.
        let (n, dt, a, f) = (2000, 1e-3, 1.0, 10.25);
        let s = AmplitudeSpectrum::new(n, dt).unwrap();
        let (k, top) = peak(&s.amplitudes(&sampled(n, dt, |t| a * (2.0 * PI * f * t).sin())));
        assert!((s.frequency(k) - f).abs() <= 0.5 * s.frequency_step());
        assert!(
            top >= 2.0 / PI * a * 0.99 && top <= a,
            "{top}: between 2/pi and 1"
        );
    }

    #[test]
    fn bad_sampling_is_refused_naming_it() {
        let e = AmplitudeSpectrum::new(10, 0.0).err().unwrap();
        assert_eq!(e.name, "sampling interval");
        let e = AmplitudeSpectrum::new(0, 0.1).err().unwrap();
        assert_eq!(e.name, "samples");
    }
}
