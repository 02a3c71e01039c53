//! The rail on railpads on the hexahedral model, with multi-rate time stepping (SPEC §5): the
//! rail ([`super::beam::RailBeam`]) needs a step 10-70 times below the soil's, so the system is
//! integrated by impulse multiple time stepping (r-RESPA, Tuckerman, Berne & Martyna 1992):
//! the forces are split into slow ones (the soil's internal, damping and boundary forces) and
//! fast ones (the rail's bending, the moving loads and the railpads, which act on the rail and
//! on the pads' bodies). Per soil step dt = m dt_rail:
//!
//! 1. slow kick of every soil DOF by dt times its slow accelerations, and the drift of all but
//!    the pads' bodies (one fused pass, [`Explicit::step_holding`]);
//! 2. m fast substeps of dt_rail: the railpad forces F = k_p (w - u_p) + c_p (v_w - v_p) and the
//!    rail's forces kick the rail and the pads' bodies, which then drift.
//!
//! Each part is a leapfrog step and their composition is symplectic: without damping the
//! energy does not drift (tested), and the soil's step is limited by the soil alone, the
//! railpads being integrated with the rail's step. With m = 1 it is the single-rate scheme up
//! to the time level of the pads' damping (the pad dashpot reads the body's velocity after
//! the slow kick). A pad on a light body (no sleepers: one node) is a fast oscillator
//! sqrt(k_p / m); the impulse scheme needs the soil's step well below its half period.

use super::beam::RailBeam;
use super::explicit::Explicit;
use crate::error::ParameterError;

/// A railpad: a spring-dashpot between a rail node and a rigid body of the hexahedral model
/// (a sleeper, or a single node).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Railpad {
    /// Rail node index.
    pub rail_node: usize,
    /// Rigid body of the hexahedral model ([`Explicit::add_rigid_body`]; its z motion).
    pub body: usize,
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
    /// The z DOFs of the pads' bodies' nodes: moved by the substeps, not by the soil's drift.
    pad_dofs: Vec<usize>,
    /// Scratch: the loads on the rail of one substep, the pads' forces on it, the pads'
    /// bodies' (u, v, free) through the substeps.
    loads: Vec<(f64, f64)>,
    nodal: Vec<(usize, f64)>,
    bodies: Vec<(f64, f64, bool)>,
}

impl CoupledTrack {
    /// Couples `rail` to `soil` through `pads`, the rail taking `substeps` steps per soil step:
    /// the soil's step becomes `substeps` times the rail's, which must stay below the soil's
    /// stable step (an error names both).
    pub fn new(
        mut soil: Explicit,
        rail: RailBeam,
        pads: Vec<Railpad>,
        substeps: usize,
    ) -> Result<Self, ParameterError> {
        if substeps == 0 {
            return Err(ParameterError::new(
                "substeps",
                0.0,
                "the rail needs at least one step per soil step",
            ));
        }
        let n_rail = rail.deflections().len();
        let n_bodies = soil.body_count();
        let mut used = vec![false; n_bodies];
        for (i, p) in pads.iter().enumerate() {
            if p.rail_node >= n_rail || p.body >= n_bodies || used[p.body] {
                return Err(ParameterError::new(
                    "railpads",
                    i as f64 + 1.0,
                    "a railpad connects a node or body that does not exist or has a pad already",
                ));
            }
            used[p.body] = true;
        }
        let pad_dofs = pads
            .iter()
            .flat_map(|p| soil.body_nodes(p.body).iter().map(|n| 3 * n + 2))
            .collect();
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
            ));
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
            bodies: Vec::new(),
        })
    }

    /// The soil's step limit: its current step (the railpads are integrated with the rail's
    /// step, not the soil's).
    pub fn soil_step_limit(soil: &Explicit) -> f64 {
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
                let d = self.rail.deflections()[p.rail_node] - soil.body_motion(p.body, 2).0;
                0.5 * p.stiffness * d * d
            })
            .sum();
        let (rail_kinetic, rail_strain) = self.rail.energy();
        (kinetic + rail_kinetic, strain + rail_strain + pads)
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
        self.soil.step_holding(|_, _| {}, &self.pad_dofs);
        let dt = self.rail.time_steps().1;
        // The pads' bodies move as scalars through the substeps (z motion, whether the body
        // may move), written to their nodes once at the end.
        self.bodies.clear();
        for p in &self.pads {
            let (u, v) = self.soil.body_motion(p.body, 2);
            let free = !self.soil.body_fixed(p.body, 2);
            self.bodies.push((u, v, free));
        }
        for _ in 0..self.substeps {
            self.nodal.clear();
            for (p, (u, v, free)) in self.pads.iter().zip(&mut self.bodies) {
                let f = p.stiffness * (self.rail.deflections()[p.rail_node] - *u)
                    + p.damping * (self.rail.velocities()[p.rail_node] - *v);
                self.nodal.push((p.rail_node, -f));
                // Kick and drift of the pad's body with the rail's step.
                if *free {
                    *v += dt * f / self.soil.body_mass(p.body);
                    *u += dt * *v;
                }
            }
            self.loads.clear();
            loads(self.rail.time(), &self.rail, &mut self.loads);
            self.rail.step_with(&self.loads, &self.nodal);
        }
        for (p, &(u, v, _)) in self.pads.iter().zip(&self.bodies) {
            let (u0, v0) = self.soil.body_motion(p.body, 2);
            self.soil.nudge_body(p.body, 2, v - v0, u - u0);
        }
    }
}
