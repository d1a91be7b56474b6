//! wasm-bindgen bindings over `cpg_biped_core` for the browser page. No model logic here:
//! parameters in, core calls, drawing data out. Every fallible call returns a JS exception
//! with the core's message; inputs are validated so that nothing panics.

use cpg_biped_core::best_window::{BestWindowTracker, DEFAULT_BEST_WINDOW};
use cpg_biped_core::evaluate::{Push, TestTally, TestTask, Trial};
use cpg_biped_core::learner::cma_es;
use cpg_biped_core::learner::natural_ac;
use cpg_biped_core::learner::{
    batch_from_checkpoint_json, ActorCritic, BatchLearner, Checkpoint, CurveRow, LearnerChoice,
    LearnerParams, LearnerPreset, WalkJob, WalkOutcome, RECOMMENDED_LEARNER,
};
use cpg_biped_core::options::{ModelOptions, Naming};
use cpg_biped_core::params::{FallParams, CALIBRATED_LEG_OFFSETS, MAX_LEG_OFFSET};
use cpg_biped_core::terrain::DEFAULT_SLOPE_START_X;
use cpg_biped_core::theta_file::{page_theta_file, ThetaFile};
use cpg_biped_core::{Control, ModelParams, Simulation, Theta, ThetaPreset};
use wasm_bindgen::prelude::*;

fn js<E: std::fmt::Display>(e: E) -> JsError {
    JsError::new(&e.to_string())
}

/// θ from 9 numbers (θ1..θ8, θ9), checked.
fn theta_from(values: &[f64]) -> Result<Theta, JsError> {
    if values.len() != 9 {
        return Err(JsError::new(&format!(
            "theta: expected 9 numbers (θ1..θ9), got {}",
            values.len()
        )));
    }
    let t = Theta(values.try_into().expect("length checked"));
    t.validate("theta").map_err(js)?;
    Ok(t)
}

/// Model parameters from the page's `model` JSON: the core's [`ModelOptions`] as JSON,
/// e.g. `{"u0": 5.5, "slope": 2.9, "leg_offsets": [0, 0], "fall_height": 0.7}` (members left
/// out keep docs/model.md's values; `"terrain": "rough:0.03"` in place of the slope), checked;
/// errors name the member as `model.NAME`.
fn model(json: &str) -> Result<ModelParams, String> {
    let value: serde_json::Value =
        serde_json::from_str(json).map_err(|e| format!("model: not JSON: {e}"))?;
    let naming = Naming::Member("model");
    ModelOptions::from_json(value)
        .and_then(|options| {
            options.model(|_| {
                Err(std::io::Error::other(
                    "the page takes no terrain files; use the CLI or Python",
                ))
            })
        })
        .map_err(|e| e.named(naming))
}

/// The page's `model` JSON for `m`, if the page can show it: a model [`ModelOptions::of`]
/// gives choices for, with the page's RK4 step and knee stop and |slope| within the slider's
/// 6°. `None` for any other model.
fn page_model_of(m: &ModelParams) -> Option<String> {
    let o = ModelOptions::of(m)?;
    let page = ModelOptions::default();
    if o.slope.abs() > 6.0 || o.dt != page.dt || o.knee_stop != page.knee_stop {
        return None;
    }
    serde_json::to_string(&o).ok()
}

/// θ1..θ9 of a θ file's text (the page's "Save θ", best.json, tested.json, a shipped walker,
/// a bare array), read and checked by the core (`ThetaFile`): θ9 the file's own, NaN if it
/// holds 8 numbers; an error saying what is wrong, naming the member.
#[wasm_bindgen(js_name = thetaOfFile)]
pub fn theta_of_file(text: &str) -> Result<Vec<f64>, JsError> {
    let file = ThetaFile::from_json(text).map_err(|e| js(e.reason()))?;
    let mut theta = file.weights.to_vec();
    theta.push(file.variance.unwrap_or(f64::NAN));
    Ok(theta)
}

