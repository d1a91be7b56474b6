"""``CpgBipedVecEnv``: the native vector environment as a Stable-Baselines3 ``VecEnv``.

    from stable_baselines3 import PPO
    from cpg_biped.sb3 import CpgBipedVecEnv

    env = CpgBipedVecEnv(16, time_limit=20.0)   # CpgBiped-v0's options
    PPO("MlpPolicy", env).learn(100_000)

SB3's contract, as its ``DummyVecEnv`` keeps it: ``step`` resets an environment whose
episode ended within that step and returns the new episode's first observation; the last
observation is in ``infos[i]["terminal_observation"]``; ``infos[i]["TimeLimit.truncated"]``
is true when the episode hit ``time_limit`` without a fall; ``dones`` is terminated or
truncated. ``seed(s)`` seeds the next ``reset`` with s + i for environment i. Underneath is
``cpg_biped.vector.CpgBipedVectorEnv`` in ``AutoresetMode.SAME_STEP``, so environment i follows
a single ``CpgBiped-v0`` with the same seed. Needs stable-baselines3 (and so torch).
"""

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .vector import CpgBipedVectorEnv

# Options of CpgBipedVectorEnv, the same for every environment: get_attr reads them.
_SHARED_ATTRIBUTES = ("render_mode", "time_limit", "perturb", "residual")


class CpgBipedVecEnv(VecEnv):
    def __init__(self, num_envs=1, **kwargs):
        if "autoreset_mode" in kwargs:
            raise ValueError("autoreset_mode: SB3's VecEnv resets within the step; the adapter sets it")
        self.venv = CpgBipedVectorEnv(num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs)
        self._actions = None
        super().__init__(self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space)

    def reset(self):
        observations, info = self.venv.reset(seed=self._seeds)
        self.reset_infos = self._split(info, np.ones(self.num_envs, dtype=np.bool_))
        self._reset_seeds()
        self._reset_options()
        return observations

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        if self._actions is None:
            raise ValueError("step_wait: call step_async(actions) first")
        actions, self._actions = self._actions, None
        observations, rewards, terminated, truncated, info = self.venv.step(actions)
        dones = terminated | truncated
        infos = [{"TimeLimit.truncated": bool(truncated[i] and not terminated[i])} for i in range(self.num_envs)]
        if dones.any():
            final_info = info["final_info"]
            for i in np.flatnonzero(dones):
                infos[i]["terminal_observation"] = info["final_obs"][i]
                for key in ("hip_x", "time_s", "fall_cause"):
                    if key in final_info and final_info[f"_{key}"][i]:
                        infos[i][key] = final_info[key][i]
        for i in np.flatnonzero(~dones):
            infos[i]["hip_x"] = float(info["hip_x"][i])
            infos[i]["time_s"] = float(info["time_s"][i])
        return observations, rewards.astype(np.float32), dones, infos

    @staticmethod
    def _split(info, mask):
        """Gymnasium's vector info (arrays with ``_key`` masks) as one dict per environment."""
        out = [{} for _ in range(len(mask))]
        for key, value in info.items():
            if key.startswith("_") or isinstance(value, dict):
                continue
            present = info.get(f"_{key}", mask)
            for i in np.flatnonzero(present):
                out[i][key] = value[i].item() if isinstance(value[i], np.generic) else value[i]
        return out

    def close(self):
        self.venv.close()

    def get_images(self):
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs

    def _check_indices(self, indices):
        indices = list(self._get_indices(indices))
        for i in indices:
            if not 0 <= i < self.num_envs:
                raise IndexError(f"indices: expected environments below {self.num_envs}, got {i}")
        return indices

    def get_attr(self, attr_name, indices=None):
        indices = self._check_indices(indices)
        if attr_name not in _SHARED_ATTRIBUTES:
            raise AttributeError(f"{attr_name}: the environments offer {', '.join(_SHARED_ATTRIBUTES)}")
        return [getattr(self.venv, attr_name)] * len(indices)

    def set_attr(self, attr_name, value, indices=None):
        raise AttributeError(f"{attr_name}: the environments' options are fixed at construction")

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        indices = self._check_indices(indices)
        if method_name == "snapshot":
            return [self.venv.snapshot(i) for i in indices]
        raise AttributeError(f"{method_name}: the environments offer the method snapshot")

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._check_indices(indices))
