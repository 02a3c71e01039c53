//! A passage's state saved and loaded (with the model's, `CoupledTrack::save_state`): a run
//! stopped, saved and continued equals one that never stopped, bit for bit.

use super::super::state::{StateError, StateReader, StateWriter};
use super::stepping::PassageRun;

impl PassageRun<'_> {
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
