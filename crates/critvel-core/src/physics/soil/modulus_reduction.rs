//! Modulus-reduction and damping curves of the equivalent-linear method (thesis §2.4.3 and
//! §6.5.1, after Costa et al. 2010): the secant shear modulus ratio G/G_max and the damping
//! ratio xi of a soil as functions of the effective shear strain gamma.
//!
//! # Units: strain is a plain number, NOT percent
//!
//! Every strain here (the argument of [`ModulusCurve::g_ratio`] and [`ModulusCurve::damping`],
//! the strains of a table, `reference_strain`) is the **dimensionless engineering shear strain**:
//! `1e-4` means 0.01 %. Published curves (Vucetic & Dobry 1991, Darendeli 2001, ...) are printed
//! with the strain in **percent**: divide their abscissae by 100. Damping ratios are
//! **fractions** (0.05 = 5 %), not percent; the models that are published in percent
//! (Darendeli) are converted inside.
//!
//! # Models
//!
//! - [`ModulusCurve::table`]: measured points, interpolated linearly in log10(strain);
//! - [`ModulusCurve::hyperbolic`]: Hardin & Drnevich (1972);
//! - [`ModulusCurve::darendeli`]: Darendeli (2001), the modified hyperbolic model with its mean
//!   coefficients;
//! - [`ModulusCurve::ishibashi_zhang`]: Ishibashi & Zhang (1993).
//!
//! The Vucetic & Dobry (1991) curves are not shipped: they are published as figures, and no
//! tabulation of them from a source that could be checked was found (see
//! `docs/semi-analytical.md`); give them as a table read off the published figure instead.

use crate::error::{non_negative, positive, ParameterError};

/// The standard atmosphere (Pa), Darendeli's (2001) unit of stress.
pub const ATMOSPHERIC_PRESSURE: f64 = 101_325.0;

/// The default maximum damping ratio xi_max of [`ModulusCurve::hyperbolic`], 0.25: a round
/// value chosen here (not a published constant) inside the range of the large-strain damping of
/// soils; Hardin & Drnevich (1972) give xi_max by soil type, and a case should set its own.
pub const DEFAULT_MAX_DAMPING: f64 = 0.25;

/// The mean coefficients phi_1 .. phi_12 of Darendeli's (2001) model (his §9.2, as reproduced
/// by an open implementation of the model, the dissertation not being at hand; phi_2 = 0.0010,
/// sometimes quoted as 1.01e-3), indexed from 0: `DARENDELI_PHI[0]` is phi_1.
pub const DARENDELI_PHI: [f64; 12] = [
    0.0352, 0.0010, 0.3246, 0.3483, 0.9190, 0.8005, 0.0129, -0.1069, -0.2889, 0.2919, 0.6329,
    -0.0057,
];

/// A modulus-reduction curve G/G_max(gamma), in (0, 1], with its damping ratio xi(gamma).
///
/// Build one with [`Self::table`], [`Self::hyperbolic`], [`Self::darendeli`] or
/// [`Self::ishibashi_zhang`]; each validates its parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ModulusCurve {
    kind: Kind,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Table {
        /// (log10 strain, G/G_max).
        g_ratio: Vec<(f64, f64)>,
        /// (log10 strain, xi), or None: the layer keeps its small-strain damping.
        damping: Option<Vec<(f64, f64)>>,
    },
    Hyperbolic {
        reference_strain: f64,
        max_damping: f64,
    },
    Darendeli {
        /// gamma_r (-, not percent).
        reference_strain: f64,
        /// The curvature a = phi_5.
        curvature: f64,
        /// D_min (fraction).
        min_damping: f64,
        /// The scaling b = phi_11 + phi_12 ln N.
        scaling: f64,
    },
    IshibashiZhang {
        plasticity_index: f64,
        /// sigma'_m in kPa, the unit of the published fit.
        mean_effective_stress_kpa: f64,
    },
}

/// The inputs of [`ModulusCurve::darendeli`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DarendeliInputs {
    /// Plasticity index PI (%), >= 0 (0 for non-plastic soils).
    pub plasticity_index: f64,
    /// Overconsolidation ratio OCR (-), >= 1.
    pub ocr: f64,
    /// Mean effective confining stress sigma'_0 (Pa), > 0.
    pub mean_effective_stress: f64,
    /// Loading frequency f (Hz), > 0; Darendeli's default 1 Hz.
    pub frequency: f64,
    /// Number of loading cycles N, >= 1; Darendeli's default 10.
    pub cycles: f64,
}

