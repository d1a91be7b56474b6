//! The episodic natural actor-critic (eNAC) of Peters & Schaal, "Natural Actor-Critic",
//! Neurocomputing 71 (2008), Table 2, with the paper's policy π_θ = N(μ(θ, ω), θ9·I)
//! (eq. 20) and its score function ψ.
//!
//! Each update runs a batch of episodes. Episode i gives Ψ_i = Σ_t ψ_t (θ1..θ8; θ9 is held)
//! and its return R_i = p_i·Σ_t (1 − c_t): eq. 21's cost with a survival bonus of 1 per
//! control step, so that falling is never cheaper than walking on, times the episode's
//! progress p_i ([`crate::evaluate::Walk::progress`]), so that standing still earns nothing
//! (choices). The critic is the
//! least-squares fit R_i ≈ Ψ_i·w + J over the batch; by the compatible-features theorem w is
//! the natural gradient F⁻¹∇J (Peters & Schaal, eq. 17). The actor steps
//! θ ← θ + η·w with η = √(2κ / wᵀF̂w), F̂ = mean Ψ_iΨ_iᵀ: a step of about κ in KL divergence
//! (a choice; Peters & Schaal use a fixed rate).

use super::batch::{
    check_jobs, iterate_batch, walks_of, BatchLearner, InProgress, Told, WalkJob, WalkKind,
};
use super::training_set::{passed_check, TrainingSet};
use super::{
    CheckOutcome, CurveRow, IterationRecord, Learner, Recommendation, WalkOutcome, CHECK_VARIANCE,
};
use crate::actor::Theta;
use crate::error::{check_positive, invalid, Error, Result};
use crate::evaluate::TEST_VARIANCE;
use crate::params::ModelParams;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The name `train --learner` takes.
pub const NAME: &str = "nac";
/// Format tag of a natural actor-critic checkpoint.
pub const CHECKPOINT_FORMAT: &str = "cpg-biped-nac-checkpoint";

/// Settings of the natural actor-critic; the defaults are this project's choices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NacParams {
    /// Episodes per update. 100: the critic fits nine unknowns (w and J), and with 20
    /// episodes its fit is mostly noise; from θ = 0, 4 of 10 seeds walked 30 s on average
    /// with 20, 7 with 50, 8 with 100 and 7 with 200 (docs/learners.md).
    pub batch: u32,
    /// Length limit of an episode, s (at most 10).
    pub episode_s: f64,
    /// θ9 while learning (held). Wide exploration is what lets it leave θ ≈ 0: from zero,
    /// 0.05 still falls at 0.33 s after 2,000 episodes (docs/learners.md).
    pub variance: f64,
    /// κ, the KL divergence of one update between the episodes' distributions (a whole
    /// episode's, so much larger than a per-step bound).
    pub kl_step: f64,
    /// θ9 the recommended θ is meant to be tested with.
    pub test_variance: f64,
    /// Walks of the check, on fresh seeds, at `check_variance`; it passes when all walk
    /// `check_s` at the least walking speed.
    pub check_trials: u32,
    /// Length of a check walk, s; each `episode_s` of it counts as an episode (as CMA-ES's).
    pub check_s: f64,
    /// θ9 of the check's walks ([`CHECK_VARIANCE`], as CMA-ES's).
    pub check_variance: f64,
    /// The check runs after updates whose batch walked at least this share of `episode_s`
    /// on average (0–1]. 0.4: under θ9 = 0.5 a batch rarely walks whole (from θ = 0, the
    /// batch mean walk of runs whose θ walks 100 s at θ9 = 0.05 is 4.9–8.4 s of 10;
    /// docs/learners.md).
    pub check_from_walk_share: f64,
}

impl Default for NacParams {
    fn default() -> Self {
        Self {
            batch: 100,
            episode_s: 10.0,
            variance: 0.5,
            kl_step: 20.0,
            test_variance: TEST_VARIANCE,
            check_trials: 4,
            check_s: 100.0,
            check_variance: CHECK_VARIANCE,
            check_from_walk_share: 0.4,
        }
    }
}

