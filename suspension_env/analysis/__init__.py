"""Passive analysis: modes, frequency responses, simulation, step response, reference solver."""

from .frequency_response import OUTPUTS, ROAD_INPUTS, frequency_response
from .modes import Mode, approximate_frequencies, bounce_mode, mode_names, modes
from .simulate import SimulationResult, simulate
from .step_response import StepResponse, response_type, step_response

__all__ = [
    "OUTPUTS",
    "ROAD_INPUTS",
    "Mode",
    "SimulationResult",
    "StepResponse",
    "approximate_frequencies",
    "bounce_mode",
    "frequency_response",
    "mode_names",
    "modes",
    "response_type",
    "simulate",
    "step_response",
]
