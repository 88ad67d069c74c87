"""spread8 in surge, sway and yaw: our lumped-mass model against MoorDyn (compare.py --system spread8).

The vessel's reference point follows a prescribed 3-DOF motion `x, y, psi` (`motion3`: slow
drifts plus wave-frequency components in each degree of freedom, C2 ramp, exact rates). Ours
runs it through `mooring simulate` (a `t,x,y,psi,vx,vy,r,ax,ay,r_dot` file: each fairlead moved
by rigid-body kinematics inside the CLI). MoorDyn gets one `Coupled` point per hull corner (the
two lines of a bundle share it), moved to `p = (x, y, 0) + Rz(psi) p_b` with the chord velocity
of each sample interval (compare.py's default `chord` drive, one `moordyn.Step` per 0.05 s
sample). Both codes' vessel loads are assembled the same way: each line pulls its fairlead with
minus its top-segment tension (MoorDyn `GetLineNodeTen(line, N)`, ours the last segment's
force: compare.py's `segment` definition), `Fx, Fy` the sum, `Mz` the moment about the reference
point, `sum (p - (x, y)) x F`.

Errors as compare.py's for the slack system: each code at N segments against its own reference
(`--ref-segments`, default 80 here: MoorDyn's RK2 step falls as 1/N^2 above ~100 segments and 160
segments of 8 lines would take it ~10 minutes), RMS over [ramp, end] divided by the standard
deviation of the MoorDyn reference's signal, for Fx, Fy and Mz; and ours against MoorDyn at the
same N. CPU time: MoorDyn inside `moordyn.Step`, ours the CLI's stepping loop (`--timing`).
"""
from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

import compare as c

# (amplitude, period [s], phase [rad]) of the slow drift per degree of freedom, and the
# wave-frequency components' total peak scale per DOF (x, y [m], psi [rad]).
DRIFT = {"x": (12.0, 110.0, 0.0), "y": (8.0, 140.0, 0.9), "psi": (math.radians(4.0), 170.0, 2.1)}
WAVE = {"x": 0.25, "y": 0.2, "psi": math.radians(0.25)}
N_WAVE = 12  # wave-frequency components per DOF, 0.06-0.2 Hz, fixed seed
SEED = 20261216


def _ramp(t, tr):
    s = np.clip(t / tr, 0.0, 1.0)
    w = 10 * s**3 - 15 * s**4 + 6 * s**5
    dw = np.where(s < 1, (30 * s**2 - 60 * s**3 + 30 * s**4) / tr, 0.0)
    d2w = np.where(s < 1, (60 * s - 180 * s**2 + 120 * s**3) / tr**2, 0.0)
    return w, dw, d2w


def motion3(duration: float, dt: float, ramp: float) -> np.ndarray:
    """`t, x, y, psi, vx, vy, r, ax, ay, r_dot` (earth frame), sampled every dt."""
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    rng = np.random.default_rng(SEED)
    w, dw, d2w = _ramp(t, ramp)
    cols = {}
    for k in ("x", "y", "psi"):
        a, per, ph = DRIFT[k]
        comps = [(a, 2 * math.pi / per, ph)]
        f = rng.uniform(0.06, 0.2, N_WAVE)
        comps += [(WAVE[k], 2 * math.pi * fi, p) for fi, p in zip(f, rng.uniform(0, 2 * math.pi, N_WAVE))]
        g = sum(a * np.sin(om * t + p) for a, om, p in comps)
        dg = sum(a * om * np.cos(om * t + p) for a, om, p in comps)
        d2g = sum(-a * om * om * np.sin(om * t + p) for a, om, p in comps)
        cols[k] = (w * g, dw * g + w * dg, d2w * g + 2 * dw * dg + w * d2g)
    return np.column_stack([t] + [cols[k][0] for k in ("x", "y", "psi")] + [cols[k][1] for k in ("x", "y", "psi")]
                           + [cols[k][2] for k in ("x", "y", "psi")])


def load_system(path: Path):
    """compare.System of a spread (several fairleads), the line type mapped as for slack, and
    the distinct fairleads (body frame = earth frame at the mean pose) with their lines."""
    sysm = c.System.from_json(path, single_fairlead=False)
    corners: list[tuple] = []
    for ln in sysm.lines:
        f = tuple(ln[2])
        if f not in corners:
            corners.append(f)
    return sysm, corners


