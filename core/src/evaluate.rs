//! The paper's test task (docs/model.md §8, §11): from the randomised motionless posture,
//! control with the stochastic policy until a fall or a time limit; count successes.
//!
//! Trial k draws everything from ChaCha8 seeded with the run's seed on stream k, so the
//! counts do not depend on how trials are spread over threads.

use crate::actor::{Theta, ThetaPreset};
use crate::batch::{run_episode, run_episodes, Episode};
use crate::error::{check_positive, Result};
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

/// A push (docs/model.md §8): once in a trial, the hip's forward velocity ẋ1 changes by
/// `delta_v_mps`, every other state variable kept. It comes at the first control instant at
/// or after a time drawn uniformly from [[`PUSH_EARLIEST_S`], PUSH_EARLIEST_S +
/// `window_s`], from ChaCha8 keyed by the run's seed and the trial (not the trial's own
/// stream, so a push leaves the trial's noise as it was).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Push {
    /// Δv, m/s (positive: forward).
    pub delta_v_mps: f64,
    /// The width of the window the push time is drawn from, s: one stride of the walker
    /// ([`stride_period`]) spreads the pushes over the gait's phases.
    pub window_s: f64,
}

/// The earliest time of a push, s: the walk has settled from its start by then.
pub const PUSH_EARLIEST_S: f64 = 5.0;

/// The largest |Δv| of a push, m/s (the walkers go 0.8–2.1 m/s).
pub const MAX_PUSH_MPS: f64 = 10.0;

impl Push {
    /// A push of `delta_v_mps` spread over one stride of θ's gait: the stride period of θ's
    /// mean-policy walk ([`stride_period`]) on `model` made level, else θ_HT's there. An error
    /// if neither walks (then give the window).
    pub fn over_a_stride(model: &ModelParams, theta: &Theta, delta_v_mps: f64) -> Result<Push> {
        Ok(Push {
            delta_v_mps,
            window_s: Self::stride_window(model, theta)?,
        })
    }

    /// The window of [`Self::over_a_stride`], s: one stride of θ's gait on `model` made level,
    /// else of θ_HT's; an error if neither walks.
    pub fn stride_window(model: &ModelParams, theta: &Theta) -> Result<f64> {
        let mut level = model.clone();
        level.terrain = crate::Terrain::Level;
        let ht = ThetaPreset::Ht.theta(0.0);
        match stride_period(&level, theta)? {
            Some(period) => Ok(period),
            None => stride_period(&level, &ht)?.ok_or_else(|| {
                crate::error::invalid(
                    "push.window_s",
                    "neither θ nor θ_HT walks 20 s on level ground in this model to give a stride; give the window",
                )
            }),
        }
    }

    /// Checks Δv (finite, at most [`MAX_PUSH_MPS`]) and the window (finite, non-negative);
    /// errors name them as `names` (Δv's, the window's).
    pub fn validate(&self, names: [&str; 2]) -> Result<()> {
        let dv = self.delta_v_mps;
        crate::error::check_finite(names[0], dv)?;
        if dv.abs() > MAX_PUSH_MPS {
            return Err(crate::error::invalid(
                names[0],
                format!("must lie in [-{MAX_PUSH_MPS}, {MAX_PUSH_MPS}] m/s, got {dv}"),
            ));
        }
        crate::error::check_non_negative(names[1], self.window_s)
    }

    /// The control step of trial `index` of a run seeded `seed` at whose start the push
    /// comes (control steps counted from 0).
    pub fn control_step(&self, seed: u64, index: u64, control_interval: f64) -> u64 {
        let u: f64 =
            rand::RngExt::random(&mut crate::keyed::keyed_rng([seed, index, 0], b"push-at!"));
        let at_s = PUSH_EARLIEST_S + u * self.window_s;
        // The first control instant at or after it (1e-9: a time on an instant stays there).
        (at_s / control_interval - 1e-9).ceil() as u64
    }

