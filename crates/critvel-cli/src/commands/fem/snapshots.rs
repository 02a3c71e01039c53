//! Snapshots of `critvel fem` taken during the run: the ground surface as VTU every N steps
//! (with a .pvd series for ParaView), the whole volume at chosen times, and the surface field
//! at the contour time (drawn afterwards as the Mach-cone picture, thesis fig. 7.9).
//!
//! The "surface" is, per column of nodes, the topmost node that moves: the top of the track
//! bed under the track, the ground surface beside an embankment (whose void nodes are at rest).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use critvel_core::methods::fem::passage::Passage;
use critvel_core::methods::fem::track_model::TrackModel;
use critvel_core::methods::fem::VOID;

use crate::case::fem::FemCase;
use crate::output::contour::Contour;
use crate::output::vtu::{self, Field};

/// The surface field captured at the contour time.
pub(super) struct SurfaceField {
    pub time: f64,
    /// Vertical displacement (m, downward +) per surface node, x fastest.
    pub values: Vec<f64>,
}

pub(super) struct Snapshots {
    out: PathBuf,
    surface_every: u64,
    /// Per (i, j) of the surface: the node whose motion is shown.
    top: Vec<usize>,
    /// Depth (m) of each surface node.
    top_depth: Vec<f64>,
    /// (time, file relative to `out`) of the surface series.
    pub series: Vec<(f64, String)>,
    volume_times: Vec<f64>,
    pub volumes: Vec<(f64, String)>,
    contour_time: f64,
    pub contour: Option<SurfaceField>,
    passage: Passage,
    /// The first failure to write a snapshot (reported after the run).
    error: Option<anyhow::Error>,
}

