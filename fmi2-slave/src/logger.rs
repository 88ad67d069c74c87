//! The host's logger callback, with the FMU's log categories.
//!
//! The callback is a variadic C function that formats its `message` argument like `printf`.
//! Every call passes the fixed format `"%s"` and the message as the one argument, so a message
//! that contains `%` (e.g. a file name from the host) cannot be read as a format specifier.

use crate::ffi::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use std::ffi::CString;

/// The log categories declared in `modelDescription.xml`, in its order.
pub const CATEGORIES: [&str; 4] = ["logStatusError", "logStatusWarning", "logEvents", "logAll"];

/// Index of a category in [`CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    Events = 2,
    All = 3,
}

/// A logger bound to one instance: callback, environment pointer, instance name, and which
/// categories are enabled.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; 4],
}

// SAFETY: the environment pointer is an opaque value handed back to the host's callback; the
// FMU never dereferences it. FMI 2.0 lets a host use an instance from one thread at a time,
// which is what `Send` allows.
unsafe impl Send for Logger {}

/// A C string from arbitrary text: interior NULs become `?`.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

impl Logger {
    /// A logger for `instance_name`; `logging_on` enables every category (as
    /// `fmi2Instantiate`'s `loggingOn` does).
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            enabled: [logging_on; 4],
        }
    }

    /// A logger that never calls anything (tests and benchmarks).
    pub fn silent() -> Logger {
        Logger::new(None, std::ptr::null_mut(), "", false)
    }

    /// `fmi2SetDebugLogging`: with no categories, switch all; otherwise the named ones.
    /// Returns the names that are not categories of this FMU.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Vec<String> {
        if categories.is_empty() {
            self.enabled = [on; 4];
            return Vec::new();
        }
        let mut unknown = Vec::new();
        for c in categories {
            match CATEGORIES.iter().position(|k| k == c) {
                Some(i) => self.enabled[i] = on,
                None => unknown.push(c.clone()),
            }
        }
        unknown
    }

    /// Whether messages of `category` are passed to the host.
    pub fn enabled(&self, category: Category) -> bool {
        self.enabled[category as usize] || self.enabled[Category::All as usize]
    }

    /// Log an error. Errors are always passed to the host (they explain a returned
    /// `fmi2Error`/`fmi2Fatal`), under the category `logStatusError`.
    pub fn error(&self, fatal: bool, message: &str) {
        let status = if fatal {
            fmi2Status_fmi2Fatal
        } else {
            fmi2Status_fmi2Error
        };
        self.emit(status, Category::StatusError, message);
    }

    /// Log a warning (always passed on), category `logStatusWarning`.
    pub fn warning(&self, message: &str) {
        self.emit(fmi2Status_fmi2Warning, Category::StatusWarning, message);
    }

    /// Log an event (state change), category `logEvents`, only when enabled.
    pub fn event(&self, message: &str) {
        if self.enabled(Category::Events) {
            self.emit(fmi2Status_fmi2OK, Category::Events, message);
        }
    }

    fn emit(&self, status: fmi2Status, category: Category, message: &str) {
        let Some(cb) = self.callback else { return };
        let msg = c_string(message);
        let cat = c_string(CATEGORIES[category as usize]);
        // SAFETY: `cb` is the host's fmi2CallbackLogger. All pointers passed are valid,
        // NUL-terminated C strings that outlive the call; the format is the literal "%s"
        // with exactly one `char*` argument, which is what a printf-style callee reads.
        unsafe {
            cb(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}
