//! `summary.json` and the text report of `critvel fem`.

use std::fmt::Write as _;
use std::path::Path;

use critvel_core::methods::fem::sleepers::{SleeperKind, SleeperSides};
use critvel_core::methods::fem::track_model::TrackModel;
use serde::Serialize;

use critvel_core::methods::fem::stress::hooke;
use critvel_core::physics::soil::strain::{deviator_q, mean_stress_p, octahedral_shear_strain};

use super::snapshots::Snapshots;
use super::soil::{mode_name, LayerIterationJson};
use super::{Run, RunStats, SoilReport};
use crate::output::Provenance;
use critvel_case::fem::FemCase;
use critvel_case::Case;
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::spectra::ReceiverSpectra;

/// The largest downward value and the largest rise of a history (m, >= 0).
pub(crate) fn peaks(h: &[f64]) -> (f64, f64) {
    h.iter()
        .fold((0.0_f64, 0.0_f64), |(d, u), &v| (d.max(v), u.max(-v)))
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Soil element updates per second of the time loop.
fn updates_per_second(model: &TrackModel, stats: &RunStats) -> f64 {
    model.elements as f64 * stats.stepped as f64 / stats.stepping.max(1e-9)
}

/// `summary.json` of `critvel fem`: SI units (m, s, N, J, bytes); displacements downward +.
#[derive(Serialize)]
pub(super) struct FemSummary<'a> {
    pub title: &'a Option<String>,
    /// The case file, as given on the command line.
    pub case: String,
    pub method: &'static str,
    /// Whether the run reached its end; false when Ctrl-C stopped it, the outputs then
    /// holding the steps taken (`critvel fem --resume` continues it).
    pub complete: bool,
    /// Why and where it stopped ("interrupted by Ctrl-C or SIGTERM at soil step k of n, t =
    /// ..."); null for a complete run.
    pub partial: Option<&'a str>,
    /// How the train was given.
    pub train: &'a str,
    /// m/s.
    pub speed: f64,
    /// The rail's largest deflection and rise (m) and where along the track (m).
    pub max_downward: f64,
    pub max_downward_x: f64,
    pub max_upward: f64,
    pub max_upward_x: f64,
    /// The soil's time step and its stability limit, and the rail's (s).
    pub time_step: f64,
    pub stable_time_step: f64,
    /// The longest soil step clear of the railpads' multi-rate resonance (s): the soil's
    /// step is `safety` times the shorter of it and the stable step.
    pub resonance_time_step: f64,
    pub rail_time_step: f64,
    /// Rail steps per soil step.
    pub substeps: usize,
    pub steps: u64,
    /// Simulated time (s).
    pub duration: f64,
    /// Soil hexahedra.
    pub elements: usize,
    pub mesh: MeshJson,
    /// Sleepers on the model; null without sleepers.
    pub sleepers: Option<usize>,
    /// "embedded" or "flexible"; null without sleepers.
    pub sleeper_kind: Option<&'static str>,
    /// Embedded sleepers' sides, "free" or "bonded"; null for flexible sleepers or none.
    pub sleeper_sides: Option<&'static str>,
    /// Embedded sleepers' bending, "rigid" or "beam" (null for flexible sleepers or none),
    /// and a beam sleeper's bending modes (null otherwise).
    pub sleeper_bending: Option<&'static str>,
    pub sleeper_modes: Option<usize>,
    /// Seconds: the set-up and the time loop, and the loop's soil element updates per second
    /// (the whole run's wall time and the threads are in `provenance`).
    pub setup_time: f64,
    pub stepping_time: f64,
    pub element_updates_per_second: f64,
    /// Peak resident memory (bytes), where the OS reports it.
    pub peak_memory_bytes: Option<u64>,
    pub energy: EnergyJson,
    pub vehicles: VehiclesJson,
    /// The self-weight state; null without `fem.gravity`.
    pub self_weight: Option<SelfWeightJson>,
    pub receivers: Vec<ReceiverJson<'a>>,
    /// The receivers' spectra (spectra.csv); left out unless `[fem.output] spectra`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectra: Option<SpectraJson<'a>>,
    pub surface_snapshots: Vec<SnapshotJson<'a>>,
    pub volume_snapshots: Vec<SnapshotJson<'a>>,
    /// The time of the contour figure (s); null when the run ends before it.
    pub contour_time: Option<f64>,
    pub mesh_resolution: ResolutionJson,
    /// The stress points, the largest strains with depth; null when nothing was recorded.
    pub soil: Option<SoilJson<'a>>,
    /// The equivalent-linear iteration; null for a linear soil.
    pub equivalent_linear: Option<EquivalentLinearJson<'a>>,
    /// What ran, on what, for how long: with the element kernel's precision and code path.
    pub provenance: Provenance,
}

