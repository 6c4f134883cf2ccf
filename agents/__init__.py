"""The training pipeline, ``suspension_env.agents`` (the checkout's ``agents/`` folder, mapped into the package by
``pyproject.toml``'s ``package-dir``): the algorithm registry, the config schema, the engines (Stable-Baselines3's
and RLlib's), the run folder, the VecEnv adapter, callbacks, sweeps. It needs the ``train`` extra.

It is never the top-level ``agents`` (the import name of other distributions, such as ``openai-agents``): imported
so, it refuses, so that no module of it is ever loaded twice under two names.
"""

if __name__ != "suspension_env.agents":
    raise ImportError(f"the training pipeline is the package suspension_env.agents; import it as such, not as "
                      f"{__name__!r} (the checkout's agents/ folder is mapped to suspension_env.agents by pyproject.toml's "
                      f"package-dir: pip install -e . makes it importable)")

from .algorithms import ALGORITHMS, Algorithm, algorithm  # noqa: E402
from .config import EvalConfig, NormalizeConfig, TrainConfig, train_config  # noqa: E402

__all__ = ["ALGORITHMS", "Algorithm", "EvalConfig", "NormalizeConfig", "TrainConfig", "algorithm", "train_config"]
