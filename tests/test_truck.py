"""A truck as data (issue 27): the 3-axle rigid truck preset (configs/vehicles/truck_3axle.yaml) and a vehicle
registered by the test itself run through every consumer from their YAML alone: the generic env id
``suspension_env/Vehicle-v0`` (single and native vector, Gymnasium's and SB3's env checkers), the modes (checked
against an independent eigen-analysis of hand-assembled matrices), the analysis (simulate, frequency response),
evaluate with passive, skyhook and LQR, and rendering."""

from __future__ import annotations

import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import scipy.linalg
import yaml

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.analysis import frequency_response, simulate
from suspension_env.analysis.modes import modes
from suspension_env.models import describe, load_vehicle
from suspension_env.models.presets import PRESET_DIR
from suspension_env.roads import Flat, HalfSineBump, RoadPair

SHORT = {"episode_duration": 1.0, "warmup": 0.2}  # s: a short episode for the consumers' smoke runs

# A vehicle of the test's own: a 4-axle single-track crane carrier (heave, pitch; four wheels on the centre line)
CARRIER = """
type: axles
name: crane_carrier
body: {mass: 9000.0, iy: 40000.0, dofs: [heave, pitch]}
axles:
  - {name: a1, x: 2.6, mass: 300.0, k: 250000.0, c: 9000.0, kt: 800000.0}
  - {name: a2, x: 1.2, mass: 300.0, k: 250000.0, c: 9000.0, kt: 800000.0}
  - {name: a3, x: -1.4, mass: 400.0, k: 350000.0, c: 11000.0, kt: 1400000.0}
  - {name: a4, x: -2.8, mass: 400.0, k: 350000.0, c: 11000.0, kt: 1400000.0}
"""


@pytest.fixture(scope="module")
def carrier_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("vehicles") / "crane_carrier.yaml"
    path.write_text(CARRIER, encoding="utf-8")
    return path


