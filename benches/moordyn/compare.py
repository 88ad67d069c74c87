#!/usr/bin/env python3
"""Side-by-side comparison of mooring-fmu's lumped-mass model with MoorDyn (v2, PyPI `moordyn`).

Both codes are driven by the same fairlead surge motion (a `t,x,v,a` CSV) on the same two-line
slack system, and the horizontal fairlead reaction R(t) of each is recorded (docs/method.md sign: R is
the force that must be applied at the fairlead to impose the motion, i.e. minus the lines' force
on it, positive restoring). The script reports wall times, the RMS difference between the two R
histories, and each code's distance from a converged reference (more segments, smaller step), so
that the speed ratio can be read at equal accuracy. See README.md beside this file.

Usage (from the repository root):

    python benches/moordyn/compare.py --mooring target/release/mooring --out target/moordyn

Only this file's own code is used to drive MoorDyn; MoorDyn itself comes from PyPI.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path) as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def write_csv(path: Path, header: list[str], data: np.ndarray) -> None:
    np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.10g")


# ----------------------------------------------------------------------------------------------
# The system (examples/slack.json) and its MoorDyn translation
# ----------------------------------------------------------------------------------------------
@dataclass
class System:
    depth: float
    rho: float
    g: float
    kbot: float
    cbot: float
    d_drag: float        # hydrodynamic diameter (drag, and E -> EA)
    d_vol: float         # volume-equivalent diameter (buoyancy, added mass)
    mass: float          # kg/m in air
    ea: float            # N
    cdn: float
    cdt: float
    can: float
    cat: float
    ba: float            # N s
    lines: list = field(default_factory=list)  # (name, anchor xyz, fairlead xyz, length, segments)

    @staticmethod
    def from_json(path: Path, single_fairlead: bool = True) -> "System":
        """The system of a configuration file: one line type; every line at one fairlead
        unless `single_fairlead` is false (a spread: benches/moordyn/spread.py)."""
        cfg = json.loads(Path(path).read_text())
        types = cfg["line_types"]
        if len({ln["line_type"] for ln in cfg["lines"]}) != 1:
            raise SystemExit("compare.py handles systems with a single line type only")
        lt = types[cfg["lines"][0]["line_type"]]
        d = lt["diameter"]
        dv = lt.get("buoyancy_diameter") or d
        if lt.get("axial_stiffness") is not None:
            ea = lt["axial_stiffness"]
        else:
            ea = lt["youngs_modulus"] * math.pi * d * d / 4
        env = cfg["environment"]
        lines = [(ln["name"], ln["anchor"], ln["fairlead"], ln["length"], ln["segments"])
                 for ln in cfg["lines"]]
        fair = {tuple(ln[2]) for ln in lines}
        if single_fairlead and len(fair) != 1:
            raise SystemExit("compare.py expects every line to share one fairlead position")
        return System(env["water_depth"], env["water_density"], env["gravity"],
                      cfg["seabed"]["stiffness"], cfg["seabed"]["damping"], d, dv, lt["mass_per_length"],
                      ea, lt["cdn"], lt["cdt"], lt["can"], lt["cat"], lt["internal_damping"], lines)

    def weight_in_water(self) -> float:
        return (self.mass - self.rho * math.pi * self.d_vol**2 / 4) * self.g


def moordyn_mapping(sysm: System, seabed_diameter: float) -> dict:
    """MoorDyn line-type values that reproduce our per-length physics.

    MoorDyn has one diameter d, used for buoyancy and added mass (volume pi d^2/4), normal drag
    (0.5 rho Cd d |vp| vp), tangential drag (0.5 rho CdAx pi d |vq| vq) and seabed contact area
    (d l). We set d to the volume-equivalent diameter and rescale the coefficients that act on a
    different diameter in our model.
    """
    d = sysm.d_vol
    r = sysm.d_drag / d
    return {
        "d": d,
        "mass": sysm.mass,  # MoorDyn takes the linear mass density (in air)
        "EA": sysm.ea,
        "BA": sysm.ba,
        "Cd": sysm.cdn * r,
        "CdAx": sysm.cdt * r,  # both codes use pi*d*l for tangential drag
        "Ca": sysm.can,
        "CaAx": sysm.cat,
        "kBot": sysm.kbot * seabed_diameter / d,
        "cBot": sysm.cbot * seabed_diameter / d,
    }


def moordyn_input(sysm: System, m: dict, segments: int, dtm: float, tmax_ic: float) -> str:
    fair = sysm.lines[0][2]
    pts = []
    lines = []
    for i, (name, anchor, _f, length, _n) in enumerate(sysm.lines, start=1):
        pts.append(f"{i}  Fixed  {anchor[0]:.10g}  {anchor[1]:.10g}  {anchor[2]:.10g}  0  0  0  0")
        lines.append(f"{i}  line  {i}  {len(sysm.lines) + 1}  {length:.10g}  {segments}  -   # {name}")
    nf = len(sysm.lines) + 1
    pts.append(f"{nf}  Coupled  {fair[0]:.10g}  {fair[1]:.10g}  {fair[2]:.10g}  0  0  0  0")
    return "\n".join([
        "--------------------- MoorDyn Input File ------------------------------------",
        "mooring-fmu benches/moordyn/compare.py: two-line slack system (written by the script)",
        "---------------------- LINE TYPES ----------------------------------------------------------",
        "TypeName  Diam  Mass/m  EA  BA/-zeta  EI  Cd  Ca  CdAx  CaAx",
        "(name)  (m)  (kg/m)  (N)  (N-s/-)  (N-m^2)  (-)  (-)  (-)  (-)",
        f"line  {m['d']:.10g}  {m['mass']:.10g}  {m['EA']:.10g}  {m['BA']:.10g}  0  "
        f"{m['Cd']:.10g}  {m['Ca']:.10g}  {m['CdAx']:.10g}  {m['CaAx']:.10g}",
        "---------------------- POINTS ---------------------------------------",
        "ID  Attachment  X  Y  Z  Mass  Volume  CdA  Ca",
        "(#)  (word/ID)  (m)  (m)  (m)  (kg)  (m^3)  (m^2)  (-)",
        *pts,
        "---------------------- LINES ----------------------------------------",
        "ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  LineOutputs",
        "(#)  (name)  (ID)  (ID)  (m)  (-)  (-)",
        *lines,
        "---------------------- OPTIONS -----------------------------------------",
        "0  writeLog",
        f"{dtm:.10g}  dtM",
        "RK2  tScheme",
        f"{sysm.g:.10g}  g",
        f"{sysm.rho:.10g}  rho",
        f"{sysm.depth:.10g}  WtrDpth",
        f"{m['kBot']:.10g}  kBot",
        f"{m['cBot']:.10g}  cBot",
        "0.0  FrictionCoefficient",
        f"{tmax_ic:.10g}  TmaxIC",
        "1e-5  threshIC",
        "1  disableOutput",
        "1  disableOutTime",
        "------------------------- END -------------------------------------",
        "",
    ])


@contextlib.contextmanager
def quiet_fd(logpath: Path):
    """Send C-level stdout/stderr (MoorDyn's console chatter) to a file."""
    sys.stdout.flush()
    sys.stderr.flush()
    with open(logpath, "a") as log:
        saved = os.dup(1), os.dup(2)
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])


