//! The C ABI half of every exported function, generic over the model: pointers from the host
//! become slices and strings here (null -> `fmi2Error` with a logged reason, or NULL from
//! `fmi2Instantiate`), and every call runs inside `catch_unwind` (a panic becomes `fmi2Fatal`
//! with a logged message, never an unwind across the C ABI). [`crate::export_fmi2!`] expands
//! the `#[no_mangle]` functions that call these.
//!
//! # Safety
//! A caller must keep the pointer contracts of the FMI 2.0 standard (a component from
//! `fmi2Instantiate` of the same model, not yet freed; arrays of the stated length;
//! NUL-terminated strings; states from this FMU's state functions). Null pointers are
//! detected and refused; other invalid pointers cannot be.
#![allow(clippy::missing_safety_doc)]

use crate::ffi::*;
use crate::instance::{Instance, Status};
use crate::logger::Logger;
use crate::transitions::Function;
use crate::{Instantiation, Model};
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

mod calls;
mod states;
pub use calls::*;
pub use states::*;

type F = Function;

/// The C status of a [`Status`].
pub fn status(s: Status) -> fmi2Status {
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

/// Run `body` as function `f` on the instance behind `c` ([`Instance::call`]: the
/// transition table, then the body), catching panics.
///
/// # Safety
/// `c` is null or a live component of this model from [`instantiate`].
unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, String>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status_fmi2Error;
    }
    let inst = c as *mut Instance<M>;
    // SAFETY: a non-null fmi2Component is a pointer returned by `instantiate` (Box::into_raw
    // of an Instance<M>) that has not been freed; FMI 2.0 forbids concurrent calls on one
    // instance, so this is the only reference for the duration of the call.
    let r = catch_unwind(AssertUnwindSafe(|| unsafe { &mut *inst }.call(f, body)));
    match r {
        Ok(s) => status(s),
        Err(p) => {
            let msg = format!(
                "{}: internal error (panic): {}",
                f.name(),
                panic_message(&*p)
            );
            // SAFETY: as above; the panicking closure no longer holds its reference.
            let _ = catch_unwind(AssertUnwindSafe(|| unsafe { &mut *inst }.fatal(&msg)));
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

fn null(what: &str) -> String {
    format!("`{what}` is a null pointer")
}

/// A host string, `None` when null.
///
/// # Safety
/// `p` is null or a NUL-terminated string valid during the call.
unsafe fn host_str(p: fmi2String) -> Option<String> {
    // SAFETY: checked for null; the rest is promised by the caller.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

pub fn get_types_platform() -> fmi2String {
    c"default".as_ptr()
}

pub fn get_version() -> fmi2String {
    c"2.0".as_ptr()
}

pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        // SAFETY: the host passes `n_categories` C-string pointers.
        let cats = unsafe { host_slice(categories, n_categories) }.ok_or(null("categories"))?;
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            // SAFETY: a NUL-terminated string from the host, or null.
            names.push(unsafe { host_str(p) }.ok_or(null("categories[i]"))?);
        }
        i.set_debug_logging_body(logging_on != 0, &names)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2SetDebugLogging, body) }
}

pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null pointer to the host's callback struct, valid during the call;
        // it is copied, so the instance does not depend on the struct's lifetime.
        let cb = unsafe { *functions };
        // SAFETY: null or NUL-terminated strings from the host.
        let (name, guid, location) = unsafe {
            (
                host_str(instance_name),
                host_str(fmu_guid),
                host_str(fmu_resource_location),
            )
        };
        let logger = Logger::new(
            cb.logger,
            cb.componentEnvironment,
            name.as_deref().unwrap_or(""),
            logging_on != 0,
        );
        let checked = match (&name, &guid, &location) {
            (None, _, _) => Err("instanceName is a null pointer".to_string()),
            (Some(n), _, _) if n.is_empty() => Err("instanceName is empty".to_string()),
            _ if fmu_type != fmi2Type_fmi2CoSimulation => Err(format!(
                "this FMU supports Co-Simulation only (fmuType = {fmu_type} requested)"
            )),
            (_, None, _) => Err("fmuGUID is a null pointer".to_string()),
            (_, _, None) => Err("fmuResourceLocation is a null pointer".to_string()),
            (Some(n), Some(g), Some(l)) => M::instantiate(&Instantiation {
                instance_name: n,
                guid: g,
                resource_location: l,
                logger: &logger,
            }),
        };
        match checked {
            Ok(model) => Box::into_raw(Box::new(Instance::new(model, logger))) as fmi2Component,
            Err(msg) => {
                logger.error(false, &format!("{}: {msg}", F::fmi2Instantiate.name()));
                std::ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a pointer from `instantiate`'s Box::into_raw, freed exactly once (the host
        // must not use it afterwards).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }));
}

/// A function whose body needs no pointer.
unsafe fn simple<M: Model>(
    c: fmi2Component,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Result<Status, String>,
) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, f, body) }
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    // SAFETY: `c` as the caller promises.
    unsafe {
        simple::<M>(c, F::fmi2SetupExperiment, |i| {
            i.setup_experiment_body(start_time, stop)
        })
    }
}

/// A getter: `nvr` value references in, room for `nvr` values out.
unsafe fn get<M: Model, C>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut C,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [C]) -> Result<Status, String>,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        // SAFETY: the host passes `nvr` value references and room for `nvr` values.
        let (Some(vrs), Some(out)) = (unsafe { host_slice(vr, nvr) }, unsafe {
            host_slice_mut(value, nvr)
        }) else {
            return Err(null("vr or value"));
        };
        get(i, vrs, out)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, f, body) }
}

/// A setter: `nvr` value references and `nvr` values in.
unsafe fn set<M: Model, C>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const C,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[C]) -> Result<Status, String>,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        // SAFETY: the host passes `nvr` value references and `nvr` values.
        let (Some(vrs), Some(vals)) = (unsafe { host_slice(vr, nvr) }, unsafe {
            host_slice(value, nvr)
        }) else {
            return Err(null("vr or value"));
        };
        set(i, vrs, vals)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, f, body) }
}

/// String variables: the slave serves none; any value reference is unknown.
unsafe fn string_access<M: Model>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value_is_null: bool,
) -> fmi2Status {
    let body = move |_: &mut Instance<M>| {
        // SAFETY: the host passes `nvr` value references.
        let vrs = unsafe { host_slice(vr, nvr) }.ok_or(null("vr or value"))?;
        if value_is_null && nvr > 0 {
            return Err(null("vr or value"));
        }
        crate::unknown("String", vrs).map(|()| Status::Ok)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, f, body) }
}

pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe { simple::<M>(c, F::fmi2DoStep, |i| i.do_step_body(t, h)) }
}

/// A function this slave does not provide (the capability flag says so): refused in every
/// state that allows it.
unsafe fn refuse<M: Model>(c: fmi2Component, f: Function, why: &'static str) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe { simple::<M>(c, f, move |_| Err(why.to_string())) }
}

/// A status getter: `get` gives the value, or why it is not available (`fmi2Discard`).
unsafe fn status_getter<M: Model, T>(
    c: fmi2Component,
    f: Function,
    value: *mut T,
    get: impl FnOnce(&Instance<M>) -> Result<T, String>,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        if value.is_null() {
            return Err(null("value"));
        }
        match get(i) {
            Ok(v) => {
                // SAFETY: non-null pointer to the host's variable.
                unsafe { *value = v };
                Ok(Status::Ok)
            }
            Err(msg) => {
                // Not an error of the simulation: the status is not available.
                i.logger.warning(&format!("{}: {msg}", f.name()));
                Ok(Status::Discard)
            }
        }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, f, body) }
}
