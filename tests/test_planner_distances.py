"""A base's client distances computed once (rule compute_distances) and shared by the planner
and the campaign's sorties (docs/model.md section 9, "Graph and distances"), and the solver's
progress in the log."""

from __future__ import annotations

import logging
import subprocess
from dataclasses import replace

import numpy as np
import pytest

from dronego.errors import InputDataError
from dronego.planner.distances import base_distances, read_distances, write_distances
from dronego.planner.plan import PlannerSettings, plan_routes, prepare
from dronego.routes.graph import bounded_distances

from helpers import job_counts, toy_field, workflow_command
from validators import check_route

SIZE = 48
BASE = (24, 22)
BUDGET = 3000.0


def hilly_field(extra_roads=()):
    """A 48 x 48 field of 100 m cells with hills (no ties between path lengths), a sea inlet
    and random roads."""
    rng = np.random.default_rng(5)
    roads = {
        (int(r), int(c)): float(w)
        for r, c, w in zip(
            rng.integers(0, SIZE, 500),
            rng.integers(0, SIZE, 500),
            rng.uniform(0.5, 2, 500),
            strict=True,
        )
    }
    roads.update({cell: 1.0 for cell in extra_roads})
    sea = [(r, c) for r in range(10, 30) for c in (30, 31)]
    field = toy_field(SIZE, roads, sea=sea)
    rows, cols = np.mgrid[0:SIZE, 0:SIZE]
    hills = 40 * np.sin(rows / 5.0) * np.cos(cols / 7.0) + rng.uniform(0, 3, (SIZE, SIZE))
    return replace(field, elevation=hills.astype(np.float32))


def settings(budget_m=BUDGET, **kw):
    return PlannerSettings(
        budget_m=budget_m, time_limit_s=30, iteration_limit=200, seed=2, exact_radius_m=800.0, **kw
    )


def shared(field, budget_m=BUDGET, exact_radius_m=800.0, tmp_path=None):
    distances, _ = base_distances(field, 1, BASE, budget_m, exact_radius_m)
    if tmp_path is None:
        return distances
    write_distances(distances, tmp_path / "1.npz")
    return read_distances(tmp_path / "1.npz")


def test_shared_distances_give_the_problem_and_routes_computed_in_place(tmp_path):
    field = hilly_field()
    distances = shared(field, tmp_path=tmp_path)
    direct = prepare(field, BASE, settings())
    read = prepare(field, BASE, settings(), distances)
    assert direct.clients > 100
    np.testing.assert_array_equal(read.graph.cells[read.nodes], direct.graph.cells[direct.nodes])
    np.testing.assert_array_equal(read.distance, direct.distance)
    np.testing.assert_array_equal(read.prize, direct.prize)
    one = plan_routes(direct, 2, settings())
    two = plan_routes(read, 2, settings())
    assert [r.tolist() for r in one.routes] == [r.tolist() for r in two.routes]
    assert [p[1:] for p in one.progress] == [p[1:] for p in two.progress]


def test_a_smaller_budget_takes_its_clients_from_the_larger_ones_and_flies_within_it():
    field = hilly_field()
    distances = shared(field)
    small = settings(0.8 * BUDGET)
    direct = prepare(field, BASE, small)
    read = prepare(field, BASE, small, distances)
    cells = read.graph.cells[read.nodes]
    np.testing.assert_array_equal(cells, direct.graph.cells[direct.nodes])
    assert len(cells) < len(distances.cells)
    # every distance is a flyable path on the larger graph: at least the exact distance there,
    # and exactly it within the exact radius (the larger graph holds the smaller, so no longer
    # than an exact distance computed on the smaller one)
    exact = np.ceil(bounded_distances(read.graph, read.nodes, np.inf) * 10)
    assert (read.distance >= exact).all()
    near = direct.distance <= 800.0 * 10
    assert (read.distance[near] <= direct.distance[near]).all()
    inside = exact <= 800.0 * 10 - 1
    np.testing.assert_array_equal(read.distance[inside], exact[inside])
    planned = plan_routes(read, 2, small)
    origin = BASE[0] * SIZE + BASE[1]
    for route, length in zip(planned.routes, planned.distance_m, strict=True):
        check_route(route, origin, field.land, field.elevation, 100.0, 0.8 * BUDGET, 8, length)


