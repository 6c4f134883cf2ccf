r"""Analogue frequency weightings of ISO 2631-1:1997, Annex A.

This module is the single source of truth for the weightings: every other
representation (polynomials, state space, digital filters) is derived from the
parameter table :data:`PARAMETERS` below.

Each weighting is the product of up to four second-order stages, with
:math:`p = j 2 \pi f` the Laplace variable and :math:`\omega_i = 2 \pi f_i`:

Band limiting (Butterworth, :math:`Q_1 = Q_2 = 1/\sqrt{2}`)

.. math::

    H_h(p) = \frac{p^2}{p^2 + \omega_1 p / Q_1 + \omega_1^2}, \qquad
    H_l(p) = \frac{\omega_2^2}{p^2 + \omega_2 p / Q_2 + \omega_2^2}

Acceleration-velocity transition

.. math::

    H_t(p) = \frac{1 + p/\omega_3}{1 + p/(Q_4 \omega_4) + p^2/\omega_4^2}

Upward step

.. math::

    H_s(p) = \frac{1 + p/(Q_5 \omega_5) + p^2/\omega_5^2}
                  {1 + p/(Q_6 \omega_6) + p^2/\omega_6^2}
             \left(\frac{\omega_5}{\omega_6}\right)^2
           = \frac{p^2 + \omega_5 p / Q_5 + \omega_5^2}{p^2 + \omega_6 p / Q_6 + \omega_6^2}

and :math:`H(p) = H_h(p) H_l(p) H_t(p) H_s(p)`. An infinite :math:`f_3` removes
the zero of :math:`H_t`; infinite :math:`f_3` and :math:`f_4` remove
:math:`H_t` altogether; infinite :math:`f_5` and :math:`f_6` remove :math:`H_s`.

Parameters (ISO 2631-1:1997 Table A.1; identical in ISO 8041, gain K = 1):

====== ===== ===== ===== ===== ==== ====== ==== ===== ====
Name   f1    f2    f3    f4    Q4   f5     Q5   f6    Q6
====== ===== ===== ===== ===== ==== ====== ==== ===== ====
Wk     0.4   100   12.5  12.5  0.63 2.37   0.91 3.35  0.91
Wd     0.4   100   2.0   2.0   0.63 inf    --   inf   --
Wf     0.08  0.63  inf   0.25  0.86 0.0625 0.80 0.10  0.80
Wc     0.4   100   8.0   8.0   0.63 inf    --   inf   --
We     0.4   100   1.0   1.0   0.63 inf    --   inf   --
Wj     0.4   100   inf   inf   --   3.75   0.91 5.32  0.91
====== ===== ===== ===== ===== ==== ====== ==== ===== ====

(frequencies in Hz). Wk: vertical, seated/standing/recumbent (except head);
Wd: horizontal; Wf: motion sickness (vertical); Wc: seat back (x); We:
rotational (input rad/s\ :sup:`2`, output weighted rad/s\ :sup:`2`); Wj: vertical,
recumbent head.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from suspension_env.validation import check_finite_array

__all__ = [
    "WEIGHTINGS",
    "PARAMETERS",
    "WeightingParameters",
    "AnalogStage",
    "canonical_name",
    "weighting_parameters",
    "analog_stages",
    "weighting_tf",
    "weighting_zpk",
    "weighting_state_space",
    "weighting_response",
]

_INF = math.inf
_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 2631-1 Annex A weighting (Table A.1).

    Attributes
    ----------
    name : str
        Canonical name, e.g. ``"Wk"``.
    f1, f2 : float
        High-pass and low-pass band-limiting corner frequencies in Hz
        (2nd-order Butterworth, Q = 1/sqrt(2)).
    f3, f4, q4 : float
        Acceleration-velocity transition: zero at ``f3`` Hz, pole pair at
        ``f4`` Hz with quality factor ``q4``. ``inf`` disables a term.
    f5, q5, f6, q6 : float
        Upward step: zero pair at ``f5`` Hz (``q5``), pole pair at ``f6`` Hz
        (``q6``). ``inf`` disables the stage.
    band : tuple of float
        Frequency range (Hz) over which the weighting is used for evaluation:
        0.5-80 Hz for health/comfort/perception, 0.1-0.5 Hz for motion
        sickness (ISO 2631-1 clause 1, Scope).
    description : str
        Where the weighting applies.
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    band: tuple[float, float]
    description: str


#: ISO 2631-1:1997 Table A.1 (frequencies in Hz).
PARAMETERS: Mapping[str, WeightingParameters] = MappingProxyType({
    p.name: p
    for p in (
        WeightingParameters(
            "Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, (0.5, 80.0),
            "vertical (z) acceleration; seat surface, standing, recumbent (not head)",
        ),
        WeightingParameters(
            "Wd", 0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, (0.5, 80.0),
            "horizontal (x, y) acceleration; seat surface, standing, recumbent",
        ),
        WeightingParameters(
            "Wf", 0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, (0.1, 0.5),
            "vertical acceleration, motion sickness",
        ),
        WeightingParameters(
            "Wc", 0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, (0.5, 80.0),
            "seat-back x-axis acceleration",
        ),
        WeightingParameters(
            "We", 0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0, (0.5, 80.0),
            "rotational acceleration (rad/s^2), seated",
        ),
        WeightingParameters(
            "Wj", 0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, (0.5, 80.0),
            "vertical acceleration under the head, recumbent",
        ),
    )
})

#: Valid weighting names.
WEIGHTINGS: tuple[str, ...] = tuple(PARAMETERS)


@dataclass(frozen=True)
class AnalogStage:
    r"""One second-order analogue stage with monic denominator.

    .. math::

        H(s) = \frac{b_2 s^2 + b_1 s + b_0}{s^2 + a_1 s + a_0}

    Attributes
    ----------
    kind : str
        ``"highpass"``, ``"lowpass"``, ``"transition"`` or ``"step"``.
    b : tuple of float
        ``(b2, b1, b0)``.
    a : tuple of float
        ``(a1, a0)``; the natural angular frequency is ``sqrt(a0)``.
    w_ref : float
        Characteristic angular frequency in rad/s (used for state scaling and
        for frequency prewarping of the digital design).
    """

    kind: str
    b: tuple[float, float, float]
    a: tuple[float, float]
    w_ref: float

    def response(self, s: ArrayLike) -> NDArray[np.complex128]:
        """Evaluate the stage at complex frequencies ``s`` (rad/s)."""
        s = np.asarray(s, dtype=complex)
        b2, b1, b0 = self.b
        a1, a0 = self.a
        return (b2 * s * s + b1 * s + b0) / (s * s + a1 * s + a0)


def canonical_name(name: str) -> str:
    """Return the canonical spelling of a weighting name.

    Parameters
    ----------
    name : str
        Weighting name, case-insensitive (``"wk"`` and ``"Wk"`` are the same).

    Returns
    -------
    str
        One of :data:`WEIGHTINGS`.

    Raises
    ------
    ValueError
        If ``name`` is not a known weighting.
    """
    if isinstance(name, str):
        key = name.strip().lower()
        for valid in WEIGHTINGS:
            if valid.lower() == key:
                return valid
    raise ValueError(f"weighting must be one of {', '.join(WEIGHTINGS)}; got {name!r}")


def weighting_parameters(name: str) -> WeightingParameters:
    """Return the Table A.1 parameters of weighting ``name``."""
    return PARAMETERS[canonical_name(name)]


def _w(f_hz: float) -> float:
    return 2.0 * math.pi * f_hz


@cache
def _stages(name: str) -> tuple[AnalogStage, ...]:
    p = PARAMETERS[name]
    stages = []
    w1 = _w(p.f1)
    stages.append(AnalogStage("highpass", (1.0, 0.0, 0.0), (w1 / _Q_BUTTERWORTH, w1 * w1), w1))
    w2 = _w(p.f2)
    stages.append(AnalogStage("lowpass", (0.0, 0.0, w2 * w2), (w2 / _Q_BUTTERWORTH, w2 * w2), w2))
    if math.isfinite(p.f4):
        w4 = _w(p.f4)
        # (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2) = (w4^2/w3 s + w4^2) / (s^2 + w4/Q4 s + w4^2)
        b1 = w4 * w4 / _w(p.f3) if math.isfinite(p.f3) else 0.0
        stages.append(AnalogStage("transition", (0.0, b1, w4 * w4), (w4 / p.q4, w4 * w4), w4))
    if math.isfinite(p.f5) and math.isfinite(p.f6):
        w5, w6 = _w(p.f5), _w(p.f6)
        stages.append(
            AnalogStage("step", (1.0, w5 / p.q5, w5 * w5), (w6 / p.q6, w6 * w6), math.sqrt(w5 * w6))
        )
    return tuple(stages)


def analog_stages(name: str) -> tuple[AnalogStage, ...]:
    """Return the second-order stages whose product is weighting ``name``.

    Order: high-pass, low-pass, a-v transition (if any), upward step (if any).
    """
    return _stages(canonical_name(name))


def weighting_tf(name: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Analogue transfer function ``H(s) = num(s) / den(s)`` of a weighting.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`.

    Returns
    -------
    num, den : ndarray
        Polynomial coefficients in ``s`` (``s`` in rad/s), highest power first,
        the product of the stages of :func:`analog_stages`. ``den`` is monic.
        Note that the expanded polynomials span many decades; for evaluation
        prefer :func:`weighting_response` and for simulation
        :func:`weighting_state_space`.
    """
    num = np.array([1.0])
    den = np.array([1.0])
    for st in analog_stages(name):
        num = np.polymul(num, np.trim_zeros(np.array(st.b), "f"))
        den = np.polymul(den, np.array([1.0, *st.a]))
    return num, den


