"""Coverage bounds of the planner: against an exhaustive search of all routes on tiny fields,
hand-computed values, an LP solver, and random fields."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from dronego.data.field import Field, write_field
from dronego.data.grid import grid_for_bounds
from dronego.planner.bound import (
    chain_lp,
    gap,
    half_bound,
    half_constraints,
    half_step_m,
    model_bound,
    nested_bound,
    nested_constraints,
    upper_bound,
)
from dronego.planner.plan import PlannerSettings, plan_base, plan_routes, prepare
from dronego.planner.run import run_planner
from dronego.planner.tables import plans_table
from dronego.routes.graph import land_graph

from helpers import ALBERS
from validators import check_route

CELL = 100.0
MOVES = [(dr, dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if (dr, dc) != (0, 0)]
TOL = 1e-9


def toy_field(importance, elevation=None, land=None, cell=CELL) -> Field:
    """A field of ``cell`` m cells from small arrays (all land and flat unless given)."""
    importance = np.asarray(importance, dtype=np.float32)
    rows, cols = importance.shape
    grid = grid_for_bounds((0, 0, cols * cell, rows * cell), cell, 0, ALBERS)
    land = np.ones((rows, cols), np.uint8) if land is None else np.asarray(land, np.uint8)
    elevation = np.zeros((rows, cols)) if elevation is None else np.asarray(elevation)
    importance = importance * land
    return Field(grid, elevation.astype(np.float32) * land, importance, land, np.ones_like(land))


# ---------------------------------------------------------------------------- brute force
# Written from the field alone: its own step lengths and distances, no library code.


def _step(field, a, b):
    """3-D length (m) of the move between neighbouring cells a and b (row, col)."""
    cell = float(field.grid.cell_size)
    z = field.elevation.astype(np.float64)
    dr, dc = b[0] - a[0], b[1] - a[1]
    return math.sqrt(cell * cell * (dr * dr + dc * dc) + (z[b] - z[a]) ** 2)


def _neighbours(field, a):
    rows, cols = field.land.shape
    for dr, dc in MOVES:
        b = (a[0] + dr, a[1] + dc)
        if 0 <= b[0] < rows and 0 <= b[1] < cols and field.land[b] == 1:
            yield b, _step(field, a, b)


def _distances(field, origin):
    """Shortest over-land distances (m) from ``origin`` (plain Dijkstra)."""
    dist = {origin: 0.0}
    heap = [(0.0, origin)]
    while heap:
        d, a = heapq.heappop(heap)
        if d > dist[a]:
            continue
        for b, w in _neighbours(field, a):
            if d + w < dist.get(b, math.inf):
                dist[b] = d + w
                heapq.heappush(heap, (d + w, b))
    return dist


def feasible_road_sets(field, origin, budget):
    """Every set of road cells other than the base (as a bit mask over ``roads``) that some
    closed walk from ``origin`` of at most ``budget`` metres films, and the road cells.

    Exhaustive: a label-setting search over the states (cell, road cells filmed so far), the
    shortest length that reaches each; a walk's future depends on nothing else."""
    limit = budget * (1 + 1e-12)
    roads = [
        tuple(map(int, rc))
        for rc in np.argwhere(field.importance > 0)
        if tuple(map(int, rc)) != origin
    ]
    bit = {rc: 1 << i for i, rc in enumerate(roads)}
    back = _distances(field, origin)
    best = {(origin, 0): 0.0}
    heap = [(0.0, origin, 0)]
    found = set()
    while heap:
        length, a, mask = heapq.heappop(heap)
        if length > best[(a, mask)]:
            continue
        if a == origin:
            found.add(mask)
        for b, w in _neighbours(field, a):
            nl = length + w
            if nl + back[b] > limit:
                continue
            state = (b, mask | bit.get(b, 0))
            if nl < best.get(state, math.inf):
                best[state] = nl
                heapq.heappush(heap, (nl, *state))
    return found, roads


