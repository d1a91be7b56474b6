//! Writes cpg_biped.fmu: modelDescription.xml, binaries/linux64/cpg_biped.so and
//! documentation/index.html. Usage: package-fmu [SHARED_LIBRARY] [OUTPUT.fmu]
//! (defaults: target/release/libcpg_biped.so, cpg_biped.fmu).

use cpg_biped::xml::{documentation, model_description, MODEL_IDENTIFIER};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

fn run() -> Result<PathBuf, String> {
    let mut args = std::env::args().skip(1);
    let lib = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "target/release/libcpg_biped.so".into()),
    );
    let out = PathBuf::from(args.next().unwrap_or_else(|| "cpg_biped.fmu".into()));
    let so = std::fs::read(&lib).map_err(|e| {
        format!(
            "shared library {}: {e} (build it with `cargo build --release -p cpg-biped-fmu`)",
            lib.display()
        )
    })?;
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
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), so),
        (
            "documentation/index.html".into(),
            documentation().into_bytes(),
        ),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    std::fs::rename(&tmp, &out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

fn main() -> ExitCode {
    match run() {
        Ok(out) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
