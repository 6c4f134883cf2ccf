"""``tune``: Optuna on the task's own return, the held-out guard, the shipped record and what is built from it."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from suspension_env.benchmark import spaces
from suspension_env.benchmark import tune as tune_module
from suspension_env.benchmark.tune import TUNING_SEED, ship, tune
from suspension_env.cli import main
from suspension_env.controllers import LQR, Skyhook
from suspension_env.envs.config import env_config
from suspension_env.evaluation.rollout import rollout
from suspension_env.tasks import get_task, references
from suspension_env.tasks.references import reference, reference_env

optuna = pytest.importorskip("optuna")


@pytest.fixture
def refs_dir(tmp_path, monkeypatch):
    """The package's reference folder replaced by an empty one."""
    monkeypatch.setattr(references, "references_dir", lambda: tmp_path)
    references._load.cache_clear()
    yield tmp_path
    references._load.cache_clear()


def test_the_lqr_of_the_rewards_own_weights_is_already_optimal_on_the_linear_task():
    # quarter_class_c is a linear car (no bump stops bind, the tire stays on a class C road) and a quadratic cost:
    # the LQR designed with the reward's own weights minimizes it among all linear state feedbacks, so no other
    # design weights can do better than the model's rounding and the sample's noise (a per mille of the return)
    r = tune("quarter_class_c", "lqr", trials=10, episodes=4, polish=1)
    assert r.values[0] == pytest.approx(r.textbook_return)  # trial 0 is the textbook design
    assert r.params[0] == {"reward.tire_load": 1.0, "reward.travel": 1.0, "reward.effort": 1.0}
    assert r.tuned_return >= r.textbook_return - 1e-9
    assert r.tuned_return - r.textbook_return < 1e-3 * abs(r.textbook_return)
    # and the other trials' designs are measurably worse, so the comparison can tell designs apart
    assert min(v for v in r.values if np.isfinite(v)) < r.textbook_return - 1e-2 * abs(r.textbook_return)


def test_travel_weight_is_what_binds_on_the_severe_road():
    # with +-60 mm bump stops on class D-E roads the textbook travel weight (8) lets the stops hit; the tuner must
    # find a larger one (the issue measured travel 40 beating the textbook LQR by some 6000 in return)
    r = tune("quarter_severe", "lqr", trials=8, episodes=4, polish=0)
    assert r.kwargs["reward"]["travel"] > 8.0
    assert r.tuned_return > r.textbook_return


def test_tuning_seeds_in_a_heldout_range_are_refused_by_task():
    with pytest.raises(ValueError, match=r"--tuning-seed: seeds 9003000\.\.9003009 reach into the held-out episodes "
                                         r"of task quarter_severe-v1"):
        tune("quarter_severe", "lqr", trials=1, episodes=10, first_seed=9_003_000)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"controller": "pid"}, ValueError, "--controller: unknown controller 'pid'"),
    ({"controller": "passive"}, ValueError, "--controller: 'passive' has no tuning space"),
    ({"trials": 0}, ValueError, "--trials must be an integer from 1 to 2000"),
    ({"trials": 2.5}, TypeError, "--trials must be an integer"),
    ({"episodes": 1}, ValueError, "--episodes must be an integer from 2"),
])
def test_bad_tuning_arguments_name_the_flag(kwargs, error, match):
    args = {"task": "quarter_class_c", "controller": "lqr", "trials": 1, "episodes": 2, **kwargs}
    with pytest.raises(error, match=match):
        tune(**args)


