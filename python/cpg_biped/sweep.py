"""Learning sweeps on Ray: every combination of learners × seeds × slopes is trained and then
tested as one Ray task, and the results go to one CSV table, one row per run.

    python -m cpg_biped.sweep --learners cma-es,nac --seeds 1,2,3 --episodes 5000 \\
        [--slopes 0,5.7] [--from zero|ht] [--trials 40] [--limit 1000] --out DIR [--address ADDR]

``ray.init()`` is local and embedded by default, so nothing has to be started; ``--address``
(or the ``RAY_ADDRESS`` variable) runs the tasks on a cluster. Each run is ``train`` (the
CLI's learner, its default settings) then ``evaluate`` of the θ it recommends on the slope it
trained on, with the test variance θ9 its θ file carries, seed 1.
"""

import argparse
import csv
import os
import time

import cpg_biped

COLUMNS = ["learner", "seed", "slope_deg", "start", "episodes", "simulated_s", "wall_s", "finished",
           "successes", "trials", "limit_s", "mean_walk_s"] + [f"theta_{i}" for i in range(1, 10)]


def run_one(learner, seed, slope, start, episodes, trials, limit):
    """One run: train, then the test task. A dict with COLUMNS' keys."""
    t0 = time.perf_counter()
    learnt = cpg_biped.train(learner, start=None if start == "zero" else cpg_biped.PRESETS[start],
                             episodes=episodes, seed=seed, slope=slope)
    wall = time.perf_counter() - t0
    test = cpg_biped.evaluate(learnt["theta"], trials=trials, limit=limit, seed=1, slope=slope)
    row = {"learner": learner, "seed": seed, "slope_deg": slope, "start": start,
           "episodes": learnt["episodes"], "simulated_s": round(learnt["simulated_s"], 3),
           "wall_s": round(wall, 3), "finished": int(learnt["finished"]), "successes": test["successes"],
           "trials": test["trials"], "limit_s": limit, "mean_walk_s": round(test["mean_walk_time_s"], 3)}
    row.update({f"theta_{i + 1}": repr(float(v)) for i, v in enumerate(learnt["theta"])})
    return row


def _list(text, kind, name):
    try:
        values = [kind(v) for v in text.split(",") if v != ""]
    except ValueError:
        raise SystemExit(f"--{name}: expected a comma-separated list, got {text!r}")
    if not values:
        raise SystemExit(f"--{name}: give at least one value")
    return values


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m cpg_biped.sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("--learners", required=True, help="comma-separated: cma-es, nac, or the paper's presets")
    p.add_argument("--seeds", required=True, help="comma-separated seeds")
    p.add_argument("--episodes", type=int, required=True, help="episode budget of each run")
    p.add_argument("--slopes", default="0", help="comma-separated slopes, degrees (default 0)")
    p.add_argument("--from", dest="start", default="zero", choices=["zero", "ht"], help="the start θ")
    p.add_argument("--trials", type=int, default=40, help="test trials per run (default 40)")
    p.add_argument("--limit", type=float, default=1000.0, help="test time limit, s (default 1000)")
    p.add_argument("--out", required=True, help="folder for results.csv")
    p.add_argument("--address", default=os.environ.get("RAY_ADDRESS"), help="a Ray cluster (default: local)")
    a = p.parse_args(argv)
    a.learners = _list(a.learners, str, "learners")
    known = cpg_biped._core.learners()
    for learner in a.learners:
        if learner not in known:
            p.error(f"--learners: unknown learner {learner!r}: expected one of {', '.join(known)}")
    a.seeds = _list(a.seeds, int, "seeds")
    a.slopes = _list(a.slopes, float, "slopes")
    if a.episodes < 1 or a.trials < 1 or not a.limit > 0:
        p.error("--episodes and --trials must be at least 1, --limit above 0")
    return a


def sweep(a):
    """Runs every combination as a Ray task; returns the rows in combination order."""
    import ray

    ray.init(address=a.address, include_dashboard=False, log_to_driver=False, ignore_reinit_error=True)
    task = ray.remote(run_one)
    combos = [(l, s, sl) for l in a.learners for s in a.seeds for sl in a.slopes]
    futures = [task.remote(l, s, sl, a.start, a.episodes, a.trials, a.limit) for l, s, sl in combos]
    return ray.get(futures)


def write(rows, out):
    """DIR/results.csv, written atomically."""
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "results.csv")
    with open(path + ".tmp", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(path + ".tmp", path)
    return path


def main(argv=None):
    a = parse(argv)
    path = write(sweep(a), a.out)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
