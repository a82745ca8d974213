"""The optimised planner (docs/model.md section 9) on toy fields with known optima.

Every planned route is checked by the independent validator of tests/validators.py (base
first and last, K8 moves, land only, 3-D length within the budget) and its coverage is
recomputed here from the field: the importance of its distinct cells.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest
import pyvrp

import dronego.planner.plan as plan_module
from dronego.errors import ConfigError
from dronego.planner.plan import (
    DISTANCE_SCALE,
    PlannerSettings,
    plan_base,
    plan_routes,
    prepare,
    starting_visits,
)

from helpers import square_loop, toy_field
from validators import check_route


def settings(budget_m, **kw):
    return PlannerSettings(budget_m=budget_m, time_limit_s=30, iteration_limit=300, seed=3, **kw)


def plan(field, base, budget_m, routes=1, **kw):
    s = settings(budget_m, **kw)
    return plan_routes(prepare(field, base, s), routes, s)


def check_planned(field, base, budget_m, planned):
    """Validate every route independently and recompute the coverages from the field."""
    origin = base[0] * field.grid.width + base[1]
    flat = field.importance.ravel().astype(float)
    for cells, length, coverage in zip(
        planned.routes, planned.distance_m, planned.coverage, strict=True
    ):
        check_route(
            cells, origin, field.land, field.elevation, 100.0, budget_m, 8, distance_m=length
        )
        assert coverage == pytest.approx(flat[np.unique(cells)].sum())
    union = np.unique(np.concatenate(planned.routes))
    assert planned.set_coverage == pytest.approx(flat[union].sum())
    return [set(np.asarray(c).tolist()) for c in planned.routes]


def flat_cells(field, cells):
    return {r * field.grid.width + c for r, c in cells}


def test_a_loop_shorter_than_the_budget_is_filmed_whole():
    loop = square_loop(5, 5, 8, 1.0)  # 28 cells, about 2.8 km round
    field = toy_field(20, loop)
    planned = plan(field, (5, 5), 4000.0)
    (cells,) = check_planned(field, (5, 5), 4000.0, planned)
    assert flat_cells(field, loop) <= cells
    assert planned.set_coverage == pytest.approx(len(loop))


def test_of_two_loops_that_do_not_both_fit_it_films_the_heavier():
    light = square_loop(2, 2, 6, 1.0)  # 20 cells
    heavy = square_loop(2, 16, 6, 2.0)  # 20 cells, weight 2
    field = toy_field(24, {**light, **heavy})
    base = (4, 12)  # 0.5 km from either loop's nearest side
    # One loop (2 km) plus the way to it and back fits; both loops (4 km + links) do not.
    budget = 3400.0
    planned = plan(field, base, budget)
    (cells,) = check_planned(field, base, budget, planned)
    assert flat_cells(field, heavy) <= cells
    assert not flat_cells(field, light) <= cells


def test_a_road_across_a_sea_inlet_is_reached_round_it_over_land():
    size = 20
    road = {(10, c): 1.0 for c in range(2, 18)}
    inlet = [(r, c) for r in range(0, 15) for c in (9, 10)]  # land only below row 15
    field = toy_field(size, road, sea=inlet)
    base = (10, 3)
    budget = 4600.0
    planned = plan(field, base, budget)
    (cells,) = check_planned(field, base, budget, planned)
    far_side = flat_cells(field, [(10, c) for c in range(11, 14)])
    assert far_side <= cells, "the road beyond the inlet is filmed"
    sea = flat_cells(field, inlet)
    assert not (cells & sea), "the route never crosses the inlet"
    rows = {c // size for c in cells}
    assert max(rows) >= 15, "it goes round the inlet's end"


def test_two_routes_on_two_far_apart_loops_take_one_each():
    west = square_loop(8, 1, 6, 1.0)
    east = square_loop(8, 23, 6, 1.0)
    field = toy_field(30, {**west, **east})
    base = (10, 14)
    budget = 4200.0  # one loop and the way there and back; never both
    planned = plan(field, base, budget, routes=2)
    routes = check_planned(field, base, budget, planned)
    assert len(routes) == 2
    west_cells, east_cells = flat_cells(field, west), flat_cells(field, east)
    assert any(west_cells <= r for r in routes) and any(east_cells <= r for r in routes)
    assert planned.set_coverage == pytest.approx(len(west) + len(east))


def test_an_iteration_limit_makes_the_plan_deterministic():
    loop = {**square_loop(3, 3, 7, 1.0), **square_loop(12, 10, 5, 2.0)}
    field = toy_field(22, loop)
    first = plan(field, (6, 9), 3000.0, routes=2)
    again = plan(field, (6, 9), 3000.0, routes=2)
    assert [r.tolist() for r in first.routes] == [r.tolist() for r in again.routes]


def test_a_reserve_leaves_the_route_shorter():
    loop = square_loop(2, 2, 12, 1.0)  # 44 cells, 4.4 km round
    field = toy_field(20, loop)
    full = plan(field, (2, 2), 5000.0)
    short = plan(field, (2, 2), 3000.0)
    check_planned(field, (2, 2), 3000.0, short)
    assert max(short.distance_m) <= 3000.0 < max(full.distance_m)
    assert short.set_coverage < full.set_coverage


@pytest.mark.parametrize(
    ("key", "value"),
    [("time_limit_s", 0), ("iteration_limit", 0), ("exact_radius_m", -1)],
)
def test_bad_settings_name_their_key(key, value):
    field = toy_field(10, square_loop(2, 2, 4, 1.0))
    with pytest.raises(ConfigError, match=f"planner.{key}"):
        prepare(field, (2, 2), PlannerSettings(budget_m=2000.0, **{key: value}))


def test_a_base_at_sea_is_an_error():
    field = toy_field(10, square_loop(2, 2, 4, 1.0), sea=[(5, 5)])
    with pytest.raises(Exception, match="row 5, column 5"):
        prepare(field, (5, 5), PlannerSettings(budget_m=2000.0))


def brute_force_best(prepared, budget):
    """The most prize any single route can collect on the solver's matrix within ``budget``
    (its units): Held-Karp over every subset of the clients."""
    n = prepared.clients
    d, prize = prepared.distance, prepared.prize
    inf = np.iinfo(np.int64).max // 4
    # length[mask][j]: shortest path base -> the clients of mask, ending at client j + 1.
    length = np.full((1 << n, n), inf, dtype=np.int64)
    for j in range(n):
        length[1 << j, j] = d[0, j + 1]
    best = 0
    for mask in range(1, 1 << n):
        for j in range(n):
            here = length[mask, j]
            if here >= inf:
                continue
            if here + d[j + 1, 0] <= budget:
                members = [k for k in range(n) if mask >> k & 1]
                best = max(best, int(prize[[k + 1 for k in members]].sum()))
            for k in range(n):
                if not mask >> k & 1:
                    step = here + d[j + 1, k + 1]
                    if step < length[mask | 1 << k, k]:
                        length[mask | 1 << k, k] = step
    return best


@pytest.mark.parametrize("case", range(12))
def test_the_start_collects_the_most_a_route_can_on_a_toy_field(case):
    """Nine scattered road cells of random importance; the budget fits about half of them."""
    rng = np.random.default_rng(case)
    cells = rng.choice(np.arange(1, 144), size=9, replace=False)
    roads = {(int(c) // 12, int(c) % 12): float(rng.integers(1, 6)) for c in cells}
    field = toy_field(12, roads)
    s = settings(2600.0)
    prepared = prepare(field, (0, 0), s)
    budget = math.floor(2600.0 * DISTANCE_SCALE)
    (visits,) = starting_visits(prepared, 1, s)
    assert len(set(visits)) == len(visits)
    stops = [0, *visits, 0]
    assert sum(prepared.distance[a, b] for a, b in itertools.pairwise(stops)) <= budget
    assert prepared.prize[visits].sum() == brute_force_best(prepared, budget)


def test_a_solver_best_that_films_less_than_the_start_gives_way_to_it(monkeypatch):
    """The solver counts the clients it visits, the flown route every cell on the way, so its
    best can film less than its start: the start is then kept. Here the solver gives back
    a route of one client."""
    loop = square_loop(5, 5, 8, 1.0)
    field = toy_field(20, loop)
    s = settings(4000.0)
    prepared = prepare(field, (5, 5), s)

    class Result:
        runtime, num_iterations = 0.1, 1

    def worse(data, *args):
        result = Result()
        result.best = pyvrp.Solution(data, [pyvrp.Route(data, [0], 0)])
        return result

    monkeypatch.setattr(plan_module, "solve", worse)
    planned = plan_routes(prepared, 1, s)
    (cells,) = check_planned(field, (5, 5), 4000.0, planned)
    assert planned.set_coverage == pytest.approx(planned.start_coverage)
    assert flat_cells(field, loop) <= cells


def test_the_base_time_limit_bounds_the_starts_too(monkeypatch):
    """plan_base: each problem's share of planner.time_limit_s bounds its start and its solver
    together, so the solver gets what the start left (here a start made to take 0.4 s of a
    1 s share), never less than MIN_SOLVER_SHARE of it; plan_routes alone gives the solver the
    whole limit."""
    import time

    loop = square_loop(5, 5, 8, 1.0)
    field = toy_field(20, loop)
    s = PlannerSettings(budget_m=4000.0, time_limit_s=3.0, seed=3)
    prepared = prepare(field, (5, 5), s)
    given = []
    real_runtime, real_start = plan_module.MaxRuntime, plan_module.starting_visits

    def runtime(seconds):
        given.append(seconds)
        return real_runtime(seconds)

    def slow_start(*args, **kwargs):
        time.sleep(0.4)
        return real_start(*args, **kwargs)

    monkeypatch.setattr(plan_module, "MaxRuntime", runtime)
    monkeypatch.setattr(plan_module, "starting_visits", slow_start)
    problems = plan_base(prepared, 2, s)  # shares: 1 s (single) and 2 s (fleet)
    assert len(given) == 2
    assert 0.1 <= given[0] <= 1.0 - 0.4
    assert 0.2 <= given[1] <= 2.0 - 0.4
    for planned in problems.values():
        assert planned.start_s >= 0.4
    given.clear()
    plan_routes(prepared, 1, replace(s, time_limit_s=1.0))
    assert given == [1.0]
