//! Running a validated DAF curve ([`DafRun`]): the speeds (iterated on an equivalent-linear
//! soil), the receivers' histories and the field plane, and the run's work for cost
//! estimates.

use rayon::prelude::*;

use super::{input, layer_dampings, soil, DafRun, MIN_LAYER_DAMPING};
use crate::methods::moving_load::WavenumberGrid;
use crate::methods::semi_analytical::equivalent_linear::{equivalent_linear_curve, softened};
use crate::methods::semi_analytical::field::plane_field;
use crate::methods::semi_analytical::ground::{ground_response, FIELD_SUBLAYERS};
use crate::methods::semi_analytical::{
    daf_curve, finite, respond, DafCurve, SemiAnalyticalError, QUASI_STATIC_SPEED,
};
use crate::physics::foundation::{Foundation, SoilFoundation};
use crate::physics::soil::strip_field::FieldPoint;
use crate::physics::track::Track;
use crate::physics::train::Train;
use crate::progress::Watch;

impl DafRun {
    /// The DAF curve, `watch` told of each speed (a stage labelled "daf" of one unit per speed)
    /// and asked before each whether to stop: with equivalent-linear soil each speed iterated
    /// to its moduli, and the receivers' histories on the final ground.
    pub fn run(&self, watch: &dyn Watch) -> Result<DafCurve, SemiAnalyticalError> {
        watch.start("daf", self.cases.len() as u64);
        let curve = self.run_watched(watch);
        watch.finish();
        curve
    }

    fn run_watched(&self, watch: &dyn Watch) -> Result<DafCurve, SemiAnalyticalError> {
        let mut curve = match (
            &self.equivalent_linear,
            &self.profile,
            self.contact_half_width,
        ) {
            (Some(eql), Some(profile), Some(b)) => {
                let speeds: Vec<f64> = self.cases.iter().map(|c| c.speed).collect();
                // The quasi-static reference stays at the small-strain moduli.
                let mut curve =
                    reference_only(&self.track, &self.train, &self.reference, self.grid)?;
                let iterated = equivalent_linear_curve(
                    &self.track,
                    &self.train,
                    profile,
                    b,
                    self.layers_per_wavelength,
                    eql,
                    &speeds,
                    self.grid,
                    watch,
                )?;
                for (e, rail) in iterated {
                    curve.speeds.push(finite(rail)?);
                    curve.equivalent_linear.push(e);
                }
                curve
            }
            _ => daf_curve(
                &self.track,
                &self.train,
                &self.reference,
                &self.cases,
                self.grid,
                watch,
            )?,
        };
        if !self.receivers.is_empty() {
            curve.ground = (0..self.cases.len())
                .into_par_iter()
                .map(|i| {
                    ground_response(
                        &self.track,
                        &self.train,
                        &self.ground_of(&curve, i)?,
                        self.cases[i].speed,
                        self.grid,
                        &self.receivers,
                        false,
                    )
                })
                .collect::<Result<_, _>>()?;
        }
        if let Some((plane, i)) = &self.field {
            curve.field = Some(plane_field(
                &self.track,
                &self.train,
                &self.ground_of(&curve, *i)?,
                self.grid,
                plane,
            )?);
        }
        Ok(curve)
    }
}

/// What a DAF run costs ([`DafRun::work`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DafWork {
    /// Sum over the speeds (and runs) of panels x sublayers of one evaluation.
    pub total: f64,
    /// The speed (m/s) whose evaluation costs most, its k2 panels and its sublayers.
    pub speed: f64,
    pub panels: usize,
    pub sublayers: usize,
    /// The share of `total` spent on the ground's points (receivers and field plane).
    pub ground: f64,
}

/// The work of one run of a speed's equivalent-linear iteration in units of a linear speed's
/// (the strains at depth at strain accuracy): measured 4.5 on `examples/ledsgard-eql.toml` (its
/// 40 runs over 30 speeds in 53 s on two cores) and 6-10 on single runs of it at 19, 40 and
/// 56 m/s (their set-up and outputs included; docs/performance.md, "Cost estimates").
pub const EQUIVALENT_LINEAR_RUN_WORK: f64 = 6.0;