def optimum(field, origin, budget, routes):
    """The best coverage of ``routes`` (1 or 2) routes, by exhaustive search."""
    masks, roads = feasible_road_sets(field, origin, budget)
    weight = [float(field.importance[rc]) for rc in roads]

    def value(mask):
        return sum(w for i, w in enumerate(weight) if mask >> i & 1)

    base = float(field.importance[origin])
    masks = sorted(masks)
    if routes == 1:
        return base + max(value(m) for m in masks)
    assert routes == 2
    # Only the maximal sets matter for a union.
    top = [m for m in masks if not any(o != m and o & m == m for o in masks)]
    return base + max(value(a | b) for a, b in itertools.combinations_with_replacement(top, 2))


def walk_optimum(field, origin, budget):
    """The best coverage of one route by a plain depth-first enumeration of every walk."""
    limit = budget * (1 + 1e-12)
    back = _distances(field, origin)
    best = 0.0

    def dfs(a, length, seen):
        nonlocal best
        if a == origin:
            best = max(best, sum(float(field.importance[c]) for c in seen))
        for b, w in _neighbours(field, a):
            if length + w + back[b] <= limit:
                dfs(b, length + w, seen | {b})

    dfs(origin, 0.0, frozenset([origin]))
    return best


def bounds(field, origin, budget, routes):
    graph = land_graph(field, origin, budget)
    return (
        nested_bound(graph, budget, routes),
        half_bound(graph, budget, routes),
        upper_bound(graph, budget, routes),
        model_bound(graph, budget, field.grid.cell_size, routes),
    )


def check_order(field, origin, budget, routes):
    """The exhaustive optimum is at most every bound; the nested and half-step bounds are at
    most the cell-count bound and the planner's bound is their least. Returns (optimum,
    nested, model)."""
    best = optimum(field, origin, budget, routes)
    nested, half, upper, model = bounds(field, origin, budget, routes)
    assert best <= nested + TOL, (best, nested)
    assert best <= half + TOL, (best, half)
    assert nested <= model + TOL, (nested, model)
    assert half <= model + TOL, (half, model)
    assert upper == min(nested, half)
    return best, nested, model


# ---------------------------------------------------------------------------- toy fields


def rugged_toy(rows=5, cols=6):
    """A small rough field: a checkerboard of 80 m on a slope, a sea cell, scattered roads."""
    r, c = np.mgrid[0:rows, 0:cols]
    elevation = 80.0 * ((r + c) % 2) + 30.0 * c
    land = np.ones((rows, cols), np.uint8)
    land[0, cols - 1] = 0
    importance = np.zeros((rows, cols))
    importance[2, :] = 1.0
    importance[:, 3] = 2.0
    importance[rows - 1, 1] = 1.5
    importance[1, 1] = 0.5
    return toy_field(importance, elevation, land)


def flat_toy(rows=5, cols=6):
    importance = np.zeros((rows, cols))
    importance[2, :] = 2.0
    importance[:, 4] = 1.0
    importance[0, 0] = 3.0
    return toy_field(importance)


def test_search_matches_walk_enumeration():
    """The state search used as the optimum agrees with enumerating every walk."""
    for field, origin, budget in [
        (flat_toy(4, 5), (2, 1), 500.0),
        (rugged_toy(4, 5), (2, 0), 650.0),
        (flat_toy(4, 5), (2, 2), 450.0),
    ]:
        assert optimum(field, origin, budget, 1) == pytest.approx(
            walk_optimum(field, origin, budget), abs=1e-12
        )


@pytest.mark.parametrize(
    ("make", "origin", "budget"),
    [
        (flat_toy, (2, 0), 600.0),
        (flat_toy, (2, 2), 700.0),
        (flat_toy, (3, 1), 450.0),
        (rugged_toy, (2, 0), 700.0),
        (rugged_toy, (2, 2), 900.0),
        (rugged_toy, (4, 1), 550.0),
    ],
)
@pytest.mark.parametrize("routes", [1, 2])
def test_bounds_above_exhaustive_optimum(make, origin, budget, routes):
    check_order(make(), origin, budget, routes)


