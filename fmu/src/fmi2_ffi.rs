//! The FMI 2.0 Co-Simulation C API. Every entry point checks its pointers and arguments,
//! runs inside `catch_unwind` (a panic becomes fmi2Error, never an unwind into C), and
//! logs each error through the master's callback with a pre-formatted message.

use crate::fmu_state;
use crate::instance::{Instance, Phase, StepResult};
use crate::variables::{guid, VarType};
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Log categories declared in modelDescription.xml.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "falls, resets, state save and restore"),
    ("logStatusWarning", "calls that returned Warning"),
    ("logStatusDiscard", "steps that returned Discard"),
    (
        "logStatusError",
        "calls that returned Error (always logged)",
    ),
];

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// What an `fmi2Component` points to.
struct Component {
    instance: Instance,
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    categories: Vec<String>,
    guid: String,
}

impl Component {
    fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let always = status >= ERROR;
        let enabled = self.instance.logging_on
            && (self.categories.is_empty()
                || self
                    .categories
                    .iter()
                    .any(|c| c == category || c == "logAll"));
        if !(always || enabled) {
            return;
        }
        log_to(
            self.logger,
            self.environment,
            &self.instance.name,
            status,
            category,
            message,
        );
    }
}

pub(crate) fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

fn log_to(
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    name: &str,
    status: fmi2Status,
    category: &str,
    message: &str,
) {
    if let Some(logger) = logger {
        // The message is pre-formatted: escape '%' so printf-style loggers print it as is.
        let (n, c, m) = (
            cstring(name),
            cstring(category),
            cstring(&message.replace('%', "%%")),
        );
        unsafe { logger(environment, n.as_ptr(), status, c.as_ptr(), m.as_ptr()) };
    }
}

/// Runs `f` on the component behind `c`, turning `Err` and panics into a logged fmi2Error.
fn with_component(
    c: fmi2Component,
    call: &str,
    f: impl FnOnce(&mut Component) -> Result<fmi2Status, String>,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    let comp = unsafe { &mut *(c as *mut Component) };
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(Ok(status)) => {
            if status == DISCARD {
                comp.log(DISCARD, "logStatusDiscard", &format!("{call}: discarded"));
            }
            status
        }
        Ok(Err(message)) => {
            comp.log(ERROR, "logStatusError", &format!("{call}: {message}"));
            ERROR
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            comp.instance.phase = Phase::Error;
            comp.log(
                ERROR,
                "logStatusError",
                &format!("{call}: internal error: {what}"),
            );
            ERROR
        }
    }
}

pub(crate) unsafe fn str_arg<'a>(p: fmi2String, name: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{name} is NULL"));
    }
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{name} is not UTF-8"))
}

/// A slice from a C array, checking that a non-empty array is not NULL.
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

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    fmi2TypesPlatform.as_ptr() as *const c_char
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    fmi2Version.as_ptr() as *const c_char
}

/// # Safety
/// Called by an FMI master with FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let f = unsafe { &*functions };
        let name = unsafe { str_arg(instance_name, "instanceName") }.unwrap_or("");
        let fail = |m: &str| {
            log_to(
                f.logger,
                f.componentEnvironment,
                name,
                ERROR,
                "logStatusError",
                &format!("fmi2Instantiate: {m}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string");
        }
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return fail("this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)");
        }
        let expected = guid();
        match unsafe { str_arg(fmu_guid, "fmuGUID") } {
            Ok(g) if g == expected => {}
            Ok(g) => return fail(&format!("fmuGUID {g} does not match this FMU's {expected}")),
            Err(e) => return fail(&e),
        }
        let comp = Box::new(Component {
            instance: Instance::new(name, logging_on != 0),
            logger: f.logger,
            environment: f.componentEnvironment,
            categories: Vec::new(),
            guid: expected,
        });
        Box::into_raw(comp) as fmi2Component
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or a component from `fmi2Instantiate`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c as *mut Component) }));
    }
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_component(c, "fmi2SetDebugLogging", |comp| {
        let cats = unsafe { slice_arg(categories, n, "categories") }?;
        let mut names = Vec::new();
        for (i, &p) in cats.iter().enumerate() {
            let s = unsafe { str_arg(p, &format!("categories[{i}]")) }?;
            if s != "logAll" && !LOG_CATEGORIES.iter().any(|(c, _)| *c == s) {
                return Err(format!("unknown log category `{s}`"));
            }
            names.push(s.to_string());
        }
        comp.instance.logging_on = logging_on != 0;
        comp.categories = names;
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_component(c, "fmi2SetupExperiment", |comp| {
        comp.instance
            .setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        Ok(OK)
    })
}

/// A state-machine call with no arguments: `Instance::$method` checks the state.
macro_rules! transition {
    ($name:ident, $method:ident) => {
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi2Component) -> fmi2Status {
            with_component(c, stringify!($name), |comp| {
                comp.instance.$method()?;
                Ok(OK)
            })
        }
    };
}

