"""Per-call cost of the torque distribution, against general QP solvers on the same problems.

The problems are the feed-forward distributions of the default robot along the default path:
``B u = b`` with ``(f, B) = robot.dynamics(pose, velocity)``, ``b = acceleration + f`` and the
paper's ``rl = [-1, 1, -1, 1]`` N m (3 x 4, one redundant drive). Without the robot or the
trajectory module, well-conditioned random 3 x 4 problems are used instead (a note says so).

For each problem the cost of one call is the best of a few repeats of a short loop (robust to a
busy machine); the table shows the median over the problems, in microseconds, and its ratio to
``distribute(method="optimal")``. ``"rate-qp"`` and ``"barrier"`` are timed with the previous
torque (that of ``"optimal"`` one sample before) and an unload step of 1 N m. The ``bounds=``
rows take the drive bounds as one :class:`~antibacklash.allocation.DriveBounds`, made once (the
controllers' form); the others pass ``rl`` as an array (its thin form). The solvers through
qpsolvers get the same quadratic program:
``min ||u||^2`` s.t. ``B u = b`` and ``s_i u_i >= r_i``.

Run: ``python benchmarks/bench_allocation.py [--samples 200] [--number 20] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import timeit

import numpy as np

from antibacklash.allocation import distribute

try:
    from antibacklash.allocation import DriveBounds
except ImportError:  # before the drive bounds were one value
    DriveBounds = None

RL = np.array([-1.0, 1.0, -1.0, 1.0])
#: The methods that keep a drive off its bound (allocation/continuity.py), timed with u_prev.
CONTINUOUS = ("rate-qp", "barrier")


def default_problems(samples: int):
    """``(B, b)`` pairs along the default path, evenly spaced; and a description."""
    try:
        from antibacklash.robot import Robot
        try:
            from antibacklash.trajectory import default_reference
        except ImportError:
            from antibacklash.trajectory.path import default_reference
    except ImportError as exc:
        return None, f"robot/trajectory not importable ({exc})"
    robot = Robot.default()
    ref = default_reference()
    idx = np.unique(np.linspace(0, len(ref.pose) - 1, min(samples, len(ref.pose))).astype(int))
    problems = []
    for k in idx:
        f, B = robot.dynamics(ref.pose[k], ref.velocity[k])
        problems.append((np.asarray(B, dtype=float), np.asarray(ref.acceleration[k] + f, float)))
    what = f"default robot along the default path, {len(problems)} of {len(ref.pose)} samples"
    return problems, what


def random_problems(samples: int, seed: int = 0):
    """Well-conditioned random 3 x 4 problems (a stand-in for the robot's)."""
    rng = np.random.default_rng(seed)
    problems = []
    while len(problems) < samples:
        B = rng.normal(size=(3, 4))
        if np.linalg.cond(B) < 10.0:
            problems.append((B, rng.normal(scale=5.0, size=3)))
    return problems


def qp_data(B, b, rl=RL, sparse=False):
    """The quadratic program of ``"optimal"`` over u, in qpsolvers' form (P, q, G, h, A, b)."""
    n = B.shape[1]
    s = np.sign(rl)
    rows = np.flatnonzero(s)
    P, G, A = np.eye(n), -np.diag(s)[rows], B
    if sparse:  # OSQP takes CSC matrices (qpsolvers would convert them on every call)
        from scipy.sparse import csc_matrix
        P, G, A = csc_matrix(P), csc_matrix(G), csc_matrix(A)
    return P, np.zeros(n), G, -np.abs(rl)[rows], A, b


def per_call_us(fn, number: int, repeat: int) -> float:
    """Best of ``repeat`` loops of ``number`` calls (fewer calls for slow cases), in us."""
    t0 = timeit.timeit(fn, number=1)
    number = max(1, min(number, int(2e-3 / max(t0, 1e-9))))
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200, help="problems along the path")
    ap.add_argument("--number", type=int, default=20, help="calls per timed loop")
    ap.add_argument("--repeat", type=int, default=5, help="timed loops per problem (best kept)")
    args = ap.parse_args(argv)

    problems, what = default_problems(args.samples)
    if problems is None:
        print(f"note: {what}; using random well-conditioned 3 x 4 problems instead")
        problems = random_problems(args.samples)
        what = f"{len(problems)} random well-conditioned 3 x 4 problems"

    import qpsolvers

    cases = {}
    for method in ("min-norm", "paper", "optimal", "qp"):
        cases[f"distribute {method}"] = (
            lambda B, b, method=method: (lambda: distribute(B, b, RL, method=method)))
    if DriveBounds is not None:  # the controllers' form: the bounds made once
        bounds = DriveBounds(RL)
        for method in ("optimal", "paper"):
            cases[f"distribute {method} bounds="] = (
                lambda B, b, method=method: (lambda: distribute(B, b, method=method,
                                                                bounds=bounds)))
    # The continuous methods take the previous torque: that of "optimal" at the sample before
    # (as a controller passes the torque it applied last), with the study's unload step of 1 N m.
    previous = {id(B): distribute(*problems[max(k - 1, 0)], RL).u
                for k, (B, _b) in enumerate(problems)}
    for method in CONTINUOUS:
        cases[f"distribute {method}"] = (
            lambda B, b, method=method: (lambda prev=previous[id(B)]: distribute(
                B, b, RL, method=method, u_prev=prev, unload=1.0)))
    solver_kw = {"daqp": {}, "quadprog": {}, "osqp": {"eps_abs": 1e-9, "eps_rel": 1e-9,
                                                        "polishing": True}}
    for solver in ("daqp", "quadprog", "osqp"):
        if solver not in qpsolvers.available_solvers:
            print(f"note: qpsolvers back end {solver!r} not installed, skipped")
            continue
        kw = solver_kw[solver]
        cases[f"qpsolvers {solver}"] = (
            lambda B, b, solver=solver, kw=kw: (
                lambda P=qp_data(B, b, sparse=solver == "osqp"): qpsolvers.solve_qp(
                    *P, solver=solver, **kw)))

    # Agreement with "optimal" (max |u - u_optimal| over the problems, N m): the continuous
    # methods differ from it by design (they keep a drive off its bound).
    reference = [distribute(B, b, RL).u for B, b in problems]
    feasible = {m: sum(distribute(B, b, RL, method=m).feasible for B, b in problems)
                for m in ("min-norm", "paper", "optimal", "qp")}
    deviation = {}
    for name, make in cases.items():
        worst = 0.0
        for (B, b), u_ref in zip(problems, reference):
            out = make(B, b)()
            u = out.u if hasattr(out, "u") else out
            worst = max(worst, float(np.max(np.abs(u - u_ref))) if u is not None else np.inf)
        deviation[name] = worst

    medians = {}
    for name, make in cases.items():
        times = [per_call_us(make(B, b), args.number, args.repeat) for B, b in problems]
        medians[name] = statistics.median(times)

    base = medians["distribute optimal"]
    print(f"torque distribution, {what}; rl = {RL.tolist()} N m")
    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"{platform.machine()} {platform.processor() or ''}".rstrip())
    print(f"{'case':<28} {'median us':>10} {'x optimal':>10} {'max|du| N m':>12}")
    for name in cases:
        print(f"{name:<28} {medians[name]:>10.2f} {medians[name] / base:>10.2f} "
              f"{deviation[name]:>12.2e}")
    print("feasible (rl met) samples: "
          + ", ".join(f"{m} {k}/{len(problems)}" for m, k in feasible.items()))
    if "qpsolvers daqp" in medians:
        print(f"optimal is {medians['qpsolvers daqp'] / base:.1f}x faster than qpsolvers+daqp")
    for method in CONTINUOUS:
        t = medians[f"distribute {method}"]
        print(f"{method}: {t:.2f} us per step (target <= 30 us): "
              f"{'met' if t <= 30.0 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
