//! Learners that work in batches of independent walks (CMA-ES, the natural actor-critic),
//! split into ask and tell so that the walks can run anywhere: on rayon's threads
//! ([`iterate_batch`]), or in the page's Web Workers, one [`WalkJob`] each.
//!
//! A walk's outcome depends on its job alone (its model, θ, seed and stream), so a learner
//! given the outcomes in job order continues the same whatever ran them.

use super::{CurveRow, Learner};
use crate::actor::{score_function, Theta};
use crate::error::{invalid, Result};
use crate::evaluate::{trial_start, Push, ScheduledPush, Walk, WalkEpisode};
use crate::lane_trials::{run_episode, run_episodes, Episode};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation, StepOutcome};
use serde::{Deserialize, Serialize};

/// What a walk measures besides its [`Walk`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WalkKind {
    /// The walk alone.
    Walk,
    /// The walk and its joints' work ([`Walk::joint_work_j`]).
    WalkWithWork,
    /// A natural actor-critic episode: the walk, Ψ = Σψ and the return.
    ScoredEpisode,
}

/// One walk a batch learner asks for: trial `stream` of `seed`'s streams
/// ([`crate::evaluate::trial_start`]) under the stochastic policy θ, until a fall or
/// `limit_s` s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkJob {
    pub model: ModelParams,
    pub theta: Theta,
    pub seed: u64,
    pub stream: u64,
    pub limit_s: f64,
    pub kind: WalkKind,
    /// A push of the walk (a training set's), as a test task's trial `stream` of `seed`.
    #[serde(default)]
    pub push: Option<Push>,
}

/// A natural actor-critic episode: Ψ = Σ_t ψ_t over θ1..θ8 and its return, Σ_t (1 − c_t)
/// (eq. 21's cost with a survival bonus of 1 per control step), not yet scaled by progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoredEpisode {
    pub walk: Walk,
    pub score_sum: [f64; 8],
    pub reward: f64,
}

/// What a [`WalkJob`] found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WalkOutcome {
    Walk(Walk),
    ScoredEpisode(ScoredEpisode),
}

impl WalkOutcome {
    /// The walk, whichever kind.
    pub fn walk(&self) -> &Walk {
        match self {
            WalkOutcome::Walk(w) => w,
            WalkOutcome::ScoredEpisode(e) => &e.walk,
        }
    }
}

impl WalkJob {
    /// Runs the walk.
    pub fn run(&self) -> Result<WalkOutcome> {
        run_episode(self.start()?)
    }

    /// The walk at its start, as an [`Episode`].
    fn start(&self) -> Result<JobEpisode> {
        self.theta.validate("job.theta")?;
        if !(self.limit_s > 0.0 && self.limit_s.is_finite()) {
            return Err(invalid("job.limit_s", "must be a time above 0 s"));
        }
        Ok(match self.kind {
            WalkKind::Walk | WalkKind::WalkWithWork => JobEpisode::Walk(WalkEpisode::start(
                &self.model,
                &self.theta,
                self.seed,
                self.stream,
                self.limit_s,
                self.kind == WalkKind::WalkWithWork,
                self.push,
            )?),
            WalkKind::ScoredEpisode => JobEpisode::Scored(ScoredRun::start(self)?),
        })
    }
}

/// A [`WalkJob`] under way.
enum JobEpisode {
    Walk(WalkEpisode),
    Scored(ScoredRun),
}

impl Episode for JobEpisode {
    type Output = WalkOutcome;
    fn simulation(&mut self) -> &mut Simulation {
        match self {
            JobEpisode::Walk(w) => w.simulation(),
            JobEpisode::Scored(e) => &mut e.sim,
        }
    }
    fn next_control(&mut self) -> Option<Control> {
        match self {
            JobEpisode::Walk(w) => w.next_control(),
            JobEpisode::Scored(e) => (e.steps_left > 0).then(|| {
                ScheduledPush::at(&e.push, e.steps_run, &mut e.sim);
                e.steps_run += 1;
                e.steps_left -= 1;
                Control::Stochastic(e.theta)
            }),
        }
    }
    fn record(&mut self, outcome: Result<StepOutcome>) -> Result<()> {
        match self {
            JobEpisode::Walk(w) => w.record(outcome),
            JobEpisode::Scored(e) => e.record(outcome),
        }
    }
    fn finish(self) -> WalkOutcome {
        match self {
            JobEpisode::Walk(w) => WalkOutcome::Walk(w.finish()),
            JobEpisode::Scored(e) => WalkOutcome::ScoredEpisode(e.finish()),
        }
    }
}

/// The natural actor-critic's episode under way: ψ of every control step summed.
struct ScoredRun {
    sim: Simulation,
    theta: Theta,
    steps_left: u64,
    steps_run: u64,
    push: Option<ScheduledPush>,
    start_x: f64,
    score_sum: [f64; 8],
    reward: f64,
}

impl ScoredRun {
    fn start(job: &WalkJob) -> Result<Self> {
        let sim = trial_start(&job.model, job.seed, job.stream, true)?;
        Ok(Self {
            start_x: sim.state().x[crate::body::HIP_X],
            sim,
            theta: job.theta,
            steps_left: (job.limit_s / job.model.timing.control_interval).round() as u64,
            steps_run: 0,
            push: ScheduledPush::of(job.push, &job.model, job.seed, job.stream),
            score_sum: [0.0; 8],
            reward: 0.0,
        })
    }

