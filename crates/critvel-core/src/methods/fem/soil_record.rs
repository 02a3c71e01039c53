//! What a run records in the soil (thesis §7.2.1, fig. 7.1-7.7): the strain histories of
//! chosen elements (stress points), the largest octahedral shear strain of every element over
//! the passage, and the octahedral strain along the track at chosen depths at one instant.
//!
//! Strains are recovered at element centres ([`super::stress`]). The per-element maximum is
//! sampled every [`SoilRecordSpec::every`] soil steps, not every step (one sample costs a
//! fraction of a step, docs/performance.md), and a sinusoid of frequency f sampled every
//! Delta t shows at least cos(pi f Delta t) of its peak; the default interval of
//! [`default_sampling`] keeps that above 99.7 % up to the mesh's highest resolved frequency.
//! Nothing here runs when nothing is asked ([`SoilRecorder::is_idle`]).

use rayon::prelude::*;

use super::explicit::Explicit;
use super::grid::Grid;
use super::receivers::locate_on;
use super::state::{StateError, StateReader, StateWriter};
use super::stress::centre_strain;
use crate::error::ParameterError;
use crate::physics::soil::strain::{
    octahedral_from_invariant, octahedral_invariant, octahedral_shear_strain,
};

/// The strain along the track at one instant (fig. 7.6).
#[derive(Debug, Clone, PartialEq)]
pub struct AlongTrack {
    /// Across the track (m from its centre): the element column containing it.
    pub y: f64,
    /// Depths (m below the top of the model): the element containing each.
    pub depths: Vec<f64>,
    /// The instant (s): the first step at or after it.
    pub time: f64,
}

/// What to record (resolved: every value given).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SoilRecordSpec {
    /// Named points [x, y, z] (m): the strain history of the element containing each.
    pub points: Vec<(String, [f64; 3])>,
    /// Soil steps between the points' samples (the receivers' `record_every`), >= 1.
    pub record_every: usize,
    /// Whether the largest octahedral shear strain of every element is kept.
    pub element_maxima: bool,
    /// Soil steps between samples of the element maxima, >= 1.
    pub every: usize,
    /// The strain along the track at an instant.
    pub along: Option<AlongTrack>,
}

/// The default sampling of the element maxima (soil steps): the largest interval not above
/// 1 / (40 `max_frequency`), so that a component at `max_frequency` (Hz) is caught within
/// 1 - cos(pi / 40) = 0.31 % of its peak; at least every step.
pub fn default_sampling(time_step: f64, max_frequency: f64) -> usize {
    ((1.0 / (40.0 * max_frequency * time_step)).floor() as usize).max(1)
}

/// One stress point's record.
#[derive(Debug, Clone, PartialEq)]
pub struct PointRecord {
    pub name: String,
    /// The point as given (m).
    pub position: [f64; 3],
    /// The element (i, j, k) containing it and its centre (m).
    pub element: [usize; 3],
    pub centre: [f64; 3],
    /// The element's Lamé constants (lambda, mu) in the run (Pa).
    pub moduli: (f64, f64),
    /// Centre strain `[e_xx, e_yy, e_zz, g_xy, g_yz, g_zx]` at each of [`SoilRecord::times`].
    pub strains: Vec<[f64; 6]>,
}

/// The strain along the track at one depth.
#[derive(Debug, Clone, PartialEq)]
pub struct AlongLine {
    /// The depth asked for and the centre depth of the element row (m).
    pub depth: f64,
    pub element_depth: f64,
    /// Element centres x (m) and their octahedral shear strain (-).
    pub x: Vec<f64>,
    pub strain: Vec<f64>,
}

/// What was recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SoilRecord {
    /// Times (s) of the points' samples (t = 0, then every `record_every` steps).
    pub times: Vec<f64>,
    pub points: Vec<PointRecord>,
    /// Per element (in [`Grid::element`] order) the largest sampled octahedral shear strain
    /// (-; 0 for void elements); empty when not asked.
    pub element_max: Vec<f64>,
    /// The instant the lines were taken at (s) and the lines (empty when not asked or when
    /// the run ended before it).
    pub along_time: Option<f64>,
    pub along: Vec<AlongLine>,
    /// The element column (j) of [`AlongTrack::y`].
    pub along_column: Option<usize>,
}

