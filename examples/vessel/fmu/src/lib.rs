//! A minimal FMI 2.0 Co-Simulation library for the moored-vessel example.
//!
//! One shared library, two FMUs (chosen by the GUID's prefix at `fmi2Instantiate`):
//!
//! * `vessel-…`: the surge equation of a moored vessel,
//!   `(M + A11 + m_extra) a = F_exc(t) - B v + Fx`, integrated by RK4 over each communication
//!   step with the mooring force `Fx` (input) held constant. The excitation `F_exc(t)` is read
//!   from `resources/vessel.csv` (written by `build_fmus.py`, the same components the Python
//!   master uses).
//! * `standin-…`: a development stand-in of `Mooring.fmu` with the same variables and value
//!   references (x 0, v 1, a 2, Fx 3, a_used 4, model 10, use_acceleration_input 11, a1.. 100..).
//!   Only for running the example before the real FMU is built; see the README.
//!
//! No dependency; FMI types declared here. Errors are reported on stderr and as fmi2Error.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::path::{Path, PathBuf};

type Status = c_int;
const OK: Status = 0;
const ERROR: Status = 3;

// ---------------------------------------------------------------------------------------------
// Resources

/// The lines of a resource CSV file, split on commas, comments (`#`) and blanks skipped.
fn read_rows(dir: &Path, name: &str) -> Result<Vec<Vec<String>>, String> {
    let p = dir.join(name);
    let text =
        std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
        .collect())
}

fn num(s: &str) -> Result<f64, String> {
    s.parse::<f64>().map_err(|_| format!("not a number: `{s}`"))
}

/// The directory of a `file:` URI (`file:///p`, `file:/p`, `file://localhost/p`), or a plain path.
fn resource_dir(location: &str) -> PathBuf {
    let mut s = location;
    if let Some(r) = s.strip_prefix("file://") {
        s = r;
        if let Some(r) = s.strip_prefix("localhost") {
            s = r;
        }
    } else if let Some(r) = s.strip_prefix("file:") {
        s = r;
    }
    // percent-decoding of the common cases
    let mut out = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' && i + 2 < b.len() {
            if let Ok(v) = u8::from_str_radix(&s[i + 1..i + 3], 16) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    PathBuf::from(String::from_utf8_lossy(&out).into_owned())
}

// ---------------------------------------------------------------------------------------------
// Models

