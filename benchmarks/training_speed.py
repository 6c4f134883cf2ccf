"""PPO training speed: the SB3 adapter against DummyVecEnv (default mode), and train.py before and after the
compiled stepping kernel (``--kernel``).

**Default mode** (the adapter against SB3's DummyVecEnv). For N in ``--num-envs`` (default 8, 32, 64) and two
vector envs of the same env id:

- ``adapter``: :func:`suspension_env.agents.vec_env.make_vec_env` (N cars in one batched core, same-step autoreset),
- ``dummy``: SB3's ``DummyVecEnv`` of N ``Monitor(gym.make(env_id))`` (N Python env steps per step),

this measures, in one process and interleaved (``--repeats`` rounds, median):

- **train**: timesteps per second of ``PPO("MlpPolicy", venv, n_steps=ROLLOUT // N).learn(--timesteps)``
  (SB3's default hyperparameters otherwise: batch 64, 10 epochs), wall time of ``learn``;
- **collect**: timesteps per second of the rollout-collection phases inside that ``learn`` (env steps and
  policy inference, without the gradient updates), timed by a callback;
- **env**: env-steps per second of the vector env alone (``venv.step`` with precomputed random actions)
  over one full episode per env (``--env-steps``, default the registered 1000 steps, so the reset is in it).

``env share`` is the part of the training time the env steps take (train rate / env rate). The rollout
size ``n_steps * N`` is the same for every N, so every variant does the same number of gradient updates.
Torch runs with ``--threads`` threads (default 1, as SB3 users set ``torch.set_num_threads(1)`` on small
machines: the default MlpPolicy's tensors are too small for a second thread to help, the env runs in the same
process, and on a shared 2-core machine 2 threads made both variants several times slower, erratically).

Run: ``.venv/bin/python benchmarks/training_speed.py`` (about 3 minutes on 2 cores).

**Kernel mode** (``--kernel``; issue 13: SB3 PPO end-to-end steps/s on ``quarter_active`` with the shipped
config, before and after the compiled stepping). Each run is ``train.py --config
configs/train/quarter_active.yaml --timesteps T --run-dir <tmp> --no-progress``, end to end, in its own
process of this Python (the shipped config: its 16 envs, n_steps 256, VecNormalize, periodic evaluations and
checkpoints every 40960 steps, the final evaluation against passive, skyhook and LQR):

- **before**: ``--before REV`` (default 5c85b07, the parent of b9af081 which added
  ``suspension_env/envs/kernels.py``), checked out in a temporary ``git worktree`` (removed at the end, also on
  error, Ctrl-C or SIGTERM); the run's cwd and ``PYTHONPATH`` are that tree, which takes precedence over the
  venv's editable install (its finder comes last on ``sys.meta_path``);
- **after**: the working tree of this repository, uncommitted edits included (or ``--after REV`` in a second
  worktree);
- **CartPole**: the anchor, PPO with the same hyperparameters, net, normalization, seed and torch threads on
  Gymnasium's ``CartPole-v1`` through SB3's ``make_vec_env`` (a ``DummyVecEnv`` of the config's ``num_envs``
  Monitor-wrapped envs), ``learn(T)`` in a fresh process, no callbacks.

Rounds run before, after, CartPole, interleaved (``--repeats``, default 3); medians are printed. Every child
reports the file of every ``suspension_env`` and ``agents`` module it loaded; a module from outside its tree
stops the benchmark. The rate is **timesteps / wall time of PPO.learn**, timed around SB3's ``learn`` in
the child (a wrapper that only reads the clock): it includes the rollouts, the gradient updates and the
periodic evaluation and checkpoint callbacks, and excludes process start-up (imports, config checks, env and
model construction) and what follows ``learn`` (final save, final evaluation), which are printed
separately, as is the rate over the whole process. ``csv fps`` is the run's own ``progress.csv``
``time/fps`` of its last row, shown as a cross-check: SB3 logs it after the last rollout but before the last
gradient update, so it reads higher than the learn rate. ``updates`` is the share of ``learn`` in PPO's
gradient updates (``PPO.train``), the part no env speed-up can shorten. Numba compiles lazily, at the first
step inside ``learn``: start-up probes (one process per tree: imports, ``make_env`` of the config, reset,
first step, 20 steps) first fill the after tree's Numba cache, then measure the compile with an empty cache
(a fresh ``NUMBA_CACHE_DIR``) against the warm one; each training run reports how many kernels it compiled
(0 expected: cache hits only). Numba's cache load (or compile) falls in the first reset or step, inside
``learn``; ``steady`` is the rate of ``learn`` after its first rollout, without it.

Run: ``.venv/bin/python benchmarks/training_speed.py --kernel`` (about 5 to 6 minutes on 2 cores at the
default 163840 timesteps: 40 rollouts of 16 x 256 and 4 periodic evaluations per run, 9 runs).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

import gymnasium as gym
import numpy as np
import torch
import yaml
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

ENV_ID = "suspension_env/QuarterCar-v0"
ROLLOUT = 2048  # n_steps * N for every variant (SB3's default n_steps of one env)
TIMESTEPS = 20480  # default mode's PPO timesteps per run


def make_adapter(env_id: str, n: int) -> VecEnv:
    from suspension_env.agents.vec_env import make_vec_env

    return make_vec_env(env_id, n, seed=0)


def make_dummy(env_id: str, n: int) -> VecEnv:
    venv = DummyVecEnv([lambda: Monitor(gym.make(env_id)) for _ in range(n)])
    venv.seed(0)
    return venv


VARIANTS: dict[str, Callable[[str, int], VecEnv]] = {"adapter": make_adapter, "dummy": make_dummy}


class RolloutTimer(BaseCallback):
    """Wall time of the rollout-collection phases of ``learn``."""

    def __init__(self) -> None:
        super().__init__()
        self.seconds = 0.0
        self._t = 0.0

    def _on_rollout_start(self) -> None:
        self._t = time.perf_counter()

    def _on_rollout_end(self) -> None:
        self.seconds += time.perf_counter() - self._t

    def _on_step(self) -> bool:
        return True


def train_rates(make: Callable[[str, int], VecEnv], env_id: str, n: int, timesteps: int) -> tuple[float, float]:
    """(training timesteps/s, rollout-collection timesteps/s) of one PPO ``learn``."""
    venv = make(env_id, n)
    model = PPO("MlpPolicy", venv, n_steps=ROLLOUT // n, seed=0, device="cpu")
    timer = RolloutTimer()
    t = time.perf_counter()
    model.learn(timesteps, callback=timer)
    wall = time.perf_counter() - t
    venv.close()
    return model.num_timesteps / wall, model.num_timesteps / timer.seconds


def env_rate(make: Callable[[str, int], VecEnv], env_id: str, n: int, steps: int) -> float:
    """Env-steps per second of ``venv.step`` alone (random actions, computed beforehand)."""
    venv = make(env_id, n)
    venv.reset()
    rng = np.random.default_rng(0)
    shape = venv.action_space.shape
    assert shape is not None
    acts = rng.uniform(-1, 1, (steps, n, *shape)).astype(np.float32)
    t = time.perf_counter()
    for a in acts:
        venv.step(a)
    wall = time.perf_counter() - t
    venv.close()
    return n * steps / wall


def vec_env_mode(args: argparse.Namespace) -> None:
    """The default mode: the adapter against DummyVecEnv at each N (see the module docstring)."""
    import suspension_env  # noqa: F401  (registers the env ids)

    torch.set_num_threads(args.threads)
    results: dict[tuple[str, int], dict[str, list[float]]] = {
        (v, n): {"train": [], "collect": [], "env": []} for v in VARIANTS for n in args.num_envs}
    t0 = time.perf_counter()
    for r in range(args.repeats):
        for n in args.num_envs:
            for name, make in VARIANTS.items():
                res = results[(name, n)]
                train, collect = train_rates(make, args.env, n, args.timesteps)
                res["train"].append(train)
                res["collect"].append(collect)
                res["env"].append(env_rate(make, args.env, n, args.env_steps))
        print(f"round {r + 1}/{args.repeats} done ({time.perf_counter() - t0:.0f} s)", flush=True)

    med = {key: {k: statistics.median(v) for k, v in res.items()} for key, res in results.items()}
    print(f"\n{args.env}: PPO MlpPolicy, {args.timesteps} timesteps, n_steps * N = {ROLLOUT}, "
          f"torch threads {args.threads}; median of {args.repeats} interleaved runs")
    head = f"{'N':>3s}  {'vec env':<8s} {'train st/s':>10s} {'collect st/s':>12s} {'env st/s':>10s} {'env share':>9s}"
    print(head)
    print("-" * len(head))
    for n in args.num_envs:
        for name in VARIANTS:
            m = med[(name, n)]
            print(f"{n:3d}  {name:<8s} {m['train']:10.0f} {m['collect']:12.0f} {m['env']:10.0f} "
                  f"{m['train'] / m['env']:9.1%}")
    print("\nratios adapter / dummy")
    print(f"{'N':>3s}  {'train':>6s} {'collect':>8s} {'env':>7s}")
    for n in args.num_envs:
        a, d = med[("adapter", n)], med[("dummy", n)]
        print(f"{n:3d}  {a['train'] / d['train']:6.2f} {a['collect'] / d['collect']:8.2f} {a['env'] / d['env']:7.2f}")
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


# ----------------------------------------------------------------------------------------------------------
# kernel mode: train.py end to end, before and after the compiled stepping, with a CartPole anchor
# ----------------------------------------------------------------------------------------------------------

REPO = Path(__file__).resolve().parents[1]
KERNEL_BEFORE = "5c85b07"  # the parent of b9af081, which introduced suspension_env/envs/kernels.py
KERNEL_TIMESTEPS = 163840  # 40 rollouts of the shipped config's 16 x 256, 4 periodic evaluations
TRAIN_CONFIG = "configs/train/quarter_active.yaml"
KERNELS_FILE = "suspension_env/envs/kernels.py"
PROJECT_PACKAGES = ("suspension_env", "suspension_env.agents|agents")  # an older tree has a top-level agents

# What every child runs first: the wall clock at its start, and SB3's PPO.learn and PPO.train (the gradient
# updates) wrapped in a timer that only reads the clock. ``rec`` goes to the JSON file named by argv[1].
_CHILD_PRELUDE = r'''
import json, os, sys, time
rec = {"start": time.time(), "learn_calls": 0, "learn_seconds": 0.0, "update_seconds": 0.0, "timesteps": 0}
out_path = sys.argv[1]

class _TreeAgents:
    """suspension_env.agents from the tree's own agents/ folder (the cwd's; pyproject's package-dir maps it so),
    never the editable install's folder; an older tree's agents/ loads so too (its modules import relatively)."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name != "suspension_env.agents":
            return None
        import importlib.util
        folder = os.path.join(os.getcwd(), "agents")
        init = os.path.join(folder, "__init__.py")
        if not os.path.isfile(init):
            return None
        return importlib.util.spec_from_file_location(name, init, submodule_search_locations=[folder])

