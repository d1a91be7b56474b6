#!/usr/bin/env python3
"""Which directions in θ climb the 5.7° up-slope in this model? (docs/results.md §2)

    python3 scripts/theta_directions.py line THETA_A THETA_B T1,T2,... [EVALUATE_ARGS...]
    python3 scripts/theta_directions.py grid THETA I,J V1,V2,... [EVALUATE_ARGS...]
    python3 scripts/theta_directions.py scale THETA I,J F1,F2,... [EVALUATE_ARGS...]

THETA is θ1..θ8, comma-separated. `line` tests θ_A + t·(θ_B − θ_A) for each t; `grid` sets
components I and J (1-based) of THETA to every pair of the values; `scale` multiplies
components I and J of THETA by each factor. Each θ is tested on level ground and on ±2.9° and
±5.7° (`cpg-biped evaluate`, 100 trials unless EVALUATE_ARGS say otherwise, 20 s,
θ9 = 0.01); one line per θ: the point, θ1..θ8, then the five success counts.
The CLI is $CPG_BIPED, default target/release/cpg-biped. Standard library only.
"""
import itertools
import sys

from cpg_cli import SLOPES, successes


def parse_theta(arg, what):
    theta = [float(v) for v in arg.split(",")]
    if len(theta) != 8:
        sys.exit(f"{what}: expected 8 numbers, got {len(theta)}")
    return theta


def parse_components(arg):
    ids = [int(v) for v in arg.split(",")]
    if len(ids) != 2 or not all(1 <= i <= 8 for i in ids):
        sys.exit(f"I,J: expected two components from 1 to 8, got {arg}")
    return [i - 1 for i in ids]


def points(mode, args):
    """(label, θ) for each point of the mode."""
    if mode == "line":
        a, b = parse_theta(args[0], "THETA_A"), parse_theta(args[1], "THETA_B")
        for t in (float(v) for v in args[2].split(",")):
            yield f"t={t:g}", [x + t * (y - x) for x, y in zip(a, b)]
    elif mode in ("grid", "scale"):
        base, (i, j) = parse_theta(args[0], "THETA"), parse_components(args[1])
        values = [float(v) for v in args[2].split(",")]
        for vi, vj in (itertools.product(values, values) if mode == "grid"
                       else ((f, f) for f in values)):
            theta = list(base)
            theta[i], theta[j] = (vi, vj) if mode == "grid" else (theta[i] * vi, theta[j] * vj)
            yield (f"θ{i + 1}={vi:g},θ{j + 1}={vj:g}" if mode == "grid" else f"×{vi:g}"), theta
    else:
        sys.exit(f"MODE: expected line, grid or scale, got {mode}")


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    mode, args, extra = sys.argv[1], sys.argv[2:5], sys.argv[5:]
    for label, theta in points(mode, args):
        counts = [successes(theta, s, extra) for s in SLOPES]
        print(label, " ".join(f"{v:.4f}" for v in theta), *counts, flush=True)


if __name__ == "__main__":
    main()
