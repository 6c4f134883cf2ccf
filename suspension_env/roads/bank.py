"""A bank of ISO 8608 roads, synthesised once, from which episodes draw windows: resets without a synthesis.

Today's episode road (:func:`~suspension_env.roads.iso8608.iso8608_roads`) is the first ``n_points`` samples
of one period of a random-phase harmonic sum, ``h(x) = sum_k a_k cos(2 pi k x / P + phi_k)``, on an FFT of
``n_fft`` points (``P = n_fft dx``, at least 16 periods of the longest wavelength: 1458 m at the defaults),
faded in over its first 10 m. Synthesising it costs an inverse FFT of ``n_fft`` points per episode, about
6 times the episode's own length.

A :class:`RoadBank` holds ``rows`` such periods (pairs of tracks for a two-track car), synthesised once per
process and grid by that same function, without the fade-in and at the unit roughness ``Gd(n0) = 1 m^3``.
An episode draws, from its own generator, a row, an offset ``o`` and a direction, and its road is the window
``n_points`` long at ``o`` of that row (read backwards for the reverse direction), scaled by
``sqrt(Gd(n0) / 1 m^3)`` and faded in as today's. Each episode's road has **exactly** today's distribution:

* a window at offset ``o`` of one period is the harmonic sum with the phases ``phi_k + 2 pi k o / n_fft``,
  again independent and uniform (the draw of ``o`` is independent of the bank), so a window of the
  periodic profile is distributed as its first samples;
* read backwards, it has the phases ``-phi_k``, again independent and uniform;
* the amplitudes ``a_k = sqrt(2 Gd(n_k) dn_k)`` scale with ``sqrt(Gd(n0))``, the bins and ``n_fft`` are
  today's (the bank's period is today's FFT length);
* the two tracks of a pair share the offset and the direction: their phase offsets ``theta_k``, and so
  their coherence, are those of :func:`~suspension_env.roads.tracks.iso8608_track_pair` (backwards,
  ``-theta_k``, which has the same distribution: ``theta_k`` is symmetric about 0).

What differs from today is the joint distribution of episodes: two windows that overlap in one row share
their road. A window of ``L`` m in a bank of ``rows`` periods of ``P`` m overlaps a given other window of
the same direction with probability ``< 2 L / (rows (P - L))``, 0.0016 for a 240 m episode (the quarter car
at 20 m/s) in the default bank of 256 periods; two windows more than a few correlation lengths apart (the
height's autocorrelation at the defaults falls to 0 at 17 m and stays below 0.1 of the variance beyond
about 45 m) are practically independent. The bank holds ``rows x P`` = 373 km of distinct road per track
(the pair bank 187 km), each of it driven both ways: about 3000 disjoint 240 m episodes. A policy trained
for much longer than that many episodes (3 M steps of 10 ms) sees every stretch of the bank several times.

The bank depends on the grid and band (``dx``, ``waviness``, ``n_min``, ``n_max``), for a pair on the track
width and the coherence model, and on :data:`BANK_SEED`, never on an episode's seed: the same episode seed
gives the same road. Banks are kept per process (the last :data:`_KEPT` of them).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from suspension_env.jit import jit as _jit
from suspension_env.roads._validation import as_positive, as_real
from suspension_env.roads.iso8608 import (
    FADE_IN_DEFAULT,
    N_MAX_DEFAULT,
    N_MIN_DEFAULT,
    GridRoad,
    _bins,
    _check_batch,
    _check_length,
    _check_synthesis,
    _grid_intervals,
    _normalize_class,
    _taper,
    _UniformGridRoad,
    gd_n0_for_class,
    iso8608_profiles,
)
from suspension_env.roads.tracks import RoadPair, _check_coherence, iso8608_track_pair
from suspension_env.validation import check_memory

#: Periods in a single-track bank and in a pair bank (each about 60 MB at the default grid: 29 160 points).
BANK_ROWS = 256
BANK_PAIRS = 128

#: Seed of every bank (with the bank's track count); an episode's seed only picks its window.
BANK_SEED = 8608

#: Degree of roughness Gd(n0) of the bank (m^3): an episode's window is scaled by sqrt(Gd(n0) / GD_UNIT).
GD_UNIT = 1.0

# Banks kept per process (a bank per grid, band and, for a pair, track width and coherence model).
_KEPT = 4
# Bank rows synthesised per call (bounds the synthesis's temporaries to 32 rows' worth).
_CHUNK = 32


@dataclass(frozen=True, eq=False)
class RoadBank:
    """``rows`` periods of ISO 8608 road (or of pairs of tracks), at ``Gd(n0) = GD_UNIT``, without fade-in.

    Made by :func:`road_bank`; see the module docstring for what a window of it is.

    Attributes
    ----------
    heights : numpy.ndarray
        Heights (m) at ``Gd(n0) = GD_UNIT``, read-only, shape ``(rows * tracks, period)``: row ``r`` of track
        ``t`` is ``heights[r * tracks + t]``; sample ``i`` at ``i * dx``.
    tracks : int
        1, or 2 for a pair (left, right).
    dx : float
        Grid spacing (m).
    """

    heights: np.ndarray
    tracks: int
    dx: float

    @property
    def rows(self) -> int:
        """Periods in the bank (pairs of tracks for a pair bank)."""
        return self.heights.shape[0] // self.tracks

    @property
    def period(self) -> int:
        """Grid points of one period (today's FFT length of the grid and band)."""
        return self.heights.shape[1]


@functools.lru_cache(maxsize=_KEPT)
def road_bank(dx: float = 0.05, waviness: float = 2.0, n_min: float = N_MIN_DEFAULT, n_max: float = N_MAX_DEFAULT,
              track_width: float | None = None, coherence: str = "isotropic") -> RoadBank:
    """The bank of a grid and band (of pairs of tracks ``track_width`` m apart, if given), synthesised on first
    use by :func:`~suspension_env.roads.iso8608.iso8608_profiles` (pairs: by
    :func:`~suspension_env.roads.tracks.iso8608_track_pair`), row ``r`` from the ``r``-th generator spawned from
    ``SeedSequence([BANK_SEED, tracks])``, and kept.

    Raises
    ------
    ValueError
        For a grid or band outside the ranges of the synthesis (naming it), or a bank beyond
        ``validation.MAX_BYTES``.
    """
    w = as_positive("waviness", waviness)
    n_fft = _bins(2, as_positive("dx", dx, "m"), w, float(n_min), float(n_max))[0]
    length = (n_fft - 1) * dx  # m: n_fft grid points, one whole period
    tracks, rows = (1, BANK_ROWS) if track_width is None else (2, BANK_PAIRS)
    _check_synthesis(length, dx, w, n_min, n_max, 0.0, tracks * min(rows, _CHUNK))
    check_memory([(f"road bank: {rows} x {tracks} track(s) of {n_fft} points (dx {dx:g} m)", rows * tracks * n_fft,
                   "road grid points", 1.0)], "raise dx or n_min, or use road.synthesis 'fft'")
    seeds = np.random.SeedSequence([BANK_SEED, tracks]).spawn(rows)
    heights = np.empty((rows * tracks, n_fft))
    if tracks == 1:
        for c in range(0, rows, _CHUNK):
            gens = [np.random.default_rng(s) for s in seeds[c : c + _CHUNK]]
            heights[c : c + len(gens)] = iso8608_profiles(gens, len(gens), length, dx, GD_UNIT, w, n_min, n_max, 0.0)
    else:
        model, width = _check_coherence(coherence), as_positive("track_width", track_width, "m")
        for r, s in enumerate(seeds):
            heights[2 * r : 2 * r + 2] = iso8608_track_pair(np.random.default_rng(s), length, width, dx, GD_UNIT, w,
                                                            n_min, n_max, 0.0, model)
    if heights.shape[1] != n_fft:  # pragma: no cover - the synthesis makes n_fft points of an n_fft-point grid
        raise AssertionError(f"the bank's rows have {heights.shape[1]} points, not one period of {n_fft}")
    heights.setflags(write=False)
    return RoadBank(heights, tracks, float(dx))


def bank_roads(road_classes: Sequence[str], lengths: Sequence[float], rngs: Sequence[np.random.Generator], *,
               gd_n0: float | None = None, start: float = 0.0) -> list[GridRoad]:
    """Episode roads drawn from the bank (:func:`road_bank`): the arguments and checks of
    :func:`~suspension_env.roads.iso8608.iso8608_roads`, one draw from each generator instead of a synthesis.

    Road ``j`` is a :class:`~suspension_env.roads.GridRoad` from ``start`` covering ``lengths[j]`` m, the
    window of the bank that one integer drawn from ``rngs[j]`` picks (row, offset, direction), scaled to
    ``gd_n0`` or the class mean of ``road_classes[j]`` and faded in over its first 10 m as
    :class:`~suspension_env.roads.ISO8608` is; see the module docstring for its distribution.

    Raises
    ------
    TypeError, ValueError
        As :func:`~suspension_env.roads.iso8608.iso8608_roads`; ``ValueError`` also for a road longer than
        the bank's period (naming the length: use road.synthesis ``fft``).
    """
    _check_batch(road_classes, rngs, {"lengths": lengths})
    bank = road_bank()
    heights, slopes, points = _windows(bank, road_classes, lengths, rngs, gd_n0, start)
    roads = [_grid_road(bank.dx, start) for _ in rngs]
    _UniformGridRoad._store_grids(roads, start, bank.dx, heights, points.tolist(), slopes)
    return roads


def bank_pairs(road_classes: Sequence[str], lengths: Sequence[float], track_widths: Sequence[float],
               rngs: Sequence[np.random.Generator], *, gd_n0: float | None = None, start: float = 0.0,
               coherence: str = "isotropic") -> list[RoadPair]:
    """Episode pairs of tracks drawn from the pair bank of their track width: the arguments and checks of
    :func:`~suspension_env.roads.tracks.iso8608_pairs`, the windows of :func:`bank_roads` (both tracks of a pair
    share theirs). One bank per track width (:data:`_KEPT` are kept): a vehicle randomization that varies the
    track width would synthesise a bank at nearly every reset, and is refused.

    Raises
    ------
    TypeError, ValueError
        As :func:`~suspension_env.roads.tracks.iso8608_pairs` and :func:`bank_roads`; ``ValueError`` also for
        more than :data:`_KEPT` track widths in one call.
    """
    model = _check_coherence(coherence)
    _check_batch(road_classes, rngs, {"lengths": lengths, "track_widths": track_widths})
    widths = [as_positive("track_width", b, "m") for b in track_widths]
    if len(set(widths)) > _KEPT:
        raise ValueError(f"road.synthesis 'bank' keeps a pair bank per track width, at most {_KEPT}; got "
                         f"{len(set(widths))} track widths in one reset (a vehicle randomization of the track?): "
                         "use road.synthesis 'fft'")
    pairs: list[RoadPair] = [None] * len(rngs)  # type: ignore[list-item]
    for width in dict.fromkeys(widths):
        rows = [j for j, b in enumerate(widths) if b == width]
        bank = road_bank(track_width=width, coherence=model)
        heights, slopes, points = _windows(bank, [road_classes[j] for j in rows], [lengths[j] for j in rows],
                                           [rngs[j] for j in rows], gd_n0, start)
        tracks = [_grid_road(bank.dx, start) for _ in range(2 * len(rows))]
        _UniformGridRoad._store_grids(tracks, start, bank.dx, heights, np.repeat(points, 2).tolist(), slopes)
        for r, j in enumerate(rows):
            pairs[j] = RoadPair(tracks[2 * r], tracks[2 * r + 1])
    return pairs


def _grid_road(dx: float, start: float) -> GridRoad:
    """A :class:`GridRoad` whose grid is set afterwards (by ``_store_grids``)."""
    road = object.__new__(GridRoad)
    vars(road).update(dx=dx, start=start)
    return road


def _windows(bank: RoadBank, road_classes: Sequence[str], lengths: Sequence[float],
             rngs: Sequence[np.random.Generator], gd_n0: float | None, start: float
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The episodes' windows of ``bank``: heights ``(n * tracks, n_max)`` (m), their cell slopes
    ``(n * tracks, n_max - 1)`` and each episode's grid points (its rows are zero beyond them)."""
    as_real("start", start)
    gd_fixed = None if gd_n0 is None else as_positive("gd_n0", gd_n0, "m^3")
    dx, period, tracks = bank.dx, bank.period, bank.tracks
    scale_of: dict[str, float] = {}
    points_of: dict[object, int] = {}
    n = len(rngs)
    points = np.empty(n, dtype=np.int64)
    scale = np.empty(n)
    choice = np.empty(n, dtype=np.int64)
    for j, (road_class, length, rng) in enumerate(zip(road_classes, lengths, rngs, strict=True)):
        if road_class not in scale_of:
            gd = gd_fixed if gd_fixed is not None else gd_n0_for_class(_normalize_class(road_class))
            scale_of[road_class] = math.sqrt(gd / GD_UNIT)
        if length not in points_of:
            length_m = as_positive("length", length, "m")
            _check_length(length_m, dx, FADE_IN_DEFAULT)
            count = _grid_intervals(length_m, dx) + 1
            if count > period:
                raise ValueError(f"length {length_m:g} m is longer than the road bank's period {(period - 1) * dx:g} m "
                                 "(a window would repeat the road); use road.synthesis 'fft'")
            points_of[length] = count
        points[j], scale[j] = points_of[length], scale_of[road_class]
        # one draw: the row, the offset (the window inside one period) and the direction
        choice[j] = rng.integers(0, bank.rows * (period - points[j] + 1) * 2)
    reverse, rest = choice % 2, choice // 2
    offsets, rows = rest % (period - points + 1), rest // (period - points + 1)
    n_max = int(points.max())
    x_grid = start + dx * np.arange(n_max)  # as _store_grids makes it, for the same slopes
    heights = np.empty((n * tracks, n_max))
    slopes = np.empty((n * tracks, n_max - 1))
    src = (rows[:, None] * tracks + np.arange(tracks)).reshape(-1)
    each = np.repeat
    _fill_windows(bank.heights, src, each(offsets, tracks), each(reverse, tracks), each(points, tracks),
                  each(scale, tracks), _taper(n_max, dx, FADE_IN_DEFAULT), np.diff(x_grid), heights, slopes)
    return heights, slopes, points


@_jit()
def _fill_windows(bank: np.ndarray, src: np.ndarray, offsets: np.ndarray, reverse: np.ndarray, points: np.ndarray,
                  scale: np.ndarray, taper: np.ndarray, steps: np.ndarray, heights: np.ndarray, slopes: np.ndarray
                  ) -> None:  # pragma: no cover - compiled
    """``heights[j, i]`` = ``scale[j] * bank[src[j], offsets[j] + i]`` (``+ points[j] - 1 - i`` if ``reverse[j]``)
    times the fade-in ``taper[i]`` (1 beyond it) for ``i < points[j]``, 0 beyond; ``slopes[j, i]`` = the cell
    slope ``(heights[j, i + 1] - heights[j, i]) / steps[i]``."""
    for j in range(src.size):
        row, o, n, a, out = bank[src[j]], offsets[j], points[j], scale[j], heights[j]
        if reverse[j]:
            for i in range(n):
                out[i] = a * row[o + n - 1 - i]
        else:
            for i in range(n):
                out[i] = a * row[o + i]
        for i in range(min(n, taper.size)):
            out[i] *= taper[i]
        for i in range(n, out.size):
            out[i] = 0.0
        for i in range(out.size - 1):
            slopes[j, i] = (out[i + 1] - out[i]) / steps[i]
