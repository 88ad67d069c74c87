"""What is left in a spread line's in-line remainder, and would more regressors take it? An
offline experiment on the records of the example `line_records` (docs/validation.md):

    cargo run --release --example line_records -- examples/spread8.json /tmp/lines
    .venv/bin/python tools/experiments/line_residual.py /tmp/lines [TAUS_INLINE]

(`TAUS_INLINE` the in-line time constants [s] `mooring identify` chose, default spread8's
`0.6,1.5`.) Fits the in-line remainder `R - R_qs` by linear least squares on the identification
record with `mooring identify`'s 38 terms (line_terms.py's default + filter products) and with
candidate extensions, scores each on both records, then splits the 38-term residual by
frequency band and by whether it lies within 2 s of a near-slack instant (in-line force under
30 kN). The stiffness `K_qs = dR_qs/dx` is the catenary table's central difference over
the record's own `R_qs(x)` samples (sorted by `x`).
"""

import sys

import numpy as np

import line_terms as L

BANDS = [(0, 0.02), (0.02, 0.05), (0.05, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 1), (1, 10)]
SLACK = 3.0e4  # N
NEAR = 2.0  # s


def stiffness(d):
    """dR_qs/dx at each sample, from the record's (x, R_qs) pairs."""
    order = np.argsort(d["x"])
    x, r = d["x"][order], d["Rqs"][order]
    keep = np.concatenate(([True], np.diff(x) > 1e-6))
    k = np.gradient(r[keep], x[keep])
    return np.interp(d["x"], x[keep], k)


def base(d, taus):
    x, u, au = d["x"], d["u"], d["au"]
    cols = [x ** e[0] * u ** e[1] * au ** e[2] for e in L.ORDER3 + L.EVEN]
    for z in (L.filtered(u, t) for t in taus):
        cols += [z, z * x, z * x * x, z ** 3, z * z, z * u, z * u * u, z * z * u, z * au]
    return cols


def stiffness_terms(d, taus):
    k, u, au, x = stiffness(d), d["u"], d["au"], d["x"]
    cols = [k * u, k * au]
    for z in (L.filtered(u, t) for t in taus):
        cols += [k * z, k * z * x, k * z * z]
    return cols


def quadratic_drag(d, taus):
    u, x = d["u"], d["x"]
    return [u * abs(u), u * abs(u) * x] + [z * abs(z) for z in (L.filtered(u, t) for t in taus)]


def main(folder, taus):
    load = lambda n: np.genfromtxt(f"{folder}/{n}.csv", delimiter=",", names=True)
    ident, vals = load("id"), [load("val0"), load("val1")]
    k0 = int(round(L.RAMP / L.DT))

    def fit(columns):
        def parts(d):
            a = np.column_stack(columns(d))[k0:]
            return d["R"][k0:], d["Rqs"][k0:], a

        ref, qs, a = parts(ident)
        scale = np.abs(a).max(0)
        c = np.linalg.lstsq(a / scale, ref - qs, rcond=None)[0] / scale
        scores = [L.nrmse(ref, qs + a @ c)]
        residuals = [ref - qs - a @ c]
        for v in vals:
            r, q, av = parts(v)
            scores.append(L.nrmse(r, q + av @ c))
            residuals.append(r - q - av @ c)
        return a.shape[1], scores, residuals

    cases = [
        ("38 terms (mooring identify)", lambda d: base(d, taus)),
        ("+ K_qs u, K_qs a_u, K_qs z_k, K_qs z_k x, K_qs z_k^2", lambda d: base(d, taus) + stiffness_terms(d, taus)),
        ("+ u|u|, u|u| x, z_k|z_k|", lambda d: base(d, taus) + quadratic_drag(d, taus)),
        ("three filters 0.3, 0.6, 1.5 s", lambda d: base(d, (0.3, 0.6, 1.5))),
        ("five filters 0.3, 0.6, 1.5, 4, 10 s", lambda d: base(d, (0.3, 0.6, 1.5, 4.0, 10.0))),
    ]
    print("| in-line regressors | terms | identification | validation, line 0 | line 1 |")
    print("|---|---|---|---|---|")
    kept = None
    for name, columns in cases:
        n, scores, residuals = fit(columns)
        kept = kept or residuals
        print(f"| {name} | {n} | " + " | ".join(f"{s:.1f} %" for s in scores) + " |")

    print("\nshare of the 38-term residual's variance (and of R's) by band [Hz], %:")
    for label, d, res in [("identification", ident, kept[0]), ("validation 0", vals[0], kept[1])]:
        f = np.fft.rfftfreq(len(res), L.DT)
        for what, sig in [("residual", res), ("R", d["R"][k0:])]:
            p = np.abs(np.fft.rfft(sig - sig.mean())) ** 2
            shares = [100 * p[(f >= lo) & (f < hi)].sum() / p.sum() for lo, hi in BANDS]
            print(f"  {label:14s} {what:8s} " + "  ".join(f"{lo}-{hi}: {s:4.1f}" for (lo, hi), s in zip(BANDS, shares)))
        r = d["R"][k0:]
        near = np.zeros(len(r), bool)
        w = int(round(NEAR / L.DT))
        for i in np.flatnonzero(r < SLACK):
            near[max(0, i - w) : i + w + 1] = True
        share = 100 * (res[near] ** 2).sum() / (res ** 2).sum()
        print(f"  {label:14s} within {NEAR} s of R < {SLACK / 1e3:.0f} kN: {100 * near.mean():.1f} % of the samples, {share:.1f} % of the residual's variance")


if __name__ == "__main__":
    taus = tuple(float(t) for t in sys.argv[2].split(",")) if len(sys.argv) > 2 else (0.6, 1.5)
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/lines", taus)
