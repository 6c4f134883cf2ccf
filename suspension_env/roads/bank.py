"""A bank of ISO 8608 roads, synthesised once, from which episodes draw windows: resets without a synthesis.

Today's episode road (:func:`~suspension_env.roads.batch.iso8608_roads`) is the first ``n_points`` samples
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
the same direction with probability ``< 2 L / (rows (P - L))``, 0.0015 for a 245 m episode road (the quarter
car at 20 m/s, warm-up included) in the default bank of 256 periods: among 1024 cars, each overlaps about 0.7
others in the same direction and 0.7 more driven the other way (1.42 in all, counted over 1024 seeds).
Windows that do not overlap are nearly uncorrelated: the height's autocorrelation at the default band falls
to 0 at 13 m and to -0.35 at 28 m, and its ringing from the band's sharp low cut (91 m waves) stays below
0.06 of the variance at lags of 240 m to 730 m. The bank holds ``rows x P`` = 373 km of
distinct road per track (the pair bank 187 km), each stretch driven both ways: about 3000 disjoint 245 m
episodes (1500 for a pair). A policy trained for much longer than that many episodes (3 M steps of 10 ms)
sees every stretch of the bank several times.

An episode's road (:class:`BankWindow`) copies nothing: the reset samples it under the wheels straight from
the bank (:func:`~suspension_env.roads.interpolation.window_moving`), so a reset of 1024 cars makes its roads
in milliseconds, and the episodes hold no road arrays of their own.

The bank depends on the grid and band (``dx``, ``waviness``, ``n_min``, ``n_max``), for a pair on the track
width and the coherence model, and on :data:`BANK_SEED`, never on an episode's seed: the same episode seed
gives the same road. Banks are kept per process (the last :data:`_KEPT` of them).
"""

from __future__ import annotations

import functools
import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from suspension_env.roads._validation import as_positive, as_real
from suspension_env.roads.batch import check_batch
from suspension_env.roads.grid import _UniformGridRoad
from suspension_env.roads.interpolation import window_moving
from suspension_env.roads.iso8608 import (
    FADE_IN_DEFAULT,
    N_MAX_DEFAULT,
    N_MIN_DEFAULT,
    _bins,
    _check_length,
    _check_synthesis,
    _grid_intervals,
    _normalize_class,
    _taper,
    gd_n0_for_class,
    iso8608_profiles,
)
from suspension_env.roads.pair import RoadPair
from suspension_env.roads.tracks import _check_coherence, iso8608_track_pair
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
    slopes : numpy.ndarray
        Their cell slopes (m/m), ``diff(heights) / diff(dx * arange(period))`` per row, read-only.
    tracks : int
        1, or 2 for a pair (left, right).
    dx : float
        Grid spacing (m).
    """

    heights: np.ndarray
    slopes: np.ndarray
    tracks: int
    dx: float
    key: tuple[Any, ...] = field(default=(), repr=False)  # the arguments of road_bank that made it

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled (and deep-copied) as the call of :func:`road_bank` that made it: the bank is seeded, so that
        call makes it again (or returns the process's own)."""
        return road_bank, self.key

    @property
    def rows(self) -> int:
        """Periods in the bank (pairs of tracks for a pair bank)."""
        return self.heights.shape[0] // self.tracks

    @property
    def period(self) -> int:
        """Grid points of one period (today's FFT length of the grid and band)."""
        return self.heights.shape[1]


def road_bank(dx: float = 0.05, waviness: float = 2.0, n_min: float = N_MIN_DEFAULT, n_max: float = N_MAX_DEFAULT,
              track_width: float | None = None, coherence: str = "isotropic") -> RoadBank:
    """The bank of a grid and band (of pairs of tracks ``track_width`` m apart, if given), synthesised on first
    use by :func:`~suspension_env.roads.iso8608.iso8608_profiles` (pairs: by
    :func:`~suspension_env.roads.tracks.iso8608_track_pair`), row ``r`` from the ``r``-th generator spawned from
    ``SeedSequence([BANK_SEED, tracks])``, and kept (the last :data:`_KEPT`, whichever way they were asked for).

    Raises
    ------
    ValueError
        For a grid or band outside the ranges of the synthesis (naming it), or a bank beyond
        ``validation.MAX_BYTES``.
    """
    width = None if track_width is None else as_positive("track_width", track_width, "m")
    with _MAKING:  # made once when several threads ask for it at once (a reset in parts, envs.threads)
        return _bank(as_positive("dx", dx, "m"), as_positive("waviness", waviness), as_positive("n_min", n_min, "cycles/m"),
                     as_positive("n_max", n_max, "cycles/m"), width, coherence if width is not None else "isotropic")


_MAKING = threading.Lock()


