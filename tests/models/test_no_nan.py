"""Property test: no parameter set in the physical range produces a non-finite state."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from suspension_env.analysis.simulate import simulate
from suspension_env.models import FullCarParams, HalfCarParams, QuarterCarParams
from suspension_env.roads import Flat, HalfSineBump, Pothole, RoadPair


def logu(lo, hi):
    return st.floats(np.log(lo), np.log(hi)).map(np.exp)


quarter = st.builds(
    QuarterCarParams,
    ms=logu(50, 2000), mu=logu(5, 300), ks=logu(5e3, 2e5), kt=logu(5e4, 2e6),
    cs=st.one_of(st.just(0.0), logu(10, 2e4)), ct=st.one_of(st.just(0.0), logu(1, 2e3)),
)
half = st.builds(
    HalfCarParams,
    ms=logu(200, 3000), iy=logu(100, 5000), muf=logu(10, 200), mur=logu(10, 200),
    kf=logu(5e3, 2e5), kr=logu(5e3, 2e5), cf=logu(10, 1e4), cr=logu(10, 1e4),
    ktf=logu(5e4, 2e6), ktr=logu(5e4, 2e6), ctf=logu(1, 1e3), ctr=logu(1, 1e3),
    lf=st.floats(0.5, 2.0), lr=st.floats(0.5, 2.0),
)
full = st.builds(
    FullCarParams,
    ms=logu(300, 3000), ix=logu(50, 2000), iy=logu(100, 5000), muf=logu(10, 150), mur=logu(10, 150),
    kf=logu(5e3, 2e5), kr=logu(5e3, 2e5), cf=logu(10, 1e4), cr=logu(10, 1e4),
    ktf=logu(5e4, 2e6), ktr=logu(5e4, 2e6), ctf=logu(1, 1e3), ctr=logu(1, 1e3),
    lf=st.floats(0.5, 2.0), lr=st.floats(0.5, 2.0), tf=st.floats(1.0, 2.0), tr=st.floats(1.0, 2.0),
    karb_f=st.one_of(st.just(0.0), logu(1e3, 1e5)), karb_r=st.one_of(st.just(0.0), logu(1e3, 1e5)),
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(params=st.one_of(quarter, half, full), height=st.floats(0.01, 0.3), speed=st.floats(2.0, 40.0),
       one_sided=st.booleans())
def test_simulation_stays_finite(params, height, speed, one_sided):
    road = HalfSineBump(height=height, length=0.8, start=1.0) + Pothole(depth=height, length=0.6, start=4.0)
    if one_sided and isinstance(params, FullCarParams):
        road = RoadPair(road, Flat())  # the left wheels only: roll and the anti-roll bars at work
    r = simulate(params, road, speed, duration=0.8)
    assert np.all(np.isfinite(r.x)) and np.all(np.isfinite(r.xdot))
    assert np.all(r.tire_force >= 0.0)
