#!/usr/bin/env bash
# The check-length screen of docs/robustness.md §5: CMA-ES from θ = 0 on level ground (5,000
# episodes at most) with its defaults and with check walks of CHECK_S s (cma_es.check_s), for
# each seed of SEEDS. A run whose θ is the default run's walks as that one does, so only the
# walkers that differ are tested (100 trials of 1000 s, seed 1, θ9 = their test variance).
# Writes OUT/summary.csv: seed, episodes (default, CHECK_S), same θ, successes of the
# CHECK_S walker (empty where θ is the default's). BASE adds CMA-ES settings to both
# variants, as JSON members: docs/robustness.md §5's figures are of checks that did not
# count bounces,
#   BASE='"check_bounces_per_touchdown": 1e9' CHECK_S=300 SEEDS=1-20 bash experiments/check_length.sh
# (about 20 minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
cpg=./target/release/cpg-biped
[ -x "$cpg" ] || bash scripts/build.sh
CHECK_S=${CHECK_S:-300}
SEEDS=${SEEDS:-1-20}
OUT=${OUT:-runs/check-length-$CHECK_S}
mkdir -p "$OUT"
BASE=${BASE:-}
echo "{\"cma_es\": {${BASE:+$BASE, }\"check_s\": $CHECK_S}}" > "$OUT/learner.json"
echo "{\"cma_es\": {$BASE}}" > "$OUT/base.json"
if [[ $SEEDS == *-* ]]; then seeds=$(seq "${SEEDS%-*}" "${SEEDS#*-}"); else seeds=${SEEDS//,/ }; fi
echo "seed,episodes_default,episodes_check_$CHECK_S,same_theta,successes_check_$CHECK_S" > "$OUT/summary.csv"
for seed in $seeds; do
    for variant in default "check-$CHECK_S"; do
        dir="$OUT/$variant/seed-$seed"
        learner="$OUT/base.json"
        [ "$variant" = default ] || learner="$OUT/learner.json"
        [ -s "$dir/best.json" ] || "$cpg" train --learner "$learner" --from zero --episodes 5000 \
            --seed "$seed" --out "$dir" --force --quiet > /dev/null
    done
    row=$(python3 - "$OUT/default/seed-$seed/best.json" "$OUT/check-$CHECK_S/seed-$seed/best.json" <<'EOF'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
print(a["run"]["episodes"], b["run"]["episodes"], int(a["theta"] == b["theta"]))
EOF
)
    read -r e_default e_check same <<< "$row"
    successes=
    if [ "$same" = 0 ]; then
        successes=$("$cpg" evaluate --theta "$OUT/check-$CHECK_S/seed-$seed/best.json" --trials 100 \
            --limit 1000 --seed 1 --json | python3 -c 'import json, sys; print(json.load(sys.stdin)["successes"])')
    fi
    echo "$seed,$e_default,$e_check,$same,$successes" | tee -a "$OUT/summary.csv"
done
