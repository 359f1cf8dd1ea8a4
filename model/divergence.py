"""What counts as a diverged bearing state, and the error a run stops with (rig and vehicle)."""
from __future__ import annotations

import math

import numpy as np


class DivergenceError(RuntimeError):
    """The integration blew up; the message names the time, the bearing and the quantity;
    ``record`` holds the histories computed up to there (or None)."""

    record = None


#: relative ring displacement [m] beyond which the state is unphysical (contact deformations
#: are tens of micrometres; the clearances a few hundred)
MAX_RING_DISPLACEMENT = 2e-3
#: simulated time [s] between two divergence checks of the state
CHECK_INTERVAL = 2e-4


def describe(q, qd, el) -> str:
    ring = el.ring_state(np.asarray(q), np.asarray(qd))
    return (f"ring displacement {np.round(ring[:3] * 1e6, 3).tolist()} um, tilt {np.round(ring[3:5], 6).tolist()} rad, "
            f"inner-ring speed {ring[10]:.4g} rad/s")


def divergence(q, qd, el) -> str:
    """Empty if the state is plausible, otherwise what diverged (cheap: called every
    ``CHECK_INTERVAL``)."""
    # one scalar for all coordinates (numpy's small reductions cost microseconds each: q.dot(q) is the cheapest)
    if not math.isfinite(q.dot(q) + qd.dot(qd)):
        bad = np.flatnonzero(~(np.isfinite(q) & np.isfinite(qd)))
        if bad.size:
            return f"non-finite coordinate {int(bad[0])} of the bearing element"
        return f"coordinates beyond the floating-point range of their squares: {describe(q, qd, el)}"
    dx, dy, dz = el.ring_displacement(q, qd)          # a seated ring's centre may sit off its node
    if max(abs(dx), abs(dy), abs(dz)) > MAX_RING_DISPLACEMENT:
        return f"penetration far beyond the physical range: {describe(q, qd, el)}"
    return ""
