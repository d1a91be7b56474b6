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
leg_offsets (rad), dt (s), knee_stop ("smooth" or "as-printed"), fall_height (m),
fall_thigh_angle (rad); ``OPTIONS`` lists them.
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


def evaluate(theta, trials=100, limit=20.0, seed=1, variance=None, push=None, push_window=None,
             other_model=False, file_model=False, **options):
    """The test task: ``trials`` walks of θ from randomised starts, each until a fall or
    ``limit`` s; with ``push`` (m/s) each is pushed once in [5 s, 5 s + ``push_window``]
    (default: one stride of θ), as ``evaluate --push``. θ is 8 or 9 numbers, what
    ``load_theta`` returns, or a shipped walker's name or a θ file's path; ``variance``, if
    given, is θ9 (as ``--variance``), else the file's test variance, else θ9, else 0.01.
    A θ file's model must be the one the options make (terrain aside), as the CLI checks it:
    ``file_model=True`` tests it in the file's model, ``other_model=True`` in the options'.
    Returns a dict with ``successes``, ``trials`` and ``mean_walk_time_s``, as ``cpg-biped
    evaluate --json``."""
    theta, model = _test_theta(theta, variance)
    return _core.evaluate(theta, _count(trials, "trials"), limit, seed, theta[8], push, push_window,
                          model, other_model, file_model, **options)


def robustness(theta, trials=100, limit=20.0, seed=1, variance=None, other_model=False, file_model=False, **options):
    """``cpg-biped robustness``: the test task of θ (as ``evaluate`` takes it) on the five
    slopes of the paper's Tables 1–2, rough ground of ±1, ±2, ±3 and ±5 cm and pushes of
    −1.5, −1, −0.6, +1 and +1.5 m/s. Returns one dict per row: ``name``, ``condition``,
    ``push_window_s`` and ``summary`` (``successes``, ``trials``, ``mean_walk_time_s``)."""
    theta, model = _test_theta(theta, variance)
    return json.loads(_core.robustness(theta, _count(trials, "trials"), limit, seed, theta[8],
                                       model, other_model, file_model, **options))


def train(learner="cma-es", start=None, episodes=5000, seed=1, variance=0.02, terrains=None, **options):
    """A learner run, as ``cpg-biped train``: ``learner`` ("cma-es", "nac" or a preset of the
    paper's actor-critic) from θ ``start`` (None: zero feedback) until it has passed its check
    or run ``episodes`` episodes (in whole iterations: at least one CMA-ES generation or
    natural actor-critic batch, and it stops at the end of the one that reaches them).
    Returns a dict: ``theta`` (numpy, θ9 the test variance),
    ``selected_by``, ``episodes``, ``simulated_s``, ``finished``, ``curve`` (a list of dicts,
    the rows of curve.csv) and ``checkpoint`` (JSON text, which ``train --resume`` takes).
    ``terrains`` is ``train --terrains``: "level,slope:5.7,rough:0.03,push:-1", ...; each
    walk draws one, the check walks each (cma-es and nac)."""
    start = None if start is None else _floats(start, "start")
    out = _core.train(learner, start, episodes, seed, variance, terrains, **options)
    out["theta"] = np.array(out["theta"])
    return out


def load_theta(name_or_path):
    """A θ file: a shipped walker by name ("cma-es-zero", "cma-es-slope", "cma-es-all-terrain")
    or a path to any θ file (``best.json``, the page's "Save θ"), checked by the core. Returns
    the file's dict with ``theta`` as numpy."""
    if name_or_path in SHIPPED_WALKERS:
        return _theta_dict(json.dumps(SHIPPED_WALKERS[name_or_path]), name_or_path)
    if os.path.isfile(name_or_path):
        with open(name_or_path, encoding="utf-8") as f:
            return _theta_dict(f.read(), name_or_path)
    raise ValueError(f"theta: {name_or_path!r} is neither a shipped walker ({', '.join(SHIPPED_WALKERS)}) nor a file")


def _theta_dict(text, source):
    """A θ file's text as its dict, checked by the core (``ThetaFile``); errors name ``source``."""
    try:
        weights, variance, test_variance, model = _core.theta_file(text)
    except ValueError as e:
        raise ValueError(f"theta: {source}: {e}") from None
    data = json.loads(text)
    if not isinstance(data, dict):
        data = {}
    data["theta"] = np.array(weights + ([] if variance is None else [variance]))
    if test_variance is not None:
        data["test_variance"] = test_variance
    if model is not None:
        data["model"] = json.loads(model)  # the model the file was trained or tested in
    return data


def _test_theta(theta, variance):
    """θ1..θ9 to test, from 8 or 9 numbers, a ``load_theta`` dict, or a name or path; and the
    JSON of the model the θ file carries (None for bare numbers)."""
    if isinstance(theta, (str, os.PathLike)):
        theta = load_theta(os.fspath(theta))
    model = None
    if isinstance(theta, dict):
        if "theta" not in theta:
            raise ValueError("theta: the dict holds no \"theta\"")
        numbers = _floats(theta["theta"], "theta")
        variance = variance if variance is not None else theta.get("test_variance")
        model = json.dumps(theta["model"]) if "model" in theta else None
    else:
        numbers = _floats(theta, "theta")
    if len(numbers) not in (8, 9):
        raise ValueError(f"theta: expected 8 or 9 numbers (θ1..θ8, θ9), got {len(numbers)}")
    if variance is None:
        variance = numbers[8] if len(numbers) == 9 else 0.01
    return numbers[:8] + [float(variance)], model


def _count(value, name):
    """A whole number of at least 1, else ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name}: expected a whole number >= 1, got {value!r}")
    if value > 2**32 - 1:
        raise ValueError(f"{name}: at most {2**32 - 1}, got {value}")
    return int(value)


def _floats(values, name):
    """A list of finite floats from any sequence, else ValueError naming ``name``."""
    arr = np.asarray(values, dtype=np.float64).ravel()
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite numbers")
    return arr.tolist()


from . import env as _env  # noqa: E402  (registers CpgBiped-v0)
