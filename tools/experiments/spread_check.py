"""How well does a spread's equivalent model carry over, and what is the best it could do?
Offline checks behind docs/validation.md ("The experiment of the line identification"):

    # an independent three-degree-of-freedom motion (seeded): drifts and random-phase multisines
    .venv/bin/python tools/experiments/spread_check.py motion SEED m.csv
    target/release/mooring simulate --system examples/spread8.json --motion m.csv -o lumped.csv
    target/release/mooring predict --coefficients spread8.json --motion m.csv -o model.csv
    .venv/bin/python tools/experiments/spread_check.py score lumped.csv model.csv

    # on the traces of the built-in validation (`mooring predict --coefficients F -o pred.csv`):
    .venv/bin/python tools/experiments/spread_check.py bands pred.csv
    .venv/bin/python tools/experiments/spread_check.py bound pred.csv

`motion`: 840 s at 0.05 s, ramped in over 40 s with the C2 smootherstep of `mooring signal`;
per axis a slow sine (x: 110-160 s, 8-14 m; y: 140-200 s, 5-10 m; psi: 180-260 s,
0.015-0.035 rad, random phase) plus 54 random-phase tones from 0.05 Hz every 0.0037 Hz (each
jittered by up to 1 mHz, so no frequency is one of the identification's), scaled to a peak of
2 m (x, y) and 0.01 rad (psi): the built-in validation motion's amplitudes with other
frequencies, phases and drifts. Rates and accelerations are analytic.

`score`: NRMSE and relative std error [%] of `Fx`, `Fy`, `Mz` after the 40 s ramp.

`bands`: each force's error and the lumped-mass force itself split by frequency band, as a
share of the lumped-mass standard deviation (the squares add up to NRMSE^2).

`bound`: an optimistic bound of what any model linear in the recent motion could add: the
lumped-mass force fitted on the validation record itself (in-sample) by the equivalent model's
force plus 90 lagged copies of the quasi-static `Fx`, `Fy`, `Mz` (lags 0-5.8 s every 0.2 s,
the quasi-static forces standing for the pose) and their squares and signed squares at the
first eight lags.
"""

import sys

import numpy as np

RAMP = 40.0
BANDS = [(0.0, 0.045), (0.045, 0.26), (0.26, 0.4), (0.4, 1.0), (1.0, 1e3)]


def smootherstep(t):
    """The ramp window and its first two derivatives."""
    s = np.clip(t / RAMP, 0.0, 1.0)
    inside = (t > 0) & (t < RAMP)
    w = 10 * s**3 - 15 * s**4 + 6 * s**5
    dw = np.where(inside, (30 * s**2 - 60 * s**3 + 30 * s**4) / RAMP, 0.0)
    ddw = np.where(inside, (60 * s - 180 * s**2 + 120 * s**3) / RAMP**2, 0.0)
    return w, dw, ddw


def axis(rng, t, drift, amplitude, peak, f0, tones=54):
    """One axis: position, rate and acceleration of a ramped drift + random-phase multisine."""
    period = rng.uniform(*drift)
    amp = rng.uniform(*amplitude)
    phase = rng.uniform(0, 2 * np.pi)
    f = f0 + 0.0037 * np.arange(tones) + rng.uniform(0, 0.001, tones)
    om = 2 * np.pi * f
    ph = rng.uniform(0, 2 * np.pi, tones)
    arg = np.outer(t, om) + ph
    scale = peak / np.abs(np.sin(arg).sum(1)).max()
    w = 2 * np.pi / period
    x = amp * np.sin(w * t + phase) + scale * np.sin(arg).sum(1)
    v = amp * w * np.cos(w * t + phase) + scale * (om * np.cos(arg)).sum(1)
    a = -amp * w * w * np.sin(w * t + phase) - scale * (om**2 * np.sin(arg)).sum(1)
    r, dr, ddr = smootherstep(t)
    return r * x, r * v + dr * x, r * a + 2 * dr * v + ddr * x


