"""Torque distribution and the antibacklash task (docs/design.md, section 4; paper section 2.3).

:func:`complete_orthogonal_decomposition` (paper eq. (11)-(16)) gives the minimum-norm solution
``u1`` and the null-space basis ``N`` of ``B u = b``; :func:`distribute` chooses ``u = u1 + N y2``
so that every drive keeps its required sign with a margin (methods ``"min-norm"``, ``"paper"``,
``"optimal"``, ``"qp"``) and returns an :class:`Allocation`. The drive bounds (requirement
``rl``, limits ``lb``/``ub``, their boxes, the unload rule) are one :class:`DriveBounds`. The rule
itself (the boxes, the interval of ``y2``, the nearest-zero choice, the paper's steps, least
violation) is :mod:`.rule`; :func:`sign_patterns` finds which sign patterns a path allows and
ranks them.
"""

from .bounds import DriveBounds
from .codes import MethodCode
from .decomposition import CompleteOrthogonalDecomposition, complete_orthogonal_decomposition
from .distribution import FEASIBILITY_RTOL, METHODS, Allocation, distribute, violation
from .patterns import SignPattern, best_sign_pattern, feed_forward, sign_patterns
from .rule import boxes

__all__ = [
    "Allocation",
    "CompleteOrthogonalDecomposition",
    "DriveBounds",
    "FEASIBILITY_RTOL",
    "METHODS",
    "MethodCode",
    "SignPattern",
    "best_sign_pattern",
    "boxes",
    "complete_orthogonal_decomposition",
    "distribute",
    "feed_forward",
    "sign_patterns",
    "violation",
]
