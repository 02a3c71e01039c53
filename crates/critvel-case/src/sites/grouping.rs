//! The rows of a sites table grouped into sites, and each site's profile from its rows (or why
//! its values are not physical: an invalid site, not an error).

use std::collections::HashMap;

use anyhow::{bail, Result};
use critvel_core::physics::soil::{Layer, Material, Profile};

use super::{Place, Row, Site, Stiffness};

/// The rows of a sites table, grouped into sites as they come, with the rules of the sites
/// file: a site's rows consecutive, its layers numbered 1, 2, ... from the top, one chainage.
pub(super) struct Grouping {
    /// What the stiffness values are.
    stiffness: Stiffness,
    sites: Vec<Site>,
    /// Site id -> where its first row is, to catch a site split in two blocks.
    first: HashMap<String, Place>,
    current: Option<(String, Vec<Row>)>,
}

impl Grouping {
    pub(super) fn new(stiffness: Stiffness) -> Self {
        Self {
            stiffness,
            sites: Vec::new(),
            first: HashMap::new(),
            current: None,
        }
    }

    /// Adds the row of site `id`; `error(column, what)` makes the error for a column
    /// (`site_id`, `layer` or `chainage`) of this row. `chainage` tells whether the table has
    /// a chainage column.
    pub(super) fn push(
        &mut self,
        id: &str,
        row: Row,
        chainage: bool,
        error: &dyn Fn(&str, &str) -> anyhow::Error,
    ) -> Result<()> {
        match &mut self.current {
            Some((cur, rows)) if cur == id => {
                let last = rows.last().expect("a site has a row");
                if row.layer != last.layer + 1 {
                    return Err(error(
                        "layer",
                        &format!(
                            "layer {} follows layer {} of site \"{id}\": number the layers of a \
                             site 1, 2, 3, ... from the top",
                            row.layer, last.layer
                        ),
                    ));
                }
                if let (Some(c), Some(first)) = (row.chainage, rows[0].chainage) {
                    if c != first {
                        return Err(error(
                            "chainage",
                            &format!(
                                "{c} differs from {first} on the first row of site \"{id}\" \
                                 ({}): a site has one chainage",
                                rows[0].place
                            ),
                        ));
                    }
                }
                rows.push(row);
            }
            _ => {
                if let Some(&place) = self.first.get(id) {
                    return Err(error(
                        "site_id",
                        &format!(
                            "site \"{id}\" continues here after other sites (its rows start at \
                             {place}): the rows of a site must be consecutive"
                        ),
                    ));
                }
                if row.layer != 1 {
                    return Err(error(
                        "layer",
                        &format!(
                            "site \"{id}\" starts with layer {}: its first row is layer 1 (the top)",
                            row.layer
                        ),
                    ));
                }
                if chainage && row.chainage.is_none() {
                    return Err(error(
                        "chainage",
                        &format!("empty on the first row of site \"{id}\": give its chainage (m)"),
                    ));
                }
                self.first.insert(id.to_string(), row.place);
                if let Some((cur, rows)) = self.current.replace((id.to_string(), vec![row])) {
                    self.close(cur, &rows);
                }
            }
        }
        Ok(())
    }

    /// The site of a site's rows.
    fn close(&mut self, id: String, rows: &[Row]) {
        self.sites.push(site(id, rows, self.stiffness));
    }

    /// Every site, in order; an error saying `empty` when there is none.
    pub(super) fn finish(mut self, empty: &str) -> Result<Vec<Site>> {
        if let Some((cur, rows)) = self.current.take() {
            self.close(cur, &rows);
        }
        if self.sites.is_empty() {
            bail!("no sites: {empty}");
        }
        Ok(self.sites)
    }
}

/// A site from its rows: the profile, or why its values are not physical.
fn site(id: String, rows: &[Row], stiffness: Stiffness) -> Site {
    Site {
        id,
        chainage: rows[0].chainage,
        soil: profile(rows, stiffness),
    }
}

fn profile(rows: &[Row], stiffness: Stiffness) -> Result<Profile, String> {
    let n = rows.len();
    let mut layers = Vec::with_capacity(n);
    for (i, r) in rows.iter().enumerate() {
        let loc = format!("layer {} ({})", r.layer, r.place);
        in_ranges(r, stiffness, &loc)?;
        let material = match stiffness {
            Stiffness::YoungsModulus => {
                Material::new(r.stiffness, r.poisson_ratio, r.density, r.damping)
            }
            Stiffness::ShearWaveSpeed => {
                Material::from_shear_wave_speed(r.stiffness, r.poisson_ratio, r.density, r.damping)
            }
        }
        .map_err(|e| e.within(&loc).to_string())?;
        match (r.thickness, i + 1 == n) {
            (Some(h), false) => {
                layers.push(Layer::new(h, material).map_err(|e| e.within(&loc).to_string())?)
            }
            (None, true) => return Ok(Profile::new(layers, material)),
            (None, false) => {
                return Err(format!(
                    "{loc} has no thickness: only the last layer of a site (the half-space) may \
                     leave it empty"
                ))
            }
            (Some(h), true) => {
                return Err(format!(
                    "no half-space: the last layer, {loc}, has thickness = {h}; add a row with \
                     an empty thickness for the half-space"
                ))
            }
        }
    }
    unreachable!("the last row returns")
}

/// Checks a row's numbers against the ranges of the `[[soil.layers]]` keys of the same names
/// (docs/input-ranges.md).
fn in_ranges(r: &Row, stiffness: Stiffness, loc: &str) -> Result<(), String> {
    let stiffness_column = match stiffness {
        Stiffness::YoungsModulus => "youngs_modulus",
        Stiffness::ShearWaveSpeed => "shear_wave_speed",
    };
    let columns = [
        ("thickness", r.thickness),
        (stiffness_column, Some(r.stiffness)),
        ("poisson_ratio", Some(r.poisson_ratio)),
        ("density", Some(r.density)),
        ("damping", Some(r.damping)),
    ];
    for (column, value) in columns {
        let range = crate::ranges::of(&format!("soil.layers[].{column}"))
            .expect("every sites column is a soil.layers key with a range");
        if let Some(v) = value {
            range
                .check(&format!("{loc}: {column}"), v)
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}
