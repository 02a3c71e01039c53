//! Profiles and tracks shared by the verification tests (thesis Table 4.1, Profile 3 = Mezher et
//! al. 2016, and two profiles of the issue).
#![allow(dead_code)]

use critvel_core::physics::foundation::{Foundation, SoilFoundation};
use critvel_core::physics::soil::thin_layer::ThinLayerSoil;
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::track::{BallastedTrack, SlabTrack, Track};

pub fn mat(e: f64, nu: f64, rho: f64) -> Material {
    Material::new(e, nu, rho, 0.0).unwrap()
}

pub fn layered(layers: &[(f64, f64, f64, f64)], hs: (f64, f64, f64)) -> Profile {
    Profile::new(
        layers
            .iter()
            .map(|&(h, e, nu, rho)| Layer::new(h, mat(e, nu, rho)).unwrap())
            .collect(),
        mat(hs.0, hs.1, hs.2),
    )
}

/// Thesis Profile 3: (30 MPa, 0.35, 2000, 2 m), (40 MPa, 0.35, 2000, 4 m), half-space (75 MPa, 0.40, 2000).
pub fn profile3() -> Profile {
    layered(
        &[(2.0, 30e6, 0.35, 2000.0), (4.0, 40e6, 0.35, 2000.0)],
        (75e6, 0.40, 2000.0),
    )
}

/// Ledsgård soil (thesis Table 5.3, soil rows): crust over organic clay over marine clay;
/// inversely dispersive (a soft layer under a stiffer crust).
pub fn ledsgard_soil() -> Profile {
    layered(
        &[(1.0, 20e6, 0.491, 1500.0), (3.0, 6e6, 0.498, 1250.0)],
        (24.5e6, 0.498, 1470.0),
    )
}

/// Seven-layer normally dispersive profile used for timings and deep checks.
pub fn seven_layers() -> Profile {
    layered(
        &[
            (1.5, 25e6, 0.33, 1800.0),
            (2.0, 40e6, 0.33, 1850.0),
            (2.5, 60e6, 0.35, 1900.0),
            (3.0, 90e6, 0.35, 1950.0),
            (3.0, 130e6, 0.38, 2000.0),
            (4.0, 180e6, 0.40, 2050.0),
            (4.0, 250e6, 0.40, 2100.0),
        ],
        (400e6, 0.42, 2200.0),
    )
}

/// Thesis Table 4.1 ballasted track (alpha = 0.5, uncoupled).
pub fn table41_ballasted() -> Track {
    Track::Ballasted(BallastedTrack {
        rail_bending_stiffness: 12.9e6,
        rail_mass: 120.0,
        railpad_stiffness: 500e6,
        railpad_damping: 0.25e6,
        sleeper_mass: 490.0,
        ballast_height: 0.35,
        ballast_youngs_modulus: 130e6,
        ballast_density: 1700.0,
        half_width: 1.25,
        ballast_alpha: 0.5,
        foundation_stiffness: 0.0,
        ballast_damping: 0.0,
    })
}

/// Thesis Table 4.1 slab track with a rectangular slab of height `h`.
pub fn table41_slab(h: f64) -> Track {
    let (ei, m) = SlabTrack::rectangular_slab(30e9, 2500.0, h, 1.25);
    Track::Slab(SlabTrack {
        rail_bending_stiffness: 12.9e6,
        rail_mass: 120.0,
        railpad_stiffness: 500e6,
        railpad_damping: 0.25e6,
        slab_bending_stiffness: ei,
        slab_mass: m,
        foundation_stiffness: 0.0,
    })
}

/// Ledsgård for the semi-analytical method (thesis Table 5.3): embankment, crust, organic clay
/// over marine clay, with their hysteretic damping.
pub fn ledsgard_profile() -> Profile {
    let mat = |e, nu, rho, xi| Material::new(e, nu, rho, xi).unwrap();
    Profile::new(
        vec![
            Layer::new(0.5, mat(430e6, 0.3, 1900.0, 0.061)).unwrap(),
            Layer::new(1.0, mat(20e6, 0.491, 1500.0, 0.05)).unwrap(),
            Layer::new(3.0, mat(6e6, 0.498, 1250.0, 0.05)).unwrap(),
        ],
        mat(24.5e6, 0.498, 1470.0, 0.05),
    )
}

/// The Ledsgård ballasted track (thesis Tables 5.1 and 5.3; ballast 3.3 m wide on average).
pub fn ledsgard_track() -> Track {
    Track::Ballasted(BallastedTrack {
        rail_bending_stiffness: 12.89e6,
        rail_mass: 120.0,
        railpad_stiffness: 600e6,
        railpad_damping: 22.5e3,
        sleeper_mass: 490.0,
        ballast_height: 0.4,
        ballast_youngs_modulus: 124e6,
        ballast_density: 1800.0,
        half_width: 1.25,
        ballast_alpha: 3.3 / 2.5,
        foundation_stiffness: 0.0,
        ballast_damping: 0.061,
    })
}

/// A thin-layer soil foundation under a strip of half-width `b` (m).
pub fn ledsgard_soil_foundation(profile: &Profile, b: f64, per_wavelength: f64) -> Foundation {
    Foundation::Soil(
        SoilFoundation::new(ThinLayerSoil::new(profile, per_wavelength).unwrap(), b).unwrap(),
    )
}