impl NacParams {
    pub fn validate(&self) -> Result<()> {
        if self.batch < 10 {
            return Err(invalid(
                "nac.batch",
                "must be at least 10 (more episodes than θ1..θ8 and J)",
            ));
        }
        if self.batch as usize > super::MAX_BATCH_WALKS {
            return Err(invalid(
                "nac.batch",
                format!("must be at most {}", super::MAX_BATCH_WALKS),
            ));
        }
        check_positive("nac.episode_s", self.episode_s)?;
        if self.episode_s > 10.0 {
            return Err(invalid("nac.episode_s", "must be at most 10 s"));
        }
        check_positive("nac.variance", self.variance)?;
        check_positive("nac.kl_step", self.kl_step)?;
        crate::error::check_non_negative("nac.test_variance", self.test_variance)?;
        if self.check_trials == 0 {
            return Err(invalid("nac.check_trials", "must be at least 1"));
        }
        check_positive("nac.check_s", self.check_s)?;
        check_positive("nac.check_variance", self.check_variance)?;
        check_positive("nac.check_from_walk_share", self.check_from_walk_share)?;
        if self.check_from_walk_share > 1.0 {
            return Err(invalid("nac.check_from_walk_share", "must be at most 1"));
        }
        Ok(())
    }
}

/// The eNAC critic: the least-squares solution of Ψ_i·w + J = R_i over a batch, returned as
/// (w, J). `None` if the batch does not determine it.
pub fn episodic_natural_gradient(
    score_sums: &[DVector<f64>],
    returns: &[f64],
) -> Option<(DVector<f64>, f64)> {
    let n = score_sums.first()?.len();
    let rows = score_sums.len();
    if rows != returns.len() || rows <= n {
        return None;
    }
    let phi = DMatrix::from_fn(
        rows,
        n + 1,
        |i, j| {
            if j < n {
                score_sums[i][j]
            } else {
                1.0
            }
        },
    );
    let r = DVector::from_column_slice(returns);
    // Normal equations (ΦᵀΦ)x = ΦᵀR, with a tiny ridge for a batch of collinear Ψ.
    let mut a = phi.transpose() * &phi;
    let ridge = 1e-10 * a.trace() / (n + 1) as f64;
    for i in 0..n {
        a[(i, i)] += ridge;
    }
    let x = a.cholesky()?.solve(&(phi.transpose() * r));
    x.iter()
        .all(|v| v.is_finite())
        .then(|| (x.rows(0, n).into_owned(), x[n]))
}

/// The learner's state between updates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NacState {
    pub theta: Theta,
    pub updates: u64,
    pub episodes: u64,
    pub simulated_s: f64,
    pub rng: ChaCha8Rng,
    /// θ1..θ8 at the last passed check, once one has passed.
    pub passed: Option<[f64; 8]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct NacCheckpoint {
    format: String,
    model: ModelParams,
    params: NacParams,
    state: NacState,
    /// The training set, if any (`train --terrains`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    terrains: Option<TrainingSet>,
}

/// What an update in progress needs to take its walks' outcomes.
#[derive(Debug, Clone)]
enum Phase {
    /// Its batch of episodes is out.
    Batch { check_seed: u64 },
    /// The check of its new θ is out.
    Checking { row: Box<IterationRecord> },
}

/// The episodic natural actor-critic as a learner of θ.
#[derive(Debug, Clone)]
pub struct NaturalActorCritic {
    model: ModelParams,
    params: NacParams,
    state: NacState,
    update: Option<InProgress<NacState, Phase>>,
    /// Walks draw their terrain or push from this set, if any.
    terrains: Option<TrainingSet>,
}

impl NaturalActorCritic {
    pub fn new(model: ModelParams, params: NacParams, start: &Theta, seed: u64) -> Result<Self> {
        params.validate()?;
        model.validate()?;
        start.validate("theta")?;
        Ok(Self {
            state: NacState {
                theta: Theta::new(start.0[..8].try_into().expect("eight"), params.variance),
                updates: 0,
                episodes: 0,
                simulated_s: 0.0,
                rng: ChaCha8Rng::seed_from_u64(seed),
                passed: None,
            },
            model,
            params,
            update: None,
            terrains: None,
        })
    }

    /// Learning over `set`: each episode walks a condition drawn from it, the check every one.
    pub fn with_training_set(mut self, set: TrainingSet) -> Result<Self> {
        set.validate("terrains")?;
        self.terrains = Some(set);
        Ok(self)
    }

