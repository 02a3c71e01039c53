//! The rail of the 3D model: an Euler-Bernoulli beam along x (thesis §6.2: "up to 500 Hz the
//! rail can be modelled as a Euler-Bernoulli beam") of equal elements, two DOFs per node
//! (deflection w, downward positive, and rotation theta = dw/dx), Hermite cubic shape
//! functions (eq. 6.13-6.16), HRZ-lumped mass (m h / 2 and m h^3 / 78 per node), integrated by
//! central differences with its own step (the rail is much stiffer than the soil it rests on:
//! the multi-rate scheme of the coupled model subcycles it).
//!
//! Supports: a distributed Winkler bed of stiffness k and viscous damping c (N/m and N s/m per
//! m), lumped to k h and c h per node, for the beam-on-elastic-foundation check; the coupled
//! model attaches railpads to sleepers instead (their springs enter the stable step through
//! `RailBeam::support_nodes`). Moving point loads are distributed to
//! the nodes of the element they stand on by the Hermite shape functions.

use super::state::{StateError, StateReader, StateWriter};
use crate::error::{non_negative, positive, ParameterError};
use crate::numerics::symmetric_eigen::largest_generalized_eigenvalue_bound;

/// A rail beam on a Winkler bed.
#[derive(Debug, Clone, PartialEq)]
pub struct RailBeam {
    /// Element length (m).
    h: f64,
    /// Bending stiffness EI (N m2) and mass per length (kg/m).
    ei: f64,
    mass: f64,
    /// Winkler bed per node (N/m, N s/m).
    k_node: f64,
    c_node: f64,
    w: Vec<f64>,
    th: Vec<f64>,
    vw: Vec<f64>,
    vth: Vec<f64>,
    dt: f64,
    stable: f64,
    time: f64,
    /// Scratch: nodal forces (w, theta) of a step.
    fw: Vec<f64>,
    ft: Vec<f64>,
}

impl RailBeam {
    /// A beam of `elements` elements of length `h` (m) starting at x = 0, bending stiffness
    /// `ei` (N m2), `mass` (kg/m), on a bed `k` (N/m per m) with damping `c` (N s/m per m), time
    /// step `safety` times the stable step.
    pub fn new(
        elements: usize,
        h: f64,
        ei: f64,
        mass: f64,
        k: f64,
        c: f64,
        safety: f64,
    ) -> Result<Self, ParameterError> {
        positive("element_length", h)?;
        positive("rail_bending_stiffness", ei)?;
        positive("rail_mass", mass)?;
        non_negative("foundation_stiffness", k)?;
        non_negative("viscous_damping", c)?;
        if !(safety > 0.0 && safety <= 1.0) {
            return Err(ParameterError::new(
                "time_step_safety",
                safety,
                "must be in (0, 1]",
            ));
        }
        if elements < 2 {
            return Err(ParameterError::new(
                "elements",
                elements as f64,
                "a beam needs at least two elements",
            ));
        }
        let n = elements + 1;
        let mut beam = Self {
            h,
            ei,
            mass,
            k_node: k * h,
            c_node: c * h,
            w: vec![0.0; n],
            th: vec![0.0; n],
            vw: vec![0.0; n],
            vth: vec![0.0; n],
            dt: 0.0,
            stable: 0.0,
            time: 0.0,
            fw: vec![0.0; n],
            ft: vec![0.0; n],
        };
        beam.stable = beam.stable_step_with(0.0, 0.0, (0.0, 0.0));
        beam.dt = safety * beam.stable;
        Ok(beam)
    }

    /// Lowers the stable step for springs `stiffness` (N/m) and dashpots `damping` (N s/m) at
    /// some nodes (railpads, a wheel's linearised Hertz contact), on the lagged velocity, whose
    /// other ends may move with the rail's step on masses of their own: `far` = (k / M, c / M)
    /// (rad2/s2, rad/s) of the lightest of them ([`Self::stable_step_with`]); the step becomes
    /// `safety` times it.
    pub(crate) fn support_nodes(
        &mut self,
        stiffness: f64,
        damping: f64,
        far: (f64, f64),
        safety: f64,
    ) {
        self.stable = self.stable_step_with(stiffness, damping, far);
        self.dt = safety * self.stable;
    }

