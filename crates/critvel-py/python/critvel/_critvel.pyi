"""Type stubs of the native module ``critvel._critvel`` (SI units: m, s, kg, N, Pa; Hz; m/s)."""

import os
from typing import Any, Callable, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Floats = npt.ArrayLike
Progress = Union[bool, None, Callable[[str, int, int], Any]]
PathLike = Union[str, os.PathLike[str]]

class NumericalError(RuntimeError):
    """A method failed numerically on valid input."""

class Layer:
    """A soil layer: thickness (m), Young's modulus (Pa) or shear-wave speed (m/s), Poisson's
    ratio (-), density (kg/m3), hysteretic damping ratio (-)."""
    def __init__(
        self,
        thickness: float,
        youngs_modulus: float | None = None,
        poisson_ratio: float | None = None,
        density: float | None = None,
        *,
        shear_wave_speed: float | None = None,
        damping: float = 0.0,
    ) -> None: ...
    @property
    def thickness(self) -> float: ...
    @property
    def youngs_modulus(self) -> float: ...
    @property
    def poisson_ratio(self) -> float: ...
    @property
    def density(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def shear_wave_speed(self) -> float: ...
    @property
    def p_wave_speed(self) -> float: ...
    @property
    def rayleigh_wave_speed(self) -> float: ...

class HalfSpace:
    """The half-space under the layers; units as for Layer."""
    def __init__(
        self,
        youngs_modulus: float | None = None,
        poisson_ratio: float | None = None,
        density: float | None = None,
        *,
        shear_wave_speed: float | None = None,
        damping: float = 0.0,
    ) -> None: ...
    @property
    def youngs_modulus(self) -> float: ...
    @property
    def poisson_ratio(self) -> float: ...
    @property
    def density(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def shear_wave_speed(self) -> float: ...
    @property
    def p_wave_speed(self) -> float: ...
    @property
    def rayleigh_wave_speed(self) -> float: ...

class Soil:
    """Layers top first, the half-space last."""
    def __init__(self, layers: Sequence[Layer | HalfSpace]) -> None: ...
    @property
    def layers(self) -> list[Layer]: ...
    @property
    def half_space(self) -> HalfSpace: ...
    @property
    def depth(self) -> float: ...
    @property
    def shear_wave_speeds(self) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

class BallastedTrack:
    """Thesis eq. 4.1; the keys of a case file's [track] with kind = "ballasted"."""
    def __init__(
        self,
        *,
        rail_bending_stiffness: float,
        rail_mass: float,
        railpad_stiffness: float,
        sleeper_mass: float,
        ballast_height: float,
        ballast_youngs_modulus: float,
        ballast_density: float,
        half_width: float,
        railpad_damping: float = 0.0,
        ballast_alpha: float = 0.5,
        foundation_stiffness: float = 0.0,
        ballast_damping: float = 0.0,
    ) -> None: ...
    @classmethod
    def thesis_table_4_1(cls, **overrides: float) -> BallastedTrack: ...
    @property
    def kind(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def phase_velocities(self, frequencies: Sequence[float]) -> npt.NDArray[np.float64]: ...

class SlabTrack:
    """Thesis eq. 4.2; the keys of a case file's [track] with kind = "slab"."""
    def __init__(
        self,
        *,
        rail_bending_stiffness: float,
        rail_mass: float,
        railpad_stiffness: float,
        slab_height: float | None = None,
        slab_youngs_modulus: float | None = None,
        slab_density: float | None = None,
        half_width: float | None = None,
        slab_bending_stiffness: float | None = None,
        slab_mass: float | None = None,
        slab_layers: Sequence[tuple[float, float, float]] | None = None,
        railpad_damping: float = 0.0,
        foundation_stiffness: float = 0.0,
    ) -> None: ...
    @classmethod
    def thesis_table_4_1(cls, **overrides: Any) -> SlabTrack: ...
    @property
    def kind(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def phase_velocities(self, frequencies: Sequence[float]) -> npt.NDArray[np.float64]: ...

class BeamTrack:
    """A bare rail beam (both rails), optionally on a constant spring."""
    def __init__(
        self, *, rail_bending_stiffness: float, rail_mass: float, foundation_stiffness: float = 0.0
    ) -> None: ...
    @property
    def kind(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def phase_velocities(self, frequencies: Sequence[float]) -> npt.NDArray[np.float64]: ...

Track = Union[BallastedTrack, SlabTrack, BeamTrack]

class Train:
    """Axles as (position behind the front m, load N)."""
    def __init__(self, axles: Sequence[tuple[float, float]]) -> None: ...
    @staticmethod
    def x2000(*, coach_length: float = 24.95, reversed: bool = False) -> Train: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def loads(self) -> npt.NDArray[np.float64]: ...
    @property
    def length(self) -> float: ...
    @property
    def total_load(self) -> float: ...
    def __len__(self) -> int: ...

class WinklerFoundation:
    """k (N/m per m) and c (N s/m per m)."""
    def __init__(self, stiffness: float, viscous_damping: float = 0.0) -> None: ...
    @property
    def stiffness(self) -> float: ...
    @property
    def viscous_damping(self) -> float: ...

class DispersionResult:
    @property
    def critical_speed(self) -> float | None: ...
    @property
    def critical_frequency(self) -> float | None: ...
    @property
    def permissible_speed(self) -> float | None: ...
    @property
    def frequencies(self) -> npt.NDArray[np.float64]: ...
    @property
    def track_phase_velocity(self) -> npt.NDArray[np.float64]: ...
    @property
    def soil_modes(self) -> npt.NDArray[np.float64]: ...
    @property
    def crossings(self) -> list[dict[str, float | int]]: ...
    @property
    def rescanned(self) -> bool: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def message(self) -> str | None: ...

class DafResult:
    @property
    def speeds(self) -> npt.NDArray[np.float64]: ...
    @property
    def daf(self) -> npt.NDArray[np.float64]: ...
    @property
    def max_downward(self) -> npt.NDArray[np.float64]: ...
    @property
    def max_upward(self) -> npt.NDArray[np.float64]: ...
    @property
    def static_max_downward(self) -> float: ...
    @property
    def histories(self) -> list[tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]]: ...
    @property
    def grid(self) -> tuple[float, float]: ...

def critical_speed(
    soil: Soil,
    track: Track,
    frequencies: Floats | None = None,
    *,
    modes: int = 3,
    formulation: str = "fast-delta",
) -> DispersionResult: ...
def speed(case: PathLike) -> DispersionResult: ...
def daf(
    ground: Soil | WinklerFoundation,
    track: Track,
    *,
    speeds: Floats,
    train: Train | None = None,
    layers_per_wavelength: float | None = None,
    contact_half_width: float | None = None,
    window_length: float | None = None,
    max_wavenumber: float | None = None,
    progress: Progress = True,
) -> DafResult: ...
def screen_sites(
    sites: PathLike | dict[str, Any],
    tracks: Sequence[tuple[str, Track]],
    *,
    line_speed: float,
    frequencies: Floats | None = None,
    formulation: str = "fast-delta",
    progress: Progress = True,
) -> dict[str, Any]: ...
def study_profiles(
    tracks: Sequence[tuple[str, Track]],
    *,
    count: int | None = None,
    samples: npt.NDArray[np.int64] | None = None,
    seed: int = 42,
    site: str | None = None,
    frequencies: Floats | None = None,
    formulation: str = "fast-delta",
    progress: Progress = True,
) -> dict[str, Any]: ...
def run(
    case: PathLike,
    out: PathLike | None = None,
    *,
    command: str | None = None,
    progress: Progress = True,
    max_minutes: float = 60.0,
    force: bool = False,
) -> dict[str, Any]: ...
