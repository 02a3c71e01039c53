//! `[fem.output]`: the snapshots and the ground-surface picture of a 3D run.

use crate::error::ParameterError;
use crate::methods::fem::error::FemError;
use crate::methods::fem::passage::Passage;

/// `[fem.output]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OutputKeys {
    /// A ground-surface snapshot every this many soil steps (None or 0: none).
    pub surface_every: Option<usize>,
    /// Times (s) of whole-volume snapshots, within the run.
    pub volume_times: Vec<f64>,
    /// Time (s) of the ground-surface contour picture (the Mach cone); default: when the
    /// front of the train reaches three quarters of the model (within the run).
    pub contour_time: Option<f64>,
}

/// The outputs resolved against the run.
pub(crate) struct Outputs {
    pub surface_every: usize,
    /// Ascending.
    pub volume_times: Vec<f64>,
    pub contour_time: f64,
}

impl OutputKeys {
    /// The outputs of a run of `passage` on a model of `length` (m): every time within the
    /// run (0 to its duration).
    pub(crate) fn resolve(&self, length: f64, passage: &Passage) -> Result<Outputs, FemError> {
        let duration = passage.duration;
        let within = |key: &str, t: f64| {
            if t.is_finite() && (0.0..=duration).contains(&t) {
                Ok(t)
            } else {
                Err(ParameterError::new(
                    key,
                    t,
                    format!("must be within the run (0 to {duration:.3} s)"),
                ))
            }
        };
        let mut volume_times = self.volume_times.clone();
        for (i, &t) in volume_times.iter().enumerate() {
            within(&format!("fem.output.volume_times[{}]", i + 1), t)?;
        }
        volume_times.sort_by(f64::total_cmp);
        // Default picture: the front of the train at three quarters of the model, the cone
        // of waves trailing behind the first axles.
        let contour_time = match self.contour_time {
            Some(t) => within("fem.output.contour_time", t)?,
            None => ((0.75 * length - passage.start) / passage.speed).clamp(0.0, duration),
        };
        Ok(Outputs {
            surface_every: self.surface_every.unwrap_or(0),
            volume_times,
            contour_time,
        })
    }
}
