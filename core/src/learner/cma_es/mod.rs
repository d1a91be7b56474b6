//! CMA-ES over θ1..θ8 (and optionally the CPG's constants), each candidate scored by short
//! walks of the stochastic policy.
//!
//! [`CmaEsOptimizer`] (the `optimizer` module) is the ask/tell optimiser with no objective
//! inside; [`CmaEs`] is the learner that minimises minus the mean walking score with it: its
//! walks, checks and restarts.

use super::batch::{
    check_jobs, iterate_batch, walks_of, BatchLearner, InProgress, Told, WalkJob, WalkKind,
};
use super::training_set::{passed_check, TrainingSet};
use super::{
    CheckOutcome, CurveRow, IterationRecord, Learner, Recommendation, WalkOutcome, CHECK_VARIANCE,
};
use crate::actor::Theta;
use crate::error::{check_positive, invalid, Error, Result};
use crate::evaluate::{Walk, TEST_VARIANCE};
use crate::params::ModelParams;
use crate::terrain::Terrain;
use nalgebra::{DMatrix, DVector};
use rand::Rng;
use serde::{Deserialize, Serialize};

mod optimizer;
pub use optimizer::{default_population, CmaEsOptimizer};

/// The name `train --learner` takes.
pub const NAME: &str = "cma-es";
/// Format tag of a CMA-ES checkpoint.
pub const CHECKPOINT_FORMAT: &str = "cpg-biped-cma-es-checkpoint";

/// What the walks' score rewards beyond walking time (the objective of the CPG search).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Walking time, then the lowest hip height's margin above the fall height, (h_min −
    /// h_fall)/(standing height − h_fall), in walks that do not fall: a walker that never
    /// stumbles beats one that nearly falls.
    Walk,
    /// Walking time, then speed (m/s) in walks that do not fall.
    Speed,
    /// Walking time, then a low cost of transport, joint work / (m·g·distance).
    CostOfTransport,
}

/// Which parameters CMA-ES searches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchSpace {
    /// θ1..θ8.
    Feedback,
    /// θ1..θ8, the tonic drive u0, the six torque gains and the three kinds of CPG weight
    /// (flexor–extensor, hip–hip, hip to extensor), each constant as base·exp(s·g) with gene g
    /// starting at 0 (s = 0.1 for u0, 0.2 for the others).
    FeedbackAndCpg,
}

/// Genes after θ1..θ8 in [`SearchSpace::FeedbackAndCpg`], with their scales.
const CPG_GENES: [(&str, f64); 10] = [
    ("oscillator.u0", 0.1),
    ("torque.hip_flexor", 0.2),
    ("torque.hip_extensor", 0.2),
    ("torque.knee_flexor", 0.2),
    ("torque.knee_extensor", 0.2),
    ("torque.ankle_flexor", 0.2),
    ("torque.ankle_extensor", 0.2),
    ("oscillator.w_flexor_extensor", 0.2),
    ("oscillator.w_hip_hip", 0.2),
    ("oscillator.w_hip_to_extensor", 0.2),
];

