#!/usr/bin/env python3
"""Drive cpg_biped.fmu (FMI 2.0, fmpy's FMU2Slave) or cpg_biped_fmi3.fmu (FMI 3.0,
FMU3Slave) as an external actor.

Every 0.01 s: read omega_1..8 (FMI 3.0: the array omega), compute the paper's policy mean
mu(theta, omega) of eq. (19) (with Taga's sign of theta_5, docs/model.md §6), write it to
u_1..u_6 (the array u). With actor_enabled = false the FMU is the bare CPG-coupled system
and this script is the actor.

    python examples/external_actor.py cpg_biped.fmu            # theta_HT, 20 s
    python examples/external_actor.py cpg_biped.fmu --compare  # and against the internal actor
    python examples/external_actor.py cpg_biped_fmi3.fmu --compare
"""
import argparse
import shutil

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

THETA_HT = [1.5, 1.0, 1.5, 1.5, 3.0, 1.5, 3.0, 1.5]
CONTROL_INTERVAL = 0.01


def policy_mean(t, w):
    """mu of eq. (19), term by term in the order the Rust core evaluates it."""
    return [
        t[0] * w[0] - t[1] * w[1] + t[2] * w[2] + t[3] * w[5],
        t[0] * w[1] - t[1] * w[0] + t[2] * w[3] + t[3] * w[4],
        -(t[4] * w[3]),
        -(t[4] * w[2]),
        -(t[5] * w[2]) - t[6] * w[3] - t[7] * w[6],
        -(t[5] * w[3]) - t[6] * w[2] - t[7] * w[7],
    ]


class Fmi2:
    """FMI 2.0: scalars theta_1..8, omega_1..8, u_1..6."""

    def __init__(self, md, unzipdir):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName="actor")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)

    def start(self, theta, actor_enabled):
        self.fmu.setBoolean([self.vr["actor_enabled"]], [actor_enabled])
        self.fmu.setReal([self.vr[f"theta_{i + 1}"] for i in range(8)], list(theta))
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def omega(self):
        return self.fmu.getReal([self.vr[f"omega_{i + 1}"] for i in range(8)])

    def set_u(self, u):
        self.fmu.setReal([self.vr[f"u_{k + 1}"] for k in range(6)], u)

    def read(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def step(self, t):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=CONTROL_INTERVAL)


class Fmi3(Fmi2):
    """FMI 3.0: the arrays theta (9), omega (8) and u (6)."""

    def __init__(self, md, unzipdir):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName="actor")
        self.fmu.instantiate()

    def start(self, theta, actor_enabled):
        self.fmu.setBoolean([self.vr["actor_enabled"]], [actor_enabled])
        self.fmu.setFloat64([self.vr["theta"]], list(theta) + [0.0])  # θ9 = 0
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def omega(self):
        return self.fmu.getFloat64([self.vr["omega"]], nValues=8)

    def set_u(self, u):
        self.fmu.setFloat64([self.vr["u"]], u)

    def read(self, names):
        return self.fmu.getFloat64([self.vr[n] for n in names])


def run(fmu_path, theta=THETA_HT, duration=20.0, external=True, record=("x1", "h1")):
    """Simulates `duration` s; returns [(t, *record)] after every 0.01 s step."""
    md = read_model_description(fmu_path)
    unzipdir = extract(fmu_path)
    api = (Fmi3 if md.fmiVersion.startswith("3") else Fmi2)(md, unzipdir)
    try:
        api.start(theta, actor_enabled=not external)
        rows = []
        steps = int(round(duration / CONTROL_INTERVAL))
        for i in range(steps):
            t = i * CONTROL_INTERVAL
            if external:
                api.set_u(policy_mean(theta, api.omega()))
            api.step(t)
            rows.append((t + CONTROL_INTERVAL, *api.read(record)))
        api.fmu.terminate()
    finally:
        api.fmu.freeInstance()
        shutil.rmtree(unzipdir, ignore_errors=True)
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("fmu", nargs="?", default="cpg_biped.fmu")
    p.add_argument("--duration", type=float, default=20.0)
    p.add_argument("--compare", action="store_true", help="also run the internal actor and compare")
    a = p.parse_args()
    ext = run(a.fmu, duration=a.duration, external=True)
    print(f"external actor: hip x = {ext[-1][1]:.6f} m at t = {ext[-1][0]:.2f} s")
    if a.compare:
        internal = run(a.fmu, duration=a.duration, external=False)
        diff = max(abs(e[1] - i[1]) for e, i in zip(ext, internal))
        print(f"internal actor: hip x = {internal[-1][1]:.6f} m; max |difference| = {diff:.3e} m")


if __name__ == "__main__":
    main()
