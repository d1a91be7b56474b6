//! The FMI 3.0 Co-Simulation C API, beside the FMI 2.0 one (`fmi2_ffi.rs`) in the same library:
//! each entry point is a few lines over the shared co-simulation layer ([`crate::cosim`]),
//! which checks the handle, the pointers, the arguments and the call sequence, catches panics
//! (one becomes fmi3Error) and logs each error through the importer's callback.
//!
//! Variables are those of the FMI 3.0 view (`fmi3_variables.rs`): θ, u and ω are arrays, and
//! a Get or Set of an array moves all its elements. A fall with `stop_on_fall` sets
//! `terminateSimulation`; with `earlyReturnAllowed` the step also returns early, at the fall.
//! No event mode, Model Exchange, Scheduled Execution, clocks or derivatives: those entry
//! points log and return fmi3Error (the instantiate functions return NULL).

use crate::cosim::{self, fmu_state, values, Api, Component, Instantiation};
use crate::fmi3_variables::{instantiation_token, variables3, Variable3, TIME_VR};
use crate::instance::{Instance, Phase, StepResult};
use crate::variables::VarType;
use fmi_sys::fmi3::*;
use std::ffi::c_char;

/// The FMI 3.0 part of a component: the importer's logger, its early-return choice and the
/// FMI 3.0 view of the variables.
pub(crate) struct Fmi3 {
    logger: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    early_return_allowed: bool,
    variables: Vec<Variable3>,
}

impl Fmi3 {
    /// The variable of value reference `vr` (not `time`).
    fn variable(&self, vr: fmi3ValueReference) -> Result<&Variable3, String> {
        vr.checked_sub(1)
            .and_then(|i| self.variables.get(i as usize))
            .ok_or_else(|| format!("value reference {vr} does not exist"))
    }
}

impl Api for Fmi3 {
    type Status = fmi3Status;
    const OK: fmi3Status = fmi3Status_fmi3OK;
    const DISCARD: fmi3Status = fmi3Status_fmi3Discard;
    const ERROR: fmi3Status = fmi3Status_fmi3Error;
    const FMU_STATE: &'static str = "FMUState";
    const VRS_ARG: &'static str = "valueReferences";
    const VALUES_ARG: &'static str = "values";

    fn send(&self, _instance_name: &str, status: fmi3Status, category: &str, message: &str) {
        if let Some(logger) = self.logger {
            // FMI 3.0's logger takes the message as it is (no printf formatting).
            let (c, m) = (cosim::cstring(category), cosim::cstring(message));
            unsafe { logger(self.environment, status, c.as_ptr(), m.as_ptr()) };
        }
    }

    /// The table rows behind `vr`, an array variable's in order; `time` (value reference 0)
    /// is a Float64.
    fn places_of(&self, vr: fmi3ValueReference, t: VarType) -> Result<values::Places<'_>, String> {
        if vr == TIME_VR && t == VarType::Real {
            return Ok(values::Places::one(values::Place::Time));
        }
        let v = self.variable(vr)?;
        if v.var_type != t {
            return Err(format!(
                "{} (value reference {vr}) is a {:?} variable, not {t:?}",
                v.name, v.var_type
            ));
        }
        Ok(values::Places::rows(&v.rows))
    }
}

const OK: fmi3Status = Fmi3::OK;

fn with_component(
    instance: fmi3Instance,
    call: &str,
    f: impl FnOnce(&mut Component<Fmi3>) -> Result<fmi3Status, String>,
) -> fmi3Status {
    cosim::with_component::<Fmi3>(instance, call, f)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    fmi3Version.as_ptr() as *const c_char
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let call = "fmi3SetDebugLogging";
    unsafe { cosim::set_debug_logging::<Fmi3>(instance, call, logging_on, n, categories) }
}

/// # Safety
/// Called by an FMI 3.0 importer with FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token_arg: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let api = Fmi3 {
        logger: log_message,
        environment: instance_environment,
        early_return_allowed,
        variables: variables3(),
    };
    let how = Instantiation {
        call: "fmi3InstantiateCoSimulation",
        name: instance_name,
        token_arg: (instantiation_token_arg, "instantiationToken"),
        token: instantiation_token(),
        refusals: &[
            (
                event_mode_used,
                "eventModeUsed: this FMU has no event mode (hasEventMode is false)",
            ),
            (
                n_required_intermediate_variables > 0,
                "requiredIntermediateVariables: this FMU provides no intermediate updates",
            ),
        ],
    };
    unsafe { cosim::instantiate(api, how, Instance::new_fmi3, logging_on) }
}

