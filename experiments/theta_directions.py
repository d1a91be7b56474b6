#!/usr/bin/env python3
"""Which directions in θ climb the 5.7° up-slope in this model? (docs/ablations.md §3.5)

    python3 experiments/theta_directions.py line THETA_A THETA_B T1,T2,... [EVALUATE_ARGS...]
    python3 experiments/theta_directions.py grid THETA I,J V1,V2,... [EVALUATE_ARGS...]
    python3 experiments/theta_directions.py scale THETA I,J F1,F2,... [EVALUATE_ARGS...]

THETA is a `--theta` preset (ht, rl-flat, rl-slope, …), θ1..θ8 comma-separated, or a θ file. `line` tests θ_A + t·(θ_B − θ_A) for each t; `grid` sets
components I and J (1-based) of THETA to every pair of the values; `scale` multiplies
components I and J of THETA by each factor. Each θ is tested on level ground and on ±2.9° and
±5.7° (`cpg-biped evaluate`, 100 trials unless EVALUATE_ARGS say otherwise, 20 s,
θ9 = 0.01); one line per θ: the point, θ1..θ8, then the five success counts.
The CLI is $CPG_BIPED, default target/release/cpg-biped. Standard library only.
"""
import itertools
import sys

from cpg_cli import SLOPES, successes, theta


def parse_components(arg):
    ids = [int(v) for v in arg.split(",")]
    if len(ids) != 2 or not all(1 <= i <= 8 for i in ids):
        sys.exit(f"I,J: expected two components from 1 to 8, got {arg}")
    return [i - 1 for i in ids]


def points(mode, args):
    """(label, θ) for each point of the mode."""
    if mode == "line":
        a, b = theta(args[0], "THETA_A"), theta(args[1], "THETA_B")
        for t in (float(v) for v in args[2].split(",")):
            yield f"t={t:g}", [x + t * (y - x) for x, y in zip(a, b)]
        return
    if mode not in ("grid", "scale"):
        sys.exit(f"MODE: expected line, grid or scale, got {mode}")
    base, (i, j) = theta(args[0], "THETA"), parse_components(args[1])
    values = [float(v) for v in args[2].split(",")]
    if mode == "grid":
        for vi, vj in itertools.product(values, values):
            point = list(base)
            point[i], point[j] = vi, vj
            yield f"θ{i + 1}={vi:g},θ{j + 1}={vj:g}", point
    else:
        for factor in values:
            point = list(base)
            point[i] *= factor
            point[j] *= factor
            yield f"×{factor:g}", point


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    mode, args, extra = sys.argv[1], sys.argv[2:5], sys.argv[5:]
    for label, point in points(mode, args):
        counts = [successes(point, s, extra) for s in SLOPES]
        print(label, " ".join(f"{v:.4f}" for v in point), *counts, flush=True)


if __name__ == "__main__":
    main()
