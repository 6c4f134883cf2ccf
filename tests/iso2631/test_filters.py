"""Digital weighting filters: accuracy, minimum fs, offline vs streaming."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from suspension_env.iso2631 import (
    MIN_FS,
    TOLERANCE_DB,
    WEIGHTINGS,
    StreamingWeightingFilter,
    design_error_db,
    design_sos,
    weight,
    weighted_rms,
    weighting_response,
)
from suspension_env.iso2631.filters import _design

# Accuracy documented in suspension_env.iso2631.filters at fs = 1000 Hz (max dB error, 0.5-80 Hz).
DOC_ERROR_DB_1K = {"Wk": 0.00027, "Wd": 0.00034, "Wc": 0.00030, "We": 0.00035, "Wj": 3.9e-6}


def _error_db(sos: np.ndarray, name: str, fs: float, lo: float, hi: float) -> float:
    """Independent evaluation of the magnitude error (not via design_error_db)."""
    f = np.geomspace(lo, hi, 3000)
    _, hd = signal.sosfreqz(sos, worN=f, fs=fs)
    return float(np.max(np.abs(20 * np.log10(np.abs(hd) / np.abs(weighting_response(name, f))))))


@pytest.mark.parametrize("name", WEIGHTINGS)
def test_tolerance_met_at_min_fs(name: str) -> None:
    lo, hi = (0.1, 0.5) if name == "Wf" else (0.5, 80.0)
    fs = MIN_FS[name]
    assert _error_db(design_sos(name, fs), name, fs, lo, hi) <= TOLERANCE_DB
    assert design_error_db(name, fs, lo, hi) <= TOLERANCE_DB


def test_min_fs_is_needed() -> None:
    # Just below the chosen minimum the 0.1 dB criterion over 0.5-80 Hz fails (measured
    # thresholds 253.5 Hz for Wk, 195.3 Hz for Wj), so the refusal is not arbitrary.
    assert _error_db(_design("Wk", 250.0).copy(), "Wk", 250.0, 0.5, 80.0) > TOLERANCE_DB
    assert _error_db(_design("Wj", 190.0).copy(), "Wj", 190.0, 0.5, 80.0) > TOLERANCE_DB


@pytest.mark.parametrize("name", WEIGHTINGS)
@pytest.mark.parametrize("fs", [500.0, 1000.0, 2000.0])
def test_accuracy_at_common_rates(name: str, fs: float) -> None:
    lo, hi = (0.1, 0.5) if name == "Wf" else (0.5, 80.0)
    assert _error_db(design_sos(name, fs), name, fs, lo, hi) < 0.01
    if fs == 1000.0 and name in DOC_ERROR_DB_1K:
        assert design_error_db(name, fs) <= DOC_ERROR_DB_1K[name] * 1.05


@pytest.mark.parametrize("name", WEIGHTINGS)
def test_digital_filter_is_stable_and_shaped(name: str) -> None:
    sos = design_sos(name, 1000.0)
    assert sos.shape[1] == 6 and np.all(sos[:, 3] == 1.0)
    poles = np.concatenate([np.roots(s[3:]) for s in sos])
    assert np.all(np.abs(poles) < 1.0)
    assert abs(np.polyval(sos[0, :3], 1.0)) < 1e-12  # high-pass: zero gain at DC


def test_design_returns_copy() -> None:
    sos = design_sos("Wk", 1000.0)
    sos[:] = 0.0
    assert np.any(design_sos("Wk", 1000.0) != 0.0)


@pytest.mark.parametrize(
    ("name", "f_hz"),
    [("Wk", 1.0), ("Wk", 5.0), ("Wk", 16.0), ("Wk", 63.0)]
    + [("Wd", 2.0), ("Wd", 31.5), ("Wc", 8.0), ("Wj", 40.0)],
)
def test_sine_rms_equals_weighting_factor(name: str, f_hz: float) -> None:
    fs = 1000.0
    t = np.arange(int(12 * fs)) / fs
    x = np.sin(2 * np.pi * f_hz * t)  # 1 m/s^2 amplitude
    aw = weight(x, fs, name)
    tail = aw[-int(2 * fs) :]  # last 2 s: integer number of periods, transient decayed (< 1e-7)
    got = weighted_rms(tail, fs, weighting=None)
    expected = abs(complex(weighting_response(name, f_hz))) / math.sqrt(2.0)
    rtol = 10 ** (DOC_ERROR_DB_1K[name] / 20) - 1 + 1e-6
    assert got == pytest.approx(expected, rel=rtol)


def test_sine_rms_matches_table_value() -> None:
    # Wk at 5 Hz: 1.039 (ISO 2631-1 Table 3); a 2 m/s^2 sine -> a_w = 2 * 1.039 / sqrt(2)
    fs = 500.0
    t = np.arange(int(12 * fs)) / fs
    aw = weight(2.0 * np.sin(2 * np.pi * 5.0 * t), fs)
    assert weighted_rms(aw[-1000:], fs, weighting=None) == pytest.approx(2 * 1.039 / math.sqrt(2), rel=1e-3)


def test_weight_axis() -> None:
    rng = np.random.default_rng(1)
    x = rng.standard_normal((3, 500))
    y0 = weight(x.T, 1000.0, "Wd", axis=0)
    y1 = weight(x, 1000.0, "Wd", axis=-1)
    np.testing.assert_allclose(y0.T, y1, rtol=1e-13, atol=1e-15)


def _offline(x: np.ndarray, name: str, fs: float) -> np.ndarray:
    return weight(x, fs, name, axis=-1)


@pytest.mark.parametrize("name", WEIGHTINGS)
def test_streaming_step_equals_offline_batched(name: str) -> None:
    fs = 50.0 if name == "Wf" else 1000.0
    rng = np.random.default_rng(7)
    x = rng.standard_normal((5, 800)) * np.array([[0.1], [1.0], [3.0], [10.0], [0.5]])
    filt = StreamingWeightingFilter(name, fs, batch_shape=(5,))
    assert filt.zi.shape == (filt.n_sections, 2, 5)
    y = np.stack([filt.step(x[:, i]) for i in range(x.shape[1])], axis=-1)
    np.testing.assert_allclose(y, _offline(x, name, fs), rtol=1e-12, atol=1e-14)


def test_streaming_scalar_and_multidim_batches() -> None:
    rng = np.random.default_rng(3)
    x = rng.standard_normal(600)
    filt = StreamingWeightingFilter("Wk", 1000.0)
    y = np.array([float(filt.step(v)) for v in x])
    np.testing.assert_allclose(y, _offline(x, "Wk", 1000.0), rtol=1e-12, atol=1e-14)

    xb = rng.standard_normal((2, 3, 300))
    filt = StreamingWeightingFilter("Wk", 1000.0, batch_shape=(2, 3))
    y = np.stack([filt.step(xb[..., i]) for i in range(300)], axis=-1)
    np.testing.assert_allclose(y, _offline(xb, "Wk", 1000.0), rtol=1e-12, atol=1e-14)

    filt = StreamingWeightingFilter("Wk", 1000.0, batch_shape=(1,))
    y = np.stack([filt.step(x[None, i]) for i in range(600)], axis=-1)
    np.testing.assert_allclose(y[0], _offline(x, "Wk", 1000.0), rtol=1e-12, atol=1e-14)


def test_streaming_partial_reset() -> None:
    fs, k, n = 1000.0, 400, 900
    rng = np.random.default_rng(11)
    x = rng.standard_normal((4, n))
    filt = StreamingWeightingFilter("Wk", fs, batch_shape=(4,))
    for i in range(k):
        filt.step(x[:, i])
    mask = np.array([True, False, True, False])
    filt.reset(mask)
    assert np.all(filt.zi[:, :, mask] == 0.0) and np.any(filt.zi[:, :, ~mask] != 0.0)
    y = np.stack([filt.step(x[:, i]) for i in range(k, n)], axis=-1)
    full = _offline(x, "Wk", fs)
    fresh = _offline(x[:, k:], "Wk", fs)
    np.testing.assert_allclose(y[mask], fresh[mask], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(y[~mask], full[~mask, k:], rtol=1e-12, atol=1e-14)

    filt.reset()
    assert np.all(filt.zi == 0.0)
    single = StreamingWeightingFilter("Wk", fs)
    single.step(1.0)
    single.reset(np.bool_(False))
    assert np.any(single.zi != 0.0)
    single.reset(np.array(True))
    assert np.all(single.zi == 0.0)


@settings(max_examples=25, deadline=None)
@given(
    cuts=st.lists(st.integers(min_value=0, max_value=300), min_size=0, max_size=5),
    seed=st.integers(min_value=0, max_value=2**31 - 1),
    use_step=st.booleans(),
)
def test_streaming_blocks_equal_offline(cuts: list[int], seed: int, use_step: bool) -> None:
    fs = 500.0
    x = np.random.default_rng(seed).standard_normal((3, 300))
    filt = StreamingWeightingFilter("Wd", fs, batch_shape=(3,))
    bounds = [0, *sorted(cuts), 300]
    parts = []
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        if use_step and b - a == 1:
            parts.append(filt.step(x[:, a])[:, None])
        else:
            parts.append(filt.process(x[:, a:b]))
    np.testing.assert_allclose(np.concatenate(parts, axis=-1), _offline(x, "Wd", fs), rtol=1e-12, atol=1e-14)


def test_streaming_input_validation() -> None:
    filt = StreamingWeightingFilter("Wk", 1000.0, batch_shape=(3,))
    with pytest.raises(ValueError, match="x must have shape"):
        filt.step(np.zeros(4))
    with pytest.raises(ValueError, match="x must contain only finite"):
        filt.step(np.array([0.0, np.nan, 1.0]))
    with pytest.raises(ValueError, match="x must contain only finite"):
        StreamingWeightingFilter("Wk", 1000.0).step(np.inf)
    with pytest.raises(ValueError, match="block"):
        filt.process(np.zeros((2, 10)))
    with pytest.raises(ValueError, match="block must contain only finite"):
        filt.process(np.full((3, 10), np.nan))
    with pytest.raises(ValueError, match="mask"):
        filt.reset(np.array([1, 0, 1]))
    with pytest.raises(ValueError, match="batch_shape"):
        StreamingWeightingFilter("Wk", 1000.0, batch_shape=(-1,))


def test_fs_too_low_names_fs_and_minimum() -> None:
    with pytest.raises(ValueError, match=r"fs = 200 Hz is too low for weighting Wk: fs must be >= 260 Hz"):
        design_sos("Wk", 200.0)
    with pytest.raises(ValueError, match="fs"):
        weight(np.zeros(100), 100.0, "Wd")
    with pytest.raises(ValueError, match="fs"):
        StreamingWeightingFilter("Wj", 150.0)
    design_sos("Wf", 2.0)  # motion-sickness weighting needs only a few Hz


@pytest.mark.parametrize("fs", [0.0, -1000.0, math.nan, math.inf, "1000", True])
def test_bad_fs(fs: object) -> None:
    wrong_type = isinstance(fs, (str, bool))
    with pytest.raises(TypeError if wrong_type else ValueError, match="fs must be a finite positive real number"):
        design_sos("Wk", fs)  # type: ignore[arg-type]


def test_bad_signal_and_weighting() -> None:
    with pytest.raises(ValueError, match="signal must be finite: 1 of its 3 entries are NaN or infinite"):
        weight(np.array([0.0, np.nan, 1.0]), 1000.0)
    with pytest.raises(ValueError, match="signal must contain at least one sample"):
        weight(np.zeros(0), 1000.0)
    with pytest.raises(ValueError, match="weighting must be one of Wk, Wd, Wf, Wc, We, Wj"):
        weight(np.zeros(10), 1000.0, "Wx")
    with pytest.raises(ValueError, match="weighting"):
        StreamingWeightingFilter("A", 1000.0)
