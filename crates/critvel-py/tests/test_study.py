"""Studies (thesis §4.4): profile i has its own random stream, so any subset of the samples
gives the same rows as the whole study; a stochastic site without spread is thesis Profile 3
(78.22 m/s, Table 4.2 and the open peer)."""

import numpy as np
import pytest

import critvel

TRACK = critvel.BallastedTrack.thesis_table_4_1()


def profile3_site(sd_factor):
    """Profile 3 as a stochastic site, the moduli lognormal with sd = sd_factor x mean."""
    def layer(e, nu, thickness=None):
        entry = {"youngs_modulus": {"mean": e, "sd": sd_factor * e, "distribution": "lognormal"},
                 "poisson_ratio": nu, "density": 2000.0}
        if thickness is not None:
            entry["thickness"] = thickness
        return entry
    return {"correlation": 0.5,
            "layers": [layer(30e6, 0.35, 2.0), layer(40e6, 0.35, 4.0), layer(75e6, 0.40)]}


def test_a_site_without_spread_is_profile_3():
    r = critvel.study(TRACK, count=3, seed=1, site=profile3_site(0.0), as_frame=False)
    assert np.all(np.abs(r["critical_speed"] / 78.22 - 1) < 2e-3)
    np.testing.assert_array_equal(r["sample"], [0, 1, 2])
    np.testing.assert_array_equal(r["layers"], [2, 2, 2])


def test_any_subset_of_samples_gives_the_whole_studys_rows():
    tracks = {"ballasted": TRACK, "slab": critvel.SlabTrack.thesis_table_4_1()}
    whole = critvel.study(tracks, count=12, seed=7, as_frame=False)
    part = critvel.study(tracks, samples=[9, 3, 4], seed=7, as_frame=False)
    rows = {(s, t): i for i, (s, t) in enumerate(zip(whole["sample"], whole["track"]))}
    for j, key in enumerate(zip(part["sample"], part["track"])):
        i = rows[key]
        for name in ("critical_speed", "critical_frequency", "layers", "rejected"):
            assert part[name][j] == whole[name][i] or (
                np.isnan(part[name][j]) and np.isnan(whole[name][i])
            ), name
    # Sample by sample, tracks in order.
    assert list(whole["track"][:2]) == ["ballasted", "slab"]


def test_a_spread_site_spreads_and_a_bad_site_names_its_key():
    r = critvel.study(TRACK, count=40, seed=1, site=profile3_site(0.25), as_frame=False)
    v = r["critical_speed"]
    assert np.all(np.isfinite(v)) and np.std(v) > 1.0
    bad = profile3_site(0.25)
    bad["layers"][1]["youngs_modulus"]["distribution"] = "uniform"
    with pytest.raises(ValueError, match=r"study\.site\.layers\[2\]\.youngs_modulus\.distribution"):
        critvel.study(TRACK, count=2, site=bad)
    with pytest.raises(ValueError, match="count = 0"):
        critvel.study(TRACK, count=0)
    with pytest.raises(ValueError, match="not both"):
        critvel.study(TRACK, count=2, samples=[0])
