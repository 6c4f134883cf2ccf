"""Ray beyond the embedded default (each test starts Ray nodes with ``ray start``, as docs/ray_cluster.md does;
about 2 minutes each; the first is marked extended): a ``ray start`` cluster on the machine does not capture the
default embedded mode, ``--address`` joins it, and a sweep over two nodes (head 127.0.0.1, worker 127.0.0.2,
token authentication on) survives the death of the worker node: its trial is retried from its checkpoint on the
head, and no finished trial is lost.

Each node runs ``ray start --block`` in a process group of its own, on free ports and a temporary RAY_TMPDIR,
so nothing here meets another Ray on the machine; the nodes are stopped by their process ids, never by
``ray stop`` (which would stop every Ray on the machine).
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml
from suspension_env.agents.ray_session import STATE_DUMP_INTERVAL_MS

from tests.support import wait_for

ROOT = Path(__file__).resolve().parents[2]
RAY = Path(sys.executable).with_name("ray")
ENV = {"episode_duration": 0.5, "warmup": 0.1}
BASE = {
    "env_id": "suspension_env/QuarterCar-v0", "env": ENV, "algorithm": "PPO",
    "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 1}, "net_arch": [8], "num_envs": 4,
    "timesteps": 1536, "checkpoint_frequency": 128,
    "eval": {"frequency": 128, "episodes": 2, "seed": 50, "final_policies": ["passive"], "final_episodes": 2,
             "final_seed": 900},
}
RLLIB = {**BASE, "algorithm": "rllib_ppo", "timesteps": 64, "checkpoint_frequency": 64, "num_env_runners": 0,
         "normalize": {"observation": False, "reward": False}, "eval": {**BASE["eval"], "frequency": 64}}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def node_ports() -> list[str]:
    """Ports of one node's own services (the defaults would clash between two nodes on one machine)."""
    return ["--dashboard-agent-listen-port", str(free_port()), "--dashboard-agent-grpc-port", str(free_port()),
            "--runtime-env-agent-port", str(free_port()), "--metrics-export-port", str(free_port())]


