#!/usr/bin/env bash
# The ablations of docs/ablations.md, by its topics:
#   bash experiments/ablations.sh [TOPIC...]
# TOPIC is slope-form, posture, constants, feedback-timing, critics, picks or slopes (§1–§7);
# no TOPIC runs them all, in that order. picks and slopes read runs that critics writes.
# Long (≈ 57 h on 2 cores for all): run on an idle machine after scripts/main.sh.
# Outputs in runs/ablations/; one summary line per run in runs/ablations/summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
B=./target/release/cpg-biped
OUT=runs/ablations
mkdir -p "$OUT"
FIX='"variance_floor":0.01,"variance_ceiling":0.01'
F01='"variance_floor":0.1,"variance_ceiling":0.1'
LSTD='"lstd_critic":true,"trace_decay":0.99'
TURNED=--leg-offsets=-0.08,-0.04
THETA19=0.33,1.54,0.15,0.75,0.45,0.74,0.34,3.02
# The preset slow-td's members but its 1,000-episode warm-up, for files that change that or more.
SLOW_TD='"trace_decay":0.99,"critic_rate":0.002,"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":3e-5'
# Model options of every test in walk1000 and along, and of slow_retrain's training (none:
# docs/model.md's model); a run trained with model options is tested and re-trained with the same
# ones (evaluate and train refuse a θ file from another model).
TEST_MODEL=()

