//! A host's logger for tests that call an FMU's C functions: the messages the FMU logs, with
//! their status, captured in a [`Log`] behind `componentEnvironment`.

use mooring_fmu::fmu::ffi::*;
use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

/// What the FMU logged through the host's callback.
#[derive(Default)]
pub struct Log(Mutex<Vec<(u32, String)>>);

impl Log {
    pub fn len(&self) -> usize {
        self.0.lock().unwrap().len()
    }
    pub fn errors_since(&self, n: usize) -> Vec<String> {
        self.0.lock().unwrap()[n..]
            .iter()
            .filter(|(s, _)| *s >= fmi2Status_fmi2Error)
            .map(|(_, m)| m.clone())
            .collect()
    }
    pub fn all(&self) -> Vec<String> {
        self.0
            .lock()
            .unwrap()
            .iter()
            .map(|(_, m)| m.clone())
            .collect()
    }
}

/// The host's logger. FMI declares it variadic (`printf`-like); a Rust function cannot be, so
/// this one takes the first variadic argument as a fixed `const char*` (the x86-64 and AArch64
/// calling conventions pass it in the same register either way). The FMU always calls it with
/// the format `"%s"` and one string; any other format is recorded as it is.
unsafe extern "C" fn capture_logger(
    env: *mut c_void,
    _instance: *const c_char,
    status: u32,
    _category: *const c_char,
    message: *const c_char,
    arg: *const c_char,
) {
    if env.is_null() || message.is_null() {
        return;
    }
    let log = unsafe { &*(env as *const Log) };
    let fmt = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    let text = if fmt == "%s" && !arg.is_null() {
        unsafe { CStr::from_ptr(arg) }
            .to_string_lossy()
            .into_owned()
    } else {
        fmt
    };
    log.0.lock().unwrap().push((status, text));
}

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        u32,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    type Variadic =
        unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, ...);
    // SAFETY: see capture_logger.
    let logger: fmi2CallbackLogger =
        Some(unsafe { std::mem::transmute::<Fixed, Variadic>(capture_logger as Fixed) });
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}
