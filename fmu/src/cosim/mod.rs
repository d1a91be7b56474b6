//! The co-simulation layer beneath both C APIs, once. A [`Component`] is what an
//! `fmi2Component` or an `fmi3Instance` points to: an [`Instance`] (the model and its state
//! machine) with the importer's logger. Every entry point of `fmi2_ffi.rs` and `fmi3_ffi.rs`
//! is a few lines over the functions here, which check the handle, the pointers and the
//! arguments ([`arguments`]), let [`Instance`] check the call sequence, catch panics (one
//! becomes an Error, never an unwind into C) and log each error through the importer's
//! callback. The bodies both APIs share are here too: instantiation's checks, debug logging,
//! reset, Get and Set ([`values`]) and the FMU states ([`fmu_state`]).

mod arguments;
pub(crate) mod fmu_state;
pub(crate) mod values;

pub(crate) use arguments::{cstring, slice_arg, slice_mut_arg, str_arg};

use crate::instance::{Instance, Phase};
use crate::variables::VarType;
use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Log categories declared in both modelDescription.xml files.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "falls, resets, state save and restore"),
    ("logStatusWarning", "calls that returned Warning"),
    ("logStatusDiscard", "steps that returned Discard"),
    (
        "logStatusError",
        "calls that returned Error (always logged)",
    ),
];

/// What one FMI API brings to the shared layer: its status codes, its names, its logger and
/// how its value references map onto the variable table.
pub(crate) trait Api: Sized {
    /// `fmi2Status` or `fmi3Status`.
    type Status: Copy + PartialEq + PartialOrd;
    const OK: Self::Status;
    const DISCARD: Self::Status;
    const ERROR: Self::Status;
    /// The API's word for an FMU state in its messages (`FMUstate`, `FMUState`).
    const FMU_STATE: &'static str;
    /// The names of Get's and Set's array arguments (`vr`, `value`; `valueReferences`,
    /// `values`).
    const VRS_ARG: &'static str;
    const VALUES_ARG: &'static str;

    /// Sends a pre-formatted message to the importer's logger.
    fn send(&self, instance_name: &str, status: Self::Status, category: &str, message: &str);

    /// The places behind value reference `vr` in a Get or Set of type `t`, checked as far as
    /// the API's own view goes (FMI 3.0: the variable exists and is of type `t`).
    fn places_of(&self, vr: u32, t: VarType) -> Result<values::Places<'_>, String>;
}

/// What an `fmi2Component` or `fmi3Instance` points to.
pub(crate) struct Component<A: Api> {
    pub instance: Instance,
    /// The API's own part: its logger and what else it keeps.
    pub api: A,
    /// The categories SetDebugLogging chose; empty is all of them.
    categories: Vec<String>,
    /// The GUID or instantiation token, which serialised FMU states carry.
    pub token: String,
}

impl<A: Api> Component<A> {
    /// Logs `message` if logging is on for `category`; errors are always logged.
    pub fn log(&self, status: A::Status, category: &str, message: &str) {
        let always = status >= A::ERROR;
        let enabled = self.instance.logging_on
            && (self.categories.is_empty()
                || self
                    .categories
                    .iter()
                    .any(|c| c == category || c == "logAll"));
        if always || enabled {
            self.api
                .send(&self.instance.name, status, category, message);
        }
    }
}

/// Runs `f` on the component behind `handle`, turning `Err` and panics into a logged Error
/// (a panic also puts the instance in its error state). A NULL handle is an Error.
pub(crate) fn with_component<A: Api>(
    handle: *mut c_void,
    call: &str,
    f: impl FnOnce(&mut Component<A>) -> Result<A::Status, String>,
) -> A::Status {
    if handle.is_null() {
        return A::ERROR;
    }
    let comp = unsafe { &mut *(handle as *mut Component<A>) };
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(Ok(status)) => {
            if status == A::DISCARD {
                comp.log(
                    A::DISCARD,
                    "logStatusDiscard",
                    &format!("{call}: discarded"),
                );
            }
            status
        }
        Ok(Err(message)) => {
            comp.log(A::ERROR, "logStatusError", &format!("{call}: {message}"));
            A::ERROR
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            comp.instance.phase = Phase::Error;
            comp.log(
                A::ERROR,
                "logStatusError",
                &format!("{call}: internal error: {what}"),
            );
            A::ERROR
        }
    }
}

