#!/usr/bin/env bash
# The average cost per step α and the mean steps to failure along the straight line from
# θ_A to θ_B (docs/ablations.md §5.4): gradient_check without finite differences at each point.
# Usage: bash experiments/cost_line.sh "A1 .. A8" "B1 .. B8" [VARIANCE=0.01] [EPISODES=400] [SLOPE=0] [POINTS=5]
set -euo pipefail
cd "$(dirname "$0")/.."
from=($1) to=($2) variance=${3:-0.01} episodes=${4:-400} slope=${5:-0} points=${6:-5}
[ ${#from[@]} -eq 8 ] && [ ${#to[@]} -eq 8 ] || { echo "cost_line: θ_A and θ_B need 8 numbers each" >&2; exit 2; }
[ "$points" -ge 2 ] 2>/dev/null || { echo "cost_line: POINTS must be an integer >= 2, got $points" >&2; exit 2; }
cargo build -q --release -p cpg-biped-core --example gradient_check
echo "t alpha steps"
for ((p = 0; p < points; p++)); do
    t=$(awk -v p=$p -v n=$points 'BEGIN { print p / (n - 1) }')
    theta=$(awk -v t="$t" -v a="${from[*]}" -v b="${to[*]}" \
        'BEGIN { split(a, x, " "); split(b, y, " "); for (i = 1; i <= 8; i++) printf "%.6f ", x[i] + t * (y[i] - x[i]) }')
    # shellcheck disable=SC2086
    GC_NO_FD=1 target/release/examples/gradient_check "$slope" "$episodes" 0.05 $theta "$variance" |
        sed -n "s/^α0 = \([0-9.]*\), J = [-0-9.]*, steps = \([0-9.]*\)/$t \1 \2/p"
done
