//! One FMU instance: parameters, inputs, the Co-Simulation state machine, and the core
//! `Simulation`. No FFI here: `cosim/` checks the C pointers and arguments for the entry
//! points of `fmi2_ffi.rs` (FMI 2.0) and `fmi3_ffi.rs` (FMI 3.0). The state machine is FMI
//! 2.0's, whose states FMI 3.0's Co-Simulation without event mode has too (step mode is
//! `StepComplete`).

use crate::variables::{Binding, Causality, Dispatch, VarType, Variability, Variable};
use cpg_biped_core::actor::Feedback;
use cpg_biped_core::actor::Theta;
use cpg_biped_core::options::{ModelOptions, Naming};
use cpg_biped_core::params::FallParams;
use cpg_biped_core::sim::{Outputs, SimState};
use cpg_biped_core::terrain::{
    InclineVertical, RoughSpec, DEFAULT_ROUGH_SEED, DEFAULT_ROUGH_SPACING,
};
use cpg_biped_core::{Control, KneeStop, ModelParams, Simulation};
use serde::{Deserialize, Serialize};

/// States of the FMI 2.0 Co-Simulation state machine (FMI 2.0 spec, section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// After a step returned fmi2Discard (the robot fell with `stop_on_fall`).
    StepFailed,
    Terminated,
    Error,
}

/// Parameter values (the start values of the table unless set).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    pub theta: [f64; 9],
    pub u0: f64,
    pub slope_deg: f64,
    pub slope_start: f64,
    pub seed: i32,
    pub perturb: bool,
    pub actor_enabled: bool,
    pub knee_stop: i32,
    pub step_size: f64,
    pub stop_on_fall: bool,
    /// Right and left leg offsets of the initial posture, rad.
    #[serde(default)]
    pub leg_offsets: [f64; 2],
    /// The slope by tilted gravity (`Terrain::Incline`) instead of from `slope_start`.
    #[serde(default)]
    pub incline: bool,
    /// On the incline, angles read from gravity's vertical (`InclineVertical::Gravity`).
    #[serde(default)]
    pub incline_from_gravity: bool,
    /// A fall: the hip below this height above the terrain, m.
    #[serde(default = "default_fall_height")]
    pub fall_height: f64,
    /// A fall also: a thigh turned further than this from the vertical, rad; 0 = off.
    #[serde(default)]
    pub fall_thigh_angle: f64,
    /// Rough ground's amplitude, m; 0: none.
    #[serde(default)]
    pub rough_amplitude: f64,
    /// Rough ground's spacing, m.
    #[serde(default = "default_rough_spacing")]
    pub rough_spacing: f64,
    /// Rough ground's seed.
    #[serde(default = "default_rough_seed")]
    pub rough_seed: i32,
}

/// The default spacing of rough ground, for snapshots saved before it existed.
fn default_rough_spacing() -> f64 {
    DEFAULT_ROUGH_SPACING
}

/// The default seed of rough ground, for snapshots saved before it existed.
fn default_rough_seed() -> i32 {
    DEFAULT_ROUGH_SEED as i32
}

/// docs/model.md §8's fall height, for snapshots saved before `fall_height` existed.
fn default_fall_height() -> f64 {
    FallParams::default().min_hip_height
}

impl Settings {
    /// The start values of the variable table.
    pub fn from_table(d: &Dispatch) -> Self {
        let mut s = Settings {
            theta: [0.0; 9],
            u0: 0.0,
            slope_deg: 0.0,
            slope_start: 0.0,
            seed: 0,
            perturb: false,
            actor_enabled: false,
            knee_stop: 0,
            step_size: 0.0,
            stop_on_fall: false,
            leg_offsets: [0.0; 2],
            incline: false,
            incline_from_gravity: false,
            fall_height: 0.0,
            fall_thigh_angle: 0.0,
            rough_amplitude: 0.0,
            rough_spacing: 0.0,
            rough_seed: 0,
        };
        for v in d.reals.iter().chain(&d.integers).chain(&d.booleans) {
            if v.causality == Causality::Parameter {
                s.set(v.binding, v.start.expect("parameters have a start value"));
            }
        }
        s
    }

