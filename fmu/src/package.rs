//! Writes the .fmu archive: modelDescription.xml, one shared library per platform and the
//! documentation.

use crate::xml::{documentation, model_description, MODEL_IDENTIFIER};
use std::io::Write;
use std::path::Path;

/// The platforms an FMU can carry a binary for (`binaries/<platform>/`, as the FMI 2.0
/// standard names them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The folder under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// The shared library's file name, `<modelIdentifier>.<so|dll>`.
    pub fn library_name(self) -> String {
        let extension = match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
        };
        format!("{MODEL_IDENTIFIER}.{extension}")
    }
}

impl std::str::FromStr for Platform {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Platform::ALL
            .into_iter()
            .find(|p| p.folder() == s)
            .ok_or_else(|| format!("expected a platform (linux64 or win64), got `{s}`"))
    }
}

/// Zips the shared libraries (each platform's bytes, at most one each) into `out`
/// atomically.
pub fn write_fmu(binaries: &[(Platform, Vec<u8>)], out: &Path) -> Result<(), String> {
    if binaries.is_empty() {
        return Err("an FMU needs at least one platform's binary".into());
    }
    for (i, (p, _)) in binaries.iter().enumerate() {
        if binaries[..i].iter().any(|(q, _)| q == p) {
            return Err(format!("{}: given twice", p.folder()));
        }
    }
    let tmp = out.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(String, &[u8])> = Vec::new();
    let (xml, docs) = (model_description(), documentation());
    entries.push(("modelDescription.xml".into(), xml.as_bytes()));
    for (platform, bytes) in binaries {
        let name = format!("binaries/{}/{}", platform.folder(), platform.library_name());
        entries.push((name, bytes));
    }
    entries.push(("documentation/index.html".into(), docs.as_bytes()));
    let result = (|| {
        for (name, data) in entries {
            zip.start_file(name.as_str(), opts)
                .map_err(|e| e.to_string())?;
            zip.write_all(data).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        std::fs::rename(&tmp, out).map_err(|e| format!("{}: {e}", out.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
