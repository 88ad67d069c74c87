"""The two co-simulation masters of the moored-vessel example.

Both use the same coupling (Jacobi, fixed communication step h): over [t_n, t_n + h] the vessel
is integrated with the mooring loads Fx, Fy, Mz (t_n) held, while Mooring.fmu advances from
the vessel's motion at t_n (pose x, y, psi, earth-frame velocities vx, vy, r and accelerations
ax, ay, r_dot); then the loads at t_n + h are exchanged.

* `run_python`: fmpy's low-level FMU2Slave for Mooring.fmu, the vessel's equations in Python
  (vessel_case.VesselRK4). `read="fresh"` (default): the loads at t_n + h are read after the
  vessel's new motion has been set as the FMU's inputs (they are feedthrough outputs: functions
  of the inputs and the state). `read="stale"`: read right after doStep, as libcosim does.
* `run_cosim`: libcosim (libcosimpy), two FMUs, Vessel.fmu (build_fmus.py) and Mooring.fmu,
  loaded from an OspSystemStructure.xml (`osp_system_structure`) that connects them by their
  OSP-IS variable groups: the motion -> Mooring.fmu, Fx, Fy, Mz -> Vessel.fmu. libcosim reads
  outputs right after fmi2DoStep, before the next inputs are set (the same as `read="stale"`).

Loop handling (`loop`, see README.md):
* `delayed` (default): the accelerations fed to Mooring.fmu at t_n are the vessel's at the
  communication point, evaluated with the loads held over the previous step; no iteration.
* `mass`: the inertia coefficient a4 (read from Mooring.fmu's parameters) is moved into the
  vessel's surge mass and zero accelerations are fed (equivalent model only; the lumped-mass
  model has no a4).
* `estimate`: use_acceleration_input = false, Mooring.fmu estimates the accelerations from
  successive velocities.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import tempfile
import time
from xml.sax.saxutils import quoteattr
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import vessel_case as vc

MODELS = {"equivalent": 1, "lumped_mass": 2, "quasi_static": 3}
# Mooring.fmu's motion inputs (earth frame) and the vessel's outputs that feed them, in order.
MOTION = ("x", "v", "a", "y", "psi", "vy", "r", "ay", "r_dot")
LOADS = ("Fx", "Fy", "Mz")
LOOPS = ("delayed", "mass", "estimate")


@dataclass
class MooringInfo:
    path: str
    guid: str
    model_identifier: str
    vr: dict  # name -> value reference
    start: dict  # name -> start value (parameters)
    coefficients: list = field(default_factory=list)
    tensions: list = field(default_factory=list)  # the T_<line> outputs


def mooring_info(path: str) -> MooringInfo:
    from fmpy import read_model_description

    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    start = {v.name: v.start for v in md.modelVariables if v.start is not None}
    for n in MOTION + LOADS + ("model", "use_acceleration_input"):
        if n not in vr:
            raise ValueError(f"{path}: no variable `{n}`: not Mooring.fmu's interface")
    coefs = [v.name for v in md.modelVariables if v.causality == "parameter" and v.valueReference >= 100]
    tensions = [v.name for v in md.modelVariables if v.causality == "output" and v.name.startswith("T_")]
    return MooringInfo(path, md.guid, md.coSimulation.modelIdentifier, vr, start, coefs, tensions)


def inertia_a4(info: MooringInfo) -> float:
    if "a4" not in info.start:
        raise ValueError(f"{info.path}: no parameter a4 (the inertia coefficient) to move into the vessel's mass")
    return float(info.start["a4"])


def _check_loop(model: str, loop: str):
    if model not in MODELS:
        raise ValueError(f"model must be one of {list(MODELS)}, got {model!r}")
    if loop not in LOOPS:
        raise ValueError(f"loop must be one of {LOOPS}, got {loop!r}")
    if loop == "mass" and model != "equivalent":
        raise ValueError("loop 'mass' moves the equivalent model's a4 into the vessel: equivalent model only")


def run_python(mooring_fmu: str, model: str = "equivalent", loop: str = "delayed", h: float = 0.1,
               duration: float = 1800.0, case: vc.Case | None = None, coefficients: dict | None = None,
               read: str = "fresh") -> dict:
    """Python master: fmpy FMU2Slave for the mooring, the vessel integrated here."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    _check_loop(model, loop)
    if read not in ("fresh", "stale"):
        raise ValueError(f"read must be 'fresh' or 'stale', got {read!r}")
    case = case or vc.Case()
    comp = vc.components(case)
    info = mooring_info(mooring_fmu)
    n = int(round(duration / h))
    # excitation at t_n and t_n + h/2 (the vessel FMU evaluates the same formula)
    fe = case.excitation_scale * vc.excitation(comp, 0.5 * h * np.arange(2 * n + 1))
    m_extra = inertia_a4(info) if loop == "mass" else 0.0
    vessel = vc.VesselRK4(case, comp, m_extra=m_extra)
    delayed = loop == "delayed"

    def motion():
        w = vessel
        acc = (w.ax, w.ay, w.r_dot) if delayed else (0.0, 0.0, 0.0)
        return [w.x, w.vx, acc[0], w.y, w.psi, w.vy, w.r, acc[1], acc[2]]

    unzip = extract(mooring_fmu)
    try:
        fmu = FMU2Slave(guid=info.guid, unzipDirectory=unzip, modelIdentifier=info.model_identifier, instanceName="mooring")
        vin = [info.vr[k] for k in MOTION]
        vout = [info.vr[k] for k in LOADS + tuple(info.tensions)]
        t_wall = time.perf_counter()
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0, stopTime=n * h)
        fmu.setInteger([info.vr["model"]], [MODELS[model]])
        fmu.setBoolean([info.vr["use_acceleration_input"]], [loop != "estimate"])
        if coefficients:
            fmu.setReal([info.vr[k] for k in coefficients], [float(v) for v in coefficients.values()])
        fmu.enterInitializationMode()
        fmu.setReal(vin, motion())
        fmu.exitInitializationMode()
        loads = fmu.getReal(vout)
        vessel.set_state(vessel.s, *loads[:3], fe[0])
        out = np.empty((n + 1, len(COLUMNS) + len(info.tensions)))
        out[0] = _row(vessel, loads, fe[0])
        t_step = 0.0
        clock = time.perf_counter
        for k in range(n):
            t = k * h
            fmu.setReal(vin, motion())
            c0 = clock()
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t_step += clock() - c0
            vessel.step(h, loads[:3], fe[2 * k], fe[2 * k + 1], fe[2 * k + 2])
            if read == "fresh":
                # the loads are feedthrough outputs (functions of the inputs and the state): give
                # the FMU the motion at the new communication point before reading them
                fmu.setReal(vin, motion())
            loads = fmu.getReal(vout)
            out[k + 1] = _row(vessel, loads, fe[2 * k + 2])
            if not (math.hypot(vessel.x, vessel.y) < 1e3 and abs(vessel.ax) < 1e2 and abs(vessel.ay) < 1e2):
                raise RuntimeError(f"python master: the coupled run diverged at t = {t + h:g} s "
                                   f"(x = {vessel.x:.3g} m, y = {vessel.y:.3g} m, ax = {vessel.ax:.3g} m/s2)")
        fmu.terminate()
        wall = time.perf_counter() - t_wall
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    r = _result("python", model, loop, h, n, out, wall, m_extra, info.tensions)
    r["wall_dostep"] = t_step
    r["read"] = read
    return r


