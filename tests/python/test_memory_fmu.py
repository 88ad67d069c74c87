"""The FMU with a version-2 coefficient file (the memory model) and the
quasi_static mode, through fmpy.

Run by `make test` (MOORING_MEMORY_FMU=target/fmu/MooringMemory.fmu, built by
`make fmu-package` with `fmu-build --model memory`; MOORING_FMU, MOORING_BIN as in
test_fmu.py). A missing FMU is a failure, not a skip.

Value references (src/fmu/variables.rs): as test_fmu.py, plus Real range_ratio = 5 and the
`model` item 3 quasi_static.
"""

import json
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmu_logging import capturing_callbacks

from test_fmu import (  # noqa: F401  (fixtures)
    VR_A, VR_FX, VR_MODEL, VR_V, VR_X, Slave, _path, fmu, mooring, motion, rel, unzipped,
)

VR_RANGE_RATIO = 5


@pytest.fixture(scope="session")
def memory_fmu():
    p = _path("MOORING_MEMORY_FMU", "target/fmu/MooringMemory.fmu")
    assert p.is_file(), (
        f"the FMU {p} does not exist: build it with `make fmu-package` (or cargo run --release "
        "-p fmu-build -- --system examples/slack.json --model memory -o target/fmu/MooringMemory.fmu)"
    )
    return p


@pytest.fixture(scope="session")
def memory_unzipped(tmp_path_factory, memory_fmu):
    return extract(str(memory_fmu), unzipdir=str(tmp_path_factory.mktemp("memory")))


@pytest.fixture(scope="session")
def memory_file(memory_fmu):
    with zipfile.ZipFile(memory_fmu) as z:
        c = json.loads(z.read("resources/coefficients.json"))
    assert c["version"] == 2
    return c


def test_memory_mode_matches_mooring_predict(memory_fmu, memory_unzipped, motion, mooring,
                                             tmp_path):
    """The host loop through fmpy equals `mooring predict` (the library's MemoryModel driven
    by the same host loop) within 1e-12 of the peak."""
    path, data = motion
    with zipfile.ZipFile(memory_fmu) as z:
        z.extract("resources/coefficients.json", tmp_path)
    out = tmp_path / "predict.csv"
    subprocess.run(
        [str(mooring), "predict", "--coefficients", str(tmp_path / "resources/coefficients.json"),
         "--motion", str(path), "-o", str(out)],
        check=True, stdout=subprocess.DEVNULL,
    )
    want = np.genfromtxt(out, delimiter=",", names=True)["R_model"]
    s = Slave(memory_fmu, memory_unzipped, "mem", 1)
    fx = s.run(data)
    s.free()
    d = rel(fx, -want)
    print(f"memory FMU vs mooring predict: {d:.3e} of the peak")
    assert d <= 1e-12
    assert np.ptp(fx) > 1e5


def test_memory_state_get_set_serialize(memory_fmu, memory_unzipped, motion):
    _, data = motion
    n, half = len(data), len(data) // 2
    s = Slave(memory_fmu, memory_unzipped, "state", 1)

    def run_from(k):
        return np.array([
            s.sample(data["t"][i], data["x"][i], data["v"][i], data["a"][i],
                     data["t"][i + 1] if i + 1 < n else None) for i in range(k, n)])

    for i in range(half):
        s.sample(data["t"][i], data["x"][i], data["v"][i], data["a"][i], data["t"][i + 1])
    state = s.f.getFMUstate()
    blob = s.f.serializeFMUstate(state)
    first = run_from(half)
    s.f.setFMUstate(state)
    again = run_from(half)
    s.f.setFMUstate(s.f.deSerializeFMUstate(blob))
    from_bytes = run_from(half)
    s.free()
    assert first.tobytes() == again.tobytes()
    assert first.tobytes() == from_bytes.tobytes()


def _logging_slave(fmu, unzipdir, name, messages):
    cb = capturing_callbacks(lambda status, text: messages.append((status, text)))
    md = read_model_description(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="Mooring",
                  instanceName=name)
    f.instantiate(callbacks=cb)
    f._keep = cb  # the callbacks must outlive the instance
    return f