    fn set(&mut self, b: Binding, v: f64) {
        match b {
            Binding::Theta(i) => self.theta[i] = v,
            Binding::U0 => self.u0 = v,
            Binding::SlopeDeg => self.slope_deg = v,
            Binding::SlopeStart => self.slope_start = v,
            Binding::Seed => self.seed = v as i32,
            Binding::PerturbInitialPosture => self.perturb = v != 0.0,
            Binding::ActorEnabled => self.actor_enabled = v != 0.0,
            Binding::KneeStop => self.knee_stop = v as i32,
            Binding::StepSize => self.step_size = v,
            Binding::StopOnFall => self.stop_on_fall = v != 0.0,
            Binding::LegOffset(leg) => self.leg_offsets[leg] = v,
            Binding::SlopeIncline => self.incline = v != 0.0,
            Binding::SlopeInclineFromGravity => self.incline_from_gravity = v != 0.0,
            Binding::FallHeight => self.fall_height = v,
            Binding::FallThighAngle => self.fall_thigh_angle = v,
            Binding::RoughAmplitude => self.rough_amplitude = v,
            Binding::RoughSpacing => self.rough_spacing = v,
            Binding::RoughSeed => self.rough_seed = v as i32,
            _ => unreachable!("not a parameter: {b:?}"),
        }
    }

    fn get(&self, b: Binding) -> f64 {
        let flag = |f: bool| if f { 1.0 } else { 0.0 };
        match b {
            Binding::Theta(i) => self.theta[i],
            Binding::U0 => self.u0,
            Binding::SlopeDeg => self.slope_deg,
            Binding::SlopeStart => self.slope_start,
            Binding::Seed => self.seed as f64,
            Binding::PerturbInitialPosture => flag(self.perturb),
            Binding::ActorEnabled => flag(self.actor_enabled),
            Binding::KneeStop => self.knee_stop as f64,
            Binding::StepSize => self.step_size,
            Binding::StopOnFall => flag(self.stop_on_fall),
            Binding::LegOffset(leg) => self.leg_offsets[leg],
            Binding::SlopeIncline => flag(self.incline),
            Binding::SlopeInclineFromGravity => flag(self.incline_from_gravity),
            Binding::FallHeight => self.fall_height,
            Binding::FallThighAngle => self.fall_thigh_angle,
            Binding::RoughAmplitude => self.rough_amplitude,
            Binding::RoughSpacing => self.rough_spacing,
            Binding::RoughSeed => self.rough_seed as f64,
            _ => unreachable!("not a parameter: {b:?}"),
        }
    }

    /// The core model parameters: these parameters as the core's [`ModelOptions`]; errors
    /// name the FMU variable.
    pub fn model(&self) -> Result<ModelParams, String> {
        if self.incline_from_gravity && !self.incline {
            return Err(
                "slope_incline_from_gravity: needs slope_incline (it says how an incline reads its angles)"
                    .to_string(),
            );
        }
        let terrain = if self.rough_amplitude != 0.0 {
            if self.slope_deg != 0.0 || self.incline {
                return Err(format!(
                    "rough_amplitude: rough ground needs slope_deg = 0 (and slope_incline off), got slope_deg = {}",
                    self.slope_deg
                ));
            }
            if self.rough_seed < 0 {
                return Err(format!("rough_seed: must be >= 0, got {}", self.rough_seed));
            }
            let spec = RoughSpec {
                amplitude: self.rough_amplitude,
                spacing: self.rough_spacing,
                seed: self.rough_seed as u64,
            };
            // Checked here to name the variable (`rough_spacing`); drawn once, by the model.
            spec.validate("rough").map_err(|e| match e {
                cpg_biped_core::Error::InvalidParameter { field, reason } => {
                    format!("`{}`: {reason}", field.replace('.', "_"))
                }
                other => other.to_string(),
            })?;
            Some(spec.describe())
        } else {
            None
        };
        let knee_stop = match self.knee_stop {
            0 => KneeStop::Smooth,
            1 => KneeStop::AsPrinted,
            k => {
                return Err(format!(
                    "knee_stop: must be 0 (smooth) or 1 (as printed), got {k}"
                ))
            }
        };
        if self.seed < 0 {
            return Err(format!("seed: must be >= 0, got {}", self.seed));
        }
        let options = ModelOptions {
            u0: self.u0,
            terrain,
            slope: self.slope_deg,
            slope_start: (!self.incline).then_some(self.slope_start),
            incline: self.incline,
            angles_from: if self.incline_from_gravity {
                InclineVertical::Gravity
            } else {
                InclineVertical::SlopeNormal
            },
            leg_offsets: self.leg_offsets,
            dt: self.step_size,
            knee_stop,
            fall_height: self.fall_height,
            // 0 is off (docs/model.md's fall); fmi2SetReal refuses a negative one (its min).
            fall_thigh_angle: (self.fall_thigh_angle != 0.0).then_some(self.fall_thigh_angle),
        };
        let m = options
            .model(|_| Err(std::io::Error::other("the FMU takes no terrain files")))
            .map_err(|e| e.named(Naming::Fmu))?;
        Theta(self.theta)
            .validate("theta")
            .map_err(|e| e.to_string())?;
        Ok(m)
    }
}

