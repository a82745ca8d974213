"""The planner's starting routes (docs/model.md section 9).

A route starts as a road-following loop from the base: on the land graph whose steps cost
less into important road cells (:func:`_road_weighted`), either out along the base's
shortest-path tree to a turning point and back along other roads (:func:`turn_loops`), or two
tree branches joined at their tips (:func:`branch_loop`). Its road cells are then the visits
of a route that cheapest insertion extends (:func:`insertion_routes`): the client with the
highest prize per metre of added length, inserted at its cheapest position, joins it while
the route stays within the budget. The planner fills several such starts and keeps the best
flown (:func:`dronego.planner.plan.starting_visits`); several routes are built one after the
other, each from the importance the previous ones left.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit
from scipy.sparse.csgraph import dijkstra

from dronego.routes.graph import LandGraph, shortest_path


@njit(cache=True)
def _best_position(distance, route, size, c):
    """The first position p minimising the added length of ``c`` between route[p] and
    route[p + 1], and that length."""
    best_p = -1
    best_delta = 0
    for p in range(size - 1):
        i = route[p]
        j = route[p + 1]
        delta = distance[i, c] + distance[c, j] - distance[i, j]
        if best_p < 0 or delta < best_delta:
            best_p = p
            best_delta = delta
    return best_p, best_delta


@njit(cache=True)
def _insertion_route(distance, prize, budget, free, start):
    """One route (client location indices, base 0 excluded) by cheapest insertion. Each free
    client keeps its cheapest position (the first of least added length) and the node before
    it, so an insertion updates it from the two new edges and recomputes it only where its
    edge was the one split."""
    n = distance.shape[0]
    route = np.zeros(n + 1, dtype=np.int64)  # route[0] = route[size - 1] = 0: the base
    position = np.zeros(n, dtype=np.int64)  # of each node in the route (the base at 0)
    size = 2
    length = 0
    for c in start:
        route[size - 1] = c
        route[size] = 0
        position[c] = size - 1
        length += distance[route[size - 2], c] + distance[c, 0] - distance[route[size - 2], 0]
        size += 1
        free[c] = False
    after = np.full(n, -1, dtype=np.int64)  # the node after which a client is cheapest
    added = np.zeros(n, dtype=np.int64)
    for c in range(1, n):
        if free[c] and prize[c] > 0:
            p, delta = _best_position(distance, route, size, c)
            after[c] = route[p]
            added[c] = delta
    while True:
        best_ratio = -1.0
        best_c = -1
        for c in range(1, n):
            if not free[c] or prize[c] <= 0:
                continue
            if length + added[c] > budget:
                continue
            ratio = prize[c] / max(added[c], 1)
            if ratio > best_ratio:
                best_ratio = ratio
                best_c = c
        if best_c < 0:
            break
        u = after[best_c]
        best_p = position[u]
        w = route[best_p + 1]
        for q in range(size, best_p + 1, -1):
            route[q] = route[q - 1]
            position[route[q]] = q
        route[best_p + 1] = best_c
        position[best_c] = best_p + 1
        position[0] = 0
        size += 1
        length += added[best_c]
        free[best_c] = False
        for c in range(1, n):
            if not free[c] or prize[c] <= 0:
                continue
            if after[c] == u:
                p, delta = _best_position(distance, route, size, c)
                after[c] = route[p]
                added[c] = delta
                continue
            # The old cheapest edge still exists; the two new ones are (u, x) and (x, w).
            old_p = position[after[c]]
            d1 = distance[u, c] + distance[c, best_c] - distance[u, best_c]
            d2 = distance[best_c, c] + distance[c, w] - distance[best_c, w]
            if d1 < added[c] or (d1 == added[c] and best_p < old_p):
                after[c] = u
                added[c] = d1
                old_p = best_p
            if d2 < added[c] or (d2 == added[c] and best_p + 1 < old_p):
                after[c] = best_c
                added[c] = d2
    return route[1 : size - 1].copy()


def insertion_routes(
    distance: np.ndarray,
    prize: np.ndarray,
    budget: int,
    starts: list[np.ndarray],
    taken: np.ndarray | None = None,
) -> list[np.ndarray]:
    """One route per ``starts`` entry (client location indices in visiting order, possibly
    empty), extended by cheapest insertion on an integer distance matrix (location 0 is the
    base) while its length stays at most ``budget`` (the matrix's units). Returns each
    route's clients in visiting order; no client is in two routes, nor among ``taken``
    (clients of other routes)."""
    distance = np.ascontiguousarray(distance, dtype=np.int64)
    prize = np.ascontiguousarray(prize, dtype=np.int64)
    free = np.ones(len(prize), dtype=np.bool_)
    free[0] = False
    if taken is not None:
        free[np.asarray(taken, dtype=np.int64)] = False
    for start in starts:
        free[np.asarray(start, dtype=np.int64)] = False
    routes = []
    for start in starts:
        start = np.asarray(start, dtype=np.int64)
        routes.append(_insertion_route(distance, prize, int(budget), free, start))
    return routes


@njit(cache=True)
def _step_weights(data, indices, importance, theta, top):
    """data * (1 - theta * importance[indices] / top), element by element in the order of
    operations of the NumPy expression (the same floats), in one pass and without temporaries."""
    out = np.empty(data.shape[0])
    for e in range(data.shape[0]):
        out[e] = data[e] * (1.0 - theta * importance[indices[e]] / top)
    return out


def _road_weighted(graph: LandGraph, importance: np.ndarray, theta: float) -> sp.csr_matrix:
    """The land graph with each step into a cell of importance w costing its length times
    (1 - theta * w / w_max): shortest paths of this graph follow the important roads."""
    g = graph.graph
    top = float(importance.max()) if importance.size and importance.max() > 0 else 1.0
    importance = np.ascontiguousarray(importance, dtype=np.float64)
    weights = _step_weights(g.data, g.indices, importance, float(theta), top)
    return sp.csr_matrix((weights, g.indices, g.indptr), shape=g.shape)


def _tree_path(predecessors: np.ndarray, source: int, target: int) -> list[int]:
    path = [int(target)]
    while path[-1] != source:
        path.append(int(predecessors[path[-1]]))
    return path[::-1]


@njit(cache=True)
def _tree_tables(order, parent, step, importance, base, levels):
    """Per node of a shortest-path tree (``order``: nodes parents first): path length (m),
    path importance (base included), depth and the binary-lifting ancestor table."""
    n = parent.shape[0]
    length = np.zeros(n)
    cover = np.zeros(n)
    depth = np.zeros(n, dtype=np.int64)
    up = np.empty((levels, n), dtype=np.int64)
    for v in range(n):
        up[0, v] = v
    cover[base] = importance[base]
    for v in order:
        p = parent[v]
        if v == base or p < 0:
            continue
        length[v] = length[p] + step[v]
        cover[v] = cover[p] + importance[v]
        depth[v] = depth[p] + 1
        up[0, v] = p
    for k in range(1, levels):
        for v in range(n):
            up[k, v] = up[k - 1, up[k - 1, v]]
    return length, cover, depth, up


@njit(cache=True)
def _lca(a, b, depth, up):
    levels = up.shape[0]
    if depth[a] < depth[b]:
        a, b = b, a
    diff = depth[a] - depth[b]
    for k in range(levels):
        if (diff >> k) & 1:
            a = up[k, a]
    if a == b:
        return a
    for k in range(levels - 1, -1, -1):
        if up[k, a] != up[k, b]:
            a = up[k, a]
            b = up[k, b]
    return up[0, a]


@njit(cache=True)
def _best_branch_pair(clients, link, length, cover, depth, up, budget):
    """The two tree branches (to clients i and j, joined by the link i -> j) of highest union
    importance whose loop base -> i -> j -> base fits in the budget."""
    best = -1.0
    best_i = -1
    best_j = -1
    n = clients.shape[0]
    for a in range(n):
        i = clients[a]
        if not np.isfinite(length[i]):
            continue
        for b in range(a, n):
            j = clients[b]
            total = length[i] + length[j] + link[a, b]
            if total > budget or cover[i] + cover[j] <= best:
                continue
            shared = cover[_lca(i, j, depth, up)]
            value = cover[i] + cover[j] - shared
            if value > best:
                best = value
                best_i = a
                best_j = b
    return best_i, best_j, best


@dataclass
class RoadTree:
    """The shortest-path tree from the base of the road-weighted graph: per node its
    ``parent`` (-9999 at the base and off the tree), the true 3-D ``length`` (m) and the
    ``cover`` (importance, base included) of its tree path, its ``depth`` and the ancestor
    table ``up`` (binary lifting)."""

    parent: np.ndarray
    length: np.ndarray
    cover: np.ndarray
    depth: np.ndarray
    up: np.ndarray
    theta: float


def road_tree(graph: LandGraph, importance: np.ndarray, theta: float) -> RoadTree:
    """The road-weighted shortest-path tree of the base (:func:`_road_weighted`)."""
    g = graph.graph
    weighted, parent = dijkstra(
        _road_weighted(graph, importance, theta), indices=graph.base, return_predecessors=True
    )
    reached = np.flatnonzero(np.isfinite(weighted))
    order = reached[np.argsort(weighted[reached], kind="stable")]
    step = np.zeros(g.shape[0])
    child = order[order != graph.base]
    step[child] = np.asarray(g[parent[child], child]).ravel()
    levels = max(1, int(np.ceil(np.log2(len(order) + 1))))
    length, cover, depth, up = _tree_tables(
        order, parent.astype(np.int64), step, importance, graph.base, levels
    )
    length[~np.isfinite(weighted)] = np.inf
    return RoadTree(parent, length, cover, depth, up, theta)


def _path_length(graph: LandGraph, path: list[int]) -> float:
    nodes = np.asarray(path, dtype=np.int64)
    return float(np.asarray(graph.graph[nodes[:-1], nodes[1:]]).sum())


def branch_loop(
    graph: LandGraph,
    tree: RoadTree,
    budget_m: float,
    importance: np.ndarray,
    clients: np.ndarray,
    link_m: np.ndarray,
) -> tuple[list[int], float]:
    """The best loop made of two branches of the road tree joined at their tips: base -> i
    along the tree, i -> j by a flyable path of ``link_m[i, j]`` metres (over ``clients``,
    graph nodes), j -> base along the tree. The union of two tree branches is their paths
    less the shared part up to their common ancestor, so every pair of clients is scored
    exactly and at once. Returns the loop's nodes (base first and last; the link flown along
    a shortest path) and the importance of its cells."""
    a, b, _ = _best_branch_pair(
        np.asarray(clients, dtype=np.int64),
        np.ascontiguousarray(link_m, dtype=np.float64),
        tree.length,
        tree.cover,
        tree.depth,
        tree.up,
        float(budget_m),
    )
    if a < 0:
        return [graph.base], float(importance[graph.base])
    i, j = int(clients[a]), int(clients[b])
    out = _tree_path(tree.parent, graph.base, i)
    back = _tree_path(tree.parent, graph.base, j)[::-1]
    if i == j:
        loop = out + back[1:]
    else:
        link, _ = shortest_path(graph, i, j, link_m[a, b] + 1.0)
        loop = out + link[1:] + back[1:]
    return loop, float(importance[np.unique(loop)].sum())


def turn_loops(
    graph: LandGraph,
    tree: RoadTree,
    budget_m: float,
    importance: np.ndarray,
    turns: int,
    rng: np.random.Generator,
    keep: int = 1,
) -> list[tuple[list[int], float]]:
    """The ``keep`` best distinct loops base -> turning point -> base (best first) whose way
    out is the road tree's path and whose way back is a shortest path of the road-weighted
    graph with the importance the way out filmed removed, so it comes back along other roads.
    Turning points: ``turns`` road cells drawn at random between budget / 8 and budget / 2.2
    from the base (scoring them by the importance or density of their way out did worse: the
    way back decides). Each loop: its nodes (base first and last) and its importance; none
    when no loop fits."""
    base = graph.base
    span = (graph.from_base > budget_m / 8) & (graph.from_base < budget_m / 2.2)
    pool = np.flatnonzero((importance > 0) & span & np.isfinite(tree.length))
    found: list[tuple[list[int], float]] = []
    if len(pool) == 0 or turns < 1:
        return found
    chosen = rng.choice(pool, size=min(turns, len(pool)), replace=False)
    g = graph.graph
    weighted = _road_weighted(graph, importance, tree.theta)
    into = np.argsort(g.indices, kind="stable")  # the steps into each node, node by node
    first = np.concatenate([[0], np.cumsum(np.bincount(g.indices, minlength=g.shape[0]))])
    for turn in chosen:
        out = _tree_path(tree.parent, base, int(turn))
        out_length = float(tree.length[turn])
        if out_length >= budget_m:
            continue
        left = importance.copy()
        left[out] = 0.0
        # The way out reversed costs its length (its cells' importance is gone), so the
        # search needs to go no farther (with a slack for the sum's rounding): the same way
        # back as a search to the whole limit, in a fraction of the time.
        limit = min(budget_m - out_length, out_length * (1 + 1e-9) + 1e-6)
        if left.max() == importance.max():
            # The same scale (w_max): only the steps into the way out's cells change.
            steps = np.concatenate([into[first[v] : first[v + 1]] for v in out])
            data = weighted.data.copy()
            top = float(importance.max())
            data[steps] = g.data[steps] * (1.0 - tree.theta * left[g.indices[steps]] / top)
            back_graph = sp.csr_matrix((data, g.indices, g.indptr), shape=g.shape)
        else:
            back_graph = _road_weighted(graph, left, tree.theta)
        _, back_tree = dijkstra(
            back_graph,
            indices=int(turn),
            return_predecessors=True,
            limit=limit,
        )
        if back_tree[base] < 0:
            continue
        loop = out + _tree_path(back_tree, int(turn), base)[1:]
        if _path_length(graph, loop) > budget_m:
            continue
        found.append((loop, float(importance[np.unique(loop)].sum())))
    # Stable: of equal coverages the first drawn comes first, as the single best did.
    found.sort(key=lambda item: -item[1])
    distinct: list[tuple[list[int], float]] = []
    for loop, coverage in found:
        if all(loop != other for other, _ in distinct):
            distinct.append((loop, coverage))
        if len(distinct) == keep:
            break
    return distinct
