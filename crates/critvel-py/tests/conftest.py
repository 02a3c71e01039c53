"""Shared inputs of the tests: the repository's examples and thesis Profile 3."""

from pathlib import Path

import pytest

import critvel

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture
def examples() -> Path:
    return EXAMPLES


@pytest.fixture
def profile3() -> critvel.Soil:
    """Thesis Profile 3 (= Mezher et al. 2016): 2 m of 30 MPa and 4 m of 40 MPa (nu 0.35)
    over a 75 MPa half-space (nu 0.40), all 2000 kg/m3."""
    return critvel.Soil(
        [
            critvel.Layer(2.0, 30e6, 0.35, 2000.0),
            critvel.Layer(4.0, 40e6, 0.35, 2000.0),
            critvel.HalfSpace(75e6, 0.40, 2000.0),
        ]
    )
