"""cpg_biped: Taga's five-link biped driven by a CPG, and the learners of Mori et al. (2004),
from the project's Rust core (nothing is re-implemented here).

- ``Simulation``: the coupled system stepped one control interval (0.01 s) at a time with
  your u; ``reset``, ``step``, ``feedback``, ``snapshot`` and ``restore``.
- ``evaluate(theta, ...)`` and ``train(learner=..., ...)``: the CLI's test task and learners,
  which release the GIL while Rust runs; ``evaluate(..., push=DV)`` pushes each trial.
- ``robustness(theta, ...)``: ``cpg-biped robustness``'s report (slopes, rough ground, pushes).
- ``load_theta(name_or_path)``: a shipped walker (``thetas/``) or any θ file.
- The Gymnasium environment ``CpgBiped-v0`` (``cpg_biped.env``), registered on import.

Model options (every function and the environment take them as keywords, with the CLI's
names): u0, terrain ("level", "slope:DEG[:START_M]", "rough:AMP_M[:SPACING_M[:SEED]]" or a
path to a .csv of x,height), slope (degrees), slope_start (m), incline, angles_from,
leg_offsets (rad), fall_height (m), fall_thigh_angle (rad).
"""

import json
import os

import numpy as np

from . import _core
from ._core import Simulation, policy_mean

OPTIONS = tuple(_core.OPTIONS)
PRESETS = {name: np.array(weights) for name, weights in _core.presets()}
SHIPPED_WALKERS = {name: json.loads(text) for name, text in _core.shipped_walkers()}

__all__ = ["Simulation", "evaluate", "robustness", "train", "load_theta", "policy_mean", "OPTIONS", "PRESETS", "SHIPPED_WALKERS"]


def evaluate(theta, trials=100, limit=20.0, seed=1, variance=0.01, push=None, push_window=None, **options):
    """The test task: ``trials`` walks of θ (8 or 9 numbers; with 8, θ9 = ``variance``) from
    randomised starts, each until a fall or ``limit`` s; with ``push`` (m/s) each is pushed
    once in [5 s, 5 s + ``push_window``] (default: one stride of θ), as ``evaluate --push``.
    Returns a dict with ``successes``, ``trials`` and ``mean_walk_time_s``, as ``cpg-biped
    evaluate --json``."""
    return _core.evaluate(_floats(theta, "theta"), trials, limit, seed, variance, push, push_window, **options)


def robustness(theta, trials=100, limit=20.0, seed=1, variance=0.01, **options):
    """``cpg-biped robustness``: the test task of θ on the five slopes of the paper's Tables
    1–2, rough ground of ±1, ±2, ±3 and ±5 cm and pushes of −1.5, −1, −0.6, +1 and +1.5 m/s.
    Returns one dict per row: ``name``, ``condition``, ``push_window_s`` and ``summary``
    (``successes``, ``trials``, ``mean_walk_time_s``)."""
    return json.loads(_core.robustness(_floats(theta, "theta"), trials, limit, seed, variance, **options))


def train(learner="cma-es", start=None, episodes=5000, seed=1, variance=0.1, terrains=None, **options):
    """A learner run, as ``cpg-biped train``: ``learner`` ("cma-es", "nac" or a preset of the
    paper's actor-critic) from θ ``start`` (None: zero feedback) until it has passed its check
    or run ``episodes`` episodes. Returns a dict: ``theta`` (numpy, θ9 the test variance),
    ``selected_by``, ``episodes``, ``simulated_s``, ``finished``, ``curve`` (a list of dicts,
    the rows of curve.csv) and ``checkpoint`` (JSON text, which ``train --resume`` takes).
    ``terrains`` is ``train --terrains``: "level,slope:5.7,rough:0.03,push:-1", ...; each
    walk draws one, the check walks each (cma-es and nac)."""
    start = None if start is None else _floats(start, "start")
    out = _core.train(learner, start, episodes, seed, variance, terrains, **options)
    out["theta"] = np.array(out["theta"])
    return out


def load_theta(name_or_path):
    """A θ file: a shipped walker by name ("cma-es-zero", "cma-es-slope") or a path to any θ
    file (``best.json``, the page's "Save θ"). Returns the file's dict with ``theta`` as numpy."""
    if name_or_path in SHIPPED_WALKERS:
        data = json.loads(json.dumps(SHIPPED_WALKERS[name_or_path]))
    elif os.path.exists(name_or_path):
        with open(name_or_path, encoding="utf-8") as f:
            data = json.load(f)
    else:
        raise ValueError(f"theta: {name_or_path!r} is neither a shipped walker ({', '.join(SHIPPED_WALKERS)}) nor a file")
    if not isinstance(data, dict) or "theta" not in data:
        raise ValueError(f"theta: {name_or_path!r} holds no \"theta\"")
    data["theta"] = np.array(_floats(data["theta"], "theta"))
    return data


def _floats(values, name):
    """A list of finite floats from any sequence, else ValueError naming ``name``."""
    arr = np.asarray(values, dtype=np.float64).ravel()
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite numbers")
    return arr.tolist()


from . import env as _env  # noqa: E402  (registers CpgBiped-v0)
