"""Write the URDF files of examples/robots/ (run from anywhere: ``python generate_urdf.py``).

The robots are planar mechanisms in the x-y plane (every joint axis along z) described as a
kinematic tree plus loop closures (the robot TOML next to each URDF names the closures):

* ``4-RRR.urdf``: the default 4-RRR robot (docs/design.md, section 3). Leg 1 carries the
  platform (drive, elbow and platform joint), legs 2-4 end in a ``tip<k>`` frame that a point
  closure joins to the platform's ``anchor<k>`` frame.
* ``five_bar_3leg.urdf``: a five-bar with a third, redundant RR leg; the three distal links meet
  at the end effector (a point mass), task x, y.
* ``4-PRR.urdf``: four linear axes (prismatic drives) on the sides of a square, each carrying a
  passive revolute joint, a link and a passive joint at the platform (pinwheel arrangement).
* ``4-RRR-offset.urdf``: a 4-RRR whose distal links are L-shaped brackets (the platform joint
  lies off the bracket's axis, its centre of mass on the axis) and whose platform's centre of
  mass lies off the task point: what the n-RRR robot TOML cannot express.

Units: m, kg, kg m^2. Out-of-plane inertias are irrelevant to planar motion and set to the
in-plane value.
"""

from __future__ import annotations

import math
from pathlib import Path

import tomli_w

HERE = Path(__file__).resolve().parent


def _inertial(mass: float, izz: float, com=(0.0, 0.0)) -> str:
    return (f'    <inertial>\n      <origin xyz="{com[0]!r} {com[1]!r} 0" rpy="0 0 0"/>\n'
            f'      <mass value="{mass!r}"/>\n'
            f'      <inertia ixx="{izz!r}" ixy="0" ixz="0" iyy="{izz!r}" iyz="0" izz="{izz!r}"/>\n'
            '    </inertial>\n')


class Urdf:
    """A tiny URDF writer: links and joints in the order added."""

    def __init__(self, name: str):
        self.name = name
        self.parts = ['  <link name="base"/>\n']

    def link(self, name: str, mass: float = 0.0, izz: float = 0.0, com=(0.0, 0.0)) -> None:
        body = _inertial(mass, izz, com) if mass > 0 else ""
        self.parts.append(f'  <link name="{name}">\n{body}  </link>\n' if body
                          else f'  <link name="{name}"/>\n')

    def joint(self, name: str, kind: str, parent: str, child: str, xyz=(0.0, 0.0),
              yaw: float = 0.0, axis=(0, 0, 1)) -> None:
        limit = ('    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>\n'
                 if kind in ("revolute", "prismatic") else "")
        ax = f'    <axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>\n' if kind != "fixed" else ""
        self.parts.append(
            f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n'
            f'    <origin xyz="{xyz[0]!r} {xyz[1]!r} 0" rpy="0 0 {yaw!r}"/>\n{ax}{limit}'
            '  </joint>\n')

    def write(self, file: str, comment: str) -> None:
        text = (f'<?xml version="1.0"?>\n<!-- {comment} -->\n<robot name="{self.name}">\n'
                + "".join(self.parts) + "</robot>\n")
        (HERE / file).write_text(text)


def _two_link(base, target, l1: float, l2: float, elbow: int):
    """Angles (phi, theta) of a two-link chain from ``base`` reaching ``target``."""
    dx, dy = target[0] - base[0], target[1] - base[1]
    d = math.hypot(dx, dy)
    alpha = math.acos((l1**2 + d**2 - l2**2) / (2 * l1 * d))
    phi = math.atan2(dy, dx) + elbow * alpha
    cx, cy = base[0] + l1 * math.cos(phi), base[1] + l1 * math.sin(phi)
    return phi, math.atan2(target[1] - cy, target[0] - cx)


def robot_toml(file: str, comment: str, table: dict) -> None:
    """Write a robot TOML file (``type = "urdf"``) with a comment head."""
    head = "".join(f"# {line}\n" if line else "#\n" for line in comment.splitlines())
    (HERE / file).write_text(head + "\n" + tomli_w.dumps(table))


