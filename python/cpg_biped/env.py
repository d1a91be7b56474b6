"""The Gymnasium environment ``CpgBiped-v0``: the CPG-driven biped with you as the actor.

- Action: Box(6), the actor's u (docs/model.md §6: added to the flexors' input, subtracted from
  the extensors'), one per joint: hip R, hip L, knee R, knee L, ankle R, ankle L. With
  ``residual=THETA`` the action is an offset on top of the paper's policy mean μ(θ, ω).
- Observation: Box(32): ω (8, docs/model.md §6's order: a2, a3, a4·Ξ4, a5·Ξ5, Ξ4, Ξ5, ȧ4·Ξ4,
  ȧ5·Ξ5), then x1, h1 (hip, m), a2..a5 (rad) and their 6 rates, then the 12 neurons' outputs.
- Reward: −cost of eq. (21).
- Episode end: ``terminated`` at a fall, ``truncated`` at ``time_limit`` s (20 by default).
- Reset: the unperturbed posture unless ``perturb=True``, seeded by ``reset(seed=...)``.
- ``info``: ``hip_x`` (m), ``time_s`` and, after a fall, ``fall_cause``.
- ``render_mode="rgb_array"`` draws the stick figure with numpy.
"""

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core

OBSERVATION_SIZE = 32
# |u| seen from θ_HT's policy stays within a few units; the box leaves room for more.
ACTION_BOUND = 20.0


def checked_render_mode(render_mode):
    if render_mode not in (None, "rgb_array"):
        raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
    return render_mode


def checked_time_limit(time_limit):
    if not (isinstance(time_limit, (int, float)) and np.isfinite(time_limit) and time_limit > 0):
        raise ValueError(f"time_limit: expected a time above 0 s, got {time_limit!r}")
    return float(time_limit)


def checked_residual(residual):
    """θ's 8 weights of ``residual=`` as a list, or None."""
    if residual is None:
        return None
    theta = np.asarray(residual, dtype=np.float64).ravel()
    if theta.size not in (8, 9) or not np.all(np.isfinite(theta)):
        raise ValueError("residual: expected θ as 8 or 9 finite numbers")
    return theta[:8].tolist()


def single_spaces():
    """One environment's action and observation spaces."""
    action = spaces.Box(-ACTION_BOUND, ACTION_BOUND, shape=(6,), dtype=np.float64)
    observation = spaces.Box(-np.inf, np.inf, shape=(OBSERVATION_SIZE,), dtype=np.float64)
    return action, observation


def truncated_at(time_s, time_limit):
    """Whether a step that ended at ``time_s`` reached the time limit."""
    return time_s >= time_limit - 1e-9


class CpgBipedEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}

    def __init__(self, render_mode=None, time_limit=20.0, perturb=False, residual=None, **options):
        self.render_mode = checked_render_mode(render_mode)
        self.time_limit = checked_time_limit(time_limit)
        self.perturb = bool(perturb)
        self.residual = checked_residual(residual)
        self._sim = _core.Simulation(0, **options)  # ValueError for a bad option
        self.action_space, self.observation_space = single_spaces()

    def _info(self, hip_x, time_s, fallen):
        info = {"hip_x": hip_x, "time_s": time_s}
        if fallen:
            info["fall_cause"] = self._sim.fall_cause()
        return info

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        # Without a seed, the draws continue from the environment's generator.
        sim_seed = seed if seed is not None else int(self.np_random.integers(0, 2**63))
        self._sim.reset(sim_seed, self.perturb)
        obs = np.frombuffer(self._sim.observation(), dtype=np.float64)
        return obs, self._info(self._sim.joints()[0], self._sim.time(), False)

    def step(self, action):
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (6,):
            raise ValueError(f"action: expected shape (6,), got {a.shape}")
        # One call into Rust: the step (which checks that the action is finite), the
        # observation and what info needs; the observation's bytes become its array uncopied.
        buf, cost, fallen, time_s, hip_x = self._sim.step_env(a.tolist(), self.residual)
        truncated = (not fallen) and truncated_at(time_s, self.time_limit)
        return np.frombuffer(buf, dtype=np.float64), -cost, fallen, truncated, self._info(hip_x, time_s, fallen)

    def snapshot(self):
        """The simulation's whole state (JSON text)."""
        return self._sim.snapshot()

    def restore(self, snapshot):
        """Continues from a ``snapshot``, bit-identically."""
        self._sim.restore(snapshot)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return draw(self._sim.joints(), self._sim.terrain_height)


def draw(joints, terrain_height, width=480, height=240, scale=120.0):
    """The stick figure (10 joint coordinates, m) over the terrain as an RGB array; the
    camera follows the hip."""
    img = np.full((height, width, 3), (238, 243, 251), dtype=np.uint8)
    hip_x = joints[0]
    ground_y = height - 30

    def px(x, y):
        return (width * 0.45 + (x - hip_x) * scale, ground_y - (y - terrain_height(hip_x)) * scale)

    xs = hip_x + (np.arange(width) - width * 0.45) / scale
    for col, x in enumerate(xs):
        top = int(round(px(x, terrain_height(x))[1]))
        img[max(top, 0):, col] = (217, 205, 180)

    def line(a, b, color, thickness=3):
        (x0, y0), (x1, y1) = px(*a), px(*b)
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
        for t in np.linspace(0.0, 1.0, n):
            x, y = int(round(x0 + t * (x1 - x0))), int(round(y0 + t * (y1 - y0)))
            img[max(y - thickness // 2, 0):max(y + thickness // 2 + 1, 0), max(x - thickness // 2, 0):max(x + thickness // 2 + 1, 0)] = color

    p = [(joints[2 * i], joints[2 * i + 1]) for i in range(5)]
    line(p[0], p[2], (122, 160, 224))  # left leg behind
    line(p[2], p[4], (122, 160, 224))
    line(p[0], p[1], (214, 69, 47))  # right leg in front
    line(p[1], p[3], (214, 69, 47))
    return img


if int(gym.__version__.split(".")[0]) >= 1:
    # Gymnasium 1.x: gym.make_vec steps all environments in one Rust call (cpg_biped.vector).
    gym.register(
        id="CpgBiped-v0",
        entry_point="cpg_biped.env:CpgBipedEnv",
        vector_entry_point="cpg_biped.vector:CpgBipedVectorEnv",
    )
else:
    gym.register(id="CpgBiped-v0", entry_point="cpg_biped.env:CpgBipedEnv")
