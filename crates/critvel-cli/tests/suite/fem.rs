//! `critvel fem`: the output contract and the physics on a small, fast 3D case (about a
//! second), and bad input (exit code 1, no panic, a message naming the key and the value).

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::*;
use serde_json::Value;

/// (common/fem_small.toml) examples/fem-quick.toml scaled down to run in about a second: 12 m of track, 6 m of half
/// width, soil 4.6 m deep, one bogie (two 180 kN axles) at 40 m/s for 0.15 s. Receivers are
/// sampled every 4 steps, the ground surface written every 50 steps and the volume at 0.1 s.
/// One layer's density is a TOML integer: the layer tables are read through a flattened
/// material table, which must still take integers for floats.
pub const SMALL: &str = include_str!("../common/fem_small.toml");

/// The small case's `[fem.sleepers] sides` line.
const SIDES: &str =
    "sides = \"bonded\"               # the thesis' one-section track: the values tests pin\n";

const DURATION: f64 = 0.15;
const RECORD_EVERY: u64 = 4;
const SURFACE_EVERY: u64 = 50;
const VOLUME_TIME: f64 = 0.1;
const LENGTH: f64 = 12.0;
const RAIL_ELEMENT: f64 = 0.15;

/// Writes `case` to `dir/case.toml` and runs `critvel fem` on it into `dir/out`.
fn fem_run(dir: &Path, case: &str, json: bool) -> (PathBuf, Output) {
    run_case("fem", dir, case, json)
}

