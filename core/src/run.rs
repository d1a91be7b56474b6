//! Whole runs: simulate a duration under one controller and summarise the gait.

use crate::actor::Theta;
use crate::error::Result;
use crate::gait::{GaitRecorder, RunSummary};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation, StepOutcome};
use serde::{Deserialize, Serialize};

/// What to run: θ, seed, whether to perturb the start, how long, and whether to stop at a fall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunConfig {
    /// θ1..θ9; θ9 > 0 makes the policy stochastic.
    pub theta: Theta,
    pub seed: u64,
    pub perturb: bool,
    pub duration_s: f64,
    pub stop_on_fall: bool,
}

/// Runs `config` on `params`, calling `on_step` after each control step with the
/// simulation and its outcome (for CSV rows, animation, ...).
pub fn simulate_with(
    params: &ModelParams,
    config: &RunConfig,
    mut on_step: impl FnMut(&Simulation, &StepOutcome),
) -> Result<RunSummary> {
    config.theta.validate("theta")?;
    crate::error::check_positive("duration_s", config.duration_s)?;
    let mut sim = Simulation::new(params.clone(), config.seed)?;
    sim.reset(Some(config.seed), config.perturb);
    let control = if config.theta.variance() > 0.0 {
        Control::Stochastic(config.theta)
    } else {
        Control::Deterministic(config.theta)
    };
    let steps = (config.duration_s / params.timing.control_interval).round() as u64;
    let mut gait = GaitRecorder::new();
    // The summary describes the walk: it stops at the fall, while the run may go on.
    let mut walk_end_x = None;
    for _ in 0..steps {
        let Some(outcome) = StepOutcome::unless_non_finite(sim.step(&control))? else {
            break;
        };
        if walk_end_x.is_none() {
            gait.push(&outcome, sim.model().hip_height(&sim.state().x));
            if outcome.fallen {
                walk_end_x = Some(sim.state().x[crate::body::HIP_X]);
            }
        }
        on_step(&sim, &outcome);
        if outcome.fallen && config.stop_on_fall {
            break;
        }
    }
    let x = walk_end_x.unwrap_or(sim.state().x[crate::body::HIP_X]);
    Ok(gait.summary(sim.time(), x, sim.fall()))
}

/// [`simulate_with`] without a per-step callback.
pub fn simulate(params: &ModelParams, config: &RunConfig) -> Result<RunSummary> {
    simulate_with(params, config, |_, _| {})
}
