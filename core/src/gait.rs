//! Gait metrics of a run: strides from right-foot touch-downs, speed, hip height, cost.

use crate::sim::{Fall, FallCause, StepOutcome, Touchdown};
use serde::{Deserialize, Serialize};

/// Summary of a simulated run (the CLI's `--json` keys). After a fall the run may go on
/// (the body then sinks through the ground, which has no contact but the feet); the walk
/// metrics cover the walk only, from the start to the fall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    pub fell: bool,
    pub fall_time_s: Option<f64>,
    /// Why the run fell: the hip too low, a thigh past `fall.max_thigh_angle`, or a
    /// non-finite state.
    pub fall_cause: Option<FallCause>,
    pub duration_s: f64,
    /// Hip x at the end of the walk (at the fall, if any), m.
    pub distance_m: f64,
    /// Mean interval between successive right-foot touch-downs in the walk's second half, s.
    pub stride_period_s: Option<f64>,
    /// Mean right-ankle advance between those touch-downs, m.
    pub stride_length_m: Option<f64>,
    /// stride_length / stride_period, m/s.
    pub speed_mps: Option<f64>,
    /// Mean hip height above the terrain over the walk's second half, m.
    pub mean_hip_height_m: f64,
    /// Mean cost of eq. (21) per control step over the walk.
    pub mean_cost: f64,
    /// Number of strides the averages use.
    pub strides: usize,
    /// Touch-downs of both feet over the walk.
    pub touchdowns: u32,
    /// Bounces of both feet over the walk: contacts after less than
    /// [`crate::sim::MIN_SWING_TIME_S`] in the air ([`crate::sim::Contacts::bounces`]).
    pub bounces: u32,
}

/// Accumulates control steps into a [`RunSummary`]. Pushing allocates only for touch-downs.
#[derive(Debug, Clone, Default)]
pub struct GaitRecorder {
    right_touchdowns: Vec<Touchdown>,
    hip_heights: Vec<(f64, f64)>,
    cost_sum: f64,
    steps: usize,
    touchdowns: u32,
    bounces: u32,
}

impl GaitRecorder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Records one control step and the hip height above the terrain after it.
    pub fn push(&mut self, outcome: &StepOutcome, hip_height: f64) {
        if let Some(td) = outcome.touchdowns[0] {
            self.right_touchdowns.push(td);
        }
        self.hip_heights.push((outcome.time_s, hip_height));
        self.cost_sum += outcome.cost;
        self.steps += 1;
        self.touchdowns += outcome.touchdowns.iter().flatten().count() as u32;
        self.bounces += outcome.bounces;
    }

    /// Strides are averaged over touch-downs in the second half of the recorded walk
    /// (`[0, last recorded step]`); fewer than 3 strides there give `None`. `duration_s`
    /// is the simulated time, which may go on past the walk.
    pub fn summary(&self, duration_s: f64, distance_m: f64, fall: Option<Fall>) -> RunSummary {
        let half = self.hip_heights.last().map_or(duration_s, |h| h.0) / 2.0;
        let late: Vec<&Touchdown> = self
            .right_touchdowns
            .iter()
            .filter(|t| t.time_s >= half)
            .collect();
        let strides = late.len().saturating_sub(1);
        let (period, length) = if strides >= 3 {
            let first = late[0];
            let last = late[late.len() - 1];
            (
                Some((last.time_s - first.time_s) / strides as f64),
                Some((last.ankle_x - first.ankle_x) / strides as f64),
            )
        } else {
            (None, None)
        };
        let late_heights: Vec<f64> = self
            .hip_heights
            .iter()
            .filter(|h| h.0 >= half)
            .map(|h| h.1)
            .collect();
        let mean_hip_height_m = if late_heights.is_empty() {
            self.hip_heights.last().map_or(f64::NAN, |h| h.1)
        } else {
            late_heights.iter().sum::<f64>() / late_heights.len() as f64
        };
        RunSummary {
            fell: fall.is_some(),
            fall_time_s: fall.map(|f| f.time_s),
            fall_cause: fall.map(|f| f.cause),
            duration_s,
            distance_m,
            stride_period_s: period,
            stride_length_m: length,
            speed_mps: match (period, length) {
                (Some(p), Some(l)) => Some(l / p),
                _ => None,
            },
            mean_hip_height_m,
            mean_cost: if self.steps > 0 {
                self.cost_sum / self.steps as f64
            } else {
                0.0
            },
            strides: if strides >= 3 { strides } else { 0 },
            touchdowns: self.touchdowns,
            bounces: self.bounces,
        }
    }
}
