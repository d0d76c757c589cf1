"""Write the eight-leg Stewart-Gough platform of examples/robots/ (``python generate_stewart.py``).

``stewart8.urdf`` and ``stewart8.toml``: eight UPS legs (m = 6: x, y, z, rx, ry, rz; n = 8
prismatic drives; r = 2). Each leg is a universal joint at the base (two revolutes, ``ux<k>``
about the leg's x axis, then ``uy<k>``), a cylinder, the prismatic drive ``drive<k>`` (its value
is the leg length, base joint centre to platform joint centre, m) and a rod ending at the
spherical joint on the platform. Leg 1 carries the platform through three revolutes (``sx1``,
``sy1``, ``sz1``: its spherical joint in the tree); legs 2-8 end in a ``tip<k>`` frame that a
point closure joins to the platform's ``anchor<k>`` frame (a point closure is a spherical joint).

The layout. Base anchor k lies at the angle 45 (k - 1) deg on a circle of radius 0.50 m (odd
legs) or 0.45 m (even legs), 0 or 0.04 m high; platform anchor k at 45 (k - 1) +- 30 deg
(alternating) on a circle of 0.30 m or 0.26 m, 0 or 0.03 m below the platform frame. The legs
lean alternately left and right (a twisted pair per side), so that they resist a rotation about
z: legs in radial planes (no twist) leave the level platform free to turn about z (the actuator
Jacobian has rank 5 at every level pose). ``--check`` prints the rank and
the condition number of J_a and of B over a grid of the intended workspace (x, y +-0.1 m,
z 0.62..0.78 m, rx, ry, rz +-0.3 rad), and the rank of the radial layout's at the level poses.

Home: the platform frame 0.70 m above the base, level; legs 0.68-0.76 m. Masses: cylinder
1.5 kg, rod 1.0 kg, universal joint cross 0.2 kg, platform 8 kg (a 0.3 m disc); drive inertia
3 kg per axis (the rotor and screw reflected to the leg's axis). Gravity -9.81 m/s^2 along z.
Units: m, kg, kg m^2.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import tomli_w

HERE = Path(__file__).resolve().parent
HOME_Z = 0.70
TWIST = math.radians(30.0)
BASE_RADII, BASE_HEIGHTS = (0.50, 0.45), (0.0, 0.04)
PLATFORM_RADII, PLATFORM_HEIGHTS = (0.30, 0.26), (0.0, -0.03)
CYLINDER = (1.5, 0.40, 0.035)   # mass kg, length m, radius m (its centre 0.2 m up the leg)
ROD = (1.0, 0.50, 0.015)        # mass, length, radius (its centre 0.25 m below the tip)
CROSS = 0.2                     # the universal joint's cross, kg
PLATFORM = (8.0, 0.30, 0.03)    # mass, radius, thickness
DRIVE_INERTIA = 3.0             # kg per prismatic axis
N_LEGS = 8


def anchors(*, twist: float = TWIST, radii=BASE_RADII, heights=BASE_HEIGHTS,
            pradii=PLATFORM_RADII, pheights=PLATFORM_HEIGHTS):
    """Base anchors (world) and platform anchors (platform frame), each (8, 3), m."""
    base, plat = [], []
    for k in range(N_LEGS):
        a = math.radians(45.0 * k)
        b = a + (twist if k % 2 == 0 else -twist)
        base.append((radii[k % 2] * math.cos(a), radii[k % 2] * math.sin(a), heights[k % 2]))
        plat.append((pradii[k % 2] * math.cos(b), pradii[k % 2] * math.sin(b), pheights[k % 2]))
    return np.array(base), np.array(plat)


def rotation(rpy) -> np.ndarray:
    """R = Rz(rz) Ry(ry) Rx(rx) (the URDF's and Pinocchio's roll-pitch-yaw)."""
    rx, ry, rz = rpy
    cx, sx, cy, sy, cz, sz = (math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry),
                              math.cos(rz), math.sin(rz))
    return np.array([[cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx],
                     [sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx],
                     [-sy, cy * sx, cy * cx]])


def rpy_of(r: np.ndarray) -> tuple[float, float, float]:
    """Roll-pitch-yaw of a rotation matrix (|pitch| < 90 deg)."""
    return (math.atan2(r[2, 1], r[2, 2]), math.asin(-r[2, 0]), math.atan2(r[1, 0], r[0, 0]))


def leg_frame(u: np.ndarray) -> np.ndarray:
    """An orthonormal frame whose z axis is the leg direction u."""
    x = np.cross([0.0, 1.0, 0.0], u)
    x /= np.linalg.norm(x)
    return np.column_stack((x, np.cross(u, x), u))


def actuator_jacobian(base, plat, pose) -> np.ndarray:
    """Leg-length rates per platform twist: rows [u_k, (R a_k) x u_k] (8, 6), per (p', w)."""
    p, r = np.asarray(pose[:3]), rotation(pose[3:])
    rows = []
    for b, a in zip(base, plat):
        ra = r @ a
        d = p + ra - b
        u = d / np.linalg.norm(d)
        rows.append(np.concatenate((u, np.cross(ra, u))))
    return np.array(rows)


def _f(x: float) -> str:
    return repr(round(float(x), 15) + 0.0)


def _inertial(mass: float, diag, com=(0.0, 0.0, 0.0)) -> str:
    return (f'    <inertial>\n      <origin xyz="{_f(com[0])} {_f(com[1])} {_f(com[2])}" '
            'rpy="0 0 0"/>\n'
            f'      <mass value="{_f(mass)}"/>\n'
            f'      <inertia ixx="{_f(diag[0])}" ixy="0" ixz="0" iyy="{_f(diag[1])}" iyz="0" '
            f'izz="{_f(diag[2])}"/>\n    </inertial>\n')


def _cylinder(mass: float, length: float, radius: float):
    side = mass * (3.0 * radius**2 + length**2) / 12.0
    return (side, side, mass * radius**2 / 2.0)


class Urdf:
    """A tiny URDF writer (3-D origins): links and joints in the order added."""

    def __init__(self, name: str):
        self.name = name
        self.parts = ['  <link name="base"/>\n']

    def link(self, name: str, mass: float = 0.0, diag=(0.0, 0.0, 0.0), com=(0.0, 0.0, 0.0)):
        body = _inertial(mass, diag, com) if mass > 0 else ""
        self.parts.append(f'  <link name="{name}">\n{body}  </link>\n' if body
                          else f'  <link name="{name}"/>\n')

    def joint(self, name: str, kind: str, parent: str, child: str, xyz=(0.0, 0.0, 0.0),
              rpy=(0.0, 0.0, 0.0), axis=(0, 0, 1)) -> None:
        limit = ('    <limit lower="-1e3" upper="1e3" effort="1e6" velocity="1e3"/>\n'
                 if kind in ("revolute", "prismatic") else "")
        ax = f'    <axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>\n' if kind != "fixed" else ""
        self.parts.append(
            f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n'
            f'    <origin xyz="{_f(xyz[0])} {_f(xyz[1])} {_f(xyz[2])}" '
            f'rpy="{_f(rpy[0])} {_f(rpy[1])} {_f(rpy[2])}"/>\n{ax}{limit}  </joint>\n')

    def write(self, file: str, comment: str) -> None:
        text = (f'<?xml version="1.0"?>\n<!-- {comment} -->\n<robot name="{self.name}">\n'
                + "".join(self.parts) + "</robot>\n")
        (HERE / file).write_text(text)


def stewart() -> dict:
    """Write stewart8.urdf; return the reference configuration (the leg lengths at home)."""
    base, plat = anchors()
    home = np.array([0.0, 0.0, HOME_Z])
    u = Urdf("stewart8")
    reference: dict[str, float] = {}
    cyl, rod = _cylinder(*CYLINDER), _cylinder(*ROD)
    for k in range(N_LEGS):
        n = k + 1
        d = home + plat[k] - base[k]
        length = float(np.linalg.norm(d))
        frame = leg_frame(d / length)
        u.joint(f"ux{n}", "revolute", "base", f"cross{n}", base[k], rpy_of(frame), (1, 0, 0))
        u.link(f"cross{n}", CROSS, (1e-4, 1e-4, 1e-4))
        u.joint(f"uy{n}", "revolute", f"cross{n}", f"cylinder{n}", axis=(0, 1, 0))
        u.link(f"cylinder{n}", CYLINDER[0], cyl, (0.0, 0.0, CYLINDER[1] / 2))
        u.joint(f"drive{n}", "prismatic", f"cylinder{n}", f"rod{n}", axis=(0, 0, 1))
        u.link(f"rod{n}", ROD[0], rod, (0.0, 0.0, -ROD[1] / 2))
        reference[f"drive{n}"] = length
        if n == 1:
            # the spherical joint of leg 1 as three revolutes, then the platform
            u.joint("sx1", "revolute", "rod1", "ball1a", axis=(1, 0, 0))
            u.link("ball1a")
            u.joint("sy1", "revolute", "ball1a", "ball1b", axis=(0, 1, 0))
            u.link("ball1b")
            u.joint("sz1", "revolute", "ball1b", "anchor1", axis=(0, 0, 1))
            u.link("anchor1")
            # the platform frame (level at home): rotation frame^T, origin -a_1 from the anchor
            u.joint("platform_fixed", "fixed", "anchor1", "platform", frame.T @ (-plat[k]),
                    rpy_of(frame.T))
            mass, radius, thick = PLATFORM
            side = mass * (3.0 * radius**2 + thick**2) / 12.0
            u.link("platform", mass, (side, side, mass * radius**2 / 2.0))
        else:
            u.joint(f"tip{n}_fixed", "fixed", f"rod{n}", f"tip{n}")
            u.link(f"tip{n}")
            u.joint(f"anchor{n}_fixed", "fixed", "platform", f"anchor{n}", plat[k])
            u.link(f"anchor{n}")
    u.write("stewart8.urdf", "An eight-leg Stewart-Gough platform: eight UPS legs with "
            "prismatic drives (drive1..drive8); leg 1 carries the platform, legs 2-8 close at "
            "the anchors. Written by generate_stewart.py.")
    return reference


def table(reference: dict) -> dict:
    """The robot table of stewart8.toml."""
    return {"type": "urdf", "name": "Stewart-Gough 8-UPS", "file": "stewart8.urdf",
            "actuated": [f"drive{k}" for k in range(1, N_LEGS + 1)], "platform": "platform",
            "task": "spatial", "gravity": [0.0, 0.0, -9.81], "drive_inertia": DRIVE_INERTIA,
            "home": [0.0, 0.0, HOME_Z, 0.0, 0.0, 0.0],
            "closures": [{"frames": [f"tip{k}", f"anchor{k}"], "kind": "point"}
                         for k in range(2, N_LEGS + 1)],
            "reference": reference}


def workspace_grid(points: int = 3):
    """Poses of the intended workspace: x, y +-0.1 m, z 0.62..0.78 m, rx, ry, rz +-0.3 rad."""
    lin = np.linspace(-1.0, 1.0, points)
    for x in lin:
        for y in lin:
            for z in lin:
                for rx in lin:
                    for ry in lin:
                        for rz in lin:
                            yield np.array([0.1 * x, 0.1 * y, HOME_Z + 0.08 * z, 0.3 * rx,
                                            0.3 * ry, 0.3 * rz])


def check(points: int = 3) -> None:
    """Print the rank and condition number of J_a (analytic) and B (the robot file) over the
    workspace grid, and J_a of the radial layout (no twist)."""
    import sys

    sys.path.insert(0, str(HERE.parents[1] / "src"))
    from antibacklash.robot import load_robot

    base, plat = anchors()
    radial = anchors(twist=0.0)
    robot = load_robot(HERE / "stewart8.toml")
    conds_j, conds_b, ranks, radial_ranks = [], [], [], []
    for pose in workspace_grid(points):
        s = np.linalg.svd(actuator_jacobian(base, plat, pose), compute_uv=False)
        conds_j.append(s[0] / s[-1])
        _, b = robot.dynamics(pose, np.zeros(6))
        sb = np.linalg.svd(b, compute_uv=False)
        ranks.append(int(np.sum(sb > 1e-9 * sb[0])))
        conds_b.append(sb[0] / sb[-1])
        if not np.any(pose[3:]):  # the radial layout at the level poses
            sr = np.linalg.svd(actuator_jacobian(*radial, pose), compute_uv=False)
            radial_ranks.append(int(np.sum(sr > 1e-9 * sr[0])))
    print(f"{len(ranks)} poses: rank B {min(ranks)}..{max(ranks)}, cond B "
          f"{min(conds_b):.1f}..{max(conds_b):.1f}, cond J_a {min(conds_j):.1f}.."
          f"{max(conds_j):.1f}; radial layout at the {len(radial_ranks)} level poses: rank J_a "
          f"{min(radial_ranks)}..{max(radial_ranks)}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="print rank and condition number of B over the workspace grid")
    args = parser.parse_args()
    ref = stewart()
    head = ("An eight-leg Stewart-Gough platform (m = 6: x, y, z, rx, ry, rz; n = 8 prismatic "
            "drives, forces in N; r = 2):\neight UPS legs, anchors staggered on two radii and "
            "heights (rank 6 over the workspace). Drive inertia:\n3 kg per axis. Units: m, "
            "rad, kg, kg m^2. Written by generate_stewart.py.")
    text = "".join(f"# {line}\n" for line in head.splitlines())
    (HERE / "stewart8.toml").write_text(text + "\n" + tomli_w.dumps(table(ref)))
    if args.check:
        check()
