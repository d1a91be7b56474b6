//! Learning over a set of terrains and pushes (`train --terrains`): each learning walk draws
//! one condition of the set, and the check walks every one of them.

use super::batch::WalkJob;
use crate::actor::ThetaPreset;
use crate::error::{invalid, Result};
use crate::evaluate::{stride_period, Push};
use crate::params::ModelParams;
use crate::terrain::{parse_terrain, Terrain, TERRAIN_SPEC_FORMS};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// What one walk of a training set walks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum TrainingCondition {
    /// This terrain, unpushed.
    Terrain { terrain: Terrain },
    /// Level ground, pushed once by Δv m/s (docs/model.md §8).
    Push { delta_v_mps: f64 },
}

/// The set: its conditions, and the window of its pushes' times after 5 s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingSet {
    pub conditions: Vec<TrainingCondition>,
    /// s: one stride of θ_HT in the learner's model, so that pushes spread over the phases.
    pub push_window_s: f64,
}

/// The set docs/learners.md recommends: the paper's five slopes' extremes, rough ground
/// and both directions of push.
pub const RECOMMENDED_TRAINING_SET: &str = "level,slope:5.7,slope:-5.7,rough:0.03,push:-1,push:1.5";

impl TrainingSet {
    /// The set of `spec`, comma-separated `--terrain` values (see [`TERRAIN_SPEC_FORMS`])
    /// and `push:DV` items, for learning in `model`; `read` gives a FILE.csv's text. Errors
    /// name the item.
    pub fn parse(
        spec: &str,
        model: &ModelParams,
        read: impl Fn(&str) -> std::io::Result<String>,
    ) -> std::result::Result<Self, String> {
        let mut conditions = Vec::new();
        for item in spec.split(',').map(str::trim) {
            let condition = if let Some(dv) = item.strip_prefix("push:") {
                let delta_v_mps: f64 = dv
                    .trim()
                    .parse()
                    .map_err(|_| format!("`{item}`: DV: expected a number of m/s, got `{dv}`"))?;
                TrainingCondition::Push { delta_v_mps }
            } else if item.is_empty() {
                return Err(format!(
                    "an empty item: expected {TERRAIN_SPEC_FORMS} or push:DV, comma-separated"
                ));
            } else {
                let terrain = parse_terrain(item, &read).map_err(|e| format!("`{item}`: {e}"))?;
                TrainingCondition::Terrain { terrain }
            };
            conditions.push(condition);
        }
        let mut level = model.clone();
        level.terrain = Terrain::Level;
        let ht = ThetaPreset::Ht.theta(0.0);
        let push_window_s = stride_period(&level, &ht)
            .map_err(|e| e.to_string())?
            .ok_or("θ_HT does not walk on level ground in this model, so no push window")?;
        let set = TrainingSet {
            conditions,
            push_window_s,
        };
        set.validate("terrains").map_err(|e| e.to_string())?;
        Ok(set)
    }

    /// Checks every condition; errors name `field[i]`.
    pub fn validate(&self, field: &str) -> Result<()> {
        if self.conditions.is_empty() {
            return Err(invalid(field, "needs at least one terrain or push"));
        }
        for (i, c) in self.conditions.iter().enumerate() {
            match c {
                TrainingCondition::Terrain { terrain } => {
                    let mut m = ModelParams::default();
                    m.terrain = terrain.clone();
                    m.validate()
                        .map_err(|e| prefixed(e, &format!("{field}[{i}]")))?;
                    if matches!(terrain, Terrain::Incline { .. }) {
                        return Err(invalid(
                            format!("{field}[{i}]"),
                            "an incline tilts gravity, which a set does not mix; use slope:DEG",
                        ));
                    }
                }
                TrainingCondition::Push { delta_v_mps } => {
                    self.push(*delta_v_mps)
                        .validate([&format!("{field}[{i}]"), &format!("{field}.push_window_s")])?;
                }
            }
        }
        Ok(())
    }

    fn push(&self, delta_v_mps: f64) -> Push {
        Push {
            delta_v_mps,
            window_s: self.push_window_s,
        }
    }

