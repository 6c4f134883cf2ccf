"""Issue 14: every size a user controls is bounded by the memory it implies, every speed by MAX_SPEED.

Each refusal must come at once, before the arrays are allocated: within a second and with little memory
traced. The numbers in the messages are worked out here by hand.
"""

import time
import tracemalloc

import numpy as np
import pytest

from suspension_env.analysis import simulate, step_response
from suspension_env.analysis.panel import results_panel
from suspension_env.analysis.simulate import simulation_values
from suspension_env.envs import QuarterCarEnv, QuarterCarVectorEnv
from suspension_env.evaluation import evaluate
from suspension_env.models import load_vehicle
from suspension_env.roads import ISO8608, HalfSineBump, ISO8608Pair, synthesis_values
from suspension_env.validation import MAX_BYTES, MAX_SPEED

BUMP = HalfSineBump(0.05, 1.0, 2.0)
QUARTER = load_vehicle("sedan_quarter")


def refused(fn, error=ValueError):
    """Call ``fn``; it must raise ``error`` before it builds anything: tracing less than 50 MB, and within 10 s (a
    refusal takes milliseconds; the limit only catches a build that runs, on a machine loaded to 4x its cores).
    Returns the message."""
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(error) as exc:
            fn()
    finally:
        seconds = time.perf_counter() - t0
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert seconds < 10.0, f"refused after {seconds:.2f} s"
    assert peak < 50e6, f"{peak / 1e6:.0f} MB allocated before the refusal"
    return str(exc.value)


def test_the_bounds():
    assert MAX_SPEED == pytest.approx(300 / 3.6)
    assert MAX_BYTES == 1e9


# ---- speeds ----------------------------------------------------------------------------------------------
def test_speed_range_above_max_speed():
    msg = refused(lambda: QuarterCarEnv(road={"speed_range": [1e6, 1e6]}))
    assert "road.speed_range[0]" in msg and "83.33 m/s (300 km/h)" in msg


def test_reset_speed_above_max_speed():
    env = QuarterCarEnv(episode_duration=0.1)
    msg = refused(lambda: env.reset(seed=0, options={"speed": 1e6}))
    assert "options['speed']" in msg and "300 km/h" in msg
    refused(lambda: env.reset(seed=0, options={"speed": MAX_SPEED * 1.01}))
    _, info = env.reset(seed=0, options={"speed": MAX_SPEED})  # the bound itself is allowed
    assert info["speed"] == MAX_SPEED


def test_simulate_speed_above_max_speed():
    msg = refused(lambda: simulate(QUARTER, BUMP, 1e6, 1.0))
    assert "speed" in msg and "300 km/h" in msg


def test_evaluate_speed_above_max_speed():
    msg = refused(lambda: evaluate(speed=100_000 / 3.6, episodes=1, progress=False, plots=False))
    assert "speed" in msg and "83.33 m/s" in msg


# ---- env episode sizes ---------------------------------------------------------------------------------------
def test_preview_far_ahead():
    msg = refused(lambda: QuarterCarEnv(observation={"preview": [1e7]}))
    # an ISO 8608 road reaching 1e7 m ahead, on a 0.05 m grid: > 2e8 points x 3 values x 8 B = 4.8 GB
    assert "max(observation.preview)" in msg and "GB > the 1 GB bound" in msg


def test_many_preview_distances():
    msg = refused(lambda: QuarterCarEnv(observation={"preview": [1.0] * 20_000}, episode_duration=100.0,
                                        road={"kind": "events", "events": [{"type": "step", "height": 0.01}]}))
    # (100 s / 10 ms + 1) control steps x 20000 distances = 200,020,000 preview points x 1 wheel x 8 B = 1.6 GB
    assert "20000 preview distances = 200,020,000 preview points" in msg


def test_long_episode():
    msg = refused(lambda: QuarterCarEnv(episode_duration=1e6))
    # (2 s warm-up + 1e6 s) / 1 ms + 1 = 1,000,002,001 samples
    assert "(warmup + episode_duration) / physics_dt = 1,000,002,001 samples" in msg


def test_long_warmup():
    msg = refused(lambda: QuarterCarEnv(warmup=1e6, road={"kind": "events", "events": [{"type": "step", "height": 0.01}]}))
    assert "warmup" in msg and "1,000,010,001 samples" in msg  # (1e6 s + 10 s) / 1 ms + 1


def test_tiny_physics_dt():
    msg = refused(lambda: QuarterCarEnv(physics_dt=1e-9, control_period=1e-2))
    assert "physics_dt" in msg and "GB" in msg