sys.meta_path.insert(0, _TreeAgents)
from stable_baselines3 import PPO
_learn, _train, _collect = PPO.learn, PPO.train, PPO.collect_rollouts

def _timed_learn(self, *args, **kwargs):
    n0, t0 = self.num_timesteps, time.perf_counter()
    rec.setdefault("learn_start", time.time())
    try:
        return _learn(self, *args, **kwargs)
    finally:
        rec["learn_end_perf"] = time.perf_counter()
        rec["learn_seconds"] += rec["learn_end_perf"] - t0
        rec["learn_end"] = time.time()
        rec["learn_calls"] += 1
        rec["timesteps"] += int(self.num_timesteps - n0)

def _timed_train(self, *args, **kwargs):
    t0 = time.perf_counter()
    try:
        return _train(self, *args, **kwargs)
    finally:
        rec["update_seconds"] += time.perf_counter() - t0

def _timed_collect(self, *args, **kwargs):
    rec["rollouts"] = rec.get("rollouts", 0) + 1
    if rec["rollouts"] == 2:  # the steady part of learn: from the second rollout on (after the first update)
        rec["steady_start"] = time.perf_counter()
        rec["steady_start_timesteps"] = int(self.num_timesteps)
    return _collect(self, *args, **kwargs)

PPO.learn, PPO.train, PPO.collect_rollouts = _timed_learn, _timed_train, _timed_collect