/// What Instantiate… checks beyond the name: the token argument, the token this FMU
/// expects, and the API's own refusals (each a condition and why it refuses).
pub(crate) struct Instantiation<'a> {
    pub call: &'a str,
    pub name: *const c_char,
    pub token_arg: (*const c_char, &'a str),
    pub token: String,
    pub refusals: &'a [(bool, &'a str)],
}

/// Instantiate…: a new component behind an opaque handle, or NULL with the reason logged
/// through `api`'s logger.
///
/// # Safety
/// `how.name` and `how.token_arg`'s pointer are NULL or NUL-terminated strings.
pub(crate) unsafe fn instantiate<A: Api>(
    api: A,
    how: Instantiation,
    new_instance: fn(&str, bool) -> Instance,
    logging_on: bool,
) -> *mut c_void {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { str_arg(how.name, "instanceName") };
        let shown = name.as_deref().unwrap_or("").to_string();
        let checked = (|| {
            let name = name?;
            if name.trim().is_empty() {
                return Err("instanceName must be a non-empty string".to_string());
            }
            let (token_ptr, token_name) = how.token_arg;
            let given = unsafe { str_arg(token_ptr, token_name) }?;
            if given != how.token {
                return Err(format!(
                    "{token_name} {given} does not match this FMU's {}",
                    how.token
                ));
            }
            if let Some((_, why)) = how.refusals.iter().find(|(refused, _)| *refused) {
                return Err(why.to_string());
            }
            Ok(name)
        })();
        match checked {
            Ok(name) => {
                let comp = Box::new(Component {
                    instance: new_instance(name, logging_on),
                    api,
                    categories: Vec::new(),
                    token: how.token,
                });
                Box::into_raw(comp) as *mut c_void
            }
            Err(why) => {
                let message = format!("{}: {why}", how.call);
                api.send(&shown, A::ERROR, "logStatusError", &message);
                std::ptr::null_mut()
            }
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// FreeInstance: drops the component behind `handle` (NULL is ignored).
///
/// # Safety
/// `handle` is NULL or a handle from [`instantiate`] with the same `A`, not used afterwards.
pub(crate) unsafe fn free<A: Api>(handle: *mut c_void) {
    if !handle.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(handle as *mut Component<A>) }));
    }
}

/// SetDebugLogging: logging on or off, for the `n` categories at `categories` (none is all).
///
/// # Safety
/// `categories` is NULL or holds `n` strings.
pub(crate) unsafe fn set_debug_logging<A: Api>(
    handle: *mut c_void,
    call: &str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        let given = unsafe { slice_arg(categories, n, "categories") }?;
        let mut names = Vec::new();
        for (i, &p) in given.iter().enumerate() {
            let s = unsafe { str_arg(p, &format!("categories[{i}]")) }?;
            if s != "logAll" && !LOG_CATEGORIES.iter().any(|(c, _)| *c == s) {
                return Err(format!("unknown log category `{s}`"));
            }
            names.push(s.to_string());
        }
        comp.instance.logging_on = logging_on;
        comp.categories = names;
        Ok(A::OK)
    })
}

/// A call that only moves the state machine (`transition` checks the state).
pub(crate) fn transition<A: Api>(
    handle: *mut c_void,
    call: &str,
    transition: fn(&mut Instance) -> Result<(), String>,
) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        transition(&mut comp.instance).map(|()| A::OK)
    })
}

/// Reset: back to the instantiated state with the start values.
pub(crate) fn reset<A: Api>(handle: *mut c_void, call: &str) -> A::Status {
    with_component::<A>(handle, call, |comp| {
        comp.instance.reset();
        comp.log(
            A::OK,
            "logEvents",
            &format!("{call}: back to the instantiated state"),
        );
        Ok(A::OK)
    })
}

