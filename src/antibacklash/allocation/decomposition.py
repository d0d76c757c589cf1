"""Complete orthogonal decomposition of a (possibly rank-deficient) matrix.

Implements paper eq. (11)-(16) (Lawson & Hanson, Theorems I and II): QR with column pivoting,
an orthogonal transform from the right that compresses the trapezoid ``[R11 R12]`` to a square
triangle ``W``, and from it the minimum-norm (least-squares) solution of ``A x = b``, an
orthonormal basis of the null space of ``A`` and the residual ``||c2||`` of an inconsistent
right-hand side. LAPACK (``geqp3``, ``geqrf``, ``orgqr``, ``trtrs``) called as
:func:`scipy.linalg.qr` and :func:`scipy.linalg.solve_triangular` call it, without their
argument checks (a control step decomposes a small matrix every sample; the input is checked
once here).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from ..errors import ArgumentError

__all__ = ["CompleteOrthogonalDecomposition", "complete_orthogonal_decomposition"]


@dataclass(frozen=True)
class CompleteOrthogonalDecomposition:
    r"""The factors of ``Q A P = [R11 R12; 0 R22]`` and ``[R11 R12] K = [W 0]``.

    Use :func:`complete_orthogonal_decomposition` to build one.

    Attributes
    ----------
    Q : ndarray, shape (m, m)
        Orthogonal matrix of eq. (11)-(12): ``Q A P = R`` and ``Q b = c``.
    R : ndarray, shape (m, n)
        Upper trapezoidal factor of the pivoted QR, eq. (11). Its rows ``k:`` (the block ``R22``)
        are below the rank tolerance and are treated as zero.
    perm : ndarray of int, shape (n,)
        Column permutation: ``A P == A[:, perm]``.
    K : ndarray, shape (n, n)
        Orthogonal matrix of eq. (13): ``[R11 R12] K = [W 0]``.
    W : ndarray, shape (k, k)
        Nonsingular lower triangular matrix of eq. (13)-(14).
    rank : int
        Numerical rank ``k``: the number of diagonal entries of ``R`` above ``tol``.
    tol : float
        Absolute tolerance on ``|R_jj|`` used to determine the rank.
    """

    Q: np.ndarray
    R: np.ndarray
    perm: np.ndarray
    K: np.ndarray
    W: np.ndarray
    rank: int
    tol: float

    @property
    def shape(self) -> tuple[int, int]:
        """Shape ``(m, n)`` of the decomposed matrix."""
        return self.R.shape

    @property
    def P(self) -> np.ndarray:
        """Permutation matrix of eq. (11) (``n x n``), ``A P = A[:, perm]``."""
        n = self.R.shape[1]
        return np.eye(n)[:, self.perm]

    @property
    def N(self) -> np.ndarray:
        r"""Orthonormal null-space basis ``N = P K_sub2`` (``n x (n - k)``), eq. (18)-(19).

        ``A N = Q^T [0; R22 K_2]`` is zero up to the rank tolerance; ``N^T N = I``. For one
        redundant column of a full-row-rank matrix (``k = m = n - 1``) the sign is fixed so that
        ``det([A; N^T]) > 0``, the orientation of the cofactor (generalised cross product) vector.
        """
        n = self.R.shape[1]
        k = self.rank
        out = np.empty((n, n - k))
        out[self.perm] = self.K[:, k:]
        return out

    @property
    def pinv(self) -> np.ndarray:
        r"""Pseudo-inverse ``A^+ = P K_1 W^{-1} Q_1`` (``n x m``), the map ``b -> u1``.

        ``Q_1`` are the first ``k`` rows of ``Q`` and ``K_1`` the first ``k`` columns of ``K``.
        """
        m, n = self.R.shape
        k = self.rank
        out = np.zeros((n, m))
        if k:
            Winv_Q1 = _solve_lower(self.W, self.Q[:k])
            out[self.perm] = self.K[:, :k] @ Winv_Q1
        return out

    def solve(self, b) -> tuple[np.ndarray, float]:
        r"""Minimum-norm least-squares solution of ``A x = b`` and its residual.

        Eq. (12): ``c = Q b = [c1; c2]``; eq. (14): ``W y1 = c1``; eq. (15) with ``y2 = 0``:
        ``u1 = P K [y1; 0]``; eq. (16): ``||b - A u1|| = ||c2||`` (``R22`` taken as zero).
        Every ``u1 + N y2`` has the same residual.

        Parameters
        ----------
        b : array_like, shape (m,)
            Right-hand side.

        Returns
        -------
        u1 : ndarray, shape (n,)
            The solution of minimum Euclidean norm among the least-squares solutions.
        residual : float
            ``||c2||``, zero (up to rounding) when ``b`` lies in the range of ``A``.
        """
        m, n = self.R.shape
        b = np.asarray(b, dtype=float)
        if b.shape != (m,):
            raise ArgumentError(f"b: expected shape ({m},), got {b.shape}")
        k = self.rank
        c = self.Q @ b
        u1 = np.zeros(n)
        if k:
            y1 = _solve_lower(self.W, c[:k])
            u1[self.perm] = self.K[:, :k] @ y1
        residual = float(np.linalg.norm(c[k:]))
        return u1, residual


_LWORK: dict = {}  # the optimal workspace per routine and shape (LAPACK's answer to a query)


def _lapack(f, name: str, *args, **kwargs):
    """A LAPACK routine with its optimal workspace (queried once per shape), as SciPy's
    ``safecall``."""
    key = (name, *(np.shape(a) for a in args))
    lwork = _LWORK.get(key)
    if lwork is None:
        kwargs["lwork"] = -1
        lwork = _LWORK[key] = int(f(*args, **kwargs)[-2][0].real)
    kwargs["lwork"] = lwork
    ret = f(*args, **kwargs)
    if ret[-1] < 0:
        raise ValueError(f"illegal value in argument {-ret[-1]} of LAPACK {name}")
    return ret[:-2]


def _qr(a: np.ndarray, pivoting: bool = False):
    """``(Q, R, perm)``: :func:`scipy.linalg.qr` (full mode) of a finite float64 matrix with
    the same LAPACK calls (``geqp3`` or ``geqrf``, then ``orgqr``); ``perm`` None without
    pivoting."""
    m, n = a.shape
    if pivoting:
        qr, jpvt, tau = _lapack(lapack.dgeqp3, "geqp3", a)
        jpvt -= 1
    else:
        qr, tau = _lapack(lapack.dgeqrf, "geqrf", a)
        jpvt = None
    r = qr.copy()
    for i in range(1, m):  # np.triu, without its mask
        r[i, :min(i, n)] = 0.0
    if m < n:
        q, = _lapack(lapack.dorgqr, "orgqr", qr[:, :m], tau, overwrite_a=1)
    else:
        qqr = np.empty((m, m))
        qqr[:, :n] = qr
        q, = _lapack(lapack.dorgqr, "orgqr", qqr, tau, overwrite_a=1)
    return q, r, jpvt


def _solve_lower(w: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``w^-1 b`` for a lower triangular ``w``: :func:`scipy.linalg.solve_triangular`'s LAPACK
    ``trtrs`` call (a C-ordered ``w`` passed transposed)."""
    b = np.array(b, dtype=float)
    if w.flags.f_contiguous:
        x, info = lapack.dtrtrs(w, b, overwrite_b=1, lower=1, trans=0)
    else:
        x, info = lapack.dtrtrs(w.T, b, overwrite_b=1, lower=0, trans=1)
    if info > 0:
        raise np.linalg.LinAlgError(f"singular matrix: resolution failed at diagonal {info - 1}")
    return x