    pub fn from_checkpoint_json(text: &str) -> Result<Self> {
        let c: NacCheckpoint = serde_json::from_str(text).map_err(|e| {
            Error::InvalidState(format!("not a natural actor-critic checkpoint: {e}"))
        })?;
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
        c.state.theta.validate("checkpoint.theta")?;
        Ok(Self {
            model: c.model,
            params: c.params,
            state: c.state,
            update: None,
            terrains: c.terrains,
        })
    }

    pub fn state(&self) -> &NacState {
        &self.state
    }

    /// The batch's episodes: Ψ_i and R_i, the critic's fit, the actor's natural step; then
    /// the check of the new θ is asked for if the batch walked `check_from_walk_share` of
    /// its episodes on average, or the update's row returned.
    fn tell_batch(&mut self, check_seed: u64, outcomes: &[WalkOutcome]) -> Result<Told<Phase>> {
        let batch: Vec<_> = outcomes
            .iter()
            .filter_map(|o| match o {
                WalkOutcome::ScoredEpisode(e) => Some(e),
                WalkOutcome::Walk(_) => None,
            })
            .collect();
        if batch.len() != self.params.batch as usize || outcomes.len() != batch.len() {
            return Err(invalid(
                "outcomes",
                format!("expected {} scored episodes", self.params.batch),
            ));
        }
        let walked: f64 = batch.iter().map(|e| e.walk.walk_time_s).sum();
        self.state.episodes += batch.len() as u64;
        self.state.simulated_s += walked;
        let scores: Vec<DVector<f64>> = batch
            .iter()
            .map(|e| DVector::from_column_slice(&e.score_sum))
            .collect();
        let returns: Vec<f64> = batch.iter().map(|e| e.reward * e.walk.progress()).collect();
        let batch_theta = self.state.theta;
        let mut step_size = 0.0;
        if let Some((w, _)) = episodic_natural_gradient(&scores, &returns) {
            // wᵀF̂w with F̂ = mean Ψ_iΨ_iᵀ.
            let fisher_norm =
                scores.iter().map(|s| s.dot(&w).powi(2)).sum::<f64>() / scores.len() as f64;
            if fisher_norm > 0.0 && fisher_norm.is_finite() {
                let eta = (2.0 * self.params.kl_step / fisher_norm).sqrt();
                for i in 0..8 {
                    self.state.theta.0[i] += eta * w[i];
                }
                step_size = eta * w.norm();
            }
        }
        self.state.updates += 1;
        let row = IterationRecord {
            iteration: self.state.updates,
            episode: self.state.episodes,
            simulated_s: self.state.simulated_s,
            mean_walk_s: walked / batch.len() as f64,
            best_walk_s: batch.iter().map(|e| e.walk.walk_time_s).fold(0.0, f64::max),
            step_size,
            check: None,
            check_mean_walk_s: None,
            best_theta: Some(Theta::new(
                batch_theta.0[..8].try_into().expect("eight"),
                self.params.test_variance,
            )),
            theta: self.recommended()?.theta,
        };
        let p = &self.params;
        if row.mean_walk_s < p.check_from_walk_share * p.episode_s {
            return Ok(Told::Row(Box::new(CurveRow::Iteration(row))));
        }
        let theta = Theta::new(
            self.state.theta.0[..8].try_into().expect("eight"),
            p.check_variance,
        );
        let mut jobs = check_jobs(&self.model, &theta, check_seed, p.check_trials, p.check_s);
        if let Some(set) = &self.terrains {
            jobs = set.check_jobs(jobs);
        }
        let row = Box::new(row);
        Ok(Told::More(jobs, Phase::Checking { row }))
    }

    /// The check's walks: the update's row.
    fn tell_check(
        &mut self,
        expected: usize,
        mut row: IterationRecord,
        outcomes: &[WalkOutcome],
    ) -> Result<CurveRow> {
        let outcome = CheckOutcome::of(
            &walks_of(outcomes, expected)?,
            self.params.episode_s,
            |_, w| w.walked(),
        );
        self.state.episodes += outcome.episodes;
        self.state.simulated_s += outcome.simulated_s;
        if outcome.passed() {
            self.state.passed = Some(self.state.theta.0[..8].try_into().expect("eight"));
        }
        row.episode = self.state.episodes;
        row.simulated_s = self.state.simulated_s;
        row.check = Some([outcome.successes, outcome.trials]);
        row.check_mean_walk_s = Some(outcome.mean_walk_s());
        row.theta = self.recommended()?.theta;
        Ok(CurveRow::Iteration(row))
    }
}

