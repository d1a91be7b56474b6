//! Choosing a learner, the one way every front-end does it: by name (`cma-es`, `nac`, or a
//! preset of the paper's actor-critic) or by a learner file's JSON, and continuing one from
//! its checkpoint by the checkpoint's `format`.

use super::cma_es::{self, CmaEs, CmaEsParams};
use super::natural_ac::{self, NacParams, NaturalActorCritic};
use super::training_set::TrainingSet;
use super::{ActorCritic, BatchLearner, Checkpoint, Learner, LearnerParams, LearnerPreset};
use crate::actor::Theta;
use crate::error::{invalid, Error, Result};
use crate::options::Naming;
use crate::params::ModelParams;

/// A learner and its settings, before it starts.
#[derive(Debug, Clone, PartialEq)]
pub enum LearnerChoice {
    /// The paper's actor-critic (docs/model.md §9).
    ActorCritic(LearnerParams),
    /// CMA-ES over θ (docs/learners.md).
    CmaEs(CmaEsParams),
    /// The natural actor-critic (docs/learners.md).
    Nac(NacParams),
}

impl LearnerChoice {
    /// The learner `name` with its default settings: `cma-es`, `nac`, or a preset of the
    /// paper's actor-critic ([`LearnerPreset`]); `None` for any other name.
    pub fn by_name(name: &str) -> Option<Self> {
        match name {
            cma_es::NAME => Some(Self::CmaEs(CmaEsParams::default())),
            natural_ac::NAME => Some(Self::Nac(NacParams::default())),
            other => other
                .parse::<LearnerPreset>()
                .ok()
                .map(|p| Self::ActorCritic(p.params())),
        }
    }

    /// A learner file: `{"cma_es": {...}}`, `{"nac": {...}}`, or the paper's actor-critic's
    /// settings; checked, errors naming the member.
    pub fn from_json(text: &str) -> Result<Self> {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| Error::InvalidState(format!("not JSON: {e}")))?;
        let settings = |e: serde_json::Error| Error::InvalidState(e.to_string());
        if !value.is_object() {
            return Err(Error::InvalidState(format!(
                "expected an object of learner settings, got {value}"
            )));
        }
        if value.get("theta").is_some() || value.get("format").is_some() {
            return Err(Error::InvalidState(
                "a θ file or a checkpoint, not learner settings (train takes a θ file as --from, a run as --resume)"
                    .into(),
            ));
        }
        let choice = if let Some(v) = value.get("cma_es") {
            let p: CmaEsParams = serde_json::from_value(v.clone()).map_err(settings)?;
            p.validate()?;
            Self::CmaEs(p)
        } else if let Some(v) = value.get("nac") {
            let p: NacParams = serde_json::from_value(v.clone()).map_err(settings)?;
            p.validate()?;
            Self::Nac(p)
        } else {
            let p: LearnerParams = serde_json::from_value(value).map_err(settings)?;
            p.validate()?;
            Self::ActorCritic(p)
        };
        Ok(choice)
    }

    /// The learner's name, as [`Learner::name`] gives it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ActorCritic(_) => "actor-critic",
            Self::CmaEs(_) => cma_es::NAME,
            Self::Nac(_) => natural_ac::NAME,
        }
    }

    /// The learner on `model` from θ `start`, seeded by `seed`, each walk drawing its
    /// terrain from `set` if given (CMA-ES and the natural actor-critic only; the error's
    /// field is then `terrains`).
    pub fn start(
        self,
        model: ModelParams,
        start: &Theta,
        seed: u64,
        set: Option<TrainingSet>,
    ) -> Result<Box<dyn Learner>> {
        match self {
            Self::ActorCritic(p) => {
                if set.is_some() {
                    return Err(invalid(
                        "terrains",
                        "only the cma-es and nac learners take a terrain set",
                    ));
                }
                Ok(Box::new(ActorCritic::new(model, p, *start, seed)?))
            }
            batch => Ok(batch.start_batch(model, start, seed, set)?),
        }
    }

    /// The same for a front-end that runs a batch learner's walks itself (the page): CMA-ES
    /// or the natural actor-critic.
    pub fn start_batch(
        self,
        model: ModelParams,
        start: &Theta,
        seed: u64,
        set: Option<TrainingSet>,
    ) -> Result<Box<dyn BatchLearner>> {
        match self {
            Self::ActorCritic(_) => Err(invalid(
                "learner",
                format!(
                    "expected a batch learner ({}, {}), got the paper's actor-critic",
                    cma_es::NAME,
                    natural_ac::NAME
                ),
            )),
            Self::CmaEs(p) => over(
                CmaEs::new(model, p, start, seed)?,
                set,
                CmaEs::with_training_set,
            ),
            Self::Nac(p) => over(
                NaturalActorCritic::new(model, p, start, seed)?,
                set,
                NaturalActorCritic::with_training_set,
            ),
        }
    }

    /// [`Self::start`] over the terrain set `terrains` as `--terrains` writes it (a profile
    /// file in it read by `read`). An error about the set names it as `naming` writes
    /// `terrains` (`--terrains: ...`, `terrains: ...`).
    pub fn start_over(
        self,
        model: ModelParams,
        start: &Theta,
        seed: u64,
        terrains: Option<&str>,
        read: impl Fn(&str) -> std::io::Result<String>,
        naming: Naming,
    ) -> std::result::Result<Box<dyn Learner>, String> {
        let name = || naming.name("terrains");
        let set = match terrains {
            Some(spec) => Some(
                TrainingSet::parse(spec, &model, read).map_err(|e| format!("{}: {e}", name()))?,
            ),
            None => None,
        };
        self.start(model, start, seed, set).map_err(|e| match e {
            Error::InvalidParameter { field, reason } if field == "terrains" => {
                format!("{}: {reason}", name())
            }
            other => other.to_string(),
        })
    }
}

