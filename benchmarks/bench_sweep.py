"""Speed-up of a parameter sweep on a LocalCluster: 16 runs with 1 worker and with 2 workers.

Each run is IDC on the default stadium path with a slow trapezoidal law (v_max 0.05-0.1 m/s,
9000-18000 samples, about 1-2 s), so that the cluster's per-task overhead is small against the
work. The workers are warmed up first (package import and Numba kernels, once per process), the
cluster start is not timed, and the sweep figure is left out; the time is that of
:func:`antibacklash.studies.sweep.run_sweep` from submission to the sorted results.csv.

Target (2-core machine): speed-up >= 1.6 with 2 workers. Both sweeps must give identical metrics.

    python benchmarks/bench_sweep.py [--workers 1 2]
"""

from __future__ import annotations

import argparse
import logging
import tempfile
import time

from antibacklash.studies.sweep import read_results, run_sweep, sweep_from_dict, warm_up
from antibacklash.studies.sweep.results import TIMING_COLUMNS

SWEEP = {
    "scenario": {"controller": {"type": "idc", "antibacklash": "optimal"},
                 "law": {"type": "trapezoidal", "v_max": 0.2, "a_max": 5.0}},
    "grid": {"law.v_max": [0.05, 0.06, 0.08, 0.1],
             "controller.antibacklash": ["none", "optimal"],
             "rl_margin": [0.5, 1.0]},
}
TARGET = 1.6


def timed_sweep(n_workers: int) -> tuple[float, list[dict]]:
    """Wall time of the 16-run sweep on a fresh LocalCluster of ``n_workers`` processes."""
    from distributed import Client, LocalCluster

    sweep = sweep_from_dict(SWEEP)
    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(n_workers)
        warm = warm_up(client, sweep)
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            run_sweep(sweep, out, client=client, progress=False)
            wall = time.perf_counter() - t0
            rows = read_results(out)[1]
    mean_wall = sum(r["wall_s"] for r in rows) / len(rows)
    mean_cpu = sum(r["cpu_s"] for r in rows) / len(rows)
    print(f"  {n_workers} worker(s): {wall:6.2f} s for {len(rows)} runs (per run: {mean_wall:.2f} s "
          f"wall, {mean_cpu:.2f} s CPU; warm-up {max(warm.values()):.1f} s per worker, not timed)")
    return wall, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs=2, default=(1, 2), metavar=("A", "B"))
    args = parser.parse_args()
    a, b = args.workers
    print("sweep of 16 runs (IDC, default path, v_max 0.05-0.1 m/s), LocalCluster:")
    t_a, rows_a = timed_sweep(a)
    t_b, rows_b = timed_sweep(b)

    def metrics(rows):
        return {r["run_id"]: {k: v for k, v in r.items() if k not in TIMING_COLUMNS}
                for r in rows}
    same = metrics(rows_a) == metrics(rows_b)
    speedup = t_a / t_b
    print(f"speed-up {b} vs {a} workers: {speedup:.2f}x   (target >= {TARGET}x for 2 vs 1)")
    print(f"identical metrics: {'yes' if same else 'NO'}")
    print("(per-run wall time well above its CPU time means other processes shared the cores)")


if __name__ == "__main__":
    main()
