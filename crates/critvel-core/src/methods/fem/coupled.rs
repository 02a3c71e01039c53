//! The rail on railpads on the hexahedral model, with multi-rate time stepping (thesis §6.3.1): the
//! rail ([`super::beam::RailBeam`]) needs a step 10-70 times below the soil's, so the system is
//! integrated by impulse multiple time stepping (r-RESPA, Tuckerman, Berne & Martyna 1992):
//! the forces are split into slow ones (the soil's internal, damping and boundary forces) and
//! fast ones (the rail's bending, the moving loads and the railpads, which act on the rail and
//! on the pads' bodies). Per soil step dt = m dt_rail:
//!
//! 1. slow kick of every soil DOF by dt times its slow accelerations, and the drift of all but
//!    the pads' footprints (one fused pass, `Explicit::step_holding`);
//! 2. m fast substeps of dt_rail: the railpad forces F = k_p (w - u_p) + c_p (v_w - v_p) and the
//!    rail's forces kick the rail and the pads' supports, which then drift. A body (a
//!    sleeper) drifted with its slow velocity in step 1; its seat's share of the fast kicks,
//!    M^-1 seat J in velocity and M^-1 seat dt sum J in displacement, is added at the end.
//!
//! Each part is a leapfrog step and their composition is symplectic: without damping the
//! energy does not drift (tested), and the soil's step is limited by the soil alone, the
//! railpads being integrated with the rail's step. With m = 1 it is the single-rate scheme up
//! to the time level of the pads' damping (the pad dashpot reads the body's velocity after
//! the slow kick).
//!
//! **The railpads' resonance.** A pad on a light support (no sleepers: one node of a fine
//! mesh) is a fast oscillator, and the support's own soil spring k_s reaches it only as a
//! kick once per soil step: the impulse method's resonance, unstable when dt omega_p nears
//! pi from below, and the sooner the stiffer the support sits in the soil (Biesiadecki &
//! Skeel 1993; Garcia-Archilla, Sanz-Serna & Skeel 1998). [`CoupledTrack::resonance_step`]
//! bounds the soil's step by the linear stability of one soil step of the scheme on each
//! pad's two-mass model. Moving k_s into the substeps instead removes that band but breaks
//! the statics: the slow kick then carries the large force of the neighbours, k_s u, and the
//! fixed point of the kick and the exact spring is off the static one by O((dt omega_s)^2),
//! -23 % on `examples/fem-quick.toml` (docs/fem.md "The rail's substeps").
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

mod pads;
mod resonance;

pub(crate) use pads::support_springs;
use pads::{compliance, support_shape};
pub use pads::{PadSupport, Railpad};
use resonance::TwoMass;