/// The text of the page's "Save θ" file for θ1..θ9 and the page's choices (a JSON object:
/// `u0`, `leg_offsets`, `fall_height`, `fall_thigh_angle`, `slope`, `posture`, ...), written
/// and checked by the core (`page_theta_file`) so that it reads back; an error naming the
/// member.
#[wasm_bindgen(js_name = pageThetaFile)]
pub fn page_theta_file_text(theta: Vec<f64>, choices: &str) -> Result<String, JsError> {
    let theta: [f64; 9] = theta
        .try_into()
        .map_err(|t: Vec<f64>| js(format!("theta: expected 9 numbers, got {}", t.len())))?;
    let choices = match serde_json::from_str(choices).map_err(js)? {
        serde_json::Value::Object(m) => m,
        _ => return Err(js("choices: expected a JSON object")),
    };
    page_theta_file(theta, choices).map_err(|e| js(e.reason()))
}

/// The model parameters (`ModelParams` JSON, a checkpoint's `model`) the page's `model` JSON
/// makes, checked.
#[wasm_bindgen(js_name = modelParams)]
pub fn model_params(model_json: &str) -> Result<String, JsError> {
    serde_json::to_string(&model(model_json).map_err(js)?).map_err(js)
}

/// The page's `model` JSON (`ModelOptions`) of a model given as `ModelParams` JSON (a
/// checkpoint's `model`, or the `model` member of the CLI's best.json and tested.json), if
/// the page can show it (see `page_model_of`); `undefined` if it cannot; an error naming the
/// member if it is not a valid model.
#[wasm_bindgen(js_name = pageModelOfParams)]
pub fn page_model_of_params(model: &str) -> Result<Option<String>, JsError> {
    let m = ModelParams::from_json(model).map_err(|e| js(format!("model: {e}")))?;
    Ok(page_model_of(&m))
}

/// θ1..θ8 of the paper's presets as JSON: {"ht": [...], "rl": [...], ...}.
#[wasm_bindgen]
pub fn presets() -> String {
    let map: serde_json::Map<String, serde_json::Value> = ThetaPreset::ALL
        .iter()
        .map(|p| (p.name().to_string(), serde_json::json!(p.weights())))
        .collect();
    serde_json::Value::Object(map).to_string()
}

/// The learner presets' hyper-parameters as JSON: {"default": {...}, "averaged-td": {...}}.
#[wasm_bindgen(js_name = learnerPresets)]
pub fn learner_presets() -> String {
    let map: serde_json::Map<String, serde_json::Value> = LearnerPreset::ALL
        .iter()
        .map(|p| {
            let params = serde_json::to_value(p.params()).expect("parameters serialise");
            (p.name().to_string(), params)
        })
        .collect();
    serde_json::Value::Object(map).to_string()
}

/// Where docs/model.md's slope begins, m of x (the page's slope start on opening).
#[wasm_bindgen(js_name = defaultSlopeStart)]
pub fn default_slope_start() -> f64 {
    DEFAULT_SLOPE_START_X
}

/// docs/model.md's fall height, m (the page's on opening).
#[wasm_bindgen(js_name = defaultFallHeight)]
pub fn default_fall_height() -> f64 {
    FallParams::default().min_hip_height
}

/// Episodes of the best stretch by default (`train --best-window`'s default).
#[wasm_bindgen(js_name = defaultBestWindow)]
pub fn default_best_window() -> u32 {
    DEFAULT_BEST_WINDOW as u32
}

/// The largest leg offset of the initial posture, rad (either sign).
#[wasm_bindgen(js_name = maxLegOffset)]
pub fn max_leg_offset() -> f64 {
    MAX_LEG_OFFSET
}

/// The leg offsets (right, left; rad) calibrated on the paper's level-ground cells.
#[wasm_bindgen(js_name = calibratedLegOffsets)]
pub fn calibrated_leg_offsets() -> Vec<f64> {
    CALIBRATED_LEG_OFFSETS.to_vec()
}

/// The walker being animated: a core `Simulation` under the θ actor.
#[wasm_bindgen]
pub struct Walker {
    sim: Simulation,
    theta: Theta,
}

