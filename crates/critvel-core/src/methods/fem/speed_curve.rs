//! A DAF curve of the 3D model (thesis §6.7, fig. 6.20): the passage at each of several
//! speeds, each one's largest rail deflection over the quasi-static reference.
//!
//! The reference is the largest static deflection of the rail's middle node as the train's
//! wheels pass over it ([`QuasiStatic`]), on the model with the small-strain soil (as the
//! semi-analytical method keeps the small-strain moduli for its reference): the train at a
//! speed that excites no inertia. The speeds run in order, each by the caller's runner (which
//! writes whatever outputs it keeps); with `start = "previous_speed"` the equivalent-linear
//! iteration of a speed starts from the last proposals of the speed before it. A speed the
//! runner reports stopped (the watch asked it to) ends the curve: the speeds before it are its
//! points.

use super::equivalent_linear::FemEquivalentLinearResult;
use super::error::FemError;
use super::spec::FemRun;
use super::statics;
use super::track_model::TrackModel;
use crate::methods::equivalent_linear::IterationStart;

/// The relative residual to which the rail's static line is solved.
const STATIC_TOLERANCE: f64 = 1e-8;

/// The quasi-static reference of a DAF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuasiStatic {
    /// The rail middle node's largest static deflection under the passing wheels (m,
    /// downward positive).
    pub max_downward: f64,
    /// The conjugate-gradient iterations of the rail's static line.
    pub iterations: usize,
}

impl QuasiStatic {
    /// The reference on `model` under `wheels` ((distance behind the front, m; load, N) each):
    /// the rail's static line under a unit load on its middle node
    /// ([`statics::rail_influence`]), then its largest sum over the train's positions
    /// ([`statics::RailInfluence::quasi_static_peak`], by reciprocity).
    pub fn on(model: &TrackModel, wheels: &[(f64, f64)]) -> Result<Self, FemError> {
        let rail = model.track.rail();
        let node = (rail.deflections().len() - 1) / 2;
        let line = statics::rail_influence(model, node, STATIC_TOLERANCE)?;
        Ok(Self {
            max_downward: line.quasi_static_peak(rail.element_length(), wheels),
            iterations: line.iterations,
        })
    }
}

/// What the runner of one speed gives the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPeaks {
    /// The rail's largest deflection and rise over the passage (m).
    pub max_downward: f64,
    pub max_upward: f64,
    /// With `[fem.equivalent_linear]`: the iteration's outcome.
    pub equivalent_linear: Option<FemEquivalentLinearResult>,
}

/// How the equivalent-linear iteration of a speed went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IterationSummary {
    pub converged: bool,
    /// The runs of the model it made.
    pub runs: usize,
    /// The layer (index, 0 = top) whose effective strain left the curves' range and stopped
    /// it, if one did.
    pub beyond_range: Option<usize>,
}

/// One speed of the curve.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePoint {
    /// m/s.
    pub speed: f64,
    /// The rail's largest deflection and rise (m), and the DAF: `max_downward` over the
    /// quasi-static reference.
    pub max_downward: f64,
    pub max_upward: f64,
    pub daf: f64,
    /// With the iteration: how it went.
    pub iteration: Option<IterationSummary>,
    /// The speed (m/s) whose last proposals started the iteration; None: small strain.
    pub started_from: Option<f64>,
}

/// A curve: its reference and the speeds run.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCurve {
    pub reference: QuasiStatic,
    /// The speeds completed, in order.
    pub points: Vec<CurvePoint>,
    /// The index into the runs of the speed that was stopped, if one was (the curve then ends
    /// before it).
    pub stopped: Option<usize>,
}

impl SpeedCurve {
    /// Whether every speed ran to its end.
    pub fn complete(&self) -> bool {
        self.stopped.is_none()
    }
}

/// Runs the curve of `runs` (one per speed, in order) against `reference`: `run_speed(i,
/// start)` runs speed `i` (its iteration from `start`, the speed before it's outcome when the
/// run asks for `previous_speed`) and returns its peaks, or None when it was stopped, which
/// ends the curve.
pub fn speed_curve<E>(
    runs: &[&FemRun],
    reference: QuasiStatic,
    mut run_speed: impl FnMut(
        usize,
        Option<&FemEquivalentLinearResult>,
    ) -> Result<Option<SpeedPeaks>, E>,
) -> Result<SpeedCurve, E> {
    let mut points = Vec::with_capacity(runs.len());
    // The speed before's iteration, when the next one starts from it.
    let mut previous: Option<(f64, FemEquivalentLinearResult)> = None;
    for (i, run) in runs.iter().enumerate() {
        let speed = run.passage.speed;
        let Some(peaks) = run_speed(i, previous.as_ref().map(|p| &p.1))? else {
            return Ok(SpeedCurve {
                reference,
                points,
                stopped: Some(i),
            });
        };
        points.push(CurvePoint {
            speed,
            max_downward: peaks.max_downward,
            max_upward: peaks.max_upward,
            daf: peaks.max_downward / reference.max_downward,
            iteration: peaks.equivalent_linear.as_ref().map(|o| IterationSummary {
                converged: o.result.converged,
                runs: o.result.iterations.len(),
                beyond_range: o.result.beyond_range,
            }),
            started_from: previous.as_ref().map(|p| p.0),
        });
        let chained = run.equivalent_linear.map(|e| e.start) == Some(IterationStart::PreviousSpeed);
        previous = peaks
            .equivalent_linear
            .filter(|_| chained)
            .map(|o| (speed, o));
    }
    Ok(SpeedCurve {
        reference,
        points,
        stopped: None,
    })
}
