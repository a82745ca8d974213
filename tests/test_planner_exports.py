"""The planner's consumers: planned routes through the walk's route export, the zoomed maps, the
coverage-vs-time figure, the interactive map's planner entry, the flight plans of the planner's
fleet routes and the report's planner tables and sentences."""

from __future__ import annotations

import json
import runpy
from pathlib import Path

import geopandas as gpd
import numpy as np
import pandas as pd
import pytest
import shapely
from affine import Affine
from shapely.geometry import LineString

from dronego import report
from dronego.data.field import Field, write_field
from dronego.data.grid import Grid
from dronego.plots import planner as planner_plots
from dronego.plots.routes import zoom_box
from dronego.routes.columns import PLANNED_ROUTE_COLUMNS
from dronego.routes.geometry import route_lines
from dronego.routes.tables import best_routes

from helpers import ALBERS, MISSIONS, ROOT, check_plan, map_bases_and_destinations

#: Columns of a walk route export (results/routes/{experiment}/best_routes.geojson), as
#: docs/outputs.md gives them.
WALK_EXPORT = (
    "experiment base rank walker alpha beta outcome moves proposals distance_m coverage cells "
    "geometry"
).split()


def island_field(height: int = 700, width: int = 1800) -> Field:
    """A Puerto Rico sized field (700 x 1800 cells of 100 m): land inside a 2 km coast, one
    east-west road through the middle."""
    grid = Grid(
        crs=ALBERS,
        transform=Affine(100.0, 0, -100000.0, 0, -100.0, 400000.0),
        width=width,
        height=height,
    )
    land = np.zeros((height, width), np.uint8)
    land[20:-20, 20:-20] = 1
    importance = np.zeros((height, width), np.float32)
    importance[height // 2, 20:-20] = 2.0
    elevation = np.where(land == 1, 50.0, 0.0).astype(np.float32)
    return Field(grid, elevation, importance, land, land.copy())


def loop(grid: Grid, row: int, col: int, size: int) -> np.ndarray:
    """A closed K8 route of flat cell indices: a square of ``size`` cells from (row, col)."""
    cells = [(row, col + i) for i in range(size)]
    cells += [(row + i, col + size) for i in range(size)]
    cells += [(row + size, col + size - i) for i in range(size)]
    cells += [(row + size - i, col) for i in range(size + 1)]
    return np.array([r * grid.width + c for r, c in cells], dtype=np.int64)


def planned_table(grid: Grid, bases: dict[int, tuple[int, int]]) -> pd.DataFrame:
    """Planned routes in the walk shard format (results/plans/{base}.parquet): per base one
    single-route problem and a fleet problem of two routes."""
    rows = []
    for base, (row, col) in bases.items():
        walker = 0
        for problem, sizes in (("single", [12]), ("fleet", [10, 6])):
            for vehicle, size in enumerate(sizes, 1):
                route = loop(grid, row, col, size)
                rows.append(
                    {
                        "walker": walker,
                        "alpha": np.nan,
                        "beta": np.nan,
                        "outcome": "planned",
                        "moves": len(route) - 1,
                        "proposals": 0,
                        "distance_m": 400.0 * size,
                        "coverage": 2.0 * size,
                        "base": base,
                        "experiment": "planner",
                        "route": route,
                        "problem": problem,
                        "routes": len(sizes),
                        "vehicle": vehicle,
                        "set_coverage": 2.0 * sum(sizes),
                        "bound": 3.0 * sum(sizes),
                        "gap": 1 / 3,
                    }
                )
                walker += 1
    return pd.DataFrame(rows)


def walk_table(grid: Grid) -> pd.DataFrame:
    """Walkers of experiment modified from base 1: two home, one exhausted (best coverage)."""
    routes = [loop(grid, 340, 300, s) for s in (5, 8, 9)]
    return pd.DataFrame(
        {
            "walker": [0, 1, 2],
            "alpha": [0.5, 0.6, 0.7],
            "beta": [0.4, 0.5, 0.6],
            "outcome": pd.Categorical(["home", "home", "exhausted"]),
            "moves": [len(r) - 1 for r in routes],
            "proposals": [30, 40, 50],
            "distance_m": [2000.0, 3200.0, 3600.0],
            "coverage": [10.0, 16.0, 18.0],
            "base": 1,
            "experiment": "modified",
            "route": routes,
        }
    )


# --------------------------------------------------------------------------- route export


def test_best_routes_of_walks_are_unchanged_and_ignore_planned_routes():
    grid = island_field(100, 400).grid
    walks = walk_table(grid)
    out = best_routes(walks, grid, 5)
    assert out.columns.tolist() == WALK_EXPORT  # no planner column on a walk export
    assert out["walker"].tolist() == [1, 0]  # home routes only, by coverage; exhausted out
    assert out["rank"].tolist() == [1, 2]
    mixed = pd.concat([walks, planned_table(grid, {1: (300, 250)})], ignore_index=True)
    assert best_routes(mixed, grid, 5)["outcome"].tolist() == ["home", "home"]


def test_best_routes_exports_every_planned_route_per_problem():
    grid = island_field(100, 400).grid
    plans = planned_table(grid, {1: (30, 50), 2: (40, 200)})
    out = best_routes(plans, grid, len(plans), ("planned",), ("experiment", "base", "problem"))
    assert len(out) == len(plans) == 6
    assert set(PLANNED_ROUTE_COLUMNS) <= set(out.columns)
    assert out.columns.tolist()[: len(WALK_EXPORT) - 1] == WALK_EXPORT[:-1]
    fleet = out[out["problem"] == "fleet"]
    # ranked by coverage within base and problem: the fleet's rank is its vehicle number
    assert fleet["rank"].tolist() == fleet["vehicle"].tolist() == [1, 2, 1, 2]
    assert (out.loc[out["problem"] == "single", "rank"] == 1).all()
    assert (out["outcome"] == "planned").all() and out.crs.to_epsg() == 4326
    first = plans.iloc[0]
    line = out[(out["base"] == 1) & (out["problem"] == "single")].geometry.iloc[0]
    assert np.allclose(line.coords, route_lines(grid, first["route"]).coords)
    assert best_routes(plans, grid, 5).empty  # the walk's default takes no planned route


# --------------------------------------------------------------------------- zoomed maps


def test_zoom_box_holds_the_routes_and_is_a_small_part_of_the_island():
    field = island_field()
    grid = field.grid
    routes = gpd.GeoSeries(
        [route_lines(grid, loop(grid, 350, 900, 30)), route_lines(grid, loop(grid, 330, 880, 8))],
        crs="EPSG:4326",
    )
    box = zoom_box(routes, grid.crs)
    xmin, ymin, xmax, ymax = routes.to_crs(grid.crs).total_bounds
    assert box[0] < xmin and box[1] < ymin and box[2] > xmax and box[3] > ymax
    assert box[2] - box[0] < 1.5 * (xmax - xmin) and box[3] - box[1] < 1.5 * (ymax - ymin)
    gx0, gy0, gx1, gy1 = grid.bounds
    island = (gx1 - gx0) * (gy1 - gy0)
    assert (box[2] - box[0]) * (box[3] - box[1]) < 0.01 * island  # 34 of 12 600 km²
    # a tiny route gets the minimum extent, a thin one the minimum aspect
    tiny = gpd.GeoSeries([route_lines(grid, loop(grid, 350, 900, 2))], crs="EPSG:4326")
    small = zoom_box(tiny, grid.crs, min_extent_m=3000)
    assert small[2] - small[0] == pytest.approx(3000) == small[3] - small[1]
    thin = gpd.GeoSeries([LineString([(-60000.0, 360000.0), (-40000.0, 360000.0)])], crs=grid.crs)
    wide = zoom_box(thin, grid.crs, min_aspect=0.6)
    assert (wide[3] - wide[1]) == pytest.approx(0.6 * (wide[2] - wide[0]))
    with pytest.raises(ValueError):
        zoom_box(gpd.GeoSeries([], crs="EPSG:4326"), grid.crs)


@pytest.fixture
def captured(monkeypatch):
    """The figures the planner plots would save, kept open instead."""
    figures = []

    def keep(fig, path):
        figures.append(fig)
        Path(path).write_bytes(b"png")

    monkeypatch.setattr(planner_plots, "save_figure", keep)
    return figures


def map_inputs(field: Field):
    grid = field.grid
    plans = planned_table(grid, {1: (300, 200), 2: (360, 1500)})
    planned = best_routes(plans, grid, len(plans), ("planned",), ("experiment", "base", "problem"))
    walk_best = gpd.GeoDataFrame(
        {"base": [1, 2], "walker": [7, 9], "coverage": [11.0, 12.0], "distance_m": [5e3, 6e3]},
        geometry=[
            route_lines(grid, loop(grid, 290, 190, 14)),
            route_lines(grid, loop(grid, 350, 1490, 4)),
        ],
        crs="EPSG:4326",
    )
    walk_fleet = gpd.GeoDataFrame(
        {
            "base": [1, 1, 2, 2],
            "order": [1, 2, 1, 2],
            "walker": [7, 8, 9, 10],
            "coverage": [11.0, 5.0, 12.0, 4.0],
            "distance_m": [5e3, 2e3, 6e3, 1.5e3],
        },
        geometry=[
            route_lines(grid, loop(grid, r, c, s))
            for r, c, s in ((290, 190, 14), (305, 205, 3), (350, 1490, 4), (365, 1505, 2))
        ],
        crs="EPSG:4326",
    )
    bases = pd.DataFrame({"base": [1, 2], "x": [-80000.0, 50000.0], "y": [370000.0, 364000.0]})
    summary = pd.DataFrame(
        {
            "base": [1, 1, 2, 2],
            "problem": ["single", "fleet"] * 2,
            "coverage": [24.0, 32.0, 24.0, 32.0],
            "walk_coverage": [11.0, 16.0, 12.0, 16.0],
            "ratio": [24 / 11, 2.0, 2.0, 2.0],
        }
    )
    return planned, walk_best, walk_fleet, bases, summary


def test_planner_map_zooms_each_base_and_labels_every_route(tmp_path, captured):
    field = island_field()
    planned, walk_best, walk_fleet, bases, summary = map_inputs(field)
    boxes = planner_plots.plot_planner_routes(
        field,
        planned,
        walk_best,
        walk_fleet,
        bases,
        tmp_path / "map.png",
        summary=summary,
        experiment="modified",
        drone="B",
        title="Test",
    )
    assert (tmp_path / "map.png").exists()
    (fig,) = captured
    axes = np.array(fig.axes).reshape(2, 2)
    gx0, gy0, gx1, gy1 = field.grid.bounds
    for j, base in enumerate((1, 2)):
        mine = pd.concat(
            [
                frame[frame["base"] == base].to_crs(field.grid.crs).geometry
                for frame in (planned, walk_best, walk_fleet)
            ]
        )
        x0, y0, x1, y1 = mine.total_bounds
        box = boxes[j]
        assert box[0] < x0 and box[1] < y0 and box[2] > x1 and box[3] > y1
        assert (box[2] - box[0]) * (box[3] - box[1]) < 0.01 * (gx1 - gx0) * (gy1 - gy0)
        for i in range(2):  # both rows of a base share its box, in km
            assert axes[i, j].get_xlim() == pytest.approx((box[0] / 1000, box[2] / 1000))
            assert axes[i, j].get_ylim() == pytest.approx((box[1] / 1000, box[3] / 1000))
    assert boxes[0][2] < boxes[1][0]  # the two bases' boxes do not overlap
    single = [t.get_text() for t in axes[0, 0].get_legend().get_texts()]
    assert single == [
        "walk's best feasible route (walker 7): coverage 11.0, 5.0 km",
        "planner route 1: coverage 24.0, 4.8 km",
    ]
    fleet = [t.get_text() for t in axes[1, 0].get_legend().get_texts()]
    assert fleet == [
        "walk's greedy route 1 (walker 7): coverage 11.0, 5.0 km",
        "walk's greedy route 2 (walker 8): coverage 5.0, 2.0 km",
        "planner route 1: coverage 20.0, 4.0 km",
        "planner route 2: coverage 12.0, 2.4 km",
    ]
    colours = [line.get_color() for line in axes[1, 0].get_lines()]
    assert len(set(colours)) == len(colours)  # every route its own colour
    assert "base 1, single-route problem" in axes[0, 0].get_title()
    assert "ratio 2.18" in axes[0, 0].get_title()
    assert "base 2, fleet problem (2 routes)" in axes[1, 1].get_title()
    heading = fig._suptitle.get_text()
    assert "walk experiment modified" in heading and "reconnaissance drone B" in heading
    assert "roads coloured" in heading and "sea" in heading


def test_progress_figure_draws_one_solve_per_base_with_its_checkpoints(tmp_path, captured):
    rows = []
    for base, final in ((1, 30.0), (2, 50.0)):
        for problem in ("single", "fleet"):
            for t, share in ((5.0, 0.5), (15.0, 0.8), (60.0, 1.0)):
                rows.append(
                    {
                        "base": base,
                        "problem": problem,
                        "routes": 1 if problem == "single" else 2,
                        "time_s": t,
                        "set_coverage": share * final * (2 if problem == "fleet" else 1),
                        "claimed": 0.0,
                    }
                )
    progress = pd.DataFrame(rows)
    summary = pd.DataFrame(
        {
            "base": [1, 1, 2, 2],
            "problem": ["single", "fleet"] * 2,
            "walk_coverage": [20.0, 40.0, 25.0, 45.0],
            "walk_experiment": "modified",
        }
    )
    planner_plots.plot_plan_progress(progress, tmp_path / "progress.png", summary)
    (fig,) = captured
    single, fleet = fig.axes
    assert single.get_title() == "single-route problem" and fleet.get_title() == "fleet problem"
    curves = [line for line in fleet.get_lines() if line.get_marker() == "o"]
    assert [c.get_label() for c in curves] == ["base 1 (2 routes)", "base 2 (2 routes)"]
    assert list(curves[1].get_xdata()) == [5.0, 15.0, 60.0]
    assert list(curves[1].get_ydata()) == [50.0, 80.0, 100.0]
    walks = [line for line in fleet.get_lines() if line.get_linestyle() == ":"]
    assert [w.get_ydata()[0] for w in walks] == [40.0, 45.0]
    assert "one solve" in fig._suptitle.get_text()


# --------------------------------------------------------------------------- interactive map


def small_map_field() -> Field:
    grid = Grid(
        crs=ALBERS, transform=Affine(100.0, 0, 40000.0, 0, -100.0, 380000.0), width=40, height=30
    )
    land = np.ones((30, 40), np.uint8)
    importance = np.zeros((30, 40), np.float32)
    importance[15] = 2.0
    return Field(grid, np.full((30, 40), 5.0, np.float32), importance, land, land.copy())


def test_interactive_map_has_a_planner_entry_with_its_fleet_routes():
    field = small_map_field()
    bases, destinations = map_bases_and_destinations()
    line = route_lines(field.grid, loop(field.grid, 5, 5, 6))
    chosen = gpd.GeoDataFrame(
        {"base": [1], "role": ["fleet"], "walker": [4], "coverage": [9.0], "order": [1.0]},
        geometry=[line],
        crs="EPSG:4326",
    )
    plans = planned_table(field.grid, {1: (5, 5)})
    planned = best_routes(plans, field.grid, 9, ("planned",), ("experiment", "base", "problem"))
    fig = report.interactive_map(
        field, bases, destinations, {"modified": chosen}, title="t", planned=planned
    )
    names = [t.name for t in fig.data]
    assert names == [
        "base 1: fleet routes",  # modified
        "base 1: fleet routes",  # planner: the fleet problem's two routes, then the single
        "base 1: fleet routes",
        "base 1: single-route plan",
        "destinations",
        "bases",
    ]
    assert [t.visible for t in fig.data] == [True, False, False, False, True, True]
    assert [t.legendgroup for t in fig.data[1:4]] == [
        "planner/1/fleet",
        "planner/1/fleet",
        "planner/1/single",
    ]
    hover = fig.data[2].hovertemplate
    assert "experiment planner" in hover and "route 2 of the fleet set" in hover
    assert "route id 2, coverage 12.0, 2.4 km" in hover
    buttons = fig.layout.updatemenus[0].buttons
    assert [b.label for b in buttons] == ["modified", "planner"]
    assert buttons[1].args[0]["visible"] == [False, True, True, "legendonly", True, True]
    assert buttons[0].args[0]["visible"] == [True, False, False, False, True, True]
    with pytest.raises(ValueError, match="planner"):
        report.interactive_map(field, bases, destinations, {"planner": chosen}, planned=planned)
    alone = report.interactive_map(field, bases, destinations, {"modified": chosen})
    assert len(alone.data) == 3 and not alone.layout.updatemenus  # unchanged without planned


# --------------------------------------------------------------------------- missions


def run_export_missions(tmp_path: Path, field: Field, plans: pd.DataFrame, fleet_routes, **extra):
    """workflow/scripts/export_missions.py with a snakemake object of the given params and
    wildcards (``extra``: input, params, wildcards as dicts; input adds to the usual)."""
    from snakemake.iocontainers import Namedlist

    write_field(field, tmp_path / "field.tif")
    shard = tmp_path / "1.parquet"
    plans.to_parquet(shard, index=False)
    fleet_routes.to_csv(tmp_path / "fleet_routes.csv", index=False)
    tables = ROOT / "config" / "fleet"
    out = tmp_path / "missions"
    snakemake = type(
        "Snakemake",
        (),
        {
            "input": Namedlist(
                fromdict={
                    "drones": str(tables / "drones.csv"),
                    "bays": str(tables / "bays.csv"),
                    "packages": str(tables / "packages.csv"),
                    "container": str(tables / "container.csv"),
                    "shards": [str(shard)],
                    "fleet_routes": str(tmp_path / "fleet_routes.csv"),
                    "field": str(tmp_path / "field.tif"),
                    **extra.get("input", {}),
                }
            ),
            "output": Namedlist(fromdict={"missions": str(out)}),
            "params": Namedlist(fromdict={"missions": MISSIONS, **extra.get("params", {})}),
            "wildcards": Namedlist(fromdict=extra.get("wildcards", {})),
            "log": Namedlist(fromdict={"log": str(tmp_path / "missions.log")}),
        },
    )()
    runpy.run_path(
        str(ROOT / "workflow" / "scripts" / "export_missions.py"),
        init_globals={"snakemake": snakemake},
    )
    return out


def planner_fleet_routes(plans: pd.DataFrame) -> pd.DataFrame:
    """results/plans/fleet_routes.csv of base 1's fleet problem in ``plans`` (two routes), as
    summarise_plans writes it."""
    fleet = plans[plans["problem"] == "fleet"]
    return pd.DataFrame(
        {
            "experiment": "planner",
            "base": 1,
            "order": fleet["vehicle"].to_numpy(),
            "walker": fleet["walker"].to_numpy(),
            "coverage": fleet["coverage"].to_numpy(),
            "union_NC": [20.0, 32.0],
            "reach_normalised": np.nan,
        }
    )


def test_missions_are_written_for_the_planners_fleet_routes(tmp_path):
    field = small_map_field()
    plans = planned_table(field.grid, {1: (5, 5)})
    fleet_routes = planner_fleet_routes(plans)
    out = run_export_missions(
        tmp_path, field, plans, fleet_routes, params={"experiment": "planner"}
    )
    assert sorted(p.name for p in out.iterdir()) == [
        "base_1_sortie_1.plan",
        "base_1_sortie_2.plan",
        "plans.csv",
        "routes.geojson",
        "routes.kml",
    ]
    table = pd.read_csv(out / "plans.csv").set_index("plan")
    for sortie, walker in ((1, 1), (2, 2)):
        name = f"base_1_sortie_{sortie}.plan"
        plan = json.loads((out / name).read_text())
        route = np.asarray(plans.set_index("walker").loc[walker, "route"])
        flight = check_plan(plan, field, route, 50.0, speed_ms=20.0)
        row = table.loc[name]
        assert row["items"] == len(plan["mission"]["items"]) == row["waypoints"] + 2
        assert row["cells"] == len(route) and row["sortie"] == sortie
        assert row["length_m"] == pytest.approx(flight.length_m, abs=0.05)
        assert row["speed_ms"] == 20.0 and row["fenced_zones"] == 0
    sorties = gpd.read_file(out / "routes.geojson")
    assert (sorties["experiment"] == "planner").all()
    assert sorties["walker"].tolist() == [1, 2]
    assert sorties["distance_m"].tolist() == [4000.0, 2400.0]
    assert "experiment planner, base 1, sortie 1" in (out / "routes.kml").read_text()
    # the walk's rule: no params.experiment, the name from the wildcard
    (tmp_path / "walk").mkdir()
    walk = run_export_missions(
        tmp_path / "walk",
        field,
        plans,
        fleet_routes.assign(experiment="modified"),
        wildcards={"experiment": "modified"},
    )
    assert "experiment modified, base 1" in (walk / "routes.kml").read_text()


# --------------------------------------------------------------------------- report


def test_missions_fence_the_no_fly_zones(tmp_path):
    field = small_map_field()
    t = field.grid.transform
    corner = shapely.box(t.c, t.f - 300.0, t.c + 300.0, t.f)  # the 3 x 3 cells top left
    zones = gpd.GeoDataFrame({"name": ["helipad"]}, geometry=[corner], crs=ALBERS)
    zones.to_crs("EPSG:4326").to_file(tmp_path / "zones.geojson", driver="GeoJSON")
    field.no_fly[:3, :3] = 1
    field.land[:3, :3] = 0
    plans = planned_table(field.grid, {1: (5, 5)})
    fleet_routes = planner_fleet_routes(plans)
    out = run_export_missions(
        tmp_path,
        field,
        plans,
        fleet_routes,
        input={"no_fly": str(tmp_path / "zones.geojson")},
        params={"experiment": "planner"},
    )
    assert (pd.read_csv(out / "plans.csv")["fenced_zones"] == 1).all()
    to_lonlat = gpd.GeoSeries([corner], crs=ALBERS).to_crs("EPSG:4326").iloc[0]
    expected = {(round(lat, 7), round(lon, 7)) for lon, lat in to_lonlat.exterior.coords}
    for name in ("base_1_sortie_1.plan", "base_1_sortie_2.plan"):
        (fence,) = json.loads((out / name).read_text())["geoFence"]["polygons"]
        assert fence["inclusion"] is False and len(fence["polygon"]) == 4
        assert {(round(lat, 7), round(lon, 7)) for lat, lon in fence["polygon"]} == expected


def summary_table() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "base": [2, 2, 1, 1],
            "problem": ["fleet", "single", "fleet", "single"],
            "routes": [2, 1, 3, 1],
            "coverage": [300.0, 150.0, 90.0, 50.0],
            "reach_importance": 1000.0,
            "reach_normalised": [0.3, 0.15, 0.09, 0.05],
            "bound": [400.0, 160.0, 100.0, 50.0],
            "bound_model": 900.0,
            "gap": [0.25, 0.0625, 0.1, 0.0],
            "walk_experiment": "modified",
            "walk_coverage": [200.0, 100.0, 90.0, 49.99],
            "walk_reach_normalised": [0.2, 0.1, 0.09, 0.04999],
            "ratio": [1.5, 1.5, 1.0, 50 / 49.99],  # 1.0002: equal, within the tolerance
            "wall_s": [60.0, 20.0, 60.0, 10.0],
            "iterations": 100,
            "time_limit_s": 60.0,
            "claimed": 1.0,
        }
    )


