//! The C ABI: every function FMI 2.0 requires of a co-simulation FMU, and nothing else.
//!
//! Each function checks its pointers (null -> `fmi2Error`, or NULL from `fmi2Instantiate`),
//! runs inside `catch_unwind` (a panic becomes `fmi2Fatal` with a logged message, never an
//! unwind across the C ABI), and is checked against the `fmi-sys` typedef at compile time.
//!
//! # Safety
//! The functions are `unsafe`: a caller must keep the pointer contracts of the FMI 2.0
//! standard (a component from `fmi2Instantiate` not yet freed, arrays of the stated length,
//! NUL-terminated strings, states from this FMU's state functions). Null pointers are
//! detected and refused; other invalid pointers cannot be.
#![allow(clippy::missing_safety_doc)]

use super::ffi::*;
use super::instance::{Instance, Status};
use super::logger::Logger;
use super::models;
use super::resources;
use super::state::Snapshot;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Compile-time check of an exported function against the `fmi-sys` typedef (in the test
/// build, where `fmi-sys` is available; see [`super::ffi`] for why the library does not link it).
macro_rules! abi_check {
    ($f:ident, $t:ident) => {
        #[cfg(test)]
        const _: fmi_sys::fmi2::$t = Some($f);
    };
}

fn status(s: Status) -> fmi2Status {
    match s {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `f` on the instance behind `c`, catching panics.
fn with_instance(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status_fmi2Error;
    }
    let inst = c as *mut Instance;
    // SAFETY: a non-null fmi2Component is a pointer returned by fmi2Instantiate (Box::into_raw
    // of an Instance) that has not been freed; FMI 2.0 forbids concurrent calls on one
    // instance, so this is the only reference for the duration of the call.
    let r = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut *inst })));
    match r {
        Ok(s) => status(s),
        Err(p) => {
            let msg = format!("{function}: internal error (panic): {}", panic_message(&*p));
            // SAFETY: as above; the panicking closure no longer holds its reference.
            let caught = catch_unwind(AssertUnwindSafe(|| unsafe { &mut *inst }.fatal(&msg)));
            let _ = caught;
            fmi2Status_fmi2Fatal
        }
    }
}

/// A slice from a host pointer and count; `None` when the pointer is null with `n > 0` or the
/// count is impossible.
///
/// # Safety
/// When non-null, `p` must point to `n` valid `T` for the duration of the call.
unsafe fn host_slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-null, count bounded, validity promised by the caller.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// As [`host_slice`], for writing.
unsafe fn host_slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: non-null, count bounded, validity and exclusivity promised by the caller.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn null_argument(i: &mut Instance, function: &str, what: &str) -> Status {
    i.fail(&format!("{function}: `{what}` is a null pointer"))
}

