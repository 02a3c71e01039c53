//! Explicit central-difference time integration of the structured hexahedral model (thesis
//! eq. 6.1-6.3) with a lumped mass, matrix-free element kernels and Rayleigh damping applied
//! as internal forces (SPEC §5, §8).
//!
//! One step, with v- and v+ the velocities at the half steps before and after:
//!
//! ```text
//! M (v+ - v-) / dt = f_ext - K (u + beta v-) - D (v+ + v-) / 2,   D = alpha M + C_b
//! u += dt v+
//! ```
//!
//! K (u + beta v-) is the internal force of C = alpha M + beta K (eq. 6.7) with the beta K part
//! on the velocity, so it is not lost to row-sum lumping (SPEC §8); C_b are the boundary
//! dashpots. The diagonal damping D is taken at the mean of the two half-step velocities
//! (the centred velocity of the classical central-difference scheme): still explicit, second
//! order, and it does not shorten the stable step, whereas taken at v- the Lysmer dashpots of
//! a nearly incompressible clay (rate 2 c_p / dx) cut the step by a quarter. K is never
//! assembled: every element applies its shape's matrix ([`super::hex8::BoxElement`], shared by
//! all elements of the same size and Poisson's ratio, scaled by their mu) to its 24
//! displacements. Rows of elements along x are processed in parallel in four colours (by the
//! parity of j and k), so no two rows of a colour share a node and the scatter has no race.
//!
//! The stable step (eq. 6.4-6.5) is computed from the mesh: 2 / omega_max with omega_max the
//! largest element eigenfrequency (an upper bound for the lumped-mass mesh), reduced for the
//! stiffness damping at omega_max (eq. 6.5, xi = beta omega_max / 2 for the part of K that
//! beta damps), times a safety factor.

use std::collections::HashMap;

use rayon::prelude::*;

use super::grid::Grid;
use super::hex8::BoxElement;
use crate::error::ParameterError;
use crate::physics::soil::Material;

/// A material of the 3D model: elastic constants and Rayleigh damping C = alpha M + beta K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FemMaterial {
    /// E, nu, rho (the hysteretic `damping` is not used).
    pub elastic: Material,
    /// Mass-proportional damping alpha (1/s).
    pub alpha: f64,
    /// Stiffness-proportional damping beta (s).
    pub beta: f64,
    /// Which part of K the beta term damps.
    pub stiffness_damping: StiffnessDamping,
}

/// The part of the stiffness that the beta term of the Rayleigh damping acts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessDamping {
    /// C = alpha M + beta K (eq. 6.7, the thesis).
    Full,
    /// C = alpha M + beta (K - lambda V b b^T): the beta term damps everything but the
    /// element's mean dilatation (its stiff volumetric mode; the other volumetric parts are
    /// relieved by the incompatible modes and have the shear scale). In a nearly
    /// incompressible soil (nu 0.49-0.498) the element's highest frequency is a P-wave mode
    /// about c_p / c_s = 8-16 times above the shear modes,
    /// and beta K damps it so heavily that the stable step (eq. 6.5) falls 5-10 times; this
    /// variant keeps the shear damping of the thesis and leaves the P waves damped by alpha
    /// only (see docs/fem.md).
    Shear,
}

impl FemMaterial {
    /// Rayleigh coefficients for the damping ratio `xi` at the two frequencies `f1`, `f2`
    /// (Hz): alpha = 2 xi w1 w2 / (w1 + w2), beta = 2 xi / (w1 + w2), w = 2 pi f (eq. 6.8-6.9).
    pub fn with_damping_ratio(elastic: Material, xi: f64, f1: f64, f2: f64) -> Self {
        let (w1, w2) = (
            2.0 * std::f64::consts::PI * f1,
            2.0 * std::f64::consts::PI * f2,
        );
        Self {
            elastic,
            alpha: 2.0 * xi * w1 * w2 / (w1 + w2),
            beta: 2.0 * xi / (w1 + w2),
            stiffness_damping: StiffnessDamping::Full,
        }
    }

    /// Undamped.
    pub fn undamped(elastic: Material) -> Self {
        Self {
            elastic,
            alpha: 0.0,
            beta: 0.0,
            stiffness_damping: StiffnessDamping::Full,
        }
    }
}