/// The soil's records: per stress point its largest stress increments (Pa, compression +)
/// and strain; the largest octahedral strain under the rail per layer (over the measured zone).
#[derive(Serialize)]
pub(super) struct SoilJson<'a> {
    pub stress_points: Vec<StressPointJson<'a>>,
    pub max_octahedral_strain_by_layer: Vec<LayerStrainJson>,
}

#[derive(Serialize)]
pub(super) struct StressPointJson<'a> {
    pub name: &'a str,
    pub position: [f64; 3],
    /// The centre of the element that records it (m).
    pub element_centre: [f64; 3],
    pub max_p: f64,
    pub max_q: f64,
    pub max_octahedral_strain: f64,
}

#[derive(Serialize)]
pub(super) struct LayerStrainJson {
    pub layer: String,
    pub under_rail: f64,
    pub under_centre: f64,
}

/// The iteration: mode, whether it converged, runs made, and per run and layer its summary.
#[derive(Serialize)]
pub(super) struct EquivalentLinearJson<'a> {
    pub mode: &'static str,
    pub converged: bool,
    /// The layer (1 = top) whose effective strain passed 1 %, where the iteration stopped
    /// (`methods::equivalent_linear::STRAIN_LIMIT`); null otherwise.
    pub beyond_range: Option<usize>,
    pub iterations: usize,
    pub tolerance: f64,
    pub strain_ratio: f64,
    /// The last run's values per layer.
    pub layers: Vec<&'a LayerIterationJson>,
    pub history: &'a [LayerIterationJson],
}

/// Elements along x, y and z, and the node count.
#[derive(Serialize)]
pub(super) struct MeshJson {
    pub elements_x: usize,
    pub elements_y: usize,
    pub elements_z: usize,
    pub nodes: usize,
}

/// The energy balance of the half model (J).
#[derive(Serialize)]
pub(super) struct EnergyJson {
    pub work_by_loads: f64,
    pub kinetic_at_end: f64,
    pub strain_at_end: f64,
    pub dissipated_and_radiated: f64,
}

/// The train's model: "moving constant loads", or the quarter cars and their contact forces
/// (N; null when no wheel got wholly onto the model within the run).
#[derive(Serialize)]
#[serde(untagged)]
pub(super) enum VehiclesJson {
    Loads(&'static str),
    QuarterCars {
        model: &'static str,
        contact_force_min: Option<f64>,
        contact_force_max: Option<f64>,
        loss_of_contact: Option<bool>,
    },
}

/// The self-weight state: its file, the rail's mean and the largest settlement (m), the
/// solver's iterations and residual.
#[derive(Serialize)]
pub(super) struct SelfWeightJson {
    pub file: &'static str,
    pub rail_settlement_mean: f64,
    pub largest_settlement: f64,
    pub iterations: usize,
    pub residual: f64,
}

/// One receiver: its name, where it is, its largest deflection and rise (m) and, with
/// `[fem.output] velocities`, its largest downward and upward velocity (m/s, >= 0; left out
/// otherwise).
#[derive(Serialize)]
pub(super) struct ReceiverJson<'a> {
    pub name: &'a str,
    pub location: String,
    pub max_downward: f64,
    pub max_upward: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_downward_velocity: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_upward_velocity: Option<f64>,
}

/// The spectra: the file, the samples and their interval (s), the bin spacing, the Nyquist
/// frequency and the highest frequency written (Hz), and per receiver its peaks.
#[derive(Serialize)]
pub(super) struct SpectraJson<'a> {
    pub file: &'static str,
    pub samples: usize,
    pub interval: f64,
    pub frequency_step: f64,
    pub nyquist: f64,
    pub max_frequency: f64,
    pub receivers: Vec<SpectrumPeakJson<'a>>,
}

