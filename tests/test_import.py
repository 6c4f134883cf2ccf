"""``import suspension_env`` registers the envs and imports nothing heavy (issue 26); the names load on first use.

The import's time is measured by ``benchmarks/import_time.py``; here only what it imports is asserted.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV_IDS = ("suspension_env/QuarterCar-v0", "suspension_env/HalfCar-v0", "suspension_env/FullCar-v0")
#: what registering must not import: SciPy's signal module (the ISO 2631 filter design), the plots, the
#: learning libraries and Ray
HEAVY = ("scipy.signal", "matplotlib", "torch", "stable_baselines3", "ray")


def _fresh_python(code: str) -> dict:
    """The JSON that ``code`` prints last, run in a fresh interpreter (nothing imported before it)."""
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr[-4000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_import_registers_the_envs_without_heavy_modules_and_the_envs_still_make():
    out = _fresh_python(f"""
        import json, sys
        import gymnasium as gym
        import suspension_env
        heavy = {HEAVY!r}
        after_import = [m for m in heavy if m in sys.modules]
        registered = [env_id for env_id in {ENV_IDS!r} if env_id in gym.registry]
        made = {{}}
        for env_id in registered:
            env = gym.make(env_id)
            obs, info = env.reset(seed=0)
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            made[env_id] = [type(env.unwrapped).__name__, bool(env.observation_space.contains(obs)), float(reward)]
            env.close()
        vec = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=2, vectorization_mode="vector_entry_point")
        vec_obs, _ = vec.reset(seed=0)
        print(json.dumps({{"after_import": after_import, "registered": registered, "made": made,
                          "vector": [type(vec).__name__, list(vec_obs.shape)],
                          "after_make": [m for m in heavy if m in sys.modules and m != "scipy.signal"]}}))
    """)
    assert out["after_import"] == [], f"import suspension_env imported {out['after_import']}"
    assert out["registered"] == list(ENV_IDS)
    assert {env_id: made[:2] for env_id, made in out["made"].items()} == {
        "suspension_env/QuarterCar-v0": ["QuarterCarEnv", True],
        "suspension_env/HalfCar-v0": ["HalfCarEnv", True],
        "suspension_env/FullCar-v0": ["FullCarEnv", True],
    }
    assert out["vector"][0] == "QuarterCarVectorEnv" and out["vector"][1][0] == 2
    # making and stepping an env needs SciPy's filter design, never the plots or the learning libraries
    assert out["after_make"] == [], f"making the envs imported {out['after_make']}"


def test_every_public_name_of_the_envs_package_is_its_submodules_object():
    out = _fresh_python("""
        import importlib, json
        import suspension_env
        import suspension_env.envs as envs
        names = list(envs.__all__)
        star = {}
        exec("from suspension_env.envs import *", star)
        # where each name is defined: its own module (a class or function), else the module that assigns it
        same = {}
        for name in names:
            obj = getattr(envs, name)
            home = getattr(obj, "__module__", None)
            same[name] = home is None or getattr(importlib.import_module(home), name) is obj
        print(json.dumps({"names": names, "star": sorted(k for k in star if not k.startswith("__")),
                          "same": same, "dir": sorted(set(names) - set(dir(envs))),
                          "max_steps": envs.MAX_EPISODE_STEPS, "models": suspension_env.models.__name__}))
    """)
    assert sorted(out["names"]) == out["star"]  # a star import binds every name of __all__
    assert all(out["same"].values()), [name for name, ok in out["same"].items() if not ok]
    assert out["dir"] == []
    assert out["max_steps"] == 1000  # the default episode: 10 s at a 10 ms control period
    assert out["models"] == "suspension_env.models"  # a subpackage is an attribute of the package, as before


def test_an_unknown_name_is_an_attribute_error():
    import suspension_env
    import suspension_env.envs

    with pytest.raises(AttributeError, match="'suspension_env' has no attribute 'no_such_thing'"):
        suspension_env.no_such_thing  # noqa: B018
    with pytest.raises(AttributeError, match="'suspension_env.envs' has no attribute 'QuarterCarEnvv'"):
        suspension_env.envs.QuarterCarEnvv  # noqa: B018
    assert not hasattr(suspension_env, "__wrapped__")


def test_a_lazy_package_reads_its_type_checking_imports_and_reports_a_missing_dependency(tmp_path, monkeypatch):
    package = tmp_path / "lazy_probe_pkg"
    package.mkdir()
    (package / "__init__.py").write_text(textwrap.dedent("""
        from typing import TYPE_CHECKING
        from suspension_env._lazy import attach
        if TYPE_CHECKING:
            from .light import VALUE, other as renamed
        __getattr__, __dir__ = attach(__name__)
    """), encoding="utf-8")
    (package / "light.py").write_text("VALUE = 42\nother = 'o'\nLOADS = []\n", encoding="utf-8")
    (package / "needs_extra.py").write_text("import lazy_probe_missing_dependency\n", encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in [m for m in sys.modules if m.startswith("lazy_probe_pkg")]:
        monkeypatch.delitem(sys.modules, name)
    import lazy_probe_pkg

    assert "lazy_probe_pkg.light" not in sys.modules  # nothing loaded by the import
    assert {"VALUE", "renamed"} <= set(dir(lazy_probe_pkg))
    assert lazy_probe_pkg.VALUE == 42 and "lazy_probe_pkg.light" in sys.modules
    assert lazy_probe_pkg.renamed == "o"  # ``other as renamed``: the module's ``other``
    assert lazy_probe_pkg.light.LOADS == []  # a submodule is an attribute
    with pytest.raises(ModuleNotFoundError, match="lazy_probe_missing_dependency"):
        lazy_probe_pkg.needs_extra  # noqa: B018
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        lazy_probe_pkg.nothing  # noqa: B018
    for name in [m for m in sys.modules if m.startswith("lazy_probe_pkg")]:
        monkeypatch.delitem(sys.modules, name)
