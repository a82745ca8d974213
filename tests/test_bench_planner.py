"""The planner benchmarks (``python -m dronego.bench planner`` and ``... planner-scale``): their
arithmetic (best-known values, spread over runs, overhead share, the dense matrices' memory)
and both commands on a toy run."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from dronego.bench.figures import (
    STAGE_BYTES,
    against_best,
    best_known,
    clients_fitting,
    dense_peak_bytes,
    format_spread,
    overhead_share,
    spread,
)
from dronego.bench.scale import base_bbox, count_clients
from dronego.bench.solvers import _search_seconds
from dronego.planner.plan import PlannerSettings, prepare

from helpers import square_loop, toy_field


def test_best_known_values_are_issue_22s_per_problem_and_base():
    assert best_known("single", 1) == 514.3
    assert best_known("single", 3) == 938.0
    assert best_known("fleet", 2) == 1203.0
    assert best_known("fleet", 3) == 1647.0
    assert math.isnan(best_known("single", 4))
    assert math.isnan(best_known("triple", 1))


def test_coverage_against_the_best_known_is_a_share_and_nan_without_one():
    assert against_best(469.0, 938.0) == pytest.approx(0.5)
    assert math.isnan(against_best(469.0, math.nan))
    assert math.isnan(against_best(469.0, 0.0))


def test_overhead_share_is_the_time_outside_the_solver_over_the_solvers():
    # the morning's base 1: 95 s of job for 20 + 40 s of solver time
    assert overhead_share(95.0, [20.0, 40.0]) == pytest.approx(35.0 / 60.0)
    assert overhead_share(60.0, [60.0]) == 0.0
    assert math.isnan(overhead_share(5.0, []))


def test_spread_over_runs_is_min_median_max_without_nans():
    assert spread([3.0, 1.0, 2.0]) == (1.0, 2.0, 3.0)
    assert spread([4.0, 1.0, math.nan, 2.0, 3.0]) == (1.0, 2.5, 4.0)
    assert spread([10.0, 1.0, 2.0]) == (1.0, 2.0, 10.0)  # the median, not the mean
    assert all(math.isnan(v) for v in spread([math.nan]))
    assert format_spread([2.0, 1.0, 3.0]) == "2.0 [1.0, 3.0]"
    assert format_spread([0.25], 2) == "0.25"


def test_the_dense_matrices_peak_at_32_bytes_per_client_pair_with_the_base():
    # the decimetres, zero durations and PyVRP's two int64 copies alive at once
    assert max(STAGE_BYTES.values()) == 32
    assert dense_peak_bytes(6675) == 32 * 6676**2
    assert dense_peak_bytes(0) == 32


@pytest.mark.parametrize("memory", [24e9, 6 * 2**30, 1e6, 100.0])
def test_clients_fitting_is_the_largest_count_whose_matrices_fit(memory):
    n = clients_fitting(memory)
    assert dense_peak_bytes(n) <= memory < dense_peak_bytes(n + 1)


def test_count_clients_is_the_number_of_clients_prepare_gives_the_solver():
    roads = square_loop(2, 2, 8, 1.0) | square_loop(14, 14, 10, 2.0)
    field = toy_field(30, roads, sea=[(10, c) for c in range(0, 12)])
    for origin, budget_m in (((2, 2), 2500.0), ((2, 2), 6000.0), ((5, 20), 4000.0)):
        settings = PlannerSettings(budget_m=budget_m, iteration_limit=1)
        assert count_clients(field, origin, budget_m) == prepare(field, origin, settings).clients


@pytest.mark.parametrize("lat", [18.2985, 60.0, -45.0])
def test_a_base_bbox_holds_every_point_within_its_radius(lat):
    lon, radius = -66.785, 26_333.5
    west, south, east, north = base_bbox(lon, lat, radius)
    metres_per_degree = math.pi * 6_371_000.0 / 180.0
    for bearing in np.linspace(0.0, 2 * math.pi, 72, endpoint=False):
        dlat = radius * math.cos(bearing) / metres_per_degree
        point_lat = lat + dlat
        dlon = radius * math.sin(bearing) / (metres_per_degree * math.cos(math.radians(point_lat)))
        assert west < lon + dlon < east and south < point_lat < north


def test_the_search_seconds_of_a_base_are_starts_and_solves_a_shared_one_once():
    two = pd.DataFrame(
        {
            "problem": ["single", "fleet", "fleet"],
            "routes": [1, 2, 2],
            "start_s": [5.0, 8.0, 8.0],
            "solve_s": [15.0, 32.0, 32.0],
        }
    )
    assert _search_seconds(two) == 60.0
    one = pd.DataFrame(
        {
            "problem": ["single", "fleet"],
            "routes": [1, 1],
            "start_s": [9.0, 9.0],
            "solve_s": [51.0, 51.0],
        }
    )
    assert _search_seconds(one) == 60.0


@pytest.fixture
def toy_run(tmp_path):
    """A run's planner inputs on a toy field: one base on a road loop, two drones."""
    from dronego.data.field import write_field

    field = toy_field(24, square_loop(4, 4, 10, 1.0) | square_loop(15, 15, 8, 2.0))
    results = tmp_path / "results"
    (results / "field").mkdir(parents=True)
    (results / "bases").mkdir()
    (results / "fleet").mkdir()
    write_field(field, results / "field" / "field.tif")
    t = field.grid.transform
    pd.DataFrame(
        {
            "base": [1],
            "row": [4],
            "col": [4],
            "x": [t.c + 4.5 * t.a],
            "y": [t.f + 4.5 * t.e],
            "lon": [-66.0],
            "lat": [18.0],
        }
    ).to_csv(results / "bases" / "bases.csv", index=False)
    pd.DataFrame({"base": [1], "drone": ["B"], "role": ["reconnaissance"], "count": [2]}).to_csv(
        results / "fleet" / "fleet.csv", index=False
    )
    return results


