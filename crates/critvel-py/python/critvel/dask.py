"""Screening and studies on the partitions of a Dask DataFrame (``dask`` and, for a cluster,
``distributed`` are optional dependencies: ``pip install "critvel[dask]"``).

Each site, and each profile of a study (its own random stream), is computed the same way
whatever partition it lies in and whichever worker computes it: the results do not depend on
the partitioning nor on the number of workers, and equal the serial ``critvel.screen`` /
``critvel.study`` bit for bit. See docs/python.md for a real cluster.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import pandas as pd

import critvel

#: The columns and dtypes of ``critvel.screen``'s frame.
_SCREEN_META = {
    "site_id": object,
    "critical_speed": np.float64,
    "critical_frequency": np.float64,
    "permissible_speed": np.float64,
    "pass": bool,
    "track": object,
    "chainage_m": np.float64,
    "margin_m_s": np.float64,
    "reason": object,
}

#: The columns and dtypes of ``critvel.study``'s frame.
_STUDY_META = {
    "sample": np.int64,
    "track": object,
    "critical_speed": np.float64,
    "critical_frequency": np.float64,
    "reason": object,
    "layers": np.int64,
    "rejected": np.int64,
}


def _empty(meta: Mapping[str, Any]) -> pd.DataFrame:
    return pd.DataFrame({name: pd.Series([], dtype=t) for name, t in meta.items()})


def _screen_partition(part: pd.DataFrame, track: Any, kwargs: dict[str, Any]) -> pd.DataFrame:
    frame = part.reset_index() if part.index.name == "site_id" else part
    if len(frame) == 0:
        return _empty(_SCREEN_META)
    # The rows of each site in layer order (a shuffle need not keep it), sites in order.
    frame = frame.sort_values(["site_id", "layer"], kind="stable")
    return critvel.screen(frame, track, as_frame=True, progress=False, **kwargs)


def screen(
    sites: Any,
    track: Any,
    *,
    line_speed: float | None = None,
    line_speed_kmh: float | None = None,
    frequencies: Any = None,
    formulation: str = "fast-delta",
) -> Any:
    """``critvel.screen`` on every partition of the Dask DataFrame ``sites`` (the sites
    table, one row per layer), lazily: a Dask DataFrame of the same columns.

    Every row of a site must lie in one partition: index the frame by ``site_id``
    (``sites.set_index("site_id")``, or ``dask.dataframe.from_pandas`` of a frame indexed by
    it). Within a partition the sites are taken in ``site_id`` order and the rows of each in
    ``layer`` order, so the result equals ``critvel.screen`` of the table sorted by
    ``(site_id, layer)``.
    """
    if sites.index.name != "site_id":
        raise ValueError(
            "index the sites by site_id (sites.set_index('site_id')): every row of a site "
            "must lie in one partition"
        )
    kwargs = dict(
        line_speed=line_speed,
        line_speed_kmh=line_speed_kmh,
        frequencies=frequencies,
        formulation=formulation,
    )
    return sites.map_partitions(_screen_partition, track, kwargs, meta=_empty(_SCREEN_META))


def _study_partition(bounds: tuple[int, int], track: Any, kwargs: dict[str, Any]) -> pd.DataFrame:
    start, stop = bounds
    samples = np.arange(start, stop, dtype=np.int64)
    return critvel.study(track, samples=samples, as_frame=True, progress=False, **kwargs)


def study(
    track: Any,
    *,
    count: int,
    npartitions: int,
    seed: int = 42,
    site: Mapping[str, Any] | None = None,
    frequencies: Any = None,
    formulation: str = "fast-delta",
) -> Any:
    """``critvel.study`` of ``count`` profiles from ``seed`` in ``npartitions`` partitions of
    consecutive sample indices, lazily: a Dask DataFrame equal to
    ``critvel.study(track, count=count, seed=seed, ...)`` row for row. Each partition draws
    its own profiles (no list of indices is held by the client), so ``count`` may exceed
    one machine's memory of results.
    """
    import dask.dataframe as dd

    if not (isinstance(count, int) and count >= 1):
        raise ValueError(f"count = {count}: must be a whole number >= 1")
    if not (isinstance(npartitions, int) and 1 <= npartitions <= count):
        raise ValueError(f"npartitions = {npartitions}: must be between 1 and count")
    edges = np.linspace(0, count, npartitions + 1).round().astype(np.int64)
    bounds = [(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:])]
    kwargs = dict(seed=seed, site=site, frequencies=frequencies, formulation=formulation)
    return dd.from_map(
        _study_partition,
        bounds,
        track=track,
        kwargs=kwargs,
        meta=_empty(_STUDY_META),
        enforce_metadata=False,
    )
