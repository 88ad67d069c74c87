"""A moored vessel in co-simulation with Mooring.fmu: both masters, both models, three systems.

    examples/vessel/run.sh [--system slack|spread8|turret3|all] [--duration S] [--dt H] [--fmu PATH]
                           [--out DIR] [--repeat N]

slack (the surge example, below) and the spread systems spread8 and turret3 in surge, sway
and yaw (`run_spread`: lumped_mass and quasi_static through both masters, DIR/<system>/).

Builds Vessel.fmu (build_fmus.py), then runs the same case with model = equivalent and
model = lumped_mass through
  1. the Python master (fmpy FMU2Slave, vessel integrated in Python), and
  2. libcosim (libcosimpy) with Vessel.fmu + Mooring.fmu,
and reports the surge statistics, the RMS and peak differences between the models, the wall
times and the speed-up, plus a stability check of the coupling (two communication steps, the
three loop-handling variants), and writes DIR/vessel.png, DIR/results.json, DIR/*.csv.
Mooring.fmu: --fmu, else env MOORING_FMU, else target/fmu/Mooring.fmu (build it with `make fmu`).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))

import build_fmus  # noqa: E402
import masters  # noqa: E402
import vessel_case as vc  # noqa: E402


def default_fmu() -> Path:
    return Path(os.environ.get("MOORING_FMU", ROOT / "target" / "fmu" / "Mooring.fmu"))


def summary(r: dict) -> dict:
    return dict(master=r["master"], model=r["model"], loop=r["loop"], h=r["h"], wall_s=r["wall"],
                x_min=float(r["x"].min()), x_max=float(r["x"].max()), x_std=float(r["x"].std()),
                Fx_min=float(r["Fx"].min()), Fx_max=float(r["Fx"].max()))


def write_csv(path: Path, r: dict):
    np.savetxt(path, np.c_[r["t"], r["x"], r["v"], r["a"], r["Fx"], r["F_exc"]], delimiter=",",
               header="t_s,x_m,v_m_s,a_m_s2,Fx_N,F_exc_N", comments="", fmt="%.10g")


SPREAD_UNITS = dict(x="m", y="m", psi="rad", vx="m_s", vy="m_s", r="rad_s", ax="m_s2", ay="m_s2",
                    r_dot="rad_s2", Fx="N", Fy="N", Mz="N_m", F_exc="N")


def write_csv3(path: Path, r: dict):
    """A 3-DOF run: t, the pose, velocities, accelerations, Fx, Fy, Mz, F_exc, T_<line>."""
    cols = list(masters.COLUMNS)
    header = ["t_s"] + [f"{c}_{SPREAD_UNITS[c]}" for c in cols] + [f"{t}_N" for t in r["tensions"]]
    np.savetxt(path, np.c_[r["t"], np.column_stack([r[c] for c in cols]), r["T"]], delimiter=",",
               header=",".join(header), comments="", fmt="%.10g")


def spread_fmu(system: str) -> Path:
    """spread8: `make fmu-package`'s Spread8.fmu ($MOORING_SPREAD8_FMU, else
    target/fmu/spread8/Spread8.fmu); turret3 (not packaged by make): built by build_fmus."""
    if system == "spread8":
        p = Path(os.environ.get("MOORING_SPREAD8_FMU", ROOT / "target" / "fmu" / "spread8" / "Spread8.fmu"))
        if not p.is_file():
            raise SystemExit(f"run: {p} not found: build it (make fmu-package) or set MOORING_SPREAD8_FMU")
        return p
    return build_fmus.mooring_fmu(system)


def plot3(path: Path, runs: dict, models, title: str):
    """x, y, psi and the mooring loads Fx, Fy, Mz and the largest line tension of a 3-DOF
    system: both models through the Python master, libcosim dotted on top."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [("x", 1.0, "surge x [m]"), ("y", 1.0, "sway y [m]"), ("psi", 180 / np.pi, "yaw psi [deg]"),
            ("Fx", 1e-3, "Fx [kN]"), ("Fy", 1e-3, "Fy [kN]"), ("Mz", 1e-6, "Mz [MN m]")]
    fig, ax = plt.subplots(7, 1, figsize=(11, 15), sharex=True)
    for i, (k, f, label) in enumerate(rows):
        for j, m in enumerate(models):
            r = runs["python", m]
            ax[i].plot(r["t"], f * r[k], lw=1.0, color=f"C{j}", label=f"{m} (Python master)")
            c = runs["libcosim", m]
            ax[i].plot(c["t"], f * c[k], lw=1.0, ls=":", color="k" if j == 0 else "C3", label=f"{m} (libcosim)")
        ax[i].set_ylabel(label)
    for j, m in enumerate(models):
        r = runs["python", m]
        ax[6].plot(r["t"], r["T"].max(axis=1) / 1e3, lw=1.0, color=f"C{j}", label=m)
    ax[6].set_ylabel("largest fairlead\ntension [kN]")
    ax[6].set_xlabel("time t [s]")
    for x in ax:
        x.legend(loc="upper left", fontsize=7, ncol=2)
        x.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def run_spread(system: str, lib: Path, out: Path, dt: float, duration: float, repeat: int = 1) -> dict:
    """One spread system: its case and models (vessel_case.SYSTEMS) through the Python master
    (fresh and stale reads) and libcosim; the masters' and the models' differences in x, y,
    psi; dt/2 for the lumped-mass model; the work of the mooring; DIR/<system>/ gets the plot,
    results.json and the time series."""
    case, models = vc.SYSTEMS[system]
    fmu = spread_fmu(system)
    out.mkdir(parents=True, exist_ok=True)
    vessel_fmu = build_fmus.build_vessel(lib, out, case)
    print(f"\n== {system}: {fmu}; excitation toward {np.degrees(case.heading):g} deg at x_exc = {case.x_exc:g} m; "
          f"dt = {dt} s, duration = {duration} s")
    runs = {}
    for rep in range(repeat):
        for model in models:
            for key, fn in ((("python", model), lambda: masters.run_python(str(fmu), model, "delayed", dt, duration, case)),
                            (("libcosim", model), lambda: masters.run_cosim(str(fmu), str(vessel_fmu), model, "delayed", dt, duration))):
                r = fn()
                if key in runs:
                    for k in ("wall", "wall_dostep", "wall_simulate"):
                        if k in r:
                            runs[key][k] = min(runs[key][k], r[k])
                else:
                    runs[key] = r
    for model in models:
        runs["python-stale", model] = masters.run_python(str(fmu), model, "delayed", dt, duration, case, read="stale")
    res = dict(system=system, fmu=str(fmu), case=case.as_dict(), dt=dt, duration=duration, runs={}, masters={}, models={})
    for key, r in runs.items():
        w = work(r)
        res["runs"]["/".join(key)] = dict(wall_s=r["wall"], work_J=w, **{
            f"{k}_{s}": float(getattr(np, s)(r[k])) for k in ("x", "y", "psi", "Fx", "Fy", "Mz") for s in ("min", "max")},
            T_max_N=float(r["T"].max()))
        print(f"  {key[0]:12s} {key[1]:12s} wall {r['wall']:6.2f} s  x [{r['x'].min():6.2f}, {r['x'].max():6.2f}] m  "
              f"y [{r['y'].min():6.2f}, {r['y'].max():6.2f}] m  psi [{np.degrees(r['psi'].min()):6.3f}, "
              f"{np.degrees(r['psi'].max()):6.3f}] deg  T_max {r['T'].max() / 1e3:6.0f} kN  work {w / 1e6:7.3f} MJ")
        write_csv3(out / f"{key[0]}-{key[1]}.csv", r)
    for model in models:
        d = {}
        for k in ("x", "y", "psi"):
            d[k] = dict(libcosim_vs_python_stale=masters.compare(runs["python-stale", model], runs["libcosim", model], k)["peak_diff"],
                        libcosim_vs_python=masters.compare(runs["python", model], runs["libcosim", model], k)["peak_diff"])
        res["masters"][model] = d
        print(f"  masters, {model}: libcosim vs Python master reading as libcosim: x {d['x']['libcosim_vs_python_stale']:.2g} m, "
              f"y {d['y']['libcosim_vs_python_stale']:.2g} m, psi {d['psi']['libcosim_vs_python_stale']:.2g} rad; "
              f"vs the fresh-reading Python master: x {d['x']['libcosim_vs_python']:.2g} m, y {d['y']['libcosim_vs_python']:.2g} m, "
              f"psi {d['psi']['libcosim_vs_python']:.2g} rad")
    a, b = models
    for k in ("x", "y", "psi", "Fx", "Fy", "Mz"):
        c = masters.compare(runs["python", a], runs["python", b], k)
        res["models"][k] = c
        print(f"  {b} - {a}, {k}: RMS diff {c['rms_diff']:.4g}, peak diff {c['peak_diff']:.4g} (peak |{k}| {c['peak1']:.4g})")
    half = masters.run_python(str(fmu), "lumped_mass", "delayed", dt / 2, duration, case)
    res["step_halved"] = {k: masters.compare(runs["python", "lumped_mass"], half, k)["peak_diff"] for k in ("x", "y", "psi")}
    print("  lumped_mass, dt/2: peak diff " + ", ".join(f"{k} {v:.3g}" for k, v in res["step_halved"].items()))
    title = (f"{system}: moored vessel (M = {case.M:.3g} kg, Hs = {case.Hs} m, Tp = {case.Tp} s, excitation toward "
             f"{np.degrees(case.heading):g} deg), {fmu.name}, dt = {dt} s")
    plot3(out / f"vessel-{system}.png", runs, models, title)
    (out / "results.json").write_text(json.dumps(res, indent=2))
    print(f"  wrote {out / f'vessel-{system}.png'}, {out / 'results.json'} and the time series {out}/*.csv")
    return res


