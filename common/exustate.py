"""Live views of an assembled Exudyn system's current ODE2 state.

``SystemData.GetODE2Coordinates(configuration, copy=False)`` (and ``_t``, ``_tt``) returns a numpy
array over Exudyn's own vector: reading it later costs no call into Exudyn and copies nothing
(one call costs 1.5-1.8 us, copying or not).  Exudyn moves such a vector only to grow it
(``ResizableVector::SetNumberOfItems``), so a view stays valid through solves, state writes and
re-assembly for as long as the system keeps its number of coordinates (measured with 1.13.6:
tests/test_common_exustate.py).
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

_CUR = exu.ConfigurationType.Current


def ode2_views(mbs) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Views of the current ODE2 coordinates, velocities and accelerations of ``mbs`` (assembled):
    writable, so treat them as read-only; index them (a copy) to keep a value."""
    sd = mbs.systemData
    return (sd.GetODE2Coordinates(_CUR, copy=False), sd.GetODE2Coordinates_t(_CUR, copy=False),
            sd.GetODE2Coordinates_tt(_CUR, copy=False))
