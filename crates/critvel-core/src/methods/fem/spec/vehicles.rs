//! `[fem.vehicles]`: a quarter car per wheel (eq. 6.17) and the presets of its values.

use crate::error::ParameterError;
use crate::methods::fem::error::FemError;
use crate::methods::fem::vehicle::{QuarterCar, GRAVITY};

/// The presets of `[fem.vehicles]`, by the names of [`VEHICLE_PRESETS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum VehiclePreset {
    #[serde(rename = "x2000")]
    X2000,
    #[serde(rename = "alfa-pendular")]
    AlfaPendular,
}

/// The presets by name: (name, preset, [bogie mass, wheel mass, primary k, c, secondary k,
/// c] per wheel). Alfa-Pendular: bogie 4.8 t / 4 and wheelset 1.7 t / 2 from thesis Table
/// 6.3 (mid values of its ranges); X2000: bogie about 5 t and wheelset about 1.5 t (public
/// data, approximate). The suspensions of both are typical of passenger stock (primary about
/// 1 MN/m and 10 kN s/m, secondary about 0.2 MN/m and 20 kN s/m per wheel) and are
/// approximations: the thesis does not give them.
pub const VEHICLE_PRESETS: [(&str, VehiclePreset, [f64; 6]); 2] = [
    (
        "x2000",
        VehiclePreset::X2000,
        [1250.0, 750.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4],
    ),
    (
        "alfa-pendular",
        VehiclePreset::AlfaPendular,
        [1200.0, 850.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4],
    ),
];

impl VehiclePreset {
    /// [bogie mass, wheel mass (kg), primary stiffness (N/m) and damping (N s/m), secondary
    /// stiffness and damping], per wheel.
    pub fn values(self) -> [f64; 6] {
        VEHICLE_PRESETS
            .iter()
            .find(|(_, p, _)| *p == self)
            .map(|&(_, _, v)| v)
            .expect("every preset is in the table")
    }
}

/// `[fem.vehicles]`: a quarter car per wheel (eq. 6.17), its body mass the rest of the
/// wheel's load. A preset gives the values the other keys do not (all per wheel).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleKeys {
    pub preset: Option<VehiclePreset>,
    /// kg: a quarter of a bogie frame (m_b / 4).
    pub bogie_mass: Option<f64>,
    /// kg: half a wheelset (the unsprung mass of one wheel).
    pub wheel_mass: Option<f64>,
    /// N/m and N s/m between the wheel and the bogie.
    pub primary_stiffness: Option<f64>,
    pub primary_damping: Option<f64>,
    /// N/m and N s/m between the bogie and the car body.
    pub secondary_stiffness: Option<f64>,
    pub secondary_damping: Option<f64>,
    /// Hertz constant K_H (N/m^1.5) of F = K_H d^1.5 (eq. 6.18), default 1e9.
    pub hertz: Option<f64>,
}

impl VehicleKeys {
    /// One quarter car per wheel (position m, load N), each with the wheel's load as its
    /// weight.
    pub(crate) fn quarter_cars(&self, wheels: &[(f64, f64)]) -> Result<Vec<QuarterCar>, FemError> {
        let preset = self.preset.map(VehiclePreset::values);
        let keys = [
            ("bogie_mass", self.bogie_mass),
            ("wheel_mass", self.wheel_mass),
            ("primary_stiffness", self.primary_stiffness),
            ("primary_damping", self.primary_damping),
            ("secondary_stiffness", self.secondary_stiffness),
            ("secondary_damping", self.secondary_damping),
        ];
        let mut values = [0.0; 6];
        for (i, (key, given)) in keys.iter().enumerate() {
            values[i] = match (given, preset) {
                (Some(x), _) => *x,
                (None, Some(p)) => p[i],
                (None, None) => {
                    return Err(FemError::input(
                        format!("fem.vehicles.{key}"),
                        "is missing: give it, or a preset (\"x2000\" or \"alfa-pendular\")",
                    ))
                }
            };
        }
        let [bogie, wheel, kp, cp, ks, cs] = values;
        let hertz = self.hertz.unwrap_or(1e9);
        wheels
            .iter()
            .enumerate()
            .map(|(i, &(_, load))| {
                let body = load / GRAVITY - bogie - wheel;
                if body.is_nan() || body <= 0.0 {
                    return Err(ParameterError::new(
                        "fem.vehicles.bogie_mass",
                        bogie,
                        format!(
                            "with wheel_mass = {wheel} kg weighs {:.0} N, more than wheel {} carries ({load:.0} N): lower bogie_mass or wheel_mass",
                            (bogie + wheel) * GRAVITY,
                            i + 1,
                        ),
                    )
                    .into());
                }
                let q = QuarterCar {
                    body_mass: body,
                    bogie_mass: bogie,
                    wheel_mass: wheel,
                    secondary_stiffness: ks,
                    secondary_damping: cs,
                    primary_stiffness: kp,
                    primary_damping: cp,
                    hertz,
                };
                q.validate().map_err(|e| e.within("fem.vehicles"))?;
                Ok(q)
            })
            .collect()
    }
}
