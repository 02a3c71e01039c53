//! The railpads and what each rests on: a rigid body (an embedded sleeper) or a footprint of
//! weighted nodes, with the support's compliance, mass and spring in the soil.

use std::collections::HashSet;

use crate::methods::fem::explicit::Explicit;

/// What a railpad rests on.
#[derive(Debug, Clone, PartialEq)]
pub enum PadSupport {
    /// A body of the hexahedral model ([`Explicit::add_body`]; the pad on its seat): an
    /// embedded sleeper, or a single node.
    Body(usize),
    /// Nodes and weights (sum 1) sharing the pad's force and averaged for its displacement: a
    /// flexible sleeper on the ballast.
    Footprint(Vec<(usize, f64)>),
}

impl PadSupport {
    /// The DOFs and weights through which a force acts on the support and its mean
    /// displacement is read, in the reduced vectors of the static solutions: a body's seat
    /// coordinates ([`Constraints::seat_slots`](super::Constraints::seat_slots)) or the footprint's z DOFs (3 n + 2).
    pub(crate) fn dofs(&self, soil: &Explicit) -> Vec<(usize, f64)> {
        match self {
            PadSupport::Body(b) => soil.constraints().seat_slots(*b),
            PadSupport::Footprint(nodes) => nodes
                .iter()
                .map(|&(n, w)| (3 * n + 2, w))
                .filter(|&(d, _)| !soil.constrained()[d])
                .collect(),
        }
    }
}

/// A railpad: a spring-dashpot between a rail node and its support in the hexahedral model.
#[derive(Debug, Clone, PartialEq)]
pub struct Railpad {
    /// Rail node index.
    pub rail_node: usize,
    /// What it rests on.
    pub support: PadSupport,
    /// Stiffness (N/m) and damping (N s/m) of the pad.
    pub stiffness: f64,
    pub damping: f64,
}

/// A footprint's compliance for the substeps, sum w_i^2 / m_i (1/kg) over its nodes that may
/// move: constrained nodes (a fixed end) stay at rest and pass their share on.
pub(super) fn compliance(soil: &Explicit, nodes: &[(usize, f64)]) -> f64 {
    nodes
        .iter()
        .filter(|&&(n, _)| !soil.constrained()[3 * n + 2])
        .map(|&(n, w)| w * w / soil.masses()[n])
        .sum()
}

/// The shape in which the substeps move a support's nodes per unit displacement of its
/// seat, as (DOF, phi_d), the support's mass for them (kg) and the support's own stiffness
/// along the shape (N/m): a body moves as M^-1 seat (a rigid body's nodes together, phi = 1
/// in z, its mass; [`Constraints::seat_shape`](super::Constraints::seat_shape)); a footprint's free nodes take the shares
/// w_i / m_i of each impulse, phi_i = (w_i / m_i) / C with C the compliance, mass 1 / C. A
/// support that may not move has no shape and no mass.
pub(super) fn support_shape(
    soil: &Explicit,
    support: &PadSupport,
) -> (Vec<(usize, f64)>, f64, f64) {
    match support {
        PadSupport::Body(b) => {
            let c = soil.constraints().seat_compliance(*b);
            if c <= 0.0 {
                return (Vec::new(), 0.0, 0.0);
            }
            let (shape, own) = soil.constraints().seat_shape(*b);
            (shape, 1.0 / c, own)
        }
        PadSupport::Footprint(nodes) => {
            let c = compliance(soil, nodes);
            if c <= 0.0 {
                return (Vec::new(), 0.0, 0.0);
            }
            let shape = nodes
                .iter()
                .filter(|&&(n, _)| !soil.constrained()[3 * n + 2])
                .map(|&(n, w)| (3 * n + 2, w / soil.masses()[n] / c))
                .collect();
            (shape, 1.0 / c, 0.0)
        }
    }
}

/// Each pad's support's own spring in the soil and its mass for the substeps: (k_s, m_s), k_s =
/// phi^T K phi (N/m) along the support's shape ([`support_shape`], the Rayleigh stiffness of
/// its coordinate, with a body's own), m_s in kg; (0, 0) for a support that may not move. Supports that touch no
/// element in common share one product K phi (a greedy colouring: 2-3 products for a track).
pub(crate) fn support_springs(soil: &Explicit, pads: &[Railpad]) -> Vec<(f64, f64)> {
    let grid = soil.grid();
    let [ex, ey, ez] = grid.shape();
    let (nx, ny) = (grid.x.nodes().len(), grid.y.nodes().len());
    // The elements around a node: (i - a, j - b, k - c) for a, b, c in {0, 1} within the grid.
    let elements_of = |shape: &[(usize, f64)]| -> HashSet<usize> {
        let mut out = HashSet::new();
        for &(d, _) in shape {
            let n = d / 3;
            let (i, j, k) = (n % nx, (n / nx) % ny, n / (nx * ny));
            for a in 0..8 {
                let (di, dj, dk) = (a & 1, (a >> 1) & 1, (a >> 2) & 1);
                if i >= di && j >= dj && k >= dk && i - di < ex && j - dj < ey && k - dk < ez {
                    out.insert(grid.element(i - di, j - dj, k - dk));
                }
            }
        }
        out
    };
    let shapes: Vec<_> = pads
        .iter()
        .map(|p| support_shape(soil, &p.support))
        .collect();
    let mut groups: Vec<(HashSet<usize>, Vec<usize>)> = Vec::new();
    for (p, (shape, _, _)) in shapes.iter().enumerate() {
        if shape.is_empty() {
            continue;
        }
        let elements = elements_of(shape);
        match groups
            .iter_mut()
            .find(|(taken, _)| taken.is_disjoint(&elements))
        {
            Some((taken, members)) => {
                taken.extend(elements);
                members.push(p);
            }
            None => groups.push((elements, vec![p])),
        }
    }
    let mut springs = vec![(0.0, 0.0); pads.len()];
    for (_, members) in &groups {
        let mut phi = vec![0.0; soil.displacements().len()];
        for &p in members {
            for &(d, value) in &shapes[p].0 {
                phi[d] = value;
            }
        }
        let k_phi = soil.stiffness_times(&phi);
        for &p in members {
            let (shape, mass, own) = &shapes[p];
            let k: f64 = shape.iter().map(|&(d, value)| value * k_phi[d]).sum();
            springs[p] = (k + own, *mass);
        }
    }
    springs
}
