//! The θ file, read the one way every front-end reads it: `train`'s best.json, `evaluate
//! --along`'s tested.json, the shipped `thetas/*.json`, the page's "Save θ" file, a bare
//! array of 8 or 9 numbers, or any learner's checkpoint (its recommendation). The front-end
//! reads the text; this module checks it (θ1..θ8 finite, θ9 within
//! [0, [`crate::actor::MAX_POLICY_VARIANCE`]]) and says what is wrong, naming the member.

use crate::actor::Theta;
use crate::error::{Error, Result};
use crate::evaluate::TEST_VARIANCE;
use crate::learner::{self, Checkpoint, CHECKPOINT_FORMAT};
use crate::options::{ModelOptions, Naming};
use crate::params::ModelParams;
use serde::{Deserialize, Serialize};

/// The `format` of the θ files the page saves ("Save θ", web/js/controls.js).
pub const PAGE_THETA_FORMAT: &str = "cpg-biped-theta";

/// θ as a file holds it: θ1..θ8, and θ9 and the model it was trained or tested in where it
/// has them.
#[derive(Debug, Clone, PartialEq)]
pub struct ThetaFile {
    /// θ1..θ8, the feedback weights.
    pub weights: [f64; 8],
    /// θ9 as the file holds it (a checkpoint's: the one it trains with).
    pub variance: Option<f64>,
    /// θ9 the file is meant to be tested with: its `test_variance`, a checkpoint's
    /// recommendation (the calibrated 0.01 for the actor-critic), else its θ9.
    pub test_variance: Option<f64>,
    /// A checkpoint's model, or the `model` member of best.json and tested.json.
    pub model: Option<ModelParams>,
}

fn bad(reason: impl Into<String>) -> Error {
    Error::InvalidState(reason.into())
}

impl ThetaFile {
    /// Just θ1..θ8 (numbers given on a command line).
    pub fn of_weights(weights: [f64; 8]) -> Self {
        Self {
            weights,
            variance: None,
            test_variance: None,
            model: None,
        }
    }

    /// θ to test: the weights with `variance` if given, else the file's test variance, else
    /// the calibrated 0.01; checked, a bad `variance` named `variance_name`.
    pub fn test_theta(&self, variance: Option<f64>, variance_name: &str) -> Result<Theta> {
        let theta = Theta::new(
            self.weights,
            variance.or(self.test_variance).unwrap_or(TEST_VARIANCE),
        );
        theta.validate("theta").map_err(|e| match e {
            Error::InvalidParameter { field, reason }
                if variance.is_some() && field.starts_with("theta[8]") =>
            {
                crate::error::invalid(variance_name, reason)
            }
            other => other,
        })?;
        Ok(theta)
    }

