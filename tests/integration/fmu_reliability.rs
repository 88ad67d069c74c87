//! Reliability of the FMU as a guest in someone else's process: the exported FMI 2.0
//! functions, called in-process through the rlib exactly as a host calls them through the
//! shared library.
//!
//! * `random_call_sequences_*`: proptest of random FMI call sequences (out of order, random
//!   value references and counts, NaN/inf/huge inputs and step sizes, random and corrupted
//!   serialized states, states of another instance, of the other model and of another FMU)
//!   checked against an oracle of the FMI 2.0 co-simulation state machine: no panic
//!   (`fmi2Fatal`), every status as the standard demands, every `fmi2Error` with a logged
//!   reason, no non-finite Real returned with `fmi2OK`, and after `fmi2Reset` the instance
//!   gives bit for bit the outputs of a fresh one.
//! * `threads_give_sequential_results`: instances on several threads at once (both models).
//! * `hostile_resources_are_refused`: missing, truncated, wrong-version and hostile resource
//!   files, each in a child process with a 2 GiB address-space limit and a time limit.
//! * `lumped_mass_beyond_range_*`, `huge_step_*`: the lumped-mass model driven outside its range.
//!
//! Each runs on both FMUs of `make fmu-package` (the harness is parametrised by [`Fmu`]):
//! Mooring.fmu (examples/slack.json; equivalent and lumped-mass modes) and Spread8.fmu
//! (examples/spread8.json, three degrees of freedom, eight lines; lumped-mass and quasi-static
//! modes). The random sequences draw every Real value reference of the FMU (the surge inputs
//! 0..2, the outputs 3..5, the sway/yaw inputs and outputs 12..22, the coefficients from 100,
//! the tensions from 1000) and others; the deterministic scenarios drive Spread8.fmu in surge,
//! sway and yaw.
//!
//! The FMUs: `$MOORING_FMU`, `$MOORING_SPREAD8_FMU` (a `.fmu` file or an unzipped FMU
//! directory), else the target directory's, packaged when missing (tests/common, [`Which`]).
//! Case counts: `PROPTEST_CASES` overrides the defaults of each `random_call_sequences_*`.
#![allow(clippy::missing_safety_doc)]

use crate::common;

use common::host_log::{callbacks, Log};
use common::Fmu as Which;

use mooring_fmu::fmu::ffi::*;
use mooring_fmu_binary::*;
use proptest::prelude::*;
use std::ffi::{c_char, CString};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

const OK: u32 = 0;
const DISCARD: u32 = 2;
const ERROR: u32 = 3;
const FATAL: u32 = 4;

const VR_X: u32 = 0;
const VR_V: u32 = 1;
const VR_A: u32 = 2;
const VR_FX: u32 = 3;
const VR_A_USED: u32 = 4;
const VR_RANGE_RATIO: u32 = 5;
const VR_MODEL: u32 = 10;
const VR_USE_ACC: u32 = 11;
const VR_Y: u32 = 12;
const VR_PSI: u32 = 13;
const VR_VY: u32 = 14;
const VR_R: u32 = 15;
const VR_AY: u32 = 16;
const VR_R_DOT: u32 = 17;
const VR_FY: u32 = 18;
const VR_FZ: u32 = 19;
const VR_MZ: u32 = 20;
const VR_AY_USED: u32 = 21;
const VR_R_DOT_USED: u32 = 22;
const VR_TENSION0: u32 = 1000;
const VR_COEF0: u32 = 100;
/// The motion inputs in the order of [`Tracked::inputs`] (that of
/// `mooring_fmu::fmu::variables::MOTION_INPUTS`): surge `x, v, a`, then `y, psi, vy, r, ay,
/// r_dot`.
const INPUTS: [u32; 9] = [VR_X, VR_V, VR_A, VR_Y, VR_PSI, VR_VY, VR_R, VR_AY, VR_R_DOT];
/// The outputs computed by the model (everything but `range_ratio` and the tensions).
const MODEL_OUTPUTS: [u32; 7] = [
    VR_FX,
    VR_A_USED,
    VR_FY,
    VR_FZ,
    VR_MZ,
    VR_AY_USED,
    VR_R_DOT_USED,
];

// ------------------------------------------------------------------------------------------
// The FMU under test

/// An unzipped FMU: its root directory, GUID, the numbers of coefficient parameters and of
/// lines, and the models it runs.
struct Fmu {
    which: Which,
    root: PathBuf,
    guid: String,
    n_coefficients: usize,
    n_lines: usize,
    /// Whether the FMU has an equivalent model (`resources/coefficients.json`).
    has_equivalent: bool,
    _tmp: Option<tempfile::TempDir>,
}

impl Fmu {
    fn resources(&self) -> PathBuf {
        self.root.join("resources")
    }
    fn uri(&self) -> String {
        uri_of(&self.resources())
    }
    /// The two models under test: equivalent and lumped mass, or lumped mass and quasi-static
    /// for an FMU without an equivalent model.
    fn models(&self) -> [i32; 2] {
        if self.has_equivalent {
            [1, 2]
        } else {
            [2, 3]
        }
    }
    /// The memoryless model (equivalent, else quasi-static).
    fn cheap_model(&self) -> i32 {
        if self.has_equivalent {
            1
        } else {
            3
        }
    }
    /// Whether the deterministic scenarios drive sway and yaw too (a spread FMU; the surge
    /// FMU keeps its surge-only scenarios, whose outputs its equivalent mode must give).
    fn three_dof(&self) -> bool {
        self.which == Which::Spread8
    }
    /// `Fx`, and for a 3-DOF FMU also `Fy, Fz, Mz` and every `T_<line>`: what scenarios record.
    fn recorded(&self) -> Vec<u32> {
        let mut v = vec![VR_FX];
        if self.three_dof() {
            v.extend([VR_FY, VR_FZ, VR_MZ]);
            v.extend((0..self.n_lines as u32).map(|i| VR_TENSION0 + i));
        }
        v
    }
    fn label(&self) -> &'static str {
        match self.which {
            Which::Mooring => "Mooring.fmu",
            Which::Memory => "MooringMemory.fmu",
            Which::Spread8 => "Spread8.fmu",
        }
    }
}

fn uri_of(dir: &Path) -> String {
    format!("file://{}", dir.display())
}

fn fmu(which: Which) -> &'static Fmu {
    static MOORING: OnceLock<Fmu> = OnceLock::new();
    static SPREAD8: OnceLock<Fmu> = OnceLock::new();
    let cell = match which {
        Which::Mooring => &MOORING,
        Which::Spread8 => &SPREAD8,
        Which::Memory => unreachable!("the reliability tests run Mooring.fmu and Spread8.fmu"),
    };
    cell.get_or_init(|| {
        let path = which.path().to_path_buf();
        let (root, tmp) = if path.is_dir() {
            (path, None)
        } else {
            let tmp = tempfile::tempdir().unwrap();
            let st = std::process::Command::new("unzip")
                .arg("-q")
                .arg(&path)
                .arg("-d")
                .arg(tmp.path())
                .status()
                .unwrap_or_else(|e| panic!("cannot run unzip for {}: {e}", path.display()));
            assert!(st.success(), "cannot unzip {}", path.display());
            (tmp.path().to_path_buf(), Some(tmp))
        };
        let md = std::fs::read_to_string(root.join("modelDescription.xml")).unwrap();
        let guid = attribute(&md, "guid").expect("no guid in modelDescription.xml");
        let vrs: Vec<u32> = md
            .match_indices("valueReference=\"")
            .filter_map(|(i, m)| {
                let rest = &md[i + m.len()..];
                rest[..rest.find('"')?].parse::<u32>().ok()
            })
            .collect();
        // Coefficients are 100..1000; the line tensions `T_<line>` start at 1000.
        let n_coefficients = vrs
            .iter()
            .filter(|vr| (VR_COEF0..VR_TENSION0).contains(*vr))
            .count();
        let n_lines = vrs.iter().filter(|vr| **vr >= VR_TENSION0).count();
        let has_equivalent = root.join("resources/coefficients.json").is_file();
        Fmu {
            which,
            root,
            guid,
            n_coefficients,
            n_lines,
            has_equivalent,
            _tmp: tmp,
        }
    })
}

fn attribute(xml: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = xml.find(&key)? + key.len();
    Some(xml[i..i + xml[i..].find('"')?].to_string())
}

// ------------------------------------------------------------------------------------------
// A host: logger capture and an RAII instance

struct Inst {
    c: fmi2Component,
    log: Box<Log>,
    /// The FMU (`None` for resources of no [`Fmu`], e.g. hostile or foreign ones).
    fmu: Option<&'static Fmu>,
}

// SAFETY: FMI 2.0 allows an instance to be used from any thread, one call at a time.
unsafe impl Send for Inst {}

