//! Writes cpg_biped.fmu (FMI 2.0) or, with `--fmi 3`, cpg_biped_fmi3.fmu (FMI 3.0):
//! modelDescription.xml, a shared library per platform and documentation/index.html.
//!
//! Usage: `package-fmu [--fmi 2|3] OUTPUT.fmu PLATFORM=LIBRARY...`, e.g.
//! `package-fmu cpg_biped.fmu linux64=target/release/libcpg_biped.so
//! win64=target/x86_64-pc-windows-gnu/release/cpg_biped.dll`.

use cpg_biped::package::{write_archive, FmiVersion, Platform};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: package-fmu [--fmi 2|3] OUTPUT.fmu PLATFORM=LIBRARY... (PLATFORM: linux64, win64)";

fn run() -> Result<PathBuf, String> {
    let mut args = std::env::args().skip(1).peekable();
    let mut version = FmiVersion::V2;
    if args.peek().map(String::as_str) == Some("--fmi") {
        args.next();
        let v = args.next().ok_or(format!("--fmi: give 2 or 3; {USAGE}"))?;
        version = v.parse().map_err(|e| format!("--fmi: {e}"))?;
    }
    let out = PathBuf::from(args.next().ok_or(USAGE)?);
    let mut binaries = Vec::new();
    for arg in args {
        let (platform, lib) = arg
            .split_once('=')
            .ok_or_else(|| format!("`{arg}`: expected PLATFORM=LIBRARY; {USAGE}"))?;
        let platform: Platform = platform.parse().map_err(|e| format!("`{arg}`: {e}"))?;
        let bytes = std::fs::read(lib).map_err(|e| {
            format!(
                "{} library {lib}: {e} (scripts/build.sh builds it)",
                platform.folder()
            )
        })?;
        binaries.push((platform, bytes));
    }
    if binaries.is_empty() {
        return Err(format!("no library given; {USAGE}"));
    }
    write_archive(version, &binaries, &out)?;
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