class Unstable(Exception):
    pass


def run_moordyn(sysm: System, m: dict, motion: np.ndarray, segments: int, dtm: float,
                workdir: Path, velocity: str, t_end: float | None = None,
                tmax_ic: float = 120.0, blowup: float = 2e7) -> dict:
    """One MoorDyn run over the motion; returns time series and timings.

    The coupled point is moved in surge. Inside one moordyn.Step(x, u, t, h) MoorDyn moves it
    linearly, r(t + s) = x + u s. `velocity` (the drive mode, README "Driving the fairlead"):
    * 'hermite' (default): one Step per internal step dtM, along the quintic Hermite interpolant
      of the samples (x, v, a at both ends of each 0.05 s interval), u = chord of the sub-interval:
      the path is continuous and the velocity error is O(a dtM);
    * 'chord': one Step per 0.05 s sample interval, u = (x_{n+1} - x_n)/h (continuous path,
      velocity sawtooth of about a h / 2);
    * 'exact': one Step per sample interval, u = v(t_n) (the path jumps by about a h^2 / 2 at
      every sample);
    * 'extrapolate': one Step per internal step along x_n + v_n s + a_n s^2/2 (our CLI's
      drive: the path jumps by about jerk h^3 / 6 at every sample).
    R and the tensions are recorded at the samples.
    """
    import moordyn  # noqa: PLC0415

    workdir.mkdir(parents=True, exist_ok=True)
    inp = workdir / f"slack_N{segments}_dt{dtm:.6g}.dat"
    # dtM slightly above the sub-step so that MoorDyn never adds a round-off-sized extra step
    inp.write_text(moordyn_input(sysm, m, segments, dtm * (1 + 1e-9), tmax_ic))
    log = workdir / (inp.stem + ".log")
    log.write_text("")
    fair = np.array(sysm.lines[0][2], dtype=float)
    t, x, v, a = motion.T
    n = len(t) if t_end is None else int(np.searchsorted(t, t_end + 1e-9)) + 0
    n = max(2, min(n, len(t)))
    nl = len(sysm.lines)
    fx_node = np.full(n, np.nan)   # x-force of the coupled point's lines (end-node net forces)
    fz_node = np.full(n, np.nan)
    mxx = np.full(n, np.nan)       # x-x entry of the coupled point's lumped mass matrix
    tx_seg = np.full(n, np.nan)    # sum over lines of the x-component of the top-segment tension
    tens = np.full((n, nl), np.nan)  # |top-segment tension| of each line (elastic + damping)
    step_wall = 0.0
    step_cpu = 0.0
    with quiet_fd(log):
        s = moordyn.Create(str(inp))
        try:
            p0 = (fair + [x[0], 0, 0]).tolist()
            u0 = [v[0], 0.0, 0.0]
            t_init0 = time.perf_counter()
            err = moordyn.Init(s, p0, u0)
            t_init = time.perf_counter() - t_init0
            if err != 0:
                raise RuntimeError(f"moordyn.Init failed with code {err}")
            point = moordyn.GetPoint(s, nl + 1)
            lines = [moordyn.GetLine(s, i + 1) for i in range(nl)]
            nseg = [moordyn.GetLineN(ln) for ln in lines]

            def record(i, f):
                fx_node[i] = f[0]
                fz_node[i] = f[2]
                mxx[i] = moordyn.GetPointM(point)[0][0]
                tsum = 0.0
                for j, (ln, k) in enumerate(zip(lines, nseg)):
                    # T[N-1] + Td[N-1]: tension of the top segment, pointing from node N-1 to
                    # the fairlead node N; the line pulls the fairlead with minus this.
                    tv = moordyn.GetLineNodeTen(ln, k)
                    tsum += tv[0]
                    tens[i, j] = math.sqrt(tv[0] ** 2 + tv[1] ** 2 + tv[2] ** 2)
                tx_seg[i] = tsum

            record(0, moordyn.GetPointForce(point))
            pretension = tens[0].tolist()
            top_tension_at_rest = [list(moordyn.GetLineNodeTen(ln, k)) for ln, k in zip(lines, nseg)]
            fair_node_force = [float(np.linalg.norm(moordyn.GetLineNodeForce(ln, k))) for ln, k in zip(lines, nseg)]
            unstable_at = None
            w0 = time.perf_counter()
            fy, fz = float(fair[1]), float(fair[2])
            for i in range(n - 1):
                h = t[i + 1] - t[i]
                if velocity == "hermite":
                    k = max(1, round(h / dtm))
                    xs = hermite_path(x[i], v[i], a[i], x[i + 1], v[i + 1], a[i + 1], h, k)
                    subs = [(fair[0] + xs[j], (xs[j + 1] - xs[j]) * k / h, t[i] + j * h / k, h / k)
                            for j in range(k)]
                elif velocity == "extrapolate":
                    k = max(1, round(h / dtm))
                    tau = np.linspace(0.0, h, k + 1)
                    xs = x[i] + v[i] * tau + 0.5 * a[i] * tau * tau
                    subs = [(fair[0] + xs[j], (xs[j + 1] - xs[j]) * k / h, t[i] + j * h / k, h / k)
                            for j in range(k)]
                elif velocity == "chord":
                    subs = [(fair[0] + x[i], (x[i + 1] - x[i]) / h, t[i], h)]
                else:
                    subs = [(fair[0] + x[i], v[i], t[i], h)]
                s0 = time.perf_counter()
                c0 = time.process_time()
                try:
                    for px, u, ts, hs in subs:
                        f = moordyn.Step(s, [px, fy, fz], [u, 0.0, 0.0], ts, hs)
                except Exception as e:  # MoorDyn raises on NaN states
                    unstable_at = (t[i + 1], str(e))
                    break
                step_cpu += time.process_time() - c0
                step_wall += time.perf_counter() - s0
                if not (math.isfinite(f[0]) and math.isfinite(f[2])) or abs(f[0]) > blowup:
                    unstable_at = (t[i + 1], f"|Fx| = {abs(f[0]):.3g} N")
                    break
                record(i + 1, f)
            loop_wall = time.perf_counter() - w0
        finally:
            moordyn.Close(s)
    if unstable_at is not None:
        raise Unstable(f"N={segments} dtM={dtm:g}: unstable at t={unstable_at[0]:.2f} s ({unstable_at[1]})")
    tt = t[:n]
    return {
        "t": tt, "x": x[:n], "v": v[:n], "a": a[:n],
        # the three fairlead-force definitions (see README); R = -(x-force of the lines)
        "R": {"segment": tx_seg, "node": -fx_node, "node+inertia": -fx_node + mxx * a[:n]},
        "Fz": fz_node, "M_xx": mxx, "T": tens, "wall": step_wall, "cpu": step_cpu, "loop_wall": loop_wall,
        "init_wall": t_init, "pretension": pretension, "top_tension_at_rest": top_tension_at_rest, "fairlead_node_force_at_rest": fair_node_force,
        "steps": (n - 1), "dtM": dtm, "segments": segments, "sim_time": float(tt[-1] - tt[0]),
    }


