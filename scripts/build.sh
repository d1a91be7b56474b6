#!/usr/bin/env bash
# Builds every artefact: the CLI, cpg_biped.fmu and cpg_biped_fmi3.fmu (repo root; FMI 2.0
# and 3.0, linux64 and win64 binaries), the web bundle, and the Python
# package cpg_biped (python/, built by maturin through pip), installed in the project's venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
setup_rust
cargo build --release --workspace
setup_win64
cargo build --release -p cpg-biped-fmu --lib --target x86_64-pc-windows-gnu
# One library serves both APIs: cpg_biped.fmu (FMI 2.0) and cpg_biped_fmi3.fmu (FMI 3.0).
libs=(linux64=target/release/libcpg_biped.so win64=target/x86_64-pc-windows-gnu/release/cpg_biped.dll)
./target/release/package-fmu cpg_biped.fmu "${libs[@]}"
./target/release/package-fmu --fmi 3 cpg_biped_fmi3.fmu "${libs[@]}"
if [ -d wasm ]; then
    setup_wasm
    bash scripts/build-web.sh
fi
setup_venv
"$VENV/bin/pip" install -q ./python