    /// The θ file `text` holds, checked; errors name the member.
    pub fn from_json(text: &str) -> Result<Self> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        if let Some(format) = value.get("format") {
            if format == PAGE_THETA_FORMAT {
                return Self::of_page_file(&value);
            }
            if format == CHECKPOINT_FORMAT {
                let c = Checkpoint::from_json(text)?;
                return Ok(Self {
                    weights: c.state.theta.0[..8].try_into().expect("nine numbers"),
                    variance: Some(c.state.theta.variance()),
                    test_variance: Some(TEST_VARIANCE),
                    model: Some(c.model),
                });
            }
            let r = learner::from_checkpoint_json(text)?.recommended()?;
            return Ok(Self {
                weights: r.theta.0[..8].try_into().expect("nine numbers"),
                variance: None,
                test_variance: Some(r.theta.variance()),
                model: Some(r.model),
            });
        }
        let model = match value.get("model") {
            Some(m) => Some(
                ModelParams::from_json(&m.to_string())
                    .map_err(|e| bad(format!("model: {}", e.reason())))?,
            ),
            None => None,
        };
        let numbers: Vec<f64> =
            serde_json::from_value(value.get("theta").unwrap_or(&value).clone()).map_err(|_| {
                bad("expected a checkpoint, {\"theta\": [...]} or an array of 8 or 9 numbers")
            })?;
        if numbers.len() != 8 && numbers.len() != 9 {
            return Err(bad(format!(
                "theta: expected 8 or 9 numbers, got {}",
                numbers.len()
            )));
        }
        let weights: [f64; 8] = numbers[..8].try_into().expect("length checked");
        let variance = numbers.get(8).copied();
        Theta::new(weights, variance.unwrap_or(0.0)).validate("theta")?;
        let test_variance = match value.get("test_variance") {
            Some(v) => {
                let x = v
                    .as_f64()
                    .ok_or_else(|| bad(format!("test_variance: expected a number, got {v}")))?;
                Theta::new(weights, x).validate("test_variance")?;
                Some(x)
            }
            None => variance,
        };
        Ok(Self {
            weights,
            variance,
            test_variance,
            model,
        })
    }

    /// θ and the model of a page θ file: θ1..θ9 and the model choices that are not the
    /// terrain's (a test's own), by [`ModelOptions`]' names. A member an older page did not
    /// write is docs/model.md's; the others (slope, the posture's name, ...) are the page's.
    fn of_page_file(value: &serde_json::Value) -> Result<Self> {
        let weights: [f64; 9] = match value.get("theta") {
            Some(v) => serde_json::from_value(v.clone()).map_err(|e| bad(format!("theta: {e}")))?,
            None => return Err(bad("theta: missing")),
        };
        let theta = Theta(weights);
        theta.validate("theta")?;
        let members = ["u0", "leg_offsets", "fall_height", "fall_thigh_angle"]
            .into_iter()
            .filter_map(|name| {
                let v = value.get(name)?;
                // A null leg offset or fall height was never written: the default.
                (!v.is_null() || name == "fall_thigh_angle").then(|| (name.to_string(), v.clone()))
            });
        let model = ModelOptions::from_members(members)
            .and_then(|o| o.model(|_| Err(std::io::Error::other("no files"))))
            .map_err(|e| bad(e.named(Naming::Keyword)))?;
        Ok(Self {
            weights: weights[..8].try_into().expect("nine numbers"),
            variance: Some(weights[8]),
            test_variance: Some(weights[8]),
            model: Some(model),
        })
    }
}

/// A θ file as `train` (best.json) writes it: the members [`ThetaFile::from_json`] reads,
/// typed, and what else the writer says of the θ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThetaRecord {
    /// θ1..θ8 and θ9 (the variance it was learnt with, or the one to test with).
    pub theta: [f64; 9],
    /// θ9 to test it with.
    pub test_variance: f64,
    /// The model it was learnt or tested in.
    pub model: ModelParams,
    /// How it was chosen, for people.
    pub selected_by: String,
    /// Members that describe it further (its episode, the run, a test), which readers skip.
    #[serde(flatten)]
    pub about: serde_json::Map<String, serde_json::Value>,
}

impl ThetaRecord {
    /// θ with the variance to test it with, its model and how it was chosen.
    pub fn new(theta: Theta, test_variance: f64, model: ModelParams, selected_by: &str) -> Self {
        Self {
            theta: theta.0,
            test_variance,
            model,
            selected_by: selected_by.to_string(),
            about: serde_json::Map::new(),
        }
    }

    /// The record with the member `name` = `value` among [`Self::about`].
    pub fn with(mut self, name: &str, value: impl Serialize) -> Self {
        let value = serde_json::to_value(value).expect("plain values serialise");
        self.about.insert(name.to_string(), value);
        self
    }

    /// A record's text (best.json, tested.json) read back, checked as
    /// [`ThetaFile::from_json`] checks a θ file; errors name the member.
    pub fn from_json(text: &str) -> Result<Self> {
        ThetaFile::from_json(text)?;
        serde_json::from_str(text).map_err(|e| bad(e.to_string()))
    }

