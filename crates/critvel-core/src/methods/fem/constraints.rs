//! Kinematic constraints of the hexahedral model beyond its faces: bodies of nodes whose
//! motion is a linear function of a few generalized coordinates (sleepers embedded in the
//! ballast, thesis §6.5.1: rigid in translation, or pitching and bending as a beam,
//! [`super::sleeper_beam`]). The solver ([`super::Explicit`]) owns them as one value and
//! hands them what they read of its state (the lumped masses, the constrained DOFs, the
//! nodes' damping, the net force of a step) and the displacements and velocities of the
//! bodies' nodes, which they write.
//!
//! A body's nodes move as u = S q: S (3 rows per node, one column per coordinate) is its
//! shape, q its coordinates. Its equations of motion are the model's projected on S
//! (Rayleigh-Ritz): the mass S^T M S of its nodes' lumped masses, the forces S^T f of the
//! mesh on its nodes, its own stiffness K_b on q (a beam's bending; none for a rigid body),
//! and the diagonal damping of its nodes S^T D S taken at the centred velocity, as for every
//! node (`explicit`). Constraining motion lowers no eigenvalue bound of the mesh (the Rayleigh
//! quotient on a subspace); a body's own stiffness adds at most its largest omega^2 on its
//! mass (Weyl's inequality), which the stable step takes in ([`Constraints::omega2`]).

mod body;

pub use body::BodyShape;
use body::{fixed_coordinates, times, Body};

use super::error::FemError;
use crate::error::ParameterError;

/// The body index of a node in no body.
const NO_BODY: u32 = u32::MAX;

/// The bodies of a model (module docs) and where their nodes lie.
pub struct Constraints {
    bodies: Vec<Body>,
    /// The body of each node (`NO_BODY` for none).
    node_body: Vec<u32>,
    /// Per node plane (k), whether it holds nodes of a body: the solver updates those planes
    /// after the bodies, not in the kernel's sweep.
    body_planes: Vec<bool>,
    /// Nodes per node plane.
    plane: usize,
    /// The largest omega^2 (rad2/s2) of the bodies' own stiffness on their mass.
    omega2: f64,
}

impl Constraints {
    /// No bodies, on a grid of `planes` node planes (k) of `plane` nodes each.
    pub(super) fn new(planes: usize, plane: usize) -> Self {
        Self {
            bodies: Vec::new(),
            node_body: vec![NO_BODY; planes * plane],
            body_planes: vec![false; planes],
            plane,
            omega2: 0.0,
        }
    }

