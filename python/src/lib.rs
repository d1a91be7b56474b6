//! PyO3 bindings of `cpg_biped_core` for the Python package `cpg_biped` (python/cpg_biped).
//! No model logic here: Python values in, core calls, plain values out. Every fallible call
//! raises `ValueError` with a message naming the argument; a panic is caught and raised as
//! `RuntimeError`, never unwound into Python.

use cpg_biped_core::evaluate::{run_test_task, Push, TestTask};
use cpg_biped_core::learner::{
    Budget, CurveRow, LearnerChoice, RECOMMENDED_LEARNER, START_VARIANCE,
};
use cpg_biped_core::options::{ModelOptions, Naming, OPTION_NAMES};
use cpg_biped_core::robustness::robustness_report;
use cpg_biped_core::sim::OBSERVATION_SIZE;
use cpg_biped_core::theta_file::{same_model, with_test_of, ThetaFile};
use cpg_biped_core::{actor, Control, ModelParams, Theta};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use pythonize::Depythonizer;
use std::panic::{catch_unwind, AssertUnwindSafe};

mod vector;

pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Runs `f`, turning a panic into `RuntimeError`.
pub(crate) fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| {
        Err(PyRuntimeError::new_err(
            "cpg_biped: internal error (a Rust panic); please report it",
        ))
    })
}

/// The model of keyword `options`: the core's [`ModelOptions`] by their field names (the
/// CLI's flags with `_` for `-`: `u0`, `terrain` (text, a path ending in ".csv" read from
/// disk), `slope` (degrees), `slope_start` (m), `incline`, `angles_from` ("slope-normal" or
/// "gravity"), `leg_offsets` (right, left; rad), `dt` (s), `knee_stop` ("smooth" or
/// "as-printed"), `fall_height` (m), `fall_thigh_angle` (rad, or None)); an unknown or
/// ill-typed option is a `ValueError` naming it.
pub(crate) fn model_of(options: Option<&Bound<'_, PyDict>>) -> PyResult<ModelParams> {
    let mut members = Vec::new();
    if let Some(options) = options {
        for (key, value) in options.iter() {
            members.push((key.extract::<String>()?, value));
        }
    }
    let mut readers: Vec<(String, Depythonizer)> = members
        .iter()
        .map(|(key, value)| (key.clone(), Depythonizer::from_object(value)))
        .collect();
    ModelOptions::from_members(readers.iter_mut().map(|(k, d)| (k.clone(), d)))
        .and_then(|o| o.model(|path| std::fs::read_to_string(path)))
        .map_err(|e| value_error(e.named(Naming::Keyword)))
}

/// The model θ is tested in: `model` (the call's options), checked against `theta_model`,
/// the JSON of the model of the θ file θ came from, as the CLI checks `--theta FILE`
/// (the terrain and the perturbation are the test's own); with `file_model` the file's
/// model with the call's terrain and perturbation; with `other_model` the call's anyway.
fn model_for_theta(
    model: ModelParams,
    theta_model: Option<&str>,
    other_model: bool,
    file_model: bool,
) -> PyResult<ModelParams> {
    let Some(json) = theta_model else {
        if file_model {
            return Err(value_error("file_model: θ comes with no model"));
        }
        return Ok(model);
    };
    let trained =
        ModelParams::from_json(json).map_err(|e| value_error(format!("theta: model: {e}")))?;
    if file_model {
        let m = with_test_of(&trained, &model);
        m.validate()
            .map_err(|e| value_error(format!("file_model: {e}")))?;
        return Ok(m);
    }
    if other_model || same_model(&trained, &model) {
        return Ok(model);
    }
    Err(value_error(
        "theta: the θ file comes from another model than this call's options make; give the options that make it, file_model=True to test it in the file's model, or other_model=True to test it in this call's",
    ))
}