# slope NAME SEED JSON: 15,000 episodes from θ_HT on the 5.7° up-slope, then the test tasks.
slope() {
  local d="$OUT/slope-$1-seed$2"
  mkdir -p "$d" && echo "{$3}" > "$d/learner.json"
  $B train --force --from ht --variance 0.01 --slope 5.7 --episodes 15000 --seed "$2" --out "$d" \
    --learner "$d/learner.json" --quiet
  local line="slope $1 seed $2:"
  for s in 0 5.7 -5.7; do
    line="$line $s°=$($B evaluate --theta "$d/checkpoint.json" --variance 0.01 --slope $s --json \
      | python3 -c 'import json,sys; print(json.load(sys.stdin)["successes"])')"
  done
  echo "$line" | tee -a "$OUT/summary.txt"
}
# zero NAME JSON [SEED] [EPISODES]: from θ ≈ 0 (default 50,000 episodes), then the 1000 s test.
zero() {
  local d="$OUT/zero-$1"
  mkdir -p "$d" && echo "{$2}" > "$d/learner.json"
  $B train --force --from random --episodes "${4:-50000}" --seed "${3:-1}" --out "$d" \
    --learner "$d/learner.json" --quiet
  echo "zero $1: $($B evaluate --theta "$d/checkpoint.json" --limit 1000 --json)" | tee -a "$OUT/summary.txt"
}
from19() {
  local d="$OUT/from19-$1-seed$2"
  mkdir -p "$d" && echo "{$3}" > "$d/learner.json"
  $B train --force --from "$THETA19" --variance 0.1 --episodes 50000 --seed "$2" --out "$d" \
    --learner "$d/learner.json" --quiet
  echo "from19 $1 seed $2: $($B evaluate --theta "$d/checkpoint.json" --variance 0.01 --limit 1000 --json)" \
    | tee -a "$OUT/summary.txt"
}
# warmup: the warm-up of $WARMUP critic-only episodes (default 1,000) and β = 3e-5.
warmup() { echo "\"critic_warmup_episodes\":${WARMUP:-1000},\"actor_rate\":3e-5"; }
# chain NAME SEED CRITIC: the second stage with the critic options CRITIC (JSON members),
# θ9 fixed at 0.1 and the warm-up ($WARMUP); test tasks of its last θ and its best window.
chain() {
  local d="$OUT/chain-$1-seed$2"
  mkdir -p "$d" && echo "{$3,$F01,$(warmup)}" > "$d/learner.json"
  $B train --force --from "$OUT/zero-fixed01-b3e-5-200k-seed2/checkpoint.json" --variance 0.1 \
    --episodes 50000 --seed "$2" --out "$d" --learner "$d/learner.json" --quiet
  echo "chain $1 seed $2: $($B evaluate --theta "$d/checkpoint.json" --variance 0.01 --limit 1000 --json)" \
    | tee -a "$OUT/summary.txt"
  echo "chain $1 seed $2 best window: $($B evaluate --theta "$d/best.json" --variance 0.01 --limit 1000 --json)" \
    | tee -a "$OUT/summary.txt"
}
# walk1000 LABEL DIR: the 1000 s test task (θ9 = 0.01) of DIR's last θ and of its best window,
# one summary line each ("LABEL checkpoint: …", "LABEL best: …").
walk1000() {
  for f in checkpoint best; do
    echo "$1 $f: $($B evaluate --theta "$2/$f.json" --variance 0.01 --limit 1000 --json "${TEST_MODEL[@]}")" \
      | tee -a "$OUT/summary.txt"
  done
}
# retrain NAME THETA_FILE EPISODES [SEED]: re-training (Fig. 8) with a fresh critic, the critic
# options $CRITIC (default: LSTD) and $WARMUP; seed 1 unless given.
retrain() {
  local d="$OUT/retrain-$1"
  mkdir -p "$d" && echo "{${CRITIC:-$LSTD},$F01,$(warmup)}" > "$d/learner.json"
  $B train --force --from "$2" --variance 0.1 --episodes "$3" --seed "${4:-1}" --out "$d" \
    --learner "$d/learner.json" --quiet
  walk1000 "retrain $1" "$d"
}
# terrains LABEL THETA [ARGS...]: THETA on level ground and on ±2.9° and ±5.7° (100 trials, 20 s).
terrains() {
  for sl in 0 2.9 -2.9 5.7 -5.7; do
    echo "$1 slope $sl: $($B evaluate --theta "$2" --variance 0.01 --slope "$sl" "${@:3}" --json)" \
      | tee -a "$OUT/summary.txt"
  done
}
# fromht NAME SEED SLOPE EPISODES [ARGS...]: from θ_HT with the critic options $CRITIC
# (default: LSTD), θ9 fixed at 0.1 and the warm-up; every test terrain.
fromht() {
  local d="$OUT/fromht-$1-seed$2"
  mkdir -p "$d" && echo "{${CRITIC:-$LSTD},$F01,$(warmup)}" > "$d/learner.json"
  $B train --force --from ht --variance 0.1 --slope "$3" --episodes "$4" --seed "$2" --out "$d" \
    --learner "$d/learner.json" --quiet "${@:5}"
  for f in checkpoint best; do terrains "fromht $1 seed $2 $f" "$d/$f.json" "${@:5}"; done
}
# averaged M: eq. 14's critic at λ = 0.99, γ = 0.01, the actor reading r̄ over M critic episodes.
averaged() { echo "\"trace_decay\":0.99,\"critic_rate\":0.01,\"critic_averaging_episodes\":$1"; }
# retrain_w NAME THETA_FILE EPISODES [SEED]: retrain with "W", the averaged critic (M = 4,000)
# and 4,000 warm-up episodes.
retrain_w() { CRITIC="$(averaged 4000)" WARMUP=4000 retrain "$@"; }
# retrain_best CHAIN SEED RETRAIN_SEED: CHAIN is td-averaged4000 or td-averaged4000-warmup4000.
retrain_best() { retrain_w "$1-chain-seed$2-best-seed$3" "$OUT/chain-$1-seed$2/best.json" 50000 "$3"; }
# along DIR [NAME EXTRA_FLAGS...]: the screen (output DIR/NAME.txt, default along.txt), then the
# pick's 1000 s test.
along() {
  local d=$1 name=${2:-along}
  shift $(($# < 2 ? $# : 2))
  $B evaluate --along "$d" --every 1000 --trials 20 --limit 100 --seed 11 "${TEST_MODEL[@]}" "$@" \
    > "$d/$name.txt"
  echo "$name $d: $($B evaluate --theta "$d/tested.json" --limit 1000 --json "${TEST_MODEL[@]}")" \
    | tee -a "$OUT/summary.txt"
}
# each_run "RETRAIN_SEEDS" COMMAND...: COMMAND DIR for every chain run and its best-window
# re-trainings with those seeds that exist.
each_run() {
  local seeds=$1 chain seed s d dirs
  shift
  for chain in td-averaged4000-warmup4000 td-averaged4000; do
    for seed in 1 2 3 4 5 6 7 8 9 10 11 12; do
      dirs=("$OUT/chain-$chain-seed$seed")
      for s in $seeds; do dirs+=("$OUT/retrain-$chain-chain-seed$seed-best-seed$s"); done
      for d in "${dirs[@]}"; do
        if [ -d "$d" ]; then "$@" "$d"; fi
      done
    done
  done
}
finals() { along "$1" finals --finalists 5 --final-limit 1000 --final-seed 12; }
# slow_retrain FROM DIR: Fig. 8's re-training of the θ file FROM into DIR (the preset
# slow-td-retrain: slow-td with a 4,000-episode warm-up; in the model of $TEST_MODEL, as FROM's
# run), the 1000 s tests of DIR's last θ and best window, and the pick by walking with its test.
slow_retrain() {
  $B train --force --from "$1" --variance 0.1 --episodes 50000 --seed 1 --out "$2" \
    --learner slow-td-retrain --quiet "${TEST_MODEL[@]}"
  walk1000 "slow-td retrain $2" "$2"
  along "$2"
}
# slowtd NAME SEED SLOPE EPISODES [ARGS...]: from θ_HT with the preset slow-td (or the learner
# $LEARNER); every test terrain.
slowtd() {
  local d="$OUT/slowtd-$1-seed$2"
  $B train --force --from ht --variance 0.1 --slope "$3" --episodes "$4" --seed "$2" --out "$d" \
    --learner "${LEARNER:-slow-td}" --quiet "${@:5}"
  for f in checkpoint best; do terrains "slowtd $1 seed $2 $f" "$d/$f.json" "${@:5}"; done
}

# §1: slope form and start.
slope_form() {
  # §1.1: Tables 1 and 2 with the slope starting further ahead.
  for xs in 0.5 2 4 8; do
    for t in 1 2; do
      echo "slope start $xs m, table $t: $($B evaluate --table $t --slope-start $xs --json)"
    done
  done | tee "$OUT/slope-start.txt"
  # §1.1: the same tables against the slope start and the test seed (≈ 45 min).
  for seed in 1 2 3; do
    for xs in 0.5 1 1.5 2 2.5 3 3.5 4 5 6 8; do
      for t in 1 2; do
        echo "turned posture, slope start $xs m, seed $seed, table $t: $($B evaluate --table $t \
          --leg-offsets=-0.08,-0.04 --slope-start $xs --seed $seed --json)"
      done
    done
  done | tee "$OUT/slope-start-turned.txt"
  for seed in 4 5 6; do
    for t in 1 2; do
      echo "turned posture, slope start 3 m, seed $seed, table $t: $($B evaluate --table $t \
        --leg-offsets=-0.08,-0.04 --slope-start 3 --seed $seed --json)"
    done
  done | tee -a "$OUT/slope-start-turned.txt"
  # §1.2–1.3: the same tables with the slopes made by tilting gravity, from both postures.
  for t in 1 2; do
    for lo in 0,0 -0.08,-0.04; do
      echo "incline, leg offsets $lo, table $t: $($B evaluate --table $t --incline --leg-offsets=$lo --json)" \
        | tee -a "$OUT/summary.txt"
      echo "incline, angles from gravity, leg offsets $lo, table $t: $($B evaluate --table $t --incline --angles-from gravity --leg-offsets=$lo --json)" \
        | tee -a "$OUT/summary.txt"
    done
  done
  # §1.6: how θ_HT and θ_RL^slope meet the 5.7° up-slope, stride by stride,
  # on level ground, the height profile from 3 m and the incline, from both postures, and §7.1's
  # seed 5 (learnt on that slope) from Taga's posture (≈ 4 min).
  for theta in ht rl-slope; do
    CPG_BIPED="$B" python3 experiments/uphill_gait.py "$theta" 50 | tee -a "$OUT/summary.txt"
    CPG_BIPED="$B" python3 experiments/uphill_gait.py "$theta" 50 "$TURNED" | tee -a "$OUT/summary.txt"
  done
  CPG_BIPED="$B" python3 experiments/uphill_gait.py 2.53,1.16,2.58,2.55,2.44,1.47,2.89,1.43 50 |
    tee -a "$OUT/summary.txt"
  # §1.7: the paper's three θ on slopes from +1° to −14°, both postures
  # (72 test tasks, ≈ 8 min).
  for lo in "$TURNED" ""; do
    for theta in ht rl-flat rl-slope; do
      for slope in 1 2 2.9 4 5.7 -2.9 -5.7 -8.5 -10 -11 -12 -14; do
        echo "slope profile, $theta, ${lo:-Taga posture}, $slope°: $($B evaluate \
          --theta $theta --slope $slope $lo --json)"
      done
    done
  done | tee -a "$OUT/summary.txt"
  # §1.8: both tables on a finite ramp, level again after L m (≈ 15 min).
  cargo build --release -q -p cpg-biped-core --example finite_slope
  R=./target/release/examples/finite_slope
  { $R 1000,1,2,3,4,5 turned 1; $R 3,4 turned 2; $R 2,3,5 model 1; } | tee -a "$OUT/summary.txt"
}

# §2: posture and perturbation.
posture() {
  # The calibration grid (§2.1) and the tables from the turned posture (§2.2).
  cargo run --release -q -p cpg-biped-core --example calibrate -- 0.002,0.01,0.02,0.03 0,0.003,0.005,0.01,0.1 | tee -a "$OUT/summary.txt"
  for theta in rl-flat ht rl-slope; do
    cargo run --release -q -p cpg-biped-core --example posture_map -- $theta 0.08 9 0.01 20 20 | tee -a "$OUT/summary.txt"
  done
  # §2.2: Tables 1 and 2 from the turned posture.
  for t in 1 2; do
    echo "turned posture, table $t: $($B evaluate --table $t --leg-offsets=-0.08,-0.04 --json)" \
      | tee -a "$OUT/summary.txt"
  done
  # §2.3: the two calibrated unknowns, the perturbation's range and θ9,
  # from the turned posture, and the slope starting under the front foot (≈ 25 min).
  for pv in 0.01,0.003 0.01,0.01 0.01,0.03 0.01,0.1 0.02,0.1 0.04,0.003 0.04,0.01 0.04,0.03 \
    0.06,0.003 0.06,0.01 0.06,0.03 0.1,0.003 0.1,0.01 0.1,0.03; do
    for t in 1 2; do
      echo "turned posture, perturbation ${pv%,*}, variance ${pv#*,}, table $t: $($B evaluate \
        --table $t "$TURNED" --perturbation "${pv%,*}" --variance "${pv#*,}" --json)"
    done
  done | tee -a "$OUT/summary.txt"
  for xs in 0 0.2; do
    for t in 1 2; do
      echo "turned posture, slope start $xs m, table $t: $($B evaluate --table $t "$TURNED" \
        --slope-start $xs --json)"
    done
  done | tee -a "$OUT/summary.txt"
  # §2.4: does the rounding of the printed θ_RL^flat and θ_RL^slope explain
  # their cells? 30 draws within ±0.005 of each, both postures.
  for lo in "" "$TURNED"; do
    CPG_BIPED=$B python3 experiments/theta_rounding.py rl-flat 1.46,0.96,1.39,1.49,2.73,1.33,2.72,1.23 30 $lo \
      | tee -a "$OUT/summary.txt"
    CPG_BIPED=$B python3 experiments/theta_rounding.py rl-slope 1.51,1.00,2.55,1.51,1.66,1.39,2.87,1.47 30 $lo \
      | tee -a "$OUT/summary.txt"
  done
}

# §3: constants.
constants() {
  # §3.1: the twelve cells against the tonic drive u0, both slope forms.
  for u0 in 4.5 4.75 5 5.25 5.5 5.75 6 6.5; do
    for form in "" "$TURNED" "$TURNED --incline"; do
      for table in 1 2; do
        echo "u0 $u0 $form table $table" | tee -a "$OUT/summary.txt"
        $B evaluate --table "$table" --u0 "$u0" $form | tee -a "$OUT/summary.txt"
      done
    done
  done
  # §3.2: the twelve cells against the RK4 step and the knee stop; the
  # as-printed stop also with one perturbation draw per leg (no knee starts past the stop).
  for model in "--dt 5e-5" "--dt 1e-5 --knee-stop as-printed"; do
    for table in 1 2; do
      echo "$model table $table, turned" | tee -a "$OUT/summary.txt"
      $B evaluate --table "$table" $model "$TURNED" | tee -a "$OUT/summary.txt"
    done
  done
  for knee in smooth as-printed; do
    for slope in 0 2.9 5.7; do
      cargo run -q --release -p cpg-biped-core --example calibrate -- 0.02 0.01 "$slope" legs "$knee" \
        | sed "s/^/$knee: /" | tee -a "$OUT/summary.txt"
    done
  done
  # §3.3: the twelve cells against the fall height, both postures.
  for height in 0.5 0.6 0.8 0.9; do
    for table in 1 2; do
      echo "fall height $height table $table" | tee -a "$OUT/summary.txt"
      $B evaluate --table "$table" --fall-height "$height" | tee -a "$OUT/summary.txt"
      echo "fall height $height table $table, turned" | tee -a "$OUT/summary.txt"
      $B evaluate --table "$table" --fall-height "$height" "$TURNED" | tee -a "$OUT/summary.txt"
    done
  done
  # §3.4: each of Taga's constants scaled by 0.8 and 1.25 (≈ 10 min per
  # posture, ≈ 11 min down the slope), and the two torque gains that open the 5.7° up-slope
  # with both tables whole (≈ 15 min).
  S=./target/release/examples/sensitivity
  cargo build --release -q -p cpg-biped-core --example sensitivity
  $S 0.8,1.25 50 | tee -a "$OUT/summary.txt"
  $S 0.8,1.25 50 turned | tee -a "$OUT/summary.txt"
  $S down 0.8,1.25 50 turned | tee -a "$OUT/summary.txt"
  $S tables 1.1,1.2,1.25,1.3,1.4 100 turned hip_flexor | tee -a "$OUT/summary.txt"
  $S tables 0.7,0.75,0.8,0.85,0.9 100 turned knee_flexor | tee -a "$OUT/summary.txt"
  # §3.5: directions in θ on level ground and ±2.9°, ±5.7°, turned posture:
  # the paper's learnt direction from θ_HT and beyond, θ1 × θ4 on θ_RL^slope, and θ1 and θ4 of
  # each paper θ scaled together (≈ 3 + 8 + 9 min).
  D=experiments/theta_directions.py
  CPG_BIPED="$B" python3 $D line ht rl-slope 0,0.5,1,1.5,2,2.5,3 "$TURNED" | tee -a "$OUT/summary.txt"
  CPG_BIPED="$B" python3 $D grid rl-slope 1,4 1.51,2,2.5,3 "$TURNED" | tee -a "$OUT/summary.txt"
  for theta in ht rl-flat rl-slope; do
    CPG_BIPED="$B" python3 $D scale "$theta" 1,4 1,1.2,1.33,1.5,1.67 "$TURNED" |
      tee -a "$OUT/summary.txt"
  done
}

# §4: the feedback timing patch, applied in a scratch worktree; one run of both tables per
# reading and posture (test seeds 2 and 3 too, from the turned posture).
feedback_timing() {
  local w="$OUT/feedback-timing-worktree"
  rm -rf "$w" && git worktree prune && git worktree add --detach "$w" HEAD
  git -C "$w" apply "$PWD/experiments/patches/feedback-timing.patch"
  (cd "$w" && cargo build --release -q -p cpg-biped-cli)
  for reading in CPG_CONT_FB CPG_INST_RATE CPG_DELAY; do
    for model in "" "$TURNED"; do
      for t in 1 2; do
        echo "$reading ${model:-Taga} table $t: $(env "$reading=1" "$w/target/release/cpg-biped" \
          evaluate --table $t $model --json)" | tee -a "$OUT/summary.txt"
      done
    done
  done
  git worktree remove --force "$w"
}

# §5: critics and learner settings.
critics() {
  slope b1e-5 1 "$FIX"
  slope b3e-6 1 "$FIX,\"actor_rate\":3e-6"
  slope b1e-6 1 "$FIX,\"actor_rate\":1e-6"
  slope l98 1 "$FIX,\"trace_decay\":0.98"
  for seed in 1 2 3 4; do slope warmup3k "$seed" "$FIX,\"critic_warmup_episodes\":3000"; done
  slope warmup3k-b3e-6 1 "$FIX,\"critic_warmup_episodes\":3000,\"actor_rate\":3e-6"
  for seed in 1 2; do
    slope warmup5k-g01-b3e-6 "$seed" "$FIX,\"critic_warmup_episodes\":5000,\"critic_rate\":0.01,\"actor_rate\":3e-6"
  done
  slope warmup3k-theta9-learnt 1 '"critic_warmup_episodes":3000'
  for seed in 1 2; do
    slope theta9-01-warmup3k "$seed" '"variance_floor":0.1,"variance_ceiling":0.1,"critic_warmup_episodes":3000'
  done
  zero warmup3k '"critic_warmup_episodes":3000'
  zero fixed002-warmup3k '"critic_warmup_episodes":3000,"variance_floor":0.02,"variance_ceiling":0.02'
  zero fixed01-b1e-4 '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":1e-4'
  zero fixed01-b1e-3 '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":1e-3'
  zero fixed01-b1e-4-seed2 '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":1e-4' 2
  zero fixed01-b1e-4-decay25k '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":1e-4,"actor_rate_decay_episodes":25000' 1 100000
  for seed in 1 2; do
    zero fixed01-b1e-4-step1e-3-seed$seed '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":1e-4,"max_actor_step":1e-3' $seed
  done
  for seed in 1 2; do
    zero fixed01-b3e-5-100k-seed$seed '"variance_floor":0.1,"variance_ceiling":0.1,"actor_rate":3e-5' $seed 100000
    d="$OUT/zero-fixed01-b3e-5-200k-seed$seed"
    rm -rf "$d" && cp -r "$OUT/zero-fixed01-b3e-5-100k-seed$seed" "$d"
    $B train --resume "$d" --episodes 100000 --quiet
    echo "zero fixed01-b3e-5-200k-seed$seed: $($B evaluate --theta "$d/checkpoint.json" --limit 1000 --json)" \
      | tee -a "$OUT/summary.txt"
  done
  zero natural-b1e-3 '"natural_gradient":true,"actor_rate":0.001'
  zero natural-fixed01-b1e-3 '"natural_gradient":true,"actor_rate":0.001,"variance_floor":0.1,"variance_ceiling":0.1'
  zero natural-fixed01-b3e-4 '"natural_gradient":true,"actor_rate":0.0003,"variance_floor":0.1,"variance_ceiling":0.1'
  F01='"variance_floor":0.1,"variance_ceiling":0.1'
  zero fall10 '"fall_penalty":10' 1 48600
  zero fall10-fixed01-b3e-5 "\"fall_penalty\":10,$F01,\"actor_rate\":3e-5"
  zero fall10-fixed01-b1e-4 "\"fall_penalty\":10,$F01,\"actor_rate\":1e-4" 1 36000
  LSTD='"lstd_critic":true,"trace_decay":0.99'
  zero lstd-fixed01-b3e-5 "$LSTD,$F01,\"critic_warmup_episodes\":500,\"actor_rate\":3e-5"
  zero lstd-fixed01-b3e-4 "$LSTD,$F01,\"critic_warmup_episodes\":500,\"actor_rate\":3e-4"
  # §5.5: the LSTD critic in the loop on the slope.
  slope lstd 1 "$FIX,$LSTD"
  slope lstd 2 "$FIX,$LSTD"
  slope lstd-warmup500 1 "$FIX,$LSTD,\"critic_warmup_episodes\":500"
  slope lstd-warmup500-b1e-6 1 "$FIX,$LSTD,\"critic_warmup_episodes\":500,\"actor_rate\":1e-6"
  zero default-seed2 '' 2
  # §5.2: the gradient check at θ_HT on the slope, with a critic trained at fixed θ.
  d="$OUT/critic-ht-slope"
  mkdir -p "$d" && echo "{$FIX,\"actor_rate\":0.0}" > "$d/learner.json"
  $B train --force --from ht --variance 0.01 --slope 5.7 --episodes 6000 --seed 1 --out "$d" \
    --learner "$d/learner.json" --quiet
  cargo run --release -q -p cpg-biped-core --example gradient_check -- \
    5.7 2000 0.05 1.5 1 1.5 1.5 3 1.5 3 1.5 0.01 "$d/checkpoint.json" | tee "$OUT/gradient-check.txt"
  # §5.5: the least-squares critic of the same episodes.
  GC_LSTD=1 cargo run --release -q -p cpg-biped-core --example gradient_check -- \
    5.7 2000 0.05 1.5 1 1.5 1.5 3 1.5 3 1.5 0.01 | tee "$OUT/lstd-check.txt"

  # §5.2: critics trained at fixed θ_HT (3,000 critic-only episodes), two seeds per setting,
  # and each one's cosine with the likelihood-ratio gradient.
  CRIT=()
  for setting in "l90g05:" "l90g01:,\"critic_rate\":0.01" "l90g002:,\"critic_rate\":0.002" \
    "l99:,\"trace_decay\":0.99" "l100:,\"trace_decay\":1.0" "value:,\"value_baseline\":true" \
    "value-l99:,\"value_baseline\":true,\"trace_decay\":0.99" \
    "value-l100:,\"value_baseline\":true,\"trace_decay\":1.0"; do
    for seed in 2 3; do
      d="$OUT/critic-${setting%%:*}-seed$seed"
      mkdir -p "$d"
      echo "{$FIX,\"actor_rate\":0.0,\"critic_warmup_episodes\":1000000${setting#*:}}" > "$d/learner.json"
      $B train --force --from ht --variance 0.01 --slope 5.7 --episodes 3000 --seed $seed --out "$d" \
        --learner "$d/learner.json" --quiet
      CRIT+=("$d/checkpoint.json")
    done
  done
  GC_NO_FD=1 cargo run --release -q -p cpg-biped-core --example gradient_check -- \
    5.7 2000 0.05 1.5 1 1.5 1.5 3 1.5 3 1.5 0.01 "${CRIT[@]}" | tee "$OUT/critic-cosines.txt"
  # §5.4: the average cost along straight lines in θ.
  Z="0 0 0 0 0 0 0 0" RL="0.72 0.73 4.5 1.3 0.58 3.7 5.3 2.3" HT="1.5 1 1.5 1.5 3 1.5 3 1.5"
  {
    echo "0 -> rl"; bash experiments/cost_line.sh "$Z" "$RL" 0.01 400 0 11
    echo "0 -> ht"; bash experiments/cost_line.sh "$Z" "$HT" 0.01 400 0 11
    echo "200k seed 2 -> rl"; bash experiments/cost_line.sh "0.33 1.54 0.15 0.75 0.45 0.74 0.34 3.02" "$RL" 0.01 400 0 5
    echo "default seed 1 -> rl"; bash experiments/cost_line.sh "2.34 2.48 -0.37 2.22 -1.16 1.22 0.01 1.74" "$RL" 0.01 400 0 5
  } | tee "$OUT/cost-lines.txt"
  # §5.6: from θ_1.9, the end of the 200,000-episode run above (walks 1.9 s, the paper's start).
  for seed in 1 2 3 4 5; do from19 lstd "$seed" "$LSTD,$F01,$(warmup)"; done
  for seed in 1 2 3; do from19 td "$seed" "$F01,$(warmup)"; done
  # §5.6: the same second stage from the 200,000-episode run's own checkpoint.
  for seed in 1 2 3 4 5 6 7 8 9 10 11; do chain lstd "$seed" "$LSTD"; done
  # §5.7: re-training (Fig. 8) with a fresh critic from the walkers of §5.6.
  retrain from19-seed1 "$OUT/from19-lstd-seed1/checkpoint.json" 150000
  retrain chain-seed7 "$OUT/chain-lstd-seed7/checkpoint.json" 100000
  # §5.8: eq. 14's TD(λ) critic with iterate averaging (the actor reads r̄, the mean of r over
  # the last 1,000 critic episodes): replayed at fixed θ against g_MC, then in the loop in
  # place of the least-squares critic (the chain's second stage and the 5.7° up-slope).
  for at in "5.7 8000 0.05 1.5 1 1.5 1.5 3 1.5 3 1.5 0.1" \
    "0 8000 0.05 0.33 1.54 0.15 0.75 0.45 0.74 0.34 3.02 0.1"; do
    # shellcheck disable=SC2086
    for m in GC_LSTD GC_TD; do
      env "$m=1" cargo run --release -q -p cpg-biped-core --example gradient_check -- $at \
        | tee -a "$OUT/td-averaging-check.txt"
    done
  done
  for m in 1000 4000; do
    AVG=$(averaged "$m")
    for seed in 1 2 3 4 5 6 7 8 9 10 11 12; do
      [ "$m" = 1000 ] && [ "$seed" -gt 8 ] && continue
      chain "td-averaged$m" "$seed" "$AVG"
    done
    for seed in 1 2 3 4 5 6; do CRITIC="$AVG" fromht "slope-td-averaged$m" "$seed" 5.7 15000; done
  done
  # The control: the same TD critic, the actor reading r itself.
  for seed in 1 2 3 4 5 6; do
    CRITIC='"trace_decay":0.99,"critic_rate":0.01' fromht slope-td99 "$seed" 5.7 15000
  done
  # §5.9: the averaged TD critic (M = 4,000) with a 4,000-episode warm-up on the chain and the
  # slope, on the flat 50,000-episode run, and re-training (Fig. 8) from two of its walkers.
  AVG4K=$(averaged 4000)
  for seed in 1 2 3 4 5 6 7 8 9 10; do WARMUP=4000 chain td-averaged4000-warmup4000 "$seed" "$AVG4K"; done
  for seed in 1 2 3 4 5 6; do
    CRITIC="$AVG4K" WARMUP=4000 fromht slope-td-averaged4000-warmup4000 "$seed" 5.7 15000
  done
  CRITIC="$AVG4K" fromht flat-td-averaged4000 1 0 50000
  for seed in 1 2; do
    retrain_w "td-averaged4000-chain-seed6-seed$seed" \
      "$OUT/chain-td-averaged4000-seed6/checkpoint.json" 50000 "$seed"
  done
  retrain_w td-averaged4000-chain-seed11-best \
    "$OUT/chain-td-averaged4000-seed11/best.json" 50000
  retrain_w td-averaged4000-warmup4000-chain-seed4 \
    "$OUT/chain-td-averaged4000-warmup4000-seed4/best.json" 50000
  # §5.10: re-training seed 2 of chain seed 6 continued to the paper's 150,000 episodes; re-training
  # seeds 3 and 4, and seed 3's best window re-trained again; the re-trained seed-4 window
  # re-trained again (two seeds); the W chain's seed 6 re-trained, and its best window again (two
  # seeds); 10 s episodes on the W chain;
  # one stage of the averaged learner from θ ≈ 0.
  d="$OUT/retrain-td-averaged4000-chain-seed6-seed2"
  rm -rf "$d-150k" && cp -r "$d" "$d-150k" && $B train --resume "$d-150k" --episodes 100000 --quiet
  walk1000 "retrain td-averaged4000-chain-seed6-seed2-150k" "$d-150k"
  for seed in 3 4; do
    retrain_w "td-averaged4000-chain-seed6-seed$seed" \
      "$OUT/chain-td-averaged4000-seed6/checkpoint.json" 50000 "$seed"
  done
  retrain_w td-averaged4000-chain-seed6-seed3-twice \
    "$OUT/retrain-td-averaged4000-chain-seed6-seed3/best.json" 50000
  for seed in 1 2; do
    retrain_w "td-averaged4000-warmup4000-chain-seed4-twice-seed$seed" \
      "$OUT/retrain-td-averaged4000-warmup4000-chain-seed4/best.json" 50000 "$seed"
  done
  retrain_w td-averaged4000-warmup4000-chain-seed6 \
    "$OUT/chain-td-averaged4000-warmup4000-seed6/checkpoint.json" 50000
  for seed in 1 2; do
    retrain_w "td-averaged4000-warmup4000-chain-seed6-twice-seed$seed" \
      "$OUT/retrain-td-averaged4000-warmup4000-chain-seed6/best.json" 50000 "$seed"
  done
  for seed in 1 2; do
    WARMUP=4000 chain td-averaged4000-warmup4000-episode10s "$seed" "$AVG4K,\"episode_s\":10"
  done
  for seed in 1 2; do
    zero "td-averaged4000-seed$seed" "$AVG4K,$F01,$(warmup)" "$seed" 150000
    walk1000 "zero td-averaged4000-seed$seed, θ9 = 0.01," "$OUT/zero-td-averaged4000-seed$seed"
  done
  # §5.11: every chain seed §5.10 did not re-train, re-trained from its best window with W
  # (seed 1, then seed 2).
  for seed in 1 2 3 5 7 8 9 10; do retrain_best td-averaged4000-warmup4000 "$seed" 1; done
  for seed in 1 2 3 4 5 7 8 9 10 12; do retrain_best td-averaged4000 "$seed" 1; done
  for seed in 1 2 3 5 7 8 9 10; do retrain_best td-averaged4000-warmup4000 "$seed" 2; done
  for seed in 1 2 3 4 5 7 8 9 10 12; do retrain_best td-averaged4000 "$seed" 2; done
  # §5.12: eq. 14's critic read directly at a slow rate (the preset slow-td):
  # one stage of 250,000 episodes from θ ≈ 0, and the chain with re-training.
  # The one-stage runs are then re-trained (Fig. 8) and picked by walking.
  for seed in 1 2 3 4 5 6 7 8 9 10; do
    d="$OUT/slow-td-one-stage-seed$seed"
    $B train --force --from random --episodes 250000 --seed "$seed" --out "$d" --learner slow-td --quiet
    walk1000 "slow-td one stage seed $seed" "$d"
    slow_retrain "$d/checkpoint.json" "$d-retrain"
  done
  # §5.12: the same re-training from each run's best window instead.
  for seed in 1 2 3 4 5 6 7 8 9 10; do
    slow_retrain "$OUT/slow-td-one-stage-seed$seed/best.json" "$OUT/slow-td-one-stage-seed$seed-retrain-best"
  done
  # §5.12: a faster actor, 100,000 episodes from θ ≈ 0; the β = 5e-5 run of
  # seed 1 then re-trained from its best window.
  for run in 1e-4:1 5e-5:1 5e-5:2 5e-5:3; do
    beta=${run%:*} seed=${run#*:}
    d="$OUT/slow-td-beta$beta-seed$seed"
    echo "{${SLOW_TD/3e-5/$beta},\"critic_warmup_episodes\":1000}" > "$OUT/slow-td-beta$beta.json"
    $B train --force --from random --episodes 100000 --seed "$seed" --out "$d" --learner "$OUT/slow-td-beta$beta.json" --quiet
    walk1000 "slow-td beta $beta seed $seed" "$d"
    along "$d"
  done
  slow_retrain "$OUT/slow-td-beta5e-5-seed1/best.json" "$OUT/slow-td-beta5e-5-seed1-retrain-best"
  # §5.12: β = 1e-4 again, with legs windmilling round the hip counted as
  # a fall (--fall-thigh-angle π/2), in training and in every test; then continued to 150,000
  # episodes in a copy; and one-stage seed 9 again with the limit from episode 250,000 on (added
  # to the checkpoint's model: a resumed run keeps its model).
  TEST_MODEL=(--fall-thigh-angle 1.5707963267948966)
  d="$OUT/slow-td-beta1e-4-thigh-limit-seed1"
  $B train --force --from random --episodes 100000 --seed 1 --out "$d" --learner "$OUT/slow-td-beta1e-4.json" \
    --quiet "${TEST_MODEL[@]}"
  walk1000 "slow-td beta 1e-4 thigh limit seed 1" "$d"
  along "$d"
  rm -rf "$d-150k" && cp -r "$d" "$d-150k"
  $B train --resume "$d-150k" --episodes 50000 --quiet
  walk1000 "slow-td beta 1e-4 thigh limit seed 1 150k" "$d-150k"
  along "$d-150k"
  d="$OUT/slow-td-one-stage-seed9"
  rm -rf "$d-400k-thigh-limit" && cp -r "$d" "$d-400k-thigh-limit"
  sed -i 's/"min_hip_height": 0.7$/"min_hip_height": 0.7,\n      "max_thigh_angle": 1.5707963267948966/' \
    "$d-400k-thigh-limit/checkpoint.json"
  $B train --resume "$d-400k-thigh-limit" --episodes 150000 --quiet
  walk1000 "slow-td one stage seed 9 400k thigh limit" "$d-400k-thigh-limit"
  along "$d-400k-thigh-limit"
  TEST_MODEL=()
  # §5.12: one-stage seeds 9 and 10 continued to 400,000 episodes; seed
  # 10's best window then re-trained.
  for seed in 9 10; do
    d="$OUT/slow-td-one-stage-seed$seed"
    rm -rf "$d-400k" && cp -r "$d" "$d-400k"
    $B train --resume "$d-400k" --episodes 150000 --quiet
    walk1000 "slow-td one stage seed $seed 400k" "$d-400k"
  done
  slow_retrain "$OUT/slow-td-one-stage-seed10-400k/best.json" "$OUT/slow-td-one-stage-seed10-400k-retrain-best"
  # §5.12: one stage with the thigh limit from episode 0 (seeds 5, 7, 1, 2
  # and 3), each re-trained from its best window with it, seed 7
  # also from its last θ; every test with the limit.
  TEST_MODEL=(--fall-thigh-angle 1.5707963267948966)
  for seed in 5 7 1 2 3; do
    d="$OUT/slow-td-one-stage-thigh-limit-seed$seed"
    $B train --force --from random --episodes 250000 --seed "$seed" --out "$d" --learner slow-td --quiet \
      "${TEST_MODEL[@]}"
    walk1000 "slow-td one stage thigh limit seed $seed" "$d"
    slow_retrain "$d/best.json" "$d-retrain-best"
  done
  d="$OUT/slow-td-one-stage-thigh-limit-seed7"
  slow_retrain "$d/checkpoint.json" "$d-retrain"
  TEST_MODEL=()
  for seed in 6 9; do
    CRITIC=slow-td RETRAIN=50000 bash experiments/from_zero.sh "$seed" "$OUT/from-zero-chain" | tee -a "$OUT/summary.txt"
  done
}

# §6: θ picks (the best window is in every run above; these walk along the runs).
picks() {
  # §6.2: the test task along each chain run and each §5.11 re-training (20 trials, 100 s, seed
  # 11, every 1,000 episodes), then the 1000 s test (seed 1) of the θ it picks.
  each_run "1 2" along
  # §6.3: re-training seed 3 for the 14 chain seeds that re-training seeds 1 and 2 had not made
  # walk 30 s, each then tested along the run as in §6.2; then every run above along the run
  # with its five longest walkers tested again at 1000 s (20 trials, seed 12), and the pick
  # tested as usual.
  for seed in 2 5 7 8 9 10; do
    retrain_best td-averaged4000-warmup4000 "$seed" 3
    along "$OUT/retrain-td-averaged4000-warmup4000-chain-seed$seed-best-seed3"
  done
  for seed in 2 3 4 5 7 9 10 12; do
    retrain_best td-averaged4000 "$seed" 3
    along "$OUT/retrain-td-averaged4000-chain-seed$seed-best-seed3"
  done
  # The M = 4,000 chain's seed 11, re-trained once in §5.9, with re-training seeds 2 and 3.
  for retrain_seed in 2 3; do
    retrain_best td-averaged4000 11 "$retrain_seed"
    along "$OUT/retrain-td-averaged4000-chain-seed11-best-seed$retrain_seed"
  done
  each_run "1 2 3" finals
}

# §7: learning on slopes.
slopes() {
  # §7.1: the paper's runs from θ_HT (θ_RL^slope: 15,000 episodes on 5.7°; θ_RL^flat: 50,000 on
  # level ground) with §5.6's learner, from Taga's posture and from the turned one; every walker
  # tested on level ground and on ±2.9° and ±5.7° (100 trials, 20 s, θ9 = 0.01).
  for seed in 1 2 3 4 5 6; do fromht slope "$seed" 5.7 15000; done
  for seed in 1 2 3 4 5 6 7 8 9 10 11 12 13; do fromht slope-turned "$seed" 5.7 15000 "$TURNED"; done
  # §7.2: the same on the 5.7° incline (the slope by tilted gravity), and the default and
  # averaged-td learners there.
  for seed in 1 2 3 4 5 6 7 8 9 10; do fromht incline-turned "$seed" 5.7 15000 "$TURNED" --incline; done
  for seed in 1 2; do fromht incline "$seed" 5.7 15000 --incline; done
  # §7.3: the same on the incline read from gravity.
  for seed in 1 2 3 4 5 6 7 8; do
    fromht incline-gravity-turned "$seed" 5.7 15000 "$TURNED" --incline --angles-from gravity
    terrains "fromht incline-gravity-turned seed $seed checkpoint, height profile" \
      "$OUT/fromht-incline-gravity-turned-seed$seed/checkpoint.json" "$TURNED"
    # θ picked by a test task up the training incline along the run.
    d="$OUT/fromht-incline-gravity-turned-seed$seed"
    $B evaluate --along "$d" --every 500 --trials 20 --limit 20 --seed 11 --variance 0.01 \
      --slope 5.7 "$TURNED" --incline --angles-from gravity > "$d/along-incline.txt"
    terrains "fromht incline-gravity-turned seed $seed tested" "$d/tested.json" "$TURNED" --incline --angles-from gravity
  done
  for learner in default averaged-td; do
    d="$OUT/fromht-incline-turned-$learner-seed1"
    $B train --force --from ht --variance 0.1 --incline --slope 5.7 --episodes 15000 --seed 1 --out "$d" \
      --learner "$learner" --quiet "$TURNED"
    for f in checkpoint best; do terrains "fromht incline turned $learner seed 1 $f" "$d/$f.json" "$TURNED" --incline; done
  done
  # The same from the turned posture with eq. 14's TD critic: the default learner, and θ9 fixed
  # at 0.1 with the warm-up.
  for seed in 1 2 3; do
    d="$OUT/fromht-slope-turned-td-default-seed$seed"
    $B train --force --learner default --from ht --variance 0.01 --slope 5.7 --episodes 15000 --seed "$seed" --out "$d" \
      --quiet "$TURNED"
    for f in checkpoint best; do terrains "fromht slope turned td default seed $seed $f" "$d/$f.json" "$TURNED"; done
    d="$OUT/fromht-slope-turned-td-seed$seed"
    mkdir -p "$d" && echo "{$F01,$(warmup)}" > "$d/learner.json"
    $B train --force --from ht --variance 0.1 --slope 5.7 --episodes 15000 --seed "$seed" --out "$d" \
      --learner "$d/learner.json" --quiet "$TURNED"
    for f in checkpoint best; do terrains "fromht slope turned td seed $seed $f" "$d/$f.json" "$TURNED"; done
  done
  fromht flat 1 0 50000
  fromht flat-turned 1 0 50000 "$TURNED"
  for t in ht rl rl-flat rl-slope; do terrains "$t" "$t"; terrains "$t turned" "$t" "$TURNED"; done
  for w in "$OUT/chain-lstd-seed9/checkpoint.json" "$OUT/chain-lstd-seed11/checkpoint.json" \
    "$OUT/retrain-from19-seed1/checkpoint.json" "$OUT/retrain-chain-seed7/best.json"; do
    terrains "$w" "$w"
  done
  # §7.4: the paper's runs from θ_HT with slow-td; seeds 2 and 6 of the
  # slope continued to 50,000 episodes.
  for seed in 1 2 3 4 5 6; do slowtd slope "$seed" 5.7 15000; done
  for seed in 1 2 3 4; do slowtd slope-turned "$seed" 5.7 15000 "$TURNED"; done
  for seed in 2 6; do
    cp -r "$OUT/slowtd-slope-seed$seed" "$OUT/slowtd-slope50k-seed$seed"
    $B train --resume "$OUT/slowtd-slope50k-seed$seed" --episodes 35000 --quiet
    for f in checkpoint best; do terrains "slowtd slope50k seed $seed $f" "$OUT/slowtd-slope50k-seed$seed/$f.json"; done
  done
  slowtd flat 1 0 50000
  # §7.4: the six slope runs again with 20 s episodes instead of 5 s.
  echo "{$SLOW_TD,\"critic_warmup_episodes\":1000,\"episode_s\":20}" > "$OUT/slow-td-20s.json"
  for seed in 1 2 3 4 5 6; do LEARNER="$OUT/slow-td-20s.json" slowtd slope20s "$seed" 5.7 15000; done
}

TOPICS=(slope-form posture constants feedback-timing critics picks slopes)
topics=("$@")
[ ${#topics[@]} -gt 0 ] || topics=("${TOPICS[@]}")
for topic in "${topics[@]}"; do
  case " ${TOPICS[*]} " in
    *" $topic "*) ;;
    *) echo "unknown topic '$topic' (expected one of: ${TOPICS[*]})" >&2; exit 2 ;;
  esac
done
for topic in "${topics[@]}"; do "${topic//-/_}"; done

