"""``CpgBipedVectorEnv``: N ``CpgBiped-v0`` environments stepped in one Rust call.

``gymnasium.make_vec("CpgBiped-v0", num_envs=N)`` (Gymnasium 1.x) builds it through the
registration's ``vector_entry_point``. One ``step`` steps all N simulations in SIMD lanes
across rayon's threads with the GIL released, and the Rust side writes the observations
straight into the returned numpy array.

- Spaces, reward, episode ends, ``info`` keys and the keyword options (``time_limit``,
  ``perturb``, ``residual``, the model's options) are those of ``CpgBiped-v0``
  (cpg_biped.env); ``info`` holds arrays with Gymnasium's ``_key`` masks.
- ``autoreset_mode``: ``AutoresetMode.NEXT_STEP`` (the default: the step after an episode's
  end resets that environment, with reward 0), ``SAME_STEP`` (reset within the ending step,
  the last observation and info in ``info["final_obs"]`` and ``info["final_info"]``) or
  ``DISABLED`` (reset by ``reset(options={"reset_mask": mask})``). The mode is in
  ``metadata["autoreset_mode"]``.
- Seeds as Gymnasium's own vector environments take them: ``reset(seed=s)`` seeds
  environment i with s + i, a list gives one seed per environment. Environment i then follows,
  bit for bit, a single ``CpgBiped-v0`` reset with that seed and stepped with the same actions,
  episode after episode, whatever N and the thread count.
- ``threads``: the simulation threads (None: rayon's pool of one thread per core).
"""

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _core
from .env import (
    OBSERVATION_SIZE,
    CpgBipedEnv,
    checked_render_mode,
    checked_residual,
    checked_time_limit,
    draw,
    single_spaces,
    truncated_at,
)


