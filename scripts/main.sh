#!/usr/bin/env bash
# Builds everything (CLI, cpg_biped.fmu, web bundle) and runs the main job: a 20 s θ_HT
# walk with its gait summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./target/release/cpg-biped simulate --theta ht --duration 20