    /// The stable step (s) of central differences with the damping on the lagged velocity,
    /// the condition M - dt/2 C - dt^2/4 K > 0, bounded as dt^2/4 W + dt/2 R <= 1 (eq. 6.5,
    /// dt = 2 / omega (sqrt(1 + xi^2) - xi), omega = sqrt W, xi = R / (2 omega)). The largest
    /// eigenvalue of a sum is at most the sum of the largest ones, so W = omega_e^2 (the
    /// element bound with the bed, [`Self::max_eigenvalue`]) + 2 `stiffness` / (m h) (a spring
    /// at any node, an end node's lumped mass m h / 2 included) + `far.0` (the spring's other
    /// end on its own mass M: a spring k between masses m1 and m2 has k (1/m1 + 1/m2)), and R =
    /// (c h + 2 `damping`) / (m h) + `far.1` (the largest eigenvalue of M^-1 C likewise).
    fn stable_step_with(&self, stiffness: f64, damping: f64, far: (f64, f64)) -> f64 {
        let mh = self.mass * self.h;
        let w = (self.max_eigenvalue() + 2.0 * stiffness / mh + far.0).sqrt();
        let xi = ((self.c_node + 2.0 * damping) / mh + far.1) / (2.0 * w);
        2.0 / w * ((1.0 + xi * xi).sqrt() - xi)
    }

    /// The lumped translational mass of an interior node (kg; an end node has half).
    pub fn node_mass(&self) -> f64 {
        self.nodal_mass().0
    }

    /// Lumped masses of an interior node: (translational kg, rotational kg m2).
    fn nodal_mass(&self) -> (f64, f64) {
        (self.mass * self.h, self.mass * self.h.powi(3) / 39.0)
    }

    /// Largest eigenvalue omega_e^2 (rad2/s2) of one element with its share of the bed, lumped
    /// mass (m h / 2, m h^3 / 78 per node): an upper bound of the beam's (its masses and
    /// stiffness are the sums of its elements', so u^T K u = sum of the elements' energies <=
    /// omega_e^2 sum of u_e^T M_e u_e = omega_e^2 u^T M u). Exact: the 4 x 4 generalized
    /// eigenvalue by Jacobi (`numerics::symmetric_eigen`, a safe upper bound, about 1e-12
    /// relative above).
    fn max_eigenvalue(&self) -> f64 {
        let (mw, mt) = (0.5 * self.mass * self.h, self.mass * self.h.powi(3) / 78.0);
        let ke = self.element_stiffness();
        let mut k = [0.0; 16];
        for (r, row) in ke.iter().enumerate() {
            k[4 * r..4 * r + 4].copy_from_slice(row);
        }
        k[0] += 0.5 * self.k_node;
        k[10] += 0.5 * self.k_node;
        largest_generalized_eigenvalue_bound(&k, &[mw, mt, mw, mt])
    }

    /// The Euler-Bernoulli element stiffness (DOFs w1, theta1, w2, theta2).
    pub(crate) fn element_stiffness(&self) -> [[f64; 4]; 4] {
        let (l, e) = (self.h, self.ei / self.h.powi(3));
        [
            [12.0 * e, 6.0 * l * e, -12.0 * e, 6.0 * l * e],
            [6.0 * l * e, 4.0 * l * l * e, -6.0 * l * e, 2.0 * l * l * e],
            [-12.0 * e, -6.0 * l * e, 12.0 * e, -6.0 * l * e],
            [6.0 * l * e, 2.0 * l * l * e, -6.0 * l * e, 4.0 * l * l * e],
        ]
    }

    /// The stable step (s) and the step in use.
    pub fn time_steps(&self) -> (f64, f64) {
        (self.stable, self.dt)
    }

    /// Time reached (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Length of the beam (m).
    pub fn length(&self) -> f64 {
        self.h * (self.w.len() - 1) as f64
    }

    /// Deflections at the nodes (m), node i at x = i h.
    pub fn deflections(&self) -> &[f64] {
        &self.w
    }

    /// Deflection velocities at the nodes (m/s, at the last half step).
    pub fn velocities(&self) -> &[f64] {
        &self.vw
    }

