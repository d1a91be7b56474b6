//! The paper's CPG-actor-critic (docs/model.md §10; the paper's eqs. 10–17).
//!
//! Policy π_θ(u|s) = N(μ(θ, ω), θ9·I) (eq. 20). Critic Q^r(s, u) = r·ψ(s, u) (eq. 13)
//! trained by TD(λ) with the average-cost estimate α (eqs. 14, 15); actor
//! θ ← θ − β·Q^r·ψ (eq. 17). Within one episode only the actor or only the critic learns,
//! alternating episode by episode. Episodes last at most `episode_s` and end at a fall.

use crate::actor::{score_function, Theta, THETA_DIM};
use crate::error::{check_non_negative, check_positive, invalid, Error, Result};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation, StepOutcome};
use nalgebra::{SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// ψ, r and Z live in the span of the nine policy parameters.
pub type ParamVector = SVector<f64, THETA_DIM>;
/// A 9×9 matrix over the score features (the LSTD critic's A).
pub type ParamMatrix = SMatrix<f64, THETA_DIM, THETA_DIM>;

/// Number of state features φ(s) of the `value_baseline` ablation.
pub const VALUE_FEATURES: usize = 12;

/// φ(s), w and Z_φ of the `value_baseline` ablation.
pub type ValueVector = SVector<f64, VALUE_FEATURES>;

/// Hyper-parameters of the learner. The paper gives none of them; these defaults are
/// choices (see docs/results.md for why).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LearnerParams {
    /// γ, the critic's step size (eq. 14).
    pub critic_rate: f64,
    /// β, the actor's step size (eq. 17).
    pub actor_rate: f64,
    /// λ of the eligibility trace Z ← λZ + ψ.
    pub trace_decay: f64,
    /// Divide γ by (1 + Z·Z) (normalised TD, bounded steps; a choice). ψ9 scales as
    /// 1/θ9, so without it a fixed γ either diverges or barely learns θ1..θ8.
    pub normalize_critic: bool,
    /// Step size of the average-cost estimate α ← α + κ(c − α).
    pub average_cost_rate: f64,
    /// θ9 is kept at or above this floor while learning.
    pub variance_floor: f64,
    /// Each actor update changes θ1..θ8 by at most this much (guards against the rare
    /// huge Q^r·ψ of a fall; a choice).
    pub max_actor_step: f64,
    /// Each actor update changes θ9 by at most this fraction of θ9. ψ9 scales as 1/θ9,
    /// so absolute steps either explode at small variance or stall at large (a choice).
    pub max_variance_step: f64,
    /// θ9 is kept at or below this ceiling while learning (a choice).
    pub variance_ceiling: f64,
    /// Episode length limit, s (the paper: 5 s = 500 control steps).
    pub episode_s: f64,
    /// Randomise the initial leg angles at every episode start.
    pub perturb: bool,
    /// Whether the first episode updates the critic (then the actor, then the critic, ...).
    pub critic_first: bool,
    /// The first this many episodes of a run update only the critic, so that the actor
    /// starts from a critic that has seen the policy (a choice; 0 = alternate from the
    /// start). Counted from the run's first episode, so re-training does not repeat it.
    pub critic_warmup_episodes: u64,
    /// Ablation, not the paper: the actor steps along the critic weights, θ ← θ − β·r
    /// (the natural gradient for the compatible critic; Kakade 2002, Peters & Schaal
    /// 2008) instead of eq. 17's θ ← θ − β·Q^r·ψ. Same bounds and θ9 range.
    pub natural_gradient: bool,
    /// Actor-rate schedule: episode n (0-based, counted over the whole run) uses
    /// β/(1 + n/N) with N this value; 0 keeps β constant (a choice).
    pub actor_rate_decay_episodes: u64,
    /// Ablation, not the paper: the critic also learns a state value w·φ(s) on
    /// [`VALUE_FEATURES`] simple state features (hip height and velocity, leg angles,
    /// contacts), Q(s, u) = r·ψ + w·φ (Konda's critic may span more than ψ). TD uses the
    /// whole Q; the actor still uses only Q^r = r·ψ. Its own normalised step γ/(1 + Z_φ·Z_φ).
    pub value_baseline: bool,
    /// Ablation, not the paper: a one-off cost K added to the transition that ends in a
    /// fall (learnt by the critic and α like any cost; the recorded eq. 21 cost per step
    /// leaves it out). 0 = eq. 21 as printed. With restarts from the standing posture the
    /// printed cost is cheapest at the start, so without K falling at once can cost less
    /// per step than stumbling longer (docs/ablations.md §5.4).
    pub fall_penalty: f64,
    /// Ablation, not the paper's update: the same linear critic Q^r = r·ψ, but r is the
    /// least-squares TD(λ) fixed point (LSTD; Bradtke & Barto 1996, Boyan 2002) of the
    /// critic episodes so far, r = A⁻¹b with A = Σ z(ψ_t − ψ_{t+1})ᵀ, b = Σ z(c − α),
    /// z ← λz + ψ, solved after each critic episode, instead of eq. 14's stochastic steps.
    /// `critic_rate` and `normalize_critic` are then unused.
    pub lstd_critic: bool,
    /// With `lstd_critic`: A and b are multiplied by this before each critic episode
    /// (forgetting old θ; 0.999 ≈ a memory of 1,000 critic episodes).
    pub lstd_forgetting: f64,
    /// Iterate averaging (Polyak & Juditsky 1992), not in the paper: r still follows eq. 14
    /// step by step, but after each critic episode r̄ ← r̄ + (r − r̄)/min(k, M), k the critic
    /// episodes since the critic started, M this value, and the actor uses Q = r̄·ψ in eq. 17.
    /// 0 = the actor uses r itself (the paper). TD's last r scatters around its fixed point;
    /// r̄ is close to it (docs/ablations.md §5.8).
    pub critic_averaging_episodes: u64,
}

