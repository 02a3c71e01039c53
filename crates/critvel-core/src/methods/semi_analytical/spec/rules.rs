//! The rules of a DAF curve's description ([`DafSpec`]) past its speeds: the ground's
//! (damped layers, a Winkler bed's critical speed, the strip), the field plane's, the
//! equivalent-linear iteration's and the receivers', and the modulus factors'.

use super::{input, layer_dampings, DafSpec, Ground, ModulusFactors, MIN_LAYER_DAMPING};
use crate::analytical::winkler_critical_speed;
use crate::error::{positive, ParameterError};
use crate::methods::semi_analytical::field::FieldPlane;
use crate::methods::semi_analytical::SemiAnalyticalError;
use crate::physics::foundation::WinklerFoundation;
use crate::physics::soil::Profile;
use crate::physics::track::Track;

impl DafSpec {
    /// `[daf.field]`: on a soil only, its keys valid, its speed one of `speeds`: the plane and
    /// that speed's index.
    pub(super) fn field_speed(&self) -> Result<Option<(FieldPlane, usize)>, SemiAnalyticalError> {
        let Some(plane) = self.field else {
            return Ok(None);
        };
        if matches!(self.ground, Ground::Winkler(_)) {
            return Err(input(
                "daf.field",
                "is a plane of a soil; a Winkler bed has none",
            ));
        }
        plane.validate()?;
        match self.speeds.iter().position(|&v| v == plane.speed) {
            Some(i) => Ok(Some((plane, i))),
            None => Err(ParameterError::new(
                "daf.field.speed",
                plane.speed,
                format!(
                    "must be one of daf.speeds ({:?} m/s): the field is that speed's ground",
                    self.speeds
                ),
            )
            .into()),
        }
    }

    /// `[daf.equivalent_linear]` and `[[daf.receivers]]`: on a soil only, the iteration not
    /// with modulus factors, one curve per layer and the half-space, receivers in the soil.
    pub(super) fn check_equivalent_linear(&self) -> Result<(), SemiAnalyticalError> {
        let profile = match &self.ground {
            Ground::Soil(p) => p,
            Ground::Winkler(_) => {
                if self.equivalent_linear.is_some() {
                    return Err(input(
                        "daf.equivalent_linear",
                        "softens soil layers; a Winkler bed has none",
                    ));
                }
                if !self.receivers.is_empty() {
                    return Err(input(
                        "daf.receivers",
                        "are points of a soil; a Winkler bed has none",
                    ));
                }
                return Ok(());
            }
        };
        for (i, r) in self.receivers.iter().enumerate() {
            let key = format!("daf.receivers[{}]", i + 1);
            if !r.y.is_finite() {
                return Err(ParameterError::new(
                    &format!("{key}.y"),
                    r.y,
                    "must be a finite number (m across the track)",
                )
                .into());
            }
            if !(r.depth.is_finite() && r.depth >= 0.0) {
                return Err(ParameterError::new(&format!("{key}.z"), r.depth, "must be a depth >= 0 (m below the ground surface; a point above it is not in the soil)").into());
            }
        }
        let Some(eql) = &self.equivalent_linear else {
            return Ok(());
        };
        eql.settings
            .validate()
            .map_err(|e| e.within("daf.equivalent_linear"))?;
        if !self.modulus_factors.is_empty() {
            return Err(input(
                "daf.equivalent_linear",
                "and daf.modulus_factors both set the soil's moduli per speed: give one of them",
            ));
        }
        let n = profile.layers().len() + 1;
        if eql.curves.len() != n {
            return Err(input(
                "daf.equivalent_linear",
                format!(
                    "has {} layer curves for {n} soil layers (the half-space included)",
                    eql.curves.len()
                ),
            ));
        }
        if eql.curves.iter().all(Option::is_none) {
            return Err(input(
                "daf.equivalent_linear",
                "needs at least one soil layer with a modulus_curve",
            ));
        }
        if eql.depths_per_layer == 0 || eql.depths_per_layer > 50 {
            return Err(ParameterError::new(
                "daf.equivalent_linear.depths_per_layer",
                eql.depths_per_layer as f64,
                "must be between 1 and 50",
            )
            .into());
        }
        Ok(())
    }