/// Batch learner `learner`, over `set` if given.
fn over<L: BatchLearner + 'static>(
    learner: L,
    set: Option<TrainingSet>,
    with_set: fn(L, TrainingSet) -> Result<L>,
) -> Result<Box<dyn BatchLearner>> {
    Ok(match set {
        Some(set) => Box::new(with_set(learner, set)?),
        None => Box::new(learner),
    })
}

/// The `format` member of a checkpoint's JSON, if it has one.
fn checkpoint_format(text: &str) -> Result<Option<String>> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| Error::InvalidState(format!("not a checkpoint: {e}")))?;
    Ok(value
        .get("format")
        .and_then(|f| f.as_str())
        .map(str::to_string))
}

/// Any learner's checkpoint (as [`Learner::checkpoint_json`] writes it), continued.
pub fn from_checkpoint_json(text: &str) -> Result<Box<dyn Learner>> {
    Ok(match checkpoint_format(text)?.as_deref() {
        Some(cma_es::CHECKPOINT_FORMAT) => Box::new(CmaEs::from_checkpoint_json(text)?),
        Some(natural_ac::CHECKPOINT_FORMAT) => {
            Box::new(NaturalActorCritic::from_checkpoint_json(text)?)
        }
        _ => Box::new(Checkpoint::from_json(text)?.into_learner()?),
    })
}

/// A batch learner's checkpoint (CMA-ES or the natural actor-critic), continued; the paper's
/// actor-critic's is an error saying so.
pub fn batch_from_checkpoint_json(text: &str) -> Result<Box<dyn BatchLearner>> {
    match checkpoint_format(text)?.as_deref() {
        Some(cma_es::CHECKPOINT_FORMAT) => Ok(Box::new(CmaEs::from_checkpoint_json(text)?)),
        Some(natural_ac::CHECKPOINT_FORMAT) => {
            Ok(Box::new(NaturalActorCritic::from_checkpoint_json(text)?))
        }
        Some(other) => Err(Error::InvalidState(format!(
            "format is `{other}`, expected `{}` or `{}`",
            cma_es::CHECKPOINT_FORMAT,
            natural_ac::CHECKPOINT_FORMAT
        ))),
        None => Err(Error::InvalidState(format!(
            "no `format`: expected a checkpoint of {} or {} (the paper's actor-critic runs in the CLI)",
            cma_es::NAME,
            natural_ac::NAME
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names, files and checkpoints choose the learner they name; bad ones are errors.
    #[test]
    fn names_files_and_checkpoints_choose_their_learner() {
        for (name, learner) in [
            ("cma-es", "cma-es"),
            ("nac", "nac"),
            ("default", "actor-critic"),
        ] {
            let choice = LearnerChoice::by_name(name).expect(name);
            assert_eq!(choice.name(), learner);
        }
        assert_eq!(LearnerChoice::by_name("ppo"), None);
        let file = LearnerChoice::from_json(r#"{"cma_es": {"population": 8}}"#).unwrap();
        let LearnerChoice::CmaEs(p) = &file else {
            panic!("{file:?}")
        };
        assert_eq!(p.population, 8);
        assert!(LearnerChoice::from_json("[1]").is_err());
        let theta = LearnerChoice::from_json(r#"{"theta": [0, 0, 0, 0, 0, 0, 0, 0, 0.01]}"#);
        assert!(theta.unwrap_err().to_string().contains("a θ file"));
        let huge = LearnerChoice::from_json(r#"{"cma_es": {"population": 9223372036854775808}}"#);
        assert!(huge.is_err());
        let many = LearnerChoice::from_json(r#"{"cma_es": {"population": 100000}}"#);
        assert!(many.unwrap_err().to_string().contains("cma_es.population"));
        assert!(LearnerChoice::from_json(r#"{"cma_es": {"population": 0}}"#).is_err());
        let model = ModelParams::default();
        let start = Theta::new([0.0; 8], 0.1);
        for name in ["cma-es", "nac", "default"] {
            let learner = LearnerChoice::by_name(name)
                .unwrap()
                .start(model.clone(), &start, 1, None)
                .unwrap();
            let back = from_checkpoint_json(&learner.checkpoint_json()).unwrap();
            assert_eq!(back.name(), learner.name());
            assert_eq!(back.checkpoint_json(), learner.checkpoint_json());
            let batch = batch_from_checkpoint_json(&learner.checkpoint_json());
            assert_eq!(batch.is_ok(), name != "default", "{name}");
        }
        let paper = LearnerChoice::by_name("default").unwrap();
        assert!(paper
            .clone()
            .start_batch(model.clone(), &start, 1, None)
            .is_err());
        let set = TrainingSet::parse("level", &model, |_| Err(std::io::Error::other("none")));
        let err = paper.start(model, &start, 1, set.ok()).err().unwrap();
        assert!(matches!(err, Error::InvalidParameter { ref field, .. } if field == "terrains"));
    }
}
