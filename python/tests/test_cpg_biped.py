"""The Python package: its Gymnasium environment keeps Gymnasium's contract, drives the Rust
core bit for bit as the CLI does, and refuses bad arguments by name."""

import json
import os
import subprocess

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import cpg_biped
from cpg_biped.env import CpgBipedEnv

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("CPG_BIPED_CLI", os.path.join(ROOT, "target", "release", "cpg-biped"))
THETA_HT = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5]


def mu(theta, w):
    """The policy mean of eq. (19)-(20), term by term in the core's order (docs/model.md §6)."""
    t = theta
    return [
        t[0] * w[0] - t[1] * w[1] + t[2] * w[2] + t[3] * w[5],
        t[0] * w[1] - t[1] * w[0] + t[2] * w[3] + t[3] * w[4],
        -(t[4] * w[3]),
        -(t[4] * w[2]),
        -(t[5] * w[2]) - t[6] * w[3] - t[7] * w[6],
        -(t[5] * w[3]) - t[6] * w[2] - t[7] * w[7],
    ]


def cli(*args):
    return json.loads(subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout)


def test_the_environment_passes_gymnasiums_checker():
    env = gym.make("CpgBiped-v0")
    check_env(env.unwrapped)
    env.close()


def test_theta_hts_policy_in_python_walks_20_s_to_the_clis_distance():
    env = CpgBipedEnv()
    obs, info = env.reset(seed=0)
    assert obs.shape == (32,) and info["time_s"] == 0.0
    truncated = terminated = False
    steps = 0
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(np.array(mu(THETA_HT, obs[:8])))
        assert reward <= 0.0 or np.isfinite(reward)
        steps += 1
    assert truncated and not terminated, info
    assert steps == 2000 and abs(info["time_s"] - 20.0) < 1e-9
    walked = cli("simulate", "--theta", "ht", "--duration", "20", "--json")
    assert abs(info["hip_x"] - walked["distance_m"]) <= 1e-9, (info["hip_x"], walked["distance_m"])


def test_a_restored_snapshot_continues_bit_identically():
    env = CpgBipedEnv(perturb=True)
    obs, _ = env.reset(seed=3)
    for _ in range(50):
        obs, *_ = env.step(np.array(mu(THETA_HT, obs[:8])))
    snap = env.snapshot()

    def walk_on(obs, n=30):
        seen = []
        for _ in range(n):
            obs, *_ = env.step(np.array(mu(THETA_HT, obs[:8])))
            seen.append(obs)
        return seen

    first = walk_on(obs)
    env.restore(snap)
    second = walk_on(obs)
    assert all(np.array_equal(a, b) for a, b in zip(first, second))
    assert not np.array_equal(first[0], first[-1])


def test_resets_are_seeded_and_the_residual_action_adds_to_the_policy():
    a, b = CpgBipedEnv(perturb=True), CpgBipedEnv(perturb=True)
    assert np.array_equal(a.reset(seed=5)[0], b.reset(seed=5)[0])
    assert not np.array_equal(a.reset(seed=5)[0], a.reset(seed=6)[0])
    # The unperturbed posture is the same whatever the seed.
    c = CpgBipedEnv()
    assert np.array_equal(c.reset(seed=1)[0], c.reset(seed=2)[0])
    # A zero residual on θ_HT is θ_HT's own walk.
    residual, plain = CpgBipedEnv(residual=THETA_HT), CpgBipedEnv()
    obs_r, _ = residual.reset(seed=0)
    obs_p, _ = plain.reset(seed=0)
    for _ in range(100):
        obs_r, *_ = residual.step(np.zeros(6))
        obs_p, *_ = plain.step(np.array(mu(THETA_HT, obs_p[:8])))
    assert np.array_equal(obs_r, obs_p)


def test_a_fall_terminates_with_its_cause_and_rendering_draws():
    env = CpgBipedEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (240, 480, 3) and frame.dtype == np.uint8 and len(np.unique(frame.reshape(-1, 3), axis=0)) >= 3
    terminated = False
    for _ in range(2000):
        _, _, terminated, truncated, info = env.step(np.zeros(6))  # no feedback: it falls
        if terminated or truncated:
            break
    assert terminated and info["fall_cause"] == "the hip too low", info


def test_it_works_in_gymnasium_vector():
    envs = gym.vector.SyncVectorEnv([lambda: gym.make("CpgBiped-v0")] * 2)
    obs, _ = envs.reset(seed=[0, 1])
    assert obs.shape == (2, 32)
    obs, rewards, terminated, truncated, _ = envs.step(np.zeros((2, 6)))
    assert rewards.shape == (2,) and not terminated.any()
    envs.close()


