//! Kinematic constraints of the hexahedral model beyond its faces: bodies of nodes whose
//! motion is a linear function of a few generalized coordinates (sleepers embedded in the
//! ballast, thesis §6.5.1: rigid in translation, or pitching and bending as a beam,
//! [`super::sleeper_beam`]), point masses on nodes (a flexible sleeper's share of its mass),
//! and the velocity and displacement nudges through which the multi-rate coupling
//! ([`super::coupled`]) moves the supports of the railpads within the soil's step.
//!
//! A body's nodes move as u = S q: S (3 rows per node, one column per coordinate) is its
//! shape, q its coordinates. Its equations of motion are the model's projected on S
//! (Rayleigh-Ritz): the mass S^T M S of its nodes' lumped masses, the forces S^T f of the
//! mesh on its nodes, its own stiffness K_b on q (a beam's bending; none for a rigid body),
//! and the diagonal damping of its nodes S^T D S taken at the centred velocity, as for every
//! node (`explicit`). Constraining motion lowers no eigenvalue bound of the mesh (the Rayleigh
//! quotient on a subspace); a body's own stiffness adds at most its largest omega^2 on its
//! mass (Weyl's inequality), which the stable step takes in ([`Body::omega2`]).

use super::error::FemError;
use super::explicit::Explicit;
use crate::error::ParameterError;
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
pub(crate) struct Body {
    pub shape: BodyShape,
    /// Coordinates held at zero: those that a constrained DOF of a node fixes.
    pub fixed: Vec<bool>,
    /// Coordinates (m or rad) and their velocities at the last half step.
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// S^T M S (kg, kg m, kg m2).
    pub mass: Vec<f64>,
    /// The inverse of the mass on the free coordinates (zero rows and columns for the fixed),
    /// and M^-1 seat, the coordinates' response to a force on the seat, with the nodal DOFs
    /// it moves, S M^-1 seat (nonzero entries).
    pub inverse_mass: Vec<f64>,
    seat_response: Vec<f64>,
    seat_dofs: Vec<(usize, f64)>,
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

/// The body index of a node in no body.
pub(crate) const NO_BODY: u32 = u32::MAX;

/// y = A x for an n x n row-major A.
fn times(a: &[f64], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
        .collect()
}

impl Body {
    fn n(&self) -> usize {
        self.shape.coordinates
    }

    /// Row of S for DOF `r` (3 i + c of node i of the body).
    fn row(&self, r: usize) -> &[f64] {
        let n = self.n();
        &self.shape.shape[r * n..(r + 1) * n]
    }

    /// The nonzero entries of row `r` of S, (coordinate, value).
    fn row_entries(&self, r: usize) -> &[(usize, f64)] {
        &self.entries[self.starts[r]..self.starts[r + 1]]
    }

    /// The DOF that holds coordinate j in the reduced vectors of the static solutions
    /// ([`Explicit::reduce_bodies`]): the j-th DOF of the body's nodes.
    fn slot(&self, j: usize) -> usize {
        3 * self.shape.nodes[j / 3] + j % 3
    }

