//! One body of the constraints ([`super::Constraints`]): the shape through which its nodes
//! follow its generalized coordinates (u = S q), its projected mass S^T M S and the damped
//! velocity update of its coordinates (the Rayleigh-Ritz projection of the module docs of
//! [`super`]).

use crate::numerics::small_dense::{largest_generalized_bound, spd_inverse};

/// How a body's nodes follow its coordinates, and what the coordinates carry on their own.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyShape {
    pub nodes: Vec<usize>,
    /// Number of coordinates (at most 3 per node).
    pub coordinates: usize,
    /// S: for node i and component c, the row `shape[(3 i + c) * coordinates..][..coordinates]`
    /// (m per unit coordinate).
    pub shape: Vec<f64>,
    /// The body's own stiffness on its coordinates, `coordinates`^2 row-major (zero for a
    /// rigid body).
    pub stiffness: Vec<f64>,
    /// The seat of its railpad: seat . q is the vertical displacement under the pad (m).
    pub seat: Vec<f64>,
}

impl BodyShape {
    /// A rigid body in translation: q = (u_x, u_y, u_z) shared by all `nodes`, the pad on u_z.
    pub fn translation(nodes: Vec<usize>) -> Self {
        let shape = (0..nodes.len())
            .flat_map(|_| [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
            .collect();
        Self {
            nodes,
            coordinates: 3,
            shape,
            stiffness: vec![0.0; 9],
            seat: vec![0.0, 0.0, 1.0],
        }
    }
}

/// A body of nodes on generalized coordinates (module docs).
#[derive(Debug, Clone)]
pub(super) struct Body {
    pub(super) shape: BodyShape,
    /// Coordinates held at zero: those that a constrained DOF of a node fixes.
    pub(super) fixed: Vec<bool>,
    /// Coordinates (m or rad) and their velocities at the last half step.
    pub(super) q: Vec<f64>,
    pub(super) qd: Vec<f64>,
    /// S^T M S (kg, kg m, kg m2).
    pub(super) mass: Vec<f64>,
    /// The inverse of the mass on the free coordinates (zero rows and columns for the fixed),
    /// and M^-1 seat, the coordinates' response to a force on the seat, with the nodal DOFs
    /// it moves, S M^-1 seat (nonzero entries).
    pub(super) inverse_mass: Vec<f64>,
    pub(super) seat_response: Vec<f64>,
    pub(super) seat_dofs: Vec<(usize, f64)>,
    /// The velocity update for the current step: qd+ = keep qd- + gain (S^T f - K_b q), with
    /// keep = (M + h C)^-1 (M - h C), gain = dt (M + h C)^-1, h = dt / 2, on the free
    /// coordinates.
    keep: Vec<f64>,
    gain: Vec<f64>,
    /// S's nonzero entries row by row, (coordinate, value): row r's are
    /// `entries[starts[r]..starts[r + 1]]` (a rigid body's rows hold one each).
    entries: Vec<(usize, f64)>,
    starts: Vec<usize>,
    /// Scratch of a step: the coordinates' net force and their new velocities.
    force: Vec<f64>,
    next: Vec<f64>,
}

/// y = A x for an n x n row-major A.
pub(super) fn times(a: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
        .collect()
}

impl Body {
    /// The body of `shape` on nodes of lumped masses `nodal_mass` (kg per node) with the
    /// constrained DOFs `fixed` (3 per node); None if the mass on its free coordinates is
    /// not positive definite.
    pub(super) fn new(shape: BodyShape, nodal_mass: &[f64], fixed: &[bool]) -> Option<Self> {
        let n = shape.coordinates;
        let mut mass = vec![0.0; n * n];
        for (i, &node) in shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let row = &shape.shape[(3 * i + c) * n..(3 * i + c + 1) * n];
                for a in 0..n {
                    for b in 0..n {
                        mass[a * n + b] += nodal_mass[node] * row[a] * row[b];
                    }
                }
            }
        }
        let fixed = fixed_coordinates(&shape, fixed);
        let mut starts = vec![0];
        let mut entries = Vec::new();
        for row in shape.shape.chunks(n) {
            entries.extend(row.iter().copied().enumerate().filter(|&(_, s)| s != 0.0));
            starts.push(entries.len());
        }
        let mut body = Body {
            shape,
            fixed,
            q: vec![0.0; n],
            qd: vec![0.0; n],
            mass,
            inverse_mass: Vec::new(),
            seat_response: Vec::new(),
            seat_dofs: Vec::new(),
            keep: Vec::new(),
            gain: Vec::new(),
            entries,
            starts,
            force: vec![0.0; n],
            next: vec![0.0; n],
        };
        body.set_inverse_mass().then_some(body)
    }
    pub(super) fn n(&self) -> usize {
        self.shape.coordinates
    }

