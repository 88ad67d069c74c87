"""The packaged Mooring FMU through fmpy (a Python FMI host).

Run by `make test` (MOORING_FMU=target/fmu/Mooring.fmu, MOORING_BIN=target/release/mooring).
A missing FMU or CLI is a failure, not a skip.

Value references (src/fmu/variables.rs): Real x=0, v=1, a=2, Fx=3, a_used=4, coefficient i =
100+i; Integer model=10 (1 equivalent, 2 lumped_mass); Boolean
use_acceleration_input=11.
"""

import json
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from fmu_logging import capturing_callbacks

ROOT = Path(__file__).resolve().parents[2]
VR_X, VR_V, VR_A, VR_FX, VR_A_USED = 0, 1, 2, 3, 4
VR_MODEL, VR_USE_A, VR_C0 = 10, 11, 100
H = 0.1  # communication step [s]
DURATION = 200.0  # [s]

# Measured (see README "FMU"): a master that gives only x and v gets Fx within this fraction
# of the peak |Fx| of the full-input run, at h = 0.1 s on the drift + multisine motion
# (measured 0.017 equivalent, 0.0041 lumped mass).
XV_ONLY_TOLERANCE = {1: 0.025, 2: 0.01}


def _path(var, default):
    p = Path(os.environ.get(var, default))
    return p if p.is_absolute() else ROOT / p


@pytest.fixture(scope="session")
def fmu():
    p = _path("MOORING_FMU", "target/fmu/Mooring.fmu")
    assert p.is_file(), (
        f"the FMU {p} does not exist: build it with `make fmu` "
        "(or cargo run --release -p fmu-build -- --system examples/slack.json -o target/fmu/Mooring.fmu)"
    )
    return p


@pytest.fixture(scope="session")
def mooring():
    p = _path("MOORING_BIN", "target/release/mooring")
    assert p.is_file(), f"the CLI {p} does not exist: cargo build --release"
    return p


@pytest.fixture(scope="session")
def motion(tmp_path_factory, mooring):
    """Drift 100 s / 20 m plus the 3 m multisine, ramp 20 s, sampled every H."""
    path = tmp_path_factory.mktemp("motion") / "motion.csv"
    subprocess.run(
        [str(mooring), "signal", "--drift-period", "100", "--drift-amplitude", "20",
         "--ramp", "20", "--duration", str(DURATION), "--dt", str(H), "-o", str(path)],
        check=True,
    )
    data = np.genfromtxt(path, delimiter=",", names=True)
    return path, data


@pytest.fixture(scope="session")
def predicted(tmp_path_factory, mooring, fmu, motion):
    """`mooring predict` on the motion with the FMU's own coefficients: the library's
    lumped-mass and equivalent models driven by the host loop."""
    d = tmp_path_factory.mktemp("predict")
    with zipfile.ZipFile(fmu) as z:
        z.extract("resources/coefficients.json", d)
    out = d / "predict.csv"
    subprocess.run(
        [str(mooring), "predict", "--coefficients", str(d / "resources/coefficients.json"),
         "--motion", str(motion[0]), "-o", str(out)],
        check=True, stdout=subprocess.DEVNULL,
    )
    return np.genfromtxt(out, delimiter=",", names=True)


@pytest.fixture(scope="session")
def unzipped(tmp_path_factory, fmu):
    return extract(str(fmu), unzipdir=str(tmp_path_factory.mktemp("unzipped")))


class Slave:
    """One instance driven like `mooring simulate`: set inputs, read Fx, step."""

    def __init__(self, fmu, unzipdir, name, model, use_a=True):
        md = read_model_description(str(fmu))
        self.f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                           modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.f.instantiate()
        self.model, self.use_a = model, use_a
        self.start()

    def start(self):
        self.f.setInteger([VR_MODEL], [self.model])
        self.f.setBoolean([VR_USE_A], [self.use_a])
        self.f.setupExperiment(startTime=0.0)
        self.f.enterInitializationMode()
        self.f.exitInitializationMode()

    def sample(self, t, x, v, a, t_next):
        self.f.setReal([VR_X, VR_V, VR_A], [x, v, a])
        fx = self.f.getReal([VR_FX])[0]
        if t_next is not None:
            self.f.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
        return fx

    def run(self, data, scale=1.0):
        n = len(data)
        return np.array([
            self.sample(data["t"][i], scale * data["x"][i], scale * data["v"][i],
                        scale * data["a"][i], data["t"][i + 1] if i + 1 < n else None)
            for i in range(n)
        ])

    def free(self):
        self.f.terminate()
        self.f.freeInstance()


