"""Spread8.fmu (examples/spread8.json, 3 DOF) through fmpy: the quasi-static mode equals
`mooring static --pose` bit for bit, every input refuses NaN and infinities with a logged
reason and leaves the instance unchanged (the equivalent mode: test_spread8_equivalent.py); a
surge + sway + yaw motion equals `mooring simulate` (lumped mass) and `mooring static --pose` (quasi-static) bit
for bit; FMU states continue bit for bit; fmpy's validate_fmu reports nothing. The FMU is
MOORING_SPREAD8_FMU (make fmu-package writes target/fmu/spread8/Spread8.fmu); the CLI
MOORING_BIN."""
import math
import os
import subprocess
from pathlib import Path

import pytest
from fmpy import extract, instantiate_fmu, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu
from fmu_logging import capturing_callbacks

ROOT = Path(__file__).resolve().parents[2]
FMU = os.environ.get("MOORING_SPREAD8_FMU", str(ROOT / "target/fmu/spread8/Spread8.fmu"))
BIN = os.environ.get("MOORING_BIN", str(ROOT / "target/release/mooring"))


def start(md, d, model):
    f = instantiate_fmu(d, md, fmi_type="CoSimulation")
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f.setInteger([vr["model"]], [model])
    return f, vr


def test_quasi_static_equals_mooring_static_and_refusals(tmp_path):
    md = read_model_description(FMU, validate=True)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    f, vr = start(md, d, 3)
    f.exitInitializationMode()
    tensions = [v.name for v in md.modelVariables if v.name.startswith("T_")]
    assert len(tensions) == 8
    for pose in [(3.0, -2.0, 0.05), (0.0, 5.0, -0.02), (-4.5, 0.0, 0.0)]:
        f.setReal([vr["x"], vr["y"], vr["psi"]], list(pose))
        got = f.getReal([vr[n] for n in ["Fx", "Fy", "Fz", "Mz"] + tensions])
        out = subprocess.run([BIN, "static", "--system", str(ROOT / "examples/spread8.json"),
                              "--pose", ",".join(map(repr, pose))], capture_output=True,
                             text=True, check=True).stdout.strip().splitlines()
        want = [float(x) for x in out[1].split(",")[3:]]
        assert got == want, (pose, got, want)
    f.freeInstance()
    # (The refusal of model 1 without an equivalent model moved to
    # test_spread8_equivalent.py: this FMU now has one, and defaults to it.)


@pytest.mark.parametrize("model", [3, 2])
def test_directional_derivatives_in_three_dof(tmp_path, model):
    """fmi2GetDirectionalDerivative of Fx, Fy, Fz, Mz and every T_<line> with respect to the
    pose and the rates, against central differences through setReal/getReal (steps 1e-4 m,
    1e-6 rad, 1e-4 m/s, 1e-6 rad/s; the forces are smooth on the scale of metres and
    hundredths of a radian, so the truncation error is far below the tolerance
    1e-5 max(|analytic|, |difference|) + 1e-8 max|output|), in the quasi-static mode and in the
    lumped-mass mode (nodes held) at a pose off the mean in all three degrees of freedom."""
    md = read_model_description(FMU)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    f, vr = start(md, d, model)
    knowns = [vr[n] for n in ["x", "y", "psi", "v", "vy", "r"]]
    steps = [1e-4, 1e-4, 1e-6, 1e-4, 1e-4, 1e-6]
    names = ["Fx", "Fy", "Fz", "Mz"] + [v.name for v in md.modelVariables if v.name.startswith("T_")]
    unknowns = [vr[n] for n in names]
    now = [2.0, -1.5, 0.01, 0.3, -0.2, 0.002]
    f.setReal(knowns, now)
    f.exitInitializationMode()
    f.doStep(0.0, 0.1)
    f.setReal(knowns, now)
    scale = max(abs(v) for v in f.getReal(unknowns))
    worst = 0.0
    for c, h in enumerate(steps):
        seed = [0.0] * len(knowns)
        seed[c] = 1.0
        an = f.getDirectionalDerivative(unknowns, knowns, seed)

        def probe(delta):
            x = list(now)
            x[c] += delta
            f.setReal(knowns, x)
            return f.getReal(unknowns)

        p, m = probe(h), probe(-h)
        f.setReal(knowns, now)
        for r, name in enumerate(names):
            fd = (p[r] - m[r]) / (2.0 * h)
            tol = 1e-5 * max(abs(an[r]), abs(fd)) + 1e-8 * scale
            assert abs(an[r] - fd) <= tol, (model, name, c, an[r], fd)
            worst = max(worst, abs(an[r] - fd) / tol)
    # Sway and yaw are not decoupled from surge at this pose: Fy depends on x, Mz on y.
    assert abs(f.getDirectionalDerivative([vr["Fy"]], [vr["x"]], [1.0])[0]) > 0.0
    print(f"model {model}: worst |analytic - difference| / tolerance {worst:.3e}")
    f.terminate()
    f.freeInstance()


