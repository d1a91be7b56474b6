//! Learners of the feedback weights θ, behind one interface, [`Learner`]:
//!
//! - [`actor_critic`]: the paper's CPG-actor-critic (eqs. 10–17) and its presets, the
//!   reproduction;
//! - [`cma_es`]: CMA-ES (Hansen 2016) over θ1..θ8, each candidate scored by short walks
//!   (optionally over the CPG's own constants too);
//! - [`natural_ac`]: the episodic natural actor-critic of Peters & Schaal (2008) with the
//!   paper's policy (eq. 20) and score function ψ.
//!
//! Every learner runs episodes (one walk of at most its episode length from the perturbed
//! posture), counts them and the simulated seconds, saves its whole state as JSON and resumes
//! from it bit-identically, and names the θ it recommends with the variance θ9 it is meant to
//! be tested with. Learners that evaluate several walks at once run them in parallel (rayon,
//! with the `parallel` feature); every walk draws from its own ChaCha8 stream, so results do
//! not depend on the thread count.

pub mod actor_critic;
pub mod batch;
pub mod choice;
pub mod cma_es;
pub mod natural_ac;
pub mod training_set;

pub use actor_critic::*;
pub use batch::{iterate_batch, BatchLearner, WalkJob, WalkOutcome};
pub use choice::{batch_from_checkpoint_json, from_checkpoint_json, LearnerChoice};

use crate::actor::Theta;
use crate::error::Result;
use crate::evaluate::Walk;
use crate::params::ModelParams;
use serde::{Deserialize, Serialize};

/// The θ a learner recommends for testing, in the model it is meant for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recommendation {
    /// θ1..θ8 and, as θ9, the variance to test with.
    pub theta: Theta,
    /// The model the θ is for: the training model, or with a CPG search its found constants.
    pub model: ModelParams,
    /// How the θ was chosen, for people.
    pub selected_by: String,
}

/// One iteration of a learner that works in batches of episodes (a CMA-ES generation, a
/// natural-gradient update).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// 1-based iteration number.
    pub iteration: u64,
    /// Episodes run by the end of this iteration, counted over the whole run.
    pub episode: u64,
    /// Simulated seconds walked by the end of this iteration, over the whole run.
    pub simulated_s: f64,
    /// Mean walking time of this iteration's learning episodes, s.
    pub mean_walk_s: f64,
    /// The best walking time of the iteration: the best candidate's mean (CMA-ES) or the
    /// longest episode (natural actor-critic), s.
    pub best_walk_s: f64,
    /// σ (CMA-ES) or the natural-gradient step's length in θ (natural actor-critic).
    pub step_size: f64,
    /// The learner's own check of its recommended θ in this iteration: successes of trials.
    pub check: Option<[u32; 2]>,
    /// Mean walking time of that check's walks, s (up to the check's length).
    pub check_mean_walk_s: Option<f64>,
    /// θ of the iteration's best walker (CMA-ES: its best candidate; natural actor-critic:
    /// the batch's θ), with the test variance as θ9; `None` in a curve written before it was
    /// recorded.
    pub best_theta: Option<Theta>,
    /// The recommended θ after this iteration (θ9: the test variance).
    pub theta: Theta,
}

/// What one call of [`Learner::iterate`] adds to the learning curve.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveRow {
    /// One episode of the paper's actor-critic.
    Episode(EpisodeRecord),
    /// One batch of episodes.
    Iteration(IterationRecord),
}

/// A learner of θ.
pub trait Learner: Send {
    /// The learner's name as `train --learner` spells it.
    fn name(&self) -> &'static str;
    /// The model it trains in.
    fn model(&self) -> &ModelParams;
    /// Episodes run so far.
    fn episodes(&self) -> u64;
    /// The fewest episodes one iteration runs (its walks before any check): a run's budget
    /// is spent in whole iterations.
    fn episodes_per_iteration(&self) -> u64;
    /// Simulated seconds walked so far.
    fn simulated_s(&self) -> f64;
    /// Runs the next iteration (one episode, or one batch of episodes).
    fn iterate(&mut self) -> Result<CurveRow>;
    /// The θ it recommends now; an error if that θ's model is invalid (CMA-ES's CPG search
    /// can scale a constant out of range).
    fn recommended(&self) -> Result<Recommendation>;
    /// True once the recommended θ has passed the learner's own check: the run is done.
    fn finished(&self) -> bool;
    /// The whole state as JSON; [`from_checkpoint_json`] continues it bit-identically.
    fn checkpoint_json(&self) -> String;
    /// Re-training (Fig. 8): forget the critic. An error for learners without one.
    fn reset_critic(&mut self) -> Result<()> {
        Err(crate::error::invalid(
            "reset_critic",
            format!("the {} learner has no critic to reset", self.name()),
        ))
    }
}

/// θ9 of the checks' walks of CMA-ES and the natural actor-critic: five times the test's,
/// so that a θ that passes walks on for long at the test variance (docs/learners.md).
pub const CHECK_VARIANCE: f64 = 0.05;

/// θ9 of a start θ given as its 8 weights: the paper's actor-critic starts its policy
/// variance there (raised to its floor); CMA-ES and the natural actor-critic hold their own.
pub const START_VARIANCE: f64 = 0.02;