/// An interface type this FMU does not offer: logs why and returns NULL.
fn not_instantiated(
    environment: fmi3InstanceEnvironment,
    logger: fmi3LogMessageCallback,
    call: &str,
) -> fmi3Instance {
    let api = Fmi3 {
        logger,
        environment,
        early_return_allowed: false,
        variables: Vec::new(),
    };
    let message = format!("{call}: not supported: this FMU is Co-Simulation only");
    api.send("", Fmi3::ERROR, "logStatusError", &message);
    std::ptr::null_mut()
}

/// Not offered: this FMU is Co-Simulation only. Logs and returns NULL.
///
/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    not_instantiated(
        instance_environment,
        log_message,
        "fmi3InstantiateModelExchange",
    )
}

/// Not offered: this FMU is Co-Simulation only. Logs and returns NULL.
///
/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let call = "fmi3InstantiateScheduledExecution";
    not_instantiated(instance_environment, log_message, call)
}

/// # Safety
/// `instance` is NULL or an instance from `fmi3InstantiateCoSimulation`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    unsafe { cosim::free::<Fmi3>(instance) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    with_component(instance, "fmi3EnterInitializationMode", |comp| {
        let i = &mut comp.instance;
        i.require(&[Phase::Instantiated], "EnterInitializationMode")?;
        i.setup_experiment(start_time, stop_time_defined.then_some(stop_time))?;
        i.enter_initialization().map(|()| OK)
    })
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    let call = "fmi3ExitInitializationMode";
    cosim::transition::<Fmi3>(instance, call, Instance::exit_initialization)
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    cosim::transition::<Fmi3>(instance, "fmi3Terminate", Instance::terminate)
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    cosim::reset::<Fmi3>(instance, "fmi3Reset")
}

/// Get for the FMI 3.0 types this FMU has: Float64 (the table's Real), Int32 (Integer) and
/// Boolean.
macro_rules! getter {
    ($name:ident, $ctype:ty, $vtype:expr, $conv:expr) => {
        /// # Safety
        /// FMI 3.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            values: *mut $ctype,
            n_values: usize,
        ) -> fmi3Status {
            let call = stringify!($name);
            unsafe {
                values::get_values::<Fmi3, _>(
                    instance, call, $vtype, vrs, n_vrs, values, n_values, $conv,
                )
            }
        }
    };
}

macro_rules! setter {
    ($name:ident, $ctype:ty, $vtype:expr, $conv:expr) => {
        /// # Safety
        /// FMI 3.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            instance: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            values: *const $ctype,
            n_values: usize,
        ) -> fmi3Status {
            let call = stringify!($name);
            unsafe {
                values::set_values::<Fmi3, _>(
                    instance, call, $vtype, vrs, n_vrs, values, n_values, $conv,
                )
            }
        }
    };
}

getter!(fmi3GetFloat64, fmi3Float64, VarType::Real, |x| x);
getter!(fmi3GetInt32, fmi3Int32, VarType::Integer, |x| x as i32);
getter!(fmi3GetBoolean, fmi3Boolean, VarType::Boolean, |x| x != 0.0);
setter!(fmi3SetFloat64, fmi3Float64, VarType::Real, |x| x);
setter!(fmi3SetInt32, fmi3Int32, VarType::Integer, |x| x as f64);
setter!(fmi3SetBoolean, fmi3Boolean, VarType::Boolean, |x| if x {
    1.0
} else {
    0.0
});

macro_rules! absent_type {
    ($get:ident, $set:ident, $ctype:ty, $type_name:expr) => {
        /// # Safety
        /// FMI 3.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            _values: *mut $ctype,
            _n_values: usize,
        ) -> fmi3Status {
            unsafe { values::no_values::<Fmi3>(instance, stringify!($get), $type_name, vrs, n_vrs) }
        }

        /// # Safety
        /// FMI 3.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            _values: *const $ctype,
            _n_values: usize,
        ) -> fmi3Status {
            unsafe { values::no_values::<Fmi3>(instance, stringify!($set), $type_name, vrs, n_vrs) }
        }
    };
}