impl Default for LearnerParams {
    fn default() -> Self {
        Self {
            critic_rate: 0.05,
            normalize_critic: true,
            actor_rate: 1e-5,
            trace_decay: 0.9,
            average_cost_rate: 1e-3,
            variance_floor: 1e-3,
            max_actor_step: 0.01,
            max_variance_step: 0.001,
            variance_ceiling: 0.1,
            episode_s: 5.0,
            perturb: true,
            critic_first: true,
            critic_warmup_episodes: 0,
            natural_gradient: false,
            actor_rate_decay_episodes: 0,
            value_baseline: false,
            fall_penalty: 0.0,
            lstd_critic: false,
            lstd_forgetting: 0.999,
            critic_averaging_episodes: 0,
        }
    }
}

impl LearnerParams {
    pub fn validate(&self) -> Result<()> {
        check_non_negative("learner.critic_rate", self.critic_rate)?;
        check_non_negative("learner.actor_rate", self.actor_rate)?;
        check_non_negative("learner.trace_decay", self.trace_decay)?;
        if self.trace_decay > 1.0 {
            return Err(invalid("learner.trace_decay", "must lie in [0, 1]"));
        }
        check_non_negative("learner.average_cost_rate", self.average_cost_rate)?;
        if self.average_cost_rate > 1.0 {
            return Err(invalid("learner.average_cost_rate", "must lie in [0, 1]"));
        }
        check_positive("learner.variance_floor", self.variance_floor)?;
        check_positive("learner.max_actor_step", self.max_actor_step)?;
        check_positive("learner.max_variance_step", self.max_variance_step)?;
        check_positive("learner.variance_ceiling", self.variance_ceiling)?;
        if self.variance_ceiling < self.variance_floor {
            return Err(invalid(
                "learner.variance_ceiling",
                "must be at least learner.variance_floor",
            ));
        }
        if self.variance_ceiling > crate::actor::MAX_POLICY_VARIANCE {
            return Err(invalid(
                "learner.variance_ceiling",
                format!(
                    "must be at most θ9's bound {}",
                    crate::actor::MAX_POLICY_VARIANCE
                ),
            ));
        }
        check_positive("learner.episode_s", self.episode_s)?;
        check_non_negative("learner.fall_penalty", self.fall_penalty)?;
        check_positive("learner.lstd_forgetting", self.lstd_forgetting)?;
        if self.lstd_forgetting > 1.0 {
            return Err(invalid("learner.lstd_forgetting", "must lie in (0, 1]"));
        }
        if self.lstd_critic && self.critic_averaging_episodes > 0 {
            return Err(invalid(
                "learner.critic_averaging_episodes",
                "cannot be combined with learner.lstd_critic",
            ));
        }
        if self.lstd_critic && self.value_baseline {
            return Err(invalid(
                "learner.lstd_critic",
                "cannot be combined with learner.value_baseline",
            ));
        }
        Ok(())
    }
}

