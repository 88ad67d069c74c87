"""Build the vessel FMU.

    python examples/vessel/build_fmus.py [--out target/fmu]

`Vessel.fmu`: the library in examples/vessel/fmu (Rust, on the project's generic FMI slave
crate fmi2-slave; `cargo build --release -p vessel-fmu` in the workspace), a modelDescription.xml
written here, and resources/vessel.csv: the vessel's parameters and the excitation components of
`vessel_case.Case()` (fixed seed). The mooring is the project's Mooring.fmu (`make fmu`).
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

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
import vessel_case as vc  # noqa: E402

UNITS = ["m", "m/s", "m/s2", "N", "kg", "N.s/m", "N/m", "N/m3", "N.s3/m3", "s", "1"]


def cargo_build() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    target = target if target.is_absolute() else ROOT / target
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "vessel-fmu"], cwd=ROOT, check=True)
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
    canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>{units}</UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError"/>
    <Category name="logStatusWarning"/>
    <Category name="logEvents"/>
    <Category name="logAll"/>
  </LogCategories>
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
    (out / "Vessel_OspModelDescription.xml").write_text(osp_model_description(var))
    return path


# The vessel's side of the OSP-IS groups of Mooring_OspModelDescription.xml (fmu-build/src/osp.rs):
# the same group names, mirrored causality (the vessel outputs the motion and takes the force).
OSP_GROUPS = [("output", "m", "LinearDisplacement", "linear_displacement"),
              ("output", "m/s", "LinearVelocity", "linear_velocity"),
              ("output", "m/s2", "LinearAcceleration", "linear_acceleration"),
              ("input", "N", "Force", "force")]
OSP_BASE_UNITS = {"m": 'm="1"', "m/s": 'm="1" s="-1"', "m/s2": 'm="1" s="-2"', "N": 'kg="1" m="1" s="-2"'}


def osp_model_description(variables) -> str:
    """`Vessel_OspModelDescription.xml`: the variable groups, generated from the variable table
    (every output x, v, a and input Fx by causality and unit; F_exc is an output in N, not a
    group member)."""
    groups, units = [], []
    for causality, unit, kind, name in OSP_GROUPS:
        members = [v["name"] for v in variables
                   if v["causality"] == causality and v.get("unit") == unit and v["name"] != "F_exc"]
        if members:
            refs = "".join(f'\n      <Variable ref="{m}" unit="{unit}"/>' for m in members)
            groups.append(f'    <{kind} name="{name}">{refs}\n    </{kind}>')
            units.append(f'    <Unit name="{unit}"><BaseUnit {OSP_BASE_UNITS[unit]}/></Unit>')
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">\n'
            "  <UnitDefinitions>\n" + "\n".join(units) + "\n  </UnitDefinitions>\n"
            "  <VariableGroups>\n" + "\n".join(groups) + "\n  </VariableGroups>\n</OspModelDescription>\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(ROOT / "target" / "fmu"))
    a = ap.parse_args(argv)
    if shutil.which("cargo") is None:
        raise SystemExit("build_fmus: cargo not found")
    lib = cargo_build()
    out = Path(a.out)
    print(build_vessel(lib, out, vc.Case()))


if __name__ == "__main__":
    main()
