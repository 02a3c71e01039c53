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

mod energy;
mod loads;
mod saved;
mod stepping;

pub use energy::{EnergyBalance, ENERGY_TOLERANCE};
pub use loads::Passage;
pub use stepping::{PassageResult, PassageRun};

use super::error::Diverged;
use super::receivers::Probe;
use super::track_model::TrackModel;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::fem::receivers::Receiver;
    use crate::methods::fem::spec::tests::{one_axle, small};
    use crate::methods::fem::spec::{StrainKeys, VehicleKeys, VehiclePreset};
    use crate::methods::fem::state::{StateReader, StateWriter};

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