@pytest.mark.parametrize("action, message", [(np.zeros(5), r"action: expected shape \(6,\)"), (np.full(6, np.nan), "action: must be finite")])
def test_a_bad_action_is_a_value_error_naming_it(action, message):
    env = CpgBipedEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(action)


def test_bad_options_are_value_errors_naming_them():
    with pytest.raises(ValueError, match=r"unknown option `slop`: expected one of u0, terrain, slope,"):
        CpgBipedEnv(slop=5.7)
    with pytest.raises(ValueError, match="`slope`: must lie strictly between -45 and 45"):
        CpgBipedEnv(slope=95.0)
    with pytest.raises(ValueError, match="`slope`: "):
        cpg_biped.Simulation(slope="steep")
    with pytest.raises(ValueError, match="`slope_start`: must be left out with incline"):
        cpg_biped.Simulation(incline=True, slope_start=1.0)
    with pytest.raises(ValueError, match="`fall_height`: must be positive"):
        cpg_biped.Simulation(fall_height=-1.0)
    with pytest.raises(ValueError, match="`leg_offsets`: "):
        cpg_biped.Simulation(leg_offsets=[0.1])
    with pytest.raises(ValueError, match="u: expected 6 numbers"):
        cpg_biped.Simulation().step([0.0] * 7)
    with pytest.raises(ValueError, match="theta: expected 8 or 9 numbers"):
        cpg_biped.evaluate([1.0, 2.0])
    with pytest.raises(ValueError, match="learner: expected one of"):
        cpg_biped.train(learner="sgd", episodes=1)


def test_evaluate_is_the_clis_test_task_and_a_slope_option_reaches_it():
    for slope in (0.0, 2.9):
        ours = cpg_biped.evaluate(THETA_HT, trials=10, limit=5.0, slope=slope)
        theirs = cli("evaluate", "--theta", "ht", "--trials", "10", "--limit", "5", "--variance", "0.01", "--seed", "1", "--slope", str(slope), "--json")
        assert ours["successes"] == theirs["successes"] and ours["trials"] == 10
        assert abs(ours["mean_walk_time_s"] - theirs["mean_walk_time_s"]) < 1e-12


def test_train_is_the_clis_learner(tmp_path):
    ours = cpg_biped.train("cma-es", episodes=100, seed=2)
    subprocess.run([CLI, "train", "--learner", "cma-es", "--from", "zero", "--episodes", "100", "--seed", "2", "--out", str(tmp_path), "--quiet"], check=True)
    best = json.loads((tmp_path / "best.json").read_text())
    assert ours["episodes"] == best["episode"]
    assert ours["theta"].tolist() == best["theta"]
    assert ours["curve"][0]["iteration"] == 1 and len(ours["curve"]) >= 4


def test_the_shipped_walkers_load_and_walk():
    assert set(cpg_biped.SHIPPED_WALKERS) == {f[:-5] for f in os.listdir(os.path.join(ROOT, "thetas")) if f.endswith(".json")}
    zero = cpg_biped.load_theta("cma-es-zero")
    assert zero["theta"].shape == (9,) and zero["theta"][8] == 0.01
    assert cpg_biped.evaluate(zero["theta"], trials=5, limit=20.0)["successes"] == 5
    with pytest.raises(ValueError, match="neither a shipped walker"):
        cpg_biped.load_theta("no-such-walker")


def test_a_sweep_on_ray_writes_one_row_per_run(tmp_path):
    from cpg_biped import sweep  # ray: tests/requirements.txt

    sweep.main(["--learners", "cma-es", "--seeds", "2,3", "--episodes", "60", "--slopes", "0,2.9",
                "--trials", "3", "--limit", "5", "--out", str(tmp_path)])
    import csv

    rows = list(csv.DictReader(open(tmp_path / "results.csv", encoding="utf-8")))
    assert [(r["seed"], r["slope_deg"]) for r in rows] == [("2", "0.0"), ("2", "2.9"), ("3", "0.0"), ("3", "2.9")]
    # The table is that of the same 4 runs done serially, bit for bit (but the wall times).
    serial = [sweep.run_one("cma-es", seed, slope, "zero", 60, 3, 5.0) for seed in (2, 3) for slope in (0.0, 2.9)]
    for got, want in zip(rows, serial):
        assert {k: v for k, v in got.items() if k != "wall_s"} == {k: str(v) for k, v in want.items() if k != "wall_s"}
    # Each row is the run that train and evaluate give on their own.
    alone = cpg_biped.train("cma-es", episodes=60, seed=3, slope=2.9)
    assert float(rows[3]["theta_1"]) == alone["theta"][0] and int(rows[3]["episodes"]) == alone["episodes"]
    test = cpg_biped.evaluate(alone["theta"], trials=3, limit=5.0, slope=2.9)
    assert int(rows[3]["successes"]) == test["successes"]
    with pytest.raises(SystemExit):
        sweep.parse(["--learners", "", "--seeds", "1", "--episodes", "1", "--out", str(tmp_path)])


