"""Screening and studies on the partitions of a Dask DataFrame, computed on a
``distributed.LocalCluster`` of 2 worker processes, equal the serial runs bit for bit."""

import re

import numpy as np
import pytest

dd = pytest.importorskip("dask.dataframe")
distributed = pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

import critvel  # noqa: E402
import critvel.dask  # noqa: E402

TRACKS = {
    "ballasted": critvel.BallastedTrack.thesis_table_4_1(),
    "slab": critvel.SlabTrack.thesis_table_4_1(),
}


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def values(column):
    """A column's values, text columns as lists with None for a missing value (Dask turns
    object columns into string columns, None into <NA>); the row a reason names counts from
    the start of its partition, and is left out."""
    if column.dtype.kind in "fbiu":
        return column.to_numpy()
    return [None if pd.isna(v) else re.sub(r"\(row \d+\)", "(row)", v) for v in column]


def assert_same_frames(a, b):
    a, b = a.reset_index(drop=True), b.reset_index(drop=True)
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    for name in a.columns:
        np.testing.assert_array_equal(values(a[name]), values(b[name]), err_msg=name)


def test_screening_partitions_equal_the_serial_run(client, examples):
    frame = pd.read_csv(examples / "line-sites.csv", comment="#")
    serial = critvel.screen(frame.sort_values(["site_id", "layer"], kind="stable"), TRACKS,
                            line_speed_kmh=200)
    for npartitions in (1, 3, 7):
        sites = dd.from_pandas(frame.set_index("site_id"), npartitions=npartitions, sort=True)
        lazy = critvel.dask.screen(sites, TRACKS, line_speed_kmh=200)
        assert_same_frames(lazy.compute(), serial)
    with pytest.raises(ValueError, match="site_id"):
        critvel.dask.screen(dd.from_pandas(frame, npartitions=2), TRACKS, line_speed_kmh=200)


def test_study_partitions_equal_the_serial_run(client):
    serial = critvel.study(TRACKS, count=30, seed=3)
    for npartitions in (1, 4):
        lazy = critvel.dask.study(TRACKS, count=30, seed=3, npartitions=npartitions)
        assert lazy.npartitions == npartitions
        assert_same_frames(lazy.compute(), serial)
