"""suspension-env: reinforcement-learning environments and passive analysis for vehicle suspension.

Importing the package registers the Gymnasium environments ``suspension_env/QuarterCar-v0``,
``suspension_env/HalfCar-v0`` and ``suspension_env/FullCar-v0`` (each with a native vector entry point), and
nothing more: the subpackages load when first used (``suspension_env.models`` is imported on first access),
so the import stays cheap (``benchmarks/import_time.py``).

Subpackages: :mod:`suspension_env.models` (vehicle parameters, linear core, batch stepper),
:mod:`suspension_env.roads` (events and ISO 8608 random roads), :mod:`suspension_env.iso2631`
(ISO 2631-1 weightings, filters, metrics), :mod:`suspension_env.analysis` (modes, frequency
responses, simulation, reference solver) and :mod:`suspension_env.envs` (the environments).
"""

from typing import TYPE_CHECKING

from ._lazy import attach
from .envs.registration import ENV_IDS, register_envs

__version__ = "0.1.0"
__all__ = ["ENV_IDS", "__version__"]
if not TYPE_CHECKING:  # a subpackage loads when first read (suspension_env.models); type checkers know them
    __getattr__, __dir__ = attach(__name__)

register_envs()
