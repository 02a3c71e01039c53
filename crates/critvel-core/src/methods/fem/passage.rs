//! A train passage over the coupled model ([`super::track_model`]): the wheels of one rail
//! moving at constant speed, as constant loads (thesis §6.7) or as quarter-car vehicles with
//! Hertz contact and loss of contact ([`super::vehicle`], eq. 6.17-6.18), each handed over
//! smoothly to the model as it enters and back as it leaves (the lead-in: a load appearing
//! at full size would start a spurious wave), receivers ([`super::receivers`]) read every few
//! steps (their displacements, and their velocities when asked), the rail's deflection
//! envelope and the energy balance.
//!
//! The hand-over of a quarter car: outside the model its wheel rides a rigid rail at rest,
//! in static equilibrium; over the lead-in it sees s w (s the smooth ramp factor from 0 to 1,
//! w the model's rail under it) and puts s F on the model's rail, the rest of its contact
//! force F staying on the rigid rail.

use super::beam::RailBeam;
use super::error::Diverged;
use super::receivers::Probe;
use super::state::{StateError, StateReader, StateWriter};
use super::track_model::TrackModel;
use super::vehicle::{QuarterCar, QuarterCarState};
use crate::error::{non_negative, positive, ParameterError};

/// The moving loads.
#[derive(Debug, Clone, PartialEq)]
pub struct Passage {
    /// Speed (m/s).
    pub speed: f64,
    /// Per wheel on this rail: (distance behind the front of the train, load N).
    pub wheels: Vec<(f64, f64)>,
    /// Position of the front of the train at t = 0 (m along the model; negative: it enters
    /// later).
    pub start: f64,
    /// Length (m) over which a load grows from zero after entering the model at x = 0 and
    /// falls back to zero before leaving it at its end.
    pub ramp: f64,
    /// Simulated time (s).
    pub duration: f64,
    /// One quarter car per wheel (in the order of `wheels`, each with the wheel's load as its
    /// static load), or empty for moving constant loads.
    pub vehicles: Vec<QuarterCar>,
}

/// The smooth step 3 s^2 - 2 s^3 clamped to [0, 1].
fn smooth_step(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl Passage {
    /// Checks the passage against a model of `length` (m): speed and duration > 0, loads
    /// finite, the ramps inside the model, and a train longer than the model only with a
    /// lead-in (without one its loads would appear and vanish at full size while others are
    /// still on the track).
    pub fn validate(&self, length: f64) -> Result<(), ParameterError> {
        positive("speed", self.speed)?;
        positive("duration", self.duration)?;
        non_negative("lead_in", self.ramp)?;
        if !(self.start.is_finite() && self.start <= 0.0) {
            return Err(ParameterError::new(
                "start",
                self.start,
                "must be a finite position <= 0 (m): the run starts from rest, and a wheel already on the model would be applied at once",
            ));
        }
        if self.wheels.is_empty() {
            return Err(ParameterError::new("axles", 0.0, "the train has no axles"));
        }
        for &(d, p) in &self.wheels {
            non_negative("axle position", d)?;
            positive("axle load", p)?;
        }
        if 2.0 * self.ramp >= length {
            return Err(ParameterError::new(
                "lead_in",
                self.ramp,
                format!("must be shorter than half the model ({length} m): the loads ramp in over it at the start and out at the end"),
            ));
        }
        let train = self.wheels.iter().map(|w| w.0).fold(0.0, f64::max);
        if !self.vehicles.is_empty() && self.vehicles.len() != self.wheels.len() {
            return Err(ParameterError::new(
                "vehicles",
                self.vehicles.len() as f64,
                format!("needs one quarter car per wheel ({})", self.wheels.len()),
            ));
        }
        for (i, (q, &(_, p))) in self.vehicles.iter().zip(&self.wheels).enumerate() {
            q.validate()
                .map_err(|e| e.within(&format!("vehicle {}", i + 1)))?;
            if (q.static_load() / p - 1.0).abs() > 1e-6 {
                return Err(ParameterError::new(
                    "vehicle static load",
                    q.static_load(),
                    format!("must equal the wheel load {p} N of wheel {}", i + 1),
                ));
            }
        }
        if self.ramp == 0.0 && train > length {
            return Err(ParameterError::new(
                "lead_in",
                0.0,
                format!(
                    "the train ({train:.1} m between its first and last axle) is longer than the model ({length} m): give a lead-in (m) over which each load enters and leaves smoothly"
                ),
            ));
        }
        Ok(())
    }

    /// Checks that the quarter cars are stable with the rail's step `dt` (s).
    pub fn check_step(&self, dt: f64) -> Result<(), ParameterError> {
        match self
            .vehicles
            .iter()
            .map(QuarterCar::stable_step)
            .reduce(f64::min)
        {
            Some(limit) if dt > limit => Err(ParameterError::new(
                "vehicles",
                limit,
                format!("the quarter cars' stable step is below the rail's step {dt:.3e} s: soften the Hertz or suspension springs or shorten the rail elements"),
            )),
            _ => Ok(()),
        }
    }

    /// The share (0 to 1) of a wheel at `x` that the model of `length` carries: 0 off the
    /// model, growing smoothly over the lead-in at both ends.
    pub fn share(&self, x: f64, length: f64) -> f64 {
        if !(0.0..=length).contains(&x) {
            0.0
        } else if self.ramp > 0.0 {
            smooth_step(x / self.ramp) * smooth_step((length - x) / self.ramp)
        } else {
            1.0
        }
    }

    /// The wheel positions (m) at time `t` (s).
    pub fn positions(&self, t: f64) -> impl Iterator<Item = f64> + '_ {
        let front = self.start + self.speed * t;
        self.wheels.iter().map(move |&(d, _)| front - d)
    }

    /// Pushes the constant loads (position m, force N) on a model of `length` at time `t` (s).
    pub fn loads(&self, t: f64, length: f64, out: &mut Vec<(f64, f64)>) {
        for (x, &(_, p)) in self.positions(t).zip(&self.wheels) {
            let share = self.share(x, length);
            if share > 0.0 {
                out.push((x, p * share));
            }
        }
    }
}

