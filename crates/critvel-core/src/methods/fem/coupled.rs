//! The rail on railpads on the hexahedral model, with multi-rate time stepping (SPEC §5): the
//! rail ([`super::beam::RailBeam`]) needs a step 10-30 times below the soil's, so the system is
//! integrated by impulse multiple time stepping (r-RESPA, Tuckerman, Berne & Martyna 1992):
//! the forces are split into slow ones (the soil's internal, damping and boundary forces) and
//! fast ones (the rail's bending, the moving loads and the railpads, which act on the rail and
//! on the soil's pad nodes). Per soil step dt = m dt_rail:
//!
//! 1. slow kick: the soil's velocities change by dt times its slow accelerations;
//! 2. m fast substeps of dt_rail: the railpad forces F = k_p (w - u_p) + c_p (v_w - v_p) and the
//!    rail's forces kick the rail and the pad nodes, which then drift;
//! 3. the rest of the soil drifts by dt.
//!
//! Each part is a leapfrog step and their composition is symplectic: without damping the
//! energy does not drift (tested), and the soil's step is limited by the soil alone, the
//! railpads being integrated with the rail's step. m = 1 is the single-rate central-difference
//! scheme of the whole system.

use super::beam::RailBeam;
use super::explicit::Explicit;
use crate::error::ParameterError;

/// A railpad: a spring-dashpot between a rail node and a node of the hexahedral model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Railpad {
    /// Rail node index.
    pub rail_node: usize,
    /// Node of the hexahedral model (its z DOF).
    pub soil_node: usize,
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
        let n_soil = soil.masses().len();
        for (i, p) in pads.iter().enumerate() {
            if p.rail_node >= n_rail || p.soil_node >= n_soil {
                return Err(ParameterError::new(
                    "railpads",
                    i as f64 + 1.0,
                    "a railpad connects a node that does not exist",
                ));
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
            ));
        }
        soil.set_time_step(dt)?;
        Ok(Self {
            soil,
            rail,
            pads,
            substeps,
        })
    }

    /// The soil's step limit: its own step (its stable step times its safety factor; the
    /// railpads are integrated with the rail's step, not the soil's).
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

    /// One soil step with the moving point loads `loads(t)` (position m, force N) on the rail.
    pub fn step(&mut self, loads: impl Fn(f64) -> Vec<(f64, f64)>) {
        self.soil.kick(|_, _| {});
        let m = self.substeps;
        let dt = self.rail.time_steps().1;
        let dofs: Vec<usize> = self.pads.iter().map(|p| 3 * p.soil_node + 2).collect();
        let masses: Vec<f64> = self
            .pads
            .iter()
            .map(|p| self.soil.masses()[p.soil_node])
            .collect();
        let mut nodal = Vec::with_capacity(self.pads.len());
        for _ in 0..m {
            nodal.clear();
            for (q, p) in self.pads.iter().enumerate() {
                let (u, v) = (
                    self.soil.displacements()[dofs[q]],
                    self.soil.velocities()[dofs[q]],
                );
                let f = p.stiffness * (self.rail.deflections()[p.rail_node] - u)
                    + p.damping * (self.rail.velocities()[p.rail_node] - v);
                nodal.push((p.rail_node, -f));
                // Kick and drift of the pad node with the rail's step.
                let dv = dt * f / masses[q];
                self.soil.nudge(dofs[q], dv, dt * (v + dv));
            }
            let t = self.rail.time();
            self.rail.step_with(&loads(t), &nodal);
        }
        self.soil.drift(&dofs);
    }
}
