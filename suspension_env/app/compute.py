"""Everything the page shows, computed by the package's own functions (no copy of the dynamics here).

* the results panel: :func:`suspension_env.analysis.panel.results_panel` (modes, step response and
  the metrics of :func:`suspension_env.analysis.simulate` over the chosen road);
* the transmissibility: :func:`suspension_env.analysis.frequency_response`, for every road input
  the vehicle's tracks allow (the same road under every wheel; left and right in antiphase);
* the controllers against passive: :func:`suspension_env.evaluation.evaluate`, one seeded episode of
  the Gymnasium env that drives the vehicle (:func:`~suspension_env.envs.registration.env_id_for`),
  for every policy on the same road (10 ms control period, 2 s warm-up).

Nothing here asks the vehicle's kind: the env, its defaults, the road tracks and the outputs are read
from the vehicle's description. :func:`analyze` returns plain data (lists, floats, strings) for the
figures and the panel.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from ..analysis import ROAD_INPUTS, frequency_response
from ..analysis.panel import Panel, results_panel
from ..envs.config import EnvConfig, RoadConfig, env_config
from ..envs.scenario import ISO_START_MARGIN, events_road
from ..models import Vehicle
from ..roads import FADE_IN_DEFAULT, Road, RoadPair
from .inputs import ACTUATOR_MODE, ISO_ROAD, PRETRAINED, Scenario, env_defaults, env_for, pretrained_models

FREQUENCIES_HZ = np.logspace(math.log10(0.1), math.log10(40.0), 300)
#: stroke beyond which the linear model (no bump stops) is far outside any real suspension's travel, m
STROKE_WARNING = 0.15
AIRBORNE_WARNING = 0.2  # share of the run with a tire off the road
#: what each road input of :func:`~suspension_env.analysis.frequency_response` means, for the page
ROAD_INPUT_LABELS: dict[str, str] = {"heave": "the same road under every wheel",
                                     "roll": "left track up, right track down (antiphase)"}


@dataclass
class Analysis:
    """What one request produced: the passive panel and series, the transmissibility, the comparison.

    The passive run starts at rest with the leading wheel at ``x_start`` (m) and is measured from
    ``settle`` (s) on: 0 for road events (the car meets them from rest), a warm-up on ISO 8608 roads.
    """

    scenario: Scenario
    panel: Panel
    transmissibility: dict[str, Any]
    x_start: float = 0.0  # m
    settle: float = 0.0  # s
    comparison: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)

    @property
    def vehicle(self) -> Vehicle:
        """The description of the analysed vehicle, its seat the scenario's."""
        return self.panel.result.vehicle


def iso_warmup(speed: float) -> float:
    """Warm-up on an ISO 8608 road, s: the envs' own (2 s) after the profile's fade-in has passed the rear wheel.

    The env's random road starts at zero height and fades in over its first ``FADE_IN_DEFAULT`` m; the
    rear wheel starts ``ISO_START_MARGIN`` m into it. Measuring only after the fade-in keeps slow runs
    from reporting the comfort of a road that is not yet there.
    """
    warmup = float(EnvConfig.warmup) + max(0.0, FADE_IN_DEFAULT - ISO_START_MARGIN) / speed
    period = float(EnvConfig.control_period)
    return math.ceil(warmup / period - 1e-9) * period  # whole control periods, as the env runs it


def env_road(scenario: Scenario, cfg: EnvConfig) -> tuple[Road | RoadPair, float]:
    """The road of the env's episode seeded ``scenario.seed`` and its leading wheel's start, m."""
    env = gym.make(env_for(scenario.model)[0], config=cfg)
    try:
        env.reset(seed=scenario.seed)
        core = env.unwrapped.core  # type: ignore[attr-defined]
        return core.roads[0], float(core.x0[0])
    finally:
        env.close()


def road_inputs(vehicle: Vehicle) -> tuple[str, ...]:
    """The road inputs of :func:`~suspension_env.analysis.frequency_response` that the vehicle's tracks allow."""
    return tuple(name for name, signs in ROAD_INPUTS.items() if all(t in signs for t in vehicle.tracks))


def rotation_levers(vehicle: Vehicle) -> dict[str, float]:
    """Rotational dof -> the largest vertical motion of a body point over a corner per radian, m."""
    rows = np.abs(vehicle.corner_rows)
    return {d: float(rows[:, vehicle.dof_index(d)].max()) for d in vehicle.rotational_dofs}


def transmissibility(scenario: Scenario) -> dict[str, Any]:
    """Per road input: |xs/xr| at the seat, |xu/xr| of every wheel and, for each rotational dof, its
    angle times the lever of the farthest corner (the body's motion there), per unit road displacement."""
    vehicle = scenario.vehicle
    kw: dict[str, Any] = {"speed": scenario.speed, "point": scenario.point}
    levers = rotation_levers(vehicle)
    out: dict[str, Any] = {"f_hz": FREQUENCIES_HZ.tolist(), "levers_m": levers, "inputs": {}}
    for name in road_inputs(vehicle):
        def response(output: str, name: str = name) -> np.ndarray:
            return np.abs(frequency_response(scenario.params, FREQUENCIES_HZ, output, road_input=name, **kw))

        wheels = response("wheel_displacement").reshape(FREQUENCIES_HZ.size, -1)
        out["inputs"][name] = {
            "label": ROAD_INPUT_LABELS.get(name, name),
            "body": response("body_displacement").tolist(),
            "wheels": wheels.T.tolist(),
            "rotations": {d: (response(d) * lever).tolist() for d, lever in levers.items()},
        }
    return out