/// θ from 8 or 9 numbers (θ9 `variance` if 8).
pub(crate) fn theta_of(values: Vec<f64>, variance: f64, name: &str) -> PyResult<Theta> {
    let theta = match values.len() {
        8 => Theta::new(values.try_into().expect("length 8"), variance),
        9 => Theta(values.try_into().expect("length 9")),
        n => {
            return Err(value_error(format!(
                "{name}: expected 8 or 9 numbers (θ1..θ8, θ9), got {n}"
            )))
        }
    };
    theta.validate(name).map_err(value_error)?;
    Ok(theta)
}

/// The environment's observation ([`cpg_biped_core::Simulation::observation`]) as
/// native-endian f64 bytes, and the hip x (m).
fn observation_bytes(sim: &cpg_biped_core::Simulation) -> ([u8; OBSERVATION_SIZE * 8], f64) {
    let mut bytes = [0u8; OBSERVATION_SIZE * 8];
    for (chunk, v) in bytes.chunks_exact_mut(8).zip(sim.observation()) {
        chunk.copy_from_slice(&v.to_ne_bytes());
    }
    (bytes, hip_x(sim))
}

/// The hip's forward position x1, m (the environment's `info["hip_x"]`).
pub(crate) fn hip_x(sim: &cpg_biped_core::Simulation) -> f64 {
    sim.state().x[0]
}

/// Hip, knee R, knee L, ankle R, ankle L as x, y pairs (10 numbers), m.
pub(crate) fn joints_of(sim: &cpg_biped_core::Simulation) -> Vec<f64> {
    sim.outputs().joints.iter().flatten().copied().collect()
}

/// The environment's control: u = `action`, plus μ(θ, ω) of eq. (20) with `residual`'s θ
/// (θ9 = 0: no noise).
pub(crate) fn env_control(residual: Option<Theta>, action: [f64; 6]) -> Control {
    match residual {
        Some(theta) => Control::StochasticWithOffset(theta, action),
        None => Control::External(action),
    }
}

