"""Route combination: bit-set pair search and greedy sets against brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from dronego.analysis.combine import (
    best_pairs,
    build_route_sets,
    chosen_route_features,
    combine_base_routes,
    greedy_set,
    island_coverage,
    road_table,
)
from dronego.fleet.reconnaissance import reconnaissance_drones
from dronego.routes.geometry import route_cells
from dronego.walk.engine import simulate

from helpers import ORIGIN, settings, small_field


@pytest.fixture(scope="module")
def walks():
    field = small_field()
    result = simulate(field, ORIGIN, settings(K=12, mfd_m=3000.0), np.arange(400), seed=4)
    table = result.table.copy()
    table["route"] = [result.route(i) for i in range(len(table))]
    return field, table


def brute_force(routes, field):
    width = field.grid.width
    imp = field.importance.astype(float)
    sets = [set(route_cells(r, width).tolist()) for r in routes]
    rows = []
    for i, j in itertools.combinations(range(len(routes)), 2):
        union = sets[i] | sets[j]
        nc = sum(imp.flat[c] for c in union)
        r, c = np.divmod(np.array(sorted(union)), width)
        area = imp[r.min() : r.max() + 1, c.min() : c.max() + 1].sum()
        rows.append((nc, area, nc / area if area else 0.0))
    return rows


def test_pairs_match_brute_force(walks):
    field, table = walks
    feasible = table[table["outcome"] == "home"].nlargest(40, "coverage")
    routes = list(feasible["route"])
    got = best_pairs(build_route_sets(routes, field), road_table(field)).set_index("kind")
    rows = brute_force(routes, field)
    best_ccr = max(rows, key=lambda r: (r[2], r[0]))
    best_nc = max(rows, key=lambda r: (r[0], r[2]))
    assert got.loc["max_ccr", ["NC", "A", "CCR"]].tolist() == pytest.approx(list(best_ccr))
    assert got.loc["max_nc", ["NC", "A", "CCR"]].tolist() == pytest.approx(list(best_nc))
    assert 0 < got.loc["max_ccr", "CCR"] <= 1


def test_coverage_of_sets_equals_the_engine(walks):
    field, table = walks
    routes = list(table["route"][:50])
    sets = build_route_sets(routes, field)
    assert sets.coverage == pytest.approx(table["coverage"][:50].to_numpy())
    for i in range(5):
        union = sets.union_importance(i, np.arange(50))
        assert union[i] == pytest.approx(sets.coverage[i])


def test_greedy_set_takes_the_largest_gain_each_time(walks):
    field, table = walks
    routes = list(table[table["outcome"] == "home"].nlargest(30, "coverage")["route"])
    chosen = greedy_set(build_route_sets(routes, field), 3)
    width = field.grid.width
    imp = field.importance.astype(float)
    cells = [set(route_cells(r, width).tolist()) for r in routes]
    union, picked = set(), []
    for _ in range(3):
        gains = [
            sum(imp.flat[c] for c in union | s) if k not in picked else -1
            for k, s in enumerate(cells)
        ]
        k = int(np.argmax(gains))
        picked.append(k)
        union |= cells[k]
        assert chosen[len(picked) - 1][1] == pytest.approx(gains[k])
    values = [v for _, v in chosen]
    assert values == sorted(values)


def test_combine_base_routes_tables(walks):
    field, table = walks
    pairs, chosen, cells = combine_base_routes(table, field, ORIGIN, 3000.0, top=60, fleet_routes=2)
    assert list(pairs["kind"]) == ["max_ccr", "max_nc"]
    assert (pairs["NC"] <= pairs["A"] + 1e-9).all()
    assert (pairs["reach_normalised"] > 0).all() and (pairs["reach_normalised"] <= 1).all()
    assert len(chosen) == 2 and len(cells) == 2
    feasible = set(table.loc[table["outcome"] == "home", "walker"])
    assert set(pairs["walker_a"]) | set(pairs["walker_b"]) | set(chosen["walker"]) <= feasible


def test_chosen_route_features_and_island_coverage(walks):
    field, table = walks
    pairs, chosen, cells = combine_base_routes(table, field, ORIGIN, 3000.0, top=60, fleet_routes=2)
    features = chosen_route_features(table, pairs, chosen, field.grid, base=7)
    assert [f["role"] for f in features] == ["max_ccr_pair"] * 2 + ["max_nc_pair"] * 2 + [
        "fleet"
    ] * 2
    assert [f["order"] for f in features[4:]] == [1, 2]
    by_walker = table.set_index("walker")
    for f in features:
        assert f["base"] == 7
        assert len(f["geometry"].coords) == len(by_walker.loc[f["walker"], "route"])
        assert f["coverage"] == pytest.approx(by_walker.loc[f["walker"], "coverage"])
    union = set().union(*(c.tolist() for c in cells))
    island = island_coverage(field, union)
    expected = sum(float(field.importance.flat[c]) for c in union)
    assert island["union_NC"] == pytest.approx(expected)
    assert island["island_road_importance"] == pytest.approx(float(field.importance.sum()))
    assert island["share"] == pytest.approx(expected / float(field.importance.sum()))
    assert island_coverage(field, set())["union_NC"] == 0.0


def test_reconnaissance_drones_split_multi_role_rows():
    fleet = pd.DataFrame(
        {
            "base": [1, 1, 1, 2],
            "role": ["delivery", "reconnaissance", "delivery+reconnaissance", "reconnaissance"],
            "count": [4, 2, 2, 6],
        }
    )
    assert reconnaissance_drones(fleet, 1) == 3.0
    assert reconnaissance_drones(fleet, 2) == 6.0
    assert reconnaissance_drones(fleet, 3) == 0.0