def env_config_for(scenario: Scenario) -> EnvConfig:
    """The Gymnasium env's config for the scenario: its car, road, speed, seat, actuator limit and duration,
    with the env's own defaults (its reward weights) where the page sets nothing."""
    v = scenario.speed
    if scenario.road_class is None:
        road = RoadConfig(kind="events", events=scenario.events, speed_range=(v, v))
    else:
        road = RoadConfig(kind="iso8608", classes=(scenario.road_class,), speed_range=(v, v))
    data: dict[str, Any] = {
        "vehicle": scenario.params,
        "road": road,
        "actuator": {"mode": ACTUATOR_MODE, "max_force": scenario.max_force},
        "episode_duration": scenario.duration,
        "seat": scenario.point,
    }
    if scenario.road_class is not None:
        data["warmup"] = iso_warmup(v)
    return env_config(data, defaults=env_defaults(scenario.model))


def compare(scenario: Scenario) -> tuple[dict[str, Any], list[str]]:
    """Passive and the chosen controllers, one seeded env episode each on the same road."""
    from ..evaluation import evaluate  # noqa: PLC0415

    notes: list[str] = []
    specs = ["passive"]
    shipped = [f"pretrained:{name}" for name in pretrained_models(scenario.model)]
    for c in scenario.controllers:
        if c != PRETRAINED:
            specs.append(c)
            continue
        try:
            import stable_baselines3  # noqa: F401, PLC0415
        except ImportError:
            notes += [f"{s} needs stable-baselines3 (pip install 'suspension-env[train]')" for s in shipped]
            continue
        specs += shipped
    cfg = env_config_for(scenario)
    steps = int(round(scenario.duration / cfg.control_period))

    def run(policies: list[str]) -> Any:
        return evaluate(cfg, policies, episodes=1, seed=scenario.seed, num_envs=1, plots=False, progress=False)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the "pickled code" warning of the shipped, trusted policies
        try:
            ev = run(specs)
        except ValueError:
            # find the policies that cannot drive this car (each says why), show the others
            keep = ["passive"]
            for spec in specs[1:]:
                try:
                    run(["passive", spec])
                except ValueError as exc:
                    notes.append(f"{spec} not shown: {exc}")
                else:
                    keep.append(spec)
            ev = run(keep)
    t = (np.arange(steps) + 1) * ev.control_period
    series = {}
    for name, res in ev.results.items():
        h = res.histories
        series[name] = {
            "weighted_acceleration": np.asarray(h["weighted_acceleration"][0]).tolist(),
            "body_acceleration": np.asarray(h["body_acceleration"][0]).tolist(),
            "travel": np.asarray(h["travel"][0]).reshape(steps, -1).T.tolist(),
            "tire_force": np.asarray(h["tire_force"][0]).reshape(steps, -1).T.tolist(),
            "actuator_force": np.asarray(h["actuator_force"][0]).reshape(steps, -1).T.tolist(),
        }
    rows = [{k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in r.items()} for r in ev.rows]
    for spec in shipped:
        if spec.split(":", 1)[1] in ev.results:
            notes.append(f"{spec} was trained on its own road and vehicle (see suspension_env/pretrained); here it "
                         "drives the car and road above unchanged")
    return {"t": t.tolist(), "series": series, "rows": rows, "control_period": ev.control_period}, notes


def analyze(scenario: Scenario) -> Analysis:
    """The passive results panel and series, the transmissibility and the controller comparison.

    Road events: the car meets them from rest (the events start ahead of the leading wheel); an event
    on one side is a pair of tracks. ISO 8608: the env's own road of the seeded episode (two coherent
    tracks for a vehicle with left and right wheels), driven from the same start and measured after the
    same warm-up as the env, so the panel and the passive row of the comparison describe one run.
    """
    x_start, settle = 0.0, 0.0
    if scenario.road_type != ISO_ROAD:
        road: Road | RoadPair = events_road(scenario.events)
    else:
        settle = iso_warmup(scenario.speed)
        road, x_start = env_road(scenario, env_config_for(scenario))
    panel = results_panel(scenario.params, road, scenario.speed, settle + scenario.duration, x_start=x_start,
                          point=scenario.point, settle=settle)
    out = Analysis(scenario, panel, transmissibility(scenario), x_start, settle)
    out.notes += warnings_for(out)
    if scenario.controllers:
        out.comparison, notes = compare(scenario)
        out.notes += notes
    return out


def warnings_for(a: Analysis) -> list[str]:
    """Notes on results that the model's assumptions make doubtful, or on a road the car never meets."""
    s, v = a.scenario, a.panel.values
    notes = []
    if s.events:
        ev = s.events[0]
        travelled = s.speed * s.duration
        if travelled < ev["start"]:
            notes.append(f"the car travels {travelled:.3g} m in {s.duration:g} s and never reaches the road event, "
                         f"which starts {ev['start']:g} m ahead: increase the speed or the duration")
    if v["max_stroke_mm"] > STROKE_WARNING * 1e3:
        notes.append(f"max stroke {v['max_stroke_mm']:.0f} mm: beyond any real suspension travel; this model has "
                     "linear springs and no bump stops, so the run is outside its validity")
    airborne = max(v["time_airborne_s"]) / s.duration
    if airborne > AIRBORNE_WARNING:
        notes.append(f"a tire is off the road {100 * airborne:.0f} % of the time: the car is jumping, far outside "
                     "the regime the comfort and contact metrics are meant for")
    return notes