def rrr(name: str, file: str, comment: str, *, bracket: float = 0.0,
        platform_com=(0.0, 0.0)) -> dict:
    """An n-RRR robot with the default robot's legs (``bracket``: the platform joint's offset
    from the distal link's axis, m)."""
    r = 0.1 / math.sqrt(2.0)
    corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
    l1 = l2 = 0.45
    m1, m2, c1, c2 = 2.0, 1.5, 0.225, 0.225
    i1, i2 = m1 * l1**2 / 12.0, m2 * l2**2 / 12.0
    u = Urdf(name)
    reference: dict[str, float] = {}
    for k, (bx, by) in enumerate(corners, start=1):
        u.joint(f"drive{k}", "revolute", "base", f"link1_{k}", (bx, by))
        u.link(f"link1_{k}", m1, i1, (c1, 0.0))
        u.joint(f"elbow{k}", "revolute", f"link1_{k}", f"link2_{k}", (l1, 0.0))
        u.link(f"link2_{k}", m2, i2, (c2, 0.0))
        anchor = (math.copysign(r, bx), math.copysign(r, by))
        end = (l2, bracket)
        span = math.hypot(l2, bracket)
        phi, theta = _two_link((bx, by), anchor, l1, span, 1)
        bend = math.atan2(bracket, l2)  # the bracket's axis lies this far from the span line
        reference[f"drive{k}"] = phi
        reference[f"elbow{k}"] = theta - bend - phi
        if k == 1:
            reference["platform_joint"] = -(theta - bend)
        if k == 1:
            u.joint("platform_joint", "revolute", "link2_1", "anchor1", end)
            u.link("anchor1")
            u.joint("platform_fixed", "fixed", "anchor1", "platform", (-anchor[0], -anchor[1]))
            u.link("platform", 5.0, 0.05, platform_com)
        else:
            u.joint(f"tip{k}_fixed", "fixed", f"link2_{k}", f"tip{k}", end)
            u.link(f"tip{k}")
            u.joint(f"anchor{k}_fixed", "fixed", "platform", f"anchor{k}", anchor)
            u.link(f"anchor{k}")
    u.write(file, comment)
    return reference


def five_bar() -> dict:
    """Three RR legs from bases at 120 degrees on a circle of 0.4 m meeting at the effector."""
    l1, l2 = 0.3, 0.35
    m1, m2 = 1.0, 0.8
    home = (0.0, 0.0)
    u = Urdf("five_bar_3leg")
    bases = [(0.4 * math.cos(a), 0.4 * math.sin(a))
             for a in (-math.pi / 2, math.pi / 6, 5 * math.pi / 6)]
    elbows = [1, 1, 1]
    reference: dict[str, float] = {}
    for k, (bx, by) in enumerate(bases, start=1):
        u.joint(f"drive{k}", "revolute", "base", f"link1_{k}", (bx, by))
        u.link(f"link1_{k}", m1, m1 * l1**2 / 12.0, (l1 / 2, 0.0))
        u.joint(f"elbow{k}", "revolute", f"link1_{k}", f"link2_{k}", (l1, 0.0))
        u.link(f"link2_{k}", m2, m2 * l2**2 / 12.0, (l2 / 2, 0.0))
        phi, theta = _two_link((bx, by), home, l1, l2, elbows[k - 1])
        reference[f"drive{k}"], reference[f"elbow{k}"] = phi, theta - phi
        if k == 1:
            u.joint("effector_fixed", "fixed", "link2_1", "effector", (l2, 0.0))
            u.link("effector", 0.5, 1e-4)
        else:
            u.joint(f"tip{k}_fixed", "fixed", f"link2_{k}", f"tip{k}", (l2, 0.0))
            u.link(f"tip{k}")
    u.write("five_bar_3leg.urdf", "A five-bar (drives 1, 2) with a third, redundant RR leg "
            "(drive 3); task x, y of the effector. Written by generate_urdf.py.")
    return reference


def prr() -> dict:
    """4-PRR: rail k along R(k 90 deg) x through R(k 90 deg) (0, -0.5) m, link 0.7 m."""
    length, carriage, link_mass = 0.7, 1.0, 0.8
    u = Urdf("4-PRR")
    anchor = (-0.07, -0.07)
    reference: dict[str, float] = {}
    for k in range(4):
        a = k * math.pi / 2
        c, s = math.cos(a), math.sin(a)
        origin = (0.5 * s, -0.5 * c)  # R(a) (0, -0.5)
        n = k + 1
        u.joint(f"axis{n}", "prismatic", "base", f"carriage{n}", origin, yaw=a, axis=(1, 0, 0))
        u.link(f"carriage{n}", carriage, 1e-3)
        u.joint(f"hinge{n}", "revolute", f"carriage{n}", f"link{n}")
        u.link(f"link{n}", link_mass, link_mass * length**2 / 12.0, (length / 2, 0.0))
        pa = (c * anchor[0] - s * anchor[1], s * anchor[0] + c * anchor[1])
        # in the rail's frame the anchor is at (-0.07, 0.43): the carriage sits 0.552 m before it
        rise = 0.5 - 0.07
        run = math.sqrt(length**2 - rise**2)
        reference[f"axis{n}"] = anchor[0] - run
        reference[f"hinge{n}"] = math.atan2(rise, run)
        if n == 1:
            u.joint("platform_joint", "revolute", "link1", "anchor1", (length, 0.0))
            u.link("anchor1")
            u.joint("platform_fixed", "fixed", "anchor1", "platform", (-pa[0], -pa[1]))
            u.link("platform", 4.0, 0.04)
            reference["platform_joint"] = -math.atan2(rise, run)
        else:
            u.joint(f"tip{n}_fixed", "fixed", f"link{n}", f"tip{n}", (length, 0.0))
            u.link(f"tip{n}")
            u.joint(f"anchor{n}_fixed", "fixed", "platform", f"anchor{n}", pa)
            u.link(f"anchor{n}")
    u.write("4-PRR.urdf", "A 4-PRR robot: four linear axes (prismatic drives) in a pinwheel, "
            "each with a passive hinge, a 0.7 m link and a passive platform joint. Written by "
            "generate_urdf.py.")
    return reference