// ---------------------------------------------------------------------------------------------
// Common functions

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}
abi_check!(fmi2GetTypesPlatform, fmi2GetTypesPlatformTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}
abi_check!(fmi2GetVersion, fmi2GetVersionTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", |i| {
        if let Err(s) = i.check_not_fatal("fmi2SetDebugLogging") {
            return s;
        }
        // SAFETY: the host passes `n_categories` C-string pointers.
        let Some(cats) = (unsafe { host_slice(categories, n_categories) }) else {
            return null_argument(i, "fmi2SetDebugLogging", "categories");
        };
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            if p.is_null() {
                return null_argument(i, "fmi2SetDebugLogging", "categories[i]");
            }
            // SAFETY: non-null, NUL-terminated string from the host, valid during the call.
            names.push(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned());
        }
        let unknown = i.logger.set_debug_logging(logging_on != 0, &names);
        if unknown.is_empty() {
            Status::Ok
        } else {
            i.logger.warning(&format!(
                "fmi2SetDebugLogging: unknown log categories ignored: {} (known: {})",
                unknown.join(", "),
                super::logger::CATEGORIES.join(", ")
            ));
            Status::Warning
        }
    })
}
abi_check!(fmi2SetDebugLogging, fmi2SetDebugLoggingTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null pointer to the host's callback struct, valid during the call;
        // it is copied, so the instance does not depend on the struct's lifetime.
        let cb = unsafe { *functions };
        // SAFETY: checked for null; a NUL-terminated string from the host.
        let name = (!instance_name.is_null()).then(|| {
            unsafe { CStr::from_ptr(instance_name) }
                .to_string_lossy()
                .into_owned()
        });
        let logger = Logger::new(
            cb.logger,
            cb.componentEnvironment,
            name.as_deref().unwrap_or(""),
            logging_on != 0,
        );
        match instantiate(name, fmu_type, fmu_guid, fmu_resource_location, logger) {
            Ok(inst) => Box::into_raw(Box::new(inst)) as fmi2Component,
            Err((logger, msg)) => {
                logger.error(false, &format!("fmi2Instantiate: {msg}"));
                std::ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}
abi_check!(fmi2Instantiate, fmi2InstantiateTYPE);

fn instantiate(
    name: Option<String>,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    location: fmi2String,
    logger: Logger,
) -> Result<Instance, (Logger, String)> {
    let fail = |logger, msg: String| Err((logger, msg));
    match name {
        None => return fail(logger, "instanceName is a null pointer".into()),
        Some(n) if n.is_empty() => return fail(logger, "instanceName is empty".into()),
        Some(_) => {}
    }
    if fmu_type != fmi2Type_fmi2CoSimulation {
        return fail(
            logger,
            format!("this FMU supports Co-Simulation only (fmuType = {fmu_type} requested)"),
        );
    }
    if fmu_guid.is_null() {
        return fail(logger, "fmuGUID is a null pointer".into());
    }
    if location.is_null() {
        return fail(logger, "fmuResourceLocation is a null pointer".into());
    }
    // SAFETY: both checked for null; NUL-terminated strings from the host.
    let (guid, location) = unsafe {
        (
            CStr::from_ptr(fmu_guid).to_string_lossy().into_owned(),
            CStr::from_ptr(location).to_string_lossy().into_owned(),
        )
    };
    let dir = match resources::resource_dir(&location) {
        Ok(d) => d,
        Err(e) => return fail(logger, e),
    };
    let files = match resources::read_resources(&dir) {
        Ok(f) => f,
        Err(e) => return fail(logger, e),
    };
    let factory = match models::factory(&files) {
        Ok(f) => f,
        Err(e) => return fail(logger, e),
    };
    let want = resources::guid(&files.system, &files.coefficients);
    if guid != want {
        return fail(
            logger,
            format!(
                "GUID mismatch: the host passed {guid}, the resources in {} belong to {want}",
                dir.display()
            ),
        );
    }
    let inst = Instance::new(factory, logger);
    inst.logger
        .event(&format!("instantiated from {}", dir.display()));
    Ok(inst)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a pointer from fmi2Instantiate's Box::into_raw, freed exactly once (the host
        // must not use it afterwards).
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    }));
}
abi_check!(fmi2FreeInstance, fmi2FreeInstanceTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |i| {
        i.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}
abi_check!(fmi2SetupExperiment, fmi2SetupExperimentTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        Instance::enter_initialization_mode,
    )
}
abi_check!(fmi2EnterInitializationMode, fmi2EnterInitializationModeTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2ExitInitializationMode",
        Instance::exit_initialization_mode,
    )
}
abi_check!(fmi2ExitInitializationMode, fmi2ExitInitializationModeTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", Instance::terminate)
}
abi_check!(fmi2Terminate, fmi2TerminateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", Instance::reset)
}
abi_check!(fmi2Reset, fmi2ResetTYPE);

/// Shared body of the getters: checks the pointers, then `get`.
fn getter<T: Copy>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    get: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> Status,
) -> fmi2Status {
    with_instance(c, function, |i| {
        // SAFETY: the host passes `nvr` value references and room for `nvr` values.
        let (Some(vrs), Some(out)) = (unsafe { host_slice(vr, nvr) }, unsafe {
            host_slice_mut(value, nvr)
        }) else {
            return null_argument(i, function, "vr or value");
        };
        get(i, vrs, out)
    })
}