def moordyn_input(sysm, m: dict, corners, segments: int, dtm: float, tmax_ic: float) -> str:
    """One Coupled point per distinct fairlead (first), a Fixed point per anchor, the lines."""
    pts = [f"{i}  Coupled  {p[0]:.10g}  {p[1]:.10g}  {p[2]:.10g}  0  0  0  0" for i, p in enumerate(corners, 1)]
    lines = []
    for j, (name, anchor, fair, length, _n) in enumerate(sysm.lines, 1):
        a = len(corners) + j
        pts.append(f"{a}  Fixed  {anchor[0]:.10g}  {anchor[1]:.10g}  {anchor[2]:.10g}  0  0  0  0")
        lines.append(f"{j}  line  {a}  {corners.index(tuple(fair)) + 1}  {length:.10g}  {segments}  -   # {name}")
    text = c.moordyn_input(sysm, m, segments, dtm, tmax_ic)
    head, rest = text.split("---------------------- POINTS", 1)
    opts = rest.split("---------------------- OPTIONS", 1)[1]
    return "\n".join([
        head.rstrip("\n").replace("two-line slack system", "spread in 3 DOF"),
        "---------------------- POINTS ---------------------------------------",
        "ID  Attachment  X  Y  Z  Mass  Volume  CdA  Ca",
        "(#)  (word/ID)  (m)  (m)  (m)  (kg)  (m^3)  (m^2)  (-)",
        *pts,
        "---------------------- LINES ----------------------------------------",
        "ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs",
        "(#)  (name)  (ID)  (ID)  (m)  (-)  (-)",
        *lines,
        "---------------------- OPTIONS" + opts,
    ])


def fairleads(corners, x, y, psi):
    """Earth positions (n_corners, 3) of the body points at the pose."""
    cs, sn = math.cos(psi), math.sin(psi)
    return np.array([[x + cs * p[0] - sn * p[1], y + sn * p[0] + cs * p[1], p[2]] for p in corners])


def loads(points, forces, x, y):
    """Fx, Fy, Mz about (x, y) of the forces (n, 3) at the points (n, 3)."""
    fx, fy = forces[:, 0].sum(), forces[:, 1].sum()
    mz = float(np.sum((points[:, 0] - x) * forces[:, 1] - (points[:, 1] - y) * forces[:, 0]))
    return fx, fy, mz


def run_moordyn(sysm, m, corners, motion, segments, dtm, workdir: Path, tmax_ic=120.0, blowup=5e7):
    """MoorDyn along the motion (chord drive); Fx, Fy, Mz from the top-segment tensions."""
    import moordyn  # noqa: PLC0415

    workdir.mkdir(parents=True, exist_ok=True)
    inp = workdir / f"spread_N{segments}_dt{dtm:.6g}.dat"
    inp.write_text(moordyn_input(sysm, m, corners, segments, dtm * (1 + 1e-9), tmax_ic))
    log = workdir / (inp.stem + ".log")
    log.write_text("")
    t = motion[:, 0]
    n = len(t)
    out = np.full((n, 3), np.nan)
    tens = np.full((n, len(sysm.lines)), np.nan)
    corner_of = [corners.index(tuple(ln[2])) for ln in sysm.lines]
    cpu = wall = 0.0
    with c.quiet_fd(log):
        s = moordyn.Create(str(inp))
        try:
            p = fairleads(corners, *motion[0, 1:4])
            p1 = fairleads(corners, *motion[1, 1:4])
            if moordyn.Init(s, p.ravel().tolist(), ((p1 - p) / (t[1] - t[0])).ravel().tolist()) != 0:
                raise RuntimeError("moordyn.Init failed")
            lines = [moordyn.GetLine(s, i + 1) for i in range(len(sysm.lines))]
            nseg = [moordyn.GetLineN(ln) for ln in lines]

            def record(i, pts, x, y):
                f = np.zeros((len(sysm.lines), 3))
                q = np.zeros((len(sysm.lines), 3))
                for j, (ln, k) in enumerate(zip(lines, nseg)):
                    tv = np.array(moordyn.GetLineNodeTen(ln, k))
                    f[j] = -tv  # the line pulls its fairlead with minus the top-segment tension
                    q[j] = pts[corner_of[j]]
                    tens[i, j] = float(np.linalg.norm(tv))
                out[i] = loads(q, f, x, y)

            record(0, p, motion[0, 1], motion[0, 2])
            for i in range(n - 1):
                h = t[i + 1] - t[i]
                p = fairleads(corners, *motion[i, 1:4])
                p1 = fairleads(corners, *motion[i + 1, 1:4])
                w0, c0 = time.perf_counter(), time.process_time()
                try:
                    moordyn.Step(s, p.ravel().tolist(), ((p1 - p) / h).ravel().tolist(), t[i], h)
                except Exception as e:  # MoorDyn raises on NaN states
                    raise c.Unstable(f"N={segments} dtM={dtm:g}: unstable at t={t[i + 1]:.2f} s ({e})") from e
                cpu += time.process_time() - c0
                wall += time.perf_counter() - w0
                record(i + 1, p1, motion[i + 1, 1], motion[i + 1, 2])
                if not np.all(np.isfinite(out[i + 1])) or abs(out[i + 1, 0]) > blowup:
                    raise c.Unstable(f"N={segments} dtM={dtm:g}: unstable at t={t[i + 1]:.2f} s")
        finally:
            moordyn.Close(s)
    return {"t": t, "F": out, "T": tens, "cpu": cpu, "wall": wall, "dtM": dtm, "segments": segments}


