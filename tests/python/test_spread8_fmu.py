"""Spread8.fmu (examples/spread8.json, 3 DOF) through fmpy: the quasi-static mode equals
`mooring static --pose` bit for bit, a NaN sway input is refused, the equivalent mode is
refused. The FMU is MOORING_SPREAD8_FMU (make fmu-package writes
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
    f, vr = start(md, d, 1)
    with pytest.raises(Exception):
        f.exitInitializationMode()
    f.freeInstance()
