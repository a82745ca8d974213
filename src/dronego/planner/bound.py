"""Upper bounds of the coverage that ``n`` routes of at most ``B`` metres from the base can reach
(docs/model.md section 9), to judge how far a planned set of routes is from the optimum.

A route is a closed walk v_0 = b, v_1, ..., v_m = b over the land graph (b the base node,
consecutive nodes 8-neighbours) of 3-D length sum_t w_t <= B, w_t the length (m) of step t, the
edge (v_{t-1}, v_t). The coverage of a set of routes is the importance of the union of their
cells. Notation (all lengths in metres): h is the cell size; D(c) the over-land shortest-path
distance from the base (``LandGraph.from_base``); e(c) the shortest edge into c
(``LandGraph.entry_m``); p(c) the importance. The *candidates* are the road cells
(p(c) > 0) other than the base with 2 D(c) <= B: a route visiting c walks at least D(c) to it
and at least D(c) back, so no other cell can be filmed. The base is on every route: its
importance counts once, for free, in both bounds (staying home films it too). With no
candidate (no road cell within reach) both bounds are p(b), what the planner's trivial route
(out to the nearest land cell and back) films: the planned coverage meets the bound, gap 0.

Cell-count bound (:func:`model_bound`). Every step is at least one cell long, w_t >= h, so a
route has m <= k = floor(B / h) steps. Its last position v_m is the base again, so its
non-base cells lie among v_1, ..., v_{m-1}: at most k - 1 of them (0 when k <= 1). The union
of n routes is then the base and at most N = n (k - 1) candidates, and the coverage is at most
p(b) + the sum of the N largest candidate importances. This is tighter than the n k + 1 cells
of an open walk (floor(L / h) + 1 cells per walk, the base shared), and than n (k + 1), which
counts the shared base n times.

Nested bound (:func:`nested_bound`). Give every filmed candidate c of a route the step that
enters it for the first time, t(c) = min{t : v_t = c} >= 1. Distinct cells get distinct steps
and w_{t(c)} >= e(c). Two families of constraints hold for the 0/1 vector x of the filmed
candidates of one route:

* a threshold d > 0 (each distinct D value of the candidates), F_d = {candidates with
  D(c) >= d}: if the route films a cell of F_d, let i be the first index with D(v_i) >= d and
  j the last. The prefix up to and including step i is >= D(v_i) >= d, the suffix after step j
  (back to the base) is >= D(v_j) >= d, and every filmed cell of F_d other than v_i is first
  entered by one of the steps i+1..j of the middle part, whose length is at most
  B - D(v_i) - D(v_j). If v_i is no candidate, sum_{F_d} e(c) x_c <= B - 2d. If it is one,
  its own entering step w_i is part of the prefix, and
  sum_{F_d} e(c) x_c <= e(v_i) + B - D(v_i) - d = B - d - g(v_i), with g(c) = D(c) - e(c),
  which is >= 0 (the last edge of a shortest path into c is at least e(c) long). Hence
  sum_{F_d} e(c) x_c <= cap(d) = B - d - min(d, min_{c in F_d} g(c)) = B - d - min_{F_d} g,
  the last step because d is the distance of a candidate c_d of F_d, whose g is d - e(c_d) < d.
  cap(d) is at most B - 2d + max_{F_d} e(c), since g(c) >= d - max_{F_d} e on F_d; and the
  whole candidate set (the smallest threshold d_1) gets at most B - d_1 <= B - e(b), so the
  constraint that the last step, into the base, is no first entry adds nothing.
* the cell count: sum_c x_c <= k' - 1, k' = floor(B / s) with s the shortest edge into a
  reachable node (>= h), by the argument of the cell-count bound.

For n routes the right-hand sides are multiplied by n: the union's indicator x is at most
the sum of the routes' indicators, and each route satisfies its own constraints (with 0 on the
left where it films none of the set). With 0 <= x_c <= 1, maximising sum p(c) x_c over these
linear constraints is an LP whose optimum bounds the coverage, less p(b), from above.

Without the cell count the sets form a chain (F_d shrinks as d grows). In y_c = e(c) x_c the
feasible set {0 <= y_c <= e(c), y(F_d) <= cap(d)} of a laminar family is a polymatroid, and the
objective is sum (p(c) / e(c)) y_c with positive weights, so the greedy is optimal (Edmonds):
take the candidates by decreasing p(c) / e(c), each y_c as large as the remaining capacity of
every set holding it allows. The candidate of level t (its D is the t-th smallest distinct
value) lies in the sets 0..t, a prefix, so the remaining capacities sit in a segment tree
(prefix add, prefix minimum): O(C log C) for C candidates. The cell count joins by Lagrangian
relaxation: for x in the chain polytope with sum x <= N and any lambda >= 0,
p.x = (p - lambda).x + lambda sum x <= G(max(p - lambda, 0)) + lambda N, G the chain LP's
optimum. The right side is convex in lambda and its minimum is the LP with both families (LP
duality); it is found by bisection on the subgradient N - sum x. Every lambda gives a valid
bound, so the search needs no exactness: lambda = 0 is the chain LP alone, and lambda = the
N-th largest candidate importance gives at most the N largest importances, so
:func:`nested_bound` <= :func:`model_bound` whenever ``cell_m`` is at most the shortest step.

Half-step bound (:func:`half_bound`). A road cell is not entered for free from where the
route was: the step out of it counts too. Charge every step of the (cyclic) walk to the first
visits of candidates at its two ends: half to each if both ends are first visits, all to the
one if only one is, nothing if neither is (the base's visits, visits of other cells and
repeated visits are no first visits). No step is charged more than its length, so the
charges of one route total at most B. The first visit of c at position t (1 <= t <= m - 1)
gets the charges of steps t and t + 1 (edges (v_{t-1}, c) and (c, v_{t+1}); for m = 2 both
are edges to the base), at least a(c) = the least of w(u, c) f(u) + w(c, v) f(v) over two
distinct neighbours u != v of c and of w(u, c) (f(u) + 1) over one neighbour u, where f(u)
= 1/2 if u is a candidate and 1 otherwise: if v_{t-1} != v_{t+1}, a neighbour that is no
candidate is no first visit, so its step is charged to c in full; if v_{t-1} = v_{t+1} = u,
the two visits of u are distinct positions (for m = 2 the base's), at most one of them is
u's first visit, so c gets at least w(u, c) / 2 + w(u, c), or 2 w(u, c) when u is no
candidate. a(c) >= e(c) since both terms are sums of halves of edges at c; on flat 100 m
cells it is 100 m inside a straight road (two road neighbours at 100 m), 141 m along a
diagonal road, 150 m at a dead end and 200 m for a lone road cell.

The threshold argument of the nested bound holds with these charges and a leak of two steps:
with i, j as there, every first visit of a candidate of F_d lies at a position in i..j, so
its charged steps are among i..j + 1; step i is charged to F_d only if v_i is in F_d (v_{i-1}
is not), step j + 1 only if v_j is. With P = w_1 + ... + w_i >= max(D(v_i), w_i) and the
suffix S after step j >= D(v_j) >= d, the charges of F_d are at most w_i + w_{j+1} + B - P -
S <= B - 2 max(0, d - W_d), W_d the longest edge at a candidate of F_d (w_i - P <= min(0,
w_i - d), and likewise w_{j+1} - S). With these capacities (times n for n routes, as
there), the weights a(c) and the cell count, the LP is the nested bound's with other numbers,
solved by the same greedy and multiplier; both are valid, and :func:`upper_bound`, the
planner's bound, is the lesser.

Lengths that decide integers or reachability (k, 2 D(c) <= B) take a relative slack of 1e-9, so
that rounding in a route's summed length cannot exclude a feasible route; the capacities are
continuous in B and take none.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from dronego.routes.graph import LandGraph

#: Relative slack (and absolute, in metres) on the budget where it decides an integer or a
#: reachability test: only ever makes a bound larger.
_SLACK = 1e-9

#: Bisection steps on the Lagrange multiplier of the cell count.
_LAMBDA_STEPS = 60


def _loose(budget_m: float) -> float:
    """The budget (m) widened by the rounding slack."""
    return budget_m + _SLACK * max(1.0, abs(budget_m))


def _check(budget_m: float, routes: int) -> None:
    if not budget_m >= 0:
        raise ValueError(f"the budget must be a non-negative number of metres, got {budget_m}")
    if routes < 0:
        raise ValueError(f"the number of routes must be non-negative, got {routes}")


def _base_importance(graph: LandGraph) -> float:
    return max(0.0, float(graph.importance[graph.base]))


def _candidates(graph: LandGraph, budget_m: float) -> np.ndarray:
    """Nodes that a route of at most ``budget_m`` metres can film besides the base: road
    cells (importance > 0) whose over-land round trip from the base is within the budget."""
    mask = (graph.importance > 0) & (2.0 * graph.from_base <= _loose(budget_m))
    mask[graph.base] = False
    return np.flatnonzero(mask)


def _steps(budget_m: float, step_m: float) -> int:
    """The most steps of at least ``step_m`` metres within ``budget_m`` metres."""
    if not step_m > 0 or not math.isfinite(step_m):
        return 0
    return math.floor(_loose(budget_m) / step_m)


def _top_sum(values: np.ndarray, count: int) -> float:
    """Sum of the ``count`` largest ``values``."""
    if count <= 0 or len(values) == 0:
        return 0.0
    if count >= len(values):
        return float(values.sum())
    return float(np.partition(values, len(values) - count)[len(values) - count :].sum())


def model_bound(graph: LandGraph, budget_m: float, cell_m: float, routes: int) -> float:
    """Cell-count bound of the coverage of ``routes`` routes of at most ``budget_m`` metres.

    Each step is at least ``cell_m`` metres (the cell size; any value no longer than the
    shortest step is valid), so a closed route has at most k = floor(B / cell_m) steps and at
    most k - 1 cells besides the base. The bound is the base's importance plus the sum of the
    ``routes * (k - 1)`` largest importances of the road cells within round-trip reach
    (2 * from_base <= B); see the module docstring for why this count is valid and tighter
    than ``routes * k + 1`` cells. Importance units (dimensionless weights summed).
    """
    _check(budget_m, routes)
    if routes == 0:
        return 0.0
    if not cell_m > 0:
        raise ValueError(f"the cell size must be positive, got {cell_m}")
    count = routes * max(_steps(budget_m, cell_m) - 1, 0)
    values = graph.importance[_candidates(graph, budget_m)].astype(np.float64)
    return _base_importance(graph) + _top_sum(values, count)


# ---------------------------------------------------------------------------- chain LP


@njit(cache=True)
def _prefix_min(mn, add, size, t):
    """Minimum of the leaves 0..t of the segment tree."""
    res = np.inf
    node = 1
    lo = 0
    span = size
    acc = 0.0
    while True:
        if t == lo + span - 1:
            return min(res, mn[node] + acc)
        acc += add[node]
        half = span // 2
        if t >= lo + half:
            res = min(res, mn[2 * node] + acc)
            node = 2 * node + 1
            lo += half
        else:
            node = 2 * node
        span = half


@njit(cache=True)
def _prefix_add(mn, add, size, t, value):
    """Add ``value`` to the leaves 0..t of the segment tree."""
    node = 1
    lo = 0
    span = size
    while True:
        if t == lo + span - 1:
            add[node] += value
            mn[node] += value
            break
        half = span // 2
        if t >= lo + half:
            add[2 * node] += value
            mn[2 * node] += value
            node = 2 * node + 1
            lo += half
        else:
            node = 2 * node
        span = half
    while node > 1:
        node //= 2
        mn[node] = add[node] + min(mn[2 * node], mn[2 * node + 1])


@njit(cache=True)
def _chain_greedy(order, value, weight, level, capacity):
    """The greedy of :func:`chain_lp` over the items in ``order``: (objective, sum of x)."""
    n_levels = capacity.shape[0]
    size = 1
    while size < n_levels:
        size *= 2
    mn = np.full(2 * size, np.inf)
    add = np.zeros(2 * size)
    for t in range(n_levels):
        mn[size + t] = capacity[t]
    for node in range(size - 1, 0, -1):
        mn[node] = min(mn[2 * node], mn[2 * node + 1])
    total = 0.0
    count = 0.0
    for c in order:
        if value[c] <= 0.0:
            continue
        t = level[c]
        y = min(weight[c], _prefix_min(mn, add, size, t))
        if y <= 0.0:
            continue
        x = 1.0 if y >= weight[c] else y / weight[c]
        total += value[c] * x
        count += x
        _prefix_add(mn, add, size, t, -y)
    return total, count


def _greedy(value, weight, level, capacity) -> tuple[float, float]:
    positive = np.flatnonzero(value > 0)
    order = positive[np.argsort(-(value[positive] / weight[positive]), kind="stable")]
    return _chain_greedy(order.astype(np.int64), value, weight, level, capacity)


def chain_lp(
    value: np.ndarray, weight: np.ndarray, level: np.ndarray, capacity: np.ndarray
) -> float:
    """Optimum of the LP max sum value_c x_c subject to, for every t,
    sum_{c : level_c >= t} weight_c x_c <= capacity_t, and 0 <= x_c <= 1.

    ``weight`` > 0 and ``capacity`` >= 0 (any units, the same for both); ``level`` holds
    integers in 0..len(capacity) - 1. The sets {level >= t} form a chain, so the greedy by
    value / weight, each item taking what the tightest of its sets leaves, is optimal.
    """
    value = np.asarray(value, dtype=np.float64)
    weight = np.asarray(weight, dtype=np.float64)
    level = np.asarray(level, dtype=np.int64)
    capacity = np.maximum(np.asarray(capacity, dtype=np.float64), 0.0)
    if len(value) == 0:
        return 0.0
    return float(_greedy(value, weight, level, capacity)[0])


def nested_constraints(
    graph: LandGraph, budget_m: float, routes: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The nested bound's LP: (candidate nodes, weights e(c) in m, levels, capacities in m,
    cell count N). Capacity t holds for the candidates of level >= t, i.e. with from_base >=
    the t-th smallest distinct from_base value; see the module docstring."""
    nodes = _candidates(graph, budget_m)
    dist = graph.from_base[nodes].astype(np.float64)
    entry = graph.entry_m[nodes].astype(np.float64)
    thresholds, level = np.unique(dist, return_inverse=True)
    slack = np.full(len(thresholds), np.inf)  # min over the level of g = D - e >= 0
    np.minimum.at(slack, level, dist - entry)
    slack = np.minimum.accumulate(slack[::-1])[::-1]  # over F_d: levels >= t
    capacity = routes * np.maximum(budget_m - thresholds - slack, 0.0)
    reach = 2.0 * graph.from_base <= _loose(budget_m)
    step = float(graph.entry_m[reach].min()) if reach.any() else math.inf
    count = routes * max(_steps(budget_m, step) - 1, 0)
    return nodes, entry, level.astype(np.int64), capacity, count


