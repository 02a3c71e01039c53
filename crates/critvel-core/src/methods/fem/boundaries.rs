//! The conditions on the six faces of the model's box: free, fixed, roller (a symmetry plane)
//! and the Lysmer-Kuhlemeyer absorbing boundary (thesis §6.3.2, Lysmer & Kuhlemeyer 1969: dashpots rho c_p normal and
//! rho c_s tangential per unit area, which absorb normally incident waves exactly and oblique
//! ones in part).

use super::kernel::ElementKernel;
use super::model::{Face, Model};

/// What the faces impose per DOF (3 per node).
pub(crate) struct FaceConditions {
    /// Constrained DOFs.
    pub fixed: Vec<bool>,
    /// Boundary dashpot per DOF (N s/m): the Lysmer coefficient times the node's tributary
    /// area on an absorbing face.
    pub dashpot: Vec<f64>,
}

/// The constraints and dashpots of `model`'s faces (element materials as `kernel` maps
/// them, void elements contributing no dashpot).
pub(crate) fn face_conditions(model: &Model, kernel: &ElementKernel) -> FaceConditions {
    let g = &model.grid;
    let (nx, ny, nz) = (g.x.nodes().len(), g.y.nodes().len(), g.z.nodes().len());
    let mut fixed = vec![false; 3 * g.node_count()];
    let mut dashpot = vec![0.0; 3 * g.node_count()];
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
    let axes = [&g.x, &g.y, &g.z];
    for (face, axis, plane, element_plane) in faces {
        // The two in-plane axes.
        let (a1, a2) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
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
                    Face::Fixed => fixed[3 * node..3 * node + 3].fill(true),
                    Face::Roller => fixed[3 * node + axis] = true,
                    Face::Absorbing => {
                        // Tributary area and material: the (up to 4) face elements at the node.
                        for (dp, dq) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                            let (ep, eq) = (p as isize - dp, q as isize - dq);
                            if ep < 0 || eq < 0 || ep as usize >= n1 - 1 || eq as usize >= n2 - 1 {
                                continue;
                            }
                            let (ep, eq) = (ep as usize, eq as usize);
                            let area = 0.25 * axes[a1].size(ep) * axes[a2].size(eq);
                            let mut e = [0; 3];
                            e[axis] = element_plane;
                            e[a1] = ep;
                            e[a2] = eq;
                            let Some(mat) = kernel.material_of(g.element(e[0], e[1], e[2])) else {
                                continue; // void
                            };
                            let m = &model.materials[mat].elastic;
                            let rho = m.density;
                            for c in 0..3 {
                                let speed = if c == axis {
                                    m.p_wave_speed()
                                } else {
                                    m.shear_wave_speed()
                                };
                                dashpot[3 * node + c] += rho * speed * area;
                            }
                        }
                    }
                }
            }
        }
    }
    FaceConditions { fixed, dashpot }
}
