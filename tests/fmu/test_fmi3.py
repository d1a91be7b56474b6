"""End-to-end tests of cpg_biped_fmi3.fmu, the FMI 3.0 Co-Simulation FMU, with fmpy: the same
core, variables and behaviour as the FMI 2.0 FMU, with θ, u and ω as arrays."""
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave, fmi3ValueReference

ROOT = Path(__file__).resolve().parents[2]
FMU3 = Path(os.environ.get("CPG_BIPED_FMU3", ROOT / "cpg_biped_fmi3.fmu"))
FMU2 = Path(os.environ.get("CPG_BIPED_FMU", ROOT / "cpg_biped.fmu"))
sys.path.insert(0, str(ROOT / "examples"))
import external_actor  # noqa: E402

THETAS = {
    "ht": [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5],
    "rl": [0.72, 0.73, 4.5, 1.3, 0.58, 3.7, 5.3, 2.3],
    "rl-flat": [1.46, 0.96, 1.39, 1.49, 2.73, 1.33, 2.72, 1.23],
    "rl-slope": [1.51, 1.00, 2.55, 1.51, 1.66, 1.39, 2.87, 1.47],
}
BIN = Path(sys.executable).parent


def test_fmpy_validate_reports_no_problems():
    out = subprocess.run([BIN / "fmpy", "validate", str(FMU3)], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "No problems found" in out.stdout


def test_arrays_dimensions_and_platforms():
    md = read_model_description(str(FMU3))
    assert md.fmiVersion == "3.0"
    names = {v.name: v for v in md.modelVariables}
    for name, size, causality in [("theta", 9, "parameter"), ("u", 6, "input"), ("omega", 8, "output")]:
        v = names[name]
        assert v.type == "Float64" and v.causality == causality
        assert [int(d.start) for d in v.dimensions] == [size]
    assert names["time"].causality == "independent"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate  # fmpy's spelling
    with zipfile.ZipFile(FMU3) as z:
        libs = {n for n in z.namelist() if n.startswith("binaries/")}
    assert libs == {"binaries/x86_64-linux/cpg_biped.so", "binaries/x86_64-windows/cpg_biped.dll"}


def test_fmpy_simulate_walks_20_s_as_the_fmi2_fmu(tmp_path):
    out = tmp_path / "result.csv"
    subprocess.run([BIN / "fmpy", "simulate", str(FMU3), "--output-file", str(out)], check=True)
    r3 = np.genfromtxt(out, delimiter=",", names=True)
    assert r3["time"][-1] == pytest.approx(20.0)
    assert r3["x1"][-1] > 20.0
    r2 = simulate_fmu(str(FMU2), output=["x1"])
    assert r3["x1"][-1] == r2["x1"][-1]  # the same core, bit for bit


@pytest.mark.parametrize("name", list(THETAS))
def test_paper_theta_walks_20_s(name):
    r = simulate_fmu(str(FMU3), start_values={"theta": np.array(THETAS[name] + [0.0])}, output=["x1", "fallen"])
    assert r["time"][-1] == pytest.approx(20.0)
    assert r["x1"][-1] > 20.0, f"{name} reached {r['x1'][-1]} m"
    assert not r["fallen"].any()


def test_external_python_actor_reproduces_the_internal_actor():
    ext = external_actor.run(str(FMU3), duration=20.0, external=True, record=("x1", "h1", "a4"))
    internal = external_actor.run(str(FMU3), duration=20.0, external=False, record=("x1", "h1", "a4"))
    assert ext == internal  # bit for bit
    assert ext[-1][1] > 20.0


@pytest.fixture
def importer():
    """An instantiated FMU3Slave whose log messages are collected in `.messages`."""
    md = read_model_description(str(FMU3))
    unzipdir = extract(str(FMU3))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    class Importer:
        def __init__(self):
            self.md, self.vr, self.messages = md, vr, messages
            self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir,
                                 modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")

        def instantiate(self, **kwargs):
            self.fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()),
                                 **kwargs)

        def logged(self, needle):
            return any(needle in m for m in messages)

    s = Importer()
    yield s
    if s.fmu.component:
        s.fmu.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)


