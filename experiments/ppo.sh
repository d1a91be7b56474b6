#!/usr/bin/env bash
# Deep RL in the learners' comparison (docs/learners.md, "Deep RL: PPO"): PPO from scratch,
# seeds 1-10 two at a time, then docs/learners-results/ppo.csv and docs/learners-ppo.svg (for
# another OUT, OUT/ppo.csv and OUT/ppo.svg).
# Needs tests/.venv-rl (scripts/setup.sh's setup_rl; the README's test command makes it).
# About 30 minutes on 2 cores: each run learns for 1-3 minutes, its 100 trials of 1000 s
# take most of the rest.
# Usage: bash experiments/ppo.sh [OUT=runs/ppo] [SEEDS="1 2 ... 10"] [STEPS=2000000]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-runs/ppo} seeds=${2:-1 2 3 4 5 6 7 8 9 10} steps=${3:-2000000}
py=tests/.venv-rl/bin/python
[ -x "$py" ] || { echo "experiments/ppo.sh: $py missing; run: source scripts/setup.sh && setup_rl" >&2; exit 1; }
mkdir -p "$out"
printf '%s\n' $seeds | xargs -P 2 -I{} sh -c \
    "$py experiments/ppo.py --seed {} --steps $steps --check-every 20000 --out $out/seed-{} > $out/seed-{}.log 2>&1"
# The default run is the one docs/learners.md shows; another OUT keeps its summary inside it.
if [ "$out" = runs/ppo ]; then
    "$py" experiments/ppo_summary.py "$out"
else
    "$py" experiments/ppo_summary.py "$out" --csv "$out/ppo.csv" --svg "$out/ppo.svg"
fi
