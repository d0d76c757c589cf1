"""Resuming a sweep of 100 000 small runs: the time and memory to read its results.csv.

Writes a results.csv of ``--rows`` rows of 40 columns (the width of the example sweeps' rows,
about 400 bytes each), then, each in a fresh process so that the peak resident memory is the
step's own: opening it to resume (:class:`~antibacklash.studies.sweep.ResultsFile` with
``resume=True``: the run ids recorded, the rows checked), sorting it when its rows are in
completion order (shuffled here) and counting its statuses (what ``sweep.json`` records). Prints
the seconds and the peak resident memory above the process's start (import of the package).

Target: time linear in the rows, memory a few hundred bytes per run, independent of the width
of the rows. Measured (2-core machine, load about 4): resume 2.3 s, +11.8 MiB (124 bytes per
row); count 2.8 s, +11.8 MiB; sort of shuffled rows 6.8 s, +42.8 MiB. The reader before this
benchmark held every row: its resume took 4.4 s and +660 MiB.

    python benchmarks/bench_sweep_resume.py [--rows 100000]
"""

from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

STEP = r"""
import json, resource, sys, time
from antibacklash.studies.sweep import ResultsFile
from antibacklash.studies.sweep.results import count_statuses
path, step = sys.argv[1], sys.argv[2]
start = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
if step == "resume":
    table = ResultsFile(path, ["a"], resume=True)
    n = len(table.done)
elif step == "sort":
    table = ResultsFile(path, ["a"], resume=True)
    table.sort()
    n = table.rows_recorded
else:
    n = sum(count_statuses(path).values())
elapsed = time.perf_counter() - t0
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"step": step, "rows": n, "s": elapsed, "peak_mib": (peak - start) / 1024}))
"""


def write_results(path: Path, rows: int) -> int:
    """A results.csv of ``rows`` rows in shuffled (completion) order; returns its size."""
    metrics = [f"m{i}" for i in range(32)]
    head = ["run_id", "index", "scenario_run", "a", "status", "error", "wall_s", "cpu_s", *metrics]
    order = list(range(rows))
    random.Random(0).shuffle(order)
    tail = ",".join(repr(0.1234567891234 * i) for i in range(32))
    with open(path, "w") as fh:
        fh.write(",".join(head) + "\n")
        for i in order:
            fh.write(f"{i:016x},{i},0,{i * 0.5!r},ok,,0.01,0.01,{tail}\n")
    return path.stat().st_size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=100_000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "results.csv"
        t0 = time.perf_counter()
        size = write_results(path, args.rows)
        print(f"results.csv: {args.rows} rows, {size / 2**20:.1f} MiB "
              f"(written in {time.perf_counter() - t0:.1f} s)")
        for step in ("resume", "count", "sort"):
            out = subprocess.run([sys.executable, "-c", STEP, str(path), step], check=True,
                                 capture_output=True, text=True).stdout
            doc = json.loads(out.strip().splitlines()[-1])
            print(f"{step:7s} {doc['rows']:7d} rows  {doc['s']:6.2f} s  peak +"
                  f"{doc['peak_mib']:6.1f} MiB ({doc['peak_mib'] * 2**20 / max(doc['rows'], 1):.0f}"
                  " bytes per row)")


if __name__ == "__main__":
    main()
