#!/usr/bin/env bash
# Runs every test: crate tests (physics, learner, FMU, wasm bindings) and the end-to-end
# tests in tests/. Installs what a fresh machine lacks first.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
setup_rust
cargo fmt --all -- --check
cargo clippy --release --workspace --all-targets -q -- -D warnings
cargo test --release --workspace
