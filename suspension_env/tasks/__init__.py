"""The benchmark's tasks: named, versioned env configs with a frozen held-out protocol (:mod:`.registry`)."""

from .registry import HELDOUT_BLOCK, SUITE_V1, TASKS, check_not_heldout, get_task, task_names
from .spec import INFORMATION_CLASSES, TaskSpec

__all__ = ["HELDOUT_BLOCK", "INFORMATION_CLASSES", "SUITE_V1", "TASKS", "TaskSpec", "check_not_heldout", "get_task",
           "task_names"]
