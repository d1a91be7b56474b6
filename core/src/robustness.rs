//! The robustness report: one θ's test task on the five slopes of the paper's Tables 1–2,
//! on rough ground and under pushes (docs/robustness.md).

use crate::actor::Theta;
use crate::error::Result;
use crate::evaluate::{run_test_tasks, Push, TestSummary, TestTask};
use crate::params::ModelParams;
use crate::terrain::{RoughGround, RoughSpec, Terrain, DEFAULT_ROUGH_SEED, DEFAULT_ROUGH_SPACING};
use serde::{Deserialize, Serialize};

/// The slopes of the report, degrees: Tables 1 and 2's level ground, ±2.9° and ±5.7°.
pub const REPORT_SLOPES_DEG: [f64; 5] = [0.0, 2.9, -2.9, 5.7, -5.7];
/// The rough-ground amplitudes of the report, m (±1, ±2, ±3 and ±5 cm).
pub const REPORT_ROUGH_M: [f64; 4] = [0.01, 0.02, 0.03, 0.05];
/// The pushes of the report on level ground, m/s.
pub const REPORT_PUSHES_MPS: [f64; 5] = [-1.5, -1.0, -0.6, 1.0, 1.5];

/// What one row of the report tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Condition {
    /// A slope from x = 0.5 m, degrees (0: level ground).
    Slope { degrees: f64 },
    /// Rough ground of this amplitude, m, the default spacing, each trial its own profile.
    Rough { amplitude_m: f64 },
    /// A push of Δv on level ground, m/s.
    Push { delta_v_mps: f64 },
}

impl Condition {
    /// Every row of the report, in its order: slopes, rough ground, pushes.
    pub fn all() -> Vec<Condition> {
        let slopes = REPORT_SLOPES_DEG.map(|degrees| Condition::Slope { degrees });
        let rough = REPORT_ROUGH_M.map(|amplitude_m| Condition::Rough { amplitude_m });
        let pushes = REPORT_PUSHES_MPS.map(|delta_v_mps| Condition::Push { delta_v_mps });
        slopes.into_iter().chain(rough).chain(pushes).collect()
    }

    /// The row's name: "slope 5.7°", "rough ±3 cm", "push +1 m/s".
    pub fn name(&self) -> String {
        match *self {
            Condition::Slope { degrees: 0.0 } => "level".into(),
            Condition::Slope { degrees } => format!("slope {degrees:+}°"),
            Condition::Rough { amplitude_m } => format!("rough ±{} cm", amplitude_m * 100.0),
            Condition::Push { delta_v_mps } => format!("push {delta_v_mps:+} m/s"),
        }
    }

    /// The terrain of the row.
    pub fn terrain(&self) -> Result<Terrain> {
        Ok(match *self {
            Condition::Slope { degrees } => Terrain::slope(degrees),
            Condition::Rough { amplitude_m } => Terrain::Rough(RoughGround::new(RoughSpec {
                amplitude: amplitude_m,
                spacing: DEFAULT_ROUGH_SPACING,
                seed: DEFAULT_ROUGH_SEED,
            })?),
            Condition::Push { .. } => Terrain::Level,
        })
    }
}

/// One row of the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportRow {
    pub condition: Condition,
    pub name: String,
    /// The push's window, s, on a push row.
    pub push_window_s: Option<f64>,
    pub summary: TestSummary,
}

/// The report of θ (θ9 the test variance) in `model` (its terrain replaced by each row's):
/// `trials` trials of `limit_s` s per row from `seed`, every row a [`TestTask`] as
/// `evaluate` runs it with that terrain or push. A push's window is one stride of θ
/// ([`Push::over_a_stride`]).
pub fn robustness_report(
    model: &ModelParams,
    theta: &Theta,
    trials: u32,
    limit_s: f64,
    seed: u64,
) -> Result<Vec<ReportRow>> {
    let task = TestTask {
        theta: *theta,
        trials,
        limit_s,
        seed,
        perturb: true,
        push: None,
    };
    let conditions = Condition::all();
    let mut rows = Vec::with_capacity(conditions.len());
    // Level ground and the pushes share a model: their trials run in one batch.
    let mut level = model.clone();
    level.terrain = Terrain::Level;
    let window_s = Push::stride_window(&level, theta)?;
    let pushes: Vec<Push> = conditions
        .iter()
        .filter_map(|c| match c {
            Condition::Push { delta_v_mps } => Some(Push {
                delta_v_mps: *delta_v_mps,
                window_s,
            }),
            _ => None,
        })
        .collect();
    let mut level_tasks = vec![task];
    level_tasks.extend(pushes.iter().map(|p| TestTask {
        push: Some(*p),
        ..task
    }));
    let mut level_results = run_test_tasks(&level, &level_tasks)?.into_iter();
    let level_summary = level_results.next().expect("the level task");
    let mut push_results = pushes.iter().zip(level_results);
    for condition in conditions {
        let (push_window_s, summary) = match condition {
            Condition::Slope { degrees: 0.0 } => (None, level_summary.clone()),
            Condition::Push { .. } => {
                let (push, summary) = push_results.next().expect("a push per push row");
                (Some(push.window_s), summary)
            }
            _ => {
                let mut m = model.clone();
                m.terrain = condition.terrain()?;
                let summary = run_test_tasks(&m, &[task])?.remove(0);
                (None, summary)
            }
        };
        rows.push(ReportRow {
            name: condition.name(),
            condition,
            push_window_s,
            summary,
        });
    }
    Ok(rows)
}
