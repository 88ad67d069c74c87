"""The moored-vessel case: vessel parameters, the excitation, the vessel's equations.

Surge, sway and yaw, SI units; a linear manoeuvring model at zero forward speed in the body
frame (velocities u, v_b along the vessel's x forward / y to port, yaw rate r), with the pose
x, y, psi (earth frame, the reference point's offset from its mean position, psi
counter-clockwise seen from above):

    (M + A11 + m_extra) du/dt   = X_exc - B11 u   + X_moor
    (M + A22)           dv_b/dt = Y_exc - B22 v_b + Y_moor
    (Iz + A66)          dr/dt   = N_exc - B66 r   + Mz
    dx/dt = cos(psi) u - sin(psi) v_b,   dy/dt = sin(psi) u + cos(psi) v_b,   dpsi/dt = r

`(X, Y)_moor = Rz(psi)^T (Fx, Fy)`, with Fx, Fy, Mz Mooring.fmu's outputs (the earth-frame
force of the lines on the vessel, and their moment about the reference point). `m_extra` is
the mooring's inertia coefficient a4 when it is moved into the vessel's mass (loop handling
`mass`, see README.md), else 0. For a surge-only case (heading 0, a mooring without sway force
or yaw moment at y = psi = 0) this is the surge equation `(M + A11 + m_extra) a = F_exc(t) - B
v + Fx` of the surge example, with the same arithmetic.

The excitation (one realisation, fixed seed), from a JONSWAP wave spectrum:

    zeta(t)   = sum_k z_k cos(w_k t + p_k)                 wave elevation at the vessel
    F_wf(t)   = sum_k (M + A11) w_k^2 r_wf z_k cos(w_k t + p_k + pi)
                                                            wave-frequency force, surge RAO r_wf
    F_sd(t)   = D |sum_k z_k exp(i (w_k t + p_k))|^2        slow drift (Newman, constant D)
    F_exc(t)  = scale ramp(t) (F_wf + F_sd),  ramp = (1 - cos(pi t / T_ramp)) / 2 for t < T_ramp

acting toward the earth-frame angle `heading` at the body point (x_exc, 0):
`(X, Y)_exc = Rz(psi)^T F_exc (cos heading, sin heading)`, `N_exc = x_exc F_exc sin(heading - psi)`
(computed as `x_exc (cos(psi) F_exc,y - sin(psi) F_exc,x)`).

The same formulas are evaluated by the vessel FMU (fmu/src/lib.rs), from the components this
module writes to the FMU's resources/vessel.csv.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, asdict, field

import numpy as np


@dataclass
class Case:
    # vessel (a ~100 000 t tanker-shaped FPSO, L 240 m, B 42 m, T 14 m; README.md, "The vessel")
    M: float = 1.0e8  # displaced mass [kg]
    A11: float = 5.0e6  # surge added mass [kg] (5 % of M)
    B: float = 1.0e5  # linear hydrodynamic surge damping B11 [N s/m]
    A22: float = 7.5e7  # sway added mass [kg] (strip theory: rho pi T^2 / 2 L)
    Iz: float = 3.6e11  # yaw inertia about the reference point [kg m2] (M (L / 4)^2)
    A66: float = 3.6e11  # yaw added inertia [kg m2] (A22 L^2 / 12)
    B22: float = 2.0e5  # linear sway damping [N s/m]
    B66: float = 1.5e9  # linear yaw damping [N m s/rad]
    heading: float = 0.0  # direction the excitation acts toward [rad], earth frame
    x_exc: float = 0.0  # body x of the excitation's point of application [m]
    excitation_scale: float = 1.0  # factor on the excitation [-]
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


# The case's parameters written to the FMU's resources (rows `param,<name>,<value>`; the
# names are those of fmu/variables.txt).
PARAMETERS = ("M", "A11", "B", "A22", "Iz", "A66", "B22", "B66", "heading", "x_exc", "excitation_scale")


def resource_rows(case: Case, comp: Components) -> str:
    """The vessel FMU's resources/vessel.csv."""
    lines = ["# vessel.csv: written by examples/vessel/build_fmus.py; see vessel_case.py"]
    for name in PARAMETERS:
        lines.append(f"param,{name},{float(getattr(case, name))!r}")
    lines.append(f"ramp,{float(comp.ramp)!r}")
    for w, a, p in comp.wf:
        lines.append(f"wf,{float(w)!r},{float(a)!r},{float(p)!r}")
    for w, c, p in comp.drift:
        lines.append(f"drift,{float(w)!r},{float(c)!r},{float(p)!r}")
    return "\n".join(lines) + "\n"