/// One simulation of the CPG-driven biped, stepped one control interval (0.01 s) at a time
/// with the caller's u (docs/model.md §6: added to the flexors, subtracted from the extensors).
#[pyclass(module = "cpg_biped._core")]
struct Simulation {
    sim: cpg_biped_core::Simulation,
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (seed=0, **options))]
    fn new(seed: u64, options: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guarded(|| {
            let model = model_of(options)?;
            let sim = cpg_biped_core::Simulation::new(model, seed).map_err(value_error)?;
            Ok(Self { sim })
        })
    }

    /// The model parameters as JSON (docs/model.md's members; a checkpoint's `model`).
    fn model_json(&self) -> PyResult<String> {
        serde_json::to_string(self.sim.params()).map_err(value_error)
    }

    /// Back to the initial posture (randomised if `perturb`, from `seed`'s draws); the seed
    /// also restarts the random draws of the stochastic policy.
    #[pyo3(signature = (seed=None, perturb=false))]
    fn reset(&mut self, seed: Option<u64>, perturb: bool) {
        self.sim.reset(seed, perturb);
    }

    /// One control interval with u (6 numbers, one per joint: hip R, hip L, knee R, knee L,
    /// ankle R, ankle L); returns (cost of eq. 21, fallen).
    fn step(&mut self, u: Vec<f64>) -> PyResult<(f64, bool)> {
        guarded(|| {
            let u: [f64; 6] = u.try_into().map_err(|u: Vec<f64>| {
                value_error(format!(
                    "u: expected 6 numbers (one per joint), got {}",
                    u.len()
                ))
            })?;
            if let Some(i) = u.iter().position(|v| !v.is_finite()) {
                return Err(value_error(format!("u[{i}]: must be finite, got {}", u[i])));
            }
            let o = self.sim.step(&Control::External(u)).map_err(value_error)?;
            Ok((o.cost, o.fallen))
        })
    }

    /// The environment's step, in one call: one control interval with u = `action` (6
    /// numbers), plus μ(`residual`, ω) of eq. (20) when θ `residual` (8 numbers) is given.
    /// Returns (observation as 32 native-endian f64 in a bytearray: ω, `physical()`,
    /// `neurons()`; cost of eq. 21; fallen; time, s; hip x, m). Errors name `action`.
    #[pyo3(signature = (action, residual=None))]
    fn step_env<'py>(
        &mut self,
        py: Python<'py>,
        action: Vec<f64>,
        residual: Option<[f64; 8]>,
    ) -> PyResult<(Bound<'py, PyByteArray>, f64, bool, f64, f64)> {
        guarded(|| {
            let u: [f64; 6] = action.try_into().map_err(|a: Vec<f64>| {
                value_error(format!("action: expected 6 numbers, got {}", a.len()))
            })?;
            if let Some(i) = u.iter().position(|v| !v.is_finite()) {
                return Err(value_error(format!(
                    "action: must be finite (no NaN or infinity); action[{i}] is {}",
                    u[i]
                )));
            }
            let residual = residual.map(|weights| Theta::new(weights, 0.0));
            let o = self
                .sim
                .step(&env_control(residual, u))
                .map_err(value_error)?;
            let (bytes, hip_x) = observation_bytes(&self.sim);
            Ok((
                PyByteArray::new(py, &bytes),
                o.cost,
                o.fallen,
                self.sim.time(),
                hip_x,
            ))
        })
    }

    /// The environment's observation now, as `step_env` returns it.
    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyByteArray> {
        PyByteArray::new(py, &observation_bytes(&self.sim).0)
    }

    /// ω, the sensory feedback the actor sees now (8 numbers, docs/model.md §6's order).
    fn feedback(&self) -> Vec<f64> {
        self.sim.feedback().iter().copied().collect()
    }
    /// x1, h1 (hip, m), a2..a5 (rad) and their rates.
    fn physical(&self) -> Vec<f64> {
        self.sim.outputs().physical.to_vec()
    }
    /// The 12 neurons' outputs y1..y12.
    fn neurons(&self) -> Vec<f64> {
        self.sim.outputs().neuron_outputs.to_vec()
    }
    /// Hip, knee R, knee L, ankle R, ankle L as x, y pairs (10 numbers), m.
    fn joints(&self) -> Vec<f64> {
        joints_of(&self.sim)
    }
    /// Terrain height at x, m.
    fn terrain_height(&self, x: f64) -> f64 {
        self.sim.params().terrain.height(x)
    }
    /// Model time, s.
    fn time(&self) -> f64 {
        self.sim.time()
    }
    fn fallen(&self) -> bool {
        self.sim.fallen()
    }
    /// Why it fell ("the hip too low", "a thigh past the limit", ...), or None.
    fn fall_cause(&self) -> Option<String> {
        self.sim.fall().map(|f| f.cause.describe().to_string())
    }
    /// The control interval, s.
    fn control_interval(&self) -> f64 {
        self.sim.params().timing.control_interval
    }
    /// The whole dynamic state as JSON.
    fn snapshot(&self) -> String {
        serde_json::to_string(&self.sim.snapshot()).expect("states serialise")
    }
    /// Restores a `snapshot`.
    fn restore(&mut self, snapshot: &str) -> PyResult<()> {
        guarded(|| {
            let s = serde_json::from_str(snapshot)
                .map_err(|e| value_error(format!("snapshot: {e}")))?;
            self.sim.restore(s).map_err(value_error)
        })
    }
}

/// μ(θ, ω) of eq. (20): the policy mean for θ (8 or 9 numbers) and ω (8 numbers).
#[pyfunction]
fn policy_mean(theta: Vec<f64>, omega: Vec<f64>) -> PyResult<Vec<f64>> {
    let theta = theta_of(theta, 0.0, "theta")?;
    let omega: [f64; 8] = omega.try_into().map_err(|w: Vec<f64>| {
        value_error(format!("omega: expected 8 numbers, got {}", w.len()))
    })?;
    let w = actor::Feedback::from(omega);
    Ok(actor::policy_mean(&theta, &w).to_vec())
}

