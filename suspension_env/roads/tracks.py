"""Random ISO 8608 roads for two parallel wheel tracks, and their coherence.

A full car's left and right wheels run on two tracks a distance ``track_width`` apart; the pair of roads under
them, :class:`~suspension_env.roads.pair.RoadPair`, and the functions that read a track of it are in
:mod:`suspension_env.roads.pair` (and importable from here as before).

Random tracks of an isotropic surface (:func:`iso8608_track_pair`, :class:`ISO8608Pair`)
each have the ISO 8608 PSD, and their cross-spectrum follows Kamash & Robson's
isotropic model (:func:`isotropic_rho`, :func:`isotropic_coherence`): long waves are
nearly the same under both wheels, short waves are unrelated.

References
----------
K. M. A. Kamash and J. D. Robson, "The application of isotropy in road surface
modelling", Journal of Sound and Vibration 57(1), 89-100, 1978.
"""

from __future__ import annotations

import functools
from dataclasses import KW_ONLY, dataclass, field

import numpy as np
import scipy.special
from numpy.typing import ArrayLike

from suspension_env.roads._validation import as_positive
from suspension_env.roads.grid import GridRoad
from suspension_env.roads.iso8608 import (
    FADE_IN_DEFAULT,
    N_MAX_DEFAULT,
    N_MIN_DEFAULT,
    ISO8608Spectrum,
    _check_synthesis,
    _generator,
    _grid_intervals,
    _harmonics,
    _synthesise,
)
from suspension_env.roads.pair import (
    TRACKS,
    RoadPair,
    track_height,
    track_road,
    track_slope,
    wheel_heights,
    wheel_slopes,
)
from suspension_env.validation import check_finite_array

# the pair of roads and its readers live in roads.pair; they import from here as before
__all__ = [
    "COHERENCE_MODELS", "ISO8608Pair", "iso8608_track_pair", "isotropic_coherence", "isotropic_rho",
    "TRACKS", "RoadPair", "track_height", "track_road", "track_slope", "wheel_heights", "wheel_slopes",
]

#: Cross-track models of :func:`iso8608_track_pair`.
COHERENCE_MODELS: tuple[str, ...] = ("isotropic", "identical", "independent")

# rho below this is treated as 0 when converting it to a phase spread (rad); the
# wrapped normal with this spread has |E exp(i theta)| = 1e-300, i.e. no correlation.
_RHO_FLOOR = 1e-300


@functools.lru_cache(maxsize=8)
def _phase_spread(n_fft: int, dx: float, width: float, waviness: float, k0: int, n_bins: int) -> np.ndarray:
    """The right track's phase spread (rad) at the bins ``k0 .. k0 + n_bins - 1`` of an FFT of ``n_fft`` points
    on a grid of ``dx`` m, for tracks ``width`` m apart: sqrt(-2 ln rho), so that the expected cosine of the
    phase difference is the coherence rho. The same for every road pair of a grid: computed once, read-only
    (the Bessel function of 4 000 bins costs about 1 ms, as much as the rest of the pair's synthesis)."""
    k = np.arange(k0, k0 + n_bins)
    rho = isotropic_rho(k / (n_fft * dx), width, waviness)
    spread = np.sqrt(-2.0 * np.log(np.maximum(rho, _RHO_FLOOR)))
    spread.setflags(write=False)
    return spread


