"""MoorDyn against ours: the static solve on examples/moordyn/*.dat, and spread8 in motion.

Each MoorDyn v2 input file (the paper's three systems and spread8) is converted with
`mooring import-moordyn`; our catenary (`mooring static --lines`) and MoorDyn (the `moordyn`
package, pinned in tests/requirements.txt: its stationary initial-condition solver, from
`moordyn.Init`) give the horizontal fairlead force of every line at surge offsets 0 and 10 m.
They must agree within 0.5% of that force. MoorDyn's is its top-segment tension
(`GetLineNodeTen(line, N)`), whose horizontal part equals the fairlead's in statics (no
horizontal load along a line at rest); its vertical part misses the top half-segment's
weight, so only the horizontal components are compared.

`test_spread8_in_motion_matches_moordyn`: both codes under the same 150 s surge-sway-yaw motion
of spread8 (benches/moordyn/spread.py), Fx, Fy, Mz within 1.5 % of their standard deviations
(about 25 s).

`test_slack_in_motion_matches_moordyn`: the slack system under `make moordyn-compare`'s 840 s
motion at 20 segments, R within 2 % of its standard deviation (the segment law, below).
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


# ------------------------------------------------------------------------------------------
# spread8 in motion: MoorDyn and our lumped-mass model under the same surge-sway-yaw motion
# (benches/moordyn/spread.py, the short version of `make moordyn-compare ARGS="--system
# spread8"`): 150 s at 20 segments, MoorDyn through one coupled point per hull corner.
#
# Measured (benches/moordyn/README.md, "spread8"): ours vs MoorDyn at 20 segments 0.51 / 0.72
# / 0.74 % of std(Fx) / std(Fy) / std(Mz) over [40, 150] s, while each code is 2.0-2.6 % from
# its own 40-segment result: the codes agree well inside their discretisation error. The
# tolerance, 1.5 %, is twice the measured difference and still below that discretisation
# error; MoorDyn driven without the yaw (psi = 0) is rejected by it (measured: Fx 23 %, Fy
# 34 %, Mz 101 % apart).
SPREAD_TOLERANCE = 0.015
SPREAD_SEGMENTS = 20


def _bench(name):
    """A module of benches/moordyn (`compare`, `spread`), which the tests drive as the bench does."""
    import importlib
    import sys

    path = str(ROOT / "benches" / "moordyn")
    if path not in sys.path:
        sys.path.insert(0, path)
    return importlib.import_module(name)


def test_spread8_in_motion_matches_moordyn(mooring, tmp_path):
    import numpy as np

    sp = _bench("spread")
    system = ROOT / "examples/spread8.json"
    sysm, corners = sp.load_system(system)
    assert len(corners) == 4 and len(sysm.lines) == 8
    mapping = sp.c.moordyn_mapping(sysm, sysm.d_drag)
    ramp, comm = 40.0, 0.05
    motion = sp.motion3(150.0, comm, ramp)
    csv_path = tmp_path / "motion3.csv"
    sp.c.write_csv(csv_path, ["t", "x", "y", "psi", "vx", "vy", "r", "ax", "ay", "r_dot"], motion)
    dtm = sp.c.used_dt(sp.c.KNOWN_STABLE[SPREAD_SEGMENTS][0], 0.5, comm)
    md = sp.run_moordyn(sysm, mapping, corners, motion, SPREAD_SEGMENTS, dtm, tmp_path / "md")
    ours = sp.run_ours(mooring, system, csv_path, tmp_path / "ours.csv", SPREAD_SEGMENTS)
    t = motion[:, 0]
    win = t >= ramp
    std = [float(np.std(md["F"][win, k])) for k in range(3)]
    assert min(std[:2]) > 1e5 and std[2] > 1e6, f"the motion must load the spread in x, y and yaw: {std}"
    err = sp.errors(ours, md, t, win, std)
    for k, e in err.items():
        assert e < SPREAD_TOLERANCE, f"{k}: ours and MoorDyn {100 * e:.2f} % of std apart ({err})"
    no_yaw = motion.copy()
    no_yaw[:, [3, 6, 9]] = 0.0
    md0 = sp.run_moordyn(sysm, mapping, corners, no_yaw, SPREAD_SEGMENTS, dtm, tmp_path / "md0")
    wrong = sp.errors(ours, md0, t, win, std)
    assert max(wrong.values()) > SPREAD_TOLERANCE, f"MoorDyn without the yaw passes: {wrong}"
    print(f"spread8, {SPREAD_SEGMENTS} segments: ours vs MoorDyn " + ", ".join(f"{k} {100 * v:.2f} %" for k, v in err.items())
          + "; without the yaw " + ", ".join(f"{k} {100 * v:.1f} %" for k, v in wrong.items()))


# ------------------------------------------------------------------------------------------
# The slack system in motion: the segment law. `make moordyn-compare`'s run at 20 segments
# (840 s, drift 100 s / 20 m plus the 3 m multisine, MoorDyn driven along the sample chords
# at dtM 0.01 s): the two codes' R differs by 1.25 % of std(R) over [40, 840] s with MoorDyn's
# segment law in ours (docs/performance.md, "the slack segments' damping"), and by 3.82 % with
# the law before it (no damping in a slack segment), the difference growing through the run as
# the slack segments snap; 3.50 % with the damping kept on slack segments but the total tension
# clipped at zero (a local build). 2 % is 1.6 times the first and below the others: the test
# fails if the damping of a closing segment goes. About 3 s.
SLACK_TOLERANCE = 0.02
SLACK_SEGMENTS = 20


def test_slack_in_motion_matches_moordyn(mooring, tmp_path):
    import numpy as np

    c = _bench("compare")
    system = ROOT / "examples/slack.json"
    sysm = c.System.from_json(system)
    mapping = c.moordyn_mapping(sysm, sysm.d_drag)
    motion_csv = tmp_path / "motion.csv"
    subprocess.run([str(mooring), "signal", "--drift-period", "100", "--drift-amplitude", "20",
                    "--duration", "840", "-o", str(motion_csv)], check=True, capture_output=True)
    header, motion = c.read_csv(motion_csv)
    col = {h: i for i, h in enumerate(header)}
    motion = motion[:, [col["t"], col["x"], col["v"], col["a"]]]
    dtm = c.used_dt(c.KNOWN_STABLE[SLACK_SEGMENTS][0], 0.5, 0.05)
    md = c.run_moordyn(sysm, mapping, motion, SLACK_SEGMENTS, dtm, tmp_path / "md", "chord")
    ours = c.run_ours(mooring, system, motion_csv, tmp_path / "ours.csv", SLACK_SEGMENTS, None, [])
    r_md = md["R"]["segment"]
    t = md["t"]
    assert len(t) == len(ours["t"]) and np.allclose(t, ours["t"])
    win = t >= 40.0
    std = float(np.std(r_md[win]))
    assert std > 3e5, f"the motion must load the lines: std(R) {std:.0f} N"
    err = c.rel_rms(ours["R"][win], r_md[win], std)
    print(f"slack, {SLACK_SEGMENTS} segments, 840 s: ours vs MoorDyn {100 * err:.2f} % of std(R)")
    assert err < SLACK_TOLERANCE, f"ours and MoorDyn {100 * err:.2f} % of std(R) apart"
