"""The comparison figure's colours (``suspension_env.app.figures.series_colors``)."""

from __future__ import annotations

from suspension_env.app.figures import COLORS, PRETRAINED_COLORS, series_colors


def test_two_pretrained_policies_are_drawn_in_different_colours_and_baselines_in_their_own():
    names = ["passive", "skyhook", "lqr", "pretrained:quarter_active", "pretrained:quarter_active_dagger"]
    colors = series_colors(names)
    assert len(set(colors.values())) == len(names)  # every line told apart
    assert all(colors[n] == COLORS[n] for n in ("passive", "skyhook", "lqr"))
    assert not set(PRETRAINED_COLORS) & set(COLORS.values())  # a pretrained line never takes a baseline's colour
