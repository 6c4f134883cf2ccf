"""What the shipped active policies command when the road is flat: do they come to rest, as the LQR does?

Each policy drives its task's car (the task's env config, the observation the policy was trained with) over a
road that is flat but for a 0.5 mm half-sine bump 1 m ahead (an events road: no random road, no event course).
After the bump has passed and 2 s have gone by, a linear feedback such as the LQR commands nothing: a flat road
gives it no input. Printed per policy, over the control steps from 2 s to 5 s, in action units (1 = the
actuator's full force): the RMS command, the mean change from one 10 ms step to the next, and the largest
command. A policy whose
command stays away from zero with large step-to-step changes oscillates by itself (a limit cycle of the closed
loop at the control rate), which the task's return prices only through the effort term.

Run: ``.venv/bin/python benchmarks/rest_command.py [--cars 2] [--markdown]`` (about a minute).
"""

from __future__ import annotations

import argparse
from typing import Any

import gymnasium as gym
import numpy as np

import suspension_env  # noqa: F401  (registers the env ids)
from suspension_env.evaluation.policies import make_policy, observation_for
from suspension_env.tasks import get_task
from suspension_env.tasks.references import made_config

#: policy -> task: the shipped active policies of the class C tasks (every training seed), and references
POLICIES: tuple[tuple[str, str], ...] = (
    ("pretrained:quarter_active", "quarter_class_c-v1"),
    *((f"pretrained:quarter_active_state{s}", "quarter_class_c-v1") for s in ("", "_seed1", "_seed2")),
    ("lqr", "quarter_class_c-v1"),
    *((f"pretrained:half_active{s}", "half_class_c-v1") for s in ("", "_seed1", "_seed2")),
    *((f"pretrained:half_class_c_wheelbase{s}", "half_class_c-v1") for s in ("", "_seed1", "_seed2")),
    ("lqr", "half_class_c-v1"), ("lqr_wheelbase", "half_class_c-v1"),
    *((f"pretrained:full_active{s}", "full_class_c-v1") for s in ("", "_seed1", "_seed2")),
    *((f"pretrained:full_class_c_wheelbase{s}", "full_class_c-v1") for s in ("", "_seed1", "_seed2")),
    ("lqr", "full_class_c-v1"), ("lqr_wheelbase", "full_class_c-v1"),
    # the amortised MPCs of the tasks where constraints bind, and their teacher
    *((f"pretrained:quarter_severe_dagger{s}", "quarter_severe-v1") for s in ("", "_seed1", "_seed2")),
    ("mpc_rt", "quarter_severe-v1"), ("lqr", "quarter_severe-v1"),
    *((f"pretrained:quarter_course_dagger{s}", "quarter_course-v1") for s in ("", "_seed1", "_seed2")),
    ("mpc_rt", "quarter_course-v1"), ("lqr", "quarter_course-v1"),
)
FLAT = {"kind": "events", "tracks": None,
        "events": [{"type": "half_sine_bump", "height": 0.0005, "length": 1.0, "start": 1.0}]}
STEPS, FROM = 500, 200  # control steps of 10 ms: 5 s, measured from 2 s


def rest(spec: str, task_id: str, cars: int) -> dict[str, Any]:
    """The policy's commands on the flat road, from 2 s to 5 s (``cars`` cars, seeds 10000..; not held out)."""
    task = get_task(task_id)
    config = made_config(task.env_id, {"config": task.env_config})
    obs_override = observation_for(spec, config.observation, None, config.control_period)
    extra: dict[str, Any] = {"observation": obs_override} if obs_override is not None else {}
    env = gym.make_vec(task.env_id, num_envs=cars, vectorization_mode="vector_entry_point",
                       config=task.env_config, road=FLAT, **extra)
    policy = make_policy(spec, env, task=task)
    obs, _ = env.reset(seed=10_000)
    commands = []
    state = None
    starts = np.ones(cars, dtype=bool)
    for k in range(STEPS):
        action, state = policy.predict(obs, state=state, episode_start=starts, deterministic=True)
        starts = np.zeros(cars, dtype=bool)
        obs, _, _, _, _ = env.step(action)
        if k >= FROM:
            commands.append(np.asarray(action, dtype=np.float64).reshape(cars, -1))
    env.close()
    u = np.array(commands)  # (steps, cars, corners)
    return {"rms": float(np.sqrt(np.mean(u ** 2))), "step": float(np.mean(np.abs(np.diff(u, axis=0)))),
            "max": float(np.max(np.abs(u)))}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cars", type=int, default=2, help="cars per policy (seeds 10000..; default 2)")
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    p.add_argument("--out", metavar="FILE", help="also write the Markdown table to FILE, with the command and the date "
                                                 "(docs/measured/rest_command.md, which docs/benchmark.md includes)")
    args = p.parse_args(argv)
    if args.cars < 1:
        p.error(f"--cars must be >= 1, got {args.cars}")
    rows = [(task, spec, rest(spec, task, args.cars)) for spec, task in POLICIES]
    head = ("task", "policy", "RMS command", "mean step-to-step change (absolute)", "largest command (absolute)")
    table = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    table += [f"| {task} | {spec} | {r['rms']:.3f} | {r['step']:.3f} | {r['max']:.3f} |" for task, spec, r in rows]
    if args.out:
        import sys
        import time

        command = " ".join(["benchmarks/rest_command.py", *(argv if argv is not None else sys.argv[1:])])
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(f"`{command}`, {time.strftime('%Y-%m-%d')}; {args.cars} cars each, the control steps from 2 s to "
                     "5 s, in action units (1 = the actuator's full force)\n\n" + "\n".join(table) + "\n")
    if args.markdown:
        print("\n".join(table))
    else:
        print(f"{head[0]:<20s} {head[1]:<42s} {'rms':>7s} {'|du|':>7s} {'max':>7s}")
        for task, spec, r in rows:
            print(f"{task:<20s} {spec:<42s} {r['rms']:7.3f} {r['step']:7.3f} {r['max']:7.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