def test_validate_fmu_reports_nothing():
    """fmpy's independent checker of the modelDescription and the archive."""
    assert validate_fmu(FMU) == []


def capturing(md, d, name):
    """An instance whose logged messages are collected (fmpy's proxy formats the "%s")."""
    messages = []

    cb = capturing_callbacks(lambda status, text: messages.append((status, text)))
    f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    f.instantiate(callbacks=cb)
    f._cb = cb  # keep the callbacks alive as long as the instance
    return f, messages


@pytest.mark.parametrize("model", [3, 2])
def test_every_input_refuses_nan_and_infinities(tmp_path, model):
    """Every input of the modelDescription (the surge x, v, a and y, psi, vy, r, ay, r_dot)
    refuses NaN, +inf and -inf with fmi2Error and a logged reason naming its value reference,
    in initialization mode and after steps; every Real reads back unchanged after the refusal,
    and fmi2SetFMUstate of the state before it continues bit for bit like an instance that
    never saw the bad value (the error state is left only by fmi2SetFMUstate or fmi2Reset,
    FMI 2.0 section 4.2.4)."""
    md = read_model_description(FMU)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    assert {v.name for v in inputs} == {"x", "v", "a", "y", "psi", "vy", "r", "ay", "r_dot"}
    reals = [v.valueReference for v in md.modelVariables
             if v.type == "Real" and v.causality in ("input", "output")]
    outputs = [v.valueReference for v in md.modelVariables
               if v.type == "Real" and v.causality == "output"]
    now = [1.5, 0.2, 0.01, -2.0, 0.01, -0.1, 0.001, 0.02, 0.0001]
    f, messages = capturing(md, d, "nan")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f.setInteger([vr["model"]], [model])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    for v in inputs:
        for bad in (float("nan"), math.inf, -math.inf):
            before = f.getReal([v.valueReference])
            n = len(messages)
            with pytest.raises(Exception):
                f.setReal([v.valueReference], [bad])
            assert any(s >= 3 and f"value reference {v.valueReference}" in m
                       for s, m in messages[n:]), (v.name, bad, messages[n:])
            assert f.getReal([v.valueReference]) == before
            f.reset()
            f.setInteger([vr["model"]], [model])
            f.setupExperiment(startTime=0.0)
            f.enterInitializationMode()
    f.setReal([vr[n] for n in ["x", "v", "a", "y", "psi", "vy", "r", "ay", "r_dot"]], now)
    f.exitInitializationMode()
    f.doStep(0.0, 0.1)
    f.doStep(0.1, 0.1)
    state = f.getFMUstate()
    f.doStep(0.2, 0.1)
    reference = f.getReal(outputs)
    for v in inputs:
        for bad in (float("nan"), math.inf, -math.inf):
            f.setFMUstate(state)
            values = f.getReal(reals)
            n = len(messages)
            with pytest.raises(Exception):
                f.setReal([v.valueReference], [bad])
            assert any(s >= 3 and f"value reference {v.valueReference}" in m
                       for s, m in messages[n:]), (v.name, bad, messages[n:])
            got = f.getReal(reals)
            assert [math.copysign(1, a) for a in got] == [math.copysign(1, a) for a in values]
            assert got == values, (v.name, bad)
            with pytest.raises(Exception):
                f.doStep(0.2, 0.1)  # the error state
            f.setFMUstate(state)
            f.doStep(0.2, 0.1)
            assert f.getReal(outputs) == reference, (v.name, bad)
    f.freeFMUstate(state)
    f.terminate()
    f.freeInstance()


INPUTS = ["x", "y", "psi", "v", "vy", "r", "a", "ay", "r_dot"]


def three_dof_motion(duration, h):
    """Surge 6 m (period 70 s), sway -4 m (50 s), yaw 0.04 rad (90 s), each from rest
    (A (1 - cos w t), exact rates), every h s: rows of t and INPUTS."""
    def dof(amp, period, t):
        w = 2.0 * math.pi / period
        return amp * (1.0 - math.cos(w * t)), amp * w * math.sin(w * t), amp * w * w * math.cos(w * t)

    rows = []
    for i in range(round(duration / h) + 1):
        t = i * h
        (x, vx, ax), (y, vy, ay), (p, r, rd) = dof(6.0, 70.0, t), dof(-4.0, 50.0, t), dof(0.04, 90.0, t)
        rows.append((t, x, y, p, vx, vy, r, ax, ay, rd))
    return rows


def write_motion(path, rows):
    """The 3-DOF motion file of `mooring simulate` (repr: the shortest round-trip form)."""
    with open(path, "w") as out:
        out.write("t,x,y,psi,vx,vy,r,ax,ay,r_dot\n")
        for row in rows:
            out.write(",".join(repr(float(q)) for q in row) + "\n")


