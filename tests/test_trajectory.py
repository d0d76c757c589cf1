"""Path planning: segments, continuity rules, time laws, sampled references, reachability, TOML."""

import math
import tomllib
from pathlib import Path as FilePath

import numpy as np
import pytest

from antibacklash.errors import PathConfigError, UnreachablePoseError
from antibacklash.trajectory import (
    POSITION_TOLERANCE,
    Arc,
    Line,
    Orientation,
    Path,
    Reference,
    Tabulated,
    Trapezoidal,
    default_reference,
    law_from_dict,
    path_from_dict,
    reference_from_scenario,
    smooth,
    transmission_table,
    trapezoidal,
)

EXAMPLE = FilePath(__file__).resolve().parents[1] / "examples" / "path.toml"


# ------------------------------------------------------------------------------- helpers
def corner_path(stop=True):
    """An L-shaped path: +x then +y, a 90 degree corner at (0.1, 0)."""
    segs = [Line((-0.1, 0.0), (0.1, 0.0)), Line((0.1, 0.0), (0.1, 0.1))]
    return Path(segs, stops=[1] if stop else [])


def event_times(path, law, ref):
    """Law phase switches and the times E passes a segment junction (jumps of curvature)."""
    knots = path.schedule(law).knots
    junctions = np.interp(path.boundaries, ref.s, ref.t)
    return np.concatenate((knots, junctions))


def fd_errors(path, law, period):
    """Max central-difference errors of velocity and acceleration away from events."""
    ref = path.sample(law, period)
    h = ref.period
    p = ref.pose
    v_fd = (p[2:] - p[:-2]) / (2 * h)
    a_fd = (p[2:] - 2 * p[1:-1] + p[:-2]) / h**2
    t = ref.t[1:-1]
    ev = event_times(path, law, ref)
    far = np.min(np.abs(t[:, None] - ev[None, :]), axis=1) > 3 * h
    ev_err = np.abs(v_fd - ref.velocity[1:-1])[far].max()
    ea_err = np.abs(a_fd - ref.acceleration[1:-1])[far].max()
    return ev_err, ea_err, far.mean()


