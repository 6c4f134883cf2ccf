"""Shared fixtures: named vehicles with parameters typed in from the source documents; the xdist groups."""

from __future__ import annotations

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


def pytest_collection_modifyitems(config, items):
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        if path in RAY_MODULES:
            item.add_marker(pytest.mark.xdist_group("ray"))
