"""The planner's land graph and client distances (src/dronego/planner/graph.py) against plain
Dijkstra on the land cells, including windows whose coarse lattice holds no land cell."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra

from dronego.planner.plan import PlannerSettings, plan_routes, prepare
from dronego.routes.graph import client_distances, land_graph, lattice

from helpers import toy_field
from validators import check_route

CELL = 100.0
STEP = 5  # client_distances' default lattice step: lattice rows and columns 2, 7, 12, ...


def strip_field(size: int = 12):
    """Land only in rows 0 and 1, a road along row 0: every lattice cell (rows 2, 7, ...) is
    at sea."""
    sea = [(r, c) for r in range(2, size) for c in range(size)]
    return toy_field(size, {(0, c): 1.0 for c in range(size)}, sea)


def check_distances(graph, nodes, radius_m):
    """client_distances between ``nodes`` (graph nodes reachable from the base) are finite,
    never shorter than the over-land shortest path (plain Dijkstra on the land graph), exact
    within ``radius_m`` and never longer than the path through the base."""
    got = client_distances(graph, nodes, radius_m, CELL, lattice_step=STEP)
    true = dijkstra(graph.graph, indices=nodes)[:, nodes]
    via_base = graph.from_base[nodes][:, None] + graph.from_base[nodes][None, :]
    np.fill_diagonal(via_base, 0.0)
    assert np.isfinite(got).all()
    assert (got >= true - 1e-6).all()
    assert (got <= via_base + 1e-6).all()
    exact = true <= radius_m
    assert got[exact] == pytest.approx(true[exact])
    return got, true, via_base


def test_a_strip_with_no_lattice_cell_on_land_is_priced_through_the_base():
    field = strip_field()
    graph = land_graph(field, (1, 5), 3000.0)
    nodes, _ = lattice(graph, STEP, CELL)
    assert len(nodes) == 0, "the field is built so that no lattice cell is on land"
    clients = np.flatnonzero(graph.importance > 0)
    order = np.concatenate([[graph.base], clients[clients != graph.base]])
    got, true, via_base = check_distances(graph, order, 250.0)
    beyond = true > 250.0
    assert beyond.any()
    # with no lattice path, the only flyable path priced beyond the radius is via the base
    assert got[beyond] == pytest.approx(via_base[beyond])


def test_a_strip_with_no_lattice_cell_on_land_is_planned():
    field = strip_field()
    s = PlannerSettings(
        budget_m=1600.0, time_limit_s=30, iteration_limit=300, seed=3, exact_radius_m=250.0
    )
    planned = plan_routes(prepare(field, (1, 5), s), 1, s)
    (cells,) = planned.routes
    check_route(cells, 1 * 12 + 5, field.land, field.elevation, CELL, 1600.0, 8)
    # a closed walk from row 1 over 9 road cells spans 8 cells both ways (1.6 km) plus a
    # diagonal step off the base's row: 8 cells are the most within 1.6 km
    assert planned.set_coverage == pytest.approx(8.0)


@st.composite
def small_land(draw):
    """A random small field (8 to 14 cells a side, 50 to 90 % land), a road on a third of the
    land, and a base on land."""
    size = draw(st.integers(8, 14))
    seed = draw(st.integers(0, 2**31 - 1))
    share = draw(st.floats(0.5, 0.9))
    rng = np.random.default_rng(seed)
    land = rng.random((size, size)) < share
    road = land & (rng.random((size, size)) < 0.33)
    cells = np.argwhere(land)
    if len(cells) == 0:
        land[0, 0] = True
        cells = np.argwhere(land)
    base = tuple(int(v) for v in cells[draw(st.integers(0, len(cells) - 1))])
    sea = [tuple(rc) for rc in np.argwhere(~land)]
    roads = {tuple(int(v) for v in rc): 1.0 for rc in np.argwhere(road)}
    return toy_field(size, roads, sea), base


@settings(max_examples=60, deadline=None)
@given(small_land(), st.sampled_from([150.0, 400.0]))
def test_client_distances_on_random_small_fields(case, radius_m):
    field, base = case
    graph = land_graph(field, base, 4000.0)
    reachable = np.flatnonzero(np.isfinite(graph.from_base) & (graph.importance > 0))
    nodes = np.concatenate([[graph.base], reachable[reachable != graph.base]])
    check_distances(graph, nodes, radius_m)