/// Named hyper-parameter sets, as `train --learner` and the page spell them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LearnerPreset {
    /// [`LearnerParams::default()`]: docs/model.md §10 with this project's defaults.
    Default,
    /// docs/ablations.md §5.9's "W", the learner that re-trained our walkers from θ ≈ 0 to
    /// 1000 s (docs/ablations.md §5.9–5.10): eq. 14's critic with λ = 0.99 and γ = 0.01, the actor reading
    /// its r averaged over 4,000 critic episodes (docs/ablations.md §5.8), β = 3e-5, θ9 held at 0.1, and
    /// 4,000 critic-only episodes first.
    AveragedTd,
    /// docs/ablations.md §5.12: docs/model.md §10's learner as it is (eq. 14's TD critic read
    /// directly by the actor), with λ = 0.99, a slow critic rate γ = 0.002, β = 3e-5, θ9 held
    /// at 0.1 (its floor raised to the default ceiling) and 1,000 critic-only episodes first.
    SlowTd,
    /// docs/ablations.md §5.12's Fig. 8 re-training of slow-td's runs: [`LearnerPreset::SlowTd`]
    /// with 4,000 critic-only episodes first, so the fresh critic learns the start's θ before
    /// the actor moves it.
    SlowTdRetrain,
}

impl LearnerPreset {
    pub const ALL: [LearnerPreset; 4] = [
        LearnerPreset::Default,
        LearnerPreset::AveragedTd,
        LearnerPreset::SlowTd,
        LearnerPreset::SlowTdRetrain,
    ];
    /// The preset's name as the CLI and the page spell it.
    pub fn name(self) -> &'static str {
        match self {
            LearnerPreset::Default => "default",
            LearnerPreset::AveragedTd => "averaged-td",
            LearnerPreset::SlowTd => "slow-td",
            LearnerPreset::SlowTdRetrain => "slow-td-retrain",
        }
    }
    /// Every preset name, comma-separated, for error messages.
    pub fn names() -> String {
        LearnerPreset::ALL.map(LearnerPreset::name).join(", ")
    }
    pub fn params(self) -> LearnerParams {
        match self {
            LearnerPreset::Default => LearnerParams::default(),
            LearnerPreset::AveragedTd => LearnerParams {
                trace_decay: 0.99,
                critic_rate: 0.01,
                critic_averaging_episodes: 4000,
                variance_floor: 0.1,
                variance_ceiling: 0.1,
                critic_warmup_episodes: 4000,
                actor_rate: 3e-5,
                ..LearnerParams::default()
            },
            LearnerPreset::SlowTd => LearnerParams {
                trace_decay: 0.99,
                critic_rate: 0.002,
                variance_floor: 0.1,
                variance_ceiling: 0.1,
                critic_warmup_episodes: 1000,
                actor_rate: 3e-5,
                ..LearnerParams::default()
            },
            LearnerPreset::SlowTdRetrain => LearnerParams {
                critic_warmup_episodes: 4000,
                ..LearnerPreset::SlowTd.params()
            },
        }
    }
}

impl std::str::FromStr for LearnerPreset {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        LearnerPreset::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown learner preset `{s}` (expected one of {})",
                    LearnerPreset::names()
                )
            })
    }
}

/// Which part learned in an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    Actor,
    Critic,
}

/// What the paper plots per episode (Fig. 5, 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// 1-based episode number.
    pub episode: u64,
    pub phase: Phase,
    /// Control steps until the fall or the time limit.
    pub steps: u32,
    pub fell: bool,
    /// Mean cost of eq. (21) per control step.
    pub mean_cost: f64,
    /// Mean critic output Q^r over the episode.
    pub mean_critic: f64,
    /// Variance of the TD error δ over the episode.
    pub td_variance: f64,
    /// α after the episode.
    pub average_cost: f64,
    /// θ after the episode.
    pub theta: Theta,
}

