//! Host-side test harness of the Mooring FMU, the same source built for Windows (run under
//! wine on `binaries/win64/Mooring.dll`) and natively (on `binaries/linux64/Mooring.so`).
//!
//! ```text
//! fmu-harness run <unpacked-fmu-dir> <platform> <steps>     # prints the Fx trace
//! fmu-harness compare <trace-a> <trace-b> <tol-1> <tol-2>    # largest differences
//! ```
//!
//! `run` loads `binaries/<platform>/Mooring.{dll,so}` of the unpacked FMU (LoadLibrary /
//! dlopen through `libloading`), reads the GUID from its `modelDescription.xml`, and for each
//! mode (`model` = 1 equivalent, 2 lumped mass) instantiates it with the FMU's `resources`
//! (a `file:` URI of the directory, as a host builds it: `file:///Z:/...` on Windows), sets
//! up, initialises and runs `steps` co-simulation steps of `DT` = 0.1 s on the prescribed
//! surge motion
//!
//! ```text
//! x(t) = X0 + A1 sin(w1 t) + A2 sin(w2 t)      [m]
//! v(t) = A1 w1 cos(w1 t) + A2 w2 cos(w2 t)     [m/s]
//! a(t) = -A1 w1^2 sin(w1 t) - A2 w2^2 sin(w2 t) [m/s2]
//! ```
//!
//! (inputs set at the start of each step, `t_k = k DT`), printing one line per step:
//! `model k t Fx` with Fx [N] after the step, in Rust's shortest round-trip form.
//!
//! `compare` reads two such traces, checks they have the same lines (model, step, time) and
//! prints, per model, the largest difference of Fx: pointwise relative
//! `|Fx_a - Fx_b| / max(|Fx_a|, |Fx_b|, 1 N)`, absolute, and relative to the trace's peak
//! `|Fx|`. It bounds the equivalent model (1) pointwise by `tol-1`, and the lumped-mass
//! model (2) relative to the peak by `tol-2`: the lumped-mass step calls the C runtime's
//! hypot, log1p, tanh, sin and cos (asinh is log1p and hypot), whose last bits differ
//! between glibc and MinGW-w64's msvcrt; the cable dynamics carry those 1-ulp differences
//! on, and near a zero crossing of Fx the pointwise ratio of them is no measure. Exit
//! status 1 when a bound is exceeded, 2 when the traces do not match.

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const DT: f64 = 0.1;
const X0: f64 = 2.0;
const A1: f64 = 8.0;
const P1: f64 = 25.0;
const A2: f64 = 0.6;
const P2: f64 = 6.5;

const VR_X: c_uint = 0;
const VR_V: c_uint = 1;
const VR_A: c_uint = 2;
const VR_FX: c_uint = 3;
const VR_MODEL: c_uint = 10;
const FMI2_OK: c_uint = 0;
const FMI2_COSIMULATION: c_uint = 1;

type Component = *mut c_void;
/// The host logger, declared with the fixed arguments and the first variadic one: the FMU's
/// calls are `logger(env, name, status, category, "%s", text)` (src/fmu/logger.rs), and on
/// both x86-64 conventions (System V, Win64) a variadic call passes its arguments where a
/// plain call with the same argument list does.
type Logger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    c_uint,
    *const c_char,
    *const c_char,
    *const c_char,
);

#[repr(C)]
struct Callbacks {
    logger: Logger,
    allocate: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_uint)>,
    environment: *mut c_void,
}

