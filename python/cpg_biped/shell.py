"""Shell commands as Ray tasks: the project's long CLI jobs (the learners' benchmark, the
ablation record) spread over the cores of a machine or the nodes of a Ray cluster.

    python -m cpg_biped.shell [--cpus-per-task 2] [--address ADDR] [--log FILE] COMMAND...

Each COMMAND is one Ray task, run by bash in the current directory, which must be the same
checkout, at the same path, on every node (a shared filesystem), with ``scripts/build.sh``
run there. A task reserves ``--cpus-per-task`` CPUs (the CLI's runs use every core they are
given through rayon). ``--log`` (default ``shell-tasks.csv``) gets one row per command:
the command, its exit status, wall time and host, in the order given. The exit status is
0 when every command succeeded, else 1.

``ray.init()`` is local and embedded by default; ``--address`` or ``RAY_ADDRESS`` joins a
cluster.
"""

import argparse
import csv
import os
import socket
import subprocess
import time

COLUMNS = ["command", "exit_status", "wall_s", "host"]


def run_command(command, cwd):
    """Runs `command` with bash in `cwd`; its output goes to the task's own stdout/stderr."""
    t0 = time.perf_counter()
    status = subprocess.run(["bash", "-c", command], cwd=cwd).returncode
    return {"command": command, "exit_status": status, "wall_s": round(time.perf_counter() - t0, 3),
            "host": socket.gethostname()}


def parse(argv=None):
    p = argparse.ArgumentParser(prog="python -m cpg_biped.shell", description=__doc__.split("\n\n")[0])
    p.add_argument("commands", nargs="+", metavar="COMMAND", help="a shell command (quote it)")
    p.add_argument("--cpus-per-task", type=float, default=1.0, help="CPUs each task reserves (default 1)")
    p.add_argument("--address", default=os.environ.get("RAY_ADDRESS"), help="a Ray cluster (default: local)")
    p.add_argument("--log", default="shell-tasks.csv", help="the table of results (default shell-tasks.csv)")
    a = p.parse_args(argv)
    if not a.cpus_per_task > 0:
        p.error(f"--cpus-per-task: expected more than 0, got {a.cpus_per_task}")
    if any(not c.strip() for c in a.commands):
        p.error("COMMAND: an empty command")
    return a


def run_all(a):
    """Runs every command as a Ray task; returns their rows in the order given."""
    import ray

    ray.init(address=a.address, include_dashboard=False, ignore_reinit_error=True)
    task = ray.remote(num_cpus=a.cpus_per_task)(run_command)
    cwd = os.getcwd()
    return ray.get([task.remote(c, cwd) for c in a.commands])


def write(rows, path):
    """The table, written atomically."""
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def main(argv=None):
    a = parse(argv)
    rows = run_all(a)
    write(rows, a.log)
    failed = [r for r in rows if r["exit_status"] != 0]
    for r in failed:
        print(f"failed ({r['exit_status']}) on {r['host']}: {r['command']}")
    print(f"{len(rows) - len(failed)} of {len(rows)} commands succeeded; wrote {a.log}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
