"""Comfort reactions in public transport, ISO 2631-1:1997 Annex C."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from suspension_env.iso2631 import COMFORT_BANDS, comfort_reactions

NOT = "not uncomfortable"
LITTLE = "a little uncomfortable"
FAIRLY = "fairly uncomfortable"
UNC = "uncomfortable"
VERY = "very uncomfortable"
EXTREMELY = "extremely uncomfortable"


@pytest.mark.parametrize(
    ("aw", "expected"),
    [
        (0.0, (NOT,)),
        (0.3, (NOT,)),
        (0.315, (LITTLE,)),
        (0.4, (LITTLE,)),
        (0.5, (LITTLE, FAIRLY)),
        (0.55, (LITTLE, FAIRLY)),
        (0.63, (LITTLE, FAIRLY)),
        (0.7, (FAIRLY,)),
        (0.9, (FAIRLY, UNC)),
        (1.0, (FAIRLY, UNC)),
        (1.1, (UNC,)),
        (1.3, (UNC, VERY)),
        (1.6, (UNC, VERY)),
        (1.8, (VERY,)),
        (2.0, (VERY,)),  # "greater than 2" is strict
        (2.2, (VERY, EXTREMELY)),
        (2.5, (VERY, EXTREMELY)),
        (3.0, (EXTREMELY,)),
    ],
)
def test_annex_c_ranges(aw: float, expected: tuple[str, ...]) -> None:
    assert comfort_reactions(aw) == expected


def test_accepts_numpy_scalars_and_ints() -> None:
    assert comfort_reactions(np.float64(0.55)) == (LITTLE, FAIRLY)
    assert comfort_reactions(3) == (EXTREMELY,)


@given(st.floats(min_value=0.0, max_value=100.0, allow_nan=False))
def test_one_or_two_labels_in_standard_order(aw: float) -> None:
    labels = comfort_reactions(aw)
    assert 1 <= len(labels) <= 2
    order = [b[0] for b in COMFORT_BANDS]
    idx = [order.index(label) for label in labels]
    assert idx == sorted(idx)
    if len(idx) == 2:
        assert idx[1] == idx[0] + 1


@pytest.mark.parametrize("aw", [-0.1, math.nan, math.inf, -math.inf, "0.5", None, [0.5], True])
def test_invalid_aw(aw: object) -> None:
    wrong_type = isinstance(aw, (str, list, bool)) or aw is None
    with pytest.raises(TypeError if wrong_type else ValueError, match="aw must be a finite real number >= 0"):
        comfort_reactions(aw)  # type: ignore[arg-type]