    /// The condition of walk `k` of a batch drawn from `seed`: uniform over the set, from
    /// ChaCha8 keyed by (`seed`, `k`), so that it depends on the walk alone.
    pub fn draw(&self, seed: u64, k: u64) -> &TrainingCondition {
        let i = crate::keyed::keyed_rng([seed, k, 0], b"terrains")
            .random_range(0..self.conditions.len());
        &self.conditions[i]
    }

    /// `job` made to walk `condition`: its model's terrain replaced, and its push set.
    pub fn apply(&self, condition: &TrainingCondition, job: &mut WalkJob) {
        match condition {
            TrainingCondition::Terrain { terrain } => {
                job.model.terrain = terrain.clone();
                job.push = None;
            }
            TrainingCondition::Push { delta_v_mps } => {
                job.model.terrain = Terrain::Level;
                job.push = Some(self.push(*delta_v_mps));
            }
        }
    }

    /// A check's walks on the set: `jobs` (the check's walks of one model) made at least one
    /// per condition, walk j walking condition j mod the set's size.
    pub fn check_jobs(&self, mut jobs: Vec<WalkJob>) -> Vec<WalkJob> {
        let n = self.conditions.len();
        let Some(first) = jobs.first().cloned() else {
            return jobs;
        };
        while jobs.len() < n {
            let stream = jobs.len() as u64;
            jobs.push(WalkJob {
                stream,
                ..first.clone()
            });
        }
        self.cycle_jobs(&mut jobs);
        jobs
    }

    /// Walk j of `jobs` walks condition j mod the set's size.
    pub fn cycle_jobs(&self, jobs: &mut [WalkJob]) {
        let n = self.conditions.len();
        for (j, job) in jobs.iter_mut().enumerate() {
            self.apply(&self.conditions[j % n], job);
        }
    }
}

/// How a passed check reads in `selected_by`: "walked 100 s in 4 of 4 fresh trials", and
/// with a set "... in 6 of 6 fresh trials, each condition of the training set at least once".
pub fn passed_check(set: Option<&TrainingSet>, check_s: f64, trials: u32) -> String {
    match set {
        None => format!("walked {check_s} s in {trials} of {trials} fresh trials"),
        Some(set) => {
            let n = (trials as usize).max(set.conditions.len());
            format!(
                "walked {check_s} s in {n} of {n} fresh trials, each of the training set's {} conditions at least once",
                set.conditions.len()
            )
        }
    }
}

fn prefixed(e: crate::Error, field: &str) -> crate::Error {
    match e {
        crate::Error::InvalidParameter { field: f, reason } => {
            invalid(format!("{field}.{f}"), reason)
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(spec: &str) -> std::result::Result<TrainingSet, String> {
        TrainingSet::parse(spec, &ModelParams::default(), |_| {
            Err(std::io::ErrorKind::NotFound.into())
        })
    }

    #[test]
    fn the_recommended_set_parses_and_draws_every_condition() {
        let s = set(RECOMMENDED_TRAINING_SET).unwrap();
        assert_eq!(s.conditions.len(), 6);
        assert!(
            (s.push_window_s - 1.126).abs() < 0.01,
            "{}",
            s.push_window_s
        );
        let mut seen = vec![0; 6];
        for k in 0..600 {
            let c = s.draw(9, k);
            seen[s.conditions.iter().position(|x| x == c).unwrap()] += 1;
        }
        assert!(seen.iter().all(|&n| n > 60), "{seen:?}");
        assert_eq!(s.draw(9, 3), s.draw(9, 3));
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<TrainingSet>(&json).unwrap(), s);
    }

    #[test]
    fn bad_items_are_named() {
        for (spec, says) in [
            ("level,hills", "`hills`: unknown terrain"),
            ("level,,push:1", "an empty item"),
            ("push:x", "`push:x`: DV: expected a number"),
            ("push:20", "terrains[0]"),
            ("rough:-1", "`rough:-1`: AMP_M"),
        ] {
            let e = set(spec).unwrap_err();
            assert!(e.contains(says), "{spec}: {e}");
        }
    }
}