#[wasm_bindgen]
impl Walker {
    /// A walker at the initial posture of `model` (JSON, see `model`). `theta` has 9
    /// entries; `perturb` randomises the initial leg angles from `seed`.
    #[wasm_bindgen(constructor)]
    pub fn new(
        theta: &[f64],
        model_json: &str,
        seed: u32,
        perturb: bool,
    ) -> Result<Walker, JsError> {
        let theta = theta_from(theta)?;
        let mut sim = Simulation::new(model(model_json).map_err(js)?, seed as u64).map_err(js)?;
        sim.reset(Some(seed as u64), perturb);
        Ok(Walker { sim, theta })
    }

    /// Changes θ (takes effect at the next control instant).
    #[wasm_bindgen(js_name = setTheta)]
    pub fn set_theta(&mut self, theta: &[f64]) -> Result<(), JsError> {
        self.theta = theta_from(theta)?;
        Ok(())
    }

    /// Advances `n` control intervals (0.01 s each); stops early at a non-finite state.
    pub fn step(&mut self, n: u32) -> Result<(), JsError> {
        let control = Control::Stochastic(self.theta);
        for _ in 0..n {
            self.sim.step(&control).map_err(js)?;
        }
        Ok(())
    }

    /// Model time, s.
    pub fn time(&self) -> f64 {
        self.sim.time()
    }
    pub fn fallen(&self) -> bool {
        self.sim.fallen()
    }
    /// Time of the fall, or NaN.
    #[wasm_bindgen(js_name = fallTime)]
    pub fn fall_time(&self) -> f64 {
        self.sim.fall().map_or(f64::NAN, |f| f.time_s)
    }
    /// Why it fell ("the hip too low", "a thigh past the limit", ...), or `undefined`.
    #[wasm_bindgen(js_name = fallCause)]
    pub fn fall_cause(&self) -> Option<String> {
        self.sim.fall().map(|f| f.cause.describe().to_string())
    }
    /// Hip, knee R, knee L, ankle R, ankle L as x, y pairs (10 numbers), m.
    pub fn joints(&self) -> Vec<f64> {
        self.sim
            .outputs()
            .joints
            .iter()
            .flatten()
            .copied()
            .collect()
    }
    /// Ξ4, Ξ5 as 0/1.
    pub fn contacts(&self) -> Vec<u8> {
        self.sim
            .outputs()
            .contact
            .iter()
            .map(|c| *c as u8)
            .collect()
    }
    /// Joint torques (hip R, hip L, knee R, knee L, ankle R, ankle L), N·m.
    pub fn torques(&self) -> Vec<f64> {
        self.sim.outputs().torques.to_vec()
    }
    /// Neuron outputs y1..y12.
    pub fn neurons(&self) -> Vec<f64> {
        self.sim.outputs().neuron_outputs.to_vec()
    }
    /// x1, h1, a2..a5 and their rates.
    pub fn physical(&self) -> Vec<f64> {
        self.sim.outputs().physical.to_vec()
    }
    /// Cost of eq. (21) of the current state.
    pub fn cost(&self) -> f64 {
        self.sim.cost()
    }
    /// (sin, cos) of the angle gravity is tilted by in the model frame: (0, 1) except on an
    /// incline, where the page turns its drawing by that angle.
    #[wasm_bindgen(js_name = gravityDirection)]
    pub fn gravity_direction(&self) -> Vec<f64> {
        let (sin, cos) = self.sim.params().terrain.gravity_direction();
        vec![sin, cos]
    }
    /// Terrain height at x, m (model frame).
    #[wasm_bindgen(js_name = terrainHeight)]
    pub fn terrain_height(&self, x: f64) -> f64 {
        self.sim.params().terrain.height(x)
    }
    /// A push now (the core's `Push`, docs/model.md §8): adds `dv` m/s to the hip's forward
    /// velocity; |dv| at most 10 m/s.
    pub fn push(&mut self, dv: f64) -> Result<(), JsError> {
        let push = Push {
            delta_v_mps: dv,
            window_s: 0.0,
        };
        push.validate(["push", "push.window_s"]).map_err(js)?;
        push.apply(&mut self.sim);
        Ok(())
    }
    /// The whole dynamic state as JSON.
    pub fn snapshot(&self) -> String {
        serde_json::to_string(&self.sim.snapshot()).expect("states serialise")
    }
    /// Restores a `snapshot`.
    pub fn restore(&mut self, json: &str) -> Result<(), JsError> {
        let s = serde_json::from_str(json).map_err(|e| js(format!("snapshot: {e}")))?;
        self.sim.restore(s).map_err(js)
    }
}

