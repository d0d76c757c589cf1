"""An animation of the robot following its path, each drive coloured by the sign of its torque.

:func:`animate` simulates one run of a scenario
(:func:`~antibacklash.studies.single_run.single_run`) and writes the animation; :func:`animate_result`
draws any :class:`~antibacklash.simulation.Result`. Left: the robot (link 1 and the driven joint
of each leg red while its torque is positive, blue while negative, grey within ``zero_band`` of
zero; link 2 and the platform neutral), the reference path of E (dashed) and the path travelled so
far, the time. Right: the drive torques against time with a cursor at the current time.

Frames are taken every ``1 / (fps * period)`` samples, so the animation plays in real time at
about ``fps`` frames per second (25 by default) and stays small. A spatial robot (task x, y, z,
and rx, ry, rz) is drawn on 3-D axes (:mod:`.scene3d`) with its legs coloured so, in
:data:`MIN_FRAMES_3D` to :data:`MAX_FRAMES_3D` frames (a lower frame rate for a longer run, still
in real time; a short run slowed down, said in the title). ``.gif`` files are written with
Matplotlib's Pillow writer; ``.mp4`` files with FFmpeg from the optional ``imageio-ffmpeg``
package (``pip install 'antibacklash[video]'``).
"""

from __future__ import annotations

import json
import logging
import warnings
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon

from .. import files as _files
from ..errors import AnimationError
from ..studies.single_run import choose_run, single_run
from .scene3d import draw_robot_3d, equal_box, is_spatial, scene_points

logger = logging.getLogger(__name__)

__all__ = ["MAX_FPS_3D", "MAX_FRAMES_3D", "MIN_FRAMES_3D", "NEAR_ZERO", "NEGATIVE", "POSITIVE",
           "SUFFIXES", "ZERO_BAND", "animate", "animate_result", "animate_saved", "choose_run",
           "frame_indices", "leg_frames", "sign_colors"]

#: Torque sign colours: positive, negative, within the zero band.
POSITIVE, NEGATIVE, NEAR_ZERO = "#d62728", "#1f77b4", "#9a9a9a"
#: Default half-width of the "near zero" band, N m.
ZERO_BAND = 0.1
SUFFIXES = (".gif", ".mp4")
#: The fewest and most frames of a 3-D animation and its highest frame rate, 1/s (each 3-D
#: frame takes longer to draw): a longer run plays in real time at a lower frame rate, a run
#: shorter than ``MIN_FRAMES_3D / MAX_FPS_3D`` slowed down (said in the title).
MIN_FRAMES_3D, MAX_FRAMES_3D, MAX_FPS_3D = 20, 60, 12.5