/// The energy balance of a run (J, the half model).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyBalance {
    /// Work done by the moving loads.
    pub work: f64,
    /// Kinetic and strain energy stored at the end (soil, rail, railpads).
    pub kinetic: f64,
    pub strain: f64,
}

impl EnergyBalance {
    /// The energy dissipated by damping and radiated through the absorbing boundaries: the
    /// work minus what is stored.
    pub fn dissipated(&self) -> f64 {
        self.work - self.kinetic - self.strain
    }

    /// Whether the balance closes: stored = kinetic + strain <= work + [`ENERGY_TOLERANCE`]
    /// max(|work|, stored), i.e. dissipated >= -tolerance (damping and radiation never add
    /// energy); otherwise a description of the excess. Not finite is an excess too.
    pub fn check(&self) -> Result<(), String> {
        let stored = self.kinetic + self.strain;
        let excess = stored - self.work;
        let scale = self.work.abs().max(stored);
        if excess.is_finite() && excess <= ENERGY_TOLERANCE * scale {
            return Ok(());
        }
        Err(format!(
            "the energy balance does not close: {stored:.4e} J stored (kinetic + strain) against {:.4e} J of work by the loads, {:.1} % more than they put in (at most {} % allowed), energy the time integration created",
            self.work,
            100.0 * excess / self.work.abs().max(f64::MIN_POSITIVE),
            100.0 * ENERGY_TOLERANCE
        ))
    }
}

/// The result of a passage.
#[derive(Debug, Clone, PartialEq)]
pub struct PassageResult {
    /// Times (s) of the recorded samples and, per receiver, its displacements (m, downward).
    pub times: Vec<f64>,
    pub histories: Vec<Vec<f64>>,
    /// Per receiver, its velocity (m/s, downward) at the same samples: the rate of its
    /// displacement over the soil step before each ([`PassageRun::with_velocities`]); empty
    /// unless asked for.
    pub velocities: Vec<Vec<f64>>,
    /// Largest downward deflection of the rail and largest rise above rest (m, >= 0) over the
    /// middle half of the model (and outside the lead-in zones), away from the ends where the
    /// loads enter and the absorbing boundaries stand, and where (m) they occurred.
    pub max_downward: f64,
    pub max_downward_x: f64,
    pub max_upward: f64,
    pub max_upward_x: f64,
    /// Per rail node (x = i h): the largest deflection and the largest rise (m).
    pub envelope: Vec<(f64, f64)>,
    /// Soil steps taken.
    pub steps: u64,
    pub energy: EnergyBalance,
    /// With quarter cars: the smallest and largest contact force (N) of a wheel fully on the
    /// model (0: the wheel lost contact).
    pub contact: Option<(f64, f64)>,
}

