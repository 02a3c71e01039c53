//! The energy balance of a passage: the loads' work against the energy stored at the end.

/// The energy balance of a run (J, the half model).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyBalance {
    /// Work done by the moving loads.
    pub work: f64,
    /// Kinetic and strain energy stored at the end (soil, rail, railpads).
    pub kinetic: f64,
    pub strain: f64,
}

impl EnergyBalance {
    /// The energy dissipated by damping and radiated through the absorbing boundaries: the
    /// work minus what is stored.
    pub fn dissipated(&self) -> f64 {
        self.work - self.kinetic - self.strain
    }

    /// Whether the balance closes: stored = kinetic + strain <= work + [`ENERGY_TOLERANCE`]
    /// max(|work|, stored), i.e. dissipated >= -tolerance (damping and radiation never add
    /// energy); otherwise a description of the excess. Not finite is an excess too.
    pub fn check(&self) -> Result<(), String> {
        let stored = self.kinetic + self.strain;
        let excess = stored - self.work;
        let scale = self.work.abs().max(stored);
        if excess.is_finite() && excess <= ENERGY_TOLERANCE * scale {
            return Ok(());
        }
        Err(format!(
            "the energy balance does not close: {stored:.4e} J stored (kinetic + strain) against {:.4e} J of work by the loads, {:.1} % more than they put in (at most {} % allowed), energy the time integration created",
            self.work,
            100.0 * excess / self.work.abs().max(f64::MIN_POSITIVE),
            100.0 * ENERGY_TOLERANCE
        ))
    }
}

/// The energy balance's tolerance: the energy stored at the end (kinetic + strain) may exceed
/// the work of the loads by at most this fraction of the larger of the two. Damping and the
/// absorbing boundaries only remove energy, and the work, summed with the velocity half a step
/// early, closes a closed undamped system's balance to 0.25 % (docs/validation.md, "3D"): a
/// larger excess is energy the integration created.
pub const ENERGY_TOLERANCE: f64 = 0.02;