    /// The file's text, checked to read back as a θ file.
    pub fn to_json(&self) -> Result<String> {
        // Checked before writing: JSON has no NaN, which would come out as null.
        Theta(self.theta).validate("theta")?;
        let weights = self.theta[..8].try_into().expect("nine numbers");
        Theta::new(weights, self.test_variance).validate("test_variance")?;
        let text = serde_json::to_string_pretty(self).map_err(|e| bad(e.to_string()))?;
        ThetaFile::from_json(&text)?;
        Ok(text)
    }
}

/// The page's "Save θ" file: [`PAGE_THETA_FORMAT`], θ1..θ9 and the page's `choices` as
/// members: `u0`, `leg_offsets`, `fall_height` and `fall_thigh_angle`, which
/// [`ThetaFile::from_json`] reads as the model, and the page's own (`slope`, `posture`, ...).
/// Checked as the reader checks it, so a saved file reads back; errors name the member.
pub fn page_theta_file(
    theta: [f64; 9],
    choices: serde_json::Map<String, serde_json::Value>,
) -> Result<String> {
    let mut file = serde_json::Map::new();
    for name in ["format", "theta"] {
        if choices.contains_key(name) {
            return Err(bad(format!(
                "{name}: written by the file itself, not a choice"
            )));
        }
    }
    Theta(theta).validate("theta")?;
    file.insert("format".into(), PAGE_THETA_FORMAT.into());
    file.insert("theta".into(), serde_json::json!(theta));
    file.extend(choices);
    let value = serde_json::Value::Object(file);
    ThetaFile::of_page_file(&value)?;
    serde_json::to_string_pretty(&value).map_err(|e| bad(e.to_string()))
}

/// `trained` (the model a θ file was trained or tested in) with `here`'s terrain and initial
/// perturbation, which are a test's own: the model a front-end tests the file in when asked
/// to use the file's model.
pub fn with_test_of(trained: &ModelParams, here: &ModelParams) -> ModelParams {
    let mut m = trained.clone();
    m.terrain = here.terrain.clone();
    m.posture.perturbation = here.posture.perturbation;
    m
}