/// The learner's whole state between episodes: with the same parameters, restoring it
/// continues a run bit-identically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnerState {
    pub theta: Theta,
    /// Critic weights r.
    pub critic: ParamVector,
    /// α, the average-cost estimate.
    pub average_cost: f64,
    /// Episodes completed.
    pub episodes: u64,
    pub rng: ChaCha8Rng,
    /// State-value weights w (only with `value_baseline`).
    #[serde(default = "ValueVector::zeros")]
    pub value_weights: ValueVector,
    /// The LSTD critic's sums A and b (only with `lstd_critic`).
    #[serde(default = "ParamMatrix::zeros")]
    pub lstd_a: ParamMatrix,
    #[serde(default = "ParamVector::zeros")]
    pub lstd_b: ParamVector,
    /// r̄, the averaged critic the actor uses (only with `critic_averaging_episodes`).
    #[serde(default = "ParamVector::zeros")]
    pub critic_mean: ParamVector,
    /// Critic episodes averaged into r̄ since the critic started.
    #[serde(default)]
    pub critic_mean_episodes: u64,
    /// Simulated seconds of all episodes so far.
    #[serde(default)]
    pub simulated_s: f64,
}

/// φ(s): 1, h1 − 1 m, ẋ1 − 1 m/s, ḣ1, a2..a5, Ξ4, Ξ5, ȧ2/10, ȧ3/10.
fn value_features(sim: &Simulation) -> ValueVector {
    let o = sim.outputs();
    let x = &o.physical;
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    ValueVector::from([
        1.0,
        o.hip_height - 1.0,
        x[6] - 1.0,
        x[7],
        x[2],
        x[3],
        x[4],
        x[5],
        flag(o.contact[0]),
        flag(o.contact[1]),
        0.1 * x[8],
        0.1 * x[9],
    ])
}

/// What a control step leaves for the update of its transition (s_t, u_t) → c_{t+1}.
#[derive(Clone, Copy)]
struct Transition {
    psi: ParamVector,
    /// Q^r(s_t, u_t) = r·ψ, the part the actor uses.
    q: f64,
    /// φ(s_t) and w·φ(s_t) (zero unless `value_baseline`).
    phi: ValueVector,
    value: f64,
    cost: f64,
}

/// The eligibility traces of one episode: Z for r, Z_φ for w.
struct Traces {
    psi: ParamVector,
    phi: ValueVector,
}

/// The CPG-actor-critic learner on one terrain.
#[derive(Debug, Clone)]
pub struct ActorCritic {
    params: LearnerParams,
    sim: Simulation,
    state: LearnerState,
}

impl ActorCritic {
    /// A learner starting from `theta` (θ9 raised to the floor), with r = 0, α = 0.
    pub fn new(model: ModelParams, params: LearnerParams, theta: Theta, seed: u64) -> Result<Self> {
        params.validate()?;
        theta.validate("theta")?;
        let sim = Simulation::new(model, seed)?;
        let mut theta = theta;
        theta.0[8] = theta.0[8].clamp(params.variance_floor, params.variance_ceiling);
        Ok(Self {
            params,
            sim,
            state: LearnerState {
                theta,
                critic: ParamVector::zeros(),
                average_cost: 0.0,
                episodes: 0,
                rng: ChaCha8Rng::seed_from_u64(seed),
                value_weights: ValueVector::zeros(),
                lstd_a: ParamMatrix::zeros(),
                lstd_b: ParamVector::zeros(),
                critic_mean: ParamVector::zeros(),
                critic_mean_episodes: 0,
                simulated_s: 0.0,
            },
        })
    }

    /// A learner continuing from a saved state.
    pub fn from_state(
        model: ModelParams,
        params: LearnerParams,
        state: LearnerState,
    ) -> Result<Self> {
        params.validate()?;
        state.theta.validate("checkpoint.theta")?;
        if state.critic.iter().any(|v| !v.is_finite())
            || state.value_weights.iter().any(|v| !v.is_finite())
            || state
                .lstd_a
                .iter()
                .chain(&state.lstd_b)
                .chain(&state.critic_mean)
                .any(|v| !v.is_finite())
            || !state.average_cost.is_finite()
        {
            return Err(Error::InvalidState(
                "checkpoint critic is not finite".into(),
            ));
        }
        let sim = Simulation::new(model, 0)?;
        Ok(Self { params, sim, state })
    }

    pub fn state(&self) -> &LearnerState {
        &self.state
    }
    pub fn params(&self) -> &LearnerParams {
        &self.params
    }
    pub fn model(&self) -> &ModelParams {
        self.sim.params()
    }
    pub fn theta(&self) -> Theta {
        self.state.theta
    }

