"""The `cpg-biped` CLI as the experiment scripts call it: $CPG_BIPED, default
target/release/cpg-biped. Standard library only."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.environ.get("CPG_BIPED", os.path.join(ROOT, "target", "release", "cpg-biped"))
# The test terrains of Tables 1 and 2, degrees: level ground, ±2.9° and ±5.7°.
SLOPES = (0, 2.9, -2.9, 5.7, -5.7)


def successes(theta, slope, extra):
    """Successes of `cpg-biped evaluate` (θ9 = 0.01) for θ1..θ8 on a slope of `slope`°."""
    out = subprocess.run(
        [CLI, "evaluate", "--theta=" + ",".join(f"{v:.6f}" for v in theta), "--variance", "0.01",
         "--slope", str(slope), "--json", *extra],
        capture_output=True, text=True, check=True).stdout
    return json.loads(out)["successes"]


def theta(arg, what):
    """θ1..θ8 of a `--theta` argument (a preset, eight numbers or a θ file) as the CLI reads it;
    the CLI's error, prefixed with `what`, ends the script."""
    out = subprocess.run(
        [CLI, "evaluate", "--theta=" + arg, "--trials", "1", "--limit", "0.01", "--json"],
        capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"{what}: {out.stderr.strip()}")
    return json.loads(out.stdout)["theta"][:8]
