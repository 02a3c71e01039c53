//! Static solutions of the finite-element model, K u = f, by the conjugate-gradient method
//! with a Jacobi preconditioner on the matrix-free stiffness of [`super::explicit::Explicit`]
//! (static checks and [`self_weight`], the state under the model's own weight). Rigid bodies (sleepers) are honoured: the
//! iteration runs on the constrained system E^T K E, E copying a body's motion to its nodes.

use super::error::FemError;
use super::explicit::Explicit;
use super::track_model::TrackModel;
use super::vehicle::GRAVITY;

/// A static solution.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Displacements (m), 3 per node.
    pub displacement: Vec<f64>,
    /// Conjugate-gradient iterations.
    pub iterations: usize,
    /// Final relative residual |f - K u| / |f|.
    pub residual: f64,
}

/// Solves K u = `load` (N, 3 per node; constrained DOFs ignored; a rigid body takes the sum of
/// its nodes' loads) to the relative residual
/// `tolerance`, at most `max_iterations`; [`FemError::NotConverged`] when it does not converge
/// (a model without enough supports is singular).
pub fn solve_static(
    model: &Explicit,
    load: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<StaticSolution, FemError> {
    // Onto the free coordinates: constrained DOFs zero, each body's sum at its first node.
    let free = |v: &mut [f64]| {
        for (x, &fixed) in v.iter_mut().zip(model.constrained()) {
            if fixed {
                *x = 0.0;
            }
        }
        model.reduce_bodies(v);
    };
    let mut diag = model.stiffness_diagonal();
    free(&mut diag);
    let mut r = load.to_vec();
    free(&mut r);
    let norm_f = dot(&r, &r).sqrt();
    let mut u = vec![0.0; load.len()];
    if norm_f == 0.0 {
        return Ok(StaticSolution {
            displacement: u,
            iterations: 0,
            residual: 0.0,
        });
    }
    let precondition = |r: &[f64]| -> Vec<f64> {
        r.iter()
            .zip(&diag)
            .map(|(x, d)| if *d > 0.0 { x / d } else { 0.0 })
            .collect()
    };
    let mut z = precondition(&r);
    free(&mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let mut full = vec![0.0; load.len()];
    for it in 1..=max_iterations {
        full.copy_from_slice(&p);
        model.expand_bodies(&mut full);
        let mut kp = model.stiffness_times(&full);
        free(&mut kp);
        let step = rz / dot(&p, &kp);
        for i in 0..u.len() {
            u[i] += step * p[i];
            r[i] -= step * kp[i];
        }
        let residual = dot(&r, &r).sqrt() / norm_f;
        if residual <= tolerance {
            model.expand_bodies(&mut u);
            return Ok(StaticSolution {
                displacement: u,
                iterations: it,
                residual,
            });
        }
        z = precondition(&r);
        free(&mut z);
        let rz_new = dot(&r, &z);
        let ratio = rz_new / rz;
        rz = rz_new;
        for (pi, zi) in p.iter_mut().zip(&z) {
            *pi = zi + ratio * *pi;
        }
    }
    Err(FemError::NotConverged {
        iterations: max_iterations,
        residual: dot(&r, &r).sqrt() / norm_f,
    })
}

/// The static state under self-weight (the gravity preload).
#[derive(Debug, Clone, PartialEq)]
pub struct SelfWeight {
    /// Soil displacements (m, 3 per node, z downward).
    pub displacement: Vec<f64>,
    /// The rail's settlement at each railpad (m): its sleeper's plus the pad's compression
    /// under the rail's weight.
    pub rail: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

/// The static equilibrium of the model under its own weight (soil, sleepers, the rail's
/// weight shared equally by the railpads), by conjugate gradients on the constrained system
/// ([`solve_static`]) to the relative residual `tolerance`. The model is
/// linear: a train's response does not depend on this state and the dynamic run starts from
/// rest; the total displacement is this plus the train's.
pub fn self_weight(model: &TrackModel, tolerance: f64) -> Result<SelfWeight, FemError> {
    let soil = model.track.soil();
    let mut load: Vec<f64> = soil
        .masses()
        .iter()
        .flat_map(|&m| [0.0, 0.0, m * GRAVITY])
        .collect();
    let pads = model.track.pads();
    let per_pad = model.rail_mass * GRAVITY * model.track.rail().length() / pads.len() as f64;
    for p in pads {
        for (d, w) in p.support.dofs(soil) {
            load[d] += w * per_pad;
        }
    }
    let s = solve_static(soil, &load, tolerance, 100_000)?;
    let rail = pads
        .iter()
        .map(|p| {
            let support: f64 = p
                .support
                .dofs(soil)
                .iter()
                .map(|&(d, w)| w * s.displacement[d])
                .sum();
            support + per_pad / model.pad_stiffness
        })
        .collect();
    Ok(SelfWeight {
        displacement: s.displacement,
        rail,
        iterations: s.iterations,
        residual: s.residual,
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
