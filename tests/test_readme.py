"""The README is short, gives CI's test command, and its "bring your own robot" steps work as
written: the file of step 1, the check of step 3, the scenario of step 4 and its sign patterns."""

import re
import shlex
from pathlib import Path

from antibacklash import Robot
from antibacklash.cli.main import main
from antibacklash.reporting.workspace import describe_robot
from antibacklash.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _section(title: str) -> str:
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", README, re.S | re.M)
    assert m is not None, f"README.md has no section '## {title}'"
    return m.group(1)


def test_readme_is_short_and_in_the_order_a_newcomer_needs():
    assert len(README.splitlines()) <= 200
    titles = re.findall(r"^## (.+)$", README, re.M)
    assert titles[:4] == ["Quick start", "A first result", "Bring your own robot", "The commands"]


def test_quick_start_test_command_is_the_one_ci_runs():
    blocks = re.findall(r"```bash\n(.*?)```", _section("Quick start"), re.S)
    assert len(blocks) == 2
    assert blocks[0].strip().endswith("pip install . && antibacklash run")
    ci = (ROOT / ".ci" / "run").read_text()
    test_command = blocks[1].strip().split(" && ", 2)[2]  # after creating and activating a venv
    assert test_command == "pip install -e '.[test]' && python -m pytest"
    assert f"\n{test_command}\n" in ci


def test_every_command_of_the_cli_is_in_the_map():
    import argparse

    from antibacklash.cli.main import build_parser

    table = _section("The commands")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    commands = list(sub.choices)
    assert len(commands) >= 9
    missing = [c for c in commands if f"`antibacklash {c}" not in table]
    assert missing == []


def test_every_guide_link_of_the_readme_exists():
    links = re.findall(r"\]\((docs/[^)#]+)", README)
    assert len(links) > 10
    missing = [link for link in links if not (ROOT / link).exists()]
    assert missing == []


def test_bring_your_own_robot_steps_work(tmp_path, monkeypatch, capsys):
    steps = _section("Bring your own robot")
    monkeypatch.chdir(tmp_path)
    # Step 1: the command as written.
    step1 = re.search(r"^1\. .*?`(python -c .*?)`$", steps, re.M).group(1)
    python, flag, code = shlex.split(step1)
    assert (python, flag) == ("python", "-c")
    exec(code, {})
    assert Robot.from_toml(tmp_path / "my_robot.toml").n == 4
    # Step 2: every key the step names is a key of the file.
    text = (tmp_path / "my_robot.toml").read_text()
    step2 = re.search(r"^2\. (.*?)^3\. ", steps, re.S | re.M).group(1)
    for key in re.findall(r"`(\w+)`", step2):
        assert re.search(rf"^{key} = ", text, re.M), key
    # Step 3: what the check prints (tests/test_cli_robot.py runs `robot show` on a file), then a
    # wrong key named in one line with exit code 2.
    assert "robot show my_robot.toml" in steps
    shown = describe_robot(Robot.from_toml(tmp_path / "my_robot.toml"))
    assert "null space" in shown and "sign pattern at home" in shown
    (tmp_path / "bad.toml").write_text(text.replace("l1 = 0.45", "l1 = -0.45", 1))
    capsys.readouterr()
    assert main(["robot", "show", "bad.toml", "--out", "out/bad"]) == 2
    assert "legs[0].l1: expected a number > 0" in capsys.readouterr().err
    # Step 4: the scenario as written loads, its path inside the workspace; signs ranks patterns.
    toml = re.search(r"```toml\n(.*?)```", steps, re.S).group(1)
    (tmp_path / "my_scenario.toml").write_text(re.sub(r"^ {3}", "", toml, flags=re.M))
    scenario = load_scenario(tmp_path / "my_scenario.toml")
    assert scenario.robot.n == 4
    scenario.reference.check_reachable(scenario.robot, margin=0.05)
    assert main(["signs", "my_scenario.toml", "--out", "out/signs", "-q"]) == 0
    assert (tmp_path / "out" / "signs" / "signs.json").exists()
    # Step 5 runs the paper's experiment on that scenario (tests/test_cli.py runs `run`).
    assert "antibacklash run my_scenario.toml --out out/mine" in steps

