"""PPO (Stable-Baselines3) learning to walk from scratch with the CPG in the loop, for the
learners' comparison (docs/learners.md, "Deep RL"). Runs in tests/.venv-rl (scripts/setup.sh's
setup_rl: Gymnasium 1.x, SB3, torch):

    tests/.venv-rl/bin/python experiments/ppo.py --seed 1 --steps 2000000 --out runs/ppo/seed-1

The task is the other learners': the actor's u (6 numbers) drives the CPG from the perturbed
posture, an episode lasts at most 10 s (CMA-ES's walks) and ends at a fall. Every
``--check-every`` steps the deterministic policy (the Gaussian's mean) walks CMA-ES's check,
4 walks of 100 s from fresh perturbed starts, passing when all walk 100 s at 0.3 m/s or more;
the run stops at the first pass or at ``--steps``. Each check also walks 10 walks of 100 s from
the starts of seeds 2..11 (the figure's measure, ``along_mean_walk_s``). The last policy is
then tested as the other learners' θ: 100 trials of 1000 s from perturbed starts (seeds 1..100),
deterministic, where the θ walkers are tested at θ9 = 0.01. It writes curve.csv (a row a
check), result.json, model.zip and normalise.pkl.

Reward, per 10 ms control step: 1 − c + min(ẋ1, 1 m/s) · 1 s/m, with c the cost of eq. (21)
(the environment's reward is −c). The 1 is a survival bonus: c is about 0.6 for an upright
walker, so −c alone would pay a policy for falling early; the speed term (capped at 1 m/s)
pays for progress, as CMA-ES's score multiplies by progress, so standing still does not pay.
The policy sees the observation without x1, the hip's forward position (it grows without
bound), normalised by SB3's VecNormalize (observations only).

Hyperparameters (SB3's PPO defaults but where said): 16 environments; n_steps 256 (4,096
steps an update); batch 256; 10 epochs; learning rate 3e-4; γ 0.995 (a horizon of about 2 s,
two strides); GAE λ 0.95; clip 0.2; entropy 0; MLP 2×64 tanh for the policy and the value;
the Gaussian's initial log σ 0 (σ = 1 on the action box of ±20); torch on one thread.
"""

import argparse
import csv
import json
import os
import time

import numpy as np
import torch
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnvWrapper, VecNormalize

from cpg_biped.sb3 import CpgBipedVecEnv
from cpg_biped.vector import CpgBipedVectorEnv

CONTROL_INTERVAL = 0.01  # s
X1 = 8  # the observation's hip x (ω first, 8 entries)
VX1 = 8 + 6  # ẋ1
MIN_WALKING_SPEED = 0.3  # m/s, CMA-ES's check


def without_x1(obs):
    return np.delete(obs, X1, axis=-1)


class WalkReward(VecEnvWrapper):
    """The reward above and the observation without x1."""

    def __init__(self, venv):
        low = without_x1(venv.observation_space.low)
        high = without_x1(venv.observation_space.high)
        super().__init__(venv, observation_space=spaces.Box(low, high, dtype=np.float64))

    def reset(self):
        return without_x1(self.venv.reset())

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        speed = np.minimum(obs[:, VX1], 1.0)
        for i in np.flatnonzero(dones):
            # The step that ended the episode: its speed from its last observation.
            speed[i] = min(infos[i]["terminal_observation"][VX1], 1.0)
            infos[i]["terminal_observation"] = without_x1(infos[i]["terminal_observation"])
        return without_x1(obs), (1.0 + rewards + speed).astype(np.float32), dones, infos


def walk(model, normalise, trials, seconds, seed):
    """The deterministic policy walks ``trials`` walks of ``seconds`` s from the perturbed
    starts of seeds ``seed``, ``seed`` + 1, ...; returns each walk's time (s) and distance (m)."""
    envs = CpgBipedVectorEnv(trials, time_limit=seconds, perturb=True)
    obs, _ = envs.reset(seed=seed)
    x0 = obs[:, X1].copy()
    alive = np.ones(trials, dtype=bool)
    times = np.zeros(trials)
    dist = np.zeros(trials)
    for _ in range(int(round(seconds / CONTROL_INTERVAL))):
        actions, _ = model.predict(normalise(without_x1(obs)), deterministic=True)
        obs, _, terminated, truncated, info = envs.step(actions)
        ended = alive & (terminated | truncated)
        times[ended] = info["time_s"][ended]
        dist[ended] = info["hip_x"][ended] - x0[ended]
        alive &= ~ended
        if not alive.any():
            break
    return times, dist


