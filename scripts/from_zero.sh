#!/usr/bin/env bash
# Learning from θ ≈ 0 to a walker in two stages (docs/results.md §3.8): 200,000 episodes of
# the paper's learner (TD critic) with θ9 held at 0.1 and β = 3e-5, then 50,000 episodes with
# the least-squares critic (LSTD, λ = 0.99) from where the first stage ends; then the test
# task (100 trials, limit 1000 s, θ9 = 0.01) of the last θ and of best.json.
# Usage: bash scripts/from_zero.sh [STAGE2_SEED=9] [OUT=runs/from-zero-chain] [EPISODES1=200000] [EPISODES2=50000]
# Stage-2 seed 9 walks 900 s (90 of 100 trials to 1000 s), seed 7 206 s; most other seeds
# 2.5-10 s. About 45 min on an idle 2-core machine; stage 1 is reused if already there.
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-9} out=${2:-runs/from-zero-chain} episodes1=${3:-200000} episodes2=${4:-50000}
B=./target/release/cpg-biped
cargo build -q --release -p cpg-biped-cli
mkdir -p "$out"
echo '{"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":3e-5}' > "$out/stage1.json"
echo '{"lstd_critic":true,"trace_decay":0.99,"variance_floor":0.1,"variance_ceiling":0.1,"critic_warmup_episodes":1000,"actor_rate":3e-5}' > "$out/stage2.json"
if [ ! -f "$out/stage1/checkpoint.json" ]; then
  $B train --from random --episodes "$episodes1" --seed 2 --out "$out/stage1" --learner "$out/stage1.json"
fi
stage2="$out/stage2-seed$seed"
$B train --from "$out/stage1/checkpoint.json" --variance 0.1 --episodes "$episodes2" --seed "$seed" \
  --out "$stage2" --learner "$out/stage2.json"
for f in checkpoint best; do
  [ -f "$stage2/$f.json" ] || continue
  echo "$f.json: $($B evaluate --theta "$stage2/$f.json" --variance 0.01 --limit 1000)"
done