/// CMA-ES's settings; the defaults are this project's choices (docs/learners.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaEsParams {
    /// λ, candidates per generation.
    pub population: usize,
    /// σ0, the initial step size in θ.
    pub sigma0: f64,
    /// Walks per candidate.
    pub trials: u32,
    /// Length limit of a walk, s (at most 10).
    pub episode_s: f64,
    /// θ9 of the walks that score candidates. `None`: [`CmaEsParams::score_variance`]'s
    /// default for the objective.
    #[serde(default)]
    pub variance: Option<f64>,
    /// θ9 of the check's walks: noisier than the test's, so that a θ that passes walks on
    /// for long at the test variance.
    pub check_variance: f64,
    /// θ9 the recommended θ is meant to be tested with.
    pub test_variance: f64,
    /// Walks of the check of the mean, on fresh seeds; it passes when all walk `check_s`
    /// at [`crate::evaluate::MIN_WALKING_SPEED`] or faster. Checked in generations whose
    /// best candidate walked so in all its walks.
    pub check_trials: u32,
    /// Length of a check walk, s. Each `episode_s` of it that the walk starts counts as an
    /// episode: a 100 s walk is ten episodes of 10 s, one continuing the other. Gaits that
    /// drift away from their cycle over tens of strides walk 10 s but not 1000 s; a 100 s
    /// walk shows them.
    pub check_s: f64,
    pub objective: Objective,
    pub search: SearchSpace,
    /// After this many failed checks in a row, the search starts again from its first mean
    /// and σ0 with C = I (a restart, as in Auger & Hansen's IPOP-CMA-ES without the larger
    /// population): its population has settled on a gait that drifts off its cycle, and
    /// 10 s walks give no pressure away from it. 0: never.
    pub restart_after_failed_checks: u32,
    /// After this many generations in a row with no check (no candidate walked all its
    /// walks), the search restarts too: it has stalled short of walking. 30 is Hansen's
    /// history length for TolFun, 10 + ⌈30·n/λ⌉ with n = 8 and λ = 12; walkers from θ = 0
    /// get their first check within 5–16 generations. 0: never.
    pub restart_after_generations_without_check: u32,
    /// Once its long walks have passed, the check also walks this many fresh starts of
    /// `episode_s` (on the streams after the long walks'), each of which must walk: the test
    /// task draws a new perturbed start for every trial, and a gait whose start basin misses
    /// some of them falls within seconds. 0: none.
    pub check_start_walks: u32,
    /// On level ground, a check walk passes only when its feet bounced (touched the ground
    /// after less than [`crate::sim::MIN_SWING_TIME_S`] in the air) at most this many times
    /// per touch-down: gaits whose feet chatter walk 100 s and then fall after minutes, where
    /// clean gaits bounce about once, at their first step. On slopes and rough ground clean
    /// gaits scuff too, and bounces are not counted (docs/robustness.md §5).
    pub check_bounces_per_touchdown: f64,
}

impl Default for CmaEsParams {
    fn default() -> Self {
        Self {
            population: 12,
            sigma0: 1.0,
            trials: 2,
            episode_s: 10.0,
            variance: None,
            check_variance: CHECK_VARIANCE,
            test_variance: TEST_VARIANCE,
            check_trials: 4,
            check_s: 100.0,
            objective: Objective::Walk,
            search: SearchSpace::Feedback,
            restart_after_failed_checks: 5,
            restart_after_generations_without_check: 30,
            check_start_walks: 0,
            check_bounces_per_touchdown: 1.0,
        }
    }
}

impl CmaEsParams {
    /// θ9 of the scoring walks: `variance` if set, else five times the test's (0.05) for
    /// [`Objective::Walk`], so that the search prefers gaits that survive being pushed, and
    /// 0.02 for speed and cost of transport, whose bonuses the extra noise would blur
    /// (docs/learners.md).
    pub fn score_variance(&self) -> f64 {
        self.variance.unwrap_or(match self.objective {
            Objective::Walk => 0.05,
            Objective::Speed | Objective::CostOfTransport => 0.02,
        })
    }

    pub fn validate(&self) -> Result<()> {
        if !(2..=super::MAX_BATCH_WALKS).contains(&self.population) {
            return Err(invalid(
                "cma_es.population",
                format!(
                    "must lie in [2, {}], got {}",
                    super::MAX_BATCH_WALKS,
                    self.population
                ),
            ));
        }
        check_positive("cma_es.sigma0", self.sigma0)?;
        if self.trials == 0 {
            return Err(invalid("cma_es.trials", "must be at least 1"));
        }
        check_positive("cma_es.episode_s", self.episode_s)?;
        if self.episode_s > 10.0 {
            return Err(invalid("cma_es.episode_s", "must be at most 10 s"));
        }
        if let Some(v) = self.variance {
            check_positive("cma_es.variance", v)?;
        }
        check_positive("cma_es.check_variance", self.check_variance)?;
        crate::error::check_non_negative("cma_es.test_variance", self.test_variance)?;
        if self.check_trials == 0 {
            return Err(invalid("cma_es.check_trials", "must be at least 1"));
        }
        check_positive("cma_es.check_s", self.check_s)?;
        crate::error::check_non_negative(
            "cma_es.check_bounces_per_touchdown",
            self.check_bounces_per_touchdown,
        )?;
        Ok(())
    }

    fn dimension(&self) -> usize {
        match self.search {
            SearchSpace::Feedback => 8,
            SearchSpace::FeedbackAndCpg => 8 + CPG_GENES.len(),
        }
    }
}