def descendants(pid: int) -> list[int]:
    """The process ids below ``pid`` (from /proc: their parent ids)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            parent = int(stat.read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(parent, []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def process_name(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return ""


@contextlib.contextmanager
def ray_node(args: list[str], env: dict[str, str], log: Path) -> Iterator[subprocess.Popen]:
    """``ray start ARGS --block`` until the node has started; stopped (SIGTERM, then SIGKILL of what is left,
    by pid) on exit."""
    with open(log, "w") as fh:
        proc = subprocess.Popen([str(RAY), "start", *args, "--block", "--disable-usage-stats"], env=env, stdout=fh,
                                stderr=subprocess.STDOUT, start_new_session=True)
        family: list[int] = []
        try:
            wait_for(lambda: "Ray runtime started" in log.read_text() or proc.poll() is not None, timeout=600)
            assert proc.poll() is None, log.read_text()[-3000:]
            family = descendants(proc.pid)
            yield proc
        finally:
            family = sorted(set(family) | set(descendants(proc.pid)))
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                with contextlib.suppress(subprocess.TimeoutExpired):
                    proc.wait(timeout=120)
            for pid in [proc.pid, *family]:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(timeout=60)


@pytest.fixture(scope="module")
def head(tmp_path_factory) -> Iterator[dict]:
    """A head node on 127.0.0.1 (1 CPU, token authentication), started as docs/ray_cluster.md says."""
    tmp = tmp_path_factory.mktemp("ray")
    ray_tmp = tempfile.mkdtemp(prefix="rt", dir="/tmp")  # short: Ray's socket paths live under it
    env = {**os.environ, "RAY_AUTH_TOKEN": secrets.token_hex(32), "RAY_TMPDIR": ray_tmp,
           "RAY_event_stats": "0", "RAY_event_stats_print_interval_ms": str(STATE_DUMP_INTERVAL_MS),
           "RAY_GRACEFUL_SHUTDOWN_DRAIN_TIMEOUT_S": "0", "RAY_worker_niceness": "0"}
    env.pop("RAY_ADDRESS", None)
    port = free_port()
    args = ["--head", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=1", "--include-dashboard=false",
            f"--dashboard-port={free_port()}", f"--ray-client-server-port={free_port()}", "--min-worker-port=22000",
            "--max-worker-port=22999", *node_ports()]
    try:
        with ray_node(args, env, tmp / "head.log"):
            # the address `ray start` records (and prints): the GCS's, on the machine's own IP address
            address = (Path(ray_tmp) / "ray" / "ray_current_cluster").read_text().strip()
            assert address.endswith(f":{port}"), address
            yield {"env": env, "address": address, "tmp": tmp}
    finally:
        shutil.rmtree(ray_tmp, ignore_errors=True)


def run(args: list[str], env: dict[str, str], timeout: float = 900) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.mark.extended  # 100-160 s: make test-extended (make test keeps its 20-minute budget with the two-node sweep below)
def test_a_ray_start_cluster_on_the_machine_leaves_the_default_embedded_and_address_joins_it(head, tmp_path):
    """With a `ray start` cluster recorded on this machine (what a bare ray.init() would join), the default
    starts a Ray of its own (it passes num_cpus, which joining refuses) and --address joins the cluster."""
    env = head["env"]
    config = tmp_path / "rllib.yaml"
    config.write_text(yaml.safe_dump(RLLIB))
    own = run(["train.py", "--config", str(config), "--run-dir", str(tmp_path / "own"), "--no-progress",
               "--no-evaluation"], env)
    assert own.returncode == 0, own.stderr[-3000:]
    assert "Started a local Ray instance" in own.stderr
    joined = run(["train.py", "--config", str(config), "--run-dir", str(tmp_path / "joined"), "--no-progress",
                  "--no-evaluation", "--address", head["address"]], env)
    assert joined.returncode == 0, joined.stderr[-3000:]
    assert f"Connecting to existing Ray cluster at address: {head['address']}" in joined.stderr
    for name in ("own", "joined"):
        assert json.loads((tmp_path / name / "status.json").read_text())["status"] == "completed"
    base = tmp_path / "base.yaml"
    base.write_text(yaml.safe_dump({**BASE, "timesteps": 128}))
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump({"base": str(base), "search_space": {"seed": {"grid": [0]}}}))
    embedded = run(["-m", "suspension_env.agents.sweep_cli", "--config", str(sweep), "--out", str(tmp_path / "sweep"),
                    "--num-cpus", "1"], env)
    assert embedded.returncode == 0, embedded.stdout[-2000:] + embedded.stderr[-3000:]
    assert json.loads((tmp_path / "sweep" / "results.json").read_text())["trials"][0]["status"] == "completed"


def test_a_sweep_over_two_nodes_survives_the_worker_node_dying(head, tmp_path):
    """Four trials, one per node at a time. Once a trial has finished and one is training on the worker node
    (127.0.0.2), the worker's raylet is killed (SIGKILL: the node dies); its trial is retried from its own
    checkpoint on the head, every trial completes, and the finished ones are not run again."""
    env = head["env"]
    args = [f"--address={head['address']}", "--node-ip-address=127.0.0.2", "--num-cpus=1",
            "--min-worker-port=23000", "--max-worker-port=23999", *node_ports()]
    base = tmp_path / "base.yaml"
    base.write_text(yaml.safe_dump(BASE))
    config = tmp_path / "sweep.yaml"
    config.write_text(yaml.safe_dump({
        "base": str(base), "search_space": {"hyperparameters.learning_rate": {"loguniform": [1e-4, 1e-3]}},
        "num_samples": 4, "max_concurrent": 2, "cpus_per_trial": 1, "max_failures": 2}))
    out = tmp_path / "out"
    with ray_node(args, env, tmp_path / "worker.log") as worker:
        proc = subprocess.Popen([sys.executable, "-m", "suspension_env.agents.sweep_cli", "--config", str(config),
                                 "--out", str(out),
                                 "--address", head["address"]], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        try:
            def on_worker() -> str | None:
                """A trial training on the worker node, past its first checkpoint."""
                node = set(descendants(worker.pid))
                for pid_file in out.glob("runs/*.pid"):
                    run_dir = pid_file.with_suffix("")
                    if (int(pid_file.read_text() or 0) in node and not (run_dir / "status.json").exists()
                            and list(run_dir.glob("checkpoints/model_*.zip"))):
                        return pid_file.stem
                return None

            def finished() -> list[Path]:
                return [p.parent for p in out.glob("runs/*/status.json")
                        if json.loads(p.read_text())["status"] == "completed"]

            wait_for(lambda: finished() and on_worker(), timeout=1800)
            killed = on_worker()
            done = finished()
            stamps = {p.name: ((p / "status.json").stat().st_mtime_ns, (p / "command.txt").read_text()) for p in done}
            (raylet,) = [pid for pid in descendants(worker.pid) if process_name(pid) == "raylet"]
            os.kill(raylet, signal.SIGKILL)
            worker.wait(timeout=120)  # `ray start --block` stops the node's other processes
            log, _ = proc.communicate(timeout=1800)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert proc.returncode == 0, log[-4000:]
    trials = {t["trial_id"]: t for t in json.loads((out / "results.json").read_text())["trials"]}
    assert len(trials) == 4 and all(t["status"] == "completed" and t["timesteps"] >= 1536 for t in trials.values())
    resumes = json.loads((out / "runs" / killed / "resumes.json").read_text())
    assert resumes[0]["timesteps"] > 0 and resumes[0]["verified"]  # retried from its checkpoint, not restarted
    with np.load(out / "runs" / killed / "best" / "evaluations.npz") as d:
        assert d["timesteps"].tolist() == list(range(128, 1537, 128))
    for p in done:  # finished before the node died: not run again
        assert ((p / "status.json").stat().st_mtime_ns, (p / "command.txt").read_text()) == stamps[p.name]
    assert "[state-dump]" not in log  # RAY_event_stats=0 on the nodes (docs/ray_cluster.md)
