"""Policies by name: the baseline controllers, or a Stable-Baselines3 model file.

A policy spec is one of :data:`BASELINES`, the path of an SB3 model ``.zip`` (PPO, SAC, TD3 or
sb3-contrib's ARS, read from the zip's metadata), ``pretrained:<name>`` for a model shipped in
``suspension_env/pretrained/`` (only those files), or a Python factory ``package.module:function``: it is called
with the (vector) env and returns an object with SB3's ``predict``; like the controllers it may declare what it
observes (attributes ``needs_state``, ``needs_preview``, ``needs_speed``; a ``speed`` keyword is then passed).
On an env of a benchmark task, a baseline name is the controller tuned for that task
(``configs/references/<task>.yaml``, :mod:`suspension_env.tasks.references`) where one is shipped, and
``textbook:<name>`` its untuned design. A model trained with observation normalization has
its statistics beside it (``<model>_normalization.npz``, plain arrays, no pickle); they are applied
before the model sees an observation. A policy that observes the last few observations has their
number beside it (``<model>_frames.json``, :mod:`.frames`): it is given the stack. A residual policy
(trained with ``policy_base``) has its base controller recorded beside it (``<model>_base.json``): its
action is the base's plus the model's. Loading a ``.zip`` runs pickled code from it: load only files
you trust.
"""

from __future__ import annotations

import dataclasses
import importlib
import os
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ..controllers import CONTROLLERS, make_controller
from ..controllers.residual import ResidualPolicy, load_base
from ..resources import data_dir
from ..validation import check_finite_array
from .frames import FrameStackPolicy, frames_path, load_frame_stack

#: baseline policy names (the controllers of :mod:`suspension_env.controllers`)
BASELINES: tuple[str, ...] = tuple(CONTROLLERS)
#: the baselines that read the full model state (observation mode "state")
NEEDS_STATE: frozenset[str] = frozenset(n for n, c in CONTROLLERS.items() if c.needs_state)
#: the baselines that read the road ahead (observation.preview)
NEEDS_PREVIEW: frozenset[str] = frozenset(n for n, c in CONTROLLERS.items() if c.needs_preview)
#: the baselines that need the one speed of the episodes
NEEDS_SPEED: frozenset[str] = frozenset(n for n, c in CONTROLLERS.items() if c.needs_speed)
#: preview distance given to the preview LQR when the env observes none, m
DEFAULT_PREVIEW = 2.0
SB3_ALGORITHMS: tuple[str, ...] = ("PPO", "SAC", "TD3", "ARS")  # ARS from sb3-contrib
PRETRAINED_DIR = data_dir("pretrained")
NORMALIZATION_SUFFIX = "_normalization.npz"


#: a baseline's untuned design on a task env: ``textbook:lqr``
TEXTBOOK_PREFIX = "textbook:"
_FACTORY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*$")


def baseline_of(spec: str) -> str | None:
    """The controller a spec names (``lqr`` or ``textbook:lqr``), or ``None``."""
    name = spec[len(TEXTBOOK_PREFIX):] if spec.startswith(TEXTBOOK_PREFIX) else spec
    return name if name in BASELINES else None


def is_factory(spec: str) -> bool:
    """Whether ``spec`` names a Python factory ``package.module:function``."""
    return bool(_FACTORY.match(spec)) and not spec.startswith(("pretrained:", TEXTBOOK_PREFIX))


def load_factory(spec: str) -> Any:
    """The callable a factory spec names; ``ValueError`` naming ``--policy`` when the module or the name is
    missing or not callable."""
    module, name = spec.split(":", 1)
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise ValueError(f"--policy: the factory {spec!r}: module {module!r} cannot be imported ({exc})") from None
    factory = getattr(mod, name, None)
    if not callable(factory):
        raise ValueError(f"--policy: the factory {spec!r}: {module!r} has no callable {name!r}")
    return factory


def needs(spec: str, what: str) -> bool:
    """Whether the policy ``spec`` declares ``what`` (``needs_state``, ``needs_preview``, ``needs_speed``): a
    baseline's class attribute, a factory's attribute; models observe what their env observes."""
    base = baseline_of(spec)
    if base is not None:
        return bool(getattr(CONTROLLERS[base], what))
    if is_factory(spec):
        return bool(getattr(load_factory(spec), what, False))
    return False


