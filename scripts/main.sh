#!/usr/bin/env bash
# Builds everything and runs the main job: a 20 s θ_HT walk with its gait summary.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
setup_rust
cargo build --release --workspace
./target/release/cpg-biped simulate --theta ht --duration 20
