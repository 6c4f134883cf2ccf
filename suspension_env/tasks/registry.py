"""The benchmark's task suite v1 (frozen) and the guard that keeps its held-out episodes held out.

Every held-out seed of every suite version lies in :data:`HELDOUT_BLOCK` (9 000 000 to 9 999 999); task ``k``
of v1 holds ``9 000 000 + 1000 k`` onward. Training envs never draw them (their seeds are 128-bit children
of the run seed, :mod:`suspension_env.agents.seeding`); :func:`check_not_heldout` refuses any other seed range that reaches
into one (the periodic and the final evaluation of a train config, a sweep's evaluation, a tuning run),
naming the task.

``quarter_course`` joined the suite once its layout (the events' number, types, sizes, order and positions)
was drawn per episode seed (``road.events: {random: ...}``): its held-out episodes are courses never seen in
training.
"""

from __future__ import annotations

from .spec import INFORMATION_CLASSES, TaskSpec, file_sha256

#: every suite version's held-out seeds lie in this block; training, tuning and sweeps must stay out of it
HELDOUT_BLOCK = range(9_000_000, 10_000_000)

_Q = "suspension_env/QuarterCar-v0"
#: the references of an active task without preview. The MPC among them is ``mpc_rt``, the sampling MPC sized to
#: fit the 10 ms control period (its p95 step time does): the full ``mpc`` (horizon 20, 32 samples, 4 road futures)
#: takes some 50 ms per car and step, about 27 minutes for one task's 32 held-out episodes, too slow to be a bar
#: every benchmark run recomputes; it is measured beside the suite instead (README). The preview MPC is left out
#: for the same reason: on quarter_preview nothing binds, and the preview LQR it builds on is optimal there.
_NO_PREVIEW_ACTIVE = ("skyhook", "groundhook", "hybrid", "lqr", "mpc_rt")

SUITE_V1: tuple[TaskSpec, ...] = (
    TaskSpec("quarter_class_c", 1, _Q, "quarter_class_c",
             "71838508b620f222af9f8d186d2741b7cdd4f2f4583c594a3cde70743a2b008e", 32, 9_000_000, "no_preview",
             "ride comfort of a linear quarter car with a +-2.5 kN actuator on class C roads at 72 km/h, observing "
             "what a production car measures",
             {"no_preview": _NO_PREVIEW_ACTIVE}),
    TaskSpec("quarter_preview", 1, _Q, "quarter_preview",
             "d0ea61b14a90d117cbdeff3271efcef191729318efebdf9e782f379d98ed2468", 32, 9_001_000, "preview",
             "the same car and road with 0.2-2.0 m of road preview: what knowing the road ahead is worth",
             {"no_preview": _NO_PREVIEW_ACTIVE, "preview": ("lqr_preview",)}),
    TaskSpec("quarter_semi_active", 1, _Q, "quarter_semi_active",
             "63a7372b95cf259c530c66efea9f7def5525b02bb8b5e412da0968e6ab2c65bf", 32, 9_002_000, "no_preview",
             "a semi-active damper (300-5000 N s/m) that can only dissipate: a constraint that binds at every "
             "sign change of the suspension velocity",
             {"no_preview": ("skyhook", "groundhook", "hybrid", "lqr", "lookahead")}),
    TaskSpec("quarter_severe", 1, _Q, "quarter_severe",
             "cc77199ad1992d8d4f33a80e8ef5bd509ca204e95d21be18cecebd3071a44bfd", 32, 9_003_000, "no_preview",
             "class D-E roads at 108 km/h with +-60 mm bump stops and a tire that can leave the road: saturation, "
             "stops and lift-off bind",
             {"no_preview": _NO_PREVIEW_ACTIVE}),
    TaskSpec("quarter_course", 1, _Q, "quarter_course",
             "024f35cd9020353aff8df55addef420addf04d845d58c21ed7639b837d446fa8", 32, 9_006_000, "no_preview",
             "bumps, potholes and steps (4-12 cm) drawn per episode on a class B road at 36-90 km/h, with bump stops "
             "and a tire that can leave the road: events arrive unannounced",
             {"no_preview": _NO_PREVIEW_ACTIVE}),
    TaskSpec("half_class_c", 1, "suspension_env/HalfCar-v0", "half_class_c",
             "fcab7c72b2b6a930fc11bfe8a7031db0f954204b028a476ed90d88e6865e598e", 32, 9_004_000, "no_preview",
             "the report's service vehicle as a pitch-plane half car on class C at 72 km/h: the rear wheels meet "
             "the front wheels' road 0.135 s later",
             {"no_preview": _NO_PREVIEW_ACTIVE, "memory": ("lqr_wheelbase",)}),
    TaskSpec("full_class_c", 1, "suspension_env/FullCar-v0", "full_class_c",
             "79aab70c81d4e6f32d0dff85fa6affad5c7ec92b59c53a7629161c0386792076", 32, 9_005_000, "no_preview",
             "the sedan as a full car (heave, pitch, roll, four wheels) on two coherent class C tracks at 72 km/h",
             {"no_preview": _NO_PREVIEW_ACTIVE, "memory": ("lqr_wheelbase",)}),
)

