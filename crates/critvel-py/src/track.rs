//! The tracks of the dispersion method and the moving-load methods: `BallastedTrack`
//! (thesis eq. 4.1), `SlabTrack` (eq. 4.2) and `BeamTrack` (a bare rail beam). Each takes the
//! keys of a case file's `[track]` table as keyword arguments, with its defaults, and is
//! validated by the same rules (`critvel_case::track`), so that errors read as the
//! command line's, the class in place of the table (`BallastedTrack: rail_mass = -1: must be
//! a finite number > 0`).

use critvel_case::{track as case_track, SlabLayerEntry, TrackSection};
use critvel_core::physics::track::Track;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::{errors, Reduced};

/// A validated track and the keys it was given.
#[derive(Clone)]
pub struct TrackData {
    kind: &'static str,
    /// The numeric keys given, in declaration order.
    keys: Vec<(&'static str, f64)>,
    /// `slab_layers` of a slab track: (height m, Young's modulus Pa, density kg/m3).
    slab_layers: Option<Vec<(f64, f64, f64)>>,
    pub track: Track,
}

impl TrackData {
    /// The track of `kind` from its keys, validated as a case file's `[track]`; errors name
    /// the table `class` (`BallastedTrack.slab_height is missing ...`).
    fn new(
        class: &str,
        kind: &'static str,
        keys: &[(&'static str, Option<f64>)],
        slab_layers: Option<Vec<(f64, f64, f64)>>,
    ) -> PyResult<Self> {
        let mut section = TrackSection {
            kind: kind.to_string(),
            ..Default::default()
        };
        let given: Vec<(&'static str, f64)> =
            keys.iter().filter_map(|&(k, v)| Some((k, v?))).collect();
        for &(key, value) in &given {
            section.set(key, value).map_err(errors::input)?;
        }
        section.slab_layers = slab_layers.as_ref().map(|layers| {
            layers
                .iter()
                .map(|&(height, youngs_modulus, density)| SlabLayerEntry {
                    height,
                    youngs_modulus,
                    density,
                })
                .collect()
        });
        let track = case_track(class, &section).map_err(|e| errors::in_table(&e, class))?;
        Ok(Self {
            kind,
            keys: given,
            slab_layers,
            track,
        })
    }

    /// The keys as keyword arguments of the class.
    fn kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.keys {
            d.set_item(k, v)?;
        }
        if let Some(layers) = &self.slab_layers {
            d.set_item("slab_layers", layers.clone())?;
        }
        Ok(d)
    }

    fn repr(&self, class: &str) -> String {
        let mut args: Vec<String> = self
            .keys
            .iter()
            .map(|(k, v)| format!("{k}={v:?}"))
            .collect();
        if let Some(layers) = &self.slab_layers {
            args.push(format!("slab_layers={layers:?}"));
        }
        format!("{class}({})", args.join(", "))
    }

    /// `(functools.partial(cls, **keys), ())`: pickles (for Dask workers) by the keys.
    fn reduce<'py>(&self, cls: Bound<'py, PyAny>) -> PyResult<Reduced<'py>> {
        let py = cls.py();
        let partial = py
            .import("functools")?
            .getattr("partial")?
            .call((cls,), Some(&self.kwargs(py)?))?;
        Ok((partial, PyTuple::empty(py)))
    }

