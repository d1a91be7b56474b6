"""The native vector environment and its Stable-Baselines3 adapter: environment i equals a
single CpgBiped-v0 with its seed, bit for bit, for any N and thread count, under Gymnasium
1.x's and SB3's contracts; bad input is refused by name. Runs in the venv with Gymnasium 1.x
and SB3 (tests/.venv-rl, made by scripts/test.sh)."""

import gymnasium as gym
import numpy as np
import pytest

if int(gym.__version__.split(".")[0]) < 1:
    pytest.skip("the vector environment needs Gymnasium 1.x (tests/.venv-rl)", allow_module_level=True)

from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode

import cpg_biped
from cpg_biped.env import CpgBipedEnv
from cpg_biped.vector import CpgBipedVectorEnv

# Short episodes and random actions: envs fall and time out at different steps, so the
# autoreset runs many times.
OPTIONS = {"time_limit": 1.5, "perturb": True}


def actions_for(n, steps, seed=0):
    return np.random.default_rng(seed).normal(0.0, 3.0, (steps, n, 6))


def single_runs(n, seed, actions, autoreset, **options):
    """What n single environments give under Gymnasium's vector contract, stepped by hand."""
    envs = [CpgBipedEnv(**options) for _ in range(n)]
    first = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    ended = [False] * n
    rows = []
    for a in actions:
        obs, rew, term, trunc, final = [], [], [], [], {}
        for i, e in enumerate(envs):
            if autoreset == AutoresetMode.NEXT_STEP and ended[i]:
                o, _ = e.reset()
                r, te, tr = 0.0, False, False
            else:
                o, r, te, tr, _ = e.step(a[i])
                if autoreset == AutoresetMode.SAME_STEP and (te or tr):
                    final[i] = o
                    o, _ = e.reset()
            ended[i] = te or tr
            obs.append(o)
            rew.append(r)
            term.append(te)
            trunc.append(tr)
        rows.append((np.stack(obs), np.array(rew), np.array(term), np.array(trunc), final))
    return first, rows


@pytest.mark.parametrize("n", [1, 5, 16])
@pytest.mark.parametrize("threads", [1, 2])
def test_environment_i_equals_a_single_environment_with_its_seed(n, threads):
    actions = actions_for(n, 300)
    first, expected = single_runs(n, 40, actions, AutoresetMode.NEXT_STEP, **OPTIONS)
    envs = gym.make_vec("CpgBiped-v0", num_envs=n, threads=threads, **OPTIONS)
    assert isinstance(envs.unwrapped, CpgBipedVectorEnv)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, _ = envs.reset(seed=40)
    assert np.array_equal(obs, first)
    ends = 0
    for t, (a, (o, r, te, tr, _)) in enumerate(zip(actions, expected)):
        got = envs.step(a)
        assert np.array_equal(got[0], o), f"step {t}"
        assert np.array_equal(got[1], r) and np.array_equal(got[2], te) and np.array_equal(got[3], tr), f"step {t}"
        ends += int((te | tr).sum())
    assert ends >= n, "every environment ends an episode at least once"


def test_same_step_autoreset_gives_the_final_observation_and_the_new_episode():
    n = 4
    actions = actions_for(n, 250, seed=1)
    first, expected = single_runs(n, 7, actions, AutoresetMode.SAME_STEP, **OPTIONS)
    envs = gym.make_vec("CpgBiped-v0", num_envs=n, autoreset_mode=AutoresetMode.SAME_STEP, **OPTIONS)
    assert envs.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert np.array_equal(envs.reset(seed=7)[0], first)
    finals = 0
    for a, (o, r, te, tr, final) in zip(actions, expected):
        obs, rew, term, trunc, info = envs.step(a)
        assert np.array_equal(obs, o) and np.array_equal(rew, r)
        assert np.array_equal(term, te) and np.array_equal(trunc, tr)
        for i, last in final.items():
            assert info["_final_obs"][i] and np.array_equal(info["final_obs"][i], last)
            assert info["final_info"]["_time_s"][i]
            finals += 1
        if not final:
            assert "final_obs" not in info
    assert finals >= n


def test_disabled_autoreset_resets_by_mask_and_refuses_a_step_past_the_end():
    envs = CpgBipedVectorEnv(3, autoreset_mode="DISABLED", time_limit=0.05)
    envs.reset(seed=0)
    for _ in range(5):
        _, _, _, truncated, _ = envs.step(np.zeros((3, 6)))
    assert truncated.all()
    with pytest.raises(ValueError, match=r"environments \[0, 1, 2\] have ended"):
        envs.step(np.zeros((3, 6)))
    obs, info = envs.reset(options={"reset_mask": np.array([True, False, True])})
    assert np.array_equal(info["_time_s"], [True, False, True]) and info["time_s"][0] == 0.0
    with pytest.raises(ValueError, match=r"environments \[1\] have ended"):
        envs.step(np.zeros((3, 6)))


def test_infos_hold_gymnasiums_masked_arrays_and_the_fall_cause():
    envs = CpgBipedVectorEnv(2)
    envs.reset(seed=3)
    single = CpgBipedEnv()
    single.reset(seed=4)
    push = np.zeros((2, 6))
    push[1] = 20.0  # environment 1 falls
    for _ in range(300):
        _, _, terminated, _, info = envs.step(push)
        _, _, fell, _, single_info = single.step(push[1])
        if terminated[1]:
            break
    assert terminated[1] and fell and not terminated[0]
    assert info["fall_cause"][1] == single_info["fall_cause"] and info["_fall_cause"].tolist() == [False, True]
    assert info["hip_x"][1] == single_info["hip_x"] and info["time_s"][1] == single_info["time_s"]
    assert info["_hip_x"].all()