#[test]
fn small_case_outputs_and_physics() {
    let (out, o) = fem_run(&scratch("fem-small"), SMALL, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    // --json: stdout is the summary JSON and nothing else.
    let text = stdout(&o);
    let v: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("stdout is not only JSON ({e}): {text}"));
    assert!(v.is_object(), "{text}");

    for file in [
        "receivers.csv",
        "envelope.csv",
        "summary.json",
        "rail_history.png",
        "rail_history.svg",
        "surface_contour.png",
        "surface_contour.svg",
        "surface.pvd",
        "volume_001.vtr",
    ] {
        let path = out.join(file);
        assert!(path.is_file(), "{file} missing");
        assert!(
            std::fs::metadata(&path).unwrap().len() > 0,
            "{file} is empty"
        );
    }
    assert!(!out.join("volume_002.vtr").exists(), "one volume time only");
    // summary.json on disk is what --json printed.
    let disk: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(disk, v);

    // Time stepping: a stable step, enough steps to cover the duration and no more.
    let dt = number(&v, "time_step");
    let stable = number(&v, "stable_time_step");
    assert!(dt > 0.0, "time_step {dt}");
    assert!(
        dt <= stable,
        "time_step {dt} above the stable step {stable}"
    );
    let steps = v["steps"].as_u64().expect("steps is an integer");
    assert!(
        steps as f64 * dt >= DURATION * (1.0 - 1e-12),
        "{steps} x {dt}"
    );
    assert!(((steps - 1) as f64) * dt < DURATION, "{steps} x {dt}");
    assert!(number(&v, "element_updates_per_second") > 0.0);

    let down = number(&v, "max_downward");
    assert!(down > 0.0, "max_downward {down}");
    // The magnitudes of this run are pinned in tests/suite/regression_fem_small.rs; here the
    // bounds that physics sets (below, against the rail on rigid ground).

    // Energy: the loads do work and, with damping and absorbing sides, the model loses some
    // of it: dissipated_and_radiated (work - kinetic - strain, so only its sign and size can
    // be checked here) is positive and less than the work. A scheme that created energy, or
    // damping and dashpots that were not applied, fails one side. The closed, undamped
    // variant (`closed_small_case_stores_the_work`) checks the balance itself.
    let e = &v["energy"];
    let work = number(e, "work_by_loads");
    let kinetic = number(e, "kinetic_at_end");
    let strain = number(e, "strain_at_end");
    let lost = number(e, "dissipated_and_radiated");
    assert!(work > 0.0, "work {work}");
    assert!(kinetic > 0.0 && strain > 0.0, "{e}");
    assert!(
        lost > 0.0 && lost < work,
        "dissipated {lost} of work {work}"
    );

    // receivers.csv: a sample at t = 0 and every RECORD_EVERY steps.
    let rows = csv_rows(
        &out.join("receivers.csv"),
        "time_s,rail_m,sleeper_m,ground_5m_m",
    );
    assert_eq!(rows.len() as u64, steps / RECORD_EVERY + 1);
    assert!(rows.iter().all(|r| r.len() == 4), "ragged receivers.csv");
    assert_eq!(rows[0], vec![0.0; 4], "the model starts at rest");
    for (n, r) in rows.iter().enumerate() {
        let t = n as f64 * RECORD_EVERY as f64 * dt;
        assert!((r[0] - t).abs() < 2e-6, "row {n}: time {} vs {t}", r[0]);
    }

    // summary.json receivers: in the case's order, peaks as in receivers.csv.
    let receivers = v["receivers"].as_array().expect("receivers is a list");
    let names: Vec<&str> = receivers
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["rail", "sleeper", "ground_5m"]);
    let peak = |i: usize| -> (f64, f64) {
        let r = &receivers[i];
        let (d, u) = (number(r, "max_downward"), number(r, "max_upward"));
        let col_d = rows.iter().map(|row| row[i + 1]).fold(0.0, f64::max);
        let col_u = rows.iter().map(|row| -row[i + 1]).fold(0.0, f64::max);
        assert!(close(d, col_d, 1e-5), "{}: {d} vs csv {col_d}", names[i]);
        assert!(close(u, col_u, 1e-5), "{}: {u} vs csv {col_u}", names[i]);
        (d, u)
    };
    let (rail, _) = peak(0);
    let (sleeper, _) = peak(1);
    let (ground_down, ground_up) = peak(2);

    // Against the rail on the same railpads on rigid ground: a Winkler beam of k = k_p / s
    // (150 MN/m every 0.6 m), both axles superposed, P beta / (2 k) sum eta(beta x)
    // (0.315 mm; its critical speed, 1160 m/s, makes 40 m/s quasi-static). The ground in
    // series only softens the support, so the rail deflects more (measured 1.36 mm); and the
    // railpads' compression, rail minus sleeper, is at most that beam's: on softer support
    // the rail spreads a wheel over more pads (beta falls), so the most loaded pad carries
    // less (measured 0.245 mm). The 10 % margin on the upper bound is for the discrete pads
    // (beta s = 1.06: a point between pads peaks a few per cent above the continuous bed).
    let (ei, k): (f64, f64) = (6.45e6, 150e6 / 0.6);
    let beta = (k / (4.0 * ei)).powf(0.25);
    let eta = |x: f64| (-beta * x).exp() * ((beta * x).cos() + (beta * x).sin());
    let rigid = 90e3 * beta / (2.0 * k) * (1.0 + eta(2.7));
    eprintln!(
        "rail {rail:.4e} m, sleeper {sleeper:.4e} m, pads {:.4e} m; rigid ground {rigid:.4e} m",
        rail - sleeper
    );
    assert!(sleeper > 0.0, "sleeper peak {sleeper}");
    assert!(
        rail > rigid,
        "rail peak {rail} m below the rigid-ground {rigid} m"
    );
    assert!(
        rail > sleeper && rail - sleeper < 1.1 * rigid,
        "rail peak {rail} m vs sleeper peak {sleeper} m: pads {} m, rigid ground {rigid} m",
        rail - sleeper
    );
    // The rail's peak at mid-length is within the rail's envelope.
    assert!(
        rail <= down * (1.0 + 1e-5),
        "rail receiver {rail} > max_downward {down}"
    );
    // The ground 5 m from the track centre moves (its value is pinned in
    // tests/suite/regression_fem_small.rs).
    let ground = ground_down.max(ground_up);
    assert!(
        ground > 0.0 && ground < rail,
        "ground {ground} m, rail {rail} m"
    );

    // envelope.csv: every rail node, its largest deflection at least max_downward.
    let envelope = csv_rows(&out.join("envelope.csv"), "x_m,max_downward_m,max_upward_m");
    let nodes = (LENGTH / RAIL_ELEMENT).round() as usize + 1;
    assert_eq!(envelope.len(), nodes);
    for (i, r) in envelope.iter().enumerate() {
        assert!((r[0] - i as f64 * RAIL_ELEMENT).abs() < 1e-3, "{r:?}");
        assert!(r[1] >= 0.0 && r[2] >= 0.0, "{r:?}");
    }
    let env_max = envelope.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!(env_max >= down * (1.0 - 1e-5), "{env_max} vs {down}");
    let x = number(&v, "max_downward_x");
    let at = envelope
        .iter()
        .find(|r| (r[0] - x).abs() < 1e-3)
        .unwrap_or_else(|| panic!("max_downward_x {x} is not a rail node"));
    assert!(close(at[1], down, 1e-5), "{at:?} vs {down}");

    // The surface series: steps 0, 50, 100, ... each a file, all in surface.pvd.
    let series = v["surface_snapshots"].as_array().expect("a list");
    assert_eq!(series.len() as u64, steps / SURFACE_EVERY + 1);
    let pvd = std::fs::read_to_string(out.join("surface.pvd")).unwrap();
    for (n, s) in series.iter().enumerate() {
        let file = s["file"].as_str().unwrap();
        let t = number(s, "time");
        assert!(
            (t - (n as u64 * SURFACE_EVERY) as f64 * dt).abs() < 1e-9,
            "{s}"
        );
        assert!(out.join(file).is_file(), "{file} missing");
        assert!(pvd.contains(file), "{file} not in surface.pvd");
    }
    let files = std::fs::read_dir(out.join("surface")).unwrap().count();
    assert_eq!(files, series.len(), "files in surface/");

    // Each surface snapshot: a plane of the mesh's nodes, at rest at t = 0, the settlement the
    // vertical displacement (written z up), the track bed's top at depth 0.
    let mesh = &v["mesh"];
    let shape =
        ["elements_x", "elements_y", "elements_z"].map(|k| mesh[k].as_u64().unwrap() as usize);
    let [ex, ey, ez] = shape;
    let plane = (ex + 1) * (ey + 1);
    for (n, s) in series.iter().enumerate() {
        let surface = Vtr::read(&out.join(s["file"].as_str().unwrap()));
        assert_eq!(surface.extent, [ex, ey, 0]);
        surface.check_axes(LENGTH, 6.0, [0.0, 0.0]);
        let u = surface.array("PointData", "displacement", 3, plane);
        let settlement = surface.array("PointData", "settlement", 1, plane);
        for (d, u) in settlement.iter().zip(u.chunks(3)) {
            assert_eq!(*d, -u[2], "settlement = -u_z in VTK's frame");
        }
        assert!(surface
            .array("PointData", "surface_depth", 1, plane)
            .iter()
            .all(|&d| d == 0.0));
        let largest = settlement.iter().copied().fold(0.0, f64::max);
        if n == 0 {
            assert!(u.iter().all(|&c| c == 0.0), "at rest at t = 0");
        } else if n == series.len() - 1 {
            assert!(
                largest > 0.0 && largest < down,
                "{largest} vs the rail's {down}"
            );
        }
    }

    // The volume snapshot: at the step nearest 0.1 s.
    let volumes = v["volume_snapshots"].as_array().expect("a list");
    assert_eq!(volumes.len(), 1, "{volumes:?}");
    assert_eq!(volumes[0]["file"], "volume_001.vtr");
    let t = number(&volumes[0], "time");
    assert!((t - VOLUME_TIME).abs() <= 0.5 * dt + 1e-12, "volume at {t}");
    // The whole grid, z up (from -4.6 m to the surface), its planes deepest first.
    let volume = Vtr::read(&out.join("volume_001.vtr"));
    assert_eq!(volume.extent, shape);
    volume.check_axes(LENGTH, 6.0, [-4.6, 0.0]);
    let nodes = plane * (ez + 1);
    assert_eq!(nodes as f64, number(mesh, "nodes"));
    let u = volume.array("PointData", "displacement", 3, nodes);
    let velocity = volume.array("PointData", "velocity", 3, nodes);
    assert!(u.iter().chain(velocity).all(|c| c.is_finite()));
    // The base is fixed (VTK plane 0); the soil moves less than the rail does at its most.
    assert!(u[..3 * plane].iter().all(|&c| c == 0.0), "fixed base");
    let soil_down = u.chunks(3).map(|c| -c[2]).fold(0.0, f64::max);
    assert!(
        soil_down > 0.0 && soil_down < down,
        "{soil_down} vs the rail's {down}"
    );
    assert!(velocity.iter().any(|&c| c != 0.0));
    // Materials by element layer (deepest first): the stiff clay (2) at the bottom, the ballast
    // (0) on top, with the sleepers (3, after the layers) in its top element layer.
    let layer = ex * ey;
    let material = volume.array("CellData", "material", 1, layer * ez);
    let top = &material[material.len() - layer..];
    assert!(material[..layer].iter().all(|&m| m == 2.0), "bottom layer");
    assert!(material[material.len() - 2 * layer..material.len() - layer]
        .iter()
        .all(|&m| m == 0.0));
    assert!(
        top.contains(&0.0) && top.contains(&3.0),
        "ballast and sleepers"
    );
    assert!(top.iter().all(|&m| m == 0.0 || m == 3.0), "top layer");
}