/// The CPG-actor-critic learner, for the page's training worker.
#[wasm_bindgen]
pub struct Trainer {
    learner: ActorCritic,
    best: BestWindowTracker,
}

#[wasm_bindgen]
impl Trainer {
    /// A learner from `theta` (9 numbers) on the model of `model_json` (as for `Walker`),
    /// with the hyper-parameters `learner` (LearnerParams as JSON, for example one of
    /// `learnerPresets`; members left out keep their defaults).
    #[wasm_bindgen(constructor)]
    pub fn new(
        theta: &[f64],
        model_json: &str,
        seed: u32,
        learner: &str,
    ) -> Result<Trainer, JsError> {
        let params: LearnerParams =
            serde_json::from_str(learner).map_err(|e| js(format!("learner: {e}")))?;
        params.validate().map_err(js)?;
        let learner = ActorCritic::new(
            model(model_json).map_err(js)?,
            params,
            theta_from(theta)?,
            seed as u64,
        )
        .map_err(js)?;
        Ok(Trainer {
            learner,
            best: BestWindowTracker::new(DEFAULT_BEST_WINDOW),
        })
    }

    /// Continues from a checkpoint JSON (as `checkpoint()` or the CLI writes it).
    #[wasm_bindgen(js_name = fromCheckpoint)]
    pub fn from_checkpoint(json: &str) -> Result<Trainer, JsError> {
        let c = Checkpoint::from_json(json).map_err(js)?;
        Ok(Trainer {
            learner: c.into_learner().map_err(js)?,
            best: BestWindowTracker::new(DEFAULT_BEST_WINDOW),
        })
    }

    /// The page's `model` JSON of the model this learner trains on, if the page can show it
    /// (see `page_model_of`); else `undefined`. A loaded checkpoint keeps its own model.
    #[wasm_bindgen(js_name = pageModel)]
    pub fn page_model(&self) -> Option<String> {
        page_model_of(self.learner.model())
    }

    /// Runs `n` episodes; returns their records as a JSON array.
    #[wasm_bindgen(js_name = runEpisodes)]
    pub fn run_episodes(&mut self, n: u32) -> Result<String, JsError> {
        let mut out = Vec::with_capacity(n as usize);
        for _ in 0..n {
            let record = self.learner.run_episode().map_err(js)?;
            self.best.push(&record);
            out.push(record);
        }
        serde_json::to_string(&out).map_err(js)
    }

    /// From now on, watch for the cheapest stretch of `window` consecutive episodes
    /// (`train`'s best.json, `--best-window`; 1000 until set), forgetting the one so far.
    #[wasm_bindgen(js_name = trackBestWindow)]
    pub fn track_best_window(&mut self, window: u32) -> Result<(), JsError> {
        if window == 0 {
            return Err(JsError::new("best window: must be at least 1 episode"));
        }
        self.best = BestWindowTracker::new(window as usize);
        Ok(())
    }

    /// The cheapest stretch of episodes this trainer has run since it was made, loaded or
    /// `trackBestWindow` was called, as JSON {"last_episode", "window", "cost_per_step",
    /// "mean_steps", "theta"}; `undefined` before the first full window.
    #[wasm_bindgen(js_name = bestWindow)]
    pub fn best_window(&self) -> Option<String> {
        self.best
            .best()
            .and_then(|b| serde_json::to_string(&b).ok())
    }

