//! Constant axle loads moving at speed c along an infinite, x-invariant track (thesis §5.2,
//! eq. 5.7 with Omega = 0): the rail displacement in the frame moving with the train, by an
//! inverse FFT over the wavenumber k1.
//!
//! Conventions: the spatial transform is f(k1) = int f(x) e^{+i k1 x} dx and the track's
//! receptance H(k1, omega) is the displacement per unit force e^{i omega t} (a viscous damper
//! c adds i omega c to the stiffness). A load P moving as delta(x - c t + d) (d behind the front) has the transform
//! P e^{i k1 (c t - d)}, i.e. it drives each wavenumber at omega = k1 c (the thesis writes
//! omega = -k1 c with the opposite sign of the transform). In the moving frame xi = x - c t,
//!
//! u(xi) = (1 / 2 pi) int H(k1, k1 c) sum_j P_j e^{-i k1 d_j} e^{-i k1 xi} dk1,
//!
//! evaluated on n wavenumbers spaced dk ([`WavenumberGrid`]), which gives u on n points spaced
//! 2 pi / (n dk) over a periodic window of length 2 pi / dk: the window must be much longer than
//! the train plus the decay length of the response. The solver is internal to
//! [`crate::methods::semi_analytical`], which reports its results; the grid is public.

use num_complex::Complex64 as C64;
use rustfft::FftPlanner;

/// The discrete wavenumbers of the inverse FFT: `n` (a power of two) bins spaced `dk` (rad/m),
/// i.e. a periodic window of length 2 pi / dk in the moving frame sampled every
/// 2 pi / (n dk) m, up to the largest wavenumber n dk / 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavenumberGrid {
    /// Number of bins, a power of two (>= 4).
    pub n: usize,
    /// Bin spacing (rad/m).
    pub dk: f64,
}

impl WavenumberGrid {
    /// The wavenumbers (rad/m) at which the receptance is needed, bins 0..=n/2. Bin 0 is taken
    /// at dk / (2 e) instead of 0: the receptance of a track on a half-space grows like
    /// ln(1 / |k1|) as k1 -> 0 (the static k_eq vanishes), and for H = A + B ln |k1| the value
    /// at dk / (2 e) is exactly the mean of H over the bin [-dk/2, dk/2]; a bounded H changes
    /// by O(dk^2) there.
    pub(crate) fn nonnegative_wavenumbers(&self) -> Vec<f64> {
        (0..=self.n / 2)
            .map(|j| {
                if j == 0 {
                    self.dk / (2.0 * std::f64::consts::E)
                } else {
                    j as f64 * self.dk
                }
            })
            .collect()
    }

    /// Length of the periodic window (m), 2 pi / dk.
    pub fn window_length(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.dk
    }

    /// Largest wavenumber (rad/m), n dk / 2.
    pub fn max_wavenumber(&self) -> f64 {
        0.5 * self.n as f64 * self.dk
    }

    /// Spacing of the output points in the moving frame (m), 2 pi / (n dk).
    pub fn spacing(&self) -> f64 {
        self.window_length() / self.n as f64
    }
}

/// The rail displacement in the moving frame: `xi[m]` (m, xi = x - c t, negative behind the
/// front) and `displacement[m]` (m, downward positive), ascending in xi.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MovingFrameResponse {
    /// Positions relative to the train front (m).
    pub(crate) xi: Vec<f64>,
    /// Displacement (m).
    pub(crate) displacement: Vec<f64>,
}