    /// β of the current episode (`actor_rate_decay_episodes`).
    pub fn actor_rate_now(&self) -> f64 {
        match self.params.actor_rate_decay_episodes {
            0 => self.params.actor_rate,
            n => self.params.actor_rate / (1.0 + self.state.episodes as f64 / n as f64),
        }
    }

    /// The critic weights the actor uses: r̄ with `critic_averaging_episodes`, else r.
    fn actor_critic(&self) -> &ParamVector {
        if self.params.critic_averaging_episodes > 0 {
            &self.state.critic_mean
        } else {
            &self.state.critic
        }
    }

    /// Re-training (Fig. 8): forget the critic (r = 0) and go on from the current actor.
    pub fn reset_critic(&mut self) {
        self.state.critic = ParamVector::zeros();
        self.state.value_weights = ValueVector::zeros();
        self.state.lstd_a = ParamMatrix::zeros();
        self.state.lstd_b = ParamVector::zeros();
        self.state.critic_mean = ParamVector::zeros();
        self.state.critic_mean_episodes = 0;
    }

    /// The phase of the next episode.
    pub fn next_phase(&self) -> Phase {
        if self.state.episodes < self.params.critic_warmup_episodes {
            return Phase::Critic;
        }
        let even = self.state.episodes.is_multiple_of(2);
        if even == self.params.critic_first {
            Phase::Critic
        } else {
            Phase::Actor
        }
    }

    /// Runs one learning episode and returns its record.
    pub fn run_episode(&mut self) -> Result<EpisodeRecord> {
        let phase = self.next_phase();
        // This episode's parameters: β as scheduled.
        let p = LearnerParams {
            actor_rate: self.actor_rate_now(),
            ..self.params
        };
        self.sim.reset_with_rng(self.state.rng.clone(), p.perturb);
        let max_steps = (p.episode_s / self.sim.params().timing.control_interval).round() as u32;
        let lstd = p.lstd_critic && phase == Phase::Critic;
        if lstd {
            self.state.lstd_a *= p.lstd_forgetting;
            self.state.lstd_b *= p.lstd_forgetting;
        }

        let mut traces = Traces {
            psi: ParamVector::zeros(),
            phi: ValueVector::zeros(),
        };
        let mut theta = self.state.theta;
        let mut previous: Option<Transition> = None;
        let (mut cost_sum, mut critic_sum) = (0.0, 0.0);
        let (mut td_sum, mut td_sq_sum, mut td_count) = (0.0, 0.0, 0u32);
        let mut steps = 0;
        let mut fell = false;

        while steps < max_steps {
            let phi = if p.value_baseline {
                value_features(&self.sim)
            } else {
                ValueVector::zeros()
            };
            let value = self.state.value_weights.dot(&phi);
            let control = Control::Stochastic(theta);
            let Some(outcome) = StepOutcome::unless_non_finite(self.sim.step(&control))? else {
                fell = true;
                break;
            };
            steps += 1;
            let psi = score_function(&theta, &outcome.feedback, &outcome.action);
            // The actor reads r̄ with iterate averaging; TD (eq. 15) needs the live r.
            let q = match phase {
                Phase::Actor => self.actor_critic().dot(&psi),
                Phase::Critic => self.state.critic.dot(&psi),
            };
            critic_sum += q;
            cost_sum += outcome.cost;
            // TD error of the previous transition, now that Q(s_{t+1}, u_{t+1}) is known (eq. 15).
            if let Some(prev) = &previous {
                let delta = td_error(
                    prev.cost,
                    q + value,
                    prev.q + prev.value,
                    self.state.average_cost,
                );
                self.learn(phase, &p, &mut traces, &mut theta, prev, &psi, delta);
                td_sum += delta;
                td_sq_sum += delta * delta;
                td_count += 1;
            }
            previous = Some(Transition {
                psi,
                q,
                phi,
                value,
                cost: outcome.cost,
            });
            if outcome.fallen {
                fell = true;
                break;
            }
        }
        // A fall ends the process: the last transition has no successor (Q = 0) and costs
        // the fall penalty on top. A time-limit end is a truncation: its last transition is
        // not learnt from.
        if let (true, Some(prev)) = (fell, previous) {
            let last = Transition {
                cost: prev.cost + p.fall_penalty,
                ..prev
            };
            let delta = td_error(last.cost, 0.0, last.q + last.value, self.state.average_cost);
            let end = ParamVector::zeros();
            self.learn(phase, &p, &mut traces, &mut theta, &last, &end, delta);
            td_sum += delta;
            td_sq_sum += delta * delta;
            td_count += 1;
        }
        if lstd {
            if let Some(r) = solve_lstd(&self.state.lstd_a, &self.state.lstd_b) {
                self.state.critic = r;
            }
        }
        if phase == Phase::Critic && p.critic_averaging_episodes > 0 {
            let s = &mut self.state;
            s.critic_mean_episodes += 1;
            let k = s.critic_mean_episodes.min(p.critic_averaging_episodes) as f64;
            s.critic_mean += (s.critic - s.critic_mean) / k;
        }
        self.state.theta = theta;
        self.state.rng = self.sim.state().rng.clone();
        self.state.episodes += 1;
        self.state.simulated_s += steps as f64 * self.sim.params().timing.control_interval;
        let n = steps.max(1) as f64;
        let td_mean = td_sum / td_count.max(1) as f64;
        Ok(EpisodeRecord {
            episode: self.state.episodes,
            phase,
            steps,
            fell,
            mean_cost: cost_sum / n,
            mean_critic: critic_sum / n,
            td_variance: (td_sq_sum / td_count.max(1) as f64 - td_mean * td_mean).max(0.0),
            average_cost: self.state.average_cost,
            theta,
        })
    }