    /// Phase velocities (m/s) of the track's dispersion branches at `frequencies` (Hz):
    /// `branches x frequencies`, NaN in a stop band.
    fn phase_velocities<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
    ) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = (0..self.track.branch_count())
            .map(|b| {
                frequencies
                    .iter()
                    .map(|&f| self.track.phase_velocities(f)[b].unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows of equal length")
    }
}

/// The keys of thesis Table 4.1 shared by its two tracks: the UIC60 rails (both), the railpads,
/// the track half-width b.
const TABLE_4_1_RAIL: [(&str, f64); 5] = [
    ("rail_bending_stiffness", 12.9e6),
    ("rail_mass", 120.0),
    ("railpad_stiffness", 500e6),
    ("railpad_damping", 0.25e6),
    ("half_width", 1.25),
];

/// `cls(**table, **overrides)`.
fn with_overrides<'py>(
    cls: &Bound<'py, PyAny>,
    table: &[(&str, f64)],
    overrides: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let kwargs = PyDict::new(cls.py());
    for (k, v) in TABLE_4_1_RAIL.iter().chain(table) {
        kwargs.set_item(k, v)?;
    }
    if let Some(o) = overrides {
        kwargs.update(o.as_mapping())?;
    }
    cls.call((), Some(&kwargs))
}

/// A ballasted track, thesis eq. 4.1: rail (both rails) on railpads on sleepers (a distributed
/// mass) on a ballast column. Keys and units as the case file's `[track]` with
/// `kind = "ballasted"` (docs/case-files.md): N m2, kg/m, N/m per m, N s/m per m, m, Pa, kg/m3.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct BallastedTrack(pub TrackData);

#[pymethods]
impl BallastedTrack {
    #[new]
    #[pyo3(signature = (*, rail_bending_stiffness, rail_mass, railpad_stiffness, sleeper_mass, ballast_height, ballast_youngs_modulus, ballast_density, half_width, railpad_damping=0.0, ballast_alpha=0.5, foundation_stiffness=0.0, ballast_damping=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        rail_bending_stiffness: f64,
        rail_mass: f64,
        railpad_stiffness: f64,
        sleeper_mass: f64,
        ballast_height: f64,
        ballast_youngs_modulus: f64,
        ballast_density: f64,
        half_width: f64,
        railpad_damping: f64,
        ballast_alpha: f64,
        foundation_stiffness: f64,
        ballast_damping: f64,
    ) -> PyResult<Self> {
        let keys = [
            ("rail_bending_stiffness", Some(rail_bending_stiffness)),
            ("rail_mass", Some(rail_mass)),
            ("railpad_stiffness", Some(railpad_stiffness)),
            ("railpad_damping", Some(railpad_damping)),
            ("half_width", Some(half_width)),
            ("foundation_stiffness", Some(foundation_stiffness)),
            ("sleeper_mass", Some(sleeper_mass)),
            ("ballast_height", Some(ballast_height)),
            ("ballast_youngs_modulus", Some(ballast_youngs_modulus)),
            ("ballast_density", Some(ballast_density)),
            ("ballast_alpha", Some(ballast_alpha)),
            ("ballast_damping", Some(ballast_damping)),
        ];
        TrackData::new("BallastedTrack", "ballasted", &keys, None).map(Self)
    }

    /// The ballasted track of thesis Table 4.1 (alpha = 0.5), any key replaced by `overrides`.
    #[classmethod]
    #[pyo3(signature = (**overrides))]
    fn thesis_table_4_1<'py>(
        cls: &Bound<'py, pyo3::types::PyType>,
        overrides: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let table = [
            ("sleeper_mass", 490.0),
            ("ballast_height", 0.35),
            ("ballast_youngs_modulus", 130e6),
            ("ballast_density", 1700.0),
            ("ballast_alpha", 0.5),
        ];
        with_overrides(cls.as_any(), &table, overrides)
    }

    /// The keys, as keyword arguments of the constructor.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.0.kwargs(py)
    }

    /// Phase velocities (m/s) of the track's dispersion curve (eq. 4.1, undamped) at
    /// `frequencies` (Hz): `1 x frequencies`, NaN where there is no real root.
    fn phase_velocities<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
    ) -> Bound<'py, PyArray2<f64>> {
        self.0.phase_velocities(py, frequencies)
    }

    /// The case file's `kind` of this track (its default name in `screen` and `study`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.0.kind
    }

    fn __repr__(&self) -> String {
        self.0.repr("BallastedTrack")
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        slf.get().0.reduce(slf.get_type().into_any())
    }
}

/// A slab track, thesis eq. 4.2: rail (both rails) on railpads on a slab beam. The slab is
/// rectangular (`slab_height`, `slab_youngs_modulus`, `slab_density`, 2 `half_width` wide),
/// given by `slab_bending_stiffness` (N m2) and `slab_mass` (kg/m), or bonded `slab_layers`
/// `[(height, youngs_modulus, density), ...]` top to bottom; the case file's rules.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct SlabTrack(pub TrackData);