def run_ours(mooring: Path, system: Path, motion_csv: Path, out_csv: Path, segments: int) -> dict:
    cmd = [str(mooring), "simulate", "--system", str(system), "--motion", str(motion_csv), "-o", str(out_csv),
           "--segments", str(segments), "--timing"]
    import resource  # noqa: PLC0415
    import subprocess  # noqa: PLC0415

    w0 = time.perf_counter()
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True)
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = time.perf_counter() - w0
    process_cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    header, data = c.read_csv(out_csv)
    col = {h: i for i, h in enumerate(header)}
    timing = c.parse_timing(r.stderr)
    import re  # noqa: PLC0415

    m = re.search(r"dt = ([0-9.eE+-]+) s", r.stderr)
    timing["dt"] = float(m.group(1)) if m else None
    return {"t": data[:, col["t"]], "F": data[:, [col["Fx"], col["Fy"], col["Mz"]]],
            "T": data[:, [i for h, i in col.items() if h.startswith("T_")]], "wall": wall,
            "cpu": timing.get("cpu", {}).get("stepping", float("nan")), "process_cpu": process_cpu,
            "timing": timing, "segments": segments,
            "cmd": " ".join(cmd)}


def errors(a: dict, b: dict, t_grid, win, std) -> dict:
    """RMS of a - b over the window / std per component."""
    out = {}
    for k, name in enumerate(("Fx", "Fy", "Mz")):
        ya = np.interp(t_grid, a["t"], a["F"][:, k])
        yb = np.interp(t_grid, b["t"], b["F"][:, k])
        out[name] = float(np.sqrt(np.mean((ya[win] - yb[win]) ** 2)) / std[k])
    return out


def compare_spread(mooring: Path, system: Path, out: Path, sweep, nref: int, duration: float, ramp: float,
                   comm: float = 0.05, repeat: int = 1, dt_fraction: float = 0.5, plots: bool = True) -> dict:
    """The whole spread comparison (module docs); returns and writes summary_spread.json."""
    out.mkdir(parents=True, exist_ok=True)
    work = out / "moordyn-work-spread"
    work.mkdir(parents=True, exist_ok=True)
    sysm, corners = load_system(system)
    mapping = c.moordyn_mapping(sysm, sysm.d_drag)
    motion = motion3(duration, comm, ramp)
    motion_csv = out / "motion3.csv"
    c.write_csv(motion_csv, ["t", "x", "y", "psi", "vx", "vy", "r", "ax", "ay", "r_dot"], motion)
    t = motion[:, 0]
    win = t >= ramp - 1e-9
    sim = float(t[-1] - t[0])
    md, ours = {}, {}
    for n in sorted(set(sweep) | {nref}):
        lo, _hi = c.KNOWN_STABLE[n]
        dtm = c.used_dt(lo, dt_fraction, comm)
        reps = repeat if n in sweep else 1  # the references once
        # The two codes in turn, repeat after repeat, so that both sample the same spells of a
        # shared machine (its speed moves by 1.3-1.4x over seconds to minutes); each the
        # fastest of its repeats.
        runs, o = [], []
        for _ in range(reps):
            runs.append(run_moordyn(sysm, mapping, corners, motion, n, dtm, work))
            o.append(run_ours(mooring, system, motion_csv, out / f"ours3_N{n}.csv", n))
        md[n] = min(runs, key=lambda r: r["cpu"])
        ours[n] = min(o, key=lambda r: r["cpu"])
        ours[n]["process_cpu"] = min(r["process_cpu"] for r in o)
        print(f"spread N={n:3d}: MoorDyn dtM {dtm:.5g} s, Step CPU {md[n]['cpu']:.2f} s (RTF {sim / md[n]['cpu']:.0f}); "
              f"ours stepping CPU {ours[n]['cpu']:.2f} s (RTF {sim / ours[n]['cpu']:.0f}), "
              f"process CPU {ours[n]['process_cpu']:.2f} s", flush=True)
        c.write_csv(out / f"moordyn3_N{n}.csv", ["t", "Fx", "Fy", "Mz"], np.column_stack([t, md[n]["F"]]))
    std = [float(np.std(md[nref]["F"][win, k])) for k in range(3)]
    res = {"system": str(system), "motion": {"duration_s": duration, "ramp_s": ramp, "comm_dt_s": comm,
                                             "x_max": float(np.abs(motion[:, 1]).max()), "y_max": float(np.abs(motion[:, 2]).max()),
                                             "psi_max_deg": float(np.degrees(np.abs(motion[:, 3]).max()))},
           "reference_segments": nref, "std_ref_moordyn": dict(zip(("Fx", "Fy", "Mz"), std)), "per_segments": {},
           "refs_apart": errors(ours[nref], md[nref], t, win, std)}
    for n in sorted(set(sweep)):
        res["per_segments"][str(n)] = {
            "moordyn_dtM_s": md[n]["dtM"], "moordyn_step_cpu_s": md[n]["cpu"], "moordyn_step_wall_s": md[n]["wall"],
            "ours_step_cpu_s": ours[n]["cpu"], "ours_process_cpu_s": ours[n]["process_cpu"],
            "ours_process_wall_s": ours[n]["wall"], "ours_dt_s": ours[n]["timing"].get("dt"),
            "cpu_ratio_moordyn_over_ours": md[n]["cpu"] / ours[n]["cpu"],
            "cpu_ratio_moordyn_over_ours_process": md[n]["cpu"] / ours[n]["process_cpu"],
            "moordyn_err": errors(md[n], md[nref], t, win, std), "ours_err": errors(ours[n], ours[nref], t, win, std),
            "ours_vs_moordyn": errors(ours[n], md[n], t, win, std)}
    res["reference_cpu_s"] = {"moordyn": md[nref]["cpu"], "ours": ours[nref]["cpu"]}
    (out / "summary_spread.json").write_text(json.dumps(res, indent=2))
    print(markdown(res))
    (out / "summary_spread.md").write_text(markdown(res) + "\n")
    if plots:
        trace_plot(out / "trace_spread.png", t, md, ours, min(sweep), nref)
    return res


