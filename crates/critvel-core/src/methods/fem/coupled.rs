//! The rail on railpads on the hexahedral model, with multi-rate time stepping (SPEC §5): the
//! rail ([`super::beam::RailBeam`]) needs a step about 10-30 times below the soil's, so it is
//! subcycled: per soil step dt = m dt_rail,
//!
//! 1. the soil advances one step under the railpad forces of the current state (rail and soil
//!    at the start of the step), like any internal force of an explicit step;
//! 2. the rail takes m substeps under the moving loads and the railpad forces
//!    F = k_p (w_rail - u_soil) + c_p (v_rail - v_soil), with the soil's pad-node displacement
//!    interpolated linearly over the soil step (at the start of each substep) and its velocity
//!    the soil step's.
//!
//! m = 1 is exactly the single-rate central-difference scheme of the whole system; the tests
//! show the multi-rate one equal to it within 1 % on a damped case. Not yet sound: without any
//! damping the subcycled coupling (m > 1) gains energy and diverges (docs/fem.md), so it is not
//! yet the remedy the 3D runs need.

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
        let limit = Self::soil_step_limit(&soil, &pads);
        if dt > limit {
            return Err(ParameterError::new(
                "substeps",
                substeps as f64,
                format!(
                    "{substeps} rail steps of {:.3e} s exceed the soil's stable step with the railpads, {limit:.3e} s: the run would be unstable",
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

    /// The soil's stable step with the railpads: the soil sees each pad as a spring on its
    /// node, so 2 / sqrt(omega_soil^2 + max k_p / m_node) (eq. 6.4).
    pub fn soil_step_limit(soil: &Explicit, pads: &[Railpad]) -> f64 {
        let omega = 2.0 / soil.stable_step();
        let pad = pads
            .iter()
            .map(|p| p.stiffness / soil.masses()[p.soil_node])
            .fold(0.0, f64::max);
        2.0 / (omega * omega + pad).sqrt()
    }

    /// The largest number of rail substeps per soil step that the soil's stable step with the
    /// railpads allows.
    pub fn max_substeps(soil: &Explicit, rail: &RailBeam, pads: &[Railpad]) -> usize {
        ((Self::soil_step_limit(soil, pads) / rail.time_steps().1).floor() as usize).max(1)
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
        let u0: Vec<f64> = self
            .pads
            .iter()
            .map(|p| self.soil.displacements()[3 * p.soil_node + 2])
            .collect();
        let forces: Vec<f64> = self
            .pads
            .iter()
            .zip(&u0)
            .map(|(p, &u)| {
                let v = self.soil.velocities()[3 * p.soil_node + 2];
                p.stiffness * (self.rail.deflections()[p.rail_node] - u)
                    + p.damping * (self.rail.velocities()[p.rail_node] - v)
            })
            .collect();
        let pads = &self.pads;
        self.soil.step(|_, f| {
            for (p, &force) in pads.iter().zip(&forces) {
                f[3 * p.soil_node + 2] += force;
            }
        });
        let (u1, v): (Vec<f64>, Vec<f64>) = self
            .pads
            .iter()
            .map(|p| {
                (
                    self.soil.displacements()[3 * p.soil_node + 2],
                    self.soil.velocities()[3 * p.soil_node + 2],
                )
            })
            .unzip();
        let m = self.substeps;
        let mut nodal = Vec::with_capacity(self.pads.len());
        for s in 0..m {
            let theta = s as f64 / m as f64;
            nodal.clear();
            for (q, p) in self.pads.iter().enumerate() {
                let soil_u = u0[q] + theta * (u1[q] - u0[q]);
                let f = p.stiffness * (self.rail.deflections()[p.rail_node] - soil_u)
                    + p.damping * (self.rail.velocities()[p.rail_node] - v[q]);
                nodal.push((p.rail_node, -f));
            }
            let t = self.rail.time();
            self.rail.step_with(&loads(t), &nodal);
        }
    }
}
