use super::*;
use crate::analytical::half_space_surface_green;
use crate::physics::soil::Layer;
use std::f64::consts::PI;

fn stack(m: Material) -> Profile {
    Profile::new(
        vec![Layer::new(3.0, m).unwrap(), Layer::new(5.0, m).unwrap()],
        m,
    )
}

#[test]
fn homogeneous_stack_over_its_own_half_space_equals_the_closed_form() {
    // N thin layers of the half-space's own material over it must give the closed form,
    // at several (k, omega) including static, within 0.5 %; the termination
    // alone must be exact.
    let m = Material::new(75e6, 0.40, 2000.0, 0.05).unwrap();
    let pure = ThinLayerSoil::new(&Profile::half_space(m), 8.0).unwrap();
    let stacked = ThinLayerSoil::new(&stack(m), 8.0).unwrap();
    for (k, f) in [
        (0.5, 5.0),
        (1.0, 20.0),
        (2.0, 10.0),
        (0.2, 40.0),
        (1.5, 1e-3),
        (0.8, 0.0),
        (0.05, 0.0),
        (30.0, 10.0),
    ] {
        let omega = 2.0 * PI * f;
        let exact = half_space_surface_green(&m, k, omega);
        let only_hs = pure.surface_displacement(k, omega);
        assert!(
            (only_hs / exact - 1.0).norm() < 1e-9,
            "k {k} f {f}: {only_hs} vs {exact}"
        );
        let tlm = stacked.surface_displacement(k, omega);
        assert!(
            (tlm / exact - 1.0).norm() < 5e-3,
            "k {k} f {f}: {tlm} vs {exact}"
        );
    }
}

#[test]
fn quadratic_sublayers_converge_at_fourth_order() {
    // Doubling the sublayers per wavelength (halving their thickness) divides the error by
    // about 2^4 = 16.
    let m = Material::new(40e6, 0.35, 1900.0, 0.03).unwrap();
    let (k, omega) = (1.2, 2.0 * PI * 15.0);
    let exact = half_space_surface_green(&m, k, omega);
    let profile = Profile::new(vec![Layer::new(4.0, m).unwrap()], m);
    let err = |d: f64| {
        let u = ThinLayerSoil::new(&profile, d)
            .unwrap()
            .surface_displacement(k, omega);
        (u / exact - 1.0).norm()
    };
    let (e1, e2) = (err(5.0), err(10.0));
    assert!(e1 > 0.0 && (10.0..24.0).contains(&(e1 / e2)), "{e1} {e2}");
    // (k is 4 % above the Rayleigh pole, where errors are amplified most.)
    assert!(err(8.0) < 5e-3, "{}", err(8.0));
}

#[test]
fn negative_frequency_gives_the_complex_conjugate() {
    // u(-k, -omega) = conj u(k, omega) (u depends on |k|): real time histories.
    let soil = ThinLayerSoil::new(&ledsgard(), 8.0).unwrap();
    for (k, f) in [(0.3, 4.0), (1.0, 12.0), (2.5, 30.0), (0.05, 1.0)] {
        let omega = 2.0 * PI * f;
        let (up, um) = (
            soil.surface_displacement(k, omega),
            soil.surface_displacement(k, -omega),
        );
        assert!((um - up.conj()).norm() <= 1e-12 * up.norm(), "{up} {um}");
        assert!(up.im.abs() > 1e-3 * up.norm(), "damped: {up}");
    }
}

