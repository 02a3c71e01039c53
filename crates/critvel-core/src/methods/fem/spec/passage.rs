//! The passage of a 3D run: the train's wheels on the rail of the half model, the quarter
//! cars, lead-in, start and duration, and the receivers.

use super::{finite, FemSpec};
use crate::error::{non_negative, positive, ParameterError};
use crate::methods::fem::error::FemError;
use crate::methods::fem::mesh::MeshSpec;
use crate::methods::fem::passage::Passage;
use crate::methods::fem::receivers::Receiver;
use crate::physics::train::Train;

/// The passage of `train` over the mesh: half of each axle load on the rail of the half
/// model, the quarter cars, lead-in, start and duration.
pub(super) fn passage(spec: &FemSpec, train: &Train, mesh: &MeshSpec) -> Result<Passage, FemError> {
    let wheels: Vec<(f64, f64)> = train
        .axles()
        .iter()
        .map(|a| (a.position, 0.5 * a.load))
        .collect();
    let vehicles = match &spec.vehicles {
        None => Vec::new(),
        Some(v) => v.quarter_cars(&wheels)?,
    };
    let length = mesh.length;
    let lead_in = non_negative(
        "fem.lead_in",
        spec.lead_in.unwrap_or(5.0_f64.min(0.2 * length)),
    )?;
    let start = finite("fem.start", spec.start.unwrap_or(0.0))?;
    let duration = match spec.duration {
        Some(d) => positive("fem.duration", d)?,
        None => {
            let leaves = length + train.length() - start;
            if leaves <= 0.0 {
                return Err(ParameterError::new(
                    "fem.start",
                    start,
                    format!("the whole train starts beyond the model (length {length} m)"),
                )
                .into());
            }
            leaves / spec.speed
        }
    };
    let passage = Passage {
        speed: spec.speed,
        wheels,
        start,
        ramp: lead_in,
        duration,
        vehicles,
    };
    passage.validate(length).map_err(|e| e.within("fem"))?;
    Ok(passage)
}

/// The receivers: by default the rail and the sleeper at mid-length. Names must be
/// unique and not blank (any text: the CSV writer quotes it); coordinates finite.
pub(super) fn receivers(spec: &FemSpec, length: f64) -> Result<Vec<(String, Receiver)>, FemError> {
    let entries = spec.receivers.clone().unwrap_or_else(|| {
        vec![
            ("rail".into(), Receiver::Rail { x: 0.5 * length }),
            ("sleeper".into(), Receiver::Sleeper { x: 0.5 * length }),
        ]
    });
    let mut receivers: Vec<(String, Receiver)> = Vec::new();
    for (i, (name, r)) in entries.into_iter().enumerate() {
        let loc = format!("fem.receivers[{}]", i + 1);
        if name.trim().is_empty() {
            return Err(FemError::input(
                format!("{loc}.name"),
                format!("= \"{name}\": give a name (receivers.csv's column is <name>_m)"),
            ));
        }
        if receivers.iter().any(|(n, _)| n == &name) {
            return Err(FemError::input(
                format!("{loc}.name"),
                format!("= \"{name}\" is used twice"),
            ));
        }
        let coordinates = match r {
            Receiver::Rail { x } | Receiver::Sleeper { x } => vec![("x", x)],
            Receiver::Ground { x, y, z } => vec![("x", x), ("y", y), ("z", z)],
        };
        for (key, v) in coordinates {
            finite(&format!("{loc}.{key}"), v)?;
        }
        receivers.push((name, r));
    }
    Ok(receivers)
}