/// The condition on one face of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// Traction free.
    Free,
    /// All displacements zero (a fixed base).
    Fixed,
    /// Normal displacement zero, tangential free (a symmetry plane, a roller).
    Roller,
    /// Lysmer-Kuhlemeyer dashpots: rho c_p normal and rho c_s tangential per unit area.
    Absorbing,
}

/// Conditions on the six faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Faces {
    pub x_min: Face,
    pub x_max: Face,
    /// The symmetry plane of the half model: `Roller`.
    pub y_min: Face,
    pub y_max: Face,
    /// The ground surface: `Free`.
    pub z_min: Face,
    /// The base.
    pub z_max: Face,
}

/// The element material of empty space (air beside an embankment): no stiffness, no mass;
/// nodes touching only void elements are held at rest.
pub const VOID: u16 = u16::MAX;

/// The model: grid, one material per element, face conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub grid: Grid,
    pub materials: Vec<FemMaterial>,
    /// Index into `materials` of each element (in `Grid::element` order), or [`VOID`].
    pub element_material: Vec<u16>,
    pub faces: Faces,
}

/// The explicit solver state.
pub struct Explicit {
    grid: Grid,
    /// Distinct element matrices (box size and Poisson's ratio) and the one of each element.
    shapes: Vec<BoxElement>,
    element_shape: Vec<u32>,
    /// Per material: the constants of the element kernel.
    constants: Vec<KernelConstants>,
    element_material: Vec<u16>,
    /// Lumped mass per node (kg).
    mass: Vec<f64>,
    /// The alpha M damping per node (N s/m): sum of alpha rho V / 8 of its elements.
    alpha_mass: Vec<f64>,
    /// Boundary dashpot per DOF (N s/m).
    dashpot: Vec<f64>,
    /// Constrained DOFs.
    fixed: Vec<bool>,
    /// Rigid bodies (sleepers) and the body of each node (`NO_BODY` for none).
    bodies: Vec<RigidBody>,
    node_body: Vec<u32>,
    u: Vec<f64>,
    v: Vec<f64>,
    force: Vec<f64>,
    /// Velocity update coefficients per DOF (`refresh_update`).
    keep: Vec<f64>,
    gain: Vec<f64>,
    /// Scratch: the bodies' new velocities in a step.
    body_velocities: Vec<[f64; 3]>,
    dt: f64,
    stable: f64,
    time: f64,
    steps: u64,
    /// The element rows (j, k) of each of the four colours (parity of j and k).
    colour_rows: [Vec<(usize, usize)>; 4],
    /// Whether the CPU has AVX2 and FMA (the vectorised element kernel).
    avx2: bool,
}

/// Per material, what the element kernel needs: f = mu k (u + beta v) - lambda_beta_off V b
/// b^T v.
#[derive(Debug, Clone, Copy)]
struct KernelConstants {
    mu: f64,
    /// lambda / mu, which selects the element matrix.
    lambda_over_mu: f64,
    beta: f64,
    /// lambda beta for `StiffnessDamping::Shear` (the volumetric damping taken out), else 0.
    lambda_beta_off: f64,
}

/// A rigid body of nodes moving together in translation (a sleeper embedded in the ballast):
/// its velocity changes by the sum of its nodes' forces over the sum of their masses.
#[derive(Debug, Clone)]
struct RigidBody {
    nodes: Vec<usize>,
    mass: f64,
    /// Components constrained at one of its nodes (then for the whole body).
    fixed: [bool; 3],
}

const NO_BODY: u32 = u32::MAX;

