//! The learners' walk: one trial of θ under the stochastic policy, measured.

use super::push::{Push, ScheduledPush};
use super::test_task::trial_start;
use crate::actor::Theta;
use crate::error::Result;
use crate::lane_trials::{run_episode, Episode};
use crate::params::ModelParams;
use crate::sim::{Control, Simulation, StepOutcome};
use serde::{Deserialize, Serialize};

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
    /// Touch-downs of both feet.
    #[serde(default)]
    pub touchdowns: u32,
    /// Bounces of both feet ([`crate::sim::Contacts::bounces`]).
    #[serde(default)]
    pub bounces: u32,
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
            touchdowns: 0,
            bounces: 0,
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

    /// [`Walk::walked`], its feet bouncing at most `max_bounces_per_touchdown` times per
    /// touch-down: a gait whose feet chatter on the ground walks for minutes and then falls
    /// (docs/robustness.md §5).
    pub fn walked_cleanly(&self, max_bounces_per_touchdown: f64) -> bool {
        self.walked()
            && f64::from(self.bounces) <= max_bounces_per_touchdown * f64::from(self.touchdowns)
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

/// [`walk()`] as an [`Episode`], for [`crate::lane_trials::run_episodes`].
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
    touchdowns: u32,
    bounces: u32,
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
            touchdowns: 0,
            bounces: 0,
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
                self.touchdowns += o.touchdowns.iter().flatten().count() as u32;
                self.bounces += o.bounces;
            }
            _ => self.steps_left = 0,
        }
        Ok(())
    }
    fn finish(self) -> Walk {
        Walk {
            min_hip_height_m: self.min_hip,
            joint_work_j: self.work,
            touchdowns: self.touchdowns,
            bounces: self.bounces,
            ..Walk::so_far(&self.sim, self.start_x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor::ThetaPreset;

    fn walk_of(walk_time_s: f64, fell: bool, distance_m: f64) -> Walk {
        Walk {
            walk_time_s,
            fell,
            distance_m,
            joint_work_j: 0.0,
            min_hip_height_m: 1.0,
            touchdowns: 0,
            bounces: 0,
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
}