def test_straight_road_attains_the_bound():
    """Base at the west end of an east-west road of unit cells, B = 600 m: a route flies out
    3 cells and back, filming the base and 3 more cells (coverage 4); both bounds say 4."""
    importance = np.zeros((5, 6))
    importance[2, :] = 1.0
    field = toy_field(importance)
    for routes in (1, 2):
        best, nested, model = check_order(field, (2, 0), 600.0, routes)
        assert best == 4.0
        assert nested == pytest.approx(4.0, abs=TOL)
        assert model == pytest.approx(4.0, abs=TOL)


def test_nested_tighter_for_far_roads():
    """A north-south road 3 columns from the base (flat, B = 800 m): all 5 of its cells are
    within round trip reach, so the cell-count bound (k - 1 = 7 >= 5) takes them all; the
    nested bound allows 300 m of entering steps among cells at >= 300 m, 3 cells."""
    importance = np.zeros((5, 9))
    importance[:, 3] = 1.0
    field = toy_field(importance)
    best, nested, model = check_order(field, (2, 0), 800.0, 1)
    assert model == pytest.approx(5.0)
    assert nested == pytest.approx(3.0)
    assert best == 2.0


def test_cell_count_tightens_the_chain():
    """Flat unit importance everywhere, B = 450 m: a closed route has at most 4 steps, so 3
    cells besides the base, coverage 4 (a square). Within 225 m lie the 4 orthogonal
    neighbours (D = e = 100 m), the 4 diagonal ones (D = 141.4 m, e = 100 m) and the 4 cells
    200 m out on the axes; the capacities B - d - min (D - e) are 350, 267.2 and 150 m, which
    allow 3.5 cells of 100 m entering steps; the cell count brings the nested bound to 4."""
    field = toy_field(np.ones((5, 5)))
    graph = land_graph(field, (2, 2), 450.0)
    best, nested, model = check_order(field, (2, 2), 450.0, 1)
    assert best == 4.0
    assert nested == pytest.approx(4.0)
    assert model == pytest.approx(4.0)
    nodes, weight, level, capacity, count = nested_constraints(graph, 450.0, 1)
    diagonal = 100 * math.sqrt(2)
    assert capacity == pytest.approx([350.0, 450.0 - diagonal - (diagonal - 100.0), 150.0])
    assert np.bincount(level).tolist() == [4, 4, 4] and count == 3
    assert np.all(weight == 100.0)
    assert chain_lp(np.ones(len(nodes)), weight, level, capacity) == pytest.approx(3.5)
    _, _, _, capacity, count = nested_constraints(graph, 450.0, 2)
    assert capacity == pytest.approx([700.0, 900.0 - 4 * diagonal + 200.0, 300.0])
    assert count == 6


def test_capacity_takes_the_least_slack_of_the_whole_set():
    """The route base -> (0, 2) -> base (489.9 m) films importance 3. Its cell is 244.9 m
    out and 111.8 m to enter; the road cell (3, 2) is 241.4 m out, 100 m to enter. The set
    F_241.4 holds both, and its first cell on the route is (0, 2), so the capacity must use
    the least D - e over the whole set (133.1 m, from (0, 2)): 490 - 241.4 - 133.1 = 115.4 m.
    The least over the cells exactly 241.4 m out alone (141.4 m) would leave 107.2 m, less
    than (0, 2)'s entering step, and a bound of 2.88 below the optimum."""
    elevation = [
        [100, 50, 0, 150],
        [200, 200, 100, 200],
        [0, 100, 150, 200],
        [0, 100, 200, 200],
        [150, 50, 200, 150],
        [200, 0, 50, 100],
    ]
    land = np.ones((6, 4), np.uint8)
    land[2, 0] = land[4, 1] = land[4, 2] = 0
    importance = np.zeros((6, 4))
    importance[0, 2], importance[3, 2] = 3.0, 1.0
    field = toy_field(importance, elevation, land)
    best, _, _ = check_order(field, (1, 3), 490.0, 1)
    assert best == 3.0
    graph = land_graph(field, (1, 3), 490.0)
    _, _, _, capacity, _ = nested_constraints(graph, 490.0, 1)
    assert capacity[0] == pytest.approx(
        490.0 - 100 * math.sqrt(2) - 100 - (math.sqrt(60000) - math.sqrt(12500))
    )