/// The response to `loads` (position behind the front, m; load, N) moving along a track whose
/// receptance at the moving load's frequency, H(k1, k1 c) (m/N per m, see the module docs),
/// is `receptance[j]` at `grid.nonnegative_wavenumbers()[j]`; the negative wavenumbers follow
/// from H(-k1, -omega) = conj H(k1, omega), so the displacement is real by construction.
pub(crate) fn moving_frame_response(
    receptance: &[C64],
    loads: &[(f64, f64)],
    grid: WavenumberGrid,
) -> MovingFrameResponse {
    let (n, dk) = (grid.n, grid.dk);
    assert_eq!(
        receptance.len(),
        n / 2 + 1,
        "one receptance per bin 0..=n/2"
    );
    let mut spectrum = vec![C64::new(0.0, 0.0); n];
    for (j, h) in receptance.iter().enumerate() {
        let k = j as f64 * dk;
        let forcing: C64 = loads.iter().map(|&(d, p)| C64::from_polar(p, -k * d)).sum();
        let x = h * forcing;
        if j == 0 || j == n / 2 {
            // The mean and the Nyquist bin of a real signal are real.
            spectrum[j] = C64::new(x.re, 0.0);
        } else {
            spectrum[j] = x;
            spectrum[n - j] = x.conj();
        }
    }
    FftPlanner::new().plan_fft_forward(n).process(&mut spectrum);
    let dxi = grid.spacing();
    let scale = dk / (2.0 * std::f64::consts::PI);
    // FFT order to ascending xi: indices n/2..n are the negative positions.
    let order = (n / 2..n).chain(0..n / 2);
    let (xi, displacement) = order
        .map(|m| {
            let x = signed_index(m, n) * dxi;
            (x, spectrum[m].re * scale)
        })
        .unzip();
    MovingFrameResponse { xi, displacement }
}

/// The signed frequency index of FFT slot `j` of `n`: j below n/2, j - n from n/2 on.
fn signed_index(j: usize, n: usize) -> f64 {
    if j < n / 2 {
        j as f64
    } else {
        j as f64 - n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::{winkler_critical_speed, winkler_undamped_daf};

    const EI: f64 = 12.9e6;
    const MASS: f64 = 610.0;
    const KW: f64 = 40e6;

    fn winkler(k: f64, omega: f64) -> C64 {
        C64::new(1.0, 0.0) / C64::new(EI * k.powi(4) + KW - MASS * omega * omega, 0.0)
    }

    fn response(loads: &[(f64, f64)], speed: f64, grid: WavenumberGrid) -> MovingFrameResponse {
        let h: Vec<C64> = grid
            .nonnegative_wavenumbers()
            .iter()
            .map(|&k| winkler(k, k * speed))
            .collect();
        moving_frame_response(&h, loads, grid)
    }

    fn peak(speed: f64) -> f64 {
        let grid = WavenumberGrid {
            n: 1 << 14,
            dk: 0.01,
        };
        let r = response(&[(0.0, 100e3)], speed, grid);
        r.displacement.iter().fold(0.0_f64, |a, &b| a.max(b))
    }

    #[test]
    fn quasi_static_peak_is_the_winkler_beam_deflection() {
        // Static beam on elastic foundation: w_max = P / (8 EI beta^3), beta = (k / 4EI)^(1/4).
        let beta = (KW / (4.0 * EI)).powf(0.25);
        let exact = 100e3 / (8.0 * EI * beta.powi(3));
        let w = peak(1e-3);
        assert!((w / exact - 1.0).abs() < 1e-3, "{w} vs {exact}");
    }

    #[test]
    fn undamped_dynamic_amplification_matches_the_closed_form() {
        let c_cr = winkler_critical_speed(KW, EI, MASS);
        let stat = peak(1e-3);
        for a in [0.5, 0.9] {
            let daf = peak(a * c_cr) / stat;
            let exact = winkler_undamped_daf(a);
            assert!(
                (daf / exact - 1.0).abs() < 0.01,
                "a = {a}: {daf} vs {exact}"
            );
        }
    }

    #[test]
    fn two_loads_superpose_and_sit_where_they_act() {
        // dk = 2 pi / 256 m: the grid step in xi is 256 / 8192 = 1/32 m, so 10 m is on the grid.
        let grid = WavenumberGrid {
            n: 1 << 13,
            dk: 2.0 * std::f64::consts::PI / 256.0,
        };
        let one = response(&[(0.0, 100e3)], 20.0, grid);
        let loads = [(0.0, 100e3), (10.0, 100e3)];
        let two = response(&loads, 20.0, grid);
        let at = |r: &MovingFrameResponse, x: f64| {
            let i = r.xi.iter().position(|&v| (v - x).abs() < 1e-9).unwrap();
            r.displacement[i]
        };
        // The second load acts 10 m behind the front: the response there is as large as at the
        // front; at the front it adds the single load's response 10 m ahead of it.
        let scale = at(&one, 0.0);
        assert!((at(&two, -10.0) - at(&two, 0.0)).abs() < 0.02 * scale);
        let superposed = at(&one, 0.0) + at(&one, 10.0);
        assert!((at(&two, 0.0) - superposed).abs() < 1e-9 * scale);
    }
}