def nested_bound(graph: LandGraph, budget_m: float, routes: int) -> float:
    """Nested-capacity bound of the coverage of ``routes`` routes of at most ``budget_m``
    metres (importance units): the base's importance plus the optimum of the LP of the module
    docstring, max sum p(c) x_c over the candidates with 0 <= x_c <= 1 and

    * for each distinct from_base value d of the candidates,
      sum_{D(c) >= d} e(c) x_c <= n (B - d - min_{D(c) >= d} (D(c) - e(c))),
    * sum_c x_c <= n (floor(B / s) - 1), s the shortest edge into a reachable node,

    with e = ``entry_m`` and D = ``from_base`` (m). The chain constraints are solved by the
    polymatroid greedy, the cell count by a Lagrange multiplier (any multiplier is valid).
    Never above :func:`model_bound` with the cell size.
    """
    _check(budget_m, routes)
    if routes == 0:
        return 0.0
    base = _base_importance(graph)
    nodes, weight, level, capacity, count = nested_constraints(graph, budget_m, routes)
    return base + _chain_count_lp(graph.importance[nodes], weight, level, capacity, count)


def _chain_count_lp(
    value: np.ndarray, weight: np.ndarray, level: np.ndarray, capacity: np.ndarray, count: int
) -> float:
    """An upper bound of the LP of :func:`chain_lp` with the cell count sum_c x_c <= ``count``
    added (its optimum up to the bisection's resolution, never below it): the chain greedy
    under the Lagrange multiplier of the cell count, the least over the multipliers tried."""
    if len(value) == 0 or count == 0:
        return 0.0
    value = value.astype(np.float64)

    def phi(lam: float) -> tuple[float, float]:
        total, used = _greedy(np.maximum(value - lam, 0.0), weight, level, capacity)
        return lam * count + total, used

    best, used = phi(0.0)
    if used <= count:  # the cell count is slack: the chain LP is the full LP
        return best
    lam_n = float(np.sort(value)[-count]) if count < len(value) else 0.0
    bound_n, used_n = phi(lam_n)
    best = min(best, bound_n)
    lo, hi = (0.0, lam_n) if used_n < count else (lam_n, float(value.max()))
    for _ in range(_LAMBDA_STEPS):
        mid = 0.5 * (lo + hi)
        bound, used = phi(mid)
        best = min(best, bound)
        if used > count:  # subgradient count - used < 0: the minimum lies at a larger lambda
            lo = mid
        else:
            hi = mid
    return best