@functools.lru_cache(maxsize=_KEPT)
def _bank(dx: float, w: float, n_min: float, n_max: float, track_width: float | None, coherence: str) -> RoadBank:
    """:func:`road_bank` of checked, normalised arguments (the cache's key)."""
    _check_synthesis(2.0 * dx, dx, w, n_min, n_max, 0.0)  # the band and the grid's Nyquist frequency
    n_fft = _bins(2, dx, w, n_min, n_max)[0]
    length = (n_fft - 1) * dx  # m: n_fft grid points, one whole period
    tracks, rows = (1, BANK_ROWS) if track_width is None else (2, BANK_PAIRS)
    _check_synthesis(length, dx, w, n_min, n_max, 0.0, tracks * min(rows, _CHUNK))  # a chunk's temporaries
    check_memory([(f"road bank: {rows} x {tracks} track(s) of {n_fft} points (dx {dx:g} m)", rows * tracks * n_fft,
                   "road grid points", 2.0)], "raise dx or n_min, or use road.synthesis 'fft'")  # heights, slopes
    seeds = np.random.SeedSequence([BANK_SEED, tracks]).spawn(rows)
    heights = np.empty((rows * tracks, n_fft))
    if track_width is None:
        for c in range(0, rows, _CHUNK):
            gens = [np.random.default_rng(s) for s in seeds[c : c + _CHUNK]]
            heights[c : c + len(gens)] = iso8608_profiles(gens, len(gens), length, dx, GD_UNIT, w, n_min, n_max, 0.0)
    else:
        model = _check_coherence(coherence)
        for r, s in enumerate(seeds):
            heights[2 * r : 2 * r + 2] = iso8608_track_pair(np.random.default_rng(s), length, track_width, dx, GD_UNIT,
                                                            w, n_min, n_max, 0.0, model)
    slopes = np.diff(heights, axis=1) / np.diff(dx * np.arange(n_fft))
    for arr in (heights, slopes):
        arr.setflags(write=False)
    return RoadBank(heights, slopes, tracks, dx, (dx, w, n_min, n_max, track_width, coherence))


@dataclass(frozen=True, eq=False)
class BankWindow(_UniformGridRoad):
    """An episode's road drawn from a :class:`RoadBank`: a grid road (as :class:`~suspension_env.roads.GridRoad`:
    linear interpolation between the heights with the cell slopes, grid points as breakpoints, ``ValueError``
    off the grid) on the grid ``start + dx * i``, ``i < points``, whose heights are ``scale`` times the bank row
    ``row``'s from ``offset`` (backwards if ``reverse``), faded in.

    Its cell slopes are those of its heights, ``diff(h) / diff(x)``, in the fade-in (``taper``, the fade-in's
    values up to its first 1), and beyond it ``scale`` times the bank's (``-scale`` times, backwards). An env's
    reset samples it under the wheels straight from the bank (:meth:`sample_moving`,
    :func:`~suspension_env.roads.interpolation.window_moving`); its grid, heights and cell slopes are made by
    the same formulas when first read, so that :meth:`height` gives the same values. Equality is identity.
    """

    bank: RoadBank = field(repr=False)
    row: int  # row of bank.heights
    offset: int  # grid points
    points: int
    reverse: bool
    scale: float  # sqrt(Gd(n0) / GD_UNIT)
    dx: float  # m
    start: float  # m
    taper: np.ndarray = field(repr=False)  # the fade-in's values up to its first 1
    _what: ClassVar[str] = "ISO 8608 road of the road bank"
    _remedy: ClassVar[str] = "draw a longer road"

    def __getattr__(self, name: str) -> Any:
        """The grid, heights and cell slopes, made on first use (only missing attributes come here)."""
        if name not in ("_x_grid", "_heights", "_cell_slopes"):
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        o, n, a = self.offset, self.points, self.scale
        row, slopes = self.bank.heights[self.row, o : o + n], self.bank.slopes[self.row, o : o + n - 1]
        heights = a * (row[::-1] if self.reverse else row)
        cell_slopes = -(a * slopes[::-1]) if self.reverse else a * slopes
        fade = min(n, self.taper.size)
        heights[:fade] *= self.taper[:fade]
        x_grid = self.start + self.dx * np.arange(n)
        cell_slopes[: fade - 1] = np.diff(heights[:fade]) / np.diff(x_grid[:fade])
        for key, arr in (("_x_grid", x_grid), ("_heights", heights), ("_cell_slopes", cell_slopes)):
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        return vars(self)[name]

    @property
    def x_end(self) -> float:
        """Last covered position (m): ``start + dx * (points - 1)``."""
        return float(self.start + self.dx * (self.points - 1))

    def sample_moving(self, x0: float, speed: float, times: np.ndarray, offsets: np.ndarray, extra: np.ndarray,
                      out: np.ndarray) -> bool:
        """:meth:`GridRoad.sample_moving <suspension_env.roads.GridRoad.sample_moving>`, read from the bank."""
        return window_moving(self.bank.heights[self.row], self.bank.slopes[self.row], self.offset, self.points,
                             self.reverse, self.scale, self.taper, self.start, self.dx, x0, speed, times, offsets,
                             extra, out) < 0


