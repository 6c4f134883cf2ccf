"""Many designs of one controller on the same tuning episodes, side by side in one native vector env.

:func:`~.tune.tune` compares designs on common random numbers: every design drives the episodes seeded
``first_seed, first_seed + 1, ...``. A design alone fills a small vector env (2 to 64 cars), where a step costs
about as much per call as per car; :class:`DesignBatch` puts ``D`` designs' episodes in one env of ``D x E``
cars instead, design ``d`` driving cars ``d E .. (d + 1) E - 1``, each car seeded as it would be alone. So each
design's returns are those of its own rollout (the same seeds, the same per-car physics; the one difference is
the last bits of a controller's matrix products, which BLAS may block differently for another batch size).

Only controllers whose action for a car depends on that car's observations and memory alone, deterministically
and cheaply (``Controller.design_batch``: the passive car, skyhook, groundhook, hybrid and the LQRs) are batched:
each of the ``D`` controllers computes the actions of all ``D x E`` cars and keeps its own rows (the controllers
read the env they are built on, so each is built on the whole batch). A sampling MPC draws its samples per car
from one generator, so its draws would change with the batch size, and it is too slow for ``D x`` its work:
those designs run one after the other, as before.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..controllers import CONTROLLERS
from ..evaluation.rollout import rollout
from ..tasks import TaskSpec
from ..tasks.references import reference_env

#: the most cars of one batch of designs (about 40 MB of road and records for the quarter car at 1000 steps)
MAX_CARS = 512
#: the most cars of one design's own env (its episodes run in batches of these)
ONE_DESIGN_CARS = 64


class _SideBySide:
    """A policy driving ``E`` cars per controller: controller ``d``'s actions for rows ``d E .. (d + 1) E - 1``."""

    def __init__(self, controllers: list[Any], per_design: int) -> None:
        self.controllers, self.E = controllers, per_design

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        states = state if state is not None else [None] * len(self.controllers)
        rows, new_states = [], []
        for d, (ctrl, s) in enumerate(zip(self.controllers, states, strict=True)):
            action, s = ctrl.predict(observation, state=s, episode_start=episode_start, deterministic=True)
            rows.append(np.asarray(action)[d * self.E : (d + 1) * self.E])
            new_states.append(s)
        return np.concatenate(rows, axis=0), new_states


class DesignBatch:
    """The returns of designs of ``controller`` on ``episodes`` tuning episodes of ``spec`` from ``first_seed``.

    :meth:`returns` takes a list of constructor arguments (one design each) and gives each design's episode
    returns, or the exception that building or driving it raised. Designs run ``MAX_CARS // episodes`` at a time
    where the controller allows it (``design_batch``), one at a time otherwise.
    """

    def __init__(self, spec: TaskSpec, controller: str, episodes: int, first_seed: int,
                 max_cars: int = MAX_CARS) -> None:
        self.spec, self.name, self.E, self.first_seed = spec, controller, int(episodes), int(first_seed)
        self.cls = CONTROLLERS[controller]
        #: the env of one design (the configuration every design is built for and the batches copy)
        self.env = reference_env(spec, controller, num_envs=min(self.E, ONE_DESIGN_CARS), info_signals=True)
        lo, hi = self.env.unwrapped.config.road.speed_range
        self._extra = {"speed": lo} if self.cls.needs_speed and lo == hi else {}
        self.per_batch = max(1, int(max_cars) // self.E) if getattr(self.cls, "design_batch", False) else 1
        self._envs: dict[int, Any] = {}  # designs per batch -> its env

    def one(self, kwargs: dict[str, Any]) -> np.ndarray:
        """The returns of one design on the tuning episodes, in its own env."""
        policy = self.cls(self.env, **kwargs, **self._extra)
        return rollout(self.env, policy, self.E, self.first_seed, None, record=0).returns

    def returns(self, designs: list[dict[str, Any]]) -> list[np.ndarray | Exception]:
        """Each design's returns ``(episodes,)``, or what building or driving it raised (``ValueError``, a
        singular design's ``LinAlgError``)."""
        out: list[np.ndarray | Exception] = []
        for c in range(0, len(designs), self.per_batch):
            chunk = designs[c : c + self.per_batch]
            out.extend(self._chunk(chunk) if len(chunk) > 1 else self._alone(chunk[0]))
        return out

    def _alone(self, kwargs: dict[str, Any]) -> list[np.ndarray | Exception]:
        try:
            return [self.one(kwargs)]
        except (ValueError, np.linalg.LinAlgError) as exc:
            return [exc]

    def _chunk(self, designs: list[dict[str, Any]]) -> list[np.ndarray | Exception]:
        """Designs side by side in one env; a design that cannot be built is left out (its exception kept)."""
        env = self._envs.get(len(designs))
        if env is None:
            env = self._envs[len(designs)] = reference_env(self.spec, self.name, num_envs=len(designs) * self.E,
                                                           info_signals=True)
        built: list[tuple[int, Any]] = []
        out: list[np.ndarray | Exception] = [ValueError("not run")] * len(designs)
        for j, kwargs in enumerate(designs):
            try:
                built.append((j, self.cls(env, **kwargs, **self._extra)))
            except (ValueError, np.linalg.LinAlgError) as exc:
                out[j] = exc
        if len(built) < len(designs):  # the rest, in an env of their number
            for j, ret in zip([j for j, _ in built], self.returns([designs[j] for j, _ in built]), strict=True):
                out[j] = ret
            return out
        seeds = [self.first_seed + i for _ in designs for i in range(self.E)]
        try:
            res = rollout(env, _SideBySide([c for _, c in built], self.E), len(seeds), seeds, None, record=0)
        except (ValueError, np.linalg.LinAlgError):  # which design failed: each alone says
            return [r for kwargs in designs for r in self._alone(kwargs)]
        return list(res.returns.reshape(len(designs), self.E))

    def close(self) -> None:
        for env in (self.env, *self._envs.values()):
            env.close()
