"""End-to-end tests of the packaged cpg_biped.fmu with fmpy, fmutool and fmugym."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("CPG_BIPED_FMU", ROOT / "cpg_biped.fmu"))
sys.path.insert(0, str(ROOT / "examples"))
import external_actor  # noqa: E402

THETAS = {
    "ht": [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5],
    "rl": [0.72, 0.73, 4.5, 1.3, 0.58, 3.7, 5.3, 2.3],
    "rl-flat": [1.46, 0.96, 1.39, 1.49, 2.73, 1.33, 2.72, 1.23],
    "rl-slope": [1.51, 1.00, 2.55, 1.51, 1.66, 1.39, 2.87, 1.47],
}
BIN = Path(sys.executable).parent


def cli_fall_time(*args):
    """The fall time, s, of the CLI's `simulate ARGS --stop-on-fall` (θ_HT, 20 s)."""
    cli = subprocess.run([str(ROOT / "target" / "release" / "cpg-biped"), "simulate", *args,
                          "--stop-on-fall", "--json"], check=True, capture_output=True, text=True)
    return json.loads(cli.stdout)["fall_time_s"]


def test_fmpy_validate_reports_no_problems():
    out = subprocess.run([BIN / "fmpy", "validate", str(FMU)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No problems found" in out.stdout


def test_fmutool_check_passes():
    out = subprocess.run([BIN / "fmutool", "-input", str(FMU), "-check"], capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode == 0, text
    assert "compliant with FMI-2.0" in text
    assert "No semantic error" in text


def test_model_description_has_units_and_default_experiment():
    md = read_model_description(str(FMU))
    assert float(md.defaultExperiment.stopTime) == 20.0
    assert float(md.defaultExperiment.stepSize) == 0.01
    names = {v.name: v for v in md.modelVariables}
    assert names["x1"].unit == "m" and names["tau_1"].unit == "N.m"
    assert names["theta_1"].start == "1.5"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


@pytest.mark.parametrize("name", list(THETAS))
def test_fmpy_simulate_paper_theta_walks_20_s(name, tmp_path):
    start = [str(x) for i, v in enumerate(THETAS[name]) for x in (f"theta_{i + 1}", v)]
    out = tmp_path / "result.csv"
    subprocess.run([BIN / "fmpy", "simulate", str(FMU), "--start-values", *start, "--output-file", str(out)], check=True)
    r = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert r["time"][-1] == pytest.approx(20.0)
    assert r["x1"][-1] > 20.0, f"{name} reached {r['x1'][-1]} m"
    assert set(r["fallen"].tolist()) == {False}, "fallen became true"


def test_cli_default_run_walks():
    out = ROOT / "target" / "fmpy-default.csv"
    subprocess.run([BIN / "fmpy", "simulate", str(FMU), "--output-file", str(out)], check=True)
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert data["time"][-1] == pytest.approx(20.0)
    assert data["x1"][-1] > 20.0


def test_uphill_ends_by_a_fall_before_20_s():
    r = simulate_fmu(str(FMU), start_values={"slope_deg": 2.9}, output=["x1", "fallen"])
    assert r["time"][-1] < 20.0
    assert r["fallen"][-1]


def test_slope_start_moves_the_slope():
    level = simulate_fmu(str(FMU), stop_time=10.0, output=["x1", "fallen"])
    far = simulate_fmu(str(FMU), stop_time=10.0, start_values={"slope_deg": 5.7, "slope_start": 30.0},
                       output=["x1", "fallen"])
    assert np.array_equal(far["x1"], level["x1"]), "a slope beyond the walk changed the run"
    near = simulate_fmu(str(FMU), stop_time=10.0, start_values={"slope_deg": 5.7}, output=["x1", "fallen"])
    later = simulate_fmu(str(FMU), stop_time=10.0, start_values={"slope_deg": 5.7, "slope_start": 4.0},
                         output=["x1", "fallen"])
    assert near["fallen"][-1] and later["fallen"][-1]
    assert later["time"][-1] > near["time"][-1] + 2.0


def test_slope_incline_tilts_gravity_as_the_cli_does():
    """slope_incline makes the slope by tilted gravity (docs/ablations.md §1.2), as `--incline`."""
    level = simulate_fmu(str(FMU), stop_time=5.0, output=["x1", "h1"])
    flat = simulate_fmu(str(FMU), stop_time=5.0, start_values={"slope_incline": True}, output=["x1", "h1"])
    assert np.array_equal(flat["x1"], level["x1"]) and np.array_equal(flat["h1"], level["h1"])
    fall = cli_fall_time("--incline", "--slope", "5.7")
    steep = simulate_fmu(str(FMU), start_values={"slope_deg": 5.7, "slope_incline": True},
                         output=["x1", "fallen"])
    assert steep["fallen"][-1]
    assert steep["time"][-1] == pytest.approx(fall, abs=0.011)
    # θ_HT falls on the 2.9° height-profile slope (test above) but walks up the 2.9° incline.
    mild = simulate_fmu(str(FMU), start_values={"slope_deg": 2.9, "slope_incline": True},
                        output=["x1", "fallen"])
    assert mild["time"][-1] == pytest.approx(20.0) and not mild["fallen"][-1]
    assert mild["x1"][-1] > 15.0, "x1 runs along the slope"


def test_slope_incline_from_gravity_reads_angles_as_the_cli_does(capfd):
    """slope_incline_from_gravity reads the angles from gravity's vertical, as `--angles-from
    gravity`: θ_HT, which walks up the 2.9° incline read from its normal, falls at the CLI's
    time; without slope_incline the flag is refused."""
    fall = cli_fall_time("--incline", "--slope", "2.9", "--angles-from", "gravity")
    assert fall < 10.0
    read = simulate_fmu(str(FMU), start_values={"slope_deg": 2.9, "slope_incline": True,
                                                "slope_incline_from_gravity": True},
                        output=["x1", "fallen"])
    assert read["fallen"][-1]
    assert read["time"][-1] == pytest.approx(fall, abs=0.011)
    # fmpy's default logger prints the FMU's messages (a custom `logger=` would outlive its
    # simulate_fmu call inside fmpy's logger proxy when the call raises).
    capfd.readouterr()
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        simulate_fmu(str(FMU), stop_time=1.0, start_values={"slope_incline_from_gravity": True})
    printed = capfd.readouterr().out
    assert "slope_incline_from_gravity: needs slope_incline" in printed, printed


def test_rough_ground_is_the_clis_terrain(capfd):
    """rough_amplitude, rough_spacing and rough_seed are `--terrain rough:A:SPACING:SEED`:
    θ_HT falls on ±3 cm at the CLI's time; another seed is another profile; a slope beside
    rough ground is refused, naming the variable."""
    fall = cli_fall_time("--terrain", "rough:0.03:0.3:1")
    r = simulate_fmu(str(FMU), start_values={"rough_amplitude": 0.03}, output=["x1", "fallen"])
    assert r["fallen"][-1]
    assert r["time"][-1] == pytest.approx(fall, abs=0.011)
    other = simulate_fmu(str(FMU), stop_time=r["time"][-1] - 0.5,
                         start_values={"rough_amplitude": 0.03, "rough_seed": 2}, output=["x1"])
    assert not np.array_equal(other["x1"], r["x1"][: len(other["x1"])])
    capfd.readouterr()
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        simulate_fmu(str(FMU), stop_time=1.0, start_values={"rough_amplitude": 0.01, "slope_deg": 2.9})
    printed = capfd.readouterr().out
    assert "rough_amplitude: rough ground needs slope_deg = 0" in printed, printed


def test_fall_height_sets_when_the_robot_has_fallen(capfd):
    """fall_height is the CLI's --fall-height: θ_HT up the 2.9° slope falls at the CLI's time for
    each height, earlier for a higher one; 0 is refused with the variable's name."""
    times = []
    for height in (0.7, 0.95):
        fall = cli_fall_time("--slope", "2.9", "--fall-height", str(height))
        r = simulate_fmu(str(FMU), start_values={"slope_deg": 2.9, "fall_height": height},
                         output=["h1", "fallen"])
        assert r["fallen"][-1]
        assert r["time"][-1] == pytest.approx(fall, abs=0.011)
        times.append(fall)
    assert times[1] < times[0] - 0.05, f"fall times {times} s"
    capfd.readouterr()
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        simulate_fmu(str(FMU), stop_time=1.0, start_values={"fall_height": 0.0})
    printed = capfd.readouterr().out
    assert "fall_height" in printed, printed


def test_fall_thigh_angle_counts_windmilling_legs_as_fallen(capfd):
    """fall_thigh_angle is the CLI's --fall-thigh-angle: with θ1 = -θ2 = -30 the legs windmill
    round the held-up hip, which docs/model.md's fall (0, off) never counts; with π/2 the robot has
    fallen at the CLI's time; a negative angle is refused by fmi2SetReal, naming the variable."""
    windmill = [-30, 29, 0.24, 2.15, 0.03, 0.25, 0.08, 4.14]
    theta = {f"theta_{i + 1}": v for i, v in enumerate(windmill)}
    off = simulate_fmu(str(FMU), stop_time=2.0, start_values=theta, output=["h1", "a2", "fallen"])
    assert not off["fallen"].any()
    assert off["h1"].min() > 0.9 and abs(off["a2"][-1]) > 100, "the legs should windmill"
    theta_arg = "--theta=" + ",".join(map(str, windmill))
    fall = cli_fall_time(theta_arg, "--fall-thigh-angle", "1.5707963")
    on = simulate_fmu(str(FMU), stop_time=2.0, start_values={**theta, "fall_thigh_angle": 1.5707963},
                      output=["a2", "fallen"])
    assert on["fallen"][-1] and fall < 0.5
    assert on["time"][-1] == pytest.approx(fall, abs=0.011)
    capfd.readouterr()
    with pytest.raises(Exception, match="fmi2SetReal"):
        simulate_fmu(str(FMU), stop_time=1.0, start_values={"fall_thigh_angle": -1.0})
    printed = capfd.readouterr().out
    assert "fall_thigh_angle: -1 is below its minimum 0" in printed, printed


def test_leg_offsets_turn_the_initial_posture():
    turned = simulate_fmu(str(FMU), stop_time=1.0, output=["a2", "a5", "h1"],
                          start_values={"leg_offset_right": -0.08, "leg_offset_left": -0.04})
    level = simulate_fmu(str(FMU), stop_time=1.0, output=["a2", "a5", "h1"])
    assert turned["a2"][0] == pytest.approx(0.45 * np.pi - np.pi / 2 - 0.08, abs=1e-12)
    assert turned["a5"][0] == pytest.approx(0.57 * np.pi - np.pi / 2 - 0.04, abs=1e-12)
    assert level["a2"][0] == pytest.approx(0.45 * np.pi - np.pi / 2, abs=1e-12)
    assert turned["h1"][0] < level["h1"][0] - 0.003
    with pytest.raises(Exception, match="fmi2SetReal"):
        simulate_fmu(str(FMU), stop_time=1.0, start_values={"leg_offset_right": 0.6})


def test_external_python_actor_reproduces_the_internal_actor():
    ext = external_actor.run(str(FMU), duration=20.0, external=True, record=("x1", "h1", "a4"))
    internal = external_actor.run(str(FMU), duration=20.0, external=False, record=("x1", "h1", "a4"))
    diff = max(abs(a - b) for e, i in zip(ext, internal) for a, b in zip(e[1:], i[1:]))
    assert diff < 1e-9
    assert ext[-1][1] > 20.0


def test_fmugym_environment_runs_episodes_with_reset():
    gym = pytest.importorskip("gymnasium")
    from fmugym import FMUGym, FMUGymConfig, VarSpace

    class BipedEnv(FMUGym):
        def __init__(self, config):
            self.init_states = {}
            self.observation = {}
            super().__init__(config)

        def compute_reward(self, obs, info):
            # The paper's cost of eq. (21), negated.
            return -float(self.fmu.getReal([self.cost_vr])[0])

        def _get_terminated(self):
            return bool(self.fmu.getBoolean([self.fallen_vr])[0]), False

    inputs = VarSpace("inputs")
    for k in range(6):
        inputs.add_var_box(f"u_{k + 1}", -1.0, 1.0)
    outputs = VarSpace("outputs")
    for name in ["x1", "h1"] + [f"omega_{i + 1}" for i in range(8)]:
        outputs.add_var_box(name, -1e3, 1e3)
    config = FMUGymConfig(fmu_path=str(FMU), start_time=0.0, stop_time=10.0, sim_step_size=0.01,
                          action_step_size=0.01, inputs=inputs, outputs=outputs,
                          input_noise=VarSpace("input_noise"), output_noise=VarSpace("output_noise"),
                          random_vars=VarSpace("random_vars"), terminations=VarSpace("terminations"))
    env = BipedEnv(config)
    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    env.cost_vr, env.fallen_vr = vr["cost"], vr["fallen"]

    rng = np.random.default_rng(3)
    actions = rng.uniform(-0.05, 0.05, size=(150, 6))
    episodes = []
    for _ in range(2):
        obs, _ = env.reset()
        assert obs[0] == pytest.approx(0.0) and obs[1] == pytest.approx(1.09)
        trace = []
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(a)
            assert np.isfinite(reward) and not terminated
            trace.append(obs.copy())
        episodes.append(np.array(trace))
    assert episodes[0][-1][0] > 1.0, "the walker should advance in 1.5 s"
    np.testing.assert_array_equal(episodes[0], episodes[1])
    env.close()


SHIPPED = sorted((ROOT / "thetas").glob("*.json"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_walkers_walk_20_s_through_the_documented_fmpy_line(path, tmp_path):
    """thetas/README.md's line: fmpy simulate FMU --start-values $(fmu_start_values.py FILE)."""
    values = subprocess.run([sys.executable, str(ROOT / "scripts" / "fmu_start_values.py"), str(path)],
                            check=True, capture_output=True, text=True).stdout.split()
    data = json.loads(path.read_text())
    assert values[values.index("theta_9") + 1] == repr(float(data["test_variance"]))
    out = tmp_path / "result.csv"
    subprocess.run([BIN / "fmpy", "simulate", str(FMU), "--start-values", *values, "--output-file", str(out)],
                   check=True)
    r = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert r["time"][-1] == pytest.approx(20.0)
    assert set(r["fallen"].tolist()) == {False}, f"{path.name} fell"
    assert r["x1"][-1] > 0.3 * 20.0, f"{path.name} reached {r['x1'][-1]} m"
