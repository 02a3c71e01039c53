"""The dispersion method (thesis ch. 4) against independent values: the critical speed of
Profile 3 published in thesis Table 4.2 and by the open peer (78.22 m/s), the Rayleigh root of a
homogeneous half-space, the free beam's closed-form phase velocity."""

import math
import pickle

import numpy as np
import pytest

import critvel

# Thesis Table 4.2 and the open peer: Profile 3 under the Table 4.1 ballasted track.
PROFILE_3_CRITICAL_SPEED = 78.22  # m/s, four digits


def rayleigh_speed(e: float, nu: float, rho: float) -> float:
    """The Rayleigh-wave speed (m/s) of a half-space: the root in (0, 1) of the Rayleigh
    equation written as a cubic in x = (c / V_s)^2,
    x^3 - 8 x^2 + (24 - 16 k) x - 16 (1 - k) = 0, k = (V_s / V_p)^2."""
    g = e / (2 * (1 + nu))
    vs = math.sqrt(g / rho)
    k = (1 - 2 * nu) / (2 * (1 - nu))
    roots = np.roots([1.0, -8.0, 24.0 - 16.0 * k, -16.0 * (1.0 - k)])
    x = [r.real for r in roots if abs(r.imag) < 1e-12 and 0.0 < r.real < 1.0]
    assert len(x) == 1
    return vs * math.sqrt(x[0])


def test_profile_3_critical_speed_is_the_published_one(profile3):
    track = critvel.BallastedTrack.thesis_table_4_1()
    grid = np.linspace(0.5, 60.0, 200)
    r = critvel.critical_speed(profile3, track, frequencies=grid)
    # 0.2 %: the grid-independent root against the published four digits.
    assert abs(r.critical_speed / PROFILE_3_CRITICAL_SPEED - 1) < 2e-3
    assert r.permissible_speed == pytest.approx(0.7 * r.critical_speed, rel=1e-15)
    assert r.soil_modes.shape == (3, 200)
    assert r.track_phase_velocity.shape == (1, 200)
    np.testing.assert_array_equal(r.frequencies, grid)
    # The crossing lies on both curves: interpolate the soil's fundamental mode there.
    fundamental = np.interp(r.critical_frequency, grid, r.soil_modes[0])
    assert abs(fundamental / r.critical_speed - 1) < 5e-3
    assert r.crossings[0]["soil_mode"] == 0
    assert "78.22 m/s" in repr(r)
    assert r.message is None


def test_the_default_grid_is_the_case_files(profile3):
    track = critvel.BallastedTrack.thesis_table_4_1()
    default = critvel.critical_speed(profile3, track)
    given = critvel.critical_speed(profile3, track, frequencies=np.linspace(0.5, 60.0, 200))
    np.testing.assert_allclose(default.frequencies, given.frequencies, rtol=1e-15)
    assert default.critical_speed == pytest.approx(given.critical_speed, rel=1e-12)


def test_a_homogeneous_half_space_is_flat_at_the_rayleigh_speed():
    soil = critvel.Soil([critvel.HalfSpace(75e6, 0.40, 2000.0)])
    c_r = rayleigh_speed(75e6, 0.40, 2000.0)
    assert soil.half_space.rayleigh_wave_speed == pytest.approx(c_r, rel=1e-12)
    track = critvel.BallastedTrack.thesis_table_4_1()
    r = critvel.critical_speed(soil, track, frequencies=np.geomspace(0.5, 500.0, 40))
    np.testing.assert_allclose(r.soil_modes[0], c_r, rtol=1e-10)
    # A half-space has one mode: the higher ones are absent (NaN) at every frequency.
    assert np.isnan(r.soil_modes[1:]).all()
    assert abs(r.critical_speed / c_r - 1) < 1e-9


def test_the_free_beam_follows_its_closed_form():
    ei, m = 12.9e6, 120.0
    beam = critvel.BeamTrack(rail_bending_stiffness=ei, rail_mass=m)
    f = np.array([0.5, 5.0, 50.0])
    # EI k^4 = m omega^2: c = omega / k = (EI / m)^(1/4) sqrt(omega).
    exact = (ei / m) ** 0.25 * np.sqrt(2 * np.pi * f)
    np.testing.assert_allclose(beam.phase_velocities(f)[0], exact, rtol=1e-12)


def test_a_case_file_gives_what_its_objects_give(examples, profile3):
    from_file = critvel.speed(examples / "profile3-ballasted.toml")
    direct = critvel.critical_speed(profile3, critvel.BallastedTrack.thesis_table_4_1())
    assert from_file.critical_speed == direct.critical_speed
    slab_file = critvel.speed(str(examples / "profile3-slab.toml"))
    slab = critvel.critical_speed(profile3, critvel.SlabTrack.thesis_table_4_1())
    assert slab_file.critical_speed == slab.critical_speed
    assert slab.track_phase_velocity.shape == (2, 200)


def test_no_crossing_is_a_result_with_its_reason():
    soil = critvel.Soil([critvel.HalfSpace(75e6, 0.40, 2000.0)])
    beam = critvel.BeamTrack(rail_bending_stiffness=12.9e6, rail_mass=120.0)
    # The free beam reaches the soil's Rayleigh speed only near 5.8 Hz.
    r = critvel.critical_speed(soil, beam, frequencies=[0.2, 0.5])
    assert r.critical_speed is None and r.critical_frequency is None
    assert "no crossing" in r.message
    assert "no critical speed" in repr(r)


def test_objects_pickle_and_show_their_numbers(profile3):
    track = critvel.SlabTrack.thesis_table_4_1(slab_height=0.45)
    again = pickle.loads(pickle.dumps(track))
    assert again.to_dict() == track.to_dict()
    assert track.to_dict()["slab_height"] == 0.45 and track.kind == "slab"
    soil = pickle.loads(pickle.dumps(profile3))
    np.testing.assert_array_equal(soil.shear_wave_speeds, profile3.shear_wave_speeds)
    assert soil.depth == 6.0 and len(soil) == 3
    assert "V_s" in repr(profile3) and "slab_height=0.45" in repr(track)
    layer = critvel.Layer(2.0, shear_wave_speed=100.0, poisson_ratio=1 / 3, density=2000.0)
    assert layer.shear_wave_speed == pytest.approx(100.0, rel=1e-12)
    # V_p / V_s = sqrt(2 (1 - nu) / (1 - 2 nu)) = 2 at nu = 1/3 (thesis eq. 2.1-2.2).
    assert layer.p_wave_speed == pytest.approx(200.0, rel=1e-12)