impl DarendeliInputs {
    /// The default loading frequency (Hz) of Darendeli's model.
    pub const DEFAULT_FREQUENCY: f64 = 1.0;
    /// The default number of loading cycles of Darendeli's model.
    pub const DEFAULT_CYCLES: f64 = 10.0;
}

impl ModulusCurve {
    /// A measured curve: `g_ratio` points (strain, G/G_max) and optionally `damping` points
    /// (strain, xi), strains dimensionless (**not percent**).
    ///
    /// Strains must be finite, > 0 and strictly increasing; G/G_max in (0, 1] and
    /// non-increasing; xi in [0, 0.5) and non-decreasing. Both are interpolated linearly in
    /// log10(strain); below the first strain the first value holds, above the last the last
    /// value. Without `damping` the curve leaves the damping to the layer: [`Self::damping`]
    /// returns the layer's small-strain damping.
    ///
    /// Errors name the key `g_ratio[i]` or `damping_ratio[i]`, counted from 1.
    pub fn table(
        g_ratio: &[(f64, f64)],
        damping: Option<&[(f64, f64)]>,
    ) -> Result<Self, ParameterError> {
        let g_ratio = table_points("g_ratio", "G/G_max", "in (0, 1]", g_ratio, |v| {
            v > 0.0 && v <= 1.0
        })?;
        if let Some(i) = (1..g_ratio.len()).find(|&i| g_ratio[i].1 > g_ratio[i - 1].1) {
            return Err(ParameterError::new(
                &format!("g_ratio[{}]", i + 1),
                g_ratio[i].1,
                format!(
                    "G/G_max must not increase with strain (the previous point has {})",
                    g_ratio[i - 1].1
                ),
            ));
        }
        let damping = match damping {
            None => None,
            Some(points) => {
                let d = table_points(
                    "damping_ratio",
                    "damping ratio",
                    "in [0, 0.5) (a fraction, not percent)",
                    points,
                    |v| (0.0..0.5).contains(&v),
                )?;
                if let Some(i) = (1..d.len()).find(|&i| d[i].1 < d[i - 1].1) {
                    return Err(ParameterError::new(
                        &format!("damping_ratio[{}]", i + 1),
                        d[i].1,
                        format!(
                            "the damping ratio must not decrease with strain (the previous point has {})",
                            d[i - 1].1
                        ),
                    ));
                }
                Some(d)
            }
        };
        Ok(Self {
            kind: Kind::Table { g_ratio, damping },
        })
    }

    /// The hyperbolic curve of Hardin & Drnevich (1972):
    /// G/G_max = 1 / (1 + gamma / gamma_ref), with the damping
    /// xi = xi_min + (xi_max - xi_min) (1 - G/G_max),
    /// xi_min being the layer's small-strain damping (Hardin & Drnevich's xi = xi_max (1 - G/G_max)
    /// shifted so that it starts from the layer's damping).
    ///
    /// `reference_strain` gamma_ref (-, **not percent**) > 0 is the strain at which
    /// G/G_max = 0.5; `max_damping` xi_max in [0, 0.5), default [`DEFAULT_MAX_DAMPING`].
    pub fn hyperbolic(
        reference_strain: f64,
        max_damping: Option<f64>,
    ) -> Result<Self, ParameterError> {
        positive("reference_strain", reference_strain)?;
        let max_damping = max_damping.unwrap_or(DEFAULT_MAX_DAMPING);
        damping_ratio("max_damping", max_damping)?;
        Ok(Self {
            kind: Kind::Hyperbolic {
                reference_strain,
                max_damping,
            },
        })
    }

