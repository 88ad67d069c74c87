"""Which regressors would make the spread line model right in time? An offline experiment.

Fits the remainders of one line's model (docs/method.md, "the spread's equivalent model") by
linear least squares on the identification record of `mooring identify`, and scores them on
the same line under `mooring predict`'s validation motion, for the default term sets and for
candidate extensions. Records from the example `line_records`:

    cargo run --release --example line_records -- examples/spread8.json /tmp/lines
    .venv/bin/python tools/experiments/line_terms.py /tmp/lines [TAUS_INLINE TAUS_TRANSVERSE]

with the time constants [s] `mooring identify` chose for the line (default spread8's:
`0.3,0.6 6,10`; turret3's are `0.6,1 1,10`).

The filters `z_k' = (u - z_k)/tau_k` are stepped exactly for a velocity linear between
samples (the library steps along `u + a_u s`; on the default terms this script's in-line and
transverse NRMSE match `mooring identify`'s to 0.1 point). NRMSE over the samples after the
40 s ramp, in % of the reference's standard deviation. Results: docs/validation.md.
"""

import sys

import numpy as np

DT = 0.05
RAMP = 40.0
# docs/method.md's order-3 odd terms in (x, v, a), then the even ones of degree <= 2.
ORDER3 = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (3, 0, 0), (0, 3, 0), (0, 0, 3), (2, 1, 0),
          (2, 0, 1), (1, 2, 0), (0, 2, 1), (1, 0, 2), (0, 1, 2), (1, 1, 1)]
TAUS = [(0.3, 0.6), (6.0, 10.0)]
EVEN = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2), (1, 1, 0), (1, 0, 1), (0, 1, 1)]


def filtered(u, tau):
    z = np.empty_like(u)
    z[0] = u[0]
    a = np.exp(-DT / tau)
    for i in range(1, len(u)):
        z[i] = a * z[i - 1] + (1 - a) * u[i - 1] + (u[i] - u[i - 1]) * (1 - tau / DT * (1 - a))
    return z


def polynomial(d, taus):
    """The in-line default: ORDER3 + EVEN in (x, u, a_u) and z_k, z_k x, z_k x^2."""
    x, u, au = d["x"], d["u"], d["au"]
    cols = [x ** e[0] * u ** e[1] * au ** e[2] for e in ORDER3 + EVEN]
    for z in (filtered(u, t) for t in taus):
        cols += [z, z * x, z * x * x]
    return cols


def inline(d, extra):
    x, u, au, w, aw = d["x"], d["u"], d["au"], d["w"], d["aw"]
    cols = polynomial(d, TAUS[0])
    if "w2" in extra:  # even in the transverse velocity
        cols += [w * w, w * w * x, w * w * u, aw * aw, w * aw]
    if "zz" in extra:  # products of each filter state with the motion
        for z in (filtered(u, t) for t in TAUS[0]):
            cols += [z ** 3, z * z, z * u, z * u * u, z * z * u, z * au]
    return cols


def transverse(d, extra):
    x, u, au, w, aw = d["x"], d["u"], d["au"], d["w"], d["aw"]
    cols = [w, aw, w ** 3, w * x, w * x * x, aw * x]
    for y in (filtered(w, t) for t in TAUS[1]):
        cols += [y, y * x, y * x * x]
    if "uw" in extra:  # odd in w, coupled with the in-line motion
        cols += [w * u, aw * u, w * u * u, w * au, aw * au, w * u * x]
    return cols


def vertical(d, extra):
    return polynomial(d, TAUS[0]) if "memory" in extra else []


CASES = [
    ("in-line R", "R", "Rqs", inline, [(), ("w2",), ("zz",)]),
    ("transverse T", "T", None, transverse, [(), ("uw",)]),
    ("vertical V", "V", "Vqs", vertical, [(), ("memory",)]),
]


def nrmse(ref, model):
    return 100 * np.sqrt(np.mean((ref - model) ** 2)) / np.std(ref)


def main(folder):
    load = lambda n: np.genfromtxt(f"{folder}/{n}.csv", delimiter=",", names=True)
    ident, vals = load("id"), [load("val0"), load("val1")]
    k0 = int(round(RAMP / DT))
    print("| remainder | terms | identification | validation, line 0 | line 1 |")
    print("|---|---|---|---|---|")
    for label, force, static, regressors, extras in CASES:
        for extra in extras:
            def parts(d):
                ref = d[force][k0:]
                base = d[static][k0:] if static else np.zeros_like(ref)
                cols = regressors(d, extra)
                a = np.column_stack(cols)[k0:] if cols else np.zeros((len(ref), 0))
                return ref, base, a
            ref, base, a = parts(ident)
            scale = np.where(np.abs(a).max(0) > 0, np.abs(a).max(0), 1.0) if a.shape[1] else 1.0
            c = np.linalg.lstsq(a / scale, ref - base, rcond=None)[0] / scale if a.shape[1] else []
            row = [nrmse(ref, base + (a @ c if a.shape[1] else 0))]
            for v in vals:
                r, b, av = parts(v)
                row.append(nrmse(r, b + (av @ c if av.shape[1] else 0)))
            name = "+".join(extra) or "default"
            print(f"| {label} | {name} ({a.shape[1]}) | " + " | ".join(f"{n:.1f} %" for n in row) + " |")


if __name__ == "__main__":
    if len(sys.argv) == 4:
        TAUS[:] = [tuple(float(t) for t in a.split(",")) for a in sys.argv[2:4]]
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/lines")
