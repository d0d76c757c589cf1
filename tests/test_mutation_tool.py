"""tools/mutation.py without running mutmut: its arguments, the staged copy, the score table."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.tooling


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("mutation_tool", ROOT / "tools" / "mutation.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    try:
        spec.loader.exec_module(module)
        yield module
    finally:
        del sys.modules[spec.name]


def test_every_target_names_existing_modules_and_tests(tool):
    for name, target in tool.TARGETS.items():
        for pattern in target.modules:
            assert list((ROOT / tool.PACKAGE).glob(pattern)), (name, pattern)
        for test in target.tests:
            assert (ROOT / test).exists(), (name, test)
        if target.kernels:
            assert "tests/test_allocation_conformance.py" not in target.tests


def test_list_and_bad_arguments(tool, capsys):
    assert tool.main(["--list", "control", "rule"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in out] == ["control", "rule"]
    assert "as Python: allocation/rule.py allocation/_fast.py" in out[1] and "Python" not in out[0]
    with pytest.raises(SystemExit) as info:
        tool.main(["contrl"])
    assert info.value.code == 2
    assert "unknown target 'contrl'; choose from control, rule" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        tool.main(["control", "--max-children", "0"])
    assert "--max-children must be >= 1" in capsys.readouterr().err


def test_report_only_without_a_previous_run(tool, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(tool, "STAGE", tmp_path)
    assert tool.main(["control", "--report-only"]) == 0
    assert "control: no previous run" in capsys.readouterr().out


def test_strip_njit_leaves_the_function(tool):
    src = ("import numba\n@njit(cache=True)\ndef f(x):\n    return x\n\n"
           "    @njit(cache=True, inline=\"always\")\n    def g(y):\n        return y\n")
    assert tool.strip_njit(src) == ("import numba\ndef f(x):\n    return x\n\n"
                                      "    def g(y):\n        return y\n")


def test_results_are_scored_per_module(tool):
    text = ("src/antibacklash/control/smc.py:\n"
            "    antibacklash.control.smc.xǁSMCǁstep__mutmut_1: killed\n"
            "    antibacklash.control.smc.xǁSMCǁstep__mutmut_2: survived\n"
            "    antibacklash.control.smc.x_helper__mutmut_1: timeout\n"
            "    antibacklash.control.base.x_gains__mutmut_3: no tests\n")
    results = tool.parse_results(text)
    assert results["antibacklash.control.smc.xǁSMCǁstep__mutmut_2"] == "survived"
    assert tool.module_of("antibacklash.control.smc.x_helper__mutmut_1") == "antibacklash.control.smc"
    assert tool.scores(results) == {"antibacklash.control.base": (0, 1),
                                    "antibacklash.control.smc": (2, 3)}


def test_staged_copy_has_its_mutmut_table(tool, tmp_path, monkeypatch):
    monkeypatch.setattr(tool, "STAGE", tmp_path)
    where = tool.stage("rule", tool.TARGETS["rule"], fresh=True)
    text = (where / "pyproject.toml").read_text()
    assert text.count("[tool.mutmut]") == 1
    assert 'only_mutate = ["src/antibacklash/allocation/rule.py"]' in text
    assert "@njit" not in (where / "src/antibacklash/allocation/rule.py").read_text()
    assert "@njit" not in (where / "src/antibacklash/allocation/_fast.py").read_text()
    assert "@njit" in (where / "src/antibacklash/robot/kernels.py").read_text()
    assert tool.environment(tool.TARGETS["rule"])["HYPOTHESIS_PROFILE"] == "mutation"


@pytest.mark.git
def test_staged_tests_of_an_earlier_revision(tool, tmp_path, monkeypatch):
    """--tests-from REV: that revision's tests, today's conftest.py (the hypothesis profile)."""
    monkeypatch.setattr(tool, "STAGE", tmp_path)
    first = subprocess.run(["git", "rev-list", "--max-parents=0", "HEAD"], cwd=ROOT, text=True,
                           stdout=subprocess.PIPE, check=True).stdout.split()[0]
    where = tool.stage("control", tool.TARGETS["control"], fresh=True, tests_from=first)
    assert (where / "tests" / "conftest.py").read_text() == (ROOT / "tests" / "conftest.py").read_text()
    assert not (where / "tests" / "test_control_laws.py").exists()
    assert "test_control_laws" not in (where / "pyproject.toml").read_text()
