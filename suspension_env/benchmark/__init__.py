"""The benchmark: policies scored on the task suite's frozen protocol (:mod:`.run`, :mod:`.scores`) against the
classical references tuned per task (:mod:`.tune`, shipped in ``configs/references``; built by :func:`reference`)."""

from ..tasks.references import reference, reference_env, shipped_references
from .run import benchmark, markdown
from .scores import aggregates, iqm, performance_profile, probability_of_improvement, task_score

__all__ = ["aggregates", "benchmark", "iqm", "markdown", "performance_profile", "probability_of_improvement",
           "reference", "reference_env", "shipped_references", "task_score"]
