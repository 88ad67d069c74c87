"""Build the vessel FMU (and, on request, a development stand-in of Mooring.fmu).

    python examples/vessel/build_fmus.py [--out target/fmu] [--standin]

* `Vessel.fmu`: the library in examples/vessel/fmu (Rust, no dependencies, `cargo build
  --release`), a modelDescription.xml written here, and resources/vessel.csv: the vessel's
  parameters and the excitation components of `vessel_case.Case()` (fixed seed).
* `--standin`: also `MooringStandIn.fmu`, same library, with Mooring.fmu's variables and value
  references, built from the quasi-static curve of examples/slack.json (`mooring static`).
  It is NOT the project's FMU: it only lets the example run before Mooring.fmu exists.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
import vessel_case as vc  # noqa: E402

UNITS = ["m", "m/s", "m/s2", "N", "kg", "N.s/m", "N/m", "N/m3", "N.s3/m3", "s", "1"]


def cargo_build() -> Path:
    target = ROOT / "target" / "vessel-fmu"
    env = dict(os.environ, CARGO_TARGET_DIR=str(target))
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=HERE / "fmu", env=env, check=True)
    lib = target / "release" / "libvesselfmu.so"
    if not lib.is_file():
        raise SystemExit(f"build_fmus: {lib} missing after cargo build")
    return lib


def model_description(name, ident, guid, variables, description):
    """variables: list of dicts(name, vr, type, causality, variability, start, unit, description)"""
    units = "".join(f'<Unit name="{u}"/>' for u in UNITS)
    mv = []
    outputs = []
    for i, v in enumerate(variables, 1):
        attrs = f'name={quoteattr(v["name"])} valueReference="{v["vr"]}" causality="{v["causality"]}"'
        attrs += f' variability="{v.get("variability", "continuous")}"'
        if v.get("initial"):
            attrs += f' initial="{v["initial"]}"'
        attrs += f' description={quoteattr(v.get("description", ""))}'
        inner = ""
        if v["type"] == "Real":
            inner = "<Real"
            if v.get("unit"):
                inner += f' unit="{v["unit"]}"'
            if "start" in v:
                inner += f' start="{v["start"]!r}"'
            inner += "/>"
        elif v["type"] == "Integer":
            inner = f'<Integer start="{v["start"]}"/>'
        elif v["type"] == "Boolean":
            inner = f'<Boolean start="{"true" if v["start"] else "false"}"/>'
        mv.append(f"    <ScalarVariable {attrs}>{inner}</ScalarVariable>")
        if v["causality"] == "output":
            outputs.append(i)
    out = "".join(f'<Unknown index="{i}" dependencies=""/>' for i in outputs)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{name}" guid="{guid}" description={quoteattr(description)}
  generationTool="mooring-fmu examples/vessel/build_fmus.py" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="{ident}" canHandleVariableCommunicationStepSize="true"
    canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>{units}</UnitDefinitions>
  <DefaultExperiment startTime="0" stepSize="0.1"/>
  <ModelVariables>
{chr(10).join(mv)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>{out}</Outputs>
    <InitialUnknowns>{out}</InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def pack(path: Path, ident: str, lib: Path, xml: str, resources: dict[str, str]):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", xml)
        z.write(lib, f"binaries/linux64/{ident}.so")
        for n, text in resources.items():
            z.writestr(f"resources/{n}", text)
    tmp.replace(path)


def build_vessel(lib: Path, out: Path, case: vc.Case) -> Path:
    comp = vc.components(case)
    csv = vc.resource_rows(case, comp)
    guid = "vessel-" + hashlib.sha256(csv.encode() + lib.read_bytes()).hexdigest()[:32]
    var = [
        dict(name="x", vr=0, type="Real", causality="output", unit="m", initial="calculated", description="surge offset of the vessel (fairlead) from its mean static position"),
        dict(name="v", vr=1, type="Real", causality="output", unit="m/s", initial="calculated", description="surge velocity"),
        dict(name="a", vr=2, type="Real", causality="output", unit="m/s2", initial="calculated", description="surge acceleration at the communication point (with the Fx held over the last step)"),
        dict(name="Fx", vr=3, type="Real", causality="input", unit="N", start=0.0, description="horizontal mooring force on the vessel (Mooring.fmu's Fx)"),
        dict(name="F_exc", vr=4, type="Real", causality="output", unit="N", initial="calculated", description="wave excitation force (wave-frequency + slow drift)"),
        dict(name="M", vr=10, type="Real", causality="parameter", variability="fixed", initial="exact", unit="kg", start=case.M, description="vessel mass"),
        dict(name="A11", vr=11, type="Real", causality="parameter", variability="fixed", initial="exact", unit="kg", start=case.A11, description="surge added mass"),
        dict(name="B", vr=12, type="Real", causality="parameter", variability="fixed", initial="exact", unit="N.s/m", start=case.B, description="linear surge damping"),
        dict(name="m_extra", vr=13, type="Real", causality="parameter", variability="fixed", initial="exact", unit="kg", start=0.0, description="extra mass: the mooring's inertia a4 when moved into the vessel"),
        dict(name="x0", vr=14, type="Real", causality="parameter", variability="fixed", initial="exact", unit="m", start=0.0, description="initial offset"),
        dict(name="v0", vr=15, type="Real", causality="parameter", variability="fixed", initial="exact", unit="m/s", start=0.0, description="initial velocity"),
        dict(name="excitation_scale", vr=16, type="Real", causality="parameter", variability="fixed", initial="exact", unit="1", start=1.0, description="factor on the excitation force"),
    ]
    xml = model_description("Vessel", "vessel", guid, var, "Surge of a moored vessel, RK4 with the mooring force held over each step")
    path = out / "Vessel.fmu"
    pack(path, "vessel", lib, xml, {"vessel.csv": csv})
    return path


STANDIN_COEF = {"a3": 5.0e4, "a4": 1.0e5, "a12": 2.0e4}  # N s/m, kg, N s^3/m^3
STANDIN_TAU = 3.0  # s


def build_standin(lib: Path, out: Path, static_csv: str | None = None) -> Path:
    csv_path = Path(static_csv) if static_csv else ROOT / "target" / "vessel" / "slack-static.csv"
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    static_csv or subprocess.run(
        ["cargo", "run", "--release", "--quiet", "--bin", "mooring", "--", "static", "--system", "examples/slack.json",
         "--range", "60", "--points", "241", "-o", str(csv_path)],
        cwd=ROOT, check=True)
    x, R = np.loadtxt(csv_path, delimiter=",", skiprows=1).T
    sel = np.abs(x) <= 40
    a1, a2 = np.linalg.lstsq(np.c_[x[sel], x[sel] ** 3], R[sel], rcond=None)[0]
    coef = {"a1": a1, "a2": a2, **STANDIN_COEF}
    rows = ["# stand-in of Mooring.fmu (examples/vessel/build_fmus.py --standin): NOT a cable model"]
    rows += [f"static,{float(xi)!r},{float(ri)!r}" for xi, ri in zip(x, R)]
    rows += [f"coef,{k},{float(v)!r}" for k, v in coef.items()]
    rows.append(f"tau,{STANDIN_TAU!r}")
    csv = "\n".join(rows) + "\n"
    guid = "standin-" + hashlib.sha256(csv.encode() + lib.read_bytes()).hexdigest()[:32]
    units = {"a1": "N/m", "a2": "N/m3", "a3": "N.s/m", "a4": "kg", "a12": "N.s3/m3"}
    var = [
        dict(name="x", vr=0, type="Real", causality="input", unit="m", start=0.0),
        dict(name="v", vr=1, type="Real", causality="input", unit="m/s", start=0.0),
        dict(name="a", vr=2, type="Real", causality="input", unit="m/s2", start=0.0),
        dict(name="Fx", vr=3, type="Real", causality="output", unit="N", initial="calculated"),
        dict(name="a_used", vr=4, type="Real", causality="output", unit="m/s2", initial="calculated"),
        dict(name="model", vr=10, type="Integer", causality="parameter", variability="fixed", initial="exact", start=1,
             description="1 equivalent (polynomial), 2 lumped_mass (STAND-IN: static curve + lagged damping)"),
        dict(name="use_acceleration_input", vr=11, type="Boolean", causality="parameter", variability="fixed", initial="exact", start=True),
    ] + [dict(name=k, vr=100 + i, type="Real", causality="parameter", variability="tunable", initial="exact", unit=units[k], start=float(v))
         for i, (k, v) in enumerate(coef.items())]
    xml = model_description("MooringStandIn", "mooringstandin", guid, var, "Development stand-in of Mooring.fmu (not a cable model)")
    path = out / "MooringStandIn.fmu"
    pack(path, "mooringstandin", lib, xml, {"standin.csv": csv})
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "target" / "fmu"))
    ap.add_argument("--standin", action="store_true", help="also build MooringStandIn.fmu")
    ap.add_argument("--static-csv", help="stand-in: an existing `mooring static` CSV (x,R) instead of running it")
    a = ap.parse_args(argv)
    if shutil.which("cargo") is None:
        raise SystemExit("build_fmus: cargo not found")
    lib = cargo_build()
    out = Path(a.out)
    print(build_vessel(lib, out, vc.Case()))
    if a.standin:
        print(build_standin(lib, out, a.static_csv))


if __name__ == "__main__":
    main()