def test_relative_weights_become_the_envs_weights_times_the_factor_and_neighbours_stay_inside():
    space = spaces.space_for("lqr", semi_active=False)
    cfg = env_config("quarter_severe")
    kw = spaces.to_kwargs({"reward.tire_load": 0.5, "reward.travel": 5.0, "reward.effort": 1.0}, space, cfg.reward)
    assert kw == {"reward": {"tire_load": 0.5 * cfg.reward.tire_load, "travel": 5.0 * cfg.reward.travel,
                             "effort": cfg.reward.effort}}
    # the semi-active damper gets the law, the active car the passive share, never both
    assert [p.name for p in spaces.space_for("skyhook", semi_active=True)] == ["zeta_sky", "law"]
    assert [p.name for p in spaces.space_for("skyhook", semi_active=False)] == ["zeta_sky", "passive_share"]
    sky = spaces.space_for("skyhook", semi_active=False)
    near = tune_module._neighbours({"zeta_sky": 5.0, "passive_share": 0.0}, sky, 0.2)
    assert len(near) == 2  # 6.0 and -0.075 lie outside the space
    assert near[0] == {"zeta_sky": pytest.approx(5.0 / 1.2), "passive_share": 0.0}
    assert near[1] == {"zeta_sky": 5.0, "passive_share": pytest.approx(0.2 / 4 * 1.5)}
    # a step past a bound stops at the bound: a share of 0.05 is tried at 0.125 and at exactly 0
    near = tune_module._neighbours({"zeta_sky": 1.0, "passive_share": 0.05}, sky, 0.2)
    assert [n["passive_share"] for n in near[2:]] == [pytest.approx(0.125), 0.0]
    # a weight that may be off steps from its lower bound to 0, and from 0 back to the bound
    effort = [p for p in spaces.space_for("lqr", semi_active=False) if p.name == "reward.effort"]
    assert [n["reward.effort"] for n in tune_module._neighbours({"reward.effort": 1 / 30}, effort, 0.2)] == \
        [pytest.approx(1.2 / 30), 0.0]
    assert tune_module._neighbours({"reward.effort": 0.0}, effort, 0.2) == [{"reward.effort": 1 / 30}]


def test_the_polish_ends_where_no_coordinate_step_does_better_on_the_tuning_episodes():
    # after the search no design a factor 1.25 away in one weight (the variants of benchmarks/reference_variants.py)
    # may do better on the very episodes it was tuned on: the tuned point is a local optimum, not a stopped search.
    # Two episodes (the fewest tune takes): the cost is the polish's walk, some 170 designs from the textbook point
    r = tune("quarter_class_c", "lqr", trials=3, episodes=2)
    env = reference_env(get_task("quarter_class_c"), "lqr", num_envs=2, info_signals=True)
    try:
        for term in ("tire_load", "travel", "effort"):
            for factor in (1.25, 1 / 1.25):
                kw = {"reward": {**r.kwargs["reward"], term: r.kwargs["reward"][term] * factor}}
                other = rollout(env, LQR(env, **kw), 2, TUNING_SEED, record=0).returns.mean()
                assert other <= r.tuned_return + 1e-9, (term, factor, other, r.tuned_return)
    finally:
        env.close()


#: the targets of :func:`_known_optimum`: the LQR's design weights relative to the reward's
TARGET = {"tire_load": 2.0, "travel": 0.5, "effort": 4.0}


def _known_optimum(monkeypatch) -> dict:
    """A separable objective with a hand-known optimum in place of the rollouts: -1 minus the squared log distance
    of each LQR design weight (relative to the reward's) from :data:`TARGET`. Returns where the env's weights land."""
    seen = {}

    class KnownOptimum(tune_module.DesignBatch):
        def returns(self, designs):
            weights = seen["weights"] = self.env.unwrapped.config.reward
            out = []
            for kwargs in designs:
                rel = {t: kwargs.get("reward", {}).get(t, getattr(weights, t)) / getattr(weights, t) for t in TARGET}
                out.append(np.full(self.E, -1.0 - sum(np.log(rel[t] / TARGET[t]) ** 2 for t in TARGET)))
            return out

    monkeypatch.setattr(tune_module, "DesignBatch", KnownOptimum)
    return seen


def _log_distance(r, weights) -> dict:
    return {t: abs(np.log(r.kwargs["reward"][t] / getattr(weights, t) / want)) for t, want in TARGET.items()}


def test_either_polish_ends_at_a_known_optimum_and_the_coordinate_sweep_needs_fewer_designs(monkeypatch):
    # From the textbook point (all 1), a polish converged at the smallest step (a factor 1.025) has no coordinate
    # step left that gains, so each weight is within a factor sqrt(1.025) of its target. On a separable objective a
    # sweep moves every weight each round and a best-step round moves one, so the sweep needs fewer designs.
    seen = _known_optimum(monkeypatch)
    runs = {m: tune("quarter_class_c", "lqr", trials=1, episodes=2, polish=100, polish_moves=m)
            for m in ("best", "every")}
    for moves, r in runs.items():
        assert r.converged and r.record()["polish"]["moves"] == moves
        for t, d in _log_distance(r, seen["weights"]).items():
            assert d <= np.log(1.025) / 2 + 1e-9, (moves, t, d)
        assert ("--polish-moves every" in r.command()) == (moves == "every")
    assert len(runs["every"].values) < len(runs["best"].values)
    with pytest.raises(ValueError, match="polish_moves"):
        tune("quarter_class_c", "lqr", trials=1, episodes=2, polish_moves="all")