def pretrained_names() -> tuple[str, ...]:
    """Names of the models shipped in the package."""
    return tuple(sorted(p.stem for p in PRETRAINED_DIR.glob("*.zip")))


#: how the shipped models of one task's further training seeds are named: ``<task>``, ``<task>_seed1``, ...
SEED_SUFFIXES: tuple[str, ...] = ("", "_seed1", "_seed2")


def training_seeds(task: str) -> list[str]:
    """The shipped models of ``task``, one per training seed (``<task>``, ``<task>_seed1``, ``<task>_seed2``)."""
    shipped = set(pretrained_names())
    return [task + s for s in SEED_SUFFIXES if task + s in shipped]


def policy_name(spec: str) -> str:
    """The policy's name in the evaluation table and its files (a model file: its stem)."""
    return Path(spec).stem if spec.endswith((".zip", RLLIB_SUFFIX)) else spec


def policy_names(specs: list[str]) -> list[str]:
    """The row names of ``specs`` in one evaluation table: each :func:`policy_name`, except that model files
    whose names collide with another row's are told apart by their folders, as many as it takes (a run's
    ``final/model.zip`` and ``best/model.zip`` are ``final/model`` and ``best/model``). ``ValueError`` naming
    ``--policy`` if two rows still share a name."""
    names = [policy_name(s) for s in specs]
    folders = [Path(s).resolve().parent.parts if policy_name(s) != s else () for s in specs]
    depth = [0] * len(specs)
    while True:
        grow = [i for i, n in enumerate(names) if names.count(n) > 1 and depth[i] < len(folders[i])]
        if not grow:
            break
        for i in grow:
            depth[i] += 1
            names[i] = "/".join((*folders[i][len(folders[i]) - depth[i]:], policy_name(specs[i])))
    same = sorted({n for n in names if names.count(n) > 1})
    if same:
        raise ValueError(f"--policy: policies with the same name {same} would share one row of the table (the same "
                         "file given twice?)")
    return names


def fixed_speed(config: Any, options: dict[str, Any], specs: list[str]) -> float | None:
    """The one speed of every episode (m/s; the ``speed`` option or a one-point speed range), or ``None``.

    The preview LQR needs one, for the spacing of its preview points: a clear error when there is none.
    """
    lo, hi = config.road.speed_range
    speed = options.get("speed", lo if hi == lo else None)
    need = [s for s in specs if needs(s, "needs_speed")]
    if need and speed is None:
        raise ValueError(f"--policy {need[0]} needs one speed for its preview (this env draws it from "
                         f"{config.road.speed_range} m/s): give --speed")
    return speed


def normalization_path(model_path: str | Path) -> Path:
    """Where the observation statistics of a model file live."""
    p = Path(model_path)
    return p.with_name(p.stem + NORMALIZATION_SUFFIX)


def save_normalization(model_path: str | Path, mean: np.ndarray, var: np.ndarray, epsilon: float, clip: float) -> Path:
    """Write a model's observation statistics beside it (SB3 ``VecNormalize``'s obs_rms, clip and epsilon)."""
    path = normalization_path(model_path)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, mean=mean, var=var, epsilon=np.float64(epsilon), clip=np.float64(clip))
    os.replace(tmp, path)
    return path


#: the arrays of a normalization record: the observation mean and variance (one value per observation channel),
#: and the scalars epsilon and clip of SB3's VecNormalize
NORMALIZATION_KEYS = ("mean", "var", "epsilon", "clip")
_MAX_NORMALIZATION_BYTES = 64 << 20  # a record holds two rows of observation statistics: kB, not MB