/// Records a run: call [`SoilRecorder::after_step`] after every soil step with the model's
/// soil ([`super::coupled::CoupledTrack::soil`]).
pub struct SoilRecorder {
    spec: SoilRecordSpec,
    /// Whether each element is solid (not void), and 1 / (4 h) of each element size along x.
    solid: Vec<bool>,
    quarter_inverse_x: Vec<f64>,
    /// The element rows (j, k) of the lines.
    along_rows: Vec<(usize, usize)>,
    record: SoilRecord,
}

/// The element interval of `nodes` holding `v` (within the mesh), or None.
fn element_of(nodes: &[f64], v: f64) -> Option<usize> {
    locate_on(nodes, v).map(|(i, _)| i)
}

/// The element range along x whose centres lie in the measured zone of a model of `length`
/// (m) with loads ramped over `ramp` (m): the middle half, outside the ramps (the zone of the
/// rail's peaks, [`super::passage::PassageResult::max_downward`]).
pub fn measured_elements(grid: &Grid, length: f64, ramp: f64) -> std::ops::Range<usize> {
    let (lo, hi) = (
        (0.25 * length).max(ramp),
        (0.75 * length).min(length - ramp),
    );
    let x = grid.x.nodes();
    let centre = |i: usize| 0.5 * (x[i] + x[i + 1]);
    let first = (0..grid.x.elements())
        .find(|&i| centre(i) >= lo)
        .unwrap_or(0);
    let end = (first..grid.x.elements())
        .find(|&i| centre(i) > hi)
        .unwrap_or(grid.x.elements());
    first..end
}

impl SoilRecorder {
    /// The recorder of `spec` on the model's soil: every point located in a solid element; errors name
    /// `stress_points.<name>.x` (or y, z) for a point outside the mesh or in void, and
    /// `strains.depths[n]` / `strains.y` for a line outside it.
    pub fn new(spec: SoilRecordSpec, soil: &Explicit) -> Result<Self, ParameterError> {
        let g = soil.grid();
        let span = |nodes: &[f64]| {
            format!(
                "the mesh spans {} to {} m",
                nodes[0],
                nodes[nodes.len() - 1]
            )
        };
        let mut points = Vec::new();
        for (name, p) in &spec.points {
            let axes = [(g.x.nodes(), "x"), (g.y.nodes(), "y"), (g.z.nodes(), "z")];
            let mut at = [0; 3];
            for (a, (nodes, what)) in axes.iter().enumerate() {
                at[a] = element_of(nodes, p[a]).ok_or_else(|| {
                    ParameterError::new(
                        &format!("stress_points.{name}.{what}"),
                        p[a],
                        format!("lies outside the model: {}", span(nodes)),
                    )
                })?;
            }
            let e = g.element(at[0], at[1], at[2]);
            let moduli = soil.element_moduli(e).ok_or_else(|| {
                ParameterError::new(
                    &format!("stress_points.{name}.z"),
                    p[2],
                    "lies in void (empty space beside the track): no stress there",
                )
            })?;
            let centre = |nodes: &[f64], i: usize| 0.5 * (nodes[i] + nodes[i + 1]);
            points.push(PointRecord {
                name: name.clone(),
                position: *p,
                element: at,
                centre: [
                    centre(g.x.nodes(), at[0]),
                    centre(g.y.nodes(), at[1]),
                    centre(g.z.nodes(), at[2]),
                ],
                moduli,
                strains: Vec::new(),
            });
        }
        let mut along_rows = Vec::new();
        let mut along_column = None;
        if let Some(a) = &spec.along {
            let j = element_of(g.y.nodes(), a.y).ok_or_else(|| {
                ParameterError::new(
                    "strains.y",
                    a.y,
                    format!("lies outside the model: {}", span(g.y.nodes())),
                )
            })?;
            along_column = Some(j);
            for (n, &d) in a.depths.iter().enumerate() {
                let k = element_of(g.z.nodes(), d).ok_or_else(|| {
                    ParameterError::new(
                        &format!("strains.depths[{}]", n + 1),
                        d,
                        format!("lies outside the model: {}", span(g.z.nodes())),
                    )
                })?;
                along_rows.push((j, k));
            }
        }
        let solid = (0..g.element_count())
            .map(|e| soil.element_moduli(e).is_some())
            .collect();
        let quarter_inverse_x = (0..g.x.elements()).map(|i| 0.25 / g.x.size(i)).collect();
        let mut recorder = Self {
            solid,
            quarter_inverse_x,
            record: SoilRecord {
                element_max: if spec.element_maxima {
                    vec![0.0; g.element_count()]
                } else {
                    Vec::new()
                },
                points,
                along_column,
                ..SoilRecord::default()
            },
            spec,
            along_rows,
        };
        recorder.sample_points(soil);
        Ok(recorder)
    }

