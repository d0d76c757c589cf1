import functools
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

# Property tests are derandomised (a fixed seed per test) unless HYPOTHESIS_PROFILE=dev asks for
# new random cases: CI never fails at random, a local run can look for new counterexamples.
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev", derandomize=False, print_blob=True)
# tools/mutation.py: no deadline (mutated code runs through trampolines, kernels without Numba)
# and few examples, so that one pass over a module takes minutes. A test that sets its own
# max_examples caps it at this profile's through property_examples.examples (the profile alone
# does not reach a count the test sets itself).
settings.register_profile("mutation", derandomize=True, deadline=None, max_examples=25)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

from antibacklash.errors import UnreachablePoseError
from antibacklash.robot import Robot, default_parameters

try:
    import background_tools
except ImportError:  # the tests of an older revision (tools/mutation.py --tests-from REV)
    background_tools = None


@pytest.fixture(scope="session")
def robot():
    return Robot.default()


def five_leg_parameters() -> dict:
    """A 5-RRR robot: the default legs plus one at (0, -0.6) (r = 2)."""
    d = default_parameters()
    extra = dict(d["legs"][0])
    extra.update(base=[0.0, -0.6], anchor=[0.0, -0.08], elbow=-1)
    d["legs"].append(extra)
    d["name"] = "5-RRR"
    return d


@pytest.fixture(scope="session")
def robot5():
    return Robot.from_dict(five_leg_parameters())


def random_states(robot, count, rng, *, box=(0.15, 0.1, 0.3), speed=(0.5, 0.5, 2.0), min_trans=0.2):
    """Random reachable states (pose, velocity) with every leg's transmission >= min_trans."""
    out = []
    while len(out) < count:
        pose = rng.uniform(-1, 1, 3) * box
        try:
            if robot.transmission(pose).min() < min_trans:
                continue
        except UnreachablePoseError:
            continue
        out.append((pose, rng.uniform(-1, 1, 3) * speed))
    return out


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def _not_a_git_checkout() -> str:
    """Why the project is not a git checkout here (an unpacked sdist, no git), or ""."""
    if shutil.which("git") is None:
        return "git is not installed"
    res = subprocess.run(["git", "rev-parse", "--show-toplevel"], cwd=ROOT, capture_output=True,
                         text=True)
    if res.returncode != 0 or Path(res.stdout.strip()).resolve() != ROOT:
        return f"{ROOT} is not a git checkout (an unpacked sdist?)"
    return ""


def pytest_collection_finish(session):
    """mypy (half a minute) starts now, beside the first tests, when its test is selected."""
    if background_tools is not None and not session.config.option.collectonly:
        background_tools.start(item.nodeid for item in session.items)


def pytest_sessionfinish(session):
    if background_tools is not None:
        background_tools.stop()


@pytest.hookimpl(tryfirst=True)  # before `-m` deselects by the marks
def pytest_collection_modifyitems(config, items):
    """A docs or tooling test counts as slow; a git test is skipped outside a git checkout."""
    for item in items:
        if item.get_closest_marker("docs") or item.get_closest_marker("tooling"):
            item.add_marker(pytest.mark.slow)
        if item.get_closest_marker("git") and _not_a_git_checkout():
            item.add_marker(pytest.mark.skip(reason=f"needs a git checkout: {_not_a_git_checkout()}"))
