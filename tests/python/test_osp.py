"""Mooring.fmu in OSP's libcosim (libcosimpy 0.0.6).

* `model` is an Integer parameter: libcosimpy lists it (it ignores Enumeration variables),
  sets it to 2 and the lumped-mass mode runs (the same Fx as fmpy's lumped-mass run, and not
  the equivalent model's);
* fmpy's `start_values={'model': 2}` is the lumped-mass mode;
* `Mooring_OspModelDescription.xml` lies beside the FMU with the OSP-IS groups of its
  variable table, and an `OspSystemStructure.xml` connecting Vessel.fmu and Mooring.fmu by
  those groups loads and runs (`masters.osp_system_structure`, what the vessel example's
  libcosim master uses).

Mooring.fmu: env MOORING_FMU, default target/fmu/Mooring.fmu (`make fmu-package`).
"""

from __future__ import annotations

import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "vessel"))

import build_fmus  # noqa: E402
import masters  # noqa: E402
import vessel_case as vc  # noqa: E402

H = 0.1
N = 100
X0 = 3.0  # constant fairlead offset [m] set as the input's initial value


@pytest.fixture(scope="module")
def mooring_fmu() -> str:
    p = Path(os.environ.get("MOORING_FMU", ROOT / "target" / "fmu" / "Mooring.fmu"))
    if not p.is_file():
        pytest.fail(f"Mooring.fmu not found at {p}: build it with `make fmu-package`", pytrace=False)
    return str(p)


