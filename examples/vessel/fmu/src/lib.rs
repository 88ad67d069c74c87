//! The vessel FMU of the moored-vessel example, on the generic FMI 2.0 slave (`fmi2_slave`):
//! the same C ABI safeguards (null checks, `catch_unwind`, the state machine, FMU states) as
//! Mooring.fmu.
//!
//! The surge equation of a moored vessel, `(M + A11 + m_extra) a = F_exc(t) - B v + Fx`,
//! integrated by RK4 over each communication step with the mooring force `Fx` (input) held
//! constant. The excitation `F_exc(t)` is read from `resources/vessel.csv` (written by
//! `build_fmus.py`, the same components the Python master uses).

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

/// Value references.
mod vr {
    pub const X: u32 = 0;
    pub const V: u32 = 1;
    pub const A: u32 = 2;
    pub const FX: u32 = 3;
    pub const F_EXC: u32 = 4;
    pub const M: u32 = 10;
    pub const A11: u32 = 11;
    pub const B: u32 = 12;
    pub const M_EXTRA: u32 = 13;
    pub const X0: u32 = 14;
    pub const V0: u32 = 15;
    pub const SCALE: u32 = 16;
}

/// The run state: parameters, the surge state and the outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Run {
    /// Vessel mass [kg].
    m: f64,
    /// Surge added mass [kg].
    a11: f64,
    /// Linear surge damping [N s/m].
    b: f64,
    /// Extra mass [kg] (the mooring's inertia a4 moved into the vessel).
    m_extra: f64,
    /// Initial offset [m] and velocity [m/s].
    x0: f64,
    v0: f64,
    /// Factor on the excitation force.
    scale: f64,
    x: f64,
    v: f64,
    /// Input `Fx` [N].
    fx_in: f64,
    /// Outputs `a` [m/s2] and `F_exc` [N].
    a_out: f64,
    f_out: f64,
}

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
        let mut d = [1e8, 5e6, 1e5, 0.0, 0.0, 0.0, 1.0];
        for row in rows(text) {
            match row[0].as_str() {
                "wf" => exc.wf.push((num(&row, 1)?, num(&row, 2)?, num(&row, 3)?)),
                "drift" => exc
                    .drift
                    .push((num(&row, 1)?, num(&row, 2)?, num(&row, 3)?)),
                "ramp" => exc.ramp = num(&row, 1)?,
                "param" => {
                    let name = row.get(1).map_or("", String::as_str);
                    let i = ["M", "A11", "B", "m_extra", "x0", "v0", "excitation_scale"]
                        .iter()
                        .position(|n| *n == name)
                        .ok_or(format!("vessel.csv: unknown parameter `{name}`"))?;
                    d[i] = num(&row, 2)?;
                }
                k => return Err(format!("vessel.csv: unknown row kind `{k}`")),
            }
        }
        let start = Run {
            m: d[0],
            a11: d[1],
            b: d[2],
            m_extra: d[3],
            x0: d[4],
            v0: d[5],
            scale: d[6],
            x: d[4],
            v: d[5],
            fx_in: 0.0,
            a_out: 0.0,
            f_out: 0.0,
        };
        Ok(Vessel {
            exc,
            run: start.clone(),
            start,
            fingerprint: fnv1a(FNV_OFFSET, text.as_bytes()),
        })
    }

    fn mass(&self) -> f64 {
        self.run.m + self.run.a11 + self.run.m_extra
    }

    fn accel(&self, v: f64, fx: f64, fe: f64) -> f64 {
        (fe - self.run.b * v + fx) / self.mass()
    }

    fn exc(&self, t: f64) -> f64 {
        self.run.scale * self.exc.force(t)
    }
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
        let r = &self.run;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match *vr {
                vr::X => r.x,
                vr::V => r.v,
                vr::A => r.a_out,
                vr::FX => r.fx_in,
                vr::F_EXC => r.f_out,
                vr::M => r.m,
                vr::A11 => r.a11,
                vr::B => r.b,
                vr::M_EXTRA => r.m_extra,
                vr::X0 => r.x0,
                vr::V0 => r.v0,
                vr::SCALE => r.scale,
                _ => return Err(format!("unknown Real value reference {vr}")),
            };
        }
        Ok(())
    }

    /// The input `Fx`, and the parameters (fixed: before initialization ends); non-finite
    /// values are refused, and a refused call changes nothing.
    fn set_real(&mut self, cx: &Context, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        for (vr, v) in vrs.iter().zip(values) {
            match *vr {
                vr::X | vr::V | vr::A | vr::F_EXC => {
                    return Err(format!(
                        "value reference {vr} is an output and cannot be set"
                    ))
                }
                vr::FX => {}
                vr::M..=vr::SCALE if !cx.before_initialization_end() => {
                    return Err(format!(
                        "value reference {vr} is a fixed parameter: it can be set only before \
                         fmi2ExitInitializationMode"
                    ))
                }
                vr::M..=vr::SCALE => {}
                _ => return Err(format!("unknown Real value reference {vr}")),
            }
            if !v.is_finite() {
                return Err(format!("non-finite value {v} for value reference {vr}"));
            }
        }
        let r = &mut self.run;
        for (vr, v) in vrs.iter().zip(values) {
            let v = *v;
            match *vr {
                vr::FX => r.fx_in = v,
                vr::M => r.m = v,
                vr::A11 => r.a11 = v,
                vr::B => r.b = v,
                vr::M_EXTRA => r.m_extra = v,
                vr::X0 => (r.x0, r.x) = (v, v),
                vr::V0 => (r.v0, r.v) = (v, v),
                vr::SCALE => r.scale = v,
                _ => unreachable!("validated above"),
            }
        }
        Ok(())
    }

    fn exit_initialization_mode(&mut self, cx: &Context) -> Result<(), String> {
        if self.mass().is_nan() || self.mass() <= 0.0 {
            return Err(format!("total mass must be positive, got {}", self.mass()));
        }
        self.run.x = self.run.x0;
        self.run.v = self.run.v0;
        self.run.f_out = self.exc(cx.time);
        self.run.a_out = self.accel(self.run.v, self.run.fx_in, self.run.f_out);
        Ok(())
    }

    fn do_step(&mut self, _: &Context, t: f64, h: f64) -> Result<(), String> {
        let fx = self.run.fx_in;
        let (x, v) = (self.run.x, self.run.v);
        let f0 = self.exc(t);
        let fm = self.exc(t + 0.5 * h);
        let f1 = self.exc(t + h);
        let k1x = v;
        let k1v = self.accel(v, fx, f0);
        let k2x = v + 0.5 * h * k1v;
        let k2v = self.accel(k2x, fx, fm);
        let k3x = v + 0.5 * h * k2v;
        let k3v = self.accel(k3x, fx, fm);
        let k4x = v + h * k3v;
        let k4v = self.accel(k4x, fx, f1);
        let xe = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let ve = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if !(xe.is_finite() && ve.is_finite()) {
            return Err(format!("non-finite state at t = {}", t + h));
        }
        self.run.x = xe;
        self.run.v = ve;
        self.run.f_out = f1;
        // end-of-step acceleration, with the force held over the step
        self.run.a_out = self.accel(ve, fx, f1);
        Ok(())
    }

    fn save(&self) -> Run {
        self.run.clone()
    }

    fn restore(&mut self, _: &Context, state: &Run) -> Result<(), String> {
        self.run = state.clone();
        Ok(())
    }
}

fmi2_slave::export_fmi2!(Vessel);
