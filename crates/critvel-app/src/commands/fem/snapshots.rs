//! Snapshots of `critvel fem` taken during the run: the ground surface as a VTK rectilinear
//! grid (.vtr) every N steps (with a .pvd series for ParaView), the whole volume (.vtr) at chosen
//! times and the self-weight state, and the surface field at the contour time (drawn afterwards
//! as the Mach-cone picture, thesis fig. 7.9).
//!
//! The "surface" is, per column of nodes, the topmost node that moves: the top of the track
//! bed under the track, the ground surface beside an embankment (whose void nodes are at rest).
//!
//! The files are written off the time loop: after a step the loop only copies what a snapshot
//! needs (the surface's displacements; the volume's displacements and velocities) and hands it
//! to a writer thread through a bounded channel. At most [`QUEUE`] snapshots wait there; when
//! the writer falls that far behind, the loop waits for it, so memory stays bounded (a volume
//! snapshot is 48 bytes per node). The first failure to write stops further snapshots and is
//! reported after the run, as the run's error.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, sync_channel, Sender, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;

use anyhow::{anyhow, bail, Context, Result};
use critvel_core::methods::fem::passage::Passage;
use critvel_core::methods::fem::state::{StateReader, StateWriter};
use critvel_core::methods::fem::track_model::TrackModel;
use critvel_core::methods::fem::VOID;

use crate::output::contour::Contour;
use crate::output::vtk::{self, Field};
use critvel_case::fem::FemCase;

/// Snapshots waiting for the writer, at most (besides the one it is writing).
const QUEUE: usize = 1;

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
    /// (time, file relative to `out`) of the surface series.
    pub series: Vec<(f64, String)>,
    volume_times: Vec<f64>,
    pub volumes: Vec<(f64, String)>,
    contour_time: f64,
    pub contour: Option<SurfaceField>,
    passage: Passage,
    writer: Writer,
}

/// A snapshot handed to the writer: the file and the fields copied from the model.
enum Job {
    /// Per surface node (x fastest): its displacement (u_x, u_y, u_z), m, model frame (z down);
    /// the settlement u_z is written beside it.
    Surface {
        path: PathBuf,
        displacement: Vec<f64>,
    },
    /// The whole model: displacements and (but for the self-weight state) velocities, three
    /// per node in the model's frame.
    Volume {
        path: PathBuf,
        u: Vec<f64>,
        v: Option<Vec<f64>>,
    },
    /// No file: answered once every snapshot before it is written ([`Writer::flush`]).
    Flush(Sender<()>),
}

/// What the writer needs besides the snapshots: the grid and the fields that do not change.
struct Layout {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// Depth (m) of each surface node.
    top_depth: Vec<f64>,
    /// Each element's material index (or [`VOID`]).
    material: Vec<u16>,
}

impl Job {
    fn write(self, layout: &Layout) -> Result<()> {
        match self {
            Job::Surface { path, displacement } => {
                let down: Vec<f64> = displacement.chunks(3).map(|c| c[2]).collect();
                let mut displacement = displacement;
                up(&mut displacement);
                vtk::write_plane(
                    &path,
                    &layout.x,
                    &layout.y,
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
                            values: &layout.top_depth,
                        },
                    ],
                )
            }
            Job::Volume { path, mut u, mut v } => {
                up(&mut u);
                let material: Vec<f64> = layout
                    .material
                    .iter()
                    .map(|&m| if m == VOID { -1.0 } else { m as f64 })
                    .collect();
                let mut points = vec![Field {
                    name: "displacement",
                    components: 3,
                    values: &u,
                }];
                if let Some(v) = &mut v {
                    up(v);
                    points.push(Field {
                        name: "velocity",
                        components: 3,
                        values: v,
                    });
                }
                vtk::write_volume(
                    &path,
                    &layout.x,
                    &layout.y,
                    &layout.z,
                    &points,
                    &[Field {
                        name: "material",
                        components: 1,
                        values: &material,
                    }],
                )
            }
            Job::Flush(done) => {
                // The sender waits for this answer or for the writer's end.
                let _ = done.send(());
                Ok(())
            }
        }
    }
}

