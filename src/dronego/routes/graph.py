"""The land graph a planned route flies on (docs/model.md section 9), on which the reach of a
base over land (:mod:`dronego.routes.reach`) is measured too.

Nodes are the land cells of a window around the base; edges are the 8-neighbour moves between
land cells, weighted by the 3-D step length of docs/model.md section 6 (metres): the horizontal
step (one cell, or one cell times sqrt(2) on a diagonal) and the elevation change, at constant
height above ground. Sea cells are not nodes, so no shortest path crosses the sea.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import scipy.sparse as sp
from numba import njit, prange
from scipy.sparse.csgraph import dijkstra

from dronego.data.field import Field
from dronego.errors import InputDataError

#: The four offsets (row, column) whose edges, taken both ways, are the 8-neighbour moves.
_HALF_MOVES = ((0, 1), (1, -1), (1, 0), (1, 1))


@dataclass
class LandGraph:
    """The land cells of a window around the base as a graph.

    ``cells``: flat field index (row * width + col) of each node; ``window``: the window's
    first row and column and its size; ``window_nodes``: the node of each window cell (-1 off
    the graph); ``graph``: CSR matrix of step lengths (m); ``base``: the base's node;
    ``from_base``: over-land shortest-path distance (m) from the base to every node (inf
    where unreachable); ``importance`` and ``elevation`` (m): the field's, per node;
    ``entry_m``: each node's cheapest entering step (m), the shortest edge into it.
    """

    cells: np.ndarray
    window: tuple[int, int, int, int]  # row0, col0, rows, cols
    field_width: int
    graph: sp.csr_matrix
    base: int
    from_base: np.ndarray
    importance: np.ndarray
    entry_m: np.ndarray
    window_nodes: np.ndarray  # (rows, cols) node index of each window cell, -1 off the graph
    elevation: np.ndarray  # elevation (m) of each node


def land_graph(field: Field, origin: tuple[int, int], budget_m: float) -> LandGraph:
    """The land graph within reach of ``origin`` (row, col) for routes of at most ``budget_m``
    metres: the window of cells within budget / 2 horizontally (no route goes farther) and
    the over-land distances from the base."""
    row, col = origin
    height, width = field.land.shape
    if not (0 <= row < height and 0 <= col < width) or field.land[row, col] != 1:
        raise InputDataError(f"the base at row {row}, column {col} is not on a land cell")
    radius = math.ceil(budget_m / 2 / field.grid.cell_size) + 1
    r0, r1 = max(0, row - radius), min(height, row + radius + 1)
    c0, c1 = max(0, col - radius), min(width, col + radius + 1)
    land = field.land[r0:r1, c0:c1] == 1
    elevation = field.elevation[r0:r1, c0:c1].astype(np.float64)
    rows, cols = land.shape
    window_nodes = np.full(land.shape, -1, dtype=np.int64)
    window_nodes[land] = np.arange(int(land.sum()))
    cell = float(field.grid.cell_size)
    heads, tails, lengths = [], [], []
    for dr, dc in _HALF_MOVES:
        ra, rb = slice(0, rows - dr), slice(dr, rows)
        ca, cb = (
            (slice(0, cols - dc), slice(dc, cols))
            if dc >= 0
            else (slice(-dc, cols), slice(0, cols + dc))
        )
        a, b = window_nodes[ra, ca], window_nodes[rb, cb]
        both = (a >= 0) & (b >= 0)
        dz = (elevation[rb, cb] - elevation[ra, ca])[both]
        step = np.sqrt((cell * math.hypot(dr, dc)) ** 2 + dz**2)
        heads += [a[both], b[both]]
        tails += [b[both], a[both]]
        lengths += [step, step]
    n = int(land.sum())
    graph = sp.csr_matrix(
        (np.concatenate(lengths), (np.concatenate(heads), np.concatenate(tails))), shape=(n, n)
    )
    base = int(window_nodes[row - r0, col - c0])
    from_base = dijkstra(graph, indices=base)
    flat = ((np.nonzero(land)[0] + r0) * width + np.nonzero(land)[1] + c0).astype(np.int64)
    entry = np.full(n, np.inf)
    np.minimum.at(entry, graph.indices, graph.data)
    return LandGraph(
        cells=flat,
        window=(r0, c0, rows, cols),
        field_width=width,
        graph=graph,
        base=base,
        from_base=from_base,
        importance=field.importance[r0:r1, c0:c1][land].astype(np.float64),
        entry_m=entry,
        window_nodes=window_nodes,
        elevation=elevation[land],
    )


@njit(cache=True)
def _heap_push(heap_d, heap_n, size, d, n):
    i = size
    heap_d[i] = d
    heap_n[i] = n
    while i > 0:
        parent = (i - 1) // 2
        if heap_d[parent] <= heap_d[i]:
            break
        heap_d[i], heap_d[parent] = heap_d[parent], heap_d[i]
        heap_n[i], heap_n[parent] = heap_n[parent], heap_n[i]
        i = parent
    return size + 1


@njit(cache=True)
def _heap_pop(heap_d, heap_n, size):
    d, n = heap_d[0], heap_n[0]
    size -= 1
    heap_d[0], heap_n[0] = heap_d[size], heap_n[size]
    i = 0
    while True:
        left, right, smallest = 2 * i + 1, 2 * i + 2, i
        if left < size and heap_d[left] < heap_d[smallest]:
            smallest = left
        if right < size and heap_d[right] < heap_d[smallest]:
            smallest = right
        if smallest == i:
            break
        heap_d[i], heap_d[smallest] = heap_d[smallest], heap_d[i]
        heap_n[i], heap_n[smallest] = heap_n[smallest], heap_n[i]
        i = smallest
    return d, n, size


@njit(cache=True)
def _settle(indptr, indices, weights, src, target_index, limit, max_hits, work, hit, hit_d):
    """Dijkstra from node ``src`` over the CSR graph, up to ``limit`` metres and until
    ``max_hits`` targets (``target_index[node]`` >= 0) are settled: writes their target
    indices and distances, nearest first, into ``hit`` and ``hit_d`` and returns their
    number. ``work`` = (dist, done, touched, heap_d, heap_n, pred) is reset before returning,
    except ``pred``: the node each settled node was reached from."""
    dist, done, touched, heap_d, heap_n, pred = work
    dist[src] = 0.0
    touched[0] = src
    n_touched = 1
    size = _heap_push(heap_d, heap_n, 0, 0.0, src)
    hits = 0
    while size > 0 and hits < max_hits:
        d, u, size = _heap_pop(heap_d, heap_n, size)
        if done[u]:
            continue
        done[u] = True
        if target_index[u] >= 0:
            hit[hits] = target_index[u]
            hit_d[hits] = d
            hits += 1
        for e in range(indptr[u], indptr[u + 1]):
            v = indices[e]
            nd = d + weights[e]
            if nd < dist[v] and nd <= limit:
                if dist[v] == np.inf:
                    touched[n_touched] = v
                    n_touched += 1
                dist[v] = nd
                pred[v] = u
                size = _heap_push(heap_d, heap_n, size, nd, v)
    for i in range(n_touched):
        dist[touched[i]] = np.inf
        done[touched[i]] = False
    return hits


@njit(cache=True)
def _search_work(n_nodes, n_edges):
    return (
        np.full(n_nodes, np.inf),
        np.zeros(n_nodes, dtype=np.bool_),
        np.empty(n_nodes, dtype=np.int64),
        np.empty(n_edges + 1),
        np.empty(n_edges + 1, dtype=np.int64),
        np.full(n_nodes, -1, dtype=np.int64),
    )


@njit(cache=True, parallel=True)
def _bounded_distances(indptr, indices, weights, sources, target_index, n_targets, limit, n_chunks):
    """Dijkstra from each source, stopped at ``limit`` metres; distances to the targets
    (``target_index[node]`` >= 0), inf beyond the limit."""
    n_sources = sources.shape[0]
    out = np.full((n_sources, n_targets), np.inf)
    for chunk in prange(n_chunks):
        work = _search_work(indptr.shape[0] - 1, indices.shape[0])
        hit = np.empty(n_targets, dtype=np.int64)
        hit_d = np.empty(n_targets)
        for s in range(chunk, n_sources, n_chunks):
            hits = _settle(
                indptr,
                indices,
                weights,
                sources[s],
                target_index,
                limit,
                n_targets,
                work,
                hit,
                hit_d,
            )
            for i in range(hits):
                out[s, hit[i]] = hit_d[i]
    return out


def bounded_distances(graph: LandGraph, nodes: np.ndarray, limit_m: float) -> np.ndarray:
    """Over-land shortest-path distances (m) between ``nodes`` (graph node indices), exact up
    to ``limit_m`` and inf beyond it: a (len(nodes), len(nodes)) array."""
    nodes = np.asarray(nodes, dtype=np.int64)
    target = np.full(graph.graph.shape[0], -1, dtype=np.int64)
    target[nodes] = np.arange(len(nodes))
    return _bounded_distances(
        *_csr_arrays(graph.graph),
        nodes,
        target,
        len(nodes),
        float(limit_m),
        max(1, numba.get_num_threads()),
    )


@njit(cache=True)
def _leg_paths(indptr, indices, weights, sources, targets, limits):
    """Dijkstra from each source until its target is settled (or ``limits`` metres): the
    paths (nodes, source first), concatenated, their offsets and lengths (inf: no path)."""
    n_nodes = indptr.shape[0] - 1
    work = _search_work(n_nodes, indices.shape[0])
    pred = work[5]
    target_index = np.full(n_nodes, -1, dtype=np.int64)
    hit = np.empty(1, dtype=np.int64)
    hit_d = np.empty(1)
    n_legs = sources.shape[0]
    lengths = np.full(n_legs, np.inf)
    offsets = np.zeros(n_legs + 1, dtype=np.int64)
    out = np.empty(max(16, 4 * n_legs), dtype=np.int64)
    back = np.empty(n_nodes, dtype=np.int64)
    used = 0
    for leg in range(n_legs):
        src, dst = sources[leg], targets[leg]
        target_index[dst] = 0
        found = _settle(
            indptr, indices, weights, src, target_index, limits[leg], 1, work, hit, hit_d
        )
        target_index[dst] = -1
        steps = 0
        if found:
            lengths[leg] = hit_d[0]
            # every node on the way was reached by this search, so its predecessor is this
            # search's (the search resets distances, not predecessors)
            node = dst
            while node != src:
                back[steps] = node
                steps += 1
                node = pred[node]
            back[steps] = src
            steps += 1
        if used + steps > out.shape[0]:
            grown = np.empty(2 * (used + steps), dtype=np.int64)
            grown[:used] = out[:used]
            out = grown
        for k in range(steps):
            out[used + k] = back[steps - 1 - k]
        used += steps
        offsets[leg + 1] = used
    return out[:used], offsets, lengths


def shortest_paths(
    graph: LandGraph, sources: np.ndarray, targets: np.ndarray, limits_m: np.ndarray
) -> tuple[list[np.ndarray], np.ndarray]:
    """Over-land shortest paths from each of ``sources`` to the target of the same position
    (graph nodes): each path's nodes (both ends included) and the lengths (m). ``limits_m``
    (per leg) must be at least the leg's length (e.g. the length of any path between its
    ends); they keep the searches small. One search's work arrays serve every leg, so many
    short legs cost little; a leg with no path within its limit raises
    :class:`InputDataError`."""
    sources = np.asarray(sources, dtype=np.int64)
    targets = np.asarray(targets, dtype=np.int64)
    limits = np.broadcast_to(np.asarray(limits_m, dtype=np.float64), sources.shape).copy()
    flat, offsets, lengths = _leg_paths(*_csr_arrays(graph.graph), sources, targets, limits)
    missing = np.flatnonzero(~np.isfinite(lengths))
    if len(missing):
        leg = int(missing[0])
        raise InputDataError(
            f"no over-land path of at most {limits[leg]:.0f} m between cells "
            f"{graph.cells[sources[leg]]} and {graph.cells[targets[leg]]}"
        )
    return [flat[offsets[i] : offsets[i + 1]] for i in range(len(sources))], lengths


def shortest_path(
    graph: LandGraph, a: int, b: int, limit_m: float = np.inf
) -> tuple[list[int], float]:
    """An over-land shortest path from node ``a`` to node ``b``: its nodes (both ends
    included) and length (m); see :func:`shortest_paths`."""
    if a == b:
        return [int(a)], 0.0
    paths, lengths = shortest_paths(graph, np.array([a]), np.array([b]), np.array([limit_m]))
    return [int(n) for n in paths[0]], float(lengths[0])


@njit(cache=True, parallel=True)
def _nearest_targets(indptr, indices, weights, sources, target_index, k, limit, n_chunks):
    """Dijkstra from each source until ``k`` targets are settled (or ``limit`` metres):
    their target indices (-1 when fewer) and distances."""
    n_sources = sources.shape[0]
    found = np.full((n_sources, k), -1, dtype=np.int64)
    found_d = np.full((n_sources, k), np.inf)
    for chunk in prange(n_chunks):
        work = _search_work(indptr.shape[0] - 1, indices.shape[0])
        for s in range(chunk, n_sources, n_chunks):
            _settle(
                indptr,
                indices,
                weights,
                sources[s],
                target_index,
                limit,
                k,
                work,
                found[s],
                found_d[s],
            )
    return found, found_d


def _csr_arrays(graph: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return graph.indptr.astype(np.int64), graph.indices.astype(np.int64), graph.data.astype(float)


def lattice(graph: LandGraph, step: int, cell_m: float) -> tuple[np.ndarray, sp.csr_matrix]:
    """A coarse graph on every ``step``-th land cell of the window (rows and columns), whose
    edges join lattice cells ``step`` cells apart in the 8 directions when every cell between
    them is land, weighted by the exact 3-D length of that straight K8 segment. Any lattice
    path is therefore a flyable K8 path of exactly its length, so lattice distances are upper
    bounds of over-land distances. Returns the lattice's graph nodes and its CSR matrix."""
    window = graph.window_nodes
    rows, cols = window.shape
    elevation = np.full(window.shape, np.nan)
    elevation[window >= 0] = graph.elevation
    lr = np.arange(step // 2, rows, step)
    lc = np.arange(step // 2, cols, step)
    lattice_nodes = window[np.ix_(lr, lc)]
    index = np.full(lattice_nodes.shape, -1, dtype=np.int64)
    index[lattice_nodes >= 0] = np.arange(int((lattice_nodes >= 0).sum()))
    heads, tails, lengths = [], [], []
    for dr, dc in _HALF_MOVES:
        a = index[: len(lr) - dr, max(0, -dc) : len(lc) - max(0, dc)]
        b = index[dr : dr + a.shape[0], max(0, dc) : max(0, dc) + a.shape[1]]
        ar = lr[: a.shape[0]][:, None]
        ac = lc[max(0, -dc) : max(0, -dc) + a.shape[1]][None, :]
        ok = (a >= 0) & (b >= 0)
        total = np.zeros(a.shape)
        for t in range(1, step + 1):
            r_prev, c_prev = ar + (t - 1) * dr, ac + (t - 1) * dc
            r_t, c_t = ar + t * dr, ac + t * dc
            inside = (r_t >= 0) & (r_t < rows) & (c_t >= 0) & (c_t < cols)
            rt, ct = np.clip(r_t, 0, rows - 1), np.clip(c_t, 0, cols - 1)
            rp, cp = np.clip(r_prev, 0, rows - 1), np.clip(c_prev, 0, cols - 1)
            ok &= inside & (window[rt, ct] >= 0)
            dz = np.nan_to_num(elevation[rt, ct] - elevation[rp, cp])
            total += np.sqrt((cell_m * math.hypot(dr, dc)) ** 2 + dz**2)
        heads += [a[ok], b[ok]]
        tails += [b[ok], a[ok]]
        lengths += [total[ok], total[ok]]
    n = int(index.max()) + 1 if index.size else 0
    coarse = sp.csr_matrix(
        (np.concatenate(lengths), (np.concatenate(heads), np.concatenate(tails))), shape=(n, n)
    )
    return lattice_nodes[lattice_nodes >= 0], coarse


@njit(cache=True, parallel=True)
def _combine_upper_bounds(near, from_base, anchors, anchor_d, coarse, out):
    """out[a, b] = min(near exact, via the lattice between a's and b's anchors, via base)."""
    n = near.shape[0]
    k = anchors.shape[1]
    for a in prange(n):
        out[a, a] = 0.0
        for b in range(a + 1, n):
            best = near[a, b]
            via_base = from_base[a] + from_base[b]
            if via_base < best:
                best = via_base
            for i in range(k):
                ia = anchors[a, i]
                if ia < 0:
                    continue
                for j in range(k):
                    jb = anchors[b, j]
                    if jb < 0:
                        continue
                    d = anchor_d[a, i] + coarse[ia, jb] + anchor_d[b, j]
                    if d < best:
                        best = d
            out[a, b] = best
            out[b, a] = best


def client_distances(
    graph: LandGraph,
    nodes: np.ndarray,
    exact_radius_m: float,
    cell_m: float,
    lattice_step: int = 5,
    anchors: int = 2,
) -> np.ndarray:
    """Over-land distances (m) between ``nodes`` (graph nodes; the base first), symmetric:
    exact (Dijkstra on the land graph) up to ``exact_radius_m``; beyond it the shortest of
    two flyable paths, so an upper bound of the over-land distance: through the base, or from
    a node to one of its ``anchors`` nearest lattice cells, over the lattice
    (:func:`lattice`, every ``lattice_step``-th cell) and from a lattice cell to the other
    node. Every value is the length of a path a drone can fly, so a route priced with these
    distances is never longer when it flies the shortest paths. A window whose lattice holds
    no land cell has no lattice paths: beyond the exact radius only the path through the base
    remains."""
    nodes = np.asarray(nodes, dtype=np.int64)
    threads = max(1, numba.get_num_threads())
    near = bounded_distances(graph, nodes, exact_radius_m)
    lattice_nodes, coarse = lattice(graph, lattice_step, cell_m)
    target = np.full(graph.graph.shape[0], -1, dtype=np.int64)
    target[lattice_nodes] = np.arange(len(lattice_nodes))
    found, found_d = _nearest_targets(
        *_csr_arrays(graph.graph),
        nodes,
        target,
        anchors,
        float(4 * lattice_step * cell_m),
        threads,
    )
    used = np.unique(found[found >= 0])
    position = np.full(len(lattice_nodes), -1, dtype=np.int64)
    position[used] = np.arange(len(used))
    coarse_target = np.full(coarse.shape[0], -1, dtype=np.int64)
    coarse_target[used] = np.arange(len(used))
    coarse_d = _bounded_distances(
        *_csr_arrays(coarse), used, coarse_target, len(used), np.inf, threads
    )
    # a node's anchors as positions in coarse_d (-1: none); when no lattice cell is on land
    # (a narrow strip of land between the lattice's rows and columns) no node has an anchor
    # and the distances beyond the exact radius are those through the base
    local = np.full_like(found, -1)
    local[found >= 0] = position[found[found >= 0]]
    out = np.empty_like(near)
    from_base = graph.from_base[nodes]
    _combine_upper_bounds(near, from_base, local, found_d, coarse_d, out)
    return out
