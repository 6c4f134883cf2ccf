"""Shared fixtures: named vehicles with parameters typed in from the source documents; the xdist groups and the
order the suite runs in (the longest work units first)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from suspension_env.models import HalfCarParams, QuarterCarParams


@pytest.fixture
def sedan() -> QuarterCarParams:
    """The quarter-car page's worked example (cs from zeta = 0.35: 2*0.35*sqrt(20000*350))."""
    return QuarterCarParams(ms=350.0, mu=50.0, ks=20_000.0, kt=180_000.0, cs=1852.026)


@pytest.fixture
def report_half() -> HalfCarParams:
    """The student report's half car, CG assumed at mid-wheelbase."""
    return HalfCarParams(
        ms=515.45, iy=515.45 * 1.55**2, muf=23.61, mur=28.0, kf=12394.0, kr=14662.0, cf=692.7, cr=817.6,
        ktf=181818.8, ktr=181818.8, ctf=138.0, ctr=138.0, lf=1.25, lr=1.25,
    )


#: test modules that start Ray (an embedded instance or a cluster): one xdist worker runs them one after another,
#: so two Ray instances never compete for its default ports and /tmp/ray
RAY_MODULES = (
    "tests/agents/test_rllib.py", "tests/agents/test_ray_session.py", "tests/agents/test_sweep.py",
    "tests/reliability/test_ray.py",
)

#: Test modules (or folders) whose tests share an expensive module- or session-scoped fixture: a server, a browser
#: page, a trained or interrupted run, the recomputed documents, thousands of drawn layouts. Each is one xdist work
#: unit (an xdist group of its own), so one worker sets the fixture up once; split over both workers, each would.
SHARED_FIXTURE = (
    "tests/agents/test_train.py",  # ppo_run, resumed: a PPO run through train.py and its resumed copy
    "tests/agents/test_zoo.py",  # trained: an RL Zoo training
    "tests/app/test_browser.py",  # app_url, page: the app's server and headless Chromium
    "tests/controllers/test_controllers.py",  # class_c: four controllers on class C roads
    "tests/controllers/test_lookahead.py",  # semi_active_returns: the lookahead's episodes
    "tests/reliability/test_app_inputs.py",  # client: the Dash app
    "tests/reliability/test_app_load.py",  # server: the app's server
    "tests/reliability/test_run_folder.py",  # finished: a training run
    "tests/reliability/test_training.py",  # interrupted: a training run stopped by SIGTERM
    "tests/reproduction/",  # recomputed (session): both documents' numbers
    "tests/roads/test_layouts.py",  # many: 4000 drawn layouts
    "tests/roads/test_tracks.py",  # long_pairs: long ISO 8608 track pairs
)

#: The work units that take longest (an xdist group or a test's node id prefix), longest first: the suite starts
#: them first (``make test`` runs xdist with ``--no-loadscope-reorder``, which keeps this order), so no long one is
#: left to the end to run alone on one worker while the other is idle. The seconds were measured on this machine
#: (2 cores) under a load average of 9 unless said (tests/agents: 4-6); a unit not listed runs after these in
#: collection order.
LONGEST_FIRST = (
    "@ray",  # RAY_MODULES, one after another: the sweeps (260 s, 153 s), RLlib (131 s set-up), the two-node sweep
    "tests/app/test_browser.py",  # 4 tests on one app and browser: 510 s under load 9
    "tests/envs/test_kernel_cache.py",  # 261 s (a cold compile)
    "tests/reliability/test_training.py",  # 200 s
    "tests/benchmark/test_tune.py::test_the_polish_ends_where_no_coordinate_step_does_better_on_the_tuning_episodes",
    "tests/agents/test_zoo.py",  # 130 s at load 4-6
    "tests/reproduction/",  # 120 s
    "tests/analysis/test_reference.py::test_full_car_reference_steady_roll_matches_the_frequency_response",  # 120 s
    "tests/reliability/test_interrupts.py",  # 8 tests of 60-117 s
    "tests/app/test_server.py::test_every_tab_answers_over_http_with_its_own_form",  # 55-102 s
    "tests/benchmark/test_leaderboard.py",  # 100 s, 39 s
    "tests/app/test_full_car.py::test_the_rear_view_rolls_with_the_body_and_puts_each_wheel_on_its_track",  # 96 s
    "tests/reliability/test_app_load.py",  # 90 s set-up
    "tests/benchmark/test_run.py",  # 81 s, 46 s
    "tests/models/test_exact.py::test_nonlinear_quarter_car_matches_an_independent_ode",  # 80 s, 72 s
    "tests/reliability/test_run_folder.py",  # 79 s
    "tests/benchmark/test_tune.py",  # 51-80 s each
    "tests/analysis/test_reference.py",  # 72 s
    "tests/models/test_full_car.py::test_one_sided_bump_agrees_with_solve_ivp",  # 70 s
    "tests/evaluation/test_evaluate.py::test_the_mpc_reports_its_solve_times_in_the_table_and_the_json",  # 65 s
    "tests/reliability/test_cli_inputs.py::test_train_config_yaml_errors_name_the_file",  # 55-63 s
    "tests/agents/test_imitation.py::test_short_dagger_run_tracks_the_teacher",  # 56 s at load 4-6
    "tests/agents/test_train.py",  # 51 s, 52 s at load 4-6
    "tests/evaluation/test_video.py",  # 56 s, 51 s
)