/// The largest stable step for the condition M - dt/2 C_beta - dt^2/4 K > 0 of central
/// differences with the stiffness damping C_beta taken at the half step before (the centred
/// diagonal damping adds no condition), bounded element by element:
/// dt^2/4 W + dt/2 R <= 1 for every (shape, material) pair (W >= omega_max^2 of the element, R
/// its stiffness damping rate beta omega^2). For one mode this is eq. 6.5,
/// dt = 2 / omega (sqrt(1 + xi^2) - xi) with xi = R / (2 omega).
fn stable_step_of(pairs: &[(f64, f64)]) -> f64 {
    pairs
        .iter()
        .map(|&(w2, rate)| {
            let w = w2.sqrt();
            let xi = rate / (2.0 * w);
            2.0 / w * ((1.0 + xi * xi).sqrt() - xi)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether the vectorised element kernel can run on this CPU.
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Pointer for the race-free coloured scatter (see the module docs).
#[derive(Clone, Copy)]
struct Shared(*mut f64);
// SAFETY: rows of one colour touch disjoint node sets, so concurrent writes never alias.
unsafe impl Send for Shared {}
unsafe impl Sync for Shared {}

impl Explicit {
    /// The solver for `model` with time step `safety` (0 < safety <= 1) times the stable step.
    pub fn new(model: &Model, safety: f64) -> Result<Self, ParameterError> {
        if !(safety > 0.0 && safety <= 1.0) {
            return Err(ParameterError::new(
                "time_step_safety",
                safety,
                "must be in (0, 1]: the central-difference step is stable only below 2 / omega_max",
            ));
        }
        let g = &model.grid;
        if model.element_material.len() != g.element_count() {
            return Err(ParameterError::new(
                "element_material",
                model.element_material.len() as f64,
                format!("needs one material per element ({})", g.element_count()),
            ));
        }
        if let Some(&m) = model
            .element_material
            .iter()
            .find(|&&m| m != VOID && m as usize >= model.materials.len())
        {
            return Err(ParameterError::new(
                "element_material",
                m as f64,
                "names a material that does not exist",
            ));
        }
        // The kernel's constants per material, then zeros for the void.
        let void = model.materials.len() as u16;
        let mut constants: Vec<_> = model
            .materials
            .iter()
            .map(|m| {
                let lambda = m.elastic.lame_lambda();
                let mu = m.elastic.shear_modulus();
                KernelConstants {
                    mu,
                    lambda_over_mu: lambda / mu,
                    beta: m.beta,
                    lambda_beta_off: match m.stiffness_damping {
                        StiffnessDamping::Full => 0.0,
                        StiffnessDamping::Shear => lambda * m.beta,
                    },
                }
            })
            .collect();
        constants.push(KernelConstants {
            mu: 0.0,
            lambda_over_mu: 0.0,
            beta: 0.0,
            lambda_beta_off: 0.0,
        });
        let element_material: Vec<u16> = model
            .element_material
            .iter()
            .map(|&m| if m == VOID { void } else { m })
            .collect();
        let [ex, ey, ez] = g.shape();
        let mut keys: HashMap<([u64; 3], u64), u32> = HashMap::new();
        let mut shapes = Vec::new();
        let mut element_shape = vec![0; g.element_count()];
        let mut mass = vec![0.0; g.node_count()];
        let mut alpha_mass = vec![0.0; g.node_count()];
        let mut seen: HashMap<(u32, u16), ()> = HashMap::new();
        let mut pairs = Vec::new();
        for k in 0..ez {
            for j in 0..ey {
                for i in 0..ex {
                    let size = [g.x.size(i), g.y.size(j), g.z.size(k)];
                    // Sizes equal to 1e-9 m share a shape (axes computed as start + L i / n
                    // differ in their last bits).
                    let e = g.element(i, j, k);
                    let mat = element_material[e];
                    let ratio = constants[mat as usize].lambda_over_mu;
                    // lambda / mu to 1e-9 (the same nu gives values a last bit apart).
                    let key = (
                        size.map(|s| (s * 1e9).round() as u64),
                        (ratio * 1e9).round() as u64,
                    );
                    let s = *keys.entry(key).or_insert_with(|| {
                        shapes.push(BoxElement::new(size, ratio));
                        (shapes.len() - 1) as u32
                    });
                    element_shape[e] = s;
                    if mat == void {
                        continue;
                    }
                    let m = &model.materials[mat as usize];
                    let node_mass = m.elastic.density * shapes[s as usize].volume / 8.0;
                    for n in g.element_nodes(i, j, k) {
                        mass[n] += node_mass;
                        alpha_mass[n] += m.alpha * node_mass;
                    }
                    if seen.insert((s, mat), ()).is_none() {
                        let mu = constants[mat as usize].mu;
                        let shape = &shapes[s as usize];
                        let rho = m.elastic.density;
                        let w2 = shape.max_eigenvalue(mu, 0.0, rho);
                        // The stiffness damping rate of the highest mode, beta omega^2, with
                        // the part of K that beta damps (for the shear part alone, its own
                        // largest eigenvalue bounds the Rayleigh quotient).
                        let damped = match m.stiffness_damping {
                            StiffnessDamping::Full => w2,
                            StiffnessDamping::Shear => {
                                shape.max_eigenvalue(mu, m.elastic.lame_lambda(), rho)
                            }
                        };
                        pairs.push((w2, m.beta * damped));
                    }
                }
            }
        }
        if pairs.is_empty() {
            return Err(ParameterError::new(
                "element_material",
                0.0,
                "every element is void: the model has no material",
            ));
        }
        let stable = stable_step_of(&pairs);
        let mut solver = Self {
            grid: g.clone(),
            shapes,
            element_shape,
            constants,
            element_material: element_material.clone(),
            mass,
            alpha_mass,
            dashpot: vec![0.0; 3 * g.node_count()],
            fixed: vec![false; 3 * g.node_count()],
            bodies: Vec::new(),
            node_body: vec![NO_BODY; g.node_count()],
            u: vec![0.0; 3 * g.node_count()],
            v: vec![0.0; 3 * g.node_count()],
            force: vec![0.0; 3 * g.node_count()],
            keep: vec![0.0; 3 * g.node_count()],
            gain: vec![0.0; 3 * g.node_count()],
            body_velocities: Vec::new(),
            dt: safety * stable,
            stable,
            time: 0.0,
            steps: 0,
            // Rows of void elements only carry no force and are left out.
            colour_rows: std::array::from_fn(|colour| {
                (0..ez)
                    .filter(|k| k % 2 == colour / 2)
                    .flat_map(|k| {
                        (0..ey)
                            .filter(move |j| j % 2 == colour % 2)
                            .map(move |j| (j, k))
                    })
                    .filter(|&(j, k)| {
                        let first = g.element(0, j, k);
                        element_material[first..first + ex]
                            .iter()
                            .any(|&m| m != void)
                    })
                    .collect()
            }),
            avx2: avx2_available(),
        };
        solver.apply_faces(model);
        // Nodes of void elements only: at rest (a unit mass keeps the arithmetic finite).
        for n in 0..solver.mass.len() {
            if solver.mass[n] == 0.0 {
                solver.mass[n] = 1.0;
                solver.fixed[3 * n..3 * n + 3].fill(true);
            }
        }
        solver.dt = safety * solver.stable;
        solver.refresh_update();
        Ok(solver)
    }

    /// Makes `nodes` one rigid body moving in translation (a sleeper: the nodes of its
    /// elements), with the sum of their masses; returns its index. Constraining motion
    /// lowers no bound of the stable step (Rayleigh quotients on a subspace), so the step is
    /// unchanged. An error if a node does not exist, is already in a body or the list is empty.
    pub fn add_rigid_body(&mut self, nodes: Vec<usize>) -> Result<usize, ParameterError> {
        let index = self.bodies.len();
        if nodes.is_empty() {
            return Err(ParameterError::new(
                "rigid body",
                index as f64,
                "has no nodes",
            ));
        }
        let mut fixed = [false; 3];
        for &n in &nodes {
            if n >= self.mass.len() || self.node_body[n] != NO_BODY {
                return Err(ParameterError::new(
                    "rigid body",
                    index as f64,
                    format!("node {n} does not exist or is already in a body"),
                ));
            }
            for (c, f) in fixed.iter_mut().enumerate() {
                *f |= self.fixed[3 * n + c];
            }
        }
        for &n in &nodes {
            self.node_body[n] = index as u32;
        }
        let mass = nodes.iter().map(|&n| self.mass[n]).sum();
        // The body's nodes are updated as the body (see `refresh_update`).
        for &n in &nodes {
            self.keep[3 * n..3 * n + 3].fill(0.0);
            self.gain[3 * n..3 * n + 3].fill(0.0);
        }
        self.bodies.push(RigidBody { nodes, mass, fixed });
        Ok(index)
    }

    /// The number of rigid bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// The nodes of rigid body `b`.
    pub fn body_nodes(&self, b: usize) -> &[usize] {
        &self.bodies[b].nodes
    }

    /// A field (3 per node) onto the rigid bodies' coordinates: per body and component the
    /// sum over its nodes at its first node, zero at the others (and zero where the body's
    /// component is constrained). With [`Self::expand_bodies`] it gives the stiffness of the
    /// constrained system, E^T K E.
    pub fn reduce_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            for c in 0..3 {
                let mut sum = 0.0;
                for &n in &body.nodes {
                    sum += v[3 * n + c];
                    v[3 * n + c] = 0.0;
                }
                v[3 * body.nodes[0] + c] = if body.fixed[c] { 0.0 } else { sum };
            }
        }
    }

    /// The bodies' coordinates (at their first nodes) copied to all their nodes.
    pub fn expand_bodies(&self, v: &mut [f64]) {
        for body in &self.bodies {
            for c in 0..3 {
                let value = v[3 * body.nodes[0] + c];
                for &n in &body.nodes {
                    v[3 * n + c] = value;
                }
            }
        }
    }

    /// Whether component `c` of rigid body `b` is constrained.
    pub fn body_fixed(&self, b: usize, c: usize) -> bool {
        self.bodies[b].fixed[c]
    }

    /// The mass of rigid body `b` (kg).
    pub fn body_mass(&self, b: usize) -> f64 {
        self.bodies[b].mass
    }

    /// Whether node `n` belongs to a rigid body.
    pub fn node_in_body(&self, n: usize) -> bool {
        self.node_body[n] != NO_BODY
    }

    /// Displacement and velocity of rigid body `b` in component `c`.
    pub fn body_motion(&self, b: usize, c: usize) -> (f64, f64) {
        let d = 3 * self.bodies[b].nodes[0] + c;
        (self.u[d], self.v[d])
    }

    /// Moves rigid body `b` in component `c` by a velocity change `dv` and a displacement
    /// change `du` (the substeps of a multi-rate coupling); a constrained component stays.
    pub fn nudge_body(&mut self, b: usize, c: usize, dv: f64, du: f64) {
        let body = &self.bodies[b];
        if body.fixed[c] {
            return;
        }
        for &n in &body.nodes {
            self.v[3 * n + c] += dv;
            self.u[3 * n + c] += du;
        }
    }

    /// Adds a point mass `kg` (> 0) at node `n` (a flexible sleeper's share of its mass),
    /// undamped. An error if the node does not exist or is in a rigid body (whose mass was
    /// summed when it was made).
    pub fn add_nodal_mass(&mut self, n: usize, kg: f64) -> Result<(), ParameterError> {
        if n >= self.mass.len() || self.node_body[n] != NO_BODY || !(kg > 0.0 && kg.is_finite()) {
            return Err(ParameterError::new(
                "nodal_mass",
                kg,
                format!(
                    "needs a positive mass on an existing node outside rigid bodies (node {n})"
                ),
            ));
        }
        self.mass[n] += kg;
        for d in 3 * n..3 * n + 3 {
            self.update_coefficients(d);
        }
        Ok(())
    }

    /// Moves DOF `d` (3 per node) by a velocity change `dv` and a displacement change `du`
    /// (the substeps of a multi-rate coupling); a constrained DOF stays.
    pub fn nudge_dof(&mut self, d: usize, dv: f64, du: f64) {
        if !self.fixed[d] {
            self.v[d] += dv;
            self.u[d] += du;
        }
    }

    /// Constraints and dashpots of the faces.
    fn apply_faces(&mut self, model: &Model) {
        let g = self.grid.clone();
        let (nx, ny, nz) = (g.x.nodes().len(), g.y.nodes().len(), g.z.nodes().len());
        let f = model.faces;
        // (face, axis of its normal, index of the node plane, elements' plane index)
        let faces = [
            (f.x_min, 0, 0, 0),
            (f.x_max, 0, nx - 1, nx - 2),
            (f.y_min, 1, 0, 0),
            (f.y_max, 1, ny - 1, ny - 2),
            (f.z_min, 2, 0, 0),
            (f.z_max, 2, nz - 1, nz - 2),
        ];
        for (face, axis, plane, element_plane) in faces {
            // The two in-plane axes.
            let (a1, a2) = match axis {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            let axes = [&g.x, &g.y, &g.z];
            let (n1, n2) = (axes[a1].nodes().len(), axes[a2].nodes().len());
            for p in 0..n1 {
                for q in 0..n2 {
                    let mut ijk = [0; 3];
                    ijk[axis] = plane;
                    ijk[a1] = p;
                    ijk[a2] = q;
                    let node = g.node(ijk[0], ijk[1], ijk[2]);
                    match face {
                        Face::Free => {}
                        Face::Fixed => {
                            for c in 0..3 {
                                self.fixed[3 * node + c] = true;
                            }
                        }
                        Face::Roller => self.fixed[3 * node + axis] = true,
                        Face::Absorbing => {
                            // Tributary area and material: the (up to 4) face elements at the node.
                            for (dp, dq) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                                let (ep, eq) = (p as isize - dp, q as isize - dq);
                                if ep < 0
                                    || eq < 0
                                    || ep as usize >= n1 - 1
                                    || eq as usize >= n2 - 1
                                {
                                    continue;
                                }
                                let (ep, eq) = (ep as usize, eq as usize);
                                let area = 0.25 * axes[a1].size(ep) * axes[a2].size(eq);
                                let mut e = [0; 3];
                                e[axis] = element_plane;
                                e[a1] = ep;
                                e[a2] = eq;
                                let mat = self.element_material[g.element(e[0], e[1], e[2])];
                                let Some(m) = model.materials.get(mat as usize) else {
                                    continue; // void
                                };
                                let m = &m.elastic;
                                let rho = m.density;
                                for c in 0..3 {
                                    let speed = if c == axis {
                                        m.p_wave_speed()
                                    } else {
                                        m.shear_wave_speed()
                                    };
                                    self.dashpot[3 * node + c] += rho * speed * area;
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Constrains component `c` (0 = x, 1 = y, 2 = z) at every node (for one- and
    /// two-dimensional checks and plane models).
    pub fn fix_component(&mut self, c: usize) {
        for n in 0..self.mass.len() {
            self.fixed[3 * n + c] = true;
            self.u[3 * n + c] = 0.0;
            self.v[3 * n + c] = 0.0;
        }
        for body in &mut self.bodies {
            body.fixed[c] = true;
        }
        self.refresh_update();
    }

    /// Whether each DOF is constrained (3 per node).
    pub fn constrained(&self) -> &[bool] {
        &self.fixed
    }

    /// The diagonal of K (N/m), 3 per node, for preconditioning.
    pub fn stiffness_diagonal(&self) -> Vec<f64> {
        let g = &self.grid;
        let [ex, ey, ez] = g.shape();
        let mut d = vec![0.0; 3 * g.node_count()];
        for k in 0..ez {
            for j in 0..ey {
                for i in 0..ex {
                    let e = g.element(i, j, k);
                    let shape = &self.shapes[self.element_shape[e] as usize];
                    let mu = self.constants[self.element_material[e] as usize].mu;
                    for (a, n) in g.element_nodes(i, j, k).into_iter().enumerate() {
                        for c in 0..3 {
                            d[3 * n + c] += mu * shape.k[3 * a + c][3 * a + c];
                        }
                    }
                }
            }
        }
        d
    }

    /// The stable step of the mesh (s; eq. 6.5 with the stiffness damping), before the safety
    /// factor.
    pub fn stable_step(&self) -> f64 {
        self.stable
    }

    /// The time step in use (s).
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Sets the time step (s); an error above the stable step.
    pub fn set_time_step(&mut self, dt: f64) -> Result<(), ParameterError> {
        if !(dt > 0.0 && dt <= self.stable) {
            return Err(ParameterError::new(
                "time_step",
                dt,
                format!(
                    "must be > 0 and at most the stable step {:.4e} s of this mesh (eq. 6.4-6.5): the run would be unstable",
                    self.stable
                ),
            ));
        }
        self.dt = dt;
        self.refresh_update();
        Ok(())
    }

    /// Time reached (s) and steps taken.
    pub fn time(&self) -> (f64, u64) {
        (self.time, self.steps)
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Displacements (m), 3 per node (x, y, z; z downward).
    pub fn displacements(&self) -> &[f64] {
        &self.u
    }

    /// Velocities at the last half step (m/s), 3 per node.
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// Lumped nodal masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }

    /// Sets initial displacements (m), 3 per node; constrained DOFs stay zero.
    pub fn set_displacements(&mut self, u: &[f64]) {
        for (i, (d, &s)) in self.u.iter_mut().zip(u).enumerate() {
            *d = if self.fixed[i] { 0.0 } else { s };
        }
    }

    /// K w for a field `w` (3 per node), the elastic internal force (N).
    pub fn stiffness_times(&self, w: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; w.len()];
        self.internal_force(w, None, &mut out);
        out
    }

    /// Adds K (u + beta v) into `out` (beta per element's material; `v` None for beta = 0).
    fn internal_force(&self, u: &[f64], v: Option<&[f64]>, out: &mut [f64]) {
        // The scatter's safety rests on these lengths (3 per node).
        assert_eq!(out.len(), self.u.len(), "force vector length");
        assert_eq!(u.len(), self.u.len(), "displacement vector length");
        if let Some(v) = v {
            assert_eq!(v.len(), self.u.len(), "velocity vector length");
        }
        let ptr = Shared(out.as_mut_ptr());
        for rows in &self.colour_rows {
            rows.par_iter().for_each(|&(j, k)| {
                #[cfg(target_arch = "x86_64")]
                if self.avx2 {
                    // SAFETY: `avx2` is set only where AVX2 and FMA were detected.
                    unsafe { self.row_forces_avx2(j, k, u, v, ptr) };
                    return;
                }
                self.row_forces::<false>(j, k, u, v, ptr);
            });
        }
    }

    /// The row kernel compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn row_forces_avx2(
        &self,
        j: usize,
        k: usize,
        u: &[f64],
        v: Option<&[f64]>,
        out: Shared,
    ) {
        self.row_forces::<true>(j, k, u, v, out)
    }

    /// Adds the forces of the elements of row (j, k) into `out`.
    #[inline(always)]
    fn row_forces<const AVX2: bool>(
        &self,
        j: usize,
        k: usize,
        u: &[f64],
        v: Option<&[f64]>,
        out: Shared,
    ) {
        let g = &self.grid;
        let (nx, ny) = (g.x.nodes().len(), g.y.nodes().len());
        // Node offsets of the element's 8 nodes from its first, in the local order.
        let offsets: [usize; 8] =
            std::array::from_fn(|a| (a & 1) + nx * ((a >> 1) & 1) + nx * ny * ((a >> 2) & 1));
        let (first_element, first_node) = (g.element(0, j, k), g.node(0, j, k));
        let mut ue = [0.0; 24];
        let mut fe = [0.0; 24];
        for i in 0..g.shape()[0] {
            let e = first_element + i;
            let shape = &self.shapes[self.element_shape[e] as usize];
            let KernelConstants {
                mu,
                beta,
                lambda_beta_off,
                ..
            } = self.constants[self.element_material[e] as usize];
            let base = first_node + i;
            for (a, off) in offsets.iter().enumerate() {
                let d = 3 * (base + off);
                let ua = &u[d..d + 3];
                let slot = &mut ue[3 * a..3 * a + 3];
                match v {
                    Some(v) => {
                        let va = &v[d..d + 3];
                        for c in 0..3 {
                            slot[c] = ua[c] + beta * va[c];
                        }
                    }
                    None => slot.copy_from_slice(ua),
                }
            }
            #[cfg(target_arch = "x86_64")]
            if AVX2 {
                // SAFETY: AVX2 is only true in `row_forces_avx2`, called after detection.
                unsafe { shape.force_avx2(mu, &ue, &mut fe) };
            } else {
                shape.force(mu, &ue, &mut fe);
            }
            #[cfg(not(target_arch = "x86_64"))]
            shape.force(mu, &ue, &mut fe);
            if let (true, Some(v)) = (lambda_beta_off != 0.0, v) {
                // The volumetric damping taken out (StiffnessDamping::Shear): b . v.
                let mut bv = 0.0;
                for (a, off) in offsets.iter().enumerate() {
                    let d = 3 * (base + off);
                    for c in 0..3 {
                        bv += shape.b[3 * a + c] * v[d + c];
                    }
                }
                let s = lambda_beta_off * shape.volume * bv;
                for (f, b) in fe.iter_mut().zip(&shape.b) {
                    *f -= s * b;
                }
            }
            for (a, off) in offsets.iter().enumerate() {
                let d = 3 * (base + off);
                for c in 0..3 {
                    // SAFETY: see `Shared`; d + c < 3 x nodes = out.len() (the gather above
                    // indexed the same positions of u, which has that length).
                    unsafe { *out.0.add(d + c) += fe[3 * a + c] };
                }
            }
        }
    }

    /// One central-difference step with the external nodal forces that `load` adds into its
    /// argument (N, 3 per node, zeroed before) at the current time.
    pub fn step(&mut self, load: impl Fn(f64, &mut [f64])) {
        self.step_holding(load, &[]);
    }

    /// One step, M (v+ - v-) / dt = f_ext - K (u + beta v-) - D (v+ + v-) / 2 at the current
    /// displacements (D = alpha M + C_b; constrained DOFs stay at rest) and u += dt v+, except
    /// that the DOFs `hold` keep their displacement (DOFs the caller moves itself within
    /// substeps, after this velocity kick); the clock advances by dt.
    pub fn step_holding(&mut self, load: impl Fn(f64, &mut [f64]), hold: &[usize]) {
        let mut f = std::mem::take(&mut self.force);
        f.iter_mut().for_each(|x| *x = 0.0);
        load(self.time, &mut f);
        // f_ext - K (u + beta v): negate, add the internal force, negate back.
        f.iter_mut().for_each(|x| *x = -*x);
        self.internal_force(&self.u, Some(&self.v), &mut f);
        let dt = self.dt;
        // Rigid bodies first (from the velocities before the step): the sum of their nodes'
        // forces and dampers on the common velocity.
        let mut bodies = std::mem::take(&mut self.body_velocities);
        bodies.clear();
        for body in &self.bodies {
            let first = 3 * body.nodes[0];
            bodies.push(std::array::from_fn(|c| {
                if body.fixed[c] {
                    return 0.0;
                }
                let (mut force, mut damping) = (0.0, 0.0);
                for &n in &body.nodes {
                    force += f[3 * n + c];
                    damping += self.alpha_mass[n] + self.dashpot[3 * n + c];
                }
                let h = 0.5 * dt * damping;
                ((body.mass - h) * self.v[first + c] - dt * force) / (body.mass + h)
            }));
        }
        // Every other DOF (centred damping, coefficients of `refresh_update`: zero for
        // constrained DOFs and body nodes), then the drift.
        let held: Vec<(usize, f64)> = hold.iter().map(|&d| (d, self.u[d])).collect();
        self.u
            .par_chunks_mut(3)
            .zip(self.v.par_chunks_mut(3))
            .zip(f.par_chunks(3))
            .zip(self.keep.par_chunks(3).zip(self.gain.par_chunks(3)))
            .for_each(|(((u, v), f), (keep, gain))| {
                for c in 0..3 {
                    v[c] = keep[c] * v[c] - gain[c] * f[c];
                    u[c] += dt * v[c];
                }
            });
        for (body, v) in self.bodies.iter().zip(&bodies) {
            for &n in &body.nodes {
                for (c, &vc) in v.iter().enumerate() {
                    self.v[3 * n + c] = vc;
                    self.u[3 * n + c] += dt * vc;
                }
            }
        }
        for (d, u) in held {
            self.u[d] = u;
        }
        self.body_velocities = bodies;
        self.force = f;
        self.time += dt;
        self.steps += 1;
    }

    /// The velocity update coefficients per DOF for the current step: v+ = keep v- - gain f
    /// with keep = (m - h) / (m + h), gain = dt / (m + h), h = dt c / 2 (centred damping); zero
    /// for constrained DOFs and nodes of rigid bodies (updated as bodies).
    fn refresh_update(&mut self) {
        for d in 0..self.fixed.len() {
            self.update_coefficients(d);
        }
    }

    /// The velocity update coefficients of DOF `d` (see `refresh_update`).
    fn update_coefficients(&mut self, d: usize) {
        let n = d / 3;
        if self.fixed[d] || self.node_body[n] != NO_BODY {
            self.keep[d] = 0.0;
            self.gain[d] = 0.0;
        } else {
            let m = self.mass[n];
            let h = 0.5 * self.dt * (self.alpha_mass[n] + self.dashpot[d]);
            self.keep[d] = (m - h) / (m + h);
            self.gain[d] = self.dt / (m + h);
        }
    }
}
