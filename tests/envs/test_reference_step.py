"""The compiled control-period kernels against the readable NumPy reference (:mod:`suspension_env.envs.reference_step`).

Every expected value comes from the reference, stepped from the env's own state after its reset and then on
its own (the env and the reference each carry their state through the whole run): per control period the
reward, every reward term, every info signal, the state and the records agree to ``RTOL`` of the quantity's
size over the run (a quantity that is 0 throughout must be 0), and the float32 observation to one unit in
the last place. The one-matrix path (a product of the period's composed matrices) and the reference (step
by step) differ by rounding only; the cases drive both paths: every tire on the road, bump stops engaged,
tires leaving the road, the semi-active device, a rate-limited lagging actuator, sensor and state
observations, road preview.
"""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.envs.reference_step import (
    CoreState,
    EpisodeRoad,
    PeriodSettings,
    passive_action,
    reference_step,
    rest_state,
)

Q, H, F = "suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0"
RTOL = 1e-12
TIGHT_STOPS = {"compression": 0.03, "extension": 0.03, "stiffness": 2.0e5}
CURVE = {"rebound": [[0.1, 400.0], [0.5, 1600.0]], "bump": [[0.1, 250.0], [0.5, 700.0]]}

#: name -> (env id, env kwargs, action amplitude, what the run must include)
CASES: dict[str, tuple[str, dict[str, Any], float, tuple[str, ...]]] = {
    "quarter": (Q, {}, 1.2, ("fast",)),
    "quarter_stops_airborne_state": (Q, {"config": "quarter_severe",
                                         "vehicle_overrides": {"bump_stops": TIGHT_STOPS}}, 1.2,
                                     ("fast", "exact", "bump_stop", "airborne")),
    "quarter_semi_active": (Q, {"config": "quarter_semi_active", "road": {"classes": ["E"]}}, 1.2,
                            ("exact", "airborne")),
    "quarter_lag_rate_preview": (Q, {"actuator": {"lag": 0.003, "rate_limit": 2.0e5},
                                     "observation": {"preview": [0.5, 2.0]}}, 1.5, ("fast",)),
    "quarter_damper_curve": (Q, {"vehicle_overrides": {"damper": CURVE}, "road": {"classes": ["D"]}}, 1.0,
                             ("exact",)),
    "quarter_linear_contact": (Q, {"contact": "linear", "road": {"classes": ["E"]}}, 1.0, ("fast",)),
    "half": (H, {"road": {"classes": ["D"]}}, 1.2, ("fast", "exact", "airborne")),
    "half_semi_active_state": (H, {"actuator": {"mode": "semi_active"}, "observation": {"mode": "state"}}, 1.0,
                               ("exact",)),
    "full": (F, {"road": {"classes": ["D"]},
                  "vehicle_overrides": {"bump_stops_front": TIGHT_STOPS, "bump_stops_rear": TIGHT_STOPS}}, 1.2,
             ("fast", "exact", "bump_stop", "airborne")),
    "full_semi_active": (F, {"actuator": {"mode": "semi_active"}}, 1.0, ("exact",)),
    "full_state_preview": (F, {"observation": {"mode": "state", "preview": [0.5, 1.0]}}, 1.0, ("fast",)),
}


def _flat(prefix: str, obj: Any, out: dict[str, np.ndarray]) -> None:
    if isinstance(obj, dict):
        for k, v in obj.items():
            _flat(f"{prefix}/{k}" if prefix else k, v, out)
    else:
        out[prefix] = np.asarray(obj, dtype=float)


class Agreement:
    """The largest difference of every quantity over a run and the quantity's size (its largest magnitude)."""

    def __init__(self) -> None:
        self.diff: dict[str, float] = {}
        self.size: dict[str, float] = {}

    def add(self, name: str, got: Any, want: Any) -> None:
        got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
        assert got.shape == want.shape, f"{name}: shape {got.shape}, the reference's {want.shape}"
        if not got.size:
            return
        with np.errstate(invalid="ignore"):  # an empty record's -inf maxima: equal, not NaN
            d = np.where(got == want, 0.0, np.abs(got - want))
        self.diff[name] = max(self.diff.get(name, 0.0), float(np.max(d)))
        self.size[name] = max(self.size.get(name, 0.0), float(np.max(np.where(np.isinf(want), 0.0, np.abs(want)))))

    def check(self, rtol: float = RTOL) -> None:
        bad = {k: (d, self.size[k]) for k, d in self.diff.items() if not d <= rtol * self.size[k]}
        assert not bad, "differences beyond rtol x size: " + ", ".join(
            f"{k}: {d:.3g} of {s:.3g}" for k, (d, s) in bad.items())

    def add_state(self, core: Any, state: CoreState, rows: Any = slice(None)) -> None:
        rec = core.recorder
        for name, got in (("z", core.z), ("pattern", core.pattern), ("k", core.k), ("force", core.force),
                          ("command", core.command), ("last_action", core.last_action),
                          ("record_means", rec.means), ("record_maxima", rec.maxima), ("record_power", rec.power),
                          ("record_steps", rec.steps)):
            self.add(f"state/{name}", got[rows], getattr(state, name))


def _settings(core: Any) -> PeriodSettings:
    return PeriodSettings.from_config(core.config, core.obs.scales)


