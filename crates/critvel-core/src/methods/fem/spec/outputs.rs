//! `[fem.output]`: the snapshots, the ground-surface picture, the receivers' velocities and
//! their spectra (thesis §6.7.1) of a 3D run.

use crate::error::{positive, ParameterError};
use crate::methods::fem::error::FemError;
use crate::methods::fem::passage::Passage;

/// `[fem.output]`.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct OutputKeys {
    /// A ground-surface snapshot every this many soil steps (None or 0: none).
    pub surface_every: Option<usize>,
    /// Times (s) of whole-volume snapshots, within the run.
    pub volume_times: Vec<f64>,
    /// Time (s) of the ground-surface contour picture (the Mach cone); default: when the
    /// front of the train reaches three quarters of the model (within the run).
    pub contour_time: Option<f64>,
    /// Also record every receiver's vertical velocity (m/s; thesis fig. 6.14).
    pub velocities: bool,
    /// Write the receivers' amplitude spectra ([`crate::numerics::spectrum`]; thesis fig.
    /// 6.15-6.16).
    pub spectra: bool,
    /// Highest frequency (Hz) of the spectra written, default [`DEFAULT_SPECTRA_MAX_FREQUENCY`]
    /// (only with `spectra`).
    pub spectra_max_frequency: Option<f64>,
}

/// The default highest frequency of the spectra (Hz): above the thesis' ranges of interest
/// (3-30 Hz, §6.7.1) and the axle-passing frequency v / a of a 2.5 m bogie at 300 km/h (33 Hz).
pub const DEFAULT_SPECTRA_MAX_FREQUENCY: f64 = 50.0;

/// The outputs resolved against the run.
pub(crate) struct Outputs {
    pub surface_every: usize,
    /// Ascending.
    pub volume_times: Vec<f64>,
    pub contour_time: f64,
    pub velocities: bool,
    /// The spectra's highest frequency (Hz); None: no spectra.
    pub spectra: Option<f64>,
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
        let spectra = match (self.spectra, self.spectra_max_frequency) {
            (false, None) => None,
            (false, Some(f)) => {
                return Err(ParameterError::new(
                    "fem.output.spectra_max_frequency",
                    f,
                    "is given but fem.output.spectra is not true: set spectra = true to write spectra.csv",
                )
                .into())
            }
            (true, f) => Some(positive(
                "fem.output.spectra_max_frequency",
                f.unwrap_or(DEFAULT_SPECTRA_MAX_FREQUENCY),
            )?),
        };
        Ok(Outputs {
            surface_every: self.surface_every.unwrap_or(0),
            volume_times,
            contour_time,
            velocities: self.velocities,
            spectra,
        })
    }
}