def weighting_zpk(name: str) -> tuple[NDArray[np.complex128], NDArray[np.complex128], float]:
    """Zeros, poles (rad/s) and gain of the analogue weighting.

    The gain ``k`` is such that ``H(s) = k prod(s - z) / prod(s - p)``.
    """
    zeros: list[complex] = []
    poles: list[complex] = []
    k = 1.0
    for st in analog_stages(name):
        b = np.trim_zeros(np.array(st.b), "f")
        k *= float(b[0])
        zeros.extend(np.roots(b).tolist())
        poles.extend(np.roots([1.0, *st.a]).tolist())
    return np.array(zeros, dtype=complex), np.array(poles, dtype=complex), k


def _stage_ss(st: AnalogStage) -> tuple[NDArray[np.float64], ...]:
    """Scaled controllable realisation of one stage.

    With ``w = w_ref`` and the states ``z1 = w^2 x1``, ``z2 = w x2`` of the
    controllable canonical form, ``A = [[0, w], [-a0/w, -a1]]``, ``B = [0, w]``,
    ``C = [(b0 - b2 a0)/w^2, (b1 - b2 a1)/w]``, ``D = b2`` - all entries are of
    order ``w`` (A, B) or of order one (C, D).
    """
    b2, b1, b0 = st.b
    a1, a0 = st.a
    w = st.w_ref
    a = np.array([[0.0, w], [-a0 / w, -a1]])
    b = np.array([[0.0], [w]])
    c = np.array([[(b0 - b2 * a0) / (w * w), (b1 - b2 * a1) / w]])
    d = np.array([[b2]])
    return a, b, c, d


