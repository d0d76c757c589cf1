r"""The backlash-free workspace: where a robot can accelerate without any drive crossing zero.

At a pose ``y`` the platform forces a sign-keeping distribution can produce within the drive
limits form a zonotope ``Z = {B u : lo <= u <= hi}`` (:mod:`antibacklash.timing.forces`; paper
eq. (1): ``y'' = B u - f``, so an acceleration ``y''`` needs the platform force
``B u = y'' + f``). A required box of platform accelerations ``|y''_j| <= d_j``
(:func:`required_box`) can be produced with every drive keeping its sign iff the box shifted by
``f``, ``f + D``, lies in ``Z``; a box lies in a convex set iff its ``2^m`` vertices do, so the
test against the facets of ``Z`` is exact. :func:`margin` gives the largest scale ``s`` with
``f + s D`` inside ``Z`` (``s >= 1``: the box fits), the drive that limits it and the sign
pattern used; :func:`margin_map` evaluates it on a grid of poses, compiled for the n-RRR and on
Dask for fine grids of any robot (docs/design.md, section 13; docs/guide/workspace.md).
"""

from __future__ import annotations

from .inclusion import BOUND_NAMES, Margin, all_patterns, margin, pattern_boxes, required_box
from .maps import MarginMap, margin_map, margin_maps

__all__ = ["BOUND_NAMES", "Margin", "MarginMap", "all_patterns", "margin", "margin_map", "margin_maps",
           "pattern_boxes", "required_box"]
