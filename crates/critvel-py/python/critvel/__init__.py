"""critvel: the critical velocity of railway lines, from Python.

The critical speed by the dispersion method (thesis ch. 4), the screening of many sites along
a line (thesis §4.5), random-profile and stochastic-site studies (§4.4), DAF curves of a moving
train (ch. 5), and any case file through its ``critvel`` subcommand (``run``, the 3D finite
elements of ch. 6 included). SI units throughout: m, s, kg, N, Pa; frequencies in Hz, speeds
in m/s. The API reference is docs/python.md of the repository.

>>> import critvel
>>> soil = critvel.Soil([critvel.Layer(2.0, 30e6, 0.35, 2000.0),
...                      critvel.Layer(4.0, 40e6, 0.35, 2000.0),
...                      critvel.HalfSpace(75e6, 0.40, 2000.0)])
>>> r = critvel.critical_speed(soil, critvel.BallastedTrack.thesis_table_4_1())
>>> round(r.critical_speed, 1)
78.2
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Mapping, Sequence, Union

import numpy as np

from . import _critvel
from ._critvel import (
    BallastedTrack,
    BeamTrack,
    DafResult,
    DispersionResult,
    HalfSpace,
    Layer,
    NumericalError,
    SlabTrack,
    Soil,
    Train,
    WinklerFoundation,
    __version__,
    critical_speed,
    daf,
    run,
    speed,
)

__all__ = [
    "BallastedTrack",
    "BeamTrack",
    "DafResult",
    "DispersionResult",
    "HalfSpace",
    "Layer",
    "NumericalError",
    "SlabTrack",
    "Soil",
    "Train",
    "WinklerFoundation",
    "__version__",
    "critical_speed",
    "daf",
    "run",
    "screen",
    "speed",
    "study",
]

Track = Union[BallastedTrack, SlabTrack, BeamTrack]
Tracks = Union[Track, Mapping[str, Track], Sequence[Track]]
Progress = Union[bool, None, Callable[[str, int, int], Any]]

#: The columns of a sites table (the sites file's, docs/screening.md).
SITE_COLUMNS = (
    "site_id",
    "layer",
    "thickness",
    "youngs_modulus",
    "shear_wave_speed",
    "poisson_ratio",
    "density",
    "chainage",
    "damping",
)


def _named_tracks(track: Tracks) -> list[tuple[str, Track]]:
    """``(name, track)`` pairs: a dict's keys, or each track's kind (as ``[[tracks]]``
    without ``name``)."""
    if isinstance(track, Mapping):
        return [(str(name), t) for name, t in track.items()]
    if isinstance(track, (list, tuple)):
        return [(t.kind, t) for t in track]
    return [(track.kind, track)]


def _line_speed(line_speed: float | None, line_speed_kmh: float | None) -> float:
    """The line speed in m/s, given once, in m/s or km/h."""
    if line_speed is not None and line_speed_kmh is not None:
        raise ValueError("give either line_speed (m/s) or line_speed_kmh, not both")
    if line_speed is not None:
        return float(line_speed)
    if line_speed_kmh is not None:
        kmh = float(line_speed_kmh)
        if not (np.isfinite(kmh) and kmh > 0):
            raise ValueError(f"line_speed_kmh = {kmh}: must be a finite number > 0")
        return kmh / 3.6
    raise ValueError(
        "the screening needs the line speed: give line_speed (m/s) or line_speed_kmh (km/h)"
    )


def _site_columns(sites: Any) -> dict[str, Any]:
    """The columns of a sites table (a pandas DataFrame, or a dict of array-likes): numeric
    columns as float arrays (NaN for an empty cell), ``site_id`` as str."""
    index_name = getattr(getattr(sites, "index", None), "name", None)
    if hasattr(sites, "reset_index") and index_name == "site_id":
        sites = sites.reset_index()
    names = list(sites.keys())
    for name in names:
        if name not in SITE_COLUMNS:
            raise ValueError(
                f'column "{name}": unknown column; the columns are site_id, layer, thickness, '
                "youngs_modulus or shear_wave_speed, poisson_ratio, density, and optionally "
                "chainage and damping"
            )
    if "site_id" not in names:
        raise ValueError('missing column "site_id"')
    columns: dict[str, Any] = {"site_id": [str(v) for v in sites["site_id"]]}
    for name in names:
        if name != "site_id":
            columns[name] = np.asarray(sites[name], dtype=np.float64)
    return columns


def _pandas_or_none(as_frame: bool | None) -> Any:
    """pandas when the result is to be a frame: always for True, when installed for None."""
    if as_frame is False:
        return None
    try:
        import pandas
    except ImportError:
        if as_frame:
            raise
        return None
    return pandas


def _table(columns: dict[str, Any], as_frame: bool | None) -> Any:
    """A pandas DataFrame of the columns, or a dict of numpy arrays (text columns of dtype
    object)."""
    pandas = _pandas_or_none(as_frame)
    table = {
        name: v if isinstance(v, np.ndarray) else np.asarray(v, dtype=object)
        for name, v in columns.items()
    }
    return table if pandas is None else pandas.DataFrame(table)


def screen(
    sites: Any,
    track: Tracks,
    *,
    line_speed: float | None = None,
    line_speed_kmh: float | None = None,
    frequencies: Any = None,
    formulation: str = "fast-delta",
    as_frame: bool | None = None,
    progress: Progress = True,
) -> Any:
    """Screens every site under every track against the line speed (thesis §4.5), as
    ``critvel screen``: the critical speed (m/s) of each site by the dispersion method
    (fundamental mode), the permissible 70 % of it and the margin (m/s) above the line speed.

    ``sites``: a sites file (CSV path), or its table as a pandas DataFrame or a dict of
    array-likes with the sites file's columns (one row per layer, top first, an empty (NaN)
    thickness for the half-space; m, Pa or m/s, -, kg/m3; docs/screening.md). ``track``: one
    track, a list (named by kind) or a dict of named tracks. The line speed in m/s
    (``line_speed``) or km/h (``line_speed_kmh``). ``frequencies`` (Hz, default 0.5-60 Hz,
    200 points). A site that is invalid or has no crossing is a row with a reason, not an
    error; a malformed table raises ``ValueError`` naming the row (from 0) or line and column.

    Returns one row per site and track with the columns of ``screening.csv``: ``site_id``,
    ``critical_speed``, ``critical_frequency``, ``permissible_speed``, ``pass``, ``track``,
    ``chainage_m``, ``margin_m_s``, ``reason``; a pandas DataFrame (``as_frame``: by default
    when pandas is installed) or a dict of numpy arrays; NaN / None where there is no value.
    """
    if isinstance(sites, (str, os.PathLike)):
        given: Any = os.fspath(sites)
    else:
        given = _site_columns(sites)
    columns = _critvel.screen_sites(
        given,
        _named_tracks(track),
        line_speed=_line_speed(line_speed, line_speed_kmh),
        frequencies=frequencies,
        formulation=formulation,
        progress=progress,
    )
    return _table(columns, as_frame)


def study(
    track: Tracks,
    *,
    count: int | None = None,
    samples: Any = None,
    seed: int = 42,
    site: Mapping[str, Any] | None = None,
    frequencies: Any = None,
    formulation: str = "fast-delta",
    as_frame: bool | None = None,
    progress: Progress = True,
) -> Any:
    """The critical speeds of random profiles under every track, as ``critvel study``
    without sweeps: the thesis' random layered profiles (§4.4), or the stochastic site
    ``site`` (a dict in the form of a case file's ``[study.site]``: ``layers``, each property
    a number or ``{"mean": .., "sd": .., "distribution": "normal" | "lognormal"}``, and
    ``correlation``).

    ``count`` profiles (default 1000) from ``seed`` (42), or the profiles of the sample
    indices ``samples``: profile i has its own random stream, so any subset gives the same
    profiles and results as the whole study (the partitions of ``critvel.dask.study``).

    Returns one row per sample and track (sample by sample): ``sample``, ``track``,
    ``critical_speed`` (m/s), ``critical_frequency`` (Hz), ``reason`` (None, or why there is
    no critical speed), ``layers`` (finite layers) and ``rejected`` (draws rejected before
    the profile); a pandas DataFrame or a dict of numpy arrays, as for ``screen``.
    """
    if samples is not None:
        samples = np.ascontiguousarray(samples, dtype=np.int64)
    columns = _critvel.study_profiles(
        _named_tracks(track),
        count=count,
        samples=samples,
        seed=seed,
        site=None if site is None else json.dumps(site),
        frequencies=frequencies,
        formulation=formulation,
        progress=progress,
    )
    return _table(columns, as_frame)