def test_planner_table_orders_bases_and_problems_and_names_the_walk():
    out = report.planner_table(summary_table())
    assert out["base"].tolist() == [1, 1, 2, 2]
    assert out["problem"].tolist() == ["single", "fleet"] * 2
    assert "walk (modified): best route / greedy set" in out.columns
    assert "ratio planner / walk" in out.columns and "gap to the bound" in out.columns
    assert "claimed" not in out.columns and "bound_model" not in out.columns


def test_planner_sentence_says_experiment_drone_population_and_ratio():
    fleet = pd.DataFrame(
        {
            "base": [1, 1, 2, 2],
            "drone": ["B", "H", "F", "B"],
            "role": ["delivery+reconnaissance", "tethered", "delivery", "reconnaissance"],
            "count": [4, 2, 1, 2],
        }
    )
    text = report.planner_sentence(summary_table(), fleet, {"walkers_per_base": 10000})
    assert "walk experiment **modified** (10,000 walkers per base)" in text
    assert "reconnaissance drone B (bases 1, 2)" in text
    assert (
        "with one route per base, the planner's set coverage is **1.00 to 1.50 times** the walk's "
        "best feasible single route (higher at 1, equal at 1, lower at 0 of 2 bases" in text
    )
    assert "each base's fleet (2 to 3 routes)" in text
    assert "union coverage of the walk's greedy fleet set" in text
    assert "gap to the planner's upper bound 10 to 25 %" in text


def test_progress_sentence_gives_shares_of_the_same_solve():
    rows = []
    # base 1: checkpoints 5, 15 and 60 s, the final row at 60 s too; base 2 ends at 31 s
    for base, shares, final_t in ((1, (0.5, 0.9, 1.0), 60.0), (2, (0.7, 1.0), 31.0)):
        for problem in ("fleet", "single"):
            times = [5.0, 15.0, 60.0][: len(shares)]
            for t, share in zip(times, shares, strict=True):
                rows.append((base, problem, t, 100.0 * share))
            rows.append((base, problem, final_t, 100.0))
    progress = pd.DataFrame(rows, columns=["base", "problem", "time_s", "set_coverage"])
    text = report.progress_sentence(progress)
    assert text.startswith("Each line is **one solve**, observed at 5, 15 s of solver time")
    assert (
        "single-route problem: 50 to 70 % of the final set coverage at 5 s, 90 to 100 % at "
        "15 s, the final at 31 to 60 s; fleet problem:" in text
    )