# ------------------------------------------------------------------------------ segments
@pytest.mark.parametrize("seg", [
    Line((0.1, -0.2), (-0.3, 0.25)),
    Arc((0.05, 0.02), 0.08, 0.3, 2.0),
    Arc((-0.05, 0.1), 0.12, 2.5, -4.0),
])
def test_segment_tangent_and_curvature_are_the_arc_length_derivatives(seg):
    s = np.linspace(0.0, seg.length, 41)[1:-1]
    h = 1e-5
    dp = (seg.position(s + h) - seg.position(s - h)) / (2 * h)
    ddp = (seg.position(s + h) - 2 * seg.position(s) + seg.position(s - h)) / h**2
    np.testing.assert_allclose(np.linalg.norm(seg.tangent(s), axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(dp, seg.tangent(s), atol=1e-9)
    np.testing.assert_allclose(ddp, seg.curvature(s)[:, None] * seg.normal(s), atol=1e-4)
    np.testing.assert_allclose(seg.position(0.0), seg.start, atol=1e-15)
    np.testing.assert_allclose(seg.position(seg.length), seg.end, atol=1e-15)


def test_arc_length_and_turning_direction():
    ccw = Arc((0.0, 0.0), 0.1, 0.0, math.pi / 2)
    cw = Arc((0.0, 0.0), 0.1, 0.0, -math.pi / 2)
    assert ccw.length == pytest.approx(0.1 * math.pi / 2)
    np.testing.assert_allclose(ccw.end, [0.0, 0.1], atol=1e-15)
    np.testing.assert_allclose(cw.end, [0.0, -0.1], atol=1e-15)
    # kappa n points to the centre in both senses
    for arc in (ccw, cw):
        s = arc.length / 3
        acc = arc.curvature(s) * arc.normal(s)
        np.testing.assert_allclose(acc, -(arc.position(s) - arc.center) / arc.radius**2)


def test_bad_segments_raise():
    with pytest.raises(PathConfigError, match="length > 0"):
        Line((0.1, 0.1), (0.1, 0.1))
    with pytest.raises(PathConfigError, match="radius"):
        Arc((0, 0), -0.1, 0.0, 1.0)
    with pytest.raises(PathConfigError, match="sweep"):
        Arc((0, 0), 0.1, 0.0, 0.0)


# --------------------------------------------------------------------------- path rules
def test_stadium_geometry():
    path = Path.stadium()
    assert path.length == pytest.approx(2 * 0.2 + 2 * math.pi * 0.08, rel=1e-14)
    assert path.closed
    np.testing.assert_allclose(path.start_pose, [0.0, -0.08, 0.0], atol=1e-15)
    s = np.linspace(0, path.length, 4001)
    pose = path.pose(s)
    # centred on the home position, 0.2 m straight sides, half circles of 0.08 m
    assert pose[:, 0].max() == pytest.approx(0.18) and pose[:, 0].min() == pytest.approx(-0.18)
    assert pose[:, 1].max() == pytest.approx(0.08) and pose[:, 1].min() == pytest.approx(-0.08)
    lines = [seg for seg in path.segments if isinstance(seg, Line)]
    arcs = [seg for seg in path.segments if isinstance(seg, Arc)]
    assert sorted(seg.length for seg in lines) == pytest.approx([0.1, 0.1, 0.2])  # 2 x 0.2 m
    assert [a.radius for a in arcs] == [0.08, 0.08] and [a.sweep for a in arcs] == [math.pi] * 2
    np.testing.assert_allclose(sorted(a.center[0] for a in arcs), [-0.1, 0.1])
    # counter-clockwise: the signed area is positive
    assert 0.5 * np.sum(pose[:-1, 0] * pose[1:, 1] - pose[1:, 0] * pose[:-1, 1]) > 0
    shifted = Path.stadium(0.05, 0.03, center=(0.02, -0.01))
    np.testing.assert_allclose(shifted.start, [0.02, -0.04], atol=1e-15)
    assert shifted.length == pytest.approx(4 * 0.05 + 2 * math.pi * 0.03)


def test_discontinuous_path_raises_naming_both_segments():
    gap = 10 * POSITION_TOLERANCE
    segs = [Line((0, 0), (0.1, 0)), Line((0.1 + gap, 0), (0.2, 0))]
    with pytest.raises(PathConfigError, match=r"segments\[1\].*segments\[0\].*continuous"):
        Path(segs)
    # within the stated tolerance it is accepted
    Path([Line((0, 0), (0.1, 0)), Line((0.1 + 0.5 * POSITION_TOLERANCE, 0), (0.2, 0))])


def test_corner_without_stop_raises_and_a_stop_allows_it():
    with pytest.raises(PathConfigError, match=r"corner of 90 deg between segments\[0\] and "
                                              r"segments\[1\].*stops = \[1\]"):
        corner_path(stop=False)
    path = corner_path(stop=True)
    assert path.stops == (1,)


def test_bad_stops_raise():
    segs = [Line((0, 0), (0.1, 0)), Line((0.1, 0), (0.2, 0))]
    for stops in ([0], [2], ["1"], [True]):
        with pytest.raises(PathConfigError, match=r"stops\[0\]"):
            Path(segs, stops=stops)


def test_psi_linear_slope_jump_needs_a_stop_smooth_does_not():
    segs = [Line((0, 0), (0.1, 0)), Line((0.1, 0), (0.2, 0))]
    with pytest.raises(PathConfigError, match=r"dpsi/ds.*segments\[0\] and segments\[1\]"):
        Path(segs, psi=[0.0, 0.1, 0.1])
    Path(segs, psi=[0.0, 0.1, 0.1], stops=[1])
    Path(segs, psi=[0.0, 0.1, 0.2])  # same slope on both sides
    Path(segs, psi=Orientation.smooth([0.0, 0.1, 0.1]))
    with pytest.raises(PathConfigError, match="3 values"):
        Path(segs, psi=[0.0, 0.1])


# ---------------------------------------------------------------------------- time laws
def test_trapezoidal_default_duration_rest_and_limits():
    path = Path.stadium()
    law = trapezoidal(0.5, 5.0)
    T = path.length / 0.5 + 0.5 / 5.0
    assert path.duration(law) == pytest.approx(T, rel=1e-14)
    ref = default_reference()
    assert ref.period == 1e-3
    np.testing.assert_allclose(np.diff(ref.t), 1e-3, atol=1e-12)
    assert ref.t[0] == 0.0
    assert len(ref) == math.ceil(T / 1e-3) + 1 and ref.t[-1] >= T
    # rest at both ends, end of the path reached, the closed path ends where it starts
    for k in (0, -1):
        assert ref.s_dot[k] == 0.0
        np.testing.assert_array_equal(ref.velocity[k], 0.0)
    assert ref.s[0] == 0.0 and ref.s[-1] == path.length
    np.testing.assert_allclose(ref.pose[-1], ref.pose[0], atol=1e-15)
    # bounds
    assert np.all(ref.s_dot <= 0.5 * (1 + 1e-12)) and np.all(ref.s_dot >= 0)
    assert np.max(np.abs(ref.s_ddot)) <= 5.0 * (1 + 1e-12)
    assert np.max(ref.speed) == pytest.approx(0.5)
    np.testing.assert_allclose(ref.speed, ref.s_dot, atol=1e-15)
    assert np.all(np.diff(ref.s) >= 0)


def test_tangential_and_normal_acceleration():
    ref = default_reference()
    moving = ref.s_dot > 1e-9
    tangent = ref.velocity[moving, :2] / ref.s_dot[moving, None]
    a = ref.acceleration[moving, :2]
    tangential = np.sum(a * tangent, axis=1)
    np.testing.assert_allclose(tangential, ref.s_ddot[moving], atol=1e-12)
    assert np.max(np.abs(tangential)) <= 5.0 * (1 + 1e-12)
    normal = np.abs(a[:, 0] * tangent[:, 1] - a[:, 1] * tangent[:, 0])
    # normal acceleration is s'^2 / r on the half circles (|x| > 0.1 m) and 0 on the lines
    x = np.abs(ref.pose[moving, 0])
    clear = np.abs(x - 0.1) > 1e-9
    expect = ref.s_dot[moving] ** 2 * np.where(x > 0.1, 1 / 0.08, 0.0)
    np.testing.assert_allclose(normal[clear], expect[clear], atol=1e-9)


@pytest.mark.parametrize("law", [trapezoidal(0.5, 5.0), smooth(0.5, 5.0, 100.0)])
def test_derivatives_match_central_differences_with_second_order(law):
    path = Path.stadium(psi=Orientation.smooth([0.0, 0.05, 0.1, -0.1, 0.0, 0.0]))
    errors = [fd_errors(path, law, h) for h in (2e-3, 1e-3, 5e-4)]
    for (ev1, ea1, f1), (ev2, ea2, _) in zip(errors, errors[1:]):
        assert f1 > 0.8  # the comparison covers most of the motion
        assert 3.0 < ev1 / ev2 < 5.0, errors  # O(h^2): halving h divides the error by 4
        assert 3.0 < ea1 / ea2 < 5.0, errors
    ev, ea, _ = errors[1]
    assert ev < 1e-4 and ea < 1e-2  # at 1 ms: m/s and m/s^2 (rad/s, rad/s^2)


def test_smooth_law_jerk_and_continuous_acceleration():
    law = smooth(0.5, 5.0, 100.0)
    path = Path.stadium()
    ref = path.sample(law, 1e-4)
    # every limit holds, the acceleration never jumps (|ds''| <= j_max dt)
    assert np.max(ref.s_dot) <= 0.5 * (1 + 1e-12)
    assert np.max(np.abs(ref.s_ddot)) <= 5.0 * (1 + 1e-12)
    assert np.max(np.abs(np.diff(ref.s_ddot))) <= 100.0 * ref.period * (1 + 1e-9)
    assert ref.s_ddot[0] == 0.0 and ref.s_ddot[-1] == 0.0
    # the law's own jerk is bounded and reaches the bound
    prof = law.profile(path.length)
    t = np.linspace(-0.1, prof.duration + 0.1, 20001)
    s, v, a, j = prof.evaluate(t)
    assert np.max(np.abs(j)) == pytest.approx(100.0)
    # full profile: T = D/v + v/a + a/j
    assert prof.duration == pytest.approx(path.length / 0.5 + 0.5 / 5.0 + 5.0 / 100.0, rel=1e-12)
    # trapezoidal for contrast: its acceleration jumps by a_max
    tref = path.sample(trapezoidal(0.5, 5.0), 1e-4)
    assert np.max(np.abs(np.diff(tref.s_ddot))) == pytest.approx(5.0)


@pytest.mark.parametrize("distance", [1e-5, 1e-3, 0.02, 0.05, 0.3, 2.0])
@pytest.mark.parametrize("law", [trapezoidal(0.5, 5.0), smooth(0.5, 5.0, 100.0),
                                 smooth(0.5, 5.0, 20.0)])
def test_laws_over_any_distance(law, distance):
    prof = law.profile(distance)
    t = np.linspace(0.0, prof.duration, 40001)
    s, v, a, _ = prof.evaluate(t)
    assert s[0] == 0.0 and v[0] == 0.0
    assert prof.evaluate(prof.duration)[0] == distance
    assert np.all(np.diff(s) >= -1e-15) and np.all(v >= -1e-12)
    assert np.max(v) <= law.v_max * (1 + 1e-12)
    assert np.max(np.abs(a)) <= law.a_max * (1 + 1e-12)
    # the state is continuous at every phase switch (no jump of s or s')
    for tk in prof.knots[1:-1]:
        lo, hi = prof.evaluate(tk - 1e-12), prof.evaluate(tk + 1e-12)
        assert abs(hi[0] - lo[0]) < 1e-11 and abs(hi[1] - lo[1]) < 1e-9
    # integrating s' gives s (consistency of the phases)
    assert np.trapezoid(v, t) == pytest.approx(distance, rel=1e-6, abs=1e-14)
    if law.v_max**2 / law.a_max > distance and isinstance(law, Trapezoidal):
        assert prof.peak_velocity == pytest.approx(math.sqrt(law.a_max * distance))
        assert prof.duration == pytest.approx(2 * math.sqrt(distance / law.a_max))


def test_path_with_a_stop_comes_to_rest_there():
    path = corner_path(stop=True)
    law = trapezoidal(0.5, 5.0)
    sched = path.schedule(law)
    assert len(sched.profiles) == 2
    assert path.duration(law) == pytest.approx(law.duration(0.2) + law.duration(0.1))
    ref = path.sample(law, 1e-3)
    t_stop = sched.start_times[1]
    k = int(round(t_stop / ref.period))
    assert ref.t[k] == pytest.approx(t_stop)
    assert ref.s_dot[k] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(ref.pose[k, :2], [0.1, 0.0], atol=1e-12)
    # velocity continuous (no jump larger than a_max * dt) across the corner
    assert np.max(np.abs(np.diff(ref.velocity, axis=0))) <= 5.0 * ref.period * (1 + 1e-9)
    # before the stop the motion is along +x, after it along +y
    assert np.all(np.abs(ref.velocity[:k, 1]) < 1e-15)
    assert np.all(np.abs(ref.velocity[k + 1:, 0]) < 1e-15)


def test_a_tabulated_law_runs_each_section_its_own_table_when_lengths_repeat():
    """Two sections of one length (out and back): the second runs the second table, not the
    first (the tables of a time-optimal law differ where the dynamics differ)."""
    path = Path([Line((0.0, 0.0), (0.1, 0.0)), Line((0.1, 0.0), (0.1, 0.1))], stops=[1])
    slow = ([0.4, 0.4], [0.625, -0.625], 0.1)   # 0.8 s over 0.1 m, peak 0.25 m/s
    fast = ([0.2, 0.2], [2.5, -2.5], 0.1)       # 0.4 s over 0.1 m, peak 0.5 m/s
    law = Tabulated([slow, fast])
    sched = path.schedule(law)
    assert [p.duration for p in sched.profiles] == pytest.approx([0.8, 0.4])
    assert path.duration(law) == pytest.approx(1.2)
    ref = path.sample(law, 1e-3)
    k = int(round(1.0 / ref.period))           # 0.2 s into the second section: its peak
    assert ref.s[k] == pytest.approx(0.15) and ref.s_dot[k] == pytest.approx(0.5)
    assert path.duration(Tabulated([fast, slow])) == pytest.approx(1.2)
    assert path.sample(Tabulated([fast, slow]), 1e-3).t[-1] == pytest.approx(1.2)
    # a table of one section serves every section of its length, as before
    assert path.duration(Tabulated([fast])) == pytest.approx(0.8)


# --------------------------------------------------------------------------- reference
def test_reference_slicing_and_head():
    ref = default_reference()
    part = ref[:100]
    assert isinstance(part, Reference) and len(part) == 100 and part.period == ref.period
    np.testing.assert_array_equal(part.pose, ref.pose[:100])
    head = ref.head(0.25)
    assert head.t[-1] == pytest.approx(0.25) and len(head) == 251
    assert head.path is ref.path and head.law is ref.law
    assert ref[::2].period == pytest.approx(2e-3)
    with pytest.raises(TypeError):
        ref[3]


def test_csv_round_trip(tmp_path):
    ref = default_reference().head(0.3)
    file = ref.to_csv(tmp_path / "ref.csv")
    header = file.read_text().splitlines()[0]
    assert header.startswith("t_s,s_m,s_dot_m_s,") and "psi_ddot_rad_s2" in header
    old = tmp_path / "old.csv"  # the header written before the unit-suffix names still reads
    old.write_text("\n".join(["t [s],s [m],s_dot [m/s],s_ddot [m/s^2],x [m],y [m],psi [rad],"
                              "x_dot [m/s],y_dot [m/s],psi_dot [rad/s],x_ddot [m/s^2],"
                              "y_ddot [m/s^2],psi_ddot [rad/s^2]",
                              *file.read_text().splitlines()[1:]]))
    for back in (Reference.from_csv(file), Reference.from_csv(old)):
        assert len(back) == len(ref) and back.period == pytest.approx(ref.period)
        for name in ("t", "pose", "velocity", "acceleration", "s", "s_dot", "s_ddot"):
            np.testing.assert_allclose(getattr(back, name), getattr(ref, name), rtol=1e-11,
                                       atol=1e-14)


def test_default_reference_is_reachable(robot):
    ref = default_reference()
    trans = ref.check_reachable(robot, margin=0.05)
    assert trans.shape == (len(ref), robot.n) and trans.min() >= 0.05
    for k in (0, len(ref) // 3, len(ref) - 1):
        np.testing.assert_allclose(trans[k], robot.transmission(ref.pose[k]), atol=1e-12)


def test_transmission_table_agrees_with_the_robot(robot, rng):
    poses = rng.uniform(-1, 1, (300, 3)) * [0.35, 0.35, 0.6]
    reach, trans = transmission_table(robot, poses)
    for pose, ok, tr in zip(poses, reach, trans):
        try:
            expect = robot.transmission(pose)
        except UnreachablePoseError as exc:
            assert not ok[exc.leg]
            continue
        assert ok.all()
        np.testing.assert_allclose(tr, expect, atol=1e-9)


def test_unreachable_path_names_time_pose_and_leg(robot):
    ref = Path.stadium(center=(0.3, 0.2)).sample(trapezoidal(0.5, 5.0), 1e-3)
    with pytest.raises(UnreachablePoseError) as info:
        ref.check_reachable(robot)
    err = info.value
    assert err.time is not None and err.leg is not None and 0 <= err.leg < robot.n
    k = int(round(err.time / ref.period))
    np.testing.assert_allclose(err.pose, ref.pose[k])
    assert "t = " in str(err) and f"leg {err.leg + 1}" in str(err)
    # it is the first failing sample: everything before is fine with the margin
    ref[:k].check_reachable(robot)
    bad = False
    try:
        bad = robot.transmission(ref.pose[k]).min() < 0.05
    except UnreachablePoseError:
        bad = True
    assert bad


def test_transmission_margin_is_enforced(robot):
    ref = default_reference()
    trans = ref.check_reachable(robot, margin=0.0)
    margin = 0.5 * (trans.min() + trans.max())
    with pytest.raises(UnreachablePoseError, match="transmission") as info:
        ref.check_reachable(robot, margin=margin)
    err = info.value
    k = int(round(err.time / ref.period))
    assert trans[k, err.leg] == trans[k].min() < margin
    assert np.all(trans[:k] >= margin)


# ------------------------------------------------------------------------ scenario tables
def test_path_and_law_from_dict():
    d = {"segments": [
        {"type": "line", "start": [-0.1, -0.08], "end": [0.1, -0.08]},
        {"type": "arc", "center": [0.1, 0.0], "radius": 0.08, "start_angle_deg": -90,
         "sweep_deg": 180},
    ], "psi": 0.02}
    path = path_from_dict(d)
    assert len(path) == 2 and path.length == pytest.approx(0.2 + math.pi * 0.08)
    assert np.all(path.pose(np.linspace(0, path.length, 50))[:, 2] == 0.02)
    again = path_from_dict(path.to_dict())
    s = np.linspace(0, path.length, 77)
    np.testing.assert_allclose(again.pose(s), path.pose(s), atol=1e-15)
    stadium = path_from_dict({"type": "stadium", "radius": 0.05})
    assert stadium.length == pytest.approx(0.4 + 2 * math.pi * 0.05)
    law = law_from_dict({"type": "smooth", "v_max": 0.3, "a_max": 2.0, "j_max": 50.0})
    assert (law.v_max, law.a_max, law.j_max) == (0.3, 2.0, 50.0)
    assert law_from_dict(law.to_dict()).to_dict() == law.to_dict()


@pytest.mark.parametrize("change, message", [
    (lambda d: d["segments"][1].update(radius=-1),
     "path.segments[1].radius: expected a number > 0, got -1"),
    (lambda d: d["segments"][0].update(colour="red"), "path.segments[0].colour: unknown key"),
    (lambda d: d["segments"][1].update(type="spline"), "path.segments[1].type: expected one of"),
    (lambda d: d["segments"][0].pop("end"), "path.segments[0].end: missing key"),
    (lambda d: d["segments"][1].update(start_angle=0.0), "path.segments[1].start_angle: give "
                                                         "exactly one"),
    (lambda d: d["segments"][0].update(start=[0.0, "a"]), "path.segments[0].start[1]: expected "
                                                          "a number"),
    (lambda d: d["segments"][1].update(center=[0.2, 0.0]), "path.segments[1]: starts at"),
    (lambda d: d.update(stops=[5]), "path.stops[0]"),
    (lambda d: d.update(psi={"type": "wobbly", "values": [0, 0, 0]}), "path.psi.type"),
    (lambda d: d.update(psi=[0.0, 0.1]), "path.psi"),
    (lambda d: d.update(speed=3), "path.speed: unknown key"),
])
def test_path_validation_names_segment_and_key(change, message):
    d = {"segments": [
        {"type": "line", "start": [-0.1, -0.08], "end": [0.1, -0.08]},
        {"type": "arc", "center": [0.1, 0.0], "radius": 0.08, "start_angle_deg": -90,
         "sweep_deg": 180},
    ]}
    change(d)
    with pytest.raises(PathConfigError) as info:
        path_from_dict(d)
    assert message in str(info.value)


@pytest.mark.parametrize("d, message", [
    ({"type": "smooth", "v_max": 0.5, "a_max": 5.0}, "law.j_max: missing key"),
    ({"type": "trapezoidal", "v_max": 0.0, "a_max": 5.0}, "law.v_max: expected a number > 0"),
    ({"type": "bang-bang", "v_max": 0.5}, "law.type: expected one of"),
    ({"v_max": 0.5, "a_max": 5.0}, "law.type: missing key"),
    ({"type": "trapezoidal", "v_max": 0.5, "a_max": 5.0, "j_max": 9.0}, "law.j_max: unknown key"),
])
def test_law_validation(d, message):
    with pytest.raises(PathConfigError) as info:
        law_from_dict(d)
    assert message in str(info.value)


def test_reference_from_scenario_reads_only_its_tables():
    ref = reference_from_scenario({"robot": "whatever.toml", "controller": {"type": "idc"},
                                   "period": 0.002})
    assert ref.period == 0.002 and ref.path.length == pytest.approx(Path.stadium().length)
    with pytest.raises(PathConfigError, match="scn.toml: period: expected a number > 0"):
        reference_from_scenario({"period": -1}, source="scn.toml")


def test_example_scenario_is_valid_and_reachable(robot):
    with EXAMPLE.open("rb") as fh:
        d = tomllib.load(fh)
    ref = reference_from_scenario(d, source=str(EXAMPLE))
    assert ref.path.stops and ref.law.to_dict()["type"] == "smooth"
    assert np.ptp(ref.pose[:, 2]) > 0  # the platform turns
    ref.check_reachable(robot)
    for k in (0, -1):
        np.testing.assert_array_equal(ref.velocity[k], 0.0)
