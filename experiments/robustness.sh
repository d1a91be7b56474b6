#!/usr/bin/env bash
# The measurements of docs/robustness.md: `cpg-biped robustness` (100 trials of 20 s per
# row) and `cpg-biped stability` of θ_HT, the paper's two learnt θ and the shipped walkers;
# then, for each seed of SEEDS, CMA-ES from θ = 0 on level ground (5,000 episodes at most)
# and over the recommended training set (3,000 at most), each walker's report and
# multipliers. Writes runs/robustness/ (the JSON of every report and tables.md, the tables
# of docs/robustness.md). A walker already reported is kept, so an interrupted run goes on.
#   SEEDS=1-10 bash experiments/robustness.sh      # about 40 minutes on 2 cores
set -euo pipefail
cd "$(dirname "$0")/.."
cpg=./target/release/cpg-biped
[ -x "$cpg" ] || bash scripts/build.sh
OUT=${OUT:-runs/robustness}
SEEDS=${SEEDS:-1-10}
SET=level,slope:5.7,slope:-5.7,rough:0.03,push:-1,push:1.5
mkdir -p "$OUT"

# report NAME THETA: the walker's robustness report and multipliers, unless already there.
report() {
    local name=$1 theta=$2
    if [ ! -s "$OUT/$name.json" ]; then
        "$cpg" robustness --theta "$theta" --json --figure "$OUT/$name.svg" > "$OUT/$name.json.tmp"
        mv "$OUT/$name.json.tmp" "$OUT/$name.json"
    fi
    # A walker that falls within 20 s has no gait to linearise: its error is kept.
    if [ ! -s "$OUT/$name.stability.json" ]; then
        "$cpg" stability --theta "$theta" --json > "$OUT/$name.stability.json" 2> "$OUT/$name.stability.err" || true
    fi
}

for preset in ht rl-flat rl-slope; do report "$preset" "$preset"; done
for file in thetas/*.json; do report "$(basename "$file" .json)" "$file"; done
if [[ $SEEDS == *-* ]]; then seeds=$(seq "${SEEDS%-*}" "${SEEDS#*-}"); else seeds=${SEEDS//,/ }; fi
for seed in $seeds; do
    for task in zero all-terrain; do
        dir="$OUT/$task/seed-$seed"
        if [ ! -s "$dir/best.json" ]; then
            case $task in
                zero) args=(--episodes 5000) ;;
                all-terrain) args=(--episodes 3000 --terrains "$SET") ;;
            esac
            "$cpg" train --force --learner cma-es --from zero --seed "$seed" "${args[@]}" --out "$dir" --quiet > /dev/null
        fi
        report "$task-seed-$seed" "$dir/best.json"
    done
done

python3 - "$OUT" $seeds <<'PY'
import json, os, sys
out, seeds = sys.argv[1], sys.argv[2:]
names = ["ht", "rl-flat", "rl-slope"] + sorted(f[:-5] for f in os.listdir("thetas") if f.endswith(".json"))
names += [f"{task}-seed-{s}" for task in ("zero", "all-terrain") for s in seeds]
lines, header = [], None
for name in names:
    path = os.path.join(out, f"{name}.json")
    if not os.path.exists(path) or os.path.getsize(path) == 0:
        continue
    rows = json.load(open(path))["rows"]
    if header is None:
        header = [r["name"] for r in rows]
        lines += ["| walker | " + " | ".join(header) + " | max abs multiplier |", "|---" * (len(header) + 2) + "|"]
    try:
        s = json.load(open(os.path.join(out, f"{name}.stability.json")))
        mu = f"{s['max_abs_multiplier']:.3f}" + ("" if s["converged"] else " (not converged)")
    except (OSError, ValueError, KeyError):
        mu = "falls within 20 s"
    lines.append(f"| {name} | " + " | ".join(str(r["summary"]["successes"]) for r in rows) + f" | {mu} |")
open(os.path.join(out, "tables.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
