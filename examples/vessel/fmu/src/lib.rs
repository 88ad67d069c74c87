//! The vessel FMU of the moored-vessel example, on the generic FMI 2.0 slave (`fmi2_slave`):
//! the same C ABI safeguards (null checks, `catch_unwind`, the state machine, FMU states) as
//! Mooring.fmu.
//!
//! A moored vessel in surge, sway and yaw: a linear manoeuvring model at zero forward speed in
//! the body frame (`u`, `v_b` [m/s] along the vessel's x forward and y to port, `r` [rad/s]),
//!
//! ```text
//! (M + A11 + m_extra) du/dt  = X_exc - B11 u   + X_moor      [N]
//! (M + A22)           dv_b/dt = Y_exc - B22 v_b + Y_moor      [N]
//! (Iz + A66)          dr/dt  = N_exc - B66 r   + Mz          [N m]
//! dx/dt = cos(psi) u - sin(psi) v_b,  dy/dt = sin(psi) u + cos(psi) v_b,  dpsi/dt = r
//! ```
//!
//! (no coupling terms: the reference point is midship, the hull symmetric port-starboard and,
//! for the added masses, fore-aft; the Coriolis-centripetal terms, second order in the
//! velocities, are dropped with the forward speed zero). `(X, Y)_moor = Rz(psi)^T (Fx, Fy)`:
//! the mooring's earth-frame force (inputs `Fx`, `Fy`) in the body axes, `Mz` its moment
//! about the reference point. The excitation `F_exc(t)` acts toward the earth-frame angle
//! `heading` at the body point `(x_exc, 0)`: `(X, Y)_exc = F_exc (cos, sin)(heading - psi)`
//! as a rotation of `F_exc (cos heading, sin heading)`, `N_exc = x_exc F_exc sin(heading -
//! psi)`. RK4 over each communication step with the mooring loads held constant in the
//! earth frame. The outputs are earth-frame: the pose `x, y, psi`, `vx = v, vy, r` and
//! `ax = a, ay, r_dot` (the time derivatives of `x, y, psi`: Mooring.fmu's inputs). The
//! excitation is read from `resources/vessel.csv` (written by `build_fmus.py`, the same
//! components the Python master uses). The variables are declared once, in variables.txt
//! (build.rs).

use fmi2_slave::{fnv1a, Context, Instantiation, Model, FNV_OFFSET};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Largest accepted resource file.
const MAX_RESOURCE_BYTES: u64 = 16 << 20;

/// The resource file's bytes: a regular file, bounded.
fn read_resource(dir: &Path, name: &str) -> Result<String, String> {
    let p = dir.join(name);
    let meta = std::fs::metadata(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    if !meta.is_file() || meta.len() > MAX_RESOURCE_BYTES {
        return Err(format!(
            "{} is not a regular file of at most {MAX_RESOURCE_BYTES} bytes",
            p.display()
        ));
    }
    std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
}

/// The lines of a resource CSV text, split on commas, comments (`#`) and blanks skipped.
fn rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect()
}

fn num(row: &[String], i: usize) -> Result<f64, String> {
    let s = row
        .get(i)
        .ok_or_else(|| format!("row `{}` is too short", row.join(",")))?;
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("not a finite number: `{s}`")),
    }
}

/// `F_exc(t) = ramp(t) * (sum_k F_k cos(w_k t + p_k) + |sum_j c_j exp(i (w_j t + p_j))|^2)`:
/// wave-frequency force plus the slowly varying drift force (Newman's approximation with a
/// constant drift coefficient folded into `c_j`). Same formula as `vessel_case.excitation`.
#[derive(Clone, Default)]
struct Excitation {
    wf: Vec<(f64, f64, f64)>,
    drift: Vec<(f64, f64, f64)>,
    ramp: f64,
}

impl Excitation {
    fn force(&self, t: f64) -> f64 {
        let mut f = 0.0;
        for &(w, a, p) in &self.wf {
            f += a * (w * t + p).cos();
        }
        let (mut re, mut im) = (0.0, 0.0);
        for &(w, c, p) in &self.drift {
            let ph = w * t + p;
            re += c * ph.cos();
            im += c * ph.sin();
        }
        f += re * re + im * im;
        let r = if self.ramp > 0.0 && t < self.ramp {
            0.5 * (1.0 - (std::f64::consts::PI * t / self.ramp).cos())
        } else {
            1.0
        };
        r * f
    }
}