def test_a_polish_tolerance_ends_the_polish_where_a_round_gains_less_than_it(monkeypatch):
    # With polish_tol 0.01 and a return of size ~1, a round pays only if it gains more than 0.01. When the last
    # round (at the smallest step, ln 1.025) gains less, so does each of its coordinate steps: 2 x d - d^2 < 0.01
    # at a log distance x, so x < (0.01 + d^2) / (2 d) = 0.215 (a factor 1.24) from the target; far fewer designs
    # than polishing to zero gain, and the record and the command say which tolerance ran.
    seen = _known_optimum(monkeypatch)
    loose = tune("quarter_class_c", "lqr", trials=1, episodes=2, polish=100, polish_moves="every", polish_tol=0.01)
    exact = tune("quarter_class_c", "lqr", trials=1, episodes=2, polish=100, polish_moves="every")
    assert loose.converged and loose.record()["polish"]["tol"] == 0.01
    d = np.log(1.025)
    for t, x in _log_distance(loose, seen["weights"]).items():
        assert x < (0.01 + d**2) / (2 * d), (t, x)
    assert len(loose.values) < len(exact.values)
    assert "--polish-tol 0.01" in loose.command() and "--polish-tol" not in exact.command()
    for bad, err in ((-0.1, ValueError), (0.5, ValueError), ("0.01", TypeError)):
        with pytest.raises(err, match="polish_tol"):
            tune("quarter_class_c", "lqr", trials=1, episodes=2, polish_tol=bad)


def test_tune_cli_refuses_a_polish_tolerance_out_of_range_by_flag(capsys):
    with pytest.raises(SystemExit):
        main(["tune", "--task", "quarter_class_c", "--controller", "lqr", "--polish-tol", "0.5"])
    assert "--polish-tol" in capsys.readouterr().err