def test_range_warning_once_per_excursion(memory_fmu, memory_unzipped, memory_file):
    r = memory_file["identified_range"]
    bx = max(abs(r["minimum"][0]), abs(r["maximum"][0]))
    messages = []
    f = _logging_slave(memory_fmu, memory_unzipped, "range", messages)
    f.setInteger([VR_MODEL], [1])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    # Inside, then 1.3 bx for 5 steps, 1.05 bx (still out, no re-arm), inside, 1.3 bx again.
    path = [0.5] * 3 + [1.3] * 5 + [1.05] * 2 + [0.5] * 2 + [1.3] * 3
    ratios = []
    for k, scale in enumerate(path):
        f.setReal([VR_X, VR_V, VR_A], [scale * bx, 0.0, 0.0])
        ratios.append(f.getReal([VR_RANGE_RATIO])[0])
        f.doStep(currentCommunicationPoint=0.1 * k, communicationStepSize=0.1)
    f.terminate()
    f.freeInstance()
    assert np.allclose(ratios, path, rtol=1e-15)
    warnings = [m for s, m in messages if "outside the range" in m]
    print(warnings)
    assert len(warnings) == 2, messages
    assert all(s == 1 for s, m in messages if "outside the range" in m), "fmi2Warning status"
    assert "range_ratio" in warnings[0] and "1.300" in warnings[0]


def test_quasi_static_equals_mooring_static(fmu, unzipped, mooring, tmp_path):
    out = tmp_path / "static.csv"
    subprocess.run([str(mooring), "static", "--system", f"{unzipped}/resources/system.json",
                    "--range", "35", "--points", "71", "-o", str(out)], check=True)
    curve = np.genfromtxt(out, delimiter=",", names=True)
    s = Slave(fmu, unzipped, "qs", 3)
    fx = np.array([s.sample(0.1 * k, x, 0.3, -0.1, 0.1 * (k + 1))
                   for k, x in enumerate(curve["x"])])
    s.free()
    assert fx.tobytes() == (-curve["R"]).tobytes()
    assert np.ptp(fx) > 2e5


def test_variable_steps_agree_with_fixed(memory_fmu, memory_unzipped, memory_file, mooring,
                                         tmp_path):
    """Fixed 0.1 s steps against a varying pattern (largest 0.3 s) on the same motion. The
    filter input within a step is the constant-acceleration extrapolation, off the true v by
    at most J h^2 / 2 (J the largest |jerk|); the unit-gain low pass errs by no more, so the
    two runs' z_k differ by at most J (h1^2 + h2^2) / 2 and Fx by that times
    sum_k |dR/dz_k|, bounded from the inputs by sum |c x^i v^j a^l| over the terms in z_k (all
    linear in one z)."""
    fine = tmp_path / "fine.csv"
    subprocess.run([str(mooring), "signal", "--drift-period", "100", "--drift-amplitude", "20",
                    "--ramp", "20", "--duration", "100", "--dt", "0.001", "-o", str(fine)],
                   check=True)
    d = np.genfromtxt(fine, delimiter=",", names=True)
    jerk = 1.05 * np.max(np.abs(np.diff(d["a"]) / np.diff(d["t"])))
    fixed = np.arange(0, len(d), 100)
    pattern = [50, 150, 300, 200, 200, 100, 300, 50, 50, 100]  # in ms, sums to 1.5 s
    var = [0]
    while var[-1] < len(d) - 1:
        for p in pattern:
            if var[-1] + p <= len(d) - 1:
                var.append(var[-1] + p)
        if var[-1] + min(pattern) > len(d) - 1:
            break
    var = np.array(var)

    def run(idx, name):
        s = Slave(memory_fmu, memory_unzipped, name, 1)
        out = [s.sample(d["t"][i], d["x"][i], d["v"][i], d["a"][i],
                        d["t"][idx[k + 1]] if k + 1 < len(idx) else None)
               for k, i in enumerate(idx)]
        s.free()
        return dict(zip(idx.tolist(), out))

    a, b = run(fixed, "fixed"), run(var, "variable")
    h1 = 0.1
    h2 = float(np.max(np.diff(d["t"][var])))
    dz = jerk * (h1 ** 2 + h2 ** 2) / 2
    terms, coef = memory_file["terms"], memory_file["coefficients"]
    common = sorted(set(a) & set(b))
    assert len(common) > 60
    worst = 0.0
    for i in common:
        x, v, acc = d["x"][i], d["v"][i], d["a"][i]
        bound = sum(abs(c * x ** t[0] * v ** t[1] * acc ** t[2])
                    for c, t in zip(coef, terms) if sum(t[3:]) == 1) * dz
        diff = abs(a[i] - b[i])
        assert diff <= bound + 1e-9 * abs(a[i]), (d["t"][i], diff, bound)
        worst = max(worst, diff / bound)
    print(f"variable vs fixed: {len(common)} points, largest |dFx|/bound {worst:.3f}")
    assert worst > 0.0