def bank_roads(road_classes: Sequence[str], lengths: Sequence[float], rngs: Sequence[np.random.Generator], *,
               gd_n0: float | None = None, start: float = 0.0) -> list[BankWindow]:
    """Episode roads drawn from the bank (:func:`road_bank`): the arguments and checks of
    :func:`~suspension_env.roads.batch.iso8608_roads`, one draw from each generator instead of a synthesis.

    Road ``j`` is a :class:`BankWindow` from ``start`` covering ``lengths[j]`` m, the window of the bank that one
    integer drawn from ``rngs[j]`` picks (row, offset, direction), scaled to ``gd_n0`` or the class mean of
    ``road_classes[j]`` and faded in over its first 10 m as :class:`~suspension_env.roads.ISO8608` is; see the
    module docstring for its distribution.

    Raises
    ------
    TypeError, ValueError
        As :func:`~suspension_env.roads.batch.iso8608_roads`; ``ValueError`` also for a road longer than
        the bank's period (naming the length: use road.synthesis ``fft``).
    """
    check_batch(road_classes, rngs, {"lengths": lengths})
    return _windows(road_bank(), road_classes, lengths, rngs, gd_n0, start)[0]


def bank_pairs(road_classes: Sequence[str], lengths: Sequence[float], track_widths: Sequence[float],
               rngs: Sequence[np.random.Generator], *, gd_n0: float | None = None, start: float = 0.0,
               coherence: str = "isotropic") -> list[RoadPair]:
    """Episode pairs of tracks drawn from the pair bank of their track width: the arguments and checks of
    :func:`~suspension_env.roads.batch.iso8608_pairs`, the windows of :func:`bank_roads` (both tracks of a pair
    share theirs). One bank per track width (:data:`_KEPT` are kept): a vehicle randomization that varies the
    track width would synthesise a bank at nearly every reset, and is refused.

    Raises
    ------
    TypeError, ValueError
        As :func:`~suspension_env.roads.batch.iso8608_pairs` and :func:`bank_roads`; ``ValueError`` also for
        more than :data:`_KEPT` track widths in one call.
    """
    model = _check_coherence(coherence)
    check_batch(road_classes, rngs, {"lengths": lengths, "track_widths": track_widths})
    widths = [as_positive("track_width", b, "m") for b in track_widths]
    if len(set(widths)) > _KEPT:
        raise ValueError(f"road.synthesis 'bank' keeps a pair bank per track width, at most {_KEPT}; got "
                         f"{len(set(widths))} track widths in one reset (a vehicle randomization of the track?): "
                         "use road.synthesis 'fft'")
    pairs: list[RoadPair] = [None] * len(rngs)  # type: ignore[list-item]
    for width in dict.fromkeys(widths):
        rows = [j for j, b in enumerate(widths) if b == width]
        left, right = _windows(road_bank(track_width=width, coherence=model), [road_classes[j] for j in rows],
                               [lengths[j] for j in rows], [rngs[j] for j in rows], gd_n0, start)
        for j, a, b in zip(rows, left, right, strict=True):
            pairs[j] = RoadPair(a, b)
    return pairs


def _windows(bank: RoadBank, road_classes: Sequence[str], lengths: Sequence[float],
             rngs: Sequence[np.random.Generator], gd_n0: float | None, start: float) -> list[list[BankWindow]]:
    """The episodes' windows of ``bank``, one list per track: episode ``j`` draws one double ``u`` from
    ``rngs[j]``; ``floor(u * rows * (period - points + 1) * 2)`` picks its row, offset and direction (uniform to
    within 2^-53 of the count), and its tracks share them."""
    start_m = as_real("start", start)
    gd_fixed = None if gd_n0 is None else as_positive("gd_n0", gd_n0, "m^3")
    dx, period, tracks, n_rows = bank.dx, bank.period, bank.tracks, bank.rows
    taper = _taper(period, dx, FADE_IN_DEFAULT)  # the fade-in's values up to its first 1
    scale_of: dict[str, float] = {}
    points_of: dict[object, int] = {}
    out: list[list[BankWindow]] = [[] for _ in range(tracks)]
    new = object.__new__
    for road_class, length, rng in zip(road_classes, lengths, rngs, strict=True):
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
        points = points_of[length]
        choice = int(rng.random() * (n_rows * (period - points + 1) * 2))  # one draw: row, offset, direction
        row, offset = divmod(choice // 2, period - points + 1)
        fields = {"bank": bank, "offset": offset, "points": points, "reverse": bool(choice % 2),
                  "scale": scale_of[road_class], "dx": dx, "start": start_m, "taper": taper}
        for t in range(tracks):  # BankWindow(**fields, row=...) without the frozen __init__'s setattr per field
            window = new(BankWindow)
            vars(window).update(fields, row=row * tracks + t)
            out[t].append(window)
    return out