_HERMITE_CACHE: dict[int, np.ndarray] = {}


def hermite_path(x0, v0, a0, x1, v1, a1, h, k):
    """Quintic Hermite interpolant of (x, v, a) at both ends, at k+1 equally spaced points."""
    B = _HERMITE_CACHE.get(k)
    if B is None:
        sg = np.linspace(0.0, 1.0, k + 1)
        s2, s3, s4, s5 = sg**2, sg**3, sg**4, sg**5
        B = np.column_stack([1 - 10 * s3 + 15 * s4 - 6 * s5, sg - 6 * s3 + 8 * s4 - 3 * s5,
                             0.5 * (s2 - 3 * s3 + 3 * s4 - s5), 10 * s3 - 15 * s4 + 6 * s5,
                             -4 * s3 + 7 * s4 - 3 * s5, 0.5 * (s3 - 2 * s4 + s5)])
        _HERMITE_CACHE[k] = B
    return B @ np.array([x0, v0 * h, a0 * h * h, x1, v1 * h, a1 * h * h])


def moordyn_series(run: dict, force: str) -> np.ndarray:
    r = run["R"][force]
    return np.column_stack([run["t"], run["x"], run["v"], run["a"], r, run["T"]])


def search_stable_dt(sysm, m, motion, segments, workdir, velocity, t_end, hi=0.05, iters=7):
    """Largest stable dtM by bisection (geometric) on the first t_end seconds of the motion."""
    lo = None
    d = hi
    # go down by halves until stable
    while True:
        try:
            run_moordyn(sysm, m, motion, segments, d, workdir, velocity, t_end=t_end, tmax_ic=60.0)
            lo = d
            break
        except Unstable:
            hi = d
            d /= 2
            if d < 1e-6:
                raise RuntimeError("no stable MoorDyn step found")
    if lo == hi:
        return lo, hi
    for _ in range(iters):
        mid = math.sqrt(lo * hi)
        try:
            run_moordyn(sysm, m, motion, segments, mid, workdir, velocity, t_end=t_end, tmax_ic=60.0)
            lo = mid
        except Unstable:
            hi = mid
    return lo, hi


def used_dt(stable: float, fraction: float, comm: float) -> float:
    """fraction * stable, rounded down to comm/k so that each coupling step is k equal substeps."""
    k = math.ceil(comm / (fraction * stable) - 1e-9)
    return comm / k


# ----------------------------------------------------------------------------------------------
# Our model through the CLI
# ----------------------------------------------------------------------------------------------
def parse_timing(stderr: str) -> dict:
    """`timing: dt = ... s, ...; cpu [s]: setup a, stepping b, output c; wall [s]: ...` -> dict."""
    import re  # noqa: PLC0415
    out: dict = {}
    for kind in ("cpu", "wall"):
        m = re.search(kind + r" \[s\]: setup ([0-9.eE+-]+|NaN), stepping ([0-9.eE+-]+|NaN), "
                      r"output ([0-9.eE+-]+|NaN)", stderr)
        if m:
            out[kind] = dict(zip(("setup", "stepping", "output"), (float(v) for v in m.groups())))
    return out


def run_ours(mooring: Path, system: Path, motion_csv: Path, out_csv: Path, segments: int,
             dt: float | None, extra: list[str]) -> dict:
    cmd = [str(mooring), "simulate", "--system", str(system), "--motion", str(motion_csv),
           "-o", str(out_csv), "--segments", str(segments)]
    if dt is not None:
        cmd += ["--dt", f"{dt:.10g}"]
    cmd += ["--timing"]
    cmd += extra
    import resource  # noqa: PLC0415
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - w0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-2000:]}")
    header, data = read_csv(out_csv)
    col = {h: i for i, h in enumerate(header)}
    for need in ("t", "R"):
        if need not in col:
            raise RuntimeError(f"{out_csv}: no column {need!r} (has {header})")
    tcols = [c for c in header if c.startswith("T_")]
    timing = parse_timing(r.stderr)
    return {"t": data[:, col["t"]], "R": data[:, col["R"]], "timing": timing,
            "step_cpu": timing.get("cpu", {}).get("stepping", float("nan")),
            "step_wall": timing.get("wall", {}).get("stepping", float("nan")),
            "T": data[:, [col[c] for c in tcols]] if tcols else None, "T_names": tcols,
            "wall": wall, "cpu": cpu, "cmd": " ".join(cmd), "stderr": r.stderr.strip()[-4000:],
            "stdout": r.stdout.strip()[-4000:], "segments": segments, "dt": dt}


# ----------------------------------------------------------------------------------------------
# Metrics and plots
# ----------------------------------------------------------------------------------------------
def on_grid(t_src, y_src, t_dst):
    return np.interp(t_dst, t_src, y_src)


def rel_rms(a, b, ref_std):
    return float(np.sqrt(np.mean((a - b) ** 2)) / ref_std)


def catenary_pretension(sysm: System, line) -> tuple[float, float]:
    """Elastic catenary with frictionless seabed contact: fairlead (H, V) [N] of one line."""
    _n, anchor, fair, L, _s = line
    X = math.hypot(fair[0] - anchor[0], fair[1] - anchor[1])
    Z = fair[2] - anchor[2]
    w = sysm.weight_in_water()
    ea = sysm.ea

    def resid(h, vf):
        lb = L - vf / w
        if lb >= 0:  # part of the line on the seabed
            x = lb + h / w * math.asinh(vf / h) + h * L / ea
            z = h / w * (math.sqrt(1 + (vf / h) ** 2) - 1) + vf**2 / (2 * ea * w)
        else:  # fully suspended
            va = vf - w * L
            x = h / w * (math.asinh(vf / h) - math.asinh(va / h)) + h * L / ea
            z = h / w * (math.sqrt(1 + (vf / h) ** 2) - math.sqrt(1 + (va / h) ** 2)) + (vf * L - w * L * L / 2) / ea
        return np.array([x - X, z - Z])

    h, vf = 0.5 * w * L, 0.5 * w * L
    for _ in range(100):
        r = resid(h, vf)
        if np.max(np.abs(r)) < 1e-9:
            break
        J = np.empty((2, 2))
        eps = 1e-6 * max(h, vf)
        J[:, 0] = (resid(h + eps, vf) - r) / eps
        J[:, 1] = (resid(h, vf + eps) - r) / eps
        dh, dv = np.linalg.solve(J, -r)
        lam = 1.0
        while h + lam * dh <= 0:
            lam /= 2
        h, vf = h + lam * dh, vf + lam * dv
    return h, vf


