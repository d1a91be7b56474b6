//! Get and Set, once for both APIs: the API maps its value references onto places in the
//! variable table ([`Api::places`]), and [`Instance`](crate::instance::Instance) checks each
//! read and write (type, causality, variability, state, range).

use super::{slice_arg, slice_mut_arg, with_component, Api};
use crate::variables::VarType;
use std::ffi::c_void;

/// Where one value of a Get or Set lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Place {
    /// A row of the variable table of the call's type.
    Row(u32),
    /// The independent variable (FMI 3.0's `time`), read-only.
    Time,
}

/// Get…: the `n_values` values of the variables at `vrs` into `values`, each through `conv`.
///
/// # Safety
/// `vrs` holds `n_vrs` value references and `values` `n_values` writable values (or NULL).
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn get_values<A: Api, T>(
    handle: *mut c_void,
    call: &str,
    t: VarType,
    vrs: *const u32,
    n_vrs: usize,
    values: *mut T,
    n_values: usize,
    conv: fn(f64) -> T,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let vrs = unsafe { slice_arg(vrs, n_vrs, A::VRS_ARG) }?;
        let out = unsafe { slice_mut_arg(values, n_values, A::VALUES_ARG) }?;
        let places = comp.api.places(vrs, t, n_values)?;
        for (place, o) in places.iter().zip(out.iter_mut()) {
            let x = match *place {
                Place::Row(row) => comp.instance.get(t, row)?,
                Place::Time => comp.instance.read_time()?,
            };
            *o = conv(x);
        }
        Ok(A::OK)
    })
}

/// Set…: the `n_values` values at `values`, each through `conv`, into the variables at
/// `vrs`.
///
/// # Safety
/// `vrs` holds `n_vrs` value references and `values` `n_values` values (or NULL).
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_values<A: Api, T: Copy>(
    handle: *mut c_void,
    call: &str,
    t: VarType,
    vrs: *const u32,
    n_vrs: usize,
    values: *const T,
    n_values: usize,
    conv: fn(T) -> f64,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let vrs = unsafe { slice_arg(vrs, n_vrs, A::VRS_ARG) }?;
        let given = unsafe { slice_arg(values, n_values, A::VALUES_ARG) }?;
        let places = comp.api.places(vrs, t, n_values)?;
        for (place, x) in places.iter().zip(given) {
            match *place {
                Place::Row(row) => comp.instance.set(t, row, conv(*x))?,
                Place::Time => {
                    return Err("time is the independent variable and cannot be set".into())
                }
            }
        }
        Ok(A::OK)
    })
}

/// Get and Set of a type this FMU has no variables of: an empty request succeeds, any value
/// reference is an error.
///
/// # Safety
/// `vrs` holds `n_vrs` value references (or is NULL).
pub(crate) unsafe fn no_values<A: Api>(
    handle: *mut c_void,
    call: &str,
    type_name: &str,
    vrs: *const u32,
    n_vrs: usize,
) -> A::Status {
    with_component::<A>(handle, call, |_| {
        let vrs = unsafe { slice_arg(vrs, n_vrs, A::VRS_ARG) }?;
        match vrs.first() {
            None => Ok(A::OK),
            Some(v) => Err(format!(
                "value reference {v} is not a {type_name} variable (this FMU has no {type_name} variables)"
            )),
        }
    })
}