transition!(fmi2EnterInitializationMode, enter_initialization);
transition!(fmi2ExitInitializationMode, exit_initialization);
transition!(fmi2Terminate, terminate);

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_component(c, "fmi2Reset", |comp| {
        comp.instance.reset();
        comp.log(OK, "logEvents", "fmi2Reset: back to the instantiated state");
        Ok(OK)
    })
}

macro_rules! getter {
    ($name:ident, $ctype:ty, $vtype:expr, $conv:expr) => {
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $ctype,
        ) -> fmi2Status {
            with_component(c, stringify!($name), |comp| {
                let vrs = unsafe { slice_arg(vr, nvr, "vr") }?;
                let out = unsafe { slice_mut_arg(value, nvr, "value") }?;
                for (v, o) in vrs.iter().zip(out.iter_mut()) {
                    let x = comp.instance.get($vtype, *v)?;
                    *o = $conv(x);
                }
                Ok(OK)
            })
        }
    };
}

macro_rules! setter {
    ($name:ident, $ctype:ty, $vtype:expr, $conv:expr) => {
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $ctype,
        ) -> fmi2Status {
            with_component(c, stringify!($name), |comp| {
                let vrs = unsafe { slice_arg(vr, nvr, "vr") }?;
                let vals = unsafe { slice_arg(value, nvr, "value") }?;
                for (v, x) in vrs.iter().zip(vals) {
                    comp.instance.set($vtype, *v, $conv(*x))?;
                }
                Ok(OK)
            })
        }
    };
}

getter!(fmi2GetReal, fmi2Real, VarType::Real, |x: f64| x);
getter!(fmi2GetInteger, fmi2Integer, VarType::Integer, |x: f64| x
    as fmi2Integer);
getter!(
    fmi2GetBoolean,
    fmi2Boolean,
    VarType::Boolean,
    |x: f64| (x != 0.0) as fmi2Boolean
);
setter!(fmi2SetReal, fmi2Real, VarType::Real, |x: f64| x);
setter!(
    fmi2SetInteger,
    fmi2Integer,
    VarType::Integer,
    |x: fmi2Integer| x as f64
);
setter!(
    fmi2SetBoolean,
    fmi2Boolean,
    VarType::Boolean,
    |x: fmi2Boolean| if x != 0 { 1.0 } else { 0.0 }
);

