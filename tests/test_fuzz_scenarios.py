"""Fuzzing scenario files: every generated document either runs a short simulation or raises a
one-line ConfigError that names the key (or UnreachablePoseError, a typed error about the pose);
never another exception (docs/design.md, section 11)."""

from __future__ import annotations

import math
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from property_examples import examples

from antibacklash.errors import ConfigError, UnreachablePoseError
from antibacklash.scenario import scenario_from_dict

#: Where a mutation may land: key paths of the scenario document.
KEYS = [
    ("period",), ("duration",), ("settle",), ("rl",), ("rl_margin",), ("lb",), ("ub",),
    ("robot",), ("robot", "platform", "mass"), ("path",), ("path", "segments"), ("law",),
    ("law", "type"), ("law", "v_max"), ("law", "a_max"), ("controller",), ("controller", "type"),
    ("controller", "antibacklash"), ("controller", "kp"), ("controller", "horizon"),
    ("controller", "unload_rate"), ("runs",), ("plant",), ("plant", "type"),
    ("plant", "max_step"), ("plant", "backlash"), ("plant", "backlash", "stiffness"),
    ("plant", "backlash", "play_arcmin"), ("plant", "mismatch", "mass_scale"), ("noise",),
    ("noise", "pose"), ("noise", "seed"), ("colour",), ("controller", "nope"),
]

NASTY = st.one_of(
    st.none(), st.booleans(), st.integers(-10**6, 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -1.0, 1e-300, 1e300, 1e9, 1e-9, 0.5, 2.0, 3]),
    st.text(max_size=8), st.sampled_from(["idc", "smc", "gpc", "qp", "optimal", "backlash",
                                          "mixed", "rigid", "smooth", "trapezoidal", "none"]),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5),
    st.lists(st.integers(-3, 3), max_size=5),
    st.dictionaries(st.sampled_from(["type", "v_max", "a_max", "x", "mass"]),
                    st.floats(-10, 10), max_size=3),
)

BASE = {"duration": 0.01, "controller": {"type": "idc", "antibacklash": "optimal"}}


def _set(d: dict, path: tuple, value) -> dict:
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in d.items()}
    node = out
    for k in path[:-1]:
        child = node.get(k)
        node[k] = dict(child) if isinstance(child, dict) else {}
        node = node[k]
    if value is _DELETE:
        node.pop(path[-1], None)
    else:
        node[path[-1]] = value
    return out


_DELETE = object()


@pytest.mark.slow
@settings(max_examples=examples(300), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(KEYS), st.one_of(NASTY, st.just(_DELETE))),
                min_size=1, max_size=3))
def test_a_fuzzed_scenario_runs_or_names_its_key(mutations):
    doc = dict(BASE)
    for path, value in mutations:
        doc = _set(doc, path, value)
    try:
        sc = scenario_from_dict(doc)
        sc.reference.check_reachable(sc.robot)
    except ConfigError as exc:
        text = str(exc)
        assert len(text.splitlines()) == 1
        assert any(p[0] in text or ".".join(p) in text for p, _ in mutations) or \
            exc.key in ("<root>",), text
        return
    except UnreachablePoseError:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = sc.simulate(sc.runs[0])
    m = res.metrics()
    assert math.isfinite(m["max_error_xy_mm"]) or res.partial