#: What ``make test-fast`` (``-m "not slow and not extended"``) leaves out, marked ``slow`` here (node id prefixes):
#: the modules that start processes, servers or Ray, or train a policy; and the tests that took 10 s or more on
#: this machine (2 cores, load average 6-8): references integrated with solve_ivp, whole-episode videos, tuning and
#: benchmark runs. ``make test`` runs them all.
SLOW = RAY_MODULES + (
    # processes, servers, training
    "tests/agents/test_batched_ars.py", "tests/agents/test_callbacks.py", "tests/agents/test_fast_ppo.py",
    "tests/agents/test_imitation.py", "tests/agents/test_pretrained.py", "tests/agents/test_residual.py",
    "tests/agents/test_train.py", "tests/agents/test_zoo.py",
    "tests/app/test_browser.py", "tests/app/test_full_car.py", "tests/app/test_server.py",
    "tests/envs/test_kernel_cache.py", "tests/evaluation/test_frames.py", "tests/evaluation/test_video.py",
    "tests/reliability/test_app_load.py", "tests/reliability/test_cli_inputs.py", "tests/reliability/test_interrupts.py",
    "tests/reliability/test_run_folder.py", "tests/reliability/test_training.py",
    "tests/reliability/test_training_seeds.py", "tests/reproduction/test_cli.py",
    "tests/test_blas.py", "tests/test_import.py",
    "tests/agents/test_vec_env.py::test_ppo_learns_on_it",
    "tests/reliability/test_untrusted_files.py::test_the_algorithm_is_read_from_the_zip_metadata",
    # 10 s or more
    "tests/analysis/test_reference.py",
    "tests/benchmark/test_leaderboard.py", "tests/benchmark/test_run.py", "tests/benchmark/test_tune.py",
    "tests/controllers/test_lookahead.py::test_semi_active_lookahead_beats_the_clipped_lqr",
    "tests/envs/test_envs.py::test_gymnasium_and_sb3_check_env",
    "tests/envs/test_rendering.py::test_one_sided_bump_rolls_the_rear_view",
    "tests/envs/test_vector_reset.py::test_the_lean_warm_up_leaves_what_the_whole_rows_leave",
    "tests/evaluation/test_evaluate.py::test_the_mpc_reports_its_solve_times_in_the_table_and_the_json",
    "tests/evaluation/test_evaluate.py::test_evaluate_cli_writes_the_table",
    "tests/evaluation/test_evaluate.py::test_sb3_model_zip_is_evaluated_like_a_baseline",
    "tests/models/test_exact.py::test_nonlinear_quarter_car_matches_an_independent_ode",
    "tests/models/test_full_car.py::test_one_sided_bump_agrees_with_solve_ivp",
    "tests/models/test_dofs.py::test_a_new_dof_is_one_entry_of_the_table",  # a fresh interpreter drives an env
    "tests/models/test_no_nan.py", "tests/models/test_stepper.py::test_matches_solve_ivp_reference_on_the_report_bump",
    "tests/models/test_stepper.py::test_undamped_free_vibration_conserves_energy",
    "tests/reproduction/test_drift.py", "tests/reproduction/test_physics_facts.py",  # both recompute the documents
    *(f"tests/roads/test_layouts.py::{name}" for name in (  # the tests of the 4000 drawn layouts (fixture many)
        "test_the_count_is_uniform_on_5_to_9", "test_the_types_are_drawn_by_weight_2_1_2_2",
        "test_sizes_are_uniform_on_their_ranges", "test_steps_go_up_or_down_by_halves_and_come_back",
        "test_pothole_shapes_by_halves", "test_each_start_is_uniform_in_the_free_part_of_its_slot")),
    "tests/test_cli.py::test_analyze_full_car",
)