def test_bad_calls_are_errors_with_log_messages(importer):
    s = importer
    s.instantiate()
    fmu, vr = s.fmu, s.vr
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    assert s.logged("fmi3DoStep is not allowed in state Instantiated")
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["theta"]], [1.0] * 8)  # an array of 9
    assert s.logged("nValues is 8 but the value references hold 9 values")
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["theta"]], [float("nan")] + [1.0] * 8)
    assert s.logged("theta_1: value must be finite")
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["x1"]], [1.0])
    assert s.logged("x1 is an output and cannot be set")
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["time"]], [1.0])
    assert s.logged("time is the independent variable and cannot be set")
    with pytest.raises(FMICallException):
        fmu.setInt32([vr["x1"]], [1])
    assert s.logged("x1 (value reference")
    with pytest.raises(FMICallException):
        fmu.setFloat64([10_000], [1.0])
    assert s.logged("value reference 10000 does not exist")
    with pytest.raises(FMICallException):
        fmu.setUInt8([vr["x1"]], [1])
    assert s.logged("not a UInt8 variable")
    with pytest.raises(FMICallException):
        fmu.enterEventMode()
    assert s.logged("fmi3EnterEventMode: not supported")
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.01)
    assert s.logged("currentCommunicationPoint 0.5 is not the FMU's time 0")
    with pytest.raises(FMICallException):
        fmu.setFloat64([vr["u0"]], [6.0])  # fixed: not after initialization
    assert s.logged("u0 (Fixed Parameter) cannot be set in state StepComplete")
    with pytest.raises(FMICallException):  # NULL output arguments
        fmu.fmi3DoStep(fmu.component, 0.0, 0.01, True, None, None, None, None)
    assert s.logged("eventHandlingNeeded is NULL")
    with pytest.raises(FMICallException):
        fmu.fmi3GetFloat64(fmu.component, (fmi3ValueReference * 1)(vr["x1"]), 1, None, 1)
    assert s.logged("values is NULL but holds 1 values")
    # The instance still works after the refused calls.
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    assert fmu.getFloat64([vr["time"]]) == [pytest.approx(0.01)]
    fmu.terminate()


def test_a_wrong_token_or_event_mode_is_refused_at_instantiation(importer):
    s = importer
    s.fmu.guid = "{00000000-0000-0000-0000-000000000000}"
    with pytest.raises(Exception):
        s.instantiate()
    assert s.logged("does not match this FMU's")
    s.fmu.guid = s.md.guid
    with pytest.raises(Exception):
        s.instantiate(eventModeUsed=True)
    assert s.logged("eventModeUsed: this FMU has no event mode")


@pytest.mark.parametrize("early_return", [True, False])
def test_a_fall_terminates_the_simulation_and_returns_early_when_allowed(importer, early_return):
    s = importer
    s.instantiate(earlyReturnAllowed=early_return)
    fmu, vr = s.fmu, s.vr
    fmu.setFloat64([vr["slope_deg"]], [2.9])  # θ_HT falls on the 2.9° up-slope
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    t, h = 0.0, 1.0
    while True:
        event, terminate, early, last = fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        assert not event
        if terminate:
            break
        assert not early and last == pytest.approx(t + h)
        t += h
    assert fmu.getBoolean([vr["fallen"]]) == [True]
    assert t < 20.0
    if early_return:
        assert early and t < last < t + h - 1e-9  # at the fall's control interval
    else:
        assert not early and last == pytest.approx(t + h)  # the step completed
    assert fmu.getFloat64([vr["time"]]) == [pytest.approx(last)]
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=last, communicationStepSize=h)
    fmu.terminate()


def test_fmu_state_round_trips_bit_identically(importer):
    s = importer
    s.instantiate()
    fmu, vr = s.fmu, s.vr
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()

    def run(t0, n):
        out = []
        for i in range(n):
            fmu.doStep(currentCommunicationPoint=t0 + i * 0.01, communicationStepSize=0.01)
            out.append(fmu.getFloat64([vr["omega"]], nValues=8))
        return out

    run(0.0, 200)
    state = fmu.getFMUState()
    reference = run(2.0, 100)
    data = fmu.serializeFMUState(state)
    fmu.setFMUState(state)
    assert run(2.0, 100) == reference
    restored = fmu.deserializeFMUState(data)
    fmu.setFMUState(restored)
    assert run(2.0, 100) == reference
    with pytest.raises(FMICallException):
        fmu.deserializeFMUState(b"definitely not a state")
    assert s.logged("not a cpg_biped FMU state")
    fmu.freeFMUState(state)
    fmu.freeFMUState(restored)
    fmu.terminate()


def test_a_theta_file_reaches_the_fmi3_fmu_through_the_documented_fmpy_line(tmp_path):
    """docs/usage.md's line: fmu_start_values.py --fmi3 FILE | xargs fmpy simulate FMU3
    --start-values. The array `theta` takes the file's θ: θ = 0 falls within a second,
    cma-es-zero walks 20 s, as through FMI 2.0."""
    zero = tmp_path / "zero.json"
    zero.write_text('{"theta": [0, 0, 0, 0, 0, 0, 0, 0, 0.01]}')
    ends = {}
    for path in (zero, ROOT / "thetas" / "cma-es-zero.json"):
        values = subprocess.run([sys.executable, str(ROOT / "scripts" / "fmu_start_values.py"), "--fmi3", str(path)],
                                check=True, capture_output=True, text=True).stdout
        out = tmp_path / f"{path.stem}.csv"
        subprocess.run(f"xargs {BIN / 'fmpy'} simulate {FMU3} --output-variables x1 fallen --output-file {out} --start-values",
                       shell=True, input=values, text=True, check=True)
        r = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
        ends[path.stem] = (r["time"][-1], bool(r["fallen"][-1]))
    assert ends["zero"][1] and ends["zero"][0] < 1.0, ends
    assert ends["cma-es-zero"] == (pytest.approx(20.0), False), ends
