"""Stable-Baselines3 PPO as a residual policy on top of θ_HT: learn to climb the 2.9°
up-slope, where θ_HT alone falls after about 3 s.

    pip install ./python stable-baselines3      # torch comes with it
    python examples/sb3_residual.py [--steps 300000] [--seed 1] [--slope 2.9]

The environment is ``CpgBiped-v0`` with ``residual=θ_HT``: PPO's action is an offset on the
paper's policy mean μ(θ_HT, ω). Two choices of this example, not of the environment:

- the reward is −cost (eq. 21) plus 1 for every control interval survived. The cost is
  positive while the robot walks (about 0.5), so −cost alone would teach it to fall early;
- the action is PPO's output times 2 (N·m-like units of u), clipped to the environment's box.

It prints the test before and after learning: 20 walks from perturbed starts (seeds 1..20),
each until a fall or 20 s, with PPO's deterministic action.
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import cpg_biped  # noqa: F401  (registers CpgBiped-v0)

ACTION_SCALE = 2.0
ALIVE_BONUS = 1.0


class Residual(gym.Wrapper):
    """A ±1 action box scaled by ACTION_SCALE, and the alive bonus."""

    def __init__(self, env):
        super().__init__(env)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)

    def step(self, action):
        u = np.clip(np.asarray(action, dtype=np.float64) * ACTION_SCALE, -20.0, 20.0)
        obs, reward, terminated, truncated, info = self.env.step(u)
        return obs.astype(np.float32), reward + ALIVE_BONUS, terminated, truncated, info

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return obs.astype(np.float32), info


def make(slope):
    env = gym.make("CpgBiped-v0", slope=slope, residual=cpg_biped.PRESETS["ht"], perturb=True, time_limit=20.0)
    return Residual(env)


def test(policy, slope, trials=20):
    """Walking times (s) of `trials` perturbed starts; policy(obs) -> action in [-1, 1]."""
    env = make(slope)
    times = []
    for seed in range(1, trials + 1):
        obs, info = env.reset(seed=seed)
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            done = terminated or truncated
        times.append(info["time_s"])
    return np.array(times)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=300_000, help="PPO's environment steps")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--slope", type=float, default=2.9, help="degrees")
    a = p.parse_args()
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    before = test(lambda obs: np.zeros(6), a.slope)
    print(f"θ_HT alone on {a.slope}°: {np.sum(before >= 20.0 - 1e-9)}/20 walk 20 s, mean {before.mean():.2f} s")
    env = make_vec_env(lambda: make(a.slope), n_envs=4, seed=a.seed)
    model = PPO("MlpPolicy", env, seed=a.seed, verbose=0, device="cpu", n_steps=1024, batch_size=256)
    t0 = time.perf_counter()
    model.learn(total_timesteps=a.steps)
    wall = time.perf_counter() - t0
    after = test(lambda obs: model.predict(obs, deterministic=True)[0], a.slope)
    print(f"θ_HT + PPO residual ({a.steps} steps, {wall:.0f} s): {np.sum(after >= 20.0 - 1e-9)}/20 walk 20 s, "
          f"mean {after.mean():.2f} s")


if __name__ == "__main__":
    main()
