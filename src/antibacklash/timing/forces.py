r"""The platform forces a sign-keeping distribution can produce: a zonotope (docs/design.md, 12).

With every drive in its box ``lo_i <= u_i <= hi_i`` (the sign requirement ``rl`` and the limits
``lb``, ``ub`` together, the boxes of :class:`antibacklash.allocation.DriveBounds`), the forces
``b = B u`` form the image of the box under ``B`` (m x n; 3 x n for the planar task): the zonotope

.. math:: Z = \{ c + \sum_i g_i t_i : |t_i| \le 1 \},\qquad c = B (lo + hi) / 2,\quad
          g_i = B_i (hi_i - lo_i) / 2 .

In three dimensions every facet of a zonotope is spanned by a pair of generators: for each pair
``(i, j)`` with ``n = g_i x g_j != 0`` the two facets ``+-n . b <= +-n . c + sum_k |n . g_k|``.
Pairs of parallel generators (or a drive with a point box) span no facet and are left out;
parallel normals are merged. The result is the exact H-representation ``F b <= h`` of ``Z``.
If the generators span only a plane (rank 2: a drive box is a point, or columns are
parallel), ``Z`` is a flat zonogon: the plane as two inequalities and the normals of its edges
in the plane (``n_0 x g_i``); a line or a point (rank < 2) is written by its equalities and its
extent.
"""

from __future__ import annotations

import numpy as np

from ..allocation import DriveBounds
from ..errors import ArgumentError

#: Normals shorter than this (relative to the product of the generators' norms) are parallel.
PARALLEL_RTOL = 1e-12


def drive_boxes(n, rl=None, lb=None, ub=None, reserve: float = 0.0) -> tuple[np.ndarray,
                                                                              np.ndarray]:
    """The finite box of each drive (N m): sign requirement and limits, shrunk by ``reserve``.

    ``reserve`` (a fraction in [0, 1)) moves both ends of every box toward its centre by
    ``reserve`` times half its width: headroom for the feedback of a controller. Raises
    :class:`~antibacklash.errors.BoundsError` (an ``ArgumentError``) for an infinite or empty
    box (naming the drive, from 1; :meth:`~antibacklash.allocation.DriveBounds.check_boxes`).

    Parameters
    ----------
    n : int or DriveBounds
        Number of drives (with ``rl``, ``lb``, ``ub``), or the drive bounds themselves
        (``drive_boxes(bounds, reserve=0.05)``).
    rl : array_like, optional
        N m.
    lb, ub : float or array_like, optional
        Torque limits, N m.
    reserve : float
        Fraction of each box kept free.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``lo``, ``hi``, N m.
    """
    if not 0.0 <= reserve < 1.0:
        raise ArgumentError(f"reserve: expected a fraction in [0, 1), got {reserve!r}")
    bounds = (DriveBounds.of(n, lb, ub) if isinstance(n, DriveBounds) and rl is None
              else DriveBounds.of(rl, lb, ub, n))
    bounds.check_boxes(finite=True)
    lo, hi = bounds.boxes
    half = 0.5 * (hi - lo)
    return lo + reserve * half, hi - reserve * half


