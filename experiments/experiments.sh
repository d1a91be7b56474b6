#!/usr/bin/env bash
# The experiments of docs/results.md. Long: run on an idle machine. Outputs in runs/.
# Usage: bash experiments/experiments.sh [flat-episodes] [slope-episodes] [zero-episodes]
set -euo pipefail
cd "$(dirname "$0")/.."
FLAT=${1:-50000}
SLOPE=${2:-15000}
ZERO=${3:-50000}
B=./target/release/cpg-biped
mkdir -p runs
t() { local s=$(date +%s.%N); "$@"; echo "wall time: $(echo "$(date +%s.%N) - $s" | bc) s" >&2; }
echo "== Table 1" && t $B evaluate --table 1 | tee runs/table1.txt
echo "== Table 2" && t $B evaluate --table 2 | tee runs/table2.txt
echo "== From theta ~ 0 ($ZERO episodes)"
t $B evaluate --theta zero --variance 0.02 --limit 1000 --json | tee runs/zero-before.json
t $B train --force --learner default --from random --episodes "$ZERO" --seed 1 --out runs/from-zero --quiet
t $B evaluate --theta runs/from-zero/checkpoint.json --limit 1000 --json | tee runs/zero-after.json
echo "== Re-training with a fresh critic ($ZERO episodes)"
cp -r runs/from-zero runs/retrain
t $B train --resume runs/retrain --reset-critic --episodes "$ZERO" --quiet
t $B evaluate --theta runs/retrain/checkpoint.json --limit 1000 --json | tee runs/retrain-after.json
echo "== From theta_HT on a 5.7 deg up-slope ($SLOPE episodes)"
t $B train --force --learner default --from ht --variance 0.01 --slope 5.7 --episodes "$SLOPE" --seed 1 --out runs/slope --quiet
for s in 0 5.7 -5.7; do
  t $B evaluate --theta runs/slope/checkpoint.json --variance 0.01 --slope $s --json | tee runs/slope-eval-$s.json
done
echo "== From theta_HT on flat ground ($FLAT episodes)"
t $B train --force --learner default --from ht --variance 0.01 --episodes "$FLAT" --seed 1 --out runs/flat --quiet
for s in 0 2.9 -2.9; do
  t $B evaluate --theta runs/flat/checkpoint.json --variance 0.01 --slope $s --json | tee runs/flat-eval-$s.json
done
