"""A vehicle file that gives a field twice is refused, naming the key (issue 28: duplicate YAML keys, the last
silently won)."""

from __future__ import annotations

import pytest

from suspension_env.models import load_vehicle


def test_a_vehicle_file_with_a_duplicate_key_is_refused(tmp_path):
    path = tmp_path / "car.yaml"
    path.write_text("type: quarter_car\nms: 350\nmu: 50\nks: 20000\nkt: 180000\ncs: 1500\nks: 25000\n")
    with pytest.raises(ValueError, match=r"(?s)car\.yaml.*duplicate key .ks."):
        load_vehicle(str(path))
    path.write_text("type: quarter_car\nms: 350\nmu: 50\nks: 20000\nkt: 180000\ncs: 1500\n")
    assert load_vehicle(str(path)).ks == 20000