absent_type!(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32, "Float32");
absent_type!(fmi3GetInt8, fmi3SetInt8, fmi3Int8, "Int8");
absent_type!(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8, "UInt8");
absent_type!(fmi3GetInt16, fmi3SetInt16, fmi3Int16, "Int16");
absent_type!(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16, "UInt16");
absent_type!(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32, "UInt32");
absent_type!(fmi3GetInt64, fmi3SetInt64, fmi3Int64, "Int64");
absent_type!(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64, "UInt64");
absent_type!(fmi3GetString, fmi3SetString, fmi3String, "String");

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    unsafe { values::no_values::<Fmi3>(instance, "fmi3GetBinary", "Binary", vrs, n_vrs) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    unsafe { values::no_values::<Fmi3>(instance, "fmi3SetBinary", "Binary", vrs, n_vrs) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    unsafe { values::no_values::<Fmi3>(instance, "fmi3GetClock", "Clock", vrs, n_vrs) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    unsafe { values::no_values::<Fmi3>(instance, "fmi3SetClock", "Clock", vrs, n_vrs) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe { fmu_state::get::<Fmi3>(instance, "fmi3GetFMUState", state) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    unsafe { fmu_state::set::<Fmi3>(instance, "fmi3SetFMUState", state) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    unsafe { fmu_state::free::<Fmi3>(instance, "fmi3FreeFMUState", state) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    let call = "fmi3SerializedFMUStateSize";
    unsafe { fmu_state::serialized_size::<Fmi3>(instance, call, state, size) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    let call = "fmi3SerializeFMUState";
    unsafe { fmu_state::serialize::<Fmi3>(instance, call, state, bytes, size) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    let call = "fmi3DeserializeFMUState";
    unsafe { fmu_state::deserialize::<Fmi3>(instance, call, bytes, size, state) }
}

/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    _no_set_fmu_state_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    with_component(instance, "fmi3DoStep", |comp| {
        let outputs = [
            (event_handling_needed.is_null(), "eventHandlingNeeded"),
            (terminate_simulation.is_null(), "terminateSimulation"),
            (early_return.is_null(), "earlyReturn"),
            (last_successful_time.is_null(), "lastSuccessfulTime"),
        ];
        if let Some((_, name)) = outputs.iter().find(|(null, _)| *null) {
            return Err(format!("{name} is NULL"));
        }
        let result = comp
            .instance
            .do_step(current, h, comp.api.early_return_allowed)?;
        let t = comp.instance.last_successful_time;
        let fell = result == StepResult::Fell;
        unsafe {
            *event_handling_needed = false;
            *terminate_simulation = fell;
            *early_return = fell && t < current + h - 1e-9 * (current + h).abs().max(1.0);
            *last_successful_time = t;
        }
        if fell {
            comp.log(
                OK,
                "logEvents",
                &format!("fmi3DoStep: the robot fell; simulation terminated at t = {t} s"),
            );
        }
        Ok(OK)
    })
}

/// fmi3GetNumberOfVariableDependencies: the table declares no dependencies, so none is
/// known (FMI 3.0: the importer then assumes every output depends on every input).
///
/// # Safety
/// FMI 3.0 arguments.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _vr: fmi3ValueReference,
    _n: *mut usize,
) -> fmi3Status {
    let call = "fmi3GetNumberOfVariableDependencies";
    cosim::unsupported::<Fmi3>(
        instance,
        call,
        "modelDescription.xml declares no dependencies",
    )
}

macro_rules! unsupported {
    ($name:ident, $why:expr, $($t:ty),*) => {
        /// Not offered by this FMU: logs and returns fmi3Error.
        ///
        /// # Safety
        /// FMI 3.0 arguments.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, $(_: $t),*) -> fmi3Status {
            cosim::unsupported::<Fmi3>(instance, stringify!($name), $why)
        }
    };
}

const NO_EVENTS: &str = "this FMU has no event mode (hasEventMode is false)";
const NO_ME: &str = "this FMU is Co-Simulation only (no Model Exchange)";
const NO_CLOCKS: &str = "this FMU has no clocks";
unsupported!(
    fmi3GetVariableDependencies,
    "modelDescription.xml declares no dependencies",
    fmi3ValueReference,
    *mut usize,
    *mut fmi3ValueReference,
    *mut usize,
    *mut fmi3DependencyKind,
    usize
);
unsupported!(
    fmi3GetDirectionalDerivative,
    "providesDirectionalDerivatives is false",
    *const fmi3ValueReference,
    usize,
    *const fmi3ValueReference,
    usize,
    *const fmi3Float64,
    usize,
    *mut fmi3Float64,
    usize
);
unsupported!(
    fmi3GetAdjointDerivative,
    "providesAdjointDerivatives is false",
    *const fmi3ValueReference,
    usize,
    *const fmi3ValueReference,
    usize,
    *const fmi3Float64,
    usize,
    *mut fmi3Float64,
    usize
);
unsupported!(
    fmi3EnterConfigurationMode,
    "this FMU has no structural parameters",
);
unsupported!(
    fmi3ExitConfigurationMode,
    "this FMU has no structural parameters",
);
unsupported!(
    fmi3GetIntervalDecimal,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *mut fmi3Float64,
    *mut fmi3IntervalQualifier
);
unsupported!(
    fmi3GetIntervalFraction,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *mut fmi3UInt64,
    *mut fmi3UInt64,
    *mut fmi3IntervalQualifier
);
unsupported!(
    fmi3GetShiftDecimal,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *mut fmi3Float64
);
unsupported!(
    fmi3GetShiftFraction,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *mut fmi3UInt64,
    *mut fmi3UInt64
);
unsupported!(
    fmi3SetIntervalDecimal,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *const fmi3Float64
);
unsupported!(
    fmi3SetIntervalFraction,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *const fmi3UInt64,
    *const fmi3UInt64
);
unsupported!(
    fmi3SetShiftDecimal,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *const fmi3Float64
);
unsupported!(
    fmi3SetShiftFraction,
    NO_CLOCKS,
    *const fmi3ValueReference,
    usize,
    *const fmi3UInt64,
    *const fmi3UInt64
);
unsupported!(fmi3EvaluateDiscreteStates, NO_EVENTS,);
unsupported!(
    fmi3UpdateDiscreteStates,
    NO_EVENTS,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Float64
);
unsupported!(fmi3EnterEventMode, NO_EVENTS,);
unsupported!(
    fmi3EnterStepMode,
    "without event mode, fmi3ExitInitializationMode enters step mode",
);
unsupported!(fmi3EnterContinuousTimeMode, NO_ME,);
unsupported!(
    fmi3CompletedIntegratorStep,
    NO_ME,
    fmi3Boolean,
    *mut fmi3Boolean,
    *mut fmi3Boolean
);
unsupported!(fmi3SetTime, NO_ME, fmi3Float64);
unsupported!(fmi3SetContinuousStates, NO_ME, *const fmi3Float64, usize);
unsupported!(
    fmi3GetContinuousStateDerivatives,
    NO_ME,
    *mut fmi3Float64,
    usize
);
unsupported!(fmi3GetEventIndicators, NO_ME, *mut fmi3Float64, usize);
unsupported!(fmi3GetContinuousStates, NO_ME, *mut fmi3Float64, usize);
unsupported!(
    fmi3GetNominalsOfContinuousStates,
    NO_ME,
    *mut fmi3Float64,
    usize
);
unsupported!(fmi3GetNumberOfEventIndicators, NO_ME, *mut usize);
unsupported!(fmi3GetNumberOfContinuousStates, NO_ME, *mut usize);
unsupported!(
    fmi3GetOutputDerivatives,
    "maxOutputDerivativeOrder is 0",
    *const fmi3ValueReference,
    usize,
    *const fmi3Int32,
    *mut fmi3Float64,
    usize
);
unsupported!(
    fmi3ActivateModelPartition,
    "this FMU is Co-Simulation only (no Scheduled Execution)",
    fmi3ValueReference,
    fmi3Float64
);

/// Every entry point has the signature of fmi3FunctionTypes.h (a compile-time check).
#[allow(dead_code)]
const SIGNATURES: () = {
    let _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: fmi3ResetTYPE = Some(fmi3Reset);
    let _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: fmi3GetStringTYPE = Some(fmi3GetString);
    let _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: fmi3SetStringTYPE = Some(fmi3SetString);
    let _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
    let _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
};