/// The learner's state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaEsState {
    pub optimizer: CmaEsOptimizer,
    pub episodes: u64,
    pub simulated_s: f64,
    /// The genome of the mean at its last passed check, once one has passed (with
    /// [`Objective::Walk`] the run stops there).
    pub passed: Option<Vec<f64>>,
    /// The best failed check so far: the mean's genome, its walks that walked, and their mean
    /// walking time, s (more walks walked is better, then the longer mean walk). Before a
    /// check passes, this is the mean the run recommends.
    #[serde(default)]
    pub best_check: Option<(Vec<f64>, u32, f64)>,
    /// The first mean, where a restart begins again.
    pub start: Vec<f64>,
    /// Checks failed since the last passed one or restart.
    pub failed_checks: u32,
    /// Restarts so far.
    pub restarts: u32,
    /// Generations since the last check or restart (or the start) with no check.
    #[serde(default)]
    pub generations_without_check: u32,
}

/// A CMA-ES checkpoint: everything to continue the run bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CmaEsCheckpoint {
    format: String,
    model: ModelParams,
    params: CmaEsParams,
    state: CmaEsState,
    /// The training set, if any (`train --terrains`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    terrains: Option<TrainingSet>,
}

/// What a generation in progress needs to take its walks' outcomes.
#[derive(Debug, Clone)]
enum Phase {
    /// Its candidates' walks are out.
    Scoring {
        candidates: Vec<DVector<f64>>,
        check_seed: u64,
    },
    /// The check of its new mean is out: its long walks, then, once they pass, its start
    /// walks.
    Checking {
        mean: Vec<f64>,
        row: Box<IterationRecord>,
        /// The start walks, to walk once the long walks have passed (none: the check ends
        /// with the walks out).
        starts: Vec<WalkJob>,
        /// The long walks' outcome, while the start walks are out.
        long: Option<CheckOutcome>,
    },
}

/// CMA-ES as a learner of θ.
#[derive(Debug, Clone)]
pub struct CmaEs {
    model: ModelParams,
    params: CmaEsParams,
    state: CmaEsState,
    generation: Option<InProgress<CmaEsState, Phase>>,
    /// Walks draw their terrain or push from this set, if any.
    terrains: Option<TrainingSet>,
}

impl CmaEs {
    /// A run from θ1..θ8 of `start` (the CPG genes at 0: the model's own constants).
    pub fn new(model: ModelParams, params: CmaEsParams, start: &Theta, seed: u64) -> Result<Self> {
        params.validate()?;
        model.validate()?;
        start.validate("theta")?;
        let mut mean = DVector::zeros(params.dimension());
        for i in 0..8 {
            mean[i] = start.0[i];
        }
        Ok(Self {
            state: CmaEsState {
                start: mean.iter().copied().collect(),
                optimizer: CmaEsOptimizer::new(mean, params.sigma0, params.population, seed)?,
                episodes: 0,
                simulated_s: 0.0,
                passed: None,
                best_check: None,
                failed_checks: 0,
                restarts: 0,
                generations_without_check: 0,
            },
            model,
            params,
            generation: None,
            terrains: None,
        })
    }

    /// Learning over `set`: walk k of every candidate of a generation walks the condition
    /// drawn for k (the same for all candidates, so that they are ranked on the same
    /// terrains), and the check walks every condition.
    pub fn with_training_set(mut self, set: TrainingSet) -> Result<Self> {
        set.validate("terrains")?;
        self.terrains = Some(set);
        Ok(self)
    }

    pub fn from_checkpoint_json(text: &str) -> Result<Self> {
        let c: CmaEsCheckpoint = serde_json::from_str(text)
            .map_err(|e| Error::InvalidState(format!("not a CMA-ES checkpoint: {e}")))?;
        if c.format != CHECKPOINT_FORMAT {
            return Err(Error::InvalidState(format!(
                "format is `{}`, expected `{CHECKPOINT_FORMAT}`",
                c.format
            )));
        }
        c.model.validate()?;
        c.params.validate()?;
        if let Some(set) = &c.terrains {
            set.validate("checkpoint.terrains")?;
        }
        let o = &c.state.optimizer;
        if o.mean.len() != c.params.dimension()
            || o.covariance.shape() != (o.mean.len(), o.mean.len())
            || o.population != c.params.population
            || c.state
                .passed
                .as_ref()
                .is_some_and(|g| g.len() != o.mean.len())
            || c.state
                .best_check
                .as_ref()
                .is_some_and(|(g, _, _)| g.len() != o.mean.len())
        {
            return Err(Error::InvalidState(
                "checkpoint state does not match its parameters".into(),
            ));
        }
        let learner = Self {
            model: c.model,
            params: c.params,
            state: c.state,
            generation: None,
            terrains: c.terrains,
        };
        learner.recommended()?;
        Ok(learner)
    }

