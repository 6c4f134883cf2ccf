"""The tuned classical references each task ships, and the controllers built from them.

``suspension-env tune --task T --controller C --ship`` writes the tuned constructor arguments of controller ``C``
for task ``T`` into ``suspension_env/configs/references/<task id>.yaml`` (with the command, the tuning seeds,
the sampler and the tuning-episode returns of the tuned and the textbook design). On an env of that task,
``evaluate`` and ``benchmark`` build ``C`` from them; ``textbook:C`` is the untuned design (the constructor's
defaults: the env's reward weights, the default gains).

From Python::

    import gymnasium as gym
    from suspension_env.benchmark import reference, reference_env

    env = reference_env("quarter_severe", "lqr")          # the task's env, observing what the LQR needs
    lqr = reference("quarter_severe", "lqr", env)         # the LQR tuned for quarter_severe-v1
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any

from ..config_files import safe_load
from ..controllers import CONTROLLERS, Controller
from ..resources import data_dir
from .registry import get_task
from .spec import TaskSpec

#: the prefix of a policy spec naming a controller's untuned design on a task env (``textbook:lqr``)
TEXTBOOK_PREFIX = "textbook:"


def references_dir() -> Path:
    """Where the shipped reference files live (``suspension_env/configs/references``)."""
    return data_dir("configs", "references")


def reference_file(task: str | TaskSpec) -> Path:
    """The shipped reference file of ``task`` (it may not exist yet)."""
    spec = task if isinstance(task, TaskSpec) else get_task(task)
    return references_dir() / f"{spec.id}.yaml"


@cache
def _load(path: str) -> dict[str, Any]:
    p = Path(path)
    if not p.is_file():
        return {}
    with open(p, encoding="utf-8") as fh:
        data = safe_load(fh)
    if not isinstance(data, dict) or not isinstance(data.get("references", {}), dict):
        raise ValueError(f"{str(p)!r} is not a reference file (a mapping with 'task' and 'references')")
    return data


def shipped_references(task: str | TaskSpec) -> dict[str, dict[str, Any]]:
    """The tuned references shipped for ``task``: controller name -> its record (``kwargs``, scores, command)."""
    spec = task if isinstance(task, TaskSpec) else get_task(task)
    data = _load(str(reference_file(spec)))
    if data and data.get("task") != spec.id:
        raise ValueError(f"{str(reference_file(spec))!r} is for task {data.get('task')!r}, not {spec.id!r}")
    refs = data.get("references", {}) if data else {}
    for name, rec in refs.items():
        if name not in CONTROLLERS or not isinstance(rec, dict) or not isinstance(rec.get("kwargs"), dict):
            raise ValueError(f"{str(reference_file(spec))!r}: reference {name!r} must be a controller name with a "
                             "'kwargs' mapping")
    return dict(refs)


def tuned_kwargs(task: str | TaskSpec, name: str) -> dict[str, Any] | None:
    """The tuned constructor arguments of controller ``name`` on ``task``, or ``None`` when none is shipped."""
    rec = shipped_references(task).get(name)
    return None if rec is None else dict(rec["kwargs"])


def _task_config(spec: TaskSpec) -> Any:
    """The task env's own config, as its env builds it (with the env's defaults: the half and the full car have
    their own reward weights)."""
    return _env_config_of(spec.env_id, spec.env_config)


@cache
def _env_config_of(env_id: str, config: str) -> Any:
    return made_config(env_id, {"config": config})


def made_config(env_id: str, kwargs: dict[str, Any]) -> Any:
    """The config of the env ``gym.make(env_id, **kwargs)`` builds (with the env's own defaults: a config file
    read alone lacks the half and the full car's reward weights)."""
    import gymnasium as gym  # noqa: PLC0415

    env = gym.make(env_id, **kwargs)
    try:
        return env.unwrapped.config  # type: ignore[attr-defined]
    finally:
        env.close()


#: the env config fields that define a task's episodes and cost (the observation may differ: each controller
#: observes what it needs; the per-step info signals do not change the dynamics)
_TASK_FIELDS = ("vehicle", "vehicle_overrides", "road", "actuator", "reward", "control_period", "physics_dt",
                "episode_duration", "warmup", "seat", "travel_limit", "contact", "randomization")


def _task_field(config: Any, name: str, want: Any) -> Any:
    """Field ``name`` of an env config as a task sees it: the road without its ``synthesis`` (how the ISO 8608
    episode roads are made, set to ``want``'s: a road bank's episodes have the distribution of the FFT's,
    :mod:`suspension_env.roads.bank`, so an env or a policy trained on one is of the same task)."""
    import dataclasses  # noqa: PLC0415

    value = getattr(config, name, None)
    if name == "road" and dataclasses.is_dataclass(value) and not isinstance(value, type) and hasattr(value, "synthesis"):
        value = dataclasses.replace(value, synthesis=want.road.synthesis)
    return value


def check_task_env(task: str | TaskSpec, env: Any) -> TaskSpec:
    """``ValueError`` unless ``env`` (single or native vector) is an env of ``task``: the same vehicle, road,
    actuator, reward, timing and contact as the task's env config."""
    spec = task if isinstance(task, TaskSpec) else get_task(task)
    from ..controllers.base import EnvLayout  # noqa: PLC0415

    have = EnvLayout.from_env(env).config
    want = _task_config(spec)
    differ = [f for f in _TASK_FIELDS if hasattr(want, f) and _task_field(have, f, want) != getattr(want, f)]
    if differ:
        raise ValueError(f"env: not an env of task {spec.id} (config {spec.env_config!r}): it differs in "
                         f"{', '.join(differ)}; make it with reference_env({spec.name!r}, name)")
    return spec


def task_of_config(config: Any) -> TaskSpec | None:
    """The task whose env an env config (an EnvConfig) is, or ``None``: the same vehicle, road (however its ISO 8608
    roads are made: ``road.synthesis``), actuator, reward, timing and contact. Tasks that differ only in what is
    observed (``quarter_class_c`` and ``quarter_preview``) are told apart by the observation: the same one first,
    then the one that does (or does not) observe a preview as the config does; among versions, the newest."""
    from .registry import TASKS  # noqa: PLC0415

    best: tuple[tuple[bool, bool, int], TaskSpec] | None = None
    for spec in TASKS.values():
        want = _task_config(spec)
        if not all(_task_field(config, f, want) == getattr(want, f) for f in _TASK_FIELDS if hasattr(want, f)):
            continue
        obs = getattr(config, "observation", None)
        rank = (obs == want.observation, bool(getattr(obs, "preview", ())) == bool(want.observation.preview),
                spec.version)
        if best is None or rank > best[0]:
            best = (rank, spec)
    return None if best is None else best[1]


def reference(task: str | TaskSpec, name: str, env: Any, **overrides: Any) -> Controller:
    """The controller ``name`` tuned for ``task``, built for ``env`` (an env of that task, single or native
    vector, observing what the controller needs: :func:`reference_env`). ``overrides`` go to the constructor
    on top of the tuned arguments (``speed=`` for a preview controller on a range of speeds, say).
    ``ValueError`` naming the task and the shipped references when ``name`` is not tuned for it."""
    spec = check_task_env(task, env)
    if name not in CONTROLLERS:
        raise ValueError(f"name: unknown controller {name!r}; the controllers are {sorted(CONTROLLERS)}")
    kwargs = tuned_kwargs(spec, name)
    if kwargs is None:
        raise ValueError(f"name: {name!r} is not tuned for task {spec.id}; tuned: "
                         f"{sorted(shipped_references(spec)) or 'none yet'} (suspension-env tune --task {spec.name} "
                         f"--controller {name} --ship tunes it; {TEXTBOOK_PREFIX}{name} is its untuned design)")
    return CONTROLLERS[name](env, **{**kwargs, **overrides})


def reference_env(task: str | TaskSpec, name: str | None = None, num_envs: int | None = None, **kwargs: Any) -> Any:
    """An env of ``task`` observing what controller ``name`` needs (its state, the preview LQR's preview):
    ``gym.make`` when ``num_envs`` is ``None``, else the native vector env of ``num_envs`` cars."""
    import gymnasium as gym  # noqa: PLC0415

    from ..evaluation.policies import observation_for  # noqa: PLC0415

    spec = task if isinstance(task, TaskSpec) else get_task(task)
    cfg = _task_config(spec)
    lo, hi = cfg.road.speed_range
    obs = observation_for(name, cfg.observation, lo if lo == hi else None, cfg.control_period) if name else None
    make_kwargs: dict[str, Any] = {"config": spec.env_config, **kwargs}
    if obs is not None:
        make_kwargs["observation"] = obs
    if num_envs is None:
        return gym.make(spec.env_id, **make_kwargs)
    return gym.make_vec(spec.env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **make_kwargs)


def describe_reference(task: TaskSpec, name: str) -> str:
    """One line: what the tuned ``name`` of ``task`` is (for tables and notes)."""
    kwargs = tuned_kwargs(task, name)
    if kwargs is None:
        return f"{name}: textbook design (not tuned for {task.id})"
    return f"{name}: tuned for {task.id} ({reference_file(task).name}): {kwargs}"


__all__ = ["TEXTBOOK_PREFIX", "check_task_env", "describe_reference", "reference", "reference_env",
           "made_config", "reference_file", "references_dir", "shipped_references", "task_of_config", "tuned_kwargs"]
