"""Comfort reactions to vibration in public transport (ISO 2631-1:1997 Annex C).

The standard gives overlapping ranges of the overall weighted r.m.s.
acceleration :math:`a_w` (m/s^2) with the likely reaction of passengers:

=========================  ===================
:math:`a_w` (m/s^2)        reaction
=========================  ===================
less than 0.315            not uncomfortable
0.315 to 0.63              a little uncomfortable
0.5 to 1                   fairly uncomfortable
0.8 to 1.6                 uncomfortable
1.25 to 2.5                very uncomfortable
greater than 2             extremely uncomfortable
=========================  ===================

The ranges "x to y" are taken as closed, ``x <= a_w <= y``; "less than" and
"greater than" are strict.
"""

from __future__ import annotations

import math

from suspension_env.validation import check_real

__all__ = ["COMFORT_BANDS", "comfort_reactions"]

_INF = math.inf

#: ``(label, lower, upper)`` in m/s^2, in the order of the standard.
COMFORT_BANDS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, _INF),
)


def comfort_reactions(aw: float) -> tuple[str, ...]:
    """Likely comfort reactions for an overall weighted r.m.s. acceleration.

    Parameters
    ----------
    aw : float
        Overall weighted r.m.s. acceleration in m/s^2 (finite, >= 0), e.g. the
        vector sum of the axis values of :func:`~suspension_env.iso2631.metrics.weighted_rms`.

    Returns
    -------
    tuple of str
        Every label of :data:`COMFORT_BANDS` whose range contains ``aw``, in
        the standard's order; one or two labels since the ranges overlap.

    Examples
    --------
    >>> comfort_reactions(0.55)
    ('a little uncomfortable', 'fairly uncomfortable')
    """
    a = check_real("aw", aw, 0.0, allowed="a finite real number >= 0 in m/s^2")
    labels = []
    for label, lo, hi in COMFORT_BANDS:
        if lo == 0.0:  # "less than 0.315"
            inside = a < hi
        elif hi == _INF:  # "greater than 2"
            inside = a > lo
        else:
            inside = lo <= a <= hi
        if inside:
            labels.append(label)
    return tuple(labels)
