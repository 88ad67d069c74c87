"""The lumped-mass error against a fixed converged reference, sub-step count by sub-step count:
the compare.py half of docs/performance.md, "How far the explicit step can go".

    # compare.py's motion and our 160-segment reference (ours only, no MoorDyn)
    .venv/bin/python benches/moordyn/compare.py --skip-moordyn --sweep 20 --repeat 1 \
        --no-plots --out target/moordyn-step
    .venv/bin/python tools/experiments/step_sweep.py target/moordyn-step \
        --segments 20,40 --substeps 16,12,10,8,7,6,5,4,3

For each segment count and each `k`, `mooring simulate --dt 0.05/k*(1+1e-9)` runs the motion
with exactly `k` sub-steps per 0.05 s sample (the factor keeps `ceil(h/dt)` at `k` where the
sample times' rounding makes `h` a little over 0.05 s), and the error is compare.py's: the RMS
of `R` over [40, 840] s against the reference, over the reference's std(R). A run the model
refuses as diverged is reported so.
"""

import argparse
import subprocess
import sys
from pathlib import Path

import numpy as np


def column(path: Path, name: str) -> np.ndarray:
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data[name], data["t"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("compare_out", type=Path, help="a compare.py --out directory (motion.csv, ours_ref_N*.csv)")
    ap.add_argument("--mooring", type=Path, default=Path("target/release/mooring"))
    ap.add_argument("--system", type=Path, default=Path("examples/slack.json"))
    ap.add_argument("--segments", default="20,40")
    ap.add_argument("--substeps", default="16,12,10,8,7,6,5,4,3")
    ap.add_argument("--sample", type=float, default=0.05, help="the motion's sample step [s]")
    ap.add_argument("--skip", type=float, default=40.0, help="metrics from this time [s]")
    args = ap.parse_args(argv)

    motion = args.compare_out / "motion.csv"
    refs = sorted(args.compare_out.glob("ours_ref_N*.csv"))
    if not motion.exists() or not refs:
        print(f"{args.compare_out}: no motion.csv or ours_ref_N*.csv (run compare.py first)", file=sys.stderr)
        return 2
    r_ref, t = column(refs[0], "R")
    keep = t >= args.skip
    sd = float(np.std(r_ref[keep]))
    ks = [int(k) for k in args.substeps.split(",")]
    print(f"reference {refs[0].name}, std(R) {sd / 1e3:.1f} kN")
    print("| segments | " + " | ".join(f"k = {k}" for k in ks) + " |")
    print("|---|" + "---|" * len(ks))
    for n in (int(s) for s in args.segments.split(",")):
        cells = []
        for k in ks:
            out = args.compare_out / f"step_N{n}_k{k}.csv"
            dt = args.sample / k * (1 + 1e-9)
            cmd = [str(args.mooring), "simulate", "--system", str(args.system), "--motion", str(motion),
                   "--segments", str(n), "--dt", f"{dt:.12g}", "-o", str(out)]
            run = subprocess.run(cmd, capture_output=True, text=True)
            if run.returncode != 0:
                cells.append("diverged" if "diverged" in run.stderr.lower() else f"failed ({run.returncode})")
                continue
            r, _ = column(out, "R")
            cells.append(f"{100 * np.sqrt(np.mean((r[keep] - r_ref[keep]) ** 2)) / sd:.3f} %")
        print(f"| {n} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
