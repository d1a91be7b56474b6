#!/usr/bin/env python3
"""Drive cpg_biped.fmu as an external actor with fmpy's FMU2Slave.

Every 0.01 s: read omega_1..8, compute the paper's policy mean mu(theta, omega) of eq. (19)
(with Taga's sign of theta_5, docs/model.md §6), write it to u_1..u_6. With
actor_enabled = false the FMU is the bare CPG-coupled system and this script is the actor.

    python examples/external_actor.py cpg_biped.fmu            # theta_HT, 20 s
    python examples/external_actor.py cpg_biped.fmu --compare  # and against the internal actor
"""
import argparse
import shutil

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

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


def run(fmu_path, theta=THETA_HT, duration=20.0, external=True, record=("x1", "h1")):
    """Simulates `duration` s; returns [(t, *record)] after every 0.01 s step."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="actor")
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.setBoolean([vr["actor_enabled"]], [not external])
        fmu.setReal([vr[f"theta_{i + 1}"] for i in range(8)], list(theta))
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        omega = [vr[f"omega_{i + 1}"] for i in range(8)]
        inputs = [vr[f"u_{k + 1}"] for k in range(6)]
        rec = [vr[n] for n in record]
        rows = []
        steps = int(round(duration / CONTROL_INTERVAL))
        for i in range(steps):
            t = i * CONTROL_INTERVAL
            if external:
                fmu.setReal(inputs, policy_mean(theta, fmu.getReal(omega)))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=CONTROL_INTERVAL)
            rows.append((t + CONTROL_INTERVAL, *fmu.getReal(rec)))
        fmu.terminate()
    finally:
        fmu.freeInstance()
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