def test_half_step_charges():
    """On flat 100 m cells: 100 m inside a straight road, 150 m at its dead ends (out to the
    road neighbour and back, or on over a plain cell), 141.4 m inside a diagonal road, 170.7
    m at its ends (half a diagonal road step and a whole plain one), 200 m for a lone road
    cell (in and out over plain cells); never below the entering step."""
    importance = np.zeros((7, 9))
    importance[1, 1:6] = 1.0  # straight road
    importance[[3, 4, 5], [6, 7, 8]] = 1.0  # diagonal road
    importance[5, 1] = 1.0  # lone road cell
    field = toy_field(importance)
    graph = land_graph(field, (0, 0), 5000.0)
    nodes, entry, *_ = nested_constraints(graph, 5000.0, 1)
    cost, longest = half_step_m(graph, nodes)
    diagonal = 100 * math.sqrt(2)
    expected = {
        (1, 1): 150.0,
        (1, 2): 100.0,
        (1, 3): 100.0,
        (1, 4): 100.0,
        (1, 5): 150.0,
        (3, 6): diagonal / 2 + 100.0,
        (4, 7): diagonal,
        (5, 8): diagonal / 2 + 100.0,
        (5, 1): 200.0,
    }
    got = {divmod(int(graph.cells[n]), 9): float(a) for n, a in zip(nodes, cost, strict=True)}
    assert got == pytest.approx(expected)
    assert np.all(cost >= entry) and np.all(longest == pytest.approx(diagonal))


@pytest.mark.parametrize(
    ("budget", "best", "nested", "half"), [(1000.0, 3, 5.34, 4.41), (1200.0, 4, 7.0, 5.41)]
)
def test_half_step_bound_tighter_for_lone_road_cells(budget, best, nested, half):
    """Seven lone road cells two columns apart (flat, base at the west edge, importance 0):
    every one costs a route two 100 m steps over plain cells, not one entering step, so the
    half-step bound allows about one cell fewer per 200 m than the nested bound; both stay
    above the exhaustive optimum."""
    importance = np.zeros((5, 7))
    for rc in [(0, 2), (2, 2), (4, 2), (0, 4), (2, 4), (4, 4), (2, 6)]:
        importance[rc] = 1.0
    field = toy_field(importance)
    got = check_order(field, (2, 0), budget, 1)
    graph = land_graph(field, (2, 0), budget)
    assert got[:2] == (best, pytest.approx(nested, abs=0.01))
    assert half_bound(graph, budget, 1) == pytest.approx(half, abs=0.01)
    assert upper_bound(graph, budget, 1) == pytest.approx(half, abs=0.01)


def test_half_step_charge_of_a_pier_end():
    """A one-cell-wide strip of land, a road all along, base at its west end, B = 1000 m: the
    best route flies to the east end (5 steps) and back, coverage 6. The end cell's only
    neighbour is the road cell before it, entered twice: a = 50 + 100 m. The first road cell
    pays a whole step to the base (no candidate) and half of one to its east: 150 m."""
    land = np.zeros((3, 6), np.uint8)
    land[1, :] = 1
    field = toy_field(np.ones((3, 6)), land=land)
    best, _, _ = check_order(field, (1, 0), 1000.0, 1)
    assert best == 6.0
    graph = land_graph(field, (1, 0), 1000.0)
    nodes, *_ = nested_constraints(graph, 1000.0, 1)
    cost, _ = half_step_m(graph, nodes)
    assert cost == pytest.approx([150.0, 100.0, 100.0, 100.0, 150.0])
    assert half_bound(graph, 1000.0, 1) == pytest.approx(6.0)