def test_many_envs():
    msg = refused(lambda: QuarterCarVectorEnv(num_envs=10**6))
    # 1e6 envs x (12 s / 1 ms + 1) samples
    assert "num_envs 1000000 x (warmup + episode_duration) / physics_dt = 12,001,000,000 samples" in msg


def test_a_long_episode_at_the_top_speed_is_refused_for_its_road():
    # 300 km/h x (2 s + 10000 s) + 2 m = 833,502 m of road on a 0.05 m grid = 16,670,041 points x 3 values
    # kept, plus the 10,002,001 samples x (2 kept + 7 while the road is realized) values: 1.12 GB
    msg = refused(lambda: QuarterCarEnv(road={"speed_range": [MAX_SPEED, MAX_SPEED]}, episode_duration=10_000.0))
    assert "road length (road.speed_range[1]" in msg and "16,670,041 road grid points x 3 values" in msg
    assert "1.12 GB" in msg


def test_a_short_fast_episode_is_accepted():
    env = QuarterCarEnv(road={"speed_range": [MAX_SPEED, MAX_SPEED]}, episode_duration=1.0)
    env.reset(seed=0)


# ---- roads ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("kwargs", "needle"), [
    ({"length": 1e9}, "length / dx = 1e+09 m / 0.05 m = 20,000,000,001 road grid points x 5 values"),
    ({"length": 100.0, "dx": 1e-9, "n_max": 2.83}, "16 / (n_min * dx)"),
    ({"length": 100.0, "n_min": 1e-12}, "16 / (n_min * dx) = 16 / (1e-12 * 0.05 m) = 320,000,000,000,000"),
])
def test_iso8608_road_sizes(kwargs, needle):
    msg = refused(lambda: ISO8608("C", seed=0, **kwargs))
    assert needle in msg


def test_iso8608_pair_size():
    msg = refused(lambda: ISO8608Pair("C", length=1e9, track_width=1.5, seed=0))
    assert "20,000,000,001 road grid points x 10 values" in msg


def test_synthesis_values_cover_the_measured_peak():
    length, dx = 50_000.0, 0.05
    for n_roads, make in ((1, lambda: ISO8608("C", length=length, seed=0)),
                          (2, lambda: ISO8608Pair("C", length=length, track_width=1.5, seed=0))):
        tracemalloc.start()
        make()
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        per_point = peak / (length / dx) / 8
        assert per_point <= synthesis_values(n_roads) <= per_point + 1.5


# ---- analysis ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(("duration", "dt", "samples"), [
    (1e6, 1e-3, "1,000,000,001"),
    (1e4, 1e-3, "10,000,001"),
    (4.0, 1e-7, "40,000,001"),
])
def test_simulation_sizes(duration, dt, samples):
    msg = refused(lambda: simulate(QUARTER, BUMP, 10.0, duration, dt=dt))
    assert f"duration / dt = {samples} samples x 30 values x 8 B" in msg


def test_simulation_values_cover_the_measured_peak():
    for name in ("sedan_quarter", "service_vehicle_half", "sedan_full"):
        params = load_vehicle(name)
        simulate(params, BUMP, 10.0, 0.01, dt=1e-3)  # the model's one-time set-up (cached), not per sample
        tracemalloc.start()
        simulate(params, BUMP, 10.0, 20.0, dt=1e-3)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        per_sample = peak / 20_001 / 8
        # the measured peak includes the model's fixed set-up (a fraction of a value per sample of this run)
        assert per_sample - 0.5 <= simulation_values(params) <= per_sample + 4, name


def test_step_response_dt():
    msg = refused(lambda: step_response(QUARTER, dt=1e-9))
    assert "/ dt" in msg and "GB" in msg


def test_results_panel_dt_beyond_the_wk_rate():
    msg = refused(lambda: results_panel(QUARTER, BUMP, 10.0, 1.0, dt=0.01))
    assert "dt must be > 0 and <= 1/260 s = 0.003846 s" in msg and "Wk" in msg


# ---- evaluation ----------------------------------------------------------------------------------------------
def test_evaluate_episodes():  # issue 28: a documented maximum, 10 000, below the memory bound's 625 000
    msg = refused(lambda: evaluate(episodes=10**8, policies=["passive"], progress=False, plots=False))
    assert "--episodes must be an integer from 1 to 10000" in msg


def test_accepted_sizes_still_run():
    env = QuarterCarVectorEnv(num_envs=4, episode_duration=0.2, observation={"preview": [0.5, 5.0]})
    obs, _ = env.reset(seed=0)
    assert np.isfinite(obs).all()
