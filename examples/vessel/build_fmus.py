"""Build the vessel FMU.

    python examples/vessel/build_fmus.py [--out target/fmu]

`Vessel.fmu`: the library in examples/vessel/fmu (Rust, on the project's generic FMI slave
crate fmi2-slave; `cargo build --release -p vessel-fmu` in the workspace), a modelDescription.xml
written here from fmu/variables.txt (the variables' one declaration, which the library's build.rs
reads too), and resources/vessel.csv: the vessel's parameters and the excitation components of
the case (fixed seed). The moorings are the project's Mooring.fmu (`make fmu`), Spread8.fmu
(`make fmu-package`) and Turret3.fmu (`mooring_fmu("turret3")`, built here).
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

UNITS = ["m", "m/s", "m/s2", "rad", "rad/s", "rad/s2", "N", "N.m", "kg", "kg.m2", "N.s/m", "N.m.s/rad", "1"]
VARIABLES_TXT = HERE / "fmu" / "variables.txt"


def variables(case: vc.Case) -> list[dict]:
    """Vessel.fmu's variables from fmu/variables.txt (the one declaration; the FMU's build.rs
    reads the same file), the case's parameter values as the parameters' start values (they
    are the resources/vessel.csv rows the FMU starts from)."""
    out = []
    for line in VARIABLES_TXT.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        vr, name, causality, unit, default, description = (f.strip() for f in line.split("|"))
        v = dict(name=name, vr=int(vr), type="Real", causality=causality, unit=unit, description=description)
        if causality == "output":
            v["initial"] = "calculated"
        elif causality == "parameter":
            v.update(variability="fixed", initial="exact",
                     start=float(getattr(case, name)) if name in vc.PARAMETERS else float(default))
        else:
            v["start"] = float(default)
        out.append(v)
    return out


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
    var = variables(case)
    xml = model_description("Vessel", "vessel", guid, var, "Surge, sway and yaw of a moored vessel (linear manoeuvring model), RK4 with the mooring loads held over each step")
    path = out / "Vessel.fmu"
    pack(path, "vessel", lib, xml, {"vessel.csv": csv})
    (out / "Vessel_OspModelDescription.xml").write_text(osp_model_description(var))
    return path


# The vessel's side of the OSP-IS groups of Mooring_OspModelDescription.xml (fmu-build/src/osp.rs):
# the same group names, mirrored causality (the vessel outputs the motion and takes the loads),
# a variable of another direction in a group of its own, named with the direction's suffix.
OSP_GROUPS = [("output", "m", "LinearDisplacement", "linear_displacement"),
              ("output", "m/s", "LinearVelocity", "linear_velocity"),
              ("output", "m/s2", "LinearAcceleration", "linear_acceleration"),
              ("output", "rad", "AngularDisplacement", "angular_displacement"),
              ("output", "rad/s", "AngularVelocity", "angular_velocity"),
              ("output", "rad/s2", "AngularAcceleration", "angular_acceleration"),
              ("input", "N", "Force", "force"),
              ("input", "N.m", "Torque", "torque")]
OSP_BASE_UNITS = {"m": 'm="1"', "m/s": 'm="1" s="-1"', "m/s2": 'm="1" s="-2"', "rad": 'rad="1"',
                  "rad/s": 's="-1" rad="1"', "rad/s2": 's="-2" rad="1"', "N": 'kg="1" m="1" s="-2"',
                  "N.m": 'kg="1" m="2" s="-2"'}


def direction_suffix(name: str) -> str:
    """fmu-build/src/osp.rs's `direction_suffix`."""
    return "_y" if name in ("y", "vy", "ay", "Fy") else "_z" if name == "Fz" else ""


def osp_model_description(variables) -> str:
    """`Vessel_OspModelDescription.xml`: the variable groups, generated from the variable table
    (every output of a kinematic unit and every input of a force unit, by causality and unit;
    F_exc is an output in N, not a group member)."""
    groups, units = [], []
    for causality, unit, kind, name in OSP_GROUPS:
        members = [v["name"] for v in variables if v["causality"] == causality and v.get("unit") == unit]
        for suffix in dict.fromkeys(direction_suffix(m) for m in members):
            refs = "".join(f'\n      <Variable ref="{m}" unit="{unit}"/>' for m in members if direction_suffix(m) == suffix)
            groups.append(f'    <{kind} name="{name}{suffix}">{refs}\n    </{kind}>')
        if members:
            units.append(f'    <Unit name="{unit}"><BaseUnit {OSP_BASE_UNITS[unit]}/></Unit>')
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<OspModelDescription xmlns="https://open-simulation-platform.com/OspModelDescription/1.0.0" version="1.0">\n'
            "  <UnitDefinitions>\n" + "\n".join(units) + "\n  </UnitDefinitions>\n"
            "  <VariableGroups>\n" + "\n".join(groups) + "\n  </VariableGroups>\n</OspModelDescription>\n")


def mooring_fmu(system: str, out: Path | None = None) -> Path:
    """The Mooring FMU of `examples/<system>.json` for the systems `make fmu-package` does not
    package (turret3): built here, as fmu-package builds Spread8.fmu (fmu-build with the host
    build of the FMU library; no equivalent model for a system that is not surge-only), into
    target/fmu/<system>/<System>.fmu beside its Mooring_OspModelDescription.xml. Rebuilt when
    the configuration or a binary is newer than the FMU."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    target = target if target.is_absolute() else ROOT / target
    path = out or target / "fmu" / system / f"{system.capitalize()}.fmu"
    cfg = ROOT / "examples" / f"{system}.json"
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "mooring-fmu-binary", "-p", "fmu-build"],
                   cwd=ROOT, check=True)
    lib = target / "release" / "libmooring_fmu_binary.so"
    tool = target / "release" / "fmu-build"
    newest = max(p.stat().st_mtime for p in (cfg, lib, tool))
    if not path.is_file() or path.stat().st_mtime < newest:
        path.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(tool), "--system", str(cfg), "-o", str(path), "--library", f"linux64={lib}"],
                       cwd=ROOT, check=True, capture_output=True, text=True)
    return path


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