def _writer(out: Path, fps: float):
    import matplotlib.animation as manim

    suffix = out.suffix.lower()
    if suffix == ".gif":
        return manim.PillowWriter(fps=fps), {}  # type: ignore[arg-type]  # stubs say int; float works
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg
        except ImportError:
            raise AnimationError("MP4 output needs imageio-ffmpeg (pip install "
                                 "'antibacklash[video]'); write a .gif instead") from None
        exe = imageio_ffmpeg.get_ffmpeg_exe()
        writer = manim.FFMpegWriter(fps=fps, codec="libx264",  # type: ignore[arg-type]  # float fps
                                    extra_args=["-pix_fmt", "yuv420p", "-vf",
                                                "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
        return writer, {"animation.ffmpeg_path": exe}
    raise AnimationError(f"{out}: unsupported animation file type {out.suffix or '(none)'!r} "
                         f"(use {' or '.join(SUFFIXES)})")


def frame_indices(count: int, period: float, fps: float) -> tuple[np.ndarray, float]:
    """Sample indices of the frames and the frame rate that plays them in real time.

    Parameters
    ----------
    count : int
        Samples of the run.
    period : float
        Sampling period, s.
    fps : float
        Wanted frames per second.

    Returns
    -------
    (numpy.ndarray, float)
        Sample indices and the frame rate, 1/s.
    """
    step = max(1, int(round(1.0 / (fps * period))))
    return _every(count, step), 1.0 / (step * period)


def _every(count: int, step: int) -> np.ndarray:
    """Every ``step``-th of ``count`` sample indices, the last sample included."""
    idx = np.arange(0, count, step)
    if count and idx[-1] != count - 1:
        idx = np.append(idx, count - 1)
    return idx


@contextmanager
def _recording(fig, writer, rc: dict, out: Path, frames: int, dpi: int, progress):
    """The movie of ``fig`` into ``out``, whole or not at all (a full disk keeps no stub), with
    a progress bar of ``frames`` frames: yields the call that grabs the next frame."""
    out.parent.mkdir(parents=True, exist_ok=True)
    import matplotlib

    from ..studies.progress import bar

    with matplotlib.rc_context(rc), warnings.catch_warnings(), \
            bar(frames, "frames", progress, unit="frame") as frames_bar, \
            _files.replacing(out) as tmp:
        warnings.simplefilter("ignore", UserWarning)
        with writer.saving(fig, str(tmp), dpi):
            def grab() -> None:
                frames_bar.update(1)
                writer.grab_frame()
            yield grab


def sign_colors(u, zero_band: float = ZERO_BAND) -> list[str]:
    """The colour of each drive for torques ``u`` (N m).

    Parameters
    ----------
    u : array_like, shape (n,)
        Torques, N m.
    zero_band : float
        Half-width of the grey band, N m.

    Returns
    -------
    list of str
        :data:`POSITIVE`, :data:`NEGATIVE` or :data:`NEAR_ZERO` per drive.
    """
    return [POSITIVE if v > zero_band else NEGATIVE if v < -zero_band else NEAR_ZERO for v in u]


def animate_result(robot, result, out, *, reference=None, fps: float = 25.0, dpi: int = 80,
                   zero_band: float = ZERO_BAND, title: str | None = None,
                   progress: bool | None = None) -> Path:
    """Write the animation of a simulated run.

    Parameters
    ----------
    robot : ParallelRobot
        Drawn at the run's poses (``robot.joint_positions`` of the n-RRR; any other robot by
        the first n polylines of its ``segments(pose)``, one per drive from its base to the
        platform: :func:`leg_frames`). A robot whose task lies in space (x, y, z) is drawn on
        3-D axes (:func:`~antibacklash.reporting.scene3d.draw_robot_3d`), in
        :data:`MIN_FRAMES_3D` to :data:`MAX_FRAMES_3D` frames.
    result : Result
        The run (:func:`antibacklash.simulation.simulate`).
    out : path-like
        ``.gif`` or ``.mp4``.
    reference : Reference, optional
        Whose path is drawn (default: the desired poses stored in ``result``).
    fps : float
        Frames per second of real time (> 0).
    dpi : int
        Resolution of the frames (the figure is 9 x 4.8 inches).
    zero_band : float
        Torques within +-zero_band (N m) are drawn grey.
    title : str, optional
        Default: controller and antibacklash method of the run.
    progress : bool, optional
        A progress bar over the frames (default: only on a terminal).

    Returns
    -------
    Path
    """
    out = Path(out)
    if not fps > 0:
        raise AnimationError(f"fps: expected a frame rate > 0, got {fps!r}")
    if not zero_band >= 0:
        raise AnimationError(f"zero_band: expected a torque >= 0 N m, got {zero_band!r}")
    count = len(result.t)
    if count == 0:
        raise AnimationError("the run has no samples to animate")
    if is_spatial(getattr(robot, "task", ())):
        return _animate_spatial(robot, result, out, reference=reference, fps=fps, dpi=dpi,
                                zero_band=zero_band, title=title, progress=progress)
    idx, rate = frame_indices(count, result.period, fps)
    writer, rc = _writer(out, rate)
    n = robot.n
    ref_pose = reference.pose if reference is not None else result.reference
    u = result.u

    fig = Figure(figsize=(9.0, 4.8), dpi=dpi)
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(n, 2, width_ratios=(1.2, 1.0), left=0.08, right=0.98, top=0.93,
                            bottom=0.17, wspace=0.22, hspace=0.12)
    ax = fig.add_subplot(grid[:, 0])
    frames = [leg_frames(robot, result.pose[k]) for k in idx]
    units = [d.effort_unit for d in robot.drives]
    band_unit = units[0] if len(set(units)) == 1 else "N m or N"
    base = frames[0][0]
    everything = np.vstack([base, ref_pose[:, :2], *(f[1] for f in frames)])
    lo, hi = everything.min(axis=0), everything.max(axis=0)
    pad = 0.1 * max(hi - lo) + 0.1
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal", adjustable="box")
    ax.grid(alpha=0.3)
    ax.set_xlabel("$x$ [m]")
    ax.set_ylabel("$y$ [m]")
    ax.plot(ref_pose[:, 0], ref_pose[:, 1], "--", color="#e377c2", lw=1.2, zorder=1)
    travelled, = ax.plot([], [], color="k", lw=1.0, zorder=5)
    link1 = [ax.plot([], [], lw=4.0, solid_capstyle="round", zorder=3)[0] for _ in range(n)]
    link2 = [ax.plot([], [], lw=2.0, color="#5b9bd5", solid_capstyle="round", zorder=3)[0]
             for _ in range(n)]
    joints = ax.scatter(base[:, 0], base[:, 1], marker="s", s=70, zorder=4, edgecolors="k")
    elbows, = ax.plot([], [], "o", color="w", mec="#1f4e79", ms=5, mew=1.2, zorder=4)
    platform = Polygon(np.zeros((n, 2)), closed=True, fc="0.75", ec="0.3", alpha=0.7, zorder=2)
    ax.add_patch(platform)
    point_e, = ax.plot([], [], "+", color="k", ms=9, mew=1.5, zorder=6)
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=10,
                    family="monospace")
    centre = base.mean(axis=0)
    labels = []
    for i in range(n):
        d = base[i] - centre
        d = d / (np.hypot(*d) or 1.0)
        labels.append(ax.annotate("", base[i], textcoords="offset points", xytext=22 * d,
                                  ha="center", va="center", fontsize=7, family="monospace"))
    ax.legend(handles=[Line2D([], [], color=POSITIVE, lw=4, label="$u_i > 0$"),
                       Line2D([], [], color=NEGATIVE, lw=4, label="$u_i < 0$"),
                       Line2D([], [], color=NEAR_ZERO, lw=4,
                              label=f"$|u_i| \\leq$ {zero_band:g} {band_unit}"),
                       Line2D([], [], color="#e377c2", ls="--", label="reference path")],
              loc="upper center", bbox_to_anchor=(0.5, -0.11), fontsize=7, ncol=4,
              frameon=False)
    if title is None:
        info = result.info
        title = f"{str(info.get('controller', '?')).upper()}, antibacklash: " \
                f"{info.get('antibacklash', '?')}"
        if result.partial:
            title += " (partial run)"
    ax.set_title(title, fontsize=10)

    cursors, dots = [], []
    first = None
    for i in range(n):
        tax = fig.add_subplot(grid[i, 1], sharex=first)
        first = first or tax
        tax.axhspan(-zero_band, zero_band, color="0.9")
        tax.axhline(0.0, color="0.5", lw=0.6)
        tax.plot(result.t, u[:, i], color="0.25", lw=0.9)
        if result.rl[i]:
            tax.axhline(result.rl[i], color="0.4", lw=0.7, ls=":")
        cursors.append(tax.axvline(result.t[0], color="k", lw=0.8))
        dots.append(tax.plot([], [], "o", ms=5, zorder=5)[0])
        tax.set_ylabel(f"$u_{{{i + 1}}}$ [{units[i]}]", fontsize=8)
        tax.tick_params(labelsize=7)
        if i < n - 1:
            tax.tick_params(labelbottom=False)
    assert first is not None  # one torque axis per drive, n >= 3
    first.set_xlim(result.t[0], result.t[-1])
    fig.axes[-1].set_xlabel("time $t$ [s]", fontsize=8)

    with _recording(fig, writer, rc, out, len(idx), dpi, progress) as grab:
        for k, (b, e, a) in zip(idx, frames):
            colors = sign_colors(u[k], zero_band)
            for i in range(n):
                link1[i].set_data([b[i, 0], e[i, 0]], [b[i, 1], e[i, 1]])
                link1[i].set_color(colors[i])
                link2[i].set_data([e[i, 0], a[i, 0]], [e[i, 1], a[i, 1]])
                labels[i].set_text(f"u{i + 1} {u[k, i]:+6.2f}")
                labels[i].set_color(colors[i])
                cursors[i].set_xdata([result.t[k], result.t[k]])
                dots[i].set_data([result.t[k]], [u[k, i]])
                dots[i].set_color(colors[i])
            joints.set_facecolor(colors)
            elbows.set_data(e[:, 0], e[:, 1])
            order = np.argsort(np.arctan2(a[:, 1] - result.pose[k, 1],
                                          a[:, 0] - result.pose[k, 0]))
            platform.set_xy(a[order])
            point_e.set_data([result.pose[k, 0]], [result.pose[k, 1]])
            travelled.set_data(result.pose[: k + 1, 0], result.pose[: k + 1, 1])
            clock.set_text(f"t = {result.t[k]:6.3f} s")
            grab()
    return out


def _animate_spatial(robot, result, out: Path, *, reference, fps: float, dpi: int,
                     zero_band: float, title: str | None, progress) -> Path:
    """:func:`animate_result` of a robot whose task lies in space: the robot on 3-D axes (the
    first n polylines, one per drive, coloured by the sign of its effort), the reference path
    (dashed) and the path travelled; the efforts against time on the right. Between
    :data:`MIN_FRAMES_3D` and :data:`MAX_FRAMES_3D` frames, in real time or slowed down."""
    count = len(result.t)
    duration = count * result.period
    rate = min(fps, MAX_FPS_3D)
    # frames at `rate` in real time, between MIN_FRAMES_3D (a short run slowed down) and
    # MAX_FRAMES_3D (a long one at a lower rate)
    frames = int(np.clip(round(duration * rate), min(MIN_FRAMES_3D, count), MAX_FRAMES_3D))
    step = max(1, count // max(frames, 1))
    idx = _every(count, step)
    rate = min(rate, 1.0 / (step * result.period))
    slowed = 1.0 / (rate * step * result.period)
    writer, rc = _writer(out, rate)
    n = robot.n
    ref_pose = np.asarray(reference.pose if reference is not None else result.reference)
    u = result.u
    units = [d.effort_unit for d in robot.drives]
    band_unit = units[0] if len(set(units)) == 1 else "N m or N"

    fig = Figure(figsize=(10.0, 5.6), dpi=dpi)
    FigureCanvasAgg(fig)
    grid = fig.add_gridspec(n, 2, width_ratios=(1.35, 1.0), left=0.02, right=0.98, top=0.92,
                            bottom=0.16, wspace=0.12, hspace=0.15)
    ax = fig.add_subplot(grid[:, 0], projection="3d")
    ax.computed_zorder = False
    scene = draw_robot_3d(ax, robot, result.pose[idx[0]], label=False, frame=False)
    points = [ref_pose[:, :3], result.pose[:, :3]]
    points += [scene_points(robot, result.pose[k]) for k in idx[:: max(1, len(idx) // 8)]]
    equal_box(ax, np.vstack(points), zoom=0.95)
    ax.set_xlabel("$x$ [m]", fontsize=8)
    ax.set_ylabel("$y$ [m]", fontsize=8)
    ax.set_zlabel("$z$ [m]", fontsize=8)
    ax.tick_params(labelsize=6)
    ax.view_init(elev=24.0, azim=-58.0)
    ax.plot(*ref_pose[:, :3].T, "--", color="#e377c2", lw=1.2, zorder=8)
    travelled, = ax.plot([], [], [], color="k", lw=1.0, zorder=9)
    clock = ax.text2D(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=9,
                      family="monospace")
    legend = fig.legend(handles=[Line2D([], [], color=POSITIVE, lw=4, label="$u_i > 0$"),
                        Line2D([], [], color=NEGATIVE, lw=4, label="$u_i < 0$"),
                        Line2D([], [], color=NEAR_ZERO, lw=4,
                               label=f"$|u_i| \\leq$ {zero_band:g} {band_unit}"),
                        Line2D([], [], color="#e377c2", ls="--", label="reference path"),
                        Line2D([], [], color="k", label="path travelled")],
               loc="lower left", bbox_to_anchor=(0.02, 0.01), fontsize=7, ncol=5, frameon=False)
    if title is None:
        info = result.info
        title = f"{str(info.get('controller', '?')).upper()}, antibacklash: " \
                f"{info.get('antibacklash', '?')}"
        if result.partial:
            title += " (partial run)"
        if slowed > 1.05:
            title += f"\n(slowed {slowed:.2g} times)"
    ax.set_title(title, fontsize=10)

    panels = []
    first = None
    for i in range(n):
        tax = fig.add_subplot(grid[i, 1], sharex=first)
        first = first or tax
        panels.append(tax)
        tax.axhspan(-zero_band, zero_band, color="0.9")
        tax.axhline(0.0, color="0.5", lw=0.6)
        tax.plot(result.t, u[:, i], color="0.25", lw=0.9)
        if result.rl[i]:
            tax.axhline(result.rl[i], color="0.4", lw=0.7, ls=":")
        tax.set_ylabel(f"$u_{{{i + 1}}}$ [{units[i]}]", fontsize=7, rotation=0, ha="right",
                       va="center")
        tax.tick_params(labelsize=6)
        tax.yaxis.set_major_locator(_few_ticks())
        if i < n - 1:
            tax.tick_params(labelbottom=False)
    assert first is not None
    first.set_xlim(result.t[0], result.t[-1])
    panels[-1].set_xlabel("time $t$ [s]", fontsize=8)
    # the effort panels and the legend stay as they are: drawn once into an image beneath the
    # frames, so that a frame draws the 3-D axes and the cursors only
    ax.set_visible(False)
    fig.canvas.draw()
    static = np.asarray(fig.canvas.buffer_rgba()).copy()  # type: ignore[attr-defined]
    ax.set_visible(True)
    legend.set_visible(False)
    for tax in panels:
        tax.set_visible(False)
    fig.figimage(static, 0, 0, origin="upper", zorder=-1)
    from matplotlib.transforms import blended_transform_factory

    cursors: list[Line2D] = []
    dots: list[Line2D] = []
    for tax in panels:  # on the panels' coordinates, drawn by the figure
        cursors.append(Line2D([result.t[0]] * 2, [0.0, 1.0], color="k", lw=0.8,
                              transform=blended_transform_factory(tax.transData, tax.transAxes)))
        dots.append(Line2D([], [], marker="o", ls="", ms=4, transform=tax.transData))
        fig.add_artist(cursors[-1])
        fig.add_artist(dots[-1])

    with _recording(fig, writer, rc, out, len(idx), dpi, progress) as grab:
        for k in idx:
            colors = sign_colors(u[k], zero_band)
            scene.update(result.pose[k], colors)
            for i in range(n):
                cursors[i].set_xdata([result.t[k], result.t[k]])
                dots[i].set_data([result.t[k]], [u[k, i]])
                dots[i].set_color(colors[i])
            travelled.set_data_3d(*result.pose[: k + 1, :3].T)
            clock.set_text(f"t = {result.t[k]:6.3f} s")
            grab()
    return out


def _few_ticks():
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(3)


def leg_frames(robot, pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The points the animation draws at ``pose``: per drive its base, its middle joint and its
    platform end, each (n, 2) in m.

    The n-RRR gives ``joint_positions`` (A_i, C_i, P_i); any other robot the first n polylines
    of ``segments(pose)`` (one per drive, base to platform: their first point, their middle
    point, a two-point leg's midpoint, and their last point; x and y).

    Parameters
    ----------
    robot : ParallelRobot
    pose : array_like, shape (m,)
        m and rad.

    Returns
    -------
    tuple of numpy.ndarray
        ``(base, middle, end)``.

    Raises
    ------
    AnimationError
        A robot whose ``segments`` give fewer polylines than drives.
    """
    if hasattr(robot, "joint_positions"):
        return robot.joint_positions(pose)
    segments = [np.asarray(seg, dtype=float)[:, :2] for seg in robot.segments(pose)]
    if len(segments) < robot.n:
        raise AnimationError(f"robot {robot.name!r}: segments(pose) gives {len(segments)} "
                             f"polylines for {robot.n} drives; the animation draws one per drive")
    legs = segments[: robot.n]
    middle = [0.5 * (seg[0] + seg[-1]) if len(seg) < 3 else seg[len(seg) // 2] for seg in legs]
    return (np.array([seg[0] for seg in legs]), np.array(middle),
            np.array([seg[-1] for seg in legs]))


def animate(scenario, out, *, run: int | None = None, fps: float = 25.0, dpi: int = 80,
            zero_band: float = ZERO_BAND, log=None):
    """Simulate run ``run`` of a scenario (default :func:`choose_run`) and write its animation.

    The path is checked for reachability first (an unreachable path raises
    :class:`~antibacklash.errors.UnreachablePoseError`). ``log(text)`` (default this module's
    logger) reports what is simulated. Returns ``(path, result, index)``.

    Parameters
    ----------
    scenario : Scenario
    out : path-like
        ``.gif`` or ``.mp4``.
    run : int, optional
        Index of the run.
    fps, dpi, zero_band
        As :func:`animate_result`.
    log : callable, optional
        ``log(text)``.

    Returns
    -------
    (Path, Result, int)
        The file, the simulated run and its index.
    """
    log = logger.info if log is None else log
    out = Path(out)
    _writer(out, fps)  # fail on the file type before simulating
    res, k = single_run(scenario, run, log=log)
    path = animate_result(scenario.plant_robot(), res, out, reference=scenario.reference,
                          fps=fps, dpi=dpi, zero_band=zero_band)
    return path, res, k


def animate_saved(folder, out, *, robot_file=None, fps: float = 25.0, dpi: int = 80,
                  zero_band: float = ZERO_BAND):
    """Write the animation of a saved run (:meth:`Result.save
    <antibacklash.simulation.Result.save>`) without simulating it again.

    Parameters
    ----------
    folder : path-like
        The run's folder (``result.npz``, ``result.json``), e.g. ``out/run/runs/02_idc_optimal``.
    out : path-like
        ``.gif`` or ``.mp4``.
    robot_file : path-like, optional
        The robot's file; default the robot recorded in ``result.json`` (an n-RRR's
        parameters or a robot table; a robot recorded by its ``describe()`` only needs the
        file).
    fps, dpi, zero_band
        As :func:`animate_result`.

    Returns
    -------
    (Path, Result)

    Raises
    ------
    AnimationError
        When no robot is recorded and none is given.
    ResultFileError
        When the folder holds no readable result.
    """
    from ..robot import Robot
    from ..simulation import Result

    out = Path(out)
    _writer(out, fps)  # fail on the file type before reading
    result = Result.load(folder)
    if robot_file is not None:  # a robot file of any kind where the package reads them
        from .. import robot as robots

        robot = getattr(robots, "load_robot", Robot.from_toml)(robot_file)
    else:
        meta_file = Path(folder) / "result.json"
        meta = json.loads(meta_file.read_text()) if meta_file.exists() else {}
        if not meta.get("robot"):
            raise AnimationError(f"{folder}: no robot recorded with the run; give the robot file")
        recorded = meta["robot"]
        if "legs" in recorded:
            robot = Robot.from_dict(recorded)
        else:  # a robot table (type, file) where the package reads them, else a description
            from .. import robot as robots

            loader = getattr(robots, "load_robot", None)
            if loader is None or "file" not in recorded:
                raise AnimationError(f"{folder}: the run's robot ({recorded.get('type', '?')}) "
                                     "is recorded by its description only; give the robot file")
            robot = loader(dict(recorded))
    if robot.n != result.u.shape[1]:
        raise AnimationError(f"{folder}: the run has {result.u.shape[1]} drives, the robot "
                             f"{robot.n} legs")
    return animate_result(robot, result, out, fps=fps, dpi=dpi, zero_band=zero_band), result
