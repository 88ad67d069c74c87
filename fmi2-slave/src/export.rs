//! [`export_fmi2!`]: the 34 exported functions of an FMU, for one [`crate::Model`].
//!
//! Expanded in the cdylib crate (`fmi2_slave::export_fmi2!(MyModel);` in any module), each
//! function is a `#[no_mangle] pub unsafe extern "C" fn` whose body calls the generic code in
//! [`crate::abi`]. In this crate's test build, `__fmi2_abi_check!` checks every signature
//! against the `fmi-sys` typedef at compile time (`const _: fmi2DoStepTYPE = Some(fmi2DoStep);`);
//! elsewhere it expands to nothing (`fmi-sys` is a dev-dependency: a cdylib that linked it would
//! export its `#[no_mangle]` importer callback, see [`crate::ffi`]).
//!
//! (Generated once from the function table of the FMI 2.0 headers; the C names are the ones
//! of [`crate::Function`].)

/// Expand the 34 FMI 2.0 Co-Simulation functions for `$model` (a [`crate::Model`]).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::abi::get_types_platform()
        }
        $crate::__fmi2_abi_check!(fmi2GetTypesPlatform, fmi2GetTypesPlatformTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::abi::get_version()
        }
        $crate::__fmi2_abi_check!(fmi2GetVersion, fmi2GetVersionTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::ffi::fmi2Component,
            logging_on: $crate::ffi::fmi2Boolean,
            n: usize,
            categories: *const $crate::ffi::fmi2String,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_debug_logging::<$model>(c, logging_on, n, categories) }
        }
        $crate::__fmi2_abi_check!(fmi2SetDebugLogging, fmi2SetDebugLoggingTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Instantiate(
            name: $crate::ffi::fmi2String,
            fmu_type: $crate::ffi::fmi2Type,
            guid: $crate::ffi::fmi2String,
            location: $crate::ffi::fmi2String,
            functions: *const $crate::ffi::fmi2CallbackFunctions,
            _visible: $crate::ffi::fmi2Boolean,
            logging_on: $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Component {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe {
                $crate::abi::instantiate::<$model>(
                    name, fmu_type, guid, location, functions, logging_on,
                )
            }
        }
        $crate::__fmi2_abi_check!(fmi2Instantiate, fmi2InstantiateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::ffi::fmi2Component) {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::free_instance::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2FreeInstance, fmi2FreeInstanceTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::ffi::fmi2Component,
            _tolerance_defined: $crate::ffi::fmi2Boolean,
            _tolerance: $crate::ffi::fmi2Real,
            start: $crate::ffi::fmi2Real,
            stop_defined: $crate::ffi::fmi2Boolean,
            stop: $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::setup_experiment::<$model>(c, start, stop_defined, stop) }
        }
        $crate::__fmi2_abi_check!(fmi2SetupExperiment, fmi2SetupExperimentTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::enter_initialization_mode::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2EnterInitializationMode, fmi2EnterInitializationModeTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::exit_initialization_mode::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2ExitInitializationMode, fmi2ExitInitializationModeTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::terminate::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2Terminate, fmi2TerminateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::reset::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2Reset, fmi2ResetTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_real::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetReal, fmi2GetRealTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::ffi::fmi2Integer,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_integer::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetInteger, fmi2GetIntegerTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_boolean::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetBoolean, fmi2GetBooleanTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::ffi::fmi2String,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_string::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetString, fmi2GetStringTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_real::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2SetReal, fmi2SetRealTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::ffi::fmi2Integer,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_integer::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2SetInteger, fmi2SetIntegerTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_boolean::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2SetBoolean, fmi2SetBooleanTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::ffi::fmi2Component,
            vr: *const $crate::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::ffi::fmi2String,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_string::<$model>(c, vr, nvr, value) }
        }
        $crate::__fmi2_abi_check!(fmi2SetString, fmi2SetStringTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::ffi::fmi2Component,
            state: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_fmu_state::<$model>(c, state) }
        }
        $crate::__fmi2_abi_check!(fmi2GetFMUstate, fmi2GetFMUstateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::ffi::fmi2Component,
            state: $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_fmu_state::<$model>(c, state) }
        }
        $crate::__fmi2_abi_check!(fmi2SetFMUstate, fmi2SetFMUstateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::ffi::fmi2Component,
            state: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::free_fmu_state::<$model>(c, state) }
        }
        $crate::__fmi2_abi_check!(fmi2FreeFMUstate, fmi2FreeFMUstateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::ffi::fmi2Component,
            state: $crate::ffi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::serialized_fmu_state_size::<$model>(c, state, size) }
        }
        $crate::__fmi2_abi_check!(fmi2SerializedFMUstateSize, fmi2SerializedFMUstateSizeTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::ffi::fmi2Component,
            state: $crate::ffi::fmi2FMUstate,
            serialized: *mut $crate::ffi::fmi2Byte,
            size: usize,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::serialize_fmu_state::<$model>(c, state, serialized, size) }
        }
        $crate::__fmi2_abi_check!(fmi2SerializeFMUstate, fmi2SerializeFMUstateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::ffi::fmi2Component,
            serialized: *const $crate::ffi::fmi2Byte,
            size: usize,
            state: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::deserialize_fmu_state::<$model>(c, serialized, size, state) }
        }
        $crate::__fmi2_abi_check!(fmi2DeSerializeFMUstate, fmi2DeSerializeFMUstateTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::ffi::fmi2Component,
            unknown: *const $crate::ffi::fmi2ValueReference,
            n_unknown: usize,
            known: *const $crate::ffi::fmi2ValueReference,
            n_known: usize,
            dv_known: *const $crate::ffi::fmi2Real,
            dv_unknown: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe {
                $crate::abi::get_directional_derivative::<$model>(
                    c, unknown, n_unknown, known, n_known, dv_known, dv_unknown,
                )
            }
        }
        $crate::__fmi2_abi_check!(
            fmi2GetDirectionalDerivative,
            fmi2GetDirectionalDerivativeTYPE
        );

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::ffi::fmi2Component,
            _vr: *const $crate::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::ffi::fmi2Integer,
            _value: *const $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::set_real_input_derivatives::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2SetRealInputDerivatives, fmi2SetRealInputDerivativesTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::ffi::fmi2Component,
            _vr: *const $crate::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::ffi::fmi2Integer,
            _value: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_real_output_derivatives::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(
            fmi2GetRealOutputDerivatives,
            fmi2GetRealOutputDerivativesTYPE
        );

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::ffi::fmi2Component,
            t: $crate::ffi::fmi2Real,
            h: $crate::ffi::fmi2Real,
            _no_set_fmu_state_prior: $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::do_step::<$model>(c, t, h) }
        }
        $crate::__fmi2_abi_check!(fmi2DoStep, fmi2DoStepTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::cancel_step::<$model>(c) }
        }
        $crate::__fmi2_abi_check!(fmi2CancelStep, fmi2CancelStepTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::ffi::fmi2Component,
            s: $crate::ffi::fmi2StatusKind,
            value: *mut $crate::ffi::fmi2Status,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_status::<$model>(c, s, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetStatus, fmi2GetStatusTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::ffi::fmi2Component,
            s: $crate::ffi::fmi2StatusKind,
            value: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_real_status::<$model>(c, s, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetRealStatus, fmi2GetRealStatusTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::ffi::fmi2Component,
            s: $crate::ffi::fmi2StatusKind,
            value: *mut $crate::ffi::fmi2Integer,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_integer_status::<$model>(c, s, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetIntegerStatus, fmi2GetIntegerStatusTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::ffi::fmi2Component,
            s: $crate::ffi::fmi2StatusKind,
            value: *mut $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_boolean_status::<$model>(c, s, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetBooleanStatus, fmi2GetBooleanStatusTYPE);

        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::ffi::fmi2Component,
            s: $crate::ffi::fmi2StatusKind,
            value: *mut $crate::ffi::fmi2String,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the host keeps the FMI 2.0 pointer contracts (see `fmi2_slave::abi`).
            unsafe { $crate::abi::get_string_status::<$model>(c, s, value) }
        }
        $crate::__fmi2_abi_check!(fmi2GetStringStatus, fmi2GetStringStatusTYPE);
    };
}

/// The compile-time ABI check of one exported function (this crate's test build).
#[cfg(test)]
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_abi_check {
    ($f:ident, $t:ident) => {
        const _: fmi_sys::fmi2::$t = Some($f);
    };
}

/// Outside this crate's test build: nothing.
#[cfg(not(test))]
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_abi_check {
    ($f:ident, $t:ident) => {};
}
