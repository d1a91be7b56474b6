//! The test task: `trials` trials of θ from randomised starts, counted.

use super::push::{Push, ScheduledPush, PUSH_EARLIEST_S};
use crate::actor::Theta;
use crate::error::{check_positive, Result};
use crate::lane_trials::{run_episode, run_episodes, Episode};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation, StepOutcome};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A test task: θ (θ9 is the test-time policy variance), trials, time limit, seed, and
/// optionally a push of every trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestTask {
    pub theta: Theta,
    pub trials: u32,
    pub limit_s: f64,
    pub seed: u64,
    pub perturb: bool,
    /// A push of each trial; `None`: none.
    #[serde(default)]
    pub push: Option<Push>,
}

/// Policy variance θ9 of test tasks, calibrated on the paper's level-ground cells
/// (docs/model.md §8; docs/results.md).
pub const TEST_VARIANCE: f64 = 0.01;

/// The outcome of one trial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrialResult {
    pub success: bool,
    /// Time walked until the fall, or the limit, s.
    pub walk_time_s: f64,
}

/// Counts over all trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestSummary {
    pub successes: u32,
    pub trials: u32,
    pub mean_walk_time_s: f64,
}

impl TestTask {
    pub fn validate(&self) -> Result<()> {
        self.theta.validate("theta")?;
        if self.trials == 0 {
            return Err(crate::error::invalid("trials", "must be at least 1"));
        }
        check_positive("limit_s", self.limit_s)?;
        if let Some(push) = &self.push {
            push.validate(["push.delta_v_mps", "push.window_s"])?;
            let latest = PUSH_EARLIEST_S + push.window_s;
            if self.limit_s <= latest {
                return Err(crate::error::invalid(
                    "limit_s",
                    format!(
                        "must exceed the latest push time, {latest} s, got {}",
                        self.limit_s
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The simulation at the start of trial `index` of a run seeded with `seed`: every draw of
/// the trial comes from ChaCha8 stream `index` of that seed.
pub fn trial_start(
    model: &ModelParams,
    seed: u64,
    index: u64,
    perturb: bool,
) -> Result<Simulation> {
    let mut params = model.clone();
    params.terrain = model.terrain.for_trial(seed, index)?;
    let mut sim = Simulation::new(params, seed)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    sim.reset_with_rng(rng, perturb);
    Ok(sim)
}

/// Runs trial `index` of `task`.
pub fn run_trial(model: &ModelParams, task: &TestTask, index: u32) -> Result<TrialResult> {
    run_episode(Trial::start(model, task, index)?)
}

/// One trial of a test task, run a number of control steps at a time (for a caller that
/// must stay responsive, such as the page); [`run_trial`] runs it whole.
pub struct Trial {
    sim: Simulation,
    control: Control,
    steps_left: u64,
    steps_run: u64,
    push: Option<ScheduledPush>,
}

impl Trial {
    /// Trial `index` of `task` at its start.
    pub fn start(model: &ModelParams, task: &TestTask, index: u32) -> Result<Trial> {
        Ok(Trial {
            sim: trial_start(model, task.seed, index as u64, task.perturb)?,
            control: Control::Stochastic(task.theta),
            steps_left: (task.limit_s / model.timing.control_interval).round() as u64,
            steps_run: 0,
            push: ScheduledPush::of(task.push, model, task.seed, index.into()),
        })
    }

    /// Control steps run so far.
    pub fn steps_run(&self) -> u64 {
        self.steps_run
    }

    /// Runs up to `steps` more control steps; the result once the walker has fallen (or its
    /// state gone non-finite) or the time limit is reached, else `None`.
    pub fn advance(&mut self, steps: u64) -> Result<Option<TrialResult>> {
        for _ in 0..steps {
            let Some(control) = self.next_control() else {
                break;
            };
            let outcome = self.sim.step(&control);
            self.record(outcome)?;
        }
        Ok((self.steps_left == 0).then(|| self.result()))
    }

    fn result(&self) -> TrialResult {
        match self.sim.fall() {
            Some(f) => TrialResult {
                success: false,
                walk_time_s: f.time_s,
            },
            None => TrialResult {
                success: true,
                walk_time_s: self.sim.time(),
            },
        }
    }
}

impl Episode for Trial {
    type Output = TrialResult;
    fn simulation(&mut self) -> &mut Simulation {
        &mut self.sim
    }
    fn next_control(&mut self) -> Option<Control> {
        if self.steps_left == 0 {
            return None;
        }
        ScheduledPush::at(&self.push, self.steps_run, &mut self.sim);
        self.steps_left -= 1;
        self.steps_run += 1;
        Some(self.control)
    }
    fn record(&mut self, outcome: Result<StepOutcome>) -> Result<()> {
        match StepOutcome::unless_non_finite(outcome)? {
            Some(o) if !o.fallen => {}
            _ => self.steps_left = 0,
        }
        Ok(())
    }
    fn finish(self) -> TrialResult {
        self.result()
    }
}

/// Runs every trial (in parallel with the `parallel` feature) and sums them up.
pub fn run_test_task(model: &ModelParams, task: &TestTask) -> Result<TestSummary> {
    run_test_tasks(model, std::slice::from_ref(task)).map(|mut summaries| summaries.remove(0))
}

/// [`run_test_task`] of each task in `tasks`, all of one model, with every task's trials in
/// one batch: the lanes and threads stay full until the last trial of the last task, not of
/// each. Each summary is what [`run_test_task`] gives for its task alone, bit for bit.
pub fn run_test_tasks(model: &ModelParams, tasks: &[TestTask]) -> Result<Vec<TestSummary>> {
    run_test_tasks_observed(model, tasks, &|| {})
}

/// [`run_test_tasks`], calling `trial_started` as each trial starts (from whichever thread
/// runs it), for a front-end's progress bar; the counts are [`run_test_tasks`]'.
pub fn run_test_tasks_observed(
    model: &ModelParams,
    tasks: &[TestTask],
    trial_started: &(dyn Fn() + Sync),
) -> Result<Vec<TestSummary>> {
    for task in tasks {
        task.validate()?;
    }
    model.validate()?;
    // The batch's trials as (task, trial index), task by task.
    let trials: Vec<(usize, u32)> = tasks
        .iter()
        .enumerate()
        .flat_map(|(t, task)| (0..task.trials).map(move |i| (t, i)))
        .collect();
    let results = run_episodes(trials.len(), |k| {
        let (t, i) = trials[k];
        trial_started();
        Trial::start(model, &tasks[t], i)
    });
    let mut tallies = vec![TestTally::default(); tasks.len()];
    for (&(t, _), r) in trials.iter().zip(results) {
        tallies[t].add(r?);
    }
    tallies
        .iter()
        .map(|tally| {
            tally
                .summary()
                .ok_or_else(|| crate::error::invalid("trials", "must be at least 1"))
        })
        .collect()
}

/// The counts of a test task's trials so far, added in trial order (so a task run in pieces
/// sums exactly as [`run_test_task`] does).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TestTally {
    successes: u32,
    trials: u32,
    total_walk_time_s: f64,
}

impl TestTally {
    /// Counts the next trial's result.
    pub fn add(&mut self, result: TrialResult) {
        self.successes += result.success as u32;
        self.trials += 1;
        self.total_walk_time_s += result.walk_time_s;
    }

    /// Trials counted so far.
    pub fn trials(&self) -> u32 {
        self.trials
    }

    /// Successes and mean walking time of the trials counted so far; `None` before the first.
    pub fn summary(&self) -> Option<TestSummary> {
        (self.trials > 0).then(|| TestSummary {
            successes: self.successes,
            trials: self.trials,
            mean_walk_time_s: self.total_walk_time_s / self.trials as f64,
        })
    }
}