    /// Element length (m).
    pub fn element_length(&self) -> f64 {
        self.h
    }

    /// The element under `x` (clamped to the beam) and its Hermite shape functions there
    /// (eq. 6.13-6.16) for (w, theta) of its first node and (w, theta) of its second.
    fn hermite(&self, x: f64) -> (usize, [f64; 4]) {
        let n = self.w.len();
        let x = x.clamp(0.0, self.length());
        let e = ((x / self.h) as usize).min(n - 2);
        let r = x / self.h - e as f64;
        let shape = [
            1.0 - 3.0 * r * r + 2.0 * r.powi(3),
            self.h * (r - 2.0 * r * r + r.powi(3)),
            3.0 * r * r - 2.0 * r.powi(3),
            self.h * (r.powi(3) - r * r),
        ];
        (e, shape)
    }

    /// Deflection (m, downward) and its rate (m/s) at `x` (m), interpolated by the shape
    /// functions (clamped to the beam).
    pub fn motion_at(&self, x: f64) -> (f64, f64) {
        let (e, s) = self.hermite(x);
        let w = s[0] * self.w[e] + s[1] * self.th[e] + s[2] * self.w[e + 1] + s[3] * self.th[e + 1];
        let v =
            s[0] * self.vw[e] + s[1] * self.vth[e] + s[2] * self.vw[e + 1] + s[3] * self.vth[e + 1];
        (w, v)
    }

    /// Kinetic and strain energy (J) of the beam (lumped mass, the velocities at the last
    /// half step; the Winkler bed's energy is not included).
    pub fn energy(&self) -> (f64, f64) {
        let n = self.w.len();
        let (mw, mt) = self.nodal_mass();
        let mut kinetic = 0.0;
        for i in 0..n {
            let share = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
            kinetic += 0.5 * share * (mw * self.vw[i].powi(2) + mt * self.vth[i].powi(2));
        }
        let k = self.element_stiffness();
        let mut strain = 0.0;
        for e in 0..n - 1 {
            let u = [self.w[e], self.th[e], self.w[e + 1], self.th[e + 1]];
            for r in 0..4 {
                for c in 0..4 {
                    strain += 0.5 * u[r] * k[r][c] * u[c];
                }
            }
        }
        (kinetic, strain)
    }

    /// Saves what a step changes: deflections (m), rotations (rad), their rates (m/s, rad/s)
    /// and the clock (s).
    pub(crate) fn save_state(&self, w: &mut StateWriter) {
        for v in [&self.w, &self.th, &self.vw, &self.vth] {
            w.f64s(v);
        }
        w.f64(self.time);
    }

