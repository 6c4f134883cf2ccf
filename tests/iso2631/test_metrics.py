"""ISO 2631-1 clause 6 metrics against hand calculations."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from suspension_env.iso2631 import crest_factor, mtvv, running_rms, vdv, weight, weighted_rms

FS = 1000.0


def _sine(amplitude: float, f_hz: float, seconds: float, fs: float = FS) -> np.ndarray:
    t = np.arange(int(round(seconds * fs))) / fs
    return amplitude * np.sin(2 * np.pi * f_hz * t)


def test_vdv_of_sine() -> None:
    # a(t) = A sin(wt) over T (integer number of periods): int a^4 dt = A^4 3T/8
    a, t = 2.0, 10.0
    assert vdv(_sine(a, 4.0, t), FS, weighting=None) == pytest.approx(a * (3 * t / 8) ** 0.25, rel=1e-12)


def test_vdv_of_constant_and_units_scale() -> None:
    # constant c over T: VDV = c T^(1/4); doubling the amplitude doubles VDV
    x = np.full(4000, 0.5)
    assert vdv(x, FS, weighting=None) == pytest.approx(0.5 * 4.0**0.25, rel=1e-12)
    assert vdv(2 * x, FS, weighting=None) == pytest.approx(2 * vdv(x, FS, weighting=None), rel=1e-12)


def test_rms_and_mtvv_of_stationary_sine() -> None:
    a = 1.5
    x = _sine(a, 5.0, 10.0)  # tau = 1 s holds 5 whole periods
    rms = weighted_rms(x, FS, weighting=None)
    assert rms == pytest.approx(a / math.sqrt(2), rel=1e-12)
    assert mtvv(x, FS, tau=1.0, weighting=None) == pytest.approx(rms, rel=1e-12)
    r = running_rms(x, FS, tau=1.0, weighting=None)
    assert r.shape == x.shape
    np.testing.assert_allclose(r[999:], a / math.sqrt(2), rtol=1e-11)


def test_mtvv_of_sine_with_fractional_periods_in_window() -> None:
    # Mean of sin^2 over N samples deviates from 1/2 by at most 1 / (2 N sin(2 pi f / fs))
    f, tau = 10.3, 1.0
    x = _sine(1.0, f, 8.0)
    n = int(tau * FS)
    bound = 1.0 / (2 * n * math.sin(2 * math.pi * f / FS))
    m = mtvv(x, FS, tau=tau, weighting=None)
    assert math.sqrt(0.5) <= m <= math.sqrt(0.5 + bound)


def test_running_rms_linear_ramp_up() -> None:
    # constant c, zero before the start: window of N = tau*fs samples -> c sqrt(min(n+1, N)/N)
    c, tau = 0.8, 0.25
    x = np.full(1000, c)
    n = np.arange(1000)
    expected = c * np.sqrt(np.minimum(n + 1, 250) / 250)
    np.testing.assert_allclose(running_rms(x, FS, tau=tau, weighting=None), expected, rtol=1e-12)


def test_running_rms_exponential_step() -> None:
    # exponential running r.m.s. (ISO 2631-1 6.3) of a constant c from t = 0:
    # mean square (1/tau) int_0^t c^2 exp((s - t)/tau) ds = c^2 (1 - exp(-t/tau)),
    # evaluated at the sample ends t = (n+1)/fs for a^2 held over each sample interval
    c, tau = 2.0, 0.5
    x = np.full(2000, c)
    t = (np.arange(2000) + 1) / FS
    expected = c * np.sqrt(1 - np.exp(-t / tau))
    got = running_rms(x, FS, tau=tau, weighting=None, method="exponential")
    np.testing.assert_allclose(got, expected, rtol=1e-10)


def test_running_rms_detects_transient() -> None:
    # a 0.2 s burst of amplitude 4 in silence: linear 1 s window peaks at 4/sqrt(2) * sqrt(0.2)
    x = np.zeros(3000)
    x[1000:1200] = _sine(4.0, 10.0, 0.2)
    assert mtvv(x, FS, tau=1.0, weighting=None) == pytest.approx(4 / math.sqrt(2) * math.sqrt(0.2), rel=1e-12)


def test_crest_factor_of_sine() -> None:
    assert crest_factor(_sine(3.0, 5.0, 2.0), FS, weighting=None) == pytest.approx(math.sqrt(2), rel=1e-12)


def test_crest_factor_zero_signal_is_nan() -> None:
    assert math.isnan(crest_factor(np.zeros(10), FS, weighting=None))


def test_metrics_apply_weighting_first() -> None:
    rng = np.random.default_rng(5)
    x = rng.standard_normal(3000)
    aw = weight(x, FS, "Wd")
    assert weighted_rms(x, FS, "Wd") == pytest.approx(np.sqrt(np.mean(aw**2)), rel=1e-12)
    assert vdv(x, FS, "Wd") == pytest.approx((np.sum(aw**4) / FS) ** 0.25, rel=1e-12)
    assert crest_factor(x, FS, "Wd") == pytest.approx(np.max(np.abs(aw)) / np.sqrt(np.mean(aw**2)), rel=1e-12)
    assert mtvv(x, FS, weighting="Wd") == pytest.approx(mtvv(aw, FS, weighting=None), rel=1e-12)


def test_batched_axis() -> None:
    x = np.stack([_sine(1.0, 5.0, 2.0), _sine(2.0, 5.0, 2.0)])
    rms = [1 / math.sqrt(2), 2 / math.sqrt(2)]
    np.testing.assert_allclose(weighted_rms(x, FS, weighting=None), rms, rtol=1e-12)
    np.testing.assert_allclose(weighted_rms(x.T, FS, weighting=None, axis=0), rms, rtol=1e-12)
    np.testing.assert_allclose(vdv(x.T, FS, weighting=None, axis=0), vdv(x, FS, weighting=None), rtol=1e-12)
    r = running_rms(x.T, FS, weighting=None, axis=0)
    np.testing.assert_allclose(r.T, running_rms(x, FS, weighting=None), rtol=1e-12)
    np.testing.assert_allclose(mtvv(x, FS, weighting=None), rms, rtol=1e-12)
    assert isinstance(weighted_rms(x[0], FS, weighting=None), float)


@pytest.mark.parametrize(
    "func", [weighted_rms, vdv, crest_factor, mtvv, running_rms], ids=lambda f: f.__name__
)
def test_validation(func: Callable[..., object]) -> None:
    x = np.ones(100)
    with pytest.raises(ValueError, match="signal must be finite: 1 of its 2 entries are NaN or infinite"):
        func(np.array([1.0, np.nan]), FS, weighting=None)
    with pytest.raises(ValueError, match="signal must contain at least one sample"):
        func(np.zeros(0), FS, weighting=None)
    for fs in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="fs must be a finite positive real number"):
            func(x, fs, weighting=None)
    with pytest.raises(ValueError, match="weighting must be one of"):
        func(x, FS, weighting="Wq")
    with pytest.raises(ValueError, match="fs = 100 Hz is too low"):
        func(x, 100.0, weighting="Wk")


def test_tau_and_method_validation() -> None:
    x = np.ones(100)
    for tau in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="tau must be a finite positive real number"):
            running_rms(x, FS, tau=tau, weighting=None)
        with pytest.raises(ValueError, match="tau"):
            mtvv(x, FS, tau=tau, weighting=None)
    with pytest.raises(ValueError, match="tau must span at least one sample"):
        running_rms(x, FS, tau=1e-4, weighting=None)
    with pytest.raises(ValueError, match="method must be one of linear, exponential"):
        running_rms(x, FS, weighting=None, method="fast")
