"""The PPO runs of experiments/ppo.py as docs/learners.md shows them: one CSV row per seed
(docs/learners-results/ppo.csv) and the figure docs/learners-ppo.svg, PPO's mean test walk along
its runs against episodes beside the episodes at which CMA-ES's and the natural actor-critic's
runs from θ = 0 stopped (docs/learners-results/zero.csv).

    tests/.venv-rl/bin/python experiments/ppo_summary.py runs/ppo [--csv docs/learners-results/ppo.csv] [--svg docs/learners-ppo.svg]
"""

import argparse
import csv
import glob
import json
import os

import matplotlib

matplotlib.use("svg")
matplotlib.rcParams["svg.hashsalt"] = "cpg-biped"  # the same figure for the same runs
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ["learner", "seed", "steps", "episodes", "simulated_s", "train_wall_s", "stopped_on_check",
           "test_trials", "test_seconds", "test_successes", "test_mean_walk_s", "test_mean_speed"]


def write_atomic(path, write):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        write(f)
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", help="the folder of experiments/ppo.py's seed-N runs")
    parser.add_argument("--csv", default="docs/learners-results/ppo.csv")
    parser.add_argument("--svg", default="docs/learners-ppo.svg")
    parser.add_argument("--others", default="docs/learners-results/zero.csv")
    args = parser.parse_args()
    runs = sorted(glob.glob(os.path.join(args.runs, "seed-*", "result.json")), key=lambda p: int(p.split("seed-")[1].split(os.sep)[0]))
    if not runs:
        parser.error(f"runs: no seed-N/result.json in {args.runs}")
    results, curves = [], []
    for path in runs:
        with open(path) as f:
            r = json.load(f)
        results.append({"learner": "ppo", **{k: r[k] for k in COLUMNS if k != "learner"}})
        with open(os.path.join(os.path.dirname(path), "curve.csv")) as f:
            curves.append((r["seed"], [(int(row["episodes"]), float(row["along_mean_walk_s"])) for row in csv.DictReader(f)]))

    def write_csv(f):
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(results)

    write_atomic(args.csv, write_csv)

    fig, ax = plt.subplots(figsize=(9, 5.6))
    for seed, points in curves:
        ax.plot([0.0] + [p[0] for p in points], [0.0] + [p[1] for p in points], color="tab:green", alpha=0.8,
                label="PPO, one line a seed" if seed == curves[0][0] else None)
    with open(args.others) as f:
        others = list(csv.DictReader(f))
    for learner, color, y in (("cma-es", "tab:blue", -4.0), ("nac", "tab:orange", -8.0)):
        episodes = [int(r["episodes"]) for r in others if r["learner"] == learner]
        ax.scatter(episodes, [y] * len(episodes), marker="|", s=200, color=color,
                   label=f"{learner}: the episodes at which each of its {len(episodes)} runs stopped")
    ax.set_xscale("symlog", linthresh=100)
    ax.set_xlim(0, 6000)
    ax.set_ylim(-12, 105)
    ax.set_xlabel("episodes")
    ax.set_ylabel("PPO's mean test walk, s (10 walks of 100 s, seeds 2..11)")
    ax.set_title("learning to walk from scratch: PPO against the θ learners' stopping points")
    ax.legend(loc="upper left")
    ax.grid(alpha=0.3)
    write_atomic(args.svg, lambda f: fig.savefig(f, format="svg", metadata={"Date": None}))
    for r in results:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
