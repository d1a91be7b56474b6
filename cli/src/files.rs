//! File I/O of the CLI: atomic writes, θ and checkpoint files.

use cpg_biped_core::actor::parse_theta_weights;
use cpg_biped_core::learner::{self, Learner};
pub use cpg_biped_core::theta_file::ThetaFile;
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

/// Reads the checkpoint of any learner; the error names the file and what is wrong with it.
pub fn read_learner(path: &Path) -> Result<Box<dyn Learner>, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    learner::from_checkpoint_json(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// θ from a preset name, eight numbers, or a JSON file ([`ThetaFile::from_json`]: a
/// checkpoint, the page's "Save θ" file, `{"theta": [..9]}` (with an optional `"model"`, as
/// `train` and `evaluate --along` write) or a bare array of 8 or 9 numbers). Errors start
/// with `--theta SPEC`.
pub fn read_theta(spec: &str) -> Result<ThetaFile, String> {
    let not_weights = match parse_theta_weights(spec) {
        Ok(weights) => return Ok(ThetaFile::of_weights(weights)),
        Err(e) => e,
    };
    let path = Path::new(spec);
    if !path.exists() {
        return Err(format!(
            "--theta {spec}: {not_weights}, and not an existing file"
        ));
    }
    let text = fs::read_to_string(path).map_err(|e| format!("--theta {spec}: {e}"))?;
    ThetaFile::from_json(&text).map_err(|e| format!("--theta {spec}: {}", e.reason()))
}