# --------------------------------------------------------------------------- coherence
def isotropic_rho(n: ArrayLike, track_width: float, waviness: float = 2.0) -> np.ndarray:
    """Normalised cross-spectral density rho(n) of two tracks of an isotropic surface.

    For a homogeneous, isotropic random surface whose single-track one-sided PSD is
    G(n) ∝ n^-w, the cross-spectral density of two parallel tracks a distance B apart
    is real and equal to G(n) rho(x), with

        rho(x) = 2^(1 - nu) x^nu K_nu(x) / Gamma(nu),    x = 2 pi n B,  nu = w / 2,

    K_nu the modified Bessel function of the second kind (for w = 2: rho = x K_1(x)).

    Derivation (Kamash & Robson 1978). Let S(n, m) be the 2-D wavenumber spectrum, n
    along and m across the road (cycles/m). Isotropy makes it a function of
    kappa = sqrt(n^2 + m^2) alone; S ∝ kappa^-(w+1) = (n^2 + m^2)^-(nu + 1/2). A track
    is the surface along a line; its spectrum integrates S over m, and the
    cross-spectrum of two lines B apart integrates S exp(2 pi i m B), which is real
    because S is even in m:

        G_LR(n) ∝ ∫_0^∞ cos(2 pi m B) (m^2 + n^2)^-(nu + 1/2) dm
                = sqrt(pi) (a / 2n)^nu K_nu(a n) / Gamma(nu + 1/2),   a = 2 pi B,

    by Basset's integral (DLMF 10.32.11). At B = 0 the same integral is
    sqrt(pi) Gamma(nu) / (2 Gamma(nu + 1/2)) n^-2nu, i.e. G(n) ∝ n^-w: the ISO 8608
    slope, so the model is consistent. Their ratio is rho above. rho falls
    monotonically from rho(0) = 1 (x^nu K_nu(x) -> 2^(nu-1) Gamma(nu)) to 0 like
    sqrt(pi / 2) 2^(1-nu) x^(nu - 1/2) exp(-x) / Gamma(nu) for large x.

    Parameters
    ----------
    n : array_like
        Spatial frequencies (cycles/m), >= 0, finite; n = 0 gives exactly 1.
    track_width : float
        Lateral distance B between the two tracks (m), > 0.
    waviness : float, default 2.0
        ISO 8608 PSD exponent w (-), > 0.

    Returns
    -------
    numpy.ndarray
        rho (-), in [0, 1], float64, same shape as ``n``.

    Raises
    ------
    ValueError
        If ``n`` is negative or not finite, ``track_width <= 0`` or ``waviness <= 0``.
    """
    width = as_positive("track_width", track_width, "m")
    nu = 0.5 * as_positive("waviness", waviness)
    try:
        n_arr = np.asarray(n, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"n must be spatial frequencies in cycles/m, got {n!r}") from exc
    if not (check_finite_array("n", n_arr) >= 0.0).all():
        raise ValueError("n must contain only finite, non-negative spatial frequencies (cycles/m)")
    x = 2.0 * np.pi * width * n_arr
    # rho in logarithms with the scaled Bessel function kve(nu, x) = exp(x) K_nu(x):
    # no overflow of K_nu at small x nor underflow at large x. kve is infinite where x
    # is so small that rho equals 1 to machine precision (and at x = 0).
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        kve = scipy.special.kve(nu, x)
        log_rho = (1.0 - nu) * np.log(2.0) + nu * np.log(x) - x + np.log(kve) - scipy.special.gammaln(nu)
        rho = np.exp(log_rho)
    rho = np.where((x > 0.0) & np.isfinite(kve), rho, 1.0)
    return np.clip(rho, 0.0, 1.0)


def isotropic_coherence(n: ArrayLike, track_width: float, waviness: float = 2.0) -> np.ndarray:
    """Coherence gamma^2(n) of two parallel tracks of an isotropic ISO 8608 surface.

    gamma^2 = |G_LR|^2 / (G_LL G_RR) = rho^2 with the real, normalised cross-spectral
    density rho of :func:`isotropic_rho` (see there for the model and its derivation):
    1 at n = 0; e.g. for w = 2 and B = 1.5 m about 0.71 at 0.05 cycles/m (20 m waves),
    0.39 at 0.1, 0.09 at 0.2 and below 1e-3 at 0.5 cycles/m (2 m waves).

    Parameters
    ----------
    n : array_like
        Spatial frequencies (cycles/m), >= 0, finite.
    track_width : float
        Lateral distance B between the tracks (m), > 0.
    waviness : float, default 2.0
        ISO 8608 PSD exponent w (-), > 0.

    Returns
    -------
    numpy.ndarray
        gamma^2 (-), in [0, 1], same shape as ``n``.

    Raises
    ------
    ValueError
        If ``n`` is negative or not finite, ``track_width <= 0`` or ``waviness <= 0``.
    """
    return isotropic_rho(n, track_width, waviness) ** 2


def _check_coherence(coherence: object) -> str:
    if not isinstance(coherence, str):
        raise TypeError(f"coherence must be a str, one of {COHERENCE_MODELS}, got {coherence!r}")
    if coherence not in COHERENCE_MODELS:
        raise ValueError(f"coherence must be one of {COHERENCE_MODELS}, got {coherence!r}")
    return coherence


