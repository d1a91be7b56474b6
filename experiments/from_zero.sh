#!/usr/bin/env bash
# Learning from θ ≈ 0 to a walker (docs/ablations.md §5.6, docs/ablations.md §5.8–5.9): 200,000 episodes of the
# paper's learner (TD critic) with θ9 held at 0.1 and β = 3e-5, then 50,000 episodes from where
# the first stage ends with a second-stage critic, optionally a re-training with a fresh critic
# (the paper's Fig. 8); after each stage the test task (100 trials, limit 1000 s, θ9 = 0.01) of
# the last θ and of best.json.
# Usage: [CRITIC=lstd|td-averaged|slow-td] [RETRAIN=EPISODES] [RETRAIN_SEED=1] \
#   bash experiments/from_zero.sh [STAGE2_SEED=9] [OUT=runs/from-zero-chain] [EPISODES1=200000] [EPISODES2=50000]
# CRITIC=lstd (default, docs/ablations.md §5.6): the least-squares critic, λ = 0.99. Stage-2 seed 9 walks 900 s
#   (90 of 100 trials to 1000 s), seed 7 206 s; most other seeds 2.5-10 s.
# CRITIC=td-averaged (docs/ablations.md §5.8): eq. 14's TD critic, λ = 0.99, γ = 0.01, the actor reading its
#   weights averaged over 4,000 critic episodes. Stage-2 seed 6 walks 517 s; the other eleven
#   seeds tried 0.9-4.6 s. Its re-training (docs/ablations.md §5.9) warms the fresh critic up for 4,000
#   episodes (LSTD's, docs/ablations.md §5.7, for 1,000); `CRITIC=td-averaged RETRAIN=50000 bash
#   experiments/from_zero.sh 6` ends at 1000 s in 100 of 100 trials (RETRAIN_SEED=2 loses it).
# CRITIC=slow-td (docs/ablations.md §5.12): eq. 14's TD critic read directly by the actor, as docs/model.md §10 writes
#   the learner, at λ = 0.99 and a slow rate γ = 0.002 (the preset slow-td, here after the
#   chain's first stage). `CRITIC=slow-td RETRAIN=50000 bash experiments/from_zero.sh 6` walks
#   5.5 s after stage 2 and 987 s after the re-training (97 of 100 trials to 1000 s); seed 9
#   4.2 s, then 85.7 s. Its re-training warms the fresh critic up for 4,000 episodes.
# About 20 min for stage 1 on an idle 2-core machine (reused if already there), 6-24 min for
# stage 2, 13 min per 50,000 re-training episodes.
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-9} out=${2:-runs/from-zero-chain} episodes1=${3:-200000} episodes2=${4:-50000}
critic=${CRITIC:-lstd} retrain=${RETRAIN:-0} retrain_seed=${RETRAIN_SEED:-1}
B=./target/release/cpg-biped
held='"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":3e-5'
case "$critic" in
  # Re-training: LSTD's learner is stage 2's (a 1,000-episode warm-up); the averaged TD
  # critic's is the preset averaged-td, slow-td's slow-td-retrain (both a 4,000-episode warm-up).
  lstd) options='"lstd_critic":true,"trace_decay":0.99' retrain_learner="$out/stage2-lstd.json" ;;
  td-averaged) options='"trace_decay":0.99,"critic_rate":0.01,"critic_averaging_episodes":4000'
    retrain_learner=averaged-td ;;
  slow-td) options='"trace_decay":0.99,"critic_rate":0.002' retrain_learner=slow-td-retrain ;;
  *) echo "CRITIC must be lstd, td-averaged or slow-td, not '$critic'" >&2; exit 2 ;;
esac
case "$retrain" in
  '' | *[!0-9]*) echo "RETRAIN must be a whole number of episodes, not '$retrain'" >&2; exit 2 ;;
esac
cargo build -q --release -p cpg-biped-cli
mkdir -p "$out"
echo "{$held}" > "$out/stage1.json"
echo "{$options,$held,\"critic_warmup_episodes\":1000}" > "$out/stage2-$critic.json"
test_task() {
  for f in checkpoint best; do
    [ -f "$1/$f.json" ] || continue
    echo "$1/$f.json: $($B evaluate --theta "$1/$f.json" --variance 0.01 --limit 1000)"
  done
}
if [ ! -f "$out/stage1/checkpoint.json" ]; then
  $B train --force --from random --episodes "$episodes1" --seed 2 --out "$out/stage1" --learner "$out/stage1.json"
fi
suffix=$([ "$critic" = lstd ] || echo "-$critic")
stage2="$out/stage2$suffix-seed$seed"
$B train --force --from "$out/stage1/checkpoint.json" --variance 0.1 --episodes "$episodes2" --seed "$seed" \
  --out "$stage2" --learner "$out/stage2-$critic.json"
test_task "$stage2"
if [ "$retrain" -gt 0 ]; then
  stage3="$stage2-retrain-seed$retrain_seed"
  $B train --force --from "$stage2/checkpoint.json" --variance 0.1 --episodes "$retrain" --seed "$retrain_seed" \
    --out "$stage3" --learner "$retrain_learner"
  test_task "$stage3"
fi