trait Model {
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), String>;
    fn get_real(&self, vr: u32) -> Result<f64, String>;
    fn set_integer(&mut self, vr: u32, _v: i32) -> Result<(), String> {
        Err(format!("unknown Integer value reference {vr}"))
    }
    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        Err(format!("unknown Integer value reference {vr}"))
    }
    fn set_boolean(&mut self, vr: u32, _v: bool) -> Result<(), String> {
        Err(format!("unknown Boolean value reference {vr}"))
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, String> {
        Err(format!("unknown Boolean value reference {vr}"))
    }
    fn setup(&mut self, t0: f64);
    fn exit_initialization(&mut self) -> Result<(), String>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;
    fn reset(&mut self);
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

/// Vessel value references.
mod vvr {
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

#[derive(Clone)]
struct Vessel {
    exc: Excitation,
    defaults: [f64; 7],
    // parameters
    m: f64,
    a11: f64,
    b: f64,
    m_extra: f64,
    x0: f64,
    v0: f64,
    scale: f64,
    // state
    t: f64,
    x: f64,
    v: f64,
    fx_in: f64,
    a_out: f64,
    f_out: f64,
}

impl Vessel {
    fn new(dir: &Path) -> Result<Vessel, String> {
        let mut exc = Excitation::default();
        let mut d = [1e8, 5e6, 1e5, 0.0, 0.0, 0.0, 1.0];
        for row in read_rows(dir, "vessel.csv")? {
            match row[0].as_str() {
                "wf" => exc.wf.push((num(&row[1])?, num(&row[2])?, num(&row[3])?)),
                "drift" => exc
                    .drift
                    .push((num(&row[1])?, num(&row[2])?, num(&row[3])?)),
                "ramp" => exc.ramp = num(&row[1])?,
                "param" => {
                    let i = ["M", "A11", "B", "m_extra", "x0", "v0", "excitation_scale"]
                        .iter()
                        .position(|n| *n == row[1])
                        .ok_or(format!("unknown parameter {}", row[1]))?;
                    d[i] = num(&row[2])?;
                }
                k => return Err(format!("vessel.csv: unknown row kind `{k}`")),
            }
        }
        let mut s = Vessel {
            exc,
            defaults: d,
            m: 0.0,
            a11: 0.0,
            b: 0.0,
            m_extra: 0.0,
            x0: 0.0,
            v0: 0.0,
            scale: 1.0,
            t: 0.0,
            x: 0.0,
            v: 0.0,
            fx_in: 0.0,
            a_out: 0.0,
            f_out: 0.0,
        };
        s.reset();
        Ok(s)
    }

    fn mass(&self) -> f64 {
        self.m + self.a11 + self.m_extra
    }

    fn accel(&self, t: f64, v: f64, fx: f64, fe: f64) -> f64 {
        let _ = t;
        (fe - self.b * v + fx) / self.mass()
    }

    fn exc(&self, t: f64) -> f64 {
        self.scale * self.exc.force(t)
    }
}

impl Model for Vessel {
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), String> {
        match vr {
            vvr::FX => self.fx_in = v,
            vvr::M => self.m = v,
            vvr::A11 => self.a11 = v,
            vvr::B => self.b = v,
            vvr::M_EXTRA => self.m_extra = v,
            vvr::X0 => {
                self.x0 = v;
                self.x = v
            }
            vvr::V0 => {
                self.v0 = v;
                self.v = v
            }
            vvr::SCALE => self.scale = v,
            _ => return Err(format!("cannot set Real value reference {vr}")),
        }
        Ok(())
    }
    fn get_real(&self, vr: u32) -> Result<f64, String> {
        Ok(match vr {
            vvr::X => self.x,
            vvr::V => self.v,
            vvr::A => self.a_out,
            vvr::FX => self.fx_in,
            vvr::F_EXC => self.f_out,
            vvr::M => self.m,
            vvr::A11 => self.a11,
            vvr::B => self.b,
            vvr::M_EXTRA => self.m_extra,
            vvr::X0 => self.x0,
            vvr::V0 => self.v0,
            vvr::SCALE => self.scale,
            _ => return Err(format!("unknown Real value reference {vr}")),
        })
    }
    fn setup(&mut self, t0: f64) {
        self.t = t0;
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        if self.mass().is_nan() || self.mass() <= 0.0 {
            return Err(format!("total mass must be positive, got {}", self.mass()));
        }
        self.x = self.x0;
        self.v = self.v0;
        self.f_out = self.exc(self.t);
        self.a_out = self.accel(self.t, self.v, self.fx_in, self.f_out);
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if h.is_nan() || h <= 0.0 {
            return Err(format!("step must be positive, got {h}"));
        }
        let fx = self.fx_in;
        let (x, v) = (self.x, self.v);
        let f0 = self.exc(t);
        let fm = self.exc(t + 0.5 * h);
        let f1 = self.exc(t + h);
        let k1x = v;
        let k1v = self.accel(t, v, fx, f0);
        let k2x = v + 0.5 * h * k1v;
        let k2v = self.accel(t, k2x, fx, fm);
        let k3x = v + 0.5 * h * k2v;
        let k3v = self.accel(t, k3x, fx, fm);
        let k4x = v + h * k3v;
        let k4v = self.accel(t, k4x, fx, f1);
        self.x = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        self.v = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        self.t = t + h;
        self.f_out = f1;
        // end-of-step acceleration, with the force held over the step
        self.a_out = self.accel(self.t, self.v, fx, f1);
        if !(self.x.is_finite() && self.v.is_finite()) {
            return Err(format!("non-finite state at t = {}", self.t));
        }
        Ok(())
    }
    fn reset(&mut self) {
        let d = self.defaults;
        self.m = d[0];
        self.a11 = d[1];
        self.b = d[2];
        self.m_extra = d[3];
        self.x0 = d[4];
        self.v0 = d[5];
        self.scale = d[6];
        self.x = self.x0;
        self.v = self.v0;
        self.fx_in = 0.0;
        self.a_out = 0.0;
        self.f_out = 0.0;
        self.t = 0.0;
    }
}

/// Stand-in mooring: `equivalent` = `R = a1 x + a2 x^3 + a3 v + a4 a + a12 v^3` evaluated at the
/// end of the step (fairlead extrapolated from the step's start with x, v, a); `lumped_mass` =
/// the tabulated quasi-static catenary curve plus the same damping through a first-order lag
/// (time constant `tau`), plus `a4 a`. Not a cable model: a placeholder with the real FMU's
/// interface, so that the example's masters can run before `Mooring.fmu` is built.
#[derive(Clone)]
struct StandIn {
    table: Vec<(f64, f64)>,
    coef0: [f64; 5],
    tau: f64,
    coef: [f64; 5],
    model: i32,
    use_acc: bool,
    inp: [f64; 3],
    t: f64,
    last_v: Option<(f64, f64)>,
    rd: f64,
    fx: f64,
    a_used: f64,
}

impl StandIn {
    fn new(dir: &Path) -> Result<StandIn, String> {
        let mut table = Vec::new();
        let mut coef0 = [0.0; 5];
        let mut tau = 2.0;
        for row in read_rows(dir, "standin.csv")? {
            match row[0].as_str() {
                "static" => table.push((num(&row[1])?, num(&row[2])?)),
                "coef" => {
                    let i = ["a1", "a2", "a3", "a4", "a12"]
                        .iter()
                        .position(|n| *n == row[1])
                        .ok_or(format!("unknown coefficient {}", row[1]))?;
                    coef0[i] = num(&row[2])?;
                }
                "tau" => tau = num(&row[1])?,
                k => return Err(format!("standin.csv: unknown row kind `{k}`")),
            }
        }
        if table.len() < 2 {
            return Err("standin.csv: no static table".into());
        }
        Ok(StandIn {
            table,
            coef0,
            tau,
            coef: coef0,
            model: 1,
            use_acc: true,
            inp: [0.0; 3],
            t: 0.0,
            last_v: None,
            rd: 0.0,
            fx: 0.0,
            a_used: 0.0,
        })
    }
    fn rs(&self, x: f64) -> f64 {
        let t = &self.table;
        let n = t.len();
        let i = match t.iter().position(|p| p.0 > x) {
            Some(0) => 0,
            Some(i) => i - 1,
            None => n - 2,
        };
        let (x0, r0) = t[i];
        let (x1, r1) = t[i + 1];
        r0 + (r1 - r0) * (x - x0) / (x1 - x0)
    }
    fn accel(&self) -> f64 {
        if self.use_acc {
            self.inp[2]
        } else {
            match self.last_v {
                Some((tp, vp)) if self.t > tp => (self.inp[1] - vp) / (self.t - tp),
                _ => 0.0,
            }
        }
    }
    fn damping(&self, v: f64) -> f64 {
        self.coef[2] * v + self.coef[4] * v * v * v
    }
    fn reaction(&self, x: f64, v: f64, a: f64) -> f64 {
        let c = &self.coef;
        match self.model {
            1 => c[0] * x + c[1] * x * x * x + self.damping(v) + c[3] * a,
            _ => self.rs(x) + self.rd + c[3] * a,
        }
    }
}

impl Model for StandIn {
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), String> {
        match vr {
            0..=2 => self.inp[vr as usize] = v,
            100..=104 => self.coef[(vr - 100) as usize] = v,
            _ => return Err(format!("cannot set Real value reference {vr}")),
        }
        Ok(())
    }
    fn get_real(&self, vr: u32) -> Result<f64, String> {
        Ok(match vr {
            0..=2 => self.inp[vr as usize],
            3 => self.fx,
            4 => self.a_used,
            100..=104 => self.coef[(vr - 100) as usize],
            _ => return Err(format!("unknown Real value reference {vr}")),
        })
    }
    fn set_integer(&mut self, vr: u32, v: i32) -> Result<(), String> {
        if vr != 10 || !(v == 1 || v == 2) {
            return Err(format!("bad Integer {vr} = {v}"));
        }
        self.model = v;
        Ok(())
    }
    fn get_integer(&self, vr: u32) -> Result<i32, String> {
        if vr == 10 {
            Ok(self.model)
        } else {
            Err(format!("unknown Integer value reference {vr}"))
        }
    }
    fn set_boolean(&mut self, vr: u32, v: bool) -> Result<(), String> {
        if vr != 11 {
            return Err(format!("unknown Boolean value reference {vr}"));
        }
        self.use_acc = v;
        Ok(())
    }
    fn get_boolean(&self, vr: u32) -> Result<bool, String> {
        if vr == 11 {
            Ok(self.use_acc)
        } else {
            Err(format!("unknown Boolean value reference {vr}"))
        }
    }
    fn setup(&mut self, t0: f64) {
        self.t = t0;
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        let [x, v, _] = self.inp;
        self.rd = self.damping(v);
        self.a_used = self.accel();
        self.fx = -self.reaction(x, v, self.a_used);
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let [x, v, _] = self.inp;
        let a = self.accel();
        self.a_used = a;
        let (xe, ve) = (x + v * h + 0.5 * a * h * h, v + a * h);
        if self.model == 2 {
            let n = (h / 0.01).ceil().max(1.0) as usize;
            let dt = h / n as f64;
            let e = (-dt / self.tau).exp();
            for k in 0..n {
                let s = (k as f64 + 0.5) * dt;
                let target = self.damping(v + a * s);
                self.rd = target + (self.rd - target) * e;
            }
        }
        self.fx = -self.reaction(xe, ve, a);
        self.last_v = Some((t, v));
        self.t = t + h;
        Ok(())
    }
    fn reset(&mut self) {
        self.coef = self.coef0;
        self.model = 1;
        self.use_acc = true;
        self.inp = [0.0; 3];
        self.t = 0.0;
        self.last_v = None;
        self.rd = 0.0;
        self.fx = 0.0;
    }
}