#[pymethods]
impl SlabTrack {
    #[new]
    #[pyo3(signature = (*, rail_bending_stiffness, rail_mass, railpad_stiffness, slab_height=None, slab_youngs_modulus=None, slab_density=None, half_width=None, slab_bending_stiffness=None, slab_mass=None, slab_layers=None, railpad_damping=0.0, foundation_stiffness=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        rail_bending_stiffness: f64,
        rail_mass: f64,
        railpad_stiffness: f64,
        slab_height: Option<f64>,
        slab_youngs_modulus: Option<f64>,
        slab_density: Option<f64>,
        half_width: Option<f64>,
        slab_bending_stiffness: Option<f64>,
        slab_mass: Option<f64>,
        slab_layers: Option<Vec<(f64, f64, f64)>>,
        railpad_damping: f64,
        foundation_stiffness: f64,
    ) -> PyResult<Self> {
        let keys = [
            ("rail_bending_stiffness", Some(rail_bending_stiffness)),
            ("rail_mass", Some(rail_mass)),
            ("railpad_stiffness", Some(railpad_stiffness)),
            ("railpad_damping", Some(railpad_damping)),
            ("half_width", half_width),
            ("foundation_stiffness", Some(foundation_stiffness)),
            ("slab_height", slab_height),
            ("slab_youngs_modulus", slab_youngs_modulus),
            ("slab_density", slab_density),
            ("slab_bending_stiffness", slab_bending_stiffness),
            ("slab_mass", slab_mass),
        ];
        TrackData::new("SlabTrack", "slab", &keys, slab_layers).map(Self)
    }

    /// The slab track of thesis Table 4.1: a rectangular concrete slab (30 GPa, 2500 kg/m3)
    /// of height `slab_height` (m, 0.35 unless given), any key replaced by `overrides`.
    #[classmethod]
    #[pyo3(signature = (**overrides))]
    fn thesis_table_4_1<'py>(
        cls: &Bound<'py, pyo3::types::PyType>,
        overrides: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let table = [
            ("slab_height", 0.35),
            ("slab_youngs_modulus", 30e9),
            ("slab_density", 2500.0),
        ];
        with_overrides(cls.as_any(), &table, overrides)
    }

    /// The keys, as keyword arguments of the constructor.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.0.kwargs(py)
    }

    /// Phase velocities (m/s) of the track's two dispersion branches (eq. 4.2, undamped) at
    /// `frequencies` (Hz): `2 x frequencies`, NaN where a branch has no real root.
    fn phase_velocities<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
    ) -> Bound<'py, PyArray2<f64>> {
        self.0.phase_velocities(py, frequencies)
    }

    /// The case file's `kind` of this track (its default name in `screen` and `study`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.0.kind
    }

    fn __repr__(&self) -> String {
        self.0.repr("SlabTrack")
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        slf.get().0.reduce(slf.get_type().into_any())
    }
}

/// A bare Euler-Bernoulli rail beam (both rails: N m2, kg/m), optionally on a constant spring
/// `foundation_stiffness` (N/m per m); with `WinklerFoundation` the beam on an elastic bed of
/// the moving-load closed forms.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct BeamTrack(pub TrackData);

#[pymethods]
impl BeamTrack {
    #[new]
    #[pyo3(signature = (*, rail_bending_stiffness, rail_mass, foundation_stiffness=0.0))]
    fn new(
        rail_bending_stiffness: f64,
        rail_mass: f64,
        foundation_stiffness: f64,
    ) -> PyResult<Self> {
        let keys = [
            ("rail_bending_stiffness", Some(rail_bending_stiffness)),
            ("rail_mass", Some(rail_mass)),
            ("foundation_stiffness", Some(foundation_stiffness)),
        ];
        TrackData::new("BeamTrack", "beam", &keys, None).map(Self)
    }

    /// The keys, as keyword arguments of the constructor.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.0.kwargs(py)
    }

    /// Phase velocities (m/s) of the beam's bending wave at `frequencies` (Hz):
    /// `1 x frequencies`, NaN below the cut-off of a beam on a spring.
    fn phase_velocities<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
    ) -> Bound<'py, PyArray2<f64>> {
        self.0.phase_velocities(py, frequencies)
    }

    /// The case file's `kind` of this track (its default name in `screen` and `study`).
    #[getter]
    fn kind(&self) -> &'static str {
        self.0.kind
    }

    fn __repr__(&self) -> String {
        self.0.repr("BeamTrack")
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        slf.get().0.reduce(slf.get_type().into_any())
    }
}

/// The track of any of the three classes, and its kind (the default name of a track).
pub fn extract(obj: &Bound<'_, PyAny>) -> PyResult<(&'static str, Track)> {
    let data = if let Ok(t) = obj.cast::<BallastedTrack>() {
        t.get().0.clone()
    } else if let Ok(t) = obj.cast::<SlabTrack>() {
        t.get().0.clone()
    } else if let Ok(t) = obj.cast::<BeamTrack>() {
        t.get().0.clone()
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "a track is a BallastedTrack, SlabTrack or BeamTrack, not {}",
            obj.get_type().name()?
        )));
    };
    Ok((data.kind, data.track))
}