def test_unseeded_resets_are_drawn_as_a_single_environments_are():
    envs = CpgBipedVectorEnv(2, perturb=True)
    envs.reset(seed=[5, None])
    a, _ = envs.reset()
    single = CpgBipedEnv(perturb=True)
    single.reset(seed=5)
    assert np.array_equal(a[0], single.reset()[0])
    b, _ = envs.reset(seed=[5, 6])
    c, _ = envs.reset(seed=[5, 6])
    assert np.array_equal(b, c) and not np.array_equal(b[0], b[1])


def test_the_residual_and_model_options_reach_every_environment():
    theta = cpg_biped.PRESETS["ht"]
    envs = gym.make_vec("CpgBiped-v0", num_envs=3, residual=theta, terrain="rough:0.01", u0=5.8)
    single = gym.make("CpgBiped-v0", residual=theta, terrain="rough:0.01", u0=5.8).unwrapped
    assert envs.unwrapped.model_json() == single._sim.model_json()
    envs.reset(seed=0)
    single.reset(seed=2)
    for _ in range(200):
        obs, *_ = envs.step(np.zeros((3, 6)))
        o, *_ = single.step(np.zeros(6))
    assert np.array_equal(obs[2], o)
    frames = gym.make_vec("CpgBiped-v0", num_envs=2, render_mode="rgb_array")
    frames.reset(seed=0)
    images = frames.render()
    assert len(images) == 2 and images[0].shape == (240, 480, 3)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: CpgBipedVectorEnv(0), "num_envs: expected 1 to"),
        (lambda: CpgBipedVectorEnv(2, threads=0), "threads: expected 1 to 1024"),
        (lambda: CpgBipedVectorEnv(2, autoreset_mode="sometimes"), "autoreset_mode: expected one of"),
        (lambda: CpgBipedVectorEnv(2, slope=95), "slope"),
        (lambda: CpgBipedVectorEnv(2, residual=[np.nan] * 8), "residual"),
        (lambda: CpgBipedVectorEnv(2, time_limit=0), "time_limit"),
        (lambda: CpgBipedVectorEnv(2, colour="red"), "colour"),
    ],
)
def test_bad_construction_is_a_value_error_naming_it(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_a_bad_action_or_seed_is_a_value_error_naming_it():
    envs = CpgBipedVectorEnv(3)
    envs.reset(seed=0)
    bad = np.zeros((3, 6))
    bad[2, 4] = np.nan
    with pytest.raises(ValueError, match=r"environment 2's action\[4\] is NaN"):
        envs.step(bad)
    with pytest.raises(ValueError, match=r"actions: expected shape \(3, 6\), got \(3, 5\)"):
        envs.step(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"seed: expected 3 seeds"):
        envs.reset(seed=[1, 2])
    with pytest.raises(ValueError, match=r"seed\[1\]"):
        envs.reset(seed=[1, -2, 3])
    # Nothing was stepped by the refused call: the envs go on as a fresh run.
    obs, *_ = envs.step(np.zeros((3, 6)))
    again = CpgBipedVectorEnv(3)
    again.reset(seed=0)
    assert np.array_equal(obs, again.step(np.zeros((3, 6)))[0])


def test_the_vector_environments_sub_environment_passes_gymnasiums_checker():
    # The vector environment's environment i is CpgBipedEnv; the checker checks that one.
    check_env(CpgBipedEnv())
    envs = CpgBipedVectorEnv(4)
    obs, info = envs.reset(seed=0)
    assert envs.observation_space.contains(obs) and obs.dtype == np.float64
    obs, rewards, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert envs.observation_space.contains(obs)
    assert rewards.dtype == np.float64 and terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert rewards.shape == terminated.shape == truncated.shape == (4,)


# SB3 ------------------------------------------------------------------------------------

def test_the_sb3_adapter_equals_sb3s_own_dummy_vec_env():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import DummyVecEnv

    from cpg_biped.sb3 import CpgBipedVecEnv

    n = 5
    ours = CpgBipedVecEnv(n, **OPTIONS)
    theirs = DummyVecEnv([lambda: CpgBipedEnv(**OPTIONS) for _ in range(n)])
    ours.seed(11)
    theirs.seed(11)
    assert np.array_equal(ours.reset(), theirs.reset())
    dones = 0
    for a in actions_for(n, 300, seed=2):
        o1, r1, d1, i1 = ours.step(a)
        o2, r2, d2, i2 = theirs.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and np.array_equal(d1, d2)
        assert r1.dtype == r2.dtype
        for x, y in zip(i1, i2):
            assert x["TimeLimit.truncated"] == y["TimeLimit.truncated"]
            assert ("terminal_observation" in x) == ("terminal_observation" in y)
            if "terminal_observation" in x:
                assert np.array_equal(x["terminal_observation"], y["terminal_observation"])
                assert x.get("fall_cause") == y.get("fall_cause")
            assert x["hip_x"] == y["hip_x"] and x["time_s"] == y["time_s"]
        dones += int(d1.sum())
    assert dones >= n
    assert ours.get_attr("time_limit") == [1.5] * n and ours.env_is_wrapped(gym.Wrapper) == [False] * n
    with pytest.raises(AttributeError, match="colour"):
        ours.get_attr("colour")


def test_ppo_learns_on_the_adapter():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    from cpg_biped.sb3 import CpgBipedVecEnv

    sb3_check_env(CpgBipedEnv(), warn=True)
    env = CpgBipedVecEnv(4, time_limit=1.0)
    model = PPO("MlpPolicy", env, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    assert model.num_timesteps >= 256
    action, _ = model.predict(env.reset(), deterministic=True)
    assert action.shape == (4, 6)
