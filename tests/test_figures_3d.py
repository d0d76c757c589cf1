"""The 3-D drawings of a spatial robot (``robot show``, the run figures, the animation): a 3-D
axes, one line per polyline, equal scales on x, y and z; the figures of runs with m = 3 and
m = 6 task coordinates name their errors in mm and mrad and their efforts per drive in N."""

from __future__ import annotations

import numpy as np
import pytest
from analytic_robots import PlatformRobot, _rpy_matrix

from antibacklash.robot import Drive
from antibacklash.simulation import Result
from antibacklash.trajectory import Reference


def _helix(m: int, count: int = 240, period: float = 2e-3) -> Reference:
    """A quarter of a helix round the z axis (radius 0.08 m, rising 0.04 m) above the base; for
    m = 6 the platform turns by up to 0.1 rad about each axis."""
    t = np.arange(count) * period
    tau = t / t[-1]
    s_law = 3 * tau**2 - 2 * tau**3  # from rest to rest
    phi = 0.5 * np.pi * s_law
    pose = np.zeros((count, m))
    pose[:, 0] = 0.08 * np.cos(phi) - 0.08
    pose[:, 1] = 0.08 * np.sin(phi)
    pose[:, 2] = 0.5 + 0.04 * s_law
    if m == 6:
        pose[:, 3:] = 0.1 * s_law[:, None] * np.array([1.0, -0.6, 0.8])
    vel = np.gradient(pose, period, axis=0)
    acc = np.gradient(vel, period, axis=0)
    length = float(np.sum(np.linalg.norm(np.diff(pose[:, :3], axis=0), axis=1)))
    s = length * s_law
    sd = np.gradient(s, period)
    return Reference(t, pose, vel, acc, s, sd, np.gradient(sd, period), period)


def _run(robot, reference, antibacklash: str, wobble: float) -> Result:
    """A run that follows ``reference`` with a small error (``wobble`` m and rad), torques
    that change sign without antibacklash and keep them with it."""
    count, n = len(reference.t), robot.n
    t = reference.t
    err = wobble * np.sin(40 * t)[:, None] * np.linspace(1.0, 0.5, robot.m)
    phase = np.linspace(0, np.pi, n)
    u = 20 * np.sin(8 * t[:, None] + phase)
    rl = np.where(np.arange(n) % 2, 1.0, -1.0)
    if antibacklash != "none":
        u = rl * (np.abs(u) + 2.0)
    return Result(t=t, pose=reference.pose + err, velocity=reference.velocity,
                  reference=reference.pose, u=u, u_min_norm=u, y2=np.zeros((count, n - robot.m)),
                  feasible=np.ones(count, bool), violation=np.zeros(count),
                  drive_velocity=np.zeros((count, n)), step_time=np.full(count, 1e-4), rl=rl,
                  period=reference.period,
                  info={"controller": "idc", "antibacklash": antibacklash, "plant": "rigid"},
                  task=robot.task, drives=tuple(Drive(f"leg{i + 1}", "prismatic")
                                                for i in range(n)))


@pytest.fixture(scope="module")
def stewart():
    return PlatformRobot.stewart(8)


@pytest.fixture(scope="module")
def delta_like():
    """Three translations, four legs."""
    return PlatformRobot.stewart(4, task="translation", name="point on four legs")


def _box_is_the_data(ax) -> bool:
    ranges = np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])
    box = np.asarray(ax.get_box_aspect(), dtype=float)
    return bool(np.allclose(box / box.max(), ranges / ranges.max(), rtol=1e-9))


def test_robot_show_draws_a_spatial_robot_in_3d(stewart):
    from antibacklash.reporting.scene3d import robot_figure

    pose = stewart.home.copy()
    pose[3:] = [0.1, -0.05, 0.2]
    fig = robot_figure(stewart, pose)
    fig.draw_without_rendering()
    (ax,) = fig.axes
    assert ax.name == "3d"
    legs = [ln for ln in ax.get_lines() if ln.get_label() in ("legs, links", "_child0")
            or ln.get_color() == "#1f4e79"]
    assert len(legs) == len(stewart.segments(pose)) == 8
    for line, seg in zip(legs, stewart.segments(pose)):
        np.testing.assert_allclose(np.array(line.get_data_3d()).T, seg)
    assert _box_is_the_data(ax)
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("$x$ [m]", "$y$ [m]",
                                                                   "$z$ [m]")
    # the platform is the polygon of the legs' platform ends, its frame R(rx, ry, rz)
    from antibacklash.reporting.scene3d import platform_rotation

    np.testing.assert_allclose(platform_rotation(pose), _rpy_matrix(pose[3:]), atol=1e-15)


def test_the_cli_draws_a_spatial_robot_and_a_planar_one_as_before(stewart):
    from antibacklash.cli.main import _drawing
    from antibacklash.robot import load_robot

    fig = _drawing(stewart)
    assert fig.axes[0].name == "3d"
    planar = load_robot("examples/robots/4-PRR.toml")
    assert _drawing(planar).axes[0].name == "rectilinear"