/// The causality of a variable (variables.txt).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Computed by the vessel; read-only.
    Output,
    /// Set by the master at any time (continuous).
    Input,
    /// Fixed: set only before `fmi2ExitInitializationMode`.
    Parameter,
}

/// One variable of variables.txt.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    /// The start value (inputs, parameters) or the value before the first computation.
    pub start: f64,
}

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

/// The slot of a value reference in [`VARIABLES`].
fn slot(vr: u32) -> Result<usize, String> {
    VARIABLES
        .iter()
        .position(|v| v.vr == vr)
        .ok_or_else(|| format!("unknown Real value reference {vr}"))
}

/// The run state: every variable's value by slot and the body-frame velocities.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Values of [`VARIABLES`], by slot.
    vals: Vec<f64>,
    /// Body-frame velocities `u`, `v_b` [m/s] and `r` [rad/s]: the integrated velocities.
    nu: [f64; 3],
}

/// The integrated state `x, y, psi, u, v_b, r`.
type S6 = [f64; 6];

/// The vessel model.
pub struct Vessel {
    exc: Excitation,
    start: Run,
    run: Run,
    fingerprint: u64,
}

impl Vessel {
    fn from_csv(text: &str) -> Result<Vessel, String> {
        let mut exc = Excitation::default();
        let mut vals: Vec<f64> = VARIABLES.iter().map(|v| v.start).collect();
        for row in rows(text) {
            match row[0].as_str() {
                "wf" => exc.wf.push((num(&row, 1)?, num(&row, 2)?, num(&row, 3)?)),
                "drift" => exc
                    .drift
                    .push((num(&row, 1)?, num(&row, 2)?, num(&row, 3)?)),
                "ramp" => exc.ramp = num(&row, 1)?,
                "param" => {
                    let name = row.get(1).map_or("", String::as_str);
                    let i = VARIABLES
                        .iter()
                        .position(|v| v.name == name && v.causality == Causality::Parameter)
                        .ok_or(format!("vessel.csv: unknown parameter `{name}`"))?;
                    vals[i] = num(&row, 2)?;
                }
                k => return Err(format!("vessel.csv: unknown row kind `{k}`")),
            }
        }
        let start = Run { vals, nu: [0.0; 3] };
        Ok(Vessel {
            exc,
            run: start.clone(),
            start,
            fingerprint: fnv1a(FNV_OFFSET, text.as_bytes()),
        })
    }

    fn p(&self, slot: usize) -> f64 {
        self.run.vals[slot]
    }

    /// The masses of surge, sway [kg] and yaw [kg m2].
    fn masses(&self) -> [f64; 3] {
        [
            self.p(var::M) + self.p(var::A11) + self.p(var::M_EXTRA),
            self.p(var::M) + self.p(var::A22),
            self.p(var::IZ) + self.p(var::A66),
        ]
    }

    fn exc(&self, t: f64) -> f64 {
        self.p(var::EXCITATION_SCALE) * self.exc.force(t)
    }

    /// `d/dt (x, y, psi, u, v_b, r)` with the mooring loads `moor = (Fx, Fy, Mz)` (earth
    /// frame) and the excitation `fe` [N] (module docs).
    fn rates(&self, s: &S6, moor: [f64; 3], fe: f64) -> S6 {
        let [_, _, psi, u, vb, r] = *s;
        let (sn, c) = psi.sin_cos();
        let beta = self.p(var::HEADING);
        let (fex, fey) = (fe * beta.cos(), fe * beta.sin());
        let [m11, m22, m66] = self.masses();
        let xe = c * fex + sn * fey;
        let ye = -sn * fex + c * fey;
        let ne = self.p(var::X_EXC) * (c * fey - sn * fex);
        let xm = c * moor[0] + sn * moor[1];
        let ym = -sn * moor[0] + c * moor[1];
        [
            c * u - sn * vb,
            sn * u + c * vb,
            r,
            (xe - self.p(var::B) * u + xm) / m11,
            (ye - self.p(var::B22) * vb + ym) / m22,
            (ne - self.p(var::B66) * r + moor[2]) / m66,
        ]
    }

    fn state(&self) -> S6 {
        let v = &self.run.vals;
        let nu = self.run.nu;
        [v[var::X], v[var::Y], v[var::PSI], nu[0], nu[1], nu[2]]
    }

    fn moor(&self) -> [f64; 3] {
        let v = &self.run.vals;
        [v[var::FX], v[var::FY], v[var::MZ]]
    }

