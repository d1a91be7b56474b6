#!/usr/bin/env python3
"""Does the rounding of a printed θ explain its Table 1/2 counts? (docs/ablations.md §2.4)

    python3 experiments/theta_rounding.py NAME THETA DRAWS [EVALUATE_ARGS...]

Draw 0 is THETA (θ1..θ8, comma-separated, as printed); draws 1.. add to each component a
uniform offset within ±0.005, the rounding range of two decimals (random.Random(1)). Each
draw is tested on level ground and on ±2.9° and ±5.7° (`cpg-biped evaluate`, 100 trials,
20 s, θ9 = 0.01); one line per draw: NAME, draw, θ1..θ8, then the five success counts.
The CLI is $CPG_BIPED, default target/release/cpg-biped. Standard library only.
"""
import random
import sys

from cpg_cli import SLOPES, successes


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    name, extra = sys.argv[1], sys.argv[4:]
    printed = [float(v) for v in sys.argv[2].split(",")]
    if len(printed) != 8:
        sys.exit(f"THETA: expected 8 numbers, got {len(printed)}")
    draws = int(sys.argv[3])
    rng = random.Random(1)
    for k in range(draws):
        theta = printed if k == 0 else [v + rng.uniform(-0.005, 0.005) for v in printed]
        counts = [successes(theta, s, extra) for s in SLOPES]
        print(name, k, " ".join(f"{v:.4f}" for v in theta), *counts, flush=True)


if __name__ == "__main__":
    main()