def _rrr_table(name: str, file: str, reference: dict) -> dict:
    return {"type": "urdf", "name": name, "file": file,
            "actuated": [f"drive{k}" for k in range(1, 5)], "platform": "platform",
            "task": "planar", "gravity": [0.0, 0.0], "drive_inertia": 0.01,
            "home": [0.0, 0.0, 0.0],
            "closures": [{"frames": [f"tip{k}", f"anchor{k}"], "kind": "point"}
                         for k in range(2, 5)],
            "reference": reference}


if __name__ == "__main__":
    ref = rrr("4-RRR", "4-RRR.urdf", "The default 4-RRR robot (docs/design.md, section 3) as a "
              "tree: leg 1 carries the platform, legs 2-4 close at the anchors. Written by "
              "generate_urdf.py.")
    robot_toml("4-RRR-urdf.toml", "The default 4-RRR robot from its URDF (4-RRR.urdf): the same "
               "robot as Robot.default(), rotor inertia\n0.01 kg m^2 per drive. Units: m, rad, "
               "kg m^2, m/s^2. Written by generate_urdf.py.",
               _rrr_table("4-RRR (URDF)", "4-RRR.urdf", ref))
    ref = rrr("4-RRR-offset", "4-RRR-offset.urdf", "A 4-RRR with L-shaped distal links "
              "(platform joint 0.06 m off the link axis) and the platform's centre of mass "
              "0.03 m off the task point. Written by generate_urdf.py.", bracket=0.06,
              platform_com=(0.03, 0.0))
    robot_toml("4-RRR-offset.toml", "A 4-RRR that the n-RRR robot TOML cannot express: each "
               "distal link is an L-shaped bracket\n(the platform joint 0.06 m off the link's "
               "axis, the link's centre of mass on it) and the platform's centre of\nmass "
               "lies 0.03 m off the task point. Units: m, rad, kg m^2. Written by "
               "generate_urdf.py.", _rrr_table("4-RRR offset", "4-RRR-offset.urdf", ref))
    ref = five_bar()
    robot_toml("five_bar_3leg.toml", "A five-bar with a third, redundant leg: three RR legs "
               "whose distal links meet at the end effector\n(m = 2: x, y; n = 3; r = 1), in a "
               "vertical plane (gravity -9.81 m/s^2 along y). Units: m, rad, kg m^2.\nWritten "
               "by generate_urdf.py.",
               {"type": "urdf", "name": "five-bar + 1", "file": "five_bar_3leg.urdf",
                "actuated": ["drive1", "drive2", "drive3"], "platform": "effector",
                "task": "planar-xy", "gravity": [0.0, -9.81], "drive_inertia": 0.005,
                "home": [0.0, 0.0],
                "closures": [{"frames": ["tip2", "effector"], "kind": "point"},
                             {"frames": ["tip3", "effector"], "kind": "point"}],
                "reference": ref})
    ref = prr()
    robot_toml("4-PRR.toml", "A 4-PRR robot: four linear axes (prismatic drives, forces in N) "
               "in a pinwheel around the platform\n(m = 3: x, y, psi; n = 4; r = 1). Drive "
               "inertia: the reflected rotor and screw, 2 kg per axis.\nUnits: m, rad, kg, "
               "kg m^2. Written by generate_urdf.py.",
               {"type": "urdf", "name": "4-PRR", "file": "4-PRR.urdf",
                "actuated": [f"axis{k}" for k in range(1, 5)], "platform": "platform",
                "task": "planar", "gravity": [0.0, 0.0], "drive_inertia": 2.0,
                "home": [0.0, 0.0, 0.0],
                "closures": [{"frames": [f"tip{k}", f"anchor{k}"], "kind": "point"}
                             for k in range(2, 5)],
                "reference": ref})