extern "C" {
    // The C runtime's (glibc, or msvcrt under MinGW): what hosts pass as allocateMemory and
    // freeMemory.
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn logger(
    _env: *mut c_void,
    name: *const c_char,
    status: c_uint,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::from("?")
        } else {
            // SAFETY: the FMU passes NUL-terminated strings that live for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let fmt = text(format);
    let msg = if fmt == "%s" { text(arg) } else { fmt };
    eprintln!(
        "fmu-harness: [{} status {status} {}] {msg}",
        text(name),
        text(category)
    );
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_uint,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> Component;
type Setup = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_uint;
type Mode = unsafe extern "C" fn(Component) -> c_uint;
type SetReal = unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> c_uint;
type GetReal = unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_uint;
type SetInteger = unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> c_uint;
type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> c_uint;
type Free = unsafe extern "C" fn(Component);

/// The FMI functions the harness calls, resolved from the library.
struct Fmu {
    instantiate: Instantiate,
    setup: Setup,
    enter_init: Mode,
    exit_init: Mode,
    terminate: Mode,
    set_real: SetReal,
    get_real: GetReal,
    set_integer: SetInteger,
    do_step: DoStep,
    free_instance: Free,
    _lib: libloading::Library,
}

fn symbol<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T, String> {
    // SAFETY: each `T` is the FMI 2.0 signature of the function `name` (fmi2FunctionTypes.h);
    // the pointer is used only while `lib` (kept in `Fmu`) is loaded.
    unsafe { lib.get::<T>(name.as_bytes()) }
        .map(|s| *s)
        .map_err(|e| format!("{name}: {e}"))
}

impl Fmu {
    fn load(path: &Path) -> Result<Fmu, String> {
        // SAFETY: loading the FMU's library runs no initialisers beyond Rust's std runtime.
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Fmu {
            instantiate: symbol(&lib, "fmi2Instantiate")?,
            setup: symbol(&lib, "fmi2SetupExperiment")?,
            enter_init: symbol(&lib, "fmi2EnterInitializationMode")?,
            exit_init: symbol(&lib, "fmi2ExitInitializationMode")?,
            terminate: symbol(&lib, "fmi2Terminate")?,
            set_real: symbol(&lib, "fmi2SetReal")?,
            get_real: symbol(&lib, "fmi2GetReal")?,
            set_integer: symbol(&lib, "fmi2SetInteger")?,
            do_step: symbol(&lib, "fmi2DoStep")?,
            free_instance: symbol(&lib, "fmi2FreeInstance")?,
            _lib: lib,
        })
    }
}

fn motion(t: f64) -> [f64; 3] {
    let (w1, w2) = (
        2.0 * std::f64::consts::PI / P1,
        2.0 * std::f64::consts::PI / P2,
    );
    [
        X0 + A1 * (w1 * t).sin() + A2 * (w2 * t).sin(),
        A1 * w1 * (w1 * t).cos() + A2 * w2 * (w2 * t).cos(),
        -A1 * w1 * w1 * (w1 * t).sin() - A2 * w2 * w2 * (w2 * t).sin(),
    ]
}

/// `file:` URI of an absolute directory, percent-encoding what is not unreserved or `/`:
/// `file:///tmp/x` on Unix, `file:///Z:/tmp/x` on Windows.
fn file_uri(dir: &Path) -> String {
    let s = dir.to_string_lossy().replace('\\', "/");
    let s = s.strip_prefix("//?/").unwrap_or(&s).to_string();
    let mut out = String::from(if s.starts_with('/') {
        "file://"
    } else {
        "file:///"
    });
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

fn check(what: &str, status: c_uint) -> Result<(), String> {
    if status == FMI2_OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {status}"))
    }
}

fn simulate(fmu: &Fmu, guid: &CStr, uri: &CStr, model: c_int, steps: usize) -> Result<(), String> {
    let callbacks = Callbacks {
        logger,
        allocate: calloc,
        free,
        step_finished: None,
        environment: std::ptr::null_mut(),
    };
    let name = CString::new(format!("harness-{model}")).unwrap();
    // SAFETY: FMI 2.0 calling sequence on one instance: the strings and `callbacks` outlive
    // the instance (freed below, before they go out of scope); the value-reference and value
    // arrays have the lengths passed.
    unsafe {
        let c = (fmu.instantiate)(
            name.as_ptr(),
            FMI2_COSIMULATION,
            guid.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        );
        if c.is_null() {
            return Err(format!("fmi2Instantiate returned NULL (resources {uri:?})"));
        }
        let run = || -> Result<(), String> {
            check(
                "fmi2SetInteger(model)",
                (fmu.set_integer)(c, &VR_MODEL, 1, &model),
            )?;
            check("fmi2SetupExperiment", (fmu.setup)(c, 0, 0.0, 0.0, 0, 0.0))?;
            check("fmi2EnterInitializationMode", (fmu.enter_init)(c))?;
            let vrs = [VR_X, VR_V, VR_A];
            check(
                "fmi2SetReal",
                (fmu.set_real)(c, vrs.as_ptr(), 3, motion(0.0).as_ptr()),
            )?;
            check("fmi2ExitInitializationMode", (fmu.exit_init)(c))?;
            for k in 0..steps {
                let t = k as f64 * DT;
                check(
                    "fmi2SetReal",
                    (fmu.set_real)(c, vrs.as_ptr(), 3, motion(t).as_ptr()),
                )?;
                check("fmi2DoStep", (fmu.do_step)(c, t, DT, 1))?;
                let mut fx = f64::NAN;
                check("fmi2GetReal(Fx)", (fmu.get_real)(c, &VR_FX, 1, &mut fx))?;
                println!("{model} {k} {:?} {fx:?}", t + DT);
            }
            check("fmi2Terminate", (fmu.terminate)(c))
        };
        let r = run();
        (fmu.free_instance)(c);
        r
    }
}

fn run(dir: &Path, platform: &str, steps: usize) -> Result<(), String> {
    let ext = if platform.starts_with("win") {
        "dll"
    } else {
        "so"
    };
    let lib = dir
        .join("binaries")
        .join(platform)
        .join(format!("Mooring.{ext}"));
    let md = std::fs::read_to_string(dir.join("modelDescription.xml"))
        .map_err(|e| format!("modelDescription.xml: {e}"))?;
    let guid = md
        .split_once("guid=\"")
        .and_then(|(_, r)| r.split_once('"'))
        .map(|(g, _)| g)
        .ok_or("no guid in modelDescription.xml")?;
    let resources = std::path::absolute(dir.join("resources")).map_err(|e| e.to_string())?;
    let uri = CString::new(file_uri(&resources)).map_err(|e| e.to_string())?;
    let guid = CString::new(guid).map_err(|e| e.to_string())?;
    let fmu = Fmu::load(&lib)?;
    eprintln!("fmu-harness: {} with {uri:?}", lib.display());
    for model in [1, 2] {
        simulate(&fmu, &guid, &uri, model, steps).map_err(|e| format!("model {model}: {e}"))?;
    }
    Ok(())
}

type Trace = Vec<(String, f64)>;

fn read_trace(p: &Path) -> Result<Trace, String> {
    let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
    text.lines()
        .map(|l| {
            let (key, fx) = l.rsplit_once(' ').ok_or(format!("bad line `{l}`"))?;
            let fx: f64 = fx.parse().map_err(|e| format!("`{l}`: {e}"))?;
            Ok((key.to_string(), fx))
        })
        .collect()
}

/// Largest differences of one model's Fx between two traces.
#[derive(Default)]
struct Diff {
    steps: usize,
    /// max |Fx_a - Fx_b| / max(|Fx_a|, |Fx_b|, 1 N)
    pointwise: f64,
    /// max |Fx_a - Fx_b| [N]
    absolute: f64,
    /// max |Fx_a|, |Fx_b| [N]
    peak: f64,
}

/// Compares the traces; `tols[m - 1]` bounds model `m`'s difference: model 1 pointwise
/// relative, model 2 relative to the trace's peak |Fx| (see the module doc).
fn compare(a: &Path, b: &Path, tols: [f64; 2]) -> Result<bool, String> {
    let (ta, tb) = (read_trace(a)?, read_trace(b)?);
    if ta.len() != tb.len() || ta.is_empty() {
        return Err(format!("traces of {} and {} lines", ta.len(), tb.len()));
    }
    let mut diffs: [Diff; 2] = Default::default();
    for ((ka, fa), (kb, fb)) in ta.iter().zip(&tb) {
        if ka != kb {
            return Err(format!("lines `{ka}` and `{kb}` differ"));
        }
        if !fa.is_finite() || !fb.is_finite() {
            return Err(format!("{ka}: Fx {fa} and {fb}"));
        }
        let d = match ka.split(' ').next() {
            Some("1") => &mut diffs[0],
            Some("2") => &mut diffs[1],
            _ => return Err(format!("line `{ka}`: model neither 1 nor 2")),
        };
        let abs = (fa - fb).abs();
        d.steps += 1;
        d.pointwise = d.pointwise.max(abs / fa.abs().max(fb.abs()).max(1.0));
        d.absolute = d.absolute.max(abs);
        d.peak = d.peak.max(fa.abs()).max(fb.abs());
    }
    let mut ok = true;
    for (m, d) in diffs.iter().enumerate() {
        let of_peak = d.absolute / d.peak.max(1.0);
        let (measured, what) = if m == 0 {
            (d.pointwise, "pointwise relative")
        } else {
            (of_peak, "relative to the peak")
        };
        println!(
            "model {}: {} steps, largest difference of Fx: {:e} relative (pointwise), \
             {:e} N, {:e} of the peak |Fx| {:.0} N; bound {:e} {what}",
            m + 1,
            d.steps,
            d.pointwise,
            d.absolute,
            of_peak,
            d.peak,
            tols[m]
        );
        ok &= d.steps > 0 && measured <= tols[m];
    }
    Ok(ok)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let r = match args.get(1).map(String::as_str) {
        Some("run") if args.len() == 5 => match args[4].parse() {
            Ok(steps) => run(&PathBuf::from(&args[2]), &args[3], steps).map(|()| true),
            Err(e) => Err(format!("steps: {e}")),
        },
        Some("compare") if args.len() == 6 => match (args[4].parse(), args[5].parse()) {
            (Ok(t1), Ok(t2)) => compare(Path::new(&args[2]), Path::new(&args[3]), [t1, t2]),
            _ => Err(format!("tolerances `{}` `{}`", args[4], args[5])),
        },
        _ => Err(
            "usage: fmu-harness run <unpacked-fmu> <platform> <steps> | \
                  compare <trace-a> <trace-b> <rel-tol>"
                .into(),
        ),
    };
    match r {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("fmu-harness: traces differ beyond the tolerance");
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("fmu-harness: error: {e}");
            ExitCode::from(2)
        }
    }
}