def load_normalization(path: str | Path, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """``(mean, var, epsilon, clip)`` of the normalization record at ``path`` (:func:`save_normalization`) for
    observations of ``shape``. A file that is not such a record is one ``ValueError`` naming it and what is
    wrong: not an ``.npz`` archive, a damaged one, a missing or unknown array, an array of another shape or not
    of numbers, a non-finite value, a negative variance, an ``epsilon`` or ``clip`` that is not a number > 0."""
    name = repr(str(path))
    what = f"a normalization record ({', '.join(NORMALIZATION_KEYS)}: an .npz archive of plain arrays)"
    try:
        with open(path, "rb") as fh:
            head = fh.read(4)
            size = fh.seek(0, os.SEEK_END)
    except OSError as exc:
        raise ValueError(f"{name}: cannot be read ({exc.strerror or exc})") from None
    if head != b"PK\x03\x04":
        raise ValueError(f"{name} is not {what}: it is not a zip (.npz) archive")
    if size > _MAX_NORMALIZATION_BYTES:
        raise ValueError(f"{name} has {size} bytes, more than {what} holds (at most {_MAX_NORMALIZATION_BYTES} are read)")
    try:
        archive = np.load(path, allow_pickle=False)
    except Exception as exc:  # noqa: BLE001 - a damaged archive (BadZipFile, EOFError, ...)
        raise ValueError(f"{name} is not {what}: a damaged archive ({type(exc).__name__}: {exc})") from None
    arrays: dict[str, np.ndarray] = {}
    with archive as d:
        keys = set(d.files)
        missing = [k for k in NORMALIZATION_KEYS if k not in keys]
        unknown = sorted(keys - set(NORMALIZATION_KEYS))
        if missing or unknown:
            problem = f"missing {missing}" if missing else f"unknown array(s) {unknown}"
            raise ValueError(f"{name} is not {what}: {problem} (it holds {sorted(keys)})")
        for key in NORMALIZATION_KEYS:
            try:
                arrays[key] = np.asarray(d[key])
            except Exception as exc:  # noqa: BLE001 - a damaged member (zlib, header, an object array)
                raise ValueError(f"{name}: its array {key!r} cannot be read ({type(exc).__name__}: {exc})") from None
    for key in NORMALIZATION_KEYS:
        a = arrays[key]
        if a.dtype.kind not in "fiu":
            raise ValueError(f"{name}: {key!r} must hold numbers, got dtype {a.dtype}")
        check_finite_array(f"{name}: {key!r}", a)
    mean, var = arrays["mean"].astype(np.float64), arrays["var"].astype(np.float64)
    for key, a in (("mean", mean), ("var", var)):
        if a.shape != tuple(shape):
            raise ValueError(f"{name}: {key!r} must have the model's observation shape {tuple(shape)}, got {a.shape} "
                             "(the record of another model?)")
    if np.any(var < 0):
        raise ValueError(f"{name}: 'var' must be >= 0 (a variance), got {float(var.min()):g} at index "
                         f"{int(np.argmin(var))}")
    scalars = []
    for key in ("epsilon", "clip"):
        a = arrays[key]
        if a.shape != () or not float(a) > 0:
            raise ValueError(f"{name}: {key!r} must be one number > 0, got {a.tolist()!r}")
        scalars.append(float(a))
    return mean, var, scalars[0], scalars[1]


class NormalizedPolicy:
    """A model that sees observations normalized as in training: ``clip((obs - mean) / sqrt(var + eps))``."""

    def __init__(self, model: Any, stats_path: Path) -> None:
        shape = tuple(model.observation_space.shape)
        self.mean, self.var, self.epsilon, self.clip = load_normalization(stats_path, shape)
        self.model = model
        self.observation_space = model.observation_space

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        obs = np.clip((observation - self.mean) / np.sqrt(self.var + self.epsilon), -self.clip, self.clip)
        return self.model.predict(obs.astype(np.float32), state=state, episode_start=episode_start,
                                  deterministic=deterministic)


def is_model_path(spec: str) -> bool:
    return spec.endswith(".zip") or Path(spec).suffix == ".zip"


#: an RLModule exported by the RLlib engine (suspension_env.agents.rllib): a folder ``<name>.rllib`` with rllib_policy.json
RLLIB_SUFFIX = ".rllib"
#: the files ``RLModule.save_to_path`` writes into ``<name>.rllib/module`` (RLlib 2.61) and ``from_checkpoint`` reads
RLLIB_MODULE_FILES: tuple[str, ...] = ("metadata.json", "class_and_ctor_args.pkl", "module_state.pkl")


def check_rllib_folder(path: str) -> None:
    """An exported RLlib policy folder has its ``rllib_policy.json`` and its module's files; else a
    ``ValueError`` naming the folder and what is missing."""
    folder = Path(path)
    missing = [n for n in ("rllib_policy.json", *(f"module/{m}" for m in RLLIB_MODULE_FILES))
               if not (folder / n).is_file()]
    if missing:
        raise ValueError(f"--policy: {path!r} is not a complete exported RLlib policy: missing {missing} (copy the "
                         "whole <name>.rllib folder, or export it again from its run)")


class RLlibPolicy:
    """An RLModule trained by RLlib's PPO (``suspension_env.agents.rllib``), acting through SB3's ``predict`` signature:
    deterministic actions are the Gaussian's mean, squashed into the action space as RLlib's
    ``normalize_actions`` does (clipped to [-1, 1], then mapped onto [low, high])."""

    def __init__(self, path: str) -> None:
        import json  # noqa: PLC0415

        folder = Path(path)
        check_rllib_folder(path)
        try:
            self.meta = json.loads((folder / "rllib_policy.json").read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise ValueError(f"--policy: {path!r} is not an exported RLlib policy (rllib_policy.json: {exc})") from None
        try:
            from ray.rllib.core.rl_module.rl_module import RLModule  # noqa: PLC0415
        except ImportError:
            raise ValueError(f"--policy: {path!r} is an RLlib policy; loading it needs Ray RLlib "
                             "(pip install 'suspension-env[ray]')") from None
        warnings.warn(f"loading {path!r} runs pickled code stored in it; only load model files you trust", stacklevel=2)
        try:
            self.module = RLModule.from_checkpoint(str((folder / "module").resolve()))
        except Exception as exc:  # noqa: BLE001 - a damaged file: name the folder
            raise ValueError(f"--policy: the RLModule in {str(folder / 'module')!r} could not be loaded "
                             f"({type(exc).__name__}: {exc})") from None
        self.low = np.asarray(self.meta["action_low"], dtype=np.float32)
        self.high = np.asarray(self.meta["action_high"], dtype=np.float32)
        self.observation_shape = tuple(self.meta["observation_shape"])
        self._rng = np.random.default_rng(0)  # stochastic actions (deterministic=False) only

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        import torch  # noqa: PLC0415

        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == len(self.observation_shape)
        batch = obs[None] if single else obs
        with torch.no_grad():
            out = self.module.forward_inference({"obs": torch.as_tensor(batch)})
        inputs = out["action_dist_inputs"].numpy()
        n = self.low.size
        mean, log_std = inputs[:, :n], inputs[:, n:]
        raw = mean if deterministic else mean + np.exp(log_std) * self._rng.standard_normal(mean.shape)
        action = self.low + (np.clip(raw, -1.0, 1.0) + 1.0) * 0.5 * (self.high - self.low)
        action = action.astype(np.float32)
        return (action[0] if single else action), state


def check_spec(spec: str) -> str:
    """Validate a policy spec (a baseline name or an existing ``.zip``); returns it stripped."""
    spec = spec.strip()
    if baseline_of(spec) is not None:
        return spec
    if spec.startswith(TEXTBOOK_PREFIX):
        raise ValueError(f"--policy: {spec!r}: {TEXTBOOK_PREFIX}<name> takes a baseline name ({', '.join(BASELINES)})")
    if is_factory(spec):
        load_factory(spec)
        return spec
    if spec.startswith("pretrained:"):
        name = spec.split(":", 1)[1]
        if name not in pretrained_names():
            raise ValueError(f"--policy: no pretrained model {name!r}; shipped: {list(pretrained_names()) or 'none yet'}")
        return spec
    if is_model_path(spec):
        if not Path(spec).is_file():
            raise ValueError(f"--policy: model file {spec!r} does not exist")
        return spec
    if spec.endswith(RLLIB_SUFFIX):
        if not (Path(spec) / "rllib_policy.json").is_file():
            raise ValueError(f"--policy: {spec!r} is not an exported RLlib policy (a folder with rllib_policy.json)")
        check_rllib_folder(spec)
        return spec
    raise ValueError(f"--policy: unknown policy {spec!r}; baselines: {', '.join(BASELINES)} (textbook:<name> for the "
                     "untuned design on a task env), pretrained:<name>, the path of an SB3 model .zip or of an RLlib "
                     "policy folder <name>.rllib, or a Python factory package.module:function")


def observation_for(spec: str, observation: Any, speed: float | None, period: float) -> dict[str, Any] | None:
    """The observation section a baseline needs, given the env's (``None``: the env's own will do).

    The LQRs need mode ``"state"``; the preview LQR also a preview, which is added (every
    ``speed * period`` metres up to :data:`DEFAULT_PREVIEW`, or every 0.1 m when the speed is not
    fixed) when the env observes none. Changing the observation does not change the episodes: the
    roads are drawn the same way whatever is observed.
    """
    if spec.startswith("pretrained:"):
        return pretrained_observation(spec.split(":", 1)[1], observation)
    if not needs(spec, "needs_state"):
        return None
    obs = dataclasses.asdict(observation)
    changed = obs["mode"] != "state"
    obs["mode"] = "state"
    if needs(spec, "needs_preview") and not obs["preview"]:
        step = speed * period if speed else 0.1
        n = max(1, int(round(DEFAULT_PREVIEW / step)))
        obs["preview"] = [round(step * (i + 1), 9) for i in range(n)]
        changed = True
    return obs if changed else None


def pretrained_card(name: str) -> dict[str, Any]:
    """The card of the shipped model ``name`` (``suspension_env/pretrained/<name>.yaml``): how it was trained."""
    from ..config_files import safe_load  # noqa: PLC0415

    path = PRETRAINED_DIR / f"{name}.yaml"
    try:
        with open(path, encoding="utf-8") as fh:
            card = safe_load(fh)
    except OSError as exc:
        raise ValueError(f"--policy: pretrained:{name}: its card {str(path)!r} cannot be read ({exc})") from None
    if not isinstance(card, dict):
        raise ValueError(f"--policy: pretrained:{name}: its card {str(path)!r} is not a mapping")
    return card


def pretrained_observation(name: str, observation: Any) -> dict[str, Any] | None:
    """The observation section the shipped model ``name`` was trained with, when it differs from the env's
    ``observation`` (``None``: the env's own will do): a model observes what it was trained to observe."""
    from ..tasks.references import made_config  # noqa: PLC0415

    card = pretrained_card(name)
    trained = made_config(str(card.get("env_id")), card.get("env") or {}).observation
    return None if trained == observation else dataclasses.asdict(trained)


#: the hyperparameters an SB3 zip's ``data`` record stores that only one algorithm has (read as JSON, no pickle)
_SIGNATURE_KEYS: dict[str, frozenset[str]] = {
    "PPO": frozenset({"n_epochs", "clip_range", "gae_lambda"}),
    "SAC": frozenset({"target_entropy", "ent_coef", "target_update_interval"}),
    "TD3": frozenset({"policy_delay", "target_policy_noise", "target_noise_clip"}),
    "ARS": frozenset({"n_delta", "n_top", "delta_std_schedule"}),
}
_MAX_DATA_BYTES = 64 << 20  # an SB3 model's JSON record is tens of kB; refuse to read a larger one


def model_algorithm(path: str) -> str:
    """Which of :data:`SB3_ALGORITHMS` saved the model zip ``path``, read from the zip's JSON ``data`` record
    (its stored hyperparameter names), without unpickling anything. ``ValueError`` naming the file if it is
    not an SB3 model zip of one of them."""
    import json  # noqa: PLC0415
    import zipfile  # noqa: PLC0415

    try:
        with zipfile.ZipFile(path) as zf:
            info = zf.getinfo("data")
            if info.file_size > _MAX_DATA_BYTES:
                raise ValueError(f"--policy: {path!r}: its 'data' record has {info.file_size} bytes, more than an "
                                 f"SB3 model's ({_MAX_DATA_BYTES} bytes at most are read)")
            data = json.loads(zf.read(info).decode("utf-8"))
    except (zipfile.BadZipFile, KeyError, OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"--policy: {path!r} is not a Stable-Baselines3 model zip ({type(exc).__name__}: {exc})") \
            from None
    if not isinstance(data, dict):
        raise ValueError(f"--policy: {path!r} is not a Stable-Baselines3 model zip (its 'data' is not a record)")
    found = [algo for algo, keys in _SIGNATURE_KEYS.items() if keys <= data.keys()]
    if len(found) != 1:
        raise ValueError(f"--policy: {path!r} is not a model of one of {', '.join(SB3_ALGORITHMS)} "
                         f"(its stored hyperparameters match {found or 'none of them'})")
    return found[0]


def load_model(path: str, env: Any, frame_stack: int = 1) -> Any:
    """An SB3 model from ``path``, checked against the env's spaces (``frame_stack`` observations at once).
    The algorithm is read from the zip's metadata first (:func:`model_algorithm`), so the file's pickled
    objects are loaded once, by that one."""
    algo = model_algorithm(path)
    warnings.warn(f"loading {path!r} runs pickled code stored in it; only load model files you trust", stacklevel=2)
    import importlib  # noqa: PLC0415

    try:
        cls: Any = getattr(importlib.import_module("sb3_contrib" if algo == "ARS" else "stable_baselines3"), algo)
    except ImportError:
        raise ValueError(f"--policy: loading a {algo} .zip needs stable-baselines3 and sb3-contrib "
                         "(pip install 'suspension-env[train]')") from None
    try:
        model: Any = cls.load(path, device="cpu")
    except Exception as exc:  # noqa: BLE001 - a damaged file: name it and say what failed
        raise ValueError(f"--policy: {path!r} could not be loaded as a {algo} model ({type(exc).__name__}: {exc})") \
            from None
    one = tuple(env.single_observation_space.shape)
    want = (frame_stack * one[0], *one[1:]) if one else one
    got = tuple(model.observation_space.shape)
    if got != want:
        stacked = f" ({frame_stack} stacked observations of {one})" if frame_stack > 1 else ""
        hint = ""
        if frame_stack == 1 and len(got) == 1 and len(one) == 1 and got[0] % one[0] == 0:
            hint = (f"; if it observes the last {got[0] // one[0]} observations (frame stacking), its record "
                    f"{frames_path(path).name} is missing beside it (frame stacks of the RL Zoo, which stacks the "
                    "normalized observations, are not supported)")
        raise ValueError(f"--policy: model {path!r} observes shape {got}, the env {want}{stacked}: evaluate it on "
                         f"the env (config, observation mode, preview) it was trained on{hint}")
    return model


def make_policy(spec: str, env: Any, speed: float | None = None, task: Any = None) -> Any:
    """The policy ``spec`` for ``env`` (a baseline built from the env, a factory's policy, or a loaded model).

    ``task`` (a :class:`~suspension_env.tasks.TaskSpec`): the benchmark task ``env`` belongs to; a baseline name is
    then built with its tuned arguments for that task where they are shipped (``textbook:<name>``: never)."""
    kwargs = {"speed": speed} if needs(spec, "needs_speed") and speed is not None else {}
    base = baseline_of(spec)
    if base is not None:
        tuned = None
        if task is not None and not spec.startswith(TEXTBOOK_PREFIX):
            from ..tasks.references import tuned_kwargs  # noqa: PLC0415

            tuned = tuned_kwargs(task, base)
        return make_controller(base, env, **{**(tuned or {}), **kwargs})
    if is_factory(spec):
        policy = load_factory(spec)(env, **kwargs)
        if not callable(getattr(policy, "predict", None)):
            raise ValueError(f"--policy: the factory {spec!r} returned {type(policy).__name__}, which has no "
                             "predict(observation, state, episode_start, deterministic) method (SB3's signature)")
        return policy
    if spec.endswith(RLLIB_SUFFIX):
        rl = RLlibPolicy(spec)
        want = tuple(env.single_observation_space.shape)
        if rl.observation_shape != want:
            raise ValueError(f"--policy: RLlib policy {spec!r} observes shape {rl.observation_shape}, the env {want}")
        return rl
    path = str(PRETRAINED_DIR / f"{spec.split(':', 1)[1]}.zip") if spec.startswith("pretrained:") else spec
    frames = load_frame_stack(path)
    model = load_model(path, env, frames)
    stats = normalization_path(path)
    policy = NormalizedPolicy(model, stats) if stats.is_file() else model
    if frames > 1:  # the stack of raw observations, then its normalization (as VecNormalize over VecFrameStack)
        policy = FrameStackPolicy(policy, frames, int(env.single_observation_space.shape[0]))
    residual_base = load_base(path)
    if residual_base is None:
        return policy
    return ResidualPolicy(make_controller(residual_base[0], env, **residual_base[1]), policy)
