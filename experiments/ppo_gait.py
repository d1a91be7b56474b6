"""The gait of a PPO walker of experiments/ppo.py: a 20 s walk of its deterministic policy from
the perturbed start of seed 1, with the share of control steps with both feet off the ground
(Ξ4 = Ξ5 = 0), the hip's mean and lowest height and the largest |u|.

    tests/.venv-rl/bin/python experiments/ppo_gait.py runs/ppo/seed-1
"""

import argparse
import json
import os
import sys

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecNormalize

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ppo  # noqa: E402

from cpg_biped.env import CpgBipedEnv  # noqa: E402
from cpg_biped.sb3 import CpgBipedVecEnv  # noqa: E402

CONTACT_RIGHT, CONTACT_LEFT, HIP_HEIGHT = 4, 5, 9  # Ξ4, Ξ5 (ω), h1


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", help="a seed-N folder of experiments/ppo.py")
    args = parser.parse_args()
    model = PPO.load(os.path.join(args.run, "model.zip"), device="cpu")
    shell = ppo.WalkReward(CpgBipedVecEnv(1, time_limit=10.0, perturb=True))
    normalise = VecNormalize.load(os.path.join(args.run, "normalise.pkl"), shell)
    env = CpgBipedEnv(time_limit=20.0, perturb=True)
    obs, info = env.reset(seed=1)
    flight, hips, largest_u = 0, [], 0.0
    for step in range(2000):
        action, _ = model.predict(normalise.normalize_obs(ppo.without_x1(obs[None]))[0], deterministic=True)
        largest_u = max(largest_u, float(np.abs(action).max()))
        obs, _, terminated, truncated, info = env.step(action)
        flight += obs[CONTACT_RIGHT] == 0 and obs[CONTACT_LEFT] == 0
        hips.append(obs[HIP_HEIGHT])
        if terminated or truncated:
            break
    print(json.dumps({
        "walk_s": info["time_s"],
        "speed_mps": round(info["hip_x"] / info["time_s"], 3),
        "flight_percent": round(100.0 * flight / (step + 1), 1),
        "hip_height_mean_m": round(float(np.mean(hips)), 3),
        "hip_height_min_m": round(float(np.min(hips)), 3),
        "largest_abs_u": round(largest_u, 2),
    }))


if __name__ == "__main__":
    main()