/// The paper's test task (`cpg-biped evaluate`): `trials` walks of θ from randomised starts
/// until a fall or `limit` s, each pushed by `push` m/s (`evaluate --push`) in [5 s, 5 s +
/// `push_window`] if given (the window defaults to one stride of θ); returns {"successes",
/// "trials", "mean_walk_time_s"}.
#[pyfunction]
#[pyo3(signature = (theta, trials=100, limit=20.0, seed=1, variance=0.01, push=None, push_window=None, theta_model=None, other_model=false, file_model=false, **options))]
#[allow(clippy::too_many_arguments)]
fn evaluate(
    py: Python<'_>,
    theta: Vec<f64>,
    trials: u32,
    limit: f64,
    seed: u64,
    variance: f64,
    push: Option<f64>,
    push_window: Option<f64>,
    theta_model: Option<&str>,
    other_model: bool,
    file_model: bool,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyDict>> {
    let model = model_for_theta(model_of(options)?, theta_model, other_model, file_model)?;
    let theta = theta_of(theta, variance, "theta")?;
    let push = match (push, push_window) {
        (Some(dv), Some(window_s)) => Some(Push {
            delta_v_mps: dv,
            window_s,
        }),
        (Some(dv), None) => {
            let over = || Push::over_a_stride(&model, &theta, dv).map_err(value_error);
            Some(py.detach(|| guarded(over))?)
        }
        (None, Some(_)) => return Err(value_error("push_window: needs push")),
        (None, None) => None,
    };
    if let Some(p) = &push {
        p.validate(["push", "push_window"]).map_err(value_error)?;
    }
    let task = TestTask {
        theta,
        trials,
        limit_s: limit,
        seed,
        perturb: true,
        push,
    };
    task.validate()
        .map_err(|e| value_error(e.to_string().replace("`limit_s`", "`limit`")))?;
    let summary = py.detach(|| guarded(|| run_test_task(&model, &task).map_err(value_error)))?;
    let d = PyDict::new(py);
    d.set_item("successes", summary.successes)?;
    d.set_item("trials", summary.trials)?;
    d.set_item("mean_walk_time_s", summary.mean_walk_time_s)?;
    Ok(d.unbind())
}

/// The robustness report (`cpg-biped robustness --json`'s rows): θ on the five slopes, rough
/// ground and pushes, `trials` trials of `limit` s each; a list of dicts with "name",
/// "condition", "push_window_s" and "successes", "trials", "mean_walk_time_s".
#[pyfunction]
#[pyo3(signature = (theta, trials=100, limit=20.0, seed=1, variance=0.01, theta_model=None, other_model=false, file_model=false, **options))]
#[allow(clippy::too_many_arguments)]
fn robustness(
    py: Python<'_>,
    theta: Vec<f64>,
    trials: u32,
    limit: f64,
    seed: u64,
    variance: f64,
    theta_model: Option<&str>,
    other_model: bool,
    file_model: bool,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let model = model_for_theta(model_of(options)?, theta_model, other_model, file_model)?;
    let theta = theta_of(theta, variance, "theta")?;
    if trials == 0 {
        return Err(value_error("trials: must be at least 1"));
    }
    let rows = py.detach(|| {
        guarded(|| {
            robustness_report(&model, &theta, trials, limit, seed)
                .map_err(|e| value_error(e.to_string().replace("`limit_s`", "`limit`")))
        })
    })?;
    serde_json::to_string(&rows).map_err(value_error)
}

/// A learner run (`cpg-biped train`): `learner` from θ `start` (8 or 9 numbers) for at most
/// `episodes` episodes or until it has passed its check. Returns {"theta" (recommended, θ9
/// the test variance), "selected_by", "episodes", "simulated_s", "finished", "curve" (one
/// dict per iteration of a batch learner, or per episode of the paper's), "checkpoint"}.
#[pyfunction]
#[pyo3(signature = (learner=RECOMMENDED_LEARNER, start=None, episodes=5000, seed=1, variance=START_VARIANCE, terrains=None, **options))]
#[allow(clippy::too_many_arguments)]
fn train(
    py: Python<'_>,
    learner: &str,
    start: Option<Vec<f64>>,
    episodes: u64,
    seed: u64,
    variance: f64,
    terrains: Option<String>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Py<PyDict>> {
    let model = model_of(options)?;
    let start = theta_of(start.unwrap_or_else(|| vec![0.0; 8]), variance, "start")?;
    let choice = LearnerChoice::by_name(learner).ok_or_else(|| {
        value_error(format!(
            "learner: expected one of {}, got {learner:?}",
            cpg_biped_core::learner::learner_names()
        ))
    })?;
    let read = |path: &str| std::fs::read_to_string(path);
    let mut l = choice
        .start_over(
            model,
            &start,
            seed,
            terrains.as_deref(),
            read,
            Naming::Keyword,
        )
        .map_err(value_error)?;
    let budget =
        Budget::new(l.as_ref(), episodes).map_err(|e| value_error(format!("episodes: {e}")))?;
    let rows = py.detach(|| {
        guarded(|| {
            let mut rows = Vec::new();
            while budget.goes_on(l.as_ref()) {
                rows.push(l.iterate().map_err(value_error)?);
            }
            Ok(rows)
        })
    })?;
    let recommended = l.recommended().map_err(value_error)?;
    let curve: Vec<String> = rows
        .iter()
        .map(|r| match r {
            CurveRow::Episode(e) => serde_json::to_string(e),
            CurveRow::Iteration(i) => serde_json::to_string(i),
        })
        .collect::<Result<_, _>>()
        .map_err(value_error)?;
    let json = py.import("json")?;
    let d = PyDict::new(py);
    d.set_item("theta", recommended.theta.0.to_vec())?;
    d.set_item("selected_by", recommended.selected_by)?;
    d.set_item("episodes", l.episodes())?;
    d.set_item("simulated_s", l.simulated_s())?;
    d.set_item("finished", l.finished())?;
    let parsed: PyResult<Vec<Bound<'_, PyAny>>> = curve
        .iter()
        .map(|c| json.call_method1("loads", (c,)))
        .collect();
    d.set_item("curve", parsed?)?;
    d.set_item("checkpoint", l.checkpoint_json())?;
    Ok(d.unbind())
}

/// A θ file's text read by the core (`ThetaFile::from_json`): (θ1..θ8, θ9 or None, the test
/// variance or None, the JSON of its model or None); a `ValueError` saying what is wrong,
/// naming the member.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn theta_file(text: &str) -> PyResult<(Vec<f64>, Option<f64>, Option<f64>, Option<String>)> {
    let file = ThetaFile::from_json(text).map_err(|e| value_error(e.reason()))?;
    let model = match &file.model {
        Some(m) => Some(serde_json::to_string(m).map_err(value_error)?),
        None => None,
    };
    Ok((
        file.weights.to_vec(),
        file.variance,
        file.test_variance,
        model,
    ))
}

/// Every learner name `train` takes (`train --learner`'s).
#[pyfunction]
fn learners() -> Vec<&'static str> {
    cpg_biped_core::learner::learner_list()
}

