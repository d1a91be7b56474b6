#!/usr/bin/env bash
# Runs every test: format and lint, crate tests (physics, learner, CLI, FMU, wasm
# bindings), the Python package's pytest (python/tests), and the end-to-end tests in tests/
# (fmpy on the FMU, the docs' citations, Chromium and Firefox on the page).
# Installs what a fresh machine lacks first.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
bash scripts/build.sh
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -q -- -D warnings
cargo test --release --workspace
# The bindings in wasm, in Node (.cargo/config.toml's runner): bit-identical to the native
# golden trajectory.
cargo test --release -p cpg-biped-wasm --target wasm32-unknown-unknown

setup_python
CPG_BIPED_FMU="$PWD/cpg_biped.fmu" "$VENV/bin/python" -m pytest -q tests/fmu tests/docs python/tests

if [ -d tests/web ]; then
    setup_browser
    (cd tests/web && node --test)
fi
