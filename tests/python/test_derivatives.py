"""fmi2GetDirectionalDerivative through fmpy's FMU2Slave.getDirectionalDerivative.

The same runs as tests/integration/fmu_derivatives.rs (the `fmi` crate): the surge oscillation
x = 3 + 12 sin(w t) m (period 40 s), h = 0.1 s, the derivatives of Fx, a_used and range_ratio
with respect to x, v, a at five states of each run, in every mode, against central differences
through fmpy's setReal/getReal with steps 1e-4; tolerance 1e-6 max(|analytic|, |difference|)
+ 1e-9 |Fx| (truncation below 1e-8 of an entry, rounding about 2e-12 |Fx| per unit input,
see the Rust test). The bad calls return fmi2Error with a logged reason.
"""

import math

import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmu_logging import capturing_callbacks

from test_fmu import VR_A, VR_A_USED, VR_FX, VR_MODEL, VR_USE_A, VR_V, VR_X, fmu, unzipped  # noqa: F401
from test_memory_fmu import memory_fmu, memory_unzipped  # noqa: F401

VR_RANGE_RATIO = 5
UNKNOWNS = [VR_FX, VR_A_USED, VR_RANGE_RATIO]
KNOWNS = [VR_X, VR_V, VR_A]


def inputs(t):
    w = 2.0 * math.pi / 40.0
    return [3.0 + 12.0 * math.sin(w * t), 12.0 * w * math.cos(w * t),
            -12.0 * w * w * math.sin(w * t)]


def slave(path, unzipdir, model, use_a, messages=None):
    md = read_model_description(str(path))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="Mooring",
                  instanceName="derivatives")
    if messages is None:
        f.instantiate()
    else:
        cb = capturing_callbacks(lambda status, text: messages.append(text))
        f.instantiate(callbacks=cb)
        f._keep = cb
    f.setInteger([VR_MODEL], [model])
    f.setBoolean([VR_USE_A], [use_a])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    return f


def check_run(f):
    worst, h = 0.0, 0.1
    for k in range(400):
        t = k * h
        now = inputs(t)
        f.setReal(KNOWNS, now)
        if k % 80 == 13:
            fx = abs(f.getReal([VR_FX])[0])
            for c in range(3):
                seed = [0.0, 0.0, 0.0]
                seed[c] = 1.0
                an = f.getDirectionalDerivative(UNKNOWNS, KNOWNS, seed)
                d = 1e-4

                def probe(delta):
                    x = list(now)
                    x[c] += delta
                    f.setReal(KNOWNS, x)
                    return f.getReal(UNKNOWNS)

                p, m = probe(d), probe(-d)
                f.setReal(KNOWNS, now)
                for r in range(3):
                    fd = (p[r] - m[r]) / (2.0 * d)
                    tol = 1e-6 * max(abs(an[r]), abs(fd)) + 1e-9 * fx
                    assert abs(an[r] - fd) <= tol, (t, UNKNOWNS[r], KNOWNS[c], an[r], fd)
                    worst = max(worst, abs(an[r] - fd) / tol)
                # Linear in the seed: the sum of two seeds is the sum of the derivatives.
                both = f.getDirectionalDerivative(UNKNOWNS, KNOWNS, [1.0, 2.0, 0.0])
                one = f.getDirectionalDerivative(UNKNOWNS, KNOWNS, [1.0, 0.0, 0.0])
                two = f.getDirectionalDerivative(UNKNOWNS, KNOWNS, [0.0, 1.0, 0.0])
                for r in range(3):
                    assert abs(both[r] - (one[r] + 2.0 * two[r])) <= 1e-12 * max(abs(both[r]), 1.0)
        f.doStep(t, h)
    return worst


@pytest.mark.parametrize("which,model,use_a", [
    ("v1", 1, True), ("v1", 1, False), ("v2", 1, True), ("v2", 1, False),
    ("v1", 3, True), ("v1", 2, True), ("v1", 2, False),
])
def test_matches_central_differences(fmu, unzipped, memory_fmu, memory_unzipped,  # noqa: F811
                                     which, model, use_a):
    path, d = (fmu, unzipped) if which == "v1" else (memory_fmu, memory_unzipped)
    f = slave(path, d, model, use_a)
    worst = check_run(f)
    print(f"{which} model {model} use_a {use_a}: worst |analytic - difference| / tolerance {worst:.3e}")
    f.terminate()
    f.freeInstance()


@pytest.mark.parametrize("unknown,known,reason", [
    (VR_X, VR_X, "is not an output"),
    (VR_FX, VR_FX, "is not an input"),
    (VR_FX, VR_MODEL, "is not an input"),
    (999, VR_X, "is not an output"),
])
def test_bad_references_are_errors_with_a_reason(fmu, unzipped, unknown, known, reason):  # noqa: F811
    messages = []
    f = slave(fmu, unzipped, 1, True, messages)
    with pytest.raises(Exception):
        f.getDirectionalDerivative([unknown], [known], [1.0])
    assert messages and "fmi2GetDirectionalDerivative" in messages[-1], messages
    assert reason in messages[-1], messages
    f.freeInstance()


def test_wrong_state_is_an_error_with_a_reason(fmu, unzipped):  # noqa: F811
    messages = []

    cb = capturing_callbacks(lambda status, text: messages.append(text))
    md = read_model_description(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="Mooring",
                  instanceName="early")
    f.instantiate(callbacks=cb)
    with pytest.raises(Exception):
        f.getDirectionalDerivative([VR_FX], [VR_X], [1.0])
    assert "not allowed in state instantiated" in messages[-1], messages
    f.freeInstance()


def test_capability_declared(fmu):  # noqa: F811
    md = read_model_description(str(fmu))
    assert md.coSimulation.providesDirectionalDerivative