def test_model_bound_counts_cells():
    """Flat 5 x 5, base in the middle (importance 0), B = 400 m: k = 4 steps, so 3 cells
    besides the base per route. Within 200 m: the 8 neighbours (importance 1) and the 4 cells
    two steps away on the axes (importance 5); the corners (9) lie 283 m away."""
    importance = np.ones((5, 5))
    importance[2, 2] = 0.0
    importance[[0, 4, 2, 2], [2, 2, 0, 4]] = 5.0
    importance[[0, 0, 4, 4], [0, 4, 0, 4]] = 9.0
    field = toy_field(importance)
    graph = land_graph(field, (2, 2), 400.0)
    assert model_bound(graph, 400.0, CELL, 1) == pytest.approx(3 * 5.0)
    assert model_bound(graph, 400.0, CELL, 2) == pytest.approx(4 * 5.0 + 2 * 1.0)
    assert model_bound(graph, 400.0, CELL, 3) == pytest.approx(4 * 5.0 + 5 * 1.0)
    assert model_bound(graph, 400.0, CELL, 0) == 0.0
    assert nested_bound(graph, 400.0, 0) == 0.0
    # One 100 m entering step among the cells >= 200 m out (400 - 200 - min(200, 100)), and
    # 300 m of entering steps in all: one 5 and two 1s. The best route films 5 + 1.
    best, nested, _ = check_order(field, (2, 2), 400.0, 1)
    assert nested == pytest.approx(7.0)
    assert best == 6.0


def test_base_alone():
    """A budget shorter than any step leaves the base only, on either bound."""
    field = flat_toy()
    graph = land_graph(field, (2, 1), 150.0)
    assert model_bound(graph, 150.0, CELL, 3) == pytest.approx(2.0)
    assert nested_bound(graph, 150.0, 3) == pytest.approx(2.0)
    with pytest.raises(ValueError):
        nested_bound(graph, -1.0, 1)


def test_gap():
    assert gap(3.0, 4.0) == pytest.approx(0.25)
    assert gap(4.0, 4.0) == 0.0
    assert gap(0.0, 0.0) == 0.0  # nothing to film: every plan is optimal


# ---------------------------------------------------------------------------- the chain LP


@st.composite
def chain_instances(draw):
    n = draw(st.integers(1, 10))
    levels = draw(st.integers(1, 5))
    value = draw(st.lists(st.floats(0, 5), min_size=n, max_size=n))
    weight = draw(st.lists(st.floats(0.5, 4), min_size=n, max_size=n))
    level = draw(st.lists(st.integers(0, levels - 1), min_size=n, max_size=n))
    # Capacities 0 or well above the LP solver's feasibility tolerance (1e-7).
    capacities = st.one_of(st.just(0.0), st.floats(0.01, 12))
    capacity = draw(st.lists(capacities, min_size=levels, max_size=levels))
    return np.array(value), np.array(weight), np.array(level), np.array(capacity)


@settings(max_examples=300, deadline=None)
@given(chain_instances())
def test_chain_lp_matches_lp_solver(instance):
    value, weight, level, capacity = instance
    rows = np.array(
        [
            [w if lv >= t else 0.0 for w, lv in zip(weight, level, strict=True)]
            for t in range(len(capacity))
        ]
    )
    solved = linprog(-value, A_ub=rows, b_ub=capacity, bounds=(0, 1), method="highs")
    assert solved.status == 0
    assert chain_lp(value, weight, level, capacity) == pytest.approx(-solved.fun, abs=1e-7)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("routes", [1, 2])
