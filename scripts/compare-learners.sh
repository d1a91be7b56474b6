#!/usr/bin/env bash
# The learners' benchmark of docs/learners.md: every learner for ten seeds from θ ≈ 0
# (best.json tested in 100 trials of 1000 s) and from θ_HT on the 5.7° up-slope (tested on
# Table 2's terrains, 100 trials of 20 s). Writes runs/compare/{zero,slope}/ with
# results.csv, along.csv, summary.md and comparison.svg; a run already tested is kept, so an
# interrupted benchmark goes on where it stopped.
#   LEARNERS=cma-es,nac SEEDS=1-10 bash scripts/compare-learners.sh
# Wall time on 2 cores: CMA-ES ≈ 3 min a seed from zero (most of it the 1000 s tests) and
# ≈ 30 s on the slope; nac ≈ 5 min a seed; the paper's slow-td ≈ 5 min a seed of 50,000
# episodes.
set -euo pipefail
cd "$(dirname "$0")/.."
cpg=./target/release/cpg-biped
[ -x "$cpg" ] || bash scripts/build.sh
LEARNERS=${LEARNERS:-cma-es,nac,slow-td}
SEEDS=${SEEDS:-1-10}
OUT=${OUT:-runs/compare}
"$cpg" compare --task zero --learners "$LEARNERS" --seeds "$SEEDS" --out "$OUT"
"$cpg" compare --task slope --learners "$LEARNERS" --seeds "$SEEDS" --out "$OUT"
