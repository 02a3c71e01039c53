//! A validated 3D run ([`FemRun`], from [`super::FemSpec::validate`]): building its model,
//! locating its receivers and running its passage with the soil's records.

use super::FemEquivalentLinear;
use crate::methods::fem::error::FemError;
use crate::methods::fem::passage::{Passage, PassageResult, PassageRun};
use crate::methods::fem::receivers::{Probe, Receiver};
use crate::methods::fem::soil_record::{
    default_sampling, SoilRecord, SoilRecordSpec, SoilRecorder,
};
use crate::methods::fem::track_model::{self, TrackModel, TrackModelSpec};
use crate::physics::soil::modulus_reduction::ModulusCurve;

/// A validated 3D run: the model's description, the passage, the receivers and what to
/// write.
#[derive(Debug, Clone, PartialEq)]
pub struct FemRun {
    pub spec: TrackModelSpec,
    pub passage: Passage,
    /// Layer names (top first) for reports.
    pub layer_names: Vec<String>,
    pub receivers: Vec<(String, Receiver)>,
    /// Receiver samples every this many soil steps.
    pub record_every: usize,
    /// A ground-surface snapshot every this many soil steps (0: none).
    pub surface_every: usize,
    /// Times (s) of whole-volume snapshots, ascending, within the run.
    pub volume_times: Vec<f64>,
    /// Time (s) of the ground-surface picture (the Mach cone).
    pub contour_time: f64,
    /// Whether the receivers' velocities are recorded (thesis fig. 6.14).
    pub velocities: bool,
    /// The highest frequency (Hz) of the receivers' spectra (thesis fig. 6.15-6.16); None:
    /// no spectra.
    pub spectra: Option<f64>,
    /// The resolution asked for: highest frequency (Hz), elements per shear wavelength.
    pub max_frequency: f64,
    pub elements_per_wavelength: f64,
    /// Whether the self-weight state is computed.
    pub gravity: bool,
    /// The two frequencies (Hz) of the ratio damping (eq. 6.8-6.9).
    pub damping_frequencies: [f64; 2],
    /// Per layer (top first): its modulus curve and its small-strain damping ratio (0 for a
    /// layer without a curve).
    pub layer_curves: Vec<Option<ModulusCurve>>,
    pub layer_damping: Vec<f64>,
    pub equivalent_linear: Option<FemEquivalentLinear>,
    /// What the run records in the soil; `every` 0 takes
    /// [`default_sampling`] at the model's step unless `strain_every` is given.
    pub soil: SoilRecordSpec,
    pub strain_every: Option<usize>,
}

/// One passage run and what it recorded.
pub struct FemPass {
    pub model: TrackModel,
    pub result: PassageResult,
    pub record: SoilRecord,
}

impl FemRun {
    /// Builds the coupled model ([`track_model::build`]) and locates the receivers in it;
    /// the passage's loads checked against the rail's step. Errors are located in `fem`.
    pub fn build(&self) -> Result<(TrackModel, Vec<Probe>), FemError> {
        let model = track_model::build(&self.spec).map_err(|e| e.within("fem"))?;
        self.check_passage(&model)?;
        let probes = self
            .receivers
            .iter()
            .map(|(name, r)| r.locate(&model, name))
            .collect::<Result<_, _>>()
            .map_err(|e| e.within("fem"))?;
        Ok((model, probes))
    }

    /// The passage over `model` (built by [`FemRun::build`], with its `probes`) as a stepper:
    /// the receivers sampled every `record_every` steps, their velocities too when asked.
    pub fn passage_run<'a>(&'a self, model: &TrackModel, probes: &'a [Probe]) -> PassageRun<'a> {
        let pass = PassageRun::new(model, &self.passage, probes, self.record_every);
        if self.velocities {
            pass.with_velocities()
        } else {
            pass
        }
    }

    /// The cost of one passage of this run, and the most passages it may make (the
    /// equivalent-linear iteration's `max_iterations`, else 1), estimated without building
    /// the model.
    pub fn cost(&self) -> Result<(crate::methods::fem::cost::Cost, usize), FemError> {
        let cost = crate::methods::fem::cost::estimate(&self.spec, self.passage.duration)?;
        let passes = self
            .equivalent_linear
            .as_ref()
            .map_or(1, |e| e.settings.max_iterations);
        Ok((cost, passes))
    }

    /// Builds the model and runs the passage, calling `observer(model, step)` after every
    /// step; the model at the end and the passage's result.
    pub fn run(
        &self,
        observer: impl FnMut(&TrackModel, u64),
    ) -> Result<(TrackModel, PassageResult), FemError> {
        let pass = self.run_recorded(observer)?;
        Ok((pass.model, pass.result))
    }

    /// Checks this run's passage against `model`, built from the same model description (its
    /// rail's step): the check [`FemRun::build`] makes, for the speeds of a curve, which share
    /// one model.
    pub fn check_passage(&self, model: &TrackModel) -> Result<(), FemError> {
        self.passage
            .check_step(model.track.rail().time_steps().1)
            .map_err(|e| FemError::from(e.within("fem")))
    }

    /// The recorder of the soil outputs on `model` (built from this run); errors name the
    /// case file's keys (`fem.stress_points.<name>.z`).
    pub fn recorder(&self, model: &TrackModel) -> Result<SoilRecorder, FemError> {
        let mut spec = self.soil.clone();
        spec.every = self.strain_every.unwrap_or_else(|| {
            default_sampling(model.track.soil().time_step(), self.max_frequency)
        });
        SoilRecorder::new(spec, model.track.soil()).map_err(|mut e| {
            e.name = format!("fem.{}", e.name);
            FemError::from(e)
        })
    }

    /// [`FemRun::run`] with the soil's records.
    pub fn run_recorded(
        &self,
        mut observer: impl FnMut(&TrackModel, u64),
    ) -> Result<FemPass, FemError> {
        let (mut model, probes) = self.build()?;
        let mut recorder = self.recorder(&model)?;
        let mut pass = self.passage_run(&model, &probes);
        while !pass.is_done() {
            pass.step(&mut model)?;
            let step = pass.steps().0;
            recorder.after_step(model.track.soil(), step);
            observer(&model, step);
        }
        let result = pass.finish_checked(&model)?;
        Ok(FemPass {
            model,
            result,
            record: recorder.finish(),
        })
    }
}
