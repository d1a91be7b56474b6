#!/usr/bin/env bash
# The bounce measure of docs/robustness.md §5: each θ file's walks under the check's
# conditions (level ground, θ9 = 0.05, 100 s from the perturbed starts of seeds 1-4), and
# their touch-downs and bounces (`cpg-biped simulate`'s summary). Prints a CSV: file, walks
# that walked 100 s, touch-downs and bounces of those walks, bounces per touch-down.
#   bash experiments/bounces.sh runs/compare/zero/cma-es/seed-*/best.json    # seconds a file
set -euo pipefail
cd "$(dirname "$0")/.."
cpg=./target/release/cpg-biped
[ -x "$cpg" ] || bash scripts/build.sh
echo "theta,walked,touchdowns,bounces,bounces_per_touchdown"
for theta in "$@"; do
    for seed in 1 2 3 4; do
        "$cpg" simulate --theta "$theta" --variance 0.05 --duration 100 --seed "$seed" --perturb \
            --stop-on-fall --json
        echo
    done | python3 -c '
import json, sys
runs = [json.loads(line) for line in sys.stdin if line.strip()]
walked = [r for r in runs if not r["fell"]]
t = sum(r["touchdowns"] for r in walked)
b = sum(r["bounces"] for r in walked)
print(f"{sys.argv[1]},{len(walked)},{t},{b},{b / t:.3f}" if t else f"{sys.argv[1]},0,0,0,")
' "$theta"
done