# --------------------------------------------------------------------------- synthesis
def iso8608_track_pair(
    rng: np.random.Generator,
    length: float,
    track_width: float,
    dx: float = 0.05,
    gd_n0: float = 256e-6,
    waviness: float = 2.0,
    n_min: float = N_MIN_DEFAULT,
    n_max: float = N_MAX_DEFAULT,
    fade_in: float = FADE_IN_DEFAULT,
    coherence: str = "isotropic",
) -> tuple[np.ndarray, np.ndarray]:
    """Synthesise the left and right tracks of an ISO 8608 road.

    Both tracks are sums of the same harmonics as
    :func:`~suspension_env.roads.iso8608_profiles` (same grid, FFT bins, amplitudes
    sqrt(2 Gd(n_k) dn_k) and fade-in): the left track has independent phases phi_k
    uniform in [0, 2 pi), the right track the phases phi_k + theta_k. The phase offsets
    theta_k set the cross-spectrum:

    * ``"isotropic"``: theta_k ~ Normal(0, sigma_k^2), independent, with
      sigma_k^2 = -2 ln rho(n_k) (:func:`isotropic_rho`). Then
      E[exp(i theta_k)] = exp(-sigma_k^2 / 2) = rho(n_k), so the expected
      cross-spectrum is the real G(n) rho(n) and the coherence rho^2 of Kamash &
      Robson's isotropic surface; phi_k + theta_k is again uniform, so the right track
      alone is distributed exactly like the left one.
    * ``"identical"``: theta_k = 0, the right track equals the left (rho = 1).
    * ``"independent"``: theta_k uniform, unrelated tracks (rho = 0).

    Consequence of this choice (phase offsets rather than mixing the left harmonic with
    an independent one, ``rho u_left + sqrt(1 - rho^2) u_indep``): every harmonic keeps
    the class amplitude on **both** tracks in every realisation, so each track has
    exactly the variance of a single-track profile (the PSD integral over one FFT
    period), not only in expectation; mixing would keep it only in expectation, with a
    scatter of the right track's amplitudes where rho is neither 0 nor 1. The
    cross-spectrum, on the other hand, is rho only in expectation; a narrow-band
    estimate from one realisation scatters around it as for any random road.

    The left track is bit-identical to ``iso8608_profiles(rng, 1, ...)[0]`` for the same
    generator state (its phases are drawn first, in the same way); the phase offsets
    are drawn after them.

    Parameters
    ----------
    rng : numpy.random.Generator
        Source of all randomness; advanced by the synthesis.
    length : float
        Profile length (m), > 0; the grid has ``ceil(length / dx) + 1`` points.
    track_width : float
        Lateral distance B between the tracks (m), > 0 (also validated when the
        ``coherence`` model does not use it).
    dx : float, default 0.05
        Grid spacing (m), > 0, <= length, 1 / (2 dx) >= n_max.
    gd_n0 : float, default 256e-6
        Degree of roughness Gd(n0) (m^3) of both tracks, > 0.
    waviness : float, default 2.0
        PSD exponent w (-), > 0; also the exponent of the isotropic model.
    n_min, n_max : float, default 0.011, 2.83
        Synthesis band (cycles/m), 0 < n_min < n_max <= 1 / (2 dx).
    fade_in : float, default 10.0
        Raised-cosine fade-in of both tracks (m), 0 <= fade_in <= length.
    coherence : {"isotropic", "identical", "independent"}, default "isotropic"
        Cross-track model, see above.

    Returns
    -------
    left, right : numpy.ndarray
        Heights (m) of the two tracks, each of shape ``(n_points,)``; sample i is at
        ``i * dx``.

    Raises
    ------
    TypeError
        If ``coherence`` is not a str.
    ValueError
        For any other argument outside the ranges above, naming it.
    """
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {rng!r}")
    length_m, dx_m, w, lo, hi, fade = _check_synthesis(length, dx, waviness, n_min, n_max, fade_in, 2)
    width = as_positive("track_width", track_width, "m")
    gd = as_positive("gd_n0", gd_n0, "m^3")
    model = _check_coherence(coherence)

    n_points = _grid_intervals(length_m, dx_m) + 1
    n_fft, k, amplitude, rows = _harmonics(n_points, dx_m, np.array([gd, gd]), w, lo, hi)
    phase = np.empty((2, k.size))
    _pair_phases(rng, model, n_fft, dx_m, width, w, k, phase)
    profiles = _synthesise(n_fft, k, amplitude, phase, n_points, dx_m, fade, rows=rows)
    return profiles[0], profiles[1]