    pub fn params(&self) -> &CmaEsParams {
        &self.params
    }
    pub fn state(&self) -> &CmaEsState {
        &self.state
    }

    /// θ (with θ9 = `variance`) and the model of a genome.
    fn decode(&self, genome: &[f64], variance: f64) -> Result<(Theta, ModelParams)> {
        let theta = Theta::new(genome[..8].try_into().expect("eight weights"), variance);
        let mut model = self.model.clone();
        for (&(name, scale), g) in CPG_GENES.iter().zip(&genome[8..]) {
            let value = cpg_constant(&mut model, name);
            *value *= libm::exp(scale * g);
        }
        model.validate()?;
        Ok((theta, model))
    }

    /// A new search from the first mean with σ0 and C = I; the generator, the counts and
    /// the generation number go on.
    fn restart(&mut self) {
        let o = &mut self.state.optimizer;
        let n = o.mean.len();
        o.mean = DVector::from_column_slice(&self.state.start);
        o.sigma = self.params.sigma0;
        o.covariance = DMatrix::identity(n, n);
        o.path_sigma = DVector::zeros(n);
        o.path_c = DVector::zeros(n);
        self.state.failed_checks = 0;
        self.state.generations_without_check = 0;
        self.state.restarts += 1;
    }

    /// A walk's score (higher is better): walking time, plus in a walk that did not fall
    /// `episode_s` times the objective's bonus; all times its progress (a walk slower than
    /// [`crate::evaluate::MIN_WALKING_SPEED`] scores less, standing still nothing).
    fn score(&self, w: &Walk, model: &ModelParams) -> f64 {
        let t = self.params.episode_s;
        let bonus = match (self.params.objective, w.fell) {
            (_, true) => 0.0,
            (Objective::Walk, false) => {
                let fall = model.fall.min_hip_height;
                ((w.min_hip_height_m - fall) / (model.posture.hip_height - fall)).clamp(0.0, 1.0)
            }
            (Objective::Speed, false) => w.distance_m / t,
            (Objective::CostOfTransport, false) => {
                let cot = cost_of_transport(w, model);
                1.0 / (1.0 + cot.max(0.0))
            }
        };
        w.progress() * (w.walk_time_s + t * bonus)
    }
}

/// Joint work per weight and distance, J/(N·m).
pub fn cost_of_transport(w: &Walk, model: &ModelParams) -> f64 {
    let b = &model.body;
    let mass = b.upper_body_mass + 2.0 * (b.thigh_mass + b.shank_mass);
    w.joint_work_j / (mass * b.gravity * w.distance_m.max(1e-9))
}

/// The constant a CPG gene scales.
fn cpg_constant<'a>(model: &'a mut ModelParams, name: &str) -> &'a mut f64 {
    let (o, t) = (&mut model.oscillator, &mut model.torque);
    match name {
        "oscillator.u0" => &mut o.u0,
        "torque.hip_flexor" => &mut t.hip_flexor,
        "torque.hip_extensor" => &mut t.hip_extensor,
        "torque.knee_flexor" => &mut t.knee_flexor,
        "torque.knee_extensor" => &mut t.knee_extensor,
        "torque.ankle_flexor" => &mut t.ankle_flexor,
        "torque.ankle_extensor" => &mut t.ankle_extensor,
        "oscillator.w_flexor_extensor" => &mut o.w_flexor_extensor,
        "oscillator.w_hip_hip" => &mut o.w_hip_hip,
        "oscillator.w_hip_to_extensor" => &mut o.w_hip_to_extensor,
        _ => unreachable!("CPG_GENES names only these"),
    }
}

