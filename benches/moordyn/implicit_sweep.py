"""The implicit integrator's error and CPU against the explicit scheme.

Runs `mooring simulate --timing` on compare.py's slack motion (840 s, 100 s / 20 m drift plus
the 3 m multisine, 0.05 s samples) at each segment count with the explicit scheme (derived
step) and the implicit one (generalised-alpha) at each step, and computes each run's error as
compare.py does: RMS of R over [40, 840] s against our 160-segment explicit reference,
relative to the reference's std(R). Prints one row per run (stepping CPU, Newton counters,
error) and writes DIR/implicit.json.

    python benches/moordyn/implicit_sweep.py --segments 20,40 --dt 0.01,0.02,0.05
"""
import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import compare as cp  # noqa: E402


def newton(stderr: str) -> dict:
    m = re.search(r"implicit: (\d+) line steps, Newton iterations (\d+) \(([0-9.]+)/step\), "
                  r"factorisations (\d+) \(([0-9.]+)/step\), force evaluations (\d+) \(([0-9.]+)/step\), "
                  r"step cuts (\d+)", stderr)
    if not m:
        return {}
    g = m.groups()
    return {"line_steps": int(g[0]), "iterations_per_step": float(g[2]),
            "factorizations_per_step": float(g[4]), "evaluations_per_step": float(g[6]),
            "cuts": int(g[7])}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mooring", type=Path, default=Path("target/release/mooring"))
    ap.add_argument("--system", type=Path, default=Path("examples/slack.json"))
    ap.add_argument("--out", type=Path, default=Path("target/implicit"))
    ap.add_argument("--segments", default="20,40")
    ap.add_argument("--dt", default="0.01,0.02,0.05")
    ap.add_argument("--rho-inf", default="0.5")
    ap.add_argument("--ref-segments", type=int, default=160)
    ap.add_argument("--repeat", type=int, default=1, help="runs per point; the least CPU is kept")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    motion = a.out / "motion.csv"
    cp.subprocess.run([str(a.mooring), "signal", "--drift-period", "100", "--drift-amplitude", "20",
                       "--multisine-peak", "3", "--duration", "840", "--ramp", "40", "--dt", "0.05",
                       "-o", str(motion)], check=True, capture_output=True)
    tg = cp.read_csv(motion)[1][:, 0]
    win = tg >= 40.0 - 1e-9

    def run(n, dt, extra, tag):
        best = None
        for _ in range(a.repeat):
            o = cp.run_ours(a.mooring, a.system, motion, a.out / f"{tag}.csv", n, dt, extra)
            if best is None or o["step_cpu"] < best["step_cpu"]:
                best = o
        return best

    ref = run(a.ref_segments, None, [], f"ref_N{a.ref_segments}")
    r_ref = cp.on_grid(ref["t"], ref["R"], tg)
    std_r = float(np.std(r_ref[win]))
    rows = []
    print(f"reference: {a.ref_segments} segments, explicit, std(R) {std_r / 1e3:.1f} kN")
    print("N    scheme          dt [s]    stepping CPU [s]  iter/step  fact/step  eval/step  cuts  error")
    for n in [int(v) for v in a.segments.split(",")]:
        runs = [("explicit", None, [])]
        for rho in a.rho_inf.split(","):
            runs += [(f"implicit:{rho}", float(dt), ["--integrator", f"implicit:{rho}"]) for dt in a.dt.split(",")]
        for name, dt, extra in runs:
            try:
                o = run(n, dt, extra, f"N{n}_{name.replace(':', '_')}_{dt}")
            except RuntimeError as e:
                msg = str(e).strip().splitlines()[-1]
                print(f"{n:<4} {name:<15} {dt!s:<9} failed: {msg}")
                rows.append({"segments": n, "scheme": name, "dt": dt, "failed": msg})
                continue
            err = cp.rel_rms(cp.on_grid(o["t"], o["R"], tg)[win], r_ref[win], std_r)
            nt = newton(o["stderr"])
            used = cp._reported_dt(o)
            row = {"segments": n, "scheme": name, "dt": used, "step_cpu_s": o["step_cpu"], "cpu_s": o["cpu"],
                   "error": err, **nt}
            rows.append(row)
            print(f"{n:<4} {name:<15} {used:<9.4g} {o['step_cpu']:<17.4f} "
                  f"{nt.get('iterations_per_step', float('nan')):<10.3f} {nt.get('factorizations_per_step', float('nan')):<10.3f} "
                  f"{nt.get('evaluations_per_step', float('nan')):<10.3f} {nt.get('cuts', 0):<5} {100 * err:.3f}%", flush=True)
    (a.out / "implicit.json").write_text(json.dumps({"std_R_N": std_r, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
