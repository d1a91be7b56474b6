//! The paper's test task (MODEL.md sections 8, 11): from the randomised motionless posture,
//! control with the stochastic policy until a fall or a time limit; count successes.
//!
//! Trial k draws everything from ChaCha8 seeded with the run's seed on stream k, so the
//! counts do not depend on how trials are spread over threads.

use crate::actor::Theta;
use crate::error::{check_positive, Error, Result};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// A test task: θ (θ9 is the test-time policy variance), trials, time limit, seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestTask {
    pub theta: Theta,
    pub trials: u32,
    pub limit_s: f64,
    pub seed: u64,
    pub perturb: bool,
}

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
        check_positive("limit_s", self.limit_s)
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
    let mut sim = Simulation::new(model.clone(), seed)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    sim.reset_with_rng(rng, perturb);
    Ok(sim)
}

/// Runs trial `index` of `task`.
pub fn run_trial(model: &ModelParams, task: &TestTask, index: u32) -> Result<TrialResult> {
    let mut trial = Trial::start(model, task, index)?;
    loop {
        if let Some(result) = trial.advance(u64::MAX)? {
            return Ok(result);
        }
    }
}

/// One trial of a test task, run a number of control steps at a time (for a caller that
/// must stay responsive, such as the page); [`run_trial`] runs it whole.
pub struct Trial {
    sim: Simulation,
    control: Control,
    steps_left: u64,
    steps_run: u64,
}

impl Trial {
    /// Trial `index` of `task` at its start.
    pub fn start(model: &ModelParams, task: &TestTask, index: u32) -> Result<Trial> {
        Ok(Trial {
            sim: trial_start(model, task.seed, index as u64, task.perturb)?,
            control: Control::Stochastic(task.theta),
            steps_left: (task.limit_s / model.timing.control_interval).round() as u64,
            steps_run: 0,
        })
    }

    /// Control steps run so far.
    pub fn steps_run(&self) -> u64 {
        self.steps_run
    }

    /// Runs up to `steps` more control steps; the result once the walker has fallen (or its
    /// state gone non-finite) or the time limit is reached, else `None`.
    pub fn advance(&mut self, steps: u64) -> Result<Option<TrialResult>> {
        for _ in 0..steps.min(self.steps_left) {
            self.steps_left -= 1;
            self.steps_run += 1;
            match self.sim.step(&self.control) {
                Ok(o) if o.fallen => self.steps_left = 0,
                Ok(_) => {}
                Err(Error::NonFinite { .. }) => self.steps_left = 0,
                Err(e) => return Err(e),
            }
            if self.steps_left == 0 {
                break;
            }
        }
        Ok((self.steps_left == 0).then(|| match self.sim.fall() {
            Some(f) => TrialResult {
                success: false,
                walk_time_s: f.time_s,
            },
            None => TrialResult {
                success: true,
                walk_time_s: self.sim.time(),
            },
        }))
    }
}

/// Runs every trial (in parallel with the `parallel` feature) and sums them up.
pub fn run_test_task(model: &ModelParams, task: &TestTask) -> Result<TestSummary> {
    task.validate()?;
    model.validate()?;
    let results: Vec<Result<TrialResult>> = map_trials(task.trials, |i| run_trial(model, task, i));
    let mut tally = TestTally::default();
    for r in results {
        tally.add(r?);
    }
    tally
        .summary()
        .ok_or_else(|| crate::error::invalid("trials", "must be at least 1"))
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

#[cfg(feature = "parallel")]
fn map_trials<T: Send>(n: u32, f: impl Fn(u32) -> T + Sync + Send) -> Vec<T> {
    use rayon::prelude::*;
    (0..n).into_par_iter().map(f).collect()
}

#[cfg(not(feature = "parallel"))]
fn map_trials<T: Send>(n: u32, f: impl Fn(u32) -> T + Sync + Send) -> Vec<T> {
    (0..n).map(f).collect()
}

/// Policy variance θ9 of test tasks, calibrated on the paper's level-ground cells
/// (MODEL.md section 8; docs/results.md).
pub const TEST_VARIANCE: f64 = 0.01;

/// One of the paper's Tables 1 and 2: θ_HT against a learned θ on three terrains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTable {
    pub number: u8,
    pub learned: crate::actor::ThetaPreset,
    /// (terrain name, slope in degrees, paper's successes for θ_HT, for the learned θ).
    pub rows: [(&'static str, f64, u32, u32); 3],
}

/// Table 1 (θ_RL^flat, ±2.9°) or Table 2 (θ_RL^slope, ±5.7°) of the paper.
pub fn paper_table(number: u8) -> Option<PaperTable> {
    use crate::actor::ThetaPreset;
    match number {
        1 => Some(PaperTable {
            number,
            learned: ThetaPreset::RlFlat,
            rows: [
                ("flat", 0.0, 94, 96),
                ("up-slope 2.9°", 2.9, 17, 44),
                ("down-slope 2.9°", -2.9, 95, 95),
            ],
        }),
        2 => Some(PaperTable {
            number,
            learned: ThetaPreset::RlSlope,
            rows: [
                ("flat", 0.0, 96, 96),
                ("up-slope 5.7°", 5.7, 13, 41),
                ("down-slope 5.7°", -5.7, 41, 98),
            ],
        }),
        _ => None,
    }
}
