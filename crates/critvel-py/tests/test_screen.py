"""Screening (thesis §4.5) from a sites file, a dict of arrays and a pandas DataFrame: site
S08 of examples/line-sites.csv is thesis Profile 3 (78.22 m/s, Table 4.2 and the open peer),
S15 is broken on purpose (poisson_ratio = 0.5)."""

import numpy as np
import pytest

import critvel

TRACKS = {
    "ballasted": critvel.BallastedTrack.thesis_table_4_1(),
    "slab": critvel.SlabTrack.thesis_table_4_1(),
}


def read_sites(path):
    """The sites file as a dict of columns, NaN for empty cells, without pandas."""
    lines = [l for l in path.read_text().splitlines() if l and not l.startswith("#")]
    header = lines[0].split(",")
    rows = [l.split(",") for l in lines[1:]]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in rows]
        columns[name] = cells if name == "site_id" else np.array(
            [float(c) if c else np.nan for c in cells]
        )
    return columns


def test_a_sites_file_screens_profile_3_at_its_published_speed(examples):
    r = critvel.screen(examples / "line-sites.csv", TRACKS, line_speed_kmh=200, as_frame=False)
    assert set(r) == {"site_id", "critical_speed", "critical_frequency", "permissible_speed",
                      "pass", "track", "chainage_m", "margin_m_s", "reason"}
    rows = {(s, t): i for i, (s, t) in enumerate(zip(r["site_id"], r["track"]))}
    s08 = rows[("S08", "ballasted")]
    assert abs(r["critical_speed"][s08] / 78.22 - 1) < 2e-3
    # 200 km/h is 71 % of it: the site fails by the margin 0.7 v_cr - v.
    assert not r["pass"][s08]
    assert r["margin_m_s"][s08] == pytest.approx(0.7 * r["critical_speed"][s08] - 200 / 3.6, rel=1e-12)
    assert r["chainage_m"][s08] == 5000.0
    s15 = rows[("S15", "slab")]
    assert np.isnan(r["critical_speed"][s15])
    assert "poisson_ratio = 0.5" in r["reason"][s15]
    assert r["reason"][rows[("S01", "ballasted")]] is None
    assert len(r["site_id"]) == 2 * 29


def test_a_table_gives_what_its_file_gives(examples):
    path = examples / "line-sites.csv"
    from_file = critvel.screen(path, TRACKS, line_speed=55.0, as_frame=False)
    from_table = critvel.screen(read_sites(path), TRACKS, line_speed=55.0, as_frame=False)
    for name, column in from_file.items():
        if name != "reason":
            np.testing.assert_array_equal(column, from_table[name], err_msg=name)
    # A reason names the file's line or the table's row (from 0) of the layer.
    broken = [i for i, r in enumerate(from_file["reason"]) if r and "line 45" in r]
    assert broken and all("(row 43)" in from_table["reason"][i] for i in broken)


def test_a_dataframe_gives_a_dataframe(examples):
    pd = pytest.importorskip("pandas")
    path = examples / "line-sites.csv"
    frame = pd.read_csv(path, comment="#")
    r = critvel.screen(frame, TRACKS["ballasted"], line_speed_kmh=200)
    assert isinstance(r, pd.DataFrame) and len(r) == 29
    assert set(r["track"]) == {"ballasted"}
    from_file = critvel.screen(path, TRACKS["ballasted"], line_speed_kmh=200, as_frame=False)
    np.testing.assert_array_equal(r["critical_speed"].to_numpy(), from_file["critical_speed"])
    # Indexed by site_id (as for Dask) reads the same.
    indexed = critvel.screen(frame.set_index("site_id"), TRACKS["ballasted"], line_speed_kmh=200)
    np.testing.assert_array_equal(indexed["critical_speed"], r["critical_speed"])


def test_a_malformed_table_names_row_and_column(examples):
    sites = read_sites(examples / "line-sites.csv")
    sites["layer"][1] = 3.0
    with pytest.raises(ValueError, match=r"row 1, column layer: layer 3 follows layer 1"):
        critvel.screen(sites, TRACKS, line_speed_kmh=200)
    with pytest.raises(ValueError, match='unknown column'):
        critvel.screen({"site_id": ["a"], "colour": [1.0]}, TRACKS, line_speed_kmh=200)
    with pytest.raises(ValueError, match="line speed"):
        critvel.screen(examples / "line-sites.csv", TRACKS)
    with pytest.raises(ValueError, match="line_speed = -1"):
        critvel.screen(examples / "line-sites.csv", TRACKS, line_speed=-1.0)
    with pytest.raises(FileNotFoundError, match="sites file"):
        critvel.screen(examples / "no-such-sites.csv", TRACKS, line_speed=50.0)