class CpgBipedVectorEnv(VectorEnv):
    def __init__(
        self,
        num_envs=1,
        render_mode=None,
        time_limit=20.0,
        perturb=False,
        residual=None,
        autoreset_mode=AutoresetMode.NEXT_STEP,
        threads=None,
        **options,
    ):
        if isinstance(autoreset_mode, str):
            modes = {m.value: m for m in AutoresetMode} | {m.name: m for m in AutoresetMode}
            if autoreset_mode not in modes:
                raise ValueError(f"autoreset_mode: expected one of {sorted(modes)}, got {autoreset_mode!r}")
            autoreset_mode = modes[autoreset_mode]
        if not isinstance(autoreset_mode, AutoresetMode):
            raise ValueError(f"autoreset_mode: expected an AutoresetMode, got {autoreset_mode!r}")
        self.render_mode = checked_render_mode(render_mode)
        self.time_limit = checked_time_limit(time_limit)
        self.perturb = bool(perturb)
        self.residual = checked_residual(residual)
        self.autoreset_mode = autoreset_mode
        # ValueError naming num_envs, threads or a model option.
        self._sims = _core.VectorSimulation(num_envs, threads, self.residual, **options)
        self.num_envs = n = self._sims.num_envs()
        self.metadata = {**CpgBipedEnv.metadata, "autoreset_mode": autoreset_mode}
        self.single_action_space, self.single_observation_space = single_spaces()
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        # Environment i's generator, as a single environment's np_random: it draws the
        # simulation seed of each reset without a seed.
        self._env_rngs = [None] * n
        # The last observations returned (a partial reset keeps the others').
        self._observations = np.zeros((n, OBSERVATION_SIZE))
        self._hip_x = np.zeros(n)
        self._time_s = np.zeros(n)
        self._autoreset = np.zeros(n, dtype=np.bool_)
        self._all = np.ones(n, dtype=np.bool_)
        self._none = np.zeros(n, dtype=np.bool_)
        self._seeds = np.zeros(n, dtype=np.uint64)

    def _draw_seeds(self, mask, seeds=None):
        """The simulation seed of each environment in ``mask``, as CpgBipedEnv.reset draws it."""
        for i in np.flatnonzero(mask):
            seed = None if seeds is None else seeds[i]
            if seed is not None:
                self._env_rngs[i], _ = seeding.np_random(int(seed))
                self._seeds[i] = int(seed)
            else:
                if self._env_rngs[i] is None:
                    self._env_rngs[i], _ = seeding.np_random()
                self._seeds[i] = int(self._env_rngs[i].integers(0, 2**63))

    def _reset_where(self, mask, observations, seeds=None):
        """Resets the environments in ``mask``, their observations into ``observations``."""
        self._draw_seeds(mask, seeds)
        self._sims.reset(mask, self._seeds, self.perturb, observations, self._hip_x, self._time_s)

    def _info(self, fallen):
        info = {"hip_x": self._hip_x.copy(), "_hip_x": self._all.copy(), "time_s": self._time_s.copy(), "_time_s": self._all.copy()}
        if fallen.any():
            causes = np.full(self.num_envs, None, dtype=object)
            all_causes = self._sims.fall_causes()
            for i in np.flatnonzero(fallen):
                causes[i] = all_causes[i]
            info["fall_cause"], info["_fall_cause"] = causes, fallen.copy()
        return info

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        if seed is None:
            seeds = None
        elif isinstance(seed, (int, np.integer)):
            if seed < 0:
                raise ValueError(f"seed: expected a seed of 0 or more, got {seed}")
            super().reset(seed=int(seed))  # the vector environment's own np_random
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed: expected {n} seeds (one per environment), got {len(seeds)}")
            for i, s in enumerate(seeds):
                if s is not None and not (isinstance(s, (int, np.integer)) and s >= 0):
                    raise ValueError(f"seed[{i}]: expected a seed of 0 or more or None, got {s!r}")
        mask = self._all
        if options is not None and "reset_mask" in options:
            mask = options["reset_mask"]
            if not (isinstance(mask, np.ndarray) and mask.dtype == np.bool_ and mask.shape == (n,)):
                raise ValueError(f"options['reset_mask']: expected a numpy bool array of shape ({n},)")
            if not mask.any():
                raise ValueError("options['reset_mask']: expected at least one environment to reset")
        # The environments left alone keep their last observation.
        observations = np.empty((n, OBSERVATION_SIZE)) if mask is self._all else self._observations.copy()
        self._reset_where(mask, observations, seeds)
        self._observations = observations
        self._autoreset[mask] = False
        info = self._info(self._none)
        if mask is not self._all:
            info["_hip_x"], info["_time_s"] = mask.copy(), mask.copy()
        return observations, info

    def step(self, actions):
        n = self.num_envs
        actions = np.ascontiguousarray(actions, dtype=np.float64)
        if actions.shape != (n, 6):
            raise ValueError(f"actions: expected shape ({n}, 6), got {actions.shape}")
        # Rust writes every row: the stepped environments' and the reset ones'.
        observations = np.empty((n, OBSERVATION_SIZE))
        skip = self._none
        if self._autoreset.any():
            if self.autoreset_mode == AutoresetMode.NEXT_STEP:
                skip = self._autoreset.copy()
                self._reset_where(skip, observations)
            elif self.autoreset_mode == AutoresetMode.DISABLED:
                raise ValueError(
                    f"step: environments {np.flatnonzero(self._autoreset).tolist()} have ended; "
                    "reset them with reset(options={'reset_mask': mask}) (autoreset_mode DISABLED)"
                )
        rewards = np.empty(n)
        terminated = np.empty(n, dtype=np.bool_)
        self._sims.step(actions, skip, observations, rewards, terminated, self._time_s, self._hip_x)
        truncated = ~terminated & ~skip & truncated_at(self._time_s, self.time_limit)
        ended = terminated | truncated
        info = self._info(terminated)
        if self.autoreset_mode == AutoresetMode.SAME_STEP and ended.any():
            final_obs = np.full(n, None, dtype=object)
            final_info = {}
            for i in np.flatnonzero(ended):
                final_obs[i] = observations[i].copy()
                one = {"hip_x": float(self._hip_x[i]), "time_s": float(self._time_s[i])}
                if terminated[i]:
                    one["fall_cause"] = info["fall_cause"][i]
                final_info = self._add_info(final_info, one, i)
            self._reset_where(ended, observations)
            info = self._info(self._none)
            info["final_obs"], info["_final_obs"] = final_obs, ended.copy()
            info["final_info"], info["_final_info"] = final_info, ended.copy()
        else:
            self._autoreset = ended
        self._observations = observations
        return observations, rewards, terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return tuple(draw(self._sims.joints(i), self._sims.terrain_height) for i in range(self.num_envs))

    def snapshot(self, index):
        """Environment ``index``'s whole state (JSON text), as ``CpgBipedEnv.snapshot``."""
        return self._sims.snapshot(index)

    def model_json(self):
        """The model parameters as JSON."""
        return self._sims.model_json()

