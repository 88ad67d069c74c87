"""The moored-vessel co-simulation example (examples/vessel): both masters, both models, the
surge example (slack) and the spread systems spread8 and turret3 in surge, sway and yaw.

Mooring.fmu: env MOORING_FMU, default target/fmu/Mooring.fmu (build it with `make fmu`);
Spread8.fmu: env MOORING_SPREAD8_FMU, default target/fmu/spread8/Spread8.fmu (`make
fmu-package`); Turret3.fmu is built by build_fmus.mooring_fmu (target/fmu/turret3/).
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
from fmpy.fmi1 import FMICallException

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


# The spread systems (SPREAD_DURATION s at DT; examples/vessel/README.md, "Measured", spread
# systems). lumped_mass - quasi_static (Python master), measured RMS / peak:
#   spread8: x 0.306 / 0.612 m, y 0.117 / 0.259 m, psi 2.75e-4 / 5.15e-4 rad
#   turret3: x 0.079 / 0.228 m, y 0.0089 / 0.0245 m, psi 1.81e-4 / 4.99e-4 rad
# Tolerances = measured x 1.5; the quasi-static run with the excitation's heading turned by 10
# deg is rejected (y RMS 0.82 m for spread8, 1.00 m for turret3).
SPREAD_DURATION = 300.0
TOL_SPREAD_MODELS = {
    "spread8": dict(x=(0.46, 0.92), y=(0.18, 0.39), psi=(4.1e-4, 7.7e-4)),
    "turret3": dict(x=(0.12, 0.34), y=(0.013, 0.037), psi=(2.7e-4, 7.5e-4)),
}
# The mean offset's direction (after 100 s) against the excitation's heading: spread8's
# stiffness is isotropic at the mean pose (Kxx = Kyy = 2.25e4 N/m, `mooring stiffness`), so
# the offset follows the force: measured 27.9 deg for 30 deg; turret3 (three lines, isotropic
# only at small offset): 193.2 deg for 200 deg.
TOL_SPREAD_DIRECTION = {"spread8": 4.0, "turret3": 10.0}  # deg
# libcosim vs the fresh-reading Python master, 300 s: measured <= 2.8e-4 m (x, y) and 1.2e-6 rad
# (turret3 lumped_mass; the surge tolerance TOL_LIBCOSIM for x, y).
TOL_LIBCOSIM_PSI = 1e-5  # rad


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


@pytest.fixture(scope="module")
def spread_runs(tmp_path_factory) -> dict:
    """Both models x (Python master, the same reading as libcosim, libcosim) for both spread
    systems, and the quasi-static run with the heading turned by 10 deg."""
    import dataclasses
    import math

    import run

    lib = build_fmus.cargo_build()
    out = {}
    for system in ("spread8", "turret3"):
        case, models = vc.SYSTEMS[system]
        try:
            fmu = str(run.spread_fmu(system))
        except SystemExit as e:
            pytest.fail(str(e), pytrace=False)
        vessel = str(build_fmus.build_vessel(lib, tmp_path_factory.mktemp(system), case))
        for model in models:
            out[system, "python", model] = masters.run_python(fmu, model, "delayed", DT, SPREAD_DURATION, case)
            out[system, "python-stale", model] = masters.run_python(fmu, model, "delayed", DT, SPREAD_DURATION, case,
                                                                    read="stale")
            out[system, "libcosim", model] = masters.run_cosim(fmu, vessel, model, "delayed", DT, SPREAD_DURATION)
        turned = dataclasses.replace(case, heading=case.heading + math.radians(10.0))
        out[system, "turned", models[1]] = masters.run_python(fmu, models[1], "delayed", DT, SPREAD_DURATION, turned)
    return out


SPREAD = [(s, m) for s in ("spread8", "turret3") for m in vc.SYSTEMS[s][1]]


@pytest.mark.parametrize("master", ["python", "libcosim"])
@pytest.mark.parametrize("system,model", SPREAD)
def test_spread_run_moves_in_three_dof(spread_runs, system, model, master):
    r = spread_runs[system, master, model]
    for k in ("x", "y", "psi", "Fx", "Fy", "Mz", "T"):
        assert np.all(np.isfinite(r[k])), f"{system}/{model}/{master}: non-finite {k}"
    # the excitation at a heading moves the vessel in sway and yaw too, within the envelope
    assert np.ptp(r["x"]) > 1.0 and np.ptp(r["y"]) > 1.0 and np.ptp(r["psi"]) > 2e-3
    assert np.max(np.hypot(r["x"], r["y"])) < 40.0
    # the mooring restores in x and y
    assert np.corrcoef(r["x"], r["Fx"])[0, 1] < -0.8
    assert np.corrcoef(r["y"], r["Fy"])[0, 1] < -0.8
    assert r["T"].shape[1] == len(r["tensions"]) > 0 and np.all(r["T"] > 0)


@pytest.mark.parametrize("system,model", SPREAD)
def test_spread_libcosim_reproduces_the_python_master(spread_runs, system, model):
    """The two masters integrate the same 3-DOF discrete system (the Python master reading the
    loads as libcosim does): round-off only, in x, y and psi."""
    for k, tol in (("x", TOL_MASTERS), ("y", TOL_MASTERS), ("psi", TOL_MASTERS * 1e-2)):
        c = masters.compare(spread_runs[system, "python-stale", model], spread_runs[system, "libcosim", model], k)
        assert c["peak_diff"] < tol, f"{system}/{model}: {k} differs by {c['peak_diff']:.3g}"


@pytest.mark.parametrize("system,model", SPREAD)
def test_spread_libcosim_close_to_python(spread_runs, system, model):
    for k, tol in (("x", TOL_LIBCOSIM), ("y", TOL_LIBCOSIM), ("psi", TOL_LIBCOSIM_PSI)):
        c = masters.compare(spread_runs[system, "python", model], spread_runs[system, "libcosim", model], k)
        assert c["peak_diff"] < tol, f"{system}/{model}: {k} differs by {c['peak_diff']:.3g}"


@pytest.mark.parametrize("system", ["spread8", "turret3"])
def test_spread_models_agree(spread_runs, system):
    """lumped_mass and quasi_static give the same 3-DOF response within the measured
    differences x 1.5; the heading turned by 10 deg is rejected (the check can fail)."""
    a, b = vc.SYSTEMS[system][1]
    rejected = False
    for k, (rms, peak) in TOL_SPREAD_MODELS[system].items():
        c = masters.compare(spread_runs[system, "python", a], spread_runs[system, "python", b], k)
        assert c["rms_diff"] < rms and c["peak_diff"] < peak, f"{system} {k}: {c}"
        t = masters.compare(spread_runs[system, "python", a], spread_runs[system, "turned", b], k)
        rejected |= t["rms_diff"] > rms or t["peak_diff"] > peak
    assert rejected, f"{system}: a 10 deg turned heading passes the models' tolerances"


@pytest.mark.parametrize("system", ["spread8", "turret3"])
def test_spread_offset_follows_the_heading(spread_runs, system):
    import math

    case, models = vc.SYSTEMS[system]
    for model in models:
        r = spread_runs[system, "python", model]
        sel = r["t"] >= 100.0
        angle = math.degrees(math.atan2(r["y"][sel].mean(), r["x"][sel].mean()))
        off = (angle - math.degrees(case.heading) + 180.0) % 360.0 - 180.0
        assert abs(off) < TOL_SPREAD_DIRECTION[system], f"{system}/{model}: offset toward {angle:.1f} deg"


@pytest.mark.parametrize("master", ["python", "libcosim"])
@pytest.mark.parametrize("system", ["spread8", "turret3"])
def test_spread_lumped_mooring_dissipates(spread_runs, system, master):
    """The work of Fx, Fy, Mz on the vessel (the lines' drag takes energy)."""
    import run

    assert run.work(spread_runs[system, master, "lumped_mass"]) < 0.0


def test_vessel_fmu_equals_the_python_vessel(vessel_fmu, tmp_path):
    """Vessel.fmu alone with constant Fx, Fy, Mz and a heading and lever: the same 3-DOF
    trajectory as vessel_case.VesselRK4 (the Python master's vessel), to round-off."""
    import math

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    case = vc.Case(heading=math.radians(30.0), x_exc=20.0)
    vessel = str(build_fmus.build_vessel(build_fmus.cargo_build(), tmp_path / "v", case))
    md = read_model_description(vessel)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(vessel, str(tmp_path / "x")), modelIdentifier="vessel",
                  instanceName="v")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    loads = (-2.0e5, 1.5e5, 3.0e7)
    py = vc.VesselRK4(case, vc.components(case))
    h, n = 0.1, 600
    fe = vc.excitation(vc.components(case), 0.5 * h * np.arange(2 * n + 1))
    names = ("x", "y", "psi", "v", "vy", "r", "a", "ay", "r_dot")
    for k in range(n):
        f.setReal([vr["Fx"], vr["Fy"], vr["Mz"]], list(loads))
        f.doStep(k * h, h)
        py.step(h, loads, fe[2 * k], fe[2 * k + 1], fe[2 * k + 2])
    got = f.getReal([vr[k] for k in names])
    want = (py.x, py.y, py.psi, py.vx, py.vy, py.r, py.ax, py.ay, py.r_dot)
    f.terminate()
    f.freeInstance()
    assert abs(py.psi) > 1e-3 and abs(py.y) > 0.1, "the loads must move the vessel in sway and yaw"
    for name, g, w in zip(names, got, want):
        assert abs(g - w) <= 1e-12 * max(1.0, abs(w)), f"{name}: FMU {g!r}, Python {w!r}"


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