@pytest.mark.parametrize(
    ("constraints", "bound"), [(nested_constraints, nested_bound), (half_constraints, half_bound)]
)
def test_nested_bound_solves_its_lp(seed, routes, constraints, bound):
    """The greedy with the Lagrange multiplier of the cell count reaches the optimum of the
    whole LP (chain and cell count) that an LP solver finds, for the nested and the half-step
    bound's LP."""
    rng = np.random.default_rng(seed)
    importance = rng.choice([0.0, 0.5, 1.0, 2.0, 4.0], size=(15, 15), p=[0.3, 0.2, 0.2, 0.2, 0.1])
    elevation = rng.integers(0, 4, size=(15, 15)) * 30.0
    field = toy_field(importance, elevation)
    budget = float(rng.uniform(500, 1400))
    graph = land_graph(field, (7, 7), budget)
    nodes, weight, level, capacity, count = constraints(graph, budget, routes)
    value = graph.importance[nodes].astype(float)
    rows = [np.where(level >= t, weight, 0.0) for t in range(len(capacity))]
    rows.append(np.ones(len(nodes)))
    solved = linprog(
        -value, A_ub=np.array(rows), b_ub=[*capacity, count], bounds=(0, 1), method="highs"
    )
    assert solved.status == 0
    base = float(graph.importance[graph.base])
    assert bound(graph, budget, routes) == pytest.approx(base - solved.fun, abs=1e-6)


# ---------------------------------------------------------------------------- random fields


@st.composite
def tiny_fields(draw):
    rows = draw(st.integers(4, 6))
    cols = draw(st.integers(4, 6))
    cells = st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1))
    origin = draw(cells)
    land = np.array(draw(st.lists(st.booleans(), min_size=rows * cols, max_size=rows * cols)))
    land = land.reshape(rows, cols)
    land = ~land | (np.add.outer(np.arange(rows), np.arange(cols)) % 3 != 0)  # mostly land
    land[origin] = True
    elevation = np.array(
        draw(st.lists(st.integers(0, 4), min_size=rows * cols, max_size=rows * cols))
    ).reshape(rows, cols) * draw(st.sampled_from([0.0, 25.0, 70.0]))
    importance = np.zeros((rows, cols))
    for rc in draw(st.lists(cells, min_size=4, max_size=9)):
        importance[rc] = draw(st.sampled_from([0.5, 1.0, math.sqrt(2), 2.0, 3.0]))
    budget = draw(st.one_of(st.floats(0.0, 850.0), st.sampled_from([400.0, 500.0, 600.0])))
    routes = draw(st.integers(1, 2))
    return toy_field(importance, elevation, land.astype(np.uint8)), origin, budget, routes


@settings(max_examples=150, deadline=None)
@given(tiny_fields())
def test_bounds_on_random_fields(case):
    field, origin, budget, routes = case
    check_order(field, origin, budget, routes)


# ---------------------------------------------------------------------------- scale


def test_large_graph_runs():
    """About 25 000 road cells: the bound comes out, finite, below the cell-count bound."""
    rng = np.random.default_rng(7)
    size = 163
    weights = [0.0, 1.0, math.sqrt(2), 2.0]
    importance = rng.choice(weights, size=(size, size), p=[0.05] + [0.95 / 3] * 3)
    elevation = rng.integers(0, 5, size=(size, size)) * 5.0
    field = toy_field(importance, elevation)
    budget = 250 * CELL
    graph = land_graph(field, (81, 81), budget)
    assert int(((graph.importance > 0) & (2 * graph.from_base <= budget)).sum()) > 24_000
    nested = nested_bound(graph, budget, 3)
    assert 0 < nested <= model_bound(graph, budget, CELL, 3)


# ---------------------------------------------------------------------------- no client


