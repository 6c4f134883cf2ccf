"""The compiled kernels' on-disk cache (``cache=True``) on a read-only install (issue 13).

A copy of the ``suspension_env`` package (without any ``__pycache__``) and of the ``configs/`` it reads beside
it (env configs, vehicle presets) is made read-only and imported by two child processes of this interpreter
(``PYTHONPATH`` at the copy, fresh ``HOME`` and ``XDG_CACHE_HOME``, no ``NUMBA_*`` variable). Numba tries its
cache locators in order (``numba/core/caching.py``, ``CacheImpl._locator_classes``): ``UserProvidedCacheLocator``
(only with ``NUMBA_CACHE_DIR``), ``InTreeCacheLocator`` (the module's ``__pycache__``; refused here, as
``ensure_cache_path`` cannot create it), then ``UserWideCacheLocator``:
``$XDG_CACHE_HOME/numba/<dir name>_<sha1 of the module's directory>`` on Linux (``appdirs.user_cache_dir``;
``~/.cache`` without ``XDG_CACHE_HOME``). The first child compiles (cache misses only) and writes the index
(``*.nbi``) and data (``*.nbc``) files there; the second loads the kernels it calls from them and compiles
nothing (the dispatchers' ``stats``: hits, no miss); the copy gains no file.

Read-only has to hold for the child: root ignores permission bits, so as root the child runs as ``nobody``
when that user can run this interpreter, otherwise as root without the capabilities that bypass them
(``CAP_DAC_OVERRIDE``, ``CAP_DAC_READ_SEARCH``, ``CAP_FOWNER``). Either way the child first checks that it
cannot write into the copy, and the test fails if it can.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

import suspension_env

PACKAGE = Path(suspension_env.__file__).resolve().parent
# the package reads its env configs and vehicle presets from ``configs/`` beside it (the repository layout)
CONFIGS = ("envs", "vehicles")
ENV_ID = "suspension_env/QuarterCar-v0"
N_STEPS = 300
NOBODY = 65534
TIMEOUT = 600

# The child: optionally drop the permission-bypassing capabilities, prove the copy is not writable, import
# the package from the copy, make, reset and step the env, report timings, rewards and the kernels' stats.
CHILD = r'''
import json, os, sys, time

copy_root, mode, env_id, n_steps = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
out = {"uid": os.getuid(), "euid": os.geteuid()}


def report():
    print("RESULT " + json.dumps(out))
    sys.exit(0)


if mode == "drop-caps":  # root without CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER obeys permission bits
    import ctypes

    class Header(ctypes.Structure):
        _fields_ = [("version", ctypes.c_uint32), ("pid", ctypes.c_int)]

    class Data(ctypes.Structure):
        _fields_ = [("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32),
                    ("inheritable", ctypes.c_uint32)]

    libc = ctypes.CDLL(None, use_errno=True)
    header, data = Header(0x20080522, 0), (Data * 2)()  # _LINUX_CAPABILITY_VERSION_3
    keep = ~((1 << 1) | (1 << 2) | (1 << 3)) & 0xFFFFFFFF
    if libc.capget(ctypes.byref(header), data) != 0:
        out["drop_error"] = "capget: " + os.strerror(ctypes.get_errno())
        report()
    data[0].effective &= keep
    data[0].permitted &= keep
    data[0].inheritable &= keep
    if libc.capset(ctypes.byref(header), data) != 0:
        out["drop_error"] = "capset: " + os.strerror(ctypes.get_errno())
        report()
    with open("/proc/self/status") as f:
        out["caps"] = [line.strip() for line in f if line.startswith("Cap")]

package = os.path.join(copy_root, "suspension_env")
writable = []
for d in (package, os.path.join(package, "envs")):
    if os.access(d, os.W_OK):
        writable.append(d + ": os.access(W_OK) is True")
    probe = os.path.join(d, "__pycache__")
    try:
        os.mkdir(probe)
    except OSError:
        pass
    else:
        os.rmdir(probe)
        writable.append(d + ": created " + probe)
    probe = os.path.join(d, "write-probe.txt")
    try:
        open(probe, "x").close()
    except OSError:
        pass
    else:
        os.remove(probe)
        writable.append(d + ": created " + probe)
out["writable"] = writable
if writable:
    report()

t0 = time.perf_counter()
import gymnasium as gym
import numba
import numpy as np
from numba.core.dispatcher import Dispatcher

import suspension_env
from suspension_env.envs import kernels

t1 = time.perf_counter()
out["numba"] = numba.__version__
out["numba_cache_dir"] = numba.config.CACHE_DIR
out["kernels_file"] = kernels.__file__
out["modules"] = sorted({m.__file__ for n, m in list(sys.modules.items())
                         if n.split(".")[0] == "suspension_env" and getattr(m, "__file__", None)})
env = gym.make(env_id)
t2 = time.perf_counter()
env.action_space.seed(0)
env.reset(seed=0)
t3 = time.perf_counter()
rewards = [float(env.step(env.action_space.sample())[1])]
t4 = time.perf_counter()
for _ in range(n_steps - 1):
    _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
    rewards.append(float(reward))
    if terminated or truncated:
        env.reset()
t5 = time.perf_counter()
out["rewards"] = rewards
out["times"] = {"import": t1 - t0, "make": t2 - t1, "reset": t3 - t2, "first_step": t4 - t3,
                "make_reset_first_step": t4 - t1, "other_steps": t5 - t4}
out["kernels"] = {
    name: {"qualname": f.py_func.__qualname__, "lineno": f.py_func.__code__.co_firstlineno,
           "signatures": len(f.signatures), "hits": sum(f.stats.cache_hits.values()),
           "misses": sum(f.stats.cache_misses.values()), "cache_path": f.stats.cache_path}
    for name, f in vars(kernels).items() if isinstance(f, Dispatcher)}
report()
'''


@dataclass
class Sandbox:
    """Where the children run: the read-only copy (``site``), their ``HOME`` and ``XDG_CACHE_HOME``."""

    site: Path
    home: Path
    cache_home: Path
    mode: str  # "chmod" (not root), "nobody" or "drop-caps" (root)


def _child_env(sandbox: Sandbox) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("NUMBA_") and k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONDONTWRITEBYTECODE")}
    env.update(PYTHONPATH=str(sandbox.site), HOME=str(sandbox.home), XDG_CACHE_HOME=str(sandbox.cache_home))
    return env


def _as_nobody() -> dict[str, Any]:
    return {"user": NOBODY, "group": NOBODY, "extra_groups": []}


def _nobody_can_run_python(cwd: Path) -> bool:
    """Whether ``nobody`` can start this interpreter and import the package's dependencies (not the case
    when the interpreter lives under a private home, e.g. pyenv in ``/root``)."""
    try:
        r = subprocess.run([sys.executable, "-c", "import gymnasium, numba, numpy, scipy, yaml"], cwd=cwd,
                           env={"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(cwd)},
                           capture_output=True, timeout=120, **_as_nobody())
    except (OSError, subprocess.SubprocessError):
        return False
    return r.returncode == 0


def _set_writable(root: Path, writable: bool) -> None:
    for path in [root, *root.rglob("*")]:
        if path.is_symlink():
            continue
        mode = stat.S_IMODE(path.stat().st_mode)
        path.chmod(mode | stat.S_IWUSR if writable else mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))


def _tree(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


@pytest.fixture
def sandbox(tmp_path: Path) -> Iterator[Sandbox]:
    mode = "chmod"
    base = tmp_path
    if os.geteuid() == 0:
        # the children must reach the sandbox as nobody: pytest's tmp_path is under a root-only directory
        base = Path(tempfile.mkdtemp(prefix="kernel-cache-", dir="/tmp"))
        base.chmod(0o755)
        mode = "nobody" if _nobody_can_run_python(base) else "drop-caps"
    site, home, cache_home = base / "site", base / "home", base / "xdg-cache"
    shutil.copytree(PACKAGE, site / "suspension_env", ignore=shutil.ignore_patterns("__pycache__"))
    for name in CONFIGS:
        shutil.copytree(PACKAGE.parent / "configs" / name, site / "configs" / name)
    for d in (home, cache_home):
        d.mkdir()
        if mode == "nobody":
            os.chown(d, NOBODY, NOBODY)
    try:
        _set_writable(site, False)
        yield Sandbox(site, home, cache_home, mode)
    finally:
        _set_writable(base, True)
        if base != tmp_path:
            shutil.rmtree(base)


def _run_child(sandbox: Sandbox) -> dict[str, Any]:
    extra = _as_nobody() if sandbox.mode == "nobody" else {}
    r = subprocess.run([sys.executable, "-c", CHILD, str(sandbox.site), sandbox.mode, ENV_ID, str(N_STEPS)],
                       cwd=sandbox.home, env=_child_env(sandbox), capture_output=True, text=True, timeout=TIMEOUT,
                       **extra)
    lines = [line for line in r.stdout.splitlines() if line.startswith("RESULT ")]
    assert r.returncode == 0 and lines, f"child failed (rc {r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    out: dict[str, Any] = json.loads(lines[-1][len("RESULT "):])
    if "drop_error" in out:
        pytest.skip(f"cannot drop root's permission-bypassing capabilities in the child ({out['drop_error']}), "
                    "so a read-only copy would not be read-only for it")
    assert out["writable"] == [], f"the copy is writable for the child ({sandbox.mode}): {out['writable']}"
    return out


def _user_wide_cache_dir(cache_home: Path, module_file: str) -> Path:
    """Numba's ``UserWideCacheLocator`` directory on Linux (numba/core/caching.py, misc/appdirs.py)."""
    directory = os.path.dirname(os.path.abspath(module_file))
    digest = hashlib.sha1(directory.encode()).hexdigest()
    return cache_home / "numba" / f"{os.path.basename(directory)}_{digest}"


