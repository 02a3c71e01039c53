//! Quick indicators of thesis ch. 2: cheap numbers an engineer checks first.

/// Ground Mach ratio GM = V_T / V_R (thesis eq. 2.15), train speed over Rayleigh speed.
pub fn ground_mach_ratio(train_speed: f64, rayleigh_speed: f64) -> f64 {
    train_speed / rayleigh_speed
}

/// Track condition by the ground Mach ratio (thesis Table 2.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackCondition {
    /// 0 < GM < 1: the deflection grows gradually above the static one (GM 0.5-1).
    SubCritical,
    /// GM = 1: surface waves radiate, large transient deflections.
    Critical,
    /// GM > 1: a Mach cone forms; the response decreases again.
    SuperCritical,
}

/// Half-width of the band |GM - 1| <= this read as "GM = 1" in Table 2.3 (critvel's choice:
/// the thesis gives an equality; 5 % is within the accuracy of the soil data).
pub const CRITICAL_BAND: f64 = 0.05;

impl TrackCondition {
    /// Condition for ground Mach ratio `gm` (Table 2.3, with [`CRITICAL_BAND`]).
    pub fn from_mach_ratio(gm: f64) -> Self {
        if (gm - 1.0).abs() <= CRITICAL_BAND {
            Self::Critical
        } else if gm < 1.0 {
            Self::SubCritical
        } else {
            Self::SuperCritical
        }
    }

    /// The condition as Table 2.3 names it.
    pub fn label(self) -> &'static str {
        match self {
            Self::SubCritical => "sub-critical",
            Self::Critical => "critical",
            Self::SuperCritical => "super-critical",
        }
    }
}

/// Mach half-angle alpha = asin(1 / GM) (thesis eq. 2.16), radians; the cone's total angle is
/// 2 alpha. `None` for GM <= 1 (no cone).
pub fn mach_half_angle(gm: f64) -> Option<f64> {
    (gm > 1.0).then(|| (1.0 / gm).asin())
}

/// Resonance frequency of mode `n` >= 1 of a layer of thickness `thickness` (m) on a rigid
/// base, f_n = v (2n - 1) / (4 H) (thesis eq. 2.17, with v = V_p; with v = V_s it is the
/// shear resonance of the stratum), Hz.
pub fn layer_resonance(wave_speed: f64, thickness: f64, n: u32) -> f64 {
    wave_speed * (2 * n - 1) as f64 / (4.0 * thickness)
}

/// Resonant train-track velocity V_RTT = lambda_p f_n (thesis eq. 2.18), m/s, for a loading
/// wavelength `bogie_spacing` (m, centre-to-centre distance of the double bogie) and a
/// resonance frequency f_n (Hz).
pub fn resonant_train_track_velocity(bogie_spacing: f64, frequency: f64) -> f64 {
    bogie_spacing * frequency
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_2_3_conditions_and_mach_angle() {
        assert_eq!(
            TrackCondition::from_mach_ratio(0.6),
            TrackCondition::SubCritical
        );
        assert_eq!(
            TrackCondition::from_mach_ratio(1.0),
            TrackCondition::Critical
        );
        assert_eq!(
            TrackCondition::from_mach_ratio(1.5),
            TrackCondition::SuperCritical
        );
        // GM = 2: alpha = 30 degrees.
        assert!((mach_half_angle(2.0).unwrap().to_degrees() - 30.0).abs() < 1e-12);
        assert_eq!(mach_half_angle(0.9), None);
    }

    #[test]
    fn quarter_wavelength_resonance() {
        // 4 H = lambda at n = 1: 100 m/s over 5 m -> 5 Hz; n = 2 -> 15 Hz.
        assert!((layer_resonance(100.0, 5.0, 1) - 5.0).abs() < 1e-12);
        assert!((layer_resonance(100.0, 5.0, 2) - 15.0).abs() < 1e-12);
        assert!((resonant_train_track_velocity(17.7, 5.0) - 88.5).abs() < 1e-12);
    }
}
