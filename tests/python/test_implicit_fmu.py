"""An FMU whose system file selects the implicit integrator (`simulation.integrator`).

The slack system with `{"implicit": {}}` at a 0.02 s step is packaged by fmu-build
(`--no-equivalent`, with the Linux library of the shipped Mooring.fmu) and driven through
fmpy's FMU2Slave in the lumped-mass mode, as `mooring simulate` drives the library: its Fx
must equal `-R` of `mooring simulate` on the same system file bit for bit, a state saved
half-way and restored must continue bit-identically, and the equivalent mode is refused.
"""

import json
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from test_fmu import H, VR_A, VR_FX, VR_MODEL, VR_USE_A, VR_V, VR_X, _path

ROOT = Path(__file__).resolve().parents[2]
DT = 0.02  # implicit step [s]: five per communication step
DURATION = 60.0  # [s]


@pytest.fixture(scope="module")
def implicit_fmu(tmp_path_factory):
    d = tmp_path_factory.mktemp("implicit")
    system = json.loads((ROOT / "examples/slack.json").read_text())
    system["name"] = "slack_implicit"
    system["simulation"] = {"dt": DT, "integrator": {"implicit": {}}}
    sys_path = d / "slack_implicit.json"
    sys_path.write_text(json.dumps(system, indent=2))
    shipped = _path("MOORING_FMU", "target/fmu/Mooring.fmu")
    with zipfile.ZipFile(shipped) as z:
        lib = next(n for n in z.namelist() if n.startswith("binaries/linux64/") and n.endswith(".so"))
        z.extract(lib, d)
    fmu_build = _path("MOORING_BIN", "target/release/mooring").with_name("fmu-build")
    out = d / "SlackImplicit.fmu"
    subprocess.run(
        [str(fmu_build), "--system", str(sys_path), "--no-equivalent",
         "--library", f"linux64={d / lib}", "-o", str(out)],
        check=True, stdout=subprocess.DEVNULL,
    )
    return sys_path, out, extract(str(out), unzipdir=str(d / "unzipped"))


@pytest.fixture(scope="module")
def motion_csv(tmp_path_factory):
    mooring = _path("MOORING_BIN", "target/release/mooring")
    path = tmp_path_factory.mktemp("implicit_motion") / "motion.csv"
    subprocess.run(
        [str(mooring), "signal", "--drift-period", "100", "--drift-amplitude", "20",
         "--ramp", "20", "--duration", str(DURATION), "--dt", str(H), "-o", str(path)],
        check=True, stderr=subprocess.DEVNULL,
    )
    return path, np.genfromtxt(path, delimiter=",", names=True)


def slave(fmu, unzipdir, name):
    md = read_model_description(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    f.instantiate()
    return f


def start(f, model):
    f.setInteger([VR_MODEL], [model])
    f.setBoolean([VR_USE_A], [True])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()


def run(f, data, first, last):
    """The host loop of `mooring simulate` over samples first..last: set inputs, read Fx, step."""
    out = []
    for i in range(first, last):
        f.setReal([VR_X, VR_V, VR_A], [data["x"][i], data["v"][i], data["a"][i]])
        out.append(f.getReal([VR_FX])[0])
        if i + 1 < len(data):
            f.doStep(currentCommunicationPoint=data["t"][i],
                     communicationStepSize=data["t"][i + 1] - data["t"][i])
    return np.array(out)


def test_lumped_mode_equals_mooring_simulate_bit_for_bit(implicit_fmu, motion_csv):
    sys_path, fmu, unzipdir = implicit_fmu
    path, data = motion_csv
    mooring = _path("MOORING_BIN", "target/release/mooring")
    out = path.with_name("simulate.csv")
    subprocess.run([str(mooring), "simulate", "--system", str(sys_path), "--motion", str(path),
                    "-o", str(out)], check=True, stderr=subprocess.DEVNULL)
    want = -np.genfromtxt(out, delimiter=",", names=True)["R"]
    f = slave(fmu, unzipdir, "implicit")
    start(f, 2)
    got = run(f, data, 0, len(data))
    f.terminate()
    f.freeInstance()
    assert got.shape == want.shape
    assert np.all(np.isfinite(got))
    # The motion moves the line: the force spans more than 100 kN.
    assert np.ptp(got) > 1e5, np.ptp(got)
    differ = np.flatnonzero(got != want)
    assert differ.size == 0, (differ[:5], got[differ[:5]], want[differ[:5]])


def test_state_round_trip_continues_bit_identically(implicit_fmu, motion_csv):
    _, fmu, unzipdir = implicit_fmu
    _, data = motion_csv
    n, half = len(data), len(data) // 2
    f = slave(fmu, unzipdir, "straight")
    start(f, 2)
    run(f, data, 0, half)
    state = f.serializeFMUstate(f.getFMUstate())
    straight = run(f, data, half, n)
    f.terminate()
    f.freeInstance()
    g = slave(fmu, unzipdir, "restored")
    start(g, 2)
    g.setFMUstate(g.deSerializeFMUstate(state))
    again = run(g, data, half, n)
    g.terminate()
    g.freeInstance()
    assert np.array_equal(straight, again)


def test_equivalent_mode_is_refused(implicit_fmu):
    _, fmu, unzipdir = implicit_fmu
    f = slave(fmu, unzipdir, "equivalent")
    with pytest.raises(FMICallException):
        start(f, 1)
        f.getReal([VR_FX])
    f.freeInstance()