def _check_child(out: dict[str, Any], sandbox: Sandbox) -> tuple[Path, dict[str, dict[str, Any]]]:
    copy = (sandbox.site / "suspension_env").resolve()
    assert out["modules"], "no suspension_env module imported"
    outside = [f for f in out["modules"] if not Path(f).resolve().is_relative_to(copy)]
    assert not outside, f"the child imported suspension_env from outside the copy: {outside}"
    assert out["numba_cache_dir"] == "", "NUMBA_CACHE_DIR leaked into the child"
    rewards = out["rewards"]
    assert len(rewards) == N_STEPS and all(math.isfinite(r) for r in rewards)
    compiled = {name: k for name, k in out["kernels"].items() if k["signatures"] > 0}
    assert compiled, f"no kernel was compiled: {out['kernels']}"
    cache_dir = _user_wide_cache_dir(sandbox.cache_home, out["kernels_file"])
    for name, k in compiled.items():
        assert k["cache_path"] == str(cache_dir), f"{name} is cached in {k['cache_path']}, expected {cache_dir}"
    return cache_dir, compiled


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the user-wide cache path checked is Linux's")
def test_read_only_install_caches_the_kernels_in_the_user_cache(sandbox: Sandbox) -> None:
    before = _tree(sandbox.site)
    assert "suspension_env/envs/kernels.py" in before and not any("__pycache__" in p for p in before)

    cold = _run_child(sandbox)
    cache_dir, compiled = _check_child(cold, sandbox)
    for name, k in compiled.items():
        assert k["misses"] > 0 and k["hits"] == 0, f"cold cache, {name}: {k}"
    tag = f"py{sys.version_info[0]}{sys.version_info[1]}{getattr(sys, 'abiflags', '')}"
    assert cache_dir.is_dir(), f"no user-wide cache directory {cache_dir}: {sorted(_tree(sandbox.cache_home))}"
    files = {p.name for p in cache_dir.iterdir()}
    for name, k in compiled.items():
        stem = f"kernels.{k['qualname']}-{k['lineno']}.{tag}"
        assert f"{stem}.nbi" in files, f"no index file for {name} in {cache_dir}: {sorted(files)}"
        assert any(f.startswith(stem + ".") and f.endswith(".nbc") for f in files), f"no data file for {name}"
    assert not (sandbox.home / ".cache" / "numba").exists(), "Numba ignored XDG_CACHE_HOME"

    assert _tree(sandbox.site) == before, f"the read-only copy changed: {sorted(_tree(sandbox.site) ^ before)}"
    warm = _run_child(sandbox)
    cache_dir2, compiled2 = _check_child(warm, sandbox)
    assert cache_dir2 == cache_dir
    # the kernels called from Python load from the cache, with the kernels they call linked in (those are
    # compiled, each through its own dispatcher, only by the cold child): hits only, no compile at all
    assert compiled2.keys() <= compiled.keys(), f"compiled only when warm: {compiled2.keys() - compiled.keys()}"
    for name, k in compiled2.items():
        assert k["hits"] > 0, f"warm cache, {name}: {k}"
    misses = {name: k["misses"] for name, k in warm["kernels"].items() if k["misses"]}
    assert not misses, f"warm cache, compiled again: {misses}"

    after = _tree(sandbox.site)
    assert after == before, f"the read-only copy changed: {sorted(after ^ before)}"
    assert not [p for p in after if "__pycache__" in p or p.endswith((".nbi", ".nbc", ".pyc"))]
    print(f"\nchild as {sandbox.mode} (uid {cold['uid']}), numba {cold['numba']}, cache {cache_dir}")
    for label, out in (("cold", cold), ("warm", warm)):
        print(label, {key: round(t, 4) for key, t in out["times"].items()})