def fmpy_input(data):
    return np.array(list(zip(data["t"], data["x"], data["v"], data["a"])),
                    dtype=[("time", np.float64), ("x", np.float64), ("v", np.float64),
                           ("a", np.float64)])


def simulate(fmu, data, model, use_a=True):
    return simulate_fmu(str(fmu), start_time=0.0, stop_time=float(data["t"][-1]),
                        output_interval=H, input=fmpy_input(data), output=["Fx", "a_used"],
                        start_values={"model": model, "use_acceleration_input": use_a})


def rel(a, b):
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1.0))


def test_validation_reports_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def test_equivalent_matches_direct_evaluation(fmu, motion):
    """simulate_fmu sets the inputs at t_k, steps, and records Fx at t_k+1 before it sets the
    next inputs: the FMU then reports the force with the fairlead where the step left it
    (constant-acceleration extrapolation of the inputs of t_k), row 0 the initial inputs."""
    _, data = motion
    res = simulate(fmu, data, 1)
    assert np.all(np.isfinite(res["Fx"]))
    with zipfile.ZipFile(fmu) as z:
        c = json.loads(z.read("resources/coefficients.json"))

    def reaction(x, v, a):
        return sum(ci * x ** t[0] * v ** t[1] * a ** t[2]
                   for ci, t in zip(c["coefficients"], c["terms"]))

    x, v, a = data["x"], data["v"], data["a"]
    h = np.diff(data["t"])
    xe = x[:-1] + h * (v[:-1] + 0.5 * h * a[:-1])
    ve = v[:-1] + h * a[:-1]
    assert len(res) == len(data)
    d = rel(res["Fx"][1:], -reaction(xe, ve, a[:-1]))
    print(f"simulate_fmu equivalent vs direct evaluation: {d:.3e}")
    assert d < 1e-12
    assert rel(res["Fx"][:1], -reaction(x[:1], v[:1], a[:1])) < 1e-12


def test_both_modes_match_the_library(fmu, unzipped, motion, predicted):
    """The host loop through fmpy's FMU2Slave equals `mooring predict` (Rust library):
    R_model (equivalent) and R_reference (lumped mass)."""
    _, data = motion
    for model, column, tol in [(1, "R_model", 1e-12), (2, "R_reference", 1e-9)]:
        s = Slave(fmu, unzipped, f"m{model}", model)
        fx = s.run(data)
        s.free()
        assert np.all(np.isfinite(fx))
        d = rel(fx, -predicted[column])
        print(f"model {model}: worst relative difference to mooring predict {d:.3e}")
        assert d <= tol, (model, d)


def test_simulate_fmu_lumped_is_finite_and_close(fmu, motion, predicted):
    """simulate_fmu's lumped run records Fx at t_k+1 before setting the inputs of t_k+1; the
    FMU reports it with the fairlead extrapolated through the step, so it differs from the
    host loop (which reads Fx after setting the exact inputs of t_k+1) only by the
    extrapolation error of one step."""
    _, data = motion
    res = simulate(fmu, data, 2)
    assert np.all(np.isfinite(res["Fx"]))
    d = rel(res["Fx"][1:], -predicted["R_reference"][1:])
    print(f"simulate_fmu lumped vs host loop: {d:.3e} of peak")
    assert d < 0.01


def test_reset_then_rerun_is_identical(fmu, unzipped, motion):
    _, data = motion
    for model in (1, 2):
        s = Slave(fmu, unzipped, "reset", model)
        first = s.run(data)
        # a tuned coefficient must be back at its start value after the reset
        s.f.setReal([VR_C0], [1.0])
        s.f.reset()
        s.start()
        second = s.run(data)
        s.free()
        assert np.array_equal(first, second), model


def test_two_instances_interleaved_match_separate_runs(fmu, unzipped, motion):
    _, data = motion
    for model in (1, 2):
        ref = []
        for scale in (1.0, 0.5):
            s = Slave(fmu, unzipped, f"alone{scale}", model)
            ref.append(s.run(data, scale))
            s.free()
        a = Slave(fmu, unzipped, "a", model)
        b = Slave(fmu, unzipped, "b", model)
        n = len(data)
        out_a, out_b = [], []
        for i in range(n):
            t = data["t"][i]
            nxt = data["t"][i + 1] if i + 1 < n else None
            x, v, acc = data["x"][i], data["v"][i], data["a"][i]
            out_a.append(a.sample(t, x, v, acc, nxt))
            out_b.append(b.sample(t, 0.5 * x, 0.5 * v, 0.5 * acc, nxt))
        a.free()
        b.free()
        assert np.array_equal(out_a, ref[0]), model
        assert np.array_equal(out_b, ref[1]), model
        assert not np.array_equal(ref[0], ref[1])