/// Everything `fmi2GetFMUstate` captures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub settings: Settings,
    pub inputs: [f64; 6],
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub sim: Option<SimState>,
    pub terminated: bool,
    pub last_successful_time: f64,
}

/// How a communication step ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepResult {
    Ok,
    /// The robot fell with `stop_on_fall`: the simulation is over (fmi2Discard).
    Fell,
}

/// The outputs of the current state, computed once per state (a master reads many
/// variables per communication step).
#[derive(Debug, Clone, Copy)]
struct Readings {
    outputs: Outputs,
    feedback: Feedback,
    cost: f64,
    fallen: bool,
}

impl Readings {
    fn of(sim: &Simulation) -> Self {
        Self {
            outputs: sim.outputs(),
            feedback: sim.feedback(),
            cost: sim.cost(),
            fallen: sim.fallen(),
        }
    }
}

/// An FMU instance.
pub struct Instance {
    pub name: String,
    pub dispatch: Dispatch,
    pub start_settings: Settings,
    pub settings: Settings,
    pub inputs: [f64; 6],
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub sim: Option<Simulation>,
    pub terminated: bool,
    pub last_successful_time: f64,
    pub logging_on: bool,
    /// The API's prefix in messages: "fmi2" or "fmi3".
    pub api: &'static str,
    /// Cache of the outputs; cleared whenever the simulation changes.
    readings: Option<Readings>,
}

const TIME_TOLERANCE: f64 = 1e-9;

/// The states in which variables (and FMI 3.0's `time`) may be read.
const READABLE: [Phase; 5] = [
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::StepFailed,
    Phase::Terminated,
    Phase::Error,
];

impl Instance {
    pub fn new(name: &str, logging_on: bool) -> Self {
        let dispatch = Dispatch::new();
        let settings = Settings::from_table(&dispatch);
        Self {
            name: name.to_string(),
            dispatch,
            start_settings: settings,
            settings,
            inputs: [0.0; 6],
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            sim: None,
            terminated: false,
            last_successful_time: 0.0,
            logging_on,
            api: "fmi2",
            readings: None,
        }
    }

    /// An instance for the FMI 3.0 API (its messages name fmi3 calls).
    pub fn new_fmi3(name: &str, logging_on: bool) -> Self {
        Self {
            api: "fmi3",
            ..Self::new(name, logging_on)
        }
    }

    /// The name of the API call `call` ("DoStep" → "fmi2DoStep").
    fn call(&self, call: &str) -> String {
        format!("{}{call}", self.api)
    }

    /// Model time, s.
    pub fn time(&self) -> f64 {
        self.start_time + self.sim.as_ref().map_or(0.0, |s| s.time())
    }

    /// Model time, s, read as a variable (FMI 3.0's `time`): in the states [`Self::get`]
    /// reads in.
    pub fn read_time(&self) -> Result<f64, String> {
        self.require(&READABLE, "GetFloat64")?;
        Ok(self.time())
    }

    /// Replaces the simulation and forgets the cached outputs.
    fn set_sim(&mut self, sim: Option<Simulation>) {
        self.sim = sim;
        self.readings = None;
    }

    /// Back to the instantiated state with start values (fmi2Reset).
    pub fn reset(&mut self) {
        let name = std::mem::take(&mut self.name);
        let (logging, api) = (self.logging_on, self.api);
        *self = Instance {
            api,
            ..Instance::new(&name, logging)
        };
    }

    fn variable(&self, t: VarType, vr: u32) -> Result<&Variable, String> {
        self.dispatch
            .of(t)
            .get(vr as usize)
            .ok_or_else(|| format!("{t:?} value reference {vr} does not exist"))
    }