/// A receiver's largest spectral amplitude above 0 Hz and its frequency: of the displacement
/// (m, Hz) and, with velocities, of the velocity (m/s, Hz; null otherwise). Null when no bin
/// lies above 0 Hz.
#[derive(Serialize)]
pub(super) struct SpectrumPeakJson<'a> {
    pub name: &'a str,
    pub displacement_peak_frequency: Option<f64>,
    pub displacement_peak: Option<f64>,
    pub velocity_peak_frequency: Option<f64>,
    pub velocity_peak: Option<f64>,
}

/// A snapshot file (relative to the output folder) and its time (s).
#[derive(Serialize)]
pub(super) struct SnapshotJson<'a> {
    pub time: f64,
    pub file: &'a str,
}

/// The frequency (Hz) up to which the mesh resolves the shear waves, with how many elements
/// per wavelength.
#[derive(Serialize)]
pub(super) struct ResolutionJson {
    pub max_frequency: f64,
    pub elements_per_wavelength: f64,
}

pub(super) fn summary<'a>(
    case_path: &Path,
    case: &'a Case,
    run: &Run<'a>,
    snaps: &'a Snapshots,
) -> FemSummary<'a> {
    let Run {
        fem,
        model,
        result,
        stats,
        gravity,
        soil: soil_report,
        partial,
        ..
    } = *run;
    let soil = model.track.soil();
    let g = soil.grid();
    let [ex, ey, ez] = g.shape();
    let e = &result.energy;
    let files = |list: &'a [(f64, String)]| -> Vec<SnapshotJson<'a>> {
        list.iter()
            .map(|(time, file)| SnapshotJson { time: *time, file })
            .collect()
    };
    FemSummary {
        title: &case.raw.title,
        case: case_path.display().to_string(),
        method: super::METHOD,
        complete: partial.is_none(),
        partial,
        train: &fem.train_label,
        speed: fem.run.passage.speed,
        max_downward: result.max_downward,
        max_downward_x: result.max_downward_x,
        max_upward: result.max_upward,
        max_upward_x: result.max_upward_x,
        time_step: soil.time_step(),
        stable_time_step: soil.stable_step(),
        resonance_time_step: model.track.resonance_time_step(),
        rail_time_step: model.track.rail().time_steps().1,
        substeps: model.track.substeps(),
        steps: result.steps,
        duration: fem.run.passage.duration,
        elements: model.elements,
        mesh: MeshJson {
            elements_x: ex,
            elements_y: ey,
            elements_z: ez,
            nodes: g.node_count(),
        },
        sleepers: model.sleepers.is_some().then_some(model.pad_x.len()),
        sleeper_kind: model.sleepers.map(|s| match s.kind {
            SleeperKind::Embedded => "embedded",
            SleeperKind::Flexible => "flexible",
        }),
        sleeper_sides: model
            .sleepers
            .filter(|s| s.kind == SleeperKind::Embedded)
            .map(|s| match s.sides {
                SleeperSides::Free => "free",
                SleeperSides::Bonded => "bonded",
            }),
        sleeper_bending: model
            .sleepers
            .filter(|s| s.kind == SleeperKind::Embedded)
            .map(|s| if s.beam.is_some() { "beam" } else { "rigid" }),
        sleeper_modes: model.sleepers.and_then(|s| s.beam).map(|b| b.modes),
        setup_time: stats.setup,
        stepping_time: stats.stepping,
        element_updates_per_second: updates_per_second(model, stats),
        peak_memory_bytes: stats.peak_memory,
        energy: EnergyJson {
            work_by_loads: e.work,
            kinetic_at_end: e.kinetic,
            strain_at_end: e.strain,
            dissipated_and_radiated: e.dissipated(),
        },
        vehicles: vehicles_json(fem, result),
        self_weight: gravity.as_ref().map(|s| SelfWeightJson {
            file: "gravity.vtr",
            rail_settlement_mean: mean(&s.rail),
            largest_settlement: s
                .displacement
                .iter()
                .skip(2)
                .step_by(3)
                .copied()
                .fold(0.0, f64::max),
            iterations: s.iterations,
            residual: s.residual,
        }),
        receivers: receivers_json(fem, result),
        spectra: run.spectra.map(|s| spectra_json(fem, s)),
        surface_snapshots: files(&snaps.series),
        volume_snapshots: files(&snaps.volumes),
        contour_time: snaps.contour.as_ref().map(|c| c.time),
        mesh_resolution: ResolutionJson {
            max_frequency: fem.run.max_frequency,
            elements_per_wavelength: fem.run.elements_per_wavelength,
        },
        soil: soil_json(soil_report),
        equivalent_linear: equivalent_linear_json(fem, soil_report),
        provenance: {
            let (precision, path) = kernel_of(model);
            Provenance::new("fem", stats.total).with_kernel(precision, path)
        },
    }
}