    /// Store the state `s` and the outputs at it: earth-frame velocities and accelerations
    /// (`ax = cos(psi) du/dt - sin(psi) dv_b/dt - r vy`, `ay = sin(psi) du/dt + cos(psi)
    /// dv_b/dt + r vx`), with the loads held and the excitation `fe`.
    fn set_state(&mut self, s: &S6, fe: f64) {
        let d = self.rates(s, self.moor(), fe);
        let (sn, c) = s[2].sin_cos();
        let v = &mut self.run.vals;
        (v[var::X], v[var::Y], v[var::PSI]) = (s[0], s[1], s[2]);
        (v[var::V], v[var::VY], v[var::R]) = (d[0], d[1], s[5]);
        v[var::A] = c * d[3] - sn * d[4] - s[5] * d[1];
        v[var::AY] = sn * d[3] + c * d[4] + s[5] * d[0];
        v[var::R_DOT] = d[5];
        v[var::F_EXC] = fe;
        self.run.nu = [s[3], s[4], s[5]];
    }
}

fn axpy(s: &S6, h: f64, k: &S6) -> S6 {
    std::array::from_fn(|i| s[i] + h * k[i])
}

impl Model for Vessel {
    type State = Run;

    fn instantiate(args: &Instantiation) -> Result<Vessel, String> {
        if !args.guid.starts_with("vessel-") {
            return Err(format!("unknown GUID `{}` (not a Vessel.fmu)", args.guid));
        }
        let dir = fmi2_slave::resources::resource_dir(args.resource_location)?;
        Vessel::from_csv(&read_resource(&dir, "vessel.csv")?)
    }

    fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    fn reset(&mut self) {
        self.run = self.start.clone();
    }

    fn get_real(&mut self, _: &Context, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = self.run.vals[slot(*vr)?];
        }
        Ok(())
    }

    /// The inputs `Fx`, `Fy`, `Mz`, and the parameters (fixed: before initialization ends);
    /// non-finite values are refused, and a refused call changes nothing.
    fn set_real(&mut self, cx: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        for (vr, v) in vrs.iter().zip(values) {
            match VARIABLES[slot(*vr)?].causality {
                Causality::Output => {
                    return Err(format!(
                        "value reference {vr} is an output and cannot be set"
                    ))
                }
                Causality::Parameter if !cx.before_initialization_end() => {
                    return Err(format!(
                        "value reference {vr} is a fixed parameter: it can be set only before \
                         fmi2ExitInitializationMode"
                    ))
                }
                _ => {}
            }
            if !v.is_finite() {
                return Err(format!("non-finite value {v} for value reference {vr}"));
            }
        }
        for (vr, v) in vrs.iter().zip(values) {
            let i = slot(*vr)?;
            self.run.vals[i] = *v;
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, cx: &Context) -> Result<(), String> {
        for (m, what) in self.masses().iter().zip(["surge", "sway", "yaw"]) {
            if m.is_nan() || *m <= 0.0 {
                return Err(format!("the {what} mass must be positive, got {m}"));
            }
        }
        let (x0, v0) = (self.p(var::X0), self.p(var::V0));
        let fe = self.exc(cx.time);
        self.set_state(&[x0, 0.0, 0.0, v0, 0.0, 0.0], fe);
        Ok(())
    }

    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> Result<(), String> {
        let moor = self.moor();
        let s = self.state();
        let f0 = self.exc(t);
        let fm = self.exc(t + 0.5 * h);
        let f1 = self.exc(t + h);
        let k1 = self.rates(&s, moor, f0);
        let k2 = self.rates(&axpy(&s, 0.5 * h, &k1), moor, fm);
        let k3 = self.rates(&axpy(&s, 0.5 * h, &k2), moor, fm);
        let k4 = self.rates(&axpy(&s, h, &k3), moor, f1);
        let e: S6 =
            std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if !e.iter().all(|v| v.is_finite()) {
            return Err(format!("non-finite state at t = {}", t + h));
        }
        // end-of-step velocities and accelerations, with the loads held over the step
        self.set_state(&e, f1);
        Ok(())
    }

    fn save(&self) -> Run {
        self.run.clone()
    }

    fn restore(&mut self, _: &Context, state: &Run) -> Result<(), String> {
        if state.vals.len() != VARIABLES.len() {
            return Err(format!(
                "a state of {} variables, this FMU has {}",
                state.vals.len(),
                VARIABLES.len()
            ));
        }
        self.run = state.clone();
        Ok(())
    }
}

fmi2_slave::export_fmi2!(Vessel);