    /// Builds the simulation from the settings (at initialisation and for Get in
    /// initialization mode).
    fn build(&mut self) -> Result<(), String> {
        let model = self.settings.model()?;
        let mut sim =
            Simulation::new(model, self.settings.seed as u64).map_err(|e| e.to_string())?;
        sim.reset(Some(self.settings.seed as u64), self.settings.perturb);
        self.set_sim(Some(sim));
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        self.require(&[Phase::Instantiated], "SetupExperiment")?;
        if !start.is_finite() {
            return Err(format!("startTime must be finite, got {start}"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(format!(
                    "stopTime {stop} must be finite and >= startTime {start}"
                ));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> Result<(), String> {
        self.require(&[Phase::Instantiated], "EnterInitializationMode")?;
        self.phase = Phase::InitializationMode;
        self.set_sim(None);
        Ok(())
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        self.require(&[Phase::InitializationMode], "ExitInitializationMode")?;
        self.build()?;
        self.last_successful_time = self.time();
        self.phase = Phase::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<(), String> {
        self.require(&[Phase::StepComplete, Phase::StepFailed], "Terminate")?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Checks that the API call `call` ("DoStep", without the prefix) may be made now.
    pub fn require(&self, allowed: &[Phase], call: &str) -> Result<(), String> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            Err(format!(
                "{} is not allowed in state {:?} (allowed in {:?})",
                self.call(call),
                self.phase,
                allowed
            ))
        }
    }

    /// Reads a variable; in initialization mode the simulation is (re)built on demand.
    pub fn get(&mut self, t: VarType, vr: u32) -> Result<f64, String> {
        self.require(&READABLE, "Get*")?;
        let var = self.variable(t, vr)?;
        let (binding, causality) = (var.binding, var.causality);
        match causality {
            Causality::Parameter => return Ok(self.settings.get(binding)),
            Causality::Input => {
                if let Binding::Input(k) = binding {
                    return Ok(self.inputs[k]);
                }
            }
            Causality::Output => {}
        }
        if self.readings.is_none() {
            if self.phase == Phase::InitializationMode && self.sim.is_none() {
                let name = var.name.clone();
                self.build()
                    .map_err(|e| format!("{name}: cannot compute while {e}"))?;
            }
            let sim = self
                .sim
                .as_ref()
                .ok_or("no simulation to read outputs from")?;
            self.readings = Some(Readings::of(sim));
        }
        let r = self.readings.as_ref().expect("just computed");
        let o = &r.outputs;
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        Ok(match binding {
            Binding::Physical(i) => o.physical[i],
            Binding::Omega(i) => r.feedback[i],
            Binding::NeuronOutput(i) => o.neuron_outputs[i],
            Binding::Torque(i) => o.torques[i],
            Binding::Contact(i) => flag(o.contact[i]),
            Binding::Cost => r.cost,
            Binding::Fallen => flag(r.fallen),
            Binding::Joint(j, axis) => o.joints[j][axis],
            other => unreachable!("output binding {other:?}"),
        })
    }

    /// Writes a variable, checking causality, variability, the state and the value.
    pub fn set(&mut self, t: VarType, vr: u32, value: f64) -> Result<(), String> {
        let var = self.variable(t, vr)?.clone();
        if var.causality == Causality::Output {
            return Err(format!("{} is an output and cannot be set", var.name));
        }
        let before_init = matches!(self.phase, Phase::Instantiated | Phase::InitializationMode);
        let allowed = before_init
            || (self.phase == Phase::StepComplete
                && (var.variability == Variability::Tunable || var.causality == Causality::Input));
        if !allowed {
            return Err(format!(
                "{} ({:?} {:?}) cannot be set in state {:?}",
                var.name, var.variability, var.causality, self.phase
            ));
        }
        if !value.is_finite() {
            return Err(format!("{}: value must be finite, got {value}", var.name));
        }
        if let Some(min) = var.min {
            if value < min {
                return Err(format!("{}: {value} is below its minimum {min}", var.name));
            }
        }
        if let Some(max) = var.max {
            if value > max {
                return Err(format!("{}: {value} is above its maximum {max}", var.name));
            }
        }
        match var.binding {
            Binding::Input(k) => self.inputs[k] = value,
            b => {
                self.settings.set(b, value);
                if self.phase == Phase::InitializationMode {
                    self.set_sim(None); // rebuilt from the new settings on demand
                }
            }
        }
        Ok(())
    }

    /// A communication step: `h` must be a positive multiple of `step_size`, starting at
    /// the current time. With `stop_on_fall`, a fall ends the simulation: at the control
    /// interval it is found in if `return_at_fall` (FMI 2.0's discarded step, FMI 3.0's early
    /// return), else at the step's end (FMI 3.0 without early return).
    pub fn do_step(
        &mut self,
        current: f64,
        h: f64,
        return_at_fall: bool,
    ) -> Result<StepResult, String> {
        self.require(&[Phase::StepComplete], "DoStep")?;
        let now = self.time();
        if !current.is_finite() || (current - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return Err(format!(
                "currentCommunicationPoint {current} is not the FMU's time {now}"
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(format!(
                "communicationStepSize must be positive and finite, got {h}"
            ));
        }
        let dt = self.settings.step_size;
        let ratio = h / dt;
        let n = ratio.round();
        if n < 1.0 || (ratio - n).abs() > 1e-6 * n.max(1.0) {
            return Err(format!(
                "communicationStepSize {h} s is not a multiple of step_size {dt} s"
            ));
        }
        let theta = Theta(self.settings.theta);
        let control = if self.settings.actor_enabled {
            Control::StochasticWithOffset(theta, self.inputs)
        } else {
            Control::External(self.inputs)
        };
        let stop_on_fall = self.settings.stop_on_fall;
        self.readings = None;
        let no_simulation = format!("{}: no simulation", self.call("DoStep"));
        let sim = self.sim.as_mut().ok_or(no_simulation)?;
        let spi = sim.model().steps_per_interval as u64;
        let mut left = n as u64;
        while left > 0 {
            // Whole control intervals at a time, so a fall stops the step promptly.
            let k = left.min(spi - sim.state().steps % spi);
            if let Err(e) = sim.advance_steps(k, &control) {
                self.phase = Phase::Error;
                return Err(format!("at t = {}: {e}", self.start_time + sim.time()));
            }
            left -= k;
            if stop_on_fall && sim.fallen() && (return_at_fall || left == 0) {
                self.last_successful_time = self.start_time + sim.time();
                self.terminated = true;
                self.phase = Phase::StepFailed;
                return Ok(StepResult::Fell);
            }
        }
        self.last_successful_time = self.time();
        Ok(StepResult::Ok)
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            settings: self.settings,
            inputs: self.inputs,
            phase: self.phase,
            start_time: self.start_time,
            stop_time: self.stop_time,
            sim: self.sim.as_ref().map(|s| s.snapshot()),
            terminated: self.terminated,
            last_successful_time: self.last_successful_time,
        }
    }

    pub fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        let sim = match &s.sim {
            Some(state) => {
                let model = s.settings.model()?;
                let mut sim =
                    Simulation::new(model, s.settings.seed as u64).map_err(|e| e.to_string())?;
                sim.restore(state.clone()).map_err(|e| e.to_string())?;
                Some(sim)
            }
            None => None,
        };
        self.settings = s.settings;
        self.inputs = s.inputs;
        self.phase = s.phase;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.set_sim(sim);
        self.terminated = s.terminated;
        self.last_successful_time = s.last_successful_time;
        Ok(())
    }
}

/// Magic bytes of a serialized FMU state.
pub const STATE_MAGIC: &[u8; 8] = b"CPGBFMU\x01";

/// Versioned, pointer-free serialization: magic, GUID length and bytes, JSON body.
pub fn serialize_snapshot(s: &Snapshot, guid: &str) -> Vec<u8> {
    let mut out = STATE_MAGIC.to_vec();
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&serde_json::to_vec(s).expect("snapshots serialise"));
    out
}

/// Parses bytes of `serialize_snapshot`; rejects foreign, truncated or corrupt buffers.
pub fn deserialize_snapshot(bytes: &[u8], guid: &str) -> Result<Snapshot, String> {
    if bytes.len() < 12 || &bytes[..8] != STATE_MAGIC {
        return Err("not a cpg_biped FMU state (bad magic or version)".into());
    }
    let n = u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize;
    let body = bytes.get(12 + n..).ok_or("truncated FMU state")?;
    if &bytes[12..12 + n] != guid.as_bytes() {
        return Err("FMU state is from another model version (GUID differs)".into());
    }
    serde_json::from_slice(body).map_err(|e| format!("corrupt FMU state: {e}"))
}