def zonotope(B: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(F, h)`` with ``{B u : lo <= u <= hi} = {b : F b <= h}`` for an m x n ``B``.

    For m = 3 the facets of the module text (pairs of generators); for any other m (2 to 6)
    those of :func:`_zonotope_any`: every facet normal is orthogonal to m - 1 generators.

    Parameters
    ----------
    B : numpy.ndarray, shape (m, n)
    lo, hi : numpy.ndarray, shape (n,)
        The drive box, N m.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``F`` and ``h``.
    """
    B = np.asarray(B, dtype=float)
    c = B @ (0.5 * (lo + hi))
    G = B * (0.5 * (hi - lo))          # generators as columns, (m, n)
    if G.shape[0] != 3:
        return _zonotope_any(G, c)
    n = G.shape[1]
    scale = np.linalg.norm(G, axis=0)
    u, sv, _ = np.linalg.svd(G)
    rank = int(np.sum(sv > PARALLEL_RTOL * max(1.0, float(sv.max(initial=0.0)))))
    if rank < 2:  # the generators span a line or a point: its equalities and its extent
        return _degenerate(G, c)
    normals = []
    if rank == 3:
        for i in range(n):
            for j in range(i + 1, n):
                v = np.cross(G[:, i], G[:, j])
                size = float(np.linalg.norm(v))
                if size > PARALLEL_RTOL * scale[i] * scale[j] and size > 0.0:
                    normals.append(v / size)
    else:  # a flat zonotope in the plane normal to n0: the plane, and its edges' normals in it
        n0 = u[:, 2]
        normals.append(n0)
        for i in range(n):
            v = np.cross(n0, G[:, i])
            size = float(np.linalg.norm(v))
            if size > PARALLEL_RTOL * scale[i] and size > 0.0:
                normals.append(v / size)
    N = np.array(normals)
    # merge parallel normals (several pairs spanning the same facet plane)
    keep: list[int] = []
    for k in range(len(N)):
        if all(abs(abs(float(N[k] @ N[m])) - 1.0) > 1e-12 for m in keep):
            keep.append(k)
    N = N[keep]
    F = np.vstack((N, -N))
    h = F @ c + np.abs(F @ G).sum(axis=1)
    return F, h


def _degenerate(G: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    u, s, _ = np.linalg.svd(G)
    rank = int(np.sum(s > PARALLEL_RTOL * max(1.0, float(s.max(initial=0.0)))))
    rows, rhs = [], []
    for k in range(rank, G.shape[0]):  # directions the zonotope does not extend in: equalities
        rows += [u[:, k], -u[:, k]]
        rhs += [float(u[:, k] @ c), -float(u[:, k] @ c)]
    for k in range(rank):     # and its extent along the others
        d = u[:, k]
        half = float(np.abs(d @ G).sum())
        rows += [d, -d]
        rhs += [float(d @ c) + half, -float(d @ c) + half]
    return np.array(rows), np.array(rhs)


def _zonotope_any(G: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(F, h)`` of the zonotope ``c + G [-1, 1]^n`` in m dimensions (any m >= 1).

    In the span of the generators (rank k, orthonormal basis U from the SVD) every facet of
    the zonotope is spanned by k - 1 generators: for each (k - 1)-subset of the columns of
    ``U^T G`` whose normal (the generalised cross product, cofactors of the k x (k - 1)
    matrix) is not zero, the two facets ``+-n . b <= +-n . c + sum_i |n . g_i|``; parallel
    normals merged. The directions outside the span are equalities (two inequalities each).
    """
    import itertools

    m, n = G.shape
    u, sv, _ = np.linalg.svd(G)
    k = int(np.sum(sv > PARALLEL_RTOL * max(1.0, float(sv.max(initial=0.0)))))
    if k < 2:
        return _degenerate(G, c)
    basis = u[:, :k]
    Gr = basis.T @ G                                   # generators in the span, (k, n)
    scale = np.linalg.norm(Gr, axis=0)
    normals = []
    for subset in itertools.combinations(range(n), k - 1):
        A = Gr[:, subset]
        v = np.array([(-1) ** j * np.linalg.det(np.delete(A, j, axis=0)) for j in range(k)])
        size = float(np.linalg.norm(v))
        if size > PARALLEL_RTOL * float(np.prod(scale[list(subset)])) and size > 0.0:
            normals.append(basis @ (v / size))
    N = np.array(normals).reshape(-1, m)
    keep: list[int] = []
    for i in range(len(N)):
        if all(abs(abs(float(N[i] @ N[j])) - 1.0) > 1e-12 for j in keep):
            keep.append(i)
    N = N[keep]
    rows = [N, -N]
    for j in range(k, m):  # directions the zonotope does not extend in
        rows += [u[:, j][None], -u[:, j][None]]
    F = np.vstack(rows)
    h = F @ c + np.abs(F @ G).sum(axis=1)
    return F, h


def feasible_forces(robot, pose, rl, lb=None, ub=None, *, reserve: float = 0.0):
    """``(F, g)``: the exact H-representation ``F b <= g`` of the platform forces ``b = B u``
    (``y'' + f``, the right-hand side of paper eq. (1)) that some distribution with every drive
    in its box can produce at ``pose``.

    Parameters
    ----------
    robot : ParallelRobot
        Any robot of the interface (m task coordinates, n >= m drives).
    pose : (m,)
        Platform pose (m, rad).
    rl : (n,) or DriveBounds
        Sign requirement ``rl_i = s_i r_i`` (N m); zeros for none. Or the drive bounds
        (then without ``lb``, ``ub``).
    lb, ub : float or (n,)
        Finite torque limits (N m).
    reserve : float
        Fraction of each box kept free for feedback (see :func:`drive_boxes`).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``F`` and ``g``.
    """
    _, B = robot.dynamics(pose, np.zeros(robot.m))
    lo, hi = drive_boxes(DriveBounds.of(rl, lb, ub, robot.n), reserve=reserve)
    return zonotope(B, lo, hi)
