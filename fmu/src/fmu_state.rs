//! The FMU-state functions of both APIs, once (FMI 2.0 spec, section 2.1.8,
//! `fmi2GetFMUstate` ...; FMI 3.0 spec, section 2.2.6.4, `fmi3GetFMUState` ...): an FMU
//! state is a boxed [`Snapshot`] behind an opaque pointer, serialised with the instance's
//! token. `fmi2_ffi.rs` and `fmi3_ffi.rs` check the component and log; these check the
//! state pointers. `what` is the API's name of the state (`FMUstate`, `FMUState`), for the
//! messages.

use crate::instance::{deserialize_snapshot, serialize_snapshot, Instance, Snapshot};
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
pub(crate) unsafe fn get(
    instance: &Instance,
    state: *mut *mut c_void,
    what: &str,
) -> Result<(), String> {
    if state.is_null() {
        return Err(format!("{what} is NULL"));
    }
    unsafe { store(state, instance.snapshot()) };
    Ok(())
}

/// Set…State: the instance back to `state`.
///
/// # Safety
/// `state` is null or a state these functions made.
pub(crate) unsafe fn set(
    instance: &mut Instance,
    state: *const c_void,
    what: &str,
) -> Result<(), String> {
    let snap = unsafe { stored(state, what) }?;
    instance.restore(snap)
}

/// Free…State: drops `*state` and nulls it.
///
/// # Safety
/// `state` is null or points to null or to a state these functions made.
pub(crate) unsafe fn free(state: *mut *mut c_void, what: &str) -> Result<(), String> {
    if state.is_null() {
        return Err(format!("{what} pointer is NULL"));
    }
    let s = unsafe { *state };
    if !s.is_null() {
        drop(unsafe { Box::from_raw(s as *mut Snapshot) });
        unsafe { *state = std::ptr::null_mut() };
    }
    Ok(())
}

/// SerializedFMU…StateSize: the bytes `state` serialises to.
///
/// # Safety
/// `state` is null or a state these functions made; `size` is null or writable.
pub(crate) unsafe fn serialized_size(
    state: *const c_void,
    token: &str,
    size: *mut usize,
    what: &str,
) -> Result<(), String> {
    if size.is_null() {
        return Err(format!("{what} or size is NULL"));
    }
    let snap = unsafe { stored(state, &format!("{what} or size")) }?;
    unsafe { *size = serialize_snapshot(snap, token).len() };
    Ok(())
}

/// SerializeFMU…State: `state` into the `size` bytes at `bytes`, which must be its size.
///
/// # Safety
/// `state` is null or a state these functions made; `bytes` is null or `size` writable bytes.
pub(crate) unsafe fn serialize(
    state: *const c_void,
    token: &str,
    bytes: *mut u8,
    size: usize,
    what: &str,
) -> Result<(), String> {
    if bytes.is_null() {
        return Err(format!("{what} or serializedState is NULL"));
    }
    let snap = unsafe { stored(state, &format!("{what} or serializedState")) }?;
    let data = serialize_snapshot(snap, token);
    if data.len() != size {
        return Err(format!(
            "size is {size} but the state needs {} bytes",
            data.len()
        ));
    }
    unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), bytes, size) };
    Ok(())
}

/// De(S)erializeFMU…State: the state serialised in the `size` bytes at `bytes` into
/// `*state`, checked against `token`.
///
/// # Safety
/// `bytes` is null or `size` readable bytes; `state` as for [`get`].
pub(crate) unsafe fn deserialize(
    bytes: *const u8,
    size: usize,
    token: &str,
    state: *mut *mut c_void,
    what: &str,
) -> Result<(), String> {
    if state.is_null() {
        return Err(format!("{what} pointer is NULL"));
    }
    let data = unsafe { crate::fmi2_ffi::slice_arg(bytes, size, "serializedState") }?;
    let snap = deserialize_snapshot(data, token)?;
    unsafe { store(state, snap) };
    Ok(())
}
