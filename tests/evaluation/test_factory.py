"""Python factories ``package.module:function`` as policies of ``evaluate`` and ``benchmark``."""

from __future__ import annotations

import numpy as np
import pytest

from suspension_env.benchmark.run import information_of
from suspension_env.evaluation import evaluate
from suspension_env.tasks import get_task


def test_a_factory_declaring_the_state_observation_drives_the_same_episodes_as_the_controller():
    ev = evaluate("quarter_class_c", ["tests.support:textbook_lqr", "textbook:lqr"], episodes=2, seed=5100,
                  plots=False, progress=False)
    assert np.array_equal(ev.results["tests.support:textbook_lqr"].returns, ev.results["textbook:lqr"].returns)
    assert information_of("tests.support:textbook_lqr", get_task("quarter_class_c")) == "no_preview"


@pytest.mark.parametrize(("spec", "match"), [
    ("tests.nowhere:make", r"--policy: the factory 'tests.nowhere:make': module 'tests.nowhere' cannot be imported"),
    ("tests.support:missing", r"--policy: the factory 'tests.support:missing': 'tests.support' has no callable "
                              r"'missing'"),
    ("tests.support:NOT_CALLABLE", r"has no callable 'NOT_CALLABLE'"),
    ("tests.support:not_a_policy", r"--policy: the factory 'tests.support:not_a_policy' returned object, which has "
                                   r"no predict"),
    ("textbook:pid", r"--policy: 'textbook:pid': textbook:<name> takes a baseline name"),
])
def test_a_bad_factory_is_named(spec, match):
    with pytest.raises(ValueError, match=match):
        evaluate("quarter_class_c", [spec], episodes=1, seed=5100, plots=False, progress=False)