    /// Row of S for DOF `r` (3 i + c of node i of the body).
    pub(super) fn row(&self, r: usize) -> &[f64] {
        let n = self.n();
        &self.shape.shape[r * n..(r + 1) * n]
    }

    /// The nonzero entries of row `r` of S, (coordinate, value).
    fn row_entries(&self, r: usize) -> &[(usize, f64)] {
        &self.entries[self.starts[r]..self.starts[r + 1]]
    }

    /// The DOF that holds coordinate j in the reduced vectors of the static solutions
    /// ([`super::Constraints::reduce`]): the j-th DOF of the body's nodes.
    pub(super) fn slot(&self, j: usize) -> usize {
        3 * self.shape.nodes[j / 3] + j % 3
    }

    /// S^T w over the body's nodes for a field `w` (3 per node), zero at fixed coordinates.
    pub(super) fn project(&self, w: &[f64]) -> Vec<f64> {
        self.project_with(|d| w[d])
    }

    /// S^T w for the field whose DOF d is `w(d)`, zero at fixed coordinates.
    fn project_with(&self, w: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut out = vec![0.0; self.n()];
        self.project_into(w, &mut out);
        for (o, &f) in out.iter_mut().zip(&self.fixed) {
            if f {
                *o = 0.0;
            }
        }
        out
    }