/// Vectors of the model's frame (z down) in VTK's (z up): (w_x, w_y, -w_z), so that ParaView
/// warps the grid the right way.
fn up(w: &mut [f64]) {
    for c in w.chunks_exact_mut(3) {
        c[2] = -c[2];
    }
}

/// The writer thread and the channel to it.
struct Writer {
    jobs: Option<SyncSender<Job>>,
    thread: Option<JoinHandle<Result<()>>>,
    /// Set by the writer at its first failure: no more snapshots are sent.
    failed: Arc<AtomicBool>,
}

impl Writer {
    fn start(layout: Layout) -> Result<Self> {
        let (jobs, queue) = sync_channel::<Job>(QUEUE);
        let failed = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&failed);
        let thread = std::thread::Builder::new()
            .name("fem-snapshots".into())
            .spawn(move || {
                let mut first = None;
                // After a failure the rest is received and dropped, so the loop never waits.
                for job in queue {
                    if first.is_none() {
                        if let Err(e) = job.write(&layout) {
                            flag.store(true, Ordering::Relaxed);
                            first = Some(e);
                        }
                    }
                }
                first.map_or(Ok(()), Err)
            })
            .context("cannot start the snapshot writer thread")?;
        Ok(Self {
            jobs: Some(jobs),
            thread: Some(thread),
            failed,
        })
    }

    /// Whether snapshots are still being written (no failure so far).
    fn ok(&self) -> bool {
        !self.failed.load(Ordering::Relaxed) && self.jobs.is_some()
    }

    /// Hands `job` to the writer, waiting while [`QUEUE`] snapshots are queued. A writer that
    /// has gone reports why in [`Writer::finish`].
    fn send(&mut self, job: Job) {
        if let Some(jobs) = &self.jobs {
            if jobs.send(job).is_err() {
                self.jobs = None;
            }
        }
    }

    /// Waits until every snapshot sent so far is written (or the writer has failed, which
    /// [`Writer::finish`] reports).
    fn flush(&mut self) {
        let (done, written) = channel();
        self.send(Job::Flush(done));
        // An error: the writer has gone or dropped the job after a failure.
        let _ = written.recv();
    }

    /// Waits until every snapshot is written: the first failure, if any.
    fn finish(&mut self) -> Result<()> {
        self.jobs = None;
        match self.thread.take() {
            Some(thread) => thread
                .join()
                .map_err(|_| anyhow!("the snapshot writer thread panicked"))?,
            None => Ok(()),
        }
    }
}

impl Drop for Writer {
    /// A run that stops early (a diverged model) still waits for the writer, so that no file is
    /// written into the output folder after it has been removed.
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

impl Snapshots {
    /// Starts the writer, with the self-weight state `gravity` (displacements, model frame) as
    /// its first file (gravity.vtr), and takes the snapshots of t = 0.
    pub(super) fn new(
        fem: &FemCase,
        model: &TrackModel,
        out: &Path,
        gravity: Option<&[f64]>,
    ) -> Result<Self> {
        let mut snaps = Self::start(fem, model, out)?;
        if let Some(u) = gravity {
            snaps.writer.send(Job::Volume {
                path: out.join("gravity.vtr"),
                u: u.to_vec(),
                v: None,
            });
        }
        // The state at t = 0 (at rest) opens the series.
        snaps.after_step(model, 0);
        Ok(snaps)
    }

    /// Starts the writer of a resumed run, whose earlier snapshots [`Snapshots::load_state`]
    /// restores.
    pub(super) fn resumed(fem: &FemCase, model: &TrackModel, out: &Path) -> Result<Self> {
        Self::start(fem, model, out)
    }

    /// The writer, nothing taken yet.
    fn start(fem: &FemCase, model: &TrackModel, out: &Path) -> Result<Self> {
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
        let writer = Writer::start(Layout {
            x: g.x.nodes().to_vec(),
            y: g.y.nodes().to_vec(),
            z: g.z.nodes().to_vec(),
            top_depth,
            material: model.element_material.clone(),
        })?;
        Ok(Self {
            out: out.to_path_buf(),
            surface_every,
            top,
            series: Vec::new(),
            volume_times: fem.run.volume_times.clone(),
            volumes: Vec::new(),
            contour_time: fem.run.contour_time,
            contour: None,
            passage: fem.run.passage.clone(),
            writer,
        })
    }