impl DafRun {
    /// The work of the run, for cost estimates: per speed, the work of one k_eq evaluation
    /// ([`SoilFoundation::evaluation_work`]) at the grid's largest wavenumber on the ray
    /// omega = k1 c, where it is largest; an equivalent-linear speed counts the runs of
    /// [`crate::methods::equivalent_linear::IterationStart::estimated_runs`] (`max_iterations` from small strain, at most 1.5
    /// from the speed below it), each [`EQUIVALENT_LINEAR_RUN_WORK`] times a linear speed's.
    /// Nothing on a Winkler bed, whose k_eq is a closed form.
    pub fn work(&self) -> DafWork {
        let k_max = self.grid.dk * (self.grid.n / 2) as f64;
        let lowest = self
            .cases
            .iter()
            .map(|c| c.speed)
            .fold(f64::INFINITY, f64::min);
        let runs_at = |speed: f64| {
            self.equivalent_linear.as_ref().map_or(1.0, |e| {
                let runs = e
                    .start
                    .estimated_runs(e.settings.max_iterations, speed <= lowest);
                EQUIVALENT_LINEAR_RUN_WORK * runs
            })
        };
        let light = self.light_damping_factor();
        let field = self.field.as_ref().map(|(plane, i)| (plane.points(), *i));
        let mut work = DafWork::default();
        for (i, c) in self.cases.iter().enumerate() {
            if let Foundation::Soil(s) = &c.foundation {
                let (panels, sublayers) = s.evaluation_work(k_max, c.speed * k_max);
                let one = light * (panels * sublayers) as f64;
                work.total += runs_at(c.speed) * one;
                // The ground's points: the receivers at every speed, the plane at its own.
                let mut points: Vec<&FieldPoint> = self.receivers.iter().collect();
                if let Some((plane, _)) = field.as_ref().filter(|f| f.1 == i) {
                    points.extend(plane);
                }
                if !points.is_empty() {
                    let reach = points.iter().fold(0.0_f64, |a, p| a.max(p.y.abs()));
                    let (p, n) = s.field_work(k_max, c.speed * k_max, reach, FIELD_SUBLAYERS);
                    let ground = light * GROUND_WORK * (p * n) as f64;
                    work.total += ground;
                    work.ground += ground;
                }
                if one > (work.panels * work.sublayers) as f64 {
                    (work.speed, work.panels, work.sublayers) = (c.speed, panels, sublayers);
                }
            }
        }
        work
    }

    /// The growth of the work with light damping: the adaptive k2 quadrature (eq. 4.3)
    /// resolves a ground pole of relative width about xi by halving panels, so its work grows
    /// with ln(1 / xi) of the least damped layer above the half-space (its lowest curve damping
    /// when iterated). Measured on Profile 3 with the top layer's xi from 0.03 down to 1e-4 (0.36,
    /// 0.75, 1.81, 3.13, 4.67 and 5.77 s for one speed): 1 + 2.3 ln(0.03 / xi) below 0.03, an
    /// upper bound at every point but the last (16 against 14 times).
    fn light_damping_factor(&self) -> f64 {
        const REFERENCE: f64 = 0.03;
        let Some(p) = &self.profile else {
            return 1.0;
        };
        let least = layer_dampings(p, self.equivalent_linear.as_ref())
            .map(|(_, lowest)| lowest)
            .fold(REFERENCE, f64::min)
            .max(MIN_LAYER_DAMPING);
        1.0 + 2.3 * (REFERENCE / least).ln()
    }

    /// The soil of speed `i` as the curve ran it: softened to its equivalent-linear moduli
    /// when iterated, else the speed's own.
    fn ground_of(&self, curve: &DafCurve, i: usize) -> Result<SoilFoundation, SemiAnalyticalError> {
        let foundation = match (curve.equivalent_linear.get(i), &self.profile) {
            (Some(e), Some(p)) => soil(
                &softened(p, &e.result.states)?,
                self.contact_half_width.expect("a soil has a strip"),
                self.layers_per_wavelength,
            )?,
            _ => self.cases[i].foundation.clone(),
        };
        match foundation {
            Foundation::Soil(s) => Ok(s),
            Foundation::Winkler(_) => Err(input(
                "daf.receivers",
                "are points of a soil; a Winkler bed has none",
            )),
        }
    }
}

/// The curve with the quasi-static reference only.
fn reference_only(
    track: &Track,
    train: &Train,
    reference: &Foundation,
    grid: WavenumberGrid,
) -> Result<DafCurve, SemiAnalyticalError> {
    Ok(DafCurve {
        grid,
        reference: finite(respond(track, train, reference, QUASI_STATIC_SPEED, grid))?,
        speeds: Vec::new(),
        equivalent_linear: Vec::new(),
        ground: Vec::new(),
        field: None,
    })
}

/// The work of the ground's points per unit of [`SoilFoundation::field_work`] at the grid's top,
/// in units of one k_eq evaluation's work: measured on `examples/profile3-field.toml` (its
/// surface plane of 41 points, 20 s of the 20.2 s run).
const GROUND_WORK: f64 = 13.0;