def test_loop_criterion_light_vessel(mooring_fmu, capfd):
    """The delayed acceleration is stable because |a4| << M + A11 (gain ~1e-3 here). The
    criterion is sharp: with the linear part of the model, a vessel of mass |a4| / 2 (gain 2)
    diverges, one of mass 2 |a4| (gain 0.5) does not."""
    import run

    a4 = float(masters.mooring_info(mooring_fmu).start["a4"])
    assert a4 != 0.0
    lin = run.linear_coefficients(mooring_fmu)  # a1, a3, a4 only (see run.light_vessel_check)
    # The diverging loop ends at the master's divergence check or, first, at the FMU's refusal
    # of a motion beyond twice the identified range (docs/fmu.md, "Validity").
    with pytest.raises((RuntimeError, FMICallException)) as e:
        masters.run_python(mooring_fmu, "equivalent", "delayed", DT, 100.0, run.light_case(a4, 2.0), coefficients=lin)
    assert "diverged" in str(e.value) or "up to which the equivalent model is extrapolated" in capfd.readouterr().out
    r = masters.run_python(mooring_fmu, "equivalent", "delayed", DT, 100.0, run.light_case(a4, 0.5), coefficients=lin)
    assert np.all(np.isfinite(r["x"])) and np.abs(r["x"]).max() < 10.0


# ------------------------------------------------------------------------------------------
# Vessel.fmu's FMI layer (the project's fmi2-slave crate, as Mooring.fmu's): the bad calls of
# tests/integration/fmu_reliability.rs, through fmpy's low-level API (raw status codes from the library).

OK, WARNING, ERROR = 0, 1, 3
VR_VESSEL_X, VR_VESSEL_FX, VR_VESSEL_M = 0, 3, 10
VR_VESSEL_FY, VR_VESSEL_MZ = 26, 27


def _vessel_slave(vessel_fmu, tmp_path, messages):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmu_logging import capturing_callbacks

    md = read_model_description(vessel_fmu)
    d = extract(vessel_fmu, str(tmp_path / "vessel"))
    f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="vessel", instanceName="bad")

    cb = capturing_callbacks(lambda status, text: messages.append(text))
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
    for vr in (VR_VESSEL_FY, VR_VESSEL_MZ):
        _start(f)
        assert dll.fmi2SetReal(c, (Vr * 1)(vr), 1, (Real * 1)(float("inf"))) == ERROR
        assert "non-finite" in messages[-1], messages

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