def _matches(nodeid: str, prefix: str) -> bool:
    """Whether the node id is ``prefix`` or one of its tests (a folder ends in ``/``)."""
    return nodeid == prefix or nodeid.startswith(prefix if prefix.endswith("/") else (prefix + "::", prefix + "["))


def _group(nodeid: str) -> str | None:
    path = nodeid.split("::", 1)[0]
    if path in RAY_MODULES:
        return "ray"
    return next((prefix for prefix in SHARED_FIXTURE if _matches(path, prefix)), None)


def pytest_collection_modifyitems(config, items):
    rank: dict[str, int] = {}  # a work unit's (a group's, else a test's) place in LONGEST_FIRST
    units = []
    for item in items:
        group = _group(item.nodeid)
        if group is not None:
            item.add_marker(pytest.mark.xdist_group(group))
        if any(_matches(item.nodeid, prefix) for prefix in SLOW):
            item.add_marker(pytest.mark.slow)
        unit = "@" + group if group is not None else item.nodeid
        place = next((k for k, prefix in enumerate(LONGEST_FIRST)
                      if prefix == unit or _matches(item.nodeid, prefix)), len(LONGEST_FIRST))
        rank[unit] = min(rank.get(unit, place), place)
        units.append(unit)
    # the longest units first; otherwise (and within a unit) the collection's order, so a module stays together
    order = sorted(range(len(items)), key=lambda i: (rank[units[i]], i))
    items[:] = [items[i] for i in order]


#: set by ``make test`` while ``tests/warm_kernels.py`` compiles the Numba kernels beside pytest's start: "<its process
#: id> <the file it writes when it ends>"
WARMING = "SUSPENSION_ENV_WARMING_KERNELS"
WARM_WAIT_S = 1800  # against a hang only: the warm-up took 112 s on a fresh clone at load 2-3.5


def _running(pid: int) -> bool:
    """Whether process ``pid`` is alive (a zombie, exited but not yet reaped, is not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        try:
            os.kill(pid, 0)
        except OSError:
            return False
        return True
    return state != "Z"


def wait_for_warm_kernels(value: str | None, timeout: float = WARM_WAIT_S) -> float:
    """Wait until the kernels' warm-up that ``value`` (``WARMING``'s) names has ended: its file written, or its
    process gone; at most ``timeout`` s. Returns the seconds waited (0 without a warm-up)."""
    if not value:
        return 0.0
    pid, done = value.split(" ", 1)
    t0 = time.monotonic()
    while not Path(done).exists() and _running(int(pid)) and time.monotonic() - t0 < timeout:
        time.sleep(0.2)
    return time.monotonic() - t0


@pytest.hookimpl(tryfirst=True)
def pytest_runtestloop(session):
    """Before a process's first test (an xdist worker's, or a run without xdist; after its collection, which
    runs beside the warm-up): wait for ``make test``'s warm-up of the kernels, so no two processes compile one."""
    if session.config.getoption("collectonly") or (session.config.pluginmanager.hasplugin("dsession")
                                                   and not hasattr(session.config, "workerinput")):
        return  # nothing runs here, or the xdist controller (it runs no test)
    waited = wait_for_warm_kernels(os.environ.get(WARMING))
    if waited >= 1.0:
        worker = getattr(session.config, "workerinput", {}).get("workerid", "pytest")
        print(f"\n{worker}: waited {waited:.0f} s for the kernels' warm-up", flush=True)