    /// Restores a state saved by [`Self::save_state`] on the same beam.
    pub(crate) fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.f64s_into("the rail's deflections", &mut self.w)?;
        r.f64s_into("the rail's rotations", &mut self.th)?;
        r.f64s_into("the rail's deflection rates", &mut self.vw)?;
        r.f64s_into("the rail's rotation rates", &mut self.vth)?;
        self.time = r.f64("the rail's time")?;
        Ok(())
    }

    /// Sets the time step (s); an error above the stable step.
    pub fn set_time_step(&mut self, dt: f64) -> Result<(), ParameterError> {
        if !(dt > 0.0 && dt <= self.stable) {
            return Err(ParameterError::new(
                "rail_time_step",
                dt,
                format!(
                    "must be > 0 and at most the rail's stable step {:.4e} s",
                    self.stable
                ),
            ));
        }
        self.dt = dt;
        Ok(())
    }

    /// One step under point loads `loads` (position m, force N, downward positive) at the
    /// current time; loads off the beam are ignored.
    pub fn step(&mut self, loads: &[(f64, f64)]) {
        self.step_with(loads, &[]);
    }

    /// One step under point loads and nodal forces `nodal` (node, force N, downward positive).
    pub(crate) fn step_with(&mut self, loads: &[(f64, f64)], nodal: &[(usize, f64)]) {
        let n = self.w.len();
        let mut fw = std::mem::take(&mut self.fw);
        let mut ft = std::mem::take(&mut self.ft);
        fw.fill(0.0);
        ft.fill(0.0);
        for &(i, f) in nodal {
            fw[i] += f;
        }
        for &(x, p) in loads {
            if !(0.0..self.length()).contains(&x) {
                continue;
            }
            let (e, shape) = self.hermite(x);
            fw[e] += p * shape[0];
            ft[e] += p * shape[1];
            fw[e + 1] += p * shape[2];
            ft[e + 1] += p * shape[3];
        }
        let k = self.element_stiffness();
        for e in 0..n - 1 {
            let u = [self.w[e], self.th[e], self.w[e + 1], self.th[e + 1]];
            let f: [f64; 4] = std::array::from_fn(|r| (0..4).map(|c| k[r][c] * u[c]).sum());
            fw[e] -= f[0];
            ft[e] -= f[1];
            fw[e + 1] -= f[2];
            ft[e + 1] -= f[3];
        }
        let (mw, mt) = self.nodal_mass();
        for i in 0..n {
            // End nodes carry half an element.
            let share = if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
            let f = fw[i] - share * (self.k_node * self.w[i] + self.c_node * self.vw[i]);
            self.vw[i] += self.dt * f / (share * mw);
            self.vth[i] += self.dt * ft[i] / (share * mt);
            self.w[i] += self.dt * self.vw[i];
            self.th[i] += self.dt * self.vth[i];
        }
        self.time += self.dt;
        self.fw = fw;
        self.ft = ft;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::{winkler_critical_speed, winkler_undamped_daf};

    const EI: f64 = 12.9e6;
    const MASS: f64 = 610.0;
    const K: f64 = 40e6;

    /// Peak deflection under a load P moving at `speed` over a 200 m beam on a Winkler bed
    /// (2 % of the critical damping 2 sqrt(k m)), the load ramped in smoothly over 0.5 s from
    /// x = 40 m; the peak is read between x = 110 and 150 m, where the response is steady (free
    /// waves of the bed decay in 1 / (0.02 sqrt(k / m)) = 0.2 s).
    fn moving_peak(speed: f64) -> f64 {
        let c = 0.02 * 2.0 * (K * MASS).sqrt();
        let mut beam = RailBeam::new(1000, 0.2, EI, MASS, K, c, 0.9).unwrap();
        let p = 100e3;
        let mut peak: f64 = 0.0;
        loop {
            let t = beam.time();
            let x = 40.0 + speed * t;
            if x > 150.0 {
                break;
            }
            let r = (t / 0.5).min(1.0);
            beam.step(&[(x, p * r * r * (3.0 - 2.0 * r))]);
            if x > 110.0 {
                let i = (x / 0.2).round() as usize;
                let window = &beam.deflections()[i - 10..i + 10];
                peak = window.iter().fold(peak, |a, &b| a.max(b));
            }
        }
        peak
    }

    #[test]
    fn moving_load_on_a_winkler_beam_matches_the_closed_forms() {
        // Static: P / (8 EI beta^3), beta = (k / 4 EI)^(1/4); undamped DAF 1 / sqrt(1 - a^2)
        // (2 % damping changes it by well under 1 % below a = 0.6).
        let beta = (K / (4.0 * EI)).powf(0.25);
        let exact = 100e3 / (8.0 * EI * beta.powi(3));
        let c_cr = winkler_critical_speed(K, EI, MASS);
        let slow = moving_peak(40.0);
        let daf_slow = winkler_undamped_daf(40.0 / c_cr);
        eprintln!("40 m/s: {slow:.5e} vs {:.5e}", exact * daf_slow);
        assert!(
            (slow / (exact * daf_slow) - 1.0).abs() < 0.005,
            "{slow} vs {}",
            exact * daf_slow
        );
        let fast = moving_peak(0.5 * c_cr);
        let expected = exact * winkler_undamped_daf(0.5);
        eprintln!("0.5 c_cr: {fast:.5e} vs {expected:.5e}");
        assert!((fast / expected - 1.0).abs() < 0.01, "{fast} vs {expected}");
    }

    /// The lumped mass of each DOF (w, theta per node; kg, kg m2) and the stiffness of the
    /// whole `beam` (the bed at every node, free ends; N/m, N, N m), 2 (n + 1) square,
    /// row-major, assembled here independently of `max_eigenvalue`.
    fn assembled(beam: &RailBeam) -> (Vec<f64>, Vec<f64>) {
        let n = beam.w.len();
        let dofs = 2 * n;
        let (mw, mt) = beam.nodal_mass();
        let share = |i: usize| if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
        let mass: Vec<f64> = (0..dofs)
            .map(|d| share(d / 2) * if d % 2 == 0 { mw } else { mt })
            .collect();
        let mut k = vec![0.0; dofs * dofs];
        let ke = beam.element_stiffness();
        for e in 0..n - 1 {
            for r in 0..4 {
                for c in 0..4 {
                    k[(2 * e + r) * dofs + 2 * e + c] += ke[r][c];
                }
            }
        }
        for i in 0..n {
            k[2 * i * dofs + 2 * i] += share(i) * beam.k_node;
        }
        (mass, k)
    }

    /// The largest eigenvalue of M^-1 K of the whole `beam` (rad2/s2), from the assembled
    /// matrices by Jacobi on the dense M^-1/2 K M^-1/2 (exact to about 1e-12, not below).
    fn assembled_max_eigenvalue(beam: &RailBeam) -> f64 {
        let (mass, k) = assembled(beam);
        largest_generalized_eigenvalue_bound(&k, &mass)
    }

    /// The largest ||u||_M (u = (w, theta), the lumped mass norm) over `steps` free steps of
    /// `beam` at step `dt` from a rough initial deflection (every mode excited, at rest), over
    /// the initial one. Below the limit it is at most 1 / sqrt(1 - dt^2 omega_max^2 / 4): each
    /// mode of a central-difference run started at rest is a cos((n + 1/2) theta) /
    /// cos(theta / 2) with cos theta = 1 - dt^2 omega^2 / 2, and cos^2(theta / 2) = 1 - dt^2
    /// omega^2 / 4 is smallest for the highest mode. NaN or infinity counts as growth.
    fn free_growth(beam: &RailBeam, dt: f64, steps: usize) -> f64 {
        let mut b = beam.clone();
        b.dt = dt;
        for (i, w) in b.w.iter_mut().enumerate() {
            *w = 1e-3 * (((i * 7919) % 11) as f64 - 5.0);
        }
        let (mass, _) = assembled(beam);
        let norm = |b: &RailBeam| {
            let s: f64 = (0..b.w.len())
                .map(|i| mass[2 * i] * b.w[i].powi(2) + mass[2 * i + 1] * b.th[i].powi(2))
                .sum();
            if s.is_finite() {
                s.sqrt()
            } else {
                f64::INFINITY
            }
        };
        let u0 = norm(&b);
        let mut largest: f64 = 0.0;
        for _ in 0..steps {
            b.step(&[]);
            largest = largest.max(norm(&b));
        }
        largest / u0
    }

    #[test]
    fn stable_step_is_the_element_bound_below_the_beams_own_limit() {
        let h = 0.1;
        let beam = RailBeam::new(10, h, EI, MASS, K, 0.0, 1.0).unwrap();
        let (stable, dt) = beam.time_steps();
        assert_eq!(stable, dt);
        // The element bound in closed form: the element's highest mode is antisymmetric
        // (w1 = -w2, theta1 = theta2); with e = EI / (m h^4) and the bed's k / m on the
        // deflections, M^-1 K there is [[48 e + k/m, 24 e h], [936 e / h, 468 e]] (lumped
        // m h / 2, m h^3 / 78), whose larger eigenvalue is omega_e^2 (516 e without the bed).
        let e = EI / (MASS * h.powi(4));
        let (trace, det) = (516.0 * e + K / MASS, 468.0 * e * K / MASS);
        let omega_e = (0.5 * trace + (0.25 * trace * trace - det).sqrt()).sqrt();
        let bound = 2.0 / omega_e;
        // Jacobi is exact to rounding, and the safe margin (1e-12 of ||A||_F <= sqrt 2 omega_e^2
        // here, two eigenvalues being zero) puts the step at most 1e-12 below, never above.
        eprintln!("element step {stable:.15e} s, closed form {bound:.15e} s");
        assert!(
            stable <= bound && stable >= bound * (1.0 - 2e-12),
            "{stable} vs the element bound {bound}"
        );
        // Below the assembled beam's own limit 2 / omega_max (Irons: an element's largest
        // eigenfrequency bounds the mesh's), and not far below it: measured 0.96 here. The
        // floor 1/sqrt(2) holds for any beam of equal elements: the element's top mode put on
        // one element of the beam (zero elsewhere) has at least the element's strain energy
        // and at most twice its lumped mass (shared nodes), so its Rayleigh quotient gives
        // omega_max^2 >= omega_e^2 / 2. A bound with the wrong masses or stiffness fails one
        // side (the old test's rough 312 EI / (m h^4) reads 1.34 here).
        let limit = 2.0 / assembled_max_eigenvalue(&beam).sqrt();
        eprintln!(
            "stable step {stable:.5e} s, beam's limit {limit:.5e} s: {:.4}",
            stable / limit
        );
        assert!(stable <= limit, "{stable} above the beam's limit {limit}");
        assert!(
            stable >= 0.7 * limit,
            "{stable} far below the limit {limit}"
        );
        // And the limit is the scheme's (no element bound is exact for an assembled beam, so
        // this is checked at the beam's exact limit): 1 % below it free vibration stays within
        // 1 / sqrt(1 - 0.99^2) = 7.09 of its start (`free_growth`), at the stable step within
        // 1 / sqrt(1 - (stable / limit)^2); 1 % above it the highest mode grows by
        // |z| = (b + sqrt(b^2 - 4)) / 2 = 1.327 a step (b = 4 x 1.01^2 - 2), 1e36 in 300.
        let ceiling = |s: f64| 1.0 / (1.0 - s * s).sqrt();
        let bounded = free_growth(&beam, 0.99 * limit, 20_000);
        let at_stable = free_growth(&beam, stable, 20_000);
        let grows = free_growth(&beam, 1.01 * limit, 300);
        eprintln!(
            "growth of ||u||_M: {bounded:.4} at 0.99 (ceiling {:.4}), {at_stable:.4} at the stable step (ceiling {:.4}), {grows:.3e} at 1.01",
            ceiling(0.99),
            ceiling(stable / limit)
        );
        assert!(
            bounded <= ceiling(0.99),
            "unstable below the limit: {bounded}"
        );
        assert!(at_stable <= ceiling(stable / limit), "{at_stable}");
        assert!(grows > 1e6, "stable above the limit: {grows}");
        assert!(RailBeam::new(10, 0.1, EI, MASS, K, 0.0, 1.5).is_err());
    }

    #[test]
    fn damping_and_springs_at_the_nodes_shorten_the_step_as_eq_6_5_says() {
        // W = omega_e^2 + 2 k_s / (m h) + k_s / M, R = (c h + 2 c_s) / (m h) + c_s / M (rad/s):
        // dt = 2 / sqrt W (sqrt(1 + xi^2) - xi), xi = R / (2 sqrt W).
        let (h, c, ks, cs) = (0.15, 2.0e5, 1.2e8, 5.0e4);
        let plain = RailBeam::new(20, h, EI, MASS, 0.0, 0.0, 1.0).unwrap();
        let mut beam = RailBeam::new(20, h, EI, MASS, 0.0, c, 1.0).unwrap();
        let w2 = 4.0 / plain.time_steps().0.powi(2);
        let support = 300.0;
        let expect = |k: f64, damping: f64| {
            let w = (w2 + 2.0 * k / (MASS * h) + k / support).sqrt();
            let xi = ((c * h + 2.0 * damping) / (MASS * h) + damping / support) / (2.0 * w);
            2.0 / w * ((1.0 + xi * xi).sqrt() - xi)
        };
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(close(beam.time_steps().0, expect(0.0, 0.0)));
        beam.support_nodes(ks, cs, (ks / support, cs / support), 0.9);
        let (stable, dt) = beam.time_steps();
        assert!(
            close(stable, expect(ks, cs)),
            "{stable} vs {}",
            expect(ks, cs)
        );
        assert!(close(dt, 0.9 * stable));
        assert!(stable < plain.time_steps().0);
    }
}
