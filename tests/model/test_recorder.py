"""model.recorder: the equally spaced record equals the linear interpolation of every step's state."""
import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import NodeGenericODE2, ObjectGenericODE2

from model.recorder import Recorder


@pytest.mark.parametrize("steps_per_output, solver", [(3, "VelocityVerlet"), (2.5, "GeneralizedAlpha"),
                                                      (0.4, "RK44"), (1, "GeneralizedAlpha")])
def test_record_is_the_interpolation_of_every_step(steps_per_output, solver):
    # an oscillator (x = cos 2 pi 50 t: linear interpolation between states that are not
    # neighbours would be visibly wrong); the recorder reads only some states, the reference all
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0], initialCoordinates=[1.0],
                                       initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.eye(1),
                                    stiffnessMatrix=np.eye(1) * (2 * np.pi * 50) ** 2))
    mbs.Assemble()
    h = 1e-4
    rec = Recorder(mbs, steps_per_output * h, [0], [0], check=lambda q, qd: "", check_every=4)
    every = []

    def state(m, configuration):
        sd = m.systemData
        return sd.GetTime(configuration), sd.GetODE2Coordinates()[0], sd.GetODE2Coordinates_t()[0]

    def pre_step(m, t):                  # the state is that of the step's start
        every.append(state(m, exu.ConfigurationType.StartOfStep))
        return rec.pre_step(m, t)

    mbs.SetPreStepUserFunction(pre_step)
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps, ss.timeIntegration.endTime = 300, 300 * h
    ss.timeIntegration.verboseMode, ss.solution.file.write = 0, False
    assert mbs.SolveDynamic(ss, solverType=getattr(exu.DynamicSolverType, solver))
    rec.finish(mbs)
    every.append(state(mbs, exu.ConfigurationType.Current))
    out = rec.arrays()
    t, x, v = np.array(every).T
    assert t[-1] == pytest.approx(300 * h) and len(out["t"]) == int(np.floor(300 / steps_per_output + 1e-9)) + 1
    assert np.allclose(out["q"][:, 0], np.interp(out["t"], t, x), rtol=0, atol=1e-12)
    assert np.allclose(out["qd"][:, 0], np.interp(out["t"], t, v), rtol=0, atol=1e-9)
    # against the exact motion (measured 1.2e-4 to 6.8e-4: interpolation and integration errors); a sample
    # labelled one step late would be off by up to omega h = 0.031
    omega = 2 * np.pi * 50
    assert np.max(np.abs(out["q"][:, 0] - np.cos(omega * out["t"]))) < 3e-3
    if steps_per_output >= 1:
        assert rec.checked > rec.steps - 2 * rec.check_every        # divergence checks kept going
