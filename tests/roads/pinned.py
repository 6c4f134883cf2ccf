"""Numbers that pin an episode across code changes, and their comparison: within floating-point rounding, not to
the bit.

Digests of the raw bytes held on one machine only: NumPy picks its SIMD kernels by the CPU it runs on, so a road
synthesised on a CPU with AVX-512 differs in its last bits from the same road synthesised on one without (seen here,
on an AMD EPYC with AVX-512: every random road's digest changed and the report's bump, which has no random road, kept
its own; with ``NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL"`` the old digests came back, and the pins written both
ways differ by at most 1.2e-14 relative). A change of the code that changes a road changes it by far more than
rounding, so the pins are numbers compared with a relative tolerance of 1e-9: the length, the sum, the sum of squares
and eight samples of each array.

``python tests/roads/pinned.py OUT.json fixed|heldout`` (:func:`main`) writes the pins of the episodes the tests name
with the ``suspension_env`` that ``PYTHONPATH`` imports: ``pinned_episodes.json`` was written with ``PYTHONPATH`` at a
worktree of the commit each test names, the code before the change the pin guards against.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

PINS = Path(__file__).with_name("pinned_episodes.json")
RTOL = 1e-9
SAMPLES = 8


def fingerprint(a: Any) -> list[float]:
    """The length, the sum, the sum of squares and ``SAMPLES`` evenly spaced samples of the flattened array."""
    x = np.asarray(a, dtype=np.float64).ravel()
    picks = x[np.linspace(0, x.size - 1, SAMPLES).round().astype(int)] if x.size else np.zeros(0)
    return [float(x.size), float(x.sum()), float(np.square(x).sum()), *map(float, picks)]


def assert_same(measured: dict[str, list[float]], pinned: dict[str, list[float]]) -> None:
    """Every pinned fingerprint equal within ``RTOL`` (and an absolute 1e-12, for values that cancel to about zero)."""
    assert measured.keys() == pinned.keys()
    for key in pinned:
        np.testing.assert_allclose(measured[key], pinned[key], rtol=RTOL, atol=1e-12, err_msg=key)


def load(name: str) -> dict[str, list[float]]:
    return json.loads(PINS.read_text())[name]


def episode_fingerprints(env_id: str, config: Any, row: int | None = None, seed: int = 5,
                         steps: int = 40) -> dict[str, list[float]]:
    """An episode of a single env seeded ``seed`` (``row=None``), or env ``row`` of a native vector env of 3 seeded
    ``seed - row`` (env i is the single env seeded seed + i): the road under the wheels (``core.zr``), the
    observations and the rewards of ``steps`` steps of the action 0.3 sin(k)."""
    import gymnasium as gym

    import suspension_env  # noqa: F401  (registers the envs)

    n = 3
    if row is None:
        env = gym.make(env_id, config=config)
        obs, _ = env.reset(seed=seed)
        road, shape = env.unwrapped.core.zr, env.action_space.shape
    else:
        env = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", config=config)
        obs, _ = env.reset(seed=seed - row)
        road, shape = env.unwrapped.core.zr[row : row + 1], env.single_action_space.shape
    observations, rewards = [obs if row is None else obs[row]], []
    for k in range(steps):
        action = np.full(shape, 0.3 * np.sin(k), dtype=np.float32)
        obs, reward, *_ = env.step(action if row is None else np.stack([action] * n))
        observations.append(obs if row is None else obs[row])
        rewards.append(reward if row is None else reward[row])
    env.close()
    return {"road": fingerprint(road), "observations": fingerprint(observations), "rewards": fingerprint(rewards)}


def heldout_road_fingerprints(name: str) -> dict[str, list[float]]:
    """Task ``name``'s first held-out episode: each track's synthesised heights, and the road under the wheels."""
    import gymnasium as gym

    from suspension_env.tasks import get_task

    task = get_task(name)
    env = gym.make(task.env_id, config=task.env_config)
    env.reset(seed=task.heldout_seed)
    core = env.unwrapped.core
    road = core.roads[0]
    tracks = [road] if hasattr(road, "heights") else [road.left, road.right]
    pins = {f"track{k}": fingerprint(t.heights) for k, t in enumerate(tracks)}
    pins["road"] = fingerprint(core.zr[0])
    env.close()
    return pins


#: the fixed roads pinned in the vector env too, and the tasks whose first held-out road is pinned
VECTOR_PINS = ("quarter_severe", "report_bump", "fixed_course")
HELDOUT_PINS = ("quarter_severe", "half_class_c", "full_class_c")


def main(argv: list[str]) -> int:  # pragma: no cover - run by hand on an old commit
    """``pinned.py OUT.json fixed|heldout``: the fixed roads' episodes (``test_fixed_roads_unchanged``), or the
    tasks' held-out roads (``test_bank``), with the ``suspension_env`` that ``PYTHONPATH`` imports."""
    import suspension_env  # the old commit's package (PYTHONPATH), imported before this checkout's tests are

    print("pinning with", suspension_env.__file__)
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    out, which = Path(argv[0]), argv[1]
    pins: dict[str, Any] = json.loads(out.read_text()) if out.exists() else {}
    if which == "fixed":
        from tests.roads.test_fixed_roads_unchanged import PINNED, pin_name

        for env_id, config in PINNED:
            pins[pin_name(config)] = episode_fingerprints(env_id, config)
            if pin_name(config) in VECTOR_PINS:
                pins[pin_name(config) + "/vector"] = episode_fingerprints(env_id, config, row=2)
    else:
        for name in HELDOUT_PINS:
            pins["heldout/" + name] = heldout_road_fingerprints(name)
    out.write_text(json.dumps(pins, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