/// Each receiver's largest displacements (and velocities, when recorded).
fn receivers_json<'a>(fem: &'a FemCase, result: &PassageResult) -> Vec<ReceiverJson<'a>> {
    fem.run
        .receivers
        .iter()
        .zip(&result.histories)
        .enumerate()
        .map(|(i, ((name, r), h))| {
            let (down, up) = peaks(h);
            let velocity = result.velocities.get(i).map(|v| peaks(v));
            ReceiverJson {
                name,
                location: format!("{r:?}"),
                max_downward: down,
                max_upward: up,
                max_downward_velocity: velocity.map(|v| v.0),
                max_upward_velocity: velocity.map(|v| v.1),
            }
        })
        .collect()
}

/// The spectra's sampling and each receiver's spectral peaks.
fn spectra_json<'a>(fem: &'a FemCase, s: &ReceiverSpectra) -> SpectraJson<'a> {
    SpectraJson {
        file: "spectra.csv",
        samples: s.samples,
        interval: s.interval,
        frequency_step: s.frequency_step,
        nyquist: s.nyquist,
        max_frequency: s.frequencies.last().copied().unwrap_or(0.0),
        receivers: fem
            .run
            .receivers
            .iter()
            .enumerate()
            .map(|(i, (name, _))| {
                let d = s.peak(&s.displacement[i]);
                let v = s.velocity.get(i).and_then(|a| s.peak(a));
                SpectrumPeakJson {
                    name,
                    displacement_peak_frequency: d.map(|p| p.0),
                    displacement_peak: d.map(|p| p.1),
                    velocity_peak_frequency: v.map(|p| p.0),
                    velocity_peak: v.map(|p| p.1),
                }
            })
            .collect(),
    }
}

/// How the wheels load the rail: constant loads, or quarter cars with their contact forces.
fn vehicles_json(fem: &FemCase, result: &PassageResult) -> VehiclesJson {
    if fem.run.passage.vehicles.is_empty() {
        return VehiclesJson::Loads("moving constant loads");
    }
    VehiclesJson::QuarterCars {
        model: "quarter car per wheel with Hertz contact (eq. 6.17-6.18)",
        contact_force_min: result.contact.map(|(lo, _)| lo),
        contact_force_max: result.contact.map(|(_, hi)| hi),
        loss_of_contact: result.contact.map(|(lo, _)| lo <= 0.0),
    }
}

/// The equivalent-linear iteration's outcome and history; None for a linear soil.
fn equivalent_linear_json<'a>(
    fem: &FemCase,
    report: &'a SoilReport,
) -> Option<EquivalentLinearJson<'a>> {
    let (o, rows) = report.equivalent_linear.as_ref()?;
    let last = o.result.iterations.len();
    let settings = fem.run.equivalent_linear.map(|e| e.settings);
    Some(EquivalentLinearJson {
        mode: mode_name(o.mode),
        converged: o.result.converged,
        beyond_range: o.result.beyond_range.map(|l| l + 1),
        iterations: last,
        tolerance: settings.map_or(0.0, |s| s.tolerance),
        strain_ratio: settings.map_or(0.0, |s| s.strain_ratio),
        layers: rows.iter().filter(|r| r.iteration == last).collect(),
        history: rows,
    })
}

/// The element kernel of `model`: its precision ("single", "double") and code path.
pub(super) fn kernel_of(model: &TrackModel) -> (&'static str, &'static str) {
    let soil = model.track.soil();
    (soil.precision().name(), soil.kernel_path())
}

