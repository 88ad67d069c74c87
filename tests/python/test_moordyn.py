"""MoorDyn's own static solve against ours on examples/moordyn/*.dat.

Each MoorDyn v2 input file (the paper's three systems and spread8) is converted with
`mooring import-moordyn`; our catenary (`mooring static --lines`) and MoorDyn (the `moordyn`
package, pinned in tests/requirements.txt: its stationary initial-condition solver, from
`moordyn.Init`) give the horizontal fairlead force of every line at surge offsets 0 and 10 m.
They must agree within 0.5% of that force. MoorDyn's is its top-segment tension
(`GetLineNodeTen(line, N)`), whose horizontal part equals the fairlead's in statics (no
horizontal load along a line at rest); its vertical part misses the top half-segment's
weight, so only the horizontal components are compared.
"""

import csv
import json
import math
import os
import shutil
import subprocess
from pathlib import Path

import moordyn
import pytest

ROOT = Path(__file__).resolve().parents[2]
TOLERANCE = 0.005
OFFSETS = (0.0, 10.0)


@pytest.fixture(scope="module")
def mooring():
    p = Path(os.environ.get("MOORING_BIN", ROOT / "target/release/mooring"))
    assert p.is_file(), f"the CLI {p} does not exist: cargo build --release"
    return p


def ours(mooring, dat, tmp):
    system = tmp / (dat.stem + ".json")
    subprocess.run([str(mooring), "import-moordyn", str(dat), "-o", str(system)], check=True,
                   capture_output=True, text=True)
    cfg = json.loads(system.read_text())
    out = tmp / (dat.stem + "_static.csv")
    # --range 10 --points 3: offsets -10, 0, 10 m
    subprocess.run([str(mooring), "static", "--system", str(system), "--range", "10",
                    "--points", "3", "--lines", "-o", str(out)], check=True,
                   capture_output=True, text=True)
    rows = {float(r["x"]): r for r in csv.DictReader(out.open())}
    names = [ln["name"] for ln in cfg["lines"]]
    return {x: [(float(rows[x][f"Fx_{n}"]), float(rows[x][f"Fy_{n}"])) for n in names]
            for x in OFFSETS}


def coupled_points(dat):
    """Positions of the Vessel/Coupled points, in file order (moordyn.Init's order)."""
    pts, section = [], None
    skip = 0
    for raw in dat.read_text().splitlines():
        if "---" in raw:
            section = "points" if "POINTS" in raw.upper() else None
            skip = 2
            continue
        if section != "points":
            continue
        if skip:
            skip -= 1
            continue
        f = raw.split("#")[0].split()
        if f and f[1].upper() in ("VESSEL", "COUPLED"):
            pts.append([float(v) for v in f[2:5]])
    return pts


def theirs(dat, tmp, offset):
    work = tmp / f"md_{offset:g}"
    work.mkdir()
    inp = work / dat.name
    shutil.copy(dat, inp)
    pts = coupled_points(dat)
    x = [c + (offset if k == 0 else 0.0) for p in pts for k, c in enumerate(p)]
    s = moordyn.Create(str(inp))
    try:
        assert moordyn.Init(s, x, [0.0] * len(x)) == 0
        forces = []
        for i in range(moordyn.GetNumberLines(s)):
            line = moordyn.GetLine(s, i + 1)
            t = moordyn.GetLineNodeTen(line, moordyn.GetLineN(line))
            forces.append((-t[0], -t[1]))  # the line pulls its fairlead with minus this
        return forces
    finally:
        moordyn.Close(s)


@pytest.mark.parametrize("name", ["slack", "moderate", "taut", "spread8"])
def test_static_fairlead_forces_match_moordyn(name, mooring, tmp_path):
    dat = ROOT / "examples/moordyn" / f"{name}.dat"
    ref = ours(mooring, dat, tmp_path)
    worst = 0.0
    for x in OFFSETS:
        md = theirs(dat, tmp_path, x)
        assert len(md) == len(ref[x])
        for i, ((ox, oy), (mx, my)) in enumerate(zip(ref[x], md)):
            h = math.hypot(ox, oy)
            d = math.hypot(ox - mx, oy - my) / h
            worst = max(worst, d)
            assert d < TOLERANCE, (
                f"{name} line {i + 1} at x = {x} m: ours ({ox:.1f}, {oy:.1f}) N, "
                f"MoorDyn ({mx:.1f}, {my:.1f}) N: {100 * d:.3f}% apart")
    print(f"{name}: largest horizontal fairlead-force difference {100 * worst:.3f}%")