# ---------------------------------------------------------------------------- half-step bound


@njit(cache=True)
def _half_steps(indptr, indices, data, nodes, candidate):
    """a(c) and the longest edge at c (m) for each of ``nodes``; see :func:`half_step_m`."""
    cost = np.empty(len(nodes))
    longest = np.empty(len(nodes))
    for k in range(len(nodes)):
        c = nodes[k]
        first = np.inf  # the two least w(u, c) f(u) over the neighbours u
        second = np.inf
        same = np.inf  # the least w(u, c) (f(u) + 1): out to u and back, u entered twice
        top = 0.0
        for i in range(indptr[c], indptr[c + 1]):
            w = data[i]
            f = 0.5 if candidate[indices[i]] else 1.0
            if w * f < first:
                second = first
                first = w * f
            elif w * f < second:
                second = w * f
            same = min(same, w * (f + 1.0))
            top = max(top, w)
        cost[k] = min(first + second, same)
        longest[k] = top
    return cost, longest


def half_step_m(graph: LandGraph, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The half-step charge a(c) (m) of each of ``nodes``, the candidates, and the longest
    edge (m) at each: a(c) is the least of w(u, c) f(u) + w(c, v) f(v) over two distinct
    neighbours u, v and of w(u, c) (f(u) + 1) over one, with f = 1/2 on the candidates and 1
    elsewhere (module docstring). At least ``entry_m``: on flat 100 m cells, 100 m inside a
    straight road, 141 m along a diagonal one, 150 m at a dead end, 200 m for a lone road
    cell."""
    nodes = np.asarray(nodes, dtype=np.int64)
    candidate = np.zeros(len(graph.importance), dtype=np.bool_)
    candidate[nodes] = True
    csr = graph.graph
    return _half_steps(
        csr.indptr.astype(np.int64),
        csr.indices.astype(np.int64),
        csr.data.astype(np.float64),
        nodes,
        candidate,
    )


def half_constraints(
    graph: LandGraph, budget_m: float, routes: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The half-step bound's LP: (candidate nodes, weights a(c) in m, levels, capacities in m,
    cell count N), as :func:`nested_constraints` with the weights of :func:`half_step_m` and
    capacity t = n (B - 2 max(0, d_t - W_t)) for the candidates of level >= t, d_t the t-th
    smallest distinct from_base value, W_t the longest edge at a candidate of level >= t."""
    nodes, _, level, _, count = nested_constraints(graph, budget_m, routes)
    cost, longest = half_step_m(graph, nodes)
    thresholds = np.unique(graph.from_base[nodes].astype(np.float64))
    top = np.zeros(len(thresholds))
    np.maximum.at(top, level, longest)
    top = np.maximum.accumulate(top[::-1])[::-1]  # over the levels >= t
    capacity = routes * np.maximum(budget_m - 2.0 * np.maximum(thresholds - top, 0.0), 0.0)
    return nodes, cost, level, capacity, count


def half_bound(graph: LandGraph, budget_m: float, routes: int) -> float:
    """Half-step bound of the coverage of ``routes`` routes of at most ``budget_m`` metres
    (importance units): the base's importance plus the optimum of the nested bound's LP with
    the half-step charges a(c) >= e(c) as weights and the capacities of
    :func:`half_constraints` (module docstring). Never above :func:`model_bound`."""
    _check(budget_m, routes)
    if routes == 0:
        return 0.0
    nodes, weight, level, capacity, count = half_constraints(graph, budget_m, routes)
    value = graph.importance[nodes]
    return _base_importance(graph) + _chain_count_lp(value, weight, level, capacity, count)


def upper_bound(graph: LandGraph, budget_m: float, routes: int) -> float:
    """The planner's bound of the coverage of ``routes`` routes of at most ``budget_m`` metres
    (importance units), the one its gap is computed from: the least of :func:`nested_bound`
    and :func:`half_bound`, both valid."""
    return min(nested_bound(graph, budget_m, routes), half_bound(graph, budget_m, routes))


def gap(coverage: float, bound: float) -> float:
    """Relative optimality gap 1 - coverage / bound; 0 when the bound is 0: nothing within
    reach to film (no road cell, not even the base's), so every plan, filming 0, is optimal."""
    if bound == 0:
        return 0.0
    return 1.0 - coverage / bound
