"""The design study over robot parameters (antibacklash.studies.design, ``design-workspace``)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from antibacklash.cli import main
from antibacklash.errors import ConfigError, UnreachablePoseError
from antibacklash.robot import Robot
from antibacklash.studies.design import (
    AreaObjective,
    Design,
    DesignSearch,
    DesignSpace,
    backlash_free_area,
    design_robot,
    design_study,
    link_densities,
    pareto_front,
    reach_bound,
    read_design_options,
)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "design_workspace.toml"
#: A coarse grid: the tests check properties, not the figures of the example.
COARSE = AreaObjective(cell=0.04)


def test_the_default_design_is_the_default_robot():
    robot, default = design_robot(Design()), Robot.default()
    rng = np.random.default_rng(3)
    poses = [np.zeros(3), np.array([0.05, -0.08, 0.1]), np.array([-0.12, 0.1, -0.05])]
    for pose in poses:
        velocity = rng.normal(size=3)
        f, B = robot.dynamics(pose, velocity)
        f0, B0 = default.dynamics(pose, velocity)
        np.testing.assert_allclose(f, f0, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(B, B0, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(robot.mass_matrix(pose), default.mass_matrix(pose),
                                   rtol=1e-12, atol=1e-12)


def test_masses_and_inertias_scale_as_uniform_rods():
    rho1, rho2 = link_densities()
    assert rho1 == pytest.approx(2.0 / 0.45) and rho2 == pytest.approx(1.5 / 0.45)
    design = Design(base_radius=0.8, l1=0.9, l2=0.3, platform_radius=0.2, legs=5,
                    elbows="alternating")
    robot = design_robot(design)
    assert robot.n == 5 and list(robot.elbow) == [1, -1, 1, -1, 1]
    np.testing.assert_allclose(robot.m1, rho1 * 0.9)   # twice the default's length: 4 kg
    np.testing.assert_allclose(robot.m2, rho2 * 0.3)   # two thirds: 1 kg
    np.testing.assert_allclose(robot.c1, 0.45)
    np.testing.assert_allclose(robot.c2, 0.15)
    # a uniform rod about its end: m l^2 / 3 (parallel axes from the centre's m l^2 / 12)
    np.testing.assert_allclose(robot.i1 + robot.m1 * robot.c1**2, robot.m1 * 0.9**2 / 3)
    np.testing.assert_allclose(robot.i2 + robot.m2 * robot.c2**2, robot.m2 * 0.3**2 / 3)
    assert robot.platform_mass == 5.0
    assert robot.platform_inertia == pytest.approx(0.05 * (0.2 / 0.1) ** 2)
    np.testing.assert_allclose(np.hypot(*robot.base.T), 0.8)
    np.testing.assert_allclose(np.hypot(*robot.anchor.T), 0.2)


def test_a_design_that_cannot_reach_home_is_refused():
    with pytest.raises(ConfigError, match="home pose"):
        design_robot(Design(base_radius=1.0, l1=0.3, l2=0.3))


@pytest.mark.parametrize("design", [Design(), Design(legs=3, l1=0.5, l2=0.35),
                                    Design(legs=6, base_radius=0.6, platform_radius=0.25)])
def test_no_reachable_point_lies_beyond_the_reach_extent(design):
    robot, extent = design_robot(design), reach_bound(design)
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1.5 * extent, 1.5 * extent, size=(4000, 2))
    far = 0.0
    for x, y in pts:
        try:
            robot.leg_state((x, y, 0.0))
        except UnreachablePoseError:
            continue
        far = max(far, abs(x), abs(y))
    assert 0.5 * extent < far <= extent


def test_the_default_area_is_the_margin_map_count():
    w = backlash_free_area(Robot.default(), COARSE, reach_bound(Design()) + COARSE.cell)
    np.testing.assert_array_equal(w.rl, [-1.0, 1.0, -1.0, 1.0])
    assert w.area == pytest.approx(np.sum(w.margin >= 1.0) * COARSE.cell**2)
    assert 0.06 < w.area < 0.1 < 0.28 < w.reachable < 0.36  # about 0.080 of 0.311 m^2
    # nothing is backlash-free at 20 m/s^2
    strong = AreaObjective(accel=20.0, cell=0.04)
    assert backlash_free_area(Robot.default(), strong, 0.4).area == 0.0


def test_the_search_is_never_worse_than_the_default():
    space = DesignSpace(elbows=("same", "alternating"))
    study = design_study(space, COARSE, DesignSearch(seed=2, maxiter=1, popsize=1,
                                                     final_cell=COARSE.cell))
    assert study.nfev >= len(study.evaluations) >= 2
    default = study.search_area(Design())
    assert default is not None and default == pytest.approx(study.default_area.area)
    assert study.search_area(study.best) >= default
    assert study.best_area.area >= study.default_area.area
    assert study.improvement >= 1.0
    doc = study.document()
    assert doc["evaluations"] == study.nfev and doc["time_s"] > 0
    assert doc["best"]["parameters"] == study.best.to_dict()
    assert doc["default"]["keeps_pattern"] and doc["default"]["energy_n2m2s"] > 0


def test_the_pareto_front_is_the_non_dominated_set():
    rng = np.random.default_rng(5)
    area, energy = rng.uniform(size=40), rng.uniform(size=40)
    energy[[3, 7]] = math.nan
    front = set(pareto_front(area, energy).tolist())
    for i in range(40):
        dominated = any(area[j] >= area[i] and energy[j] <= energy[i]
                        and (area[j] > area[i] or energy[j] < energy[i]) for j in range(40))
        assert (i in front) == (math.isfinite(energy[i]) and not dominated)


def test_the_example_options_read():
    import tomllib

    space, objective, search = read_design_options(tomllib.loads(EXAMPLE.read_text()))
    assert objective.accel == 5.0 and (objective.lb, objective.ub) == (-40.0, 40.0)
    assert space.legs == (4, 4) and set(space.elbows) == {"same", "alternating"}
    assert space.names() == ["base_radius", "l1", "l2", "platform_radius", "elbows"]
    assert search.seed == 1


@pytest.mark.parametrize("text, key", [
    ("[space]\nl1 = [0.5, 0.2]\n", "space.l1"),
    ("[space]\nlegs = 7\n", "space.legs"),
    ("[space]\nelbows = ['same', 'crossed']\n", "space.elbows[1]"),
    ("[objective]\nacel = 5.0\n", "objective.acel"),
    ("[objective]\npattern = 'worst'\n", "objective.pattern"),
    ("[objective]\nub = 0.5\n", "objective.ub"),
    ("[search]\nmaxiter = 0\n", "search.maxiter"),
    ("[serach]\n", "serach"),
])
def test_bad_options_are_one_line_and_exit_2(tmp_path, capsys, text, key):
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    code = main(["design-workspace", str(bad), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and str(bad) in err and key in err
    assert not (tmp_path / "out" / "design.json").exists()


@pytest.mark.slow
def test_the_command_writes_the_design_folder(tmp_path, capsys):
    options = tmp_path / "tiny.toml"
    options.write_text("[objective]\ncell = 0.05\n[search]\nmaxiter = 1\npopsize = 1\n"
                       "final_cell = 0.05\n")
    out = tmp_path / "design"
    assert main(["design-workspace", str(options), "--out", str(out), "--seed", "3"]) == 0
    doc = json.loads((out / "design.json").read_text())
    assert doc["search"]["seed"] == 3 and doc["evaluations"] >= 1
    assert doc["improvement"] >= 1.0
    best = Robot.from_toml(out / doc["robot_file"])
    expected = design_robot(Design(**doc["best"]["parameters"]))
    f, B = best.dynamics(np.zeros(3), np.zeros(3))
    f0, B0 = expected.dynamics(np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(B, B0, rtol=1e-12)
    for name in ("summary.md", "pareto.png", "design_maps.png", "manifest.json"):
        assert (out / name).is_file()
    assert "x** the default's" in capsys.readouterr().out
