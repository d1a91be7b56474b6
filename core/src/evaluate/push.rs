//! Pushes (docs/model.md §8): the hip's forward velocity changed once in a trial.

use crate::actor::{Theta, ThetaPreset};
use crate::error::Result;
use crate::params::ModelParams;
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};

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
