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
