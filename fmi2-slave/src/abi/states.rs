//! The FMU-state functions: a state is a boxed [`Snapshot`] of the instance, known to this
//! library by its address.
//!
//! Every state this library hands out is entered in [`LIVE`], a registry of the addresses of
//! the states it allocated and has not freed, with the type of the run state each holds. A
//! state pointer is dereferenced only after the registry has it with the model's own type: a
//! pointer of another FMU (another library keeps its own registry), of another model type, a
//! state already freed, or any other address is refused with `fmi2Error` and a logged reason
//! without being read.
#![allow(clippy::missing_safety_doc)]

use super::{host_slice, host_slice_mut, null, with_instance, F};
use crate::ffi::*;
use crate::instance::{Instance, Status};
use crate::state::Snapshot;
use crate::Model;
use std::any::TypeId;
use std::collections::BTreeMap;
use std::sync::{Mutex, MutexGuard};

/// The live states of this library: address -> type of the run state the box holds.
static LIVE: Mutex<BTreeMap<usize, TypeId>> = Mutex::new(BTreeMap::new());

/// The registry, also after a panic in another thread while it was held (its entries are
/// inserted and removed whole, so the map is consistent).
fn live() -> MutexGuard<'static, BTreeMap<usize, TypeId>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// The refusal of a state pointer that is not a live state of this FMU.
fn foreign(what: &str) -> String {
    format!(
        "{what} is not a live state of this FMU (null, freed, or made by another FMU or \
         model)"
    )
}

/// Run `f` on the snapshot behind `p` when `p` is a live state of this library holding an `S`,
/// with the registry held (so no other thread frees it meanwhile); `None` otherwise.
fn with_state<S: 'static, R>(p: fmi2FMUstate, f: impl FnOnce(&mut Snapshot<S>) -> R) -> Option<R> {
    let registry = live();
    if registry.get(&(p as usize)) != Some(&TypeId::of::<S>()) {
        return None;
    }
    // SAFETY: the registry holds exactly the addresses returned by `Box::into_raw` of a
    // `Snapshot<S>` (with `S`'s TypeId) in `store_state` and not yet passed to
    // `Box::from_raw` in `free_fmu_state`, which removes the entry first under the same lock;
    // holding the lock, no other call frees or reuses the box while `f` runs. The host may
    // not use a state concurrently from two threads (FMI 2.0), so the reference is unique.
    Some(f(unsafe { &mut *(p as *mut Snapshot<S>) }))
}

/// Store `snap` in `*slot`: reuse the state already there (FMI 2.0: a non-null `*FMUstate`
/// is a previously returned state to be overwritten) or allocate a new one.
///
/// # Safety
/// `slot` is non-null and points to the host's `fmi2FMUstate` variable.
unsafe fn store_state<S: 'static>(
    slot: *mut fmi2FMUstate,
    snap: Snapshot<S>,
) -> Result<Status, String> {
    // SAFETY: `slot` is non-null (checked by the callers) and points to the host's variable.
    let current = unsafe { *slot };
    if current.is_null() {
        let p = Box::into_raw(Box::new(snap));
        live().insert(p as usize, TypeId::of::<S>());
        // SAFETY: as above.
        unsafe { *slot = p as fmi2FMUstate };
        return Ok(Status::Ok);
    }
    with_state::<S, _>(current, |b| *b = snap)
        .map(|()| Status::Ok)
        .ok_or_else(|| foreign("*FMUstate"))
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        if state.is_null() {
            return Err(null("FMUstate"));
        }
        let snap = i.snapshot_body();
        // SAFETY: `state` is non-null, the host's variable.
        unsafe { store_state(state, snap) }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2GetFMUstate, body) }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let body = move |i: &mut Instance<M>| {
        let snap =
            with_state::<M::State, _>(state, |b| b.clone()).ok_or_else(|| foreign("FMUstate"))?;
        i.restore_body(&snap)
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
        // Out of the registry first, under its lock: from here on no call reads the box.
        let ours = {
            let mut registry = live();
            let ours = registry.get(&(p as usize)) == Some(&TypeId::of::<M::State>());
            if ours {
                registry.remove(&(p as usize));
            }
            ours
        };
        if !ours {
            return Err(foreign("*FMUstate"));
        }
        // SAFETY: `p` was in the registry with this type, so it came from `Box::into_raw` of a
        // `Snapshot<M::State>` in `store_state` and was not freed; it is no longer in the
        // registry, so this is the only release.
        drop(unsafe { Box::from_raw(p as *mut Snapshot<M::State>) });
        // SAFETY: non-null pointer to the host's variable.
        unsafe { *state = std::ptr::null_mut() };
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
        let n = with_state::<M::State, _>(state, |b| b.to_bytes().len())
            .ok_or_else(|| foreign("FMUstate"))?;
        // SAFETY: non-null pointer to the host's variable.
        unsafe { *size = n };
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
        let bytes = with_state::<M::State, _>(state, |b| b.to_bytes())
            .ok_or_else(|| foreign("FMUstate"))?;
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
        // SAFETY: `state` is non-null, the host's variable.
        unsafe { store_state(state, snap) }
    };
    // SAFETY: `c` as the caller promises.
    unsafe { with_instance::<M>(c, F::fmi2DeSerializeFMUstate, body) }
}
