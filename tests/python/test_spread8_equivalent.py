"""Spread8.fmu's equivalent mode (the spread's composed model from its version-3 coefficient
file) through fmpy: the default model; equal to the library's composed model
(`mooring predict --motion`) within 1e-12 relative on a surge + sway + yaw motion; FMU state
get/set/serialize continue bit for bit; directional derivatives against central differences;
a version-3 file of another system refused at instantiation with the reason logged; a
Spread8.fmu packaged with `fmu-build --no-equivalent` refuses the equivalent mode.
MOORING_SPREAD8_FMU, MOORING_BIN as in test_spread8_fmu.py; fmu-build is
MOORING_FMU_BUILD (default target/release/fmu-build)."""
import math
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, instantiate_fmu, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmu_logging import capturing_callbacks

import test_spread8_fmu as base

ROOT = Path(__file__).resolve().parents[2]
FMU = base.FMU
BIN = base.BIN
FMU_BUILD = os.environ.get("MOORING_FMU_BUILD", str(ROOT / "target/release/fmu-build"))
INPUTS = ["x", "y", "psi", "v", "vy", "r", "a", "ay", "r_dot"]
COLUMNS = ["t", "x", "y", "psi", "vx", "vy", "r", "ax", "ay", "r_dot"]


def motion(t):
    """Surge, sway and yaw: slow drifts plus wave-frequency components, analytic rates and
    accelerations (x, y [m], psi [rad])."""
    comps = [(6.0, 2 * math.pi / 120.0, 0.0), (1.5, 2 * math.pi / 9.0, 0.3)]
    compy = [(4.0, 2 * math.pi / 150.0, 1.0), (1.0, 2 * math.pi / 11.0, 0.7)]
    compp = [(0.02, 2 * math.pi / 200.0, 0.5), (0.004, 2 * math.pi / 10.0, 1.1)]

    def eval3(cs):
        q = sum(a * math.sin(w * t + p) for a, w, p in cs)
        dq = sum(a * w * math.cos(w * t + p) for a, w, p in cs)
        ddq = sum(-a * w * w * math.sin(w * t + p) for a, w, p in cs)
        return q, dq, ddq

    (x, vx, ax), (y, vy, ay), (psi, r, rd) = eval3(comps), eval3(compy), eval3(compp)
    return {"x": x, "y": y, "psi": psi, "v": vx, "vy": vy, "r": r, "a": ax, "ay": ay, "r_dot": rd}


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    return extract(FMU, unzipdir=str(tmp_path_factory.mktemp("spread8eq") / "fmu"))


def start(md, d, model=None, first=None, t0=0.0):
    f = instantiate_fmu(d, md, fmi_type="CoSimulation")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f.setupExperiment(startTime=t0)
    f.enterInitializationMode()
    if model is not None:
        f.setInteger([vr["model"]], [model])
    if first is not None:
        f.setReal([vr[n] for n in INPUTS], [first[n] for n in INPUTS])
    f.exitInitializationMode()
    return f, vr


def run(f, vr, names, ts, frm=0):
    out = []
    for i in range(frm, len(ts)):
        m = motion(ts[i])
        f.setReal([vr[n] for n in INPUTS], [m[n] for n in INPUTS])
        out.append(f.getReal([vr[n] for n in names]))
        if i + 1 < len(ts):
            f.doStep(ts[i], ts[i + 1] - ts[i])
    return out


def test_default_equivalent_equals_mooring_predict(tmp_path, unzipped):
    md = read_model_description(FMU, validate=True)
    model_var = next(v for v in md.modelVariables if v.name == "model")
    assert model_var.start in ("1", 1), "an FMU with a version-3 file defaults to equivalent"
    ts = [0.1 * k for k in range(2001)]
    csv = tmp_path / "motion.csv"
    with open(csv, "w") as fh:
        fh.write(",".join(COLUMNS) + "\n")
        for t in ts:
            m = motion(t)
            fh.write(",".join(repr(v) for v in [t, m["x"], m["y"], m["psi"], m["v"], m["vy"],
                                                 m["r"], m["a"], m["ay"], m["r_dot"]]) + "\n")
    out = tmp_path / "predict.csv"
    subprocess.run([BIN, "predict", "--coefficients",
                    str(Path(unzipped) / "resources/coefficients.json"), "--motion", str(csv),
                    "-o", str(out)], check=True, capture_output=True)
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    want = [[float(v) for v in row.split(",")] for row in lines[1:]]
    names = header[4:]
    assert names[:4] == ["Fx", "Fy", "Fz", "Mz"] and len(names) == 12
    f, vr = start(md, unzipped, first=motion(0.0))
    got = run(f, vr, names, ts)
    worst = 0.0
    for g, w in zip(got, want):
        for a, b in zip(g, w[4:]):
            worst = max(worst, abs(a - b) / max(abs(b), 1.0))
    print(f"Spread8.fmu equivalent (fmpy) vs mooring predict: worst relative difference {worst:.3e}")
    assert worst <= 1e-12
    spans = [max(w[k] for w in want) - min(w[k] for w in want) for k in (4, 5, 7)]
    assert spans[0] > 1e5 and spans[1] > 1e5 and spans[2] > 1e6, spans
    f.terminate()
    f.freeInstance()