    /// θ1..θ9 now.
    pub fn theta(&self) -> Vec<f64> {
        self.learner.theta().0.to_vec()
    }
    /// Episodes run so far.
    pub fn episodes(&self) -> f64 {
        self.learner.state().episodes as f64
    }
    /// Re-training: forget the critic.
    #[wasm_bindgen(js_name = resetCritic)]
    pub fn reset_critic(&mut self) {
        self.learner.reset_critic();
    }
    /// The learner's checkpoint as JSON.
    pub fn checkpoint(&self) -> String {
        Checkpoint::of(&self.learner).to_json()
    }
}

/// The learners whose walks the page spreads over its Web Workers, as `train --learner`
/// names them, the recommended one first.
#[wasm_bindgen(js_name = batchLearners)]
pub fn batch_learners() -> Vec<String> {
    let mut names = vec![cma_es::NAME.to_string(), natural_ac::NAME.to_string()];
    names.sort_by_key(|n| *n != RECOMMENDED_LEARNER);
    names
}

/// Runs one walk a [`Learning`] asked for (`Learning.walkJob`'s JSON), in whichever worker;
/// returns its outcome as JSON, for `Learning.tellWalks`.
#[wasm_bindgen(js_name = runWalkJob)]
pub fn run_walk_job(job: &str) -> Result<String, JsError> {
    let job: WalkJob = serde_json::from_str(job).map_err(|e| js(format!("walk job: {e}")))?;
    let outcome = job.run().map_err(js)?;
    serde_json::to_string(&outcome).map_err(js)
}

/// A batch learner (CMA-ES or the natural actor-critic) driven by the page: it asks for
/// walks, the page runs them in its workers (`runWalkJob`) and tells their outcomes in job
/// order, so a seed gives `cpg-biped train`'s run whatever the number of workers.
#[wasm_bindgen]
pub struct Learning {
    learner: Box<dyn BatchLearner>,
    /// The JSON of the walks asked for and not yet told.
    jobs: Vec<String>,
}

#[wasm_bindgen]
impl Learning {
    /// `learner` (a name of `batchLearners`, with `train`'s default settings) from θ1..θ8 of
    /// `theta` (9 numbers) on the model of `model_json` (as for `Walker`), seeded by `seed`.
    #[wasm_bindgen(constructor)]
    pub fn new(
        learner: &str,
        theta: &[f64],
        model_json: &str,
        seed: u32,
    ) -> Result<Learning, JsError> {
        let model = model(model_json).map_err(js)?;
        let theta = theta_from(theta)?;
        let seed = seed as u64;
        let choice = LearnerChoice::by_name(learner)
            .filter(|c| !matches!(c, LearnerChoice::ActorCritic(_)))
            .ok_or_else(|| {
                JsError::new(&format!(
                    "learner: expected one of {}, got {learner:?}",
                    batch_learners().join(", ")
                ))
            })?;
        let learner = choice.start_batch(model, &theta, seed, None).map_err(js)?;
        Ok(Learning {
            learner,
            jobs: Vec::new(),
        })
    }

    /// Continues a CMA-ES or natural actor-critic checkpoint (as `checkpoint()` or the CLI
    /// writes it).
    #[wasm_bindgen(js_name = fromCheckpoint)]
    pub fn from_checkpoint(json: &str) -> Result<Learning, JsError> {
        let learner = batch_from_checkpoint_json(json).map_err(js)?;
        Ok(Learning {
            learner,
            jobs: Vec::new(),
        })
    }

    /// The learner's name, as `train --learner` spells it.
    pub fn name(&self) -> String {
        self.learner.name().to_string()
    }

    /// Asks for the next walks (those still out, if any); returns how many, each read by
    /// `walkJob`.
    #[wasm_bindgen(js_name = askWalks)]
    pub fn ask_walks(&mut self) -> Result<u32, JsError> {
        let jobs = self.learner.ask_walks().map_err(js)?;
        self.jobs = jobs
            .iter()
            .map(|j| serde_json::to_string(j).map_err(js))
            .collect::<Result<_, _>>()?;
        Ok(self.jobs.len() as u32)
    }

