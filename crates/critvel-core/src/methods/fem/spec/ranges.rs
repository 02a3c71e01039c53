//! The trusted domain of a 3D run: every number a [`FemSpec`] is given, held to the range of
//! its key in [`crate::domain::FEM`] before any other rule, so that a library caller gets the
//! refusal a case file gets (`fem.layers[2].density = 0.5: outside the range critvel accepts,
//! 1 to 3e4 kg/m3 (docs/input-ranges.md)`). Defaults are not checked (they lie inside).

use super::{Damping, FemSpec, MaterialSpec};
use crate::domain::fem_range;
use crate::error::ParameterError;
use crate::methods::fem::columns::ColumnPattern;
use crate::methods::fem::receivers::Receiver;

/// Checks every number given in `spec` against its key's range.
pub(super) fn check(spec: &FemSpec) -> Result<(), ParameterError> {
    let mut numbers = Numbers::default();
    numbers.run(spec);
    numbers.soil(spec);
    numbers.track(spec);
    numbers.records(spec);
    for (key, value) in numbers.0 {
        let pattern = pattern(&key);
        let range = fem_range(&pattern)
            .unwrap_or_else(|| panic!("fem.{pattern} has no range in domain::FEM"));
        range.check(&format!("fem.{key}"), value)?;
    }
    Ok(())
}

/// A key as the table writes it: `layers[2].position[1]` as `layers[].position[]`.
pub(super) fn pattern(key: &str) -> String {
    let mut pattern = String::new();
    let mut in_index = false;
    for c in key.chars() {
        match c {
            '[' => in_index = true,
            ']' => {
                in_index = false;
                pattern.push_str("[]");
            }
            _ if in_index => {}
            _ => pattern.push(c),
        }
    }
    pattern
}

/// The numbers given, each with its key below `fem` (entries counted from 1).
#[derive(Default)]
struct Numbers(Vec<(String, f64)>);

impl Numbers {
    fn add(&mut self, key: impl Into<String>, value: Option<f64>) {
        if let Some(v) = value {
            self.0.push((key.into(), v));
        }
    }

    fn count(&mut self, key: impl Into<String>, value: Option<usize>) {
        self.add(key, value.map(|n| n as f64));
    }

    /// The run's own keys and `[fem.mesh]`.
    fn run(&mut self, s: &FemSpec) {
        self.add("speed", Some(s.speed));
        self.add("duration", s.duration);
        self.add("start", s.start);
        self.add("lead_in", s.lead_in);
        self.add("safety", s.safety);
        self.count("substeps", s.substeps);
        self.add("time_step", s.time_step);
        for (i, f) in s.damping_frequencies.iter().flatten().enumerate() {
            self.add(format!("damping_frequencies[{}]", i + 1), Some(*f));
        }
        self.add("max_frequency", s.max_frequency);
        self.add("elements_per_wavelength", s.elements_per_wavelength);
        self.count("record_every", s.record_every);
        let m = &s.mesh;
        self.add("mesh.length", Some(m.length));
        self.add("mesh.width", Some(m.width));
        self.add("mesh.x_element", Some(m.x_element));
        self.add("mesh.y_element", Some(m.y_element));
        self.add("mesh.fine_width", m.fine_width);
        self.add("mesh.y_element_max", m.y_element_max);
        self.add("mesh.stretch", m.stretch);
    }

    /// The material at `loc` (`layers[2]`).
    fn material(&mut self, loc: &str, m: &MaterialSpec) {
        self.add(format!("{loc}.youngs_modulus"), Some(m.youngs_modulus));
        self.add(format!("{loc}.poisson_ratio"), Some(m.poisson_ratio));
        self.add(format!("{loc}.density"), Some(m.density));
        match m.damping {
            Damping::Ratio(xi) => self.add(format!("{loc}.damping"), Some(xi)),
            Damping::Rayleigh { alpha, beta } => {
                self.add(format!("{loc}.rayleigh_alpha"), Some(alpha));
                self.add(format!("{loc}.rayleigh_beta"), Some(beta));
            }
        }
    }

    /// `[[fem.layers]]`, `[[fem.regions]]` and `[[fem.columns]]`.
    fn soil(&mut self, s: &FemSpec) {
        for (i, l) in s.layers.iter().enumerate() {
            let loc = format!("layers[{}]", i + 1);
            self.add(format!("{loc}.thickness"), Some(l.thickness));
            self.add(format!("{loc}.element_size"), Some(l.element_size));
            self.material(&loc, &l.material);
        }
        for (i, r) in s.regions.iter().enumerate() {
            let loc = format!("regions[{}]", i + 1);
            for a in 0..3 {
                self.add(format!("{loc}.min[{}]", a + 1), Some(r.min[a]));
                self.add(format!("{loc}.max[{}]", a + 1), Some(r.max[a]));
            }
            if let Some(m) = &r.material {
                self.material(&loc, m);
            }
        }
        for (i, c) in s.columns.iter().enumerate() {
            let loc = format!("columns[{}]", i + 1);
            self.add(format!("{loc}.diameter"), Some(c.layout.diameter));
            self.add(format!("{loc}.top"), Some(c.layout.top));
            self.column_pattern(&loc, &c.layout.pattern);
            self.material(&loc, &c.material);
        }
    }