def ours_dt_estimate(sysm: System, segments: int, comm: float = 0.05, corrected: bool = True) -> float:
    """Our model's own default step (src/lumped.rs, `stable_time_step`): 0.8 x the symplectic-Euler
    limit 4/(g + sqrt(g^2 + 4 w^2)) of the lightest free node with its axial chain mode and seabed
    spring. Used only when the CLI does not report its step."""
    l0 = sysm.lines[0][3] / segments
    ab = math.pi * sysm.d_vol**2 / 4
    m = sysm.mass * l0 + sysm.rho * min(sysm.can, sysm.cat) * ab * l0
    w2 = 4 * sysm.ea / (l0 * m) + sysm.kbot * sysm.d_drag * l0 / m
    # The internal-damping rate of the top axial mode is 4 BA/(l0 m) (segment damping coefficient
    # BA/l0); `lumped` before 7cb5a18 had 4 BA/(l0^2 m) (corrected=False reproduces that step).
    g = 4 * sysm.ba / ((l0 if corrected else l0 * l0) * m) + sysm.cbot * sysm.d_drag * l0 / m
    dt = 0.8 * 4 / (g + math.sqrt(g * g + 4 * w2))
    return comm / math.ceil(comm / dt)  # it splits each sample interval into equal sub-steps


def _reported_dt(o: dict):
    """Our step as reported by the CLI (`dt = ...` on stderr/stdout), if any."""
    import re  # noqa: PLC0415
    for text in (o.get("stderr", ""), o.get("stdout", "")):
        m = re.search(r"\bdt\s*[=:]\s*([0-9.]+(?:[eE][+-]?[0-9]+)?)\s*s?\b", text)
        if m:
            try:
                return float(m.group(1))
            except ValueError:
                pass
    return None