    /// The JSON of walk `index` of the last `askWalks`, for `runWalkJob`.
    #[wasm_bindgen(js_name = walkJob)]
    pub fn walk_job(&self, index: u32) -> Result<String, JsError> {
        self.jobs.get(index as usize).cloned().ok_or_else(|| {
            JsError::new(&format!(
                "walk job: index {index} of {} walks asked for",
                self.jobs.len()
            ))
        })
    }

    /// The outcomes of the walks asked for, as a JSON array of `runWalkJob`'s results in job
    /// order. The iteration's record as JSON (IterationRecord: `iteration`, `episode`,
    /// `best_walk_s`, `check`, `check_mean_walk_s`, `best_theta`, `theta`, ...) once it is
    /// complete; `undefined` if it needs more walks (the check of its θ).
    #[wasm_bindgen(js_name = tellWalks)]
    pub fn tell_walks(&mut self, outcomes: &str) -> Result<Option<String>, JsError> {
        let outcomes: Vec<WalkOutcome> =
            serde_json::from_str(outcomes).map_err(|e| js(format!("outcomes: {e}")))?;
        let row = self.learner.tell_walks(&outcomes);
        self.jobs.clear(); // told, or refused and dropped by the learner: ask again
        match row.map_err(js)? {
            Some(CurveRow::Iteration(r)) => Ok(Some(serde_json::to_string(&r).map_err(js)?)),
            Some(CurveRow::Episode(_)) => Err(JsError::new("a batch learner returned an episode")),
            None => Ok(None),
        }
    }

    /// True once the recommended θ has passed the learner's check: the run is done.
    pub fn finished(&self) -> bool {
        self.learner.finished()
    }
    /// Episodes run so far (walks; a check walk counts one per 10 s it starts).
    pub fn episodes(&self) -> f64 {
        self.learner.episodes() as f64
    }
    /// Simulated seconds walked so far.
    #[wasm_bindgen(js_name = simulatedS)]
    pub fn simulated_s(&self) -> f64 {
        self.learner.simulated_s()
    }
    /// The θ the learner recommends (9 numbers, θ9 the test variance).
    pub fn recommended(&self) -> Result<Vec<f64>, JsError> {
        Ok(self.learner.recommended().map_err(js)?.theta.0.to_vec())
    }
    /// How the recommended θ was chosen, for people.
    #[wasm_bindgen(js_name = selectedBy)]
    pub fn selected_by(&self) -> Result<String, JsError> {
        Ok(self.learner.recommended().map_err(js)?.selected_by)
    }
    /// The page's `model` JSON of the model it trains on, if the page can show it (see
    /// `page_model_of`); else `undefined`.
    #[wasm_bindgen(js_name = pageModel)]
    pub fn page_model(&self) -> Option<String> {
        page_model_of(self.learner.model())
    }
    /// The learner's checkpoint as JSON (`train --resume` takes it); with walks out, the
    /// state before their iteration.
    pub fn checkpoint(&self) -> String {
        self.learner.checkpoint_json()
    }
}

/// The `format` member of a checkpoint's JSON, if it has one.
/// The test task (`evaluate`'s): `trials` runs of at most `limit_s` from randomised starts
/// around the initial posture of `model_json` (as for `Walker`), run a number of control
/// steps at a time so that the page can show progress and stop it, even within a 1000 s
/// trial. Trial k is the CLI's trial k of the same seed, so the counts are the CLI's.
#[wasm_bindgen]
pub struct TestRun {
    model: ModelParams,
    task: TestTask,
    trial: Option<Trial>,
    tally: TestTally,
}

#[wasm_bindgen]
impl TestRun {
    /// Checks every argument; runs nothing yet.
    #[wasm_bindgen(constructor)]
    pub fn new(
        theta: &[f64],
        model_json: &str,
        trials: u32,
        limit_s: f64,
        seed: u32,
    ) -> Result<TestRun, JsError> {
        let task = TestTask {
            theta: theta_from(theta)?,
            trials,
            limit_s,
            seed: seed as u64,
            perturb: true,
            push: None,
        };
        task.validate().map_err(js)?;
        Ok(TestRun {
            model: model(model_json).map_err(js)?,
            task,
            trial: None,
            tally: TestTally::default(),
        })
    }

