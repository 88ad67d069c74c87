"""The moored-vessel case: vessel parameters, the excitation, the vessel's surge equation.

Surge only, SI units. The vessel's equation of motion, with `Fx` the horizontal force of the
mooring on the vessel (Mooring.fmu's output, `Fx = -R`):

    (M + A11 + m_extra) a = F_exc(t) - B v + Fx

`m_extra` is the mooring's inertia coefficient a4 when it is moved into the vessel's mass (loop
handling `mass`, see README.md), else 0.

The excitation (one realisation, fixed seed), from a JONSWAP wave spectrum:

    zeta(t)   = sum_k z_k cos(w_k t + p_k)                 wave elevation at the vessel
    F_wf(t)   = sum_k (M + A11) w_k^2 r_wf z_k cos(w_k t + p_k + pi)
                                                            wave-frequency force, surge RAO r_wf
    F_sd(t)   = D |sum_k z_k exp(i (w_k t + p_k))|^2        slow drift (Newman, constant D)
    F_exc(t)  = ramp(t) (F_wf + F_sd),  ramp = (1 - cos(pi t / T_ramp)) / 2 for t < T_ramp

The same formula is evaluated by the vessel FMU (fmu/src/lib.rs), from the components this
module writes to the FMU's resources/vessel.csv.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, asdict, field

import numpy as np


@dataclass
class Case:
    # vessel (a ~100 000 t tanker-shaped FPSO; surge)
    M: float = 1.0e8  # displaced mass [kg]
    A11: float = 5.0e6  # surge added mass [kg] (5 % of M)
    B: float = 1.0e5  # linear hydrodynamic surge damping [N s/m]
    # sea state
    Hs: float = 6.0  # significant wave height [m]
    Tp: float = 11.0  # peak period [s]
    gamma: float = 3.3  # JONSWAP peak enhancement [-]
    n_components: int = 120  # wave components (random frequencies in the band)
    f_min: float = 0.05  # wave band [Hz]
    f_max: float = 0.25
    seed: int = 20061644
    r_wf: float = 0.25  # surge motion RAO used to set the wave-frequency force [m/m]
    D: float = 2.5e4  # mean drift force coefficient [N/m^2]: F_mean = D Hs^2 / 8
    T_ramp: float = 100.0  # excitation ramp-in [s]

    def as_dict(self):
        return asdict(self)


@dataclass
class Components:
    wf: np.ndarray  # (n, 3): omega [rad/s], force amplitude [N], phase [rad]
    drift: np.ndarray  # (n, 3): omega, sqrt(D) * z_k [sqrt(N)], phase
    ramp: float


def jonswap(f: np.ndarray, Hs: float, Tp: float, gamma: float) -> np.ndarray:
    """One-sided JONSWAP spectrum S(f) [m^2/Hz], normalised to m0 = Hs^2 / 16 numerically."""
    fp = 1.0 / Tp
    sigma = np.where(f <= fp, 0.07, 0.09)
    s = f ** -5.0 * np.exp(-1.25 * (fp / f) ** 4) * gamma ** np.exp(-((f - fp) ** 2) / (2 * sigma**2 * fp**2))
    fine = np.linspace(0.02, 1.0, 20000)
    sig_f = np.where(fine <= fp, 0.07, 0.09)
    s_f = fine ** -5.0 * np.exp(-1.25 * (fp / fine) ** 4) * gamma ** np.exp(-((fine - fp) ** 2) / (2 * sig_f**2 * fp**2))
    m0 = np.trapezoid(s_f, fine)
    return s * (Hs**2 / 16.0) / m0


def components(case: Case) -> Components:
    """The excitation's components: random frequencies (one per equal band, uniformly placed in
    it, so the record does not repeat), random phases, from `case.seed`."""
    rng = np.random.default_rng(case.seed)
    n = case.n_components
    edges = np.linspace(case.f_min, case.f_max, n + 1)
    df = np.diff(edges)
    f = edges[:-1] + rng.uniform(0.0, 1.0, n) * df
    phase = rng.uniform(0.0, 2 * math.pi, n)
    z = np.sqrt(2.0 * jonswap(f, case.Hs, case.Tp, case.gamma) * df)  # amplitudes [m]
    w = 2 * math.pi * f
    # wave-frequency force: the force that gives a surge of r_wf z_k at w_k on the free vessel,
    # in phase opposition to its displacement
    fwf = (case.M + case.A11) * w**2 * case.r_wf * z
    wf = np.c_[w, fwf, phase + math.pi]
    drift = np.c_[w, math.sqrt(case.D) * z, phase]
    return Components(wf=wf, drift=drift, ramp=case.T_ramp)


def excitation(comp: Components, t) -> np.ndarray:
    """F_exc(t) [N] for an array of times (the vessel FMU's formula)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    out = np.empty_like(t)
    w, a, p = comp.wf.T
    wd, c, pd = comp.drift.T
    chunk = 4096
    for s in range(0, t.size, chunk):
        tt = t[s : s + chunk, None]
        f = (a * np.cos(w * tt + p)).sum(axis=1)
        ph = wd * tt + pd
        re = (c * np.cos(ph)).sum(axis=1)
        im = (c * np.sin(ph)).sum(axis=1)
        f += re * re + im * im
        tc = t[s : s + chunk]
        r = np.where(tc < comp.ramp, 0.5 * (1 - np.cos(np.pi * np.minimum(tc, comp.ramp) / comp.ramp)), 1.0) if comp.ramp > 0 else 1.0
        out[s : s + chunk] = r * f
    return out


def resource_rows(case: Case, comp: Components) -> str:
    """The vessel FMU's resources/vessel.csv."""
    lines = ["# vessel.csv: written by examples/vessel/build_fmus.py; see vessel_case.py"]
    for name in ("M", "A11", "B"):
        lines.append(f"param,{name},{float(getattr(case, name))!r}")
    lines.append(f"ramp,{float(comp.ramp)!r}")
    for w, a, p in comp.wf:
        lines.append(f"wf,{float(w)!r},{float(a)!r},{float(p)!r}")
    for w, c, p in comp.drift:
        lines.append(f"drift,{float(w)!r},{float(c)!r},{float(p)!r}")
    return "\n".join(lines) + "\n"


class VesselRK4:
    """The vessel's surge equation, RK4 over a communication step with Fx held: the same
    arithmetic as the vessel FMU, so both masters integrate the same discrete system."""

    def __init__(self, case: Case, comp: Components, m_extra: float = 0.0, x0: float = 0.0, v0: float = 0.0):
        self.c = case
        self.comp = comp
        self.mass = case.M + case.A11 + m_extra
        self.x, self.v = x0, v0

    def accel(self, v, fx, fe):
        return (fe - self.c.B * v + fx) / self.mass

    def step(self, h, fx, f0, fm, f1, dfx=0.0):
        """Advance by h with excitation f0, fm, f1 at t, t + h/2, t + h and the mooring force
        fx + dfx s / h (s the time into the step: dfx = 0 holds fx, dfx = fx - fx_previous
        extrapolates it linearly); returns the end-of-step acceleration."""
        x, v = self.x, self.v
        fxm, fx1 = fx + 0.5 * dfx, fx + dfx
        k1x, k1v = v, self.accel(v, fx, f0)
        k2x = v + 0.5 * h * k1v
        k2v = self.accel(k2x, fxm, fm)
        k3x = v + 0.5 * h * k2v
        k3v = self.accel(k3x, fxm, fm)
        k4x = v + h * k3v
        k4v = self.accel(k4x, fx1, f1)
        self.x = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        self.v = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        return self.accel(self.v, fx1, f1)


def stats(case: Case, comp: Components, duration: float = 1800.0) -> dict:
    """Sea-state and force statistics (for the README)."""
    t = np.arange(case.T_ramp, duration, 0.1)
    fw = excitation(Components(comp.wf, comp.drift[:0], 0.0), t)
    fd = excitation(Components(comp.wf[:0], comp.drift, 0.0), t)
    return {
        "F_mean_N": float(fd.mean()),
        "F_sd_std_N": float(fd.std()),
        "F_sd_max_N": float(fd.max()),
        "F_wf_std_N": float(fw.std()),
        "F_wf_max_N": float(np.abs(fw).max()),
        "Hs_check_m": float(4 * math.sqrt((comp.drift[:, 1] ** 2).sum() / case.D / 2)),
    }
