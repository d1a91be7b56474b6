//! `VectorSimulation`: the N simulations of `cpg_biped.vector.CpgBipedVectorEnv`, stepped
//! in one call through the core's [`step_all`] (SIMD lanes across rayon threads), the GIL
//! released, results written into the caller's numpy arrays. Python keeps the environment's
//! contract (autoreset, seeds, infos); this side checks shapes and values and steps.

use crate::{env_control, guarded, hip_x, joints_of, model_of, theta_of, value_error};
use cpg_biped_core::lane_trials::{observe_stepped, step_all};
use cpg_biped_core::sim::OBSERVATION_SIZE;
use cpg_biped_core::{Control, Result as CoreResult, Simulation, StepOutcome, Theta};
use numpy::{
    PyReadonlyArray1, PyReadonlyArray2, PyReadwriteArray1, PyReadwriteArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Actions per environment: u for hip R, hip L, knee R, knee L, ankle R, ankle L.
const ACTIONS: usize = 6;
/// More environments than any machine steps usefully; a bound that keeps the buffers sane.
const MAX_ENVS: usize = 1 << 20;

/// N simulations of one model, stepped together.
#[pyclass(module = "cpg_biped._core")]
pub(crate) struct VectorSimulation {
    sims: Vec<Simulation>,
    /// θ of `residual=`: u = μ(θ, ω) + action (θ9 = 0, no noise).
    residual: Option<Theta>,
    /// A pool of `threads` threads, or rayon's global pool.
    pool: Option<rayon::ThreadPool>,
    controls: Vec<Option<Control>>,
    outcomes: Vec<Option<CoreResult<StepOutcome>>>,
}

/// An error naming the array `name` unless its shape is `expected`.
fn checked_len(name: &str, shape: &[usize], expected: &[usize]) -> PyResult<()> {
    if shape != expected {
        return Err(value_error(format!(
            "{name}: expected shape {expected:?}, got {shape:?}"
        )));
    }
    Ok(())
}

/// `work` with the GIL released, on `pool` or rayon's global pool.
fn detached<T: Send>(
    py: Python<'_>,
    pool: Option<&rayon::ThreadPool>,
    work: impl FnOnce() -> T + Send,
) -> T {
    match pool {
        Some(pool) => py.detach(|| pool.install(work)),
        None => py.detach(work),
    }
}

impl VectorSimulation {
    /// Environment `index`, or an error naming it.
    fn sim(&self, index: usize) -> PyResult<&Simulation> {
        self.sims.get(index).ok_or_else(|| {
            value_error(format!(
                "index: expected an environment below {}, got {index}",
                self.sims.len()
            ))
        })
    }

    /// Environment i's control from row i of `actions`, or None where `skip[i]`; a
    /// non-finite action is an error naming the environment and the action.
    fn fill_controls(
        &mut self,
        actions: &PyReadonlyArray2<'_, f64>,
        skip: Option<&PyReadonlyArray1<'_, bool>>,
    ) -> PyResult<()> {
        let actions = actions.as_array();
        let skip = skip.map(|s| s.as_array());
        for i in 0..self.sims.len() {
            if skip.as_ref().is_some_and(|s| s[i]) {
                self.controls[i] = None;
                continue;
            }
            let mut u = [0.0; ACTIONS];
            for (j, (u, a)) in u.iter_mut().zip(actions.row(i).iter()).enumerate() {
                if !a.is_finite() {
                    return Err(value_error(format!(
                        "actions: environment {i}'s action[{j}] is {a}; actions must be finite \
                         (no NaN or infinity)"
                    )));
                }
                *u = *a;
            }
            self.controls[i] = Some(env_control(self.residual, u));
        }
        Ok(())
    }
}

#[pymethods]
impl VectorSimulation {
    /// `num_envs` simulations of the model of keyword `options` (as `Simulation`'s), each at
    /// the unperturbed posture; `threads` threads of its own, or rayon's global pool.
    #[new]
    #[pyo3(signature = (num_envs, threads=None, residual=None, **options))]
    fn new(
        num_envs: i64,
        threads: Option<i64>,
        residual: Option<[f64; 8]>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        guarded(|| {
            let n = usize::try_from(num_envs)
                .ok()
                .filter(|n| (1..=MAX_ENVS).contains(n))
                .ok_or_else(|| {
                    value_error(format!(
                        "num_envs: expected 1 to {MAX_ENVS} environments, got {num_envs}"
                    ))
                })?;
            let pool = match threads {
                None => None,
                Some(t) if (1..=1024).contains(&t) => Some(
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(t as usize)
                        .build()
                        .map_err(|e| value_error(format!("threads: {e}")))?,
                ),
                Some(t) => {
                    return Err(value_error(format!(
                        "threads: expected 1 to 1024 threads, or None for all cores, got {t}"
                    )))
                }
            };
            // θ9 = 0: no noise on u = μ(θ, ω) + action.
            let residual = residual
                .map(|weights| theta_of(weights.to_vec(), 0.0, "residual"))
                .transpose()?;
            let model = model_of(options)?;
            let first = Simulation::new(model, 0).map_err(value_error)?;
            Ok(Self {
                sims: vec![first; n],
                residual,
                pool,
                controls: vec![None; n],
                outcomes: (0..n).map(|_| None).collect(),
            })
        })
    }

    fn num_envs(&self) -> usize {
        self.sims.len()
    }

    /// The model parameters as JSON, as `Simulation.model_json`.
    fn model_json(&self) -> PyResult<String> {
        serde_json::to_string(self.sims[0].params()).map_err(value_error)
    }

    /// Resets environment i where `mask[i]`, with its RNG seeded by `seeds[i]` (the posture
    /// drawn if `perturb`), and writes its observation, hip x (m) and time (s) into row i of
    /// `observations`, `hip_x` and `time_s`.
    #[allow(clippy::too_many_arguments)]
    fn reset(
        &mut self,
        mask: PyReadonlyArray1<'_, bool>,
        seeds: PyReadonlyArray1<'_, u64>,
        perturb: bool,
        mut observations: PyReadwriteArray2<'_, f64>,
        mut hip_x_out: PyReadwriteArray1<'_, f64>,
        mut time_s: PyReadwriteArray1<'_, f64>,
    ) -> PyResult<()> {
        guarded(|| {
            let n = self.sims.len();
            checked_len("mask", mask.shape(), &[n])?;
            checked_len("seeds", seeds.shape(), &[n])?;
            checked_len("observations", observations.shape(), &[n, OBSERVATION_SIZE])?;
            checked_len("hip_x", hip_x_out.shape(), &[n])?;
            checked_len("time_s", time_s.shape(), &[n])?;
            let (mask, seeds) = (mask.as_array(), seeds.as_array());
            let mut observations = observations.as_array_mut();
            let (mut hip_x_out, mut time_s) = (hip_x_out.as_array_mut(), time_s.as_array_mut());
            for (i, sim) in self.sims.iter_mut().enumerate() {
                if mask[i] {
                    sim.reset(Some(seeds[i]), perturb);
                    for (o, v) in observations.row_mut(i).iter_mut().zip(sim.observation()) {
                        *o = v;
                    }
                    hip_x_out[i] = hip_x(sim);
                    time_s[i] = sim.time();
                }
            }
            Ok(())
        })
    }

    /// One control interval of every environment i not in `skip` with u = `actions[i]`
    /// (plus μ(residual, ω)); writes row i of `observations`, `rewards` (−cost of eq. 21),
    /// `terminated` (fallen), `time_s` and `hip_x`. A skipped environment's row is left as it
    /// is, its reward 0 and `terminated` false. A non-finite action is a `ValueError` naming
    /// the environment and the action, before anything is stepped.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, f64>,
        skip: PyReadonlyArray1<'_, bool>,
        mut observations: PyReadwriteArray2<'_, f64>,
        mut rewards: PyReadwriteArray1<'_, f64>,
        mut terminated: PyReadwriteArray1<'_, bool>,
        mut time_s: PyReadwriteArray1<'_, f64>,
        mut hip_x_out: PyReadwriteArray1<'_, f64>,
    ) -> PyResult<()> {
        guarded(|| {
            let n = self.sims.len();
            checked_len("actions", actions.shape(), &[n, ACTIONS])?;
            checked_len("skip", skip.shape(), &[n])?;
            checked_len("observations", observations.shape(), &[n, OBSERVATION_SIZE])?;
            for (name, shape) in [
                ("rewards", rewards.shape()),
                ("terminated", terminated.shape()),
                ("time_s", time_s.shape()),
                ("hip_x", hip_x_out.shape()),
            ] {
                checked_len(name, shape, &[n])?;
            }
            self.fill_controls(&actions, Some(&skip))?;
            let observations = observations
                .as_slice_mut()
                .map_err(|_| value_error("observations: expected a contiguous array"))?;
            let (sims, controls, outcomes) = (&mut self.sims, &self.controls, &mut self.outcomes);
            detached(py, self.pool.as_ref(), move || {
                step_all(sims, controls, outcomes);
                observe_stepped(sims, controls, observations);
            });
            let mut rewards = rewards.as_array_mut();
            let mut terminated = terminated.as_array_mut();
            let (mut time_s, mut hip_x_out) = (time_s.as_array_mut(), hip_x_out.as_array_mut());
            for (i, outcome) in self.outcomes.iter().enumerate() {
                let (reward, fallen) = match outcome {
                    None => (0.0, false),
                    Some(Ok(o)) => (-o.cost, o.fallen),
                    Some(Err(e)) => {
                        return Err(value_error(format!("environment {i}: {}", e.reason())))
                    }
                };
                rewards[i] = reward;
                terminated[i] = fallen;
                time_s[i] = self.sims[i].time();
                hip_x_out[i] = hip_x(&self.sims[i]);
            }
            Ok(())
        })
    }

    /// Steps every environment `steps` control intervals with u = `actions[i]` held, in one
    /// call and writing nothing: the Rust batch's own rate, for python/benchmarks. An
    /// environment that falls is not stepped again. Returns the environment-steps run.
    fn advance(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray2<'_, f64>,
        steps: u32,
    ) -> PyResult<u64> {
        guarded(|| {
            let n = self.sims.len();
            checked_len("actions", actions.shape(), &[n, ACTIONS])?;
            self.fill_controls(&actions, None)?;
            let mut controls = std::mem::take(&mut self.controls);
            let (sims, outcomes) = (&mut self.sims, &mut self.outcomes);
            let work = || {
                let mut run = 0u64;
                for _ in 0..steps {
                    step_all(sims, &controls, outcomes);
                    for (c, o) in controls.iter_mut().zip(outcomes.iter()) {
                        match o {
                            Some(Ok(o)) if !o.fallen => run += 1,
                            Some(_) => {
                                run += 1;
                                *c = None;
                            }
                            None => {}
                        }
                    }
                }
                run
            };
            let run = detached(py, self.pool.as_ref(), work);
            self.controls = controls;
            Ok(run)
        })
    }

    /// Why each environment fell ("the hip too low", ...), or None.
    fn fall_causes(&self) -> Vec<Option<String>> {
        self.sims
            .iter()
            .map(|s| s.fall().map(|f| f.cause.describe().to_string()))
            .collect()
    }

    /// Environment `index`'s joints as `Simulation.joints` gives them.
    fn joints(&self, index: usize) -> PyResult<Vec<f64>> {
        Ok(joints_of(self.sim(index)?))
    }

    /// Terrain height at x, m (one model for every environment).
    fn terrain_height(&self, x: f64) -> f64 {
        self.sims[0].params().terrain.height(x)
    }

    /// Environment `index`'s whole dynamic state as JSON, as `Simulation.snapshot`.
    fn snapshot(&self, index: usize) -> PyResult<String> {
        serde_json::to_string(&self.sim(index)?.snapshot()).map_err(value_error)
    }
}