def _project_modules():
    """{module: [its file or package folders]} of every suspension_env / agents module loaded."""
    out = {}
    for name, mod in list(sys.modules.items()):
        if name.split(".")[0] not in ("suspension_env", "agents"):
            continue
        f = getattr(mod, "__file__", None)
        out[name] = [f] if f else [str(p) for p in (getattr(mod, "__path__", None) or [])]
    return out

def _numba_stats():
    """Kernels of the project compiled in this process and loaded from Numba's cache (None: no Numba)."""
    if "numba" not in sys.modules:
        return None
    from numba.core.dispatcher import Dispatcher
    seen, hits, compiled = set(), 0, 0
    for name, mod in list(sys.modules.items()):
        if name.split(".")[0] != "suspension_env":
            continue
        for obj in list(vars(mod).values()):
            if isinstance(obj, Dispatcher) and id(obj) not in seen:
                seen.add(id(obj))
                try:
                    stats = obj.stats
                    hits += sum(stats.cache_hits.values())
                    compiled += sum(stats.cache_misses.values())
                except Exception:
                    pass
    return {"functions": len(seen), "cache_hits": hits, "compiled": compiled}

def _finish(code):
    rec["end"] = time.time()
    rec["exit_code"] = code
    rec["modules"] = _project_modules()
    rec["numba"] = _numba_stats()
    with open(out_path, "w", encoding="utf-8") as fh:
        json.dump(rec, fh)
'''

# train.py of the tree given as argv[2] (the cwd), with the flags argv[3:], as ``python train.py`` runs it.
_TRAIN_CHILD = _CHILD_PRELUDE + r'''
import runpy
root = sys.argv[2]
sys.argv = ["train.py", *sys.argv[3:]]
code = 0
try:
    runpy.run_path(os.path.join(root, "train.py"), run_name="__main__")
except SystemExit as exc:
    code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
finally:
    _finish(code)
sys.exit(code)
'''

# The anchor: PPO on CartPole-v1 with the hyperparameters of the JSON spec in argv[2].
_CARTPOLE_CHILD = _CHILD_PRELUDE + r'''
spec = json.loads(sys.argv[2])
import torch
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize
torch.set_num_threads(spec["torch_threads"])
venv = make_vec_env("CartPole-v1", n_envs=spec["num_envs"], seed=spec["seed"])
norm = spec["normalize"]
if norm["observation"] or norm["reward"]:
    venv = VecNormalize(venv, norm_obs=norm["observation"], norm_reward=norm["reward"], clip_obs=norm["clip_obs"],
                        clip_reward=norm["clip_reward"], gamma=float(spec["hyperparameters"].get("gamma", 0.99)))
kwargs = {"net_arch": spec["net_arch"], "activation_fn": getattr(torch.nn, spec["activation"])}
model = PPO("MlpPolicy", venv, seed=spec["seed"], policy_kwargs=kwargs, verbose=0, device="cpu",
            **spec["hyperparameters"])