impl Learner for CmaEs {
    fn name(&self) -> &'static str {
        NAME
    }
    fn model(&self) -> &ModelParams {
        &self.model
    }
    fn episodes(&self) -> u64 {
        self.state.episodes
    }
    fn episodes_per_iteration(&self) -> u64 {
        self.params.population as u64 * self.params.trials as u64
    }
    fn simulated_s(&self) -> f64 {
        self.state.simulated_s
    }

    /// One generation: λ candidates × `trials` walks, then, if the best candidate walked all
    /// of them, `check_trials` fresh walks of the new mean.
    fn iterate(&mut self) -> Result<CurveRow> {
        iterate_batch(self)
    }

    /// The mean that passed the check, else the mean of the best failed check, else the
    /// current mean; an error if its CPG genes scale a constant out of range.
    fn recommended(&self) -> Result<Recommendation> {
        let current: Vec<f64> = self.state.optimizer.mean.iter().copied().collect();
        let (genome, selected_by) = match &self.state.passed {
            Some(g) => (
                g.clone(),
                format!(
                    "CMA-ES mean that {}{}",
                    passed_check(
                        self.terrains.as_ref(),
                        self.params.check_s,
                        self.params.check_trials
                    ),
                    match self.params.check_start_walks {
                        0 => String::new(),
                        n => format!(", then {} s from {n} of {n} fresh starts", self.params.episode_s),
                    }
                ),
            ),
            None => match &self.state.best_check {
                Some((g, walked, walk_s)) => (
                    g.clone(),
                    format!(
                        "CMA-ES mean of the best check so far (none passed): {walked} of its walks walked, a mean walk of {walk_s:.1} s"
                    ),
                ),
                None => (current, "CMA-ES mean (no check yet)".to_string()),
            },
        };
        let (theta, model) = self.decode(&genome, self.params.test_variance)?;
        Ok(Recommendation {
            theta,
            model,
            selected_by,
        })
    }

    /// With [`Objective::Walk`], once a check has passed; the other objectives optimise on
    /// to the budget.
    fn finished(&self) -> bool {
        self.params.objective == Objective::Walk && self.state.passed.is_some()
    }

    /// The state between generations: with a generation in progress, the state before it,
    /// which resumes by running that generation again.
    fn checkpoint_json(&self) -> String {
        let state = InProgress::checkpoint_state(&self.generation, &self.state);
        serde_json::to_string_pretty(&CmaEsCheckpoint {
            format: CHECKPOINT_FORMAT.into(),
            model: self.model.clone(),
            params: self.params,
            state: state.clone(),
            terrains: self.terrains.clone(),
        })
        .expect("checkpoints serialise")
    }
}

impl BatchLearner for CmaEs {
    /// The candidates' walks of a new generation (candidate c walks streams c·trials ..
    /// (c + 1)·trials of the generation's seed), or the walks of the generation in progress.
    fn ask_walks(&mut self) -> Result<Vec<WalkJob>> {
        if let Some(generation) = &self.generation {
            return Ok(generation.jobs.clone());
        }
        let before = Box::new(self.state.clone());
        let candidates = self.state.optimizer.ask();
        let seed: u64 = self.state.optimizer.rng.next_u64();
        let check_seed: u64 = self.state.optimizer.rng.next_u64();
        let trials = self.params.trials as usize;
        let kind = match self.params.objective {
            Objective::CostOfTransport => WalkKind::WalkWithWork,
            Objective::Walk | Objective::Speed => WalkKind::Walk,
        };
        let mut jobs = Vec::with_capacity(candidates.len() * trials);
        for (c, candidate) in candidates.iter().enumerate() {
            let (theta, model) =
                match self.decode(candidate.as_slice(), self.params.score_variance()) {
                    Ok(decoded) => decoded,
                    Err(e) => {
                        self.state = *before;
                        return Err(e);
                    }
                };
            for k in 0..trials {
                let mut job = WalkJob {
                    model: model.clone(),
                    theta,
                    seed,
                    stream: (c * trials + k) as u64,
                    limit_s: self.params.episode_s,
                    kind,
                    push: None,
                };
                if let Some(set) = &self.terrains {
                    set.apply(set.draw(seed, k as u64), &mut job);
                }
                jobs.push(job);
            }
        }
        self.generation = Some(InProgress {
            before,
            jobs: jobs.clone(),
            phase: Phase::Scoring {
                candidates,
                check_seed,
            },
        });
        Ok(jobs)
    }