    /// Saves the snapshots taken so far (their times and files, the contour field), once
    /// every file is written: a checkpoint never lists a file that is not on disk.
    pub(super) fn save_state(&mut self, w: &mut StateWriter) {
        self.writer.flush();
        for list in [&self.series, &self.volumes] {
            w.u64(list.len() as u64);
            for (time, file) in list {
                w.f64(*time);
                w.str(file);
            }
        }
        match &self.contour {
            None => w.u64(0),
            Some(c) => {
                w.u64(1);
                w.f64(c.time);
                w.f64s(&c.values);
            }
        }
    }

    /// Restores the snapshots saved by [`Snapshots::save_state`] and copies their files (and
    /// gravity.vtr, when there) from the folder `from` of the interrupted run.
    pub(super) fn load_state(&mut self, r: &mut StateReader, from: &Path) -> Result<()> {
        let mut lists = [Vec::new(), Vec::new()];
        for list in &mut lists {
            for _ in 0..r.u64("the snapshots")? {
                list.push((r.f64("a snapshot's time")?, r.str("a snapshot's file")?));
            }
        }
        self.contour = match r.u64("the contour field")? {
            0 => None,
            _ => Some(SurfaceField {
                time: r.f64("the contour time")?,
                values: r.f64s("the contour field")?,
            }),
        };
        let [series, volumes] = lists;
        let gravity = from
            .join("gravity.vtr")
            .is_file()
            .then(|| "gravity.vtr".to_string());
        for file in series.iter().chain(&volumes).map(|s| &s.1).chain(&gravity) {
            // Files inside the folder only, whatever the checkpoint says.
            if !Path::new(file)
                .components()
                .all(|c| matches!(c, std::path::Component::Normal(_)))
            {
                bail!("the checkpoint names a snapshot {file:?} outside its folder");
            }
            let (src, dst) = (from.join(file), self.out.join(file));
            std::fs::copy(&src, &dst).with_context(|| {
                format!(
                    "cannot copy the snapshot {} into {}",
                    src.display(),
                    dst.display()
                )
            })?;
        }
        self.series = series;
        self.volumes = volumes;
        Ok(())
    }

    /// Takes the snapshots due after soil step `step`: copies the fields and hands them to the
    /// writer.
    pub(super) fn after_step(&mut self, model: &TrackModel, step: u64) {
        if !self.writer.ok() {
            return;
        }
        let soil = model.track.soil();
        let (time, dt) = (soil.time().0, soil.time_step());
        let due = |t: f64| time >= t - 0.5 * dt;
        if self.surface_every > 0 && step.is_multiple_of(self.surface_every) {
            let name = format!("surface/surface_{:06}.vtr", self.series.len());
            let u = soil.displacements();
            let displacement = self
                .top
                .iter()
                .flat_map(|&n| [u[3 * n], u[3 * n + 1], u[3 * n + 2]])
                .collect();
            self.writer.send(Job::Surface {
                path: self.out.join(&name),
                displacement,
            });
            self.series.push((time, name));
        }
        while self.volumes.len() < self.volume_times.len()
            && due(self.volume_times[self.volumes.len()])
        {
            let name = format!("volume_{:03}.vtr", self.volumes.len() + 1);
            self.writer.send(Job::Volume {
                path: self.out.join(&name),
                u: soil.displacements().to_vec(),
                v: Some(soil.velocities().to_vec()),
            });
            self.volumes.push((time, name));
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

    /// After the run: waits for the writer (any snapshot failure is returned), then writes the
    /// .pvd series and the contour picture.
    pub(super) fn finish(&mut self, fem: &FemCase, model: &TrackModel) -> Result<()> {
        self.writer.finish()?;
        if !self.series.is_empty() {
            vtk::write_collection(&self.out.join("surface.pvd"), &self.series)?;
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

#[cfg(test)]
mod tests;
