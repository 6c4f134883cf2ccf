"""Evaluate an RL Zoo (``rl_zoo3``) run with ``suspension_env.evaluation``: export its observation statistics.

The Zoo keeps a run's observation normalization as a pickled ``VecNormalize``
(``<run>/<env name>/vecnormalize.pkl``, beside the final model ``<run>/<env name>.zip``);
:func:`suspension_env.evaluation.evaluate` applies a model's statistics only from plain arrays beside the
model (``<model>_normalization.npz``) and otherwise feeds it raw observations. This writes that file::

    python -m suspension_env.agents.zoo logs/ppo/suspension_env-QuarterCar-v0_1
    suspension-env evaluate --env quarter_class_c \\
        --policy passive,logs/ppo/suspension_env-QuarterCar-v0_1/suspension_env-QuarterCar-v0.zip

Reading ``vecnormalize.pkl`` runs pickled code: export only runs you trust (your own). The Zoo rewrites
that file when a new best model is found and again at the end, so the statistics fit the final model
(``<env name>.zip``), not ``best_model.zip``.

:class:`RolloutWithinBudget` is the callback every entry of ``configs/zoo/*.yml`` names: ``-n`` bounds a
run's steps, which a sampled rollout larger than it would not respect.
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path

from stable_baselines3.common.callbacks import BaseCallback

from suspension_env.evaluation.policies import save_normalization


class RolloutWithinBudget(BaseCallback):
    """Refuse, when training starts, a model whose one rollout is larger than the run's budget (``-n``):
    PPO's ``n_steps x n_envs``, SAC's and TD3's ``train_freq x n_envs`` steps, which SB3 collects in full
    however small the budget (``-optimize`` with ``n_envs: 16`` can draw ``n_steps`` 4096: 65 536 steps).

    Named in ``configs/zoo/*.yml`` (``callback: suspension_env.agents.zoo.RolloutWithinBudget``). The ``ValueError`` stops a
    plain run before its first step, naming the sizes; under ``-optimize`` the Zoo prunes such a trial
    (``TrialPruned``), so every trial stays within ``-n``."""

    def _on_training_start(self) -> None:
        from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

        model: object = self.model
        n_envs = int(getattr(model, "n_envs", 1))
        if isinstance(model, OnPolicyAlgorithm):  # (SAC has an n_steps too: its n-step returns)
            per_env, what = int(model.n_steps), "n_steps"
        else:
            freq = getattr(model, "train_freq", None)
            if freq is None or getattr(getattr(freq, "unit", None), "value", "step") != "step":
                return  # counted in episodes: no step count to compare
            per_env, what = int(freq.frequency), "train_freq"
        budget = int(getattr(model, "_total_timesteps", 0)) - int(getattr(model, "num_timesteps", 0))
        if per_env * n_envs > budget > 0:
            raise ValueError(f"one rollout ({what} {per_env} x n_envs {n_envs} = {per_env * n_envs} steps) is larger "
                             f"than the budget of {budget} steps (-n): give a larger -n or fewer n_envs")

    def _on_step(self) -> bool:
        return True


def final_model(run_dir: str | Path) -> Path:
    """The final model of a Zoo run folder ``<log folder>/<algo>/<env name>_<id>``: ``<env name>.zip``."""
    run = Path(run_dir)
    name, _, run_id = run.name.rpartition("_")
    if not name or not run_id.isdigit():
        raise ValueError(f"{str(run)!r} is not a Zoo run folder (<log folder>/<algo>/<env name>_<id>)")
    model = run / f"{name}.zip"
    if not model.is_file():
        raise ValueError(f"{str(run)!r} has no final model {model.name} (did the training finish?)")
    return model


def export_normalization(run_dir: str | Path) -> Path | None:
    """Write ``<model>_normalization.npz`` beside the run's final model; ``None`` if it was trained without
    observation normalization."""
    from stable_baselines3.common.vec_env import VecNormalize

    model = final_model(run_dir)
    stats = model.with_suffix("") / "vecnormalize.pkl"
    if not stats.is_file():
        return None
    with stats.open("rb") as f:
        venv = pickle.load(f)  # noqa: S301 - the user's own run (see the module doc)
    if not isinstance(venv, VecNormalize):
        raise ValueError(f"{str(stats)!r} holds a {type(venv).__name__}, not a VecNormalize")
    if not venv.norm_obs:
        return None
    rms = venv.obs_rms
    return save_normalization(model, rms.mean, rms.var, venv.epsilon, venv.clip_obs)  # type: ignore[union-attr,attr-defined]


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1 or args[0] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[0] + "\nusage: python -m suspension_env.agents.zoo <zoo run folder>",
              file=sys.stderr)
        return 2
    try:
        path = export_normalization(args[0])
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(path if path is not None else "trained without observation normalization: nothing to export")
    return 0


if __name__ == "__main__":
    sys.exit(main())
