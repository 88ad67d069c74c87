"""A moored vessel in co-simulation with Mooring.fmu: both masters, both models.

    examples/vessel/run.sh [--duration S] [--dt H] [--fmu PATH] [--standin] [--out DIR]

Builds Vessel.fmu (build_fmus.py), then runs the same case with model = equivalent and
model = lumped_mass through
  1. the Python master (fmpy FMU2Slave, vessel integrated in Python), and
  2. libcosim (libcosimpy) with Vessel.fmu + Mooring.fmu,
and reports the surge statistics, the RMS and peak differences between the models, the wall
times and the speed-up, plus a stability check of the coupling (two communication steps, the
three loop-handling variants), and writes DIR/vessel.png, DIR/results.json, DIR/*.csv.
Mooring.fmu: --fmu, else env MOORING_FMU, else target/fmu/Mooring.fmu. `--standin` builds and
uses MooringStandIn.fmu instead (a placeholder with the same interface, NOT the project's models).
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


def plot(path: Path, runs: dict, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    eq, lm = runs["python", "equivalent"], runs["python", "lumped_mass"]
    fig, ax = plt.subplots(3, 1, figsize=(11, 9), sharex=True)
    ax[0].plot(eq["t"], eq["x"], label="equivalent (Python master)", lw=1.0)
    ax[0].plot(lm["t"], lm["x"], label="lumped_mass (Python master)", lw=1.0, ls="--")
    if ("libcosim", "lumped_mass") in runs:
        c = runs["libcosim", "lumped_mass"]
        ax[0].plot(c["t"], c["x"], label="lumped_mass (libcosim)", lw=0.6, ls=":", color="k")
    ax[0].set_ylabel("surge x [m]")
    ax[0].legend(loc="upper left", fontsize=8)
    ax[0].grid(alpha=0.3)
    ax[1].plot(eq["t"], eq["Fx"] / 1e3, label="equivalent", lw=0.8)
    ax[1].plot(lm["t"], lm["Fx"] / 1e3, label="lumped_mass", lw=0.8, ls="--")
    ax[1].set_ylabel("mooring force Fx [kN]")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[1].grid(alpha=0.3)
    ax[2].plot(eq["t"], lm["x"] - eq["x"], label="surge x: lumped_mass - equivalent", lw=0.8, color="C2")
    ax[2].set_ylabel("difference [m]")
    ax[2].set_xlabel("time t [s]")
    ax[2].legend(loc="upper right", fontsize=8)
    ax[2].grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def light_vessel_check(fmu: str, a4: float, h: float, duration: float = 100.0):
    """The loop criterion made visible: a vessel lighter than the mooring's inertia (|a4| / (M +
    A11) = 2) with the delayed acceleration diverges; with a4 moved into the mass it does not."""
    if not (a4 > 0):
        return None
    case = light_case(a4)
    out = dict(mass=case.M + case.A11, ratio_inv=2.0)
    for loop, key in (("delayed", "delayed"), ("mass", "mass_loop")):
        try:
            r = masters.run_python(fmu, "equivalent", loop, h, duration, case)
            out[key] = f"bounded, max |x| = {np.abs(r['x']).max():.3g} m"
        except RuntimeError as e:
            out[key] = f"diverged ({e})"
    return out


def light_case(a4: float) -> vc.Case:
    """A vessel of mass a4 / 2 (no added mass) in a proportionally scaled sea."""
    base = vc.Case()
    m = 0.5 * a4
    return vc.Case(M=m, A11=0.0, B=base.B * m / (base.M + base.A11), D=base.D * m / (base.M + base.A11))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=1800.0, help="simulated time [s] (default 1800)")
    ap.add_argument("--dt", type=float, default=0.1, help="communication step [s] (default 0.1)")
    ap.add_argument("--fmu", help="Mooring.fmu (default: env MOORING_FMU, else target/fmu/Mooring.fmu)")
    ap.add_argument("--standin", action="store_true", help="build and use MooringStandIn.fmu (placeholder)")
    ap.add_argument("--out", default=str(ROOT / "target" / "vessel"), help="output directory")
    ap.add_argument("--no-stability", action="store_true", help="skip the coupling-stability check")
    ap.add_argument("--lumped-stability", action="store_true",
                    help="also run lumped_mass at dt/2 in the stability check (costly)")
    a = ap.parse_args(argv)

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    lib = build_fmus.cargo_build()
    case = vc.Case()
    vessel_fmu = build_fmus.build_vessel(lib, out, case)
    if a.standin:
        fmu = build_fmus.build_standin(lib, out)
        print("NOTE: using MooringStandIn.fmu, a placeholder with Mooring.fmu's interface, not the project's models")
    else:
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
    for model in ("equivalent", "lumped_mass"):
        r = masters.run_python(str(fmu), model, "delayed", a.dt, a.duration, case)
        runs["python", model] = r
        print(f"python   {model:12s} wall {r['wall']:8.3f} s   x in [{r['x'].min():7.2f}, {r['x'].max():7.2f}] m")
        r = masters.run_cosim(str(fmu), str(vessel_fmu), model, "delayed", a.dt, a.duration)
        runs["libcosim", model] = r
        print(f"libcosim {model:12s} wall {r['wall']:8.3f} s   x in [{r['x'].min():7.2f}, {r['x'].max():7.2f}] m")
    for (master, model), r in runs.items():
        write_csv(out / f"{master}-{model}.csv", r)

    res = dict(fmu=str(fmu), standin=a.standin, case=case.as_dict(), dt=a.dt, duration=a.duration, a4=a4,
               loop_gain=abs(a4) / mass, excitation=vc.stats(case, vc.components(case), a.duration),
               runs=[summary(r) for r in runs.values()], models={}, masters={}, stability={})
    print("\nlumped_mass vs equivalent (surge x; Fx):")
    for master in ("python", "libcosim"):
        eq, lm = runs[master, "equivalent"], runs[master, "lumped_mass"]
        cx = masters.compare(eq, lm, "x")
        cf = masters.compare(eq, lm, "Fx")
        speed = lm["wall"] / eq["wall"]
        res["models"][master] = dict(x=cx, Fx=cf, wall_equivalent_s=eq["wall"], wall_lumped_s=lm["wall"], speedup=speed)
        print(f"  {master:8s}: x RMS diff {cx['rms_diff']:.4g} m (x RMS {cx['rms_ref']:.4g} m), peak diff {cx['peak_diff']:.4g} m, "
              f"peak |x| {cx['peak1']:.4g} / {cx['peak2']:.4g} m; Fx RMS diff {cf['rms_diff'] / 1e3:.4g} kN, peak diff {cf['peak_diff'] / 1e3:.4g} kN; "
              f"wall {eq['wall']:.3f} s vs {lm['wall']:.3f} s: speed-up {speed:.3g}x")
    print("python master vs libcosim (same model):")
    for model in ("equivalent", "lumped_mass"):
        c = masters.compare(runs["python", model], runs["libcosim", model], "x")
        res["masters"][model] = c
        print(f"  {model:12s}: x peak diff {c['peak_diff']:.3g} m")

    if not a.no_stability:
        print("coupling stability (equivalent model, Python master; vs delayed at dt):")
        base = runs["python", "equivalent"]
        variants = [("delayed", a.dt / 2), ("delayed", 2 * a.dt), ("estimate", a.dt)]
        if "a4" in info.start:
            variants.insert(0, ("mass", a.dt))
        for loop, h in variants:
            r = masters.run_python(str(fmu), "equivalent", loop, h, a.duration, case)
            c = masters.compare(base, r, "x")
            res["stability"][f"equivalent/{loop}/dt={h:g}"] = c
            print(f"  {loop:8s} dt = {h:5g} s: x peak diff {c['peak_diff']:.3g} m, RMS diff {c['rms_diff']:.3g} m, max |x| {c['peak2']:.4g} m")
        lv = light_vessel_check(str(fmu), a4, a.dt)
        if lv:
            res["stability"]["light_vessel"] = lv
            print(f"  light vessel (M + A11 = {lv['mass']:.3g} kg = a4 / {lv['ratio_inv']:.3g}): delayed -> {lv['delayed']}; "
                  f"mass -> {lv['mass_loop']}")
        if a.lumped_stability:
            r = masters.run_python(str(fmu), "lumped_mass", "delayed", a.dt / 2, a.duration, case)
            c = masters.compare(runs["python", "lumped_mass"], r, "x")
            res["stability"][f"lumped_mass/delayed/dt={a.dt / 2:g}"] = c
            print(f"  lumped_mass delayed dt = {a.dt / 2:g} s: x peak diff {c['peak_diff']:.3g} m, wall {r['wall']:.2f} s")

    title = (f"Moored vessel (M = {case.M:.3g} kg, Hs = {case.Hs} m, Tp = {case.Tp} s), {fmu.name}, "
             f"dt = {a.dt} s" + ("  [STAND-IN mooring FMU]" if a.standin else ""))
    plot(out / "vessel.png", runs, title)
    (out / "results.json").write_text(json.dumps(res, indent=2))
    print(f"\nwrote {out / 'vessel.png'}, {out / 'results.json'} and the time series {out}/*.csv")
    return res


if __name__ == "__main__":
    main()