    /// S^T w over the body's nodes for a field `w` (3 per node), zero at fixed coordinates.
    fn project(&self, w: &[f64]) -> Vec<f64> {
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
    fn spread(&self, q: &[f64], w: &mut [f64]) {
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
    pub fn omega2(&self) -> f64 {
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
    fn set_inverse_mass(&mut self) -> bool {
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
    fn refresh(&mut self, dt: f64, alpha_mass: &[f64], dashpot: &[f64]) {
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
    fn update_velocity(&mut self, f: &[f64]) {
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
    fn fit(&self, u: &[f64], nodal_mass: &[f64]) -> Vec<f64> {
        let weighted = self.project_with(|d| u[d] * nodal_mass[d / 3]);
        times(&self.inverse_mass, &weighted)
    }
}

/// The coordinates of `shape` that the constrained DOFs `fixed` (3 per node) hold: every
/// coordinate in the row of a constrained DOF (a row with one coordinate fixes that one; a
/// row that mixes several holds them all, which keeps the DOF at rest).
fn fixed_coordinates(shape: &BodyShape, fixed: &[bool]) -> Vec<bool> {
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

impl Explicit {
    /// Makes `nodes` one rigid body moving in translation (a sleeper: the nodes of its
    /// elements), with the sum of their masses; returns its index ([`Self::add_body`]).
    pub fn add_rigid_body(&mut self, nodes: Vec<usize>) -> Result<usize, FemError> {
        self.add_body(BodyShape::translation(nodes))
    }

    /// Makes the nodes of `shape` one body on its coordinates (module docs); returns its
    /// index. The stable step takes in the body's own stiffness (its largest omega^2 on its
    /// mass added to the mesh's, Weyl's bound); a time step above the lowered bound is
    /// lowered in proportion. An error if the shape is inconsistent or its mass singular
    /// ([`FemError::Parameter`]), or a node does not exist or is already in a body
    /// ([`FemError::BodyNode`]).
    pub fn add_body(&mut self, shape: BodyShape) -> Result<usize, FemError> {
        let index = self.bodies.len();
        let n = shape.coordinates;
        let bad = |why: &str| -> FemError {
            ParameterError::new("rigid body", index as f64 + 1.0, why.to_string()).into()
        };
        if shape.nodes.is_empty() {
            return Err(bad("has no nodes"));
        }
        if n == 0
            || n > 3 * shape.nodes.len()
            || shape.shape.len() != 3 * shape.nodes.len() * n
            || shape.stiffness.len() != n * n
            || shape.seat.len() != n
            || !shape
                .shape
                .iter()
                .chain(&shape.stiffness)
                .chain(&shape.seat)
                .all(|x| x.is_finite())
        {
            return Err(bad(
                "has a shape, stiffness or seat of the wrong size, or not finite",
            ));
        }
        for &node in &shape.nodes {
            if node >= self.mass.len() || self.node_body[node] != NO_BODY {
                return Err(FemError::BodyNode { body: index, node });
            }
        }
        let mut mass = vec![0.0; n * n];
        for (i, &node) in shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let row = &shape.shape[(3 * i + c) * n..(3 * i + c + 1) * n];
                for a in 0..n {
                    for b in 0..n {
                        mass[a * n + b] += self.mass[node] * row[a] * row[b];
                    }
                }
            }
        }
        let fixed = fixed_coordinates(&shape, &self.fixed);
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
        if !body.set_inverse_mass() {
            return Err(bad("has no mass along one of its coordinates"));
        }
        let plane = self.grid.x.nodes().len() * self.grid.y.nodes().len();
        for &node in &body.shape.nodes {
            self.node_body[node] = index as u32;
            self.body_planes[node / plane] = true;
        }
        let omega2 = body.omega2();
        let nodes = body.shape.nodes.clone();
        self.bodies.push(body);
        let bound = 2.0 / ((2.0 / self.mesh_stable).powi(2) + omega2.max(self.body_omega2)).sqrt();
        self.body_omega2 = self.body_omega2.max(omega2);
        if bound < self.stable {
            self.dt *= bound / self.stable;
            self.stable = bound;
            self.refresh_update();
        } else {
            // The bodies' nodes are updated as the bodies (`update_coefficients`).
            for d in nodes.iter().flat_map(|&n| 3 * n..3 * n + 3) {
                self.update_coefficients(d);
            }
            let (dt, alpha_mass, dashpot) = (self.dt, &self.alpha_mass, &self.dashpot);
            self.bodies[index].refresh(dt, alpha_mass, dashpot);
        }
        Ok(index)
    }

    /// The coordinates each body's nodes' constraints hold, again (after constraints change).
    pub(super) fn refix_bodies(&mut self) {
        for body in &mut self.bodies {
            body.fixed = fixed_coordinates(&body.shape, &self.fixed);
            for j in 0..body.n() {
                if body.fixed[j] {
                    body.q[j] = 0.0;
                    body.qd[j] = 0.0;
                }
            }
            assert!(
                body.set_inverse_mass(),
                "a body's mass stays positive definite on fewer coordinates"
            );
        }
    }

    /// Every body's new coordinate velocities from the net force `f` (N, 3 per node), kept
    /// until [`Self::move_bodies`].
    pub(super) fn body_velocities(&mut self, f: &[f64]) {
        for body in &mut self.bodies {
            body.update_velocity(f);
        }
    }

    /// Each body's coordinate velocities to those of [`Self::body_velocities`], its
    /// coordinates moved by dt qd and its nodes with them.
    pub(super) fn move_bodies(&mut self, dt: f64) {
        for b in 0..self.bodies.len() {
            let body = &mut self.bodies[b];
            std::mem::swap(&mut body.qd, &mut body.next);
            for (q, v) in body.q.iter_mut().zip(&body.qd) {
                *q += dt * v;
            }
            self.spread_body(b);
        }
    }

    /// Body `b`'s nodes' displacements and velocities from its coordinates (one pass over
    /// its shape's entries).
    fn spread_body(&mut self, b: usize) {
        let body = &self.bodies[b];
        for (i, &node) in body.shape.nodes.iter().enumerate() {
            for c in 0..3 {
                let (mut u, mut v) = (0.0, 0.0);
                for &(j, s) in body.row_entries(3 * i + c) {
                    u += s * body.q[j];
                    v += s * body.qd[j];
                }
                self.u[3 * node + c] = u;
                self.v[3 * node + c] = v;
            }
        }
        for i in 0..self.bodies[b].shape.nodes.len() {
            self.mirror_node(self.bodies[b].shape.nodes[i]);
        }
    }

    /// Every body's velocity update for the current step and damping.
    pub(super) fn refresh_bodies(&mut self) {
        let (dt, alpha_mass, dashpot) = (self.dt, &self.alpha_mass, &self.dashpot);
        for body in &mut self.bodies {
            body.refresh(dt, alpha_mass, dashpot);
        }
    }

    /// Each body's coordinates fitted to the nodal displacements (after they were set from
    /// outside), and its nodes moved onto its shape.
    pub(super) fn fit_bodies(&mut self) {
        for b in 0..self.bodies.len() {
            self.bodies[b].q = self.bodies[b].fit(&self.u, &self.mass);
            self.spread_body(b);
        }
    }

    /// The bodies' coordinates and velocities, for a saved state.
    pub(super) fn body_state(&self) -> Vec<f64> {
        self.bodies
            .iter()
            .flat_map(|b| b.q.iter().chain(&b.qd).copied())
            .collect()
    }

    /// Restores the bodies' coordinates and velocities from [`Self::body_state`].
    pub(super) fn set_body_state(&mut self, state: &[f64]) {
        let mut it = state.iter().copied();
        for b in 0..self.bodies.len() {
            let n = self.bodies[b].n();
            let body = &mut self.bodies[b];
            body.q = it.by_ref().take(n).collect();
            body.qd = it.by_ref().take(n).collect();
            self.spread_body(b);
        }
    }

    /// The number of bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// The nodes of body `b`.
    pub fn body_nodes(&self, b: usize) -> &[usize] {
        &self.bodies[b].shape.nodes
    }

    /// The coordinates (m, rad) of body `b`.
    pub fn body_coordinates(&self, b: usize) -> &[f64] {
        &self.bodies[b].q
    }

    /// The strain energy (J) of the bodies' own stiffness, q^T K_b q / 2.
    pub fn body_strain_energy(&self) -> f64 {
        self.bodies
            .iter()
            .map(|b| {
                let kq = times(&b.shape.stiffness, &b.q);
                0.5 * b.q.iter().zip(kq).map(|(q, k)| q * k).sum::<f64>()
            })
            .sum()
    }

    /// Whether node `n` belongs to a body.
    pub fn node_in_body(&self, n: usize) -> bool {
        self.node_body[n] != NO_BODY
    }

    /// The vertical displacement and velocity (m, m/s) of body `b`'s railpad seat.
    pub fn seat_motion(&self, b: usize) -> (f64, f64) {
        let body = &self.bodies[b];
        let dot = |x: &[f64]| -> f64 { body.shape.seat.iter().zip(x).map(|(s, x)| s * x).sum() };
        (dot(&body.q), dot(&body.qd))
    }

    /// Body `b` as its seat sees it: seat^T M^-1 seat (1/kg), the inverse of the mass that a
    /// force on the seat moves; 0 if the body cannot move its seat.
    pub fn seat_compliance(&self, b: usize) -> f64 {
        let body = &self.bodies[b];
        body.shape
            .seat
            .iter()
            .zip(&body.seat_response)
            .map(|(s, x)| s * x)
            .sum()
    }

    /// The motion of body `b` under a unit displacement of its seat by a force there: the
    /// nodal DOFs and their displacements (S M^-1 seat / c, c the seat's compliance), and
    /// the body's own stiffness along that motion (N/m); empty if the seat cannot move.
    pub(crate) fn seat_shape(&self, b: usize) -> (Vec<(usize, f64)>, f64) {
        let body = &self.bodies[b];
        let c = self.seat_compliance(b);
        if c <= 0.0 {
            return (Vec::new(), 0.0);
        }
        let r: Vec<f64> = body.seat_response.iter().map(|x| x / c).collect();
        let dofs = body.seat_dofs.iter().map(|&(d, x)| (d, x / c)).collect();
        let own: f64 = r
            .iter()
            .zip(times(&body.shape.stiffness, &r))
            .map(|(a, b)| a * b)
            .sum();
        (dofs, own)
    }

    /// Moves body `b` by an impulse `impulse` (N s) on its seat and the time integral
    /// `integral` (N s2) of the impulses it took over the substeps of a multi-rate coupling:
    /// qd += M^-1 seat J, q += M^-1 seat I, and the nodes the seat moves with them.
    pub(crate) fn nudge_seat(&mut self, b: usize, impulse: f64, integral: f64) {
        let body = &mut self.bodies[b];
        for ((q, qd), x) in body
            .q
            .iter_mut()
            .zip(body.qd.iter_mut())
            .zip(&body.seat_response)
        {
            *qd += x * impulse;
            *q += x * integral;
        }
        for i in 0..self.bodies[b].seat_dofs.len() {
            let (d, x) = self.bodies[b].seat_dofs[i];
            self.v[d] += x * impulse;
            self.u[d] += x * integral;
            self.mirror_dof(d);
        }
    }

    /// The reduced-vector DOFs and weights through which a force on body `b`'s seat acts
    /// and its displacement is read in the static solutions: the seat's coordinates at their
    /// slots ([`Self::reduce_bodies`]).
    pub(crate) fn seat_slots(&self, b: usize) -> Vec<(usize, f64)> {
        let body = &self.bodies[b];
        (0..body.n())
            .filter(|&j| body.shape.seat[j] != 0.0 && !body.fixed[j])
            .map(|j| (body.slot(j), body.shape.seat[j]))
            .collect()
    }

    /// A field (3 per node) onto the bodies' coordinates, E^T v: per body, S^T v over its
    /// nodes written to its slots (the first DOFs of its nodes, coordinate j at the j-th),
    /// zero at its other DOFs and at fixed coordinates. With [`Self::expand_bodies`] it
    /// gives the constrained system E^T K E of the static solutions.
    pub(crate) fn reduce_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            let r = body.project(v);
            for &node in &body.shape.nodes {
                v[3 * node..3 * node + 3].fill(0.0);
            }
            for (j, x) in r.into_iter().enumerate() {
                v[body.slot(j)] = x;
            }
        }
    }

    /// The bodies' coordinates (at their slots) spread to all their nodes, E q.
    pub(crate) fn expand_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            let q: Vec<f64> = (0..body.n())
                .map(|j| if body.fixed[j] { 0.0 } else { v[body.slot(j)] })
                .collect();
            body.spread(&q, v);
        }
    }

    /// A field onto the free coordinates of the static solutions: constrained DOFs zero,
    /// then [`Self::reduce_bodies`].
    pub(crate) fn reduce_free(&self, v: &mut [f64]) {
        for (x, &fixed) in v.iter_mut().zip(&self.fixed) {
            if fixed {
                *x = 0.0;
            }
        }
        self.reduce_bodies(v);
    }

    /// The constrained stiffness E^T K E p + K_b q for reduced coordinates `p` (3 per node,
    /// the bodies' at their slots): the operator of the static solutions.
    pub(crate) fn constrained_stiffness_times(&self, p: &[f64]) -> Vec<f64> {
        let mut full = p.to_vec();
        self.expand_bodies(&mut full);
        let mut kp = self.stiffness_times(&full);
        self.reduce_free(&mut kp);
        for body in &self.bodies {
            let q: Vec<f64> = (0..body.n())
                .map(|j| if body.fixed[j] { 0.0 } else { p[body.slot(j)] })
                .collect();
            for (j, k) in times(&body.shape.stiffness, &q).into_iter().enumerate() {
                if !body.fixed[j] {
                    kp[body.slot(j)] += k;
                }
            }
        }
        kp
    }

    /// The diagonal of the constrained stiffness (a Jacobi preconditioner): K's diagonal,
    /// per body sum_d S_dj^2 K_dd + K_b,jj at its slots (the diagonal of S^T diag(K) S).
    pub(crate) fn constrained_diagonal(&self) -> Vec<f64> {
        let mut diag = self.stiffness_diagonal();
        for (x, &fixed) in diag.iter_mut().zip(&self.fixed) {
            if fixed {
                *x = 0.0;
            }
        }
        for body in &self.bodies {
            let n = body.n();
            let mut r = vec![0.0; n];
            for (i, &node) in body.shape.nodes.iter().enumerate() {
                for c in 0..3 {
                    let k = diag[3 * node + c];
                    for (o, s) in r.iter_mut().zip(body.row(3 * i + c)) {
                        *o += s * s * k;
                    }
                }
            }
            for &node in &body.shape.nodes {
                diag[3 * node..3 * node + 3].fill(0.0);
            }
            for (j, x) in r.into_iter().enumerate() {
                if !body.fixed[j] {
                    diag[body.slot(j)] = x + body.shape.stiffness[j * n + j];
                }
            }
        }
        diag
    }

    /// Adds a point mass `kg` (> 0) at node `n` (a flexible sleeper's share of its mass),
    /// undamped. An error if the node does not exist or is in a body (whose mass was summed
    /// when it was made).
    pub(crate) fn add_nodal_mass(&mut self, n: usize, kg: f64) -> Result<(), ParameterError> {
        if n >= self.mass.len() || self.node_body[n] != NO_BODY || !(kg > 0.0 && kg.is_finite()) {
            return Err(ParameterError::new(
                "nodal_mass",
                kg,
                format!(
                    "needs a positive mass on an existing node outside rigid bodies (node {n})"
                ),
            ));
        }
        self.mass[n] += kg;
        for d in 3 * n..3 * n + 3 {
            self.update_coefficients(d);
        }
        Ok(())
    }

    /// Moves DOF `d` (3 per node) by a velocity change `dv` and a displacement change `du`
    /// (the substeps of a multi-rate coupling); a constrained DOF stays.
    pub(crate) fn nudge_dof(&mut self, d: usize, dv: f64, du: f64) {
        if !self.fixed[d] {
            self.v[d] += dv;
            self.u[d] += du;
            self.mirror_dof(d);
        }
    }
}
