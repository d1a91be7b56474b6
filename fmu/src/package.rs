//! Writes the .fmu archives, FMI 2.0 and 3.0: modelDescription.xml, one shared library per
//! platform (the same library serves both APIs) and the documentation.

use crate::fmi2_xml::{documentation, model_description, MODEL_IDENTIFIER};
use crate::fmi3_xml::{documentation3, model_description3};
use std::io::Write;
use std::path::Path;

/// The FMI version of an archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl std::str::FromStr for FmiVersion {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "2" => Ok(FmiVersion::V2),
            "3" => Ok(FmiVersion::V3),
            _ => Err(format!("expected an FMI version, 2 or 3, got `{s}`")),
        }
    }
}

/// The platforms an FMU can carry a binary for (`binaries/<platform>/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
}

impl Platform {
    pub const ALL: [Platform; 2] = [Platform::Linux64, Platform::Win64];

    /// The platform's name in FMI 2.0, and on package-fmu's command line.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
        }
    }

    /// The folder under `binaries/`, as each standard names the platform (FMI 2.0:
    /// `linux64`; FMI 3.0: `x86_64-linux`).
    pub fn folder_in(self, version: FmiVersion) -> &'static str {
        match (version, self) {
            (FmiVersion::V2, p) => p.folder(),
            (FmiVersion::V3, Platform::Linux64) => "x86_64-linux",
            (FmiVersion::V3, Platform::Win64) => "x86_64-windows",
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

/// Zips the FMI 2.0 FMU: the shared libraries (each platform's bytes, at most one each) into
/// `out`, atomically.
pub fn write_fmu(binaries: &[(Platform, Vec<u8>)], out: &Path) -> Result<(), String> {
    write_archive(FmiVersion::V2, binaries, out)
}

/// Zips the FMU of FMI `version` into `out`, atomically.
pub fn write_archive(
    version: FmiVersion,
    binaries: &[(Platform, Vec<u8>)],
    out: &Path,
) -> Result<(), String> {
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
    let (xml, docs) = match version {
        FmiVersion::V2 => (model_description(), documentation()),
        FmiVersion::V3 => (model_description3(), documentation3()),
    };
    entries.push(("modelDescription.xml".into(), xml.as_bytes()));
    for (platform, bytes) in binaries {
        let folder = platform.folder_in(version);
        let name = format!("binaries/{folder}/{}", platform.library_name());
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