def test_a_shipped_reference_builds_the_tuned_controller_and_evaluate_uses_it(refs_dir, capsys):
    r = tune("quarter_severe", "skyhook", trials=2, episodes=2, polish=0)
    r.kwargs = {"zeta_sky": 2.5, "passive_share": 0.2}  # a design far from the textbook one, to tell them apart
    path = ship(r)
    assert path == refs_dir / "quarter_severe-v1.yaml"
    data = yaml.safe_load(path.read_text())
    assert data["task"] == "quarter_severe-v1" and data["references"]["skyhook"]["kwargs"] == r.kwargs
    assert "--tuning-seed 1000000" in data["references"]["skyhook"]["command"]

    venv = reference_env("quarter_severe", "skyhook", num_envs=2, info_signals=True)
    by_hand = rollout(venv, Skyhook(venv, zeta_sky=2.5, passive_share=0.2), 2, 5000, record=0).returns
    textbook = rollout(venv, Skyhook(venv), 2, 5000, record=0).returns
    built = reference("quarter_severe", "skyhook", venv)
    assert np.array_equal(rollout(venv, built, 2, 5000, record=0).returns, by_hand)
    venv.close()
    assert not np.allclose(by_hand, textbook)

    assert main(["evaluate", "--env", "quarter_severe", "--policy", "skyhook,textbook:skyhook", "--episodes", "2",
                 "--seed", "5000", "--no-progress", "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert "skyhook: tuned for quarter_severe-v1 (quarter_severe-v1.yaml)" in out
    assert "textbook:skyhook: the textbook design" in out

    from suspension_env.evaluation import evaluate

    ev = evaluate("quarter_severe", ["skyhook", "textbook:skyhook"], episodes=2, seed=5000, plots=False,
                  progress=False)
    assert np.array_equal(ev.results["skyhook"].returns, by_hand)
    assert np.array_equal(ev.results["textbook:skyhook"].returns, textbook)
    assert ev.task == "quarter_severe-v1"


def test_reference_refuses_an_env_of_another_task_and_an_untuned_name(refs_dir):
    env = reference_env("quarter_class_c", "lqr")
    with pytest.raises(ValueError, match=r"env: not an env of task quarter_severe-v1 .*differs in vehicle_overrides"):
        reference("quarter_severe", "lqr", env)
    with pytest.raises(ValueError, match=r"'lqr' is not tuned for task quarter_class_c-v1; tuned: none yet"):
        reference("quarter_class_c", "lqr", env)
    env.close()


def test_an_env_whose_reward_differs_from_the_tasks_gets_no_tuned_reference(refs_dir):
    r = tune("quarter_class_c", "lqr", trials=1, episodes=2, polish=0)
    r.kwargs = {"reward": {"travel": 80.0}}
    ship(r)
    from suspension_env.evaluation import evaluate

    ev = evaluate("quarter_class_c", ["lqr"], episodes=2, seed=5000, plots=False, progress=False,
                  env_kwargs={"reward": {"travel": 9.0}})
    assert ev.task is None and ev.references == {}
    venv = reference_env("quarter_class_c", "lqr", num_envs=2, info_signals=True)
    textbook = rollout(venv, LQR(venv), 2, 5000, record=0).returns
    tuned = rollout(venv, LQR(venv, reward={"travel": 80.0}), 2, 5000, record=0).returns
    venv.close()
    ev = evaluate("quarter_class_c", ["lqr"], episodes=2, seed=5000, plots=False, progress=False)
    assert np.array_equal(ev.results["lqr"].returns, tuned) and not np.array_equal(tuned, textbook)


def test_the_tune_command_writes_its_curve_and_record(tmp_path, capsys):
    out = tmp_path / "tune"
    assert main(["tune", "--task", "quarter_semi_active", "--controller", "groundhook", "--trials", "3",
                 "--episodes", "2", "--out", str(out), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "quarter_semi_active-v1 groundhook: tuning return" in printed
    rows = (out / "groundhook" / "tuning.csv").read_text().splitlines()
    assert rows[0].startswith("trial,return,best_so_far") and len(rows) >= 1 + 3
    assert (out / "groundhook" / "convergence.png").stat().st_size > 1000
    record = yaml.safe_load((out / "groundhook" / "reference.yaml").read_text())["groundhook"]
    assert set(record["kwargs"]) == {"zeta_ground", "law"}  # a semi-active damper: no passive share


def test_the_tune_command_refuses_a_bad_trial_count(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["tune", "--task", "quarter_semi_active", "--controller", "groundhook", "--trials", "0"])
    assert exc.value.code == 2
    assert "--trials: must be an integer 1-2000, got '0'" in capsys.readouterr().err


def test_an_mpc_inherits_the_tuned_base_lqrs_weights_and_says_it_searched_nothing(refs_dir):
    from suspension_env.benchmark.tune import inherit

    with pytest.raises(ValueError, match=r"--inherit: mpc_rt on quarter_severe-v1 inherits the tuned lqr, which is "
                                         r"not shipped yet"):
        inherit("quarter_severe", "mpc_rt", episodes=2)
    r = tune("quarter_severe", "lqr", trials=1, episodes=2, polish=0)
    r.kwargs = {"reward": {"tire_load": 20.0, "travel": 40.0, "effort": 0.1}}
    ship(r)
    m = inherit("quarter_severe", "mpc_rt", episodes=2)
    assert m.kwargs == {"lqr_reward": {"tire_load": 20.0, "travel": 40.0, "effort": 0.1}}
    rec = m.record()
    assert rec["trials"] == 0 and "not searched" in rec["inherited"] and "--inherit" in rec["command"]
    with pytest.raises(ValueError, match="--inherit: 'lqr' has no base to inherit from"):
        inherit("quarter_severe", "lqr", episodes=2)


def test_the_real_time_mpc_is_searched_from_its_textbook_design_and_then_around_the_tuned_base(refs_dir):
    # trial 0: RealTimeMPC's own defaults and those it passes on to MPC (noise 0.3, temperature 0.1, ...), the
    # env's weights; trial 1: the shipped tuned LQR's weights over the env's (effort 0, off, at its lower bound)
    r = tune("quarter_class_c", "lqr", trials=1, episodes=2, polish=0)
    r.kwargs = {"reward": {"tire_load": 20.0, "travel": 40.0, "effort": 0.0}}
    ship(r)
    m = tune("quarter_class_c", "mpc_rt", trials=2, episodes=2, polish=0)
    env = env_config("quarter_class_c").reward
    assert m.params[0] == {"lqr_reward.tire_load": 1.0, "lqr_reward.travel": 1.0, "lqr_reward.effort": 1.0,
                           "horizon": 5, "samples": 8, "noise": 0.3, "noise_correlation": 0.8, "temperature": 0.1,
                           "terminal": 1.0, "terminal_cost": "reward"}
    assert m.params[1] == {**m.params[0], "lqr_reward.tire_load": pytest.approx(20.0 / env.tire_load),
                           "lqr_reward.travel": pytest.approx(40.0 / env.travel), "lqr_reward.effort": 1 / 30}


def test_a_log_scale_integer_steps_by_the_factor_and_at_least_one():
    samples = [p for p in spaces.space_for("mpc_rt", semi_active=False) if p.name == "samples"]
    near = lambda v, step=0.2: [n["samples"] for n in tune_module._neighbours({"samples": v}, samples, step)]  # noqa: E731
    assert near(9) == [8, 11]  # 9 / 1.2 = 7.5 -> 8, 9 x 1.2 = 10.8 -> 11
    assert near(5) == [4, 6]  # at least one either way
    assert near(4) == [5] and near(16) == [13]  # the bounds: 4 / 1.2 -> 3 and 16 x 1.2 -> 19 stop at 4 and 16
    assert near(9, 0.1) == []  # below a step of 0.2 an integer does not move (as a linear one)
    horizon = [p for p in spaces.space_for("mpc_rt", semi_active=False) if p.name == "horizon"]
    assert [n["horizon"] for n in tune_module._neighbours({"horizon": 6}, horizon, 0.2)] == [5, 7]


@pytest.mark.parametrize("task", ["quarter_course-v1", "quarter_severe-v1"])
def test_the_shipped_design_as_a_point_builds_the_shipped_kwargs_again(task):
    """``--from-shipped`` enqueues the shipped design: the point is ``to_kwargs``'s inverse (absolute weights back to
    multiples of the env's), so the trial builds exactly the shipped controller; off the space it is refused."""
    spec = get_task(task)
    cfg = env_config(spec.env_config)
    space = spaces.space_for("mpc_rt", semi_active=False)
    shipped = references.tuned_kwargs(spec, "mpc_rt")
    point = tune_module.shipped_point(spec, "mpc_rt", space, cfg.reward)
    assert set(point) == {p.name for p in space}
    back = spaces.to_kwargs(point, space, cfg.reward)
    assert back.keys() == shipped.keys()
    for key, value in shipped.items():
        if isinstance(value, dict):
            assert back[key] == pytest.approx(value)
        else:
            assert back[key] == value
    tight = tuple(spaces.Param(p.name, p.low, min(p.high, 8), p.log, p.integer) if p.name == "samples" else p
                  for p in space)
    if shipped["samples"] > 8:  # a design outside a (narrower) space is refused by parameter, not clipped
        with pytest.raises(ValueError, match=r"--from-shipped: .* samples = \d+, outside its tuning space"):
            tune_module.shipped_point(spec, "mpc_rt", tight, cfg.reward)


def test_from_shipped_is_refused_where_the_task_ships_no_design(refs_dir):
    spec = get_task("quarter_course")
    with pytest.raises(ValueError, match="--from-shipped: task quarter_course-v1 ships no tuned 'mpc_rt'"):
        tune_module.shipped_point(spec, "mpc_rt", spaces.space_for("mpc_rt", False), env_config(spec.env_config).reward)


def test_a_fixed_parameter_is_held_neither_searched_nor_polished_and_the_record_says_so(refs_dir):
    r = tune("quarter_class_c", "mpc_rt", trials=2, episodes=2, polish=1, fixed={"samples": 4})
    assert r.kwargs["samples"] == 4
    assert r.params and all("samples" not in p for p in r.params)  # no trial or polish step moved it
    assert any(p.get("horizon") not in (None, r.params[0].get("horizon")) for p in r.params[1:])  # others moved
    assert "--fix samples=4" in r.command() and r.record()["fixed"] == {"samples": 4}


@pytest.mark.parametrize("fixed, match", [
    ({"sample": 16}, r"--fix: mpc_rt has no tuning parameter 'sample'"),
    ({"samples": 17}, r"--fix samples: must be in \[4, 16\]"),
    ({"samples": 8.5}, r"--fix samples: must be an integer"),
    ({"terminal_cost": "both"}, r"--fix terminal_cost: must be one of \['reward', 'design'\]"),
])
def test_a_bad_fixed_parameter_is_refused_by_flag(fixed, match):
    with pytest.raises(ValueError, match=match):
        tune_module.check_fixed(fixed, spaces.space_for("mpc_rt", False), "mpc_rt")


def test_the_fix_flag_needs_name_equals_value(capsys):
    with pytest.raises(SystemExit):
        main(["tune", "--task", "quarter_class_c", "--controller", "mpc_rt", "--fix", "samples"])
    err = capsys.readouterr().err
    assert "--fix" in err and "must be NAME=VALUE" in err
