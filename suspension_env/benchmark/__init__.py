"""The benchmark: policies scored on the task suite's frozen protocol (:mod:`.run`, :mod:`.scores`)."""

from .run import benchmark, markdown
from .scores import aggregates, iqm, performance_profile, probability_of_improvement, task_score

__all__ = ["aggregates", "benchmark", "iqm", "markdown", "performance_profile", "probability_of_improvement",
           "task_score"]
