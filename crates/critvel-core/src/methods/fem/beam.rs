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
mod tests;
