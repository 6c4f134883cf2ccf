"""The vehicles of a core (suspension_env/envs/fleet.py): randomization and reset-time overrides by an axle
vehicle's dotted keys, their checks, and structured overrides (bump stops) through the env config and the CLI.

Expected values: the ranges and overrides the tests give, and the static balance of the drawn vehicle (its tires
carry its whole weight, (body + unsprung masses) x g)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import suspension_env  # noqa: F401  (registers the envs)
from suspension_env.cli import main
from suspension_env.models import build_model, describe

TRUCK = {"vehicle": "truck_3axle", "episode_duration": 0.5, "warmup": 0.1, "physics_dt": 0.0025}  # 4 sub-steps: a small map
UNSPRUNG = 2 * 350.0 + 4 * 550.0  # kg: the truck's six wheel stations (configs/vehicles/truck_3axle.yaml)
STOPS = {"compression": 0.05, "extension": 0.04, "stiffness": 2.0e6}


def test_an_axle_vehicle_randomizes_its_dotted_fields_within_their_ranges():
    rnd = {"body.mass": [18000.0, 22000.0], "axles.front.k": [280000.0, 320000.0], "axles.2.c": [12000.0, 16000.0]}
    env = gym.make("suspension_env/Vehicle-v0", randomization=rnd, **TRUCK)
    seen = [env.reset(seed=s)[1]["params"] for s in range(5)]
    mass = np.array([p.body.mass for p in seen])
    assert np.all((mass >= 18000.0) & (mass <= 22000.0)) and mass.std() > 300.0
    assert all(280000.0 <= p.axles[0].k <= 320000.0 and 12000.0 <= p.axles[2].c <= 16000.0 for p in seen)
    assert all(p.axles[1].c == 14000.0 for p in seen)  # a field not randomized keeps its value
    for p in seen[:3]:  # each drawn vehicle stands on its tires: they carry its whole weight
        assert describe(p).static_loads.sum() == pytest.approx((p.body.mass + UNSPRUNG) * p.g, rel=1e-12)
    obs, reward, *_ = env.step(np.zeros(6, dtype=np.float32))
    assert np.isfinite(obs).all() and np.isfinite(reward)


def test_a_vector_env_draws_a_vehicle_per_env_from_dotted_ranges():
    venv = gym.make_vec("suspension_env/Vehicle-v0", num_envs=3, vectorization_mode="vector_entry_point",
                        randomization={"body.mass": [18000.0, 22000.0]}, **TRUCK)
    venv.reset(seed=3)
    masses = {p.body.mass for p in venv.unwrapped.core.params}
    assert len(masses) == 3 and all(18000.0 <= m <= 22000.0 for m in masses)
    obs, reward, *_ = venv.step(np.zeros((3, 6), dtype=np.float32))
    assert np.isfinite(obs).all() and np.isfinite(reward).all()


@pytest.mark.parametrize("rnd, message", [
    ({"axles.middle.k": [1e5, 2e5]}, r"randomization: unknown vehicle field\(s\) \['axles.middle.k'\].*axles.front.k"),
    ({"ks": [1e4, 2e4]}, r"randomization: unknown vehicle field\(s\) \['ks'\].*body.mass"),
    ({"body.iy": [0.0, 1e5]}, r"randomization.body.iy: its lower end 0.0 gives an invalid vehicle.*body.iy must be > 0"),
    # one wheel instead of two: the batch's state, actions and observations are sized by the wheels
    ({"axles.drive_1.track": [0.0, 2.0]}, r"randomization.axles.drive_1.track: its lower end 0.0 gives an invalid "
                                          r"vehicle \(it changes the vehicle's layout"),
])
def test_an_axle_randomization_that_can_draw_an_invalid_vehicle_is_refused_by_name(rnd, message):
    with pytest.raises(ValueError, match=message):
        gym.make("suspension_env/Vehicle-v0", randomization=rnd, **TRUCK)


def test_the_vehicle_reset_option_takes_dotted_keys_and_names_a_bad_one():
    env = gym.make("suspension_env/Vehicle-v0", **TRUCK)
    _, info = env.reset(seed=0, options={"vehicle": {"axles.0.k": 350000.0, "body.mass": 21000.0}})
    assert info["params"].axles[0].k == 350000.0 and info["params"].body.mass == 21000.0
    _, info = env.reset(seed=0)
    assert info["params"].axles[0].k == 300000.0  # the next reset without the option: the configured truck
    with pytest.raises(ValueError, match=r"options\['vehicle'\]: unknown field\(s\) \['axles.rear.k'\]"):
        env.reset(options={"vehicle": {"axles.rear.k": 1.0}})
    with pytest.raises(TypeError, match=r"options\['vehicle'\].body.mass must be a real number"):
        env.reset(options={"vehicle": {"body.mass": "heavy"}})
    with pytest.raises(ValueError, match=r"options\['vehicle'\].*axles\[front\].k"):
        env.reset(options={"vehicle": {"axles.front.k": -1.0}})
    with pytest.raises(ValueError, match=r"options\['vehicle'\]: it changes the vehicle's layout"):
        env.reset(options={"vehicle": {"axles.drive_2.track": 0.0}})


def test_structured_dotted_overrides_reach_the_model_through_the_env_config():
    env = gym.make("suspension_env/Vehicle-v0", vehicle_overrides={"axles.front.bump_stops": STOPS}, **TRUCK)
    _, info = env.reset(seed=0)
    stops = [c.bump_stops for c in build_model(info["params"]).corners]
    assert stops[0].compression == 0.05 and stops[1].extension == 0.04 and stops[2] is None
    assert env.unwrapped.core.fleet.stops  # the kernels are told that a wheel may reach a stop
    with pytest.raises(ValueError, match=r"axles\[front\].bump_stops"):
        gym.make("suspension_env/Vehicle-v0", vehicle_overrides={"axles.front.bump_stops": "hard"}, **TRUCK)


def test_the_cli_reads_a_structured_set_value_as_yaml(capsys):
    stops = "{compression: 0.05, extension: 0.04, stiffness: 2000000}"
    assert main(["analyze", "--vehicle", "truck_3axle", "--set", f"axles.front.bump_stops={stops}",
                 "--duration", "0.5"]) == 0
    for bad, message in (("axles.front.bump_stops={compression: 0.05", "--set axles.front.bump_stops: the value "
                          "must be YAML"), ("axles.front.k=stiff", "--set axles.front.k: value must be a number")):
        assert main(["analyze", "--vehicle", "truck_3axle", "--set", bad]) == 2
        assert message in capsys.readouterr().err


@pytest.mark.parametrize("env_id", ["suspension_env/HalfCar-v0", "suspension_env/FullCar-v0"])
def test_the_static_states_of_a_batch_are_its_rows_alone(env_id):
    """The states at rest on given heights (``Fleet.static_states``) are the sum, wheel by wheel in order, of each
    height times the state per unit height under that wheel (``static_map``): each row the same to the bit on its
    own as in a batch of any size (a BLAS product rounds by how many rows it is given), and that sum to rounding.
    The map itself: a unit height under every wheel lifts the car as a whole, so every position state rises by one
    and nothing else changes (on a level road the springs are as loaded as on flat ground)."""
    core = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point").unwrapped.core
    phys, fleet = core.phys[0], core.fleet
    G = fleet.static_map(phys)
    heights = np.random.default_rng(3).normal(0.0, 0.01, (500, G.shape[0]))
    batch = fleet.static_states(phys, heights)
    for i in range(0, 500, 7):
        np.testing.assert_array_equal(fleet.static_states(phys, heights[i : i + 1])[0], batch[i])
    hand = sum(heights[:, k : k + 1] * G[k] for k in range(G.shape[0]))  # NumPy's products, summed in order
    np.testing.assert_array_equal(batch, hand)
    np.testing.assert_allclose(batch, heights @ G, rtol=0.0, atol=1e-14 * np.abs(heights).max())
    flat = np.zeros((1, G.shape[0]))
    level = fleet.static_states(phys, flat + 1.0)[0] - fleet.static_states(phys, flat)[0]
    car = phys.model.car
    want = np.zeros(G.shape[1])  # velocities and the comfort filters' states: 0 at rest
    dofs = (*car.body_dofs, *car.dof_names[len(car.body_dofs) :])  # heave, pitch, roll, then the wheels
    want[: car.n_dof] = [0.0 if dof in ("pitch", "roll") else 1.0 for dof in dofs]
    np.testing.assert_allclose(level, want, rtol=0.0, atol=1e-12)