    /// Pushes `sim` now.
    pub fn apply(&self, sim: &mut Simulation) {
        sim.state_mut().x[crate::body::QD + crate::body::HIP_X] += self.delta_v_mps;
    }
}

/// A push due at a control step of an episode ([`Push::control_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScheduledPush {
    push: Push,
    step: u64,
}

impl ScheduledPush {
    /// `push` of trial `index` of a run seeded `seed` in `model`.
    pub(crate) fn of(
        push: Option<Push>,
        model: &ModelParams,
        seed: u64,
        index: u64,
    ) -> Option<Self> {
        push.map(|push| ScheduledPush {
            push,
            step: push.control_step(seed, index, model.timing.control_interval),
        })
    }

    /// Pushes `sim` if control step `steps_run` (counted from 0) is the push's.
    pub(crate) fn at(this: &Option<Self>, steps_run: u64, sim: &mut Simulation) {
        if let Some(s) = this {
            if s.step == steps_run {
                s.push.apply(sim);
            }
        }
    }
}

/// The stride period of θ's gait under the policy's mean from the unperturbed start on
/// `model`'s terrain over 20 s, s; `None` if it falls or makes fewer than 3 strides in the
/// second half (then a push window needs another source, e.g. θ_HT's 1.126 s).
pub fn stride_period(model: &ModelParams, theta: &Theta) -> Result<Option<f64>> {
    let config = crate::run::RunConfig {
        theta: Theta::new(theta.0[..8].try_into().expect("8 weights"), 0.0),
        seed: 0,
        perturb: false,
        duration_s: 20.0,
        stop_on_fall: true,
    };
    let summary = crate::run::simulate(model, &config)?;
    Ok(summary.stride_period_s.filter(|_| !summary.fell))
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

/// One learning walk: trial `index` of `seed`'s streams under the stochastic policy θ, until
/// a fall or `limit_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Walk {
    /// Time walked until the fall, or the limit, s.
    pub walk_time_s: f64,
    pub fell: bool,
    /// Hip x travelled until the fall or the limit, m.
    pub distance_m: f64,
    /// Σ|τ·rate| over the six joints, sampled at each control instant and held over the
    /// interval (hip: the thigh's rate; knee: the shank's relative to the thigh; ankle: the
    /// shank's), J; 0 unless asked for.
    pub joint_work_j: f64,
    /// The lowest hip height above the terrain at the control instants, m.
    pub min_hip_height_m: f64,
}

/// The slowest mean hip speed that counts as walking, m/s. A θ that stands still never
/// falls, so it passes the paper's test task; the learners' scores and checks ask for this
/// much progress too (walking θ go 0.8–1.4 m/s).
pub const MIN_WALKING_SPEED: f64 = 0.3;

impl Walk {
    /// The walk of `sim` so far, from hip x `start_x` m: its time until the fall or now, and
    /// its distance; no joints' work or hip height measured (0).
    pub(crate) fn so_far(sim: &Simulation, start_x: f64) -> Walk {
        let fall = sim.fall();
        Walk {
            walk_time_s: fall.map_or(sim.time(), |f| f.time_s),
            fell: fall.is_some(),
            distance_m: sim.state().x[crate::body::HIP_X] - start_x,
            joint_work_j: 0.0,
            min_hip_height_m: 0.0,
        }
    }

    /// The share of [`MIN_WALKING_SPEED`]'s distance the walk covered, in [0, 1].
    pub fn progress(&self) -> f64 {
        if self.walk_time_s <= 0.0 {
            return 0.0;
        }
        (self.distance_m / (MIN_WALKING_SPEED * self.walk_time_s)).clamp(0.0, 1.0)
    }

    /// Walked the whole `limit_s` without a fall, at least at [`MIN_WALKING_SPEED`].
    pub fn walked(&self) -> bool {
        !self.fell && self.progress() >= 1.0
    }
}