/// A VTK rectilinear grid (.vtr) as `critvel fem` writes it (raw appended Float64 arrays, UInt64
/// byte counts), read back: its extent and its arrays (section, name, components, values).
struct Vtr {
    extent: [usize; 3],
    arrays: Vec<(String, String, usize, Vec<f64>)>,
}

impl Vtr {
    fn read(path: &Path) -> Self {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let open = b"<AppendedData encoding=\"raw\">";
        let at = bytes
            .windows(open.len())
            .position(|w| w == open)
            .expect("no AppendedData");
        let marker = at + bytes[at..].iter().position(|&b| b == b'_').unwrap();
        let header = std::str::from_utf8(&bytes[..marker]).unwrap();
        assert!(
            header.contains("<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"),
            "{header}"
        );
        let attr = |tag: &str, name: &str| -> String {
            let key = format!(" {name}=\"");
            let start = tag
                .find(&key)
                .unwrap_or_else(|| panic!("no {name} in {tag}"))
                + key.len();
            tag[start..start + tag[start..].find('"').unwrap()].to_string()
        };
        let whole = attr(header, "WholeExtent");
        assert_eq!(attr(header, "Extent"), whole, "one piece");
        let e: Vec<usize> = whole.split(' ').map(|x| x.parse().unwrap()).collect();
        assert_eq!([e[0], e[2], e[4]], [0, 0, 0], "{whole}");
        let block = &bytes[marker + 1..];
        assert!(block.ends_with(b"\n  </AppendedData>\n</VTKFile>\n"));
        let mut arrays = Vec::new();
        let mut section = "";
        for line in header.lines().map(str::trim) {
            if let Some(tag) = line.strip_prefix("<DataArray") {
                assert_eq!(attr(tag, "type"), "Float64");
                let offset: usize = attr(tag, "offset").parse().unwrap();
                let count = u64::from_le_bytes(block[offset..offset + 8].try_into().unwrap());
                let values = block[offset + 8..offset + 8 + count as usize]
                    .chunks_exact(8)
                    .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                    .collect();
                let components = attr(tag, "NumberOfComponents").parse().unwrap();
                arrays.push((section.to_string(), attr(tag, "Name"), components, values));
            } else if let Some(name) = line.strip_prefix('<').and_then(|l| l.strip_suffix('>')) {
                section = name;
            }
        }
        Self {
            extent: [e[1], e[3], e[5]],
            arrays,
        }
    }

