//! File I/O of the CLI: atomic writes, θ and checkpoint files.

use cpg_biped_core::actor::{parse_theta_weights, Theta};
use cpg_biped_core::evaluate::TEST_VARIANCE;
use cpg_biped_core::learner::{self, Checkpoint, Learner, CHECKPOINT_FORMAT};
use cpg_biped_core::ModelParams;
use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically: a temporary file in the same folder, fsync,
/// rename. A failure leaves any previous file untouched.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| format!("{}: not a file path", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("writing {}: {e}", path.display())
    })
}

/// Writes `value` to `path` as pretty-printed JSON, atomically (see [`write_atomic`]).
pub fn write_json_atomic(path: &Path, value: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    write_atomic(path, text.as_bytes())
}

/// Reads a checkpoint; the error names the file and what is wrong with it.
pub fn read_checkpoint(path: &Path) -> Result<Checkpoint, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Checkpoint::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Reads the checkpoint of any learner; the error names the file and what is wrong with it.
pub fn read_learner(path: &Path) -> Result<Box<dyn Learner>, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    learner::from_checkpoint_json(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// θ read by [`read_theta`]: θ1..θ8, and θ9 and the model the source was trained or tested
/// in where it has them.
pub struct ThetaFile {
    pub weights: [f64; 8],
    /// θ9 as the source holds it (a checkpoint's: the one it trains with).
    pub variance: Option<f64>,
    /// θ9 the source is meant to be tested with: a file's `test_variance`, a checkpoint's
    /// recommendation (the calibrated 0.01 for the actor-critic), else its θ9.
    pub test_variance: Option<f64>,
    /// A checkpoint's model, or the `model` member of best.json and tested.json.
    pub model: Option<ModelParams>,
}

impl ThetaFile {
    /// θ to test: the file's weights with `variance` (`--variance`) if given, else the
    /// file's test variance, else the calibrated 0.01; checked, errors naming `--variance`.
    pub fn test_theta(&self, variance: Option<f64>) -> Result<Theta, String> {
        let theta = Theta::new(
            self.weights,
            variance.or(self.test_variance).unwrap_or(TEST_VARIANCE),
        );
        theta.validate("--variance").map_err(|e| e.to_string())?;
        Ok(theta)
    }
}

/// θ from a preset name, eight numbers, or a JSON file: a checkpoint, the page's "Save θ"
/// file, `{"theta": [..9]}` (with an optional `"model"`, as `train` and `evaluate --along`
/// write) or a bare array of 8 or 9 numbers. Errors start with `--theta SPEC`.
pub fn read_theta(spec: &str) -> Result<ThetaFile, String> {
    let not_weights = match parse_theta_weights(spec) {
        Ok(weights) => {
            return Ok(ThetaFile {
                weights,
                variance: None,
                test_variance: None,
                model: None,
            })
        }
        Err(e) => e,
    };
    let path = Path::new(spec);
    if !path.exists() {
        return Err(format!(
            "--theta {spec}: {not_weights}, and not an existing file"
        ));
    }
    let text = fs::read_to_string(path).map_err(|e| format!("--theta {spec}: {e}"))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("--theta {spec}: not JSON: {e}"))?;
    if let Some(format) = value.get("format") {
        if format == PAGE_THETA_FORMAT {
            return read_page_theta(value).map_err(|e| format!("--theta {spec}: {e}"));
        }
        if format == CHECKPOINT_FORMAT {
            let c = Checkpoint::from_json(&text).map_err(|e| format!("--theta {spec}: {e}"))?;
            return Ok(ThetaFile {
                weights: c.state.theta.0[..8].try_into().unwrap(),
                variance: Some(c.state.theta.variance()),
                test_variance: Some(TEST_VARIANCE),
                model: Some(c.model),
            });
        }
        let l = learner::from_checkpoint_json(&text).map_err(|e| format!("--theta {spec}: {e}"))?;
        let r = l
            .recommended()
            .map_err(|e| format!("--theta {spec}: {e}"))?;
        return Ok(ThetaFile {
            weights: r.theta.0[..8].try_into().unwrap(),
            variance: None,
            test_variance: Some(r.theta.variance()),
            model: Some(r.model),
        });
    }
    let model = match value.get("model") {
        Some(m) => Some(
            ModelParams::from_json(&m.to_string())
                .map_err(|e| format!("--theta {spec}: model: {e}"))?,
        ),
        None => None,
    };
    let theta_value = value.get("theta").cloned().unwrap_or(value);
    let numbers: Vec<f64> = serde_json::from_value(theta_value)
        .map_err(|_| format!("--theta {spec}: expected a checkpoint, {{\"theta\": [...]}} or an array of 8 or 9 numbers"))?;
    if numbers.len() != 8 && numbers.len() != 9 {
        return Err(format!(
            "--theta {spec}: expected 8 or 9 numbers, got {}",
            numbers.len()
        ));
    }
    let theta = Theta::new(
        numbers[..8].try_into().unwrap(),
        numbers.get(8).copied().unwrap_or(0.0),
    );
    theta.validate("--theta").map_err(|e| e.to_string())?;
    let test_variance = match value_test_variance(&text) {
        Some(v) => Some(v.map_err(|e| format!("--theta {spec}: {e}"))?),
        None => numbers.get(8).copied(),
    };
    Ok(ThetaFile {
        weights: numbers[..8].try_into().unwrap(),
        variance: numbers.get(8).copied(),
        test_variance,
        model,
    })
}