/// A rail deflection or soil displacement (m) no train produces: beyond it the run is taken
/// as unstable.
const UNSTABLE: f64 = 1.0;

/// The soil's whole state is checked every this many soil steps (and at the last): a scan of
/// its displacements, 1 / 16 of a step's reading of them (the rail's deflections are checked
/// every step).
const SOIL_CHECK_EVERY: u64 = 16;

/// The energy balance's tolerance: the energy stored at the end (kinetic + strain) may exceed
/// the work of the loads by at most this fraction of the larger of the two. Damping and the
/// absorbing boundaries only remove energy, and the work, summed with the velocity half a step
/// early, closes a closed undamped system's balance to 0.25 % (docs/validation.md, "3D"): a
/// larger excess is energy the integration created.
pub const ENERGY_TOLERANCE: f64 = 0.02;

/// Runs the passage, reading the probes' displacements every `record_every` soil steps (and
/// at t = 0), and calling `observer(model, step)` after every step (snapshots, progress).
/// Stops with [`Diverged`] if the rail's deflection or a soil displacement exceeds 1 m or is
/// not finite, or if the energy balance does not close at the end. The loop of
/// [`PassageRun`], which a caller drives itself to stop between steps (or to record the
/// velocities too).
pub fn run(
    model: &mut TrackModel,
    passage: &Passage,
    probes: &[Probe],
    record_every: usize,
    mut observer: impl FnMut(&TrackModel, u64),
) -> Result<PassageResult, Diverged> {
    let mut pass = PassageRun::new(model, passage, probes, record_every);
    while !pass.is_done() {
        pass.step(model)?;
        observer(model, pass.steps().0);
    }
    pass.finish_checked(model)
}

/// A passage in progress, one soil step at a time: the caller may stop between steps, finish
/// with what has been computed ([`PassageRun::finish`]), or save the state
/// ([`PassageRun::save_state`] with the model's,
/// [`super::coupled::CoupledTrack::save_state`]) and continue later from it, bit for bit.
pub struct PassageRun<'a> {
    passage: &'a Passage,
    probes: &'a [Probe],
    record_every: u64,
    /// The model's length (m) and its rail element (m), and the rail nodes of the middle half
    /// outside the ramps (first, last).
    length: f64,
    h: f64,
    zone: (usize, usize),
    /// Soil steps taken and planned.
    step: u64,
    steps: u64,
    /// Whether the probes' velocities are recorded beside their displacements, and scratch:
    /// the probes' displacements before a sampled step.
    velocities: bool,
    before: Vec<f64>,
    /// The result so far (its energy and contact filled by [`PassageRun::finish`]).
    result: PassageResult,
    /// Work done by the loads so far (J).
    work: f64,
    states: Vec<QuarterCarState>,
    /// The smallest and largest contact force (N) of a wheel fully on the model so far.
    contact: (f64, f64),
}

impl<'a> PassageRun<'a> {
    /// The passage over `model` at rest, the probes read at t = 0.
    pub fn new(
        model: &TrackModel,
        passage: &'a Passage,
        probes: &'a [Probe],
        record_every: usize,
    ) -> Self {
        let length = model.track.rail().length();
        let dt = model.track.soil().time_step();
        let steps = (passage.duration / dt).ceil() as u64;
        let h = model.track.rail().element_length();
        Self {
            passage,
            probes,
            record_every: record_every.max(1) as u64,
            length,
            h,
            zone: (
                ((0.25 * length).max(passage.ramp) / h).ceil() as usize,
                ((0.75 * length).min(length - passage.ramp) / h).floor() as usize,
            ),
            step: 0,
            steps,
            velocities: false,
            before: Vec::new(),
            result: PassageResult {
                times: vec![0.0],
                histories: probes.iter().map(|p| vec![p.read(model)]).collect(),
                velocities: Vec::new(),
                max_downward: 0.0,
                max_downward_x: 0.0,
                max_upward: 0.0,
                max_upward_x: 0.0,
                envelope: vec![(0.0, 0.0); model.track.rail().deflections().len()],
                steps,
                energy: EnergyBalance::default(),
                contact: None,
            },
            work: 0.0,
            states: passage
                .vehicles
                .iter()
                .map(|q| q.at_rest(0.0, 0.0))
                .collect(),
            contact: (f64::INFINITY, 0.0),
        }
    }