def test_the_planner_benchmark_prints_each_figure_over_its_runs(capsys, root, toy_run):
    from dronego.bench import main

    main(["planner", "--root", str(root), "--results", str(toy_run), "--iteration-limit", "20"])
    main(
        [
            "planner",
            "--root",
            str(root),
            "--results",
            str(toy_run),
            "--iteration-limit",
            "20",
            "--runs",
            "2",
        ]
    )
    out = capsys.readouterr().out
    assert "load average" in out and "no walk in these results" in out
    rows = [line.split() for line in out.splitlines() if line.split()[:1] == ["1"]]
    # one run: single values; two runs: median [min, max]
    assert [row[1] for row in rows] == ["single", "fleet", "single", "fleet"]
    assert "overhead" in rows[0] and "[" not in " ".join(rows[0])
    assert "[" in " ".join(rows[2])
    # the best known of base 1 (Puerto Rico's) is printed beside the coverage
    assert rows[0][4] == "514.3" and rows[1][4] == "909.0"


def test_the_planner_scale_benchmark_counts_estimates_and_plans_the_cases(
    capsys, root, toy_run, tmp_path
):
    from dronego.bench import main

    main(
        [
            "planner-scale",
            "--root",
            str(root),
            "--results",
            str(toy_run),
            "--out",
            str(tmp_path / "bench"),
            "--run-bases",
            "1",
            "--cases",
            "today",
            "2x-mfd",
            "--iteration-limit",
            "20",
            "--memory-cap",
            "4",
        ]
    )
    out = capsys.readouterr().out
    rows = {
        " ".join(line.split()[1:3]): line.split()
        for line in out.splitlines()
        if line.split()[:1] == ["1"]
    }
    assert set(rows) == {"today 100", "2x MFD"}
    today = rows["today 100"]
    # base, case, cell m, km, clients (every road cell of the two loops but the base's)
    assert today[4] == str(36 + 28 - 1)
    # the figures of a planned case: times, peak memory, single and fleet coverage
    assert "failed" not in out and len(today) > 10


def test_the_planner_benchmark_sets_the_plans_beside_the_runs_walk(capsys, root, toy_run):
    from dronego.bench import main

    (toy_run / "walks" / "modified").mkdir(parents=True)
    (toy_run / "combine" / "modified").mkdir(parents=True)
    pd.DataFrame({"base": [1], "best_coverage_feasible": [4.0]}).to_csv(
        toy_run / "walks" / "modified" / "summary.csv", index=False
    )
    pd.DataFrame({"base": [1, 1], "order": [2, 1], "union_NC": [8.0, 5.0]}).to_csv(
        toy_run / "combine" / "modified" / "fleet_routes.csv", index=False
    )
    main(["planner", "--root", str(root), "--results", str(toy_run), "--iteration-limit", "20"])
    out = capsys.readouterr().out
    rows = {line.split()[1]: line.split() for line in out.splitlines() if line[:4] == "   1"}
    for problem, walk in (("single", 4.0), ("fleet", 8.0)):  # the set's last union
        row = rows[problem]
        coverage = float(row[row.index("coverage") + 1])
        assert float(row[row.index("walk") + 1]) == walk
        assert float(row[row.index("ratio") + 1]) == pytest.approx(coverage / walk, abs=0.01)
    assert "against the walk: single route min ratio" in out