    /// Darendeli's (2001) modified hyperbolic model with his mean coefficients
    /// [`DARENDELI_PHI`] (phi_1 .. phi_12; his eq. 9.1a-d and §9.3):
    ///
    /// - reference strain (percent) gamma_r = (phi_1 + phi_2 PI OCR^phi_3) sigma'_0^phi_4,
    ///   sigma'_0 in atm ([`ATMOSPHERIC_PRESSURE`]);
    /// - G/G_max = 1 / (1 + (gamma / gamma_r)^a), a = phi_5;
    /// - D_min (percent) = (phi_6 + phi_7 PI OCR^phi_8) sigma'_0^phi_9 (1 + phi_10 ln f);
    /// - b = phi_11 + phi_12 ln N;
    /// - D = b (G/G_max)^0.1 D_Masing + D_min, with the Masing damping of the a = 1 hyperbola in
    ///   closed form, D_Masing,a=1 (percent) =
    ///   (100 / pi) [4 (gamma - gamma_r ln((gamma + gamma_r) / gamma_r)) / (gamma^2 / (gamma + gamma_r)) - 2],
    ///   corrected for a by D_Masing = c_1 D_Masing,a=1 + c_2 D_Masing,a=1^2 + c_3 D_Masing,a=1^3
    ///   (percent), c_1 = -1.1143 a^2 + 1.8618 a + 0.2523, c_2 = 0.0805 a^2 - 0.0710 a - 0.0095,
    ///   c_3 = -0.0005 a^2 + 0.0002 a + 0.0003.
    ///
    /// [`Self::damping`] returns D as a fraction (D / 100); it tends to D_min at small strain,
    /// which replaces the layer's own small-strain damping.
    ///
    /// Errors name `plasticity_index`, `ocr`, `mean_effective_stress`, `frequency`, `cycles`.
    pub fn darendeli(inputs: DarendeliInputs) -> Result<Self, ParameterError> {
        let DarendeliInputs {
            plasticity_index: pi,
            ocr,
            mean_effective_stress,
            frequency,
            cycles,
        } = inputs;
        non_negative("plasticity_index", pi)?;
        if !(ocr.is_finite() && ocr >= 1.0) {
            return Err(ParameterError::new(
                "ocr",
                ocr,
                "must be a finite number >= 1 (1: normally consolidated)",
            ));
        }
        positive("mean_effective_stress", mean_effective_stress)?;
        positive("frequency", frequency)?;
        if !(cycles.is_finite() && cycles >= 1.0) {
            return Err(ParameterError::new(
                "cycles",
                cycles,
                "must be a finite number >= 1",
            ));
        }
        let phi = DARENDELI_PHI;
        let sigma = mean_effective_stress / ATMOSPHERIC_PRESSURE;
        let gamma_r_percent = (phi[0] + phi[1] * pi * ocr.powf(phi[2])) * sigma.powf(phi[3]);
        let d_min_percent = (phi[5] + phi[6] * pi * ocr.powf(phi[7]))
            * sigma.powf(phi[8])
            * (1.0 + phi[9] * frequency.ln());
        let scaling = phi[10] + phi[11] * cycles.ln();
        if !(0.0..50.0).contains(&d_min_percent) {
            // 1 + phi_10 ln f < 0 below f = exp(-1 / phi_10) = 0.0325 Hz.
            let floor = (-1.0 / phi[9]).exp();
            return Err(ParameterError::new(
                "frequency",
                frequency,
                format!(
                    "gives Darendeli's D_min = {d_min_percent} %, outside [0, 50) % (f must be >= exp(-1 / phi_10) = {floor:.4} Hz)"
                ),
            ));
        }
        if scaling <= 0.0 {
            return Err(ParameterError::new(
                "cycles",
                cycles,
                "gives Darendeli's b = phi_11 + phi_12 ln N <= 0",
            ));
        }
        Ok(Self {
            kind: Kind::Darendeli {
                reference_strain: gamma_r_percent / 100.0,
                curvature: phi[4],
                min_damping: d_min_percent / 100.0,
                scaling,
            },
        })
    }

    /// Ishibashi & Zhang's (1993) curves, closed forms in the plasticity index PI (%) and the
    /// mean effective stress sigma'_m (given in Pa, used in kPa as in their fit), gamma
    /// dimensionless:
    ///
    /// - G/G_max = K(gamma, PI) sigma'_m^(m(gamma, PI) - m_0), capped at 1 (the cap is ours: at
    ///   very small strain and high stress the fit slightly exceeds 1);
    /// - K = 0.5 {1 + tanh[ln(((0.000102 + n(PI)) / gamma)^0.492)]};
    /// - m - m_0 = 0.272 {1 - tanh[ln((0.000556 / gamma)^0.4)]} exp(-0.0145 PI^1.3);
    /// - n(PI) = 0 (PI = 0), 3.37e-6 PI^1.404 (0 < PI <= 15), 7.0e-7 PI^1.976 (15 < PI <= 70),
    ///   2.7e-5 PI^1.115 (PI > 70);
    /// - xi = 0.333 (1 + exp(-0.0145 PI^1.3)) / 2 [0.586 (G/G_max)^2 - 1.547 G/G_max + 1].
    ///
    /// The damping replaces the layer's own small-strain damping.
    pub fn ishibashi_zhang(
        plasticity_index: f64,
        mean_effective_stress: f64,
    ) -> Result<Self, ParameterError> {
        non_negative("plasticity_index", plasticity_index)?;
        positive("mean_effective_stress", mean_effective_stress)?;
        Ok(Self {
            kind: Kind::IshibashiZhang {
                plasticity_index,
                mean_effective_stress_kpa: mean_effective_stress / 1e3,
            },
        })
    }