/// Walks trial `index` of `seed` (as [`trial_start`]) under θ, measuring the joints' work
/// when `measure_work`.
pub fn walk(
    model: &ModelParams,
    theta: &Theta,
    seed: u64,
    index: u64,
    limit_s: f64,
    measure_work: bool,
) -> Result<Walk> {
    run_episode(WalkEpisode::start(
        model,
        theta,
        seed,
        index,
        limit_s,
        measure_work,
        None,
    )?)
}

/// [`walk`] as an [`Episode`], for [`run_episodes`].
pub struct WalkEpisode {
    sim: Simulation,
    control: Control,
    steps_left: u64,
    steps_run: u64,
    push: Option<ScheduledPush>,
    measure_work: bool,
    start_x: f64,
    work: f64,
    min_hip: f64,
}

impl WalkEpisode {
    /// The walk of [`walk`] at its start, pushed once by `push` if given (as a test task's
    /// trial `index` of `seed`).
    pub fn start(
        model: &ModelParams,
        theta: &Theta,
        seed: u64,
        index: u64,
        limit_s: f64,
        measure_work: bool,
        push: Option<Push>,
    ) -> Result<Self> {
        let sim = trial_start(model, seed, index, true)?;
        Ok(Self {
            start_x: sim.state().x[crate::body::HIP_X],
            sim,
            control: Control::Stochastic(*theta),
            steps_left: (limit_s / model.timing.control_interval).round() as u64,
            steps_run: 0,
            push: ScheduledPush::of(push, model, seed, index),
            measure_work,
            work: 0.0,
            min_hip: f64::INFINITY,
        })
    }
}

impl Episode for WalkEpisode {
    type Output = Walk;
    fn simulation(&mut self) -> &mut Simulation {
        &mut self.sim
    }
    fn next_control(&mut self) -> Option<Control> {
        if self.steps_left == 0 {
            return None;
        }
        ScheduledPush::at(&self.push, self.steps_run, &mut self.sim);
        self.steps_run += 1;
        self.steps_left -= 1;
        if self.measure_work {
            let o = self.sim.outputs();
            let r = &o.physical[8..12]; // ȧ2, ȧ3, ȧ4, ȧ5
            let rates = [r[0], r[1], r[2] - r[0], r[3] - r[1], r[2], r[3]];
            self.work += o
                .torques
                .iter()
                .zip(rates)
                .map(|(t, w)| (t * w).abs())
                .sum::<f64>()
                * self.sim.params().timing.control_interval;
        }
        Some(self.control)
    }
    fn record(&mut self, outcome: Result<StepOutcome>) -> Result<()> {
        match StepOutcome::unless_non_finite(outcome)? {
            Some(o) if !o.fallen => {
                let hip = self.sim.model().hip_height(&self.sim.state().x);
                self.min_hip = self.min_hip.min(hip);
            }
            _ => self.steps_left = 0,
        }
        Ok(())
    }
    fn finish(self) -> Walk {
        Walk {
            min_hip_height_m: self.min_hip,
            joint_work_j: self.work,
            ..Walk::so_far(&self.sim, self.start_x)
        }
    }
}

/// Policy variance θ9 of test tasks, calibrated on the paper's level-ground cells
/// (docs/model.md §8; docs/results.md).
pub const TEST_VARIANCE: f64 = 0.01;