    fn tell_walks(&mut self, outcomes: &[WalkOutcome]) -> Result<Option<CurveRow>> {
        let InProgress {
            before,
            jobs,
            phase,
        } = self
            .generation
            .take()
            .ok_or_else(|| invalid("outcomes", "no walks were asked for"))?;
        let told = match phase {
            Phase::Scoring {
                candidates,
                check_seed,
            } => self.tell_scores(&candidates, check_seed, &jobs, outcomes),
            Phase::Checking {
                mean,
                row,
                starts,
                long,
            } => self.tell_check(mean, *row, &jobs, starts, long, outcomes),
        };
        // Walks of the wrong number: the learner is as before the generation.
        InProgress::settle(before, told, &mut self.state, &mut self.generation)
    }
}

impl CmaEs {
    /// The candidates' scores: C, σ and the mean are updated; then the check of the new
    /// mean is asked for, or the generation's row returned.
    fn tell_scores(
        &mut self,
        candidates: &[DVector<f64>],
        check_seed: u64,
        jobs: &[WalkJob],
        outcomes: &[WalkOutcome],
    ) -> Result<Told<Phase>> {
        let walks = walks_of(outcomes, jobs.len())?;
        let trials = self.params.trials as usize;
        let lambda = candidates.len();
        let mut fitness = vec![0.0; lambda];
        let mut walked_all = vec![true; lambda];
        let mut walk_sum = 0.0;
        for (i, (w, job)) in walks.iter().zip(jobs).enumerate() {
            let c = i / trials;
            fitness[c] -= self.score(w, &job.model) / trials as f64;
            walked_all[c] &= w.walked();
            walk_sum += w.walk_time_s;
        }
        let best = (0..lambda)
            .min_by(|&a, &b| fitness[a].total_cmp(&fitness[b]))
            .expect("λ ≥ 2");
        let best_walk_s = walks[best * trials..(best + 1) * trials]
            .iter()
            .map(|w| w.walk_time_s)
            .sum::<f64>()
            / trials as f64;
        let (best_theta, _) =
            self.decode(candidates[best].as_slice(), self.params.test_variance)?;
        self.state.episodes += walks.len() as u64;
        self.state.simulated_s += walk_sum;
        self.state.optimizer.tell(candidates, &fitness)?;
        let row = IterationRecord {
            iteration: self.state.optimizer.generation,
            episode: self.state.episodes,
            simulated_s: self.state.simulated_s,
            mean_walk_s: walk_sum / walks.len() as f64,
            best_walk_s,
            step_size: self.state.optimizer.sigma,
            check: None,
            check_mean_walk_s: None,
            best_theta: Some(best_theta),
            theta: self.recommended()?.theta,
        };
        if !walked_all[best] {
            self.state.generations_without_check += 1;
            let limit = self.params.restart_after_generations_without_check;
            if limit > 0 && self.state.generations_without_check >= limit {
                self.restart();
            }
            let row = IterationRecord {
                step_size: self.state.optimizer.sigma, // σ0 after a restart
                ..row
            };
            return Ok(Told::Row(Box::new(CurveRow::Iteration(row))));
        }
        self.state.generations_without_check = 0;
        let mean: Vec<f64> = self.state.optimizer.mean.iter().copied().collect();
        let (theta, model) = self.decode(&mean, self.params.check_variance)?;
        let p = &self.params;
        let mut jobs = check_jobs(&model, &theta, check_seed, p.check_trials, p.check_s);
        if let Some(set) = &self.terrains {
            jobs = set.check_jobs(jobs);
        }
        // The start walks take the streams after the long walks'.
        let first_start = jobs.len() as u64;
        let mut starts: Vec<WalkJob> =
            check_jobs(&model, &theta, check_seed, p.check_start_walks, p.episode_s)
                .into_iter()
                .map(|job| WalkJob {
                    stream: job.stream + first_start,
                    ..job
                })
                .collect();
        if let Some(set) = &self.terrains {
            set.cycle_jobs(&mut starts);
        }
        let phase = Phase::Checking {
            mean,
            row: Box::new(row),
            starts,
            long: None,
        };
        Ok(Told::More(jobs, phase))
    }

