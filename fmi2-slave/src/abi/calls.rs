//! The functions over the generic helpers of [`super`]: the life cycle, the variables, the
//! status getters and the functions this slave does not provide.
#![allow(clippy::missing_safety_doc)]

use super::{
    get, host_slice, host_slice_mut, null, refuse, set, simple, status, status_getter,
    string_access, with_instance, F,
};
use crate::ffi::*;
use crate::instance::Instance;
use crate::Model;

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe {
        simple::<M>(c, F::fmi2EnterInitializationMode, |i| {
            i.enter_initialization_mode_body()
        })
    }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe {
        simple::<M>(c, F::fmi2ExitInitializationMode, |i| {
            i.exit_initialization_mode_body()
        })
    }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe { simple::<M>(c, F::fmi2Terminate, |i| i.terminate_body()) }
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe { simple::<M>(c, F::fmi2Reset, |i| i.reset_body()) }
}

type Vr = *const fmi2ValueReference;

pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe { get::<M, _>(c, F::fmi2GetReal, vr, n, v, |i, r, o| i.get_real_body(r, o)) }
}

pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        get::<M, _>(c, F::fmi2GetInteger, vr, n, v, |i, r, o| {
            i.get_integer_body(r, o)
        })
    }
}

pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        get::<M, _>(c, F::fmi2GetBoolean, vr, n, v, |i, r, o| {
            let mut b = vec![false; r.len()];
            let s = i.get_boolean_body(r, &mut b)?;
            for (o, x) in o.iter_mut().zip(b) {
                *o = fmi2Boolean::from(x);
            }
            Ok(s)
        })
    }
}

pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe { string_access::<M>(c, F::fmi2GetString, vr, n, v.is_null()) }
}

pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe { set::<M, _>(c, F::fmi2SetReal, vr, n, v, |i, r, x| i.set_real_body(r, x)) }
}

pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        set::<M, _>(c, F::fmi2SetInteger, vr, n, v, |i, r, x| {
            i.set_integer_body(r, x)
        })
    }
}

pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        set::<M, _>(c, F::fmi2SetBoolean, vr, n, v, |i, r, x| {
            let b: Vec<bool> = x.iter().map(|x| *x != 0).collect();
            i.set_boolean_body(r, &b)
        })
    }
}

pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: Vr,
    n: usize,
    v: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe { string_access::<M>(c, F::fmi2SetString, vr, n, v.is_null()) }
}

pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    v: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        status_getter::<M, _>(c, F::fmi2GetStatus, v, |i| {
            if s == fmi2StatusKind_fmi2DoStepStatus {
                Ok(status(i.last_step_status()))
            } else {
                Err(format!(
                    "status kind {s} is not available (only fmi2DoStepStatus)"
                ))
            }
        })
    }
}

pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    v: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        status_getter::<M, _>(c, F::fmi2GetRealStatus, v, |i| {
            if s == fmi2StatusKind_fmi2LastSuccessfulTime {
                Ok(i.time())
            } else {
                Err(format!(
                    "status kind {s} is not available (only fmi2LastSuccessfulTime)"
                ))
            }
        })
    }
}

pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    v: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        status_getter::<M, _>(c, F::fmi2GetIntegerStatus, v, |_| {
            Err(format!("status kind {s}: this FMU has no Integer status"))
        })
    }
}

pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    v: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        status_getter::<M, _>(c, F::fmi2GetBooleanStatus, v, |_| {
            if s == fmi2StatusKind_fmi2Terminated {
                Ok(0) // the FMU never asks the master to terminate
            } else {
                Err(format!(
                    "status kind {s} is not available (only fmi2Terminated)"
                ))
            }
        })
    }
}

pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    v: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's pointers, as the FMI standard states them.
    unsafe {
        status_getter::<M, _>(c, F::fmi2GetStringStatus, v, |_| {
            if s == fmi2StatusKind_fmi2PendingStatus {
                Ok(c"no asynchronous step".as_ptr())
            } else {
                Err(format!(
                    "status kind {s} is not available (only fmi2PendingStatus)"
                ))
            }
        })
    }
}

pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: Vr,
    n_unknown: usize,
    known: Vr,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        // SAFETY: the host passes `n_unknown` references and room for as many results,
        // `n_known` references and as many seeds (FMI 2.0, fmi2GetDirectionalDerivative).
        let (Some(u), Some(k), Some(dk), Some(du)) = (
            unsafe { host_slice(unknown, n_unknown) },
            unsafe { host_slice(known, n_known) },
            unsafe { host_slice(dv_known, n_known) },
            unsafe { host_slice_mut(dv_unknown, n_unknown) },
        ) else {
            return Err(null("vUnknown_ref, vKnown_ref, dvKnown or dvUnknown"));
        };
        i.directional_derivative_body(u, k, dk, du)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2GetDirectionalDerivative, body) }
}

pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe {
        refuse::<M>(
            c,
            F::fmi2SetRealInputDerivatives,
            "this FMU does not interpolate inputs (canInterpolateInputs=\"false\")",
        )
    }
}

pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe {
        refuse::<M>(
            c,
            F::fmi2GetRealOutputDerivatives,
            "maxOutputDerivativeOrder is 0 for this FMU",
        )
    }
}

pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `c` as the caller promises.
    unsafe {
        refuse::<M>(
            c,
            F::fmi2CancelStep,
            "no asynchronous step is pending (fmi2DoStep never returns fmi2Pending)",
        )
    }
}
