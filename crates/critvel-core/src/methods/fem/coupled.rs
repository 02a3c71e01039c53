//! The rail on railpads on the hexahedral model, with multi-rate time stepping (thesis §6.3.1): the
//! rail ([`super::beam::RailBeam`]) needs a step 10-70 times below the soil's, so the system is
//! integrated by impulse multiple time stepping (r-RESPA, Tuckerman, Berne & Martyna 1992):
//! the forces are split into slow ones (the soil's internal, damping and boundary forces) and
//! fast ones (the rail's bending, the moving loads and the railpads, which act on the rail and
//! on the pads' bodies). Per soil step dt = m dt_rail:
//!
//! 1. slow kick of every soil DOF by dt times its slow accelerations, and the drift of all but
//!    the pads' bodies (one fused pass, `Explicit::step_holding`);
//! 2. m fast substeps of dt_rail: the railpad forces F = k_p (w - u_p) + c_p (v_w - v_p) and the
//!    rail's forces kick the rail and the pads' bodies, which then drift.
//!
//! Each part is a leapfrog step and their composition is symplectic: without damping the
//! energy does not drift (tested), and the soil's step is limited by the soil alone, the
//! railpads being integrated with the rail's step. With m = 1 it is the single-rate scheme up
//! to the time level of the pads' damping (the pad dashpot reads the body's velocity after
//! the slow kick). A pad on a light body (no sleepers: one node) is a fast oscillator
//! sqrt(k_p / m); the impulse scheme needs the soil's step well below its half period.
//!
//! A pad rests on a rigid body (an embedded sleeper) or on a **footprint**: nodes with weights
//! w_i (sum 1) that share its force, F w_i each, and whose weighted mean displacement
//! u = sum w_i u_i it reads (a flexible sleeper: the uniform load and averaged displacement of
//! the semi-analytical model's strip, thesis eq. 4.3). Through the substeps the mean moves as
//! a scalar of mass 1 / sum (w_i^2 / m_i); the nodes then take their shares of the impulses,
//! w_i J / m_i in velocity and w_i dt sum J_s / m_i in displacement, which moves their mean
//! exactly as the scalar moved (constrained nodes stay at rest, their share going into the
//! constraint).

use super::beam::RailBeam;
use super::error::FemError;
use super::explicit::Explicit;
use super::state::{StateError, StateReader, StateWriter};
use crate::error::ParameterError;

/// What a railpad rests on.
#[derive(Debug, Clone, PartialEq)]
pub enum PadSupport {
    /// A rigid body of the hexahedral model ([`Explicit::add_rigid_body`]; its z motion): an
    /// embedded sleeper, or a single node.
    Body(usize),
    /// Nodes and weights (sum 1) sharing the pad's force and averaged for its displacement: a
    /// flexible sleeper on the ballast.
    Footprint(Vec<(usize, f64)>),
}

impl PadSupport {
    /// The z DOFs (3 n + 2) and weights through which a force acts on the support and its
    /// mean displacement is read: a body's first node (its nodes move together, its force is
    /// their sum) or the footprint's nodes.
    pub(crate) fn dofs(&self, soil: &Explicit) -> Vec<(usize, f64)> {
        match self {
            PadSupport::Body(b) => vec![(3 * soil.body_nodes(*b)[0] + 2, 1.0)],
            PadSupport::Footprint(nodes) => nodes.iter().map(|&(n, w)| (3 * n + 2, w)).collect(),
        }
    }
}

/// A railpad: a spring-dashpot between a rail node and its support in the hexahedral model.
#[derive(Debug, Clone, PartialEq)]
pub struct Railpad {
    /// Rail node index.
    pub rail_node: usize,
    /// What it rests on.
    pub support: PadSupport,
    /// Stiffness (N/m) and damping (N s/m) of the pad.
    pub stiffness: f64,
    pub damping: f64,
}

/// Rail, railpads and the hexahedral model, stepped together.
pub struct CoupledTrack {
    soil: Explicit,
    rail: RailBeam,
    pads: Vec<Railpad>,
    substeps: usize,
    /// The z DOFs of the pads' supports' nodes: moved by the substeps, not by the soil's drift.
    pad_dofs: Vec<usize>,
    /// Scratch: the loads on the rail of one substep, the pads' forces on it, the pads'
    /// supports through the substeps.
    loads: Vec<(f64, f64)>,
    nodal: Vec<(usize, f64)>,
    supports: Vec<Scalar>,
}