def _hand_matrices(data: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, C, K of a body-and-axles YAML mapping, assembled here from the sign conventions of
    suspension_env.models.params (body point z - x*theta + y*phi; travel = body point - wheel)."""
    body, axles = data["body"], data["axles"]
    dofs = body["dofs"]
    wheels = []  # (x, y, mass, k, c, kt, ct)
    bars = []
    for a in axles:
        t = a.get("track", 0.0)
        ys = [0.0] if t == 0 else [t / 2, -t / 2]
        if a.get("karb", 0.0) > 0:
            bars.append((len(wheels), len(wheels) + 1, a["karb"]))
        for y in ys:
            wheels.append((a["x"], y, a["mass"], a["k"], a["c"], a["kt"], a.get("ct", 0.0)))
    nb, nw = len(dofs), len(wheels)
    n = nb + nw
    inertia = {"heave": body["mass"], "pitch": body.get("iy"), "roll": body.get("ix")}
    M = np.diag([inertia[d] for d in dofs] + [w[2] for w in wheels])
    K, C = np.zeros((n, n)), np.zeros((n, n))
    rows = []
    for i, (x, y, _, k, c, kt, ct) in enumerate(wheels):
        coeff = {"heave": 1.0, "pitch": -x, "roll": y}
        s = np.zeros(n)
        s[:nb] = [coeff[d] for d in dofs]
        s[nb + i] = -1.0
        rows.append(s)
        K += k * np.outer(s, s)
        C += c * np.outer(s, s)
        K[nb + i, nb + i] += kt
        C[nb + i, nb + i] += ct
    for i, j, rate in bars:
        d = rows[i] - rows[j]
        K += rate * np.outer(d, d)
    return M, C, K


def _independent_frequencies(data: dict) -> np.ndarray:
    M, C, K = _hand_matrices(data)
    n = len(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = scipy.linalg.eigvals(A)
    return np.sort(np.abs(lam[lam.imag > 0])) / (2 * np.pi)


def test_truck_modes_match_an_independent_eigen_analysis():
    data = yaml.safe_load((PRESET_DIR / "truck_3axle.yaml").read_text(encoding="utf-8"))
    p = load_vehicle("truck_3axle")
    ms = modes(p)
    names = [m.name for m in ms]
    assert len(ms) == 9
    assert {"bounce", "pitch", "roll"} <= set(names)  # 3 body modes
    wheel = [n for n in names if n not in ("bounce", "pitch", "roll")]
    assert len(wheel) == 6 and all(n.endswith(("hop", "tramp")) for n in wheel)  # 6 wheel modes
    want = _independent_frequencies(data)
    assert len(want) == 9  # every mode underdamped
    np.testing.assert_allclose(sorted(m.natural_frequency for m in ms), want, rtol=1e-9)
    body = {m.name: m.natural_frequency for m in ms if m.name in ("bounce", "pitch", "roll")}
    assert all(1.0 < f < 2.5 for f in body.values())  # heavy-truck ride frequencies
    assert all(8.0 < m.natural_frequency < 12.0 for m in ms if m.name in wheel)  # wheel hop
    v = describe(p)
    assert v.n_corners == 6 and v.tracks == ("left", "right") * 3
    assert v.static_loads.sum() == pytest.approx((20000.0 + 2 * (350.0 + 550.0 + 550.0)) * p.g, rel=1e-12)


def test_carrier_modes_match_an_independent_eigen_analysis(carrier_file):
    p = load_vehicle(carrier_file)
    np.testing.assert_allclose(sorted(m.natural_frequency for m in modes(p)),
                               _independent_frequencies(yaml.safe_load(CARRIER)), rtol=1e-9)
    assert describe(p).kind == "crane_carrier" and describe(p).dofs == ("heave", "pitch")


@pytest.mark.parametrize("vehicle", ["truck_3axle", "carrier"])
def test_the_generic_env_single_and_vector_pass_both_checkers(vehicle, carrier_file):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    v = str(carrier_file) if vehicle == "carrier" else vehicle
    nc = 4 if vehicle == "carrier" else 6
    env = gym.make("suspension_env/Vehicle-v0", vehicle=v, **SHORT)
    assert env.action_space.shape == (nc,)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped)
    obs, _ = env.reset(seed=3)
    total = 0.0
    for _ in range(20):
        obs, r, _, _, info = env.step(np.zeros(nc, dtype=np.float32))
        total += r
    assert np.all(np.isfinite(obs)) and np.isfinite(total)
    assert ("roll" in info["reward_terms"]) and (info["reward_terms"]["roll"] == 0.0) == (vehicle == "carrier")
    env.close()
    # the native vector env is N single envs: its first env equals a single env of the same seed
    venv = gym.make_vec("suspension_env/Vehicle-v0", num_envs=2, vectorization_mode="vector_entry_point",
                        vehicle=v, **SHORT)
    vo, _ = venv.reset(seed=[3, 4])
    env = gym.make("suspension_env/Vehicle-v0", vehicle=v, **SHORT)
    so, _ = env.reset(seed=3)
    np.testing.assert_array_equal(vo[0], so)
    a = np.full((2, nc), 0.3, dtype=np.float32)
    vo, vr, *_ = venv.step(a)
    so, sr, *_ = env.step(a[0])
    np.testing.assert_array_equal(vo[0], so)
    assert vr[0] == pytest.approx(sr, rel=1e-9, abs=1e-12)  # the sums of its reward terms may round apart (SIMD)
    venv.close()
    env.close()


@pytest.mark.parametrize("vehicle", ["truck_3axle", "carrier"])
def test_analysis_and_rendering_read_the_description(vehicle, carrier_file):
    p = load_vehicle(str(carrier_file) if vehicle == "carrier" else vehicle)
    road = RoadPair(HalfSineBump(height=0.03, length=1.0, start=2.0), Flat())
    res = simulate(p, road, speed=10.0, duration=1.5)
    assert res.x.shape[1] == 2 * (len(describe(p).dofs) + describe(p).n_corners)
    assert np.all(np.isfinite(res.x)) and np.max(np.abs(res.heave)) > 0
    h = frequency_response(p, np.array([0.5, 1.5, 10.0]), "body_acceleration", speed=15.0)
    assert np.all(np.isfinite(h)) and np.all(np.abs(h) > 0)
    env = gym.make("suspension_env/Vehicle-v0", vehicle=str(carrier_file) if vehicle == "carrier" else vehicle,
                   render_mode="rgb_array", **SHORT)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.std() > 0
    env.close()


@pytest.mark.parametrize("vehicle", ["truck_3axle", "carrier"])
def test_evaluate_passive_skyhook_lqr(vehicle, carrier_file):
    from suspension_env.evaluation.evaluate import evaluate

    v = str(carrier_file) if vehicle == "carrier" else vehicle
    report = evaluate("suspension_env/Vehicle-v0", ("passive", "skyhook", "lqr"), episodes=2, seed=0,
                      env_kwargs={"vehicle": v, **SHORT}, plots=False)
    rows = {policy: report.row(policy) for policy in ("passive", "skyhook", "lqr")}
    for row in rows.values():
        missing = () if vehicle == "truck_3axle" else ("roll_",)  # the carrier has no roll: its roll columns NaN
        assert all(np.isfinite(x) for k, x in row.items() if k.endswith("_mean") and not k.startswith(missing))
    assert rows["lqr"]["return_mean"] > rows["passive"]["return_mean"]  # the LQR minimises the reward's cost
