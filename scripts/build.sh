#!/usr/bin/env bash
# Builds every artefact: the CLI, cpg_biped.fmu (repo root; linux64 and win64 binaries), the web bundle, and the Python
# package cpg_biped (python/, built by maturin through pip), installed in the project's venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
setup_rust
cargo build --release --workspace
setup_win64
cargo build --release -p cpg-biped-fmu --lib --target x86_64-pc-windows-gnu
./target/release/package-fmu cpg_biped.fmu linux64=target/release/libcpg_biped.so \
    win64=target/x86_64-pc-windows-gnu/release/cpg_biped.dll
if [ -d wasm ]; then
    setup_wasm
    bash scripts/build-web.sh
fi
setup_venv
"$VENV/bin/pip" install -q ./python