/// One of the paper's Tables 1 and 2: θ_HT against a learned θ on three terrains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTable {
    pub number: u8,
    pub learned: ThetaPreset,
    /// (terrain name, slope in degrees, paper's successes for θ_HT, for the learned θ).
    pub rows: [(&'static str, f64, u32, u32); 3],
}

/// How far from the paper's a success count may be and still count as reproduced: ±10 of 100
/// trials (issue 3's goal for Tables 1 and 2).
pub const CELL_TOLERANCE: u32 = 10;

impl PaperTable {
    /// Our successes in the layout [`Self::cells_within_tolerance`] takes: per row of `rows`,
    /// θ_HT's and then the learned θ's, each `run(the row's slope in degrees, θ)`. The first
    /// error stops it.
    pub fn successes<E>(
        &self,
        mut run: impl FnMut(f64, ThetaPreset) -> std::result::Result<u32, E>,
    ) -> std::result::Result<[[u32; 2]; 3], E> {
        self.successes_by_row(|slope, [ht, learned]| Ok([run(slope, ht)?, run(slope, learned)?]))
    }

    /// [`Self::successes`] a row at a time: `run(the row's slope in degrees, [θ_HT, the
    /// learned θ])` gives both cells of the row (for [`run_test_tasks`], which runs them in
    /// one batch). The first error stops it.
    pub fn successes_by_row<E>(
        &self,
        mut run: impl FnMut(f64, [ThetaPreset; 2]) -> std::result::Result<[u32; 2], E>,
    ) -> std::result::Result<[[u32; 2]; 3], E> {
        let mut ours = [[0; 2]; 3];
        for (&(_, slope, _, _), row) in self.rows.iter().zip(&mut ours) {
            *row = run(slope, [ThetaPreset::Ht, self.learned])?;
        }
        Ok(ours)
    }

    /// Cells of `ours` (successes of θ_HT and of the learned θ per row, in `rows`' order, each
    /// of `trials`) within `CELL_TOLERANCE` of the paper's, of six. The paper ran 100 trials;
    /// other counts are compared per 100 (|ours·100 − paper·trials| ≤ 10·trials, exactly).
    pub fn cells_within_tolerance(&self, ours: &[[u32; 2]; 3], trials: u32) -> usize {
        let trials = u64::from(trials);
        self.rows
            .iter()
            .zip(ours)
            .flat_map(|(&(_, _, paper_ht, paper_learned), ours)| {
                [(paper_ht, ours[0]), (paper_learned, ours[1])]
            })
            .filter(|&(paper, ours)| {
                (u64::from(ours) * 100).abs_diff(u64::from(paper) * trials)
                    <= u64::from(CELL_TOLERANCE) * trials
            })
            .count()
    }
}

/// Table 1 (θ_RL^flat, ±2.9°) or Table 2 (θ_RL^slope, ±5.7°) of the paper.
pub fn paper_table(number: u8) -> Option<PaperTable> {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn walk_of(walk_time_s: f64, fell: bool, distance_m: f64) -> Walk {
        Walk {
            walk_time_s,
            fell,
            distance_m,
            joint_work_j: 0.0,
            min_hip_height_m: 1.0,
        }
    }

    /// Standing still never falls but is no walk; a fall is none either, however fast.
    #[test]
    fn a_walk_needs_the_least_walking_speed_and_no_fall() {
        let at_speed = walk_of(10.0, false, MIN_WALKING_SPEED * 10.0);
        assert_eq!(at_speed.progress(), 1.0);
        assert!(at_speed.walked());
        let standing = walk_of(10.0, false, 0.2);
        assert!(standing.progress() < 0.1);
        assert!(!standing.walked());
        let backwards = walk_of(10.0, false, -3.0);
        assert_eq!(backwards.progress(), 0.0);
        let fell = walk_of(4.0, true, 5.0);
        assert_eq!(fell.progress(), 1.0);
        assert!(!fell.walked());
        assert_eq!(walk_of(0.0, true, 0.0).progress(), 0.0);
    }

    /// θ_HT walks forward at the least walking speed; θ = 0 falls within a second.
    #[test]
    fn walk_measures_time_distance_and_work() {
        let model = ModelParams::default();
        let ht = walk(&model, &ThetaPreset::Ht.theta(0.01), 1, 0, 3.0, true).unwrap();
        assert!(ht.walked(), "{ht:?}");
        assert!(ht.distance_m > 2.0 && ht.joint_work_j > 0.0, "{ht:?}");
        assert!(ht.min_hip_height_m > model.fall.min_hip_height);
        let zero = walk(&model, &ThetaPreset::Zero.theta(0.01), 1, 0, 3.0, false).unwrap();
        assert!(zero.fell && zero.walk_time_s < 1.0, "{zero:?}");
        assert_eq!(zero.joint_work_j, 0.0);
    }

    /// The paper's own counts, with `shift` added to the cells named by `(row, column)`.
    fn paper_counts_shifted(
        table: &PaperTable,
        cells: &[(usize, usize)],
        shift: i64,
    ) -> [[u32; 2]; 3] {
        let mut counts = table.rows.map(|(_, _, ht, learned)| [ht, learned]);
        for &(row, column) in cells {
            counts[row][column] = (i64::from(counts[row][column]) + shift) as u32;
        }
        counts
    }

    /// Each cell is run with its row's slope and its column's θ, in `rows`' order.
    #[test]
    fn successes_run_each_rows_slope_for_theta_ht_then_the_learned_theta() {
        let table = paper_table(2).unwrap();
        let mut calls = Vec::new();
        let ours = table
            .successes(|slope, preset| {
                calls.push((slope, preset));
                Ok::<_, ()>(calls.len() as u32)
            })
            .unwrap();
        assert_eq!(ours, [[1, 2], [3, 4], [5, 6]]);
        let learned = ThetaPreset::RlSlope;
        assert_eq!(
            calls,
            [
                (0.0, ThetaPreset::Ht),
                (0.0, learned),
                (5.7, ThetaPreset::Ht),
                (5.7, learned),
                (-5.7, ThetaPreset::Ht),
                (-5.7, learned)
            ]
        );
        // The first error is returned, and no cell runs after it.
        let mut runs = 0;
        let failed = table.successes(|slope, _| {
            runs += 1;
            if slope > 0.0 {
                Err("up-slope")
            } else {
                Ok(0)
            }
        });
        assert_eq!(failed, Err("up-slope"));
        assert_eq!(runs, 3);
    }

    #[test]
    fn cells_within_tolerance_counts_each_cell_against_its_own_paper_value() {
        for n in [1, 2] {
            let table = paper_table(n).unwrap();
            let exact = paper_counts_shifted(&table, &[], 0);
            assert_eq!(table.cells_within_tolerance(&exact, 100), 6);
            // ±10 is still within, ±11 is not, whichever cell and side.
            for row in 0..3 {
                for column in 0..2 {
                    let edge = paper_counts_shifted(&table, &[(row, column)], -10);
                    assert_eq!(
                        table.cells_within_tolerance(&edge, 100),
                        6,
                        "table {n} ({row}, {column}) −10"
                    );
                    let off = paper_counts_shifted(&table, &[(row, column)], -11);
                    assert_eq!(
                        table.cells_within_tolerance(&off, 100),
                        5,
                        "table {n} ({row}, {column}) −11"
                    );
                }
            }
        }
        // Table 1's paper up-slope pair (17, 44) read as θ_HT 44 and learned 17: both off.
        let table = paper_table(1).unwrap();
        assert_eq!(
            table.cells_within_tolerance(&[[94, 96], [44, 17], [95, 95]], 100),
            4
        );
        // Upward shifts count the same as downward ones.
        let up = paper_counts_shifted(&table, &[(1, 0), (1, 1)], 11);
        assert_eq!(table.cells_within_tolerance(&up, 100), 4);
        // Of 20 trials, compared per 100: 19 is 95, 3 is 15 (17 ± 10), 7 is 35 (44 ± 10); 1 is 5
        // and 6 is 30, both off.
        assert_eq!(
            table.cells_within_tolerance(&[[19, 19], [3, 7], [19, 19]], 20),
            6
        );
        assert_eq!(
            table.cells_within_tolerance(&[[19, 19], [1, 6], [19, 19]], 20),
            4
        );
    }
}
