//! The railpads' resonance under impulse multiple time stepping: the linear stability of one
//! soil step of the scheme on a pad's two-mass model (Biesiadecki & Skeel 1993).

/// A railpad's two-mass model for the multi-rate resonance: the pad k_p (N/m) between the rail
/// node's mass m_r and its support's m_s (kg), the support held by its own spring k_s in the
/// soil (N/m, the slow force along the support's shape).
#[derive(Clone, Copy)]
pub(super) struct TwoMass {
    pub k_p: f64,
    pub m_r: f64,
    pub m_s: f64,
    pub k_s: f64,
}

impl TwoMass {
    /// Whether a soil step h (s) of the scheme, the slow kick -h k_s u_s / m_s and then the
    /// substeps of at most `rail_dt` (s) on the pad, is stable: the step's 4 x 4 matrix on
    /// (u_s, v_s, u_r, v_r) is symplectic (up to the masses' scaling), its characteristic
    /// polynomial palindromic, lambda^4 - c1 lambda^3 + c2 lambda^2 - c1 lambda + 1, and with
    /// z = lambda + 1/lambda the roots of z^2 - c1 z + c2 - 2 must be real and within [-2, 2]
    /// for every |lambda| to be 1.
    fn stable(&self, h: f64, rail_dt: f64) -> bool {
        // The rail is a beam: against its support it acts between its node's lumped mass and
        // a rail held still (its bending resisting); both bound it.
        let held = TwoMass {
            m_r: f64::INFINITY,
            ..*self
        };
        self.stable_once(h, rail_dt) && held.stable_once(h, rail_dt)
    }

    /// [`Self::stable`] for this m_r.
    fn stable_once(&self, h: f64, rail_dt: f64) -> bool {
        let m = (h / rail_dt).ceil().max(1.0) as usize;
        let dt = h / m as f64;
        let step = |x: [f64; 4]| {
            let [mut us, mut vs, mut ur, mut vr] = x;
            vs -= h * self.k_s * us / self.m_s;
            for _ in 0..m {
                let f = self.k_p * (ur - us);
                vs += dt * f / self.m_s;
                us += dt * vs;
                vr -= dt * f / self.m_r;
                ur += dt * vr;
            }
            [us, vs, ur, vr]
        };
        let mut a = [[0.0; 4]; 4];
        for c in 0..4 {
            let mut e = [0.0; 4];
            e[c] = 1.0;
            for (r, x) in step(e).into_iter().enumerate() {
                a[r][c] = x;
            }
        }
        let c1: f64 = (0..4).map(|i| a[i][i]).sum();
        let trace_a2: f64 = (0..4)
            .flat_map(|i| (0..4).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[j][i])
            .sum();
        let c2 = 0.5 * (c1 * c1 - trace_a2);
        let disc = c1 * c1 - 4.0 * (c2 - 2.0);
        if disc < -1e-9 {
            return false;
        }
        let root = disc.max(0.0).sqrt();
        [(c1 - root) / 2.0, (c1 + root) / 2.0]
            .iter()
            .all(|z| z.abs() <= 2.0 + 1e-9)
    }

    /// The longest stable soil step (s), at most `limit`. Two bounds:
    /// - the pad's mode on a rail held still, omega_1^2 = k_p / m_s, within the leapfrog limit
    ///   h omega_1 <= 2 at the soil's step: the soil's kick then reaches the support as it
    ///   would in a single-rate run. Beyond it the rail's modes that move a light support
    ///   resonate in narrow bands (undamped pads on single 1.7 kg nodes: unstable at
    ///   h omega_1 = 2.15 and 2.46, stable at 1.85, 2.0 and 2.3; docs/fem.md);
    /// - the impulse method's first band, which ends where the two-mass mode,
    ///   omega_p^2 = k_p (1/m_r + 1/m_s), turns half a period per step (h omega_p = pi) and
    ///   starts the lower the stiffer k_s (for a rail held still, where
    ///   h omega_p cot(h omega_p / 2) = (h omega_s)^2 / 2): found by bisection on
    ///   [`Self::stable`].
    pub(super) fn resonance_step(&self, limit: f64, rail_dt: f64) -> f64 {
        let omega_p = (self.k_p * (1.0 / self.m_r + 1.0 / self.m_s)).sqrt();
        let omega_1 = (self.k_p / self.m_s).sqrt();
        let high = limit
            .min(std::f64::consts::PI / omega_p * (1.0 - 1e-9))
            .min(2.0 / omega_1);
        if self.stable(high, rail_dt) {
            return high;
        }
        let (mut lo, mut hi) = (0.0, high);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if self.stable(mid, rail_dt) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}