def interp_cost_at_error(points, err):
    """log-log interpolation of wall time at a given error over (error, wall) points."""
    pts = sorted(p for p in points if p[0] > 0 and p[1] > 0)
    for (e1, w1), (e2, w2) in zip(pts, pts[1:]):
        if e1 <= err <= e2 and e2 > e1:
            f = (math.log(err) - math.log(e1)) / (math.log(e2) - math.log(e1))
            return math.exp(math.log(w1) + f * (math.log(w2) - math.log(w1)))
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mooring", type=Path, default=Path("target/release/mooring"),
                    help="the Rust CLI (`simulate` runs our model; `signal` makes the motion)")
    ap.add_argument("--system", default="slack",
                    help="slack (examples/slack.json, surge: the default), spread8 (examples/spread8.json in "
                         "surge, sway and yaw: spread.py), or a configuration file (surge)")
    ap.add_argument("--out", type=Path, default=Path("target/moordyn"))
    ap.add_argument("--motion", type=Path, default=None,
                    help="motion CSV t,x,v,a; default: made by `mooring signal`")
    ap.add_argument("--drift-period", type=float, default=100.0)
    ap.add_argument("--drift-amplitude", type=float, default=20.0)
    ap.add_argument("--multisine-peak", type=float, default=3.0)
    ap.add_argument("--duration", type=float, default=None, help="[s] (default 840; spread8: 400)")
    ap.add_argument("--ramp", type=float, default=40.0, help="ramp-in [s]; metrics skip it")
    ap.add_argument("--comm-dt", type=float, default=0.05, help="coupling (communication) step [s]")
    ap.add_argument("--segments", type=int, default=20, help="segments per line of the headline comparison")
    ap.add_argument("--sweep", default=None, help="segment counts of the cost/accuracy sweep (default 10,20,40,80; spread8: 20,40)")
    ap.add_argument("--ours-extra", default="",
                    help="segment counts run by ours only (no MoorDyn run), e.g. 120: where MoorDyn's error "
                         "at the sweep's largest N is below ours there, they bracket it, so that the "
                         "equal-error ratio at that N exists")
    ap.add_argument("--ref-segments", type=int, default=None, help="segments of the converged references (default 160; spread8: 80)")
    ap.add_argument("--ref-dt-factor", type=float, default=1.0,
                    help="reference step = this x each code's used step at --ref-segments")
    ap.add_argument("--dt-fraction", type=float, default=0.5,
                    help="MoorDyn dtM = this x the largest stable step, rounded down to comm-dt/k")
    ap.add_argument("--md-dt", default=None, help="explicit MoorDyn dtM per N, as N:dt,N:dt")
    ap.add_argument("--search", choices=["auto", "always", "never"], default="auto",
                    help="MoorDyn stability search: auto = only for N missing from KNOWN_STABLE")
    ap.add_argument("--search-duration", type=float, default=200.0,
                    help="seconds of the motion each stability trial runs")
    ap.add_argument("--velocity", choices=["hermite", "chord", "exact", "extrapolate"], default="chord",
                    help="how MoorDyn's coupled point is driven between samples in the sweep (README)")
    ap.add_argument("--alt-velocity", choices=["none", "hermite", "chord", "exact", "extrapolate"], default="hermite",
                    help="a second MoorDyn sweep with this drive (accuracy/cost of the coupling)")
    ap.add_argument("--ref-velocity", choices=["hermite", "chord", "exact", "extrapolate"], default="hermite",
                    help="the same for the MoorDyn reference run")
    ap.add_argument("--md-force", choices=["segment", "node", "node+inertia"], default="segment",
                    help="which MoorDyn fairlead force makes R (README); `segment` matches ours")
    ap.add_argument("--seabed-diameter", type=float, default=None,
                    help="diameter of our seabed contact area d*l0 (default: the line's `diameter`)")
    ap.add_argument("--ours-dt", type=float, default=None,
                    help="our --dt at --segments, scaled by segments/N for other N (default: its own)")
    ap.add_argument("--ours-dt-rule", choices=["own", "corrected"], default="own",
                    help="own: our CLI's derived step; corrected: pass --dt from the bound with the "
                         "internal-damping term 4 BA/(l0 m), for CLI builds before that fix (README)")
    ap.add_argument("--ours-args", default="", help="extra arguments for `mooring simulate`")
    ap.add_argument("--repeat", type=int, default=3,
                    help="timing: run each sweep case this many times and keep the fastest (both codes)")
    ap.add_argument("--skip-ours", action="store_true")
    ap.add_argument("--skip-moordyn", action="store_true")
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument("--replot", type=Path, default=None,
                    help="only redraw DIR/cost.png from DIR/summary.json (no runs)")
    args = ap.parse_args(argv)
    spread = args.system == "spread8"
    if args.system in ("slack", "spread8"):
        args.system = Path(f"examples/{args.system}.json")
    args.system = Path(args.system)
    if args.duration is None:
        args.duration = 400.0 if spread else 840.0
    if args.sweep is None:
        args.sweep = "20,40" if spread else "10,20,40,80"
    if args.ref_segments is None:
        args.ref_segments = 80 if spread else 160
    if spread:
        import spread as sp  # noqa: PLC0415

        sp.compare_spread(args.mooring, args.system, args.out, [int(v) for v in args.sweep.split(",") if v.strip()],
                          args.ref_segments, args.duration, args.ramp, args.comm_dt, args.repeat, args.dt_fraction,
                          plots=not args.no_plots)
        return 0
    if args.replot is not None:
        summary = json.loads((args.replot / "summary.json").read_text())
        res = summary["results"]
        sweep = sorted(int(n) for n in res["per_segments"])
        nref = res.get("ours_ref", res.get("moordyn_ref", {})).get("segments", args.ref_segments)
        cost_plot(args.replot, res, sweep, nref, summary["velocity"], summary.get("alt_velocity", "none"))
        return 0

    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    work = out / "moordyn-work"
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    sysm = System.from_json(args.system)
    seabed_d = args.seabed_diameter if args.seabed_diameter is not None else sysm.d_drag
    mapping = moordyn_mapping(sysm, seabed_d)
    summary: dict = {"system": str(args.system), "mapping": mapping, "seabed_contact_diameter": seabed_d,
                     "ours_dt_rule": args.ours_dt_rule, "velocity": args.velocity, "alt_velocity": args.alt_velocity, "ref_velocity": args.ref_velocity, "md_force": args.md_force, "tScheme": "RK2"}
    try:
        import moordyn  # noqa: PLC0415
        from importlib.metadata import version  # noqa: PLC0415
        summary["versions"] = {"moordyn": version("moordyn"), "numpy": np.__version__}
    except ImportError:
        if not args.skip_moordyn:
            raise

    # ---------------- motion ----------------
    motion_csv = out / "motion.csv"
    if args.motion is not None:
        if Path(args.motion).resolve() != motion_csv.resolve():
            shutil.copyfile(args.motion, motion_csv)
        src = f"file {args.motion}"
    else:
        subprocess.run([str(args.mooring), "signal", "--drift-period", f"{args.drift_period:g}",
                        "--drift-amplitude", f"{args.drift_amplitude:g}",
                        "--multisine-peak", f"{args.multisine_peak:g}", "--duration", f"{args.duration:g}",
                        "--ramp", f"{args.ramp:g}", "--dt", f"{args.comm_dt:g}", "-o", str(motion_csv)],
                       check=True)
        src = "mooring signal"
    header, motion = read_csv(motion_csv)
    col = {h: i for i, h in enumerate(header)}
    motion = motion[:, [col["t"], col["x"], col["v"], col["a"]]]
    summary["motion"] = {"source": src, "rows": int(len(motion)), "t_end": float(motion[-1, 0]),
                         "x_max": float(np.max(np.abs(motion[:, 1]))),
                         "v_max": float(np.max(np.abs(motion[:, 2]))),
                         "a_max": float(np.max(np.abs(motion[:, 3])))}
    comm = round(float(np.median(np.diff(motion[:, 0]))), 9)
    t_start = float(motion[0, 0] + args.ramp)
    print(f"motion: {src}, {len(motion)} rows, |x|max {summary['motion']['x_max']:.2f} m, "
          f"|v|max {summary['motion']['v_max']:.2f} m/s, |a|max {summary['motion']['a_max']:.2f} m/s2", flush=True)

    sweep = sorted({int(v) for v in args.sweep.split(",") if v.strip()} | {args.segments})
    # Our runs: the sweep and the extra counts (below the reference's).
    ours_sweep = sorted(set(sweep) | {int(v) for v in args.ours_extra.split(",") if v.strip()})
    nref = args.ref_segments
    sim_time = float(motion[-1, 0] - motion[0, 0])

    # Our runs at N, with the step rule of the options (used below and, repeat by repeat, in
    # turn with MoorDyn's: both codes then sample the same spells of a shared machine).
    have_ours = not args.skip_ours
    extra = args.ours_args.split() if args.ours_args else []

    def ours_dt(n: int):
        dt = args.ours_dt * args.segments / n if args.ours_dt else None
        if dt is None and args.ours_dt_rule == "corrected":
            dt = ours_dt_estimate(sysm, n, comm, corrected=True)
        return dt

    def ours_once(n: int) -> dict:
        return run_ours(args.mooring, args.system, motion_csv, out / f"ours_N{n}.csv", n, ours_dt(n), extra)

    ours_repeats: dict[int, list[dict]] = {}

    # ---------------- MoorDyn ----------------
    md: dict[int, dict] = {}
    md_ref = None
    md_alt: dict[int, dict] = {}
    if not args.skip_moordyn:
        explicit = ({int(k): float(v) for k, v in (p.split(":") for p in args.md_dt.split(","))}
                    if args.md_dt else {})
        stab = {}
        for n in sorted(set(sweep) | {nref}):
            if n in explicit:
                stab[n] = {"used": explicit[n], "source": "--md-dt"}
                continue
            if args.search == "always" or (args.search == "auto" and n not in KNOWN_STABLE):
                if args.search == "never":
                    raise SystemExit(f"no known stable MoorDyn step for N={n}: use --md-dt or --search")
                t0 = time.perf_counter()
                lo, hi = search_stable_dt(sysm, mapping, motion, n, work / "search", args.velocity,
                                          motion[0, 0] + args.search_duration)
                print(f"MoorDyn N={n}: stable dtM {lo:.5g} s, unstable {hi:.5g} s "
                      f"(search {time.perf_counter() - t0:.0f} s)", flush=True)
                stab[n] = {"stable": lo, "unstable": hi, "source": f"bisection, {args.search_duration:g} s trials"}
            else:
                lo, hi = KNOWN_STABLE[n]
                stab[n] = {"stable": lo, "unstable": hi, "source": "KNOWN_STABLE in compare.py"}
            stab[n]["used"] = used_dt(stab[n]["stable"], args.dt_fraction, comm)
        hdr = ["t", "x", "v", "a", "R"] + [f"T_{ln[0]}" for ln in sysm.lines]
        for n in sweep:
            # MoorDyn, ours, MoorDyn, ours, ...: the timed repeats of both codes in turn.
            together = have_ours and n in ours_sweep
            r = run_moordyn(sysm, mapping, motion, n, stab[n]["used"], work, args.velocity)
            walls, cpus = [r["wall"]], [r["cpu"]]
            ours_repeats[n] = [ours_once(n)] if together else []
            for _ in range(args.repeat - 1):
                again = run_moordyn(sysm, mapping, motion, n, stab[n]["used"], work, args.velocity)
                walls.append(again["wall"])
                cpus.append(again["cpu"])
                if together:
                    ours_repeats[n].append(ours_once(n))
            r["walls"], r["cpus"] = walls, cpus
            r["wall"], r["cpu"] = min(walls), min(cpus)
            md[n] = r
            write_csv(out / f"moordyn_N{n}.csv", hdr, moordyn_series(r, args.md_force))
            print(f"MoorDyn N={n:3d} dtM={r['dtM']:.5g} s: Step CPU {r['cpu']:.3f} s, Step wall {r['wall']:.2f} s "
                  f"(loop {r['loop_wall']:.2f} s, real-time factor {sim_time / r['wall']:.0f}), "
                  f"T0 {r['pretension'][0]:.5g} N", flush=True)
        dref = stab[nref]["used"] * args.ref_dt_factor
        md_ref = run_moordyn(sysm, mapping, motion, nref, dref, work, args.ref_velocity)
        write_csv(out / f"moordyn_ref_N{nref}.csv", hdr, moordyn_series(md_ref, args.md_force))
        print(f"MoorDyn reference N={nref} dtM={dref:.5g} s: Step wall {md_ref['wall']:.2f} s", flush=True)
        if args.alt_velocity not in ("none", args.velocity):
            for n in sweep:
                md_alt[n] = run_moordyn(sysm, mapping, motion, n, stab[n]["used"], work, args.alt_velocity)
                print(f"MoorDyn N={n:3d} driven '{args.alt_velocity}': Step wall {md_alt[n]['wall']:.2f} s",
                      flush=True)
        summary["moordyn_dt"] = {str(k): v for k, v in stab.items()}
        summary["moordyn_dt_fraction"] = args.dt_fraction
        h, vf = catenary_pretension(sysm, sysm.lines[0])
        summary["pretension"] = {
            "catenary_T0_N": math.hypot(h, vf), "catenary_H_N": h, "catenary_V_N": vf,
            "paper_T0_N": 2.44 * sysm.mass * sysm.g * sysm.depth,
            "moordyn_top_segment_tension_N": {str(n): md[n]["pretension"] for n in sweep},
            "moordyn_fairlead_node_force_N": {str(n): md[n]["fairlead_node_force_at_rest"] for n in sweep},
            "moordyn_top_segment_H_N": {str(n): [abs(tv[0]) for tv in md[n]["top_tension_at_rest"]] for n in sweep},
            "moordyn_top_segment_V_N": {str(n): [abs(tv[2]) for tv in md[n]["top_tension_at_rest"]] for n in sweep},
            "moordyn_R_at_rest_N": {str(n): float(md[n]["R"][args.md_force][0]) for n in sweep},
        }
        print(f"pretension per line: elastic catenary {math.hypot(h, vf):.5g} N (H {h:.5g}, V {vf:.5g}); "
              f"paper 2.44 m g H {2.44 * sysm.mass * sysm.g * sysm.depth:.5g} N; MoorDyn N={args.segments}: "
              f"top segment {md[args.segments]['pretension'][0]:.5g} N "
              f"(H {abs(md[args.segments]['top_tension_at_rest'][0][0]):.5g}), fairlead node "
              f"{md[args.segments]['fairlead_node_force_at_rest'][0]:.5g} N", flush=True)

    # ---------------- ours ----------------
    ours: dict[int, dict] = {}
    ours_ref = None
    summary["ours_ran"] = have_ours
    summary["timed_in_turn"] = sorted(n for n, runs in ours_repeats.items() if runs)
    if have_ours:
        for n in ours_sweep:
            dt = ours_dt(n)
            # The repeats run in turn with MoorDyn's, or (counts MoorDyn does not run) here.
            runs = ours_repeats.get(n) or [ours_once(n) for _ in range(args.repeat)]
            o = runs[-1]
            walls = [q["wall"] for q in runs]
            cpus = [q["cpu"] for q in runs]
            scpus = [q["step_cpu"] for q in runs]
            o["walls"], o["cpus"], o["step_cpus"] = walls, cpus, scpus
            o["wall"], o["cpu"], o["step_cpu"] = min(walls), min(cpus), min(scpus)
            o["dt_used"] = dt or _reported_dt(o) or ours_dt_estimate(sysm, n, comm)
            ours[n] = o
            print(f"ours    N={n:3d} dt={o['dt_used']:.4g} s: wall {o['wall']:.2f} s "
                  f"(real-time factor {sim_time / o['wall']:.0f}), CPU {o['cpu']:.3f} s "
                  f"(stepping loop {o['step_cpu']:.3f} s)", flush=True)
        base = (args.ours_dt * args.segments / nref if args.ours_dt else None)
        if base is None and args.ours_dt_rule == "corrected":
            base = ours_dt_estimate(sysm, nref, comm, corrected=True)
        explicit_base = base is not None
        if base is None:
            probe = ours.get(nref)
            base = (_reported_dt(probe) if probe else None) or ours_dt_estimate(sysm, nref, comm)
        pass_dt = base * args.ref_dt_factor if (explicit_base or args.ref_dt_factor != 1.0) else None
        retries = []
        while True:
            try:
                ours_ref = run_ours(args.mooring, args.system, motion_csv, out / f"ours_ref_N{nref}.csv", nref,
                                    pass_dt, extra)
                break
            except RuntimeError as e:
                if "diverged" not in str(e) or len(retries) >= 4:
                    raise
                msg = str(e).strip().splitlines()[-1]
                retries.append({"dt": pass_dt, "error": msg})
                pass_dt = 0.5 * (pass_dt or base)
                print(f"ours reference diverged ({msg}); retrying with dt = {pass_dt:.4g} s", flush=True)
        ours_ref["dt_used"] = pass_dt or _reported_dt(ours_ref) or base
        ours_ref["retries"] = retries
        print(f"ours reference N={nref} dt={ours_ref['dt_used']:.4g} s: wall {ours_ref['wall']:.2f} s", flush=True)

    # ---------------- metrics ----------------
    tg = motion[:, 0]
    win = tg >= t_start - 1e-9
    res: dict = {"window_s": [t_start, float(tg[-1])], "simulated_s": sim_time, "per_segments": {}}

    def md_r(run, force=args.md_force):
        return on_grid(run["t"], run["R"][force], tg)

    def ours_r(o):
        return on_grid(o["t"], o["R"], tg)

    if md_ref is not None:
        ref_series = md_r(md_ref)
        res["std_source"] = f"MoorDyn reference N={nref}"
    elif ours_ref is not None:
        ref_series = ours_r(ours_ref)
        res["std_source"] = f"our reference N={nref}"
    else:
        ref_series = None
    std_r = float(np.std(ref_series[win])) if ref_series is not None else float("nan")
    res["std_R_N"] = std_r
    res["mean_R_N"] = float(np.mean(ref_series[win])) if ref_series is not None else float("nan")
    o_ref = ours_r(ours_ref) if ours_ref is not None else None
    for n in ours_sweep:
        row: dict = {}
        if n in md:
            r = md_r(md[n])
            row["moordyn"] = {
                "dtM_s": md[n]["dtM"], "steps": md[n]["steps"] * round(comm / md[n]["dtM"]),
                "wall_s": md[n]["wall"], "wall_all_s": md[n]["walls"], "cpu_s": md[n]["cpu"], "loop_wall_s": md[n]["loop_wall"], "init_wall_s": md[n]["init_wall"],
                "real_time_factor": sim_time / md[n]["wall"],
                "err_vs_own_ref": rel_rms(r[win], ref_series[win], std_r),
                "std_R_N": float(np.std(r[win])),
                "force_definition_spread": {
                    k: rel_rms(md_r(md[n], k)[win], r[win], std_r) for k in md[n]["R"] if k != args.md_force},
            }
            if o_ref is not None:
                row["moordyn"]["err_vs_ours_ref"] = rel_rms(r[win], o_ref[win], std_r)
        if n in ours:
            o = ours_r(ours[n])
            row["ours"] = {"dt_s": ours[n]["dt_used"], "wall_s": ours[n]["wall"], "wall_all_s": ours[n]["walls"], "cpu_s": ours[n]["cpu"],
                           "step_cpu_s": ours[n]["step_cpu"], "step_cpu_all_s": ours[n]["step_cpus"],
                           "timing": ours[n]["timing"],
                           "real_time_factor": sim_time / ours[n]["wall"],
                           "std_R_N": float(np.std(o[win])),
                           "err_vs_own_ref": rel_rms(o[win], o_ref[win], std_r)}
            if md_ref is not None:
                row["ours"]["err_vs_moordyn_ref"] = rel_rms(o[win], ref_series[win], std_r)
            if n in md:
                row["rms_diff_ours_vs_moordyn"] = rel_rms(o[win], md_r(md[n])[win], std_r)
                row["wall_ratio_moordyn_over_ours"] = md[n]["wall"] / ours[n]["wall"]
                row["cpu_ratio_moordyn_over_ours"] = md[n]["cpu"] / ours[n]["cpu"]
                row["step_cpu_ratio_moordyn_over_ours"] = md[n]["cpu"] / ours[n]["step_cpu"]
                if ours[n]["T"] is not None and ours[n]["T"].shape[1] == md[n]["T"].shape[1]:
                    tdiff = []
                    for j in range(md[n]["T"].shape[1]):
                        tm = on_grid(md[n]["t"], md[n]["T"][:, j], tg)[win]
                        to = on_grid(ours[n]["t"], ours[n]["T"][:, j], tg)[win]
                        tdiff.append(rel_rms(to, tm, float(np.std(tm))))
                    row["rms_diff_tension_vs_moordyn"] = dict(zip(ours[n]["T_names"], tdiff))
        res["per_segments"][str(n)] = row
    for n in sweep:
        if n in md_alt:
            ra = md_r(md_alt[n])
            res["per_segments"][str(n)]["moordyn_alt"] = {
                "drive": args.alt_velocity, "wall_s": md_alt[n]["wall"], "cpu_s": md_alt[n]["cpu"],
                "real_time_factor": sim_time / md_alt[n]["wall"],
                "err_vs_own_ref": rel_rms(ra[win], ref_series[win], std_r),
                "rms_diff_vs_primary_drive": rel_rms(ra[win], md_r(md[n])[win], std_r)}
            if n in ours:
                res["per_segments"][str(n)]["rms_diff_ours_vs_moordyn_alt"] = rel_rms(
                    ours_r(ours[n])[win], ra[win], std_r)
    if md_ref is not None:
        res["moordyn_ref"] = {"segments": nref, "dtM_s": md_ref["dtM"], "wall_s": md_ref["wall"],
                              "drive": args.ref_velocity}
    if ours_ref is not None:
        res["ours_ref"] = {"segments": nref, "dt_s": ours_ref["dt_used"], "wall_s": ours_ref["wall"],
                           "diverged_with": ours_ref.get("retries", [])}
    if md_ref is not None and ours_ref is not None:
        res["rms_diff_refs"] = rel_rms(o_ref[win], ref_series[win], std_r)
    if md and ours:
        pts = [(res["per_segments"][str(n)]["ours"]["err_vs_own_ref"], ours[n]["wall"]) for n in ours_sweep]
        pts_cpu = [(res["per_segments"][str(n)]["ours"]["err_vs_own_ref"], ours[n]["cpu"]) for n in ours_sweep]
        pts_step = [(res["per_segments"][str(n)]["ours"]["err_vs_own_ref"], ours[n]["step_cpu"])
                    for n in ours_sweep]
        eq = {}
        for n in sweep:
            for key, runs in (("moordyn", md), ("moordyn_alt", md_alt)):
                if n not in runs:
                    continue
                e = res["per_segments"][str(n)][key]["err_vs_own_ref"]
                w = interp_cost_at_error(pts, e)
                c = interp_cost_at_error(pts_cpu, e)
                cs = interp_cost_at_error(pts_step, e)
                eq.setdefault(str(n), {})[key] = {
                    "ours_step_cpu_at_same_err_s": cs,
                    "step_cpu_ratio_moordyn_over_ours": (runs[n]["cpu"] / cs) if cs else None,
                    "moordyn_err": e, "moordyn_wall_s": runs[n]["wall"], "ours_wall_at_same_err_s": w,
                    "ratio_moordyn_over_ours": (runs[n]["wall"] / w) if w else None,
                    "moordyn_cpu_s": runs[n]["cpu"], "ours_cpu_at_same_err_s": c,
                    "cpu_ratio_moordyn_over_ours": (runs[n]["cpu"] / c) if c else None}
        res["equal_accuracy"] = eq
    res["load_average_at_end"] = list(os.getloadavg())
    res["cpus"] = os.cpu_count()
    summary["results"] = res
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    table = markdown_table(summary, ours_sweep)
    (out / "summary.md").write_text(table)
    print(table)
    if not args.no_plots:
        plots(out, tg, md, ours, md_ref, ours_ref, args.md_force, ours_sweep, args.segments, nref, res,
              md_alt, args.velocity, args.alt_velocity)
    return 0