/// The most walks a batch learner's iteration may ask for (CMA-ES's population, the natural
/// actor-critic's batch): far above any useful setting, below what would exhaust memory.
pub const MAX_BATCH_WALKS: usize = 10_000;

/// What a learner's check of its θ found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOutcome {
    /// Walks that walked the whole check at the least walking speed.
    pub successes: u32,
    pub trials: u32,
    /// Episodes of `episode_s` the walks started: ⌈walk time / episode_s⌉ each, at least 1
    /// (a 100 s check walk is ten episodes of 10 s, one continuing the other).
    pub episodes: u64,
    /// Seconds walked.
    pub simulated_s: f64,
}

impl CheckOutcome {
    pub fn passed(&self) -> bool {
        self.successes == self.trials
    }

    /// The outcome of a check's walks, counted in episodes of `episode_s`; walk `i`
    /// succeeds when `succeeded(i, walk)` (e.g. [`Walk::walked`]).
    pub fn of(walks: &[Walk], episode_s: f64, succeeded: impl Fn(usize, &Walk) -> bool) -> Self {
        CheckOutcome {
            successes: walks
                .iter()
                .enumerate()
                .filter(|(i, w)| succeeded(*i, w))
                .count() as u32,
            trials: walks.len() as u32,
            episodes: walks
                .iter()
                .map(|w| ((w.walk_time_s / episode_s).ceil() as u64).max(1))
                .sum(),
            simulated_s: walks.iter().map(|w| w.walk_time_s).sum(),
        }
    }

    /// This check's walks and then `more`'s, as one check.
    pub fn and(&self, more: &CheckOutcome) -> CheckOutcome {
        CheckOutcome {
            successes: self.successes + more.successes,
            trials: self.trials + more.trials,
            episodes: self.episodes + more.episodes,
            simulated_s: self.simulated_s + more.simulated_s,
        }
    }

    /// Mean walking time of the check's walks, s.
    pub fn mean_walk_s(&self) -> f64 {
        self.simulated_s / self.trials as f64
    }
}

/// A run's budget: `episodes` more episodes of a learner, spent in whole iterations (the run
/// stops at the end of the iteration that reaches it, so by less than one iteration's
/// episodes past it), or until the learner has finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    until: u64,
}

impl Budget {
    /// `episodes` more episodes of `learner`: at least one, and at least one iteration's
    /// ([`Learner::episodes_per_iteration`]). The error is the reason, for the front-end to
    /// name its argument.
    pub fn new(learner: &dyn Learner, episodes: u64) -> std::result::Result<Self, String> {
        let iteration = learner.episodes_per_iteration();
        if episodes == 0 {
            return Err("must be at least 1".into());
        }
        if episodes < iteration {
            return Err(format!(
                "{episodes} is fewer than the {iteration} episodes of one {} iteration, and a run stops only between iterations",
                learner.name()
            ));
        }
        Ok(Budget {
            until: learner.episodes().saturating_add(episodes),
        })
    }

    /// True while the run goes on: the budget is not spent and the learner has not finished.
    pub fn goes_on(&self, learner: &dyn Learner) -> bool {
        learner.episodes() < self.until && !learner.finished()
    }
}

/// The learner users get by default where they choose none (the page's "Learn to walk").
pub const RECOMMENDED_LEARNER: &str = cma_es::NAME;

/// Every learner name `train --learner` takes: the new learners, then the actor-critic's
/// presets.
pub fn learner_names() -> String {
    learner_list().join(", ")
}

/// Every name [`LearnerChoice::by_name`] takes: CMA-ES, the natural actor-critic, then the
/// paper's actor-critic's presets.
pub fn learner_list() -> Vec<&'static str> {
    let mut names = vec![cma_es::NAME, natural_ac::NAME];
    names.extend(LearnerPreset::ALL.map(LearnerPreset::name));
    names
}

impl Learner for ActorCritic {
    fn name(&self) -> &'static str {
        "actor-critic"
    }
    fn model(&self) -> &ModelParams {
        ActorCritic::model(self)
    }
    fn episodes(&self) -> u64 {
        self.state().episodes
    }
    fn episodes_per_iteration(&self) -> u64 {
        1
    }
    fn simulated_s(&self) -> f64 {
        self.state().simulated_s
    }
    fn iterate(&mut self) -> Result<CurveRow> {
        self.run_episode().map(CurveRow::Episode)
    }
    /// The last θ, with the calibrated test variance (the CLI's best.json picks a window).
    fn recommended(&self) -> Result<Recommendation> {
        Ok(Recommendation {
            theta: Theta::new(
                self.theta().0[..8].try_into().expect("eight weights"),
                crate::evaluate::TEST_VARIANCE,
            ),
            model: ActorCritic::model(self).clone(),
            selected_by: "the actor's last θ".into(),
        })
    }
    fn finished(&self) -> bool {
        false
    }
    fn checkpoint_json(&self) -> String {
        Checkpoint::of(self).to_json()
    }
    fn reset_critic(&mut self) -> Result<()> {
        ActorCritic::reset_critic(self);
        Ok(())
    }
}
