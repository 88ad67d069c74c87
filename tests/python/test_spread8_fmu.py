"""Spread8.fmu (examples/spread8.json, 3 DOF) through fmpy: the quasi-static mode equals
`mooring static --pose` bit for bit, a NaN sway input is refused (the equivalent mode:
test_spread8_equivalent.py). The FMU is MOORING_SPREAD8_FMU (make fmu-package writes
target/fmu/spread8/Spread8.fmu); the CLI MOORING_BIN."""
import os
import subprocess
from pathlib import Path

import pytest
from fmpy import extract, instantiate_fmu, read_model_description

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
    with pytest.raises(Exception):
        f.setReal([vr["y"]], [float("nan")])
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