impl Snapshots {
    pub(super) fn new(fem: &FemCase, model: &TrackModel, out: &Path) -> Result<Self> {
        let soil = model.track.soil();
        let g = soil.grid();
        let (nx, ny, nz) = (g.x.nodes().len(), g.y.nodes().len(), g.z.nodes().len());
        let fixed = soil.constrained();
        let mut top = Vec::with_capacity(nx * ny);
        let mut top_depth = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let k = (0..nz)
                    .find(|&k| !fixed[3 * g.node(i, j, k) + 2])
                    .unwrap_or(nz - 1);
                top.push(g.node(i, j, k));
                top_depth.push(g.z.nodes()[k]);
            }
        }
        let surface_every = fem.run.surface_every as u64;
        if surface_every > 0 {
            let dir = out.join("surface");
            std::fs::create_dir_all(&dir)
                .map_err(|e| anyhow!("cannot create output folder {}: {e}", dir.display()))?;
        }
        let mut snaps = Self {
            out: out.to_path_buf(),
            surface_every,
            top,
            top_depth,
            series: Vec::new(),
            volume_times: fem.run.volume_times.clone(),
            volumes: Vec::new(),
            contour_time: fem.run.contour_time,
            contour: None,
            passage: fem.run.passage.clone(),
            error: None,
        };
        // The state at t = 0 (at rest) opens the series.
        snaps.after_step(model, 0);
        Ok(snaps)
    }

    /// Takes the snapshots due after soil step `step`.
    pub(super) fn after_step(&mut self, model: &TrackModel, step: u64) {
        if self.error.is_some() {
            return;
        }
        let soil = model.track.soil();
        let (time, dt) = (soil.time().0, soil.time_step());
        let due = |t: f64| time >= t - 0.5 * dt;
        if self.surface_every > 0 && step.is_multiple_of(self.surface_every) {
            let name = format!("surface/surface_{:06}.vtu", self.series.len());
            match self.write_surface(model, &self.out.join(&name)) {
                Ok(()) => self.series.push((time, name)),
                Err(e) => self.error = Some(e),
            }
        }
        while self.volumes.len() < self.volume_times.len()
            && due(self.volume_times[self.volumes.len()])
        {
            let name = format!("volume_{:03}.vtu", self.volumes.len() + 1);
            let soil = model.track.soil();
            let path = self.out.join(&name);
            match write_volume(model, soil.displacements(), Some(soil.velocities()), &path) {
                Ok(()) => self.volumes.push((time, name)),
                Err(e) => {
                    self.error = Some(e);
                    return;
                }
            }
        }
        if self.contour.is_none() && due(self.contour_time) {
            self.contour = Some(self.surface(model));
        }
    }

    /// The surface's vertical displacement now.
    fn surface(&self, model: &TrackModel) -> SurfaceField {
        let u = model.track.soil().displacements();
        SurfaceField {
            time: model.track.soil().time().0,
            values: self.top.iter().map(|&n| u[3 * n + 2]).collect(),
        }
    }

    fn write_surface(&self, model: &TrackModel, path: &Path) -> Result<()> {
        let soil = model.track.soil();
        let g = soil.grid();
        let u = soil.displacements();
        // VTK's frame has z up: (u_x, u_y, -u_z) warps the surface the right way.
        let displacement: Vec<f64> = self
            .top
            .iter()
            .flat_map(|&n| [u[3 * n], u[3 * n + 1], -u[3 * n + 2]])
            .collect();
        let down: Vec<f64> = self.top.iter().map(|&n| u[3 * n + 2]).collect();
        vtu::write_plane(
            path,
            g.x.nodes(),
            g.y.nodes(),
            0.0,
            &[
                Field {
                    name: "displacement",
                    components: 3,
                    values: &displacement,
                },
                Field {
                    name: "settlement",
                    components: 1,
                    values: &down,
                },
                Field {
                    name: "surface_depth",
                    components: 1,
                    values: &self.top_depth,
                },
            ],
        )
    }

    /// After the run: the .pvd series, the contour picture, and any snapshot failure.
    pub(super) fn finish(&mut self, fem: &FemCase, model: &TrackModel) -> Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if !self.series.is_empty() {
            vtu::write_collection(&self.out.join("surface.pvd"), &self.series)?;
        }
        if self.contour.is_none() {
            self.contour = Some(self.surface(model));
        }
        let field = self.contour.as_ref().expect("captured above");
        let g = model.track.soil().grid();
        let length = g.x.nodes()[g.x.nodes().len() - 1];
        let mut loads = Vec::new();
        self.passage.loads(field.time, length, &mut loads);
        let mm: Vec<f64> = field.values.iter().map(|v| v * 1e3).collect();
        let title = format!(
            "{}: ground surface at t = {:.2} s, {:.0} m/s ({:.0} km/h)",
            fem_title(fem),
            field.time,
            self.passage.speed,
            3.6 * self.passage.speed
        );
        Contour {
            title,
            x_label: "distance along the track (m)".into(),
            y_label: "distance from the track centre (m)".into(),
            colorbar_label: "vertical displacement, downward + (mm)".into(),
            x: g.x.nodes(),
            y: g.y.nodes(),
            values: &mm,
            mirror: true,
            markers: loads
                .iter()
                .enumerate()
                .map(|(i, &(x, _))| (x, 0.0, format!("{}", i + 1)))
                .collect(),
        }
        .write(
            &self.out.join("surface_contour.png"),
            &self.out.join("surface_contour.svg"),
        )
    }
}

/// A short title for figures: the case title or "critvel fem".
fn fem_title(fem: &FemCase) -> String {
    fem.title.clone().unwrap_or_else(|| "critvel fem".into())
}

/// The whole model: displacements `u` (and velocities `v`) in VTK's frame (z up) on the
/// nodes, each element's material (-1 for void) on the cells.
pub(super) fn write_volume(
    model: &TrackModel,
    u: &[f64],
    v: Option<&[f64]>,
    path: &Path,
) -> Result<()> {
    let g = model.track.soil().grid();
    let flip = |w: &[f64]| -> Vec<f64> { w.chunks(3).flat_map(|c| [c[0], c[1], -c[2]]).collect() };
    let u = flip(u);
    let v = v.map(flip);
    let material: Vec<f64> = model
        .element_material
        .iter()
        .map(|&m| if m == VOID { -1.0 } else { m as f64 })
        .collect();
    let mut points = vec![Field {
        name: "displacement",
        components: 3,
        values: &u,
    }];
    if let Some(v) = &v {
        points.push(Field {
            name: "velocity",
            components: 3,
            values: v,
        });
    }
    vtu::write_volume(
        path,
        g.x.nodes(),
        g.y.nodes(),
        g.z.nodes(),
        &points,
        &[Field {
            name: "material",
            components: 1,
            values: &material,
        }],
    )
}
