"""``evaluate --video``: MP4 files written by Gymnasium's RecordVideo, decoded back and checked."""

from __future__ import annotations

import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
import yaml

import suspension_env  # noqa: F401
from suspension_env.cli import main
from suspension_env.controllers import Skyhook
from suspension_env.evaluation import evaluate
from suspension_env.evaluation.video import record_videos, run_episode
from suspension_env.extras import MissingExtra

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
pytest.importorskip("moviepy")

QC = "suspension_env/QuarterCar-v0"
SHORT = {"warmup": 0.2, "episode_duration": 0.5}
WIDTH, HEIGHT = 640, 360  # the side view's frame size (rendering.py: 8 x 4.5 in at 80 dpi)


def decode(path):
    """(metadata, frames (n, H, W, 3) uint8) of an MP4, through imageio-ffmpeg's reader."""
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = gen.__next__()
    w, h = meta["size"]
    frames = np.stack([np.frombuffer(f, dtype=np.uint8).reshape(h, w, 3) for f in gen])
    return meta, frames


def expected_frames(seconds, control_period):
    # RecordVideo captures one frame when the recorded episode is reset and one after every step;
    # `seconds` of driving is seconds / control_period control steps (a whole number here)
    steps = round(seconds / control_period)
    assert steps * control_period == pytest.approx(seconds)
    return steps + 1


def control_period(**kwargs):
    env = gym.make(QC, **kwargs)
    try:
        return float(env.unwrapped.config.control_period)
    finally:
        env.close()


def assert_moves(frames):
    # below the text line (t, speed, a_w change in every frame) the road scrolls and the car moves
    scene = frames[:, 60:].astype(int)
    changed = np.abs(scene[-1] - scene[0]).max(axis=-1) > 40
    assert changed.sum() > 500
    consecutive = np.abs(np.diff(scene, axis=0)).max(axis=(1, 2, 3))
    assert (consecutive > 40).mean() > 0.5  # most steps show motion, not a frozen picture


@pytest.fixture
def tiny_config(tmp_path):
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump({"vehicle": "sedan_quarter", "warmup": 0.2, "episode_duration": 2.0}))
    return path


def test_cli_records_one_video_per_policy(tiny_config, tmp_path, capsys):
    videos = tmp_path / "videos"
    seconds = 0.5
    code = main(["evaluate", "--env", str(tiny_config), "--policy", "skyhook", "--episodes", "1", "--seed", "3",
                 "--road", "C", "--speed", "72", "--out", str(tmp_path / "out"), "--no-plots", "--no-progress",
                 "--video", str(videos), "--video-seconds", str(seconds)])
    assert code == 0
    printed = capsys.readouterr().out
    assert "a_w RMS" in printed  # the table comes first, as without --video
    paths = {"passive": videos / "passive-episode-0.mp4", "skyhook": videos / "skyhook-episode-0.mp4"}
    assert "videos: " + ", ".join(str(p) for p in paths.values()) in printed
    assert sorted(p.name for p in videos.iterdir()) == sorted(p.name for p in paths.values())
    dt = control_period(config=str(tiny_config))
    last = {}
    for name, path in paths.items():
        meta, frames = decode(path)
        assert meta["size"] == (WIDTH, HEIGHT), name
        assert frames.shape == (expected_frames(seconds, dt), HEIGHT, WIDTH, 3), name
        assert meta["fps"] == pytest.approx(1.0 / dt)  # played in real time
        assert_moves(frames)
        last[name] = frames[-1, 60:].astype(int)
    # the same road, driven differently: the scenes differ
    assert (np.abs(last["passive"] - last["skyhook"]).max(axis=-1) > 40).sum() > 50


def test_whole_episode_for_the_state_and_model_policies(tmp_path):
    pytest.importorskip("stable_baselines3")
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*pickled code")
        paths = record_videos(QC, ["lqr", "pretrained:quarter_active"], tmp_path, seed=1,
                              options={"road_class": "D", "speed": 15.0}, env_kwargs=SHORT)
    assert paths == {"lqr": tmp_path / "lqr-episode-0.mp4",
                     "pretrained:quarter_active": tmp_path / "pretrained_quarter_active-episode-0.mp4"}
    n = expected_frames(SHORT["episode_duration"], control_period(**SHORT))  # to the episode's time limit
    for path in paths.values():
        meta, frames = decode(path)
        assert frames.shape == (n, HEIGHT, WIDTH, 3)
        assert_moves(frames)


def test_the_recorded_episode_is_evaluations_episode_0():
    opts = {"road_class": "C", "speed": 20.0}
    ev = evaluate(QC, ["skyhook"], episodes=2, seed=4, road_class="C", speed=20.0, env_kwargs=SHORT, progress=False)
    env = gym.make(QC, render_mode="rgb_array", **SHORT)
    venv = gym.make_vec(QC, num_envs=1, vectorization_mode="vector_entry_point", **SHORT)
    steps, ret = run_episode(env, Skyhook(venv), 4, opts)
    env.close()
    assert steps == round(SHORT["episode_duration"] / control_period(**SHORT))
    assert ret == pytest.approx(ev.results["skyhook"].returns[0], rel=1e-9)
    assert ret != pytest.approx(ev.results["skyhook"].returns[1], rel=1e-3)  # not any episode


@pytest.mark.parametrize("value", ["0", "-1", "soon", "nan"])
def test_bad_video_seconds_is_an_argparse_error_naming_the_flag(value, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["evaluate", "--video", str(tmp_path), "--video-seconds", value])
    assert exc.value.code == 2
    assert "--video-seconds" in capsys.readouterr().err


@pytest.mark.parametrize("seconds", [0, -0.5, float("inf"), True])
def test_bad_seconds_in_the_api(seconds, tmp_path):
    with pytest.raises(TypeError if seconds is True else ValueError, match="--video-seconds"):
        record_videos(QC, ["passive"], tmp_path, seconds=seconds, env_kwargs=SHORT)


def test_video_dir_that_is_a_file_fails_before_the_evaluation(tmp_path, capsys):
    target = tmp_path / "taken.mp4"
    target.write_text("not a folder")
    out = tmp_path / "out"
    assert main(["evaluate", "--episodes", "1", "--out", str(out), "--no-progress", "--video", str(target)]) == 2
    err = capsys.readouterr().err
    assert "--video" in err and "not a folder" in err and str(target) in err
    assert not out.exists()  # nothing was evaluated
    with pytest.raises(ValueError, match="--video.*not a folder"):
        record_videos(QC, ["passive"], target, env_kwargs=SHORT)


def test_video_seconds_without_video(tmp_path, capsys):
    assert main(["evaluate", "--out", str(tmp_path / "out"), "--video-seconds", "2"]) == 2
    err = capsys.readouterr().err
    assert "--video-seconds" in err and "--video DIR" in err


def test_missing_moviepy_names_the_flag_and_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "moviepy", None)  # makes `import moviepy` raise ImportError
    out = tmp_path / "out"
    assert main(["evaluate", "--out", str(out), "--no-progress", "--video", str(tmp_path / "v")]) == 2
    err = capsys.readouterr().err
    assert "--video" in err and 'pip install "suspension-env[video]"' in err
    assert not out.exists()
    with pytest.raises(MissingExtra, match="suspension-env\\[video\\]"):
        record_videos(QC, ["passive"], tmp_path / "v", env_kwargs=SHORT)