    /// Whether nothing is recorded (no points, no maxima, no lines).
    pub fn is_idle(&self) -> bool {
        self.spec.points.is_empty() && !self.spec.element_maxima && self.spec.along.is_none()
    }

    /// Records what is due after soil step `step` (1-based, as [`super::passage::run`] counts).
    pub fn after_step(&mut self, soil: &Explicit, step: u64) {
        if self.is_idle() {
            return;
        }
        let every = |n: usize| step.is_multiple_of(n.max(1) as u64);
        if !self.record.points.is_empty() && every(self.spec.record_every) {
            self.sample_points(soil);
        }
        if self.spec.element_maxima && every(self.spec.every) {
            self.sample_maxima(soil);
        }
        if let Some(a) = &self.spec.along {
            let (t, _) = soil.time();
            if self.record.along_time.is_none() && t >= a.time {
                self.take_lines(soil, a.depths.clone());
            }
        }
    }

    /// Saves what has been recorded so far (the points' samples, the running maxima, the
    /// lines once taken).
    pub fn save_state(&self, w: &mut StateWriter) {
        let r = &self.record;
        w.f64s(&r.times);
        w.u64(r.points.len() as u64);
        for p in &r.points {
            let flat: Vec<f64> = p.strains.iter().flatten().copied().collect();
            w.f64s(&flat);
        }
        w.f64s(&r.element_max);
        match r.along_time {
            None => w.u64(0),
            Some(t) => {
                w.u64(1);
                w.f64(t);
            }
        }
        w.u64(r.along.len() as u64);
        for line in &r.along {
            w.f64(line.depth);
            w.f64(line.element_depth);
            w.f64s(&line.x);
            w.f64s(&line.strain);
        }
    }