@pytest.mark.parametrize(
    ("case", "message"),
    [
        ("base", "not of base 1 at row 20"),
        ("budget", "computed for routes of at most 3000 m, shorter than the 3300 m"),
        ("radius", "exact up to 800 m, not the 500 m"),
        ("elevation", "computed on another field"),
        ("roads", "road cells within reach of base 1 are not in its distances"),
    ],
)
def test_distances_of_another_base_budget_radius_or_field_are_refused(case, message, tmp_path):
    field = hilly_field()
    distances = shared(field, tmp_path=tmp_path)
    origin, wanted = BASE, settings()
    if case == "base":
        origin = (20, 20)
    elif case == "budget":
        wanted = settings(1.1 * BUDGET)
    elif case == "radius":
        wanted = replace(wanted, exact_radius_m=500.0)
    elif case == "elevation":
        field = replace(field, elevation=field.elevation + np.float32(1.0))
    else:
        road = [(BASE[0] + 3, BASE[1] + 1)]
        assert field.importance[road[0]] == 0
        field = hilly_field(road)
    with pytest.raises(InputDataError, match=message):
        prepare(field, origin, wanted, distances)


def test_a_file_that_is_not_distances_is_refused(tmp_path):
    bad = tmp_path / "1.npz"
    np.savez(bad, cells=np.arange(3))
    with pytest.raises(InputDataError, match="not a distances file"):
        read_distances(bad)


def test_the_log_follows_the_solver(caplog, monkeypatch):
    monkeypatch.setattr("dronego.planner.solver.PROGRESS_LOG_S", 0.0)
    field = hilly_field()
    s = replace(settings(), iteration_limit=400)
    prepared = prepare(field, BASE, s)
    with caplog.at_level(logging.INFO, logger="dronego.planner"):
        planned = plan_routes(prepared, 2, s)
    lines = [r.getMessage() for r in caplog.records]
    assert any(m.startswith("2 routes: start built in ") for m in lines), lines
    claims = [float(m.split("best claims ")[1].split(",")[0]) for m in lines if " solver at " in m]
    assert claims, lines
    assert claims == sorted(claims)
    done = [m for m in lines if "solver done: 400 iterations" in m]
    assert len(done) == 1, lines
    assert f"best claims {planned.claimed:.1f}" in done[0]


@pytest.mark.parametrize(
    "target", ["results/plans/1.parquet", "results/campaign/planner/pool/1.parquet"]
)
def test_plan_routes_and_plan_sorties_read_the_distances_of_their_base(target, tmp_path):
    # a dry run of config/test.yaml for one base's plans (or pool): the distances are a job of
    # their own, one for that base, which the planning job waits for
    command = workflow_command(tmp_path, extra=("--dry-run", target))
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    counts = job_counts(result.stdout + result.stderr)
    assert counts["compute_distances"] == 1, counts
    assert counts.get("plan_routes", 0) + counts.get("plan_sorties", 0) == 1, counts


def test_the_log_says_the_best_claim_at_each_checkpoint(caplog, monkeypatch):
    monkeypatch.setattr("dronego.planner.solver.PROGRESS_LOG_S", 1e9)
    s = replace(settings(), iteration_limit=100, progress_s=(1e-9,))
    prepared = prepare(hilly_field(), BASE, s)
    with caplog.at_level(logging.INFO, logger="dronego.planner"):
        plan_routes(prepared, 1, s)
    lines = [r.getMessage() for r in caplog.records if " solver at " in r.getMessage()]
    assert len(lines) == 1 and "(1 iterations)" in lines[0], lines
