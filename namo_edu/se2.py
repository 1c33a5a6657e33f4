"""SE(2) helpers: headings, the metric RRT-Connect uses, straight edges between poses.

A pose is ``(x, y, theta)``: cm and rad. Every heading difference in the package goes
through :func:`wrap` (the short way round), every distance between poses through the
weighted metric

    d(a, b) = √(dx² + dy² + (w·dθ)²),

``dθ`` wrapped and ``w`` (cm/rad) the weight on a turn: RRT-Connect takes the robot's
half-length, so a turn counts as the arc its front end travels (paper Sec. IV-A).
:data:`ZONE` is the width of the start and goal zones (Sec. III).
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np
from numpy.typing import NDArray

#: The start and goal zones: the first and last 2 cm of x (Sec. III; design §1).
ZONE = 2.0


@overload
def wrap(a: float) -> float: ...


@overload
def wrap(a: NDArray[np.float64]) -> NDArray[np.float64]: ...


def wrap(a: float | NDArray[np.float64]) -> float | NDArray[np.float64]:
    """Angles wrapped into [−π, π): ``(a + π) mod 2π − π``.

    π itself maps to −π; an angle less than half an ulp of π below −π rounds to π (the
    formula's floating-point edge, kept: plans depend on these exact floats). A number gives
    a float, an array an array of the same shape.

    Parameters
    ----------
    a
        An angle or an array of angles (rad).

    Returns
    -------
    float or numpy.ndarray
        The wrapped angle(s).

    Examples
    --------
    >>> wrap(3 * math.pi / 2) == -math.pi / 2, wrap(math.pi) == -math.pi
    (True, True)
    >>> wrap(np.array([0.5, 2 * math.pi + 0.5])).round(6).tolist()
    [0.5, 0.5]
    """
    if isinstance(a, np.ndarray):
        x = np.asarray(a, dtype=np.float64) + math.pi
        if x.size >= _FAST_WRAP and x.min() >= -_TAU and x.max() < 2 * _TAU:
            # The same floats as ``x % 2π`` on [−2π, 4π), where it is one subtraction or one
            # addition of 2π (the subtraction exact), several times faster on large arrays:
            # the heading differences of a nearest-node search, all in (−2π, 2π).
            x -= (x >= _TAU) * _TAU
            x += (x < 0.0) * _TAU
            x -= math.pi
            return x
        return x % _TAU - math.pi
    return (float(a) + math.pi) % _TAU - math.pi


_TAU = 2 * math.pi
#: Arrays at least this long are wrapped by comparisons (below it, ``%`` costs no more).
_FAST_WRAP = 2048


def difference(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """``b − a`` with the heading's difference wrapped: the straight way from pose a to pose b.

    Parameters
    ----------
    a, b
        Poses ``(x, y, theta)``.

    Returns
    -------
    numpy.ndarray
        ``(dx, dy, dθ)``, ``dθ`` in [−π, π).

    Examples
    --------
    >>> difference(np.array([0.0, 0.0, 3.0]), np.array([1.0, 0.0, -3.0])).round(4).tolist()
    [1.0, 0.0, 0.2832]
    """
    d = b - a
    d[2] = wrap(float(d[2]))
    return d


def norm(d: NDArray[np.float64], w: float) -> float:
    """The length of a pose difference ``(dx, dy, dθ)`` in the metric: √(dx² + dy² + (w·dθ)²).

    Parameters
    ----------
    d
        A difference from :func:`difference` (``dθ`` already wrapped).
    w
        The weight on the heading (cm/rad).

    Returns
    -------
    float

    Examples
    --------
    >>> norm(np.array([3.0, 0.0, 2.0]), 2.0)
    5.0
    """
    return math.sqrt(d[0] ** 2 + d[1] ** 2 + (w * d[2]) ** 2)


def differences(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`difference` row by row: ``b − a`` for ``(N, 3)`` poses, the same floats.

    Parameters
    ----------
    a, b
        ``(N, 3)`` poses.

    Returns
    -------
    numpy.ndarray
        ``(N, 3)`` rows ``(dx, dy, dθ)``, ``dθ`` in [−π, π).

    Examples
    --------
    >>> differences(np.array([[0.0, 0.0, 3.0]]), np.array([[1.0, 0.0, -3.0]])).round(4).tolist()
    [[1.0, 0.0, 0.2832]]
    """
    d = b - a
    d[:, 2] = wrap(d[:, 2])
    return d


def norms(d: NDArray[np.float64], w: float) -> NDArray[np.float64]:
    """:func:`norm` row by row, for ``(N, 3)`` differences: the same floats.

    Parameters
    ----------
    d
        Differences from :func:`differences`.
    w
        The weight on the heading (cm/rad).

    Returns
    -------
    numpy.ndarray
        ``(N,)`` lengths.

    Examples
    --------
    >>> norms(np.array([[3.0, 0.0, 2.0], [0.0, 1.0, 0.0]]), 2.0).tolist()
    [5.0, 1.0]
    """
    return np.asarray(np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + (w * d[:, 2]) ** 2))


