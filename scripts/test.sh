#!/usr/bin/env bash
# Runs every test: format and lint, crate tests (physics, learner, CLI, FMU, wasm
# bindings), the Python package's pytest (python/tests), and the end-to-end tests in tests/
# (fmpy on the FMU, its win64 binary under Wine, the docs' citations, Chromium and Firefox on
# the page).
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

# The win64 binary's test: the FMU driver built for Windows, run under Wine, with the
# stand-in for the bcryptprimitives.dll that Wine 8 lacks (tests/fmu/wine).
setup_win64
setup_wine
cargo build --release -p cpg-biped-fmu-driver --target x86_64-pc-windows-gnu
x86_64-w64-mingw32-gcc -O2 -shared -o target/x86_64-pc-windows-gnu/release/bcryptprimitives.dll \
    tests/fmu/wine/bcryptprimitives.c -ladvapi32

setup_python
CPG_BIPED_FMU="$PWD/cpg_biped.fmu" CPG_BIPED_FMU3="$PWD/cpg_biped_fmi3.fmu" "$VENV/bin/python" -m pytest -q tests/fmu tests/docs python/tests \
    --ignore=python/tests/test_vector_env.py
# The vector environment and its SB3 adapter, under Gymnasium 1.x.
setup_rl
"$RL_VENV/bin/python" -m pytest -q python/tests/test_vector_env.py

if [ -d tests/web ]; then
    setup_browser
    (cd tests/web && node --test)
fi
