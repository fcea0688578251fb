"""From shapely's noded polyline back to pairs of polyline edges through each node.

Notation: ``v`` the polyline's vertices ``(N, 2)``, edge ``e`` from ``v[e]`` to
``v[e + 1]``, ``x`` the nodes ``(m, 2)`` (crossing points of the polyline),
``lambda`` an edge's parameter in [0, 1] at a node.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .points import Array

_CELLS = 16

Index = NDArray[np.intp]


def expand(count: Index) -> tuple[Index, Index]:
    """``(owner, rank)`` for ``count[i]`` items per owner ``i``: ``rank`` 0, 1, ... within."""
    owner = np.repeat(np.arange(len(count)), count)
    return owner, np.arange(len(owner)) - np.repeat(np.cumsum(count) - count, count)


def incident(v: Array, x: Array, eps: float) -> tuple[Index, Index, Array]:
    """``(node, edge, lambda)`` for every polyline edge within ``eps`` of a node ``x``.

    A grid of cells about one edge long: nodes by cell, edges by the cells of
    their box (long edges, over ``_CELLS`` cells, against the nodes of their
    ``x`` range instead).
    """
    a, c = v[:-1], v[1:]
    lo, hi = np.minimum(a, c) - eps, np.maximum(a, c) + eps
    size = float(np.median(np.max(hi - lo, axis=1)))
    origin = np.minimum(lo.min(axis=0), x.min(axis=0))
    span = np.floor((np.maximum(hi.max(axis=0), x.max(axis=0)) - origin) / size).astype(np.intp)
    c0, c1 = ((q - origin) // size for q in (lo, hi))
    c0, c1 = c0.astype(np.intp), c1.astype(np.intp)
    cells = (c1[:, 0] - c0[:, 0] + 1) * (c1[:, 1] - c0[:, 1] + 1)
    key = ((x - origin) // size).astype(np.intp) @ np.array([span[1] + 1, 1])
    order = np.argsort(key)
    keys = key[order]
    small = np.flatnonzero(cells <= _CELLS)
    edge, rank = expand(cells[small])
    ny = c1[small, 1] - c0[small, 1] + 1
    e = small[edge]
    want = (c0[e, 0] + rank // ny[edge]) * (span[1] + 1) + c0[e, 1] + rank % ny[edge]
    first, last = np.searchsorted(keys, want, "left"), np.searchsorted(keys, want, "right")
    hit, r = expand(last - first)
    edges, nodes = [e[hit]], [order[first[hit] + r]]
    xs, xorder = np.sort(x[:, 0]), np.argsort(x[:, 0])
    big = np.flatnonzero(cells > _CELLS)
    first = np.searchsorted(xs, lo[big, 0], "left")
    hit, r = expand(np.searchsorted(xs, hi[big, 0], "right") - first)
    edges.append(big[hit])
    nodes.append(xorder[first[hit] + r])
    edge, node = np.concatenate(edges), np.concatenate(nodes)
    d, w = c[edge] - a[edge], x[node] - a[edge]
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = np.clip(np.einsum("qd,qd->q", w, d) / np.einsum("qd,qd->q", d, d), 0.0, 1.0)
    gap = w - lam[:, None] * d
    near = np.hypot(gap[:, 0], gap[:, 1]) <= eps
    return node[near], edge[near], lam[near]


def pairs(node: Index, edge: Index) -> tuple[Index, Index]:
    """All pairs ``(r, q)`` ``r < q`` of incidences at the same node."""
    order = np.lexsort((edge, node))
    node = node[order]
    count = np.searchsorted(node, node, "right") - np.arange(len(node)) - 1
    first, rank = expand(count)
    return order[first], order[first + 1 + rank]
