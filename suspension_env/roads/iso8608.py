"""Random road profiles with an ISO 8608 displacement power spectral density.

ISO 8608 describes road roughness by the one-sided displacement PSD

    Gd(n) = Gd(n0) * (n / n0) ** (-w),    n0 = 0.1 cycles/m,

with the spatial frequency n (cycles/m), the waviness w (2 for the standard
classification) and the degree of roughness Gd(n0) (m^3), which defines the road
classes A (smoothest) to H. Each class spans a factor of 4 in Gd(n0), i.e. a factor of
2 either side of its geometric mean.

Profiles are synthesised as a sum of harmonics with independent random phases
(inverse FFT): the harmonic at n_k gets the amplitude sqrt(2 Gd(n_k) dn) so that the
profile variance equals the integral of Gd over [n_min, n_max].

:class:`ISO8608` is such a profile on a uniform grid, linearly interpolated; the grid
behaviour itself is in :mod:`suspension_env.roads.grid` (:class:`~suspension_env.roads.grid.GridRoad`, a road
from given heights). Two parallel,
correlated tracks (a full car's left and right wheels) are in
:mod:`suspension_env.roads.tracks`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import KW_ONLY, dataclass, field
from typing import ClassVar

import numpy as np
import scipy.fft
from numpy.typing import ArrayLike

from suspension_env.jit import jit as _jit
from suspension_env.roads._validation import as_nonnegative, as_positive, as_real
from suspension_env.roads.grid import GridRoad as GridRoad  # re-exported: roads.iso8608.GridRoad as before
from suspension_env.roads.grid import _UniformGridRoad
from suspension_env.validation import check_finite_array, check_memory

#: The files this module's compiled code inlines, with their digests (Numba's cache: suspension_env.jit)
_COMPILED_WITH = {"jit.py": "8e02e8a4bc298033"}

#: ISO 8608 road classes, smoothest first.
ROAD_CLASSES: tuple[str, ...] = ("A", "B", "C", "D", "E", "F", "G", "H")

#: Reference spatial frequency n0 of ISO 8608 (cycles/m).
N0_REFERENCE = 0.1

#: Default lower / upper spatial frequency of the synthesis band (cycles/m): the
#: ISO 8608 range of wavelengths 91 m ... 0.35 m.
N_MIN_DEFAULT = 0.011
N_MAX_DEFAULT = 2.83

#: Default length (m) of the raised-cosine fade-in at the start of a synthesised road.
FADE_IN_DEFAULT = 10.0

# Geometric mean of Gd(n0) per class (m^3): 16e-6 * 4**i for A, B, ..., H.
_CLASS_MEAN: dict[str, float] = {c: 16e-6 * 4.0**i for i, c in enumerate(ROAD_CLASSES)}

# The FFT period is at least this many periods of the lowest synthesised wavelength,
# i.e. the frequency resolution dn is at most n_min / _MIN_PERIODS.
_MIN_PERIODS = 16


def _normalize_class(road_class: object) -> str:
    if isinstance(road_class, str):
        key = road_class.strip().upper()
        if key in _CLASS_MEAN:
            return key
    raise ValueError(
        f"road_class must be one of {', '.join(ROAD_CLASSES)} (ISO 8608; lower case accepted), "
        f"got {road_class!r}"
    )


def gd_n0_for_class(road_class: str) -> float:
    """Geometric-mean degree of roughness Gd(n0) of an ISO 8608 class.

    Parameters
    ----------
    road_class : str
        One of ``"A"`` ... ``"H"``; lower case (``"c"``) and surrounding blanks are accepted.

    Returns
    -------
    float
        Gd(n0) (m^3) at n0 = 0.1 cycles/m: 16e-6 for A, x4 per class, 262144e-6 for H.

    Raises
    ------
    ValueError
        If ``road_class`` is not a class A-H.
    """
    return _CLASS_MEAN[_normalize_class(road_class)]


def class_bounds(road_class: str) -> tuple[float, float]:
    """Lower and upper limit of Gd(n0) of an ISO 8608 class.

    The limits are a factor of 2 below / above the geometric mean, so adjacent classes
    share a limit (e.g. C spans 128e-6 ... 512e-6 m^3). Class A has no lower limit in
    the standard (every road smoother than B is class A); ``0.0`` is returned for it.
    Class H uses the factor-2 upper limit 524288e-6 m^3.

    Parameters
    ----------
    road_class : str
        One of ``"A"`` ... ``"H"`` (lower case accepted).

    Returns
    -------
    tuple of float
        ``(lower, upper)`` Gd(n0) (m^3).

    Raises
    ------
    ValueError
        If ``road_class`` is not a class A-H.
    """
    key = _normalize_class(road_class)
    mean = _CLASS_MEAN[key]
    lower = 0.0 if key == "A" else mean / 2.0
    return lower, mean * 2.0


def iso8608_psd(n: ArrayLike, gd_n0: float, waviness: float = 2.0) -> np.ndarray:
    """One-sided ISO 8608 displacement PSD Gd(n) = Gd(n0) (n / n0)^(-w).

    Parameters
    ----------
    n : array_like
        Spatial frequencies (cycles/m), > 0.
    gd_n0 : float
        Degree of roughness Gd(n0) at n0 = 0.1 cycles/m (m^3), > 0.
    waviness : float, default 2.0
        Exponent w (-), > 0.

    Returns
    -------
    numpy.ndarray
        Gd(n) (m^3 = m^2 / (cycles/m)), same shape as ``n``.
    """
    gd = as_positive("gd_n0", gd_n0, "m^3")
    w = as_positive("waviness", waviness)
    n_arr = np.asarray(n, dtype=np.float64)
    if not (check_finite_array("n", n_arr) > 0.0).all():
        raise ValueError("n must contain only finite, positive spatial frequencies (cycles/m)")
    return gd * (n_arr / N0_REFERENCE) ** (-w)


def iso8608_variance(
    gd_n0: float,
    waviness: float = 2.0,
    n_min: float = N_MIN_DEFAULT,
    n_max: float = N_MAX_DEFAULT,
) -> float:
    """Analytic profile variance: the integral of Gd(n) over [n_min, n_max].

    Parameters
    ----------
    gd_n0 : float
        Degree of roughness Gd(n0) (m^3), > 0.
    waviness : float, default 2.0
        Exponent w (-), > 0.
    n_min, n_max : float
        Band limits (cycles/m), 0 < n_min < n_max.

    Returns
    -------
    float
        Variance of the height (m^2).
    """
    gd = as_positive("gd_n0", gd_n0, "m^3")
    w = as_positive("waviness", waviness)
    lo, hi = _check_band(n_min, n_max)
    if w == 1.0:
        return gd * N0_REFERENCE * math.log(hi / lo)
    return gd * N0_REFERENCE**w * (lo ** (1.0 - w) - hi ** (1.0 - w)) / (w - 1.0)


def _check_band(n_min: object, n_max: object) -> tuple[float, float]:
    lo = as_positive("n_min", n_min, "cycles/m")
    hi = as_positive("n_max", n_max, "cycles/m")
    if hi <= lo:
        raise ValueError(f"n_max must be greater than n_min, got n_min={lo!r}, n_max={hi!r} cycles/m")
    return lo, hi


def synthesis_values(n_roads: int = 1) -> int:
    """float64 values per grid point at the peak of synthesising ``n_roads`` profiles: per road the spectrum,
    the inverse FFT, the phases and amplitudes, the grid, the kept heights and cell slopes (the fade-in only
    touches the first ``fade_in`` metres; measured with ``tracemalloc``: 4.4 for one road, 9.0 for a
    left/right pair)."""
    return 5 * int(n_roads)


def check_synthesis_size(length: float, dx: float = 0.05, n_min: float = N_MIN_DEFAULT, n_roads: int = 1,
                         what: str = "length / dx", remedy: str = "") -> None:
    """Refuse, before anything is allocated, a synthesis whose arrays exceed ``validation.MAX_BYTES``.

    The synthesis allocates ``max(length / dx + 1, 16 / (n_min dx))`` grid points (the FFT period covers the
    road and 16 periods of its longest wavelength) of :func:`synthesis_values` each. ``what`` names the length
    in the message (e.g. the flags or config keys it comes from).
    """
    by_length = float(length) / float(dx) + 1.0
    by_band = _MIN_PERIODS / (float(n_min) * float(dx))
    if by_band > by_length:
        what, count = f"{_MIN_PERIODS} / (n_min * dx) = {_MIN_PERIODS} / ({n_min:g} * {dx:g} m)", by_band
        remedy = "raise n_min or dx"
    else:
        what, count = f"{what} = {float(length):,.6g} m / {dx:g} m", by_length
    check_memory([(what, count, "road grid points", synthesis_values(n_roads))], remedy or "shorten the road or raise dx")


def _grid_intervals(length: float, dx: float) -> int:
    """Number of grid intervals so that the grid covers at least ``length``."""
    n = max(1, math.ceil(length / dx - 1e-9))
    if n * dx < length:
        n += 1
    return n


def iso8608_profiles(
    rng: np.random.Generator | Sequence[np.random.Generator],
    n_roads: int,
    length: float,
    dx: float = 0.05,
    gd_n0: float | ArrayLike = 256e-6,
    waviness: float = 2.0,
    n_min: float = N_MIN_DEFAULT,
    n_max: float = N_MAX_DEFAULT,
    fade_in: float = FADE_IN_DEFAULT,
) -> np.ndarray:
    """Synthesise a batch of independent ISO 8608 road profiles on a uniform grid.

    Each profile is a sum of cosines at the FFT frequencies n_k = k dn strictly inside
    (0, 1 / (2 dx)) whose bin [n_k - dn/2, n_k + dn/2] overlaps [n_min, n_max], with
    independent phases uniform in [0, 2 pi) and amplitude sqrt(2 Gd(n_k) dn_k), where
    dn_k is the bin width clipped to [n_min, n_max] (= dn except for the two edge
    bins). The variance over one FFT period is therefore the midpoint-rule integral of
    Gd over exactly [n_min, n_max]. The FFT period is at least ``length`` and at least
    16 / n_min, so dn <= n_min / 16; the profile is its first ``n_points`` samples.
    Memory and time grow with max(n_points, 16 / (n_min dx)) per road.

    The first ``fade_in`` metres are multiplied by the raised-cosine taper
    (1 - cos(pi s / fade_in)) / 2, s = distance from the first grid point, so every
    profile starts at exactly zero height with a vanishing slope.

    Parameters
    ----------
    rng : numpy.random.Generator or sequence of them
        Source of the random phases (the only randomness used): one generator for all roads, or one per
        road (``n_roads`` of them; road ``j`` draws its phases from ``rng[j]``, the same draws as
        ``iso8608_profiles(rng[j], 1, ...)`` makes, so the road is the same to the bit).
    n_roads : int
        Number of profiles, >= 1.
    length : float
        Profile length (m), > 0. The grid has ``n_points = ceil(length / dx) + 1``
        points with spacing ``dx``, so it covers at least ``length``.
    dx : float, default 0.05
        Grid spacing (m), > 0, <= length, and 1 / (2 dx) >= n_max.
    gd_n0 : float or array_like, default 256e-6
        Degree of roughness Gd(n0) (m^3), > 0: one value for all roads or one per road
        (shape ``(n_roads,)``).
    waviness : float, default 2.0
        PSD exponent w (-), > 0.
    n_min, n_max : float, default 0.011, 2.83
        Synthesis band (cycles/m), 0 < n_min < n_max <= 1 / (2 dx).
    fade_in : float, default 10.0
        Length of the fade-in (m), 0 <= fade_in <= length; 0 disables it.

    Returns
    -------
    numpy.ndarray
        Heights (m), shape ``(n_roads, n_points)``; column i is at ``i * dx``.

    Raises
    ------
    ValueError
        For any argument outside the ranges above.
    """
    if isinstance(n_roads, bool) or not isinstance(n_roads, (int, np.integer)) or n_roads < 1:
        raise ValueError(f"n_roads must be an integer >= 1, got {n_roads!r}")
    n_roads = int(n_roads)
    if not isinstance(rng, np.random.Generator):
        if not (isinstance(rng, (list, tuple)) and len(rng) == n_roads
                and all(isinstance(g, np.random.Generator) for g in rng)):
            raise ValueError(f"rng must be a numpy.random.Generator or a list of n_roads = {n_roads} of them, "
                             f"got {rng!r}")
    length_m, dx_m, w, lo, hi, fade = _check_synthesis(length, dx, waviness, n_min, n_max, fade_in, n_roads)
    gd = np.asarray(gd_n0, dtype=np.float64)
    if gd.ndim == 0:
        gd = np.full(n_roads, float(gd))
    if gd.shape != (n_roads,):
        raise ValueError(f"gd_n0 must be a scalar or have shape ({n_roads},) (one per road), got {gd.shape}")
    if not (check_finite_array("gd_n0", gd) > 0.0).all():
        raise ValueError("gd_n0 must be finite and positive (m^3)")

    n_points = _grid_intervals(length_m, dx_m) + 1
    return _profiles(rng, n_points, dx_m, gd, w, lo, hi, fade)


def _profiles(rng: np.random.Generator | Sequence[np.random.Generator], n_points: int, dx: float, gd: np.ndarray,
              w: float, lo: float, hi: float, fade: float, spectrum: np.ndarray | None = None) -> np.ndarray:
    """:func:`iso8608_profiles` of checked arguments: the phases drawn from ``rng`` (one generator, or one per
    road), the profiles synthesised (in ``spectrum``, a zeroed buffer of :func:`_synthesise`, if given)."""
    n_fft, k, amplitude, rows = _harmonics(n_points, dx, gd, w, lo, hi)
    shape = (len(gd), k.size)
    if isinstance(rng, np.random.Generator):
        phase, turn = rng.uniform(0.0, 2.0 * np.pi, size=shape), 1.0  # rad
    else:
        # uniform(0, 2 pi) is 0 + 2 pi u of the generator's next double u: the doubles u, turned by 2 pi in the
        # synthesis (the same draws and the same phases, without a temporary per road)
        phase, turn = np.empty(shape), 2.0 * np.pi
        for g, row in zip(rng, phase, strict=True):
            g.random(out=row)
    return _synthesise(n_fft, k, amplitude, phase, n_points, dx, fade, rows=rows, turn=turn, spectrum=spectrum)


def _check_synthesis(
    length: object, dx: object, waviness: object, n_min: object, n_max: object, fade_in: object, n_roads: int = 1
) -> tuple[float, float, float, float, float, float]:
    """Validate the grid and band arguments shared by the synthesis functions.

    Returns ``(length, dx, waviness, n_min, n_max, fade_in)`` as floats (m, m, -,
    cycles/m, cycles/m, m).
    """
    length_m = as_positive("length", length, "m")
    dx_m = as_positive("dx", dx, "m")
    w = as_positive("waviness", waviness)
    lo, hi = _check_band(n_min, n_max)
    nyquist = 0.5 / dx_m
    if hi > nyquist:
        raise ValueError(
            f"n_max must not exceed the grid's Nyquist frequency 1 / (2 dx) = {nyquist!r} cycles/m, "
            f"got n_max={hi!r}; use a smaller dx"
        )
    fade = as_nonnegative("fade_in", fade_in, "m")
    _check_length(length_m, dx_m, fade)
    check_synthesis_size(length_m, dx_m, lo, n_roads)
    return length_m, dx_m, w, lo, hi, fade


def _check_length(length: float, dx: float, fade: float) -> None:
    """A road of ``length`` m holds at least one grid interval of ``dx`` m and its fade-in of ``fade`` m."""
    if dx > length:
        raise ValueError(f"dx must not exceed length, got dx={dx!r} m > length={length!r} m")
    if fade > length:
        raise ValueError(f"fade_in must not exceed length, got fade_in={fade!r} m > length={length!r} m")


def _harmonics(
    n_points: int, dx: float, gd: np.ndarray, w: float, lo: float, hi: float
) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """FFT length, bin indices, cosine amplitudes (m) of the synthesis and the amplitudes' row of each road.

    ``gd`` holds Gd(n0) (m^3) per road, shape ``(n_roads,)``; the amplitudes have shape
    ``(n_values, n_bins)``, one row per distinct value of ``gd``, and road ``j`` has the row ``rows[j]``.
    The spatial frequency of bin ``k`` is ``k / (n_fft dx)``.
    """
    n_fft, k, shape, bandwidth = _bins(n_points, dx, w, lo, hi)
    if (gd == gd[0]).all():  # one class (np.unique costs more than the rest for a road or two)
        values, rows = gd[:1], np.zeros(len(gd), dtype=np.int64)
    else:
        values, rows = np.unique(gd, return_inverse=True)
    psd = values[:, None] * shape  # m^3, (n_values, n_bins)
    amplitude = np.sqrt(2.0 * psd * bandwidth)  # m
    return n_fft, k, amplitude, rows.reshape(-1)


@functools.lru_cache(maxsize=8)
def _bins(n_points: int, dx: float, w: float, lo: float, hi: float) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """FFT length, bin indices, PSD shape ``(n_k / n0)^-w`` and bandwidths (cycles/m) of the synthesis
    (the same for every road of a grid: computed once, read-only)."""
    n_fft = scipy.fft.next_fast_len(max(n_points, math.ceil(_MIN_PERIODS / (lo * dx))), real=True)
    dn = 1.0 / (n_fft * dx)  # cycles/m
    k = np.arange(1, (n_fft - 1) // 2 + 1)  # strictly below Nyquist
    n_k = k * dn
    bandwidth = np.minimum(n_k + 0.5 * dn, hi) - np.maximum(n_k - 0.5 * dn, lo)
    keep = bandwidth > 0.0  # an interval of consecutive bins (the synthesis writes them as one slice)
    k, n_k, bandwidth = k[keep], n_k[keep], bandwidth[keep]
    shape = (n_k / N0_REFERENCE) ** (-w)
    for arr in (k, shape, bandwidth):
        arr.setflags(write=False)
    return n_fft, k, shape, bandwidth


def _synthesise(
    n_fft: int, k: np.ndarray, amplitude: np.ndarray, phase: np.ndarray, n_points: int, dx: float, fade: float,
    rows: np.ndarray | None = None, turn: float = 1.0, spectrum: np.ndarray | None = None
) -> np.ndarray:
    """Profiles (m) from the cosine amplitudes (m) and phases (rad) at the bins ``k`` (consecutive).

    ``phase`` has shape ``(n_roads, n_bins)``; the phases are ``turn * phase`` (rad). Road ``j`` has the amplitudes
    ``amplitude[rows[j]]`` (``rows`` default: road ``j`` row ``j``). ``spectrum``: a buffer for the spectra, zero
    outside the bins ``k``, ``(n_roads, n_fft // 2 + 1)`` complex (default: a new one). Returns the first
    ``n_points`` samples of each profile, faded in over ``fade`` m.
    """
    if spectrum is None:
        spectrum = np.zeros((phase.shape[0], n_fft // 2 + 1), dtype=np.complex128)
    _fill_bins(spectrum, int(k[0]), 0.5 * n_fft, amplitude, np.arange(phase.shape[0]) if rows is None else rows,
               phase, float(turn))
    profiles = scipy.fft.irfft(spectrum, n=n_fft, axis=-1)[:, :n_points]

    if fade > 0.0:
        taper = _taper(n_points, dx, fade)
        profiles[:, : taper.size] *= taper
    return np.ascontiguousarray(profiles)


@_jit()
def _fill_bins(spectrum: np.ndarray, k0: int, half_n: float, amplitude: np.ndarray, rows: np.ndarray, phase: np.ndarray,
               turn: float) -> None:  # pragma: no cover - compiled
    """``spectrum[j, k0 + b]`` = the coefficient of the cosine of amplitude ``a = amplitude[rows[j], b]`` and phase
    ``p = turn * phase[j, b]``: irfft(X)[m] = (1/N) sum_k X_k exp(2 pi i k m / N), so X = N a exp(i p) / 2, written
    as its parts ``(N a / 2) cos(p)`` and ``(N a / 2) sin(p)`` (the cosine and the sine of one argument, computed
    together: half the time of NumPy's two passes, the same values)."""
    for j in range(phase.shape[0]):
        amp = amplitude[rows[j]]
        for b in range(phase.shape[1]):
            p = turn * phase[j, b]
            a = half_n * amp[b]
            spectrum[j, k0 + b] = complex(a * math.cos(p), a * math.sin(p))


@functools.lru_cache(maxsize=16)
def _taper(n_points: int, dx: float, fade: float) -> np.ndarray:
    """The raised-cosine fade-in over the first ``fade`` m of a grid of ``n_points``: its values up to the
    first grid point at or beyond ``fade`` (1 from there on), computed once, read-only."""
    m = min(n_points, math.ceil(fade / dx) + 2)
    s = dx * np.arange(m)
    taper = np.where(s < fade, 0.5 * (1.0 - np.cos(np.pi * np.minimum(s, fade) / fade)), 1.0)
    taper.setflags(write=False)
    return taper


def _generator(seed: object, rng: object) -> np.random.Generator:
    """The generator of a synthesised road: ``rng`` if given, else ``default_rng(seed)``."""
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator or None, got {rng!r}")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
    return rng if rng is not None else np.random.default_rng(seed)  # type: ignore[arg-type]


@dataclass(frozen=True, eq=False)
class ISO8608Spectrum:
    """The description of a random ISO 8608 road, shared by :class:`ISO8608` and
    :class:`~suspension_env.roads.ISO8608Pair` (one track or two, each with this spectrum): its spectrum (the
    class or an explicit Gd(n0) at :data:`N0_REFERENCE`, the waviness w, the band [n_min, n_max]), its grid and
    its randomness (the synthesis of the road's heights is its subclasses'). The fields are checked and
    normalised at construction; :attr:`effective_gd_n0` and :attr:`variance` follow from them.

    Parameters
    ----------
    road_class : str, default "C"
        ISO 8608 class ``"A"`` ... ``"H"``; lower case is accepted and stored upper case.
    length : float, default 1000.0
        Minimum length of the synthesised road (m), > 0.
    seed : int, optional
        Seed for ``numpy.random.default_rng`` (>= 0). Ignored when ``rng`` is given.
    rng : numpy.random.Generator, optional
        Random generator; **wins over** ``seed`` and is advanced by the synthesis. With
        neither, a fresh unseeded generator is used (non-reproducible). The global numpy
        random state is never used.
    dx : float, default 0.05
        Grid spacing (m), > 0.
    gd_n0 : float, optional
        Explicit degree of roughness Gd(n0) (m^3), > 0; overrides the class mean.
    waviness : float, default 2.0
        PSD exponent w (-), > 0.
    n_min, n_max : float, default 0.011, 2.83
        Synthesis band (cycles/m), 0 < n_min < n_max <= 1 / (2 dx).
    start : float, default 0.0
        Position of the first grid point (m).
    fade_in : float, default 10.0
        Length of the raised-cosine fade-in (m), 0 <= fade_in <= length; 0 disables it.
    """

    road_class: str = "C"
    length: float = 1000.0  # m
    _: KW_ONLY
    seed: int | None = None
    rng: np.random.Generator | None = field(default=None, repr=False)
    dx: float = 0.05  # m
    gd_n0: float | None = None  # m^3
    waviness: float = 2.0  # -
    n_min: float = N_MIN_DEFAULT  # cycles/m
    n_max: float = N_MAX_DEFAULT  # cycles/m
    start: float = 0.0  # m
    fade_in: float = FADE_IN_DEFAULT  # m

    def __post_init__(self) -> None:
        self._normalise()

    def _normalise(self) -> None:
        """Check the fields and store them normalised (the class upper case, numbers as floats)."""
        setattr_ = object.__setattr__
        setattr_(self, "road_class", _normalize_class(self.road_class))
        setattr_(self, "length", as_positive("length", self.length, "m"))
        setattr_(self, "dx", as_positive("dx", self.dx, "m"))
        if self.gd_n0 is not None:
            setattr_(self, "gd_n0", as_positive("gd_n0", self.gd_n0, "m^3"))
        setattr_(self, "waviness", as_positive("waviness", self.waviness))
        setattr_(self, "start", as_real("start", self.start))

    def _synthesis_args(self) -> dict[str, float]:
        """The arguments of the synthesis (:func:`iso8608_profiles`,
        :func:`~suspension_env.roads.iso8608_track_pair`) besides the generator, the count, the length and the
        track width."""
        return dict(dx=self.dx, gd_n0=self.effective_gd_n0, waviness=self.waviness, n_min=self.n_min,
                    n_max=self.n_max, fade_in=self.fade_in)

    @property
    def effective_gd_n0(self) -> float:
        """Gd(n0) used (m^3): the explicit ``gd_n0`` or the class geometric mean."""
        return self.gd_n0 if self.gd_n0 is not None else gd_n0_for_class(self.road_class)

    @property
    def variance(self) -> float:
        """Analytic height variance (m^2) of the road (of each track of a pair): the integral of Gd over
        [n_min, n_max]."""
        return iso8608_variance(self.effective_gd_n0, self.waviness, self.n_min, self.n_max)


@dataclass(frozen=True, eq=False)
class ISO8608(ISO8608Spectrum, _UniformGridRoad):
    """Random road profile of an ISO 8608 class, synthesised once at construction.

    The profile is generated by :func:`iso8608_profiles` on the grid
    ``x_grid = start + dx * arange(n_points)`` covering at least [start, start + length]
    and linearly interpolated in between (equivalent to ``numpy.interp``; the
    slope is the piecewise-constant cell slope, right-hand at grid points, and the
    grid points are the breakpoints).

    The first ``fade_in`` metres are faded in with a raised-cosine taper so the road
    starts at exactly zero height and slope at ``start``. Positions outside
    [start, x_end] raise ``ValueError`` (no extrapolation or clipping).

    Equality is identity (two roads with the same seed are equal in content, not ``==``).

    Parameters
    ----------
    road_class, length, seed, rng, dx, gd_n0, waviness, n_min, n_max, start, fade_in
        The road's spectrum, grid and randomness: see :class:`ISO8608Spectrum`.
    """

    _x_grid: np.ndarray = field(init=False, repr=False)
    _heights: np.ndarray = field(init=False, repr=False)
    _cell_slopes: np.ndarray = field(init=False, repr=False)
    _what: ClassVar[str] = "synthesized ISO 8608 road"
    _remedy: ClassVar[str] = "construct the road with a larger length"

    def __post_init__(self) -> None:
        self._normalise()
        heights = iso8608_profiles(_generator(self.seed, self.rng), 1, self.length, **self._synthesis_args())[0]
        self._store_grid(self.start, self.dx, heights)

    @property
    def x_end(self) -> float:
        """Last covered position (m), >= start + length."""
        return float(self._x_grid[-1])
