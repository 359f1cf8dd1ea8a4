"""Live state views (common.exustate): they follow Exudyn's state through a solve, a state write and a
re-assembly (the reference is Exudyn's own copying getter)."""
import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateSpringDamper,
    MarkerNodeCoordinate,
    NodePoint,
    NodePointGround,
    ObjectMassPoint,
)

from common.exustate import ode2_views

CUR = exu.ConfigurationType.Current


def _oscillator():
    mbs = exu.SystemContainer().AddSystem()
    n = mbs.AddNode(NodePoint(referenceCoordinates=[0, 0, 0], initialCoordinates=[0.01, 0, 0]))
    mbs.AddObject(ObjectMassPoint(physicsMass=2.0, nodeNumber=n))
    g = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    for c in range(3):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n, coordinate=c))
        mbs.AddObject(CoordinateSpringDamper(markerNumbers=[g, m], stiffness=800.0, damping=0.1))
    mbs.Assemble()
    return mbs


def _copies(mbs):
    sd = mbs.systemData
    return sd.GetODE2Coordinates(CUR), sd.GetODE2Coordinates_t(CUR), sd.GetODE2Coordinates_tt(CUR)


def test_views_follow_the_state_through_solves_writes_and_reassembly():
    mbs = _oscillator()
    views = ode2_views(mbs)
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps, ss.timeIntegration.endTime = 50, 0.05
    ss.solution.file.write, ss.timeIntegration.verboseMode = False, 0
    seen = []

    def pre_step(mbs_, t):                   # inside a solve, at every step
        seen.append(all(np.array_equal(v, c) for v, c in zip(views, _copies(mbs_))))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    mbs.SolveDynamic(ss)
    assert len(seen) == 50 and all(seen)
    assert views[0][0] != 0.01 and np.array_equal(views[0], _copies(mbs)[0])    # it moved, the view with it
    mbs.systemData.SetODE2Coordinates([0.02, 0.0, 0.0], CUR)
    assert views[0][0] == 0.02
    mbs.Assemble()
    mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.RK44)
    assert all(np.array_equal(v, c) for v, c in zip(views, _copies(mbs)))