/// Rail, railpads and the hexahedral model, stepped together.
pub struct CoupledTrack {
    soil: Explicit,
    rail: RailBeam,
    pads: Vec<Railpad>,
    substeps: usize,
    /// The z DOFs of the pads' footprints' nodes: moved by the substeps, not by the soil's
    /// drift.
    pad_dofs: Vec<usize>,
    /// Scratch: the loads on the rail of one substep, the pads' forces on it, the pads'
    /// supports through the substeps.
    loads: Vec<(f64, f64)>,
    nodal: Vec<(usize, f64)>,
    supports: Vec<Scalar>,
    /// The railpads' resonance step (s, [`CoupledTrack::resonance_step`]).
    resonance: f64,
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
        let mut used_body = vec![false; soil.constraints().body_count()];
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
                        if n >= used_node.len()
                            || w.is_nan()
                            || w <= 0.0
                            || soil.constraints().node_in_body(n)
                        {
                            return bad("a footprint node does not exist or is in a rigid body, or has a weight <= 0");
                        }
                        used_node[n] = true;
                        pad_dofs.push(3 * n + 2);
                    }
                }
            }
        }
        let dt = substeps as f64 * rail.time_steps().1;
        let (limit, resonance) = (soil.time_step(), Self::resonance_step(&soil, &rail, &pads));
        if dt > limit.min(resonance) {
            let why = if dt > limit {
                format!("the soil's stable step {limit:.3e} s")
            } else {
                format!("{resonance:.3e} s, where the railpads on their supports resonate with the soil's step")
            };
            return Err(ParameterError::new(
                "substeps",
                substeps as f64,
                format!(
                    "{substeps} rail steps of {:.3e} s exceed {why}: the run would be unstable",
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
            resonance,
        })
    }

    /// Sets `rail`'s step to `safety` times the stable step of the coupling's fast part: the
    /// rail on `pads` (and `extra` N/m at any one node, a wheel's linearised contact), whose
    /// supports move with the rail's step as masses of their own (a spring k between masses
    /// m1 and m2 adds k (1/m1 + 1/m2) to the bound: the lightest support bounds that side).
    /// Call before choosing the substeps.
    pub fn fit_rail_step(
        rail: &mut RailBeam,
        soil: &Explicit,
        pads: &[Railpad],
        extra: f64,
        safety: f64,
    ) {
        let (mut stiffness, mut damping, mut far) = (0.0_f64, 0.0_f64, (0.0_f64, 0.0_f64));
        for p in pads {
            let (_, mass, _) = support_shape(soil, &p.support);
            stiffness = stiffness.max(p.stiffness);
            damping = damping.max(p.damping);
            if mass > 0.0 {
                far.0 = far.0.max(p.stiffness / mass);
                far.1 = far.1.max(p.damping / mass);
            }
        }
        rail.support_nodes(stiffness + extra, damping, far, safety);
    }

    /// The mean z displacement and velocity (m, m/s) of pad `p`'s support, its mass for the
    /// substeps (kg) and whether it may move.
    fn support_state(&self, p: &Railpad) -> Scalar {
        let soil = &self.soil;
        let (u, v, mass, free) = match &p.support {
            PadSupport::Body(b) => {
                let (u, v) = soil.constraints().seat_motion(*b);
                let c = soil.constraints().seat_compliance(*b);
                (u, v, if c > 0.0 { 1.0 / c } else { 0.0 }, c > 0.0)
            }
            PadSupport::Footprint(nodes) => {
                let (mut u, mut v) = (0.0, 0.0);
                for &(n, w) in nodes {
                    let d = 3 * n + 2;
                    u += w * soil.displacements()[d];
                    v += w * soil.velocities()[d];
                }
                let compliance = compliance(soil, nodes);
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

    /// The longest soil step (s) clear of the multi-rate resonance of the railpads on their
    /// supports ([`pad_resonance_step`] for each pad; its support's own spring in the soil from
    /// [`support_springs`], the rail node's lumped mass), at most the soil's stable step;
    /// that step without pads on moving supports.
    pub fn resonance_step(soil: &Explicit, rail: &RailBeam, pads: &[Railpad]) -> f64 {
        let last = rail.deflections().len() - 1;
        let rail_dt = rail.time_steps().1;
        pads.iter()
            .zip(support_springs(soil, pads))
            .filter(|&(_, (_, m_s))| m_s > 0.0)
            .map(|(p, (k_s, m_s))| {
                let ends = p.rail_node == 0 || p.rail_node == last;
                let m_r = rail.node_mass() * if ends { 0.5 } else { 1.0 };
                let two_mass = TwoMass {
                    k_p: p.stiffness,
                    m_r,
                    m_s,
                    k_s,
                };
                two_mass.resonance_step(soil.stable_step(), rail_dt)
            })
            .fold(soil.stable_step(), f64::min)
    }

    /// The least railpad damping (N s/m) that soil steps of `h` (s) need: 5 % of critical on
    /// the lightest support that the pads ring on within a step, 2 zeta sqrt(k_p m_s) where
    /// h omega_1 > 1 (omega_1^2 = k_p / m_s); 0 where no support is that light (every
    /// sleeper of the shipped examples). Below the resonance step narrow bands remain where
    /// the rail's modes that move a light support resonate with the soil's step, closed by
    /// the pads' damping: measured on single 1.69 kg nodes, 1 % of critical still stored
    /// 4 % too much energy, 5 % none (docs/fem.md "The rail's substeps").
    pub fn least_pad_damping(soil: &Explicit, pads: &[Railpad], h: f64) -> f64 {
        pads.iter()
            .map(|p| (p, support_shape(soil, &p.support).1))
            .filter(|&(p, m_s)| m_s > 0.0 && h * (p.stiffness / m_s).sqrt() > 1.0)
            .map(|(p, m_s)| 2.0 * 0.05 * (p.stiffness * m_s).sqrt())
            .fold(0.0, f64::max)
    }

    /// The largest number of rail substeps per soil step that the soil's step and the
    /// railpads' resonance ([`Self::resonance_step`]) allow.
    pub fn max_substeps(soil: &Explicit, rail: &RailBeam, pads: &[Railpad]) -> usize {
        let limit = soil.time_step().min(Self::resonance_step(soil, rail, pads));
        ((limit / rail.time_steps().1).floor() as usize).max(1)
    }

    /// The longest soil step (s) clear of the railpads' resonance on this model
    /// ([`Self::resonance_step`]): the soil's stable step where the railpads do not bind.
    pub fn resonance_time_step(&self) -> f64 {
        self.resonance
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
        let strain: f64 = 0.5 * u.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>()
            + soil.constraints().body_strain_energy();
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
        // The slow kick of everything and the drift of all but the pads' footprints, fused.
        self.soil.step_holding(None, &self.pad_dofs);
        // The pads' supports move as scalars through the substeps (mean z motion), written to
        // their nodes once at the end; a body's seat starts where it stood before its drift.
        let dt = self.rail.time_steps().1;
        let soil_dt = dt * self.substeps as f64;
        let mut supports = std::mem::take(&mut self.supports);
        supports.clear();
        supports.extend(self.pads.iter().map(|p| {
            let mut s = self.support_state(p);
            if let PadSupport::Body(_) = p.support {
                s.u -= soil_dt * s.v;
            }
            s
        }));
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
        for (p, s) in self.pads.iter().zip(&self.supports) {
            match &p.support {
                PadSupport::Body(b) => {
                    self.soil.nudge_seat(*b, s.impulse, dt * s.impulse_sum);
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
