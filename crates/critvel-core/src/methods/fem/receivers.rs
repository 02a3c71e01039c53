//! Receivers of the 3D model: where a displacement history is read (the rail, a sleeper, a
//! point of the ground) and the probe that reads it from the model (its velocity history, on
//! request, is the rate of that displacement: [`super::passage::PassageRun::with_velocities`]).

use super::model::VOID;
use super::track_model::TrackModel;
use crate::error::ParameterError;

/// Where a history is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Receiver {
    /// The rail at x (m).
    Rail { x: f64 },
    /// The sleeper (or the railpad's node without sleepers) nearest x (m).
    Sleeper { x: f64 },
    /// A point of the ground or the track bed: x along, y from the track centre (>= 0, the
    /// half model), z depth (m, 0 at the top of the model).
    Ground { x: f64, y: f64, z: f64 },
}

/// A receiver located in the model: what it reads the vertical displacement from.
#[derive(Debug, Clone, PartialEq)]
pub enum Probe {
    Rail(f64),
    /// The support (sleeper) of railpad n: its seat's z displacement (an embedded sleeper's
    /// under the rail), or a flexible one's mean over its footprint.
    Pad(usize),
    /// The z DOFs of the 8 nodes of an element and their trilinear weights.
    Nodes([(usize, f64); 8]),
}

/// Index of the interval of `nodes` holding `v` and the local coordinate in [0, 1], or None
/// outside.
pub(crate) fn locate_on(nodes: &[f64], v: f64) -> Option<(usize, f64)> {
    let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
    if !(v >= first - 1e-9 && v <= last + 1e-9) {
        return None;
    }
    let i = nodes.partition_point(|&n| n <= v).clamp(1, nodes.len() - 1) - 1;
    let r = ((v - nodes[i]) / (nodes[i + 1] - nodes[i])).clamp(0.0, 1.0);
    Some((i, r))
}

impl Receiver {
    /// Locates the receiver; an error naming `name` if it lies outside the model.
    pub fn locate(&self, model: &TrackModel, name: &str) -> Result<Probe, ParameterError> {
        let soil = model.track.soil();
        let g = soil.grid();
        let length = model.track.rail().length();
        let outside = |what: &str, v: f64, range: String| {
            ParameterError::new(
                &format!("receivers.{name}.{what}"),
                v,
                format!("lies outside the model: {range}"),
            )
        };
        match *self {
            Receiver::Rail { x } => {
                if !(0.0..=length).contains(&x) {
                    return Err(outside("x", x, format!("the rail spans 0 to {length} m")));
                }
                Ok(Probe::Rail(x))
            }
            Receiver::Sleeper { x } => {
                if !(0.0..=length).contains(&x) {
                    return Err(outside("x", x, format!("the track spans 0 to {length} m")));
                }
                let n = model
                    .pad_x
                    .iter()
                    .enumerate()
                    .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()))
                    .map_or(0, |(n, _)| n);
                Ok(Probe::Pad(n))
            }
            Receiver::Ground { x, y, z } => {
                let axes = [
                    (g.x.nodes(), x, "x"),
                    (g.y.nodes(), y, "y"),
                    (g.z.nodes(), z, "z"),
                ];
                let mut at = [(0, 0.0); 3];
                for (a, &(nodes, v, what)) in axes.iter().enumerate() {
                    at[a] = locate_on(nodes, v).ok_or_else(|| {
                        outside(
                            what,
                            v,
                            format!(
                                "the mesh spans {} to {} m",
                                nodes[0],
                                nodes[nodes.len() - 1]
                            ),
                        )
                    })?;
                }
                let [(i, rx), (j, ry), (k, rz)] = at;
                // The elements whose closed boxes hold the point (more than one on a face):
                // in void only (air beside the track, the ballast left out beside free-sided
                // sleepers), it would read the rest of held nodes.
                let shape = g.shape();
                let holding = |a: usize, e: usize, r: f64| -> Vec<usize> {
                    let mut v = vec![e];
                    if r == 0.0 && e > 0 {
                        v.push(e - 1);
                    }
                    if r == 1.0 && e + 1 < shape[a] {
                        v.push(e + 1);
                    }
                    v
                };
                let solid = holding(0, i, rx).iter().any(|&ie| {
                    holding(1, j, ry).iter().any(|&je| {
                        holding(2, k, rz)
                            .iter()
                            .any(|&ke| model.element_material[g.element(ie, je, ke)] != VOID)
                    })
                });
                if !solid {
                    return Err(ParameterError::new(
                        &format!("receivers.{name}.z"),
                        z,
                        format!("lies in void at (x, y) = ({x}, {y}) m (empty space beside the track or the ballast left out beside free-sided sleepers): give a point of the track bed or the ground"),
                    ));
                }
                let nodes = g.element_nodes(i, j, k);
                Ok(Probe::Nodes(std::array::from_fn(|a| {
                    let w = |bit: usize, r: f64| if (a >> bit) & 1 == 1 { r } else { 1.0 - r };
                    (3 * nodes[a] + 2, w(0, rx) * w(1, ry) * w(2, rz))
                })))
            }
        }
    }
}

impl Probe {
    /// The vertical displacement (m, downward positive) now.
    pub fn read(&self, model: &TrackModel) -> f64 {
        match self {
            Probe::Rail(x) => model.track.rail().motion_at(*x).0,
            Probe::Pad(n) => model.track.support_displacement(&model.track.pads()[*n]),
            Probe::Nodes(w) => {
                let u = model.track.soil().displacements();
                w.iter().map(|&(d, c)| c * u[d]).sum()
            }
        }
    }
}