    /// Runs up to `control_steps` more control steps (0.01 s of model time each), trial after
    /// trial; returns the number of trials finished so far.
    pub fn run(&mut self, control_steps: u32) -> Result<u32, JsError> {
        let mut budget = control_steps as u64;
        while budget > 0 && !self.done() {
            let trial = match &mut self.trial {
                Some(trial) => trial,
                None => self.trial.insert(
                    Trial::start(&self.model, &self.task, self.tally.trials()).map_err(js)?,
                ),
            };
            let before = trial.steps_run();
            let result = trial.advance(budget).map_err(js)?;
            budget -= trial.steps_run() - before;
            if let Some(result) = result {
                self.tally.add(result);
                self.trial = None;
            }
        }
        Ok(self.tally.trials())
    }

    /// Whether every trial has run.
    pub fn done(&self) -> bool {
        self.tally.trials() == self.task.trials
    }

    /// {"successes", "trials", "mean_walk_time_s"} of the trials finished so far, as JSON
    /// (`evaluate --json`'s members); `undefined` before the first.
    pub fn summary(&self) -> Option<String> {
        self.tally
            .summary()
            .and_then(|s| serde_json::to_string(&s).ok())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cpg_biped_core::terrain::InclineVertical;
    use cpg_biped_core::Terrain;

    fn error_of(json: &str) -> String {
        model(json).expect_err(json)
    }

    #[test]
    fn the_model_json_sets_u0_slope_form_posture_and_fall() {
        let json = r#"{"u0": 6, "slope": 5.7, "slope_start": null, "incline": true, "angles_from": "slope-normal", "leg_offsets": [-0.08, -0.04], "fall_height": 0.8, "fall_thigh_angle": 1.5}"#;
        let m = model(json).unwrap();
        assert_eq!(m.oscillator.u0, 6.0);
        assert_eq!(m.fall.min_hip_height, 0.8);
        assert_eq!(m.fall.max_thigh_angle, Some(1.5));
        assert_eq!(m.terrain, Terrain::incline(5.7));
        let turned = ModelParams::default()
            .posture
            .with_leg_offsets([-0.08, -0.04], ["r", "l"], &m.body)
            .unwrap();
        assert_eq!(m.posture, turned);
        let profile = model(&json.replace("true", "false").replace("null", "0.5")).unwrap();
        assert_eq!(profile.terrain, Terrain::slope(5.7));
        let later = model(&json.replace("true", "false").replace("null", "2")).unwrap();
        assert_eq!(later.terrain, Terrain::slope_from(5.7, 2.0));
        let gravity = model(&json.replace("slope-normal", "gravity")).unwrap();
        assert_eq!(
            gravity.terrain,
            Terrain::incline_from(5.7, InclineVertical::Gravity)
        );
        assert_eq!(model("{}").unwrap(), ModelParams::default());
    }

    /// The page's model JSON of a model round-trips, for every posture, slope form, two
    /// fall heights and the thigh limit on and off; models the page has no control for give
    /// none.
    #[test]
    fn the_page_shows_the_models_it_can_make() {
        let json = |slope: f64, start: Option<f64>, angles: &str, offsets: [f64; 2]| {
            // The two forward-turned postures fall below 0.8 m and have the thigh limit; the
            // others fall below 0.7 m and have none.
            let fall = if offsets[0] < 0.0 { 0.8 } else { 0.7 };
            let thigh = (offsets[0] < 0.0).then_some(1.5);
            let incline = angles == "gravity" || start.is_none() && slope == 5.7;
            serde_json::json!({"u0": 6.0, "slope": slope, "slope_start": start,
                "incline": incline, "angles_from": angles, "leg_offsets": offsets,
                "fall_height": fall, "fall_thigh_angle": thigh})
            .to_string()
        };
        for offsets in [
            [0.0, 0.0],
            CALIBRATED_LEG_OFFSETS,
            [-0.02, 0.0],
            [0.1, -0.3],
        ] {
            for (slope, start, angles) in [
                (0.0, Some(0.5), "slope-normal"),
                (0.0, None, "slope-normal"),
                (-2.9, Some(0.5), "slope-normal"),
                (-5.7, Some(2.0), "slope-normal"),
                (2.9, Some(-5.0), "slope-normal"),
                (5.7, None, "slope-normal"),
                (5.7, None, "gravity"),
            ] {
                let m = model(&json(slope, start, angles, offsets)).unwrap();
                let shown = page_model_of(&m).expect("a model the page made");
                assert_eq!(model(&shown).unwrap(), m, "{shown}");
            }
        }
        let rough = model(r#"{"terrain": "rough:0.03"}"#).unwrap();
        let shown = page_model_of(&rough).expect("rough ground");
        assert_eq!(model(&shown).unwrap(), rough, "{shown}");
        let page = model(&json(2.9, Some(0.5), "slope-normal", [0.0, 0.0])).unwrap();
        let mut profile = page.clone();
        profile.terrain = Terrain::Profile {
            points: vec![(0.0, 0.0), (1.0, 0.1)],
        };
        let mut steep = page.clone();
        steep.terrain = Terrain::slope(8.0);
        let mut finer = page.clone();
        finer.timing.dt = 5e-5;
        let mut stooped = page.clone();
        stooped.posture.hip_height -= 0.01;
        for m in [profile, steep, finer, stooped] {
            assert_eq!(page_model_of(&m), None, "{:?}", m.terrain);
        }
    }

    #[test]
    fn bad_model_json_names_the_member() {
        let ok = r#"{"u0": 5.5, "slope": 0, "slope_start": 0.5, "incline": false, "angles_from": "slope-normal", "leg_offsets": [0, 0], "fall_height": 0.7, "fall_thigh_angle": null}"#;
        assert!(model(ok).is_ok());
        assert!(error_of("[1]").contains("expected an object of options"));
        assert!(error_of("{").starts_with("model: not JSON"));
        assert_eq!(
            error_of(&ok.replace("false", "true")),
            "`model.slope_start`: must be left out with incline (the robot starts on the incline)"
        );
        assert!(
            error_of(&ok.replace("0.5", "\"2\"")).starts_with("`model.slope_start`: invalid type")
        );
        let up = error_of(&ok.replace("slope-normal", "up"));
        assert!(up.starts_with("`model.angles_from`:"), "{up}");
        assert!(up.contains("unknown variant `up`, expected `slope-normal` or `gravity`"));
        assert_eq!(
            error_of(&ok.replace("slope-normal", "gravity")),
            "`model.angles_from`: \"gravity\" needs incline"
        );
        assert!(error_of(&ok.replace("\"u0\"", "\"uo\"")).contains("unknown option `uo`"));
        assert!(error_of(&ok.replace("false", "0")).starts_with("`model.incline`: invalid type"));
        assert!(error_of(&ok.replace("[0, 0]", "[0]")).starts_with("`model.leg_offsets`:"));
        let leg = error_of(&ok.replace("[0, 0]", "[0.6, 0]"));
        assert!(leg.starts_with("`model.leg_offsets`: right leg"), "{leg}");
        assert!(
            error_of(&ok.replace("\"slope\": 0", "\"slope\": 50")).starts_with("`model.slope`:")
        );
        assert!(error_of(&ok.replace("5.5", "null")).starts_with("`model.u0`: invalid type: null"));
        assert!(error_of(&ok.replace("0.7,", "0,")).starts_with("`model.fall_height`"));
        assert!(error_of(&ok.replace("0.7,", "-1,")).starts_with("`model.fall_height`"));
        // The thigh limit: null (none) or above 0 rad.
        for bad in ["0}", "-1}"] {
            let err = error_of(&ok.replace("null}", bad));
            assert!(err.starts_with("`model.fall_thigh_angle`"), "{err}");
        }
        assert!(error_of(&ok.replace("null}", "\"1.5\"}"))
            .starts_with("`model.fall_thigh_angle`: invalid type"));
        let files = error_of(r#"{"terrain": "hills.csv"}"#);
        assert!(
            files.starts_with("`model.terrain`: cannot read hills.csv"),
            "{files}"
        );
    }
}
