"""The body-dof table (issue 27): every dof-named table is derived from one entry per dof.

Today's derived tables are checked against the values they had when each was written by hand; then a fresh
interpreter adds one entry (a toy "warp" dof: the body's diagonal twist, lever ``x * y``) to
:data:`suspension_env.models.dofs.BODY_DOF_TABLE` and nothing else, and a vehicle with it runs through the YAML
loader, the model, the modes, the reward table and its config, the env's observation, reward terms and info, the
simulation and the frequency response.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from suspension_env.analysis.frequency_response import OUTPUTS
from suspension_env.analysis.modes import BODY_MODE_NAMES
from suspension_env.analysis.simulate import DOF_ATTRIBUTES
from suspension_env.envs.reward import REWARD_TABLE
from suspension_env.models import BODY_DOF_TABLE, BODY_DOFS, Body, point_row
from suspension_env.models.dofs import BodyDof, Inertia
from suspension_env.models.parts import DOF_INERTIA
from suspension_env.models.units import quantities
from suspension_env.models.vehicle import ROTATIONAL_CHANNELS


def test_the_derived_tables_keep_their_hand_written_values():
    assert tuple(BODY_DOFS) == ("heave", "pitch", "roll")
    assert [(d.unit, d.symbol) for d in BODY_DOF_TABLE] == [("m", "zs"), ("rad", "theta"), ("rad", "phi")]
    assert DOF_INERTIA == {"heave": "mass", "pitch": "iy", "roll": "ix"}
    assert ROTATIONAL_CHANNELS == {"pitch": ("ry", 0.40), "roll": ("rx", 0.63)}
    assert BODY_MODE_NAMES == {"heave": "bounce", "pitch": "pitch", "roll": "roll"}
    assert [(t.name, t.signal, t.unit, t.default) for t in REWARD_TABLE if t.comfort][1:] == [
        ("pitch", "We-weighted pitch acceleration, squared", "(rad/s^2)^2", 0.16),
        ("roll", "We-weighted roll acceleration, squared", "(rad/s^2)^2", 0.3969)]
    assert OUTPUTS[5:] == ("pitch", "roll", "pitch_acceleration", "roll_acceleration")
    assert {"heave_velocity", "pitch_rate", "roll_acceleration"} <= set(DOF_ATTRIBUTES)
    assert "heave_rate" not in DOF_ATTRIBUTES
    # the body's fields, their order and metadata as declared by hand before
    q = quantities(Body)
    assert list(q) == ["mass", "iy", "ix"]
    assert (q["mass"].unit, q["mass"].minimum, q["mass"].inclusive, q["mass"].maximum) == ("kg", 0.0, False, 1e5)
    assert (q["iy"].unit, q["iy"].label, q["iy"].inclusive, q["iy"].maximum) == ("kg·m²", "Pitch inertia Iy", True, 1e7)
    assert Body(1000.0) == Body(mass=1000.0, iy=0.0, ix=0.0, dofs=("heave",))
    # the levers, to the bit (the point rows of the pinned models)
    np.testing.assert_array_equal(point_row(("heave", "pitch", "roll"), 1.2, -0.7), [1.0, -1.2, -0.7])


def test_a_dof_entry_is_checked():
    with pytest.raises(ValueError, match="rate_scale"):
        BodyDof("twist", "rad", "psi", "", lambda x, y: x * y, "x*y", Inertia("it", "kg·m²", "Twist", 1e6), "", "twist")


# a fresh interpreter: the dof table with one more entry, before anything imports it
NEW_DOF = textwrap.dedent("""
    import json, sys, types
    from pathlib import Path
    import suspension_env
    path = Path(suspension_env.__file__).parent / "models" / "dofs.py"
    dofs = types.ModuleType("suspension_env.models.dofs")
    dofs.__file__ = str(path)
    sys.modules[dofs.__name__] = dofs
    exec(compile(path.read_text(encoding="utf-8"), str(path), "exec"), dofs.__dict__)
    warp = dofs.BodyDof("warp", "rad", "psi", "left front and right rear down", lambda x, y: x * y, "x*y",
                        dofs.Inertia("iw", "kg·m²", "Warp inertia Iw", 1e7), "two axles of two wheels", "warp",
                        comfort=dofs.SeatChannel("rz", "We", 0.2), reward_weight=0.04, rate_scale=0.5)
    dofs.BODY_DOF_TABLE = (*dofs.BODY_DOF_TABLE, warp)
    dofs.BODY_DOFS = {d.name: d for d in dofs.BODY_DOF_TABLE}

    import gymnasium as gym
    import numpy as np
    from suspension_env.analysis import frequency_response, simulate
    from suspension_env.analysis.modes import mode_names
    from suspension_env.envs.config import RewardConfig
    from suspension_env.envs.reward import REWARD_TERMS
    from suspension_env.models import describe, params_from_dict
    from suspension_env.roads import HalfSineBump

    p = params_from_dict({"type": "axles", "name": "warp_car",
                          "body": {"mass": 1200.0, "iy": 1800.0, "ix": 450.0, "iw": 300.0,
                                   "dofs": ["heave", "pitch", "roll", "warp"]},
                          "axles": [{"name": "front", "x": 1.2, "track": 1.5, "mass": 40.0, "k": 25000.0,
                                     "c": 1500.0, "kt": 200000.0},
                                    {"name": "rear", "x": -1.4, "track": 1.5, "mass": 40.0, "k": 22000.0,
                                     "c": 1400.0, "kt": 200000.0}]})
    v = describe(p)
    env = gym.make("suspension_env/Vehicle-v0", vehicle=p, episode_duration=0.5, warmup=0.1, info_signals=True)
    env.reset(seed=0)
    for _ in range(10):
        *_, info = env.step(np.ones(env.action_space.shape, dtype=np.float32))
    r = simulate(p, HalfSineBump(0.05, 1.0, 2.0), speed=10.0, duration=1.0)
    H = frequency_response(p, np.array([1.0, 5.0]), "warp_acceleration", speed=10.0, road_input="roll")
    print(json.dumps({
        "dofs": v.dofs, "states": v.model.dof_names[:4], "modes": mode_names(p)[:4],
        "inertias": v.model.body_mass, "comfort": [c.term for c in v.comfort],
        "terms": REWARD_TERMS, "weight": RewardConfig().warp,
        "obs": [n for n in env.unwrapped.observation_names if n.endswith("_rate") and "travel" not in n],
        "info": sorted(k for k in info if k.endswith("_acceleration") and "body" not in k and "wheel" not in k),
        "term": info["reward_terms"]["warp"], "peak": float(np.abs(r.warp_rate).max()),
        "metric": "max_warp_rate" in r.metrics(), "response": float(np.abs(H).max()),
    }))
""")


def test_a_new_dof_is_one_entry_of_the_table():
    out = subprocess.run([sys.executable, "-c", NEW_DOF], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["dofs"] == ["heave", "pitch", "roll", "warp"]
    assert got["states"] == ["zs", "theta", "phi", "psi"]
    assert got["modes"] == ["bounce", "pitch", "roll", "warp"]
    assert got["inertias"] == [1200.0, 1800.0, 450.0, 300.0]
    assert got["comfort"] == ["comfort", "pitch", "roll", "warp"]
    assert got["terms"][:4] == ["comfort", "pitch", "roll", "warp"] and got["weight"] == 0.04
    assert got["obs"] == ["pitch_rate", "roll_rate", "warp_rate"]
    assert "warp_acceleration" in got["info"]
    assert got["term"] > 0 and got["peak"] > 0 and got["metric"] and got["response"] > 0