/// Shared body of the setters.
fn setter<T: Copy>(
    c: fmi2Component,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut Instance, &[u32], &[T]) -> Status,
) -> fmi2Status {
    with_instance(c, function, |i| {
        // SAFETY: the host passes `nvr` value references and `nvr` values.
        let (Some(vrs), Some(vals)) = (unsafe { host_slice(vr, nvr) }, unsafe {
            host_slice(value, nvr)
        }) else {
            return null_argument(i, function, "vr or value");
        };
        set(i, vrs, vals)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    getter(c, "fmi2GetReal", vr, nvr, value, Instance::get_real)
}
abi_check!(fmi2GetReal, fmi2GetRealTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    getter(c, "fmi2GetInteger", vr, nvr, value, Instance::get_integer)
}
abi_check!(fmi2GetInteger, fmi2GetIntegerTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    getter(c, "fmi2GetBoolean", vr, nvr, value, |i, vrs, out| {
        let mut b = vec![false; vrs.len()];
        let s = i.get_boolean(vrs, &mut b);
        if s == Status::Ok {
            for (o, v) in out.iter_mut().zip(b) {
                *o = fmi2Boolean::from(v);
            }
        }
        s
    })
}
abi_check!(fmi2GetBoolean, fmi2GetBooleanTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    getter(c, "fmi2GetString", vr, nvr, value, |i, vrs, _| {
        i.string_access("fmi2GetString", vrs)
    })
}
abi_check!(fmi2GetString, fmi2GetStringTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    setter(c, "fmi2SetReal", vr, nvr, value, Instance::set_real)
}
abi_check!(fmi2SetReal, fmi2SetRealTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    setter(c, "fmi2SetInteger", vr, nvr, value, Instance::set_integer)
}
abi_check!(fmi2SetInteger, fmi2SetIntegerTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    setter(c, "fmi2SetBoolean", vr, nvr, value, |i, vrs, vals| {
        let b: Vec<bool> = vals.iter().map(|v| *v != 0).collect();
        i.set_boolean(vrs, &b)
    })
}
abi_check!(fmi2SetBoolean, fmi2SetBooleanTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    setter(c, "fmi2SetString", vr, nvr, value, |i, vrs, _| {
        i.string_access("fmi2SetString", vrs)
    })
}
abi_check!(fmi2SetString, fmi2SetStringTYPE);

// ---------------------------------------------------------------------------------------------
// FMU states

/// The allocation behind an `fmi2FMUstate`, tagged so that a foreign pointer is recognised
/// in the common cases (null, another FMU's state, a state already freed and reused).
struct StateBox {
    tag: u64,
    snapshot: Snapshot,
}

const STATE_TAG: u64 = 0x4d4f_4f52_5354_4154; // "MOORSTAT"

/// The snapshot behind a state pointer, or `None` when it is null or not ours.
///
/// # Safety
/// `p` must be null or a pointer produced by this library's state functions and not freed.
unsafe fn state_ref<'a>(p: fmi2FMUstate) -> Option<&'a mut StateBox> {
    if p.is_null() {
        return None;
    }
    // SAFETY: promised by the caller.
    let b = unsafe { &mut *(p as *mut StateBox) };
    (b.tag == STATE_TAG).then_some(b)
}

/// Store `snap` in `*slot`: reuse the state already there (FMI 2.0: a non-null `*FMUstate`
/// is a previously returned state to be overwritten) or allocate a new one.
///
/// # Safety
/// `*slot` must be null or a live state of this library.
unsafe fn store_state(
    i: &mut Instance,
    function: &str,
    slot: *mut fmi2FMUstate,
    snap: Snapshot,
) -> Status {
    // SAFETY: `slot` is non-null (checked by the callers) and points to the host's variable.
    let current = unsafe { *slot };
    if current.is_null() {
        let b = Box::new(StateBox {
            tag: STATE_TAG,
            snapshot: snap,
        });
        // SAFETY: as above.
        unsafe { *slot = Box::into_raw(b) as fmi2FMUstate };
        return Status::Ok;
    }
    // SAFETY: promised by the caller.
    match unsafe { state_ref(current) } {
        Some(b) => {
            b.snapshot = snap;
            Status::Ok
        }
        None => i.fail(&format!("{function}: *FMUstate is not a state of this FMU")),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2GetFMUstate", |i| {
        if state.is_null() {
            return null_argument(i, "fmi2GetFMUstate", "FMUstate");
        }
        let snap = match i.snapshot() {
            Ok(s) => s,
            Err(s) => return s,
        };
        // SAFETY: `state` is non-null; `*state` is null or a state this library returned.
        unsafe { store_state(i, "fmi2GetFMUstate", state, snap) }
    })
}
abi_check!(fmi2GetFMUstate, fmi2GetFMUstateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2SetFMUstate", |i| {
        // SAFETY: null or a state this library returned and the host has not freed.
        match unsafe { state_ref(state) } {
            Some(b) => {
                let snap = b.snapshot.clone();
                i.restore(&snap)
            }
            None => i.fail("fmi2SetFMUstate: FMUstate is null or not a state of this FMU"),
        }
    })
}
abi_check!(fmi2SetFMUstate, fmi2SetFMUstateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", |i| {
        if state.is_null() {
            return null_argument(i, "fmi2FreeFMUstate", "FMUstate");
        }
        // SAFETY: non-null pointer to the host's variable.
        let p = unsafe { *state };
        if p.is_null() {
            return Status::Ok; // nothing to free
        }
        // SAFETY: a state this library returned and the host has not freed.
        if unsafe { state_ref(p) }.is_none() {
            return i.fail("fmi2FreeFMUstate: *FMUstate is not a state of this FMU");
        }
        // SAFETY: allocated by Box::into_raw in store_state/deserialize; freed once, and the
        // tag is cleared first so a stale copy of the pointer is recognised as foreign if the
        // memory is still readable.
        unsafe {
            let mut b = Box::from_raw(p as *mut StateBox);
            b.tag = 0;
            drop(b);
            *state = std::ptr::null_mut();
        }
        Status::Ok
    })
}
abi_check!(fmi2FreeFMUstate, fmi2FreeFMUstateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", |i| {
        if let Err(s) = i.check_state_call("fmi2SerializedFMUstateSize") {
            return s;
        }
        if size.is_null() {
            return null_argument(i, "fmi2SerializedFMUstateSize", "size");
        }
        // SAFETY: null or a live state of this library.
        let Some(b) = (unsafe { state_ref(state) }) else {
            return i
                .fail("fmi2SerializedFMUstateSize: FMUstate is null or not a state of this FMU");
        };
        // SAFETY: non-null pointer to the host's variable.
        unsafe { *size = b.snapshot.to_bytes().len() };
        Status::Ok
    })
}
abi_check!(fmi2SerializedFMUstateSize, fmi2SerializedFMUstateSizeTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", |i| {
        if let Err(s) = i.check_state_call("fmi2SerializeFMUstate") {
            return s;
        }
        // SAFETY: null or a live state of this library.
        let Some(b) = (unsafe { state_ref(state) }) else {
            return i.fail("fmi2SerializeFMUstate: FMUstate is null or not a state of this FMU");
        };
        let bytes = b.snapshot.to_bytes();
        if size != bytes.len() {
            return i.fail(&format!(
                "fmi2SerializeFMUstate: size {size} differs from fmi2SerializedFMUstateSize ({})",
                bytes.len()
            ));
        }
        // SAFETY: the host provides `size` writable bytes.
        let Some(out) = (unsafe { host_slice_mut(serialized as *mut u8, size) }) else {
            return null_argument(i, "fmi2SerializeFMUstate", "serializedState");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}
abi_check!(fmi2SerializeFMUstate, fmi2SerializeFMUstateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", |i| {
        if let Err(s) = i.check_state_call("fmi2DeSerializeFMUstate") {
            return s;
        }
        if state.is_null() {
            return null_argument(i, "fmi2DeSerializeFMUstate", "FMUstate");
        }
        // SAFETY: the host provides `size` readable bytes.
        let Some(bytes) = (unsafe { host_slice(serialized as *const u8, size) }) else {
            return null_argument(i, "fmi2DeSerializeFMUstate", "serializedState");
        };
        let (fp, n) = i.state_format();
        let snap = match Snapshot::from_bytes(bytes, fp, n) {
            Ok(s) => s,
            Err(e) => return i.fail(&format!("fmi2DeSerializeFMUstate: {e}")),
        };
        // SAFETY: `state` non-null; `*state` null or a live state of this library.
        unsafe { store_state(i, "fmi2DeSerializeFMUstate", state, snap) }
    })
}
abi_check!(fmi2DeSerializeFMUstate, fmi2DeSerializeFMUstateTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetDirectionalDerivative", |i| {
        i.fail(
            "fmi2GetDirectionalDerivative: not provided by this FMU \
             (providesDirectionalDerivative=\"false\")",
        )
    })
}
abi_check!(
    fmi2GetDirectionalDerivative,
    fmi2GetDirectionalDerivativeTYPE
);