    /// The values of the array `name` of `section`, checked to hold `components` values for
    /// each of `count` points or cells.
    fn array(&self, section: &str, name: &str, components: usize, count: usize) -> &[f64] {
        let (_, _, c, values) = self
            .arrays
            .iter()
            .find(|a| a.0 == section && a.1 == name)
            .unwrap_or_else(|| panic!("no {section} array {name}"));
        assert_eq!(
            (*c, values.len()),
            (components, components * count),
            "{name}"
        );
        values
    }

    /// The coordinates: x from 0 to `length`, y from 0 to `width`, z from `z[0]` to `z[1]`,
    /// each increasing, one more than the extent's cells.
    fn check_axes(&self, length: f64, width: f64, z: [f64; 2]) {
        let axes = [("x", [0.0, length]), ("y", [0.0, width]), ("z", z)];
        for ((name, [first, last]), n) in axes.into_iter().zip(self.extent) {
            let c = self.array("Coordinates", name, 1, n + 1);
            assert!(c.windows(2).all(|w| w[1] > w[0]), "{name} increases");
            assert!(
                (c[0] - first).abs() < 1e-9 && (c[n] - last).abs() < 1e-9,
                "{name}: {c:?}"
            );
        }
        assert!(
            self.array("Coordinates", "z", 1, self.extent[2] + 1)[self.extent[2]]
                .is_sign_positive()
        );
    }
}

