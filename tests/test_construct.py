"""The planner's starting routes (docs/model.md section 9): cheapest insertion against a
direct reading of its rule, written here from the docstring alone, and the turn loops
checked by the independent route validator."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from dronego.planner.construct import insertion_routes, road_tree, turn_loops
from dronego.routes.graph import land_graph

from helpers import square_loop, toy_field
from validators import check_route


def reference_insertion(distance, prize, budget, starts):
    """Cheapest insertion as the rule says, recomputing everything at each step: the free
    client of positive prize with the highest prize per unit of added length (at least 1;
    the lowest index on ties) joins at its first cheapest position, while the route fits."""
    taken = {int(c) for start in starts for c in start}
    routes = []
    for start in starts:
        route = [0, *map(int, start), 0]
        length = sum(distance[a, b] for a, b in itertools.pairwise(route))
        while True:
            best = None
            for c in range(1, len(prize)):
                if c in taken or prize[c] <= 0:
                    continue
                deltas = [
                    distance[route[p], c]
                    + distance[c, route[p + 1]]
                    - distance[route[p], route[p + 1]]
                    for p in range(len(route) - 1)
                ]
                p = int(np.argmin(deltas))
                if length + deltas[p] > budget:
                    continue
                ratio = prize[c] / max(deltas[p], 1)
                if best is None or ratio > best[0]:
                    best = (ratio, c, p, deltas[p])
            if best is None:
                break
            _, c, p, delta = best
            route.insert(p + 1, c)
            length += delta
            taken.add(c)
        routes.append(route[1:-1])
    return routes


@pytest.mark.parametrize("case", range(200))
def test_cheapest_insertion_follows_its_rule(case):
    """Random Manhattan matrices (many equal added lengths, so ties between positions
    matter), some with asymmetric noise, one or two routes with given starts."""
    rng = np.random.default_rng(case)
    n = int(rng.integers(2, 30))
    xy = rng.integers(0, 12, size=(n, 2))
    distance = np.abs(xy[:, None, :] - xy[None, :, :]).sum(-1).astype(np.int64)
    if case % 2:
        distance = distance + rng.integers(0, 3, size=distance.shape)
        np.fill_diagonal(distance, 0)
    prize = rng.integers(0, 5, size=n)
    prize[0] = 0
    budget = int(rng.integers(0, 90))
    clients = rng.permutation(np.arange(1, n))
    cut = int(rng.integers(0, min(3, n - 1) + 1))
    starts = [clients[:cut]] if case % 3 else [clients[:cut], clients[cut : cut + 1]]
    got = insertion_routes(distance, prize, budget, [np.asarray(s, dtype=np.int64) for s in starts])
    want = reference_insertion(distance, prize, budget, starts)
    assert [list(map(int, r)) for r in got] == want


def test_turn_loops_are_feasible_loops_best_first():
    """Three square loops of roads around a base: every loop is a K8 route base to base within
    the budget, they come best first, and their importance is that of
    their distinct cells."""
    roads = {
        **square_loop(2, 2, 6, 1.0),
        **square_loop(2, 14, 6, 2.0),
        **square_loop(14, 8, 6, 3.0),
    }
    field = toy_field(22, roads)
    base, budget = (10, 10), 3600.0
    graph = land_graph(field, base, budget)
    left = graph.importance.copy()
    tree = road_tree(graph, left, 0.9)
    loops = turn_loops(graph, tree, budget, left, 40, np.random.default_rng(0), keep=4)
    assert len(loops) >= 2
    origin = base[0] * field.grid.width + base[1]
    flat = field.importance.ravel().astype(float)
    for loop, coverage in loops:
        cells = graph.cells[np.asarray(loop)]
        check_route(cells, origin, field.land, field.elevation, 100.0, budget, 8)
        assert coverage == pytest.approx(flat[np.unique(cells)].sum())
    coverages = [coverage for _, coverage in loops]
    assert coverages == sorted(coverages, reverse=True)
