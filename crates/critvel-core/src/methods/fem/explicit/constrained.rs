//! The solver with what is attached to its nodes beyond the faces: the bodies of its
//! [`Constraints`] (their stable step, their nodes' update, the seat nudges of the multi-rate
//! coupling), point masses on nodes (a flexible sleeper's share of its mass), the velocity
//! and displacement nudges through which the coupling ([`super::super::coupled`]) moves the
//! supports of the railpads within the soil's step, and the constrained operators of the
//! static solutions ([`super::super::statics`]).

use super::super::constraints::{BodyShape, Constraints};
use super::super::error::FemError;
use super::Explicit;
use crate::error::ParameterError;

impl Explicit {
    /// The bodies on the model's nodes.
    pub fn constraints(&self) -> &Constraints {
        &self.constraints
    }

    /// Makes `nodes` one rigid body moving in translation (a sleeper: the nodes of its
    /// elements), with the sum of their masses; returns its index ([`Self::add_body`]).
    pub fn add_rigid_body(&mut self, nodes: Vec<usize>) -> Result<usize, FemError> {
        self.add_body(BodyShape::translation(nodes))
    }

    /// Makes the nodes of `shape` one body on its coordinates (`constraints` module docs);
    /// returns its index. The stable step takes in the body's own stiffness (the largest
    /// omega^2 of the bodies on their mass added to the mesh's, Weyl's bound); a time step
    /// above the lowered bound is lowered in proportion. An error if the shape is
    /// inconsistent or its mass singular ([`FemError::Parameter`]), or a node does not exist
    /// or is already in a body ([`FemError::BodyNode`]).
    pub fn add_body(&mut self, shape: BodyShape) -> Result<usize, FemError> {
        let index = self.constraints.add(shape, &self.mass, &self.fixed)?;
        let bound = 2.0 / ((2.0 / self.mesh_stable).powi(2) + self.constraints.omega2()).sqrt();
        if bound < self.stable {
            self.dt *= bound / self.stable;
            self.stable = bound;
            self.refresh_update();
        } else {
            // The bodies' nodes are updated as the bodies (`update_coefficients`).
            let nodes = self.constraints.body_nodes(index).to_vec();
            for d in nodes.iter().flat_map(|&n| 3 * n..3 * n + 3) {
                self.update_coefficients(d);
            }
            let (dt, alpha_mass, dashpot) = (self.dt, &self.alpha_mass, &self.dashpot);
            self.constraints
                .refresh_body(index, dt, alpha_mass, dashpot);
        }
        Ok(index)
    }

    /// Copies u and v of the bodies' nodes into the single-precision fields, if any (after
    /// the bodies moved them).
    pub(super) fn mirror_bodies(&mut self) {
        let plane = self.plane_nodes();
        if let Some(single) = &mut self.single {
            for n in self.constraints.all_nodes() {
                single.mirror_node(plane, n, &self.u, &self.v);
            }
        }
    }

    /// Moves body `b` by an impulse `impulse` (N s) on its seat and the time integral
    /// `integral` (N s2) of the impulses it took over the substeps of a multi-rate coupling
    /// ([`Constraints::nudge_seat`]), and the nodes the seat moves with them.
    pub(crate) fn nudge_seat(&mut self, b: usize, impulse: f64, integral: f64) {
        let (u, v) = (&mut self.u, &mut self.v);
        self.constraints.nudge_seat(b, (impulse, integral), u, v);
        let plane = self.plane_nodes();
        if let Some(single) = &mut self.single {
            for d in self.constraints.seat_dofs(b) {
                single.mirror_dof(plane, d, &self.u, &self.v);
            }
        }
    }

    /// Adds a point mass `kg` (> 0) at node `n` (a flexible sleeper's share of its mass),
    /// undamped. An error if the node does not exist or is in a body (whose mass was summed
    /// when it was made).
    pub(crate) fn add_nodal_mass(&mut self, n: usize, kg: f64) -> Result<(), ParameterError> {
        if n >= self.mass.len() || self.constraints.node_in_body(n) || !(kg > 0.0 && kg.is_finite())
        {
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

    /// A field onto the free coordinates of the static solutions: constrained DOFs zero,
    /// then onto the bodies' coordinates ([`Constraints::reduce`]).
    pub(crate) fn reduce_free(&self, v: &mut [f64]) {
        for (x, &fixed) in v.iter_mut().zip(&self.fixed) {
            if fixed {
                *x = 0.0;
            }
        }
        self.constraints.reduce(v);
    }

    /// The constrained stiffness E^T K E p + K_b q for reduced coordinates `p` (3 per node,
    /// the bodies' at their slots): the operator of the static solutions.
    pub(crate) fn constrained_stiffness_times(&self, p: &[f64]) -> Vec<f64> {
        let mut full = p.to_vec();
        self.constraints.expand(&mut full);
        let mut kp = self.stiffness_times(&full);
        self.reduce_free(&mut kp);
        self.constraints.add_own_stiffness(p, &mut kp);
        kp
    }

    /// The diagonal of the constrained stiffness (a Jacobi preconditioner): K's diagonal,
    /// zero at constrained DOFs, onto the bodies' coordinates
    /// ([`Constraints::reduce_diagonal`]).
    pub(crate) fn constrained_diagonal(&self) -> Vec<f64> {
        let mut diag = self.stiffness_diagonal();
        for (x, &fixed) in diag.iter_mut().zip(&self.fixed) {
            if fixed {
                *x = 0.0;
            }
        }
        self.constraints.reduce_diagonal(&mut diag);
        diag
    }
}
