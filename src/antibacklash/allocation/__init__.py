"""Torque distribution and the antibacklash task (DESIGN.md section 4, paper section 2.3).

:func:`complete_orthogonal_decomposition` (paper eq. (11)-(16)) gives the minimum-norm solution
``u1`` and the null-space basis ``N`` of ``B u = b``; :func:`distribute` chooses ``u = u1 + N y2``
so that every drive keeps its required sign with a margin (methods ``"min-norm"``, ``"paper"``,
``"optimal"``, ``"qp"``) and returns an :class:`Allocation`.
"""

from .decomposition import CompleteOrthogonalDecomposition, complete_orthogonal_decomposition
from .distribution import FEASIBILITY_RTOL, METHODS, Allocation, distribute, violation

__all__ = [
    "Allocation",
    "CompleteOrthogonalDecomposition",
    "FEASIBILITY_RTOL",
    "METHODS",
    "complete_orthogonal_decomposition",
    "distribute",
    "violation",
]