    /// The keys of a column layout's pattern at `loc`.
    fn column_pattern(&mut self, loc: &str, pattern: &ColumnPattern) {
        let mut add = |key: &str, v: f64| self.add(format!("{loc}.{key}"), Some(v));
        match *pattern {
            ColumnPattern::Ladder {
                wall_y,
                from,
                count,
                column_spacing,
                wall_depth,
                deep_depth,
                transverse_spacing,
                transverse_depth,
            } => {
                add("wall_y", wall_y);
                add("from", from);
                add("count", count as f64);
                add("column_spacing", column_spacing);
                add("wall_depth", wall_depth);
                if let Some(d) = deep_depth {
                    add("deep_depth", d);
                }
                add("transverse_spacing", transverse_spacing);
                add("transverse_depth", transverse_depth);
            }
            ColumnPattern::Grid {
                from,
                count,
                spacing,
                y_from,
                y_count,
                y_spacing,
                depth,
            } => {
                add("from", from);
                add("count", count as f64);
                add("spacing", spacing);
                add("y_from", y_from);
                add("y_count", y_count as f64);
                add("y_spacing", y_spacing);
                add("depth", depth);
            }
            ColumnPattern::Single { x, y, depth } => {
                add("x", x);
                add("y", y);
                add("depth", depth);
            }
        }
    }

    /// `[fem.rail]`, `[fem.railpads]`, `[fem.sleepers]` and `[fem.vehicles]`.
    fn track(&mut self, s: &FemSpec) {
        let r = &s.rail;
        self.add("rail.bending_stiffness", r.bending_stiffness);
        self.add("rail.mass", r.mass);
        self.add("rail.element_length", r.element_length);
        self.add("rail.y", r.y);
        let p = &s.railpads;
        self.add("railpads.stiffness", p.stiffness);
        self.add("railpads.damping", p.damping);
        self.add("railpads.spacing", p.spacing);
        self.add("railpads.first", p.first);
        if let Some(sl) = &s.sleepers {
            self.add("sleepers.width", Some(sl.width));
            self.add("sleepers.half_length", Some(sl.half_length));
            self.add("sleepers.height", sl.height);
            self.add("sleepers.mass", sl.mass);
            self.add("sleepers.youngs_modulus", sl.youngs_modulus);
            self.count("sleepers.modes", sl.modes);
        }
        if let Some(v) = &s.vehicles {
            self.add("vehicles.bogie_mass", v.bogie_mass);
            self.add("vehicles.wheel_mass", v.wheel_mass);
            self.add("vehicles.primary_stiffness", v.primary_stiffness);
            self.add("vehicles.primary_damping", v.primary_damping);
            self.add("vehicles.secondary_stiffness", v.secondary_stiffness);
            self.add("vehicles.secondary_damping", v.secondary_damping);
            self.add("vehicles.hertz", v.hertz);
        }
    }

    /// The receivers, `[fem.output]`, the soil's records and `[fem.equivalent_linear]`.
    fn records(&mut self, s: &FemSpec) {
        for (i, (_, r)) in s.receivers.iter().flatten().enumerate() {
            let loc = format!("receivers[{}]", i + 1);
            let coordinates = match *r {
                Receiver::Rail { x } | Receiver::Sleeper { x } => vec![("x", x)],
                Receiver::Ground { x, y, z } => vec![("x", x), ("y", y), ("z", z)],
            };
            for (key, v) in coordinates {
                self.add(format!("{loc}.{key}"), Some(v));
            }
        }
        let o = &s.output;
        self.count("output.surface_every", o.surface_every);
        for (i, t) in o.volume_times.iter().enumerate() {
            self.add(format!("output.volume_times[{}]", i + 1), Some(*t));
        }
        self.add("output.contour_time", o.contour_time);
        self.add("output.spectra_max_frequency", o.spectra_max_frequency);
        for (i, (_, p)) in s.soil.stress_points.iter().enumerate() {
            for (a, v) in p.iter().enumerate() {
                let key = format!("stress_points[{}].position[{}]", i + 1, a + 1);
                self.add(key, Some(*v));
            }
        }
        if let Some(st) = &s.soil.strains {
            for (i, d) in st.depths.iter().enumerate() {
                self.add(format!("strains.depths[{}]", i + 1), Some(*d));
            }
            self.add("strains.y", st.y);
            self.add("strains.time", st.time);
            self.count("strains.every", st.every);
        }
        if let Some(e) = &s.equivalent_linear {
            let settings = &e.settings;
            self.add("equivalent_linear.tolerance", Some(settings.tolerance));
            self.count(
                "equivalent_linear.max_iterations",
                Some(settings.max_iterations),
            );
            self.add(
                "equivalent_linear.strain_ratio",
                Some(settings.strain_ratio),
            );
        }
    }
}