def test_position_velocity_only_master(fmu, unzipped, motion):
    """use_acceleration_input=false: a is the backward difference of v (lag h/2)."""
    _, data = motion
    for model in (1, 2):
        full = Slave(fmu, unzipped, "full", model, True)
        f_full = full.run(data)
        full.free()
        xv = Slave(fmu, unzipped, "xv", model, False)
        n = len(data)
        f_xv, a_used = [], []
        for i in range(n):
            xv.f.setReal([VR_X, VR_V, VR_A], [data["x"][i], data["v"][i], 1e9])  # a ignored
            f_xv.append(xv.f.getReal([VR_FX])[0])
            a_used.append(xv.f.getReal([VR_A_USED])[0])
            if i + 1 < n:
                xv.f.doStep(data["t"][i], data["t"][i + 1] - data["t"][i])
        xv.free()
        f_xv, a_used = np.array(f_xv), np.array(a_used)
        assert a_used[0] == 0.0
        # the estimate is the mean acceleration over the last step
        dv = np.diff(data["v"]) / np.diff(data["t"])
        assert np.allclose(a_used[1:], dv, rtol=0, atol=1e-9)
        d = rel(f_xv, f_full)
        print(f"model {model}: x,v-only Fx differs by {d:.3e} of the peak |Fx|")
        assert d < XV_ONLY_TOLERANCE[model], (model, d)


def _broken_copy(tmp_path, unzipped, breaker):
    d = tmp_path / "broken"
    shutil.copytree(unzipped, d)
    breaker(d)
    return d


@pytest.mark.parametrize("what", ["missing_coefficients", "corrupt_system", "edited_system", "wrong_guid"])
def test_bad_resources_fail_to_instantiate(fmu, unzipped, tmp_path, what):
    md = read_model_description(str(fmu))
    guid = md.guid

    def breaker(d):
        res = d / "resources"
        if what == "missing_coefficients":
            (res / "coefficients.json").unlink()
        elif what == "corrupt_system":
            (res / "system.json").write_text("{ not json")
        elif what == "edited_system":
            s = json.loads((res / "system.json").read_text())
            s["seabed"]["damping"] = 31000.0
            (res / "system.json").write_text(json.dumps(s))

    d = _broken_copy(tmp_path, unzipped, breaker)
    if what == "wrong_guid":
        guid = "{00000000-0000-0000-0000-000000000000}"
    messages = []
    f = FMU2Slave(guid=guid, unzipDirectory=str(d), modelIdentifier="Mooring", instanceName="bad")

    cb = capturing_callbacks(lambda status, text: messages.append(text))
    with pytest.raises(Exception, match="Failed to instantiate"):
        f.instantiate(callbacks=cb, loggingOn=True)
    assert messages, "a reason is logged"
    expected = {"missing_coefficients": "coefficients.json", "corrupt_system": "system.json",
                "edited_system": "differs from resources/system.json", "wrong_guid": "GUID mismatch"}[what]
    assert expected in messages[-1], messages
    assert "%s" not in messages[-1]


def test_lumped_divergence_is_an_error_and_reset_recovers(fmu, unzipped):
    """A fairlead dragged 50 m per 0.1 s step tears the lumped-mass lines: fmi2DoStep returns
    fmi2Error with the model's reason, no NaN is ever returned, fmi2Reset recovers."""
    messages = []

    cb = capturing_callbacks(lambda status, text: messages.append(text))
    md = read_model_description(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="Mooring", instanceName="div")
    f.instantiate(callbacks=cb)
    f.setInteger([VR_MODEL], [2])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    t, failed = 0.0, False
    for k in range(100):
        f.setReal([VR_X, VR_V, VR_A], [50.0 * k, 500.0, 0.0])
        try:
            f.doStep(t, 0.1)
        except Exception:
            failed = True
            break
        assert np.isfinite(f.getReal([VR_FX])[0])
        t += 0.1
    assert failed, "the run must diverge"
    assert any("diverged" in m for m in messages), messages
    with pytest.raises(Exception):
        f.getReal([VR_FX])  # the diverged model has no force: an error, not a NaN
    f.reset()
    f.setInteger([VR_MODEL], [2])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    f.setReal([VR_X, VR_V, VR_A], [1.0, 0.0, 0.0])
    assert f.getReal([VR_FX])[0] < 0.0
    f.terminate()
    f.freeInstance()
