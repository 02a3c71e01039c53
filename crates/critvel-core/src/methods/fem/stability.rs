//! The stable time step of the explicit scheme (thesis eq. 6.4-6.5), bounded element by
//! element: the largest eigenfrequency of the lumped-mass mesh is at most the largest of its
//! elements', and the stiffness damping at that frequency shortens the step as eq. 6.5 says.

use std::collections::{HashMap, HashSet};

use super::kernel::ElementKernel;
use super::model::{Model, StiffnessDamping};

/// The largest stable step for the condition M - dt/2 C_beta - dt^2/4 K > 0 of central
/// differences with the stiffness damping C_beta taken at the half step before (the centred
/// diagonal damping adds no condition), bounded element by element:
/// dt^2/4 W + dt/2 R <= 1 for every (shape, material) pair (W >= omega_max^2 of the element, R
/// its stiffness damping rate beta omega^2). For one mode this is eq. 6.5,
/// dt = 2 / omega (sqrt(1 + xi^2) - xi) with xi = R / (2 omega).
pub(crate) fn stable_step_of(pairs: &[(f64, f64)]) -> f64 {
    pairs
        .iter()
        .map(|&(w2, rate)| {
            let w = w2.sqrt();
            let xi = rate / (2.0 * w);
            2.0 / w * ((1.0 + xi * xi).sqrt() - xi)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The stable step (s) of `model` with the element matrices of `kernel`: [`stable_step_of`]
/// over each distinct (shape, material) pair of the non-void elements.
pub(crate) fn stable_step(model: &Model, kernel: &ElementKernel) -> f64 {
    let g = &model.grid;
    let mut seen = HashSet::new();
    // Per shape, the two eigenvalues for mu = rho = 1: both scale with mu / rho (the shape
    // fixes lambda / mu), so materials that differ in their moduli only (the softened rows of
    // the equivalent-linear soil) cost no further eigenvalue problem.
    let mut unit: HashMap<usize, (f64, f64)> = HashMap::new();
    let mut pairs = Vec::new();
    for e in 0..g.element_count() {
        let Some(mat) = kernel.material_of(e) else {
            continue;
        };
        let s = kernel.shape_of(e);
        if !seen.insert((s, mat)) {
            continue;
        }
        let m = &model.materials[mat];
        let c = kernel.constants(mat);
        let shape = &kernel.shapes()[s];
        let (w2, shear) = *unit.entry(s).or_insert_with(|| {
            (
                shape.max_eigenvalue(1.0, 0.0, 1.0),
                shape.max_eigenvalue(1.0, c.lambda_over_mu, 1.0),
            )
        });
        let scale = c.mu / m.elastic.density;
        // The stiffness damping rate of the highest mode, beta omega^2, with the part of K
        // that beta damps (for the shear part alone, its own largest eigenvalue bounds the
        // Rayleigh quotient).
        let damped = match m.stiffness_damping {
            StiffnessDamping::Full => w2,
            StiffnessDamping::Shear => shear,
        };
        pairs.push((scale * w2, m.beta * scale * damped));
    }
    stable_step_of(&pairs)
}
