"""The Python overhead of the environment: the time of one ``CpgBiped-v0`` step against the
Rust control step it wraps, measured in one run (this machine's timings drift between runs,
the ratio does not).

    python python/benchmarks/env_step.py [--seconds 20] [--repeats 5]

Every path walks θ_HT (u = μ(θ_HT, ω), θ9 = 0) from the unperturbed posture for ``--seconds``
s, 100 control steps a second:

- ``rust``: ``cpg_biped.evaluate`` of one 20 s trial with θ9 = 0: the control step (100 RK4
  steps, contact, actor) with no Python in the loop;
- ``Simulation.step``: the binding alone, u from ``policy_mean`` (two calls a step);
- ``env.step``: ``CpgBipedEnv(residual=θ_HT)`` stepped with a zero action: observation, reward,
  the end flags and ``info`` built every step;
- ``gym.make``: the same environment inside Gymnasium's default wrappers (the env checker,
  order enforcing).

It prints µs per control step, the best of ``--repeats`` rounds, and each path's overhead
over ``rust``.
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import cpg_biped
from cpg_biped.env import CpgBipedEnv


def rust(seconds):
    t0 = time.perf_counter()
    r = cpg_biped.evaluate(cpg_biped.PRESETS["ht"], trials=1, limit=seconds, variance=0.0)
    wall = time.perf_counter() - t0
    return wall, r["mean_walk_time_s"]


def simulation(seconds):
    theta = cpg_biped.PRESETS["ht"].tolist()
    sim = cpg_biped.Simulation(0)
    steps = int(round(seconds / sim.control_interval()))
    t0 = time.perf_counter()
    for _ in range(steps):
        _, fallen = sim.step(cpg_biped.policy_mean(theta, sim.feedback()))
        if fallen:
            break
    return time.perf_counter() - t0, sim.time()


def environment(env, seconds):
    env.reset(seed=0)
    zero = np.zeros(6)
    steps = int(round(seconds * 100))
    t0 = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, info = env.step(zero)
        if terminated or truncated:
            break
    return time.perf_counter() - t0, info["time_s"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    ht = cpg_biped.PRESETS["ht"]
    bare = CpgBipedEnv(residual=ht, time_limit=a.seconds)
    wrapped = gym.make("CpgBiped-v0", residual=ht, time_limit=a.seconds)
    paths = {
        "rust": lambda: rust(a.seconds),
        "Simulation.step": lambda: simulation(a.seconds),
        "env.step": lambda: environment(bare, a.seconds),
        "gym.make": lambda: environment(wrapped, a.seconds),
    }
    best = {name: float("inf") for name in paths}
    for _ in range(a.repeats):  # interleaved, so drift hits every path alike
        for name, run in paths.items():
            wall, walked = run()
            if walked < a.seconds - 1e-6:
                raise SystemExit(f"{name}: θ_HT fell at {walked:.2f} s; the timing would not compare")
            best[name] = min(best[name], wall / (walked * 100) * 1e6)
    print(f"{'path':<16} {'µs/step':>8} {'overhead':>9}")
    for name, us in best.items():
        print(f"{name:<16} {us:8.2f} {us / best['rust'] - 1:+9.1%}")


if __name__ == "__main__":
    main()
