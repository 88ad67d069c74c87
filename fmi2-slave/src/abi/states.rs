//! The FMU-state functions: a state is a tagged box holding a [`Snapshot`] of the model's run
//! state.
#![allow(clippy::missing_safety_doc)]

use super::{host_slice, host_slice_mut, null, with_instance, F};
use crate::ffi::*;
use crate::instance::{Instance, Status};
use crate::state::Snapshot;
use crate::Model;

/// The allocation behind an `fmi2FMUstate`, tagged so that a foreign pointer is recognised
/// in the common cases (null, another FMU's state, a state already freed and reused).
#[repr(C)]
struct StateBox<S> {
    tag: u64,
    snapshot: Snapshot<S>,
}

const STATE_TAG: u64 = 0x464d_4932_5354_4154; // "FMI2STAT"

/// The box behind a state pointer, or `None` when it is null or not ours.
///
/// # Safety
/// `p` must be null or a pointer produced by this library's state functions and not freed.
unsafe fn state_ref<'a, S>(p: fmi2FMUstate) -> Option<&'a mut StateBox<S>> {
    if p.is_null() {
        return None;
    }
    // SAFETY: promised by the caller; the tag is the first field (repr(C)) of every StateBox.
    let b = unsafe { &mut *(p as *mut StateBox<S>) };
    (b.tag == STATE_TAG).then_some(b)
}

/// Store `snap` in `*slot`: reuse the state already there (FMI 2.0: a non-null `*FMUstate`
/// is a previously returned state to be overwritten) or allocate a new one.
///
/// # Safety
/// `slot` is non-null; `*slot` is null or a live state of this library.
unsafe fn store_state<S>(slot: *mut fmi2FMUstate, snap: Snapshot<S>) -> Result<Status, String> {
    // SAFETY: `slot` is non-null (checked by the callers) and points to the host's variable.
    let current = unsafe { *slot };
    if current.is_null() {
        let b = Box::new(StateBox {
            tag: STATE_TAG,
            snapshot: snap,
        });
        // SAFETY: as above.
        unsafe { *slot = Box::into_raw(b) as fmi2FMUstate };
        return Ok(Status::Ok);
    }
    // SAFETY: promised by the caller.
    match unsafe { state_ref::<S>(current) } {
        Some(b) => {
            b.snapshot = snap;
            Ok(Status::Ok)
        }
        None => Err("*FMUstate is not a state of this FMU".into()),
    }
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        if state.is_null() {
            return Err(null("FMUstate"));
        }
        let snap = i.snapshot_body();
        // SAFETY: `state` is non-null; `*state` is null or a state this library returned.
        unsafe { store_state(state, snap) }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2GetFMUstate, body) }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        // SAFETY: null or a state this library returned and the host has not freed.
        match unsafe { state_ref::<M::State>(state) } {
            Some(b) => {
                let snap = b.snapshot.clone();
                i.restore_body(&snap)
            }
            None => Err("FMUstate is null or not a state of this FMU".into()),
        }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2SetFMUstate, body) }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = move |_: &mut Instance<M>| {
        if state.is_null() {
            return Err(null("FMUstate"));
        }
        // SAFETY: non-null pointer to the host's variable.
        let p = unsafe { *state };
        if p.is_null() {
            return Ok(Status::Ok); // nothing to free
        }
        // SAFETY: a state this library returned and the host has not freed.
        if unsafe { state_ref::<M::State>(p) }.is_none() {
            return Err("*FMUstate is not a state of this FMU".into());
        }
        // SAFETY: allocated by Box::into_raw in store_state; freed once, and the tag is
        // cleared first so a stale copy of the pointer is recognised as foreign if the memory
        // is still readable.
        unsafe {
            let mut b = Box::from_raw(p as *mut StateBox<M::State>);
            b.tag = 0;
            drop(b);
            *state = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2FreeFMUstate, body) }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let body = move |_: &mut Instance<M>| {
        if size.is_null() {
            return Err(null("size"));
        }
        // SAFETY: null or a live state of this library.
        let b = unsafe { state_ref::<M::State>(state) }
            .ok_or("FMUstate is null or not a state of this FMU")?;
        // SAFETY: non-null pointer to the host's variable.
        unsafe { *size = b.snapshot.to_bytes().len() };
        Ok(Status::Ok)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2SerializedFMUstateSize, body) }
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let body = move |_: &mut Instance<M>| {
        // SAFETY: null or a live state of this library.
        let b = unsafe { state_ref::<M::State>(state) }
            .ok_or("FMUstate is null or not a state of this FMU")?;
        let bytes = b.snapshot.to_bytes();
        if size != bytes.len() {
            return Err(format!(
                "size {size} differs from fmi2SerializedFMUstateSize ({})",
                bytes.len()
            ));
        }
        // SAFETY: the host provides `size` writable bytes.
        let out = unsafe { host_slice_mut(serialized as *mut u8, size) }
            .ok_or(null("serializedState"))?;
        out.copy_from_slice(&bytes);
        Ok(Status::Ok)
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2SerializeFMUstate, body) }
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        if state.is_null() {
            return Err(null("FMUstate"));
        }
        // SAFETY: the host provides `size` readable bytes.
        let bytes =
            unsafe { host_slice(serialized as *const u8, size) }.ok_or(null("serializedState"))?;
        let snap = Snapshot::<M::State>::from_bytes(bytes, i.model().fingerprint())?;
        // SAFETY: `state` non-null; `*state` null or a live state of this library.
        unsafe { store_state(state, snap) }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2DeSerializeFMUstate, body) }
}