class Checks(BaseCallback):
    def __init__(self, every, normalise, rows, seed):
        super().__init__()
        self.every, self.normalise, self.rows, self.seed = every, normalise, rows, seed
        self.episodes = 0
        self.next_check = every
        self.passed = False

    def _on_step(self):
        self.episodes += int(np.sum(self.locals["dones"]))
        if self.num_timesteps < self.next_check:
            return True
        self.next_check += self.every
        times, dist = walk(self.model, self.normalise, 4, 100.0, 1_000_000 + self.num_timesteps)
        speed = dist / np.maximum(times, 1e-9)
        self.passed = bool(np.all(times >= 100.0 - 1e-9) and np.all(speed >= MIN_WALKING_SPEED))
        along, _ = walk(self.model, self.normalise, 10, 100.0, 2)
        row = {
            "steps": self.num_timesteps,
            "episodes": self.episodes,
            "simulated_s": round(self.num_timesteps * CONTROL_INTERVAL, 2),
            "wall_s": round(time.perf_counter() - self.rows["t0"], 1),
            "check_mean_walk_s": round(float(times.mean()), 2),
            "check_min_speed": round(float(speed.min()), 3),
            "passed": self.passed,
            "along_mean_walk_s": round(float(along.mean()), 2),
        }
        self.rows["curve"].append(row)
        print(json.dumps(row), flush=True)
        return not self.passed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--steps", type=int, default=2_000_000, help="the budget of environment steps")
    parser.add_argument("--check-every", type=int, default=20_000)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--test-trials", type=int, default=100)
    parser.add_argument("--test-seconds", type=float, default=1000.0)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    torch.set_num_threads(1)
    env = CpgBipedVecEnv(args.envs, time_limit=10.0, perturb=True, threads=1)
    env.seed(args.seed)
    env = VecNormalize(WalkReward(env), norm_obs=True, norm_reward=False)
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=256,
        batch_size=256,
        n_epochs=10,
        learning_rate=3e-4,
        gamma=0.995,
        gae_lambda=0.95,
        clip_range=0.2,
        ent_coef=0.0,
        policy_kwargs={"net_arch": [64, 64], "log_std_init": 0.0},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    rows = {"t0": time.perf_counter(), "curve": []}

    def normalise(obs):
        return env.normalize_obs(obs)

    checks = Checks(args.check_every, normalise, rows, args.seed)
    model.learn(args.steps, callback=checks)
    wall = time.perf_counter() - rows["t0"]
    model.save(os.path.join(args.out, "model.zip"))
    env.save(os.path.join(args.out, "normalise.pkl"))
    with open(os.path.join(args.out, "curve.csv"), "w", newline="") as f:
        if rows["curve"]:
            w = csv.DictWriter(f, fieldnames=list(rows["curve"][0]))
            w.writeheader()
            w.writerows(rows["curve"])
    # The test's starts: perturbed postures of seeds 1..100 (the distribution of the test
    # task's starts; not its exact draws, which come from the core's trial streams).
    times, dist = walk(model, normalise, args.test_trials, args.test_seconds, 1)
    result = {
        "seed": args.seed,
        "steps": int(model.num_timesteps),
        "episodes": checks.episodes,
        "simulated_s": round(model.num_timesteps * CONTROL_INTERVAL, 1),
        "train_wall_s": round(wall, 1),
        "stopped_on_check": checks.passed,
        "test_trials": args.test_trials,
        "test_seconds": args.test_seconds,
        "test_successes": int(np.sum(times >= args.test_seconds - 1e-9)),
        "test_mean_walk_s": round(float(times.mean()), 2),
        "test_mean_speed": round(float(np.mean(dist / np.maximum(times, 1e-9))), 3),
    }
    print(json.dumps(result), flush=True)
    tmp = os.path.join(args.out, "result.json.tmp")
    with open(tmp, "w") as f:
        json.dump(result, f, indent=2)
    os.replace(tmp, os.path.join(args.out, "result.json"))


if __name__ == "__main__":
    main()