# The columns of a run's time series (after t), then one per line tension T_<line>.
COLUMNS = ("x", "y", "psi", "vx", "vy", "r", "ax", "ay", "r_dot", "Fx", "Fy", "Mz", "F_exc")


def _row(w: vc.VesselRK4, loads, fe):
    return (w.x, w.y, w.psi, w.vx, w.vy, w.r, w.ax, w.ay, w.r_dot, *loads[:3], fe, *loads[3:])


def run_cosim(mooring_fmu: str, vessel_fmu: str, model: str = "equivalent", loop: str = "delayed", h: float = 0.1,
              duration: float = 1800.0, coefficients: dict | None = None) -> dict:
    """libcosim master (libcosimpy): Vessel.fmu and Mooring.fmu, connected by the execution."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    _check_loop(model, loop)
    info = mooring_info(mooring_fmu)
    vinfo = mooring_vessel_vrs(vessel_fmu)
    n = int(round(duration / h))
    step_ns = int(round(h * 1e9))
    m_extra = inertia_a4(info) if loop == "mass" else 0.0

    log_output_level(CosimLogLevel.WARNING)
    tmp = tempfile.mkdtemp(prefix="vessel-cosim-")
    try:
        structure = osp_system_structure(mooring_fmu, vessel_fmu, model, loop, h, m_extra, coefficients)
        path = Path(tmp) / "OspSystemStructure.xml"
        path.write_text(structure)
        t_wall = time.perf_counter()
        ex = CosimExecution.from_osp_config_file(str(path))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    iv = ex.slave_index_from_instance_name("vessel")
    im = ex.slave_index_from_instance_name("mooring")
    if iv is None or im is None:
        raise RuntimeError(f"libcosim did not load both FMUs (vessel index {iv}, mooring index {im})")
    obs = CosimObserver.create_time_series(buffer_size=n + 16)
    ex.add_observer(obs)
    vessel_names = dict(zip(COLUMNS, ("x", "y", "psi", "v", "vy", "r", "a", "ay", "r_dot")), F_exc="F_exc")
    series = [(iv, vinfo[vessel_names[c]]) if c in vessel_names else (im, info.vr[c]) for c in COLUMNS]
    series += [(im, info.vr[c]) for c in info.tensions]
    for s, r in series:
        obs.start_time_series(s, r, CosimVariableType.REAL)
    t_sim = time.perf_counter()
    if not ex.simulate_until(n * step_ns):
        raise RuntimeError("libcosim: simulate_until failed (see the FMUs' messages above)")
    wall = time.perf_counter() - t_wall
    wall_sim = time.perf_counter() - t_sim
    out = np.full((n + 1, len(series)), np.nan)
    for j, (s, r) in enumerate(series):
        # libcosimpy trims the returned samples by counting zero step numbers, which also counts
        # a real step 0: read from step 0 (loses the last sample) and from step 1, and merge.
        for first in (0, 1):
            _, stepno, vals = obs.time_series_real_samples(s, r, from_step=first, sample_count=n + 2)
            stepno = np.asarray(stepno, dtype=int)
            vals = np.asarray(vals)
            sel = (stepno >= 0) & (stepno <= n)
            out[stepno[sel], j] = vals[sel]
    missing = np.isnan(out).any(axis=1)
    if missing.any():
        raise RuntimeError(f"libcosim: {int(missing.sum())} samples missing from the time-series observer")
    r = _result("libcosim", model, loop, h, n, out, wall, m_extra, info.tensions)
    r["wall_simulate"] = wall_sim  # simulate_until alone (initialization and all steps), no FMU loading
    return r


def osp_system_structure(mooring_fmu: str, vessel_fmu: str, model: str, loop: str, h: float,
                         m_extra: float = 0.0, coefficients: dict | None = None) -> str:
    """The `OspSystemStructure.xml` of the run: Vessel.fmu and Mooring.fmu connected by their
    OSP-IS variable groups (`<Name>_OspModelDescription.xml` beside each FMU: fmu-build writes
    Mooring's, build_fmus.py Vessel's), `linear_acceleration` only with loop = delayed, and
    the parameters set by name: `model` (an Integer) by its value, `use_acceleration_input`,
    the vessel's `m_extra`, coefficients. Every group of the vessel's description that the
    mooring's has too is connected (a surge-only vessel: the surge groups)."""
    for fmu, name in ((mooring_fmu, "Mooring"), (vessel_fmu, "Vessel")):
        osp = Path(fmu).resolve().parent / f"{name}_OspModelDescription.xml"
        if not osp.is_file():
            raise FileNotFoundError(f"{osp} is missing (fmu-build writes Mooring's, build_fmus.py Vessel's)")
    have = [set(re.findall(r'<\w+ name="(\w+)">', (Path(f).resolve().parent / f"{n}_OspModelDescription.xml").read_text()))
            for f, n in ((mooring_fmu, "Mooring"), (vessel_fmu, "Vessel"))]
    groups = [g for g in ("linear_displacement", "linear_displacement_y", "angular_displacement",
                          "linear_velocity", "linear_velocity_y", "angular_velocity",
                          "linear_acceleration", "linear_acceleration_y", "angular_acceleration",
                          "force", "force_y", "torque")
              if g in have[0] and g in have[1] and (loop == "delayed" or "acceleration" not in g)]
    mooring_values = [f'<InitialValue variable="model"><Integer value="{MODELS[model]}"/></InitialValue>',
                      '<InitialValue variable="use_acceleration_input">'
                      f'<Boolean value="{str(loop != "estimate").lower()}"/></InitialValue>']
    mooring_values += [f'<InitialValue variable={quoteattr(k)}><Real value="{float(v)!r}"/></InitialValue>'
                       for k, v in (coefficients or {}).items()]
    vessel_values = [f'<InitialValue variable="m_extra"><Real value="{float(m_extra)!r}"/></InitialValue>']
    conns = "\n".join(
        "    <VariableGroupConnection>\n"
        f'      <VariableGroup simulator="vessel" name="{g}"/>\n'
        f'      <VariableGroup simulator="mooring" name="{g}"/>\n'
        "    </VariableGroupConnection>" for g in groups)

    def sim(name, fmu, values):
        vals = "\n".join(f"        {v}" for v in values)
        return (f'    <Simulator name="{name}" source={quoteattr(Path(fmu).resolve().as_uri())} stepSize="{h!r}">\n'
                f"      <InitialValues>\n{vals}\n      </InitialValues>\n    </Simulator>")

    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">\n'
            f"  <StartTime>0.0</StartTime>\n  <BaseStepSize>{h!r}</BaseStepSize>\n  <Algorithm>fixedStep</Algorithm>\n"
            "  <Simulators>\n" + sim("vessel", vessel_fmu, vessel_values) + "\n"
            + sim("mooring", mooring_fmu, mooring_values) + "\n  </Simulators>\n"
            f"  <Connections>\n{conns}\n  </Connections>\n</OspSystemStructure>\n")


