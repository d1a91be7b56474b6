//! Get and Set, once for both APIs: the API maps each value reference onto places in the
//! variable table ([`Api::places_of`]), and [`Instance`](crate::instance::Instance) checks
//! each read and write (type, causality, variability, state, range). Nothing is allocated:
//! the places are walked once to check them and their number, then again to move the values.

use super::{slice_arg, slice_mut_arg, with_component, Api};
use crate::variables::{VarType, Variable};
use std::ffi::c_void;

/// Where one value of a Get or Set lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Place {
    /// A row of the variable table of the call's type.
    Row(u32),
    /// The independent variable (FMI 3.0's `time`), read-only.
    Time,
}

/// The places of one value reference, in order: one, or an FMI 3.0 array's rows.
pub(crate) enum Places<'a> {
    One(Option<Place>),
    Rows(std::slice::Iter<'a, (u32, Variable)>),
}

impl Places<'_> {
    pub fn one(place: Place) -> Self {
        Places::One(Some(place))
    }
}

impl<'a> Places<'a> {
    /// The rows of a variable made of `rows` (their FMI 2.0 value references).
    pub fn rows(rows: &'a [(u32, Variable)]) -> Self {
        Places::Rows(rows.iter())
    }
}

impl Iterator for Places<'_> {
    type Item = Place;
    fn next(&mut self) -> Option<Place> {
        match self {
            Places::One(place) => place.take(),
            Places::Rows(rows) => rows.next().map(|(row, _)| Place::Row(*row)),
        }
    }
}

/// The places behind `vrs`, checked first as a whole (each value reference, and that they
/// hold `n_values` values), so that a refused Set writes nothing.
fn checked_places<'a, A: Api>(
    api: &'a A,
    vrs: &'a [u32],
    t: VarType,
    n_values: usize,
) -> Result<impl Iterator<Item = Place> + 'a, String> {
    let mut n = 0;
    for &vr in vrs {
        n += api.places_of(vr, t)?.count();
    }
    if n != n_values {
        return Err(format!(
            "nValues is {n_values} but the value references hold {n} values"
        ));
    }
    Ok(vrs
        .iter()
        .flat_map(move |&vr| api.places_of(vr, t).into_iter().flatten()))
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
        let instance = &mut comp.instance;
        for (place, o) in checked_places(&comp.api, vrs, t, n_values)?.zip(out.iter_mut()) {
            let x = match place {
                Place::Row(row) => instance.get(t, row)?,
                Place::Time => instance.read_time()?,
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
        let instance = &mut comp.instance;
        for (place, x) in checked_places(&comp.api, vrs, t, n_values)?.zip(given) {
            match place {
                Place::Row(row) => instance.set(t, row, conv(*x))?,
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