    /// Every soil layer above the half-space must be damped by at least
    /// [`MIN_LAYER_DAMPING`], and so must every damping its equivalent-linear curve can give.
    /// An undamped layer traps surface waves whose poles lie on the real wavenumber axis:
    /// the k2 integral of eq. 4.3 then has no ordinary value, and its adaptive quadrature and
    /// the ray table refine without end (a Profile 3 speed takes 0.4 s at 3 % damping in the
    /// top layer, 5.8 s at 0.01 % and does not end at 0). The half-space may be undamped: its
    /// waves radiate through the base of the thin-layer model.
    pub(super) fn layers_damped(&self, p: &Profile) -> Result<(), SemiAnalyticalError> {
        for (i, (xi, lowest)) in layer_dampings(p, self.equivalent_linear.as_ref()).enumerate() {
            if lowest < MIN_LAYER_DAMPING || lowest.is_nan() {
                let why = format!("the semi-analytical method needs a damping ratio of at least {MIN_LAYER_DAMPING} in every layer above the half-space (an undamped layer traps surface waves on the real wavenumber axis, where the integral of eq. 4.3 does not converge; soils have 0.01-0.05)");
                let key = |k: &str| format!("soil.layers[{}].{k}", i + 1);
                return Err(if xi < MIN_LAYER_DAMPING {
                    ParameterError::new(&key("damping"), lowest, why)
                } else {
                    // The key names a curve: its value is a name, which the caller knows
                    // (`curve` is replaced by it); the number is the curve's lowest damping.
                    ParameterError::written(
                        &key("modulus_curve"),
                        "its curve",
                        format!("its lowest damping ratio {} is below the minimum: {why}; a Darendeli curve's lowest damping is its D_min, which falls towards 0 as the loading frequency nears 0.0325 Hz: raise its frequency", crate::error::Short(lowest)),
                    )
                }
                .into());
            }
        }
        Ok(())
    }

    /// A bare beam on an undamped Winkler bed has real poles at and above its critical speed
    /// sqrt(2 sqrt(k EI) / m): no steady response exists there, and the FFT would return
    /// numbers that depend on where its bins fall. Such speeds are errors.
    pub(super) fn undamped_critical(
        &self,
        w: &WinklerFoundation,
    ) -> Result<(), SemiAnalyticalError> {
        let Track::Beam(b) = &self.track else {
            return Ok(());
        };
        if w.viscous_damping > 0.0 {
            return Ok(());
        }
        let c_cr = winkler_critical_speed(
            w.stiffness + b.foundation_stiffness,
            b.rail_bending_stiffness,
            b.rail_mass,
        );
        if let Some((i, &v)) = self
            .speeds
            .iter()
            .enumerate()
            .find(|(_, &v)| v >= 0.999 * c_cr)
        {
            return Err(input(
                format!("daf.speeds[{}]", i + 1),
                format!("= {v} m/s: an undamped beam on a Winkler bed has no steady response at or above its critical speed {c_cr:.2} m/s; give foundation.viscous_damping > 0 or lower speeds"),
            ));
        }
        Ok(())
    }

    /// The strip half-width: given, else the ballast's effective half-width b alpha
    /// (ballasted); a slab or a bare beam on a soil needs it given.
    pub(super) fn contact_half_width(&self) -> Result<f64, SemiAnalyticalError> {
        if let Some(b) = self.contact_half_width {
            return Ok(positive("daf.contact_half_width", b)?);
        }
        match &self.track {
            Track::Ballasted(t) => Ok(t.half_width * t.ballast_alpha),
            Track::Slab(_) | Track::Beam(_) => Err(input(
                "daf.contact_half_width",
                "is missing: give the half-width (m) of the strip through which the track loads the soil (for a slab, usually track.half_width)",
            )),
        }
    }

    /// The modulus factors checked: one per soil layer and the half-space, each > 0, the
    /// entries in increasing speed.
    pub(super) fn factor_table(
        &self,
        p: &Profile,
    ) -> Result<Vec<ModulusFactors>, SemiAnalyticalError> {
        let n = p.layers().len() + 1;
        let mut previous: Option<f64> = None;
        for (i, e) in self.modulus_factors.iter().enumerate() {
            let key = format!("daf.modulus_factors[{}]", i + 1);
            let from = positive(&format!("{key}.from_speed"), e.from_speed)?;
            if e.factors.len() != n {
                return Err(input(
                    format!("{key}.factors"),
                    format!(
                        "has {} values: give one per soil layer, the half-space included ({n})",
                        e.factors.len()
                    ),
                ));
            }
            for (j, &f) in e.factors.iter().enumerate() {
                positive(&format!("{key}.factors[{}]", j + 1), f)?;
            }
            if let Some(prev) = previous.filter(|&prev| from <= prev) {
                return Err(input(
                    format!("{key}.from_speed"),
                    format!("= {from} m/s: entries must be in increasing speed (the previous one starts at {prev} m/s)"),
                ));
            }
            previous = Some(from);
        }
        Ok(self.modulus_factors.clone())
    }
}