def mooring_vessel_vrs(vessel_fmu: str) -> dict:
    from fmpy import read_model_description

    md = read_model_description(vessel_fmu)
    return {v.name: v.valueReference for v in md.modelVariables}


def _result(master, model, loop, h, n, out, wall, m_extra, tensions):
    t = h * np.arange(n + 1)
    r = dict(master=master, model=model, loop=loop, h=h, t=t, wall=wall, m_extra=m_extra, tensions=list(tensions))
    for j, c in enumerate(COLUMNS):
        r[c] = out[:, j]
    r["T"] = out[:, len(COLUMNS):]
    # the surge names of the surge-only example
    r["v"], r["a"] = r["vx"], r["ax"]
    return r


def compare(r1: dict, r2: dict, key: str = "x", t_from: float = 0.0) -> dict:
    """RMS and peak of the difference r2 - r1 of one signal on the common time grid from t_from,
    and the RMS / peak of r1's signal itself."""
    if r1["h"] != r2["h"] or len(r1["t"]) != len(r2["t"]):
        t = r1["t"][r1["t"] >= t_from]
        y1 = np.interp(t, r1["t"], r1[key])
        y2 = np.interp(t, r2["t"], r2[key])
    else:
        sel = r1["t"] >= t_from
        y1, y2 = r1[key][sel], r2[key][sel]
    d = y2 - y1
    return dict(rms_diff=float(np.sqrt(np.mean(d**2))), peak_diff=float(np.max(np.abs(d))),
                rms_ref=float(np.sqrt(np.mean(y1**2))), peak_ref=float(np.max(np.abs(y1))),
                peak1=float(np.max(np.abs(y1))), peak2=float(np.max(np.abs(y2))))