/// A θ file's `test_variance`, if it has one: a number of at least 0.
fn value_test_variance(text: &str) -> Option<Result<f64, String>> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    let v = value.get("test_variance")?;
    Some(match v.as_f64() {
        Some(x) if x >= 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("test_variance: expected a number >= 0, got {v}")),
    })
}

/// The `format` of the θ files the page saves ("Save θ", web/js/controls.js).
const PAGE_THETA_FORMAT: &str = "cpg-biped-theta";

/// θ and the model of a page θ file: θ1..θ9 and the model choices that are not the
/// terrain's (a test's own). A member an older page did not write is docs/model.md's; the others
/// (slope, the posture's name, ...) are the page's own. Errors name the member.
fn read_page_theta(value: serde_json::Value) -> Result<ThetaFile, String> {
    // A member, or `None` if it is missing or null.
    fn member<T: serde::de::DeserializeOwned>(
        value: &serde_json::Value,
        name: &str,
    ) -> Result<Option<T>, String> {
        match value.get(name) {
            None | Some(serde_json::Value::Null) => Ok(None),
            Some(v) => serde_json::from_value(v.clone())
                .map(Some)
                .map_err(|e| format!("{name}: {e}")),
        }
    }
    let weights: [f64; 9] = member(&value, "theta")?.ok_or("theta: missing")?;
    let theta = Theta(weights);
    theta.validate("theta").map_err(|e| e.to_string())?;
    let mut model = ModelParams::default();
    if let Some(u0) = member(&value, "u0")? {
        model.oscillator.u0 = u0;
    }
    if let Some(offsets) = member(&value, "leg_offsets")? {
        let legs = ["leg_offsets[0] (right leg)", "leg_offsets[1] (left leg)"];
        model.posture = model
            .posture
            .with_leg_offsets(offsets, legs, &model.body)
            .map_err(|e| e.to_string())?;
    }
    if let Some(height) = member(&value, "fall_height")? {
        model.fall.min_hip_height = height;
    }
    model.fall.max_thigh_angle = member(&value, "fall_thigh_angle")?;
    model.validate().map_err(|e| {
        e.to_string()
            .replace("oscillator.u0", "u0")
            .replace("fall.min_hip_height", "fall_height")
            .replace("fall.max_thigh_angle", "fall_thigh_angle")
    })?;
    Ok(ThetaFile {
        weights: weights[..8].try_into().unwrap(),
        variance: Some(weights[8]),
        test_variance: Some(weights[8]),
        model: Some(model),
    })
}
