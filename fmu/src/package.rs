//! Writes the .fmu archive: modelDescription.xml, the shared library and the documentation.

use crate::xml::{documentation, model_description, MODEL_IDENTIFIER};
use std::io::Write;
use std::path::Path;

/// Zips `shared_library` (the bytes of libcpg_biped.so) into `out` atomically.
pub fn write_fmu(shared_library: &[u8], out: &Path) -> Result<(), String> {
    let tmp = out.with_extension("fmu.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, Vec<u8>); 3] = [
        (
            "modelDescription.xml".into(),
            model_description().into_bytes(),
        ),
        (
            format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
            shared_library.to_vec(),
        ),
        (
            "documentation/index.html".into(),
            documentation().into_bytes(),
        ),
    ];
    let result = (|| {
        for (name, data) in entries {
            zip.start_file(name.as_str(), opts)
                .map_err(|e| e.to_string())?;
            zip.write_all(&data).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        std::fs::rename(&tmp, out).map_err(|e| format!("{}: {e}", out.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