model.learn(spec["timesteps"])
venv.close()
_finish(0)
'''

# Start-up of one tree (argv[2], the cwd): imports, make_env of the training config argv[3], reset, first step
# (where Numba compiles or loads its cache), then 20 steps.
_PROBE_CHILD = _CHILD_PRELUDE + r'''
rec["project_import_start"] = time.time()
t0 = time.perf_counter()
import numpy as np
from suspension_env.agents.config import train_config
from suspension_env.agents.factory import make_env
t1 = time.perf_counter()
cfg = train_config(sys.argv[3])
venv = make_env(cfg, cfg.num_envs, cfg.seed, training=True)
t2 = time.perf_counter()
venv.reset()
t3 = time.perf_counter()
action = np.zeros((cfg.num_envs, *venv.action_space.shape), dtype=np.float32)
venv.step(action)
t4 = time.perf_counter()
for _ in range(20):
    venv.step(action)
t5 = time.perf_counter()
venv.close()
rec["probe"] = {"import": t1 - t0, "make_env": t2 - t1, "reset": t3 - t2, "first_step": t4 - t3,
                "step": (t5 - t4) / 20}
_finish(0)
'''


class BenchError(RuntimeError):
    """The benchmark cannot go on (a child failed, imported the wrong tree, git refused); the message says why."""


@dataclass
class Tree:
    label: str  # "before" or "after"
    root: Path
    description: str  # the revision, or "working tree ..."
    has_kernels: bool


@dataclass
class RunRecord:
    """One child process: the parent's wall clock around it and what the child wrote."""

    wall: float
    spawn: float  # parent's time.time() before starting it
    rec: dict[str, Any] = field(default_factory=dict)
    csv_fps: float | None = None

    @property
    def rate(self) -> float:
        return float(self.rec["timesteps"]) / float(self.rec["learn_seconds"])

    @property
    def steady_rate(self) -> float:
        """Timesteps / time of learn from its second rollout on (without the first reset, rollout and update,
        so without Numba's cache load or compile); nan with a single rollout."""
        if "steady_start" not in self.rec:
            return float("nan")
        steps = float(self.rec["timesteps"]) - float(self.rec["steady_start_timesteps"])
        return steps / (float(self.rec["learn_end_perf"]) - float(self.rec["steady_start"]))

    @property
    def startup(self) -> float:
        return float(self.rec["learn_start"]) - self.spawn

    @property
    def after_learn(self) -> float:
        return self.spawn + self.wall - float(self.rec["learn_end"])

    @property
    def update_share(self) -> float:
        return float(self.rec["update_seconds"]) / float(self.rec["learn_seconds"])

    @property
    def process_rate(self) -> float:
        return float(self.rec["timesteps"]) / self.wall


def _git(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True, timeout=120)
    if check and done.returncode != 0:
        raise BenchError(f"git {' '.join(args)} failed: {(done.stderr or done.stdout).strip()}")
    return done


def resolve_revision(flag: str, rev: str) -> str:
    """The full commit id of ``rev``; a revision git does not know, or one without train.py or the shipped
    config, is an error naming the flag and the revision."""
    done = _git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}", check=False)
    if done.returncode != 0 or not done.stdout.strip():
        raise ValueError(f"{flag} {rev!r}: not a commit of the repository at {REPO}")
    commit = done.stdout.strip()
    if _git("cat-file", "-e", f"{commit}:train.py", check=False).returncode != 0:
        raise ValueError(f"{flag} {rev!r}: that revision has no train.py")
    if committed_config(commit) is None:
        raise ValueError(f"{flag} {rev!r}: that revision has no {TRAIN_CONFIG}")
    return commit


def committed_config(commit: str) -> str | None:
    """Where ``commit`` keeps :data:`TRAIN_CONFIG` in git: ``configs/`` itself, or, since the configs moved into the
    package, ``suspension_env/configs/`` (``configs`` is then a symbolic link, which git's paths do not follow);
    None if neither."""
    for path in (TRAIN_CONFIG, f"suspension_env/{TRAIN_CONFIG}"):
        if _git("cat-file", "-e", f"{commit}:{path}", check=False).returncode == 0:
            return path
    return None


def _short(commit: str) -> str:
    return _git("rev-parse", "--short", commit).stdout.strip()


def own_agents(tree: Path) -> None:
    """Make ``suspension_env.agents`` of a process run with ``PYTHONPATH=tree`` the tree's own ``agents/``.

    The checkout's top-level ``agents/`` installs as ``suspension_env.agents`` (``package-dir``), and the editable
    install maps that name to *this* checkout's folder with a finder of its own: with ``PYTHONPATH`` at another
    tree, ``suspension_env`` came from that tree and ``suspension_env.agents`` (the trainers) from this one.
    A link ``suspension_env/agents -> ../agents`` in the tree is found first. Checked in a fresh interpreter:
    a tree whose ``suspension_env.agents`` still resolves elsewhere is an error."""
    link = tree / "suspension_env" / "agents"
    if (tree / "agents").is_dir() and not link.exists():
        link.symlink_to(Path("..") / "agents", target_is_directory=True)
    done = subprocess.run([sys.executable, "-c", "import suspension_env.agents as a; print(a.__file__)"], cwd=tree,
                          env={**os.environ, "PYTHONPATH": str(tree)}, capture_output=True, text=True, timeout=120)
    where = Path(done.stdout.strip()).resolve() if done.returncode == 0 else None
    if where is None or tree.resolve() not in where.parents:
        raise BenchError(f"the worktree {tree} imports suspension_env.agents from {where or done.stderr.strip()}, "
                         "not its own agents/")


@contextmanager
def worktrees(revisions: dict[str, str]) -> Iterator[tuple[Path, dict[str, Path]]]:
    """A temporary folder with a detached ``git worktree`` per revision ({label: commit}), removed on exit
    (``git worktree remove --force``), also on an error, Ctrl-C or SIGTERM. Each tree's processes import its
    own trainers (:func:`own_agents`)."""
    tmp = Path(tempfile.mkdtemp(prefix="training_speed-"))
    added: list[Path] = []

    def on_signal(signum: int, frame: FrameType | None) -> None:
        print(f"training_speed.py: {signal.Signals(signum).name}: stopping, removing the worktrees", file=sys.stderr)
        raise SystemExit(128 + signum)

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        trees: dict[str, Path] = {}
        for label, commit in revisions.items():
            path = tmp / label
            added.append(path)
            _git("worktree", "add", "--detach", str(path), commit)
            own_agents(path)
            trees[label] = path
        yield tmp, trees
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        # removing must not be interrupted by a second SIGINT half-way
        old_int = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            for path in added:
                done = _git("worktree", "remove", "--force", str(path), check=False)
                if done.returncode != 0 and path.exists():
                    print(f"warning: git worktree remove --force {path} failed: {done.stderr.strip()}",
                          file=sys.stderr)
            _git("worktree", "prune", check=False)
            shutil.rmtree(tmp, ignore_errors=True)
        finally:
            signal.signal(signal.SIGINT, old_int)


def run_child(code: str, args: list[str], cwd: Path, pythonpath: Path | None, log: Path,
              extra_env: dict[str, str] | None = None) -> RunRecord:
    """Run ``python -c code out.json *args`` (this Python) and read what it wrote; a failure is a BenchError
    with the end of its stderr."""
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    else:
        env.pop("PYTHONPATH", None)
    env.update(extra_env or {})
    out = log.with_suffix(".json")
    out.unlink(missing_ok=True)
    with open(log.with_suffix(".out"), "w") as so, open(log.with_suffix(".err"), "w") as se:
        spawn = time.time()
        t = time.perf_counter()
        done = subprocess.run([sys.executable, "-c", code, str(out), *args], cwd=cwd, env=env, stdout=so,
                              stderr=se, stdin=subprocess.DEVNULL)
        wall = time.perf_counter() - t
    if done.returncode != 0 or not out.is_file():
        tail = "\n".join(log.with_suffix(".err").read_text(errors="replace").splitlines()[-25:])
        raise BenchError(f"{log.stem}: the child process (cwd {cwd}) exited with {done.returncode}; the end of its "
                         f"stderr:\n{tail}")
    return RunRecord(wall=wall, spawn=spawn, rec=json.loads(out.read_text()))


def check_tree(tree: Tree, rec: dict[str, Any], what: str) -> None:
    """Every suspension_env / agents module of the child came from ``tree.root``; the kernel module loaded only
    where the tree has it. Anything else stops the benchmark."""
    modules: dict[str, list[str]] = rec.get("modules", {})
    for pkg in PROJECT_PACKAGES:
        if not any(name in modules for name in pkg.split("|")):
            raise BenchError(f"{what}: the child did not import {pkg.replace('|', ' or ')} at all")
    root = tree.root.resolve()
    wrong = {name: paths for name, paths in modules.items()
             if not paths or not all(Path(p).resolve().is_relative_to(root) for p in paths)}
    if wrong:
        listing = "; ".join(f"{name}: {paths}" for name, paths in sorted(wrong.items())[:8])
        raise BenchError(f"{what}: the {tree.label} child imported modules from outside {root} ({listing}); "
                         "its cwd and PYTHONPATH did not take precedence over the installed package")
    if "suspension_env.envs.kernels" in modules and not tree.has_kernels:
        raise BenchError(f"{what}: the {tree.label} tree has no {KERNELS_FILE} but the child loaded "
                         f"{modules['suspension_env.envs.kernels']}")


def anchor_spec(text: str, where: str, timesteps: int) -> dict[str, Any]:
    """The CartPole anchor's PPO settings from the raw training config (the same hyperparameters, net,
    activation, normalization, number of envs, seed and torch threads)."""
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise BenchError(f"{where}: cannot read the training config ({exc})") from None
    if not isinstance(raw, dict) or raw.get("algorithm", "PPO") != "PPO":
        raise BenchError(f"{where}: the kernel mode expects a PPO config")
    activations = {"tanh": "Tanh", "relu": "ReLU", "elu": "ELU", "leaky_relu": "LeakyReLU"}
    norm = raw.get("normalize") or {}
    return {
        "timesteps": timesteps,
        "num_envs": int(raw.get("num_envs", 1)),
        "seed": int(raw.get("seed", 0)),
        "torch_threads": int(raw.get("torch_threads", 1)),
        "hyperparameters": dict(raw.get("hyperparameters") or {}),
        "net_arch": list(raw.get("net_arch", [64, 64])),
        "activation": activations[str(raw.get("activation", "tanh"))],
        "normalize": {"observation": bool(norm.get("observation", False)), "reward": bool(norm.get("reward", False)),
                      "clip_obs": float(norm.get("clip_obs", 10.0)), "clip_reward": float(norm.get("clip_reward", 10.0))},
    }


def last_fps(run_dir: Path, timesteps: int, what: str) -> float:
    """``time/fps`` of the last progress.csv row that has one, checked against the run's timesteps."""
    path = run_dir / "logs" / "progress.csv"
    if not path.is_file():
        raise BenchError(f"{what}: no {path}")
    with open(path, newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("time/fps")]
    if not rows:
        raise BenchError(f"{what}: {path} has no time/fps row")
    total = int(float(rows[-1]["time/total_timesteps"]))
    if total != timesteps:
        raise BenchError(f"{what}: progress.csv ends at {total} timesteps, learn ran {timesteps}")
    status = json.loads((run_dir / "status.json").read_text()).get("status")
    if status != "completed":
        raise BenchError(f"{what}: the run's status is {status!r}")
    return float(rows[-1]["time/fps"])


def _numba_note(rec: dict[str, Any]) -> str:
    nb = rec.get("numba")
    if nb is None:
        return "no Numba"
    return f"{nb['functions']} Numba kernels, {nb['cache_hits']} loaded from cache, {nb['compiled']} compiled"


def describe_after(commit: str | None) -> str:
    if commit is not None:
        return _short(commit)
    head = _short("HEAD")
    dirty = _git("status", "--porcelain", "--", "suspension_env", "agents", "train.py", "configs").stdout.split("\n")
    files = [line[3:] for line in dirty if line.strip()]
    return f"working tree (HEAD {head}" + (f" + uncommitted: {', '.join(files)})" if files else ", clean)")


def kernel_mode(args: argparse.Namespace) -> None:
    """``--kernel``: train.py end to end before and after the compiled stepping, and the CartPole anchor."""
    t_all = time.perf_counter()
    if args.after_commit is None:
        where, text = str(REPO / TRAIN_CONFIG), (REPO / TRAIN_CONFIG).read_text()
    else:
        path = committed_config(args.after_commit)
        where, text = f"{args.after}:{path}", _git("show", f"{args.after_commit}:{path}").stdout
    spec = anchor_spec(text, where, args.timesteps)
    rollout = spec["num_envs"] * int(spec["hyperparameters"].get("n_steps", 2048))
    if args.timesteps <= rollout:
        raise BenchError(f"--timesteps {args.timesteps}: give more than one rollout of the config "
                         f"({spec['num_envs']} envs x {rollout // spec['num_envs']} steps = {rollout}) for the steady "
                         f"rate; the default is {KERNEL_TIMESTEPS}")
    rollouts = -(-args.timesteps // rollout)
    revisions = {"before": args.before_commit}
    if args.after_commit is not None:
        revisions["after"] = args.after_commit
    with worktrees(revisions) as (tmp, roots):
        after_root = roots.get("after", REPO)
        trees = [Tree("before", roots["before"], f"{_short(args.before_commit)} (worktree {roots['before']})",
                      (roots["before"] / KERNELS_FILE).is_file()),
                 Tree("after", after_root, describe_after(args.after_commit) + ("" if args.after_commit is None
                                                                                 else f" (worktree {after_root})"),
                      (after_root / KERNELS_FILE).is_file())]
        before, after = trees
        if before.has_kernels:
            if args.before == KERNEL_BEFORE:
                raise BenchError(f"the before worktree {before.root} has {KERNELS_FILE}: it is not the code before "
                                 "the compiled stepping")
            print(f"note: --before {args.before} already has {KERNELS_FILE}", flush=True)
        same_config = (before.root / TRAIN_CONFIG).read_bytes() == (after.root / TRAIN_CONFIG).read_bytes()
        print(f"train.py --config {TRAIN_CONFIG} --timesteps {args.timesteps} --no-progress: PPO, "
              f"{spec['num_envs']} envs x {spec['hyperparameters'].get('n_steps')} steps = {rollout} per rollout, "
              f"{rollouts} rollouts ({rollouts * rollout} timesteps), torch threads {spec['torch_threads']}; "
              f"{args.repeats} interleaved round{'s' if args.repeats > 1 else ''} (before, after, CartPole), medians")
        for tree in trees:
            print(f"  {tree.label + ':':8s}{tree.description}; {KERNELS_FILE} "
                  f"{'present' if tree.has_kernels else 'absent'}")
        print(f"  {'anchor:':8s}CartPole-v1, PPO with the same hyperparameters, net, VecNormalize, seed, via SB3's "
              f"make_vec_env (DummyVecEnv x {spec['num_envs']}), learn({args.timesteps}), no callbacks")
        if not same_config:
            print(f"  note: {TRAIN_CONFIG} differs between the trees; each run trains its own tree's file")
        if not after.has_kernels:
            print(f"  note: the after tree has no {KERNELS_FILE}")
        if os.environ.get("NUMBA_DISABLE_JIT"):
            print("  note: NUMBA_DISABLE_JIT is set: the kernels run as plain Python")
        sys.stdout.flush()

        # start-up probes: before; after with its Numba cache (filled if stale), cold (fresh cache dir), warm
        probe: dict[str, RunRecord] = {}
        probe_args = [TRAIN_CONFIG]
        for key, tree, env in (("before", before, None), ("after prime", after, None),
                               ("after cold", after, {"NUMBA_CACHE_DIR": str(tmp / "numba-cold")}),
                               ("after warm", after, None)):
            p = run_child(_PROBE_CHILD, [str(tree.root), *probe_args], tree.root, tree.root,
                          tmp / f"probe-{key.replace(' ', '-')}", env)
            check_tree(tree, p.rec, f"start-up probe ({key})")
            probe[key] = p
        print(f"start-up probes done ({time.perf_counter() - t_all:.0f} s); after tree: "
              f"{_numba_note(probe['after warm'].rec)} (warm cache)", flush=True)
        primed = probe["after prime"].rec.get("numba") or {}
        if primed.get("compiled"):
            pp = probe["after prime"].rec["probe"]
            first = pp["make_env"] + pp["reset"] + pp["first_step"]
            print(f"  (the after tree's Numba cache was stale: the first probe compiled {primed['compiled']} kernels "
                  f"and wrote the cache; make_env + reset + first step {first:.1f} s)")

        runs: dict[str, list[RunRecord]] = {"before": [], "after": [], "CartPole": []}
        for r in range(args.repeats):
            for tree in trees:
                run_dir = tmp / f"{tree.label}-{r + 1}"
                flags = ["--config", TRAIN_CONFIG, "--timesteps", str(args.timesteps), "--run-dir", str(run_dir),
                         "--no-progress"]
                what = f"{tree.label} run {r + 1}"
                rr = run_child(_TRAIN_CHILD, [str(tree.root), *flags], tree.root, tree.root, tmp / f"{tree.label}-{r + 1}")
                check_tree(tree, rr.rec, what)
                if rr.rec["learn_calls"] != 1:
                    raise BenchError(f"{what}: PPO.learn ran {rr.rec['learn_calls']} times, expected once")
                rr.csv_fps = last_fps(run_dir, int(rr.rec["timesteps"]), what)
                if (rr.rec.get("numba") or {}).get("compiled"):
                    print(f"  warning: {what} compiled {rr.rec['numba']['compiled']} Numba kernels inside learn "
                          "(its source changed since the probes?): that run's rate includes the compile",
                          flush=True)
                runs[tree.label].append(rr)
                shutil.rmtree(run_dir, ignore_errors=True)
            runs["CartPole"].append(run_child(_CARTPOLE_CHILD, [json.dumps(spec)], tmp, None, tmp / f"cartpole-{r + 1}"))
            print(f"round {r + 1}/{args.repeats}: " + ", ".join(
                f"{k} {v[-1].rate:.0f}" for k, v in runs.items()) + f" timesteps/s ({time.perf_counter() - t_all:.0f} s)",
                flush=True)
    report(runs, probe, args, time.perf_counter() - t_all)


def report(runs: dict[str, list[RunRecord]], probe: dict[str, RunRecord], args: argparse.Namespace,
           total: float) -> None:
    def med(values: list[float]) -> float:
        return statistics.median(values)

    def per_round(a: str, b: str, attr: str = "rate") -> str:
        return ", ".join(f"{getattr(x, attr) / getattr(y, attr):.2f}" for x, y in zip(runs[a], runs[b], strict=True))

    rate = {k: med([r.rate for r in v]) for k, v in runs.items()}
    steady = {k: med([r.steady_rate for r in v]) for k, v in runs.items()}
    proc = {k: med([r.process_rate for r in v]) for k, v in runs.items()}
    print(f"\nmedians of {args.repeats} run{'s' if args.repeats > 1 else ''} each")
    head = (f"{'':9s}{'learn st/s':>11s}{'x CartPole':>11s}{'steady':>8s}{'csv fps':>9s}{'updates':>9s}"
            f"{'start-up s':>11s}{'learn s':>9s}{'after s':>9s}{'process st/s':>13s}")
    print(head)
    print("-" * len(head))
    for k, v in runs.items():
        csv_fps = [r.csv_fps for r in v if r.csv_fps is not None]
        fps = f"{med(csv_fps):9.0f}" if csv_fps else f"{'-':>9s}"
        print(f"{k:9s}{rate[k]:11.0f}{rate[k] / rate['CartPole']:11.2f}{steady[k]:8.0f}{fps}"
              f"{med([r.update_share for r in v]):9.0%}{med([r.startup for r in v]):11.1f}"
              f"{med([float(r.rec['learn_seconds']) for r in v]):9.1f}{med([r.after_learn for r in v]):9.1f}"
              f"{proc[k]:13.0f}")
    print(f"\nafter / before, learn rate:      {rate['after'] / rate['before']:.2f} (ratio of medians; per round "
          f"{per_round('after', 'before')})")
    for k in ("before", "after"):
        print(f"{k + ' x CartPole, learn rate:':33s}{rate[k] / rate['CartPole']:.2f} (per round "
              f"{per_round(k, 'CartPole')})")
    print(f"after / before, steady rate:     {steady['after'] / steady['before']:.2f} (per round "
          f"{per_round('after', 'before', 'steady_rate')}); x CartPole: before "
          f"{steady['before'] / steady['CartPole']:.2f}, after {steady['after'] / steady['CartPole']:.2f}")
    print(f"after / before, whole process:   {proc['after'] / proc['before']:.2f} (start-up and final evaluation "
          "included)")
    print("\nlearn st/s = timesteps / wall time of PPO.learn: rollouts, gradient updates, periodic evaluations and\n"
          "  checkpoints; without process start-up and what follows learn\n"
          "steady     = the same from the second rollout on (without the first reset, rollout and update: the\n"
          "  first reset or step is where Numba loads its cache or compiles)\n"
          "csv fps    = the run's progress.csv time/fps, last row (SB3 logs it after the last rollout, before the\n"
          "  last update, so it reads high)\n"
          "updates    = share of learn spent in PPO.train (the gradient updates)\n"
          "start-up   = process start to learn (imports, config checks, env and model construction)\n"
          "after      = learn end to process exit (final save; for train.py the final evaluation against passive,\n"
          "  skyhook and LQR, 16 episodes each)\n"
          "process    = timesteps / wall time of the whole process")

    print("\nstart-up probes, one process each: python = interpreter, torch and SB3 imports; import = the project's\n"
          "suspension_env.agents.config and .factory; then make_env of the config, reset, the first step, 20 more steps")
    print(f"{'':26s}{'python s':>9s}{'import s':>9s}{'make_env s':>11s}{'reset s':>8s}{'first step s':>13s}"
          f"{'step ms':>8s}  kernels")
    for key, label in (("before", "before"), ("after cold", "after, empty Numba cache"),
                       ("after warm", "after, warm Numba cache")):
        pr = probe[key]
        p = pr.rec["probe"]
        boot = float(pr.rec["project_import_start"]) - pr.spawn
        print(f"{label:26s}{boot:9.2f}{p['import']:9.2f}{p['make_env']:11.2f}{p['reset']:8.2f}{p['first_step']:13.2f}"
              f"{1e3 * p['step']:8.2f}  {_numba_note(pr.rec)}")

    def first_use(key: str) -> float:  # make_env, reset and the first step: where Numba compiles lazily
        p = probe[key].rec["probe"]
        return float(p["make_env"] + p["reset"] + p["first_step"])

    print(f"Numba compile (make_env + reset + first step, empty cache minus warm cache): "
          f"{first_use('after cold') - first_use('after warm'):.1f} s\n"
          f"with a warm cache, make_env + reset + first step take {first_use('after warm'):.2f} s after, "
          f"{first_use('before'):.2f} s before")
    print(f"\ntotal {total:.0f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--timesteps", type=int, default=None,
                    help=f"PPO timesteps per run (default: {TIMESTEPS}; with --kernel {KERNEL_TIMESTEPS})")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved rounds, median (default: %(default)s)")
    vec = ap.add_argument_group("default mode (the adapter against DummyVecEnv)")
    vec.add_argument("--env", default=None, help=f"env id (default: {ENV_ID})")
    vec.add_argument("--num-envs", type=int, nargs="+", default=None, help="N (default: 8 32 64)")
    vec.add_argument("--env-steps", type=int, default=None, help="steps per env of the env-only runs (default: 1000)")
    vec.add_argument("--threads", type=int, default=None, help="torch.set_num_threads (default: 1)")
    ker = ap.add_argument_group("kernel mode (train.py before and after the compiled stepping, CartPole anchor)")
    ker.add_argument("--kernel", action="store_true",
                     help=f"run train.py --config {TRAIN_CONFIG} end to end before and after, with the anchor")
    ker.add_argument("--before", default=None, metavar="REV",
                     help=f"revision of the 'before' code, in a temporary git worktree (default: {KERNEL_BEFORE})")
    ker.add_argument("--after", default=None, metavar="REV",
                     help=f"revision of the 'after' code (default: the working tree at {REPO}, uncommitted edits "
                          "included)")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error(f"--repeats must be at least 1, got {args.repeats}")
    if args.timesteps is not None and args.timesteps < 1:
        ap.error(f"--timesteps must be positive, got {args.timesteps}")
    legacy = {"--env": args.env, "--num-envs": args.num_envs, "--env-steps": args.env_steps, "--threads": args.threads}
    kernel_only = {"--before": args.before, "--after": args.after}
    if args.kernel:
        given = [flag for flag, value in legacy.items() if value is not None]
        if given:
            ap.error(f"{', '.join(given)}: default-mode flags, not used with --kernel (train.py runs its config's "
                     "envs and torch threads)")
        args.timesteps = KERNEL_TIMESTEPS if args.timesteps is None else args.timesteps
        args.before = KERNEL_BEFORE if args.before is None else args.before
        try:
            args.before_commit = resolve_revision("--before", args.before)
            args.after_commit = None if args.after is None else resolve_revision("--after", args.after)
        except (ValueError, BenchError) as exc:
            ap.error(str(exc))
        try:
            kernel_mode(args)
        except BenchError as exc:
            print(f"training_speed.py --kernel: error: {exc}", file=sys.stderr)
            raise SystemExit(1) from None
        except KeyboardInterrupt:
            print("training_speed.py --kernel: interrupted (worktrees removed)", file=sys.stderr)
            raise SystemExit(130) from None
        return
    given = [flag for flag, value in kernel_only.items() if value is not None]
    if given:
        ap.error(f"{', '.join(given)}: only with --kernel")
    args.env = ENV_ID if args.env is None else args.env
    args.num_envs = [8, 32, 64] if args.num_envs is None else args.num_envs
    args.env_steps = 1000 if args.env_steps is None else args.env_steps
    args.threads = 1 if args.threads is None else args.threads
    args.timesteps = TIMESTEPS if args.timesteps is None else args.timesteps
    for n in args.num_envs:
        if ROLLOUT % n:
            ap.error(f"N must divide the rollout size {ROLLOUT}, got {n}")
    vec_env_mode(args)


if __name__ == "__main__":
    main()
