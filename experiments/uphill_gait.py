#!/usr/bin/env python3
"""How a walker meets the 5.7° up-slope, stride by stride (docs/ablations.md §1.6).

    python3 experiments/uphill_gait.py THETA TRIALS [SIMULATE_ARGS...]

TRIALS stochastic test trials of THETA (a preset or θ1..θ8; θ9 = 0.01, ±0.02 rad starts,
`cpg-biped simulate --perturb --seed 1..TRIALS`, 20 s, to the fall) on level ground, on
docs/model.md's height-profile slope starting 3 m ahead of the hip, and on the incline (`--incline`,
gravity tilted). For every right-foot stride on the slope (the hip 0.5 m past its start, or
after 3 s on level ground and the incline), the last two before a fall left out: the speed
along the ground, the stride's period and length along the ground, and the front (right)
thigh's angle from gravity's vertical at touchdown (negative: forward). One line per terrain:
trials walking 20 s, then the median [min, max] of each over all strides.
The CLI is $CPG_BIPED, default target/release/cpg-biped. Standard library only.
"""
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile

from cpg_cli import CLI
ALPHA = math.radians(5.7)
SLOPE_START = 3.0
LIMIT = 20.0
TERRAINS = {
    "level": ["--slope", "0"],
    "profile": ["--slope", "5.7", "--slope-start", str(SLOPE_START)],
    "incline": ["--slope", "5.7", "--incline"],
}


def trial(theta, terrain, seed, extra):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "run.csv")
        subprocess.run(
            [CLI, "simulate", "--theta", theta, "--variance", "0.01", "--perturb", "--seed",
             str(seed), "--duration", str(LIMIT), "--stop-on-fall", "--csv", path,
             *TERRAINS[terrain], *extra],
            check=True, stdout=subprocess.DEVNULL)
        with open(path) as f:
            return list(csv.DictReader(f))


def strides(rows, terrain):
    """(speed along the ground m/s, period s, length along the ground m, front thigh from
    gravity's vertical rad) of each right-foot stride on the slope."""
    out, last, before = [], None, None
    for r in rows:
        contact = r["contact_right"] == "1"
        if before is False and contact:
            t, x, a2 = float(r["time_s"]), float(r["x1"]), float(r["a2"])
            on_slope = x > SLOPE_START + 0.5 if terrain == "profile" else t > 3.0
            if last and on_slope:
                # The profile's x is horizontal; the incline's x is along it, its angles
                # from its normal (a from the normal = a from the vertical + α).
                length = (x - last[1]) / (math.cos(ALPHA) if terrain == "profile" else 1.0)
                thigh = a2 - ALPHA if terrain == "incline" else a2
                out.append((length / (t - last[0]), t - last[0], length, thigh))
            last = (t, x)
        before = contact
    return out


def main():
    theta, trials, extra = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    for terrain in TERRAINS:
        walked, falls, all_strides = 0, [], []
        for seed in range(1, trials + 1):
            rows = trial(theta, terrain, seed, extra)
            end = float(rows[-1]["time_s"])
            s = strides(rows, terrain)
            if end >= LIMIT - 1e-6:
                walked += 1
            else:
                falls.append(end)
                s = s[:-2]
            all_strides += s
        cells = []
        for i, (name, unit) in enumerate(
                [("speed", "m/s"), ("period", "s"), ("stride", "m"), ("front thigh", "rad")]):
            xs = [s[i] for s in all_strides]
            cells.append(f"{name} {statistics.median(xs):.3f} [{min(xs):.3f}, {max(xs):.3f}] {unit}"
                         if xs else f"{name} -")
        fall = f"median fall at {statistics.median(falls):.1f} s" if falls else "no fall"
        print(f"{theta} {' '.join(extra)} {terrain}: {walked} of {trials} walk {LIMIT:g} s ({fall});"
              f" {len(all_strides)} strides: {', '.join(cells)}")


if __name__ == "__main__":
    main()
