//! The moving loads of a passage: the wheels of one rail at constant speed, handed over
//! smoothly to the model over the lead-in as they enter and back as they leave.

use super::super::vehicle::QuarterCar;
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