/// A pad's support moving as a scalar through the substeps: mean z displacement and velocity,
/// mass, whether it may move, and the impulse J (N s) and the sum of the impulses after each
/// substep.
#[derive(Debug, Clone, Copy)]
struct Scalar {
    u: f64,
    v: f64,
    mass: f64,
    free: bool,
    impulse: f64,
    impulse_sum: f64,
}

impl CoupledTrack {
    /// Couples `rail` to `soil` through `pads`, the rail taking `substeps` steps per soil step:
    /// the soil's step becomes `substeps` times the rail's, which must stay below the soil's
    /// stable step (an error names both). Footprints that share a node are
    /// [`FemError::SharedFootprint`].
    pub fn new(
        mut soil: Explicit,
        rail: RailBeam,
        pads: Vec<Railpad>,
        substeps: usize,
    ) -> Result<Self, FemError> {
        if substeps == 0 {
            return Err(ParameterError::new(
                "substeps",
                0.0,
                "the rail needs at least one step per soil step",
            )
            .into());
        }
        let n_rail = rail.deflections().len();
        let mut used_body = vec![false; soil.body_count()];
        let mut used_node = vec![false; soil.masses().len()];
        let mut pad_dofs = Vec::new();
        for (i, p) in pads.iter().enumerate() {
            let bad = |why: &str| {
                Err(ParameterError::new(
                    "railpads",
                    i as f64 + 1.0,
                    format!("railpad {}: {why}", i + 1),
                )
                .into())
            };
            if p.rail_node >= n_rail {
                return bad("its rail node does not exist");
            }
            match &p.support {
                PadSupport::Body(b) => {
                    if *b >= used_body.len() || used_body[*b] {
                        return bad("its body does not exist or has a pad already");
                    }
                    used_body[*b] = true;
                    pad_dofs.extend(soil.body_nodes(*b).iter().map(|n| 3 * n + 2));
                }
                PadSupport::Footprint(nodes) => {
                    let total: f64 = nodes.iter().map(|&(_, w)| w).sum();
                    if nodes.is_empty() || (total - 1.0).abs() > 1e-9 {
                        return bad("a footprint needs nodes whose weights sum to 1");
                    }
                    for &(n, w) in nodes {
                        if n < used_node.len() && used_node[n] {
                            return Err(FemError::SharedFootprint { pad: i + 1 });
                        }
                        if n >= used_node.len() || w.is_nan() || w <= 0.0 || soil.node_in_body(n) {
                            return bad("a footprint node does not exist or is in a rigid body, or has a weight <= 0");
                        }
                        used_node[n] = true;
                        pad_dofs.push(3 * n + 2);
                    }
                }
            }
        }
        let dt = substeps as f64 * rail.time_steps().1;
        let limit = Self::soil_step_limit(&soil);
        if dt > limit {
            return Err(ParameterError::new(
                "substeps",
                substeps as f64,
                format!(
                    "{substeps} rail steps of {:.3e} s exceed the soil's stable step {limit:.3e} s: the run would be unstable",
                    rail.time_steps().1
                ),
            )
            .into());
        }
        soil.set_time_step(dt)?;
        Ok(Self {
            soil,
            rail,
            pads,
            substeps,
            pad_dofs,
            loads: Vec::new(),
            nodal: Vec::new(),
            supports: Vec::new(),
        })
    }

    /// The mean z displacement and velocity (m, m/s) of pad `p`'s support, its mass for the
    /// substeps (kg) and whether it may move.
    fn support_state(&self, p: &Railpad) -> Scalar {
        let soil = &self.soil;
        let (u, v, mass, free) = match &p.support {
            PadSupport::Body(b) => {
                let (u, v) = soil.body_motion(*b, 2);
                (u, v, soil.body_mass(*b), !soil.body_fixed(*b, 2))
            }
            PadSupport::Footprint(nodes) => {
                // Constrained nodes (a fixed end) stay at rest and pass their share on.
                let (mut u, mut v, mut compliance) = (0.0, 0.0, 0.0);
                for &(n, w) in nodes {
                    let d = 3 * n + 2;
                    u += w * soil.displacements()[d];
                    v += w * soil.velocities()[d];
                    if !soil.constrained()[d] {
                        compliance += w * w / soil.masses()[n];
                    }
                }
                let free = compliance > 0.0;
                (u, v, if free { 1.0 / compliance } else { 0.0 }, free)
            }
        };
        Scalar {
            u,
            v,
            mass,
            free,
            impulse: 0.0,
            impulse_sum: 0.0,
        }
    }

    /// The mean z displacement (m) of pad `p`'s support.
    pub fn support_displacement(&self, p: &Railpad) -> f64 {
        self.support_state(p).u
    }