def run_fmu(f, vr, rows, names, start=0):
    """The host loop: at each sample set the nine inputs, read `names`, step to the next."""
    knowns = [vr[n] for n in INPUTS]
    order = [1, 2, 3, 4, 5, 6, 7, 8, 9]  # x, y, psi, vx, vy, r, ax, ay, r_dot in a row
    unknowns = [vr[n] for n in names]
    out = []
    for i in range(start, len(rows)):
        f.setReal(knowns, [rows[i][k] for k in order])
        out.append(f.getReal(unknowns))
        if i + 1 < len(rows):
            f.doStep(rows[i][0], rows[i + 1][0] - rows[i][0])
    return out


def start_at(md, d, model, first, use_a=True):
    f = instantiate_fmu(d, md, fmi_type="CoSimulation")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f.setInteger([vr["model"]], [model])
    f.setBoolean([vr["use_acceleration_input"]], [use_a])
    f.setupExperiment(startTime=first[0])
    f.enterInitializationMode()
    f.setReal([vr[n] for n in INPUTS], list(first[1:]))
    f.exitInitializationMode()
    return f, vr


def test_lumped_mass_three_dof_equals_mooring_simulate(tmp_path):
    """300 s of surge + sway + yaw through the lumped-mass mode: Fx, Fy, Fz, Mz and every
    T_<line> bit for bit `mooring simulate` on the same motion file (one host loop, same
    arithmetic)."""
    md = read_model_description(FMU)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    rows = three_dof_motion(300.0, 0.1)
    path = tmp_path / "motion.csv"
    write_motion(path, rows)
    out = subprocess.run([BIN, "simulate", "--system", str(Path(d) / "resources/system.json"),
                          "--motion", str(path)], capture_output=True, text=True, check=True)
    lines = out.stdout.strip().splitlines()
    header = lines[0].split(",")
    names = header[4:]
    assert names[:4] == ["Fx", "Fy", "Fz", "Mz"] and len(names) == 4 + 8, header
    want = [[float(q) for q in line.split(",")[4:]] for line in lines[1:]]
    f, vr = start_at(md, d, 2, rows[0])
    got = run_fmu(f, vr, rows, names)
    f.terminate()
    f.freeInstance()
    assert len(got) == len(want)
    differ = [(i, names[k], g, w) for i, (gr, wr) in enumerate(zip(got, want))
              for k, (g, w) in enumerate(zip(gr, wr)) if g != w]
    assert not differ, (len(differ), differ[:3])
    span = max(r[3] for r in got) - min(r[3] for r in got)
    assert span > 1e5, span  # Mz moves


def test_quasi_static_three_dof_equals_mooring_static(tmp_path):
    """The same motion (every 4 s) through the quasi-static mode: bit for bit
    `mooring static --pose` at each sample's pose."""
    md = read_model_description(FMU)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    rows = three_dof_motion(120.0, 4.0)
    names = ["Fx", "Fy", "Fz", "Mz"] + [v.name for v in md.modelVariables if v.name.startswith("T_")]
    f, vr = start_at(md, d, 3, rows[0])
    got = run_fmu(f, vr, rows, names)
    f.terminate()
    f.freeInstance()
    for row, g in zip(rows, got):
        out = subprocess.run([BIN, "static", "--system", str(ROOT / "examples/spread8.json"),
                              "--pose", ",".join(map(repr, row[1:4]))], capture_output=True,
                             text=True, check=True).stdout.strip().splitlines()
        assert out[0].split(",")[3:] == names
        assert g == [float(q) for q in out[1].split(",")[3:]], row


@pytest.mark.parametrize("model", [2, 3])
def test_state_round_trips_continue_bit_identically(tmp_path, model):
    """Run to t1, save (and serialize); run to t2; set the state back and run again;
    deserialize into a fresh instance and run again: bit for bit."""
    md = read_model_description(FMU)
    d = extract(FMU, unzipdir=str(tmp_path / "fmu"))
    rows = three_dof_motion(30.0, 0.1)
    names = ["Fx", "Fy", "Fz", "Mz", "a_used", "ay_used", "r_dot_used"] + [
        v.name for v in md.modelVariables if v.name.startswith("T_")]
    f, vr = start_at(md, d, model, rows[0], use_a=False)
    k = len(rows) // 3
    run_fmu(f, vr, rows[:k + 1], names)  # ends at t_k, no step taken from it
    state = f.getFMUstate()
    data = f.serializeFMUstate(state)
    reference = run_fmu(f, vr, rows, names, start=k)
    f.setFMUstate(state)
    again = run_fmu(f, vr, rows, names, start=k)
    g = instantiate_fmu(d, md, fmi_type="CoSimulation")
    g.setFMUstate(g.deSerializeFMUstate(data))
    fresh = run_fmu(g, vr, rows, names, start=k)
    assert again == reference
    assert fresh == reference
    assert len({r[0] for r in reference}) > 10  # Fx moves
    for inst in (f, g):
        inst.terminate()
        inst.freeInstance()