/// fmi2GetString / fmi2SetString: this FMU has no String variables, so any value
/// reference is an error and an empty request succeeds.
fn no_string_variables(
    c: fmi2Component,
    call: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
) -> fmi2Status {
    with_component(c, call, |_| {
        let vrs = unsafe { slice_arg(vr, nvr, "vr") }?;
        match vrs.first() {
            None => Ok(OK),
            Some(v) => Err(format!(
                "String value reference {v} does not exist (this FMU has no String variables)"
            )),
        }
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    no_string_variables(c, "fmi2GetString", vr, nvr)
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    no_string_variables(c, "fmi2SetString", vr, nvr)
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with_component(c, "fmi2GetFMUstate", |comp| {
        unsafe { fmu_state::get(&comp.instance, state.cast(), "FMUstate") }?;
        comp.log(OK, "logEvents", "fmi2GetFMUstate: state saved");
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    with_component(c, "fmi2SetFMUstate", |comp| {
        unsafe { fmu_state::set(&mut comp.instance, state.cast(), "FMUstate") }?;
        comp.log(OK, "logEvents", "fmi2SetFMUstate: state restored");
        Ok(OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_component(c, "fmi2FreeFMUstate", |_| {
        unsafe { fmu_state::free(state.cast(), "FMUstate") }.map(|()| OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_component(c, "fmi2SerializedFMUstateSize", |comp| {
        unsafe { fmu_state::serialized_size(state.cast(), &comp.guid, size, "FMUstate") }
            .map(|()| OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_component(c, "fmi2SerializeFMUstate", |comp| {
        let token = &comp.guid;
        unsafe { fmu_state::serialize(state.cast(), token, bytes.cast(), size, "FMUstate") }
            .map(|()| OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    with_component(c, "fmi2DeSerializeFMUstate", |comp| {
        let token = &comp.guid;
        unsafe { fmu_state::deserialize(bytes.cast(), size, token, state.cast(), "FMUstate") }
            .map(|()| OK)
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    _no_set_prior_state: fmi2Boolean,
) -> fmi2Status {
    with_component(c, "fmi2DoStep", |comp| {
        match comp.instance.do_step(current, h, true)? {
            StepResult::Ok => Ok(OK),
            StepResult::Fell => {
                let t = comp.instance.last_successful_time;
                comp.log(
                    OK,
                    "logEvents",
                    &format!("fmi2DoStep: the robot fell at t = {t} s; simulation terminated"),
                );
                Ok(DISCARD)
            }
        }
    })
}

/// A status kind this FMU answers: the kind, its name, and how to read it.
type ProvidedStatus<T> = (fmi2StatusKind, &'static str, fn(&Instance) -> T);

/// The fmi2Get*Status functions: `provided` is the one status kind of that type this FMU
/// answers; any other kind is an error.
fn get_status<T>(
    c: fmi2Component,
    call: &str,
    kind: fmi2StatusKind,
    value: *mut T,
    provided: Option<ProvidedStatus<T>>,
) -> fmi2Status {
    with_component(c, call, |comp| {
        if value.is_null() {
            return Err("value is NULL".into());
        }
        match provided {
            Some((k, _, read)) if k == kind => {
                unsafe { *value = read(&comp.instance) };
                Ok(OK)
            }
            Some((_, name, _)) => Err(format!("status kind {kind} is not provided (only {name})")),
            None => Err(format!(
                "status kind {kind} is not provided (fmi2DoStep never returns fmi2Pending)"
            )),
        }
    })
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    get_status(c, "fmi2GetStatus", kind, value, None)
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let last: fn(&Instance) -> fmi2Real = |i| i.last_successful_time;
    get_status(
        c,
        "fmi2GetRealStatus",
        kind,
        value,
        Some((
            fmi2StatusKind_fmi2LastSuccessfulTime,
            "fmi2LastSuccessfulTime",
            last,
        )),
    )
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_status(c, "fmi2GetIntegerStatus", kind, value, None)
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let terminated: fn(&Instance) -> fmi2Boolean = |i| i.terminated as fmi2Boolean;
    get_status(
        c,
        "fmi2GetBooleanStatus",
        kind,
        value,
        Some((fmi2StatusKind_fmi2Terminated, "fmi2Terminated", terminated)),
    )
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    get_status(c, "fmi2GetStringStatus", kind, value, None)
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    with_component(c, "fmi2CancelStep", |_| {
        Err("not supported: fmi2DoStep is synchronous and never returns fmi2Pending".into())
    })
}

macro_rules! unsupported {
    ($name:ident, $why:expr, $($arg:ident : $t:ty),*) => {
        /// Not offered by this FMU: logs and returns fmi2Error.
        ///
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi2Component, $(_: $t),*) -> fmi2Status {
            with_component(c, stringify!($name), |_| Err(format!("not supported: {}", $why)))
        }
    };
}

const NO_ME: &str = "this FMU is Co-Simulation only (no Model Exchange)";
unsupported!(fmi2GetDirectionalDerivative, "providesDirectionalDerivative is false",
    a: *const fmi2ValueReference, b: usize, d: *const fmi2ValueReference, e: usize, f: *const fmi2Real, g: *mut fmi2Real);
unsupported!(fmi2SetRealInputDerivatives, "canInterpolateInputs is false",
    a: *const fmi2ValueReference, b: usize, d: *const fmi2Integer, e: *const fmi2Real);
unsupported!(fmi2GetRealOutputDerivatives, "maxOutputDerivativeOrder is 0",
    a: *const fmi2ValueReference, b: usize, d: *const fmi2Integer, e: *mut fmi2Real);
unsupported!(fmi2EnterEventMode, NO_ME,);
unsupported!(fmi2NewDiscreteStates, NO_ME, a: *mut fmi2EventInfo);
unsupported!(fmi2EnterContinuousTimeMode, NO_ME,);
unsupported!(fmi2CompletedIntegratorStep, NO_ME, a: fmi2Boolean, b: *mut fmi2Boolean, d: *mut fmi2Boolean);
unsupported!(fmi2SetTime, NO_ME, a: fmi2Real);
unsupported!(fmi2SetContinuousStates, NO_ME, a: *const fmi2Real, b: usize);
unsupported!(fmi2GetDerivatives, NO_ME, a: *mut fmi2Real, b: usize);
unsupported!(fmi2GetEventIndicators, NO_ME, a: *mut fmi2Real, b: usize);
unsupported!(fmi2GetContinuousStates, NO_ME, a: *mut fmi2Real, b: usize);
unsupported!(fmi2GetNominalsOfContinuousStates, NO_ME, a: *mut fmi2Real, b: usize);