    /// The soil's step limit: its current step (the railpads are integrated with the rail's
    /// step, not the soil's).
    pub(crate) fn soil_step_limit(soil: &Explicit) -> f64 {
        soil.time_step()
    }

    /// The largest number of rail substeps per soil step that the soil's stable step allows.
    pub fn max_substeps(soil: &Explicit, rail: &RailBeam) -> usize {
        ((Self::soil_step_limit(soil) / rail.time_steps().1).floor() as usize).max(1)
    }

    /// Rail substeps per soil step.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// The hexahedral model.
    pub fn soil(&self) -> &Explicit {
        &self.soil
    }

    /// The rail.
    pub fn rail(&self) -> &RailBeam {
        &self.rail
    }

    /// Kinetic and strain energy (J) of the soil, the rail and the railpads (the velocities
    /// at the last half step).
    pub fn energy(&self) -> (f64, f64) {
        let soil = &self.soil;
        let (u, v) = (soil.displacements(), soil.velocities());
        let kinetic: f64 = v
            .iter()
            .enumerate()
            .map(|(d, v)| 0.5 * soil.masses()[d / 3] * v * v)
            .sum();
        let ku = soil.stiffness_times(u);
        let strain: f64 = 0.5 * u.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>();
        let pads: f64 = self
            .pads
            .iter()
            .map(|p| {
                let d = self.rail.deflections()[p.rail_node] - self.support_displacement(p);
                0.5 * p.stiffness * d * d
            })
            .sum();
        let (rail_kinetic, rail_strain) = self.rail.energy();
        (kinetic + rail_kinetic, strain + rail_strain + pads)
    }

    /// Saves what a step changes: the soil's and the rail's motion (the pads' supports are
    /// nodes of the soil; the substeps' scratch is rebuilt every step).
    pub fn save_state(&self, w: &mut StateWriter) {
        self.soil.save_state(w);
        self.rail.save_state(w);
    }

    /// Restores a state saved by [`Self::save_state`] on the same model.
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        self.soil.load_state(r)?;
        self.rail.load_state(r)
    }

    /// The railpads.
    pub fn pads(&self) -> &[Railpad] {
        &self.pads
    }

    /// One soil step. Each rail substep, `loads(t, rail, out)` pushes the point loads on the
    /// rail (position m, force N downward) at time t into `out` (cleared before): moving
    /// constant loads, or the contact forces of vehicles that it steps over the rail.
    pub fn step(&mut self, mut loads: impl FnMut(f64, &RailBeam, &mut Vec<(f64, f64)>)) {
        // The slow kick of everything and the drift of all but the pads' bodies, fused.
        self.soil.step_holding(None, &self.pad_dofs);
        let dt = self.rail.time_steps().1;
        // The pads' supports move as scalars through the substeps (mean z motion), written to
        // their nodes once at the end.
        let mut supports = std::mem::take(&mut self.supports);
        supports.clear();
        supports.extend(self.pads.iter().map(|p| self.support_state(p)));
        self.supports = supports;
        for _ in 0..self.substeps {
            self.nodal.clear();
            for (p, s) in self.pads.iter().zip(&mut self.supports) {
                let f = p.stiffness * (self.rail.deflections()[p.rail_node] - s.u)
                    + p.damping * (self.rail.velocities()[p.rail_node] - s.v);
                self.nodal.push((p.rail_node, -f));
                // Kick and drift of the pad's support with the rail's step.
                if s.free {
                    s.impulse += dt * f;
                    s.impulse_sum += s.impulse;
                    s.v += dt * f / s.mass;
                    s.u += dt * s.v;
                }
            }
            self.loads.clear();
            loads(self.rail.time(), &self.rail, &mut self.loads);
            self.rail.step_with(&self.loads, &self.nodal);
        }
        let soil_dt = dt * self.substeps as f64;
        for (p, s) in self.pads.iter().zip(&self.supports) {
            match &p.support {
                PadSupport::Body(b) => {
                    let (u0, v0) = self.soil.body_motion(*b, 2);
                    self.soil.nudge_body(*b, 2, s.v - v0, s.u - u0);
                }
                PadSupport::Footprint(nodes) => {
                    // Held from the soil's drift: each node drifts by its own velocity and
                    // takes its share of the impulses.
                    for &(n, w) in nodes {
                        let d = 3 * n + 2;
                        let share = w / self.soil.masses()[n];
                        let du = soil_dt * self.soil.velocities()[d] + share * dt * s.impulse_sum;
                        self.soil.nudge_dof(d, share * s.impulse, du);
                    }
                }
            }
        }
    }
}
