import os

import numpy as np
import pytest
from hypothesis import settings

# Property tests are derandomised (a fixed seed per test) unless HYPOTHESIS_PROFILE=dev asks for
# new random cases: CI never fails at random, a local run can look for new counterexamples.
settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev", derandomize=False, print_blob=True)
# tools/mutation.py: no deadline (mutated code runs through trampolines, kernels without Numba)
# and fewer examples, so that one pass over a module takes minutes.
settings.register_profile("mutation", derandomize=True, deadline=None, max_examples=25)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
_MUTATION_EXAMPLES = 25 if os.environ.get("HYPOTHESIS_PROFILE") == "mutation" else None

from antibacklash.errors import UnreachablePoseError
from antibacklash.robot import Robot, default_parameters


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


def pytest_collection_modifyitems(items):
    """Under the "mutation" profile, cap every property test at its examples (a test's own
    settings would otherwise keep its max_examples)."""
    if _MUTATION_EXAMPLES is None:
        return
    for item in items:
        test = getattr(item, "obj", None)
        own = getattr(test, "_hypothesis_internal_use_settings", None)
        if own is not None and own.max_examples > _MUTATION_EXAMPLES:
            test._hypothesis_internal_use_settings = settings(own, max_examples=_MUTATION_EXAMPLES)