    /// The same run recording the probes' vertical velocities too (m/s, downward +), given
    /// before the first step: at t = 0 the model is at rest (0), and each later sample is the
    /// rate (u(t) - u(t - dt)) / dt of the probe's displacement over the soil step dt before
    /// it, the velocity at t - dt / 2. For a ground receiver that is the solver's own velocity
    /// of that half step (the scheme moves u by dt v); the rail and the sleepers move through
    /// the rail's substeps and it is the mean of their substeps' velocities, where the velocity
    /// a body holds at the end of a step still carries the multi-rate scheme's slow impulse of
    /// that step (docs/fem.md, "Velocities").
    pub fn with_velocities(mut self) -> Self {
        debug_assert_eq!(
            self.step, 0,
            "velocities are recorded from the first sample"
        );
        self.velocities = true;
        self.result.velocities = vec![vec![0.0]; self.probes.len()];
        self
    }

    /// Soil steps taken and planned (the duration over the step, rounded up).
    pub fn steps(&self) -> (u64, u64) {
        (self.step, self.steps)
    }

    /// Whether every planned step is taken.
    pub fn is_done(&self) -> bool {
        self.step >= self.steps
    }

    /// One soil step of `model` (the one [`PassageRun::new`] was given, or one restored to
    /// this run's state): the loads, the envelope and peaks, the receivers when due.
    /// [`Diverged`] if the rail's deflection exceeds 1 m or is not finite, or a soil
    /// displacement does (checked every [`SOIL_CHECK_EVERY`] steps and at the last).
    pub fn step(&mut self, model: &mut TrackModel) -> Result<(), Diverged> {
        self.step += 1;
        let step = self.step;
        let due = step.is_multiple_of(self.record_every);
        if due && self.velocities {
            self.before.clear();
            self.before
                .extend(self.probes.iter().map(|p| p.read(model)));
        }
        let Self {
            passage,
            length,
            work,
            states,
            contact,
            ..
        } = self;
        let (passage, length) = (*passage, *length);
        model.track.step(|t, rail: &RailBeam, out| {
            let dt = rail.time_steps().1;
            if passage.vehicles.is_empty() {
                passage.loads(t, length, out);
            } else {
                for ((x, q), state) in passage
                    .positions(t)
                    .zip(&passage.vehicles)
                    .zip(&mut *states)
                {
                    let share = passage.share(x, length);
                    let under = if share > 0.0 {
                        rail.motion_at(x).0
                    } else {
                        0.0
                    };
                    let force = q.step(state, share * under, 0.0, dt);
                    if share > 0.0 {
                        out.push((x, share * force));
                    }
                    if share == 1.0 {
                        *contact = (contact.0.min(force), contact.1.max(force));
                    }
                }
            }
            *work += out
                .iter()
                .map(|&(x, p)| p * rail.motion_at(x).1 * dt)
                .sum::<f64>();
        });
        let result = &mut self.result;
        let w = model.track.rail().deflections();
        let mut largest: f64 = 0.0;
        let mut finite = true;
        for (e, &wi) in result.envelope.iter_mut().zip(w) {
            e.0 = e.0.max(wi);
            e.1 = e.1.max(-wi);
            largest = largest.max(wi.abs());
            finite &= wi.is_finite();
        }
        if !finite || largest >= UNSTABLE {
            return Err(Diverged {
                time: model.track.soil().time().0,
                step,
                deflection: largest,
                what: format!("the rail deflection reached {largest:.3e} m"),
            });
        }
        // The whole state: a soil node can swing while the rail stays bounded (a railpad on a
        // single soil node over fine elements, issue 29).
        if step.is_multiple_of(SOIL_CHECK_EVERY) || step == self.steps {
            let soil = model.track.soil().displacements();
            let (mut worst, mut finite) = (0.0_f64, true);
            for &u in soil {
                worst = worst.max(u.abs());
                finite &= u.is_finite();
            }
            if !finite || worst >= UNSTABLE {
                return Err(Diverged {
                    time: model.track.soil().time().0,
                    step,
                    deflection: worst,
                    what: format!("a soil displacement reached {worst:.3e} m"),
                });
            }
        }
        let zone = self.zone;
        for (i, &wi) in w.iter().enumerate().take(zone.1 + 1).skip(zone.0) {
            if wi > result.max_downward {
                result.max_downward = wi;
                result.max_downward_x = i as f64 * self.h;
            }
            if -wi > result.max_upward {
                result.max_upward = -wi;
                result.max_upward_x = i as f64 * self.h;
            }
        }
        if due {
            result.times.push(model.track.soil().time().0);
            let dt = model.track.soil().time_step();
            for (p, hist) in self.probes.iter().zip(&mut result.histories) {
                hist.push(p.read(model));
            }
            for ((hist, u), before) in result
                .velocities
                .iter_mut()
                .zip(&result.histories)
                .zip(&self.before)
            {
                hist.push((u[u.len() - 1] - before) / dt);
            }
        }
        Ok(())
    }