def distance(a: NDArray[np.float64], b: NDArray[np.float64], w: float) -> float:
    """The SE(2) distance √(dx² + dy² + (w·dθ)²) between two poses, the turn the short way.

    Parameters
    ----------
    a, b
        Poses ``(x, y, theta)``.
    w
        The weight on the heading (cm/rad).

    Returns
    -------
    float

    Examples
    --------
    >>> distance(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, -3.0]), 1.0) < 0.3
    True
    """
    return norm(difference(a, b), w)


def squared_distances(qs: NDArray[np.float64], q: NDArray[np.float64], w: float) -> NDArray[np.float64]:
    """The squared SE(2) distance from each row of ``qs`` to ``q`` (one numpy pass; for nearest).

    Parameters
    ----------
    qs
        ``(N, 3)`` poses.
    q
        A pose ``(x, y, theta)``; or ``(M, 1, 3)`` poses, for the distances to each of them
        at once (each row the very floats of its own call).
    w
        The weight on the heading (cm/rad).

    Returns
    -------
    numpy.ndarray
        ``(N,)`` values ``dx² + dy² + (w·dθ)²``, or ``(M, N)``; their square roots are the
        distances.

    Examples
    --------
    >>> squared_distances(np.array([[3.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), np.zeros(3), 2.0).tolist()
    [9.0, 4.0]
    >>> two = np.array([[[0.0, 0.0, 0.0]], [[3.0, 4.0, 0.0]]])  # (2, 1, 3): two poses at once
    >>> squared_distances(np.array([[3.0, 0.0, 0.0]]), two, 2.0).tolist()
    [[9.0], [16.0]]
    """
    d = qs - q
    d[..., 2] = wrap(d[..., 2]) * w
    flat = d.reshape(-1, 3)
    return np.asarray(np.einsum("ij,ij->i", flat, flat), dtype=np.float64).reshape(d.shape[:-1])


def interpolate(
    a: NDArray[np.float64], b: NDArray[np.float64], w: float, resolution: float, stride: int = 1,
) -> NDArray[np.float64]:
    """Poses from a to b (both included) at most ``resolution`` apart in the metric.

    The heading turns the short way round.

    Parameters
    ----------
    a, b
        Poses ``(x, y, theta)``.
    w
        The metric's weight on the heading difference (cm/rad).
    resolution
        The largest step in the metric.
    stride
        Keep every ``stride``-th pose only (the first included): the same poses as
        ``interpolate(a, b, w, resolution)[::stride]``, without computing the others.

    Returns
    -------
    numpy.ndarray
        ``(k, 3)`` poses, evenly spaced, headings in [−π, π).

    Examples
    --------
    >>> interpolate(np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), 1.0, 0.25)[:, 0]
    array([0.  , 0.25, 0.5 , 0.75, 1.  ])
    >>> len(interpolate(np.array([0.0, 0.0, 3.0]), np.array([0.0, 0.0, -3.0]), 1.0, 0.1))
    4
    """
    return interpolate_many(a[None, :], b[None, :], w, resolution, stride)[0]


def interpolate_many(
    a: NDArray[np.float64], b: NDArray[np.float64], w: float, resolution: float, stride: int = 1,
) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.intp]]:
    """:func:`interpolate` of many pairs of poses at once, one run of poses after another.

    Parameters
    ----------
    a, b
        ``(K, 3)`` poses: run ``k`` goes from ``a[k]`` to ``b[k]``.
    w
        The metric's weight on the heading difference (cm/rad).
    resolution
        The largest step in the metric.
    stride
        Keep every ``stride``-th pose of each run only (its first included).

    Returns
    -------
    tuple
        The poses of all runs, run after run; the index of each run's first pose; and the
        number of steps of each run (``n``: its ``n + 1`` poses, before ``stride``, are
        ``resolution`` or less apart).

    Examples
    --------
    >>> b = np.array([[1.0, 0.0, 0.0], [0.0, 0.5, 0.0]])
    >>> poses, starts, steps = interpolate_many(np.zeros((2, 3)), b, 1.0, 0.5)
    >>> poses[:, :2].tolist(), starts.tolist(), steps.tolist()
    ([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.5]], [0, 3], [2, 1])
    """
    d = differences(a, b)
    n = np.maximum(np.ceil(norms(d, w) / resolution), 1.0)
    steps = n.astype(np.intp)
    kept = steps // stride + 1
    first = np.cumsum(kept) - kept
    run = np.repeat(np.arange(len(kept)), kept)
    t = ((np.arange(int(kept.sum())) - first[run]) * stride).astype(np.float64) / n[run]
    out = a[run] + t[:, None] * d[run]
    out[:, 2] = wrap(out[:, 2])
    return out, first, steps
