#!/usr/bin/env python3
"""`make fmu`'s demo: simulate the Mooring FMU once in each mode with fmpy and plot Fx.

    tools/fmpy_demo.py --fmu target/fmu/Mooring.fmu --motion target/fmu/motion.csv -o target/fmu/fx.png

The motion (CSV `t,x,v,a`, from `mooring signal`) is given to fmpy's simulate_fmu as its
`input`, with the sway and yaw inputs zero; the communication step is the motion's sample
interval. fmpy sets the inputs at t_k, steps to t_k+1 and records there, so a recorded Fx is
the force for the inputs one step earlier. Also writes the two runs as CSV next to the plot
(`fx.csv`: t, Fx_equivalent, Fx_lumped_mass [N]).
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fmu", required=True)
    p.add_argument("--motion", required=True, help="CSV t,x,v,a")
    p.add_argument("-o", "--output", required=True, help="PNG plot of Fx")
    a = p.parse_args()

    m = np.genfromtxt(a.motion, delimiter=",", names=True)
    for c in ("t", "x", "v", "a"):
        if c not in m.dtype.names:
            sys.exit(f"{a.motion}: no column `{c}`")
    h = float(np.median(np.diff(m["t"])))
    # A surge motion: the FMU's sway and yaw inputs stay zero (fmpy warns about any input
    # left out).
    surge = {"time": "t", "x": "x", "v": "v", "a": "a"}
    still = ("y", "psi", "vy", "r", "ay", "r_dot")
    signals = np.zeros(len(m), dtype=[(c, float) for c in (*surge, *still)])
    for c, column in surge.items():
        signals[c] = m[column]
    runs = {}
    for model, name in [(1, "equivalent"), (2, "lumped_mass")]:
        r = simulate_fmu(a.fmu, start_time=float(m["t"][0]), stop_time=float(m["t"][-1]),
                         output_interval=h, input=signals, output=["Fx"],
                         start_values={"model": model})
        if not np.all(np.isfinite(r["Fx"])):
            sys.exit(f"non-finite Fx in the {name} run")
        runs[name] = r
        print(f"{name:12s}: {len(r)} samples, Fx in [{r['Fx'].min() / 1e3:.1f}, {r['Fx'].max() / 1e3:.1f}] kN")

    t = runs["equivalent"]["time"]
    fe, fl = runs["equivalent"]["Fx"], runs["lumped_mass"]["Fx"]
    nrmse = np.sqrt(np.mean((fe - fl) ** 2)) / np.std(fl)
    print(f"equivalent vs lumped mass: NRMSE {nrmse:.3f} (RMS difference / std of the lumped-mass Fx)")

    out = Path(a.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(out.with_suffix(".csv"), np.column_stack([t, fe, fl]), delimiter=",",
               header="t,Fx_equivalent,Fx_lumped_mass", comments="")
    fig, ax = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True,
                           gridspec_kw={"height_ratios": [3, 1]})
    ax[0].plot(t, fl / 1e3, label="lumped mass", lw=1.2)
    ax[0].plot(t, fe / 1e3, label="equivalent model", lw=1.0, ls="--")
    ax[0].set_ylabel("Fx [kN]")
    ax[0].set_title(f"Mooring FMU through fmpy: force on the vessel (step {h:g} s; NRMSE {nrmse:.3f})")
    ax[0].legend()
    ax[0].grid(alpha=0.3)
    ax[1].plot(m["t"], m["x"], color="k", lw=0.8)
    ax[1].set_ylabel("x [m]")
    ax[1].set_xlabel("t [s]")
    ax[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out} and {out.with_suffix('.csv')}")


if __name__ == "__main__":
    main()
