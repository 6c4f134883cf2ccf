"""The info of a step, read from the compact info rows the kernels write (:func:`.kernels.finish`).

:class:`InfoReader` knows the blocks of the row (:func:`.kernels.info_layout`) and builds from rows of it the
info arrays of a batch (views, no copy) or the info dict of one env (floats, built by one generated function).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .kernels import CORNER_SIGNALS, info_layout
from .reward import COST_TERMS, REWARD_TERMS


class InfoReader:
    """Reads the compact info rows of a layout.

    Parameters
    ----------
    K : physics steps per control period;  nc : corners
    rotational_keys : the info keys of the comfort channels after the seat's (``"pitch_acceleration"``, ...)
    """

    def __init__(self, K: int, nc: int, rotational_keys: tuple[str, ...]) -> None:
        self.nc = nc
        self.rotational_keys = rotational_keys
        #: the row's blocks (name -> slice; ``"end"``: the width)
        self.blocks = info_layout(len(REWARD_TERMS), K, len(rotational_keys) + 1, nc)
        self.width = self.blocks["end"].stop
        self._at = {k: b.start for k, b in self.blocks.items()}
        #: env's info row (a list of floats) -> its compact info dict
        self.compact_row = _row_builder(self._at, rotational_keys)
        #: the width of the row's head that holds the compact info (:func:`.kernels.info_layout`)
        self.compact_width = self.blocks["rotational"].stop

    def compact_row_after(self, offset: int) -> Callable[[list[float]], dict[str, Any]]:
        """:attr:`compact_row` of a list whose info row starts at ``offset`` (the single env's: its reward, then
        the head of its row)."""
        return _row_builder({k: v + offset for k, v in self._at.items()}, self.rotational_keys)

    def compact(self, info: np.ndarray) -> dict[str, Any]:
        """The info arrays of the rows ``info (n, width)`` without the per-step signals: the reward terms, the
        cost (the cost terms and the bump-stop fraction) and the body accelerations (views of ``info``)."""
        at = self._at
        terms = {name: info[:, at["terms"] + j] for j, name in enumerate(REWARD_TERMS)}
        out = {"reward_terms": terms,
               "cost": {**{name: terms[name] for name in COST_TERMS}, "bump_stop": info[:, at["bump_stop"]]},
               "body_acceleration": info[:, at["body_acceleration"]],
               "weighted_acceleration": info[:, at["weighted_acceleration"]]}
        for j, key in enumerate(self.rotational_keys):
            out[key] = info[:, at["rotational"] + j]
        return out

    def arrays(self, info: np.ndarray) -> dict[str, Any]:
        """:meth:`compact` and the per-step signals: the seat acceleration at every sample and, per corner, the
        signals of :data:`~.kernels.CORNER_SIGNALS` (``contact`` as booleans)."""
        d = self.compact(info)
        d["body_acceleration_samples"] = info[:, self.blocks["body_acceleration_samples"]]
        o, nc = self.blocks["corners"].start, self.nc
        for j, key in enumerate(CORNER_SIGNALS):
            d[key] = info[:, o + j * nc : o + (j + 1) * nc]
        d["contact"] = d["contact"] > 0.5
        return d

    def row(self, info: np.ndarray, signals: bool) -> dict[str, Any]:
        """The info dict of one env from its row ``info (width,)``: floats, and with ``signals`` the per-step
        signals as small arrays (views of ``info``)."""
        res = self.compact_row(info.tolist())
        if signals:
            res["body_acceleration_samples"] = info[self.blocks["body_acceleration_samples"]]
            corners = list(info[self.blocks["corners"]].reshape(len(CORNER_SIGNALS), self.nc))
            res.update(zip(CORNER_SIGNALS, corners, strict=True))
            res["contact"] = corners[-1] > 0.5
        return res


def _row_builder(at: dict[str, int], rot_keys: tuple[str, ...]) -> Callable[[list[float]], dict[str, Any]]:
    """A function from an env's compact info row (a list of floats; its blocks start at ``at``) to its step info:
    the reward terms, the cost (the cost terms and the bump-stop fraction) and the body accelerations.

    Generated once per layout as a single dict display (as :mod:`dataclasses` generates its methods): with
    constant keys it is about half the time of building the same dicts with ``dict(zip(...))`` (measured), and
    the single env builds one per step."""
    terms = ", ".join(f"{name!r}: v[{at['terms'] + j}]" for j, name in enumerate(REWARD_TERMS))
    cost = ", ".join([*(f"{name!r}: v[{at['terms'] + REWARD_TERMS.index(name)}]" for name in COST_TERMS),
                      f"'bump_stop': v[{at['bump_stop']}]"])
    rot = "".join(f", {key!r}: v[{at['rotational'] + j}]" for j, key in enumerate(rot_keys))
    src = (f"lambda v: {{'reward_terms': {{{terms}}}, 'cost': {{{cost}}}, 'body_acceleration': "
           f"v[{at['body_acceleration']}], 'weighted_acceleration': v[{at['weighted_acceleration']}]{rot}}}")
    return eval(src, {})  # type: ignore[no-any-return]  # noqa: S307  (keys are the package's own names)
