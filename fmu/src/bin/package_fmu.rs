//! Writes cpg_biped.fmu: modelDescription.xml, binaries/linux64/cpg_biped.so and
//! documentation/index.html. Usage: package-fmu `[SHARED_LIBRARY] [OUTPUT.fmu]`
//! (defaults: target/release/libcpg_biped.so, cpg_biped.fmu).

use cpg_biped::package::write_fmu;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let lib = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "target/release/libcpg_biped.so".into()),
    );
    let out = PathBuf::from(args.next().unwrap_or_else(|| "cpg_biped.fmu".into()));
    let result = std::fs::read(&lib)
        .map_err(|e| {
            format!(
                "shared library {}: {e} (build it with `cargo build --release -p cpg-biped-fmu`)",
                lib.display()
            )
        })
        .and_then(|so| write_fmu(&so, &out));
    match result {
        Ok(()) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
