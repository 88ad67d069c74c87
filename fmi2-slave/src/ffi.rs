//! The FMI 2.0 C types (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), as the exported
//! functions use them.
//!
//! They are the same definitions as `fmi-sys`'s bindgen output (type aliases of the same
//! primitive types, a `repr(C)` struct of the same layout). The library does not link
//! `fmi-sys` itself: rustc exports every `#[no_mangle]` function of every linked crate from a
//! cdylib, and `fmi-sys` has one (`callback_log`, for its importer side), which would leak into
//! the FMU's symbol table. This crate's test build (`__fmi2_abi_check!` in `export.rs`, for the
//! test model's expansion of `export_fmi2!`) checks every exported function against the
//! `fmi-sys` typedef at compile time (`const _: fmi2DoStepTYPE = Some(fmi2DoStep);`) and this
//! struct's layout against `fmi-sys`'s.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub type fmi2Status = c_uint;
pub const fmi2Status_fmi2OK: fmi2Status = 0;
pub const fmi2Status_fmi2Warning: fmi2Status = 1;
pub const fmi2Status_fmi2Discard: fmi2Status = 2;
pub const fmi2Status_fmi2Error: fmi2Status = 3;
pub const fmi2Status_fmi2Fatal: fmi2Status = 4;

pub type fmi2Type = c_uint;
pub const fmi2Type_fmi2ModelExchange: fmi2Type = 0;
pub const fmi2Type_fmi2CoSimulation: fmi2Type = 1;

pub type fmi2StatusKind = c_uint;
pub const fmi2StatusKind_fmi2DoStepStatus: fmi2StatusKind = 0;
pub const fmi2StatusKind_fmi2PendingStatus: fmi2StatusKind = 1;
pub const fmi2StatusKind_fmi2LastSuccessfulTime: fmi2StatusKind = 2;
pub const fmi2StatusKind_fmi2Terminated: fmi2StatusKind = 3;

/// The host's logger: `printf`-style, variadic.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// In the test build the struct is `fmi-sys`'s own, so that the signature checks of
/// `fmi2Instantiate` compare identical types; `own_struct_has_fmi_sys_layout` checks that the
/// shipped definition below has the same layout.
#[cfg(test)]
pub use fmi_sys::fmi2::fmi2CallbackFunctions;
#[cfg(not(test))]
pub use own::fmi2CallbackFunctions;

mod own {
    use super::*;
    /// `fmi2CallbackFunctions`.
    #[repr(C)]
    #[derive(Debug, Copy, Clone)]
    pub struct fmi2CallbackFunctions {
        pub logger: fmi2CallbackLogger,
        pub allocateMemory: fmi2CallbackAllocateMemory,
        pub freeMemory: fmi2CallbackFreeMemory,
        pub stepFinished: fmi2StepFinished,
        pub componentEnvironment: fmi2ComponentEnvironment,
    }
}

#[cfg(test)]
mod tests {
    use std::mem::{align_of, offset_of, size_of};
    type Own = super::own::fmi2CallbackFunctions;
    type Sys = fmi_sys::fmi2::fmi2CallbackFunctions;

    #[test]
    fn own_struct_has_fmi_sys_layout() {
        assert_eq!(size_of::<Own>(), size_of::<Sys>());
        assert_eq!(align_of::<Own>(), align_of::<Sys>());
        assert_eq!(offset_of!(Own, logger), offset_of!(Sys, logger));
        assert_eq!(
            offset_of!(Own, allocateMemory),
            offset_of!(Sys, allocateMemory)
        );
        assert_eq!(offset_of!(Own, freeMemory), offset_of!(Sys, freeMemory));
        assert_eq!(offset_of!(Own, stepFinished), offset_of!(Sys, stepFinished));
        assert_eq!(
            offset_of!(Own, componentEnvironment),
            offset_of!(Sys, componentEnvironment)
        );
        // Field types: each assignment compiles only if the types are identical.
        let sys: Sys = unsafe { std::mem::zeroed() };
        let _own = Own {
            logger: sys.logger,
            allocateMemory: sys.allocateMemory,
            freeMemory: sys.freeMemory,
            stepFinished: sys.stepFinished,
            componentEnvironment: sys.componentEnvironment,
        };
        // And the primitive typedefs are the same types as fmi-sys's.
        let _: fmi_sys::fmi2::fmi2Status = super::fmi2Status_fmi2Fatal;
        assert_eq!(
            super::fmi2Status_fmi2Fatal,
            fmi_sys::fmi2::fmi2Status_fmi2Fatal
        );
        assert_eq!(
            super::fmi2Type_fmi2CoSimulation,
            fmi_sys::fmi2::fmi2Type_fmi2CoSimulation
        );
        assert_eq!(
            super::fmi2StatusKind_fmi2LastSuccessfulTime,
            fmi_sys::fmi2::fmi2StatusKind_fmi2LastSuccessfulTime
        );
    }
}