/// Whether a θ file's model `trained` is `here`, the terrain and the initial perturbation
/// aside.
pub fn same_model(trained: &ModelParams, here: &ModelParams) -> bool {
    with_test_of(trained, here) == *here
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actor::MAX_POLICY_VARIANCE;

    /// What the writers write reads back: θ, θ9 to test with and the model; a bad θ or
    /// model member is refused by name before anything is written.
    #[test]
    fn written_files_read_back() {
        let theta = Theta::new([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0], 0.05);
        let mut model = ModelParams::default();
        model.oscillator.u0 = 5.8;
        let record = ThetaRecord::new(theta, 0.01, model.clone(), "its check")
            .with("episode", 12)
            .with("run", serde_json::json!({"learner": "cma-es"}));
        let read = ThetaFile::from_json(&record.to_json().unwrap()).unwrap();
        assert_eq!(read.weights, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(
            (read.variance, read.test_variance),
            (Some(0.05), Some(0.01))
        );
        assert_eq!(read.model, Some(model));
        let text = record.to_json().unwrap();
        assert_eq!(ThetaRecord::from_json(&text).unwrap(), record);
        let broken = text.replace(r#""test_variance": 0.01"#, r#""test_variance": -1.0"#);
        assert_ne!(broken, text);
        let refused = ThetaRecord::from_json(&broken).unwrap_err();
        assert!(refused.to_string().contains("test_variance"), "{refused}");
        let bad_theta = ThetaRecord::new(
            Theta::new([f64::NAN; 8], 0.01),
            0.01,
            ModelParams::default(),
            "",
        );
        assert!(bad_theta
            .to_json()
            .unwrap_err()
            .reason()
            .contains("theta[0]"));

        let choices = |text: &str| match serde_json::from_str(text).unwrap() {
            serde_json::Value::Object(m) => m,
            _ => unreachable!(),
        };
        let page = page_theta_file(
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01],
            choices(
                r#"{"u0": 6.0, "leg_offsets": [-0.08, -0.04], "fall_height": 0.8,
                "fall_thigh_angle": null, "slope": 2.9, "posture": "turned"}"#,
            ),
        )
        .unwrap();
        let read = ThetaFile::from_json(&page).unwrap();
        let m = read.model.unwrap();
        assert_eq!((m.oscillator.u0, m.fall.min_hip_height), (6.0, 0.8));
        assert_eq!(read.test_variance, Some(0.01));
        let err = page_theta_file([0.0; 9], choices(r#"{"u0": "fast"}"#)).unwrap_err();
        assert!(err.reason().contains("u0"), "{}", err.reason());
        let err = page_theta_file([0.0; 9], choices(r#"{"theta": [1]}"#)).unwrap_err();
        assert!(err.reason().contains("theta"), "{}", err.reason());
        let err = page_theta_file(
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0],
            choices("{}"),
        );
        assert!(err.unwrap_err().reason().contains("theta[8]"));
    }

    /// Each form gives its θ and model; bad numbers are errors naming the member.
    #[test]
    fn every_form_reads_and_bad_ones_name_the_member() {
        let bare = ThetaFile::from_json("[1, 2, 3, 4, 5, 6, 7, 8]").unwrap();
        assert_eq!(bare.weights, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(bare.test_variance, None);
        let best = serde_json::json!({"theta": [0, 0, 0, 0, 0, 0, 0, 0, 0.1],
            "test_variance": 0.01, "model": ModelParams::default()});
        let best = ThetaFile::from_json(&best.to_string()).unwrap();
        assert_eq!((best.variance, best.test_variance), (Some(0.1), Some(0.01)));
        assert_eq!(best.model, Some(ModelParams::default()));
        let page = serde_json::json!({"format": PAGE_THETA_FORMAT,
            "theta": [0, 0, 0, 0, 0, 0, 0, 0, 0.01], "u0": 6.0, "leg_offsets": [-0.08, -0.04],
            "fall_height": 0.8, "fall_thigh_angle": null, "slope": 2.9, "posture": "turned"});
        let m = ThetaFile::from_json(&page.to_string())
            .unwrap()
            .model
            .unwrap();
        assert_eq!(m.oscillator.u0, 6.0);
        assert_eq!(m.fall.min_hip_height, 0.8);
        assert_eq!(m.terrain, crate::Terrain::Level);
        for (text, names) in [
            ("[1, 2]", "theta: expected 8 or 9"),
            ("{\"theta\": [0,0,0,0,0,0,0,0,1e308]}", "theta[8]"),
            ("{\"theta\": [0,0,0,0,0,0,0,0,-1]}", "theta[8]"),
            (
                "{\"theta\": [0,0,0,0,0,0,0,0], \"test_variance\": \"a\"}",
                "test_variance",
            ),
            (
                "{\"theta\": [0,0,0,0,0,0,0,0], \"test_variance\": 1e9}",
                "test_variance",
            ),
            (
                "{\"theta\": [0,0,0,0,0,0,0,0], \"model\": {\"u0\": 1}}",
                "model:",
            ),
            ("{\"format\": \"cpg-biped-theta\"}", "theta: missing"),
            (
                "{\"format\": \"cpg-biped-theta\", \"theta\": [0,0,0,0,0,0,0,0,0.01], \"u0\": \"x\"}",
                "`u0`",
            ),
            ("{\"format\": \"cpg-biped-cma-es\"}", "checkpoint"),
            ("{", "not JSON"),
        ] {
            let e = ThetaFile::from_json(text).unwrap_err().to_string();
            assert!(e.contains(names), "{text}: {e}");
        }
        let at_most = format!("{{\"theta\": [0,0,0,0,0,0,0,0,{MAX_POLICY_VARIANCE}]}}");
        assert!(ThetaFile::from_json(&at_most).is_ok());
    }
}
