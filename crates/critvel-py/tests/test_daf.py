"""DAF curves of the semi-analytical method (thesis ch. 5) against the closed forms of a
beam on a Winkler bed under one moving load (undamped: DAF = 1 / sqrt(1 - a^2), a = v / c_cr,
c_cr = (4 k EI / m^2)^(1/4); static deflection P beta / (2 k), beta = (k / (4 EI))^(1/4))."""

import numpy as np
import pytest

import critvel

EI, MASS, K, LOAD = 12.9e6, 610.0, 40e6, 100e3


def test_winkler_daf_follows_the_closed_form():
    c_cr = (4 * K * EI / MASS**2) ** 0.25
    ratios = np.array([0.3, 0.7])
    r = critvel.daf(
        critvel.WinklerFoundation(K),
        critvel.BeamTrack(rail_bending_stiffness=EI, rail_mass=MASS),
        train=critvel.Train([(0.0, LOAD)]),
        speeds=ratios * c_cr,
    )
    # 1 %: the window and wavenumber grid's truncation (as the Rust tests).
    np.testing.assert_allclose(r.daf, 1 / np.sqrt(1 - ratios**2), rtol=0.01)
    beta = (K / (4 * EI)) ** 0.25
    assert r.static_max_downward == pytest.approx(LOAD * beta / (2 * K), rel=0.01)
    np.testing.assert_allclose(r.max_downward, r.daf * r.static_max_downward, rtol=1e-12)
    np.testing.assert_array_equal(r.speeds, ratios * c_cr)
    (t, u), _ = r.histories
    assert t.shape == u.shape and np.all(np.diff(t) > 0)
    assert u.max() == pytest.approx(r.max_downward[0], rel=1e-12)
    assert "largest DAF" in repr(r)


def test_the_default_train_is_the_x2000():
    train = critvel.Train.x2000()
    assert len(train) == 20
    # Thesis Table 5.2: the 20 axle loads add up to 2 791.8 kN.
    assert train.total_load == pytest.approx(2791.8e3, rel=1e-12)
    reversed_train = critvel.Train.x2000(reversed=True)
    np.testing.assert_allclose(reversed_train.loads, train.loads[::-1])