impl BatchLearner for NaturalActorCritic {
    /// A new update's batch (episode i on stream i of the update's seed, all under the
    /// current θ), or the walks of the update in progress.
    fn ask_walks(&mut self) -> Result<Vec<WalkJob>> {
        if let Some(update) = &self.update {
            return Ok(update.jobs.clone());
        }
        let before = Box::new(self.state.clone());
        let seed: u64 = self.state.rng.next_u64();
        let check_seed: u64 = self.state.rng.next_u64();
        let mut jobs: Vec<WalkJob> = (0..self.params.batch as u64)
            .map(|stream| WalkJob {
                model: self.model.clone(),
                theta: self.state.theta,
                seed,
                stream,
                limit_s: self.params.episode_s,
                kind: WalkKind::ScoredEpisode,
                push: None,
            })
            .collect();
        if let Some(set) = &self.terrains {
            for job in &mut jobs {
                set.apply(set.draw(seed, job.stream), job);
            }
        }
        self.update = Some(InProgress {
            before,
            jobs: jobs.clone(),
            phase: Phase::Batch { check_seed },
        });
        Ok(jobs)
    }

    fn tell_walks(&mut self, outcomes: &[WalkOutcome]) -> Result<Option<CurveRow>> {
        let InProgress {
            before,
            jobs,
            phase,
        } = self
            .update
            .take()
            .ok_or_else(|| invalid("outcomes", "no walks were asked for"))?;
        let told = match phase {
            Phase::Batch { check_seed } => self.tell_batch(check_seed, outcomes),
            Phase::Checking { row } => self
                .tell_check(jobs.len(), *row, outcomes)
                .map(|row| Told::Row(Box::new(row))),
        };
        // Walks of the wrong number or kind: the learner is as before the update.
        InProgress::settle(before, told, &mut self.state, &mut self.update)
    }
}