    /// The result of a run that took every planned step, its energy balance checked
    /// ([`EnergyBalance::check`]): a balance that does not close is [`Diverged`], not a result
    /// (issue 29: a run that blew up while its rail stayed bounded was reported complete with
    /// 6e8 J stored against -90 J of work). Before the last step, as [`PassageRun::finish`].
    pub fn finish_checked(self, model: &TrackModel) -> Result<PassageResult, Diverged> {
        let done = self.is_done();
        let result = self.finish(model);
        if done {
            if let Err(what) = result.energy.check() {
                return Err(Diverged {
                    time: model.track.soil().time().0,
                    step: result.steps,
                    deflection: f64::NAN,
                    what,
                });
            }
        }
        Ok(result)
    }

    /// The result of the steps taken (all of them, or those before a stop): `steps` is the
    /// number taken, the energy balance that of `model` now (not checked: see
    /// [`PassageRun::finish_checked`]).
    pub fn finish(self, model: &TrackModel) -> PassageResult {
        let mut result = self.result;
        let (kinetic, strain) = model.track.energy();
        result.energy = EnergyBalance {
            work: self.work,
            kinetic,
            strain,
        };
        result.steps = self.step;
        if !self.passage.vehicles.is_empty() && self.contact.0.is_finite() {
            result.contact = Some(self.contact);
        }
        result
    }

    /// Saves the passage's state (the steps taken, the result so far with the velocity
    /// histories when recorded, the work, the quarter cars and the contact extrema); the
    /// model's is saved apart.
    pub fn save_state(&self, w: &mut StateWriter) {
        let r = &self.result;
        w.u64(self.step);
        w.u64(self.steps);
        w.f64s(&r.times);
        for histories in [&r.histories, &r.velocities] {
            w.u64(histories.len() as u64);
            for h in histories {
                w.f64s(h);
            }
        }
        for v in [
            r.max_downward,
            r.max_downward_x,
            r.max_upward,
            r.max_upward_x,
        ] {
            w.f64(v);
        }
        let envelope: Vec<f64> = r.envelope.iter().flat_map(|&(d, u)| [d, u]).collect();
        w.f64s(&envelope);
        w.f64(self.work);
        w.u64(self.states.len() as u64);
        for s in &self.states {
            for &x in s.u.iter().chain(&s.v) {
                w.f64(x);
            }
        }
        w.f64(self.contact.0);
        w.f64(self.contact.1);
    }