/// The shipped walkers (thetas/*.json) as {name: θ file JSON text}.
#[pyfunction]
fn shipped_walkers() -> Vec<(&'static str, &'static str)> {
    vec![
        (
            "cma-es-all-terrain",
            include_str!("../../thetas/cma-es-all-terrain.json"),
        ),
        ("cma-es-zero", include_str!("../../thetas/cma-es-zero.json")),
        (
            "cma-es-slope",
            include_str!("../../thetas/cma-es-slope.json"),
        ),
    ]
}

/// θ1..θ8 of the paper's presets: [(name, weights)].
#[pyfunction]
fn presets() -> Vec<(&'static str, Vec<f64>)> {
    cpg_biped_core::ThetaPreset::ALL
        .iter()
        .map(|p| (p.name(), p.weights().to_vec()))
        .collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Simulation>()?;
    m.add_class::<vector::VectorSimulation>()?;
    m.add_function(wrap_pyfunction!(policy_mean, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(train, m)?)?;
    m.add_function(wrap_pyfunction!(robustness, m)?)?;
    m.add_function(wrap_pyfunction!(shipped_walkers, m)?)?;
    m.add_function(wrap_pyfunction!(theta_file, m)?)?;
    m.add_function(wrap_pyfunction!(learners, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add("OPTIONS", OPTION_NAMES.to_vec())?;
    Ok(())
}
