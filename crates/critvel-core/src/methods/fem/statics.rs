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

/// Solves K u = `load` (N, 3 per node; constrained DOFs ignored; a body takes its nodes'
/// loads projected on its coordinates, S^T f) to the relative residual
/// `tolerance`, at most `max_iterations`; [`FemError::NotConverged`] when it does not converge
/// (a model without enough supports is singular).
pub fn solve_static(
    model: &Explicit,
    load: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<StaticSolution, FemError> {
    let mut b = load.to_vec();
    model.reduce_free(&mut b);
    let mut s = solve_reduced(model, &b, tolerance, max_iterations)?;
    model.constraints().expand(&mut s.displacement);
    Ok(s)
}

/// [`solve_static`] for a load already on the free coordinates (each body's at its slots,
/// [`Explicit::reduce_free`]); the solution on them too (not expanded to the bodies' nodes).
fn solve_reduced(
    model: &Explicit,
    load: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<StaticSolution, FemError> {
    let diag = model.constrained_diagonal();
    let apply = |p: &[f64]| model.constrained_stiffness_times(p);
    let (displacement, iterations, residual) =
        conjugate_gradients(&apply, &diag, load, tolerance, max_iterations)?;
    Ok(StaticSolution {
        displacement,
        iterations,
        residual,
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
    soil.reduce_free(&mut load);
    let pads = model.track.pads();
    let per_pad = model.rail_mass * GRAVITY * model.track.rail().length() / pads.len() as f64;
    for p in pads {
        for (d, w) in p.support.dofs(soil) {
            load[d] += w * per_pad;
        }
    }
    let mut s = solve_reduced(soil, &load, tolerance, 100_000)?;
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
    soil.constraints().expand(&mut s.displacement);
    Ok(SelfWeight {
        displacement: s.displacement,
        rail,
        iterations: s.iterations,
        residual: s.residual,
    })
}

/// The rail's static deflection line under a unit load.
#[derive(Debug, Clone, PartialEq)]
pub struct RailInfluence {
    /// The rail node under the load.
    pub node: usize,
    /// Deflection of every rail node (m per N, downward positive).
    pub deflection: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

impl RailInfluence {
    /// The largest static deflection (m) of the loaded node as the `wheels` ((distance behind
    /// the front, m; load, N) each) pass over it, at every position of the front on the rail
    /// node grid (spacing `h`, m): by Maxwell's reciprocity the node's deflection under a load at
    /// x equals the deflection at x under a load at the node, so it is the largest
    /// sum_i P_i w(x_i) of the deflection line w over the train's positions (zero beyond the
    /// rail). The quasi-static reference of a DAF: the train at a speed that excites no inertia.
    pub fn quasi_static_peak(&self, h: f64, wheels: &[(f64, f64)]) -> f64 {
        let n = self.deflection.len();
        let at = |x: f64| {
            let r = x / h;
            if r < 0.0 || r > (n - 1) as f64 {
                return 0.0;
            }
            let i = (r.floor() as usize).min(n - 2);
            let t = r - i as f64;
            (1.0 - t) * self.deflection[i] + t * self.deflection[i + 1]
        };
        let reach = wheels.iter().map(|w| w.0).fold(0.0, f64::max);
        let steps = ((n - 1) as f64 + reach / h).ceil() as usize;
        (0..=steps)
            .map(|s| {
                let front = s as f64 * h;
                wheels.iter().map(|&(a, p)| p * at(front - a)).sum::<f64>()
            })
            .fold(0.0, f64::max)
    }
}

/// The rail's static deflection line under a unit downward force on rail node `node`, the rail
/// on its railpads on the hexahedral model (bodies and constraints honoured): conjugate
/// gradients with a Jacobi preconditioner on the coupled stiffness, the soil's coordinates then
/// the rail's (w, theta per node), to the relative residual `tolerance`.
pub fn rail_influence(
    model: &TrackModel,
    node: usize,
    tolerance: f64,
) -> Result<RailInfluence, FemError> {
    let soil = model.track.soil();
    let rail = model.track.rail();
    let pads = model.track.pads();
    let ns = soil.displacements().len();
    let nr = rail.deflections().len();
    let ke = rail.element_stiffness();
    let supports: Vec<Vec<(usize, f64)>> = pads.iter().map(|p| p.support.dofs(soil)).collect();
    // A x: the soil's constrained K, the rail's beam elements, each pad k (w - s) between
    // them (s read and loaded at the support's reduced DOFs).
    let apply = |x: &[f64]| -> Vec<f64> {
        let mut y = soil.constrained_stiffness_times(&x[..ns]);
        y.resize(ns + 2 * nr, 0.0);
        let r = &x[ns..];
        for e in 0..nr - 1 {
            let u = [r[2 * e], r[2 * e + 1], r[2 * e + 2], r[2 * e + 3]];
            for (row, k) in ke.iter().enumerate() {
                y[ns + 2 * e + row] += (0..4).map(|c| k[c] * u[c]).sum::<f64>();
            }
        }
        for (p, dofs) in pads.iter().zip(&supports) {
            let s: f64 = dofs.iter().map(|&(d, w)| w * x[d]).sum();
            let stretch = p.stiffness * (r[2 * p.rail_node] - s);
            y[ns + 2 * p.rail_node] += stretch;
            for &(d, w) in dofs {
                y[d] -= w * stretch;
            }
        }
        y
    };
    let mut diag = soil.constrained_diagonal();
    diag.resize(ns + 2 * nr, 0.0);
    for e in 0..nr - 1 {
        for row in 0..4 {
            diag[ns + 2 * e + row] += ke[row][row];
        }
    }
    for (p, dofs) in pads.iter().zip(&supports) {
        diag[ns + 2 * p.rail_node] += p.stiffness;
        for &(d, w) in dofs {
            diag[d] += w * w * p.stiffness;
        }
    }
    let mut load = vec![0.0; ns + 2 * nr];
    load[ns + 2 * node] = 1.0;
    let (x, iterations, residual) = conjugate_gradients(&apply, &diag, &load, tolerance, 100_000)?;
    let deflection = (0..nr).map(|i| x[ns + 2 * i]).collect();
    Ok(RailInfluence {
        node,
        deflection,
        iterations,
        residual,
    })
}

/// Preconditioned conjugate gradients for A x = b (A through `apply`, which returns A x on the
/// free coordinates; `diag` its diagonal there, 0 on constrained ones): x, the iterations and
/// the relative residual; [`FemError::NotConverged`] after `max_iterations`.
fn conjugate_gradients(
    apply: &impl Fn(&[f64]) -> Vec<f64>,
    diag: &[f64],
    b: &[f64],
    tolerance: f64,
    max_iterations: usize,
) -> Result<(Vec<f64>, usize, f64), FemError> {
    let precondition = |r: &[f64]| -> Vec<f64> {
        r.iter()
            .zip(diag)
            .map(|(x, d)| if *d > 0.0 { x / d } else { 0.0 })
            .collect()
    };
    let norm_b = dot(b, b).sqrt();
    let mut x = vec![0.0; b.len()];
    if norm_b == 0.0 {
        return Ok((x, 0, 0.0));
    }
    let mut r = b.to_vec();
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for it in 1..=max_iterations {
        let ap = apply(&p);
        let step = rz / dot(&p, &ap);
        for i in 0..x.len() {
            x[i] += step * p[i];
            r[i] -= step * ap[i];
        }
        let residual = dot(&r, &r).sqrt() / norm_b;
        if residual <= tolerance {
            return Ok((x, it, residual));
        }
        z = precondition(&r);
        let rz_new = dot(&r, &z);
        let ratio = rz_new / rz;
        rz = rz_new;
        for (pi, zi) in p.iter_mut().zip(&z) {
            *pi = zi + ratio * *pi;
        }
    }
    Err(FemError::NotConverged {
        iterations: max_iterations,
        residual: dot(&r, &r).sqrt() / norm_b,
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
