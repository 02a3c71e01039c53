//! Kinematic constraints of the hexahedral model beyond its faces: rigid bodies of nodes
//! moving together in translation (sleepers embedded in the ballast, thesis §6.5.1), point
//! masses on nodes (a flexible sleeper's share of its mass), and the velocity and displacement
//! nudges through which the multi-rate coupling ([`super::coupled`]) moves the supports of
//! the railpads within the soil's step.

use super::error::FemError;
use super::explicit::Explicit;
use crate::error::ParameterError;

/// A rigid body of nodes moving together in translation (a sleeper embedded in the ballast):
/// its velocity changes by the sum of its nodes' forces over the sum of their masses.
#[derive(Debug, Clone)]
pub(crate) struct RigidBody {
    pub nodes: Vec<usize>,
    /// Sum of its nodes' masses (kg).
    pub mass: f64,
    /// Components constrained at one of its nodes (then for the whole body).
    pub fixed: [bool; 3],
}

/// The body index of a node in no body.
pub(crate) const NO_BODY: u32 = u32::MAX;

impl RigidBody {
    /// The body's velocity after a step of `dt` from its velocity `v` (at its first node's
    /// DOFs of the velocity field) under the forces `f` (N, 3 per node: minus the net
    /// force), with its nodes' diagonal damping `alpha_mass` (per node) and `dashpot` (per
    /// DOF) taken at the centred velocity.
    pub fn velocity_after(
        &self,
        v: &[f64],
        f: &[f64],
        alpha_mass: &[f64],
        dashpot: &[f64],
        dt: f64,
    ) -> [f64; 3] {
        let first = 3 * self.nodes[0];
        std::array::from_fn(|c| {
            if self.fixed[c] {
                return 0.0;
            }
            let (mut force, mut damping) = (0.0, 0.0);
            for &n in &self.nodes {
                force += f[3 * n + c];
                damping += alpha_mass[n] + dashpot[3 * n + c];
            }
            let h = 0.5 * dt * damping;
            ((self.mass - h) * v[first + c] + dt * force) / (self.mass + h)
        })
    }
}

impl Explicit {
    /// Makes `nodes` one rigid body moving in translation (a sleeper: the nodes of its
    /// elements), with the sum of their masses; returns its index. Constraining motion
    /// lowers no bound of the stable step (Rayleigh quotients on a subspace), so the step is
    /// unchanged. An error if the list is empty ([`FemError::Parameter`]) or a node does not
    /// exist or is already in a body ([`FemError::BodyNode`]).
    pub fn add_rigid_body(&mut self, nodes: Vec<usize>) -> Result<usize, FemError> {
        let index = self.bodies.len();
        if nodes.is_empty() {
            return Err(ParameterError::new("rigid body", index as f64, "has no nodes").into());
        }
        let mut fixed = [false; 3];
        for &n in &nodes {
            if n >= self.mass.len() || self.node_body[n] != NO_BODY {
                return Err(FemError::BodyNode {
                    body: index,
                    node: n,
                });
            }
            for (c, f) in fixed.iter_mut().enumerate() {
                *f |= self.fixed[3 * n + c];
            }
        }
        let plane = self.grid.x.nodes().len() * self.grid.y.nodes().len();
        for &n in &nodes {
            self.node_body[n] = index as u32;
            self.body_planes[n / plane] = true;
        }
        let mass = nodes.iter().map(|&n| self.mass[n]).sum();
        // The body's nodes are updated as the body (see `refresh_update`).
        for &n in &nodes {
            self.keep[3 * n..3 * n + 3].fill(0.0);
            self.gain[3 * n..3 * n + 3].fill(0.0);
        }
        self.bodies.push(RigidBody { nodes, mass, fixed });
        Ok(index)
    }

    /// The number of rigid bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// The nodes of rigid body `b`.
    pub fn body_nodes(&self, b: usize) -> &[usize] {
        &self.bodies[b].nodes
    }

    /// A field (3 per node) onto the rigid bodies' coordinates: per body and component the
    /// sum over its nodes at its first node, zero at the others (and zero where the body's
    /// component is constrained). With [`Self::expand_bodies`] it gives the stiffness of the
    /// constrained system, E^T K E.
    pub(crate) fn reduce_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            for c in 0..3 {
                let mut sum = 0.0;
                for &n in &body.nodes {
                    sum += v[3 * n + c];
                    v[3 * n + c] = 0.0;
                }
                v[3 * body.nodes[0] + c] = if body.fixed[c] { 0.0 } else { sum };
            }
        }
    }

    /// The bodies' coordinates (at their first nodes) copied to all their nodes.
    pub(crate) fn expand_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            for c in 0..3 {
                let value = v[3 * body.nodes[0] + c];
                for &n in &body.nodes {
                    v[3 * n + c] = value;
                }
            }
        }
    }

    /// Whether component `c` of rigid body `b` is constrained.
    pub fn body_fixed(&self, b: usize, c: usize) -> bool {
        self.bodies[b].fixed[c]
    }

    /// The mass of rigid body `b` (kg).
    pub fn body_mass(&self, b: usize) -> f64 {
        self.bodies[b].mass
    }

    /// Whether node `n` belongs to a rigid body.
    pub fn node_in_body(&self, n: usize) -> bool {
        self.node_body[n] != NO_BODY
    }

    /// Displacement and velocity of rigid body `b` in component `c`.
    pub fn body_motion(&self, b: usize, c: usize) -> (f64, f64) {
        let d = 3 * self.bodies[b].nodes[0] + c;
        (self.u[d], self.v[d])
    }

    /// Moves rigid body `b` in component `c` by a velocity change `dv` and a displacement
    /// change `du` (the substeps of a multi-rate coupling); a constrained component stays.
    pub(crate) fn nudge_body(&mut self, b: usize, c: usize, dv: f64, du: f64) {
        if self.bodies[b].fixed[c] {
            return;
        }
        for i in 0..self.bodies[b].nodes.len() {
            let d = 3 * self.bodies[b].nodes[i] + c;
            self.v[d] += dv;
            self.u[d] += du;
            self.mirror_dof(d);
        }
    }

    /// Adds a point mass `kg` (> 0) at node `n` (a flexible sleeper's share of its mass),
    /// undamped. An error if the node does not exist or is in a rigid body (whose mass was
    /// summed when it was made).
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
