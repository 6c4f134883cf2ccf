"""Untrusted model files: the algorithm is read from the zip's JSON metadata, so a pickled payload in a model
runs once (it ran once per algorithm tried before), and files that are not SB3 models are refused by name
without unpickling anything (issue 14)."""

from __future__ import annotations

import base64
import json
import pickle
import zipfile
from pathlib import Path

import gymnasium as gym
import pytest

import suspension_env  # noqa: F401 - registers the envs
from suspension_env.evaluation.policies import load_model, model_algorithm

ENV = {"episode_duration": 0.5, "warmup": 0.1}


class Payload:
    """Unpickling this appends a line to ``marker``: it counts how often a model file's pickles are run."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return exec, (f"open({str(self.marker)!r}, 'a').write('ran\\n')",)


def model_zip(tmp_path: Path, algo: str) -> Path:
    import sb3_contrib
    import stable_baselines3 as sb3

    env = gym.make("suspension_env/QuarterCar-v0", **ENV)
    cls = sb3_contrib.ARS if algo == "ARS" else getattr(sb3, algo)
    kwargs = {"buffer_size": 100} if algo in ("SAC", "TD3") else {}
    path = tmp_path / f"{algo.lower()}.zip"
    cls("MlpPolicy", env, device="cpu", **kwargs).save(str(path))
    return path


def with_payload(path: Path, marker: Path) -> Path:
    """``path`` with one more pickled entry in its ``data`` record (SB3 unpickles every such entry)."""
    out = path.with_name("payload_" + path.name)
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            blob = src.read(item)
            if item.filename == "data":
                data = json.loads(blob)
                data["_payload"] = {":type:": "<class 'Payload'>",
                                    ":serialized:": base64.b64encode(pickle.dumps(Payload(marker))).decode()}
                blob = json.dumps(data).encode()
            dst.writestr(item, blob)
    return out


@pytest.mark.parametrize("algo", ["PPO", "SAC", "TD3", "ARS"])
def test_the_algorithm_is_read_from_the_zip_metadata(tmp_path, algo):
    assert model_algorithm(str(model_zip(tmp_path, algo))) == algo


@pytest.mark.parametrize("algo", ["TD3", "ARS"])  # the last ones of the old try-each-in-turn order
def test_a_pickled_payload_in_a_model_runs_once(tmp_path, algo):
    marker = tmp_path / "marker.txt"
    path = with_payload(model_zip(tmp_path, algo), marker)
    env = gym.make_vec("suspension_env/QuarterCar-v0", num_envs=1, vectorization_mode="vector_entry_point", **ENV)
    with pytest.warns(UserWarning, match="pickled code"):
        load_model(str(path), env)
    assert marker.read_text().splitlines() == ["ran"]


@pytest.mark.parametrize("content, needle", [
    (b"not a zip at all", "not a Stable-Baselines3 model zip"),
    (None, "not a Stable-Baselines3 model zip"),  # a zip without the 'data' record
    ({"policy_class": {}, "n_envs": 1}, "not a model of one of"),  # a record no algorithm wrote
])
def test_a_file_that_is_not_an_sb3_model_is_refused_by_name_unread(tmp_path, content, needle):
    path = tmp_path / "model.zip"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        with zipfile.ZipFile(path, "w") as zf:
            zf.writestr("other", b"x") if content is None else zf.writestr("data", json.dumps(content))
    with pytest.raises(ValueError, match=needle) as err:
        model_algorithm(str(path))
    assert str(path) in str(err.value)
