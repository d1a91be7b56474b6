//! The FMI 2.0 Co-Simulation C API: each entry point is a few lines over the shared
//! co-simulation layer ([`crate::cosim`]), which checks the handle, the pointers, the
//! arguments and the call sequence, catches panics (one becomes fmi2Error, never an unwind
//! into C) and logs each error through the master's callback.

use crate::cosim::{self, fmu_state, values, Api, Component, Instantiation};
use crate::instance::{Instance, StepResult};
use crate::variables::{guid, VarType};
use fmi_sys::fmi2::*;
use std::ffi::c_char;

/// The FMI 2.0 part of a component: the master's logger.
pub(crate) struct Fmi2 {
    logger: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
}

impl Api for Fmi2 {
    type Status = fmi2Status;
    const OK: fmi2Status = fmi2Status_fmi2OK;
    const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
    const ERROR: fmi2Status = fmi2Status_fmi2Error;
    const FMU_STATE: &'static str = "FMUstate";
    const VRS_ARG: &'static str = "vr";
    const VALUES_ARG: &'static str = "value";

    fn send(&self, instance_name: &str, status: fmi2Status, category: &str, message: &str) {
        if let Some(logger) = self.logger {
            // The message is pre-formatted: escape '%' so printf-style loggers print it as is.
            let (n, c, m) = (
                cosim::cstring(instance_name),
                cosim::cstring(category),
                cosim::cstring(&message.replace('%', "%%")),
            );
            unsafe { logger(self.environment, n.as_ptr(), status, c.as_ptr(), m.as_ptr()) };
        }
    }

    /// FMI 2.0's value references are the table's rows, one value each (the instance
    /// checks that the row exists).
    fn places_of(&self, vr: u32, _t: VarType) -> Result<values::Places<'_>, String> {
        Ok(values::Places::one(values::Place::Row(vr)))
    }
}

const OK: fmi2Status = Fmi2::OK;
const DISCARD: fmi2Status = Fmi2::DISCARD;

fn with_component(
    c: fmi2Component,
    call: &str,
    f: impl FnOnce(&mut Component<Fmi2>) -> Result<fmi2Status, String>,
) -> fmi2Status {
    cosim::with_component::<Fmi2>(c, call, f)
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
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let f = unsafe { &*functions };
    let api = Fmi2 {
        logger: f.logger,
        environment: f.componentEnvironment,
    };
    let how = Instantiation {
        call: "fmi2Instantiate",
        name: instance_name,
        token_arg: (fmu_guid, "fmuGUID"),
        token: guid(),
        refusals: &[(
            fmu_type != fmi2Type_fmi2CoSimulation,
            "this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)",
        )],
    };
    unsafe { cosim::instantiate(api, how, Instance::new, logging_on != 0) }
}

/// # Safety
/// `c` is NULL or a component from `fmi2Instantiate`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    unsafe { cosim::free::<Fmi2>(c) }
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
    let on = logging_on != 0;
    unsafe { cosim::set_debug_logging::<Fmi2>(c, "fmi2SetDebugLogging", on, n, categories) }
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
        let stop = (stop_time_defined != 0).then_some(stop_time);
        comp.instance
            .setup_experiment(start_time, stop)
            .map(|()| OK)
    })
}

/// A state-machine call with no arguments: `Instance::$method` checks the state.
macro_rules! transition {
    ($name:ident, $method:ident) => {
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi2Component) -> fmi2Status {
            cosim::transition::<Fmi2>(c, stringify!($name), Instance::$method)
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
    cosim::reset::<Fmi2>(c, "fmi2Reset")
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
            let call = stringify!($name);
            unsafe { values::get_values::<Fmi2, _>(c, call, $vtype, vr, nvr, value, nvr, $conv) }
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
            let call = stringify!($name);
            unsafe { values::set_values::<Fmi2, _>(c, call, $vtype, vr, nvr, value, nvr, $conv) }
        }
    };
}

getter!(fmi2GetReal, fmi2Real, VarType::Real, |x| x);
getter!(fmi2GetInteger, fmi2Integer, VarType::Integer, |x| x
    as fmi2Integer);
getter!(
    fmi2GetBoolean,
    fmi2Boolean,
    VarType::Boolean,
    |x| (x != 0.0) as fmi2Boolean
);
setter!(fmi2SetReal, fmi2Real, VarType::Real, |x| x);
setter!(fmi2SetInteger, fmi2Integer, VarType::Integer, |x| x as f64);
setter!(
    fmi2SetBoolean,
    fmi2Boolean,
    VarType::Boolean,
    |x| if x != 0 { 1.0 } else { 0.0 }
);

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe { values::no_values::<Fmi2>(c, "fmi2GetString", "String", vr, nvr) }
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
    unsafe { values::no_values::<Fmi2>(c, "fmi2SetString", "String", vr, nvr) }
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    unsafe { fmu_state::get::<Fmi2>(c, "fmi2GetFMUstate", state) }
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { fmu_state::set::<Fmi2>(c, "fmi2SetFMUstate", state) }
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe { fmu_state::free::<Fmi2>(c, "fmi2FreeFMUstate", state) }
}

/// # Safety
/// FMI 2.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe { fmu_state::serialized_size::<Fmi2>(c, "fmi2SerializedFMUstateSize", state, size) }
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
    let call = "fmi2SerializeFMUstate";
    unsafe { fmu_state::serialize::<Fmi2>(c, call, state, bytes.cast(), size) }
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
    let call = "fmi2DeSerializeFMUstate";
    unsafe { fmu_state::deserialize::<Fmi2>(c, call, bytes.cast(), size, state) }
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
    let why = "fmi2DoStep is synchronous and never returns fmi2Pending";
    cosim::unsupported::<Fmi2>(c, "fmi2CancelStep", why)
}

macro_rules! unsupported {
    ($name:ident, $why:expr, $($arg:ident : $t:ty),*) => {
        /// Not offered by this FMU: logs and returns fmi2Error.
        ///
        /// # Safety
        /// FMI 2.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: fmi2Component, $(_: $t),*) -> fmi2Status {
            cosim::unsupported::<Fmi2>(c, stringify!($name), $why)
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