/// The stress points' peaks and the strains by layer; None when nothing was recorded.
fn soil_json(report: &SoilReport) -> Option<SoilJson<'_>> {
    let r = &report.record;
    if r.points.is_empty() && report.depth.is_empty() {
        return None;
    }
    let stress_points = r
        .points
        .iter()
        .map(|p| {
            let mut peaks = (0.0_f64, 0.0_f64, 0.0_f64);
            for e in &p.strains {
                let s = hooke(*e, p.moduli.0, p.moduli.1);
                peaks.0 = peaks.0.max(mean_stress_p(s));
                peaks.1 = peaks.1.max(deviator_q(s));
                peaks.2 = peaks.2.max(octahedral_shear_strain(*e));
            }
            StressPointJson {
                name: &p.name,
                position: p.position,
                element_centre: p.centre,
                max_p: peaks.0,
                max_q: peaks.1,
                max_octahedral_strain: peaks.2,
            }
        })
        .collect();
    let mut by_layer: Vec<LayerStrainJson> = Vec::new();
    for row in &report.depth {
        match by_layer.iter_mut().find(|l| l.layer == row.layer) {
            Some(l) => {
                l.under_rail = l.under_rail.max(row.under_rail);
                l.under_centre = l.under_centre.max(row.under_centre);
            }
            None => by_layer.push(LayerStrainJson {
                layer: row.layer.clone(),
                under_rail: row.under_rail,
                under_centre: row.under_centre,
            }),
        }
    }
    Some(SoilJson {
        stress_points,
        max_octahedral_strain_by_layer: by_layer,
    })
}