def motion(seed, out):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 840.0 + 0.025, 0.05)
    x, vx, ax = axis(rng, t, (110, 160), (8, 14), 2.0, 0.05)
    y, vy, ay = axis(rng, t, (140, 200), (5, 10), 2.0, 0.051)
    p, r, rd = axis(rng, t, (180, 260), (0.015, 0.035), 0.01, 0.052)
    np.savetxt(out, np.c_[t, x, y, p, vx, vy, r, ax, ay, rd], delimiter=",",
               header="t,x,y,psi,vx,vy,r,ax,ay,r_dot", comments="", fmt="%.10g")


def read(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def score(lumped, model):
    ref, mod = read(lumped), read(model)
    keep = ref["t"] >= RAMP
    out = []
    for c in ("Fx", "Fy", "Mz"):
        a, b = ref[c][keep], mod[c][keep]
        nrmse = np.sqrt(np.mean((b - a) ** 2)) / a.std() * 100
        out.append(f"{c} {nrmse:.1f} / {(b.std() / a.std() - 1) * 100:+.1f}")
    print("NRMSE / std error [%]: " + "   ".join(out))


def bands(pred):
    d = read(pred)
    dt = d["t"][1] - d["t"][0]
    for c in ("Fx", "Fy", "Mz"):
        ref = d[c + "_lumped"]
        err = d[c + "_equivalent"] - ref
        f = np.fft.rfftfreq(len(ref), dt)
        e2 = np.abs(np.fft.rfft(err - err.mean())) ** 2
        r2 = np.abs(np.fft.rfft(ref - ref.mean())) ** 2
        parts = []
        for lo, hi in BANDS:
            s = (f >= lo) & (f < hi)
            parts.append(f"{lo:g}-{hi:g} Hz: error {np.sqrt(e2[s].sum() / r2.sum()) * 100:.1f}, "
                         f"force {np.sqrt(r2[s].sum() / r2.sum()) * 100:.1f}")
        nrmse = np.sqrt(np.mean(err**2)) / ref.std() * 100
        print(f"{c}: NRMSE {nrmse:.1f} %; " + "; ".join(parts))


def bound(pred):
    d = read(pred)
    q = np.c_[d["Fx_quasi_static"], d["Fy_quasi_static"], d["Mz_quasi_static"]]
    q = (q - q.mean(0)) / q.std(0)
    lags = range(0, 120, 4)
    first = max(lags)
    lagged = np.hstack([q[first - k:len(q) - k] for k in lags])
    near = lagged[:, :24]
    regressors = np.hstack([lagged, near**2, np.abs(near) * near])
    for c in ("Fx", "Fy", "Mz"):
        ref = d[c + "_lumped"][first:]
        eq = d[c + "_equivalent"][first:]
        a = np.c_[regressors, np.ones(len(ref)), eq]
        coef, *_ = np.linalg.lstsq(a, ref, rcond=None)
        after = np.sqrt(np.mean((a @ coef - ref) ** 2)) / ref.std() * 100
        before = np.sqrt(np.mean((eq - ref) ** 2)) / ref.std() * 100
        print(f"{c}: NRMSE {before:.1f} % -> {after:.1f} % with {a.shape[1]} regressors (in-sample)")


if __name__ == "__main__":
    cmd = sys.argv[1] if len(sys.argv) > 1 else ""
    if cmd == "motion" and len(sys.argv) == 4:
        motion(int(sys.argv[2]), sys.argv[3])
    elif cmd == "score" and len(sys.argv) == 4:
        score(sys.argv[2], sys.argv[3])
    elif cmd == "bands" and len(sys.argv) == 3:
        bands(sys.argv[2])
    elif cmd == "bound" and len(sys.argv) == 3:
        bound(sys.argv[2])
    else:
        sys.exit(__doc__)
