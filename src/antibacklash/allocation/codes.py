"""The codes of the distribution methods that have a compiled path (docs/design.md, section 4).

One :class:`MethodCode` for every compiled kernel: :func:`._fast.solve` takes ``MIN_NORM``,
``PAPER``, ``PAPER_LITERAL`` and ``OPTIMAL``, :func:`.continuity.solve_3x4` ``RATE_QP`` and
``BARRIER``. The kernels receive plain ints (``int(code)``): Numba types an ``IntEnum`` member
as its own type, which costs a compilation per kernel and tens of microseconds per call.

The compiled kernels freeze these values when they are compiled, and Numba's cache does not
notice a change in this module: never renumber a code (add new ones at the end).
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["MethodCode"]


class MethodCode(IntEnum):
    """Code of a distribution method in the compiled kernels (``METHODS[name][0]``)."""

    #: ``u = u1`` (:func:`._fast.solve`).
    MIN_NORM = 0
    #: The paper's Steps 1-5, repaired Step 5 (:func:`.rule.paper_steps`).
    PAPER = 1
    #: The minimum-norm ``u`` in the boxes, else the least violation.
    OPTIMAL = 2
    #: The paper's Steps 1-5 as written.
    PAPER_LITERAL = 3
    #: ``min ||u||^2 + w ||u - u_prev||^2`` over the boxes (:mod:`.continuity`).
    RATE_QP = 4
    #: The log barrier inside the boxes (:mod:`.continuity`).
    BARRIER = 5
