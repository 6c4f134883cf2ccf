"""Batch synthesis of ISO 8608 roads: many episodes' roads made together, each the same to the bit as when made alone.

:func:`iso8608_roads` makes a batch of single-track :class:`~suspension_env.roads.iso8608.ISO8608` roads and
:func:`iso8608_pairs` a batch of two-track :class:`~suspension_env.roads.tracks.ISO8608Pair` roads (the vector
envs' resets, :data:`~suspension_env.roads.registry.SYNTHESES` ``"fft"``): the roads of one FFT length share the
inverse FFT calls (:func:`fft_chunks`), and their objects are made without a constructor per road
(:func:`batch_of`, after :func:`check_batch`). The spectrum and the synthesis of one road are
:mod:`suspension_env.roads.iso8608`'s, the coherence of two tracks :mod:`suspension_env.roads.tracks`'s.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import fields
from typing import Any, TypeVar

import numpy as np

from suspension_env import validation
from suspension_env.roads.grid import GridRoad, _UniformGridRoad
from suspension_env.roads.iso8608 import (
    _MIN_PERIODS,
    ISO8608,
    _bins,
    _check_length,
    _check_synthesis,
    _grid_intervals,
    _harmonics,
    _profiles,
    _synthesise,
    synthesis_values,
)
from suspension_env.roads.tracks import ISO8608Pair, _check_coherence, _pair_phases


def iso8608_roads(road_classes: Sequence[str], lengths: Sequence[float], rngs: Sequence[np.random.Generator], *,
                  gd_n0: float | None = None, start: float = 0.0) -> list[ISO8608]:
    """A batch of ISO 8608 roads (:class:`~suspension_env.roads.iso8608.ISO8608`), synthesised together: one
    inverse FFT call for up to 64 of them.

    Road ``j`` is ``ISO8608(road_classes[j], length=lengths[j], rng=rngs[j], gd_n0=gd_n0, start=start)`` to
    the bit (the same draws from ``rngs[j]``, the same FFT length and bins), made without a Python-level
    synthesis per road: up to 64 roads of one FFT length (all of them unless some are longer than 16 periods
    of the longest wavelength, 1455 m) share one inverse FFT call (as
    :func:`~suspension_env.roads.iso8608.iso8608_profiles` makes it), and
    each keeps the first grid points of its row of the result (its heights, grid and cell slopes are read-only
    views of arrays made for the call).

    Parameters
    ----------
    road_classes : sequence of str
        ISO 8608 class of each road (``"A"`` ... ``"H"``).
    lengths : sequence of float
        Minimum length of each road (m), > 0.
    rngs : sequence of numpy.random.Generator
        The generator of each road (advanced by its synthesis).
    gd_n0 : float, optional
        Explicit degree of roughness Gd(n0) (m^3) for every road, overriding the class means.
    start : float, default 0.0
        Position of every road's first grid point (m).

    Returns
    -------
    list of ISO8608
        One road per class, length and generator, in their order.

    Raises
    ------
    TypeError
        If ``road_classes`` is not a list or tuple, or a generator is not a ``numpy.random.Generator``.
    ValueError
        If the three sequences differ in length, or a class, length or ``gd_n0`` is invalid (as for
        :class:`~suspension_env.roads.iso8608.ISO8608`).
    """
    roads: list[ISO8608] = batch_of(ISO8608, {"gd_n0": gd_n0, "start": start}, road_classes=road_classes,
                                     lengths=lengths, rngs=rngs)
    for rows, n_points, spectrum in fft_chunks(roads, 1):
        first = roads[rows[0]]
        gd = np.array([roads[j].effective_gd_n0 for j in rows])
        heights = _profiles([rngs[j] for j in rows], n_points, first.dx, gd, first.waviness, float(first.n_min),
                            float(first.n_max), first.fade_in, spectrum)
        _UniformGridRoad._store_grids([roads[j] for j in rows], first.start, first.dx, heights,
                                      [_grid_intervals(roads[j].length, first.dx) + 1 for j in rows])
    return roads


#: Profiles per inverse-FFT call of a batch synthesis (the FFT's speed per profile is flat from about 16 on).
_BATCH = 64

_Made = TypeVar("_Made")


def batch_of(cls: type[_Made], common: dict[str, object], road_classes: Sequence[str],
              rngs: Sequence[np.random.Generator], **varying: Sequence[object]) -> list[_Made]:
    """The objects of a batch synthesis (:func:`iso8608_roads`, :func:`iso8608_pairs`),
    heights not yet set: of the frozen dataclass ``cls``, made without ``__init__``, object ``j`` with the fields'
    defaults, ``common``, ``road_class=road_classes[j]``, ``rng=rngs[j]`` and the ``j``-th value of each of
    ``varying``; checked and normalised by ``cls._normalise``, its length checked against ``dx`` and ``fade_in`` as
    its synthesis checks it. Objects whose values other than the generator are the same numbers and strings are
    normalised once and share the result (a batch of one class and length: one normalisation). The arguments
    are checked first (``TypeError``, ``ValueError`` naming them)."""
    check_batch(road_classes, rngs, varying)
    defaults = [(f.name, f.default) for f in fields(cls) if f.init]  # type: ignore[arg-type]  # a dataclass
    names = ("road_class", *(name[:-1] for name in varying))  # lengths -> length, track_widths -> track_width
    done: dict[tuple[object, ...], dict[str, object]] = {}
    out = []
    for j, rng in enumerate(rngs):
        obj: Any = object.__new__(cls)
        key = (road_classes[j], *(v[j] for v in varying.values()))
        cached = all(isinstance(v, (str, int, float)) for v in key)
        fields_ = done.get(key) if cached else None
        if fields_ is None:
            for name, value in (*defaults, *common.items(), *zip(names, key, strict=True)):
                object.__setattr__(obj, name, value)
            obj._normalise()
            _check_length(obj.length, obj.dx, obj.fade_in)
            fields_ = dict(vars(obj))
            if cached:
                done[key] = fields_
        vars(obj).update(fields_, rng=rng)
        out.append(obj)
    return out


def check_batch(road_classes: Sequence[str], rngs: Sequence[np.random.Generator],
                 varying: dict[str, Sequence[object]]) -> None:
    """The arguments of a batch of roads: ``road_classes`` a list or tuple, every sequence of ``varying`` (name ->
    values) and ``rngs`` one entry per road, and the generators ``numpy.random.Generator`` (``TypeError``,
    ``ValueError`` naming them)."""
    if isinstance(road_classes, str) or not isinstance(road_classes, (list, tuple)):
        raise TypeError(f"road_classes must be a list of ISO 8608 class letters (one per road), got {road_classes!r}")
    sizes = {"road_classes": len(road_classes), **{name: len(v) for name, v in varying.items()}, "rngs": len(rngs)}
    if len(set(sizes.values())) > 1:
        raise ValueError(f"{', '.join(list(sizes)[:-1])} and rngs must have one entry per road, got "
                         f"{', '.join(str(v) for v in list(sizes.values())[:-1])} and {len(rngs)}")
    if not all(isinstance(g, np.random.Generator) for g in rngs):
        raise TypeError(f"rngs must hold numpy.random.Generator objects, got {rngs!r}")


def fft_chunks(roads: Sequence[Any], tracks: int) -> Iterator[tuple[list[int], int, np.ndarray]]:
    """The inverse-FFT calls of a batch synthesis of ``roads`` (``tracks`` profiles each, the same grid and band;
    their lengths checked first, as each road's synthesis checks its own): ``(rows, n_points, spectrum)``, the
    roads of a call (indices), the grid points of the longest of them and a zeroed spectrum buffer of their
    ``tracks * len(rows)`` profiles. The roads of one FFT length share the calls (a road longer than 16 periods of
    the longest wavelength, 1455 m at the defaults, has a longer FFT) and the buffer (its bins are rewritten, the
    rest stays zero); a call holds at most :data:`_BATCH` profiles and no more than ``validation.MAX_BYTES``
    allows (1.2 MB a profile at 1455 m), so that a batch synthesises whatever one road of it can."""
    if not roads:
        return
    first = roads[0]
    dx, w, lo, hi = first.dx, first.waviness, float(first.n_min), float(first.n_max)
    _check_synthesis(max(road.length for road in roads), dx, w, lo, hi, first.fade_in, tracks)
    groups: dict[int, list[int]] = {}
    points = [_grid_intervals(road.length, dx) + 1 for road in roads]
    for j, n_points in enumerate(points):
        groups.setdefault(_bins(n_points, dx, w, lo, hi)[0], []).append(j)
    for n_fft, same_fft in groups.items():
        per_road = 8.0 * synthesis_values(tracks) * max(max(points[j] for j in same_fft), _MIN_PERIODS / (lo * dx))
        batch = max(1, min(_BATCH // tracks, int(validation.MAX_BYTES // per_road)))
        spectrum = np.zeros((tracks * min(batch, len(same_fft)), n_fft // 2 + 1), dtype=np.complex128)
        for c in range(0, len(same_fft), batch):
            rows = same_fft[c : c + batch]
            yield rows, max(points[j] for j in rows), spectrum[: tracks * len(rows)]


def iso8608_pairs(road_classes: Sequence[str], lengths: Sequence[float], track_widths: Sequence[float],
                  rngs: Sequence[np.random.Generator], *, gd_n0: float | None = None, start: float = 0.0,
                  coherence: str = "isotropic") -> list[ISO8608Pair]:
    """A batch of two-track roads (:class:`~suspension_env.roads.tracks.ISO8608Pair`), synthesised together: one
    inverse FFT call for up to 32 of them (64
    profiles).

    Pair ``j`` is ``ISO8608Pair(road_classes[j], length=lengths[j], track_width=track_widths[j], rng=rngs[j],
    gd_n0=gd_n0, start=start, coherence=coherence)`` to the bit (the same draws from ``rngs[j]`` in the same
    order, the same FFT length and bins), made as :func:`iso8608_roads` makes single
    tracks: the pairs of one FFT length share the inverse FFT calls, each track keeps the first grid points of
    its row (read-only views), and the tracks' grids and cell slopes are made as one array each.

    Raises
    ------
    TypeError
        If ``road_classes`` is not a list or tuple, a generator is not a ``numpy.random.Generator`` or
        ``coherence`` is not a str.
    ValueError
        If the sequences differ in length, or a class, length, track width, ``gd_n0`` or ``coherence`` is
        invalid (as for :class:`~suspension_env.roads.tracks.ISO8608Pair`).
    """
    model = _check_coherence(coherence)
    pairs: list[ISO8608Pair] = batch_of(ISO8608Pair, {"gd_n0": gd_n0, "start": start, "coherence": model},
                                         road_classes=road_classes, lengths=lengths, track_widths=track_widths,
                                         rngs=rngs)
    for rows, n_points, spectrum in fft_chunks(pairs, 2):
        first = pairs[rows[0]]
        dx, w = first.dx, first.waviness
        gd = np.repeat([pairs[j].effective_gd_n0 for j in rows], 2)
        n_fft, k, amplitude, amp_rows = _harmonics(n_points, dx, gd, w, float(first.n_min), float(first.n_max))
        phase = np.empty((2 * len(rows), k.size))
        for r, j in enumerate(rows):
            _pair_phases(rngs[j], model, n_fft, dx, pairs[j].track_width, w, k, phase[2 * r : 2 * r + 2])
        heights = _synthesise(n_fft, k, amplitude, phase, n_points, dx, first.fade_in, rows=amp_rows,
                              spectrum=spectrum)
        if not np.isfinite(heights).all():  # as GridRoad checks its heights
            raise ValueError("heights must contain only finite heights (m); got NaN or infinity")
        tracks = [object.__new__(GridRoad) for _ in range(2 * len(rows))]
        for road in tracks:
            vars(road).update(dx=dx, start=first.start)
        _UniformGridRoad._store_grids(tracks, first.start, dx, heights,
                                      [_grid_intervals(pairs[j].length, dx) + 1 for j in rows for _ in (0, 1)])
        for r, j in enumerate(rows):
            object.__setattr__(pairs[j], "left", tracks[2 * r])
            object.__setattr__(pairs[j], "right", tracks[2 * r + 1])
    return pairs