def test_shell_commands_run_as_ray_tasks_in_the_current_directory(tmp_path, monkeypatch):
    from cpg_biped import shell  # ray: tests/requirements.txt

    monkeypatch.chdir(tmp_path)
    status = shell.main(["echo walked > a.txt", "exit 3", "--cpus-per-task", "0.5", "--log", "log.csv"])
    assert status == 1  # one command failed
    assert (tmp_path / "a.txt").read_text() == "walked\n"
    import csv

    rows = list(csv.DictReader(open(tmp_path / "log.csv", encoding="utf-8")))
    assert [(r["command"], r["exit_status"]) for r in rows] == [("echo walked > a.txt", "0"), ("exit 3", "3")]
    assert shell.main(["true", "--log", "ok.csv"]) == 0
    with pytest.raises(SystemExit):
        shell.parse(["true", "--cpus-per-task", "0"])


def test_terrain_and_push_are_the_clis():
    rough = cpg_biped.evaluate(THETA_HT, trials=6, limit=8.0, terrain="rough:0.03")
    theirs = cli("evaluate", "--trials", "6", "--limit", "8", "--terrain", "rough:0.03", "--json")
    assert rough["mean_walk_time_s"] == theirs["mean_walk_time_s"]
    assert rough["mean_walk_time_s"] < 8.0
    pushed = cpg_biped.evaluate(THETA_HT, trials=6, limit=8.0, push=-1.0)
    theirs = cli("evaluate", "--trials", "6", "--limit", "8", "--push", "-1", "--json")
    assert pushed["mean_walk_time_s"] == theirs["mean_walk_time_s"]
    env = CpgBipedEnv(terrain="slope:2.9")
    env.reset(seed=1)
    with pytest.raises(ValueError, match="`terrain`: AMP_M: must lie in"):
        cpg_biped.Simulation(terrain="rough:2")
    with pytest.raises(ValueError, match="`terrain`: give either it or the slope's options"):
        cpg_biped.evaluate(THETA_HT, terrain="level", slope=2.0)
    with pytest.raises(ValueError, match="`push`: must be finite"):
        cpg_biped.evaluate(THETA_HT, push=float("nan"))
    with pytest.raises(ValueError, match="`limit`: must exceed the latest push time"):
        cpg_biped.evaluate(THETA_HT, push=1.0, limit=5.0)


def test_train_over_a_terrain_set_is_the_clis(tmp_path):
    ours = cpg_biped.train("cma-es", episodes=60, seed=2, terrains="level,slope:-5.7,push:1")
    subprocess.run([CLI, "train", "--learner", "cma-es", "--from", "zero", "--episodes", "60", "--seed", "2",
                    "--terrains", "level,slope:-5.7,push:1", "--out", str(tmp_path), "--quiet"], check=True)
    best = json.loads((tmp_path / "best.json").read_text())
    assert ours["theta"].tolist() == best["theta"]
    assert '"terrains"' in ours["checkpoint"]
    with pytest.raises(ValueError, match="terrains: `hills`: unknown terrain"):
        cpg_biped.train("cma-es", episodes=1, terrains="level,hills")
    with pytest.raises(ValueError, match="terrains: only the cma-es and nac learners"):
        cpg_biped.train("default", episodes=1, terrains="level")


def test_the_robustness_report_has_every_row():
    rows = cpg_biped.robustness(THETA_HT, trials=2, limit=7.0)
    assert [r["name"] for r in rows][:2] == ["level", "slope +2.9°"]
    assert len(rows) == 14 and all(r["summary"]["trials"] == 2 for r in rows)
    level = cpg_biped.evaluate(THETA_HT, trials=2, limit=7.0)
    assert rows[0]["summary"]["mean_walk_time_s"] == level["mean_walk_time_s"]


