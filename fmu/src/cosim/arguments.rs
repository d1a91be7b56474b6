//! C arguments checked into Rust values: every pointer an entry point reads or writes goes
//! through these, so a NULL or a non-UTF-8 string is an error that names the argument.

use std::ffi::{c_char, CStr, CString};

/// `s` as a C string for a logger (an interior NUL becomes a space).
pub(crate) fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// The string at `p`, the argument `name`.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub(crate) unsafe fn str_arg<'a>(p: *const c_char, name: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{name} is NULL"));
    }
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{name} is not UTF-8"))
}

/// A slice from a C array, checking that a non-empty array is not NULL.
///
/// # Safety
/// `p` is NULL or holds `n` values.
pub(crate) unsafe fn slice_arg<'a, T>(
    p: *const T,
    n: usize,
    name: &str,
) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{name} is NULL but holds {n} values"));
    }
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice from a C array, checking that a non-empty array is not NULL.
///
/// # Safety
/// `p` is NULL or holds `n` writable values.
pub(crate) unsafe fn slice_mut_arg<'a, T>(
    p: *mut T,
    n: usize,
    name: &str,
) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{name} is NULL but holds {n} values"));
    }
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}