// ---------------------------------------------------------------------------------------------
// FMI 2.0 exports

struct Instance {
    name: String,
    model: Box<dyn Model>,
}

fn report(inst: &Instance, f: &str, e: &str) -> Status {
    eprintln!("[{}] {f}: {e}", inst.name);
    ERROR
}

unsafe fn inst<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    (c as *mut Instance).as_mut()
}

unsafe fn cstr(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2SetDebugLogging(
    _c: *mut c_void,
    _on: c_int,
    _n: usize,
    _cats: *const *const c_char,
) -> Status {
    OK
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resources: *const c_char,
    _functions: *const c_void,
    _visible: c_int,
    _logging: c_int,
) -> *mut c_void {
    let name = cstr(name);
    let guid = cstr(guid);
    let dir = resource_dir(&cstr(resources));
    if fmu_type != 1 {
        eprintln!("[{name}] fmi2Instantiate: only Co-Simulation is supported");
        return std::ptr::null_mut();
    }
    let model: Result<Box<dyn Model>, String> = if guid.starts_with("vessel-") {
        Vessel::new(&dir).map(|m| Box::new(m) as Box<dyn Model>)
    } else if guid.starts_with("standin-") {
        StandIn::new(&dir).map(|m| Box::new(m) as Box<dyn Model>)
    } else {
        Err(format!("unknown GUID `{guid}`"))
    };
    match model {
        Ok(model) => Box::into_raw(Box::new(Instance { name, model })) as *mut c_void,
        Err(e) => {
            eprintln!("[{name}] fmi2Instantiate: {e}");
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        drop(Box::from_raw(c as *mut Instance));
    }
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tol_def: c_int,
    _tol: f64,
    t0: f64,
    _stop_def: c_int,
    _stop: f64,
) -> Status {
    match inst(c) {
        Some(i) => {
            i.model.setup(t0);
            OK
        }
        None => ERROR,
    }
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Status {
    if c.is_null() {
        ERROR
    } else {
        OK
    }
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Status {
    match inst(c) {
        Some(i) => match i.model.exit_initialization() {
            Ok(()) => OK,
            Err(e) => report(i, "fmi2ExitInitializationMode", &e),
        },
        None => ERROR,
    }
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(_c: *mut c_void) -> Status {
    OK
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Status {
    match inst(c) {
        Some(i) => {
            i.model.reset();
            OK
        }
        None => ERROR,
    }
}

macro_rules! getset {
    ($get:ident, $set:ident, $t:ty, $mget:ident, $mset:ident, $to:expr, $from:expr) => {
        /// # Safety
        /// FMI 2.0 calling convention.
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            c: *mut c_void,
            vr: *const c_uint,
            n: usize,
            out: *mut $t,
        ) -> Status {
            let Some(i) = inst(c) else { return ERROR };
            if n == 0 {
                return OK;
            }
            let vr = std::slice::from_raw_parts(vr, n);
            let out = std::slice::from_raw_parts_mut(out, n);
            for (r, o) in vr.iter().zip(out.iter_mut()) {
                match i.model.$mget(*r) {
                    Ok(v) => *o = $to(v),
                    Err(e) => return report(i, stringify!($get), &e),
                }
            }
            OK
        }
        /// # Safety
        /// FMI 2.0 calling convention.
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: *mut c_void,
            vr: *const c_uint,
            n: usize,
            val: *const $t,
        ) -> Status {
            let Some(i) = inst(c) else { return ERROR };
            if n == 0 {
                return OK;
            }
            let vr = std::slice::from_raw_parts(vr, n);
            let val = std::slice::from_raw_parts(val, n);
            for (r, v) in vr.iter().zip(val.iter()) {
                if let Err(e) = i.model.$mset(*r, $from(*v)) {
                    return report(i, stringify!($set), &e);
                }
            }
            OK
        }
    };
}

getset!(
    fmi2GetReal,
    fmi2SetReal,
    f64,
    get_real,
    set_real,
    |v| v,
    |v| v
);
getset!(
    fmi2GetInteger,
    fmi2SetInteger,
    c_int,
    get_integer,
    set_integer,
    |v| v,
    |v| v
);
getset!(
    fmi2GetBoolean,
    fmi2SetBoolean,
    c_int,
    get_boolean,
    set_boolean,
    |v: bool| v as c_int,
    |v: c_int| v != 0
);

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _out: *mut *const c_char,
) -> Status {
    if c.is_null() || n > 0 {
        ERROR
    } else {
        OK
    }
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const *const c_char,
) -> Status {
    if c.is_null() || n > 0 {
        ERROR
    } else {
        OK
    }
}

/// # Safety
/// FMI 2.0 calling convention.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(c: *mut c_void, t: f64, h: f64, _no_prior: c_int) -> Status {
    let Some(i) = inst(c) else { return ERROR };
    match i.model.do_step(t, h) {
        Ok(()) => OK,
        Err(e) => report(i, "fmi2DoStep", &e),
    }
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(_c: *mut c_void) -> Status {
    ERROR
}

// Unsupported optional functions (the capability flags in modelDescription.xml say so).
#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(_c: *mut c_void, _s: *mut *mut c_void) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(_c: *mut c_void, _s: *mut c_void) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(_c: *mut c_void, _s: *mut *mut c_void) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(
    _c: *mut c_void,
    _s: *mut c_void,
    _n: *mut usize,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    _c: *mut c_void,
    _s: *mut c_void,
    _b: *mut c_char,
    _n: usize,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    _c: *mut c_void,
    _b: *const c_char,
    _n: usize,
    _s: *mut *mut c_void,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    _c: *mut c_void,
    _u: *const c_uint,
    _nu: usize,
    _z: *const c_uint,
    _nz: usize,
    _dv: *const f64,
    _dz: *mut f64,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    _c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _o: *const c_int,
    _v: *const f64,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    _c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _o: *const c_int,
    _v: *mut f64,
) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetStatus(_c: *mut c_void, _k: c_int, _v: *mut c_int) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetRealStatus(_c: *mut c_void, _k: c_int, _v: *mut f64) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(_c: *mut c_void, _k: c_int, _v: *mut c_int) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetBooleanStatus(_c: *mut c_void, _k: c_int, _v: *mut c_int) -> Status {
    ERROR
}
#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(
    _c: *mut c_void,
    _k: c_int,
    _v: *mut *const c_char,
) -> Status {
    ERROR
}
