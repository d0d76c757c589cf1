"""Write the redundant Delta robot of examples/robots/ (run from anywhere: ``python generate_delta.py``).

``delta4.urdf`` (and the same tree as ``delta4.xml``, MJCF) with ``delta4.toml``: a Delta robot
with four arms at 90 degrees (m = 3 translations x, y, z; n = 4 revolute drives at the base;
r = 1). Each arm is a revolute drive on the base circle (axis tangent to the circle), an upper
arm, and a parallelogram forearm of two rods hinged on the elbow bar and on the platform.

The tree and its loop closures (the robot TOML names the closures):

* each rod hangs from the elbow bar by a universal joint (two revolutes: about the drive's axis,
  then about the axis normal to the rod in the parallelogram's plane) and ends in a ``tip`` frame
  that a point closure (a spherical joint) joins to the platform's ``anchor`` frame. A rod with
  a ball joint at both ends would spin freely about its own axis, a freedom that no drive or
  closure holds and that makes ``[Jc; Jy]`` singular; the universal joint has none.
* the first rod of arm 1 carries the platform through three revolutes (about x, y, z: a
  spherical joint with a ``hinge`` body between each pair); the platform's orientation is then
  held by the parallelograms. Three arms already fix it; the fourth arm's parallelogram repeats
  that constraint, so one of the 21 closure rows is dependent at every assembled pose (the robot
  keeps the independent rows, chosen once at the reference configuration).

Every joint's zero is the home pose (the platform 0.40 m below the base plane, upper arms 18.6
degrees below the horizontal), so the reference configuration is q = 0. Sizes: base circle
radius 0.2 m, platform anchor radius 0.06 m, upper arm 0.25 m, forearm rods 0.5 m, 0.08 m apart.
Masses: upper arm 0.35 kg, rod 0.05 kg, universal-joint cross and platform hinge 0.01 kg each,
platform 0.5 kg (with a small gripper); drive-side inertia 0.005 kg m^2 (a 1.25e-5 kg m^2 servo
rotor through a 20:1 gear). Units: m, kg, kg m^2, rad.

``delta4.xml`` is the same tree in MJCF: one top-level body ``base`` (Pinocchio's MJCF reader
keeps only the first top-level body) holding the four arms, the closure frames as sites, and the
closures as ``<equality><connect site1 site2/>`` (what MuJoCo uses; the robot TOML
``delta4_mjcf.toml`` names the same closures for this toolkit).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import tomli_w

HERE = Path(__file__).resolve().parent

BASE_RADIUS = 0.2        # m, drive axes' distance from the centre
PLATFORM_RADIUS = 0.06   # m, the parallelograms' platform bars' distance from the centre
UPPER = 0.25             # m, upper arm
FOREARM = 0.5            # m, parallelogram rods
WIDTH = 0.08             # m, distance of a parallelogram's two rods
DEPTH = 0.40             # m, the platform's centre below the base plane at home
M_UPPER, M_ROD, M_SMALL, M_PLATFORM = 0.35, 0.05, 0.01, 0.5   # kg
ROD_RADIUS = 0.006       # m, for the rods' inertia about their axis
DRIVE_INERTIA = 0.005    # kg m^2


def _rod_inertia(mass: float, length: float, axis, radius: float) -> np.ndarray:
    """Inertia tensor about the centre of mass of a solid cylinder along ``axis``, kg m^2."""
    d = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    along = 0.5 * mass * radius**2
    across = mass * (3 * radius**2 + length**2) / 12.0
    return across * (np.eye(3) - np.outer(d, d)) + along * np.outer(d, d)


def _combine(parts):
    """Centre of mass and inertia tensor about it of rigidly joined parts (mass, com, inertia)."""
    mass = sum(m for m, _, _ in parts)
    com = sum(m * np.asarray(c) for m, c, _ in parts) / mass
    inertia = np.zeros((3, 3))
    for m, c, it in parts:
        r = np.asarray(c) - com
        inertia += it + m * (r @ r * np.eye(3) - np.outer(r, r))
    return com, inertia


class Body:
    """A body of the tree: its frame at ``origin`` (world, at q = 0; every frame world-aligned
    there), the joint to its parent (``kind`` revolute about world ``axis``, or fixed), its
    mass, centre of mass (world) and inertia tensor about it, and named point frames (sites)."""

    def __init__(self, name, parent, origin, kind="fixed", joint=None, axis=(0, 0, 1), mass=0.0,
                 com=None, inertia=None):
        self.name, self.parent, self.kind, self.joint = name, parent, kind, joint
        self.origin = np.asarray(origin, dtype=float)
        self.axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        self.mass = mass
        self.com = self.origin if com is None else np.asarray(com, dtype=float)
        self.inertia = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)


def _f(x) -> str:
    return " ".join(repr(round(float(v), 15) + 0.0) for v in np.atleast_1d(x))


def delta_bodies():
    """The bodies of the four-arm Delta tree, the closures (tip, anchor) and the home point."""
    small = M_SMALL * 1e-4 * np.eye(3)   # a 0.01 kg part about 0.01 m across
    bodies = [Body("base", None, np.zeros(3))]
    platform = np.array([0.0, 0.0, -DEPTH])
    d = BASE_RADIUS - PLATFORM_RADIUS
    # upper arm angle below the horizontal: |E - P| = FOREARM (law of cosines in the arm plane)
    rho = math.hypot(d, DEPTH)
    beta = math.atan2(DEPTH, -d)   # the direction B -> P below the outward horizontal
    alpha = math.acos((UPPER**2 + rho**2 - FOREARM**2) / (2 * UPPER * rho))
    theta = beta - alpha
    closures, anchors = [], []
    for i in range(4):
        phi = i * math.pi / 2
        u = np.array([math.cos(phi), math.sin(phi), 0.0])
        t = np.array([-math.sin(phi), math.cos(phi), 0.0])
        k = i + 1
        b = BASE_RADIUS * u
        e = b + UPPER * (math.cos(theta) * u - math.sin(theta) * np.array([0.0, 0.0, 1.0]))
        p = platform + PLATFORM_RADIUS * u
        arm_dir = (e - b) / UPPER
        # the upper arm (80 % of its mass) and its elbow bar (20 %, across the arm's end)
        com, inertia = _combine([(0.8 * M_UPPER, b + 0.5 * UPPER * arm_dir,
                                  _rod_inertia(0.8 * M_UPPER, UPPER, arm_dir, 0.01)),
                                 (0.2 * M_UPPER, e, _rod_inertia(0.2 * M_UPPER, WIDTH, t, 0.005))])
        bodies.append(Body(f"upper{k}", "base", b, "revolute", f"drive{k}", t, M_UPPER, com,
                           inertia))
        for s, side in ((1.0, "a"), (-1.0, "b")):
            top = e + s * (WIDTH / 2) * t
            bottom = p + s * (WIDTH / 2) * t
            rod = (bottom - top) / FOREARM
            normal = np.cross(rod, t)
            name = f"{k}{side}"
            bodies.append(Body(f"cross{name}", f"upper{k}", top, "revolute", f"rod{name}_u1", t,
                               M_SMALL, top, small))
            bodies.append(Body(f"rod{name}", f"cross{name}", top, "revolute", f"rod{name}_u2",
                               normal, M_ROD, top + 0.5 * FOREARM * rod,
                               _rod_inertia(M_ROD, FOREARM, rod, ROD_RADIUS)))
            if name == "1a":   # the platform on a spherical joint (three revolutes)
                parent = f"rod{name}"
                for j, ax in enumerate(np.eye(3), start=1):
                    bodies.append(Body(f"hinge{j}", parent, bottom, "revolute",
                                       f"platform_r{j}", ax, M_SMALL, bottom, small))
                    parent = f"hinge{j}"
                inertia = np.diag([0.25, 0.25, 0.5]) * M_PLATFORM * 0.08**2
                bodies.append(Body("platform", "hinge3", platform, mass=M_PLATFORM,
                                   inertia=inertia))
            else:
                closures.append((f"tip{name}", f"rod{name}", bottom))
                anchors.append((f"anchor{name}", "platform", bottom))
    return bodies, closures, anchors, platform, theta


def write_urdf(bodies, closures, anchors, file: str, comment: str) -> None:
    """The tree as a URDF (link frames world-aligned at q = 0; closure frames as fixed links)."""
    origin = {b.name: b.origin for b in bodies}
    parts = []
    for b in bodies:
        if b.mass > 0:
            it = b.inertia
            parts.append(
                f'  <link name="{b.name}">\n    <inertial>\n'
                f'      <origin xyz="{_f(b.com - b.origin)}" rpy="0 0 0"/>\n'
                f'      <mass value="{_f(b.mass)}"/>\n'
                f'      <inertia ixx="{_f(it[0, 0])}" ixy="{_f(it[0, 1])}" '
                f'ixz="{_f(it[0, 2])}" iyy="{_f(it[1, 1])}" iyz="{_f(it[1, 2])}" '
                f'izz="{_f(it[2, 2])}"/>\n    </inertial>\n  </link>\n')
        else:
            parts.append(f'  <link name="{b.name}"/>\n')
        if b.parent is None:
            continue
        jname = b.joint or f"{b.name}_fixed"
        axis = f'    <axis xyz="{_f(b.axis)}"/>\n' if b.kind == "revolute" else ""
        limit = ('    <limit lower="-3.1416" upper="3.1416" effort="1e3" velocity="1e2"/>\n'
                 if b.kind == "revolute" else "")
        parts.append(
            f'  <joint name="{jname}" type="{b.kind}">\n    <parent link="{b.parent}"/>\n'
            f'    <child link="{b.name}"/>\n'
            f'    <origin xyz="{_f(b.origin - origin[b.parent])}" rpy="0 0 0"/>\n'
            f'{axis}{limit}  </joint>\n')
    for name, parent, point in closures + anchors:
        parts.append(f'  <link name="{name}"/>\n  <joint name="{name}_fixed" type="fixed">\n'
                     f'    <parent link="{parent}"/>\n    <child link="{name}"/>\n'
                     f'    <origin xyz="{_f(point - origin[parent])}" rpy="0 0 0"/>\n'
                     '  </joint>\n')
    text = (f'<?xml version="1.0"?>\n<!-- {comment} -->\n<robot name="delta4">\n'
            + "".join(parts) + "</robot>\n")
    (HERE / file).write_text(text)


def write_mjcf(bodies, closures, anchors, file: str, comment: str) -> None:
    """The same tree as an MJCF: nested bodies under one top-level body, sites for the closure
    frames, ``<connect site1 site2>`` for the closures."""
    children: dict[str, list[Body]] = {}
    for b in bodies:
        if b.parent is not None:
            children.setdefault(b.parent, []).append(b)
    origin = {b.name: b.origin for b in bodies}
    sites: dict[str, list] = {}
    for name, parent, point in closures + anchors:
        sites.setdefault(parent, []).append((name, point))

    def emit(b: Body, depth: int) -> list[str]:
        pad = "  " * depth
        rel = b.origin - (origin[b.parent] if b.parent else np.zeros(3))
        out = [f'{pad}<body name="{b.name}" pos="{_f(rel)}">\n']
        if b.kind == "revolute":
            out.append(f'{pad}  <joint name="{b.joint}" type="hinge" pos="0 0 0" '
                       f'axis="{_f(b.axis)}" limited="false"/>\n')
        if b.mass > 0:
            it = b.inertia
            full = [it[0, 0], it[1, 1], it[2, 2], it[0, 1], it[0, 2], it[1, 2]]
            out.append(f'{pad}  <inertial pos="{_f(b.com - b.origin)}" mass="{_f(b.mass)}" '
                       f'fullinertia="{_f(full)}"/>\n')
        for name, point in sites.get(b.name, []):
            out.append(f'{pad}  <site name="{name}" pos="{_f(point - b.origin)}"/>\n')
        for c in children.get(b.name, []):
            out.extend(emit(c, depth + 1))
        out.append(f"{pad}</body>\n")
        return out

    base = bodies[0]
    eq = "".join(f'    <connect name="loop_{tip[3:]}" site1="{tip}" site2="{anchor}"/>\n'
                 for (tip, _, _), (anchor, _, _) in zip(closures, anchors))
    text = (f'<?xml version="1.0"?>\n<!-- {comment} -->\n<mujoco model="delta4">\n'
            '  <compiler angle="radian" autolimits="true"/>\n'
            '  <option gravity="0 0 -9.81"/>\n  <worldbody>\n'
            + "".join(emit(base, 2)) + "  </worldbody>\n  <equality>\n" + eq
            + "  </equality>\n</mujoco>\n")
    (HERE / file).write_text(text)


def robot_toml(file: str, comment: str, table: dict) -> None:
    """Write a robot TOML file with a comment head."""
    head = "".join(f"# {line}\n" if line else "#\n" for line in comment.splitlines())
    (HERE / file).write_text(head + "\n" + tomli_w.dumps(table))


def delta_table(kind: str, file: str, closures, anchors) -> dict:
    """The robot table of the Delta (``kind`` urdf or mjcf)."""
    return {"type": kind, "name": "Delta 4-arm", "file": file,
            "actuated": [f"drive{k}" for k in range(1, 5)], "platform": "platform",
            "task": "translation", "gravity": [0.0, 0.0, -9.81],
            "drive_inertia": DRIVE_INERTIA, "home": [0.0, 0.0, -DEPTH],
            "closures": [{"frames": [tip, anchor], "kind": "point"}
                         for (tip, _, _), (anchor, _, _) in zip(closures, anchors)]}


if __name__ == "__main__":
    bodies, closures, anchors, _, theta = delta_bodies()
    note = ("A Delta robot with four parallelogram arms (m = 3: x, y, z; n = 4 revolute drives; "
            "r = 1). Written by generate_delta.py.")
    write_urdf(bodies, closures, anchors, "delta4.urdf", note)
    write_mjcf(bodies, closures, anchors, "delta4.xml", note)
    head = ("A Delta robot with four parallelogram arms at 90 degrees (m = 3: x, y, z; n = 4 "
            "revolute drives at the base,\naxes tangent to the base circle; r = 1), the platform "
            "0.40 m below the base at home, gravity along -z.\nBase circle 0.2 m, upper arms "
            "0.25 m, forearm rods 0.5 m (two per arm, universal joint at the top, a point\n"
            "closure at the platform). Units: m, rad, kg m^2, m/s^2. Written by "
            "generate_delta.py.")
    robot_toml("delta4.toml", head, delta_table("urdf", "delta4.urdf", closures, anchors))
    robot_toml("delta4_mjcf.toml", head.replace("Written by", "The MJCF twin of delta4.toml. "
                                                "Written by"),
               delta_table("mjcf", "delta4.xml", closures, anchors))
    print(f"upper arm angle at home: {math.degrees(theta):.2f} deg below the horizontal")