impl Learner for NaturalActorCritic {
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
        self.params.batch as u64
    }
    fn simulated_s(&self) -> f64 {
        self.state.simulated_s
    }

    /// One update: a batch of episodes, the critic's fit, the actor's natural step; then,
    /// if the batch walked long enough on average, the check.
    fn iterate(&mut self) -> Result<CurveRow> {
        iterate_batch(self)
    }

    /// θ at its passed check, else the current θ.
    fn recommended(&self) -> Result<Recommendation> {
        let (weights, selected_by) = match self.state.passed {
            Some(w) => (
                w,
                format!(
                    "θ that {}",
                    passed_check(
                        self.terrains.as_ref(),
                        self.params.check_s,
                        self.params.check_trials
                    )
                ),
            ),
            None => (
                self.state.theta.0[..8].try_into().expect("eight"),
                "the actor's θ (no check passed yet)".to_string(),
            ),
        };
        Ok(Recommendation {
            theta: Theta::new(weights, self.params.test_variance),
            model: self.model.clone(),
            selected_by,
        })
    }

    fn finished(&self) -> bool {
        self.state.passed.is_some()
    }

    fn checkpoint_json(&self) -> String {
        serde_json::to_string_pretty(&NacCheckpoint {
            format: CHECKPOINT_FORMAT.into(),
            model: self.model.clone(),
            params: self.params,
            state: InProgress::checkpoint_state(&self.update, &self.state).clone(),
            terrains: self.terrains.clone(),
        })
        .expect("checkpoints serialise")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, StandardNormal};

    /// A one-step linear-Gaussian problem: context x ~ N(0, diag(s²)), action
    /// u ~ N(θ·x, σ²), return R = −(u − k·x)². Then J(θ) = −(θ − k)ᵀΣ(θ − k) − σ²,
    /// ∇J = −2Σ(θ − k), F = Σ/σ², so F⁻¹∇J = −2σ²(θ − k) in closed form.
    #[test]
    fn the_step_is_the_inverse_fisher_times_the_gradient() {
        let scales = [1.0, 0.5, 2.0];
        let theta = [0.3, -0.2, 0.1];
        let k = [1.0, 0.4, -0.5];
        let sigma = 0.5;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
        let (mut scores, mut returns) = (Vec::new(), Vec::new());
        for _ in 0..200_000 {
            let x: Vec<f64> = scales.iter().map(|s| s * normal()).collect();
            let mean: f64 = (0..3).map(|i| theta[i] * x[i]).sum();
            let u = mean + sigma * normal();
            let target: f64 = (0..3).map(|i| k[i] * x[i]).sum();
            // ψ = (u − θ·x)·x/σ².
            scores.push(DVector::from_fn(3, |i, _| {
                (u - mean) * x[i] / (sigma * sigma)
            }));
            returns.push(-(u - target).powi(2));
        }
        let (w, j) = episodic_natural_gradient(&scores, &returns).unwrap();
        for i in 0..3 {
            let exact = -2.0 * sigma * sigma * (theta[i] - k[i]);
            assert!(
                (w[i] - exact).abs() < 0.02 * exact.abs().max(0.1),
                "w[{i}] = {} against F⁻¹∇J = {exact}",
                w[i]
            );
        }
        // J = −Σ s_i²(θ_i − k_i)² − σ².
        let exact_j: f64 = -(0..3)
            .map(|i| (scales[i] * (theta[i] - k[i])).powi(2))
            .sum::<f64>()
            - sigma * sigma;
        assert!(
            (j - exact_j).abs() < 0.02 * exact_j.abs(),
            "J {j} vs {exact_j}"
        );
    }

    /// A batch of `n` made-up episodes that each walk `walk_s` at 0.5 m/s.
    fn episodes(n: usize, walk_s: f64) -> Vec<WalkOutcome> {
        (0..n)
            .map(|i| {
                WalkOutcome::ScoredEpisode(super::super::batch::ScoredEpisode {
                    walk: crate::evaluate::Walk {
                        walk_time_s: walk_s,
                        fell: true,
                        distance_m: 0.5 * walk_s,
                        joint_work_j: 0.0,
                        min_hip_height_m: 0.8,
                        touchdowns: 0,
                        bounces: 0,
                    },
                    score_sum: std::array::from_fn(|j| ((i * 7 + j * 3) % 11) as f64 - 5.0),
                    reward: (i % 5) as f64,
                })
            })
            .collect()
    }

    /// The check follows a batch whose mean walk reaches `check_from_walk_share` of an
    /// episode, not one below it, and walks at `check_variance`.
    #[test]
    fn the_check_follows_a_batch_that_walked_long_enough_on_average() {
        let params = NacParams {
            batch: 10,
            episode_s: 1.0,
            ..NacParams::default()
        };
        let start = crate::actor::ThetaPreset::Ht.theta(0.0);
        let mut nac = NaturalActorCritic::new(ModelParams::default(), params, &start, 1).unwrap();
        nac.ask_walks().unwrap();
        let row = nac.tell_walks(&episodes(10, 0.39)).unwrap();
        assert!(
            row.is_some(),
            "a batch walking 0.39 of its episodes was checked"
        );
        nac.ask_walks().unwrap();
        assert!(nac.tell_walks(&episodes(10, 0.41)).unwrap().is_none());
        let check = nac.ask_walks().unwrap();
        assert_eq!(check.len(), params.check_trials as usize);
        for job in &check {
            assert_eq!(job.kind, WalkKind::Walk);
            assert_eq!(job.limit_s, params.check_s);
            assert_eq!(job.theta.0[8], params.check_variance);
            assert_eq!(job.theta.0[..8], nac.state().theta.0[..8]);
        }
    }

    #[test]
    fn too_small_a_batch_determines_nothing() {
        let scores = vec![DVector::from_element(3, 1.0); 3];
        assert!(episodic_natural_gradient(&scores, &[1.0, 2.0, 3.0]).is_none());
        assert!(episodic_natural_gradient(&[], &[]).is_none());
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        for (bad, name) in [
            (
                NacParams {
                    batch: 5,
                    ..NacParams::default()
                },
                "nac.batch",
            ),
            (
                NacParams {
                    kl_step: 0.0,
                    ..NacParams::default()
                },
                "nac.kl_step",
            ),
            (
                NacParams {
                    episode_s: 11.0,
                    ..NacParams::default()
                },
                "nac.episode_s",
            ),
            (
                NacParams {
                    check_from_walk_share: 1.5,
                    ..NacParams::default()
                },
                "nac.check_from_walk_share",
            ),
            (
                NacParams {
                    check_variance: 0.0,
                    ..NacParams::default()
                },
                "nac.check_variance",
            ),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
    }
}