def _run(env_id: str, kw: dict[str, Any], amp: float, periods: int = 80, seed: int = 4
         ) -> tuple[Agreement, dict[str, bool]]:
    """``periods`` control periods of the single env and of the reference from the env's state after a reset."""
    env = gym.make(env_id, info_signals=True, episode_duration=max(1.0, periods * 0.01), **kw)
    env.reset(seed=seed)
    core = env.unwrapped.core
    settings, physics = _settings(core), core.phys[0]
    state, road = CoreState.of_core(core), EpisodeRoad.of_core(core)
    rows0 = core.kernel_rows
    rng = np.random.default_rng(seed)
    agree = Agreement()
    seen = {"bump_stop": False, "airborne": False}
    w = settings.n_warm
    for _ in range(periods):
        a = rng.uniform(-amp, amp, core.nc).astype(np.float32)
        k = int(state.k[0])
        obs, r, _, _, info = env.step(a)
        state, res = reference_step(settings, physics, state, a.astype(float)[None], road)
        got: dict[str, np.ndarray] = {}
        want: dict[str, np.ndarray] = {}
        _flat("", {key: v for key, v in info.items() if key != "episode_metrics"}, got)
        _flat("", res.info, want)
        assert got.keys() == want.keys()
        for key in want:
            agree.add(f"info/{key}", got[key], want[key][0])
        agree.add("reward", r, res.reward[0])
        agree.add("seat", core.recorder.seat[0, w + k * settings.K + 1 : w + (k + 1) * settings.K + 1], res.seat[0])
        np.testing.assert_array_max_ulp(obs, res.observation[0].astype(np.float32), maxulp=1)
        agree.add("observation", obs, res.observation[0].astype(np.float32))
        agree.add_state(core, state)
        seen["bump_stop"] |= bool(res.info["cost"]["bump_stop"][0] > 0)
        seen["airborne"] |= bool(res.terms["airborne"][0] > 0)
    fast = core.kernel_rows - rows0
    seen["fast"], seen["exact"] = fast > 0, fast < periods
    return agree, seen


@pytest.mark.parametrize("case", list(CASES))
def test_kernels_equal_the_reference_step(case):
    env_id, kw, amp, needs = CASES[case]
    agree, seen = _run(env_id, kw, amp)
    agree.check()
    missing = [n for n in needs if not seen[n]]
    assert not missing, f"the run did not include {missing}; seen {seen}"


@pytest.mark.parametrize("env_id, kw", [(Q, {}), (H, {"actuator": {"mode": "semi_active"}}),
                                        (F, {"road": {"classes": ["D"]}})])
def test_warm_up_equals_the_reference_from_rest(env_id, kw):
    """The reset's warm-up (lean periods on the one-matrix path, then a whole one) is the reference's passive
    periods from static equilibrium on the episode's road: the state at the start, the seat record, the
    first observation."""
    env = gym.make(env_id, warmup=0.5, **kw)
    obs, _ = env.reset(seed=2)
    core = env.unwrapped.core
    settings, physics, road = _settings(core), core.phys[0], EpisodeRoad.of_core(core)
    state = rest_state(settings, physics, road)
    passive = passive_action(settings, physics, 1)
    seat = [np.zeros((1, 0))]
    res = None
    while state.k[0] < 0:
        state, res = reference_step(settings, physics, state, passive, road)
        seat.append(res.seat)
    assert res is not None
    agree = Agreement()
    agree.add_state(core, state)
    agree.add("seat", core.recorder.seat[:, 1 : settings.n_warm + 1], np.concatenate(seat, axis=1))
    agree.add("seat_at_start", core.recorder.seat[:, settings.n_warm], res.seat[:, -1])
    np.testing.assert_array_max_ulp(obs, res.observation[0].astype(np.float32), maxulp=1)
    agree.check()


def test_vector_env_with_a_vehicle_per_env_equals_the_reference():
    """A native vector env whose envs drive different vehicles (randomization): each env's rows against the
    reference of its own parameter set, for every env at once (its arrays)."""
    n = 3
    vec = gym.make_vec(H, num_envs=n, vectorization_mode="vector_entry_point", info_signals=True,
                       randomization={"ms": [500.0, 700.0], "kf": [15000.0, 25000.0]}, road={"classes": ["D"]},
                       episode_duration=1.0)
    vec.reset(seed=9)
    core = vec.unwrapped.core
    assert len({id(p) for p in core.phys}) == n
    settings = _settings(core)
    states = [CoreState.of_core(core).rows(np.array([i])) for i in range(n)]
    roads = [EpisodeRoad.of_core(core).rows(np.array([i])) for i in range(n)]
    rng = np.random.default_rng(0)
    agree = Agreement()
    for _ in range(60):
        a = rng.uniform(-1.2, 1.2, (n, core.nc)).astype(np.float32)
        obs, r, _, _, info = vec.step(a)
        got: dict[str, np.ndarray] = {}
        _flat("", info, got)
        for i in range(n):
            states[i], res = reference_step(settings, core.phys[i], states[i], a[i : i + 1].astype(float), roads[i])
            want: dict[str, np.ndarray] = {}
            _flat("", res.info, want)
            for key in want:
                agree.add(f"info/{key}", got[key][i], want[key][0])
            agree.add("reward", r[i], res.reward[0])
            np.testing.assert_array_max_ulp(obs[i], res.observation[0].astype(np.float32), maxulp=1)
            agree.add_state(core, states[i], np.array([i]))
    agree.check()


def test_the_envs_do_not_import_the_reference():
    """The reference is a test oracle: making, resetting and stepping an env leaves it unimported."""
    code = ("import sys, gymnasium as gym, suspension_env; e = gym.make('suspension_env/HalfCar-v0'); e.reset(seed=0); "
            "e.step(e.action_space.sample()); print('suspension_env.envs.reference_step' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "False"