    /// The check's walks of `jobs`: its start walks if the long walks passed and `starts`
    /// are still to walk, else the generation's row. Bounces count on level ground only.
    fn tell_check(
        &mut self,
        mean: Vec<f64>,
        mut row: IterationRecord,
        jobs: &[WalkJob],
        starts: Vec<WalkJob>,
        long: Option<CheckOutcome>,
        outcomes: &[WalkOutcome],
    ) -> Result<Told<Phase>> {
        let max_bounces = self.params.check_bounces_per_touchdown;
        let walks = walks_of(outcomes, jobs.len())?;
        let outcome = CheckOutcome::of(&walks, self.params.episode_s, |i, w| {
            if jobs[i].model.terrain == Terrain::Level {
                w.walked_cleanly(max_bounces)
            } else {
                w.walked()
            }
        });
        if long.is_none() && outcome.passed() && !starts.is_empty() {
            let phase = Phase::Checking {
                mean,
                row: Box::new(row),
                starts: Vec::new(),
                long: Some(outcome),
            };
            return Ok(Told::More(starts, phase));
        }
        let outcome = long.map_or(outcome, |long| long.and(&outcome));
        self.state.episodes += outcome.episodes;
        self.state.simulated_s += outcome.simulated_s;
        if outcome.passed() {
            self.state.passed = Some(mean);
            self.state.failed_checks = 0;
        } else {
            let better = self
                .state
                .best_check
                .as_ref()
                .is_none_or(|(_, walked, walk_s)| {
                    (outcome.successes, outcome.mean_walk_s()) > (*walked, *walk_s)
                });
            if better {
                self.state.best_check =
                    Some((mean.clone(), outcome.successes, outcome.mean_walk_s()));
            }
            self.state.failed_checks += 1;
            let limit = self.params.restart_after_failed_checks;
            if limit > 0 && self.state.failed_checks >= limit {
                self.restart();
            }
        }
        row.episode = self.state.episodes;
        row.simulated_s = self.state.simulated_s;
        row.step_size = self.state.optimizer.sigma; // σ0 after a restart
        row.check = Some([outcome.successes, outcome.trials]);
        row.check_mean_walk_s = Some(outcome.mean_walk_s());
        row.theta = self.recommended()?.theta;
        Ok(Told::Row(Box::new(CurveRow::Iteration(row))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor::ThetaPreset;

    /// Walks of every job that walk their whole limit at 1 m/s, 100 touch-downs each and
    /// `bounces` bounces.
    fn walks(jobs: &[WalkJob], bounces: u32) -> Vec<WalkOutcome> {
        jobs.iter()
            .map(|job| {
                WalkOutcome::Walk(Walk {
                    walk_time_s: job.limit_s,
                    fell: false,
                    distance_m: job.limit_s,
                    joint_work_j: 0.0,
                    min_hip_height_m: 1.0,
                    touchdowns: 100,
                    bounces,
                })
            })
            .collect()
    }

    /// A check walk whose feet bounce more often than they touch down fails on level
    /// ground, and walks on a slope, where clean gaits scuff too; one bounce per touch-down
    /// is allowed.
    #[test]
    fn a_check_walk_that_bounces_fails_on_level_ground_only() {
        for (terrain, bounces, passes) in [
            (Terrain::Level, 101, false),
            (Terrain::Level, 100, true),
            (Terrain::slope(5.7), 400, true),
        ] {
            let model = ModelParams {
                terrain: terrain.clone(),
                ..ModelParams::default()
            };
            let zero = ThetaPreset::Zero.theta(0.0);
            let mut cma = CmaEs::new(model, CmaEsParams::default(), &zero, 1).unwrap();
            let scoring = cma.ask_walks().unwrap();
            let told = cma.tell_walks(&walks(&scoring, 0)).unwrap();
            assert!(
                told.is_none(),
                "every candidate walked: the check is asked for"
            );
            let check = cma.ask_walks().unwrap();
            assert_eq!(check.len(), 4);
            assert!(check.iter().all(|job| job.model.terrain == terrain));
            let Some(CurveRow::Iteration(row)) = cma.tell_walks(&walks(&check, bounces)).unwrap()
            else {
                panic!("the check ends the generation");
            };
            let expected = if passes { [4, 4] } else { [0, 4] };
            assert_eq!(row.check, Some(expected), "{terrain:?}, {bounces} bounces");
            assert_eq!(cma.state().passed.is_some(), passes);
        }
    }

    /// The start walks are walked only once the long walks have passed, on the streams after
    /// theirs; a start that falls fails the check, and a fall in the long walks ends it
    /// without them.
    #[test]
    fn start_walks_follow_long_walks_that_passed() {
        let params = CmaEsParams {
            check_start_walks: 3,
            ..CmaEsParams::default()
        };
        let zero = ThetaPreset::Zero.theta(0.0);
        let fell = |mut o: Vec<WalkOutcome>| {
            if let WalkOutcome::Walk(w) = &mut o[1] {
                w.fell = true;
            }
            o
        };
        // Long walks that pass, then starts with a fall, then a check without the starts.
        let mut cma = CmaEs::new(ModelParams::default(), params, &zero, 1).unwrap();
        let scoring = cma.ask_walks().unwrap();
        assert!(cma.tell_walks(&walks(&scoring, 0)).unwrap().is_none());
        let long = cma.ask_walks().unwrap();
        assert_eq!(long.len(), 4);
        assert!(long.iter().all(|job| job.limit_s == 100.0));
        assert!(cma.tell_walks(&walks(&long, 0)).unwrap().is_none());
        let starts = cma.ask_walks().unwrap();
        let streams: Vec<u64> = starts.iter().map(|job| job.stream).collect();
        assert_eq!(streams, [4, 5, 6]);
        assert!(starts
            .iter()
            .all(|job| job.limit_s == 10.0 && job.seed == long[0].seed));
        let Some(CurveRow::Iteration(row)) = cma.tell_walks(&fell(walks(&starts, 0))).unwrap()
        else {
            panic!("the start walks end the check");
        };
        assert_eq!(row.check, Some([6, 7]));
        assert!(cma.state().passed.is_none());
        assert_eq!(cma.state().episodes, 24 + 40 + 3);

        let mut cma = CmaEs::new(ModelParams::default(), params, &zero, 1).unwrap();
        let scoring = cma.ask_walks().unwrap();
        assert!(cma.tell_walks(&walks(&scoring, 0)).unwrap().is_none());
        let long = cma.ask_walks().unwrap();
        let Some(CurveRow::Iteration(row)) = cma.tell_walks(&fell(walks(&long, 0))).unwrap() else {
            panic!("a fall in the long walks ends the check");
        };
        assert_eq!(row.check, Some([3, 4]));

        // Long walks and starts that pass: the recommendation names both.
        let mut cma = CmaEs::new(ModelParams::default(), params, &zero, 1).unwrap();
        for _ in 0..3 {
            let jobs = cma.ask_walks().unwrap();
            cma.tell_walks(&walks(&jobs, 0)).unwrap();
        }
        assert!(cma.state().passed.is_some());
        assert_eq!(
            cma.recommended().unwrap().selected_by,
            "CMA-ES mean that walked 100 s in 4 of 4 fresh trials, then 10 s from 3 of 3 fresh starts"
        );
    }

    #[test]
    fn the_scoring_noise_follows_the_objective_unless_set() {
        let walk = CmaEsParams::default();
        assert_eq!(walk.score_variance(), 0.05);
        let speed = CmaEsParams {
            objective: Objective::CostOfTransport,
            ..CmaEsParams::default()
        };
        assert_eq!(speed.score_variance(), 0.02);
        let set = CmaEsParams {
            variance: Some(0.3),
            ..speed
        };
        assert_eq!(set.score_variance(), 0.3);
        let bad = CmaEsParams {
            variance: Some(-1.0),
            ..CmaEsParams::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("cma_es.variance"));
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        let bad = CmaEsParams {
            episode_s: 20.0,
            ..CmaEsParams::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("cma_es.episode_s"), "{e}");
        let e = CmaEsOptimizer::new(DVector::zeros(3), 1.0, 1, 0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("population"), "{e}");
        let mut o = CmaEsOptimizer::new(DVector::zeros(3), 1.0, 4, 0).unwrap();
        let xs = o.ask();
        let e = o
            .tell(&xs, &[0.0, f64::NAN, 1.0, 2.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("fitness"), "{e}");
    }
}