impl Drop for Inst {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// `fmi2Instantiate` with a capturing logger; the instance or the log of the refusal.
fn instantiate_at(uri: &str, guid: &str, name: &str) -> Result<Inst, Box<Log>> {
    let log = Box::<Log>::default();
    let cb = callbacks(&log);
    let (n, g, u) = (
        CString::new(name).unwrap(),
        CString::new(guid).unwrap(),
        CString::new(uri).unwrap(),
    );
    let c = unsafe {
        fmi2Instantiate(
            n.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            g.as_ptr(),
            u.as_ptr(),
            &cb,
            0,
            0,
        )
    };
    if c.is_null() {
        Err(log)
    } else {
        Ok(Inst { c, log, fmu: None })
    }
}

fn instantiate(f: &'static Fmu, name: &str) -> Inst {
    let mut inst = instantiate_at(&f.uri(), &f.guid, name).unwrap_or_else(|log| {
        panic!(
            "fmi2Instantiate refused the FMU {}: {:?}",
            f.root.display(),
            log.all()
        )
    });
    inst.fmu = Some(f);
    inst
}

impl Inst {
    fn set_real(&self, vr: &[u32], v: &[f64]) -> u32 {
        assert_eq!(vr.len(), v.len());
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn get_real(&self, vr: &[u32]) -> (u32, Vec<f64>) {
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vr.len()];
        let s = unsafe { fmi2GetReal(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    fn set_integer(&self, vr: &[u32], v: &[i32]) -> u32 {
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn get_integer(&self, vr: &[u32]) -> (u32, Vec<i32>) {
        let mut out = vec![-7; vr.len()];
        let s = unsafe { fmi2GetInteger(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    fn set_boolean(&self, vr: &[u32], v: &[i32]) -> u32 {
        unsafe { fmi2SetBoolean(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn get_boolean(&self, vr: &[u32]) -> (u32, Vec<i32>) {
        let mut out = vec![-7; vr.len()];
        let s = unsafe { fmi2GetBoolean(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    fn setup(&self, start: f64, stop: Option<f64>) -> u32 {
        unsafe {
            fmi2SetupExperiment(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    fn enter_init(&self) -> u32 {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }
    fn exit_init(&self) -> u32 {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }
    fn do_step(&self, t: f64, h: f64) -> u32 {
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn terminate(&self) -> u32 {
        unsafe { fmi2Terminate(self.c) }
    }
    fn reset(&self) -> u32 {
        unsafe { fmi2Reset(self.c) }
    }
    fn get_state(&self, s: &mut fmi2FMUstate) -> u32 {
        unsafe { fmi2GetFMUstate(self.c, s) }
    }
    fn set_state(&self, s: fmi2FMUstate) -> u32 {
        unsafe { fmi2SetFMUstate(self.c, s) }
    }
    fn free_state(&self, s: &mut fmi2FMUstate) -> u32 {
        unsafe { fmi2FreeFMUstate(self.c, s) }
    }
    fn serialize(&self, s: fmi2FMUstate) -> (u32, Vec<u8>) {
        let mut n = 0usize;
        let st = unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut n) };
        if st != OK {
            return (st, vec![]);
        }
        let mut buf = vec![0u8; n];
        let st = unsafe { fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr() as *mut c_char, n) };
        (st, buf)
    }
    fn deserialize(&self, bytes: &[u8], s: &mut fmi2FMUstate) -> u32 {
        unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const c_char, bytes.len(), s) }
    }

    /// Model, setup, initialization at `x0`: the instance in stepComplete.
    fn start(&self, model: i32, x0: f64) {
        assert_eq!(
            self.set_integer(&[VR_MODEL], &[model]),
            OK,
            "{:?}",
            self.log.all()
        );
        assert_eq!(self.setup(0.0, None), OK, "{:?}", self.log.all());
        assert_eq!(self.enter_init(), OK, "{:?}", self.log.all());
        assert_eq!(self.set_real(&[VR_X, VR_V, VR_A], &[x0, 0.0, 0.0]), OK);
        assert_eq!(self.exit_init(), OK, "{:?}", self.log.all());
    }
}

/// A deterministic run: model `model`, `n` steps of 0.05 s under a surge of 2 m amplitude (for
/// a 3-DOF FMU also a sway of 1.5 m and a yaw of 0.02 rad), with a state saved at step n/3,
/// restored at 2n/3 and the remaining steps run again; the bits of every recorded output
/// ([`Fmu::recorded`]).
fn scenario(inst: &Inst, model: i32, n: usize) -> Vec<u64> {
    let f = inst.fmu.expect("an instance of an FMU under test");
    let h = 0.05;
    let w = 2.0 * std::f64::consts::PI / 10.0;
    let sway_yaw = if f.three_dof() { [1.5, 0.02] } else { [0.0; 2] };
    let kin = |t: f64| {
        let (s, c) = (w * t).sin_cos();
        let (s2, c2) = (0.7 * w * t).sin_cos();
        let w2 = 0.7 * w;
        let [ay, ap] = sway_yaw;
        [
            2.0 * s,
            2.0 * w * c,
            -2.0 * w * w * s,
            ay * s2,
            ap * s2,
            ay * w2 * c2,
            ap * w2 * c2,
            -ay * w2 * w2 * s2,
            -ap * w2 * w2 * s2,
        ]
    };
    let recorded = f.recorded();
    inst.start(model, 0.0);
    let mut out = Vec::new();
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    let mut saved_k = 0;
    let mut k = 0;
    let mut restored = false;
    while k < n {
        let t = k as f64 * h;
        assert_eq!(inst.set_real(&INPUTS, &kin(t)), OK, "{:?}", inst.log.all());
        let (s, v) = inst.get_real(&recorded);
        assert_eq!(s, OK, "{:?}", inst.log.all());
        out.extend(v.iter().map(|q| q.to_bits()));
        if k == n / 3 && saved.is_null() {
            assert_eq!(inst.get_state(&mut saved), OK);
            saved_k = k;
        }
        assert_eq!(inst.do_step(t, h), OK, "step {k}: {:?}", inst.log.all());
        k += 1;
        if k == 2 * n / 3 && !restored {
            assert_eq!(inst.set_state(saved), OK);
            restored = true;
            k = saved_k;
        }
    }
    assert_eq!(inst.free_state(&mut saved), OK);
    out
}

// ------------------------------------------------------------------------------------------
// The oracle: FMI 2.0 co-simulation state machine (FMI 2.0.x, section 4.2.4)

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}
use Mode::*;

/// Modes in which the standard allows each group of functions.
const GET: &[Mode] = &[Init, StepComplete, StepFailed, Terminated, Error];
const SET_INPUT: &[Mode] = &[Instantiated, Init, StepComplete];
const SET_FIXED: &[Mode] = &[Instantiated, Init];
const STATE: &[Mode] = &[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];

#[derive(Clone, Debug)]
enum Call {
    /// Reset (unless fresh), `model`, setup, initialization at the pose `(x0, y0, psi0)`.
    Lifecycle {
        model: i32,
        x0: f64,
        y0: f64,
        psi0: f64,
    },
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetReal(Vec<(u32, f64)>),
    GetReal(Vec<u32>),
    SetInteger(Vec<(u32, i32)>),
    GetInteger(Vec<u32>),
    SetBoolean(Vec<(u32, bool)>),
    GetBoolean(Vec<u32>),
    /// A getter or setter with `nvr = 1` and a null array (`which` selects the function).
    NullArray(u8),
    DoStep {
        off: f64,
        h: f64,
    },
    GetState(usize),
    SetState(usize),
    FreeState(usize),
    RoundTrip(usize),
    Corrupt {
        idx: usize,
        pos: usize,
        xor: u8,
    },
    Truncate {
        idx: usize,
        keep: usize,
    },
    RandomBytes(Vec<u8>),
    /// Deserialize a state of another instance of this FMU, of model `Fmu::models()[i]`.
    Donor(usize),
    /// Deserialize a state of another FMU (other resources): must be refused.
    ForeignFmu,
    GetStatus,
    GetLastTime,
    DebugLogging(bool),
}

#[derive(Clone, Copy, Debug)]
struct Tracked {
    mode: Mode,
    time: f64,
    kind: i32,
    /// The motion inputs, in the order of [`INPUTS`].
    inputs: [f64; 9],
    /// `use_acceleration_input`: when false the FMU estimates the accelerations and ignores
    /// the inputs `a, ay, r_dot`.
    use_acc: bool,
    /// Any input or coefficient set beyond what the models are meant for (|value| > 1e4):
    /// the model may then refuse (fmi2Error), but never return a non-finite value.
    extreme: bool,
}

impl Tracked {
    /// A fresh instance of `f`: its default model is the equivalent one when it has one, else
    /// lumped mass.
    fn fresh(f: &Fmu) -> Tracked {
        Tracked {
            mode: Instantiated,
            time: 0.0,
            kind: if f.has_equivalent { 1 } else { 2 },
            inputs: [0.0; 9],
            use_acc: true,
            extreme: false,
        }
    }
}

struct Runner<'a> {
    inst: &'a Inst,
    fmu: &'static Fmu,
    /// The model the property test started on (for the statistics).
    model: i32,
    t: Tracked,
    states: Vec<(fmi2FMUstate, Tracked)>,
    /// Allowed step sizes are bounded for the lumped model (its cost is proportional).
    trace: Vec<String>,
}

/// Serialized states of donors: one of each model of [`Fmu::models`], and one of another FMU.
struct Donors {
    models: [(Vec<u8>, Tracked); 2],
    foreign: Vec<u8>,
}

fn donors(f: &'static Fmu) -> &'static Donors {
    static MOORING: OnceLock<Donors> = OnceLock::new();
    static SPREAD8: OnceLock<Donors> = OnceLock::new();
    let cell = if f.which == Which::Spread8 {
        &SPREAD8
    } else {
        &MOORING
    };
    cell.get_or_init(|| {
        let take = |inst: &Inst, model: i32| {
            inst.start(model, 0.5);
            assert_eq!(inst.set_real(&[VR_V], &[0.2]), OK);
            assert_eq!(inst.do_step(0.0, 0.1), OK);
            let mut s = std::ptr::null_mut();
            assert_eq!(inst.get_state(&mut s), OK);
            let (st, bytes) = inst.serialize(s);
            assert_eq!(st, OK);
            inst.free_state(&mut s);
            let mut inputs = [0.0; 9];
            inputs[0] = 0.5;
            inputs[1] = 0.2;
            let t = Tracked {
                mode: StepComplete,
                time: 0.1,
                kind: model,
                inputs,
                use_acc: true,
                extreme: false,
            };
            (bytes, t)
        };
        let [m1, m2] = f.models();
        let models = [
            take(&instantiate(f, "donor1"), m1),
            take(&instantiate(f, "donor2"), m2),
        ];
        let other = other_fmu(f);
        let mut inst = instantiate_at(&uri_of(other.path()), &other_guid(other.path()), "foreign")
            .unwrap_or_else(|l| panic!("the other FMU is refused: {:?}", l.all()));
        inst.fmu = Some(f); // the same variables
        let foreign = take(&inst, m1).0;
        Donors { models, foreign }
    })
}

/// Resources of another FMU: the same files with another system description (another
/// fingerprint).
fn other_fmu(f: &'static Fmu) -> &'static tempfile::TempDir {
    static MOORING: OnceLock<tempfile::TempDir> = OnceLock::new();
    static SPREAD8: OnceLock<tempfile::TempDir> = OnceLock::new();
    let cell = if f.which == Which::Spread8 {
        &SPREAD8
    } else {
        &MOORING
    };
    cell.get_or_init(|| {
        let d = tempfile::tempdir().unwrap();
        let src = f.resources();
        copy_dir(&src, d.path());
        // The coefficient file (when there is one) embeds the system: change the description
        // in both.
        for (file, pointer) in [
            ("system.json", "/description"),
            ("coefficients.json", "/system/description"),
        ] {
            let p = d.path().join(file);
            if !p.exists() {
                continue;
            }
            let mut v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(&p).unwrap()).unwrap();
            *v.pointer_mut(pointer).unwrap() = serde_json::Value::String("another FMU".into());
            std::fs::write(&p, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
        }
        d
    })
}

/// The GUID of resources in `dir` (no `coefficients.json`: no equivalent model).
fn other_guid(dir: &Path) -> String {
    let s = std::fs::read(dir.join("system.json")).unwrap();
    let c = std::fs::read(dir.join("coefficients.json")).unwrap_or_default();
    mooring_fmu::fmu::resources::guid(&s, &c)
}

fn copy_dir(src: &Path, dst: &Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap() {
        let e = e.unwrap();
        let to = dst.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy_dir(&e.path(), &to);
        } else {
            std::fs::copy(e.path(), to).unwrap();
        }
    }
}

fn finite_all(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The index in [`INPUTS`] of a motion input.
fn input_index(vr: u32) -> Option<usize> {
    INPUTS.iter().position(|r| *r == vr)
}

/// Whether `vr` is an output the model computes (it may refuse): the loads, the accelerations
/// used and the tensions.
fn model_output(vr: u32) -> bool {
    MODEL_OUTPUTS.contains(&vr) || vr >= VR_TENSION0
}

impl<'a> Runner<'a> {
    fn real_settable(&self, vr: u32) -> bool {
        input_index(vr).is_some()
            || (vr >= VR_COEF0 && ((vr - VR_COEF0) as usize) < self.fmu.n_coefficients)
    }
    fn real_gettable(&self, vr: u32) -> bool {
        self.real_settable(vr)
            || MODEL_OUTPUTS.contains(&vr)
            || vr == VR_RANGE_RATIO
            || (vr >= VR_TENSION0 && ((vr - VR_TENSION0) as usize) < self.fmu.n_lines)
    }
    /// The motion may be beyond the reach of the lumped-mass lines (initialization may then
    /// be refused): any input above 20 in magnitude (m, m/s, m/s2, rad/s, rad/s2), or more
    /// than 0.05 rad of yaw.
    fn far_pose(&self) -> bool {
        let u = &self.t.inputs;
        u.iter().any(|q| q.abs() > 20.0) || u[4].abs() > 0.05
    }
    /// The spread's equivalent model (a 3-DOF FMU, model 1) at a far pose: its line models'
    /// static tables cover the identified offsets, so it may refuse any load with a reason.
    fn spread_far(&self) -> bool {
        self.t.kind == 1 && self.fmu.three_dof() && self.far_pose()
    }
    /// The last call was refused, since `log_before`, for a reason of the FMU's validity
    /// domain (docs/fmu.md, "Validity"): a fairlead beyond its line's reach, the equivalent
    /// model beyond the multiple of its identified range it is extrapolated to, or a load
    /// beyond the lines' capacity. Such a refusal is acceptable wherever the oracle cannot
    /// tell the domain's edge itself (the spread's per-line ranges, the end of a step).
    fn validity_refusal(&self, log_before: usize) -> bool {
        self.inst.log.errors_since(log_before).iter().any(|m| {
            m.contains("outside every model's validity")
                || m.contains("up to which the equivalent model is extrapolated")
                || m.contains("can apply within the strain limit")
        })
    }

    /// Check a status against the acceptable ones, the log, and move the oracle on.
    fn check(&mut self, what: &str, got: u32, accept: &[u32], log_before: usize) -> u32 {
        self.trace
            .push(format!("{what} -> {got} (mode {:?})", self.t.mode));
        record(self.fmu, self.model, what, got);
        assert_ne!(
            got,
            FATAL,
            "{what}: fmi2Fatal (a caught panic?)\n{}",
            self.dump()
        );
        assert!(
            accept.contains(&got),
            "{what}: status {got}, acceptable {accept:?} in mode {:?}\n{}",
            self.t.mode,
            self.dump()
        );
        if got == ERROR {
            assert!(
                !self.inst.log.errors_since(log_before).is_empty(),
                "{what}: fmi2Error without a logged reason\n{}",
                self.dump()
            );
            self.t.mode = Error;
        }
        got
    }

    fn dump(&self) -> String {
        let log = self.inst.log.all();
        let tail = &log[log.len().saturating_sub(8)..];
        format!(
            "calls:\n  {}\nlast log messages:\n  {}",
            self.trace.join("\n  "),
            tail.join("\n  ")
        )
    }

    /// `OK` when `mode` allows the call, `ERROR` otherwise.
    fn allowed(&self, modes: &[Mode]) -> bool {
        modes.contains(&self.t.mode)
    }

    fn run(&mut self, call: &Call) {
        let inst = self.inst;
        let n0 = inst.log.len();
        match call {
            Call::Lifecycle {
                model,
                x0,
                y0,
                psi0,
            } => {
                if self.t.mode != Instantiated {
                    let s = inst.reset();
                    self.check("fmi2Reset", s, &[OK], n0);
                    self.t = Tracked::fresh(self.fmu);
                }
                for c in [
                    Call::SetInteger(vec![(VR_MODEL, *model)]),
                    Call::Setup {
                        start: 0.0,
                        stop: None,
                    },
                    Call::EnterInit,
                    Call::SetReal(vec![(VR_X, *x0), (VR_Y, *y0), (VR_PSI, *psi0)]),
                    Call::ExitInit,
                ] {
                    self.run(&c);
                }
            }
            Call::Setup { start, stop } => {
                let s = inst.setup(*start, *stop);
                let valid = start.is_finite() && stop.is_none_or(|e| e.is_finite() && e >= *start);
                let accept: &[u32] = if !self.allowed(&[Instantiated]) || !valid {
                    &[ERROR]
                } else {
                    &[OK]
                };
                if self.check("fmi2SetupExperiment", s, accept, n0) == OK {
                    self.t.time = *start;
                }
            }
            Call::EnterInit => {
                let s = inst.enter_init();
                let accept: &[u32] = if self.allowed(&[Instantiated]) {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check("fmi2EnterInitializationMode", s, accept, n0) == OK {
                    self.t.mode = Init;
                }
            }
            Call::ExitInit => {
                let s = inst.exit_init();
                // y, psi, vy, r, and ay, r_dot when the FMU uses the acceleration inputs.
                let used = if self.t.use_acc { 9 } else { 7 };
                let sway_yaw = self.t.inputs[3..used].iter().any(|u| *u != 0.0);
                let accept: &[u32] = if !self.allowed(&[Init]) {
                    &[ERROR]
                } else if self.t.kind == 1
                    && (!self.fmu.has_equivalent || (sway_yaw && !self.fmu.three_dof()))
                {
                    // No equivalent model, or sway/yaw for the surge-only one: refused.
                    &[ERROR]
                } else if self.t.extreme
                    || (self.t.kind >= 2 && self.far_pose())
                    || self.spread_far()
                {
                    // The lumped-mass lines may not reach: refused with a reason.
                    &[OK, ERROR]
                } else {
                    &[OK]
                };
                if self.check("fmi2ExitInitializationMode", s, accept, n0) == OK {
                    self.t.mode = StepComplete;
                }
            }
            Call::Terminate => {
                let s = inst.terminate();
                let accept: &[u32] = if self.allowed(&[StepComplete, StepFailed]) {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check("fmi2Terminate", s, accept, n0) == OK {
                    self.t.mode = Terminated;
                }
            }
            Call::Reset => {
                let s = inst.reset();
                self.check("fmi2Reset", s, &[OK], n0);
                self.t = Tracked::fresh(self.fmu);
            }
            Call::SetReal(pairs) => {
                let (vr, v): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
                let s = inst.set_real(&vr, &v);
                let valid = vr.iter().all(|r| self.real_settable(*r));
                let finite = finite_all(&v);
                // The surge-only equivalent model refuses sway and yaw once it is fixed (the
                // spread's equivalent model of a 3-DOF FMU takes them).
                let fixed = !matches!(self.t.mode, Instantiated | Init);
                let sway_yaw = vr
                    .iter()
                    .zip(&v)
                    .any(|(r, x)| input_index(*r).is_some_and(|k| k >= 3) && *x != 0.0);
                let accept: &[u32] = if !self.allowed(SET_INPUT)
                    || !valid
                    || !finite // bad input: fmi2Error
                    || (self.t.kind == 1 && fixed && sway_yaw && !self.fmu.three_dof())
                {
                    &[ERROR]
                } else {
                    &[OK]
                };
                let what = format!("fmi2SetReal({vr:?}, {v:?})");
                if self.check(&what, s, accept, n0) == OK {
                    for (r, x) in vr.iter().zip(&v) {
                        if let Some(k) = input_index(*r) {
                            self.t.inputs[k] = *x;
                        }
                        if !x.is_finite() || x.abs() > 1e4 {
                            self.t.extreme = true;
                        }
                    }
                }
            }
            Call::GetReal(vr) => {
                let (s, out) = inst.get_real(vr);
                let valid = vr.iter().all(|r| self.real_gettable(*r));
                let computed = vr.iter().any(|r| model_output(*r));
                // In the equivalent mode `Fz` and the tensions are the quasi-static values at
                // the pose, refused where the catenary cannot reach it.
                let quasi_static = vr.iter().any(|r| *r == VR_FZ || *r >= VR_TENSION0);
                let accept: &[u32] = if !self.allowed(GET) || !valid {
                    &[ERROR]
                } else if computed
                    && (self.t.extreme
                        || self.t.mode != StepComplete
                        || self.t.kind >= 2
                        || (quasi_static && self.far_pose())
                        || self.spread_far()
                        || self.validity_refusal(n0))
                {
                    // The model may refuse: outside its range, diverged, in error.
                    &[OK, ERROR]
                } else {
                    &[OK]
                };
                let what = format!("fmi2GetReal({vr:?}) = {out:?}");
                if self.check(&what, s, accept, n0) == OK {
                    for (r, x) in vr.iter().zip(&out) {
                        if model_output(*r) || *r == VR_RANGE_RATIO {
                            assert!(
                                x.is_finite(),
                                "{what}: non-finite output with fmi2OK\n{}",
                                self.dump()
                            );
                        }
                        if let Some(k) = input_index(*r) {
                            let want = self.t.inputs[k];
                            assert!(
                                x.to_bits() == want.to_bits() || (x.is_nan() && want.is_nan()),
                                "{what}: input {r} reads back {x}, was set to {want}\n{}",
                                self.dump()
                            );
                        }
                    }
                }
            }
            Call::SetInteger(pairs) => {
                let (vr, v): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                let s = inst.set_integer(&vr, &v);
                let valid = pairs
                    .iter()
                    .all(|(r, x)| *r == VR_MODEL && (1..=3).contains(x));
                let accept: &[u32] = if self.allowed(SET_FIXED) && valid {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check(&format!("fmi2SetInteger({pairs:?})"), s, accept, n0) == OK {
                    if let Some(k) = v.last() {
                        self.t.kind = *k;
                    }
                }
            }
            Call::GetInteger(vr) => {
                let (s, out) = inst.get_integer(vr);
                let valid = vr.iter().all(|r| *r == VR_MODEL);
                let accept: &[u32] = if self.allowed(GET) && valid {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check(&format!("fmi2GetInteger({vr:?})"), s, accept, n0) == OK {
                    assert!(
                        out.iter().all(|k| *k == self.t.kind),
                        "model reads {out:?}, is {}\n{}",
                        self.t.kind,
                        self.dump()
                    );
                }
            }
            Call::SetBoolean(pairs) => {
                let (vr, v): (Vec<u32>, Vec<i32>) =
                    pairs.iter().map(|(r, b)| (*r, *b as i32)).unzip();
                let s = inst.set_boolean(&vr, &v);
                let valid = vr.iter().all(|r| *r == VR_USE_ACC);
                let accept: &[u32] = if self.allowed(SET_FIXED) && valid {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check(&format!("fmi2SetBoolean({pairs:?})"), s, accept, n0) == OK {
                    for (r, b) in pairs {
                        if *r == VR_USE_ACC {
                            self.t.use_acc = *b;
                        }
                    }
                }
            }
            Call::GetBoolean(vr) => {
                let (s, out) = inst.get_boolean(vr);
                let valid = vr.iter().all(|r| *r == VR_USE_ACC);
                let accept: &[u32] = if self.allowed(GET) && valid {
                    &[OK]
                } else {
                    &[ERROR]
                };
                if self.check(&format!("fmi2GetBoolean({vr:?})"), s, accept, n0) == OK {
                    assert!(out.iter().all(|b| *b == 0 || *b == 1), "booleans {out:?}");
                }
            }
            Call::NullArray(which) => {
                let vr = [VR_X];
                let s = unsafe {
                    match which % 4 {
                        0 => fmi2SetReal(inst.c, vr.as_ptr(), 1, std::ptr::null()),
                        1 => fmi2GetReal(inst.c, vr.as_ptr(), 1, std::ptr::null_mut()),
                        2 => fmi2SetReal(inst.c, std::ptr::null(), 1, [1.0].as_ptr()),
                        _ => fmi2GetInteger(inst.c, std::ptr::null(), 1, [0].as_mut_ptr()),
                    }
                };
                self.check(&format!("null array {which}"), s, &[ERROR], n0);
            }
            Call::DoStep { off, h } => {
                // The lumped-mass model integrates with a stable sub-step of about 10 ms, at a
                // cost proportional to h: long steps are tested apart, with a time limit
                // (huge_step_lumped_mass_bounded_time).
                let h = &if self.t.kind == 2 && h.is_finite() && *h > 2.0 && *h < 1e12 {
                    2.0
                } else {
                    *h
                };
                let t = self.t.time + off;
                let s = inst.do_step(t, *h);
                // The communication point must be the FMU's time; a rounding difference
                // (here up to 1e-6 relative) may be tolerated.
                let scale = self.t.time.abs().max(1.0);
                let time_exact = t == self.t.time;
                let time_close = t.is_finite() && (t - self.t.time).abs() <= 1e-6 * scale;
                let h_ok = h.is_finite() && *h > 0.0;
                // Where the step takes the vessel (constant acceleration in each degree of
                // freedom: x, v, a; y, vy, ay; psi, r, r_dot).
                let u = &self.t.inputs;
                let far = [(0, 1, 2), (3, 5, 7), (4, 6, 8)].iter().any(|&(p, v, a)| {
                    let end = [u[p] + h * (u[v] + 0.5 * h * u[a]), u[v] + h * u[a]];
                    end.iter().any(|e| e.is_nan() || e.abs() > 1e4)
                });
                let accept: &[u32] = if !self.allowed(&[StepComplete]) {
                    &[ERROR]
                } else if !h_ok || !time_close {
                    &[ERROR, DISCARD]
                } else if !time_exact
                    || self.t.kind >= 2
                    || self.t.extreme
                    || far
                    || self.spread_far()
                    || self.validity_refusal(n0)
                {
                    // A rounding difference of the time may be tolerated; a divergence of the
                    // cable model, or a step far out of range, is refused.
                    &[OK, ERROR, DISCARD]
                } else {
                    &[OK]
                };
                let what = format!("fmi2DoStep(t = {t}, h = {h})");
                match self.check(&what, s, accept, n0) {
                    OK => {
                        self.t.time = t + h;
                        // Until the next input, the FMU holds the fairlead where the step
                        // left it: far away after a long step, where the model may refuse.
                        if far {
                            self.t.extreme = true;
                        }
                    }
                    DISCARD => {
                        assert!(
                            self.inst.log.len() > n0,
                            "{what}: fmi2Discard without a reason"
                        );
                        self.t.mode = StepFailed;
                    }
                    _ => {}
                }
            }
            Call::GetState(i) => {
                let s = if let Some((p, _)) = self.states.get_mut(*i) {
                    let st = inst.get_state(p);
                    let t = self.t;
                    let st = self.check("fmi2GetFMUstate (overwrite)", st, &[OK], n0);
                    if st == OK {
                        self.states[*i].1 = t;
                    }
                    return;
                } else {
                    let mut p = std::ptr::null_mut();
                    let st = inst.get_state(&mut p);
                    (st, p)
                };
                let accept: &[u32] = if self.allowed(STATE) { &[OK] } else { &[ERROR] };
                if self.check("fmi2GetFMUstate", s.0, accept, n0) == OK {
                    assert!(!s.1.is_null());
                    self.states.push((s.1, self.t));
                }
            }
            Call::SetState(i) => {
                let Some((p, saved)) = self.states.get(*i).copied() else {
                    return;
                };
                let s = inst.set_state(p);
                let accept: &[u32] = if self.allowed(STATE) { &[OK] } else { &[ERROR] };
                if self.check("fmi2SetFMUstate", s, accept, n0) == OK {
                    self.t = saved;
                }
            }
            Call::FreeState(i) => {
                if *i >= self.states.len() {
                    return;
                }
                let (mut p, _) = self.states.remove(*i);
                let s = inst.free_state(&mut p);
                self.check("fmi2FreeFMUstate", s, &[OK], n0);
                assert!(p.is_null(), "fmi2FreeFMUstate must set *FMUstate to NULL");
            }
            Call::RoundTrip(i) => {
                let Some((p, saved)) = self.states.get(*i).copied() else {
                    return;
                };
                let (s, bytes) = inst.serialize(p);
                let accept: &[u32] = if self.allowed(STATE) { &[OK] } else { &[ERROR] };
                if self.check("fmi2SerializeFMUstate", s, accept, n0) != OK {
                    return;
                }
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(&bytes, &mut q);
                if self.check("fmi2DeSerializeFMUstate", s, &[OK], n0) == OK {
                    self.states.push((q, saved));
                }
            }
            Call::Corrupt { idx, pos, xor } => {
                let Some((p, _)) = self.states.get(*idx).copied() else {
                    return;
                };
                if !self.allowed(STATE) {
                    return;
                }
                let (s, mut bytes) = inst.serialize(p);
                self.check("fmi2SerializeFMUstate", s, &[OK], n0);
                let k = pos % bytes.len();
                bytes[k] ^= xor;
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(&bytes, &mut q);
                self.check(
                    &format!("fmi2DeSerializeFMUstate(byte {k} ^= {xor:#x})"),
                    s,
                    &[ERROR],
                    n0,
                );
                assert!(q.is_null(), "a refused state must not be allocated");
            }
            Call::Truncate { idx, keep } => {
                let Some((p, _)) = self.states.get(*idx).copied() else {
                    return;
                };
                if !self.allowed(STATE) {
                    return;
                }
                let (s, mut bytes) = inst.serialize(p);
                self.check("fmi2SerializeFMUstate", s, &[OK], n0);
                let keep = keep % bytes.len();
                bytes.truncate(keep);
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(&bytes, &mut q);
                self.check(
                    &format!("fmi2DeSerializeFMUstate({keep} bytes)"),
                    s,
                    &[ERROR],
                    n0,
                );
                assert!(q.is_null());
            }
            Call::RandomBytes(bytes) => {
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(bytes, &mut q);
                self.check(
                    &format!("fmi2DeSerializeFMUstate(random {} bytes)", bytes.len()),
                    s,
                    &[ERROR],
                    n0,
                );
                assert!(q.is_null());
            }
            Call::Donor(i) => {
                let d = donors(self.fmu);
                let (bytes, saved) = &d.models[*i];
                let model = saved.kind;
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(bytes, &mut q);
                let accept: &[u32] = if self.allowed(STATE) { &[OK] } else { &[ERROR] };
                if self.check(
                    &format!("fmi2DeSerializeFMUstate(donor model {model})"),
                    s,
                    accept,
                    n0,
                ) == OK
                {
                    self.states.push((q, *saved));
                }
            }
            Call::ForeignFmu => {
                let mut q = std::ptr::null_mut();
                let s = inst.deserialize(&donors(self.fmu).foreign, &mut q);
                self.check("fmi2DeSerializeFMUstate(another FMU)", s, &[ERROR], n0);
                assert!(q.is_null());
            }
            Call::GetStatus => {
                let mut v = 99u32;
                let s = unsafe { fmi2GetStatus(inst.c, fmi2StatusKind_fmi2DoStepStatus, &mut v) };
                let accept: &[u32] = match self.t.mode {
                    StepComplete | StepFailed => &[OK],
                    Terminated => &[OK, ERROR],
                    _ => &[ERROR],
                };
                if self.check("fmi2GetStatus", s, accept, n0) == OK {
                    assert!(v <= FATAL, "fmi2GetStatus value {v}");
                }
            }
            Call::GetLastTime => {
                let mut v = f64::NAN;
                let s = unsafe {
                    fmi2GetRealStatus(inst.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
                };
                let accept: &[u32] = match self.t.mode {
                    StepComplete | StepFailed => &[OK],
                    Terminated => &[OK, ERROR],
                    _ => &[ERROR],
                };
                if self.check("fmi2GetRealStatus(LastSuccessfulTime)", s, accept, n0) == OK
                    && self.t.mode == StepComplete
                {
                    assert_eq!(
                        v.to_bits(),
                        self.t.time.to_bits(),
                        "last successful time\n{}",
                        self.dump()
                    );
                }
            }
            Call::DebugLogging(on) => {
                let s = unsafe { fmi2SetDebugLogging(inst.c, *on as i32, 0, std::ptr::null()) };
                self.check("fmi2SetDebugLogging", s, &[OK], n0);
            }
        }
    }

    fn free_states(&mut self) {
        for (mut p, _) in self.states.drain(..) {
            let s = unsafe { fmi2FreeFMUstate(self.inst.c, &mut p) };
            assert_eq!(s, OK);
        }
    }
}

/// The recorded outputs' bits of a fresh instance of `model` over a short clean run.
fn reference_run(f: &'static Fmu, model: i32) -> Vec<u64> {
    scenario(&instantiate(f, "ref"), model, 12)
}

fn run_sequence(f: &'static Fmu, model: i32, calls: &[Call], reference: &[u64]) {
    let inst = instantiate(f, "proptest");
    let mut r = Runner {
        inst: &inst,
        fmu: f,
        model,
        t: Tracked::fresh(f),
        states: vec![],
        trace: vec![],
    };
    for c in calls {
        r.run(c);
    }
    // The instance is still usable: fmi2Reset gives it back as new.
    let n0 = inst.log.len();
    let s = inst.reset();
    r.check("final fmi2Reset", s, &[OK], n0);
    r.free_states();
    let again = scenario(&inst, model, 12);
    assert_eq!(
        again,
        reference,
        "after fmi2Reset the outputs differ from a fresh instance\n{}",
        r.dump()
    );
}

// ------------------------------------------------------------------------------------------
// Strategies

fn real_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        40 => -5.0..5.0f64,
        10 => -100.0..100.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(5e-324),
        1 => Just(500.0),
        1 => any::<f64>(),
    ]
}

/// A value for input `vr`: [`real_value`], scaled down by 100 for the yaw inputs (rad,
/// rad/s, rad/s2: 5 rad of yaw is far beyond any mooring's reach).
fn input_value(vr: u32) -> BoxedStrategy<f64> {
    if [VR_PSI, VR_R, VR_R_DOT].contains(&vr) {
        real_value().prop_map(|v| v / 100.0).boxed()
    } else {
        real_value().boxed()
    }
}

/// Mostly valid Real value references (the surge inputs and outputs 0..5, the sway/yaw inputs
/// and outputs 12..22, coefficients, tensions), sometimes another type's, one past the
/// coefficients or the tensions, or any number.
fn value_reference(n_coef: u32, n_lines: u32) -> BoxedStrategy<u32> {
    let mut choices: Vec<(u32, BoxedStrategy<u32>)> = vec![
        (30, (0u32..=5).boxed()),
        (20, (VR_Y..=VR_R_DOT_USED).boxed()),
        (1, Just(VR_MODEL).boxed()),
        (1, Just(VR_USE_ACC).boxed()),
        (1, Just(VR_COEF0 + n_coef).boxed()),
        (1, Just(VR_TENSION0 + n_lines).boxed()),
        (1, any::<u32>().boxed()),
    ];
    if n_coef > 0 {
        choices.push((10, (VR_COEF0..VR_COEF0 + n_coef).boxed()));
    }
    if n_lines > 0 {
        choices.push((5, (VR_TENSION0..VR_TENSION0 + n_lines).boxed()));
    }
    proptest::strategy::Union::new_weighted(choices).boxed()
}

fn step_size(model: i32) -> BoxedStrategy<f64> {
    let common = prop_oneof![
        10 => 0.001..0.5f64,
        1 => Just(0.0),
        1 => Just(-0.1),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(5e-324),
    ];
    if model == 1 {
        prop_oneof![8 => common, 1 => 1.0..1e6f64].boxed()
    } else {
        // The lumped-mass model integrates with a stable sub-step of about a millisecond:
        // long steps are tested apart (huge_step_*), with a time limit.
        prop_oneof![8 => common, 1 => 0.5..2.0f64].boxed()
    }
}

/// The initial pose of a lifecycle: `x0` in [-5, 5] m, and for a 3-DOF FMU `y0` in [-5, 5] m
/// and `psi0` in [-0.02, 0.02] rad (0 for the surge FMU, whose equivalent model is surge-only).
fn initial_pose(f: &'static Fmu) -> impl Strategy<Value = (f64, f64, f64)> {
    let (y, p) = if f.three_dof() {
        (5.0, 0.02)
    } else {
        (0.0, 0.0)
    };
    (-5.0..5.0f64, -1.0..=1.0f64, -1.0..=1.0f64).prop_map(move |(x, b, c)| (x, y * b, p * c))
}

fn lifecycle(f: &'static Fmu, model: i32) -> impl Strategy<Value = Call> {
    let [m1, m2] = f.models();
    let other = if model == m1 { m2 } else { m1 };
    (
        prop_oneof![3 => Just(model), 1 => Just(other)],
        initial_pose(f),
    )
        .prop_map(|(model, (x0, y0, psi0))| Call::Lifecycle {
            model,
            x0,
            y0,
            psi0,
        })
}

fn call(f: &'static Fmu, model: i32) -> impl Strategy<Value = Call> {
    let (n, l) = (f.n_coefficients as u32, f.n_lines as u32);
    let vrs = move || prop::collection::vec(value_reference(n, l), 0..4);
    let set_pair = move || {
        prop_oneof![20 => 0u32..=2, 10 => VR_Y..=VR_R_DOT, 1 => value_reference(n, l)]
            .prop_flat_map(|vr| (Just(vr), input_value(vr)))
    };
    let mut loads = vec![VR_FX, VR_FY, VR_FZ, VR_MZ];
    loads.extend((0..l).map(|i| VR_TENSION0 + i));
    prop_oneof![
        6 => lifecycle(f, model),
        1 => (prop_oneof![4 => Just(0.0), 1 => real_value()], prop::option::of(real_value()))
            .prop_map(|(start, stop)| Call::Setup { start, stop }),
        1 => Just(Call::EnterInit),
        1 => Just(Call::ExitInit),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        8 => prop::collection::vec(set_pair(), 0..4).prop_map(Call::SetReal),
        6 => vrs().prop_map(Call::GetReal),
        6 => prop_oneof![
            Just(vec![VR_FX]),
            Just(vec![VR_FX, VR_A_USED, VR_X]),
            Just(loads),
            Just(vec![VR_AY_USED, VR_R_DOT_USED, VR_Y, VR_PSI, VR_R]),
        ].prop_map(Call::GetReal),
        1 => prop::collection::vec((prop_oneof![Just(VR_MODEL), value_reference(n, l)], -1..4i32), 0..3)
            .prop_map(Call::SetInteger),
        1 => vrs().prop_map(Call::GetInteger),
        1 => prop::collection::vec((prop_oneof![Just(VR_USE_ACC), value_reference(n, l)], any::<bool>()), 0..3)
            .prop_map(Call::SetBoolean),
        1 => vrs().prop_map(Call::GetBoolean),
        1 => any::<u8>().prop_map(Call::NullArray),
        10 => (prop_oneof![20 => Just(0.0), 1 => real_value()], step_size(model))
            .prop_map(|(off, h)| Call::DoStep { off, h }),
        2 => (0usize..4).prop_map(Call::GetState),
        2 => (0usize..4).prop_map(Call::SetState),
        1 => (0usize..4).prop_map(Call::FreeState),
        1 => (0usize..4).prop_map(Call::RoundTrip),
        1 => (0usize..4, any::<usize>(), 1u8..=255).prop_map(|(idx, pos, xor)| Call::Corrupt { idx, pos, xor }),
        1 => (0usize..4, any::<usize>()).prop_map(|(idx, keep)| Call::Truncate { idx, keep }),
        1 => prop::collection::vec(any::<u8>(), 0..300).prop_map(Call::RandomBytes),
        1 => (0usize..2).prop_map(Call::Donor),
        1 => Just(Call::ForeignFmu),
        1 => Just(Call::GetStatus),
        1 => Just(Call::GetLastTime),
        1 => any::<bool>().prop_map(Call::DebugLogging),
    ]
}

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn config(n: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases(n),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Calls made by the property tests, by FMU, model, function and status (OK, Warning,
/// Discard, Error).
type Stats = std::collections::BTreeMap<(&'static str, i32, String), [u64; 4]>;
static STATS: Mutex<Stats> = Mutex::new(std::collections::BTreeMap::new());

fn record(f: &Fmu, model: i32, what: &str, status: u32) {
    let name = what.split(['(', ' ']).next().unwrap_or(what).to_string();
    if let Some(c) = STATS
        .lock()
        .unwrap()
        .entry((f.label(), model, name))
        .or_default()
        .get_mut(status as usize)
    {
        *c += 1;
    }
}

fn run_proptest(which: Which, model: i32, default_cases: u32, max_len: usize) {
    let f = fmu(which);
    let n = cases(default_cases);
    let mut runner = proptest::test_runner::TestRunner::new(config(n));
    let t = Instant::now();
    let reference = reference_run(f, model);
    // Most sequences start with a clean initialization, so that they go deep.
    let start = prop_oneof![
        4 => initial_pose(f).prop_map(move |(x0, y0, psi0)| Some(Call::Lifecycle { model, x0, y0, psi0 })),
        1 => Just(None)
    ];
    let strategy = (start, prop::collection::vec(call(f, model), 1..max_len));
    let r = runner.run(&strategy, |(start, mut calls)| {
        if let Some(c) = start {
            calls.insert(0, c);
        }
        run_sequence(f, model, &calls, &reference);
        Ok(())
    });
    let stats = STATS.lock().unwrap();
    let mut total = 0;
    let mut lines = vec![];
    for ((_, _, name), c) in stats
        .iter()
        .filter(|((l, m, _), _)| *l == f.label() && *m == model)
    {
        total += c.iter().sum::<u64>();
        lines.push(format!(
            "  {name:<40} ok {:>6}  discard {:>5}  error {:>6}",
            c[0], c[2], c[3]
        ));
    }
    eprintln!(
        "{} model {model}: {n} cases, {total} FMI calls checked against the oracle in {:.1} s\n{}",
        f.label(),
        t.elapsed().as_secs_f64(),
        lines.join("\n")
    );
    drop(stats);
    if let Err(e) = r {
        panic!("{e}");
    }
}

/// 5000 random call sequences of up to 60 calls on Mooring.fmu, mostly on the equivalent model.
#[test]
fn random_call_sequences_equivalent() {
    run_proptest(Which::Mooring, 1, 5000, 60);
}

/// A sequence `random_call_sequences_equivalent` found (2026-12-17): with
/// `use_acceleration_input` false the FMU ignores `ay` and `r_dot` (it estimates the
/// accelerations), so a nonzero `ay` set before initialization leaves the surge-only equivalent
/// model's `fmi2ExitInitializationMode` OK (the runner used to expect a refusal).
#[test]
fn ignored_sway_acceleration_keeps_the_surge_only_model() {
    let f = fmu(Which::Mooring);
    let start = Call::Lifecycle {
        model: 1,
        x0: 0.0,
        y0: 0.0,
        psi0: 0.0,
    };
    let calls = [
        start.clone(),
        Call::Reset,
        Call::SetBoolean(vec![(VR_USE_ACC, false)]),
        Call::SetReal(vec![(VR_AY, 1.8656648334544659)]),
        start,
    ];
    run_sequence(f, 1, &calls, &reference_run(f, 1));
}

/// 1000 random call sequences of up to 60 calls on Mooring.fmu, mostly on the lumped-mass
/// model.
#[test]
fn random_call_sequences_lumped_mass() {
    run_proptest(Which::Mooring, 2, 1000, 60);
}

/// 500 random call sequences of up to 60 calls on Spread8.fmu, mostly on the lumped-mass model.
#[test]
fn random_call_sequences_spread8_lumped_mass() {
    run_proptest(Which::Spread8, 2, 500, 60);
}

/// 1000 random call sequences of up to 60 calls on Spread8.fmu, mostly on the quasi-static
/// model.
#[test]
fn random_call_sequences_spread8_quasi_static() {
    run_proptest(Which::Spread8, 3, 1000, 60);
}

// ------------------------------------------------------------------------------------------
// Deterministic checks

#[test]
fn calls_on_null_instance_are_errors() {
    let vr = [VR_X];
    let mut v = [0.0];
    unsafe {
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.1, 1), ERROR);
        assert_eq!(
            fmi2GetReal(std::ptr::null_mut(), vr.as_ptr(), 1, v.as_mut_ptr()),
            ERROR
        );
        assert_eq!(fmi2Reset(std::ptr::null_mut()), ERROR);
        fmi2FreeInstance(std::ptr::null_mut());
    }
}

#[test]
fn instantiate_refuses_bad_arguments() {
    instantiate_refuses_bad_arguments_of(fmu(Which::Mooring));
    instantiate_refuses_bad_arguments_of(fmu(Which::Spread8));
}

fn instantiate_refuses_bad_arguments_of(f: &'static Fmu) {
    let log = Log::default();
    let cb = callbacks(&log);
    let name = CString::new("x").unwrap();
    let guid = CString::new(f.guid.clone()).unwrap();
    let uri = CString::new(f.uri()).unwrap();
    let bad_guid = CString::new("{00000000-0000-8000-8000-000000000000}").unwrap();
    let nowhere = CString::new("file:///nonexistent/resources").unwrap();
    unsafe {
        for (n, t, g, u, cbp) in [
            (
                name.as_ptr(),
                fmi2Type_fmi2ModelExchange,
                guid.as_ptr(),
                uri.as_ptr(),
                &cb as *const _,
            ),
            (
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                bad_guid.as_ptr(),
                uri.as_ptr(),
                &cb,
            ),
            (
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                std::ptr::null(),
                uri.as_ptr(),
                &cb,
            ),
            (
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
            ),
            (
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                nowhere.as_ptr(),
                &cb,
            ),
            (
                std::ptr::null(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                &cb,
            ),
            (name.as_ptr(), 77, guid.as_ptr(), uri.as_ptr(), &cb),
            (
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                uri.as_ptr(),
                std::ptr::null(),
            ),
        ] {
            let n0 = log.len();
            let c = fmi2Instantiate(n, t, g, u, cbp, 0, 0);
            assert!(c.is_null(), "accepted");
            if !cbp.is_null() {
                assert!(!log.errors_since(n0).is_empty(), "refused without a reason");
            }
        }
    }
}

#[test]
fn threads_give_sequential_results() {
    threads_give_sequential_results_of(fmu(Which::Mooring));
}

#[test]
fn threads_give_sequential_results_spread8() {
    threads_give_sequential_results_of(fmu(Which::Spread8));
}

fn threads_give_sequential_results_of(f: &'static Fmu) {
    const STEPS: usize = 300;
    let models = f.models();
    let sequential: Vec<Vec<u64>> = models
        .iter()
        .map(|m| scenario(&instantiate(f, "seq"), *m, STEPS))
        .collect();
    // 6 instances at once: 3 of each model, created, run and freed on their own threads
    // while the others run.
    let handles: Vec<_> = (0..6)
        .map(|k| {
            let i = k % 2;
            std::thread::spawn(move || {
                (
                    i,
                    scenario(&instantiate(f, &format!("thread{k}")), models[i], STEPS),
                )
            })
        })
        .collect();
    for h in handles {
        let (i, out) = h.join().expect("a thread panicked");
        assert_eq!(
            out,
            sequential[i],
            "{} model {}: threaded run differs",
            f.label(),
            models[i]
        );
    }
    // And instances created on one thread, run on another (FMI allows it): the lumped mass.
    let inst = instantiate(f, "moved");
    let out = std::thread::spawn(move || scenario(&inst, 2, STEPS))
        .join()
        .unwrap();
    let lumped = models.iter().position(|m| *m == 2).unwrap();
    assert_eq!(out, sequential[lumped]);
    eprintln!(
        "{}: threads: 6 concurrent + 1 moved instance, {STEPS} steps each, bit-identical to sequential",
        f.label()
    );
}

/// The value references of the modelDescription's Real variables of `causality`, in
/// document order.
fn variables_of(f: &Fmu, causality: &str) -> Vec<u32> {
    let md = std::fs::read_to_string(f.root.join("modelDescription.xml")).unwrap();
    md.split("<ScalarVariable ")
        .skip(1)
        .filter(|v| v.contains(&format!(" causality=\"{causality}\"")) && v.contains("<Real"))
        .map(|v| {
            attribute(&format!(" {v}"), "valueReference")
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect()
}

/// Every input of the modelDescription refuses NaN, +inf and -inf with fmi2Error and a
/// logged reason naming it, in initialization mode and after steps, in each model of the
/// FMU; every Real input and output then reads back unchanged, a step is refused (the error
/// state), and fmi2SetFMUstate of the state before continues bit for bit like an instance
/// that never saw the value.
#[test]
fn every_input_refuses_non_finite_values() {
    for f in [fmu(Which::Mooring), fmu(Which::Spread8)] {
        let inputs = variables_of(f, "input");
        assert_eq!(
            inputs,
            INPUTS,
            "{}: the modelDescription's inputs",
            f.label()
        );
        let mut reals = inputs.clone();
        reals.extend(variables_of(f, "output"));
        for model in f.models() {
            let inst = instantiate(f, "non-finite");
            for vr in &inputs {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    assert_eq!(inst.reset(), OK);
                    assert_eq!(inst.set_integer(&[VR_MODEL], &[model]), OK);
                    assert_eq!(inst.enter_init(), OK);
                    let (_, before) = inst.get_real(&[*vr]);
                    let n0 = inst.log.len();
                    assert_eq!(inst.set_real(&[*vr], &[bad]), ERROR, "{vr} = {bad}");
                    let why = inst.log.errors_since(n0);
                    assert!(
                        why.iter()
                            .any(|m| m.contains(&format!("value reference {vr}"))),
                        "{} vr {vr} = {bad}: {why:?}",
                        f.label()
                    );
                    assert_eq!(inst.get_real(&[*vr]).1[0].to_bits(), before[0].to_bits());
                }
            }
            assert_eq!(inst.reset(), OK);
            inst.start(model, 0.5);
            // Surge (and for a 3-DOF FMU sway and yaw) in motion.
            let now = if f.three_dof() {
                [0.5, 0.1, 0.01, -1.0, 0.005, -0.1, 0.001, 0.01, 0.0001]
            } else {
                [0.5, 0.1, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            };
            assert_eq!(inst.set_real(&INPUTS, &now), OK);
            assert_eq!(inst.do_step(0.0, 0.1), OK, "{:?}", inst.log.all());
            let mut saved = std::ptr::null_mut();
            assert_eq!(inst.get_state(&mut saved), OK);
            assert_eq!(inst.do_step(0.1, 0.1), OK);
            let (s, reference) = inst.get_real(&reals);
            assert_eq!(s, OK, "{:?}", inst.log.all());
            for vr in &inputs {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    assert_eq!(inst.set_state(saved), OK);
                    let (s, values) = inst.get_real(&reals);
                    assert_eq!(s, OK);
                    let n0 = inst.log.len();
                    assert_eq!(inst.set_real(&[*vr], &[bad]), ERROR, "{vr} = {bad}");
                    assert!(inst
                        .log
                        .errors_since(n0)
                        .iter()
                        .any(|m| m.contains(&format!("value reference {vr}"))));
                    let (s, after) = inst.get_real(&reals);
                    assert_eq!(s, OK, "{:?}", inst.log.all());
                    let bits = |v: &[f64]| v.iter().map(|q| q.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&after), bits(&values), "{} vr {vr} = {bad}", f.label());
                    assert_eq!(inst.do_step(0.1, 0.1), ERROR, "the error state");
                    assert_eq!(inst.set_state(saved), OK);
                    assert_eq!(inst.do_step(0.1, 0.1), OK);
                    let (_, again) = inst.get_real(&reals);
                    assert_eq!(
                        bits(&again),
                        bits(&reference),
                        "{} vr {vr} = {bad}",
                        f.label()
                    );
                }
            }
            assert_eq!(inst.free_state(&mut saved), OK);
        }
    }
}

/// Poses (surge, sway) the lumped-mass lines cannot reach: surge for every FMU, sway too
/// for a 3-DOF one.
fn far_poses(f: &Fmu, offsets: &[f64]) -> Vec<(u32, f64)> {
    let mut v: Vec<(u32, f64)> = offsets.iter().map(|x| (VR_X, *x)).collect();
    if f.three_dof() {
        v.extend(offsets.iter().map(|y| (VR_Y, *y)));
    }
    v
}

/// The lumped-mass model at an offset its lines cannot reach: refused with a reason.
#[test]
fn lumped_mass_beyond_range_at_initialization() {
    lumped_mass_beyond_range_at_initialization_of(fmu(Which::Mooring));
    lumped_mass_beyond_range_at_initialization_of(fmu(Which::Spread8));
}

fn lumped_mass_beyond_range_at_initialization_of(f: &'static Fmu) {
    for (vr, x) in far_poses(f, &[500.0, -500.0, 2000.0, 1e4, 1e6, 1e12]) {
        let inst = instantiate(f, "far");
        assert_eq!(inst.set_integer(&[VR_MODEL], &[2]), OK);
        assert_eq!(inst.setup(0.0, None), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.set_real(&[vr], &[x]), OK);
        let n0 = inst.log.len();
        let t = Instant::now();
        let s = inst.exit_init();
        assert!(
            // A hang detector (the refusal must not loop), not a speed assertion.
            t.elapsed() < Duration::from_secs(60),
            "vr {vr} = {x}: initialization took {:?}",
            t.elapsed()
        );
        assert_eq!(
            s,
            ERROR,
            "{} vr {vr} = {x}: the lumped-mass model initialised where its lines cannot reach (Fx then {:?})",
            f.label(),
            inst.get_real(&[VR_FX])
        );
        let why = inst.log.errors_since(n0);
        assert!(!why.is_empty(), "vr {vr} = {x}: no reason logged");
        eprintln!("{} vr {vr} = {x}: {}", f.label(), why.last().unwrap());
        let (s, fx) = inst.get_real(&[VR_FX]);
        assert!(s != OK || fx[0].is_finite());
        assert_eq!(inst.do_step(0.0, 0.1), ERROR);
        assert_eq!(inst.reset(), OK);
    }
}

/// The loads read in initialization mode at an offset the lines cannot reach: refused or
/// finite.
#[test]
fn lumped_mass_beyond_range_in_initialization_mode() {
    for f in [fmu(Which::Mooring), fmu(Which::Spread8)] {
        let recorded = f.recorded();
        for (vr, x) in far_poses(f, &[500.0, -500.0, 2000.0, 1e12]) {
            let inst = instantiate(f, "far-init");
            assert_eq!(inst.set_integer(&[VR_MODEL], &[2]), OK);
            assert_eq!(inst.enter_init(), OK);
            assert_eq!(inst.set_real(&[vr], &[x]), OK);
            let n0 = inst.log.len();
            let (s, out) = inst.get_real(&recorded);
            assert!(
                s == ERROR || (s == OK && finite_all(&out)),
                "{} vr {vr} = {x}: {out:?} with status {s}",
                f.label()
            );
            assert!(s == OK || !inst.log.errors_since(n0).is_empty());
        }
    }
}

/// The lumped-mass model driven out of range during the run: fmi2Error (or fmi2Discard) with
/// a reason, never a NaN with fmi2OK, and fmi2SetFMUstate of an earlier state restarts it.
#[test]
fn lumped_mass_beyond_range_while_stepping() {
    lumped_mass_beyond_range_while_stepping_of(fmu(Which::Mooring));
    lumped_mass_beyond_range_while_stepping_of(fmu(Which::Spread8));
}

fn lumped_mass_beyond_range_while_stepping_of(f: &'static Fmu) {
    let mut cases = vec![
        ([VR_X, VR_V, VR_A], [500.0, 0.0, 0.0]),
        ([VR_X, VR_V, VR_A], [0.0, 1e3, 0.0]),
        ([VR_X, VR_V, VR_A], [0.0, 0.0, 1e6]),
        ([VR_X, VR_V, VR_A], [50.0, 200.0, 0.0]),
        ([VR_X, VR_V, VR_A], [1e12, 0.0, 0.0]),
    ];
    if f.three_dof() {
        cases.extend([
            ([VR_Y, VR_VY, VR_AY], [500.0, 0.0, 0.0]),
            ([VR_Y, VR_VY, VR_AY], [0.0, 1e3, 0.0]),
            ([VR_Y, VR_VY, VR_AY], [0.0, 0.0, 1e6]),
            ([VR_PSI, VR_R, VR_R_DOT], [0.0, 10.0, 0.0]),
            ([VR_PSI, VR_R, VR_R_DOT], [0.0, 0.0, 1e4]),
        ]);
    }
    for (vrs, [x, v, a]) in cases {
        let inst = instantiate(f, "drift");
        inst.start(2, 0.0);
        let mut good = std::ptr::null_mut();
        assert_eq!(inst.get_state(&mut good), OK);
        assert_eq!(inst.set_real(&vrs, &[x, v, a]), OK);
        let mut t = 0.0;
        let mut refused = None;
        for _ in 0..20 {
            let n0 = inst.log.len();
            let s = inst.do_step(t, 0.1);
            let (gs, fx) = inst.get_real(&[VR_FX]);
            assert!(
                gs != OK || fx[0].is_finite(),
                "({x}, {v}, {a}): Fx = {} with fmi2OK",
                fx[0]
            );
            if s != OK {
                assert!(s == ERROR || s == DISCARD, "status {s}");
                refused = Some(
                    inst.log
                        .errors_since(n0)
                        .last()
                        .cloned()
                        .unwrap_or_default(),
                );
                break;
            }
            t += 0.1;
        }
        let Some(why) = refused else {
            panic!(
                "{} {vrs:?} = ({x}, {v}, {a}): 20 steps of 0.1 s accepted; last Fx {:?}",
                f.label(),
                inst.get_real(&[VR_FX])
            );
        };
        assert!(!why.is_empty(), "no reason logged");
        eprintln!(
            "{} {vrs:?} = ({x}, {v}, {a}): refused at t = {t}: {why}",
            f.label()
        );
        // Restart from the good state.
        assert_eq!(inst.set_state(good), OK, "{:?}", inst.log.all());
        assert_eq!(inst.set_real(&vrs, &[0.0, 0.0, 0.0]), OK);
        assert_eq!(inst.do_step(0.0, 0.1), OK, "{:?}", inst.log.all());
        let (s, fx) = inst.get_real(&[VR_FX]);
        assert!(s == OK && fx[0].is_finite());
        assert_eq!(inst.free_state(&mut good), OK);
    }
}

/// The equivalent model far outside its identification range (Mooring.fmu), the quasi-static
/// model far from the mean pose (Spread8.fmu, in surge, sway and yaw): finite or refused.
#[test]
fn equivalent_far_outside_range() {
    for f in [fmu(Which::Mooring), fmu(Which::Spread8)] {
        let model = f.cheap_model();
        let recorded = f.recorded();
        let inst = instantiate(f, "eq-far");
        inst.start(model, 0.0);
        let dofs: &[[u32; 3]] = if f.three_dof() {
            &[
                [VR_X, VR_V, VR_A],
                [VR_Y, VR_VY, VR_AY],
                [VR_PSI, VR_R, VR_R_DOT],
            ]
        } else {
            &[[VR_X, VR_V, VR_A]]
        };
        for vrs in dofs {
            for x in [500.0, 1e5, 1e100, 1e300] {
                assert_eq!(inst.set_real(vrs, &[x, x, x]), OK);
                let (s, out) = inst.get_real(&recorded);
                assert!(
                    s == ERROR || (s == OK && finite_all(&out)),
                    "{} {vrs:?} = {x}: {out:?}, status {s}",
                    f.label()
                );
                if s == ERROR {
                    assert_eq!(inst.reset(), OK);
                    inst.start(model, 0.0);
                } else {
                    assert_eq!(inst.set_real(vrs, &[0.0; 3]), OK);
                }
            }
        }
    }
}

// ------------------------------------------------------------------------------------------
// Child processes: time and memory limits

/// The name of an FMU in a child's case (`<case kind>:<fmu>:<argument>`).
fn fmu_key(f: &Fmu) -> &'static str {
    match f.which {
        Which::Spread8 => "spread8",
        _ => "mooring",
    }
}

fn fmu_of_key(key: &str) -> &'static Fmu {
    fmu(match key {
        "spread8" => Which::Spread8,
        "mooring" => Which::Mooring,
        _ => panic!("unknown FMU {key}"),
    })
}

/// Run this test binary's `child_entry` with `RELIAB_CHILD=<case>`, a 2 GiB address-space
/// limit (set in the child) and `timeout`, the FMU `f` given to it unzipped (its environment
/// variable naming the directory). Returns (success, stdout+stderr, elapsed).
fn run_child(f: &Fmu, case: &str, timeout: Duration) -> (bool, String, Duration) {
    let exe = std::env::current_exe().unwrap();
    let t = Instant::now();
    // The test's name as the harness lists it: its module path without the crate's name.
    let entry = match module_path!().split_once("::") {
        Some((_, module)) => format!("{module}::child_entry"),
        None => "child_entry".to_string(),
    };
    let mut child = std::process::Command::new(exe)
        .args([
            entry.as_str(),
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
            "-q",
        ])
        .env("RELIAB_CHILD", case)
        .env(f.which.var(), &f.root)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    loop {
        if let Some(st) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            let text = format!(
                "{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
            return (st.success(), text, t.elapsed());
        }
        if t.elapsed() > timeout {
            let _ = child.kill();
            let out = child.wait_with_output().unwrap();
            let text = format!(
                "TIMEOUT after {timeout:?}\n{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
            return (false, text, t.elapsed());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn limit_memory(bytes: u64) {
    let lim = libc::rlimit {
        rlim_cur: bytes,
        rlim_max: bytes,
    };
    // SAFETY: plain system call on this process.
    assert_eq!(unsafe { libc::setrlimit(libc::RLIMIT_AS, &lim) }, 0);
}

fn max_rss_kb() -> i64 {
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: plain system call filling `u`.
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    u.ru_maxrss
}

const CHILD_MEMORY: u64 = 2 << 30;
/// Time limit of one hostile instantiation (in the child, measured around fmi2Instantiate): a
/// hang detector, not a speed assertion (speed is measured in benches; on a loaded 2-core machine
/// the 15 MiB case took 3.7 s where it takes well under 1 s alone). The measured time is printed.
const INSTANTIATE_LIMIT: Duration = Duration::from_secs(60);

#[test]
#[ignore = "entry point of the child processes of the other tests"]
fn child_entry() {
    let Ok(case) = std::env::var("RELIAB_CHILD") else {
        return;
    };
    limit_memory(CHILD_MEMORY);
    let parts: Vec<&str> = case.splitn(3, ':').collect();
    if let ["hostile", f, name] = parts[..] {
        hostile_child(fmu_of_key(f), name);
    } else if let ["hugestep", f, h] = parts[..] {
        huge_step_child(fmu_of_key(f), h.parse().unwrap());
    } else {
        panic!("unknown child case {case}");
    }
}

// ---- hostile resources

/// A change of a resource file's bytes.
type Rewrite = Box<dyn Fn(&[u8]) -> Vec<u8>>;

/// How a hostile case changes the resources.
enum Edit {
    System(Rewrite),
    Coefficients(Rewrite),
    /// Arbitrary change of the directory.
    Dir(Box<dyn Fn(&Path)>),
}

fn json_edit(pointer: &'static str, value: serde_json::Value) -> Rewrite {
    Box::new(move |b| {
        let mut v: serde_json::Value = serde_json::from_slice(b).unwrap();
        *v.pointer_mut(pointer)
            .unwrap_or_else(|| panic!("no {pointer} in the resource file")) = value.clone();
        serde_json::to_vec(&v).unwrap()
    })
}

/// The model a coefficient file's structural cases edit: the file itself (versions 1 and 2), or
/// the first line model's in-line part of a spread file (version 3, `kind: "spread"`).
fn model_of(v: &mut serde_json::Value) -> &mut serde_json::Value {
    if v["kind"] == "spread" {
        &mut v["models"][0]["inline"]
    } else {
        v
    }
}

fn json_map(f: fn(&mut serde_json::Value)) -> Rewrite {
    Box::new(move |b| {
        let mut v: serde_json::Value = serde_json::from_slice(b).unwrap();
        f(&mut v);
        serde_json::to_vec(&v).unwrap()
    })
}

fn nested(n: usize) -> Vec<u8> {
    let mut s = vec![b'['; n];
    s.extend(std::iter::repeat_n(b']', n));
    s
}

/// Every hostile case: (name, edit, whether fmi2Instantiate must refuse).
/// Cases with `false` must only finish in bounded time and memory (the FMU may accept them),
/// and then compute finite outputs or refuse.
fn hostile_cases() -> Vec<(&'static str, Edit, bool)> {
    use serde_json::json;
    let e_sys = |f: fn(&[u8]) -> Vec<u8>| Edit::System(Box::new(f));
    let e_coef = |f: fn(&[u8]) -> Vec<u8>| Edit::Coefficients(Box::new(f));
    vec![
        (
            "missing_system",
            Edit::Dir(Box::new(|d| {
                std::fs::remove_file(d.join("system.json")).unwrap()
            })),
            true,
        ),
        (
            "missing_coefficients",
            Edit::Dir(Box::new(|d| {
                std::fs::remove_file(d.join("coefficients.json")).unwrap()
            })),
            true,
        ),
        (
            "missing_directory",
            Edit::Dir(Box::new(|d| std::fs::remove_dir_all(d).unwrap())),
            true,
        ),
        (
            "system_is_a_directory",
            Edit::Dir(Box::new(|d| {
                std::fs::remove_file(d.join("system.json")).unwrap();
                std::fs::create_dir(d.join("system.json")).unwrap();
            })),
            true,
        ),
        (
            "system_is_dev_zero",
            Edit::Dir(Box::new(|d| {
                std::fs::remove_file(d.join("system.json")).unwrap();
                std::os::unix::fs::symlink("/dev/zero", d.join("system.json")).unwrap();
            })),
            true,
        ),
        ("empty_system", e_sys(|_| vec![]), true),
        ("empty_coefficients", e_coef(|_| vec![]), true),
        (
            "truncated_system",
            e_sys(|b| b[..b.len() / 2].to_vec()),
            true,
        ),
        (
            "truncated_coefficients",
            e_coef(|b| b[..b.len() / 2].to_vec()),
            true,
        ),
        (
            "not_utf8_system",
            e_sys(|_| vec![0xff, 0xfe, b'{', 0x80, b'}']),
            true,
        ),
        ("system_is_json_null", e_sys(|_| b"null".to_vec()), true),
        (
            "coefficients_wrong_version",
            Edit::Coefficients(json_edit("/version", json!(99))),
            true,
        ),
        (
            "coefficients_wrong_format",
            Edit::Coefficients(json_edit("/format", json!("someone-else/v1"))),
            true,
        ),
        (
            "coefficients_1e999",
            e_coef(|b| {
                let mut v: serde_json::Value = serde_json::from_slice(b).unwrap();
                model_of(&mut v)["coefficients"][0] = json!(1.0);
                String::from_utf8(serde_json::to_vec(&v).unwrap())
                    .unwrap()
                    .replacen("\"coefficients\":[1.0", "\"coefficients\":[1e999", 1)
                    .into_bytes()
            }),
            true,
        ),
        (
            "coefficients_length_mismatch",
            Edit::Coefficients(json_map(|v| {
                model_of(v)["coefficients"].as_array_mut().unwrap().pop();
            })),
            true,
        ),
        (
            "coefficients_even_term",
            Edit::Coefficients(json_map(|v| {
                model_of(v)["terms"][0] = json!([2, 0, 0]);
            })),
            true,
        ),
        (
            "coefficients_huge_exponent",
            Edit::Coefficients(json_map(|v| {
                model_of(v)["terms"][0] = json!([4_000_000_001u64, 0, 0]);
            })),
            true,
        ),
        (
            "coefficients_empty",
            Edit::Coefficients(json_map(|v| {
                let m = model_of(v);
                m["terms"] = json!([]);
                m["names"] = json!([]);
                m["coefficients"] = json!([]);
            })),
            false,
        ),
        (
            "coefficients_1e300",
            Edit::Coefficients(json_map(|v| {
                for c in model_of(v)["coefficients"].as_array_mut().unwrap() {
                    *c = json!(1e300);
                }
            })),
            false,
        ),
        (
            "system_segments_1e9",
            Edit::System(json_edit("/lines/0/segments", json!(1_000_000_000u64))),
            true,
        ),
        (
            "system_segments_u64_max",
            Edit::System(json_edit("/lines/0/segments", json!(u64::MAX))),
            true,
        ),
        (
            "system_segments_0",
            Edit::System(json_edit("/lines/0/segments", json!(0))),
            true,
        ),
        (
            "system_segments_negative",
            Edit::System(json_edit("/lines/0/segments", json!(-20))),
            true,
        ),
        (
            "system_length_negative",
            Edit::System(json_edit("/lines/0/length", json!(-1200.0))),
            true,
        ),
        (
            "system_length_1e300",
            Edit::System(json_edit("/lines/0/length", json!(1e300))),
            true,
        ),
        (
            "system_depth_1e300",
            Edit::System(json_edit("/environment/water_depth", json!(1e300))),
            true,
        ),
        (
            "system_depth_zero",
            Edit::System(json_edit("/environment/water_depth", json!(0.0))),
            true,
        ),
        (
            "system_depth_string",
            Edit::System(json_edit("/environment/water_depth", json!("NaN"))),
            true,
        ),
        (
            "system_no_lines",
            Edit::System(json_edit("/lines", json!([]))),
            true,
        ),
        (
            "system_unknown_field",
            Edit::System(json_map(|v| {
                v["lines"][0]["colour"] = json!("red");
            })),
            true,
        ),
        (
            "system_20000_lines",
            Edit::System(json_map(|v| {
                let l = v["lines"][0].clone();
                v["lines"] = serde_json::Value::Array(vec![l; 20000]);
            })),
            false,
        ),
        ("system_nested_100000", e_sys(|_| nested(100_000)), true),
        (
            "coefficients_nested_100000",
            e_coef(|_| nested(100_000)),
            true,
        ),
        (
            "system_nested_in_field",
            e_sys(|b| {
                let s = String::from_utf8(b.to_vec()).unwrap();
                let i = s.find('{').unwrap() + 1;
                let mut out = s[..i].to_string().into_bytes();
                out.extend(b"\"description\": ");
                out.extend(nested(100_000));
                out.extend(b", ");
                out.extend(&s.as_bytes()[i..]);
                out
            }),
            true,
        ),
        (
            "system_trailing_garbage",
            e_sys(|b| {
                let mut v = b.to_vec();
                v.extend(b"\n{\"lines\": []} this is not JSON");
                v
            }),
            true,
        ),
        (
            "coefficients_trailing_garbage",
            e_coef(|b| {
                let mut v = b.to_vec();
                v.extend(b"\n[1, 2, 3]");
                v
            }),
            true,
        ),
        (
            "system_15MiB_padded",
            e_sys(|b| {
                let mut v = vec![b' '; 15 << 20];
                v.extend_from_slice(b);
                v
            }),
            false,
        ),
        (
            "system_15MiB_invalid",
            e_sys(|b| {
                let mut v = vec![b' '; 15 << 20];
                v.extend(b"[");
                v.extend_from_slice(b);
                v
            }),
            true,
        ),
        (
            "coefficients_15MiB_array",
            e_coef(|b| {
                let mut v: serde_json::Value = serde_json::from_slice(b).unwrap();
                v["coefficients"] = serde_json::Value::Array(vec![json!(1.5); 2_000_000]);
                serde_json::to_vec(&v).unwrap()
            }),
            true,
        ),
        (
            "system_17MiB",
            e_sys(|b| {
                let mut v = b.to_vec();
                v.resize(17 << 20, b' ');
                v
            }),
            true,
        ),
    ]
}

/// Whether a hostile case applies to `f`: the coefficient-file cases need one; an even term is
/// refused only in a polynomial for a symmetric system (version 1), the memory models of a
/// spread file have them.
fn hostile_applies(f: &Fmu, name: &str) -> bool {
    if !name.contains("coefficients") {
        return true;
    }
    f.has_equivalent && !(f.three_dof() && name == "coefficients_even_term")
}

fn hostile_child(f: &'static Fmu, name: &str) {
    let (_, edit, must_refuse) = hostile_cases()
        .into_iter()
        .find(|c| c.0 == name)
        .expect("case");
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("resources");
    copy_dir(&f.resources(), &dir);
    let apply = |file: &str, e: &dyn Fn(&[u8]) -> Vec<u8>| {
        let p = dir.join(file);
        let new = e(&std::fs::read(&p).unwrap());
        std::fs::write(&p, new).unwrap();
    };
    match &edit {
        Edit::System(e) => apply("system.json", e),
        Edit::Coefficients(e) => apply("coefficients.json", e),
        Edit::Dir(e) => e(&dir),
    }
    // The GUID of the edited files (so that the parsers, not the GUID check, are tested);
    // the FMU's own when a file cannot be read.
    let read = |n: &str| {
        let p = dir.join(n);
        std::fs::metadata(&p)
            .ok()
            .filter(|m| m.is_file())
            .and_then(|_| std::fs::read(&p).ok())
    };
    let guid = match (read("system.json"), read("coefficients.json")) {
        (Some(s), Some(c)) => mooring_fmu::fmu::resources::guid(&s, &c),
        (Some(s), None) if !f.has_equivalent => mooring_fmu::fmu::resources::guid(&s, &[]),
        _ => f.guid.clone(),
    };
    let rss0 = max_rss_kb();
    let t = Instant::now();
    let r = instantiate_at(&uri_of(&dir), &guid, name);
    let elapsed = t.elapsed();
    let rss = max_rss_kb();
    let outcome = match &r {
        Ok(inst) => {
            // Accepted: it must then compute finite outputs or refuse (in the memoryless
            // model: quick even for many lines).
            let s = inst.set_integer(&[VR_MODEL], &[f.cheap_model()]);
            let mut fin = s == OK && inst.setup(0.0, None) == OK && inst.enter_init() == OK;
            fin = fin && inst.set_real(&[VR_X], &[1.0]) == OK && inst.exit_init() == OK;
            let (s, fx) = inst.get_real(&[VR_FX]);
            assert!(
                s != OK || fx[0].is_finite(),
                "{name}: Fx {fx:?} with fmi2OK"
            );
            format!("accepted (initialised: {fin}, Fx status {s})")
        }
        Err(log) => {
            let reasons = log.errors_since(0);
            assert!(
                !reasons.is_empty(),
                "{name}: refused without a logged reason"
            );
            format!(
                "refused: {}",
                reasons
                    .last()
                    .unwrap()
                    .chars()
                    .take(240)
                    .collect::<String>()
            )
        }
    };
    println!(
        "RESULT {name}: {outcome} [{:.0} ms, max RSS {} MiB (+{} MiB)]",
        elapsed.as_secs_f64() * 1e3,
        rss / 1024,
        (rss - rss0) / 1024
    );
    assert!(
        !must_refuse || r.is_err(),
        "{name}: fmi2Instantiate accepted hostile resources"
    );
    assert!(
        elapsed < INSTANTIATE_LIMIT,
        "{name}: fmi2Instantiate took {elapsed:?}"
    );
    assert!(
        rss - rss0 < 512 * 1024,
        "{name}: fmi2Instantiate grew the RSS by {} MiB",
        (rss - rss0) / 1024
    );
}

#[test]
fn hostile_resources_are_refused() {
    hostile_resources_are_refused_by(fmu(Which::Mooring));
}

#[test]
fn hostile_resources_are_refused_spread8() {
    hostile_resources_are_refused_by(fmu(Which::Spread8));
}

fn hostile_resources_are_refused_by(f: &'static Fmu) {
    let mut failures = vec![];
    for (name, _, _) in hostile_cases() {
        if !hostile_applies(f, name) {
            continue;
        }
        let (ok, out, elapsed) = run_child(
            f,
            &format!("hostile:{}:{name}", fmu_key(f)),
            Duration::from_secs(30),
        );
        let result = out
            .lines()
            .find(|l| l.starts_with("RESULT"))
            .map(str::to_string);
        eprintln!(
            "{}",
            result
                .clone()
                .unwrap_or_else(|| format!("RESULT {name}: (none) [{elapsed:?}]"))
        );
        // A child that ran no test (its name not matched) prints no RESULT line.
        if !ok || result.is_none() {
            let why: Vec<&str> = out
                .lines()
                .filter(|l| !l.trim().is_empty())
                .take(12)
                .collect();
            failures.push(format!("{name}:\n    {}", why.join("\n    ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} hostile resource case(s) failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

// ---- huge steps of the lumped-mass model

fn huge_step_child(f: &'static Fmu, h: f64) {
    let inst = instantiate(f, "huge");
    inst.start(2, 0.0);
    let n0 = inst.log.len();
    let t = Instant::now();
    let s = inst.do_step(0.0, h);
    let elapsed = t.elapsed();
    let (gs, fx) = inst.get_real(&[VR_FX]);
    let why = inst.log.errors_since(n0);
    let why_short: String = why
        .last()
        .cloned()
        .unwrap_or_default()
        .chars()
        .take(200)
        .collect();
    println!(
        "RESULT h = {h:e} s: status {s} in {elapsed:?}, Fx {:?} ({gs}); {why_short}",
        fx[0]
    );
    assert_ne!(s, FATAL);
    assert!(gs != OK || fx[0].is_finite());
    assert!(s == OK || !why.is_empty(), "refused without a reason");
}

/// A huge communication step of the lumped-mass model (fairlead at rest) is computed or
/// refused in bounded time: an FMU must not hang its host for hours on one fmi2DoStep.
/// The work is bounded by `MAX_SEGMENT_STEPS` (5e7 segment sub-steps; 1e4 s is 2.4e7 of them
/// on slack, which took 7 s on a loaded machine, over 10 s at a load average of 11); the
/// child's time limit only detects a hang, so it is generous: this is not a speed test.
#[test]
fn huge_step_lumped_mass_bounded_time() {
    huge_step_lumped_mass_bounded_time_of(fmu(Which::Mooring));
}

#[test]
fn huge_step_lumped_mass_bounded_time_spread8() {
    huge_step_lumped_mass_bounded_time_of(fmu(Which::Spread8));
}

fn huge_step_lumped_mass_bounded_time_of(f: &'static Fmu) {
    let mut failures = vec![];
    for h in [100.0, 1e4, 1e6, 1e300] {
        let (ok, out, elapsed) = run_child(
            f,
            &format!("hugestep:{}:{h}", fmu_key(f)),
            Duration::from_secs(120),
        );
        let result = out
            .lines()
            .find(|l| l.starts_with("RESULT"))
            .map(str::to_string);
        eprintln!(
            "h = {h:e}: {} ({elapsed:?})",
            result.clone().unwrap_or_default()
        );
        if !ok || result.is_none() {
            failures.push(format!(
                "h = {h:e} s: {}",
                out.lines().take(3).collect::<Vec<_>>().join(" | ")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The lumped-mass model initialises at every offset of its working range (the
/// identification drives it over +-23 m): `fmi2ExitInitializationMode` at x0 from -25 m to
/// 25 m in steps of 0.025 m.
#[test]
fn lumped_mass_initializes_across_its_range() {
    // A grid, plus offsets found refused by the property test.
    let grid = (-1000..=1000).map(|k| (VR_X, k as f64 * 0.025));
    let poses: Vec<Vec<(u32, f64)>> = grid
        .chain([(VR_X, 1.3080378942167952)])
        .map(|p| vec![p])
        .collect();
    lumped_mass_initializes_at(fmu(Which::Mooring), &poses);
}

/// Spread8.fmu's lumped-mass model initialises over its working range in three degrees of
/// freedom: surge and sway from -25 m to 25 m in steps of 0.25 m, yaw from -0.05 rad to
/// 0.05 rad in steps of 0.001 rad, and the corners of that box.
#[test]
fn lumped_mass_initializes_across_its_range_spread8() {
    let mut poses: Vec<Vec<(u32, f64)>> = vec![];
    for vr in [VR_X, VR_Y] {
        poses.extend((-100..=100).map(|k| vec![(vr, k as f64 * 0.25)]));
    }
    poses.extend((-50..=50).map(|k| vec![(VR_PSI, k as f64 * 0.001)]));
    for (x, y, p) in [
        (1.0, 1.0, 1.0),
        (-1.0, 1.0, -1.0),
        (1.0, -1.0, -1.0),
        (-1.0, -1.0, 1.0),
    ] {
        poses.push(vec![(VR_X, 25.0 * x), (VR_Y, 25.0 * y), (VR_PSI, 0.05 * p)]);
    }
    lumped_mass_initializes_at(fmu(Which::Spread8), &poses);
}

fn lumped_mass_initializes_at(f: &'static Fmu, poses: &[Vec<(u32, f64)>]) {
    let inst = instantiate(f, "range");
    let mut failed = vec![];
    let mut n = 0;
    for pose in poses {
        let (vrs, values): (Vec<u32>, Vec<f64>) = pose.iter().copied().unzip();
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.set_integer(&[VR_MODEL], &[2]), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.set_real(&vrs, &values), OK);
        let n0 = inst.log.len();
        n += 1;
        if inst.exit_init() != OK {
            failed.push(format!(
                "{pose:?}: {}",
                inst.log.errors_since(n0).join("; ")
            ));
        }
    }
    eprintln!("{}: {} of {n} poses refused", f.label(), failed.len());
    assert!(
        failed.is_empty(),
        "{}: the lumped-mass model refuses {} of {n} poses in its working range:\n{}",
        f.label(),
        failed.len(),
        failed[..failed.len().min(20)].join("\n")
    );
}

/// `use_acceleration_input = false`: the acceleration is estimated from the velocity; a
/// legal but tiny communication step (here the smallest positive double) must not turn that
/// estimate into an infinite `a_used` or `Fx` returned with fmi2OK.
#[test]
fn estimated_acceleration_after_tiny_step_is_finite_or_refused() {
    let mooring = fmu(Which::Mooring);
    let spread8 = fmu(Which::Spread8);
    for (f, model, h) in [
        (mooring, 1, 5e-324),
        (mooring, 1, 1e-300),
        (mooring, 2, 5e-324),
        (mooring, 1, 1e-12),
        (spread8, 3, 5e-324),
        (spread8, 3, 1e-300),
        (spread8, 2, 5e-324),
        (spread8, 3, 1e-12),
    ] {
        // The velocities of every degree of freedom the FMU is driven in.
        let vels: &[u32] = if f.three_dof() {
            &[VR_V, VR_VY, VR_R]
        } else {
            &[VR_V]
        };
        let inst = instantiate(f, "estimator");
        assert_eq!(inst.set_integer(&[VR_MODEL], &[model]), OK);
        assert_eq!(inst.set_boolean(&[VR_USE_ACC], &[0]), OK);
        assert_eq!(inst.enter_init(), OK);
        assert_eq!(inst.set_real(vels, &vec![0.0; vels.len()]), OK);
        assert_eq!(inst.exit_init(), OK, "{:?}", inst.log.all());
        assert_eq!(inst.do_step(0.0, h), OK, "{:?}", inst.log.all());
        // 1 m/s, and 0.01 rad/s of yaw rate.
        let now: Vec<f64> = vels
            .iter()
            .map(|vr| if *vr == VR_R { 0.01 } else { 1.0 })
            .collect();
        assert_eq!(inst.set_real(vels, &now), OK);
        let mut read = vec![VR_A_USED];
        if f.three_dof() {
            read.extend([VR_AY_USED, VR_R_DOT_USED]);
        }
        read.extend(f.recorded());
        for vr in read {
            let (s, v) = inst.get_real(&[vr]);
            assert!(
                s != OK || v[0].is_finite(),
                "{} model {model}, step {h:e} s, then v = 1 m/s: value reference {vr} = {} returned with fmi2OK",
                f.label(),
                v[0]
            );
        }
    }
}

/// A step so long that the fairlead's extrapolated end kinematics overflow (x + v h + a h^2/2
/// is infinite): refused, or else the FMU state taken after it must serialize and deserialize
/// (a state that fmi2SerializeFMUstate writes must be one that fmi2DeSerializeFMUstate reads).
#[test]
fn long_step_state_round_trips() {
    let mut cases = vec![];
    for f in [fmu(Which::Mooring), fmu(Which::Spread8)] {
        for (v, a, h) in [(0.0, -1.49, 1e300), (3.65, 0.0, 1e300), (0.0, 1.0, 1e160)] {
            cases.push((f, [VR_V, VR_A], v, a, h));
            if f.three_dof() {
                cases.push((f, [VR_VY, VR_AY], v, a, h));
                cases.push((f, [VR_R, VR_R_DOT], v / 100.0, a / 100.0, h));
            }
        }
    }
    for (f, vrs, v, a, h) in cases {
        let inst = instantiate(f, "long-step");
        inst.start(f.cheap_model(), 0.0);
        assert_eq!(inst.set_real(&vrs, &[v, a]), OK);
        let s = inst.do_step(0.0, h);
        assert_ne!(s, FATAL);
        if s != OK {
            continue; // refused: fine
        }
        let mut st = std::ptr::null_mut();
        assert_eq!(inst.get_state(&mut st), OK);
        let (s, bytes) = inst.serialize(st);
        assert_eq!(s, OK);
        let mut back = std::ptr::null_mut();
        assert_eq!(
            inst.deserialize(&bytes, &mut back),
            OK,
            "{} {vrs:?} = ({v}, {a}), step {h:e} s accepted, its state serialized, but refused when read back: {:?}",
            f.label(),
            inst.log.all().last()
        );
        inst.free_state(&mut back);
        inst.free_state(&mut st);
    }
}

/// After the lumped-mass model diverged (fmi2DoStep returned fmi2Error), fmi2GetFMUstate is
/// allowed (FMI 2.0, error state); the state it returns must then be usable: set back and
/// serialized/deserialized, or fmi2GetFMUstate must refuse it.
#[test]
fn state_saved_after_divergence_round_trips() {
    state_saved_after_divergence_round_trips_of(fmu(Which::Mooring), VR_X);
    state_saved_after_divergence_round_trips_of(fmu(Which::Spread8), VR_X);
    state_saved_after_divergence_round_trips_of(fmu(Which::Spread8), VR_Y);
}

fn state_saved_after_divergence_round_trips_of(f: &'static Fmu, vr: u32) {
    let inst = instantiate(f, "diverged");
    inst.start(2, 0.0);
    assert_eq!(inst.set_real(&[vr], &[1e300]), OK);
    assert_eq!(inst.do_step(0.0, 0.001), ERROR);
    let mut st = std::ptr::null_mut();
    if inst.get_state(&mut st) != OK {
        return; // refused: fine
    }
    let n0 = inst.log.len();
    let s = inst.set_state(st);
    let (ss, bytes) = inst.serialize(st);
    let mut back = std::ptr::null_mut();
    let ds = if ss == OK {
        inst.deserialize(&bytes, &mut back)
    } else {
        ss
    };
    let why = inst.log.errors_since(n0);
    inst.free_state(&mut back);
    inst.free_state(&mut st);
    assert!(
        s == OK && ds == OK,
        "fmi2GetFMUstate after a divergence returned a state that fmi2SetFMUstate ({s}) / \
         fmi2DeSerializeFMUstate ({ds}) refuse: {why:?}"
    );
}