@pytest.mark.parametrize("m", [3, 6])
def test_the_figures_of_a_spatial_run(m, stewart, delta_like, tmp_path):
    from antibacklash.reporting import figures
    from antibacklash.reporting.scene3d import path_figure
    from antibacklash.reporting.trajectory import plot_reference

    robot = stewart if m == 6 else delta_like
    ref = _helix(m)
    runs = [_run(robot, ref, "none", 2e-5), _run(robot, ref, "optimal", 1e-5)]
    fig = path_figure(ref, robot, runs)
    robot_ax, ax = fig.axes
    assert robot_ax.name == ax.name == "3d"
    assert _box_is_the_data(robot_ax) and _box_is_the_data(ax)
    # the robot at the start and at three poses along the path, a line per leg each
    legs = [ln for ln in robot_ax.get_lines() if ln.get_marker() == "o" and len(ln.get_xdata())
            == 2]
    assert len(legs) == 4 * robot.n
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "desired path" in labels
    assert sum(lab.startswith("travelled, IDC") for lab in labels) == 2
    assert any("error x" in lab for lab in labels)  # micrometres magnified, and said so
    fig = plot_reference(ref, robot)
    assert fig.axes[0].name == "3d"
    titles = [a.get_title() for a in fig.axes]
    assert ("orientation (roll-pitch-yaw)" in titles) == (m == 6)
    if m == 6:
        fig.draw_without_rendering()
    fig = figures.tracking_figure(runs, title="IDC")
    ylabels = [a.get_ylabel() for a in fig.axes]
    assert "position error $|e_{xyz}|$ [mm]" in ylabels
    # the angle of R_d^T R for m = 6; a platform that only translates has no second panel
    assert ylabels[1:] == ([r"orientation error $|\log(R_d^T R)|$ [mrad]"]
                           if m == 6 else [])
    assert figures.energy_figure(runs).axes[0].get_ylabel().endswith("[N$^2$s]")
    fig = figures.torques_figure(*runs)
    assert [a.get_ylabel() for a in fig.axes] == [f"$u_{{{i}}}$ [N]" for i in range(1, 9 if m
                                                                                   == 6 else 5)]


def test_the_animation_of_a_spatial_run_is_3d_and_short(stewart, tmp_path, monkeypatch):
    from PIL import Image

    from antibacklash.reporting import animation

    ref = _helix(6, count=100, period=1e-3)
    run = _run(stewart, ref, "optimal", 1e-5)
    grabbed = []
    real = animation._animate_spatial

    def spy(*args, **kwargs):
        grabbed.append(True)
        return real(*args, **kwargs)

    monkeypatch.setattr(animation, "_animate_spatial", spy)
    monkeypatch.setattr(animation, "MIN_FRAMES_3D", 4)  # a 0.1 s run: 4 frames, slowed down
    out = animation.animate_result(stewart, run, tmp_path / "a.gif", dpi=40)
    assert grabbed
    with Image.open(out) as im:
        assert im.n_frames == 5  # every 25th sample and the last
        # slowed 0.025 s of the run per 1 / 12.5 s frame
        assert im.info["duration"] == pytest.approx(1000 / animation.MAX_FPS_3D, abs=1)


def test_the_orientation_error_drawn_is_the_angle_of_r_d_transpose_r():
    from scipy.linalg import logm

    from antibacklash.simulation.plot import plot_orientation

    rng = np.random.default_rng(5)
    a = rng.uniform(-0.5, 0.5, (20, 3))
    b = a + rng.normal(scale=0.05, size=(20, 3))
    want = [np.linalg.norm(np.real(logm(_rpy_matrix(x).T @ _rpy_matrix(y)))) / np.sqrt(2)
            for x, y in zip(a, b)]
    ref = _helix(6, count=20)
    run = _run(PlatformRobot.stewart(8), ref, "none", 0.0)
    run.reference[:, 3:], run.pose[:, 3:] = a, b
    (line,) = plot_orientation(run).axes[0].get_lines()
    np.testing.assert_allclose(line.get_ydata(), np.array(want) * 1e3, rtol=1e-9)


def test_robot_show_of_the_stewart_platform_writes_a_3d_drawing(tmp_path, capsys):
    from antibacklash.cli.main import _drawing, main
    from antibacklash.robot import load_robot

    pytest.importorskip("pinocchio")
    robot = load_robot("examples/robots/stewart8.toml")
    ax = _drawing(robot).axes[0]
    segments = robot.segments(robot.home)
    assert ax.name == "3d" and len(ax.get_lines()) == len(segments) + 3  # and the frame's axes
    assert _box_is_the_data(ax)
    assert main(["robot", "show", "examples/robots/stewart8.toml", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "workspace.png").stat().st_size > 10_000
    # the report draws it from its robot table (its platform names a frame)
    from antibacklash.reporting.report import _robot_section

    html = _robot_section(robot.table)
    assert 'alt="robot"' in html and "no drawing" not in html and ">platform<" in html