    /// One update from `transition` (followed by score `next_psi`, 0 after a fall) with TD
    /// error `delta`: the critic (r, α and, with `value_baseline`, w; with `lstd_critic`
    /// the sums A and b) or the actor, as `phase` says.
    #[allow(clippy::too_many_arguments)]
    fn learn(
        &mut self,
        phase: Phase,
        p: &LearnerParams,
        traces: &mut Traces,
        theta: &mut Theta,
        transition: &Transition,
        next_psi: &ParamVector,
        delta: f64,
    ) {
        match phase {
            Phase::Critic if p.lstd_critic => {
                lstd_accumulate(
                    &mut self.state.lstd_a,
                    &mut self.state.lstd_b,
                    &mut traces.psi,
                    &transition.psi,
                    next_psi,
                    transition.cost - self.state.average_cost,
                    p.trace_decay,
                );
                average_cost_step(&mut self.state.average_cost, transition.cost, p);
            }
            Phase::Critic => {
                critic_update(
                    &mut self.state.critic,
                    &mut self.state.average_cost,
                    &mut traces.psi,
                    &transition.psi,
                    delta,
                    transition.cost,
                    p,
                );
                if p.value_baseline {
                    // w has its own normalised step (ψ9 would dwarf φ in one norm).
                    td_lambda_step(
                        &mut self.state.value_weights,
                        &mut traces.phi,
                        &transition.phi,
                        delta,
                        p,
                        true,
                    );
                }
            }
            Phase::Actor if p.natural_gradient => {
                *theta = actor_update(theta, 1.0, self.actor_critic(), p);
            }
            Phase::Actor => {
                // θ ← θ − β·Q^r·ψ (eq. 17), each step bounded, θ9 kept in its range.
                *theta = actor_update(theta, transition.q, &transition.psi, p);
            }
        }
    }
}

/// One LSTD(λ) transition: z ← λz + ψ, A += z(ψ − ψ')ᵀ, b += z·(c − α), with ψ' the
/// successor's score (0 after a fall).
#[inline]
pub fn lstd_accumulate(
    a: &mut ParamMatrix,
    b: &mut ParamVector,
    trace: &mut ParamVector,
    psi: &ParamVector,
    next_psi: &ParamVector,
    differential_cost: f64,
    lambda: f64,
) {
    *trace = *trace * lambda + psi;
    *a += *trace * (psi - next_psi).transpose();
    *b += *trace * differential_cost;
}

/// r = (A + μI)⁻¹b with a small ridge μ = 1e-6·|tr A|/9 (A is singular until the critic
/// has seen the policy); `None` if that fails or is not finite.
pub fn solve_lstd(a: &ParamMatrix, b: &ParamVector) -> Option<ParamVector> {
    let ridge = 1e-6 * a.trace().abs() / THETA_DIM as f64;
    let r = (a + ParamMatrix::identity() * ridge).lu().solve(b)?;
    r.iter().all(|v| v.is_finite()).then_some(r)
}