    fn record(&mut self, outcome: Result<StepOutcome>) -> Result<()> {
        let Some(o) = StepOutcome::unless_non_finite(outcome)? else {
            self.steps_left = 0;
            return Ok(());
        };
        let psi = score_function(&self.theta, &o.feedback, &o.action);
        for (sum, p) in self.score_sum.iter_mut().zip(psi.iter()) {
            *sum += p;
        }
        self.reward += 1.0 - o.cost;
        if o.fallen {
            self.steps_left = 0;
        }
        Ok(())
    }

    fn finish(self) -> ScoredEpisode {
        ScoredEpisode {
            walk: Walk::so_far(&self.sim, self.start_x),
            score_sum: self.score_sum,
            reward: self.reward,
        }
    }
}

/// A learner whose iterations are batches of [`WalkJob`]s: ask for the walks, run them
/// anywhere, tell the outcomes, until the iteration's row comes back.
pub trait BatchLearner: Learner {
    /// The walks the iteration in progress needs next (a new iteration starts if none is in
    /// progress). Asking again before [`Self::tell_walks`] returns the same walks.
    fn ask_walks(&mut self) -> Result<Vec<WalkJob>>;
    /// The outcomes of the walks [`Self::ask_walks`] returned, in its order. The iteration's
    /// row once it is complete; `None` if it needs more walks (a check of its θ).
    fn tell_walks(&mut self, outcomes: &[WalkOutcome]) -> Result<Option<CurveRow>>;
}

/// A batch learner's iteration between [`BatchLearner::ask_walks`] and its row: the state
/// before it, the walks out, and the learner's own `phase` data that takes their outcomes.
#[derive(Debug, Clone)]
pub(crate) struct InProgress<S, P> {
    /// The learner's state before the iteration: what a checkpoint saves meanwhile, and what
    /// a refused tell restores.
    pub before: Box<S>,
    pub jobs: Vec<WalkJob>,
    pub phase: P,
}

/// What the outcomes of an iteration's walks gave: its row, or more walks (a check) with the
/// phase that takes theirs.
pub(crate) enum Told<P> {
    Row(Box<CurveRow>),
    More(Vec<WalkJob>, P),
}

impl<S, P> InProgress<S, P> {
    /// The state a checkpoint saves: `before` while an iteration is in progress, else `state`.
    pub fn checkpoint_state<'a>(slot: &'a Option<Self>, state: &'a S) -> &'a S {
        slot.as_ref().map_or(state, |i| &i.before)
    }

    /// Settles a tell of `before`'s iteration: the row; or more walks, kept in `slot` with the
    /// same `before`; or, if the outcomes were refused, `state` back to `before`.
    pub fn settle(
        before: Box<S>,
        told: Result<Told<P>>,
        state: &mut S,
        slot: &mut Option<Self>,
    ) -> Result<Option<CurveRow>> {
        match told {
            Ok(Told::Row(row)) => Ok(Some(*row)),
            Ok(Told::More(jobs, phase)) => {
                *slot = Some(InProgress {
                    before,
                    jobs,
                    phase,
                });
                Ok(None)
            }
            Err(e) => {
                *state = *before;
                Err(e)
            }
        }
    }
}

/// Runs `jobs` in SIMD lanes ([`run_episodes`]; in parallel with the `parallel` feature),
/// in job order: the outcomes of [`WalkJob::run`] of each.
pub fn run_walks(jobs: &[WalkJob]) -> Result<Vec<WalkOutcome>> {
    run_episodes(jobs.len(), |i| jobs[i].start())
        .into_iter()
        .collect()
}

/// One whole iteration of a batch learner, its walks on this process's threads.
pub fn iterate_batch<L: BatchLearner + ?Sized>(learner: &mut L) -> Result<CurveRow> {
    loop {
        let jobs = learner.ask_walks()?;
        let outcomes = run_walks(&jobs)?;
        if let Some(row) = learner.tell_walks(&outcomes)? {
            return Ok(row);
        }
    }
}

/// The walks of a check: `trials` fresh walks of θ on `seed`'s streams, each up to `limit_s`.
pub fn check_jobs(
    model: &ModelParams,
    theta: &Theta,
    seed: u64,
    trials: u32,
    limit_s: f64,
) -> Vec<WalkJob> {
    (0..trials as u64)
        .map(|stream| WalkJob {
            model: model.clone(),
            theta: *theta,
            seed,
            stream,
            limit_s,
            kind: WalkKind::Walk,
            push: None,
        })
        .collect()
}

/// The walks of `outcomes`, checked to be `expected` in number.
pub(crate) fn walks_of(outcomes: &[WalkOutcome], expected: usize) -> Result<Vec<Walk>> {
    if outcomes.len() != expected {
        return Err(invalid(
            "outcomes",
            format!("expected {expected} walk outcomes, got {}", outcomes.len()),
        ));
    }
    Ok(outcomes.iter().map(|o| *o.walk()).collect())
}
