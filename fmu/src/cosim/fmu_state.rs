//! The FMU-state functions of both APIs, once (FMI 2.0 spec, section 2.1.8,
//! `fmi2GetFMUstate` ...; FMI 3.0 spec, section 2.2.6.4, `fmi3GetFMUState` ...): an FMU
//! state is a boxed [`Snapshot`] behind an opaque pointer, serialised with the component's
//! token. Each checks the handle and the state pointers; messages call the state by the
//! API's word for it ([`Api::FMU_STATE`]).

use super::{slice_arg, with_component, Api};
use crate::instance::{deserialize_snapshot, serialize_snapshot, Snapshot};
use std::ffi::c_void;

/// Boxes `snap` into `*state`, reusing the state already there.
///
/// # Safety
/// `state` is non-null and `*state` is null or a state these functions made.
unsafe fn store(state: *mut *mut c_void, snap: Snapshot) {
    let existing = unsafe { *state };
    if existing.is_null() {
        unsafe { *state = Box::into_raw(Box::new(snap)) as *mut c_void };
    } else {
        unsafe { *(existing as *mut Snapshot) = snap };
    }
}

/// The state behind `state`.
///
/// # Safety
/// `state` is null or a state these functions made.
unsafe fn stored<'a>(state: *const c_void, what: &str) -> Result<&'a Snapshot, String> {
    if state.is_null() {
        return Err(format!("{what} is NULL"));
    }
    Ok(unsafe { &*(state as *const Snapshot) })
}

/// Get…State: the instance's state into `*state`.
///
/// # Safety
/// `state` is null or points to null or to a state these functions made.
pub(crate) unsafe fn get<A: Api>(
    handle: *mut c_void,
    call: &str,
    state: *mut *mut c_void,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        if state.is_null() {
            return Err(format!("{} is NULL", A::FMU_STATE));
        }
        unsafe { store(state, comp.instance.snapshot()) };
        comp.log(A::OK, "logEvents", &format!("{call}: state saved"));
        Ok(A::OK)
    })
}

/// Set…State: the instance back to `state`.
///
/// # Safety
/// `state` is null or a state these functions made.
pub(crate) unsafe fn set<A: Api>(
    handle: *mut c_void,
    call: &str,
    state: *const c_void,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let snap = unsafe { stored(state, A::FMU_STATE) }?;
        comp.instance.restore(snap)?;
        comp.log(A::OK, "logEvents", &format!("{call}: state restored"));
        Ok(A::OK)
    })
}

/// Free…State: drops `*state` and nulls it.
///
/// # Safety
/// `state` is null or points to null or to a state these functions made.
pub(crate) unsafe fn free<A: Api>(
    handle: *mut c_void,
    call: &str,
    state: *mut *mut c_void,
) -> A::Status {
    with_component::<A>(handle, call, |_| {
        if state.is_null() {
            return Err(format!("{} pointer is NULL", A::FMU_STATE));
        }
        let s = unsafe { *state };
        if !s.is_null() {
            drop(unsafe { Box::from_raw(s as *mut Snapshot) });
            unsafe { *state = std::ptr::null_mut() };
        }
        Ok(A::OK)
    })
}

/// SerializedFMU…StateSize: the bytes `state` serialises to.
///
/// # Safety
/// `state` is null or a state these functions made; `size` is null or writable.
pub(crate) unsafe fn serialized_size<A: Api>(
    handle: *mut c_void,
    call: &str,
    state: *const c_void,
    size: *mut usize,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let what = format!("{} or size", A::FMU_STATE);
        if size.is_null() {
            return Err(format!("{what} is NULL"));
        }
        let snap = unsafe { stored(state, &what) }?;
        unsafe { *size = serialize_snapshot(snap, &comp.token).len() };
        Ok(A::OK)
    })
}

/// SerializeFMU…State: `state` into the `size` bytes at `bytes`, which must be its size.
///
/// # Safety
/// `state` is null or a state these functions made; `bytes` is null or `size` writable bytes.
pub(crate) unsafe fn serialize<A: Api>(
    handle: *mut c_void,
    call: &str,
    state: *const c_void,
    bytes: *mut u8,
    size: usize,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let what = format!("{} or serializedState", A::FMU_STATE);
        if bytes.is_null() {
            return Err(format!("{what} is NULL"));
        }
        let snap = unsafe { stored(state, &what) }?;
        let data = serialize_snapshot(snap, &comp.token);
        if data.len() != size {
            return Err(format!(
                "size is {size} but the state needs {} bytes",
                data.len()
            ));
        }
        unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), bytes, size) };
        Ok(A::OK)
    })
}

/// De(S)erializeFMU…State: the state serialised in the `size` bytes at `bytes` into
/// `*state`, checked against the component's token.
///
/// # Safety
/// `bytes` is null or `size` readable bytes; `state` as for [`get`].
pub(crate) unsafe fn deserialize<A: Api>(
    handle: *mut c_void,
    call: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        if state.is_null() {
            return Err(format!("{} pointer is NULL", A::FMU_STATE));
        }
        let data = unsafe { slice_arg(bytes, size, "serializedState") }?;
        let snap = deserialize_snapshot(data, &comp.token)?;
        unsafe { store(state, snap) };
        Ok(A::OK)
    })
}
