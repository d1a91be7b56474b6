#!/usr/bin/env bash
# The learners' benchmark of docs/learners.md: every learner for ten seeds from θ ≈ 0
# (best.json tested in 100 trials of 1000 s) and from θ_HT on the 5.7° up-slope (tested on
# Table 2's terrains, 100 trials of 20 s). Writes runs/compare/{zero,slope}/ with
# results.csv, along.csv, summary.md and comparison.svg; a run already tested is kept, so an
# interrupted benchmark goes on where it stopped.
#   LEARNERS=cma-es,nac SEEDS=1-10 bash experiments/compare-learners.sh
# With Ray in the project's venv (scripts/test.sh installs it), every learner × seed × task
# is one Ray task (python -m cpg_biped.shell), local by default or on the cluster of
# RAY_ADDRESS (the checkout on a filesystem that every node shares); then one pass gathers
# the tested runs into the tables and the figure. RAY=0 runs them here, one after another.
# Wall time on 2 cores: CMA-ES ≈ 3 min a seed from zero (most of it the 1000 s tests) and
# ≈ 30 s on the slope; nac ≈ 5 min a seed; the paper's slow-td ≈ 5 min a seed of 50,000
# episodes.
set -euo pipefail
cd "$(dirname "$0")/.."
cpg=./target/release/cpg-biped
venv_python=tests/.venv/bin/python
[ -x "$cpg" ] || bash scripts/build.sh
LEARNERS=${LEARNERS:-cma-es,nac,slow-td}
SEEDS=${SEEDS:-1-10}
OUT=${OUT:-runs/compare}
if [ "${RAY:-1}" != 0 ] && "$venv_python" -c "import ray, cpg_biped" 2>/dev/null; then
    # One compare per run, into the same folders: a run's files are its own, and the tables
    # that each writes (atomically) are rewritten by the gathering pass below.
    if [[ $SEEDS == *-* ]]; then seeds=$(seq "${SEEDS%-*}" "${SEEDS#*-}"); else seeds=${SEEDS//,/ }; fi
    commands=()
    for task in zero slope; do
        for learner in ${LEARNERS//,/ }; do
            for seed in $seeds; do
                commands+=("$cpg compare --task $task --learners $learner --seeds $seed --out $OUT > /dev/null")
            done
        done
    done
    mkdir -p "$OUT"
    "$venv_python" -m cpg_biped.shell --cpus-per-task 2 --log "$OUT/ray-tasks.csv" "${commands[@]}"
fi
"$cpg" compare --task zero --learners "$LEARNERS" --seeds "$SEEDS" --out "$OUT"
"$cpg" compare --task slope --learners "$LEARNERS" --seeds "$SEEDS" --out "$OUT"