    /// The secant modulus ratio G/G_max (in (0, 1]) at the shear strain `gamma`
    /// (dimensionless, **not percent**; `gamma <= 0` gives the small-strain value).
    pub fn g_ratio(&self, gamma: f64) -> f64 {
        if gamma.is_nan() || gamma <= 0.0 {
            return match &self.kind {
                Kind::Table { g_ratio, .. } => g_ratio[0].1,
                _ => 1.0,
            };
        }
        match &self.kind {
            Kind::Table { g_ratio, .. } => interpolate(g_ratio, gamma.log10()),
            Kind::Hyperbolic {
                reference_strain, ..
            } => 1.0 / (1.0 + gamma / reference_strain),
            Kind::Darendeli {
                reference_strain,
                curvature,
                ..
            } => 1.0 / (1.0 + (gamma / reference_strain).powf(*curvature)),
            Kind::IshibashiZhang {
                plasticity_index,
                mean_effective_stress_kpa,
            } => {
                let pi = *plasticity_index;
                let n = if pi == 0.0 {
                    0.0
                } else if pi <= 15.0 {
                    3.37e-6 * pi.powf(1.404)
                } else if pi <= 70.0 {
                    7.0e-7 * pi.powf(1.976)
                } else {
                    2.7e-5 * pi.powf(1.115)
                };
                // tanh(ln(x^e)) written as (x^(2e) - 1) / (x^(2e) + 1), finite for every gamma.
                let tanh_ln = |x: f64, e: f64| {
                    let y = x.powf(2.0 * e);
                    if y.is_infinite() {
                        1.0
                    } else {
                        (y - 1.0) / (y + 1.0)
                    }
                };
                let k = 0.5 * (1.0 + tanh_ln((0.000102 + n) / gamma, 0.492));
                let m =
                    0.272 * (1.0 - tanh_ln(0.000556 / gamma, 0.4)) * (-0.0145 * pi.powf(1.3)).exp();
                (k * mean_effective_stress_kpa.powf(m)).min(1.0)
            }
        }
    }

    /// The least damping ratio the curve gives at any strain, for a layer whose own
    /// small-strain damping is `small_strain_damping`: a table's smallest damping point (it
    /// interpolates between them), the small-strain value of the models (their damping grows
    /// with strain).
    pub fn lowest_damping(&self, small_strain_damping: f64) -> f64 {
        match &self.kind {
            Kind::Table {
                damping: Some(d), ..
            } => d.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
            _ => self.damping(0.0, small_strain_damping),
        }
    }

    /// The damping ratio xi (fraction, not percent) at the shear strain `gamma` (dimensionless,
    /// **not percent**), for a layer whose own small-strain damping is `small_strain_damping`.
    ///
    /// A table without damping points returns `small_strain_damping` unchanged (the layer keeps
    /// its material damping); the hyperbolic curve starts from it (xi_min); Darendeli's and
    /// Ishibashi & Zhang's models and tables with damping points have their own small-strain
    /// damping and ignore it. The result lies in [0, 0.5) when `small_strain_damping` does.
    pub fn damping(&self, gamma: f64, small_strain_damping: f64) -> f64 {
        match &self.kind {
            Kind::Table { damping: None, .. } => small_strain_damping,
            Kind::Table {
                damping: Some(d), ..
            } => {
                if gamma.is_nan() || gamma <= 0.0 {
                    d[0].1
                } else {
                    interpolate(d, gamma.log10())
                }
            }
            Kind::Hyperbolic { max_damping, .. } => {
                let rise = (max_damping - small_strain_damping).max(0.0);
                small_strain_damping + rise * (1.0 - self.g_ratio(gamma))
            }
            Kind::Darendeli {
                reference_strain,
                curvature,
                min_damping,
                scaling,
            } => {
                if gamma.is_nan() || gamma <= 0.0 {
                    return *min_damping;
                }
                let a = *curvature;
                let c1 = -1.1143 * a * a + 1.8618 * a + 0.2523;
                let c2 = 0.0805 * a * a - 0.0710 * a - 0.0095;
                let c3 = -0.0005 * a * a + 0.0002 * a + 0.0003;
                let d1 = 100.0 * masing_damping_hyperbola(gamma / reference_strain);
                let d_masing = c1 * d1 + c2 * d1 * d1 + c3 * d1 * d1 * d1;
                min_damping + scaling * self.g_ratio(gamma).powf(0.1) * d_masing / 100.0
            }
            Kind::IshibashiZhang {
                plasticity_index, ..
            } => {
                let g = self.g_ratio(gamma);
                0.333 * (1.0 + (-0.0145 * plasticity_index.powf(1.3)).exp()) / 2.0
                    * (0.586 * g * g - 1.547 * g + 1.0)
            }
        }
    }
}