    /// Restores a record saved by [`Self::save_state`] of the same recorder.
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        let times = r.f64s("the stress points' times")?;
        let points = self.record.points.len();
        r.count("stress points", points)?;
        let mut strains = Vec::with_capacity(points);
        for _ in 0..points {
            let flat = r.f64s("a stress point's strains")?;
            if flat.len() != 6 * times.len() {
                return Err(StateError(format!(
                    "a stress point holds {} numbers for {} times",
                    flat.len(),
                    times.len()
                )));
            }
            strains.push(
                flat.chunks_exact(6)
                    .map(|c| std::array::from_fn(|i| c[i]))
                    .collect(),
            );
        }
        let record = &mut self.record;
        r.f64s_into("the elements' maxima", &mut record.element_max)?;
        record.along_time = match r.u64("the lines' instant")? {
            0 => None,
            _ => Some(r.f64("the lines' instant")?),
        };
        let lines = r.u64("the lines")?;
        if lines != 0 && lines != self.along_rows.len() as u64 {
            return Err(StateError(format!(
                "the state holds {lines} lines along the track, this run has {}",
                self.along_rows.len()
            )));
        }
        record.along = (0..lines)
            .map(|_| {
                Ok(AlongLine {
                    depth: r.f64("a line's depth")?,
                    element_depth: r.f64("a line's depth")?,
                    x: r.f64s("a line's positions")?,
                    strain: r.f64s("a line's strains")?,
                })
            })
            .collect::<Result<_, StateError>>()?;
        record.times = times;
        for (p, s) in record.points.iter_mut().zip(strains) {
            p.strains = s;
        }
        Ok(())
    }

    /// The record (the maxima as octahedral strains).
    pub fn finish(mut self) -> SoilRecord {
        for m in &mut self.record.element_max {
            *m = octahedral_from_invariant(*m);
        }
        self.record
    }

    fn sample_points(&mut self, soil: &Explicit) {
        let (g, u) = (soil.grid(), soil.displacements());
        self.record.times.push(soil.time().0);
        for p in &mut self.record.points {
            let [i, j, k] = p.element;
            p.strains.push(centre_strain(g, u, i, j, k));
        }
    }

    /// Samples the running maxima now (what [`Self::after_step`] does every `every` steps),
    /// element planes in parallel (each plane's maxima are its own). The centre gradients come
    /// from the four node lines of each row (du/dx_d = (1 / 4 h_d) times the sum of the four
    /// differences across d, [`super::stress`]), and the maxima are kept as the invariant Q
    /// under the square root of the octahedral strain, converted in [`Self::finish`].
    pub fn sample_maxima(&mut self, soil: &Explicit) {
        let (g, u) = (soil.grid(), soil.displacements());
        let [ex, ey, _] = g.shape();
        let nx = g.x.nodes().len();
        let (solid, cx) = (&self.solid, &self.quarter_inverse_x);
        self.record
            .element_max
            .par_chunks_mut(ex * ey)
            .enumerate()
            .for_each(|(k, plane)| {
                let cz = 0.25 / g.z.size(k);
                for j in 0..ey {
                    let cy = 0.25 / g.y.size(j);
                    let line = |dj: usize, dk: usize| {
                        let n = g.node(0, j + dj, k + dk);
                        &u[3 * n..3 * (n + nx)]
                    };
                    let (l00, l10, l01, l11) = (line(0, 0), line(1, 0), line(0, 1), line(1, 1));
                    let first = g.element(0, j, k);
                    let row = &mut plane[ex * j..ex * (j + 1)];
                    for (i, m) in row.iter_mut().enumerate() {
                        if !solid[first + i] {
                            continue;
                        }
                        let mut d = [[0.0; 3]; 3];
                        for (c, dc) in d.iter_mut().enumerate() {
                            let (a, b) = (3 * i + c, 3 * (i + 1) + c);
                            dc[0] = cx[i]
                                * ((l00[b] - l00[a])
                                    + (l10[b] - l10[a])
                                    + (l01[b] - l01[a])
                                    + (l11[b] - l11[a]));
                            dc[1] = cy
                                * ((l10[a] - l00[a])
                                    + (l10[b] - l00[b])
                                    + (l11[a] - l01[a])
                                    + (l11[b] - l01[b]));
                            dc[2] = cz
                                * ((l01[a] - l00[a])
                                    + (l01[b] - l00[b])
                                    + (l11[a] - l10[a])
                                    + (l11[b] - l10[b]));
                        }
                        let eps = [
                            d[0][0],
                            d[1][1],
                            d[2][2],
                            d[0][1] + d[1][0],
                            d[1][2] + d[2][1],
                            d[2][0] + d[0][2],
                        ];
                        *m = m.max(octahedral_invariant(eps));
                    }
                }
            });
    }

    fn take_lines(&mut self, soil: &Explicit, depths: Vec<f64>) {
        let (g, u) = (soil.grid(), soil.displacements());
        let x = g.x.nodes();
        let z = g.z.nodes();
        self.record.along_time = Some(soil.time().0);
        self.record.along = self
            .along_rows
            .iter()
            .zip(depths)
            .map(|(&(j, k), depth)| AlongLine {
                depth,
                element_depth: 0.5 * (z[k] + z[k + 1]),
                x: (0..g.x.elements())
                    .map(|i| 0.5 * (x[i] + x[i + 1]))
                    .collect(),
                strain: (0..g.x.elements())
                    .map(|i| {
                        let solid = soil.element_moduli(g.element(i, j, k)).is_some();
                        if solid {
                            octahedral_shear_strain(centre_strain(g, u, i, j, k))
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            })
            .collect();
    }
}

#[cfg(test)]
mod tests;