#: the registry: ``<name>-v<version>`` to its definition
TASKS: dict[str, TaskSpec] = {t.id: t for t in SUITE_V1}


def task_names() -> list[str]:
    """The registered task ids (``quarter_severe-v1``, ...)."""
    return sorted(TASKS)


def get_task(name: str) -> TaskSpec:
    """The task ``name`` (``quarter_severe-v1``; a bare ``quarter_severe`` is its newest version)."""
    if not isinstance(name, str):
        raise TypeError(f"task must be a task name (str), got {type(name).__name__} {name!r}")
    if name in TASKS:
        return TASKS[name]
    versions = [t for t in TASKS.values() if t.name == name]
    if not versions:
        raise ValueError(f"unknown task {name!r}; the tasks are {task_names()}")
    return max(versions, key=lambda t: t.version)


def check_not_heldout(what: str, first: int, count: int) -> None:
    """Refuse the episode seeds ``first .. first + count - 1`` (named ``what``, a config key) when they reach into
    a task's held-out episodes: held-out seeds are never used for training, tuning or model selection."""
    last = first + max(int(count), 1) - 1
    for task in TASKS.values():
        lo, hi = task.heldout.start, task.heldout.stop - 1
        if first <= hi and last >= lo:
            raise ValueError(f"{what}: seeds {first}..{last} reach into the held-out episodes of task {task.id} "
                             f"(seeds {lo}..{hi}); training, tuning and sweeps must stay out of "
                             f"{HELDOUT_BLOCK.start}..{HELDOUT_BLOCK.stop - 1}")


def check_suite(tasks: tuple[TaskSpec, ...] = SUITE_V1) -> None:
    """The suite's own invariants: classes known, at least 32 episodes, held-out ranges in the block and
    pairwise disjoint, ids unique."""
    seen: list[TaskSpec] = []
    for t in tasks:
        if t.information not in INFORMATION_CLASSES or set(t.references) - set(INFORMATION_CLASSES):
            raise ValueError(f"task {t.id}: information classes must be among {list(INFORMATION_CLASSES)}")
        if t.episodes < 32:
            raise ValueError(f"task {t.id}: a task is scored on at least 32 episodes, not {t.episodes}")
        if t.heldout.start < HELDOUT_BLOCK.start or t.heldout.stop > HELDOUT_BLOCK.stop:
            raise ValueError(f"task {t.id}: held-out seeds {t.heldout} outside the block {HELDOUT_BLOCK}")
        for s in seen:
            if s.id == t.id or (t.heldout.start < s.heldout.stop and s.heldout.start < t.heldout.stop):
                raise ValueError(f"tasks {s.id} and {t.id} overlap (id or held-out seeds)")
        seen.append(t)


check_suite()

__all__ = ["HELDOUT_BLOCK", "SUITE_V1", "TASKS", "check_not_heldout", "check_suite", "file_sha256", "get_task",
           "task_names"]