@pytest.mark.parametrize("base_importance", [2.0, 0.0])
def test_a_base_with_no_client_plans_the_trivial_route_and_meets_its_bound(base_importance):
    """No road cell within reach: the plan is the trivial route (out to a neighbour and back),
    filming the base cell alone, which is both bounds: gap 0 in the plans table, no nan."""
    importance = np.zeros((30, 30))
    importance[15, 15] = base_importance
    importance[0, 29] = 1.0  # a road far beyond the 1 km budget's reach
    field = toy_field(importance)
    s = PlannerSettings(budget_m=1000.0, time_limit_s=30, iteration_limit=50, seed=3)
    prepared = prepare(field, (15, 15), s)
    assert prepared.clients == 0
    problems = plan_base(prepared, 2, s)
    bounds = {
        problem: (
            nested_bound(prepared.graph, 1000.0, n),
            model_bound(prepared.graph, 1000.0, CELL, n),
        )
        for problem, n in (("single", 1), ("fleet", 2))
    }
    for problem, planned in problems.items():
        (route,) = planned.routes
        check_route(
            route,
            15 * 30 + 15,
            field.land,
            field.elevation,
            CELL,
            1000.0,
            8,
            distance_m=planned.distance_m[0],
        )
        assert planned.set_coverage == pytest.approx(base_importance)
        assert bounds[problem] == pytest.approx((base_importance, base_importance))
    facts = {"clients": 0, "prepare_s": 0.0, "iteration_limit": 50, "seed": 3}
    table, _ = plans_table(7, problems, bounds, facts)
    assert list(table["problem"]) == ["single", "fleet"]
    assert (table["gap"] == 0.0).all()
    columns = ["coverage", "set_coverage", "bound", "bound_model", "gap"]
    assert table[columns].notna().all().all()


def test_a_budget_shorter_than_two_steps_flies_nothing_and_films_the_base():
    """No route fits at all: none is planned, and the set coverage is the base cell, as both
    bounds (test_base_alone) and the exhaustive search count it."""
    importance = np.zeros((5, 5))
    importance[2, 2], importance[2, 3] = 2.0, 1.0
    field = toy_field(importance)
    s = PlannerSettings(budget_m=150.0, time_limit_s=30, iteration_limit=20, seed=3)
    prepared = prepare(field, (2, 2), s)
    planned = plan_routes(prepared, 1, s)
    assert planned.routes == []
    assert planned.set_coverage == pytest.approx(2.0)
    assert nested_bound(prepared.graph, 150.0, 1) == pytest.approx(planned.set_coverage)
    assert gap(planned.set_coverage, model_bound(prepared.graph, 150.0, CELL, 1)) == 0.0


# ---------------------------------------------------------------------------- the planner's bound


def test_run_planner_reports_the_least_bound(fleet, tmp_path):
    """Parallel diagonal roads 4 columns apart: every road cell costs a route a 141 m step,
    not the 100 m of its cheapest entering step, so the half-step bound is well below the
    nested bound; the plans' bound is the least of the two and the gap is computed from it."""
    rows, cols = np.mgrid[0:25, 0:25]
    importance = ((rows - cols) % 4 == 0).astype(float)
    field = toy_field(importance)
    write_field(field, tmp_path / "field.tif")
    pd.DataFrame({"base": [1], "row": [12], "col": [12]}).to_csv(
        tmp_path / "bases.csv", index=False
    )
    pd.DataFrame({"base": [1], "drone": ["B"], "count": [2], "role": ["reconnaissance"]}).to_csv(
        tmp_path / "fleet.csv", index=False
    )
    settings = PlannerSettings(budget_m=2000.0, time_limit_s=5.0, iteration_limit=30)
    table = run_planner(
        1,
        tmp_path / "field.tif",
        tmp_path / "bases.csv",
        tmp_path / "fleet.csv",
        settings,
        tmp_path / "plans.parquet",
        tmp_path / "progress.csv",
    )
    graph = land_graph(field, (12, 12), 2000.0)
    for problem, routes in (("single", 1), ("fleet", 2)):
        row = table[table["problem"] == problem].iloc[0]
        nested, half = nested_bound(graph, 2000.0, routes), half_bound(graph, 2000.0, routes)
        assert half < nested - 1.0
        assert row["bound"] == pytest.approx(half)
        assert row["set_coverage"] <= row["bound"] + TOL
        assert row["gap"] == pytest.approx(gap(row["set_coverage"], half))
