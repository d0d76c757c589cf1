"""The backlash-free workspace (antibacklash.workspace): the margin of a required acceleration box
in the zonotope of feasible forces, against an LP (HiGHS) feasibility check of every vertex, its
scaling, the compiled map against the per-pose margin, the default robot's areas and the CLI's
one-line errors."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from analytic_robots import PointMassRobot, Unpacked
from scipy.optimize import linprog

from antibacklash.allocation import DriveBounds
from antibacklash.cli import main
from antibacklash.control import default_rl
from antibacklash.errors import ArgumentError, BoundsError, UnreachablePoseError
from antibacklash.robot import TASKS, Drive, Robot, load_robot
from antibacklash.timing.forces import feasible_forces
from antibacklash.workspace import margin, margin_map, margin_maps, required_box
from antibacklash.workspace.inclusion import velocity_corners

ROBOTS = Path(__file__).resolve().parent.parent / "examples" / "robots"
LB, UB = -40.0, 40.0
EPS = 1e-4


def _robot(n: int):
    return Robot.default() if n == 4 else load_robot(ROBOTS / f"{n}-RRR.toml")


def _vertices_feasible(robot, pose, d, s, rl, velocity=None) -> bool:
    """Whether every vertex of the box ``|y''| <= s d`` (at every velocity corner) has a
    distribution ``B u = y'' + f`` with ``u`` in its box: one HiGHS LP per vertex."""
    lo, hi = DriveBounds(rl, LB, UB, n=robot.n).boxes
    bounds = list(zip(lo, hi))
    for v in velocity_corners(robot, velocity):
        f, B = robot.dynamics(pose, v)
        for signs in itertools.product((-1.0, 1.0), repeat=robot.m):
            b = f + s * np.array(signs) * d
            res = linprog(np.zeros(robot.n), A_eq=B, b_eq=b, bounds=bounds, method="highs")
            if res.status != 0:
                assert res.status == 2, res.message  # infeasible, nothing else
                return False
    return True


def _check_against_lp(robot, pose, d, rl, velocity=None) -> float:
    """The margin's claims, each against the LP: the box at s*(1 - EPS) fits, at s*(1 + EPS) not;
    s* < 0 exactly when not even rest (y'' = 0) is feasible; s* >= 1 exactly when the box fits."""
    got = margin(robot, pose, d, lo=LB, hi=UB, rl=rl, velocity=velocity)
    s, rl = got.value, got.rl         # rl None: the best pattern's
    assert np.isfinite(s)
    assert (s >= 0) == _vertices_feasible(robot, pose, d, 0.0, rl, velocity)
    if s > 0:
        assert _vertices_feasible(robot, pose, d, s * (1 - EPS), rl, velocity)
        assert not _vertices_feasible(robot, pose, d, s * (1 + EPS), rl, velocity)
    if abs(s - 1.0) > EPS:
        assert (s >= 1) == _vertices_feasible(robot, pose, d, 1.0, rl, velocity)
    return s


def _reachable_poses(robot, rng, count: int, spread: float):
    poses = []
    while len(poses) < count:
        pose = np.array(robot.home, dtype=float) + rng.uniform(-spread, spread, robot.m)
        try:
            robot.check_reach(pose)
        except UnreachablePoseError:
            continue
        poses.append(pose)
    return poses


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_margin_agrees_with_an_lp_of_every_vertex_n_rrr(n):
    robot = _robot(n)
    rng = np.random.default_rng(28 + n)
    rl = default_rl(robot) if robot.redundancy else None   # the 3-RRR: the best pattern
    for k, pose in enumerate(_reachable_poses(robot, rng, 3, 0.15)):
        d = required_box(robot, rng.uniform(2.0, 12.0), rng.uniform(0.0, 40.0))
        _check_against_lp(robot, pose, d, rl, velocity=0.3 if k == 2 else None)


def test_margin_agrees_with_an_lp_for_a_urdf_robot():
    pytest.importorskip("pinocchio")
    robot = load_robot(ROBOTS / "five_bar_3leg.toml")    # m = 2, gravity: f != 0
    rng = np.random.default_rng(5)
    rl = default_rl(robot)
    for k, pose in enumerate(_reachable_poses(robot, rng, 3, 0.05)):
        d = required_box(robot, rng.uniform(1.0, 20.0))
        _check_against_lp(robot, pose, d, rl, velocity=[0.2, 0.3] if k else None)


class LinearRobot:
    """A robot of the interface with a constant ``B`` (m x n) and ``f = f0 + Q(y')`` (quadratic,
    even in y'): the margin's algebra in 4 to 6 task dimensions."""

    def __init__(self, m: int, n: int, seed: int):
        rng = np.random.default_rng(seed)
        self.B = rng.normal(size=(m, n))
        self.f0 = rng.normal(scale=2.0, size=m)
        self.Q = rng.normal(scale=0.5, size=(m, m, m))
        self.task = TASKS["spatial"][:m] if m == 6 else tuple(TASKS["spatial"][:m])
        self.drives = tuple(Drive(f"d{i + 1}", "revolute") for i in range(n))
        self.home = np.zeros(m)
        self.m, self.n, self.name = m, n, f"linear {m}x{n}"

    def check_reach(self, pose) -> None:
        pass

    def dynamics(self, pose, velocity):
        v = np.asarray(velocity, dtype=float)
        return self.f0 + np.einsum("ijk,j,k->i", self.Q, v, v), self.B.copy()

    def packed(self, *, rotor_inertia: bool = True):
        return None


@pytest.mark.parametrize("m, n", [(4, 6), (5, 6), (6, 8)])
def test_margin_agrees_with_an_lp_in_four_to_six_dimensions(m, n):
    robot = LinearRobot(m, n, seed=m)
    rng = np.random.default_rng(m)
    for k in range(3):
        rl = rng.choice([-1.0, 1.0], size=n) * rng.uniform(0.5, 2.0)
        d = np.abs(rng.normal(size=m)) * rng.uniform(1.0, 30.0)
        _check_against_lp(robot, robot.home, d, rl, velocity=0.5 if k == 2 else None)


def test_the_best_pattern_is_the_best_of_every_pattern():
    robot = Robot.default()
    pose = np.array([0.08, -0.05, 0.05])
    d = required_box(robot, 4.0, 10.0)
    best = margin(robot, pose, d, lo=LB, hi=UB)
    each = [margin(robot, pose, d, lo=LB, hi=UB, rl=np.array(s)).value
            for s in itertools.product((1.0, -1.0), repeat=4)]
    assert best.value == pytest.approx(max(each), rel=1e-12)
    _check_against_lp(robot, pose, d, best.rl)


def test_margin_scales_inversely_with_the_box_about_f():
    """s*(k d) = s*(d) / k, with gravity and velocity terms too: the box is scaled about f."""
    pytest.importorskip("pinocchio")
    robot = load_robot(ROBOTS / "five_bar_3leg.toml")
    rl = default_rl(robot)
    pose = np.array(robot.home, dtype=float)
    f, _ = robot.dynamics(pose, np.zeros(2))
    assert np.linalg.norm(f) > 1.0            # gravity: the box is not centred at 0
    d = required_box(robot, 3.0)
    for velocity in (None, [0.4, 0.2]):
        s = margin(robot, pose, d, lo=LB, hi=UB, rl=rl, velocity=velocity).value
        for k in (0.25, 2.0, 7.0):
            sk = margin(robot, pose, k * d, lo=LB, hi=UB, rl=rl, velocity=velocity).value
            assert sk == pytest.approx(s / k, rel=1e-12)


def test_margin_agrees_with_the_timing_zonotope():
    """s* from the facets of timing.feasible_forces, (g - F f) / (|F| d), for 3- to 6-RRR."""
    rng = np.random.default_rng(1)
    for n in (3, 4, 5, 6):
        robot = _robot(n)
        rl = default_rl(robot) if robot.redundancy else [1.0, -1.0, 1.0]
        for pose in _reachable_poses(robot, rng, 4, 0.2):
            d = required_box(robot, rng.uniform(1, 10), rng.uniform(0, 30))
            F, g = feasible_forces(robot, pose, rl, LB, UB)
            f, _ = robot.dynamics(pose, np.zeros(3))
            den = np.abs(F) @ d
            ok = den > 0
            want = np.min((g - F @ f)[ok] / den[ok])
            assert margin(robot, pose, d, lo=LB, hi=UB, rl=rl).value == pytest.approx(
                want, rel=1e-9, abs=1e-12)


def test_the_limiting_drive_moves_the_margin_most():
    """Relaxing the limiting drive's requirement raises s* more than any other drive's."""
    robot = Robot.default()
    pose = np.array([0.1, 0.05, 0.0])
    d = required_box(robot, 5.0)
    rl = np.array([-1.0, 1.0, -1.0, 1.0])
    got = margin(robot, pose, d, lo=LB, hi=UB, rl=rl)
    assert got.bound == "rl" and sorted(got.facet + (got.drive,)) != list(range(3))
    gains = []
    for i in range(robot.n):
        relaxed = rl.copy()
        relaxed[i] *= 0.5
        gains.append(margin(robot, pose, d, lo=LB, hi=UB, rl=relaxed).value - got.value)
    assert int(np.argmax(gains)) == got.drive and gains[got.drive] > 0
    free = margin(robot, pose, d, lo=LB, hi=UB, rl=np.zeros(4))   # no requirement: a limit
    assert free.bound in ("ub", "lb") and free.value > got.value
    k = free.drive
    wider = margin(robot, pose, d, lo=np.where(np.arange(4) == k, 2 * LB, LB),
                   hi=np.where(np.arange(4) == k, 2 * UB, UB), rl=np.zeros(4))
    assert wider.value > free.value


def test_the_compiled_map_is_the_per_pose_margin():
    robot = Robot.default()
    xs = np.linspace(-0.4, 0.4, 9)
    X, Y = np.meshgrid(xs, xs)
    grid = np.stack([X, Y, np.full_like(X, 0.1)], axis=-1)
    d = required_box(robot, 5.0, 5.0)
    rl = [-1.0, 1.0, -1.0, 1.0]
    native = margin_map(robot, grid, d, lo=LB, hi=UB, rl=rl, velocity=0.2)
    generic = margin_map(Unpacked(robot), grid, d, lo=LB, hi=UB, rl=rl, velocity=0.2)
    assert native.reachable.any() and not native.reachable.all()
    assert np.array_equal(native.reachable, generic.reachable)
    np.testing.assert_allclose(native.margin, generic.margin, rtol=1e-10, equal_nan=True)
    assert np.array_equal(native.drive, generic.drive)
    for j, i in zip(*np.nonzero(native.reachable)):
        one = margin(robot, grid[j, i], d, lo=LB, hi=UB, rl=rl, velocity=0.2)
        assert native.margin[j, i] == pytest.approx(one.value, rel=1e-10)
        assert native.drive[j, i] == one.drive
    two = margin_maps(robot, grid, [d, 2 * d], lo=LB, hi=UB, rl=rl, velocity=0.2)
    np.testing.assert_array_equal(two[0].margin, native.margin)
    np.testing.assert_allclose(two[1].margin, native.margin / 2, rtol=1e-12)
    best = margin_map(robot, grid, d, lo=LB, hi=UB, velocity=0.2)
    assert np.all(best.margin[best.reachable] >= native.margin[native.reachable] - 1e-12)


def test_a_point_mass_map_with_gravity_and_drive_mass():
    robot = PointMassRobot.regular(4, gravity=(0.0, -9.81), drive_inertia=0.3)
    xs = np.linspace(-0.5, 0.5, 5)
    grid = np.stack(np.meshgrid(xs, xs), axis=-1)
    d = required_box(robot, 2.0)
    mm = margin_map(robot, grid, d, lo=-30, hi=30, rl=[5, -5, 5, -5], velocity=0.5)
    for j, i in zip(*np.nonzero(mm.reachable)):
        assert mm.margin[j, i] == margin(robot, grid[j, i], d, lo=-30, hi=30, rl=[5, -5, 5, -5],
                                         velocity=0.5).value


def test_bad_arguments_are_named():
    robot = Robot.default()
    with pytest.raises(ArgumentError, match="accel"):
        required_box(robot, -5.0)
    with pytest.raises(ArgumentError, match="angular"):
        required_box(robot, 5.0, -1.0)
    d = required_box(robot, 5.0)
    with pytest.raises(BoundsError, match="finite torque limits"):
        margin(robot, robot.home, d, lo=-np.inf, hi=40)
    with pytest.raises(BoundsError, match="empty box"):
        margin(robot, robot.home, d, lo=-40, hi=40, rl=[-50, 1, -1, 1])
    with pytest.raises(ArgumentError, match="grid"):
        margin_map(robot, np.zeros((4, 2)), d, lo=-40, hi=40)
    with pytest.raises(ArgumentError, match="velocity"):
        margin(robot, robot.home, d, lo=-40, hi=40, velocity=-1.0)


def test_default_robot_backlash_free_area():
    """The default 4-RRR at psi = 0, |u| <= 40 N m, rl = [-1, 1, -1, 1], zero velocity."""
    from antibacklash.studies.backlash_free import backlash_free_workspace

    study = backlash_free_workspace(Robot.default(), [5.0, 20.0], lb=LB, ub=UB,
                                    rl=[-1.0, 1.0, -1.0, 1.0], resolution=161)
    doc = study.summary
    assert doc["reachable_area_m2"][0] == pytest.approx(0.311, abs=0.004)
    a5, a20 = (e["backlash_free_area_m2"][0] for e in doc["accelerations"])
    assert a5 == pytest.approx(0.0813, abs=0.003)
    assert a20 == 0.0
    assert doc["accelerations"][1]["max_margin"] == pytest.approx(
        doc["accelerations"][0]["max_margin"] / 4, rel=1e-12)


def test_the_cli_writes_the_folder(tmp_path, capsys):
    out = tmp_path / "ws"
    assert main(["workspace", "--accel", "5,20", "--limit", "40", "--resolution", "41",
                 "--out", str(out)]) == 0
    assert "Backlash-free workspace of 4-RRR" in capsys.readouterr().out
    data = np.load(out / "workspace.npz")
    assert data["margin"].shape == (2, 41, 41) and data["limiting_drive"].shape == (2, 41, 41)
    assert set(data.files) >= {"x", "y", "psi", "accel", "pattern", "patterns", "reachable"}
    doc = json.loads((out / "summary.json").read_text())
    assert doc["rl"] == [-1.0, 1.0, -1.0, 1.0] and doc["accelerations"][1][
        "backlash_free_area_m2"] == [0.0]
    manifest = json.loads((out / "manifest.json").read_text())
    assert {"workspace.npz", "summary.json", "summary.md", "backlash_free.png"} <= set(
        manifest["files"])


@pytest.mark.parametrize("argv, words", [
    (["workspace", "nope/robot.toml", "--accel", "5", "--limit", "40"], "nope/robot.toml"),
    (["workspace", "--accel", "-5", "--limit", "40"], "--accel"),
    (["workspace", "--accel", "5"], "torque limits"),
    (["workspace", "--accel", "5", "--limit", "40", "--rl", "1,2"], "--rl"),
    (["workspace", "--accel", "5", "--limit", "40", "--resolution", "2"], "--resolution"),
])
def test_cli_bad_input_is_one_line(tmp_path, capsys, argv, words):
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], lines


class PointMass3:
    """A point mass in space (task x, y, z) on four cables-like prismatic legs: ``B`` has the
    columns ``e_i / M`` (``e_i`` from anchor i to the mass), ``f = -g``."""

    task = TASKS["translation"]

    def __init__(self):
        self.anchors = np.array([[1.0, 0.0, -0.4], [-0.5, 0.87, -0.4], [-0.5, -0.87, -0.4],
                                 [0.0, 0.0, 1.0]])
        self.mass, self.gravity = 3.0, np.array([0.0, 0.0, -9.81])
        self.drives = tuple(Drive(f"leg{i + 1}", "prismatic") for i in range(4))
        self.home, self.m, self.n, self.name = np.zeros(3), 3, 4, "point mass 3"

    def check_reach(self, pose) -> None:
        if np.min(np.linalg.norm(np.asarray(pose) - self.anchors, axis=1)) < 0.2:
            raise UnreachablePoseError(list(pose), 0, "too close to an anchor")

    def dynamics(self, pose, velocity):
        d = np.asarray(pose, dtype=float) - self.anchors
        e = d / np.linalg.norm(d, axis=1)[:, None]
        return -self.gravity, e.T / self.mass

    def segments(self, pose):
        return [np.stack((a, np.asarray(pose, float))) for a in self.anchors]

    def packed(self, *, rotor_inertia: bool = True):
        return None


def test_z_slices_give_a_volume_and_the_pointwise_margin():
    from antibacklash.studies.backlash_free import backlash_free_workspace

    robot = PointMass3()
    rl = [2.0, 2.0, 2.0, 2.0]             # every leg pushes: the null space of B is all positive
    study = backlash_free_workspace(robot, 1.0, lb=-100, ub=100, rl=rl, z=[-0.1, 0.0, 0.1],
                                    extent=0.6, resolution=13)
    assert study.margin.shape == (1, 3, 13, 13)
    doc = study.summary
    assert doc["reachable_volume_m3"] == pytest.approx(sum(doc["reachable_area_m2"]) * 0.1)
    free = doc["accelerations"][0]["backlash_free_volume_m3"]
    assert 0 < free <= doc["reachable_volume_m3"]
    k, j, i = 2, 4, 9
    pose = np.array([study.x[i], study.y[j], study.z[k]])
    assert study.margin[0, k, j, i] == pytest.approx(
        margin(robot, pose, required_box(robot, 1.0), lo=-100, hi=100, rl=rl).value, rel=1e-12)


def test_the_worst_psi_of_a_range():
    from antibacklash.studies.backlash_free import backlash_free_workspace

    robot = Robot.default()
    rl = [-1.0, 1.0, -1.0, 1.0]
    study = backlash_free_workspace(robot, 5.0, lb=LB, ub=UB, rl=rl, psi_range=(-0.2, 0.2),
                                    psi_samples=3, extent=0.3, resolution=7)
    d = required_box(robot, 5.0)
    for j, i in [(3, 3), (2, 4), (1, 3)]:
        values = []
        for psi in (-0.2, 0.0, 0.2):
            try:
                values.append(margin(robot, [study.x[i], study.y[j], psi], d, lo=LB, hi=UB,
                                     rl=rl).value)
            except UnreachablePoseError:
                values.append(np.nan)
        if np.all(np.isfinite(values)):
            assert study.margin[0, j, i] == pytest.approx(min(values), rel=1e-12)
        else:
            assert not study.reachable[j, i]
