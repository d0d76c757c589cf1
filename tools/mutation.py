"""Mutation testing of the core with mutmut: the score per module and the surviving mutants.

Each *target* (``control``, ``rule``, ...) names the modules to mutate and the few test files
that exercise them. For each target the script stages a copy of the project under
``build/mutation/<target>/`` (``src/``, ``tests/``, ``pyproject.toml`` with a generated
``[tool.mutmut]`` table), runs ``mutmut run`` there (at low priority, ``nice -n 10``) and reads
``mutmut results --all true`` back. The working tree is never touched.

mutmut 3 mutates a function by renaming it and calling it through a Python *trampoline*; it skips
every decorated function, so the Numba-compiled ``@njit`` kernels would not be mutated at all.
For a target with ``strip`` modules the staged copy of those modules loses its ``@njit(...)``
lines: the mutated kernels and the compiled code that calls them (``allocation/_fast.py`` for
the rule, which could not call a trampoline) run as plain Python, the ``.py_func`` the
conformance tests compare with; the rest stays compiled. ``tests/test_allocation_conformance.py``
(compiled against ``.py_func``) is never selected for such a target. Property tests run under
the hypothesis profile ``mutation`` (no deadline, at most 25 examples, tests/conftest.py).

The run is far too slow for CI (minutes per target on two cores). Usage::

    python tools/mutation.py                      # every target
    python tools/mutation.py control rule         # some targets
    python tools/mutation.py --list               # the targets, their modules and tests
    python tools/mutation.py control --max-children 2 --show   # + the diff of each survivor
    python tools/mutation.py control --report-only            # the last run's results again
    python tools/mutation.py control --survivors              # after new tests: the survivors

A target's state stays in its staging folder, so a run interrupted by Ctrl-C goes on where it
stopped (mutmut's own bookkeeping); ``--fresh`` starts it again from the current sources.
The score of a module is killed / all mutants, where "killed" counts mutants that made a selected
test fail or time out; a mutant no selected test reaches ("no tests") counts as surviving.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STAGE = ROOT / "build" / "mutation"
PACKAGE = "src/antibacklash"


@dataclasses.dataclass(frozen=True)
class Target:
    """Modules to mutate (globs under src/antibacklash) and the tests that select them."""

    modules: tuple[str, ...]
    tests: tuple[str, ...]
    #: Modules (globs) whose ``@njit`` lines are removed in the staged copy: the mutated
    #: kernels and the compiled code that calls them (which cannot call a trampoline).
    strip: tuple[str, ...] = ()
    #: Extra pytest arguments (a ``-k`` filter, ...).
    pytest_args: tuple[str, ...] = ()

    @property
    def kernels(self) -> bool:
        """Whether compiled kernels run as Python in this target."""
        return bool(self.strip)


TARGETS: dict[str, Target] = {
    "control": Target(("control/*.py",), ("tests/test_control.py", "tests/test_control_laws.py")),
    "rule": Target(("allocation/rule.py",), ("tests/test_rule.py", "tests/test_allocation.py"),
                   strip=("allocation/rule.py", "allocation/_fast.py", "allocation/continuity.py",
                          "allocation/patterns.py")),
    "distribution": Target(("allocation/distribution.py",),
                           ("tests/test_allocation.py", "tests/test_allocation_conformance.py")),
    "plants": Target(("plants/base.py", "plants/rigid.py", "plants/mixed.py", "plants/gear.py",
                      "plants/sensing.py"),
                     ("tests/test_plant.py", "tests/test_backlash.py", "tests/test_sensing.py")),
    "plant-kernels": Target(("plants/_kernels.py",), ("tests/test_backlash.py",),
                            strip=("plants/_kernels.py",)),
    "trajectory": Target(("trajectory/laws.py", "trajectory/segments.py"), ("tests/test_trajectory.py",)),
    "robot-kernels": Target(("robot/kernels.py",), ("tests/test_robot.py",),
                            strip=("robot/kernels.py", "plants/_kernels.py")),
}

#: mutmut's verdicts that count as killed.
KILLED = ("killed", "timeout", "segfault", "caught by type check")

_NJIT = re.compile(r"^[ \t]*@njit\b.*\n", re.MULTILINE)


def strip_njit(source: str) -> str:
    """The module without its single-line ``@njit(...)`` decorators."""
    return _NJIT.sub("", source)


def mutmut_table(target: Target, where: Path = ROOT) -> str:
    """The ``[tool.mutmut]`` table of a target staged in ``where`` (its test files there)."""
    def toml_list(items) -> str:
        return "[" + ", ".join(f'"{x}"' for x in items) + "]"

    only = [f"{PACKAGE}/{m}" for m in target.modules]
    tests = [t for t in target.tests if (where / t).exists()]
    return ("\n[tool.mutmut]\n"
            'source_paths = ["src"]\n'
            f"only_mutate = {toml_list(only)}\n"
            f"pytest_add_cli_args_test_selection = {toml_list(tests)}\n"
            f"pytest_add_cli_args = {toml_list(('-p', 'no:cacheprovider', *target.pytest_args))}\n"
            "use_git_change_detection = false\n"
            'also_copy = ["examples"]\n')


def stage(name: str, target: Target, fresh: bool, tests_from: str | None = None) -> Path:
    """Copy the project to build/mutation/<name> (kept between runs unless ``fresh``); the tests
    of git revision ``tests_from`` instead of the working tree's, with today's conftest.py (it
    holds the hypothesis profile of the run)."""
    where = STAGE / name
    if fresh and where.exists():
        shutil.rmtree(where)
    ignore = shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc", ".hypothesis")
    for folder in ("src", "tests", "examples"):  # examples/: scenario files some tests read
        dest = where / folder
        if dest.exists():
            shutil.rmtree(dest)
        if folder == "tests" and tests_from:
            where.mkdir(parents=True, exist_ok=True)
            archive = subprocess.run(["git", "archive", tests_from, "tests"], cwd=ROOT, check=True,
                                     stdout=subprocess.PIPE).stdout
            subprocess.run(["tar", "-x", "-C", str(where)], input=archive, check=True)
            shutil.copy2(ROOT / "tests" / "conftest.py", dest / "conftest.py")
        else:
            shutil.copytree(ROOT / folder, dest, ignore=ignore)
    text = (ROOT / "pyproject.toml").read_text()
    (where / "pyproject.toml").write_text(text.split("\n[tool.mutmut]")[0]
                                          + mutmut_table(target, where))
    for pattern in target.strip:
        for path in (where / PACKAGE).glob(pattern):
            path.write_text(strip_njit(path.read_text()))
    return where


def environment(target: Target) -> dict[str, str]:
    env = dict(os.environ)
    env["HYPOTHESIS_PROFILE"] = "mutation"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def mutmut(where: Path, env: dict[str, str], *args: str, capture: bool = False):
    cmd = ["nice", "-n", "10", sys.executable, "-m", "mutmut", *args]
    return subprocess.run(cmd, cwd=where, env=env, text=True, check=False,
                          stdout=subprocess.PIPE if capture else None)


_RESULT = re.compile(r"^\s+(\S+): (.+)$")


def parse_results(text: str) -> dict[str, str]:
    """``mutmut results --all true`` as {mutant name: status}."""
    out = {}
    for line in text.splitlines():
        m = _RESULT.match(line)
        if m:
            out[m.group(1)] = m.group(2).strip()
    return out


def module_of(mutant: str) -> str:
    """antibacklash.control.smc.xǁSMCǁstep__mutmut_3 -> antibacklash.control.smc."""
    return re.split(r"\.x[_ǁ]", mutant, maxsplit=1)[0]


def scores(results: dict[str, str]) -> dict[str, tuple[int, int]]:
    """{module: (killed, total)}."""
    table: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for name, status in results.items():
        row = table[module_of(name)]
        row[0] += status in KILLED
        row[1] += 1
    return {k: (v[0], v[1]) for k, v in sorted(table.items())}


def report(name: str, results: dict[str, str], show: bool, where: Path, env) -> tuple[int, int]:
    print(f"\n== {name}")
    total_k = total_n = 0
    for module, (k, n) in scores(results).items():
        print(f"  {module:45s} {k:4d} / {n:4d} killed  {100 * k / max(n, 1):5.1f}%")
        total_k, total_n = total_k + k, total_n + n
    survivors = sorted(m for m, s in results.items() if s not in KILLED)
    if survivors:
        print(f"  surviving ({len(survivors)}):")
        for m in survivors:
            print(f"    {m}: {results[m]}")
            if show:
                diff = mutmut(where, env, "show", m, capture=True).stdout
                print("      " + "\n      ".join(diff.strip().splitlines()[1:]))
    return total_k, total_n


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("targets", nargs="*", metavar="target",
                        help=f"targets to run (default: all): {', '.join(TARGETS)}")
    parser.add_argument("--list", action="store_true", help="list the targets and exit")
    parser.add_argument("--max-children", type=int, default=1, help="parallel mutants (default 1)")
    parser.add_argument("--show", action="store_true", help="print the diff of each survivor")
    parser.add_argument("--fresh", action="store_true", help="forget the previous run of a target")
    parser.add_argument("--report-only", action="store_true",
                        help="print the results of the last run without running mutmut")
    parser.add_argument("--survivors", action="store_true",
                        help="run again only the mutants that survived the last run (after new "
                             "tests; the killed ones stay killed)")
    parser.add_argument("--tests-from", metavar="REV",
                        help="run the tests of this git revision (e.g. to score the tests of an "
                             "earlier commit against today's code)")
    args = parser.parse_args(argv)
    unknown = [t for t in args.targets if t not in TARGETS]
    if unknown:
        parser.error(f"unknown target {unknown[0]!r}; choose from {', '.join(TARGETS)}")
    if args.max_children < 1:
        parser.error("--max-children must be >= 1")
    names = args.targets or list(TARGETS)
    if args.list:
        for name in names:
            t = TARGETS[name]
            jit = f"  (as Python: {' '.join(t.strip)})" if t.kernels else ""
            print(f"{name:14s} {' '.join(t.modules)}  <-  {' '.join(t.tests)}{jit}")
        return 0
    overall = [0, 0]
    for name in names:
        target = TARGETS[name]
        env = environment(target)
        if args.report_only:
            where = STAGE / name
            if not (where / "mutants").exists():
                print(f"\n== {name}: no previous run in {where}")
                continue
        else:
            again: list[str] = []
            last: dict[str, str] = {}
            if args.survivors and (STAGE / name / "mutants").exists():
                previous = STAGE / name / "results.json"  # the verdicts as last reported
                last = (json.loads(previous.read_text()) if previous.exists() else
                        parse_results(mutmut(STAGE / name, env, "results", "--all", "true",
                                             capture=True).stdout))
                again = sorted(m for m, status in last.items() if status not in KILLED)
            where = stage(name, target, args.fresh and not args.survivors, args.tests_from)
            mutmut(where, env, "run", "--max-children", str(args.max_children), *again)
        results = parse_results(mutmut(where, env, "results", "--all", "true", capture=True).stdout)
        saved = where / "results.json"
        if args.survivors and again:
            # mutmut marks every mutant its changed tests reach as not checked; the ones not run
            # again keep their verdict (killed).
            results = {m: (last.get(m, s) if s == "not checked" and m not in again else s)
                       for m, s in results.items()}
        if args.report_only and saved.exists():
            results = json.loads(saved.read_text())
        else:
            saved.write_text(json.dumps(results, indent=0, ensure_ascii=False))
        k, n = report(name, results, args.show, where, env)
        overall[0] += k
        overall[1] += n
    if overall[1]:
        print(f"\noverall: {overall[0]} / {overall[1]} killed  {100 * overall[0] / overall[1]:.1f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())