pub(super) fn report(case_path: &Path, case: &Case, run: &Run, out: &Path) -> String {
    let Run {
        fem,
        model,
        result,
        stats,
        gravity,
        soil: soil_report,
        spectra,
        partial,
        resumable,
    } = run;
    let soil = model.track.soil();
    let g = soil.grid();
    let [ex, ey, ez] = g.shape();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "critvel fem: {}",
        case.raw.title.as_deref().unwrap_or("3D finite-element run")
    );
    let _ = writeln!(
        s,
        "  train: {} at {:.2} m/s ({:.0} km/h), {:.3} s simulated",
        fem.train_label,
        fem.run.passage.speed,
        3.6 * fem.run.passage.speed,
        fem.run.passage.duration
    );
    let _ = writeln!(
        s,
        "  mesh: {ex} x {ey} x {ez} = {} hexahedra, {} nodes; layers: {}",
        model.elements,
        g.node_count(),
        fem.run.layer_names.join(", ")
    );
    let _ = writeln!(
        s,
        "  time step: soil {:.3e} s (stable {:.3e} s{}), rail {:.3e} s x {} substeps; {} steps",
        soil.time_step(),
        soil.stable_step(),
        resonance_note(model.track.resonance_time_step(), soil.stable_step()),
        model.track.rail().time_steps().1,
        model.track.substeps(),
        result.steps
    );
    let _ = writeln!(
        s,
        "  rail: largest deflection {:.3} mm at x = {:.1} m, largest rise {:.3} mm at x = {:.1} m",
        result.max_downward * 1e3,
        result.max_downward_x,
        result.max_upward * 1e3,
        result.max_upward_x
    );
    for (i, ((name, _), h)) in fem.run.receivers.iter().zip(&result.histories).enumerate() {
        let (down, up) = peaks(h);
        let velocity = result.velocities.get(i).map_or(String::new(), |v| {
            let (down, up) = peaks(v);
            format!(
                "; velocity down {:.3} mm/s, up {:.3} mm/s",
                down * 1e3,
                up * 1e3
            )
        });
        let spectrum = spectra
            .and_then(|sp| sp.peak(&sp.displacement[i]))
            .map_or(String::new(), |(f, _)| {
                format!("; displacement spectrum peaks at {f:.2} Hz")
            });
        let _ = writeln!(
            s,
            "  receiver {name}: down {:.3} mm, up {:.3} mm{velocity}{spectrum}",
            down * 1e3,
            up * 1e3
        );
    }
    if let Some((lo, hi)) = result.contact {
        let _ = writeln!(
            s,
            "  quarter cars: contact force {:.1} to {:.1} kN on the model{}",
            lo / 1e3,
            hi / 1e3,
            if lo <= 0.0 {
                " (a wheel lost contact)"
            } else {
                ""
            }
        );
    }
    if let Some(g) = gravity {
        let _ = writeln!(
            s,
            "  self-weight (gravity.vtr): rail settles {:.3} mm on average ({} CG iterations); the train's displacements above are relative to it",
            mean(&g.rail) * 1e3,
            g.iterations
        );
    }
    let e = &result.energy;
    let _ = writeln!(
        s,
        "  energy (half model): work by the loads {:.4e} J, stored at the end {:.4e} J, dissipated and radiated {:.4e} J",
        e.work,
        e.kinetic + e.strain,
        e.dissipated()
    );
    let memory = stats.peak_memory.map_or(String::new(), |b| {
        format!(", peak memory {:.0} MB", b as f64 / 1e6)
    });
    if let Some((o, rows)) = &soil_report.equivalent_linear {
        let last = o.result.iterations.len();
        let _ = writeln!(
            s,
            "  equivalent-linear soil ({} mode): {} after {last} runs",
            mode_name(o.mode),
            match (o.result.converged, o.result.beyond_range) {
                (true, _) => "converged".to_string(),
                (false, None) =>
                    "NOT converged (max_iterations reached; the last run's moduli are reported)"
                        .to_string(),
                (false, Some(l)) => format!(
                    "NOT converged (layer {}'s effective strain passed 1 %, beyond the equivalent-linear range; the last run's moduli are reported)",
                    l + 1
                ),
            }
        );
        for r in rows.iter().filter(|r| r.iteration == last) {
            let _ = writeln!(
                s,
                "    {}: G/G_max {:.3} ({:.3} to {:.3}), damping {:.3}, largest octahedral strain {:.3e}, change {:.1} %",
                r.layer,
                r.g_ratio,
                r.g_ratio_min,
                r.g_ratio_max,
                r.damping_ratio,
                r.max_octahedral_strain,
                100.0 * r.change
            );
            if r.resolved_frequency < fem.run.max_frequency {
                let _ = writeln!(
                    s,
                    "    warning: softened, {} is resolved only up to {:.1} Hz (fem.max_frequency = {} Hz): refine its elements for a result to that frequency",
                    r.layer, r.resolved_frequency, fem.run.max_frequency
                );
            }
        }
    }
    if let Some(soil) = soil_json(soil_report) {
        for p in &soil.stress_points {
            let _ = writeln!(
                s,
                "  stress point {}: largest dp {:.2} kPa, dq {:.2} kPa, octahedral strain {:.3e}",
                p.name,
                p.max_p / 1e3,
                p.max_q / 1e3,
                p.max_octahedral_strain
            );
        }
        for l in &soil.max_octahedral_strain_by_layer {
            let _ = writeln!(
                s,
                "  largest octahedral strain in {}: {:.3e} under the rail, {:.3e} under the centre",
                l.layer, l.under_rail, l.under_centre
            );
        }
    }
    let _ = writeln!(
        s,
        "  wall time {:.1} s (last run: set-up {:.1} s), {:.2e} element updates/s on {} threads{memory}",
        stats.total,
        stats.setup,
        updates_per_second(model, stats),
        rayon::current_num_threads()
    );
    if let Some(why) = partial {
        let _ = writeln!(
            s,
            "  PARTIAL: {why}: the outputs hold the run so far (summary.json: \"complete\": false)"
        );
        if *resumable {
            let _ = writeln!(
                s,
                "  continue it with: critvel fem {} --resume {}",
                case_path.display(),
                out.display()
            );
        }
    }
    let _ = writeln!(s, "  outputs in {}", out.display());
    s
}

/// The report's note on the railpads' resonance step where it is shorter than the stable step
/// (it then sets the soil's step, docs/fem.md "The rail's substeps"); empty otherwise.
fn resonance_note(resonance: f64, stable: f64) -> String {
    if resonance < stable {
        format!("; railpads' resonance {resonance:.3e} s")
    } else {
        String::new()
    }
}