#[test]
fn stratum_on_a_rigid_base_follows_the_one_dimensional_rod() {
    // k = 0 is a uniform pressure: a layer of height H on a rigid base responds as a 1D
    // constrained rod, u = tan(kappa H) / (M kappa), kappa = omega / c_p, M = lambda + 2 mu
    // (complex with damping); static limit H / M (oedometer settlement), resonance at
    // f = c_p / (4 H) (thesis eq. 2.17 with n = 1).
    let m = Material::new(30e6, 0.3, 1900.0, 0.04).unwrap();
    let h = 6.0;
    let profile = Profile::new(vec![Layer::new(h, m).unwrap()], m);
    let soil = ThinLayerSoil::with_base(&profile, Base::Rigid, 8.0).unwrap();
    let static_u = soil.surface_displacement(0.0, 0.0).re;
    let oedometer = h / (m.lame_lambda() + 2.0 * m.shear_modulus());
    assert!(
        (static_u / oedometer - 1.0).abs() < 1e-9,
        "{static_u} {oedometer}"
    );
    let resonance = m.p_wave_speed() / (4.0 * h);
    for f in [0.3 * resonance, resonance, 2.2 * resonance] {
        let omega = 2.0 * PI * f;
        let (l, mu) = m.damped_lame(omega);
        let modulus = l + 2.0 * mu;
        let kappa = omega * (m.density / modulus).sqrt();
        let exact = (kappa * h).tan() / (modulus * kappa);
        let u = soil.surface_displacement(0.0, omega);
        assert!((u / exact - 1.0).norm() < 1e-3, "f {f}: {u} vs {exact}");
    }
}

#[test]
fn layered_static_response_lies_between_its_materials() {
    // A soft layer over a stiff half-space settles less than the soft half-space and more
    // than the stiff one (static, long wavelength: kH ~ 1).
    let soft = Material::new(20e6, 0.3, 1800.0, 0.0).unwrap();
    let stiff = Material::new(200e6, 0.3, 2000.0, 0.0).unwrap();
    let layered = Profile::new(vec![Layer::new(2.0, soft).unwrap()], stiff);
    let k = 0.5;
    let u = ThinLayerSoil::new(&layered, 8.0)
        .unwrap()
        .surface_displacement(k, 0.0)
        .re;
    let (us, uh) = (
        half_space_surface_green(&soft, k, 0.0).re,
        half_space_surface_green(&stiff, k, 0.0).re,
    );
    assert!(uh < u && u < us, "{uh} < {u} < {us}");
}

#[test]
fn short_waves_see_only_the_top_layer() {
    // k h >> 1: the truncated stack answers as the top layer's half-space, to the
    // discretisation error of quadratic elements at k h = 2 pi / 8 (about 1e-3).
    let p = ledsgard();
    let soil = ThinLayerSoil::new(&p, 8.0).unwrap();
    let top = p.layers()[0].material;
    let (k, omega) = (60.0, 2.0 * PI * 20.0);
    let u = soil.surface_displacement(k, omega);
    let exact = half_space_surface_green(&top, k, omega);
    assert!((u / exact - 1.0).norm() < 2e-3, "{u} vs {exact}");
}

#[test]
fn near_incompressible_layers_do_not_lock() {
    // nu = 0.498 (Ledsgård's clays): with the volumetric term integrated exactly the error
    // at D = 8 grew to 5 %; reduced integration keeps it at the compressible level.
    let m = Material::new(6e6, 0.498, 1250.0, 0.05).unwrap();
    let p = Profile::new(vec![Layer::new(3.0, m).unwrap()], m);
    let soil = ThinLayerSoil::new(&p, 8.0).unwrap();
    for (k, f) in [(0.5, 3.0), (1.0, 8.0), (2.0, 10.0), (0.3, 1.0)] {
        let omega = 2.0 * PI * f;
        let exact = half_space_surface_green(&m, k, omega);
        let u = soil.surface_displacement(k, omega);
        assert!(
            (u / exact - 1.0).norm() < 2e-3,
            "k {k} f {f}: {u} vs {exact}"
        );
    }
}

#[test]
fn rejects_a_rule_outside_the_thesis_range() {
    let e = ThinLayerSoil::new(&ledsgard(), 2.0).unwrap_err();
    assert_eq!(e.name, "layers_per_wavelength");
}

fn ledsgard() -> Profile {
    let mat = |e, nu, rho| Material::new(e, nu, rho, 0.05).unwrap();
    Profile::new(
        vec![
            Layer::new(0.5, mat(430e6, 0.3, 1900.0)).unwrap(),
            Layer::new(1.0, mat(20e6, 0.491, 1500.0)).unwrap(),
            Layer::new(3.0, mat(6e6, 0.498, 1250.0)).unwrap(),
        ],
        mat(24.5e6, 0.498, 1470.0),
    )
}