/// The Masing damping ratio (fraction) of the hyperbola G/G_max = 1 / (1 + x), x = gamma /
/// gamma_r (Darendeli 2001, §9.3, there in percent):
/// (1 / pi) [4 (1 + x) (x - ln(1 + x)) / x^2 - 2], by its series below x = 0.01, where the
/// closed form loses digits to cancellation.
fn masing_damping_hyperbola(x: f64) -> f64 {
    let bracket = if x < 0.01 {
        // 4 sum_{n>=1} (-1)^(n+1) x^n / ((n + 1)(n + 2)); the first omitted term is < 1e-15.
        (1..=6).rev().fold(0.0, |acc, n| {
            let sign = if n % 2 == 1 { 1.0 } else { -1.0 };
            (acc + sign / f64::from((n + 1) * (n + 2))) * x
        }) * 4.0
    } else {
        4.0 * (1.0 + x) * (x - x.ln_1p()) / (x * x) - 2.0
    };
    bracket / std::f64::consts::PI
}

/// Linear interpolation of `points` (log10 strain, value) at `log_strain`, constant outside.
fn interpolate(points: &[(f64, f64)], log_strain: f64) -> f64 {
    let (first, last) = (points[0], points[points.len() - 1]);
    if log_strain <= first.0 {
        return first.1;
    }
    if log_strain >= last.0 {
        return last.1;
    }
    let i = points.partition_point(|p| p.0 <= log_strain);
    let (a, b) = (points[i - 1], points[i]);
    a.1 + (b.1 - a.1) * (log_strain - a.0) / (b.0 - a.0)
}

/// Checks `xi` is a finite damping ratio in [0, 0.5).
fn damping_ratio(name: &str, xi: f64) -> Result<f64, ParameterError> {
    if xi.is_finite() && (0.0..0.5).contains(&xi) {
        Ok(xi)
    } else {
        Err(ParameterError::new(
            name,
            xi,
            "must be a damping ratio (fraction, not percent) >= 0 and < 0.5",
        ))
    }
}

/// Validates the points (strain, value) of table `key`: at least one, strains finite, > 0 and
/// strictly increasing, values finite and `admissible` (the `what` of each point, `range`
/// described in words); returns them as
/// (log10 strain, value).
fn table_points(
    key: &str,
    what: &str,
    range: &str,
    points: &[(f64, f64)],
    admissible: impl Fn(f64) -> bool,
) -> Result<Vec<(f64, f64)>, ParameterError> {
    if points.is_empty() {
        return Err(ParameterError::written(
            key,
            "[]",
            "the table must list at least one (strain, value) point",
        ));
    }
    let mut out = Vec::with_capacity(points.len());
    for (i, &(strain, value)) in points.iter().enumerate() {
        let name = format!("{key}[{}]", i + 1);
        if !(strain.is_finite() && strain > 0.0) {
            return Err(ParameterError::new(
                &name,
                strain,
                "the strain of each point (strain, value) must be a finite number > 0 (dimensionless, not percent)",
            ));
        }
        if i > 0 {
            let prev = points[i - 1].0;
            if strain <= prev {
                return Err(ParameterError::new(
                    &name,
                    strain,
                    format!("the strains must increase strictly (the previous point has {prev})"),
                ));
            }
        }
        if !(value.is_finite() && admissible(value)) {
            return Err(ParameterError::new(
                &name,
                value,
                format!(
                    "the {what} of each point (strain, {what}) must be a finite number {range}"
                ),
            ));
        }
        out.push((strain.log10(), value));
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