def markdown_table(summary, sweep) -> str:
    res = summary["results"]

    def f(v, fmt):
        return format(v, fmt) if isinstance(v, (int, float)) and not isinstance(v, bool) else "-"
    d1, d2 = summary["velocity"], summary.get("alt_velocity", "none")
    lines = [f"| N | MoorDyn dtM [s] | MoorDyn wall [s] | MoorDyn CPU [s] | MoorDyn err | "
             f"ours dt [s] | ours wall [s] | ours CPU, process [s] | ours CPU, stepping [s] | ours err | "
             f"ours vs MoorDyn ref | ours vs MoorDyn same N | CPU MoorDyn/ours same N (process / stepping) | "
             f"CPU MoorDyn/ours at equal err (process / stepping) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for n in sweep:
        row = res["per_segments"][str(n)]
        m = row.get("moordyn", {})
        o = row.get("ours", {})
        eq = res.get("equal_accuracy", {}).get(str(n), {}).get("moordyn", {})
        lines.append(
            f"| {n} | {f(m.get('dtM_s'), '.4g')} | {f(m.get('wall_s'), '.2f')} | {f(m.get('cpu_s'), '.3f')} | "
            f"{f(m.get('err_vs_own_ref'), '.2%')} | "
            f"{f(o.get('dt_s'), '.3g')} | {f(o.get('wall_s'), '.2f')} | {f(o.get('cpu_s'), '.3f')} | "
            f"{f(o.get('step_cpu_s'), '.3f')} | {f(o.get('err_vs_own_ref'), '.2%')} | "
            f"{f(o.get('err_vs_moordyn_ref'), '.2%')} | {f(row.get('rms_diff_ours_vs_moordyn'), '.2%')} | "
            f"{f(row.get('cpu_ratio_moordyn_over_ours'), '.1f')} / {f(row.get('step_cpu_ratio_moordyn_over_ours'), '.1f')} | "
            f"{f(eq.get('cpu_ratio_moordyn_over_ours'), '.1f')} / {f(eq.get('step_cpu_ratio_moordyn_over_ours'), '.1f')} |")
    txt = "\n".join(lines) + "\n\n"
    txt += (f"R = horizontal fairlead reaction ({summary['md_force']} force for MoorDyn). Errors: RMS difference "
            f"over t in [{res['window_s'][0]:g}, {res['window_s'][1]:g}] s relative to std(R) = "
            f"{res['std_R_N'] / 1e3:.1f} kN ({res.get('std_source', '-')}); 'err' is each code's distance from its "
            f"own converged reference. MoorDyn wall/CPU = time inside moordyn.Step (driven '{d1}'); "
            f"ours: 'process' = CPU time of the whole `mooring simulate` process (start, CSV read, initial "
            f"equilibrium, stepping, CSV write), 'stepping' = CPU time of its sample loop (reaction, tensions, "
            f"advance; `--timing`), wall = the process.\n")
    for n in sweep:
        m2 = res["per_segments"][str(n)].get("moordyn_alt")
        if m2:
            txt += (f"MoorDyn N={n} driven '{d2}': Step wall {m2['wall_s']:.2f} s, CPU {m2['cpu_s']:.3f} s, "
                    f"err {m2['err_vs_own_ref']:.2%}.\n")
    if "moordyn_ref" in res:
        r = res["moordyn_ref"]
        txt += (f"\nMoorDyn reference: N={r['segments']}, dtM={r['dtM_s']:.4g} s, driven '{r['drive']}', "
                f"wall {r['wall_s']:.1f} s. Sweep runs driven '{summary['velocity']}'.\n")
    txt += (f"Timing: fastest of the repeats; load average at the end {res['load_average_at_end'][0]:.1f} on "
            f"{res['cpus']} CPUs (wall times on a loaded machine include waiting; CPU times much less so).\n")
    txt += ("'at equal err': MoorDyn's CPU time at N over ours interpolated (log-log over the "
            "sweep) at the error MoorDyn has there; '-' when that error is outside our sweep's range.\n")
    if "ours_ref" in res:
        r = res["ours_ref"]
        txt += f"Our reference: N={r['segments']}, dt={r['dt_s']:.4g} s, wall {r['wall_s']:.1f} s.\n"
    if "rms_diff_refs" in res:
        txt += f"Our reference vs MoorDyn reference: {res['rms_diff_refs']:.2%} of std(R).\n"
    return txt


def plots(out, tg, md, ours, md_ref, ours_ref, force, sweep, n0, nref, res, md_alt, d1, d2):
    import matplotlib  # noqa: PLC0415
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    fig, axs = plt.subplots(2, 1, figsize=(11, 7), sharex=True)
    r_md = on_grid(md[n0]["t"], md[n0]["R"][force], tg) if n0 in md else None
    r_o = on_grid(ours[n0]["t"], ours[n0]["R"], tg) if n0 in ours else None
    r_ref = on_grid(md_ref["t"], md_ref["R"][force], tg) if md_ref is not None else None
    if r_md is not None:
        axs[0].plot(tg, r_md / 1e3, lw=0.8, label=f"MoorDyn N={n0}")
    if r_o is not None:
        axs[0].plot(tg, r_o / 1e3, lw=0.8, label=f"mooring-fmu N={n0}", alpha=0.8)
    if r_o is not None and r_md is not None:
        axs[1].plot(tg, (r_o - r_md) / 1e3, lw=0.7, label=f"mooring-fmu - MoorDyn (N={n0})")
    if r_md is not None and r_ref is not None:
        axs[1].plot(tg, (r_md - r_ref) / 1e3, lw=0.7, alpha=0.8, label=f"MoorDyn N={n0} - MoorDyn N={nref}")
    axs[0].set_ylabel("R [kN]")
    axs[1].set_ylabel("difference [kN]")
    axs[1].set_xlabel("t [s]")
    for a in axs:
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper left")
    axs[0].set_title("Horizontal fairlead reaction R (force to impose the motion), slack system")
    fig.tight_layout()
    fig.savefig(out / "trace.png", dpi=110)
    plt.close(fig)

    cost_plot(out, res, sweep, nref, d1, d2)


def cost_plot(out, res, sweep, nref, d1, d2):
    """cost.png from the summary alone (so that `--replot` can redraw it)."""
    import matplotlib  # noqa: PLC0415
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415
    from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: PLC0415

    fig, axs = plt.subplots(1, 3, figsize=(16, 4.8))
    per = res["per_segments"]
    sim = res["simulated_s"]
    series = [(f"MoorDyn 2 (RK2), driven '{d1}': CPU in Step", "moordyn", "cpu_s", "o-", "C0"),
              (f"MoorDyn 2 (RK2), driven '{d2}': CPU in Step", "moordyn_alt", "cpu_s", "^--", "C1"),
              ("mooring-fmu: CPU of the stepping loop", "ours", "step_cpu_s", "s-", "C2"),
              ("mooring-fmu: CPU of the whole process", "ours", "cpu_s", "s:", "C3")]
    for label, key, tkey, mk, col in series:
        ns = [n for n in sweep if key in per[str(n)]
              and np.isfinite(per[str(n)][key].get(tkey, float("nan")))]
        if not ns:
            continue
        cost = [1e3 * per[str(n)][key][tkey] / sim for n in ns]
        errs = [per[str(n)][key]["err_vs_own_ref"] for n in ns]
        axs[0].loglog(ns, cost, mk, color=col, label=label)
        if tkey != "cpu_s" or key != "ours":
            axs[1].loglog(ns, [100 * e for e in errs], mk, color=col, label=label.split(":")[0])
        axs[2].loglog([100 * e for e in errs], cost, mk, color=col, label=label)
        for n, e, c in zip(ns, errs, cost):
            axs[2].annotate(str(n), (100 * e, c), textcoords="offset points", xytext=(4, 4), fontsize=7)
    for a in axs[:2]:
        a.set_xticks(sweep)
        a.xaxis.set_major_formatter(ScalarFormatter())
        a.xaxis.set_minor_formatter(NullFormatter())
    axs[0].set_xlabel("segments per line N")
    axs[0].set_ylabel("CPU time per simulated second [ms/s]")
    axs[0].set_title("cost vs discretisation (2 lines)")
    axs[1].set_xlabel("segments per line N")
    axs[1].set_ylabel("RMS(R - R_ref) / std(R) [%]")
    axs[1].set_title(f"error vs each code's own N={nref} reference")
    axs[2].set_xlabel("RMS(R - R_ref) / std(R) [%]")
    axs[2].set_ylabel("CPU time per simulated second [ms/s]")
    axs[2].set_title("cost at equal accuracy (point labels: N)")
    for a in axs:
        a.grid(alpha=0.3, which="both")
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7)
    fig.suptitle(f"Slack system, {sim:g} s of drift + multisine surge; CPU times on a shared, loaded machine "
                 f"(fastest of the repeats)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "cost.png", dpi=110)
    plt.close(fig)


# Largest stable MoorDyn dtM [s] (stable, first unstable), RK2, on this slack system under the
# default motion, by `--search always` (bisection over 200 s trials). Measured with moordyn 2.7.2;
# see README.md. N missing here are searched at run time.
KNOWN_STABLE: dict[int, tuple[float, float]] = {
    10: (0.044145, 0.044384),
    20: (0.020022, 0.020131),
    40: (0.011278, 0.011339),
    80: (0.0067423, 0.0067789),
    160: (0.0013795, 0.0013870),  # internal damping BA overdamps the top axial mode: dt < ~2 m/c
}


if __name__ == "__main__":
    sys.exit(main())
