"""Environment steps per second of ``gymnasium.make_vec("CpgBiped-v0", N)``: the native vector
environment (cpg_biped.vector) against Gymnasium's SyncVectorEnv and AsyncVectorEnv of the same
environment, and against the Rust batch alone, all in one run (this machine's timings drift
between runs, the ratios do not). Needs Gymnasium 1.x.

    python python/benchmarks/vector_env.py [--envs 1 16 64] [--steps 500] [--repeats 3]

Every environment walks θ_HT (``residual=θ_HT``, a zero action) from its seed's unperturbed
posture, so no episode ends while measured. Paths, for each N:

- ``rust``: ``VectorSimulation.advance``: the same N simulations stepped ``--steps`` times in
  one call, through the same core function, with no Python in the loop and nothing written;
- ``native``: ``make_vec(..., vectorization_mode="vector_entry_point")``, one ``step`` a
  control step;
- ``sync``, ``async``: ``make_vec(..., vectorization_mode="sync" | "async")`` (async: one
  process per environment; left out above 16 environments with ``--no-async-above``).

It prints the best of ``--repeats`` rounds in environment-steps per second and the ratios the
issue asks for: native / sync and native / rust.
"""

import argparse
import json
import os
import time

import gymnasium as gym
import numpy as np

import cpg_biped
from cpg_biped import _core

THETA_HT = cpg_biped.PRESETS["ht"].tolist()


def rust_rate(n, steps):
    sims = _core.VectorSimulation(n, None, THETA_HT[:8])
    zero = np.zeros((n, 6))
    t0 = time.perf_counter()
    run = sims.advance(zero, steps)
    wall = time.perf_counter() - t0
    assert run == n * steps, "a walker fell: the rate would count a shorter run"
    return run / wall


def env_rate(n, steps, mode):
    envs = gym.make_vec("CpgBiped-v0", num_envs=n, vectorization_mode=mode, residual=THETA_HT)
    try:
        envs.reset(seed=0)
        zero = np.zeros((n, 6))
        t0 = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, truncated, _ = envs.step(zero)
        wall = time.perf_counter() - t0
        assert not (terminated.any() or truncated.any())
        return n * steps / wall
    finally:
        envs.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--envs", type=int, nargs="+", default=[1, 16, 64])
    parser.add_argument("--steps", type=int, default=500, help="control steps per round (< 2000, the 20 s limit)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-async-above", type=int, default=None, metavar="N", help="skip async above N environments")
    parser.add_argument("--json", action="store_true", help="print the rates as JSON")
    args = parser.parse_args()
    if not 0 < args.steps < 2000:
        parser.error("--steps: expected 1 to 1999 (a 20 s episode)")
    rows = []
    for n in args.envs:
        rates = {}
        paths = ["rust", "native", "sync", "async"]
        if args.no_async_above is not None and n > args.no_async_above:
            paths.remove("async")
        for _ in range(args.repeats):
            for path in paths:
                if path == "rust":
                    rate = rust_rate(n, args.steps)
                else:
                    rate = env_rate(n, args.steps, "vector_entry_point" if path == "native" else path)
                rates[path] = max(rates.get(path, 0.0), rate)
        rows.append({"envs": n, **rates})
    if args.json:
        print(json.dumps({"cpus": os.cpu_count(), "steps": args.steps, "rows": rows}, indent=2))
        return
    print(f"environment-steps per second, best of {args.repeats} rounds of {args.steps} steps, {os.cpu_count()} CPUs")
    print(f"{'N':>4} {'rust':>10} {'native':>10} {'sync':>10} {'async':>10} {'native/sync':>12} {'native/rust':>12}")
    for r in rows:
        a = f"{r['async']:10.0f}" if "async" in r else f"{'-':>10}"
        print(
            f"{r['envs']:>4} {r['rust']:10.0f} {r['native']:10.0f} {r['sync']:10.0f} {a} "
            f"{r['native'] / r['sync']:12.2f} {r['native'] / r['rust']:12.2f}"
        )


if __name__ == "__main__":
    main()