// ---------------------------------------------------------------------------------------------
// Co-simulation functions

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetRealInputDerivatives", |i| {
        i.fail(
            "fmi2SetRealInputDerivatives: this FMU does not interpolate inputs \
             (canInterpolateInputs=\"false\"); give the acceleration as the input `a`",
        )
    })
}
abi_check!(fmi2SetRealInputDerivatives, fmi2SetRealInputDerivativesTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetRealOutputDerivatives", |i| {
        i.fail("fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0 for this FMU")
    })
}
abi_check!(
    fmi2GetRealOutputDerivatives,
    fmi2GetRealOutputDerivativesTYPE
);

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", |i| {
        i.do_step(current_communication_point, communication_step_size)
    })
}
abi_check!(fmi2DoStep, fmi2DoStepTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2CancelStep", |i| {
        i.fail("fmi2CancelStep: no asynchronous step is pending (fmi2DoStep never returns fmi2Pending)")
    })
}
abi_check!(fmi2CancelStep, fmi2CancelStepTYPE);

/// Shared body of the status getters.
fn status_getter<T>(
    c: fmi2Component,
    function: &str,
    value: *mut T,
    get: impl FnOnce(&mut Instance) -> Result<T, String>,
) -> fmi2Status {
    with_instance(c, function, |i| {
        if let Err(s) = i.check_status_call(function) {
            return s;
        }
        if value.is_null() {
            return null_argument(i, function, "value");
        }
        match get(i) {
            Ok(v) => {
                // SAFETY: non-null pointer to the host's variable.
                unsafe { *value = v };
                Status::Ok
            }
            Err(msg) => {
                // Not an error of the simulation: the status is not available (Discard).
                i.logger.warning(&format!("{function}: {msg}"));
                Status::Discard
            }
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    status_getter(c, "fmi2GetStatus", value, |i| {
        if s == fmi2StatusKind_fmi2DoStepStatus {
            Ok(status(i.last_step_status()))
        } else {
            Err(format!(
                "status kind {s} is not available (only fmi2DoStepStatus)"
            ))
        }
    })
}
abi_check!(fmi2GetStatus, fmi2GetStatusTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    status_getter(c, "fmi2GetRealStatus", value, |i| {
        if s == fmi2StatusKind_fmi2LastSuccessfulTime {
            Ok(i.time())
        } else {
            Err(format!(
                "status kind {s} is not available (only fmi2LastSuccessfulTime)"
            ))
        }
    })
}
abi_check!(fmi2GetRealStatus, fmi2GetRealStatusTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_getter(c, "fmi2GetIntegerStatus", value, |_| {
        Err::<fmi2Integer, _>(format!("status kind {s}: this FMU has no Integer status"))
    })
}
abi_check!(fmi2GetIntegerStatus, fmi2GetIntegerStatusTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status_getter(c, "fmi2GetBooleanStatus", value, |_| {
        if s == fmi2StatusKind_fmi2Terminated {
            Ok(0) // the FMU never asks the master to terminate
        } else {
            Err(format!(
                "status kind {s} is not available (only fmi2Terminated)"
            ))
        }
    })
}
abi_check!(fmi2GetBooleanStatus, fmi2GetBooleanStatusTYPE);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    status_getter(c, "fmi2GetStringStatus", value, |_| {
        if s == fmi2StatusKind_fmi2PendingStatus {
            Ok(c"no asynchronous step".as_ptr())
        } else {
            Err(format!(
                "status kind {s} is not available (only fmi2PendingStatus)"
            ))
        }
    })
}
abi_check!(fmi2GetStringStatus, fmi2GetStringStatusTYPE);

#[cfg(test)]
mod tests {
    use super::*;
    use std::ptr::{null, null_mut};

    #[test]
    fn null_component_is_an_error_not_a_crash() {
        // SAFETY: null pointers are what is tested; the functions must refuse them.
        unsafe {
            assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 1), fmi2Status_fmi2Error);
            assert_eq!(
                fmi2GetReal(null_mut(), null(), 1, null_mut()),
                fmi2Status_fmi2Error
            );
            assert_eq!(fmi2Reset(null_mut()), fmi2Status_fmi2Error);
            assert_eq!(
                fmi2SetFMUstate(null_mut(), null_mut()),
                fmi2Status_fmi2Error
            );
            fmi2FreeInstance(null_mut());
        }
    }

    #[test]
    fn instantiate_refuses_bad_arguments() {
        let name = c"i";
        let guid = c"{x}";
        let here = c"file:///nonexistent-mooring-dir/resources";
        let cb = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        };
        // SAFETY: valid or null pointers, as each case states.
        unsafe {
            let co = fmi2Type_fmi2CoSimulation;
            assert!(fmi2Instantiate(
                name.as_ptr(),
                co,
                guid.as_ptr(),
                here.as_ptr(),
                null(),
                0,
                0
            )
            .is_null());
            assert!(fmi2Instantiate(null(), co, guid.as_ptr(), here.as_ptr(), &cb, 0, 0).is_null());
            assert!(fmi2Instantiate(name.as_ptr(), co, null(), here.as_ptr(), &cb, 0, 0).is_null());
            assert!(fmi2Instantiate(name.as_ptr(), co, guid.as_ptr(), null(), &cb, 0, 0).is_null());
            assert!(
                fmi2Instantiate(name.as_ptr(), co, guid.as_ptr(), here.as_ptr(), &cb, 0, 0)
                    .is_null()
            );
            let me = fmi2Type_fmi2ModelExchange;
            assert!(
                fmi2Instantiate(name.as_ptr(), me, guid.as_ptr(), here.as_ptr(), &cb, 0, 0)
                    .is_null()
            );
        }
    }

    #[test]
    fn instance_calls_through_the_abi() {
        let inst =
            Box::into_raw(Box::new(super::super::instance::tests::instance())) as fmi2Component;
        // SAFETY: `inst` is a live Instance from Box::into_raw, freed at the end; all arrays
        // have the stated lengths.
        unsafe {
            assert_eq!(fmi2EnterInitializationMode(inst), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status_fmi2OK);
            // null value array with n > 0: error
            let vr = [0u32];
            assert_eq!(
                fmi2SetReal(inst, vr.as_ptr(), 1, null()),
                fmi2Status_fmi2Error
            );
            assert_eq!(fmi2Reset(inst), fmi2Status_fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(inst), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(inst), fmi2Status_fmi2OK);
            // a state round trip through bytes
            let mut st: fmi2FMUstate = null_mut();
            assert_eq!(fmi2GetFMUstate(inst, &mut st), fmi2Status_fmi2OK);
            let mut size = 0usize;
            assert_eq!(
                fmi2SerializedFMUstateSize(inst, st, &mut size),
                fmi2Status_fmi2OK
            );
            let mut buf = vec![0 as fmi2Byte; size];
            assert_eq!(
                fmi2SerializeFMUstate(inst, st, buf.as_mut_ptr(), size),
                fmi2Status_fmi2OK
            );
            assert_eq!(
                fmi2SerializeFMUstate(inst, st, buf.as_mut_ptr(), size - 1),
                fmi2Status_fmi2Error,
                "a wrong size is refused"
            );
            assert_eq!(fmi2Reset(inst), fmi2Status_fmi2OK);
            let mut st2: fmi2FMUstate = null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(inst, buf.as_ptr(), size, &mut st2),
                fmi2Status_fmi2OK
            );
            assert_eq!(fmi2SetFMUstate(inst, st2), fmi2Status_fmi2OK);
            assert_eq!(fmi2DoStep(inst, 0.0, 0.1, 1), fmi2Status_fmi2OK);
            let mut t = 0.0;
            assert_eq!(
                fmi2GetRealStatus(inst, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
                fmi2Status_fmi2OK
            );
            assert!((t - 0.1).abs() < 1e-15);
            // unknown categories: a warning
            let cat = [c"logNothing".as_ptr()];
            assert_eq!(
                fmi2SetDebugLogging(inst, 1, 1, cat.as_ptr()),
                fmi2Status_fmi2Warning
            );
            assert_eq!(fmi2FreeFMUstate(inst, &mut st), fmi2Status_fmi2OK);
            assert!(st.is_null());
            assert_eq!(fmi2FreeFMUstate(inst, &mut st2), fmi2Status_fmi2OK);
            fmi2FreeInstance(inst);
        }
    }
}
