"""The FMU's validity domain and its FMU states, through fmpy (docs/fmu.md, "Validity").

* Mooring.fmu and Vessel.fmu (examples/vessel) in one process: each refuses the other's FMU
  states with fmi2Error and a logged reason, and still takes its own.
* Each model of Mooring.fmu (examples/slack.json) refuses a pose or step outside its validity
  with fmi2Error and a logged reason instead of returning a force a master would apply.

Run by `make test` (MOORING_FMU, MOORING_MEMORY_FMU, MOORING_SPREAD8_FMU, MOORING_VESSEL_FMU).
"""

import os
import subprocess
from ctypes import byref, c_size_t, create_string_buffer
import sys
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from fmu_logging import capturing_callbacks

ROOT = Path(__file__).resolve().parents[2]
VR_X, VR_V, VR_FX, VR_MODEL = 0, 1, 3, 10
EQUIVALENT, LUMPED_MASS, QUASI_STATIC = 1, 2, 3


def _path(var, default):
    p = Path(os.environ.get(var, default))
    return p if p.is_absolute() else ROOT / p


@pytest.fixture(scope="module")
def mooring_fmu():
    p = _path("MOORING_FMU", "target/fmu/Mooring.fmu")
    assert p.is_file(), f"{p} does not exist: make fmu-package"
    return p


@pytest.fixture(scope="module")
def vessel_fmu():
    p = _path("MOORING_VESSEL_FMU", "target/fmu/vessel/Vessel.fmu")
    if not p.is_file():
        subprocess.run([sys.executable, str(ROOT / "examples/vessel/build_fmus.py"),
                        "--out", str(p.parent)], check=True, cwd=ROOT)
    return p


class Host:
    """One FMU instantiated by fmpy with a capturing logger, initialised at rest."""

    def __init__(self, path, tmp, name, log, model=None):
        md = read_model_description(str(path))
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), str(tmp / name)),
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.callbacks = capturing_callbacks(lambda status, text: log.append((status, text)))
        self.slave.instantiate(callbacks=self.callbacks)
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        if model is not None:
            self.slave.setInteger([VR_MODEL], [model])
        self.slave.exitInitializationMode()


def refused(log, call, *words):
    """`call()` raises fmpy's error for fmi2Error and a logged error names all `words`."""
    n = len(log)
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == 3, f"status {e.value.status}"
    errors = [text for status, text in log[n:] if status >= 3]
    assert any(all(w in text for w in words) for text in errors), errors
    return errors


def test_each_fmu_refuses_the_other_fmus_states(mooring_fmu, vessel_fmu, tmp_path):
    log = []
    mooring = Host(mooring_fmu, tmp_path, "mooring", log)
    vessel = Host(vessel_fmu, tmp_path, "vessel", log)
    for fmu in (mooring, vessel):
        fmu.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
    states = {id(mooring): mooring.slave.getFMUstate(), id(vessel): vessel.slave.getFMUstate()}
    for fmu, other in ((mooring, vessel), (vessel, mooring)):
        own, foreign = states[id(fmu)], states[id(other)]
        s = fmu.slave
        for name, call in [
            ("fmi2SetFMUstate", lambda: s.setFMUstate(foreign)),
            ("fmi2SerializedFMUstateSize",
             lambda: s.fmi2SerializedFMUstateSize(s.component, foreign, byref(c_size_t()))),
            ("fmi2SerializeFMUstate",
             lambda: s.fmi2SerializeFMUstate(s.component, foreign, create_string_buffer(256), 256)),
            ("fmi2FreeFMUstate", lambda: s.freeFMUstate(foreign)),
        ]:
            refused(log, call, name, "not a live state")
            s.setFMUstate(own)  # out of the error state
    # Each still takes, serialises and frees its own state, and steps on.
    for fmu in (mooring, vessel):
        s, own = fmu.slave, states[id(fmu)]
        s.setFMUstate(own)
        assert len(s.serializeFMUstate(own)) > 0
        s.freeFMUstate(own)
        s.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.1)
        s.terminate()
        s.freeInstance()


def test_lumped_mass_refuses_a_pose_its_lines_cannot_follow(mooring_fmu, tmp_path):
    """x jumps to 40 m: the fairlead's segment would be strained beyond 0.5."""
    log = []
    s = Host(mooring_fmu, tmp_path, "lumped", log, LUMPED_MASS).slave
    assert abs(s.getReal([VR_FX])[0]) < 1e7
    s.setReal([VR_X], [40.0])
    refused(log, lambda: s.getReal([VR_FX]), "strained", "strain limit 0.5")


def test_quasi_static_refuses_poses_beyond_the_strain_limit(mooring_fmu, tmp_path):
    log = []
    s = Host(mooring_fmu, tmp_path, "qs", log, QUASI_STATIC).slave
    s.setReal([VR_X], [1e6])
    refused(log, lambda: s.getReal([VR_FX]), "strain limit")
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setInteger([VR_MODEL], [QUASI_STATIC])
    s.exitInitializationMode()
    s.setReal([VR_V], [0.1])
    refused(log, lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e300),
            "the end of the step", "beyond the")


@pytest.mark.parametrize("var,default", [
    ("MOORING_FMU", "target/fmu/Mooring.fmu"),
    ("MOORING_MEMORY_FMU", "target/fmu/MooringMemory.fmu"),
    ("MOORING_SPREAD8_FMU", "target/fmu/spread8/Spread8.fmu"),
])
def test_equivalent_refuses_far_beyond_its_identified_range(var, default, tmp_path):
    """The polynomial, the memory model and the spread's composed model at x = 70 m, three
    times the identified range (the composed model refuses its own loads, per line)."""
    log = []
    s = Host(_path(var, default), tmp_path, "eq", log, EQUIVALENT).slave
    s.setReal([VR_X], [70.0])
    refused(log, lambda: s.getReal([VR_FX]), "range_ratio", "beyond the 2")


def test_absurd_coefficients_are_refused(mooring_fmu, tmp_path):
    """A tuned coefficient of 1e300: a force no line could apply within its strain limit."""
    log = []
    s = Host(mooring_fmu, tmp_path, "coef", log, EQUIVALENT).slave
    s.setReal([VR_X], [1.0])
    assert abs(s.getReal([VR_FX])[0]) < 1e7
    s.setReal([100], [1e300])
    refused(log, lambda: s.getReal([VR_FX]), "no mooring of these lines can apply")