/// δ = c_{t+1} + Q(s_{t+1}, u_{t+1}) − Q(s_t, u_t) − α (eq. 15).
#[inline]
pub fn td_error(cost: f64, q_next: f64, q: f64, average_cost: f64) -> f64 {
    cost + q_next - q - average_cost
}

/// TD(λ) with the average-cost correction: Z ← λZ + ψ, r ← r + γδZ (eq. 14), and
/// α ← α + κ(c − α). With `normalize_critic`, γ is divided by 1 + Z·Z.
#[inline]
pub fn critic_update(
    critic: &mut ParamVector,
    average_cost: &mut f64,
    trace: &mut ParamVector,
    psi: &ParamVector,
    delta: f64,
    cost: f64,
    p: &LearnerParams,
) {
    td_lambda_step(critic, trace, psi, delta, p, p.normalize_critic);
    average_cost_step(average_cost, cost, p);
}

/// α ← α + κ(c − α), the average-cost estimate of eq. 15.
#[inline]
fn average_cost_step(average_cost: &mut f64, cost: f64, p: &LearnerParams) {
    *average_cost += p.average_cost_rate * (cost - *average_cost);
}

/// One TD(λ) step of linear weights: Z ← λZ + f, w ← w + γδZ, with γ divided by 1 + Z·Z
/// when `normalize`.
#[inline]
fn td_lambda_step<const N: usize>(
    weights: &mut SVector<f64, N>,
    trace: &mut SVector<f64, N>,
    features: &SVector<f64, N>,
    delta: f64,
    p: &LearnerParams,
    normalize: bool,
) {
    *trace = *trace * p.trace_decay + features;
    let rate = if normalize {
        p.critic_rate / (1.0 + trace.norm_squared())
    } else {
        p.critic_rate
    };
    *weights += *trace * (rate * delta);
}

/// θ − β·Q·ψ (eq. 17) with θ1..θ8 steps clamped to ±`max_actor_step`, the θ9 step to
/// ±`max_variance_step`·θ9, and θ9 kept within [`variance_floor`, `variance_ceiling`].
pub fn actor_update(theta: &Theta, q: f64, psi: &ParamVector, p: &LearnerParams) -> Theta {
    let mut out = *theta;
    for i in 0..THETA_DIM {
        let bound = if i == 8 {
            p.max_variance_step * theta.0[8]
        } else {
            p.max_actor_step
        };
        let step = (-p.actor_rate * q * psi[i]).clamp(-bound, bound);
        if step.is_finite() {
            out.0[i] += step;
        }
    }
    out.0[8] = out.0[8].clamp(p.variance_floor, p.variance_ceiling);
    out
}

/// Format tag of a learner checkpoint.
pub const CHECKPOINT_FORMAT: &str = "cpg-biped-learner-checkpoint";
/// Version of the checkpoint layout.
pub const CHECKPOINT_VERSION: u32 = 1;

/// Everything needed to continue a training run bit-identically (JSON via serde).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    pub format: String,
    pub version: u32,
    pub model: ModelParams,
    pub learner: LearnerParams,
    pub state: LearnerState,
}

impl Checkpoint {
    pub fn of(learner: &ActorCritic) -> Self {
        Self {
            format: CHECKPOINT_FORMAT.into(),
            version: CHECKPOINT_VERSION,
            model: learner.model().clone(),
            learner: *learner.params(),
            state: learner.state().clone(),
        }
    }

    /// Parses and checks a checkpoint; the error says what is wrong.
    pub fn from_json(text: &str) -> Result<Self> {
        let c: Checkpoint = serde_json::from_str(text)
            .map_err(|e| Error::InvalidState(format!("not a checkpoint: {e}")))?;
        if c.format != CHECKPOINT_FORMAT {
            return Err(Error::InvalidState(format!(
                "format is `{}`, expected `{CHECKPOINT_FORMAT}`",
                c.format
            )));
        }
        if c.version != CHECKPOINT_VERSION {
            return Err(Error::InvalidState(format!(
                "version {} is not supported (expected {CHECKPOINT_VERSION})",
                c.version
            )));
        }
        c.model.validate()?;
        c.learner.validate()?;
        Ok(c)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("checkpoints serialise")
    }

    /// The learner this checkpoint describes.
    pub fn into_learner(self) -> Result<ActorCritic> {
        ActorCritic::from_state(self.model, self.learner, self.state)
    }
}
