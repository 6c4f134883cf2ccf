"""The README's results table: the shipped pretrained policies against the baselines on held-out seeds.

Each task is evaluated with the evaluation tool on its own env config (``configs/envs``), every policy
on the same seeded episodes (seeds from ``--seed``, never used in training or its periodic
evaluation), and printed as Markdown: mean and 95 % confidence interval of the weighted RMS
acceleration, the changes against passive, RMS tire load and travel, airborne time and the return.

A task shipped with several training seeds (``<name>``, ``<name>_seed1``, ``<name>_seed2``) has a row per
seed. For the tasks in ``TRAVEL_TARGET`` (issue 11: RMS travel within the LQR's +5 % at equal comfort)
the script also prints, per seed, the weighted acceleration and RMS travel against the LQR's (paired
differences over the episodes, 95 % confidence intervals) and the verdict: the target is met when a_w is
at most ``EQUAL_COMFORT`` (1 %) above the LQR's and RMS travel at most 5 % above it. A policy can also buy
comfort or travel with tire load, so the script gives, beside it, the policy's RMS travel against
:class:`MatchedLQR`: the LQR re-designed on the same episodes until its a_w and its tire load are the
policy's, the least travel a linear state feedback reaches at the policy's own comfort and tire load.

The hard tasks (saturation, bump stops, one-sided contact, a semi-active damper: quarter_severe,
quarter_semi_active, quarter_course), with three training seeds each and the MPC, are in the sibling
script ``benchmarks/hard_tasks.py``.

Run: ``.venv/bin/python benchmarks/pretrained_table.py`` (a few minutes).
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np
import scipy.optimize
import yaml

from suspension_env.controllers import LQR
from suspension_env.evaluation import Evaluation, evaluate, resolve_env, rollout
from suspension_env.evaluation.policies import PRETRAINED_DIR, training_seeds
from suspension_env.evaluation.report import confidence_interval, episode_values

TASKS: tuple[tuple[str, str, tuple[str, ...]], ...] = (
    ("quarter_active", "quarter_class_c", ("passive", "skyhook", "lqr")),
    ("quarter_active_state", "quarter_class_c_state", ("passive", "skyhook", "lqr")),
    ("quarter_active_dagger", "quarter_class_c", ("passive", "skyhook", "lqr")),
    ("quarter_active_state_dagger", "quarter_class_c_state", ("passive", "skyhook", "lqr")),
    ("quarter_preview", "quarter_preview", ("passive", "lqr", "lqr_preview")),
    ("half_active", "half_class_c", ("passive", "skyhook", "lqr", "lqr_wheelbase")),
    ("full_active", "full_class_c", ("passive", "skyhook", "lqr", "lqr_wheelbase")),
)
TRAVEL_TARGET: tuple[str, ...] = ("quarter_active", "quarter_active_dagger", "quarter_active_state",
                                   "quarter_active_state_dagger")
EQUAL_COMFORT = 0.01  # a_w at most 1 % above the LQR's counts as equal comfort
TRAVEL_LIMIT = 0.05  # RMS travel at most 5 % above the LQR's
MATCH_TOL = 1e-3  # the matched LQR's a_w and tire load equal the policy's to 0.1 %


class MatchedLQR:
    """The LQR re-designed (its travel and tire-load weights; comfort weight 1) until its mean a_w and mean RMS
    tire load on the evaluation's episodes equal a policy's: the least RMS travel a linear state feedback
    without preview reaches at that comfort and tire load.

    On the linear car the mean squares every causal policy can reach form a convex set whose lower boundary
    the LQRs of positive weights trace, so a policy's travel against this LQR's is the travel it gives
    away at its own comfort and tire load (a policy below it, beyond the rounding of RMS against mean
    square, would be a bug)."""

    def __init__(self, env: str, episodes: int, seed: int) -> None:
        env_id, kwargs = resolve_env(env, {"observation": {"mode": "state"}})  # what the LQR reads; the same roads
        self.venv = gym.make_vec(env_id, num_envs=min(16, episodes), vectorization_mode="vector_entry_point",
                                 info_signals=True, **kwargs)
        self.episodes, self.seed = episodes, seed
        self.weights = self.venv.unwrapped.config.reward

    def values(self, log_weights: np.ndarray) -> dict[str, np.ndarray]:
        """Per-episode metrics of the LQR with travel and tire-load weights ``exp(log_weights)``."""
        w = {"travel": float(np.exp(log_weights[0])), "tire_load": float(np.exp(log_weights[1]))}
        res = rollout(self.venv, LQR(self.venv, reward=w), self.episodes, seed=self.seed)
        return episode_values(res.metrics, res.returns)

    def match(self, a_w: float, tire_load: float) -> tuple[dict[str, float], dict[str, np.ndarray]]:
        """The weights and per-episode metrics of the LQR with mean a_w ``a_w`` and mean tire load ``tire_load``."""
        def gap(x: np.ndarray) -> np.ndarray:
            v = self.values(x)
            return np.log([v["weighted_rms"].mean() / a_w, v["tire_load"].mean() / tire_load])

        x0 = np.log([self.weights.travel, self.weights.tire_load])
        sol = scipy.optimize.root(gap, x0, method="hybr", options={"xtol": 1e-6})
        if not sol.success or np.max(np.abs(sol.fun)) > MATCH_TOL:
            raise RuntimeError(f"no LQR matches a_w {a_w:.4f} and tire load {tire_load:.4f}: {sol.message} "
                               f"(log gaps {sol.fun})")
        return {"travel": float(np.exp(sol.x[0])), "tire_load": float(np.exp(sol.x[1]))}, self.values(sol.x)

    def close(self) -> None:
        self.venv.close()


def travel_check(ev: Evaluation, policy: str, matched: MatchedLQR) -> str:
    """One line: ``policy``'s a_w and RMS travel against the LQR's (paired over the episodes, relative to the
    LQR's mean) with the verdict of issue 11's target, and its RMS travel against the LQR matched to its own
    a_w and tire load."""
    lqr = episode_values(ev.results["lqr"].metrics, ev.results["lqr"].returns)
    pol = episode_values(ev.results[policy].metrics, ev.results[policy].returns)

    def rel(a: np.ndarray, b: np.ndarray) -> str:
        m, lo, hi = confidence_interval((a - b) / b.mean())
        return f"{100 * m:+.1f} % [{100 * lo:+.1f}, {100 * hi:+.1f}]"

    ok = (pol["weighted_rms"].mean() <= (1 + EQUAL_COMFORT) * lqr["weighted_rms"].mean()
          and pol["rms_travel"].mean() <= (1 + TRAVEL_LIMIT) * lqr["rms_travel"].mean())
    weights, m = matched.match(float(pol["weighted_rms"].mean()), float(pol["tire_load"].mean()))
    return (f"- {policy.removeprefix('pretrained:')}: against the LQR, a_w {rel(pol['weighted_rms'], lqr['weighted_rms'])}, "
            f"RMS travel {rel(pol['rms_travel'], lqr['rms_travel'])}: {'meets' if ok else 'misses'} the target. "
            f"Against the LQR with its own a_w ({pol['weighted_rms'].mean():.3f}) and tire load "
            f"({pol['tire_load'].mean():.4f}) (weights travel {weights['travel']:.1f}, tire load "
            f"{weights['tire_load']:.1f}; RMS travel {1e3 * m['rms_travel'].mean():.2f} mm): RMS travel "
            f"{rel(pol['rms_travel'], m['rms_travel'])}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=32, help="episodes per policy (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=200_000, help="first held-out seed (default: %(default)s)")
    ap.add_argument("--task", action="append", choices=[t for t, *_ in TASKS], help="only these tasks")
    args = ap.parse_args()
    print(f"{args.episodes} episodes per policy, seeds {args.seed}..{args.seed + args.episodes - 1}\n")
    print("| task (env config) | policy | a_w RMS m/s^2 [95 % CI] | a_w vs passive | tire load vs passive | "
          "RMS travel vs passive | airborne % | return [95 % CI] |")
    print("|---|---|---|---|---|---|---|---|")
    checks: list[str] = []
    for name, env, baselines in TASKS:
        if args.task and name not in args.task:
            continue
        names = training_seeds(name)
        if not names:
            print(f"| {name} | (not shipped) | | | | | | |")
            continue
        specs = [f"pretrained:{n}" for n in names]
        ev = evaluate(env, [*baselines, *specs], episodes=args.episodes, seed=args.seed, progress=False)
        for r in ev.rows:
            pol = r["policy"]
            if pol.startswith("pretrained:"):
                seed = pol.removeprefix(f"pretrained:{name}").removeprefix("_seed") or "0"
                card = yaml.safe_load((PRETRAINED_DIR / f"{pol.removeprefix('pretrained:')}.yaml").read_text())
                how = f"PPO by DAgger on {card['imitation']}" if card.get("imitation") else "PPO"
                if card.get("frame_stack", 1) > 1:
                    how += f", last {card['frame_stack']} observations"
                pol = f"**{how} (pretrained)**" + (f", seed {seed}" if len(names) > 1 else "")

            def pct(key: str, row: dict = r) -> str:
                v = row[f"{key}_change_pct"]
                return "-" if v is None or row["policy"] == "passive" else f"{v:+.1f} %"

            print(f"| {name} ({env}) | {pol} | {r['weighted_rms_mean']:.3f} [{r['weighted_rms_ci_low']:.3f}, "
                  f"{r['weighted_rms_ci_high']:.3f}] | {pct('weighted_rms')} | {pct('tire_load')} | "
                  f"{pct('rms_travel')} | {r['airborne_mean']:.2f} | {r['return_mean']:.0f} "
                  f"[{r['return_ci_low']:.0f}, {r['return_ci_high']:.0f}] |")
        if name in TRAVEL_TARGET:
            matched = MatchedLQR(env, args.episodes, args.seed)
            try:
                checks += [travel_check(ev, p, matched) for p in specs]
            finally:
                matched.close()
    if checks:
        print("\nThe travel target (paired differences relative to the LQR's mean, 95 % CI):\n" + "\n".join(checks))


if __name__ == "__main__":
    main()