def plot(path: Path, runs: dict, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    eq, lm = runs["python", "equivalent"], runs["python", "lumped_mass"]
    fig, ax = plt.subplots(4, 1, figsize=(11, 11.5), sharex=True)
    ax[0].plot(eq["t"], eq["x"], label="equivalent", lw=1.0)
    ax[0].plot(lm["t"], lm["x"], label="lumped_mass", lw=1.0, ls="--")
    ax[0].set_ylabel("surge x [m]")
    ax[0].set_title("Python master (fmpy)", fontsize=9)
    ax[1].plot(eq["t"], eq["Fx"] / 1e3, label="equivalent", lw=0.8)
    ax[1].plot(lm["t"], lm["Fx"] / 1e3, label="lumped_mass", lw=0.8, ls="--")
    ax[1].set_ylabel("mooring force Fx [kN]")
    ax[1].set_title("Python master (fmpy)", fontsize=9)
    ax[2].plot(eq["t"], lm["x"] - eq["x"], label="surge x: lumped_mass - equivalent", lw=0.8, color="C2")
    ax[2].set_ylabel("difference [m]")
    ax[2].set_title("Python master (fmpy)", fontsize=9)
    ce, cl = runs["libcosim", "equivalent"], runs["libcosim", "lumped_mass"]
    ax[3].plot(ce["t"], ce["x"], label="equivalent", lw=1.0)
    ax[3].plot(cl["t"], cl["x"], label="lumped_mass", lw=1.0, ls="--")
    ax[3].set_ylabel("surge x [m]")
    ax[3].set_title("libcosim (reads Fx right after doStep, before the new inputs: see README)", fontsize=9)
    ax[3].set_xlabel("time t [s]")
    for x in ax:
        x.legend(loc="upper left", fontsize=8)
        x.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def light_vessel_check(fmu: str, a4: float, h: float, duration: float = 100.0):
    """The loop criterion made visible, on the linear part of the equivalent model (a1, a3, a4; the
    other coefficients set to 0: the cubic terms in a would otherwise turn a divergence into a
    large limit cycle). With the delayed acceleration an error in a is multiplied by
    -a4 / (M + A11) per exchange: a vessel of mass |a4| / 2 (gain 2) must diverge, one of mass
    2 |a4| (gain 0.5) must not; with a4 > 0 moved into the mass (loop `mass`) the light vessel is
    stable too."""
    if not (abs(a4) > 0):
        return None
    lin = linear_coefficients(fmu)
    out = {}
    runs = [("gain 2, delayed", 2.0, "delayed"), ("gain 0.5, delayed", 0.5, "delayed")]
    if a4 > 0:
        runs.append(("gain 2, mass", 2.0, "mass"))
    for label, gain, loop in runs:
        case = light_case(a4, gain)
        try:
            r = masters.run_python(fmu, "equivalent", loop, h, duration, case, coefficients=lin)
            out[label] = f"bounded, max |x| = {np.abs(r['x']).max():.3g} m"
        except RuntimeError as e:
            out[label] = f"diverged ({e})"
    return out


def linear_coefficients(fmu: str) -> dict:
    """Every coefficient but a1, a3, a4 set to 0."""
    info = masters.mooring_info(fmu)
    return {k: 0.0 for k in info.coefficients if k not in ("a1", "a3", "a4")}


def light_case(a4: float, gain: float) -> vc.Case:
    """A vessel of mass |a4| / gain (no added mass) in a proportionally scaled sea."""
    base = vc.Case()
    m = abs(a4) / gain
    return vc.Case(M=m, A11=0.0, B=base.B * m / (base.M + base.A11), D=base.D * m / (base.M + base.A11))


def work(r: dict) -> float:
    """Work of the mooring loads on the vessel over the run [J]: the integral of Fx dx + Fy dy +
    Mz dpsi (trapezoids). A passive mooring can only take energy: negative, unless the coupling
    itself injects energy."""
    return float(sum(np.sum(0.5 * (r[f][1:] + r[f][:-1]) * np.diff(r[q]))
                     for f, q in (("Fx", "x"), ("Fy", "y"), ("Mz", "psi"))))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--system", choices=("slack", "spread8", "turret3", "all"), default="all",
                    help="the surge example (slack), a spread system in 3 DOF, or all three (default)")
    ap.add_argument("--duration", type=float, default=1800.0, help="simulated time [s] (default 1800)")
    ap.add_argument("--dt", type=float, default=0.1, help="communication step [s] (default 0.1)")
    ap.add_argument("--fmu", help="Mooring.fmu (default: env MOORING_FMU, else target/fmu/Mooring.fmu)")
    ap.add_argument("--out", default=str(ROOT / "target" / "vessel"), help="output directory")
    ap.add_argument("--no-stability", action="store_true", help="skip the coupling-stability check")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions of the main runs; wall times are the minimum (default 3)")
    a = ap.parse_args(argv)
    if a.repeat < 1:
        ap.error("--repeat must be at least 1")

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    lib = build_fmus.cargo_build()
    res = {}
    if a.system in ("slack", "all"):
        res["slack"] = run_slack(a, lib, out)
    for system in ("spread8", "turret3"):
        if a.system in (system, "all"):
            res[system] = run_spread(system, lib, out / system, a.dt, a.duration, a.repeat)
    return res