@cache
def _state_space(name: str) -> tuple[NDArray[np.float64], ...]:
    a = np.zeros((0, 0))
    b = np.zeros((0, 1))
    c = np.zeros((1, 0))
    d = np.ones((1, 1))
    for st in _stages(name):
        a2, b2, c2, d2 = _stage_ss(st)
        n1, n2 = a.shape[0], a2.shape[0]
        # series connection: previous output feeds this stage's input
        a_new = np.zeros((n1 + n2, n1 + n2))
        a_new[:n1, :n1] = a
        a_new[n1:, :n1] = b2 @ c
        a_new[n1:, n1:] = a2
        b_new = np.vstack([b, b2 @ d])
        c_new = np.hstack([d2 @ c, c2])
        a, b, c, d = a_new, b_new, c_new, d2 @ d
    for m in (a, b, c, d):
        m.setflags(write=False)
    return a, b, c, d


def weighting_state_space(
    name: str,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    r"""Continuous-time state-space realisation of a weighting.

    .. math::

        \dot x = A x + B u, \qquad y = C x + D u

    with ``u`` the unweighted and ``y`` the weighted acceleration.

    The realisation is the series connection of the stages of
    :func:`analog_stages`, each in a controllable form whose states are scaled
    by the stage's natural frequency (see :func:`_stage_ss`), so the entries
    of ``A`` and ``B`` are at most of the order of :math:`\omega_2` (628 rad/s
    for Wk) and those of ``C`` and ``D`` of order one. ``A`` is block lower
    triangular; its eigenvalues are the poles of the weighting. At
    ``dt = 1 ms`` the 2-norm of ``A * dt`` is about 1.6 (Wf: 0.01) and the
    eigenvector matrix has condition number below 25, so a zero-order-hold
    discretisation with :func:`scipy.linalg.expm` is well conditioned.

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`.

    Returns
    -------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, 1)
    C : ndarray, shape (1, n)
    D : ndarray, shape (1, 1)
        ``n`` is 8 for Wk, Wf and Wj, 6 for Wd, Wc and We. Fresh copies.
    """
    return tuple(m.copy() for m in _state_space(canonical_name(name)))  # type: ignore[return-value]


def weighting_response(name: str, f_hz: ArrayLike) -> NDArray[np.complex128]:
    r"""Complex frequency response :math:`H(j 2 \pi f)` of the analogue weighting.

    Evaluated as the product of the stage responses (numerically better than
    the expanded polynomials of :func:`weighting_tf`).

    Parameters
    ----------
    name : str
        One of :data:`WEIGHTINGS`.
    f_hz : array_like
        Frequencies in Hz (finite; any shape).

    Returns
    -------
    ndarray of complex, same shape as ``f_hz``
        ``|H|`` is the weighting factor (e.g. 1.039 for Wk at 5 Hz).
    """
    stages = analog_stages(name)
    f = np.asarray(f_hz, dtype=float)
    check_finite_array("f_hz", f)
    s = 2j * np.pi * f
    h = np.ones(f.shape, dtype=complex)
    for st in stages:
        h = h * st.response(s)
    return h
