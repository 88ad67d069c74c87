"""MoorPy against ours: the quasi-static catenary's loads and stiffness at vessel poses.

MoorPy (NREL's quasi-static mooring code, the `moorpy` package pinned in
tests/requirements.txt) solves the same elastic catenary with frictionless seabed contact as
our quasi-static model (src/physics/catenary.rs, multisection.rs) but is written
independently: each line its own catenary in its vertical plane, a line of sections as
separate lines joined by massless free points whose equilibrium MoorPy solves. Each system is
built in MoorPy from our JSON file (`moorpy_system`: depth, density, gravity; per line type
the mass per length, the volume-equivalent diameter `buoyancy_diameter` and `EA`; anchors
fixed; the fairleads on a coupled body at the vessel's reference point), then at several poses
`x, y, psi`:

* `test_loads_match_moorpy`: `mooring static --pose` against MoorPy's body force
  (`Body.getForces(lines_only=True)`): `Fx, Fy, Fz` within 1e-6 of the vertical load `|Fz|`,
  `Mz` within 1e-6 of `|Fz|` times the largest fairlead radius, every fairlead tension within
  1e-6 of itself;
* `test_stiffness_matches_moorpy`: `mooring stiffness --pose` (printed to 7 digits) against
  MoorPy's, the (x, y, psi) block, each entry within 2e-6 of `sqrt(K_aa K_bb)` (for a yaw
  stiffness of zero, two lines in one plane with their fairleads at the reference point,
  `K_xx R^2` with `R` the fairlead radius plus 1 m stands in for `K_psipsi`). MoorPy's is its
  analytic body stiffness (`Body.getStiffnessA`) for lines of one section, and the central
  differences of its loads (steps 0.01 m and 1e-4 rad, the joints solved again at each) for
  lines of sections: its analytic coupled stiffness (`System.getCoupledStiffnessA`) leaves a
  free joint resting on the seabed free to move vertically (its catenary clamps the line end
  to the seabed, its joint stiffness does not) and is 2.7e-4 off those differences there.

The systems: the paper's three (examples/slack, moderate, taut), spread8, turret3, and a
chain-wire-chain spread with a reference point off the origin (three lines of three sections,
the bottom chains on the seabed).

`test_imported_moordyn_files_match_moorpy`: MoorPy also reads MoorDyn v2 input files, so the
MoorDyn files of examples/moordyn, read by MoorPy (`System(file=...)`, its vessel points
coupled) and converted by `mooring import-moordyn`, must give the same fairlead force of every
line at surge offsets -10, 0 and 10 m (`mooring static --lines`), within 1e-6 of that line's
vertical force: a check of the importer's reading of the format against another reader.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import moorpy
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
FORCE_TOL = 1e-6
TENSION_TOL = 1e-6
STIFFNESS_TOL = 2e-6
POSES = ((0.0, 0.0, 0.0), (20.0, 0.0, 0.0), (-30.0, 0.0, 0.0), (10.0, 15.0, 0.05),
         (0.0, -25.0, -0.08))
EXAMPLES = ("slack", "moderate", "taut", "spread8", "turret3")


@pytest.fixture(scope="module")
def mooring():
    p = Path(os.environ.get("MOORING_BIN", ROOT / "target/release/mooring"))
    assert p.is_file(), f"the CLI {p} does not exist: cargo build --release"
    return p


def chain_wire_chain() -> dict:
    """Three chain-wire-chain lines around a vessel whose reference point is off the origin."""
    cfg = json.loads((ROOT / "examples/turret3.json").read_text())
    cfg["name"] = "chain_wire_chain"
    cfg["description"] = "test_moorpy: three lines of three sections, reference point (5, -3, 0)"
    cfg["environment"]["water_depth"] = 300.0
    cfg["line_types"]["wire"] = {
        "diameter": 0.09, "mass_per_length": 35.0, "axial_stiffness": 6.0e8,
        "cdn": 1.2, "cdt": 0.01, "can": 1.0, "cat": 0.0, "internal_damping": 4.0e5}
    cfg["vessel"] = {"reference_point": [5.0, -3.0, 0.0]}
    cfg["lines"] = [{
        "name": f"cwc{k}",
        "anchor": [1100.0 * math.cos(a), 1100.0 * math.sin(a), -300.0],
        "fairlead": [20.0 * math.cos(a), 20.0 * math.sin(a), -10.0],
        "sections": [
            {"line_type": "chain_95", "length": 300.0, "segments": 10},
            {"line_type": "wire", "length": 800.0, "segments": 10},
            {"line_type": "chain_95", "length": 100.0, "segments": 10}],
    } for k, a in enumerate((0.3, 2.4, 4.4))]
    return cfg


@pytest.fixture(scope="module")
def systems(tmp_path_factory):
    """name -> (path of our JSON file, its content)."""
    out = {n: (ROOT / f"examples/{n}.json", json.loads((ROOT / f"examples/{n}.json").read_text()))
           for n in EXAMPLES}
    cfg = chain_wire_chain()
    path = tmp_path_factory.mktemp("moorpy") / "chain_wire_chain.json"
    path.write_text(json.dumps(cfg, indent=1))
    out["chain_wire_chain"] = (path, cfg)
    return out


def axial_stiffness(lt: dict) -> float:
    if "axial_stiffness" in lt:
        return lt["axial_stiffness"]
    return lt["youngs_modulus"] * math.pi * lt["diameter"] ** 2 / 4.0


class MoorPySystem:
    """Our system file as a MoorPy system: fixed anchors, the fairleads on a coupled body."""

    def __init__(self, cfg: dict):
        env = cfg["environment"]
        ms = moorpy.System(depth=env["water_depth"], rho=env["water_density"], g=env["gravity"])
        for name, lt in cfg["line_types"].items():
            ms.setLineType(name=name, lineType={
                "m": lt["mass_per_length"],
                "d_vol": lt.get("buoyancy_diameter", lt["diameter"]),
                "EA": axial_stiffness(lt)})
        self.ref = np.array((cfg.get("vessel") or {}).get("reference_point", [0.0, 0.0, 0.0]))
        self.body = ms.addBody(-1, np.r_[self.ref, 0.0, 0.0, 0.0])
        self.fairlead_lines = []
        for line in cfg["lines"]:
            sections = line.get("sections") or [
                {"line_type": line["line_type"], "length": line["length"]}]
            anchor = np.array(line["anchor"], dtype=float)
            fairlead = self.ref + np.array(line["fairlead"], dtype=float)
            total = sum(s["length"] for s in sections)
            prev = ms.addPoint(1, anchor)
            done = 0.0
            for k, s in enumerate(sections):
                done += s["length"]
                if k + 1 < len(sections):
                    # a free joint, started on the chord and placed by the equilibrium solve
                    end = ms.addPoint(0, anchor + (fairlead - anchor) * (0.95 * done / total))
                else:
                    end = ms.addPoint(1, line["fairlead"], body=self.body.number)
                ms.addLine(s["length"], s["line_type"], pointA=prev.number, pointB=end.number)
                prev = end
            self.fairlead_lines.append(ms.lineList[-1])
        ms.initialize()
        self.ms = ms
        self.has_joints = any(p.type == 0 for p in ms.pointList)

    def at(self, pose):
        x, y, psi = pose
        self.body.setPosition(np.r_[self.ref + [x, y, 0.0], 0.0, 0.0, psi])
        for line in self.ms.lineList:
            line.staticSolve(tol=1e-10)
        if self.has_joints:
            # (its lines solved to 0.01 of this tolerance on the way)
            assert self.ms.solveEquilibrium(tol=1e-9, maxIter=2000), "MoorPy: no equilibrium"

    def loads(self):
        f6 = self.body.getForces(lines_only=True)
        tensions = [float(np.linalg.norm(line.fB)) for line in self.fairlead_lines]
        return f6[[0, 1, 2, 5]], tensions

    def stiffness(self, pose):
        """K = -d(Fx, Fy, Mz)/d(x, y, psi) at `pose` (module docs)."""
        self.at(pose)
        if not self.has_joints:
            k = self.body.getStiffnessA(lines_only=True, all_DOFs=True)
            return k[np.ix_([0, 1, 5], [0, 1, 5])]
        k = np.zeros((3, 3))
        for j, h in enumerate((0.01, 0.01, 1e-4)):
            step = np.zeros(3)
            step[j] = h
            self.at(np.asarray(pose) + step)
            plus = self.loads()[0][[0, 1, 3]]
            self.at(np.asarray(pose) - step)
            minus = self.loads()[0][[0, 1, 3]]
            k[:, j] = -(plus - minus) / (2.0 * h)
        self.at(pose)
        return k


def pose_arg(pose) -> str:
    return ",".join(f"{v:.17g}" for v in pose)


def our_loads(mooring, path, cfg, pose):
    out = subprocess.run([str(mooring), "static", "--system", str(path), "--pose", pose_arg(pose)],
                         check=True, capture_output=True, text=True).stdout
    header, row = out.strip().splitlines()[:2]
    d = dict(zip(header.split(","), map(float, row.split(","))))
    return (np.array([d["Fx"], d["Fy"], d["Fz"], d["Mz"]]),
            [d[f"T_{line['name']}"] for line in cfg["lines"]])


def our_stiffness(mooring, path, pose):
    out = subprocess.run([str(mooring), "stiffness", "--system", str(path), "--pose",
                          pose_arg(pose)], check=True, capture_output=True, text=True).stdout
    rows = [line.split()[1:] for line in out.splitlines()
            if line.split()[:1] in (["Fx"], ["Fy"], ["Mz"])]
    k = np.array(rows, dtype=float)
    assert k.shape == (3, 3), out
    return k


def fairlead_radius(cfg) -> float:
    return max(math.hypot(*line["fairlead"][:2]) for line in cfg["lines"]) + 1.0


@pytest.mark.parametrize("name", EXAMPLES + ("chain_wire_chain",))
def test_loads_match_moorpy(mooring, systems, name):
    path, cfg = systems[name]
    mp = MoorPySystem(cfg)
    worst_f = worst_t = 0.0
    for pose in POSES:
        f, t = our_loads(mooring, path, cfg, pose)
        mp.at(pose)
        g, u = mp.loads()
        scale = abs(g[2])
        assert scale > 0.0
        err = np.abs(f - g) / (scale * np.array([1.0, 1.0, 1.0, fairlead_radius(cfg)]))
        terr = max(abs(a - b) / b for a, b in zip(t, u))
        worst_f, worst_t = max(worst_f, float(err.max())), max(worst_t, terr)
        assert err.max() <= FORCE_TOL, f"{name} at {pose}: ours {f}, MoorPy {g}"
        assert terr <= TENSION_TOL, f"{name} at {pose}: tensions ours {t}, MoorPy {u}"
    print(f"{name}: loads within {worst_f:.1e} of |Fz|, tensions within {worst_t:.1e}")


@pytest.mark.parametrize("name", EXAMPLES + ("chain_wire_chain",))
def test_stiffness_matches_moorpy(mooring, systems, name):
    path, cfg = systems[name]
    mp = MoorPySystem(cfg)
    worst = 0.0
    for pose in POSES:
        k = our_stiffness(mooring, path, pose)
        kk = mp.stiffness(pose)
        d = np.abs(np.diag(kk))
        d[2] = max(d[2], max(d[0], d[1]) * fairlead_radius(cfg) ** 2)
        assert d.min() > 0.0, kk
        err = float((np.abs(k - kk) / np.sqrt(np.outer(d, d))).max())
        worst = max(worst, err)
        assert err <= STIFFNESS_TOL, f"{name} at {pose}:\nours\n{k}\nMoorPy\n{kk}"
    print(f"{name}: stiffness within {worst:.1e} of sqrt(K_aa K_bb)")


@pytest.mark.parametrize("dat", sorted((ROOT / "examples/moordyn").glob("*.dat")),
                         ids=lambda p: p.stem)
def test_imported_moordyn_files_match_moorpy(mooring, tmp_path, dat):
    system = tmp_path / (dat.stem + ".json")
    subprocess.run([str(mooring), "import-moordyn", str(dat), "-o", str(system)], check=True,
                   capture_output=True, text=True)
    names = [line["name"] for line in json.loads(system.read_text())["lines"]]
    out = subprocess.run([str(mooring), "static", "--system", str(system), "--range", "10",
                          "--points", "3", "--lines"], check=True, capture_output=True,
                         text=True).stdout.strip().splitlines()
    header = out[0].split(",")
    rows = {float(r.split(",")[0]): dict(zip(header, map(float, r.split(",")))) for r in out[1:]}
    ms = moorpy.System(file=str(dat))
    ms.initialize()
    assert len(ms.lineList) == len(names)
    coupled = [(p, p.r.copy()) for p in ms.pointList if p.type == -1]
    assert coupled, "no vessel points"
    worst = 0.0
    for x in (-10.0, 0.0, 10.0):
        for p, r0 in coupled:
            p.setPosition(r0 + [x, 0.0, 0.0])
        for line in ms.lineList:
            line.staticSolve(tol=1e-10)
        for name, line in zip(names, ms.lineList):
            ours = np.array([rows[x][f"{c}_{name}"] for c in ("Fx", "Fy", "Fz")])
            err = float(np.abs(ours - line.fB).max() / abs(line.fB[2]))
            worst = max(worst, err)
            assert err <= FORCE_TOL, f"{dat.name}, line {name}, x = {x}: ours {ours}, MoorPy {line.fB}"
    print(f"{dat.stem}: fairlead forces within {worst:.1e} of each line's vertical force")