class VesselRK4:
    """The vessel's equations, RK4 over a communication step with the mooring loads held in
    the earth frame: the same arithmetic, in the same order, as the vessel FMU, so both
    masters integrate the same discrete system. State: pose x, y, psi and body-frame
    velocities u, vb, r; `vx, vy` and `ax, ay, r_dot` are the earth-frame outputs."""

    def __init__(self, case: Case, comp: Components, m_extra: float = 0.0, x0: float = 0.0, v0: float = 0.0):
        self.c = case
        self.comp = comp
        self.m = (case.M + case.A11 + m_extra, case.M + case.A22, case.Iz + case.A66)
        self.cb, self.sb = math.cos(case.heading), math.sin(case.heading)
        self.s = (x0, 0.0, 0.0, v0, 0.0, 0.0)
        self.vx, self.vy, self.r = v0, 0.0, 0.0
        self.ax = self.ay = self.r_dot = 0.0

    @property
    def x(self):
        return self.s[0]

    @property
    def y(self):
        return self.s[1]

    @property
    def psi(self):
        return self.s[2]

    def rates(self, s, fx, fy, mz, fe):
        _x, _y, psi, u, vb, r = s
        sn, c = math.sin(psi), math.cos(psi)
        fex, fey = fe * self.cb, fe * self.sb
        xe = c * fex + sn * fey
        ye = -sn * fex + c * fey
        ne = self.c.x_exc * (c * fey - sn * fex)
        xm = c * fx + sn * fy
        ym = -sn * fx + c * fy
        return (c * u - sn * vb, sn * u + c * vb, r,
                (xe - self.c.B * u + xm) / self.m[0],
                (ye - self.c.B22 * vb + ym) / self.m[1],
                (ne - self.c.B66 * r + mz) / self.m[2])

    def set_state(self, s, fx, fy, mz, fe):
        """Store s and the earth-frame outputs at it (the FMU's set_state)."""
        d = self.rates(s, fx, fy, mz, fe)
        sn, c = math.sin(s[2]), math.cos(s[2])
        self.s = s
        self.vx, self.vy, self.r = d[0], d[1], s[5]
        self.ax = c * d[3] - sn * d[4] - s[5] * d[1]
        self.ay = sn * d[3] + c * d[4] + s[5] * d[0]
        self.r_dot = d[5]

    def step(self, h, loads, f0, fm, f1):
        """Advance by h with the excitation f0, fm, f1 at t, t + h/2, t + h and the mooring
        loads `(Fx, Fy, Mz)` held."""
        s = self.s
        fx, fy, mz = loads
        k1 = self.rates(s, fx, fy, mz, f0)
        k2 = self.rates(tuple(a + 0.5 * h * b for a, b in zip(s, k1)), fx, fy, mz, fm)
        k3 = self.rates(tuple(a + 0.5 * h * b for a, b in zip(s, k2)), fx, fy, mz, fm)
        k4 = self.rates(tuple(a + h * b for a, b in zip(s, k3)), fx, fy, mz, f1)
        e = tuple(a + h / 6.0 * (p + 2.0 * q + 2.0 * w + z) for a, p, q, w, z in zip(s, k1, k2, k3, k4))
        self.set_state(e, fx, fy, mz, f1)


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


# The example's systems: the case (heading, lever of the excitation) and the two models run
# (README.md, "The systems"). slack: the surge example (heading 0: no sway, no yaw);
# spread8: the excitation toward 30 deg (from 210 deg), acting 20 m ahead of midship, so the
# vessel moves in surge, sway and yaw; turret3: toward 200 deg (waves from 20 deg off the bow),
# at midship, 80 m aft of the turret: the vessel weathervanes about the turret.
SYSTEMS = {
    "slack": (Case(), ("equivalent", "lumped_mass")),
    "spread8": (Case(heading=math.radians(30.0), x_exc=20.0), ("lumped_mass", "quasi_static")),
    "turret3": (Case(heading=math.radians(200.0)), ("lumped_mass", "quasi_static")),
}