def markdown(res: dict) -> str:
    rows = ["| N | MoorDyn dtM [s] | MoorDyn Step CPU [s] | ours dt [s] | ours CPU, process / stepping [s] | "
            "CPU MoorDyn/ours, process / stepping | "
            "MoorDyn err Fx / Fy / Mz | ours err Fx / Fy / Mz | ours vs MoorDyn Fx / Fy / Mz |",
            "|---|---|---|---|---|---|---|---|---|"]

    def pct(d):
        return " / ".join(f"{100 * d[k]:.2f} %" for k in ("Fx", "Fy", "Mz"))

    for n, r in res["per_segments"].items():
        dt = f"{r['ours_dt_s']:.4g}" if r["ours_dt_s"] else "-"
        rows.append(f"| {n} | {r['moordyn_dtM_s']:.4g} | {r['moordyn_step_cpu_s']:.2f} | {dt} | "
                    f"{r['ours_process_cpu_s']:.3f} / {r['ours_step_cpu_s']:.3f} | "
                    f"{r['cpu_ratio_moordyn_over_ours_process']:.1f} / {r['cpu_ratio_moordyn_over_ours']:.1f} | "
                    f"{pct(r['moordyn_err'])} | {pct(r['ours_err'])} | "
                    f"{pct(r['ours_vs_moordyn'])} |")
    rows.append(f"\nreferences ({res['reference_segments']} segments) apart: {pct(res['refs_apart'])}; std of the MoorDyn "
                f"reference: Fx {res['std_ref_moordyn']['Fx'] / 1e3:.1f} kN, Fy {res['std_ref_moordyn']['Fy'] / 1e3:.1f} kN, "
                f"Mz {res['std_ref_moordyn']['Mz'] / 1e6:.2f} MN m; reference CPU: MoorDyn {res['reference_cpu_s']['moordyn']:.1f} s, "
                f"ours {res['reference_cpu_s']['ours']:.1f} s")
    return "\n".join(rows)


def trace_plot(path, t, md, ours, n, nref):
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    fig, ax = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    for k, (name, f, unit) in enumerate((("Fx", 1e-3, "kN"), ("Fy", 1e-3, "kN"), ("Mz", 1e-6, "MN m"))):
        ax[k].plot(t, f * md[n]["F"][:, k], lw=0.9, label=f"MoorDyn N={n}")
        ax[k].plot(ours[n]["t"], f * ours[n]["F"][:, k], lw=0.9, ls="--", label=f"ours N={n}")
        ax[k].plot(t, f * md[nref]["F"][:, k], lw=0.6, color="k", alpha=0.5, label=f"MoorDyn N={nref}")
        ax[k].set_ylabel(f"{name} [{unit}]")
        ax[k].legend(fontsize=8, loc="upper left")
        ax[k].grid(alpha=0.3)
    ax[2].set_xlabel("t [s]")
    fig.suptitle("spread8 under a prescribed surge-sway-yaw motion: loads of the lines on the vessel", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