def test_state_round_trips_continue_bit_identically(unzipped):
    md = read_model_description(FMU)
    names = ["Fx", "Fy", "Fz", "Mz"] + [v.name for v in md.modelVariables if v.name.startswith("T_")]
    ts = [0.1 * k for k in range(801)]
    half = len(ts) // 2
    f, vr = start(md, unzipped, model=1, first=motion(0.0))
    run(f, vr, names, ts[:half + 1])
    st = f.getFMUstate()
    blob = f.serializeFMUstate(st)
    ref = run(f, vr, names, ts, half)
    f.setFMUstate(st)
    again = run(f, vr, names, ts, half)
    st2 = f.deSerializeFMUstate(blob)
    f.setFMUstate(st2)
    from_bytes = run(f, vr, names, ts, half)
    g, _ = start(md, unzipped, model=1)
    g.setFMUstate(g.deSerializeFMUstate(blob))
    other = run(g, vr, names, ts, half)
    fresh, _ = start(md, unzipped, model=1, first=motion(ts[half]), t0=ts[half])
    restarted = run(fresh, vr, names, ts, half)
    assert any(abs(a - b) > 1.0 for r1, r2 in zip(restarted, ref) for a, b in zip(r1, r2)), \
        "the filter states carry information"
    for what, v in [("set", again), ("deserialize", from_bytes), ("other instance", other)]:
        assert v == ref, what
    for inst in (f, g, fresh):
        inst.terminate()
        inst.freeInstance()


def test_directional_derivatives_in_the_equivalent_mode(tmp_path):
    """test_spread8_fmu's check (pose and rates, central differences) in model 1."""
    base.test_directional_derivatives_in_three_dof(tmp_path, 1)


def _instantiate_logged(d, guid):
    messages = []

    cb = capturing_callbacks(lambda status, text: messages.append(text))
    f = FMU2Slave(guid=guid, unzipDirectory=str(d), modelIdentifier="Mooring", instanceName="bad")
    return f, cb, messages


def test_a_spread_file_of_another_system_is_refused_with_the_reason(tmp_path, unzipped):
    other = tmp_path / "turret3.json"
    subprocess.run([BIN, "identify", "--system", str(ROOT / "examples/turret3.json"), "-o",
                    str(other)], check=True, capture_output=True)
    d = tmp_path / "copy"
    shutil.copytree(unzipped, d)
    shutil.copy(other, d / "resources/coefficients.json")
    md = read_model_description(FMU)
    f, cb, messages = _instantiate_logged(d, md.guid)
    with pytest.raises(Exception, match="Failed to instantiate"):
        f.instantiate(callbacks=cb, loggingOn=True)
    assert messages and "identified for the system `turret3`" in messages[-1], messages
    assert "differs from resources/system.json (`spread8`)" in messages[-1], messages


def test_nan_sway_yaw_inputs_are_refused(unzipped):
    md = read_model_description(FMU)
    for name in ["y", "psi", "r"]:
        f, vr = start(md, unzipped, model=1, first=motion(0.0))
        with pytest.raises(Exception):
            f.setReal([vr[name]], [float("nan")])
        f.freeInstance()


def test_without_an_equivalent_model_the_mode_is_refused(tmp_path):
    """(Moved from test_spread8_fmu.py, whose FMU now has the equivalent model.) A Spread8.fmu
    packaged with `fmu-build --no-equivalent` defaults to lumped_mass and refuses model 1."""
    # The library Spread8.fmu ships (`make fmu-package` built it); target/release has the host
    # cdylib only after a `cargo build` of mooring-fmu-binary, which the test build is not.
    with zipfile.ZipFile(FMU) as z:
        name = next(n for n in z.namelist() if n.startswith("binaries/linux64/") and n.endswith(".so"))
        z.extract(name, tmp_path)
    lib = tmp_path / name
    out = tmp_path / "NoEq.fmu"
    r = subprocess.run([FMU_BUILD, "--system", str(ROOT / "examples/spread8.json"), "--no-equivalent",
                        "--library", f"linux64={lib}", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    md = read_model_description(str(out), validate=True)
    assert next(v for v in md.modelVariables if v.name == "model").start in ("2", 2)
    d = extract(str(out), unzipdir=str(tmp_path / "fmu"))
    f = instantiate_fmu(d, md, fmi_type="CoSimulation")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.setInteger([vr["model"]], [1])
    with pytest.raises(Exception):
        f.exitInitializationMode()
    f.freeInstance()