    /// Restores a state saved by [`Self::save_state`] for the same passage on the same model.
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let step = r.u64("the steps taken")?;
        let steps = r.u64("the steps planned")?;
        if steps != self.steps || step > steps {
            return Err(StateError(format!(
                "the state is at step {step} of {steps}, this run has {} steps",
                self.steps
            )));
        }
        let times = r.f64s("the receivers' times")?;
        let mut read = |what: &str, count: usize| -> Result<Vec<Vec<f64>>, StateError> {
            r.count(what, count)?;
            (0..count)
                .map(|_| {
                    let h = r.f64s("a receiver's history")?;
                    if h.len() == times.len() {
                        Ok(h)
                    } else {
                        Err(StateError(format!(
                            "a receiver's history has {} samples for {} times",
                            h.len(),
                            times.len()
                        )))
                    }
                })
                .collect()
        };
        let histories = read("receivers", self.probes.len())?;
        let velocities = read(
            "receivers' velocity histories",
            if self.velocities {
                self.probes.len()
            } else {
                0
            },
        )?;
        let result = &mut self.result;
        result.max_downward = r.f64("the peaks")?;
        result.max_downward_x = r.f64("the peaks")?;
        result.max_upward = r.f64("the peaks")?;
        result.max_upward_x = r.f64("the peaks")?;
        let mut envelope = vec![0.0; 2 * result.envelope.len()];
        r.f64s_into("the rail's envelope", &mut envelope)?;
        for (e, c) in result.envelope.iter_mut().zip(envelope.chunks_exact(2)) {
            *e = (c[0], c[1]);
        }
        result.times = times;
        result.histories = histories;
        result.velocities = velocities;
        self.work = r.f64("the work of the loads")?;
        r.count("quarter cars", self.states.len())?;
        for s in &mut self.states {
            for x in s.u.iter_mut().chain(&mut s.v) {
                *x = r.f64("a quarter car's motion")?;
            }
        }
        self.contact = (r.f64("the contact forces")?, r.f64("the contact forces")?);
        self.step = step;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::fem::receivers::Receiver;
    use crate::methods::fem::spec::{
        FemLayer, FemSpec, MaterialSpec, MeshKeys, RailKeys, RailpadKeys, StrainKeys, VehicleKeys,
        VehiclePreset,
    };
    use crate::methods::fem::state::StateReader;
    use crate::physics::train::{Axle, Train};

    #[test]
    fn an_energy_balance_that_stores_more_than_the_work_does_not_close() {
        // Issue 29's runs: 6e8 J stored against -90 J of work (a blown-up soil node under a
        // bounded rail) and 0.386 J against 0.227 J (softer pads); a damped run keeps less than
        // the work, a closed undamped one the work to the integration's 0.25 %.
        let balance = |work: f64, kinetic: f64, strain: f64| EnergyBalance {
            work,
            kinetic,
            strain,
        };
        let blown = balance(-90.0, 3e8, 3e8).check().unwrap_err();
        assert!(blown.contains("does not close"), "{blown}");
        assert!(balance(0.227, 0.1, 0.286).check().is_err());
        assert!(balance(1.0, f64::NAN, 0.0).check().is_err());
        assert!(balance(194.6, 2.84, 153.7).check().is_ok());
        assert!(balance(1.0, 0.3, 0.7025).check().is_ok());
        assert!(balance(0.0, 0.0, 0.0).check().is_ok());
    }

    /// A small model: 6 m x 3 m, two layers, the rail on pads without sleepers, 30 m/s.
    fn small() -> FemSpec {
        let soil = |e: f64| MaterialSpec {
            youngs_modulus: e,
            poisson_ratio: 0.3,
            density: 1800.0,
            damping: Default::default(),
        };
        let mut spec = FemSpec::new(
            30.0,
            MeshKeys::new(6.0, 3.0, 0.3, 0.25),
            vec![
                FemLayer::new(0.6, 0.3, soil(150e6)),
                FemLayer::new(1.5, 0.5, soil(60e6)),
            ],
            RailKeys::new(6.4e6, 60.0),
            RailpadKeys::new(200e6),
        );
        // A bare rail: its pads on single nodes need damping (docs/fem.md "The rail's
        // substeps").
        spec.railpads.damping = Some(20e3);
        spec.max_frequency = Some(5.0);
        spec
    }

    fn one_axle() -> Train {
        Train::new(vec![Axle {
            position: 0.0,
            load: 180e3,
        }])
        .unwrap()
    }

    #[test]
    fn a_ground_receivers_velocity_is_the_solvers_velocity_of_the_last_half_step() {
        // The recorded velocity is the rate of the receiver's displacement over the last step;
        // at a point of the ground it must equal the solver's own nodal velocities
        // interpolated like the displacements (u += dt v in the scheme), to rounding.
        let mut spec = small();
        spec.duration = Some(0.03);
        spec.lead_in = Some(1.0);
        spec.output.velocities = true;
        spec.receivers = Some(vec![
            ("rail".into(), Receiver::Rail { x: 3.0 }),
            (
                "ground".into(),
                Receiver::Ground {
                    x: 3.1,
                    y: 0.9,
                    z: 0.4,
                },
            ),
        ]);
        let run = spec.validate(&one_axle()).unwrap();
        let (_, probes) = run.build().unwrap();
        let pass = run.run_recorded(|_, _| {}).unwrap();
        let r = &pass.result;
        assert_eq!(r.velocities.len(), 2);
        assert!(r
            .velocities
            .iter()
            .all(|v| v.len() == r.times.len() && v[0] == 0.0));
        let Probe::Nodes(weights) = &probes[1] else {
            panic!("a ground receiver reads nodes")
        };
        let v = pass.model.track.soil().velocities();
        let field: f64 = weights.iter().map(|&(d, c)| c * v[d]).sum();
        let recorded = *r.velocities[1].last().unwrap();
        let peak = r.velocities[1].iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        assert!(peak > 0.0 && field != 0.0);
        assert!(
            (recorded - field).abs() <= 1e-9 * peak,
            "recorded {recorded:e} against the field's {field:e}"
        );
    }

