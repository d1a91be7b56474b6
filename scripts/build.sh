#!/usr/bin/env bash
# Builds every artefact: the CLI, cpg_biped.fmu (repo root), the web bundle, and the Python
# package cpg_biped (python/, built by maturin through pip), installed in the project's venv.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
setup_rust
cargo build --release --workspace
./target/release/package-fmu target/release/libcpg_biped.so cpg_biped.fmu
if [ -d wasm ]; then
    setup_wasm
    bash scripts/build-web.sh
fi
setup_venv
"$VENV/bin/pip" install -q ./python
