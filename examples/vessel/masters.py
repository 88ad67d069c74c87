"""The two co-simulation masters of the moored-vessel example.

Both use the same coupling (Jacobi, fixed communication step h): over [t_n, t_n + h] the vessel
is integrated with the mooring force Fx(t_n) held, while Mooring.fmu advances from the fairlead
motion x(t_n), v(t_n), a(t_n); then Fx(t_n + h) is exchanged.

* `run_python`: fmpy's low-level FMU2Slave for Mooring.fmu, the vessel's surge equation in
  Python (vessel_case.VesselRK4). `read="fresh"` (default): Fx(t_n + h) is read after the
  vessel's new motion has been set as the FMU's inputs (Fx is a feedthrough output: a function of
  the inputs and the state). `read="stale"`: read right after doStep, as libcosim does.
* `run_cosim`: libcosim (libcosimpy), two FMUs, Vessel.fmu (build_fmus.py) and Mooring.fmu,
  loaded from an OspSystemStructure.xml (`osp_system_structure`) that connects them by their
  OSP-IS variable groups: x, v (, a) -> Mooring.fmu, Fx -> Vessel.fmu. libcosim reads outputs right after
  fmi2DoStep, before the next inputs are set (the same as `read="stale"`).

Loop handling (`loop`, see README.md):
* `delayed` (default): a(t_n) fed to Mooring.fmu is the vessel's acceleration at the
  communication point, evaluated with the Fx held over the previous step; no iteration.
* `mass`: the inertia coefficient a4 (read from Mooring.fmu's parameters) is moved into the
  vessel's mass and a = 0 is fed (equivalent model only; the lumped-mass model has no a4).
* `estimate`: use_acceleration_input = false, Mooring.fmu estimates a from successive v.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
import time
from xml.sax.saxutils import quoteattr
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import vessel_case as vc

MODELS = {"equivalent": 1, "lumped_mass": 2}
LOOPS = ("delayed", "mass", "estimate")


@dataclass
class MooringInfo:
    path: str
    guid: str
    model_identifier: str
    vr: dict  # name -> value reference
    start: dict  # name -> start value (parameters)
    coefficients: list = field(default_factory=list)


def mooring_info(path: str) -> MooringInfo:
    from fmpy import read_model_description

    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    start = {v.name: v.start for v in md.modelVariables if v.start is not None}
    for n in ("x", "v", "a", "Fx", "model", "use_acceleration_input"):
        if n not in vr:
            raise ValueError(f"{path}: no variable `{n}`: not Mooring.fmu's interface")
    coefs = [v.name for v in md.modelVariables if v.causality == "parameter" and v.valueReference >= 100]
    return MooringInfo(path, md.guid, md.coSimulation.modelIdentifier, vr, start, coefs)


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
               hold: str = "zoh", read: str = "fresh") -> dict:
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
    fe = vc.excitation(comp, 0.5 * h * np.arange(2 * n + 1))
    m_extra = inertia_a4(info) if loop == "mass" else 0.0
    vessel = vc.VesselRK4(case, comp, m_extra=m_extra)

    unzip = extract(mooring_fmu)
    try:
        fmu = FMU2Slave(guid=info.guid, unzipDirectory=unzip, modelIdentifier=info.model_identifier, instanceName="mooring")
        vx, vv, va, vf = (info.vr[k] for k in ("x", "v", "a", "Fx"))
        t_wall = time.perf_counter()
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0, stopTime=n * h)
        fmu.setInteger([info.vr["model"]], [MODELS[model]])
        fmu.setBoolean([info.vr["use_acceleration_input"]], [loop != "estimate"])
        if coefficients:
            fmu.setReal([info.vr[k] for k in coefficients], [float(v) for v in coefficients.values()])
        fmu.enterInitializationMode()
        fmu.setReal([vx, vv, va], [vessel.x, vessel.v, 0.0])
        fmu.exitInitializationMode()
        fx = fmu.getReal([vf])[0]
        fx_prev = fx
        a = vessel.accel(vessel.v, fx, fe[0])
        out = np.empty((n + 1, 5))
        out[0] = (vessel.x, vessel.v, a, fx, fe[0])
        t_step = 0.0
        clock = time.perf_counter
        for k in range(n):
            t = k * h
            a_in = a if loop == "delayed" else 0.0
            fmu.setReal([vx, vv, va], [vessel.x, vessel.v, a_in])
            c0 = clock()
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t_step += clock() - c0
            dfx = fx - fx_prev if (hold == "foh" and k > 0) else 0.0
            a = vessel.step(h, fx, fe[2 * k], fe[2 * k + 1], fe[2 * k + 2], dfx)
            fx_prev = fx
            if read == "fresh":
                # Fx is a feedthrough output (a function of the inputs and the state): give the
                # FMU the motion at the new communication point before reading it
                fmu.setReal([vx, vv, va], [vessel.x, vessel.v, a if loop == "delayed" else 0.0])
            fx = fmu.getReal([vf])[0]
            out[k + 1] = (vessel.x, vessel.v, a, fx, fe[2 * k + 2])
            if not (abs(vessel.x) < 1e3 and abs(a) < 1e2):
                raise RuntimeError(f"python master: the coupled run diverged at t = {t + h:g} s (x = {vessel.x:.3g} m, a = {a:.3g} m/s2)")
        fmu.terminate()
        wall = time.perf_counter() - t_wall
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzip, ignore_errors=True)
    r = _result("python", model, loop, h, n, out, wall, m_extra)
    r["wall_dostep"] = t_step
    r["read"] = read
    return r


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
    series = [(iv, vinfo["x"]), (iv, vinfo["v"]), (iv, vinfo["a"]), (im, info.vr["Fx"]), (iv, vinfo["F_exc"])]
    for s, r in series:
        obs.start_time_series(s, r, CosimVariableType.REAL)
    t_sim = time.perf_counter()
    if not ex.simulate_until(n * step_ns):
        raise RuntimeError("libcosim: simulate_until failed (see the FMUs' messages above)")
    wall = time.perf_counter() - t_wall
    wall_sim = time.perf_counter() - t_sim
    out = np.full((n + 1, 5), np.nan)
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
    r = _result("libcosim", model, loop, h, n, out, wall, m_extra)
    r["wall_simulate"] = wall_sim  # simulate_until alone (initialization and all steps), no FMU loading
    return r


def osp_system_structure(mooring_fmu: str, vessel_fmu: str, model: str, loop: str, h: float,
                         m_extra: float = 0.0, coefficients: dict | None = None) -> str:
    """The `OspSystemStructure.xml` of the run: Vessel.fmu and Mooring.fmu connected by their
    OSP-IS variable groups (`<Name>_OspModelDescription.xml` beside each FMU: fmu-build writes
    Mooring's, build_fmus.py Vessel's), `linear_acceleration` only with loop = delayed, and
    the parameters set by name: `model` (an Integer) by its value, `use_acceleration_input`,
    the vessel's `m_extra`, coefficients."""
    for fmu, name in ((mooring_fmu, "Mooring"), (vessel_fmu, "Vessel")):
        osp = Path(fmu).resolve().parent / f"{name}_OspModelDescription.xml"
        if not osp.is_file():
            raise FileNotFoundError(f"{osp} is missing (fmu-build writes Mooring's, build_fmus.py Vessel's)")
    groups = ["linear_displacement", "linear_velocity", "force"]
    if loop == "delayed":
        groups.insert(2, "linear_acceleration")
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


def _result(master, model, loop, h, n, out, wall, m_extra):
    t = h * np.arange(n + 1)
    return dict(master=master, model=model, loop=loop, h=h, t=t, x=out[:, 0], v=out[:, 1], a=out[:, 2],
                Fx=out[:, 3], F_exc=out[:, 4], wall=wall, m_extra=m_extra)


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