    #[test]
    fn a_run_stopped_saved_and_continued_on_a_fresh_model_equals_one_that_never_stopped() {
        // Quarter cars (their states and contact extrema), the receivers' velocities, a stress
        // point and the strain maxima (the recorder's state) on a small model; stopped at a
        // step that is no multiple of the sampling, so every counter's phase matters.
        let mut spec = small();
        spec.duration = Some(0.06);
        spec.record_every = Some(3);
        spec.lead_in = Some(1.0);
        spec.vehicles = Some(VehicleKeys {
            preset: Some(VehiclePreset::X2000),
            ..Default::default()
        });
        spec.soil.stress_points = vec![("p".into(), [3.0, 0.5, 1.0])];
        spec.output.velocities = true;
        spec.soil.strains = Some(StrainKeys {
            depths: vec![0.7],
            y: None,
            time: Some(0.02),
            every: Some(2),
        });
        let train = one_axle();
        let run = spec.validate(&train).unwrap();
        let whole = run.run_recorded(|_, _| {}).unwrap();

        let (mut model, probes) = run.build().unwrap();
        let mut recorder = run.recorder(&model).unwrap();
        let mut pass = run.passage_run(&model, &probes);
        let stop = (pass.steps().1 / 2..)
            .find(|s| s % 2 != 0 && s % 3 != 0)
            .unwrap();
        while pass.steps().0 < stop {
            pass.step(&mut model).unwrap();
            recorder.after_step(model.track.soil(), pass.steps().0);
        }
        let mut w = StateWriter::new();
        model.track.save_state(&mut w);
        pass.save_state(&mut w);
        recorder.save_state(&mut w);
        let bytes = w.into_bytes();
        drop((model, pass, recorder));

        let (mut model, probes) = run.build().unwrap();
        let mut recorder = run.recorder(&model).unwrap();
        let mut pass = run.passage_run(&model, &probes);
        let mut r = StateReader::new(&bytes);
        model.track.load_state(&mut r).unwrap();
        pass.load_state(&mut r).unwrap();
        recorder.load_state(&mut r).unwrap();
        r.finish().unwrap();
        while !pass.is_done() {
            pass.step(&mut model).unwrap();
            recorder.after_step(model.track.soil(), pass.steps().0);
        }
        let result = pass.finish(&model);
        let record = recorder.finish();
        // Bit for bit: compared through the bits, so that even NaN would have to match.
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(format!("{result:?}"), format!("{:?}", whole.result));
        assert!(result.contact.is_some());
        assert_eq!(
            bits(&result.velocities[0]),
            bits(&whole.result.velocities[0])
        );
        assert!(result.velocities[0].len() == result.times.len());
        assert!(result
            .velocities
            .iter()
            .all(|v| v.iter().any(|&x| x != 0.0)));
        assert_eq!(bits(&result.times), bits(&whole.result.times));
        assert_eq!(
            bits(model.track.soil().displacements()),
            bits(whole.model.track.soil().displacements())
        );
        assert_eq!(
            bits(model.track.rail().deflections()),
            bits(whole.model.track.rail().deflections())
        );
        assert_eq!(bits(&record.element_max), bits(&whole.record.element_max));
        assert_eq!(format!("{record:?}"), format!("{:?}", whole.record));
        assert!(!record.along.is_empty() && !record.points[0].strains.is_empty());

        // A state of another model is refused, naming what differs.
        let mut other = spec.clone();
        other.mesh.length = 6.6;
        let other = other.validate(&train).unwrap();
        let (mut model, _) = other.build().unwrap();
        let e = model
            .track
            .load_state(&mut StateReader::new(&bytes))
            .unwrap_err();
        assert!(e.0.contains("the soil's displacements"), "{e}");
    }
}
