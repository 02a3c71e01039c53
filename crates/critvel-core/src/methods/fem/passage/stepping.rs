//! The time loop of a passage, one soil step at a time: the loads (or quarter cars) on the
//! rail, the probes read every few steps, the rail's envelope, the work of the loads, and the
//! divergence checks.

use super::super::beam::RailBeam;
use super::super::error::Diverged;
use super::super::receivers::Probe;
use super::super::track_model::TrackModel;
use super::super::vehicle::QuarterCarState;
use super::energy::EnergyBalance;
use super::loads::Passage;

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

/// A passage in progress, one soil step at a time: the caller may stop between steps, finish
/// with what has been computed ([`PassageRun::finish`]), or save the state
/// ([`PassageRun::save_state`] with the model's,
/// [`super::super::coupled::CoupledTrack::save_state`]) and continue later from it, bit for bit.
pub struct PassageRun<'a> {
    pub(super) passage: &'a Passage,
    pub(super) probes: &'a [Probe],
    pub(super) record_every: u64,
    /// The model's length (m) and its rail element (m), and the rail nodes of the middle half
    /// outside the ramps (first, last).
    pub(super) length: f64,
    pub(super) h: f64,
    pub(super) zone: (usize, usize),
    /// Soil steps taken and planned.
    pub(super) step: u64,
    pub(super) steps: u64,
    /// Whether the probes' velocities are recorded beside their displacements, and scratch:
    /// the probes' displacements before a sampled step.
    pub(super) velocities: bool,
    pub(super) before: Vec<f64>,
    /// The result so far (its energy and contact filled by [`PassageRun::finish`]).
    pub(super) result: PassageResult,
    /// Work done by the loads so far (J).
    pub(super) work: f64,
    pub(super) states: Vec<QuarterCarState>,
    /// The smallest and largest contact force (N) of a wheel fully on the model so far.
    pub(super) contact: (f64, f64),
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
    /// displacement does (checked every `SOIL_CHECK_EVERY` (16) steps and at the last).
    pub fn step(&mut self, model: &mut TrackModel) -> Result<(), Diverged> {
        self.step += 1;
        let step = self.step;
        let due = step.is_multiple_of(self.record_every);
        if due && self.velocities {
            self.before.clear();
            self.before
                .extend(self.probes.iter().map(|p| p.read(model)));
        }
        self.advance(model);
        self.check_rail(model)?;
        // The whole state: a soil node can swing while the rail stays bounded (a railpad on a
        // single soil node over fine elements, issue 29).
        if step.is_multiple_of(SOIL_CHECK_EVERY) || step == self.steps {
            self.check_soil(model)?;
        }
        self.update_peaks(model);
        if due {
            self.record(model);
        }
        Ok(())
    }

    /// The track's soil step under the loads or the quarter cars at their positions, with
    /// the work the loads do on the rail and the wheels' contact forces.
    fn advance(&mut self, model: &mut TrackModel) {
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
    }

    /// The rail's envelope after a step, and [`Diverged`] if its deflection exceeds
    /// [`UNSTABLE`] or is not finite.
    fn check_rail(&mut self, model: &TrackModel) -> Result<(), Diverged> {
        let w = model.track.rail().deflections();
        let mut largest: f64 = 0.0;
        let mut finite = true;
        for (e, &wi) in self.result.envelope.iter_mut().zip(w) {
            e.0 = e.0.max(wi);
            e.1 = e.1.max(-wi);
            largest = largest.max(wi.abs());
            finite &= wi.is_finite();
        }
        if !finite || largest >= UNSTABLE {
            return Err(Diverged {
                time: model.track.soil().time().0,
                step: self.step,
                deflection: largest,
                what: format!("the rail deflection reached {largest:.3e} m"),
            });
        }
        Ok(())
    }

    /// [`Diverged`] if a soil displacement exceeds [`UNSTABLE`] or is not finite.
    fn check_soil(&self, model: &TrackModel) -> Result<(), Diverged> {
        let soil = model.track.soil().displacements();
        let (mut worst, mut finite) = (0.0_f64, true);
        for &u in soil {
            worst = worst.max(u.abs());
            finite &= u.is_finite();
        }
        if !finite || worst >= UNSTABLE {
            return Err(Diverged {
                time: model.track.soil().time().0,
                step: self.step,
                deflection: worst,
                what: format!("a soil displacement reached {worst:.3e} m"),
            });
        }
        Ok(())
    }

    /// The rail's largest deflection and rise over the middle zone so far, and where.
    fn update_peaks(&mut self, model: &TrackModel) {
        let result = &mut self.result;
        let w = model.track.rail().deflections();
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
    }

    /// A sample of the probes: the time, their displacements and, if recorded, their
    /// velocities over the step from the displacements before it.
    fn record(&mut self, model: &TrackModel) {
        let result = &mut self.result;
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
}
