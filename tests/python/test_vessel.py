"""The moored-vessel co-simulation example (examples/vessel): both masters, both models.

Mooring.fmu: env MOORING_FMU, default target/fmu/Mooring.fmu (build it with `make fmu`).
A short case (DURATION s simulated, communication step 0.1 s); the whole file takes well under
2 minutes. The tolerances are the differences measured on this case with margin (README.md,
"Measured"), so a change of the models or of the coupling that moves the response fails here.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "vessel"))

import build_fmus  # noqa: E402
import masters  # noqa: E402
import vessel_case as vc  # noqa: E402

DURATION = 300.0  # s simulated
DT = 0.1  # s communication step

# Measured on this case (examples/vessel/README.md, Python master, 300 s at 0.1 s): the surge
# of lumped_mass - equivalent has RMS 0.467 m and peak 1.307 m (mostly the equivalent model's
# a3, identified at wave frequency, over-damping the slow drift). Tolerances = measured x 1.5;
# an equivalent model with a1 x 1.3 gives RMS 1.17 m / peak 3.49 m and is rejected.
TOL_MODELS_RMS = 0.70  # m
TOL_MODELS_PEAK = 2.0  # m
# The two masters integrate the same discrete coupled system: round-off only.
TOL_MASTERS = 1e-6  # m
# Halving the communication step (measured 0.003 m for both models), the other loop
# handlings (0.006 m).
TOL_STEP = 0.05  # m
# libcosim (reads Fx right after doStep, i.e. the end-of-step force) vs the Python master (sets
# the new inputs first): measured 2.4e-4 m (equivalent), 1.4e-5 m (lumped_mass).
TOL_LIBCOSIM = 1e-3  # m


@pytest.fixture(scope="module")
def mooring_fmu() -> str:
    p = Path(os.environ.get("MOORING_FMU", ROOT / "target" / "fmu" / "Mooring.fmu"))
    if not p.is_file():
        pytest.fail(f"Mooring.fmu not found at {p}: build it with `make fmu` "
                    "(or point the environment variable MOORING_FMU at it)", pytrace=False)
    return str(p)


@pytest.fixture(scope="module")
def vessel_fmu(tmp_path_factory) -> str:
    lib = build_fmus.cargo_build()
    return str(build_fmus.build_vessel(lib, tmp_path_factory.mktemp("vessel"), vc.Case()))


@pytest.fixture(scope="module")
def runs(mooring_fmu, vessel_fmu) -> dict:
    out = {}
    for model in ("equivalent", "lumped_mass"):
        out["python", model] = masters.run_python(mooring_fmu, model, "delayed", DT, DURATION)
        out["libcosim", model] = masters.run_cosim(mooring_fmu, vessel_fmu, model, "delayed", DT, DURATION)
        out["python-stale", model] = masters.run_python(mooring_fmu, model, "delayed", DT, DURATION, read="stale")
    return out


def test_mooring_fmu_interface(mooring_fmu):
    info = masters.mooring_info(mooring_fmu)
    for name in ("x", "v", "a", "Fx", "model", "use_acceleration_input", "a1", "a4"):
        assert name in info.vr, f"Mooring.fmu has no variable {name}"


@pytest.mark.parametrize("master", ["python", "libcosim"])
@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_run_completes_and_is_bounded(runs, master, model):
    r = runs[master, model]
    n = int(round(DURATION / DT))
    assert len(r["t"]) == n + 1
    for k in ("x", "v", "Fx"):
        assert np.all(np.isfinite(r[k])), f"{master}/{model}: non-finite {k}"
    # the vessel moves (the excitation reaches it) and stays within the case's envelope
    assert np.ptp(r["x"]) > 1.0
    assert np.max(np.abs(r["x"])) < 40.0
    # the mooring restores: Fx is strongly anti-correlated with the offset
    assert np.corrcoef(r["x"], r["Fx"])[0, 1] < -0.8
    assert r["wall"] > 0


@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_libcosim_reproduces_the_python_master(runs, model):
    """libcosim computes the same discrete system as the Python master when the latter reads
    Fx as libcosim does (right after doStep, before the new inputs): round-off only."""
    c = masters.compare(runs["python-stale", model], runs["libcosim", model], "x")
    assert c["peak_diff"] < TOL_MASTERS, f"{model}: Python master and libcosim differ by {c['peak_diff']:.3g} m"


@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_libcosim_close_to_python(runs, model):
    """libcosim reads Fx right after doStep: Mooring.fmu must then give the end-of-step force
    (fmi 235af09; before it, the lumped-mass run injected energy and diverged, README)."""
    c = masters.compare(runs["python", model], runs["libcosim", model], "x")
    assert c["peak_diff"] < TOL_LIBCOSIM, f"{model}: libcosim and the Python master differ by {c['peak_diff']:.3g} m"


def test_models_agree(runs):
    c = masters.compare(runs["python", "equivalent"], runs["python", "lumped_mass"], "x")
    assert c["rms_diff"] < TOL_MODELS_RMS, f"surge RMS difference {c['rms_diff']:.4g} m >= {TOL_MODELS_RMS} m"
    assert c["peak_diff"] < TOL_MODELS_PEAK, f"surge peak difference {c['peak_diff']:.4g} m >= {TOL_MODELS_PEAK} m"


@pytest.mark.parametrize("master", ["python", "libcosim"])
@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_mooring_dissipates(runs, master, model):
    """A passive mooring only takes energy from the vessel."""
    import run

    assert run.work(runs[master, model]) < 0.0


def test_models_comparison_can_fail(mooring_fmu, runs):
    """The tolerance discriminates: an equivalent model with a 30 % stiffer a1 is rejected."""
    info = masters.mooring_info(mooring_fmu)
    a1 = float(info.start["a1"])
    r = masters.run_python(mooring_fmu, "equivalent", "delayed", DT, DURATION, coefficients={"a1": 1.3 * a1})
    c = masters.compare(runs["python", "lumped_mass"], r, "x")
    assert c["rms_diff"] > TOL_MODELS_RMS or c["peak_diff"] > TOL_MODELS_PEAK


@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_coupling_converges_with_the_step(mooring_fmu, runs, model):
    half = masters.run_python(mooring_fmu, model, "delayed", DT / 2, DURATION)
    c = masters.compare(runs["python", model], half, "x")
    assert c["peak_diff"] < TOL_STEP, f"{model}: dt/2 changes the surge by {c['peak_diff']:.3g} m"


def test_coupling_stable_under_loop_handling(mooring_fmu, runs):
    base = runs["python", "equivalent"]
    mass = masters.run_python(mooring_fmu, "equivalent", "mass", DT, DURATION)
    c = masters.compare(base, mass, "x")
    assert c["peak_diff"] < TOL_STEP, f"a4 moved into the mass changes the surge by {c['peak_diff']:.3g} m"
    est = masters.run_python(mooring_fmu, "equivalent", "estimate", DT, DURATION)
    c = masters.compare(base, est, "x")
    assert c["peak_diff"] < TOL_STEP, f"use_acceleration_input=false changes the surge by {c['peak_diff']:.3g} m"


def test_mass_loop_refuses_lumped(mooring_fmu):
    with pytest.raises(ValueError, match="equivalent model only"):
        masters.run_python(mooring_fmu, "lumped_mass", "mass", DT, 1.0)


def test_loop_criterion_light_vessel(mooring_fmu):
    """The delayed acceleration is stable because |a4| << M + A11 (gain ~1e-3 here). The
    criterion is sharp: with the linear part of the model, a vessel of mass |a4| / 2 (gain 2)
    diverges, one of mass 2 |a4| (gain 0.5) does not."""
    import run

    a4 = float(masters.mooring_info(mooring_fmu).start["a4"])
    assert a4 != 0.0
    lin = run.linear_coefficients(mooring_fmu)  # a1, a3, a4 only (see run.light_vessel_check)
    with pytest.raises(RuntimeError, match="diverged"):
        masters.run_python(mooring_fmu, "equivalent", "delayed", DT, 100.0, run.light_case(a4, 2.0), coefficients=lin)
    r = masters.run_python(mooring_fmu, "equivalent", "delayed", DT, 100.0, run.light_case(a4, 0.5), coefficients=lin)
    assert np.all(np.isfinite(r["x"])) and np.abs(r["x"]).max() < 10.0


# ------------------------------------------------------------------------------------------
# Vessel.fmu's FMI layer (the project's fmi2-slave crate, as Mooring.fmu's): the bad calls of
# tests/integration/fmu_reliability.rs, through fmpy's low-level API (raw status codes from the library).

OK, WARNING, ERROR = 0, 1, 3
VR_VESSEL_X, VR_VESSEL_FX, VR_VESSEL_M = 0, 3, 10


def _vessel_slave(vessel_fmu, tmp_path, messages):
    from ctypes import byref
    from fmpy import extract, read_model_description
    from fmpy import fmi2
    from fmpy.fmi2 import FMU2Slave
    from fmpy.logging import addLoggerProxy

    md = read_model_description(vessel_fmu)
    d = extract(vessel_fmu, str(tmp_path / "vessel"))
    f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="vessel", instanceName="bad")

    def logger(env, name, status, category, message):
        messages.append(message.decode())

    cb = fmi2.fmi2CallbackFunctions()
    cb.logger = fmi2.fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmi2.calloc)
    cb.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmi2.free)
    addLoggerProxy(byref(cb))
    f.instantiate(callbacks=cb)
    f._test_callbacks = cb  # keep the callbacks alive with the instance
    return f


def _start(f):
    dll, c = f.dll, f.component
    assert dll.fmi2Reset(c) == OK
    assert dll.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
    assert dll.fmi2EnterInitializationMode(c) == OK
    assert dll.fmi2ExitInitializationMode(c) == OK


def test_vessel_fmu_refuses_bad_calls(vessel_fmu, tmp_path):
    """Null instance, a call in the wrong state, an unknown value reference, a NaN input, a
    fixed parameter after initialization: fmi2Error with a logged reason, never a crash; the
    refused values are not applied."""
    from fmpy import fmi2

    messages = []
    f = _vessel_slave(vessel_fmu, tmp_path, messages)
    dll, c = f.dll, f.component
    Vr, Real = fmi2.fmi2ValueReference, fmi2.fmi2Real
    fx, out = (Vr * 1)(VR_VESSEL_FX), (Real * 1)(0.0)

    # null instance
    assert dll.fmi2DoStep(None, 0.0, 0.1, 1) == ERROR
    assert dll.fmi2GetReal(None, fx, 1, out) == ERROR
    assert dll.fmi2SetReal(None, fx, 1, out) == ERROR
    assert dll.fmi2EnterInitializationMode(None) == ERROR
    assert dll.fmi2Reset(None) == ERROR
    dll.fmi2FreeInstance(None)

    # wrong state: a step, a read before initialization
    assert dll.fmi2DoStep(c, 0.0, 0.1, 1) == ERROR
    assert "fmi2DoStep is not allowed in state instantiated" in messages[-1], messages
    assert dll.fmi2Reset(c) == OK
    assert dll.fmi2GetReal(c, fx, 1, out) == ERROR
    assert "not allowed" in messages[-1]
    _start(f)
    assert dll.fmi2ExitInitializationMode(c) == ERROR, "twice"

    # unknown value references
    _start(f)
    unknown = (Vr * 1)(99)
    assert dll.fmi2GetReal(c, unknown, 1, out) == ERROR
    assert "unknown Real value reference 99" in messages[-1], messages
    _start(f)
    assert dll.fmi2SetReal(c, unknown, 1, (Real * 1)(1.0)) == ERROR
    assert "unknown Real value reference 99" in messages[-1], messages
    _start(f)
    assert dll.fmi2GetInteger(c, unknown, 1, (fmi2.fmi2Integer * 1)(0)) == ERROR

    # a NaN input: refused, not applied (readable in the error state)
    _start(f)
    assert dll.fmi2SetReal(c, fx, 1, (Real * 1)(-2.0e5)) == OK
    assert dll.fmi2SetReal(c, fx, 1, (Real * 1)(float("nan"))) == ERROR
    assert "non-finite" in messages[-1], messages
    assert dll.fmi2GetReal(c, fx, 1, out) == OK and out[0] == -2.0e5
    assert dll.fmi2DoStep(c, 0.0, 0.1, 1) == ERROR, "only getters, reset and states in error"

    # a fixed parameter after initialization; a step of NaN size; an output
    _start(f)
    assert dll.fmi2SetReal(c, (Vr * 1)(VR_VESSEL_M), 1, (Real * 1)(1.0e9)) == ERROR
    assert "fixed parameter" in messages[-1], messages
    _start(f)
    assert dll.fmi2DoStep(c, 0.0, float("nan"), 1) == ERROR
    _start(f)
    assert dll.fmi2SetReal(c, (Vr * 1)(VR_VESSEL_X), 1, (Real * 1)(1.0)) == ERROR
    assert all("%s" not in m for m in messages)
    f.freeInstance()


def test_vessel_fmu_state_round_trip(vessel_fmu, tmp_path):
    """FMU states (get, set, serialize) come with the slave: a restored state continues
    bit-identically."""
    messages = []
    f = _vessel_slave(vessel_fmu, tmp_path, messages)
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()

    def steps(t0, n):
        t = t0
        for _ in range(n):
            f.setReal([VR_VESSEL_FX], [-1.0e5])
            f.doStep(t, 0.1)
            t += 0.1
        return f.getReal([VR_VESSEL_X, 1, 2])

    steps(0.0, 5)
    state = f.getFMUstate()
    data = f.serializeFMUstate(state)
    after = steps(0.5, 5)
    f.reset()
    restored = f.deSerializeFMUstate(data)
    f.setFMUstate(restored)
    again = steps(0.5, 5)
    assert np.array_equal(np.array(after), np.array(again)), (after, again)
    assert after[0] != 0.0
    f.freeFMUstate(state)
    f.freeFMUstate(restored)
    f.freeInstance()


def test_vessel_fmu_validates(vessel_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(vessel_fmu) == []