def cosim_fx(fmu: str, model: int | None) -> tuple[np.ndarray, list]:
    """Fx over N steps of H in libcosim alone, input x held at X0, `model` set when given."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(int(round(H * 1e9)))
    i = ex.add_local_slave(CosimLocalSlave(fmu_path=str(Path(fmu).resolve()), instance_name="mooring"))
    assert i >= 0
    variables = {v.name.decode(): v for v in ex.slave_variables(i)}
    if model is not None:
        assert ex.integer_initial_value(i, variables["model"].reference, model)
    assert ex.real_initial_value(i, variables["x"].reference, X0)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    out = []
    for _ in range(N):
        assert ex.step()
        out.append(obs.last_real_values(i, [variables["Fx"].reference])[0])
    return np.array(out), list(variables.values())


def test_libcosim_lists_model_as_integer(mooring_fmu):
    from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType

    _, variables = cosim_fx(mooring_fmu, None)
    model = [v for v in variables if v.name == b"model"]
    assert len(model) == 1, [v.name for v in variables]
    assert CosimVariableType(model[0].type) == CosimVariableType.INTEGER
    assert CosimVariableCausality(model[0].causality) == CosimVariableCausality.PARAMETER
    md = read_model_description(mooring_fmu)
    mv = next(v for v in md.modelVariables if v.name == "model")
    assert mv.type == "Integer" and (mv.min, mv.max) == ("1", "3"), (mv.type, mv.min, mv.max)
    assert "2 = lumped_mass" in mv.description and "1 = equivalent" in mv.description
    assert "3 = quasi_static" in mv.description


def test_libcosim_sets_model_2_and_runs_lumped_mass(mooring_fmu):
    lumped, _ = cosim_fx(mooring_fmu, 2)
    equivalent, _ = cosim_fx(mooring_fmu, 1)
    default, _ = cosim_fx(mooring_fmu, None)
    assert np.all(np.isfinite(lumped)) and abs(lumped[-1]) > 1e3
    np.testing.assert_array_equal(default, equivalent)  # start value 1
    # fmpy, start_values={'model': 2}: the same lumped-mass run (both read after each doStep).
    r = simulate_fmu(mooring_fmu, stop_time=N * H, step_size=H, output_interval=H,
                     start_values={"model": 2, "x": X0}, output=["Fx"])
    fmpy_fx = r["Fx"][1:]
    print(f"Fx at x = {X0} m: lumped {lumped[-1]:.6g} N (fmpy {fmpy_fx[-1]:.6g}), equivalent {equivalent[-1]:.6g} N")
    np.testing.assert_allclose(lumped, fmpy_fx, rtol=1e-9, atol=1e-9 * np.max(np.abs(lumped)))
    # ... and not the equivalent model's force (identification error, measured above 1e-3).
    assert np.max(np.abs(lumped - equivalent)) > 1e-4 * np.max(np.abs(lumped))


def test_osp_model_description_beside_the_fmu(mooring_fmu):
    path = Path(mooring_fmu).parent / "Mooring_OspModelDescription.xml"
    assert path.is_file(), f"{path}: fmu-build writes it beside the FMU"
    ns = {"o": "https://open-simulation-platform.com/OspModelDescription/1.0.0"}
    root = ET.parse(path).getroot()
    groups = {g.get("name"): (g.tag.split("}")[1], [(v.get("ref"), v.get("unit")) for v in g])
              for g in root.find("o:VariableGroups", ns)}
    assert groups == {
        "linear_displacement": ("LinearDisplacement", [("x", "m")]),
        "linear_velocity": ("LinearVelocity", [("v", "m/s")]),
        "linear_acceleration": ("LinearAcceleration", [("a", "m/s2")]),
        "force": ("Force", [("Fx", "N")]),
        # The 3-DOF groups: sway in *_y groups, Fz in force_z, yaw angular/torque.
        "linear_displacement_y": ("LinearDisplacement", [("y", "m")]),
        "linear_velocity_y": ("LinearVelocity", [("vy", "m/s")]),
        "linear_acceleration_y": ("LinearAcceleration", [("ay", "m/s2")]),
        "angular_displacement": ("AngularDisplacement", [("psi", "rad")]),
        "angular_velocity": ("AngularVelocity", [("r", "rad/s")]),
        "angular_acceleration": ("AngularAcceleration", [("r_dot", "rad/s2")]),
        "force_y": ("Force", [("Fy", "N")]),
        "force_z": ("Force", [("Fz", "N")]),
        "torque": ("Torque", [("Mz", "N.m")]),
    }, groups
    # Every unit of a group is declared with its base units.
    declared = {u.get("name") for u in root.find("o:UnitDefinitions", ns)}
    assert declared == {"m", "m/s", "m/s2", "N", "rad", "rad/s", "rad/s2", "N.m"}


@pytest.mark.parametrize("model", ["equivalent", "lumped_mass"])
def test_osp_system_structure_loads_and_runs(mooring_fmu, tmp_path, model):
    vessel = build_fmus.build_vessel(build_fmus.cargo_build(), tmp_path, vc.Case())
    assert (tmp_path / "Vessel_OspModelDescription.xml").is_file()
    xml = masters.osp_system_structure(mooring_fmu, str(vessel), model, "delayed", H)
    # the 3-DOF vessel connects every group both FMUs have: the motion in surge, sway
    # and yaw (displacement, velocity, acceleration) and the loads Fx, Fy, Mz; not force_z
    import re

    connected = re.findall(r'<VariableGroup simulator="vessel" name="(\w+)"/>', xml)
    assert connected == ["linear_displacement", "linear_displacement_y", "angular_displacement",
                         "linear_velocity", "linear_velocity_y", "angular_velocity",
                         "linear_acceleration", "linear_acceleration_y", "angular_acceleration",
                         "force", "force_y", "torque"], connected
    assert xml.count("<VariableGroupConnection>") == 12
    assert f'<InitialValue variable="model"><Integer value="{masters.MODELS[model]}"/>' in xml
    cosim = masters.run_cosim(mooring_fmu, str(vessel), model, "delayed", H, 60.0)
    stale = masters.run_python(mooring_fmu, model, "delayed", H, 60.0, read="stale")
    d = np.max(np.abs(cosim["x"] - stale["x"]))
    print(f"{model}: OSP-structured libcosim vs the Python master reading as libcosim: {d:.2e} m")
    assert np.all(np.isfinite(cosim["Fx"])) and np.max(np.abs(cosim["Fx"])) > 1e3
    assert d < 1e-6, d