/// The small case closed and undamped (fixed sides, no damping in the layers or the
/// railpads): the work of the loads must be stored as kinetic and strain energy at the end.
/// `dissipated_and_radiated` is their difference, so here it is the balance's error: within
/// 1 % of the work, the core's limit for the same check (tests/suite/fem_passage.rs: the work is
/// summed with the velocity half a step early; measured 0.09 % here, 0.2 % there).
#[test]
fn closed_small_case_stores_the_work() {
    let closed = edit(
        &edit(
            &SMALL.replace("damping = 0.04\n", ""),
            "stiffness_damping = \"shear\"",
            "sides = \"fixed\"",
        ),
        "damping = 20e3",
        "damping = 0.0",
    );
    assert!(!closed.contains("0.04"), "every layer undamped");
    let (_, o) = fem_run(&scratch("fem-closed"), &closed, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let e = &v["energy"];
    let work = number(e, "work_by_loads");
    let lost = number(e, "dissipated_and_radiated");
    eprintln!("closed: work {work:.5e} J, not stored {lost:.3e} J");
    assert!(work > 0.0, "{e}");
    assert!((lost / work).abs() < 0.01, "{e}");
}

/// The small case as a bare rail on single ballast-top nodes of a 0.125 m mesh (1.76 kg each),
/// pads of 400 MN/m and `damping` N s/m: a pad oscillator that the soil's own step would turn
/// by 2.5 rad per step.
fn bare_rail_on_a_fine_mesh(damping: &str) -> String {
    let mut case = SMALL.to_string();
    let sleepers = case.find("[fem.sleepers]").unwrap();
    let receivers = case[sleepers..].find("[[fem.receivers]]").unwrap() + sleepers;
    case.replace_range(sleepers..receivers, "");
    for (from, to) in [
        ("x_element = 0.3", "x_element = 0.125"),
        ("y_element = 0.25", "y_element = 0.125"),
        ("element_size = 0.3", "element_size = 0.125"),
        ("element_length = 0.15", "element_length = 0.125"),
        ("stiffness = 150e6", "stiffness = 400e6"),
        ("damping = 20e3", damping),
        ("spacing = 0.6", "spacing = 0.625"),
        ("first = 0.45", "first = 0.375"),
    ] {
        case = edit(&case, from, to);
    }
    case
}

/// A bare rail on single nodes of a fine mesh: the railpads' multi-rate resonance. Before,
/// the run went on at the soil's stable step and became unstable (undamped pads) or ran
/// slightly out of balance (lightly damped ones). Now the soil's step is lowered to the
/// railpads' resonance step (docs/fem.md "The rail's substeps") and the run closes its
/// energy balance; undamped pads there are refused beforehand with the damping they need.
#[test]
fn railpads_on_single_nodes_lower_the_soil_step_or_are_refused() {
    expect_error(
        &bare_rail_on_a_fine_mesh("damping = 0.0"),
        &["railpads.damping = 0", "5 % of critical", "resonate"],
    );
    let (_, o) = fem_run(
        &scratch("fem-bare-rail"),
        &bare_rail_on_a_fine_mesh("damping = 2.7e3"),
        true,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let (step, stable, resonance) = (
        number(&v, "time_step"),
        number(&v, "stable_time_step"),
        number(&v, "resonance_time_step"),
    );
    eprintln!("soil step {step:.4e} s, stable {stable:.4e} s, resonance {resonance:.4e} s");
    assert!(resonance < 0.8 * stable, "{resonance} vs {stable}");
    assert!(
        (step - 0.9 * resonance).abs() < 1e-9 * step,
        "{step} vs {resonance}"
    );
    let e = &v["energy"];
    let (work, lost) = (
        number(e, "work_by_loads"),
        number(e, "dissipated_and_radiated"),
    );
    assert!(work > 0.0 && lost > 0.0 && lost < work, "{e}");
}

// ---------------------------------------------------------------------------------------------
// Bad input.

/// `case_text` fails with exit code 1, no panic, nothing on stdout and every needle in the
/// message, and writes no summary.
fn expect_error(case_text: &str, needles: &[&str]) {
    let dir = scratch(&format!("fem-bad-{:x}", fxhash(case_text)));
    let (out, o) = fem_run(&dir, case_text, false);
    assert_input_error(&o, needles);
    assert!(!out.join("summary.json").exists());
}

#[test]
fn element_size_too_coarse_for_the_shear_wavelength() {
    expect_error(
        &edit(SMALL, "element_size = 0.6", "element_size = 2.0"),
        &[
            "fem.layers[2].element_size = 2",
            "soft clay",
            "max_frequency",
        ],
    );
}

#[test]
fn time_step_above_the_stable_step() {
    expect_error(
        &edit(
            SMALL,
            "duration = 0.15\n",
            "duration = 0.15\ntime_step = 1.0\n",
        ),
        &["time_step = 1", "stable step"],
    );
}

/// The small case with both clays at 100 kPa (resolved at `max_frequency` = 0.5 Hz) under two
/// 10 MN axles, the largest loads the input ranges take, for 0.4 s: a valid case whose rail
/// runs past the 1 m divergence bound of the time loop (at about 0.23 s).
fn overloaded_on_mud() -> String {
    let case = edit(
        SMALL,
        "load = 180e3 }, { position = 2.7, load = 180e3",
        "load = 1e7 }, { position = 2.7, load = 1e7",
    );
    let case = edit(&case, "youngs_modulus = 20e6", "youngs_modulus = 1e5");
    let case = edit(&case, "youngs_modulus = 80e6", "youngs_modulus = 1e5");
    let case = edit(&case, "duration = 0.15", "duration = 0.4");
    edit(
        &case,
        "speed = 40.0\n",
        "speed = 40.0\nmax_frequency = 0.5\n",
    )
}

/// A run that diverges in the time loop is a numerical failure: exit code 4 (not 1, bad
/// input), the message of the divergence, no panic and no outputs.
#[test]
fn a_diverged_run_is_a_numerical_failure_with_exit_code_4() {
    let dir = scratch("fem-diverged");
    let (out, o) = fem_run(&dir, &overloaded_on_mud(), false);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert!(
        err.contains("became unstable") && err.contains("the rail deflection reached"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "a failed run writes no output folder");
}

#[test]
fn receiver_outside_the_mesh() {
    expect_error(
        &edit(SMALL, "x = 6.0\ny = 5.0", "x = 1000.0\ny = 5.0"),
        &["receivers.ground_5m.x = 1000", "outside"],
    );
    expect_error(
        &edit(
            SMALL,
            "kind = \"rail\"\nx = 6.0",
            "kind = \"rail\"\nx = -1.0",
        ),
        &["fem.receivers[1].x = -1", "0 to 1e5 m"],
    );
    // With free-sided sleepers the ballast above their base is left out: the surface point
    // 5 m from the track centre is then in void, and a receiver there would read held nodes.
    expect_error(
        &edit(SMALL, SIDES, ""),
        &["receivers.ground_5m.z = 0", "lies in void"],
    );
}

#[test]
fn overlapping_regions() {
    let regions = "[[fem.regions]]\nname = \"left bank\"\nmin = [0.0, 3.0, 0.0]\n\
        max = [6.0, 6.0, 0.6]\nvoid = true\n\n\
        [[fem.regions]]\nname = \"right bank\"\nmin = [4.5, 3.0, 0.0]\n\
        max = [12.0, 6.0, 0.6]\nyoungs_modulus = 50e6\npoisson_ratio = 0.3\n\
        density = 1800.0\n\n[fem.rail]";
    expect_error(
        &edit(SMALL, "[fem.rail]", regions),
        &["regions", "\"right bank\" overlaps region \"left bank\""],
    );
}

#[test]
fn train_longer_than_the_track_without_a_lead_in() {
    let long = edit(
        SMALL,
        "{ position = 2.7, load = 180e3 }]",
        "{ position = 2.7, load = 180e3 }, { position = 17.7, load = 180e3 }]",
    );
    expect_error(
        &edit(&long, "lead_in = 2.0", "lead_in = 0.0"),
        &["lead_in = 0", "longer than the model"],
    );
}

#[test]
fn bad_layer_materials() {
    expect_error(
        &edit(SMALL, "youngs_modulus = 20e6", "youngs_modulus = -20e6"),
        &["fem.layers[2]", "youngs_modulus = -20000000"],
    );
    expect_error(
        &edit(SMALL, "poisson_ratio = 0.45", "poisson_ratio = 0.5"),
        &["fem.layers[2]", "poisson_ratio = 0.5"],
    );
    expect_error(
        &edit(SMALL, "thickness = 2.0", "thickness = 0.0"),
        &["fem.layers[2].thickness = 0"],
    );
}

#[test]
fn nan_speed() {
    expect_error(
        &edit(SMALL, "speed = 40.0", "speed = nan"),
        &["fem.speed = NaN"],
    );
}

#[test]
fn unknown_key_in_fem() {
    expect_error(
        &edit(SMALL, "speed = 40.0\n", "speed = 40.0\nsped = 3\n"),
        &["unknown field `sped`", "sped = 3"],
    );
}

/// The layer and region tables flatten the material keys into themselves (serde's
/// `flatten` with `deny_unknown_fields`): an unknown or misspelt key must still be rejected.
#[test]
fn unknown_key_in_a_layer_or_a_region() {
    expect_error(
        &edit(
            SMALL,
            "name = \"soft clay\"\n",
            "name = \"soft clay\"\ncolour = \"red\"\n",
        ),
        &["unknown field `colour`"],
    );
    expect_error(
        &edit(
            SMALL,
            "youngs_modulus = 20e6",
            "youngs_modulos = 20e6\nyoungs_modulus = 20e6",
        ),
        &["unknown field `youngs_modulos`"],
    );
    let region = "[[fem.regions]]\nname = \"bank\"\nmin = [0.0, 3.0, 0.0]\n\
        max = [12.0, 6.0, 0.6]\nyoungs_modulus = 50e6\npoisson_ratio = 0.3\n\
        density = 1800.0\ncolour = 1\n\n[fem.rail]";
    expect_error(
        &edit(SMALL, "[fem.rail]", region),
        &["unknown field `colour`"],
    );
}

#[test]
fn no_layers() {
    let start = SMALL.find("[[fem.layers]]").unwrap();
    let end = SMALL.find("[fem.rail]").unwrap();
    let without = format!("{}{}", &SMALL[..start], &SMALL[end..]);
    expect_error(&without, &["missing field `layers`"]);
    expect_error(
        &edit(&without, "[fem.mesh]", "layers = []\n\n[fem.mesh]"),
        &["fem.layers is empty"],
    );
}

#[test]
fn missing_train() {
    expect_error(
        &edit(
            SMALL,
            "[train]\naxles = [{ position = 0.0, load = 180e3 }, { position = 2.7, load = 180e3 }]\n",
            "",
        ),
        &["[train]"],
    );
}

#[test]
fn sleepers_holding_no_element_centre() {
    // Sleepers 0.2 m wide centred on the nodes at 0.6, 1.2, ... m hold none of the centres
    // of the 0.3 m elements (0.45, 0.75, ... m).
    let case = edit(SMALL, "first = 0.45", "first = 0.6");
    expect_error(
        &edit(&case, "width = 0.3", "width = 0.2"),
        &["sleepers.width = 0.2", "no element centre"],
    );
}

#[test]
fn unknown_precision() {
    expect_error(
        &edit(
            SMALL,
            "stiffness_damping = \"shear\"",
            "stiffness_damping = \"shear\"\nprecision = \"half\"",
        ),
        &["fem.precision = \"half\"", "\"double\" or \"single\""],
    );
}

#[test]
fn unknown_stiffness_damping_or_base() {
    expect_error(
        &edit(
            SMALL,
            "stiffness_damping = \"shear\"",
            "stiffness_damping = \"foo\"",
        ),
        &["fem.stiffness_damping = \"foo\"", "\"full\" or \"shear\""],
    );
    expect_error(
        &edit(SMALL, "stiffness_damping = \"shear\"", "base = \"foo\""),
        &["fem.base = \"foo\"", "\"fixed\" or \"absorbing\""],
    );
}

#[test]
fn gravity_preload_writes_the_self_weight_state() {
    // The small case with `gravity = true` and quarter cars: the self-weight state is solved
    // and written (gravity.vtr) and the rail settles under it by a plausible amount (the exact
    // check of the self-weight solution is the oedometer column of the core's fem_static
    // tests).
    let case = edit(
        SMALL,
        "record_every = 4",
        "record_every = 4\ngravity = true",
    );
    let case = edit(
        &case,
        "[fem.mesh]",
        "[fem.vehicles]\npreset = \"alfa-pendular\"\n\n[fem.mesh]",
    );
    let (out, o) = fem_run(&scratch("fem-gravity"), &case, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let g = &v["self_weight"];
    assert_eq!(g["file"], "gravity.vtr");
    let gravity = Vtr::read(&out.join("gravity.vtr"));
    let shape =
        ["elements_x", "elements_y", "elements_z"].map(|k| v["mesh"][k].as_u64().unwrap() as usize);
    assert_eq!(gravity.extent, shape);
    let nodes = number(&v["mesh"], "nodes") as usize;
    let u = gravity.array("PointData", "displacement", 3, nodes);
    assert!(
        gravity.arrays.iter().all(|a| a.1 != "velocity"),
        "a static state"
    );
    // Its largest settlement is the summary's (written z up: -u_z).
    let largest = u.chunks(3).map(|c| -c[2]).fold(0.0, f64::max);
    assert_eq!(largest, number(g, "largest_settlement"));
    // Bounds by closed forms of a soil column under its own weight (the small case's layers:
    // thickness m, E Pa, nu, rho kg/m3): laterally confined (oedometer, int sigma_v / M dz,
    // the stiffest lateral condition) and laterally free (int sigma_v / E dz, the softest),
    // plus the sleepers' and rail's weight (310 kg/m over the 2.5 m sleepers, 1.2 kPa) on the
    // whole column. The model's column (a bonded base, a symmetry plane, free far sides) lies
    // between (1.15 and 4.32 mm; 2.25 mm measured); 5 % margins for the discretisation.
    let layers = [
        (0.6, 130e6, 0.3, 1800.0),
        (2.0, 20e6, 0.45, 1600.0),
        (2.0, 80e6, 0.45, 1900.0),
    ];
    let (mut top, mut confined, mut free) = (1.2e3, 0.0, 0.0);
    for (h, e, nu, rho) in layers {
        let mean = top + 0.5 * rho * 9.81 * h; // the mean vertical stress over the layer
        let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
        confined += mean * h / m;
        free += mean * h / e;
        top += rho * 9.81 * h;
    }
    let settlement = number(g, "rail_settlement_mean");
    assert!(
        settlement > 0.95 * confined && settlement < 1.05 * free,
        "rail settlement under self-weight {settlement}: between {confined} and {free}"
    );
    assert!(number(g, "iterations") > 0.0 && number(g, "residual") < 1e-6);
    // Quarter cars: contact forces reported, no loss of contact on a smooth rail.
    let veh = &v["vehicles"];
    assert_eq!(veh["loss_of_contact"], Value::Bool(false), "{veh}");
    assert!(number(veh, "contact_force_min") > 0.5 * 90e3, "{veh}");
}

#[test]
fn element_size_along_the_track_must_divide_the_length() {
    expect_error(
        &edit(SMALL, "x_element = 0.3", "x_element = 0.35"),
        &["fem.mesh.x_element = 0.35", "whole elements"],
    );
}

/// Every shipped `critvel fem` example builds its model and takes its first steps (the runs
/// themselves take seconds to minutes: docs/performance.md).
#[test]
fn every_fem_example_builds_and_starts() {
    let dir = repo_root().join("examples");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        if path.extension().is_none_or(|e| e != "toml") || !text.contains("\n[fem]") {
            continue;
        }
        // A few steps: no duration, snapshot or contour time of the full run; a list of
        // speeds cut to its first (each speed is a run of its own).
        let mut table = String::new();
        let short: String = text
            .lines()
            .filter(|l| {
                !["duration", "volume_times", "contour_time"]
                    .iter()
                    .any(|k| l.starts_with(k))
            })
            .map(|l| {
                if l.starts_with('[') {
                    table = l.split('#').next().unwrap().trim().to_string();
                }
                if l == "[fem]" {
                    "[fem]\nduration = 0.001\n".to_string()
                } else if table == "[fem]" && l.starts_with("speeds") {
                    let first = l.split(['[', ',']).nth(1).unwrap().trim();
                    format!("speed = {first}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let (out, o) = fem_run(&scratch(&format!("fem-example-{name}")), &short, true);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert!(number(&v, "steps") >= 1.0, "{name}");
        assert!(
            number(&v, "time_step") <= number(&v, "stable_time_step"),
            "{name}"
        );
        assert!(out.join("summary.json").is_file());
        checked += 1;
    }
    assert!(checked >= 5, "{checked} fem examples found");
}

#[test]
fn flexible_sleepers_run_and_load_the_ground_more_softly() {
    // The same small case with flexible sleepers (the semi-analytical model's uniform strip,
    // no stiffness, resting on the ballast top) instead of rigid ones bonded in the ballast:
    // the run works, the sleeper receiver reads the footprint's mean, and the track is softer
    // (a bonded rigid inclusion spreads the load; docs/validation.md measures 15-30 % on the
    // Ledsgård ground).
    let flexible = edit(
        &edit(
            SMALL,
            "[fem.sleepers]\nwidth = 0.3\nhalf_length = 1.25\nheight = 0.3\n",
            "[fem.sleepers]\nkind = \"flexible\"\nwidth = 0.3\nhalf_length = 1.25\n",
        ),
        SIDES,
        "",
    );
    let peak = |case: &str, name: &str| {
        let (_, o) = fem_run(&scratch(name), case, true);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
        let receivers = v["receivers"].as_array().unwrap().clone();
        let get = |r: &str| {
            receivers
                .iter()
                .find(|x| x["name"] == r)
                .map(|x| number(x, "max_downward"))
                .unwrap()
        };
        (get("rail"), get("sleeper"))
    };
    let (rail_rigid, sleeper_rigid) = peak(SMALL, "fem-sleepers-embedded");
    let (rail_flex, sleeper_flex) = peak(&flexible, "fem-sleepers-flexible");
    eprintln!(
        "rail {rail_rigid:.4e} / {rail_flex:.4e} m, sleeper {sleeper_rigid:.4e} / {sleeper_flex:.4e} m (embedded / flexible)"
    );
    assert!(
        sleeper_flex > 0.0 && sleeper_flex < rail_flex,
        "{sleeper_flex} {rail_flex}"
    );
    assert!(rail_flex > 1.05 * rail_rigid, "{rail_flex} vs {rail_rigid}");
}

#[test]
fn sleeper_kind_and_height_are_checked() {
    expect_error(
        &edit(
            SMALL,
            "[fem.sleepers]\n",
            "[fem.sleepers]\nkind = \"soft\"\n",
        ),
        &[
            "fem.sleepers.kind = \"soft\"",
            "\"embedded\" or \"flexible\"",
        ],
    );
    expect_error(
        &edit(
            SMALL,
            "[fem.sleepers]\n",
            "[fem.sleepers]\nkind = \"flexible\"\n",
        ),
        &["fem.sleepers.height = 0.3", "flexible sleepers"],
    );
    expect_error(
        &edit(SMALL, "height = 0.3\n", ""),
        &["fem.sleepers.height is missing"],
    );
    // A flexible sleeper has no sides, and `sides` takes two words.
    let flexible = edit(
        &edit(
            SMALL,
            "[fem.sleepers]\n",
            "[fem.sleepers]\nkind = \"flexible\"\n",
        ),
        "height = 0.3\n",
        "",
    );
    expect_error(
        &flexible,
        &["fem.sleepers.sides", "is for embedded sleepers"],
    );
    expect_error(
        &edit(SMALL, SIDES, "sides = \"loose\"\n"),
        &["fem.sleepers.sides = \"loose\"", "\"free\" or \"bonded\""],
    );
    // A flexible sleeper centred on x = 0 would hang over the model's end.
    let flexible = edit(&flexible, SIDES, "");
    expect_error(
        &edit(&flexible, "first = 0.45", "first = 0.0"),
        &["railpads.first = 0", "crosses the model's end"],
    );
}