def _pair_phases(rng: np.random.Generator, model: str, n_fft: int, dx: float, width: float, waviness: float,
                 k: np.ndarray, out: np.ndarray) -> None:
    """The phases (rad) of a pair's left and right track at the bins ``k`` into ``out (2, n_bins)``, drawn from
    ``rng``: the left phases, then the right phases (``"independent"``) or their offsets (``"isotropic"``).
    A phase uniform in [0, 2 pi) is ``rng.uniform``'s ``0 + 2 pi u`` of the generator's next double ``u``, made in
    place (the same draws and values)."""
    left, right = out
    rng.random(out=left)
    left *= 2.0 * np.pi  # rad, as iso8608_profiles
    if model == "identical":
        right[:] = left
    elif model == "independent":
        rng.random(out=right)
        right *= 2.0 * np.pi  # rad
    else:
        rng.standard_normal(out=right)
        right *= _phase_spread(n_fft, dx, width, waviness, int(k[0]), k.size)  # rad: the offsets, then the phases
        right += left


@dataclass(frozen=True, eq=False)
class ISO8608Pair(ISO8608Spectrum, RoadPair):
    """Left and right tracks of a random ISO 8608 road, synthesised once at construction.

    The heights come from :func:`iso8608_track_pair` (see there for the cross-track
    model and the phase-offset synthesis); :attr:`left` and :attr:`right` are
    :class:`~suspension_env.roads.GridRoad` objects on the grid
    ``start + dx * arange(n_points)`` and behave like an
    :class:`~suspension_env.roads.ISO8608` road: linear interpolation, cell slopes,
    grid points as breakpoints, ``ValueError`` outside [start, x_end]. With the same
    generator, :attr:`left` has the heights of ``ISO8608`` with the same arguments.

    Equality is identity.

    Parameters
    ----------
    road_class, length, seed, rng, dx, gd_n0, waviness, n_min, n_max, start, fade_in
        The spectrum, grid and randomness of both tracks: see :class:`~suspension_env.roads.iso8608.ISO8608Spectrum`.
    track_width : float
        Lateral distance between the wheel tracks (m), > 0; keyword only, required.
    coherence : {"isotropic", "identical", "independent"}, default "isotropic"
        Cross-track model.
    """

    left: GridRoad = field(init=False, repr=False)
    right: GridRoad = field(init=False, repr=False)
    _: KW_ONLY
    track_width: float  # m
    coherence: str = "isotropic"

    def __post_init__(self) -> None:
        self._normalise()
        left, right = iso8608_track_pair(_generator(self.seed, self.rng), self.length, self.track_width,
                                         coherence=self.coherence, **self._synthesis_args())
        object.__setattr__(self, "left", GridRoad(left, self.dx, self.start))
        object.__setattr__(self, "right", GridRoad(right, self.dx, self.start))

    def _normalise(self) -> None:
        """Check the fields and store them normalised (the class upper case, numbers as floats)."""
        super()._normalise()
        object.__setattr__(self, "track_width", as_positive("track_width", self.track_width, "m"))

    @property
    def x_end(self) -> float:
        """Last covered position of both tracks (m), >= start + length."""
        return self.left.x_end

    def coherence_at(self, n: ArrayLike) -> np.ndarray:
        """Model coherence gamma^2 (-) of the two tracks at the spatial frequencies ``n`` (cycles/m).

        :func:`isotropic_coherence` for ``"isotropic"``, 1 for ``"identical"``, 0 for
        ``"independent"``.
        """
        gamma2 = isotropic_coherence(n, self.track_width, self.waviness)
        if self.coherence == "identical":
            return np.ones_like(gamma2)
        if self.coherence == "independent":
            return np.zeros_like(gamma2)
        return gamma2
