"""Time to a trained policy: the wall clock from ``train.py``'s start to the first checkpoint whose held-out
return reaches a target, before and after, side by side in one run.

Cases (issue 25):

- **(a)** ``quarter_active``: PPO until the held-out return (``quarter_class_c-v1``: 32 episodes from seed
  9 000 000) of the shipped ``quarter_active`` policy (SB3's PPO, ``configs/train/quarter_active.yaml``, 1 M
  steps). **before** is that config, SB3's PPO on 16 cars; **after** is ``configs/train/quarter_active_fast.yaml``
  (:class:`suspension_env.agents.fast_ppo.FastPPO`: the batched rollout on 64 cars, its settings in the config's header);
  beside it, the batched ARS of ``configs/train/quarter_active_ars.yaml`` (a linear policy on the same
  sensors, a residual on passive, 32 cars: :mod:`suspension_env.agents.batched_ars`). All are configs of this tree
  (SB3's PPO path is today's trainer, unchanged).
- **(b)** ``quarter_severe``: ``configs/train/quarter_severe_ars.yaml`` (ARS, a linear residual on the textbook
  LQR) until the held-out return (``quarter_severe-v1``: 32 episodes from seed 9 003 000) of the policy the
  before tree ships as ``quarter_severe`` (trained so, 1.02 M steps).
  **before** is ``--before REV`` (default ``bd681ee``, the last commit with sb3-contrib's one-candidate-at-a-time
  evaluation and ``num_envs: 1``), checked out in a temporary ``git worktree``; **after** is this tree (the
  batched evaluator, ``num_envs: 32``), on its config without ``policy_base_kwargs`` (this tree's config puts the
  residual on the tuned LQR, which starts above the target: the same task as before is the textbook base).

- **(c)** the 12-trial sweep ``configs/sweeps/quarter_active_ppo.yaml`` (``suspension-env sweep``, an embedded
  Ray on the 2 cores, 2 trials at a time), from the command's start to its ``best.yaml``. **before** is
  ``--before-sweep REV`` (default ``84d4f15``, the last commit whose sweep trained SB3's PPO on 16 cars, 491 520
  steps a trial, a Ray actor per trial) in a ``git worktree``; **after** is this tree (FastPPO trials of 393 216
  steps, Ray's actors reused from trial to trial). Beside the time: the steps the trials trained and the best
  configuration with its mean return over the 3 seeds on the evaluation episodes (the sweep's own metric: what
  each sweep found).

**Choosing the after config** (``--variants FILE``, a case whose before and after are this tree's: (a)): a JSON
mapping of variant names to config keys merged over the case's after config (a section such as
``hyperparameters`` key by key), each trained for ``--variant-steps`` with no periodic evaluation, the variants
alternating seed by seed; the time and steps to the target are read off the checkpoints on the **evaluation**
episodes (``EVAL_EPISODES`` from seed ``EVAL_SEED``, the configs' ``eval.seed``, outside every task's held-out
block), the target being the shipped model's return on those same episodes. Beside each run: its process's CPU
seconds (on a loaded machine the steps to the target times the CPU per step say more than the wall clock).

The runs of a case alternate, before then after, seed by seed, so that a change of the machine's load hits
both; the load average is printed beside every run, and with several seeds the table ends with the medians.
Every run is ``train.py --config C --seed S --run-dir R --no-progress --no-evaluation`` in its own process
(``cwd`` and ``PYTHONPATH`` the run's tree), started one after another, never two at once. Each run
checkpoints as its config says ((a) every 40 960 steps before, 32 768 after; (b) every 16 384 steps, at most
once per ARS iteration); a checkpoint's time is its ``.zip``'s modification time minus the launch of the
process (so imports, env and model construction and the periodic evaluations of the run are in it). A run
stops at ``--budget`` seconds (SIGINT: it checkpoints once more and exits) or at the config's timesteps.
Afterwards this process evaluates the checkpoints in order, each on the same held-out episodes as the target
(``suspension_env.evaluation.evaluate``), until one reaches the target. Held-out episodes only measure here:
nothing is selected, tuned or trained on them.

Run: ``.venv/bin/python benchmarks/time_to_policy.py --cases a,b [--out FILE]`` (``--cases c --out FILE`` for the
sweep, about 6 minutes) (``--out``: the table also written to
FILE, as docs/measured/time_to_policy_a.md, which docs/performance.md includes; about 20 minutes on 2 cores with the
defaults: (b)'s before run takes most of its 600 s budget, (a)'s about 150 s). The variants tried for (a)'s
after config: ``--cases a --variants benchmarks/time_to_policy_variants.json`` (about 15 minutes at load 3; 40 at
load 8).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from training_speed import _git, resolve_revision, worktrees  # noqa: E402  (benchmarks/ is a folder of scripts)

ROOT = Path(__file__).resolve().parents[1]
#: the episodes --variants selects on: the configs' evaluation seeds (eval.seed), outside every held-out block
EVAL_SEED, EVAL_EPISODES = 10_000, 16


@dataclass(frozen=True)
class Case:
    """What a case trains before and after, and the target."""

    task: str  #: the task whose held-out episodes measure
    target: str  #: the before tree's shipped model whose held-out return is the target
    before: str  #: the before run's training config
    after: str  #: the after run's training config
    drop: tuple[str, ...] = ()  #: config keys the after run drops, to train what the before run trains
    before_tree: bool = True  #: the before run is ``--before REV``'s tree (False: this tree, a config of its own)
    others: tuple[str, ...] = ()  #: more after configs of this tree, each run and reported beside ``after``


CASES = {"a": Case("quarter_class_c-v1", "suspension_env/pretrained/quarter_active.zip", "quarter_active",
                   "quarter_active_ars", before_tree=False, others=("quarter_active_fast",)),
         "b": Case("quarter_severe-v1", "suspension_env/pretrained/quarter_severe.zip", "quarter_severe_ars",
                   "quarter_severe_ars", ("policy_base_kwargs",))}


#: (c): the sweep config both trees run
SWEEP = "quarter_active_ppo"


def run_sweep(tree: Path, out: Path, budget: float) -> dict:
    """``suspension-env sweep --config SWEEP --out out`` in ``tree`` (its own code, ``PYTHONPATH``); the seconds
    from launch to ``best.yaml``, the trials' steps and the best configuration, from its files."""
    import csv

    load = os.getloadavg()[0]
    run = run_in_tree(tree, ["-m", "suspension_env.cli", "sweep", "--config", SWEEP, "--out", str(out)], budget)
    t0, wall = run["t0"], run["wall"]
    best = out / "best.yaml"
    if run["rc"] != 0 or not best.is_file():
        print(run["tail"], file=sys.stderr)
        raise SystemExit(f"the sweep in {tree} failed (exit {run['rc']}) or wrote no best.yaml")
    with (out / "results.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    summary = (out / "summary.txt").read_text().splitlines()
    top = next(line for line in summary if line.strip().startswith("1."))
    return {"seconds": best.stat().st_mtime - t0, "wall": wall, "trials": len(rows),
            "steps": sum(int(r["timesteps"]) for r in rows), "best": " ".join(top.split()[1:]),
            "load": (load + os.getloadavg()[0]) / 2}


def sweep_case(before_rev: str, budget: float) -> list[str]:
    """(c): the sweep before (``before_rev``'s tree) then after (this tree); prints and returns the table."""
    print(f"(c) the sweep {SWEEP}: before {before_rev}, after this tree; to best.yaml", flush=True)
    results = {}
    with worktrees({"before": before_rev}) as (_, made), tempfile.TemporaryDirectory() as tmp:
        for label, tree in (("before", made["before"]), ("after", ROOT)):
            results[label] = run_sweep(tree, Path(tmp) / label, budget)
            r = results[label]
            print(f"  {label}: best.yaml after {r['seconds']:.0f} s ({r['trials']} trials, {r['steps']} steps); "
                  f"best {r['best']}; load average {r['load']:.1f}", flush=True)
    b, a = results["before"], results["after"]
    return ["| case | before: s to best.yaml | after | before / after | trials | steps trained, before | after "
            "| best configuration, before (mean return over 3 seeds, evaluation episodes) | after | load average |",
            "|---|---|---|---|---|---|---|---|---|---|",
            f"| (c) | {b['seconds']:.0f} | {a['seconds']:.0f} | {b['seconds'] / a['seconds']:.1f}x | {b['trials']} / "
            f"{a['trials']} | {b['steps']} | {a['steps']} | {b['best']} | {a['best']} | {b['load']:.1f} / "
            f"{a['load']:.1f} |"]


def config_file(tree: Path, config: str, drop: tuple[str, ...], folder: Path) -> str:
    """The config the run in ``tree`` trains: its own ``config`` file, less the keys ``drop`` (a copy in
    ``folder``), or the name itself when nothing is dropped."""
    import yaml

    path = tree / "configs" / "train" / f"{config}.yaml"
    data = yaml.safe_load(path.read_text())
    if not any(k in data for k in drop):
        return config
    out = folder / f"{config}-{tree.name}.yaml"
    out.write_text(yaml.safe_dump({k: v for k, v in data.items() if k not in drop}, sort_keys=False))
    return str(out)


def run_in_tree(tree: Path, args: list[str], budget: float) -> dict:
    """``python ARGS`` in ``tree`` (``cwd`` and ``PYTHONPATH`` the tree: its own code), stopped by SIGINT after
    ``budget`` seconds (it checkpoints and exits); returns its launch time, wall time, exit code and output's tail."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    t0 = time.time()
    proc = subprocess.Popen([sys.executable, *args], cwd=tree, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        out, _ = proc.communicate(timeout=budget)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=600)
    return {"t0": t0, "wall": time.time() - t0, "rc": proc.returncode, "tail": out[-3000:]}


def run_training(tree: Path, config: str, seed: int, run_dir: Path, budget: float) -> dict:
    """One ``train.py`` run in ``tree`` (:func:`run_in_tree`)."""
    return run_in_tree(tree, [str(tree / "train.py"), "--config", config, "--seed", str(seed), "--run-dir",
                              str(run_dir), "--no-progress", "--no-evaluation"], budget)


def children_cpu() -> float:
    """CPU seconds (user + system) of this process's waited-for children so far."""
    usage = os.times()
    return usage.children_user + usage.children_system


def checkpoints(run_dir: Path, t0: float) -> list[tuple[int, float, Path]]:
    """(timesteps, seconds since launch, path) of every checkpoint in the run's manifest, by timesteps."""
    manifest = json.loads((run_dir / "checkpoints" / "manifest.json").read_text())
    out = []
    for stem, record in manifest.items():
        path = run_dir / "checkpoints" / f"{stem}.zip"
        out.append((int(record["timesteps"]), path.stat().st_mtime - t0, path))
    return sorted(out)


def heldout_returns(task_id: str, policies: list[str], episodes: tuple[int, int] | None = None) -> dict[str, float]:
    """Mean held-out return of each policy on the task's episodes (one evaluation, the same episodes);
    ``episodes``: (first seed, count) instead of the held-out block (the evaluation episodes of --variants)."""
    from suspension_env.evaluation import evaluate
    from suspension_env.tasks import get_task

    task = get_task(task_id)
    seed, count = episodes if episodes is not None else (task.heldout_seed, task.episodes)
    ev = evaluate(task.env_id, policies, episodes=count, seed=seed, env_kwargs={"config": task.env_config},
                  progress=False)
    rolled = list(ev.results.values())[-len(policies):]  # after passive, in order (labelled by file stem)
    return {name: float(statistics.fmean(res.returns)) for name, res in zip(policies, rolled, strict=True)}


def first_reaching(task_id: str, points: list[tuple[int, float, Path]], target: float, chunk: int = 4,
                   episodes: tuple[int, int] | None = None) -> dict:
    """The first checkpoint (in timesteps) whose held-out return (or return on ``episodes``) reaches ``target``,
    and the best seen; the checkpoints evaluated ``chunk`` at a time, in order (one evaluation call each)."""
    best: tuple[float, int | None] = (-float("inf"), None)
    for start in range(0, len(points), chunk):
        part = points[start:start + chunk]
        returns = heldout_returns(task_id, [str(path) for _, _, path in part], episodes)
        for steps, seconds, path in part:
            ret = returns[str(path)]
            if ret > best[0]:
                best = (ret, steps)
            if ret >= target:
                return {"steps": steps, "seconds": seconds, "return": ret, "best": best}
    return {"steps": None, "seconds": None, "return": None, "best": best}


def seconds(row: dict) -> str:
    """The seconds to target of a result row, or "> wall" when the run did not reach it."""
    return f"{row['seconds']:.0f}" if row["seconds"] is not None else f"> {row['wall']:.0f}"


def one_run(case: str, label: str, seed: int, tree: Path, config: str, target: float, tmp: Path,
            budget: float) -> dict:
    """One training run of a case and the first of its checkpoints that reaches the target (a result row)."""
    c = CASES[case]
    run_dir = tmp / f"{case}-{label}-{Path(config).stem}-{seed}"
    load = os.getloadavg()[0]
    run = run_training(tree, config_file(tree, config, c.drop if label == "after" else (), tmp), seed, run_dir,
                       budget)
    if run["rc"] not in (0, 130):
        print(run["tail"], file=sys.stderr)
        raise SystemExit(f"{label} run of {config} failed (exit {run['rc']})")
    points = checkpoints(run_dir, run["t0"])
    hit = first_reaching(c.task, points, target)
    row = {"case": case, "variant": label, "config": config, "seed": seed, **hit, "wall": run["wall"],
           "steps_per_s": points[-1][0] / max(points[-1][1], 1e-9) if points else 0.0,
           "load": (load + os.getloadavg()[0]) / 2}
    reached = (f"reached at {hit['steps']} steps, {hit['seconds']:.0f} s ({hit['return']:.1f})"
               if hit["steps"] is not None else
               f"not reached in {run['wall']:.0f} s (best {hit['best'][0]:.1f} at {hit['best'][1]})")
    print(f"  seed {seed} {label:6s} ({config}): {reached}; {row['steps_per_s']:.0f} steps/s; load average "
          f"{row['load']:.1f}", flush=True)
    return row


def median_row(rows: list[dict]) -> dict:
    """The medians of a variant's runs: seconds and steps to target, steps/s and load. When a run did not reach
    the target the seconds are the lower median with such a run counted as its wall time (shown "> wall" when
    the median is one)."""
    out = {**rows[0], "steps_per_s": statistics.median(r["steps_per_s"] for r in rows),
           "load": statistics.median(r["load"] for r in rows)}
    if all(r["seconds"] is not None for r in rows):
        return {**out, "seconds": statistics.median(r["seconds"] for r in rows),
                "steps": round(statistics.median(r["steps"] for r in rows))}
    ranked = sorted(rows, key=lambda r: r["seconds"] if r["seconds"] is not None else r["wall"])
    mid = ranked[(len(ranked) - 1) // 2]  # the lower median: one of the runs
    return {**out, "seconds": mid["seconds"], "steps": mid["steps"], "wall": mid["wall"]}


def variant_config(tree: Path, config: str, overrides: dict, steps: int, folder: Path, name: str) -> str:
    """The after config with a variant's keys merged over it (a mapping key by key), ``timesteps: steps`` and no
    periodic evaluation (the selection reads the checkpoints), written into ``folder``."""
    import yaml

    data = yaml.safe_load((tree / "configs" / "train" / f"{config}.yaml").read_text())
    for key, value in overrides.items():
        data[key] = {**data[key], **value} if isinstance(value, dict) and isinstance(data.get(key), dict) else value
    data["timesteps"] = steps
    data["eval"] = {**data.get("eval", {}), "frequency": 10**9}
    out = folder / f"variant-{name}.yaml"
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(out)


def run_variants(case: str, variants: dict[str, dict], seeds: list[int], timesteps: int, budget: float,
                 tmp: Path) -> None:
    """Each variant of the case's after config on each seed (alternating), timed to the before tree's shipped
    model's return on the evaluation episodes; prints a row per run and the table."""
    c = CASES[case]
    episodes = (EVAL_SEED, EVAL_EPISODES)
    target_policy = str(ROOT / c.target)
    target = heldout_returns(c.task, [target_policy], episodes)[target_policy]
    print(f"({case}) variants of {c.after}: target {target:.1f} (the return of {c.target} on the evaluation "
          f"episodes {EVAL_SEED}.. x {EVAL_EPISODES}; not held out)", flush=True)
    rows = []
    for seed in seeds:
        for name, overrides in variants.items():
            config = variant_config(ROOT, c.after, overrides, timesteps, tmp, name)
            load, cpu = os.getloadavg()[0], children_cpu()
            run = run_training(ROOT, config, seed, tmp / f"variant-{name}-{seed}", budget)
            cpu = children_cpu() - cpu
            if run["rc"] not in (0, 130):
                print(run["tail"], file=sys.stderr)
                raise SystemExit(f"variant {name} failed (exit {run['rc']})")
            points = checkpoints(tmp / f"variant-{name}-{seed}", run["t0"])
            hit = first_reaching(c.task, points, target, episodes=episodes)
            row = {"name": name, "seed": seed, **hit, "wall": run["wall"], "cpu": cpu,
                   "cpu_per_step": cpu / max(points[-1][0], 1) if points else 0.0,
                   "load": (load + os.getloadavg()[0]) / 2}
            rows.append(row)
            print(f"  seed {seed} {name}: {seconds(row)} s, {steps_of(row)} steps to target (best "
                  f"{hit['best'][0]:.1f} at {hit['best'][1]}); {cpu:.0f} CPU s in {run['wall']:.0f} s; "
                  f"{row['cpu_per_step'] * 1e6:.0f} CPU us a step; load average {row['load']:.1f}", flush=True)
    print("\n| variant | seed | s to target | steps to target | best return (steps) | CPU s of the run | CPU us a step "
          "| load average |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r['seed']} | {seconds(r)} | {steps_of(r)} | {r['best'][0]:.1f} ({r['best'][1]}) | "
              f"{r['cpu']:.0f} | {r['cpu_per_step'] * 1e6:.0f} | {r['load']:.1f} |")


def steps_of(row: dict) -> str:
    return str(row["steps"]) if row["steps"] is not None else "-"


def steps(row: dict) -> str:
    return str(row["steps"]) if row["steps"] is not None else "-"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default="a,b", help=f"cases to run, of {sorted(CASES)} (default a,b)")
    p.add_argument("--seeds", default="0", help="training seeds, comma separated (default 0)")
    p.add_argument("--before", default="bd681ee", help="the commit of the 'before' trainer of (b) (default bd681ee)")
    p.add_argument("--before-sweep", default="84d4f15", help="the commit of the 'before' sweep of (c) (default "
                                                              "84d4f15)")
    p.add_argument("--budget", type=float, default=600.0, help="wall seconds per run before SIGINT (default 600)")
    p.add_argument("--variants", help="a JSON file of variants of the case's after config to choose among on the "
                                      "evaluation episodes (see the module docstring); one case")
    p.add_argument("--variant-steps", type=int, default=786_432, help="timesteps of each variant run (default 786432)")
    p.add_argument("--out", type=Path, metavar="FILE", help="also write the before/after table (Markdown) to FILE, "
                                                            "with the command, the date and the targets")
    args = p.parse_args(argv)
    seeds = [int(s) for s in args.seeds.split(",")]
    if args.variants is not None:
        case = args.cases.strip()
        if case not in CASES or CASES[case].before_tree:
            own = sorted(k for k, c in CASES.items() if not c.before_tree)
            p.error(f"--variants: one case of this tree's configs, {own}, got {args.cases!r}")
        variants = json.loads(Path(args.variants).read_text())
        with tempfile.TemporaryDirectory() as tmp:
            run_variants(case, variants, seeds, args.variant_steps, args.budget, Path(tmp))
        return 0
    cases = [c.strip() for c in args.cases.split(",")]
    unknown = [c for c in cases if c not in (*CASES, "c")]
    if unknown:
        p.error(f"--cases: unknown {unknown}; allowed: {[*sorted(CASES), 'c']}")
    try:  # a revision git does not know, or one without what its case runs, is refused by its flag
        if any(CASES[c].before_tree for c in cases if c in CASES):
            resolve_revision("--before", args.before)
        if "c" in cases:
            commit = resolve_revision("--before-sweep", args.before_sweep)
            sweep_file = f"suspension_env/configs/sweeps/{SWEEP}.yaml"
            if _git("cat-file", "-e", f"{commit}:{sweep_file}", check=False).returncode != 0:
                raise ValueError(f"--before-sweep {args.before_sweep!r}: that revision has no {sweep_file}")
    except ValueError as exc:
        p.error(str(exc))
    sweep_table = sweep_case(args.before_sweep, args.budget) if "c" in cases else []
    cases = [c for c in cases if c != "c"]
    rows = []
    targets: dict[str, float] = {}
    revisions = {"before": args.before} if any(CASES[c].before_tree for c in cases) else {}
    with worktrees(revisions) as (_, made), tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            c = CASES[case]
            before = made["before"] if c.before_tree else ROOT
            target_policy = str(before / c.target)
            target = heldout_returns(c.task, [target_policy])[target_policy]
            targets[case] = target
            print(f"({case}) {c.before} -> {c.after} on {c.task}: target {target:.1f} (the held-out return of the "
                  f"before tree's {c.target})", flush=True)
            for seed in seeds:
                runs = [("before", before, c.before)] + [("after", ROOT, a) for a in (c.after, *c.others)]
                for label, tree, config in runs:
                    rows.append(one_run(case, label, seed, tree, config, target, Path(tmp), args.budget))
    table = ["| case | after | seed | before: s to target | after: s to target | before / after | steps to target "
             "before | after | steps/s before | after | load average |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for case in cases:
        c = CASES[case]
        before_rows = [r for r in rows if (r["case"], r["variant"]) == (case, "before")]
        for after in (c.after, *c.others):
            after_rows = [r for r in rows if (r["case"], r["variant"], r["config"]) == (case, "after", after)]
            lines = [(str(seed), next(r for r in before_rows if r["seed"] == seed),
                      next(r for r in after_rows if r["seed"] == seed)) for seed in seeds]
            if len(seeds) > 1:
                lines.append(("median", median_row(before_rows), median_row(after_rows)))
            for label, b, a in lines:
                ratio = (f"{b['seconds'] / a['seconds']:.1f}x" if b["seconds"] is not None and a["seconds"] is not None
                         else "n/a")
                table.append(f"| ({case}) | {after} | {label} | {seconds(b)} | {seconds(a)} | {ratio} | {steps(b)} | "
                             f"{steps(a)} | {b['steps_per_s']:.0f} | {a['steps_per_s']:.0f} | {b['load']:.1f} / "
                             f"{a['load']:.1f} |")
    if not cases:
        table = []
    if sweep_table:
        table = [*table, *([""] if table else []), *sweep_table]
    print("\n" + "\n".join(table))
    if args.out:
        command = " ".join(["benchmarks/time_to_policy.py", *(argv if argv is not None else sys.argv[1:])])
        head = f"`{command}`, {time.strftime('%Y-%m-%d')}, 2 cores"
        if targets:
            head += ("; targets (the before tree's shipped model's held-out return): "
                     + "; ".join(f"({c}) {v:.1f}" for c, v in targets.items()))
        if sweep_table:
            head += f"; (c): from the start of `suspension-env sweep --config {SWEEP}` to its best.yaml"
        args.out.write_text(head + "\n\n" + "\n".join(table) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
