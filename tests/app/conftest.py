"""Fixtures of the app's tests: ``carrier_file``, the 4-axle single-track vehicle of ``tests/test_truck.py`` (a
vehicle of the tests' own) as a YAML file."""

from __future__ import annotations

from ..test_truck import carrier_file  # noqa: F401 - the fixture, shared with the truck's own tests