def run_slack(a, lib: Path, out: Path) -> dict:
    """The surge example: slack.json's Mooring.fmu, equivalent and lumped_mass, stability."""
    case = vc.Case()
    vessel_fmu = build_fmus.build_vessel(lib, out, case)
    fmu = Path(a.fmu) if a.fmu else default_fmu()
    if not fmu.is_file():
        raise SystemExit(f"run: {fmu} not found: build it (make fmu) or set MOORING_FMU / --fmu")
    info = masters.mooring_info(str(fmu))
    a4 = float(info.start.get("a4", float("nan")))
    mass = case.M + case.A11
    print(f"Mooring FMU: {fmu}  (coefficients: {', '.join(info.coefficients)}; a4 = {a4:.6g} kg)")
    print(f"vessel: M = {case.M:.3g} kg, A11 = {case.A11:.3g} kg, B = {case.B:.3g} N s/m; "
          f"sea: Hs = {case.Hs} m, Tp = {case.Tp} s, seed {case.seed}; dt = {a.dt} s, duration = {a.duration} s")
    print(f"loop gain of the delayed acceleration |a4| / (M + A11) = {abs(a4) / mass:.3g} (stable below 1)")

    runs = {}
    timing_keys = ("wall", "wall_dostep", "wall_simulate")
    for rep in range(a.repeat):
        # wall times: the minimum over the repetitions (the machine is shared); the runs are
        # deterministic, so every repetition gives the same time series
        for model in ("equivalent", "lumped_mass"):
            for key, fn in ((("python", model), lambda: masters.run_python(str(fmu), model, "delayed", a.dt, a.duration, case)),
                            (("libcosim", model), lambda: masters.run_cosim(str(fmu), str(vessel_fmu), model, "delayed", a.dt, a.duration))):
                r = fn()
                if key in runs:
                    for k in timing_keys:
                        if k in r:
                            runs[key][k] = min(runs[key][k], r[k])
                else:
                    runs[key] = r
    for model in ("equivalent", "lumped_mass"):
        # the Python master reading Fx as libcosim does (right after doStep): reproduces libcosim
        runs["python-stale", model] = masters.run_python(str(fmu), model, "delayed", a.dt, a.duration, case, read="stale")
    for key, r in runs.items():
        print(f"{key[0]:12s} {key[1]:12s} wall {r['wall']:7.3f} s   x in [{r['x'].min():7.2f}, {r['x'].max():7.2f}] m   "
              f"work of the mooring {work(r) / 1e6:8.2f} MJ")
    for (master, model), r in runs.items():
        write_csv(out / f"{master}-{model}.csv", r)

    res = dict(fmu=str(fmu), case=case.as_dict(), dt=a.dt, duration=a.duration, a4=a4,
               loop_gain=abs(a4) / mass, excitation=vc.stats(case, vc.components(case), a.duration),
               runs={f"{k[0]}/{k[1]}": dict(summary(r), work_J=work(r)) for k, r in runs.items()},
               models={}, masters={}, stability={})
    print("\nlumped_mass vs equivalent (surge x; Fx):")
    for master in ("python", "libcosim"):
        eq, lm = runs[master, "equivalent"], runs[master, "lumped_mass"]
        cx = masters.compare(eq, lm, "x")
        cf = masters.compare(eq, lm, "Fx")
        speed = lm["wall"] / eq["wall"]
        d = dict(x=cx, Fx=cf, wall_equivalent_s=eq["wall"], wall_lumped_s=lm["wall"], speedup=speed)
        print(f"  {master:8s}: x RMS diff {cx['rms_diff']:.4g} m (x RMS {cx['rms_ref']:.4g} m), peak diff {cx['peak_diff']:.4g} m, "
              f"peak |x| {cx['peak1']:.4g} / {cx['peak2']:.4g} m; Fx RMS diff {cf['rms_diff'] / 1e3:.4g} kN, peak diff {cf['peak_diff'] / 1e3:.4g} kN")
        print(f"            wall {eq['wall']:.3f} s vs {lm['wall']:.3f} s: speed-up {speed:.3g}x")
        if "wall_simulate" in eq:
            d.update(simulate_equivalent_s=eq["wall_simulate"], simulate_lumped_s=lm["wall_simulate"],
                     speedup_simulate=lm["wall_simulate"] / eq["wall_simulate"])
            print(f"            simulate_until alone (no FMU loading): {eq['wall_simulate']:.3f} s vs {lm['wall_simulate']:.3f} s: "
                  f"speed-up {lm['wall_simulate'] / eq['wall_simulate']:.3g}x")
        if "wall_dostep" in eq:
            d.update(dostep_equivalent_s=eq["wall_dostep"], dostep_lumped_s=lm["wall_dostep"],
                     speedup_dostep=lm["wall_dostep"] / eq["wall_dostep"])
            print(f"            time inside Mooring.fmu's doStep: {eq['wall_dostep']:.3f} s vs {lm['wall_dostep']:.3f} s: "
                  f"speed-up {lm['wall_dostep'] / eq['wall_dostep']:.3g}x")
        res["models"][master] = d
    print("masters (surge x peak difference):")
    for model in ("equivalent", "lumped_mass"):
        c1 = masters.compare(runs["python-stale", model], runs["libcosim", model], "x")
        c2 = masters.compare(runs["python", model], runs["libcosim", model], "x")
        res["masters"][model] = dict(libcosim_vs_python_stale=c1, libcosim_vs_python=c2)
        print(f"  {model:12s}: libcosim vs Python master reading as libcosim {c1['peak_diff']:.3g} m; "
              f"libcosim vs Python master {c2['peak_diff']:.4g} m")

    if not a.no_stability:
        print("coupling stability (Python master; vs the same model at dt):")
        variants = [("lumped_mass", "delayed", a.dt / 2), ("lumped_mass", "delayed", 2 * a.dt),
                    ("equivalent", "delayed", a.dt / 2), ("equivalent", "delayed", 2 * a.dt), ("equivalent", "estimate", a.dt)]
        if "a4" in info.start:
            variants.append(("equivalent", "mass", a.dt))
        for model, loop, h in variants:
            r = masters.run_python(str(fmu), model, loop, h, a.duration, case)
            c = masters.compare(runs["python", model], r, "x")
            res["stability"][f"{model}/{loop}/dt={h:g}"] = dict(c, work_J=work(r))
            print(f"  {model:12s} {loop:8s} dt = {h:5g} s: x peak diff {c['peak_diff']:.3g} m, RMS diff {c['rms_diff']:.3g} m, "
                  f"max |x| {c['peak2']:.4g} m, work {work(r) / 1e6:.2f} MJ")
        lv = light_vessel_check(str(fmu), a4, a.dt)
        if lv:
            res["stability"]["light_vessel"] = lv
            for k, v in lv.items():
                print(f"  light vessel, mass |a4| / gain, {k}: {v}")

    title = (f"Moored vessel (M = {case.M:.3g} kg, Hs = {case.Hs} m, Tp = {case.Tp} s), {fmu.name}, "
             f"dt = {a.dt} s")
    plot(out / "vessel.png", runs, title)
    (out / "results.json").write_text(json.dumps(res, indent=2))
    print(f"\nwrote {out / 'vessel.png'}, {out / 'results.json'} and the time series {out}/*.csv")
    return res


if __name__ == "__main__":
    main()