    /// S^T w into `out` (cleared first), for the field whose DOF d is `w(d)`.
    fn project_into(&self, w: impl Fn(usize) -> f64, out: &mut [f64]) {
        out.fill(0.0);
        for (i, &node) in self.shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let x = w(3 * node + c);
                if x != 0.0 {
                    for &(j, s) in self.row_entries(3 * i + c) {
                        out[j] += s * x;
                    }
                }
            }
        }
    }

    /// S q for coordinates `q`, written into the body's DOFs of `w`.
    pub(super) fn spread(&self, q: &[f64], w: &mut [f64]) {
        for (i, &node) in self.shape.nodes.iter().enumerate() {
            for c in 0..3 {
                w[3 * node + c] = self
                    .row_entries(3 * i + c)
                    .iter()
                    .map(|&(j, s)| s * q[j])
                    .sum();
            }
        }
    }

    /// omega^2 (rad2/s2) bound of the body's own stiffness on its mass over the free
    /// coordinates (0 for a rigid body).
    pub(super) fn omega2(&self) -> f64 {
        if self.shape.stiffness.iter().all(|&k| k == 0.0) {
            return 0.0;
        }
        let (k, m, n) = self.free_block(&self.shape.stiffness, &self.mass);
        if n == 0 {
            return 0.0;
        }
        largest_generalized_bound(&k, &m, n).unwrap_or(f64::INFINITY)
    }

    /// Sets the inverse mass on the free coordinates and the seat's response from the mass;
    /// false if the free block of the mass is not positive definite.
    pub(super) fn set_inverse_mass(&mut self) -> bool {
        match self.free_inverse(&self.mass) {
            Some(inverse) => {
                self.seat_response = times(&inverse, &self.shape.seat);
                self.inverse_mass = inverse;
                self.seat_dofs.clear();
                for (i, &node) in self.shape.nodes.iter().enumerate() {
                    for c in 0..3 {
                        let x: f64 = self
                            .row_entries(3 * i + c)
                            .iter()
                            .map(|&(j, s)| s * self.seat_response[j])
                            .sum();
                        if x != 0.0 {
                            self.seat_dofs.push((3 * node + c, x));
                        }
                    }
                }
                true
            }
            None => false,
        }
    }

    /// The free coordinates' blocks of two n x n matrices, and their order.
    fn free_block(&self, a: &[f64], b: &[f64]) -> (Vec<f64>, Vec<f64>, usize) {
        let n = self.n();
        let free: Vec<usize> = (0..n).filter(|&j| !self.fixed[j]).collect();
        let pick = |m: &[f64]| -> Vec<f64> {
            free.iter()
                .flat_map(|&i| free.iter().map(move |&j| m[i * n + j]))
                .collect()
        };
        (pick(a), pick(b), free.len())
    }

    /// The inverse of the free block of `a`, spread back to n x n (zero rows and columns at
    /// the fixed coordinates); None if the block is not positive definite.
    fn free_inverse(&self, a: &[f64]) -> Option<Vec<f64>> {
        let n = self.n();
        let free: Vec<usize> = (0..n).filter(|&j| !self.fixed[j]).collect();
        let (block, _, nf) = self.free_block(a, a);
        let inv = spd_inverse(&block, nf)?;
        let mut out = vec![0.0; n * n];
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                out[i * n + j] = inv[a * nf + b];
            }
        }
        Some(out)
    }

    /// The velocity update's matrices for step `dt` with the nodes' diagonal damping
    /// (`alpha_mass` per node plus `dashpot` per DOF).
    pub(super) fn refresh(&mut self, dt: f64, alpha_mass: &[f64], dashpot: &[f64]) {
        let n = self.n();
        let mut damping = vec![0.0; n * n];
        for (i, &node) in self.shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let d = alpha_mass[node] + dashpot[3 * node + c];
                if d == 0.0 {
                    continue;
                }
                let row = self.row(3 * i + c);
                for a in 0..n {
                    for b in 0..n {
                        damping[a * n + b] += d * row[a] * row[b];
                    }
                }
            }
        }
        let h = 0.5 * dt;
        let plus: Vec<f64> = self
            .mass
            .iter()
            .zip(&damping)
            .map(|(m, c)| m + h * c)
            .collect();
        let inv = self
            .free_inverse(&plus)
            .expect("a body's mass is positive definite (checked when it was made)");
        self.gain = inv.iter().map(|x| dt * x).collect();
        self.keep = (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                (0..n)
                    .map(|k| inv[i * n + k] * (self.mass[k * n + j] - h * damping[k * n + j]))
                    .sum()
            })
            .collect();
    }

    /// The coordinates' velocities after a step, into `next`, from the net force `f` on the
    /// nodes (N, 3 per node) and the body's own stiffness at the current q (a fixed
    /// coordinate's rows of keep and gain are zero).
    pub(super) fn update_velocity(&mut self, f: &[f64]) {
        let mut force = std::mem::take(&mut self.force);
        self.project_into(|d| f[d], &mut force);
        let n = self.n();
        for (j, g) in force.iter_mut().enumerate() {
            let k = &self.shape.stiffness[j * n..(j + 1) * n];
            *g -= k.iter().zip(&self.q).map(|(k, q)| k * q).sum::<f64>();
        }
        for (j, v) in self.next.iter_mut().enumerate() {
            let (keep, gain) = (
                &self.keep[j * n..(j + 1) * n],
                &self.gain[j * n..(j + 1) * n],
            );
            *v = keep.iter().zip(&self.qd).map(|(a, x)| a * x).sum::<f64>()
                + gain.iter().zip(&force).map(|(a, x)| a * x).sum::<f64>();
        }
        self.force = force;
    }

    /// The mass-weighted projection of nodal displacements `u` on the body's coordinates,
    /// q = M^-1 S^T M u (exact where u is a motion of the body).
    pub(super) fn fit(&self, u: &[f64], nodal_mass: &[f64]) -> Vec<f64> {
        let weighted = self.project_with(|d| u[d] * nodal_mass[d / 3]);
        times(&self.inverse_mass, &weighted)
    }

    /// The coordinates' velocities to those of [`Self::update_velocity`], and the
    /// coordinates moved by `dt` qd.
    pub(super) fn advance(&mut self, dt: f64) {
        std::mem::swap(&mut self.qd, &mut self.next);
        for (q, v) in self.q.iter_mut().zip(&self.qd) {
            *q += dt * v;
        }
    }

    /// The body's nodes' displacements `u` and velocities `v` (3 per node) from its
    /// coordinates and their velocities (one pass over its shape's entries).
    pub(super) fn spread_motion(&self, u: &mut [f64], v: &mut [f64]) {
        for (i, &node) in self.shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let (mut ui, mut vi) = (0.0, 0.0);
                for &(j, s) in self.row_entries(3 * i + c) {
                    ui += s * self.q[j];
                    vi += s * self.qd[j];
                }
                u[3 * node + c] = ui;
                v[3 * node + c] = vi;
            }
        }
    }

    /// The strain energy (J) of the body's own stiffness, q^T K_b q / 2.
    pub(super) fn strain_energy(&self) -> f64 {
        let kq = times(&self.shape.stiffness, &self.q);
        0.5 * self.q.iter().zip(kq).map(|(q, k)| q * k).sum::<f64>()
    }
}

/// The coordinates of `shape` that the constrained DOFs `fixed` (3 per node) hold: every
/// coordinate in the row of a constrained DOF (a row with one coordinate fixes that one; a
/// row that mixes several holds them all, which keeps the DOF at rest).
pub(super) fn fixed_coordinates(shape: &BodyShape, fixed: &[bool]) -> Vec<bool> {
    let n = shape.coordinates;
    let mut out = vec![false; n];
    for (i, &node) in shape.nodes.iter().enumerate() {
        for c in 0..3 {
            if !fixed[3 * node + c] {
                continue;
            }
            let row = &shape.shape[(3 * i + c) * n..(3 * i + c + 1) * n];
            let largest = row.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
            for (o, s) in out.iter_mut().zip(row) {
                *o |= s.abs() > 1e-12 * largest;
            }
        }
    }
    out
}