def test_evaluate_takes_what_load_theta_returns_a_name_or_a_path(tmp_path):
    """θ as numbers, load_theta's dict, a walker's name or a θ file's path test alike;
    ``variance`` overrides θ9 as ``--variance`` does."""
    walker = cpg_biped.load_theta("cma-es-zero")
    by_numbers = cpg_biped.evaluate(walker["theta"], trials=3, limit=4.0)
    assert cpg_biped.evaluate(walker, trials=3, limit=4.0) == by_numbers
    assert cpg_biped.evaluate("cma-es-zero", trials=3, limit=4.0) == by_numbers
    path = tmp_path / "best.json"
    path.write_text(json.dumps(cpg_biped.SHIPPED_WALKERS["cma-es-zero"]))
    assert cpg_biped.evaluate(str(path), trials=3, limit=4.0) == by_numbers
    noisy = list(walker["theta"][:8]) + [0.5]
    assert cpg_biped.evaluate(walker["theta"], trials=3, limit=4.0, variance=0.5) == cpg_biped.evaluate(noisy, trials=3, limit=4.0)


def test_bad_counts_theta_files_and_budgets_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="trials: expected a whole number >= 1, got -1"):
        cpg_biped.evaluate(THETA_HT, trials=-1)
    with pytest.raises(ValueError, match="episodes: must be at least 1"):
        cpg_biped.train(episodes=0)
    # A run stops only between iterations: one CMA-ES generation is 12 candidates x 2 walks.
    with pytest.raises(ValueError, match="episodes: 23 is fewer than the 24 episodes of one cma-es iteration"):
        cpg_biped.train(episodes=23)
    assert 24 <= cpg_biped.train(episodes=24, seed=5)["episodes"] < 48
    bad = tmp_path / "bad.json"
    bad.write_text('{"theta": [0, 0, 0, 0, 0, 0, 0, 0, 1e308]}')
    with pytest.raises(ValueError, match=r"theta: .*bad.json: .*theta\[8\]"):
        cpg_biped.load_theta(str(bad))
    with pytest.raises(ValueError, match=r"theta\[8\]"):
        cpg_biped.evaluate(list(THETA_HT[:8]) + [1e308])


def test_every_model_option_of_the_core_is_a_keyword():
    """dt and knee_stop reach Python like every other option: the same model as the CLI's."""
    assert set(cpg_biped.OPTIONS) >= {"dt", "knee_stop", "terrain", "slope", "leg_offsets"}
    fine = cpg_biped.Simulation(dt=5e-5, knee_stop="as-printed")
    coarse = cpg_biped.Simulation()
    assert json.loads(fine.model_json())["timing"]["dt"] == 5e-5
    assert json.loads(fine.model_json())["passive"]["knee_stop"] == "as-printed"
    assert json.loads(coarse.model_json())["timing"]["dt"] == 1e-4
    with pytest.raises(ValueError, match="`dt`: must divide"):
        cpg_biped.Simulation(dt=3e-3)
    with pytest.raises(ValueError, match="`knee_stop`: "):
        cpg_biped.Simulation(knee_stop="hard")


def test_a_theta_file_is_tested_in_its_own_model_or_refused(tmp_path):
    """As the CLI's --theta FILE: a file from another model is refused, naming the way out;
    other_model=True tests it in the call's model, file_model=True in the file's."""
    model = json.loads(cpg_biped.Simulation(u0=6.0).model_json())
    path = tmp_path / "faster.json"
    path.write_text(json.dumps({"theta": list(THETA_HT) + [0.01], "model": model}))
    with pytest.raises(ValueError, match="another model.*file_model=True.*other_model=True"):
        cpg_biped.evaluate(str(path), trials=2, limit=3.0)
    theirs = cpg_biped.evaluate(THETA_HT, trials=2, limit=3.0, u0=6.0)
    assert cpg_biped.evaluate(str(path), trials=2, limit=3.0, u0=6.0) == theirs
    assert cpg_biped.evaluate(str(path), trials=2, limit=3.0, file_model=True) == theirs
    ours = cpg_biped.evaluate(THETA_HT, trials=2, limit=3.0)
    assert cpg_biped.evaluate(str(path), trials=2, limit=3.0, other_model=True) == ours


def test_a_sweep_refuses_an_unknown_learner_before_ray_starts(tmp_path, capsys):
    from cpg_biped import sweep

    with pytest.raises(SystemExit):
        sweep.parse(["--learners", "cma-es,cmaes", "--seeds", "1", "--episodes", "10", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert "--learners: unknown learner 'cmaes': expected one of cma-es, nac, default" in err, err