def complete_orthogonal_decomposition(A, tol: float | None = None
                                      ) -> CompleteOrthogonalDecomposition:
    r"""Complete orthogonal decomposition of ``A`` (paper eq. (11)-(16)).

    Steps, for an ``m x n`` matrix ``A``:

    1. QR with column pivoting (LAPACK ``geqp3``), eq. (11):
       ``Q A P = R = [R11 R12; 0 R22]``, ``R11`` of size ``k x k``, where the rank ``k`` is the
       number of diagonal entries with ``|R_jj| > tol``; ``R22`` is dropped.
    2. An orthogonal transform from the right, eq. (13): ``[R11 R12] K = [W 0]`` with ``W``
       ``k x k`` lower triangular. It is computed from the QR factorisation
       ``[R11 R12]^T = K [T; 0]``, so ``W = T^T``.
    3. Then all least-squares solutions of ``A x = b`` are ``x = P K [y1; y2]`` (eq. (15)) with
       ``W y1 = c1`` (eq. (14)), ``Q b = [c1; c2]`` (eq. (12)) and ``y2`` arbitrary; the
       residual is ``||c2||`` (eq. (16)). ``y2 = 0`` gives the minimum-norm solution ``u1``, the
       last ``n - k`` columns of ``P K`` span the null space (the basis ``N``).

    Parameters
    ----------
    A : array_like, shape (m, n)
        Finite matrix (``B`` of ``B u = b``).
    tol : float, optional
        Absolute rank tolerance on ``|R_jj|``. Default ``max(m, n) * eps * |R_11|``, as in
        LAPACK ``gelsy`` and :func:`numpy.linalg.matrix_rank`.

    Returns
    -------
    CompleteOrthogonalDecomposition
        With ``rank``, ``solve(b) -> (u1, residual)``, ``pinv`` and ``N``.

    Raises
    ------
    ValueError
        If ``A`` is not a finite two-dimensional array, or ``tol`` is negative or not finite.
    """
    A = np.asarray(A, dtype=float)
    if A.ndim != 2 or A.shape[0] < 1 or A.shape[1] < 1:
        raise ArgumentError(f"A: expected a non-empty 2-D array, got shape {A.shape}")
    if not np.isfinite(A).all():
        raise ArgumentError("A: contains NaN or infinite entries")
    m, n = A.shape
    H, R, perm = _qr(A, pivoting=True)  # A[:, perm] = H R, so Q = H^T
    Q = H.T
    diag = np.abs(np.diag(R))
    if tol is None:
        tol = max(m, n) * np.finfo(float).eps * (float(diag[0]) if diag.size else 0.0)
    else:
        tol = float(tol)
        if not np.isfinite(tol) or tol < 0.0:
            raise ArgumentError(f"tol: expected a finite number >= 0, got {tol!r}")
    k = int(np.count_nonzero(diag > tol))
    # With pivoting |R_jj| is non-increasing, so the leading k entries are the large ones.
    if k:
        Z, T = _qr(R[:k].T)[:2]  # [R11 R12]^T = Z T, T upper triangular (n x k)
        K = Z
        W = np.ascontiguousarray(T[:k].T)
    else:
        K = np.eye(n)
        W = np.zeros((0, 0))
    if k == m and n - k == 1:
        # Orient the single null vector like the cofactor vector: det([A; N^T]) > 0.
        nvec = np.empty(n)
        nvec[perm] = K[:, k]
        if np.linalg.det(np.vstack([A, nvec])) < 0.0:
            K = K.copy()
            K[:, k] = -K[:, k]
    return CompleteOrthogonalDecomposition(Q=Q, R=R, perm=np.asarray(perm), K=K, W=W, rank=k,
                                           tol=float(tol))
