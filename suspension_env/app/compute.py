"""Everything the page shows, computed by the package's own functions (no copy of the dynamics here).

* the results panel: :func:`suspension_env.analysis.panel.results_panel` (modes, step response and
  the metrics of :func:`suspension_env.analysis.simulate` over the chosen road);
* the transmissibility: :func:`suspension_env.analysis.frequency_response`;
* the controllers against passive: :func:`suspension_env.evaluation.evaluate`, one seeded episode of
  the Gymnasium env for every policy on the same road (10 ms control period, 2 s warm-up).

:func:`analyze` returns plain data (lists, floats, strings) for the figures and the panel.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..analysis import frequency_response
from ..analysis.panel import Panel, results_panel
from ..envs.config import RoadConfig, env_config
from ..envs.half_car import HALF_CAR_DEFAULTS
from ..envs.scenario import events_road
from ..models import HalfCarParams, wheel_offsets
from ..roads import ISO8608, Road
from .inputs import PRETRAINED, Scenario

FREQUENCIES_HZ = np.logspace(math.log10(0.1), math.log10(40.0), 300)
ANIMATION_FPS = 25.0
ISO_FADE_IN = 10.0  # m, the ISO road's raised-cosine fade-in (the car starts on it at rest)
ISO_AHEAD = 5.0  # m of ISO road synthesized beyond the leading wheel's last position (drawn ahead of the car)


@dataclass
class Analysis:
    """What one request produced: the passive panel and series, the transmissibility, the comparison."""

    scenario: Scenario
    panel: Panel
    transmissibility: dict[str, Any]
    comparison: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def passive_road(scenario: Scenario) -> Road:
    """The road of the passive analysis: the scenario's events, or its seeded ISO 8608 profile."""
    if scenario.road_class is None:
        return events_road(scenario.events)
    behind = -min(float(np.min(wheel_offsets(scenario.params))), 0.0)
    length = scenario.speed * scenario.duration + behind + ISO_FADE_IN + ISO_AHEAD
    return ISO8608(scenario.road_class, length=length, seed=scenario.seed, start=-(behind + 1.0), fade_in=ISO_FADE_IN)


def transmissibility(scenario: Scenario) -> dict[str, Any]:
    """|xs/xr| at the body point and |xu/xr| of every wheel, per unit road displacement."""
    half = isinstance(scenario.params, HalfCarParams)
    kw: dict[str, Any] = {"speed": scenario.speed, "point": scenario.point} if half else {}
    body = np.abs(frequency_response(scenario.params, FREQUENCIES_HZ, "body_displacement", **kw))
    wheel = np.abs(frequency_response(scenario.params, FREQUENCIES_HZ, "wheel_displacement", **kw))
    wheel = wheel.reshape(FREQUENCIES_HZ.size, -1)
    return {"f_hz": FREQUENCIES_HZ.tolist(), "body": body.tolist(), "wheels": wheel.T.tolist()}


def _env_config(scenario: Scenario) -> Any:
    v = scenario.speed
    if scenario.road_class is None:
        road = RoadConfig(kind="events", events=scenario.events, speed_range=(v, v))
    else:
        road = RoadConfig(kind="iso8608", classes=(scenario.road_class,), speed_range=(v, v))
    half = isinstance(scenario.params, HalfCarParams)
    data: dict[str, Any] = {
        "vehicle": scenario.params,
        "road": road,
        "actuator": {"mode": "active", "max_force": scenario.max_force},
        "episode_duration": scenario.duration,
    }
    if half:
        data["seat"] = scenario.point
    return env_config(data, defaults=HALF_CAR_DEFAULTS if half else None)


def compare(scenario: Scenario) -> tuple[dict[str, Any], list[str]]:
    """Passive and the chosen controllers, one seeded env episode each on the same road."""
    from ..evaluation import evaluate  # noqa: PLC0415

    notes: list[str] = []
    specs = ["passive"]
    for c in scenario.controllers:
        if c == "pretrained":
            name = PRETRAINED[scenario.model]
            try:
                import stable_baselines3  # noqa: F401, PLC0415
            except ImportError:
                notes.append(f"pretrained:{name} needs stable-baselines3 (pip install 'suspension-env[train]')")
                continue
            specs.append(f"pretrained:{name}")
        else:
            specs.append(c)
    cfg = _env_config(scenario)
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
    if "pretrained" in scenario.controllers and any(s.startswith("pretrained:") for s in ev.results):
        notes.append(f"pretrained:{PRETRAINED[scenario.model]} was trained on its own road and vehicle "
                     "(see suspension_env/pretrained); here it drives the car and road above unchanged")
    return {"t": t.tolist(), "series": series, "rows": rows, "control_period": ev.control_period}, notes


def analyze(scenario: Scenario) -> Analysis:
    """The passive results panel and series, the transmissibility and the controller comparison."""
    road = passive_road(scenario)
    panel = results_panel(scenario.params, road, scenario.speed, scenario.duration, point=scenario.point)
    out = Analysis(scenario, panel, transmissibility(scenario))
    if scenario.controllers:
        out.comparison, out.notes = compare(scenario)
    return out
