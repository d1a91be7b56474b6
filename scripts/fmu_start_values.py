#!/usr/bin/env python3
"""Prints a θ file's θ as fmpy start values: `theta_1 V1 ... theta_9 V9` for the FMI 2.0
FMU, or with --fmi3 `theta "V1 ... V9"` for the FMI 3.0 FMU, whose θ is one array variable:

    fmpy simulate cpg_biped.fmu --start-values $(python3 scripts/fmu_start_values.py thetas/cma-es-zero.json)
    python3 scripts/fmu_start_values.py --fmi3 thetas/cma-es-zero.json | xargs fmpy simulate cpg_biped_fmi3.fmu --start-values

θ9 is the file's `test_variance` when it has one (the variance it is meant to be tested
with), else its ninth number. A file whose model changes the CPG's constants (a CMA-ES
search with `--search feedback-and-cpg`) is refused: the FMU's CPG constants are fixed.
"""
import argparse
import json


def start_values(path, fmi3=False):
    with open(path) as f:
        data = json.load(f)
    theta = data["theta"] if isinstance(data, dict) else data
    if not (len(theta) in (8, 9) and all(isinstance(v, (int, float)) for v in theta)):
        raise SystemExit(f"{path}: expected 8 or 9 numbers in theta")
    theta = list(theta[:8]) + [data.get("test_variance", theta[8] if len(theta) == 9 else 0.01)
                               if isinstance(data, dict) else (theta[8] if len(theta) == 9 else 0.01)]
    model = data.get("model", {}) if isinstance(data, dict) else {}
    osc, torque = model.get("oscillator", {}), model.get("torque", {})
    defaults = {"u0": 5.5, "w_flexor_extensor": -2.0, "w_hip_hip": -1.0, "w_hip_to_extensor": -1.0}
    gains = {"hip_flexor": 15.0, "hip_extensor": 85.0, "knee_flexor": 15.0, "knee_extensor": 15.0,
             "ankle_flexor": 100.0, "ankle_extensor": 75.0}
    changed = [k for k, v in defaults.items() if k in osc and osc[k] != v]
    changed += [k for k, v in gains.items() if k in torque and torque[k] != v]
    if changed:
        raise SystemExit(f"{path}: its model changes the CPG's {', '.join(changed)}, which the FMU keeps fixed")
    if fmi3:
        return ["theta", '"' + " ".join(repr(float(v)) for v in theta) + '"']
    return [str(x) for i, v in enumerate(theta) for x in (f"theta_{i + 1}", repr(float(v)))]


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("theta_file", help="a θ file: best.json, tested.json, thetas/*.json, a bare array")
    parser.add_argument("--fmi3", action="store_true", help="the FMI 3.0 FMU's array variable `theta`")
    args = parser.parse_args()
    print(" ".join(start_values(args.theta_file, args.fmi3)))