/// An entry point this FMU does not offer: logs why and returns Error.
pub(crate) fn unsupported<A: Api>(handle: *mut c_void, call: &str, why: &str) -> A::Status {
    with_component::<A>(handle, call, |_| Err(format!("not supported: {why}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::ffi::CString;

    /// An API that records what it logs, to test the layer apart from FMI 2.0 and 3.0.
    #[derive(Default)]
    struct Recorder {
        logged: RefCell<Vec<(u8, String)>>,
    }

    impl Api for Recorder {
        type Status = u8;
        const OK: u8 = 0;
        const DISCARD: u8 = 2;
        const ERROR: u8 = 3;
        const FMU_STATE: &'static str = "State";
        const VRS_ARG: &'static str = "vrs";
        const VALUES_ARG: &'static str = "values";

        fn send(&self, _name: &str, status: u8, _category: &str, message: &str) {
            self.logged.borrow_mut().push((status, message.to_string()));
        }

        fn places_of(&self, vr: u32, _t: VarType) -> Result<values::Places<'_>, String> {
            let place = if vr == 0 {
                values::Place::Time
            } else {
                values::Place::Row(vr)
            };
            Ok(values::Places::one(place))
        }
    }

    fn made(name: &str, token: &str) -> *mut c_void {
        let (name, token) = (CString::new(name).unwrap(), CString::new(token).unwrap());
        let how = Instantiation {
            call: "instantiate",
            name: name.as_ptr(),
            token_arg: (token.as_ptr(), "token"),
            token: "the token".into(),
            refusals: &[(false, "never refused")],
        };
        unsafe { instantiate(Recorder::default(), how, Instance::new, false) }
    }

    fn logged(handle: *mut c_void) -> Vec<(u8, String)> {
        let comp = unsafe { &*(handle as *mut Component<Recorder>) };
        comp.api.logged.borrow().clone()
    }

    #[test]
    fn a_panic_becomes_a_logged_error_and_the_error_state() {
        let h = made("one", "the token");
        assert!(!h.is_null());
        let status = with_component::<Recorder>(h, "call", |_| panic!("boom"));
        assert_eq!(status, Recorder::ERROR);
        assert_eq!(logged(h), [(3, "call: internal error: boom".to_string())]);
        let comp = unsafe { &*(h as *mut Component<Recorder>) };
        assert_eq!(comp.instance.phase, Phase::Error);
        unsafe { free::<Recorder>(h) };
    }

    #[test]
    fn errors_are_logged_with_the_call_and_a_null_handle_is_an_error() {
        let h = made("one", "the token");
        let status = with_component::<Recorder>(h, "call", |_| Err("what went wrong".into()));
        assert_eq!(status, Recorder::ERROR);
        let discarded = with_component::<Recorder>(h, "step", |_| Ok(Recorder::DISCARD));
        assert_eq!(discarded, Recorder::DISCARD);
        assert_eq!(
            logged(h),
            [(3, "call: what went wrong".to_string())],
            "a discard is logged only with logging on"
        );
        let null = std::ptr::null_mut();
        assert_eq!(with_component::<Recorder>(null, "call", |_| Ok(0)), 3);
        unsafe { free::<Recorder>(h) };
    }

    #[test]
    fn instantiation_refuses_an_empty_name_and_a_foreign_token() {
        assert!(made(" ", "the token").is_null());
        assert!(made("one", "another token").is_null());
    }

    /// Get of `time` (the recorder's value reference 0): the status and the value.
    fn get_time(h: *mut c_void) -> (u8, f64) {
        let (vrs, mut out) = ([0u32], [f64::NAN]);
        let (v, o) = (vrs.as_ptr(), out.as_mut_ptr());
        let status = unsafe {
            values::get_values::<Recorder, f64>(h, "get", VarType::Real, v, 1, o, 1, |x| x)
        };
        (status, out[0])
    }

    #[test]
    fn time_is_read_in_initialization_mode_and_never_set() {
        let h = made("one", "the token");
        let (before, _) = get_time(h);
        assert_eq!(
            before,
            Recorder::ERROR,
            "not readable before initialization"
        );
        let entered = transition::<Recorder>(h, "enter", Instance::enter_initialization);
        assert_eq!(entered, Recorder::OK);
        assert_eq!(get_time(h), (Recorder::OK, 0.0));
        let (vrs, value) = ([0u32], [1.0]);
        let (v, x) = (vrs.as_ptr(), value.as_ptr());
        let set = unsafe {
            values::set_values::<Recorder, f64>(h, "set", VarType::Real, v, 1, x, 1, |x| x)
        };
        assert_eq!(set, Recorder::ERROR);
        let last = logged(h).pop().unwrap().1;
        assert_eq!(
            last,
            "set: time is the independent variable and cannot be set"
        );
        unsafe { free::<Recorder>(h) };
    }
}