    /// Makes the nodes of `shape` one body on its coordinates, of the lumped masses
    /// `nodal_mass` (kg per node) and with the coordinates that the constrained DOFs `fixed`
    /// (3 per node) hold at zero; returns its index. An error if the shape is inconsistent
    /// or its mass singular ([`FemError::Parameter`]), or a node does not exist or is
    /// already in a body ([`FemError::BodyNode`]).
    pub(super) fn add(
        &mut self,
        shape: BodyShape,
        nodal_mass: &[f64],
        fixed: &[bool],
    ) -> Result<usize, FemError> {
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
            if node >= nodal_mass.len() || self.node_body[node] != NO_BODY {
                return Err(FemError::BodyNode { body: index, node });
            }
        }
        let Some(body) = Body::new(shape, nodal_mass, fixed) else {
            return Err(bad("has no mass along one of its coordinates"));
        };
        for &node in &body.shape.nodes {
            self.node_body[node] = index as u32;
            self.body_planes[node / self.plane] = true;
        }
        self.omega2 = self.omega2.max(body.omega2());
        self.bodies.push(body);
        Ok(index)
    }

    /// The largest omega^2 (rad2/s2) of the bodies' own stiffness on their mass over their
    /// free coordinates (0 without bending bodies), which the stable step takes in.
    pub(super) fn omega2(&self) -> f64 {
        self.omega2
    }

    /// Per node plane (k), whether it holds nodes of a body.
    pub(super) fn body_planes(&self) -> &[bool] {
        &self.body_planes
    }

    /// The nodes of every body.
    pub(super) fn all_nodes(&self) -> impl Iterator<Item = usize> + '_ {
        self.bodies
            .iter()
            .flat_map(|b| b.shape.nodes.iter().copied())
    }

    /// The coordinates that the constrained DOFs `fixed` (3 per node) hold, again (after
    /// constraints change): held at rest.
    pub(super) fn refix(&mut self, fixed: &[bool]) {
        for body in &mut self.bodies {
            body.fixed = fixed_coordinates(&body.shape, fixed);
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

    /// Every body's velocity update for the step `dt` (s) and its nodes' diagonal damping
    /// (`alpha_mass` per node plus `dashpot` per DOF, N s/m).
    pub(super) fn refresh(&mut self, dt: f64, alpha_mass: &[f64], dashpot: &[f64]) {
        for body in &mut self.bodies {
            body.refresh(dt, alpha_mass, dashpot);
        }
    }

    /// [`Self::refresh`] of body `b` alone.
    pub(super) fn refresh_body(&mut self, b: usize, dt: f64, alpha_mass: &[f64], dashpot: &[f64]) {
        self.bodies[b].refresh(dt, alpha_mass, dashpot);
    }

    /// Every body's new coordinate velocities from the net force `f` (N, 3 per node), kept
    /// until [`Self::advance`].
    pub(super) fn update_velocities(&mut self, f: &[f64]) {
        for body in &mut self.bodies {
            body.update_velocity(f);
        }
    }

    /// Each body's coordinate velocities to those of [`Self::update_velocities`], its
    /// coordinates moved by `dt` qd, and its nodes' displacements `u` and velocities `v` with
    /// them.
    pub(super) fn advance(&mut self, dt: f64, u: &mut [f64], v: &mut [f64]) {
        for body in &mut self.bodies {
            body.advance(dt);
            body.spread_motion(u, v);
        }
    }

    /// Each body's coordinates fitted to the nodal displacements `u` (after they were set
    /// from outside; `nodal_mass` the lumped masses, kg), and its nodes moved onto its shape
    /// (`u` and the velocities `v`).
    pub(super) fn fit(&mut self, u: &mut [f64], v: &mut [f64], nodal_mass: &[f64]) {
        for body in &mut self.bodies {
            body.q = body.fit(u, nodal_mass);
            body.spread_motion(u, v);
        }
    }

    /// The bodies' coordinates and velocities, for a saved state.
    pub(super) fn state(&self) -> Vec<f64> {
        self.bodies
            .iter()
            .flat_map(|b| b.q.iter().chain(&b.qd).copied())
            .collect()
    }

    /// Restores the bodies' coordinates and velocities from [`Self::state`], and their
    /// nodes' displacements `u` and velocities `v`.
    pub(super) fn set_state(&mut self, state: &[f64], u: &mut [f64], v: &mut [f64]) {
        let mut it = state.iter().copied();
        for body in &mut self.bodies {
            let n = body.n();
            body.q = it.by_ref().take(n).collect();
            body.qd = it.by_ref().take(n).collect();
            body.spread_motion(u, v);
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
        self.bodies.iter().map(Body::strain_energy).sum()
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
    pub(super) fn seat_shape(&self, b: usize) -> (Vec<(usize, f64)>, f64) {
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
    /// qd += M^-1 seat J, q += M^-1 seat I, and the nodes the seat moves with them (their
    /// velocities `v` and displacements `u`, the DOFs of [`Self::seat_dofs`]).
    pub(super) fn nudge_seat(
        &mut self,
        b: usize,
        (impulse, integral): (f64, f64),
        u: &mut [f64],
        v: &mut [f64],
    ) {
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
        for &(d, x) in &body.seat_dofs {
            v[d] += x * impulse;
            u[d] += x * integral;
        }
    }

    /// The nodal DOFs that a force on body `b`'s seat moves.
    pub(super) fn seat_dofs(&self, b: usize) -> impl Iterator<Item = usize> + '_ {
        self.bodies[b].seat_dofs.iter().map(|&(d, _)| d)
    }

    /// The reduced-vector DOFs and weights through which a force on body `b`'s seat acts
    /// and its displacement is read in the static solutions: the seat's coordinates at their
    /// slots ([`Self::reduce`]).
    pub(super) fn seat_slots(&self, b: usize) -> Vec<(usize, f64)> {
        let body = &self.bodies[b];
        (0..body.n())
            .filter(|&j| body.shape.seat[j] != 0.0 && !body.fixed[j])
            .map(|j| (body.slot(j), body.shape.seat[j]))
            .collect()
    }

    /// A field (3 per node) onto the bodies' coordinates, E^T v: per body, S^T v over its
    /// nodes written to its slots (the first DOFs of its nodes, coordinate j at the j-th),
    /// zero at its other DOFs and at fixed coordinates. With [`Self::expand`] it gives the
    /// constrained system E^T K E of the static solutions.
    pub(super) fn reduce(&self, v: &mut [f64]) {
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
    pub(super) fn expand(&self, v: &mut [f64]) {
        for body in &self.bodies {
            let q: Vec<f64> = (0..body.n())
                .map(|j| if body.fixed[j] { 0.0 } else { v[body.slot(j)] })
                .collect();
            body.spread(&q, v);
        }
    }

    /// Adds the bodies' own stiffness K_b q for the reduced coordinates `p` (the bodies' at
    /// their slots) into `kp`, at the same slots.
    pub(super) fn add_own_stiffness(&self, p: &[f64], kp: &mut [f64]) {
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
    }

    /// The diagonal of K (N/m, 3 per node, zero at constrained DOFs) onto the bodies'
    /// coordinates, in place: per body sum_d S_dj^2 K_dd + K_b,jj at its slots (the diagonal
    /// of S^T diag(K) S plus the body's own), zero at its other DOFs.
    pub(super) fn reduce_diagonal(&self, diag: &mut [f64]) {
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
    }
}
