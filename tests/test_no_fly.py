"""No-fly zones (config ``field.no_fly``, docs/model.md section 11): the cells a zone polygon
touches leave the land, the walk, the planner and the reach never enter them, and the field
summary counts them.

Expected cells are found here with shapely (every grid cell's square that the polygon
intersects), not with the rasteriser under test.
"""

from __future__ import annotations

import json

import geopandas as gpd
import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon, box

from dronego.data.field import build_field, close_no_fly, field_summary
from dronego.data.grid import grid_for_bounds
from dronego.data.no_fly import mask_polygons, rasterize_no_fly, read_no_fly
from dronego.errors import InputDataError
from dronego.planner.plan import PlannerSettings, plan_routes, prepare
from dronego.routes.reach import reach_cells
from dronego.walk.engine import simulate
from dronego.walk.reference import assert_agrees, reference_batch, summary

from helpers import (
    ALBERS,
    ROOT,
    WEIGHTS,
    field_settings,
    map_bases_and_destinations,
    settings,
    toy_field,
    write_tile,
)


def touched_cells(polygon: shapely.Geometry, grid) -> np.ndarray:
    """Boolean mask of the cells whose square intersects ``polygon`` (grid CRS)."""
    t = grid.transform
    out = np.zeros(grid.shape, dtype=bool)
    for r in range(grid.height):
        for c in range(grid.width):
            x0, y1 = t.c + c * t.a, t.f + r * t.e
            out[r, c] = polygon.intersects(box(x0, y1 + t.e, x0 + t.a, y1))
    return out


def centre_cells(polygon: shapely.Geometry, grid) -> np.ndarray:
    """Boolean mask of the cells whose centre lies inside ``polygon`` (grid CRS)."""
    xs, ys = grid.centres()
    return shapely.contains_xy(polygon, xs, ys)


# A triangle on a 20 x 20 grid of 100 m cells (Albers), edges off the cell boundaries: many
# cells it touches do not have their centre inside it.
GRID = grid_for_bounds((0, 0, 2000, 2000), 100.0, 0, ALBERS)
TRIANGLE = Polygon([(330, 420), (1470, 610), (760, 1530)])


@pytest.mark.parametrize("crs", ["EPSG:4326", "EPSG:3857", ALBERS])
def test_every_cell_a_zone_touches_is_marked_in_any_crs(crs):
    zones = gpd.GeoDataFrame(
        {"zone": ["T"]}, geometry=gpd.GeoSeries([TRIANGLE], crs=ALBERS).to_crs(crs), crs=crs
    )
    mask, counts = rasterize_no_fly(zones, GRID)
    # The triangle back in the grid CRS (a few mm off after the round trip through lon/lat).
    back = zones.to_crs(ALBERS).geometry.iloc[0]
    expected = touched_cells(back, GRID)
    assert (expected & ~centre_cells(back, GRID)).sum() > 10  # all_touched matters here
    assert np.array_equal(mask == 1, expected)
    assert counts == [{"zone": "T", "cells": int(expected.sum())}]
    # The maps' outlines of those cells cover exactly them.
    (outline,) = mask_polygons(mask, GRID)
    assert outline.area == pytest.approx(expected.sum() * 100.0**2)


def test_a_zone_outside_the_grid_is_warned_of_by_name(caplog):
    far = box(50_000, 50_000, 51_000, 51_000)
    zones = gpd.GeoDataFrame({"zone": ["T", "far away"]}, geometry=[TRIANGLE, far], crs=ALBERS)
    with caplog.at_level("WARNING", logger="dronego.data.no_fly"):
        mask, counts = rasterize_no_fly(zones, GRID)
    assert counts[1] == {"zone": "far away", "cells": 0}
    assert [r.getMessage() for r in caplog.records] == [
        "no-fly zone far away lies wholly outside the field grid: it changes nothing"
    ]
    assert np.array_equal(mask == 1, touched_cells(TRIANGLE, GRID))


def test_read_no_fly_labels_zones_and_names_a_file_without_polygons(tmp_path):
    zones = read_no_fly(ROOT / "config" / "test" / "no_fly.geojson")
    assert zones.crs == "EPSG:4326" and len(zones) == 2
    assert zones["zone"].iloc[0].startswith("SIG Isla Grande airport")
    lines = tmp_path / "lines.geojson"
    gpd.GeoDataFrame(geometry=[LineString([(0, 0), (1, 1)])], crs="EPSG:4326").to_file(lines)
    with pytest.raises(InputDataError, match=f"field.no_fly {lines}: expected polygons only"):
        read_no_fly(lines)


# ---------------------------------------------------------------------------- the field


def island(tmp_path):
    """Inputs of build_field: one DEM tile (a plane above 0 m: land everywhere) and two roads
    crossing at (-66.15, 18.35)."""
    tile = write_tile(tmp_path / "t.tif", -66.2, 18.4)
    roads = gpd.GeoDataFrame(
        {"highway": ["primary", "motorway"]},
        geometry=[
            LineString([(-66.19, 18.35), (-66.11, 18.35)]),
            LineString([(-66.15, 18.31), (-66.15, 18.39)]),
        ],
        crs="EPSG:4326",
    )
    return field_settings((-66.2, 18.3, -66.1, 18.4)), [tile], roads


def test_build_field_closes_every_touched_cell_and_counts_them(tmp_path):
    settings_, tiles, roads = island(tmp_path)
    open_field, _ = build_field(settings_, tiles=tiles, roads=roads)
    # A zone over the crossing, given in Web Mercator.
    zone = gpd.GeoSeries([box(-66.157, 18.343, -66.141, 18.356)], crs="EPSG:4326")
    zones = gpd.GeoDataFrame({"zone": ["crossing"]}, geometry=zone.to_crs("EPSG:3857"))
    field, diagnostics = build_field(settings_, tiles=tiles, roads=roads, no_fly=zones)
    inside = touched_cells(zones.to_crs(field.grid.crs).geometry.iloc[0], field.grid)
    assert np.array_equal(field.no_fly == 1, inside)
    assert (field.land[inside] == 0).all() and (field.importance[inside] == 0).all()
    # Everything else is the field without the zone; elevation is kept everywhere.
    assert np.array_equal(field.land[~inside], open_field.land[~inside])
    assert np.array_equal(field.importance[~inside], open_field.importance[~inside])
    assert np.array_equal(field.elevation, open_field.elevation)
    assert (open_field.no_fly == 0).all()
    roads_taken = inside & (open_field.importance > 0)
    assert roads_taken.sum() > 10  # both roads cross the zone
    summary = field_summary(field, WEIGHTS, diagnostics)
    taken = float(open_field.importance[inside].sum())
    assert summary["no_fly"] == {
        "zones": [{"zone": "crossing", "cells": int(inside.sum())}],
        "cells": int(inside.sum()),
        "land_cells": int(inside.sum()),
        "road_cells": int(roads_taken.sum()),
        "road_importance": pytest.approx(taken, abs=1e-3),
        "road_importance_share": pytest.approx(taken / open_field.importance.sum(), abs=1e-6),
    }
    assert summary["land_cells"] == int(open_field.land.sum() - inside.sum())
    json.dumps(summary)  # the summary is written as JSON
    # Without zones the block is there, empty.
    assert field_summary(open_field, WEIGHTS, build_field(settings_, tiles=tiles, roads=roads)[1])[
        "no_fly"
    ] == {
        "zones": [],
        "cells": 0,
        "land_cells": 0,
        "road_cells": 0,
        "road_importance": 0.0,
        "road_importance_share": 0.0,
    }


# ---------------------------------------------------------------------------- toy fields

SIZE = 30
ROW = 15  # the only road: row 15, columns 2 to 27
ROAD = {(ROW, c): 1.0 for c in range(2, SIZE - 2)}
BASE = (ROW, 10)


def zone_field(rows: range, cols: range):
    """:func:`~helpers.toy_field` with its one road and the cells ``rows`` x ``cols`` closed
    by a no-fly zone."""
    mask = np.zeros((SIZE, SIZE), np.uint8)
    mask[rows.start : rows.stop, cols.start : cols.stop] = 1
    return close_no_fly(toy_field(SIZE, ROAD), mask)


def route_rowcols(cells):
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), SIZE)
    return rows, cols


def overflown(cells) -> set[tuple[int, int]]:
    """The cells a route flies over: its cells and the middle cell of every two-cell move."""
    rows, cols = route_rowcols(cells)
    two = (np.abs(np.diff(rows)) == 2) | (np.abs(np.diff(cols)) == 2)
    mid_rows = ((rows[:-1] + rows[1:]) // 2)[two]
    mid_cols = ((cols[:-1] + cols[1:]) // 2)[two]
    return set(zip(rows.tolist(), cols.tolist(), strict=True)) | set(
        zip(mid_rows.tolist(), mid_cols.tolist(), strict=True)
    )


def walk_routes(field, K, walkers=1500):
    result = simulate(field, BASE, settings(K=K, mfd_m=3000.0), np.arange(walkers), seed=4)
    return [result.route(i) for i in range(len(result.table))]


@pytest.mark.parametrize("K", [8, 12])
def test_walks_stop_short_of_a_zone_across_the_whole_field(K):
    """A one-cell-wide zone across every row at column 16: no walk enters it or flies over it
    with a two-cell move, so none gets beyond it."""
    open_routes = walk_routes(toy_field(SIZE, ROAD), K)
    assert max(route_rowcols(r)[1].max() for r in open_routes) > 17  # they would go east
    field = zone_field(range(0, SIZE), range(16, 17))
    for route in walk_routes(field, K):
        assert all(c < 16 for _, c in overflown(route))


@pytest.mark.parametrize("K", [8, 12])
def test_walks_go_round_a_zone_across_the_road(K):
    """A 3 x 1 block across the road: walks reach the road beyond it only round it."""
    field = zone_field(range(ROW - 1, ROW + 2), range(16, 17))
    closed = {(int(r), int(c)) for r, c in zip(*np.nonzero(field.no_fly), strict=True)}
    beyond = 0
    for route in walk_routes(field, K):
        assert not overflown(route) & closed
        rows, cols = route_rowcols(route)
        beyond += bool(((rows == ROW) & (cols >= 17)).any())
    assert beyond > 0


def plan(field, budget_m):
    s = PlannerSettings(budget_m=budget_m, time_limit_s=20, iteration_limit=200, seed=3)
    return plan_routes(prepare(field, BASE, s), 1, s)


def test_planned_routes_go_round_a_zone_across_the_road():
    field = zone_field(range(ROW - 1, ROW + 2), range(16, 17))
    (route,) = plan(field, 6000.0).routes
    rows, cols = route_rowcols(route)
    assert (field.no_fly[rows, cols] == 0).all() and (field.land[rows, cols] == 1).all()
    # The whole road outside the zone fits in the budget with the detour: it is filmed.
    east = {(ROW, c) for c in range(17, SIZE - 2)}
    assert east <= set(zip(rows.tolist(), cols.tolist(), strict=True))


def test_planned_routes_and_the_reach_stop_at_a_zone_across_the_whole_field():
    field = zone_field(range(0, SIZE), range(16, 17))
    width = SIZE
    (route,) = plan(field, 5000.0).routes
    assert route_rowcols(route)[1].max() < 16
    east = {ROW * width + c for c in range(16, SIZE - 2)}
    assert east <= set(reach_cells(toy_field(SIZE, ROAD), BASE, 5000.0).tolist())
    reach = set(reach_cells(field, BASE, 5000.0).tolist())
    assert not reach & east  # the zone cell and the road behind it are out of reach
    assert {ROW * width + c for c in range(2, 16)} <= reach


def test_engine_agrees_with_the_reference_beside_a_zone():
    """K12 walks beside a one-cell-wide zone across the field, two cells east of the base (its
    two-cell moves over the zone refused): the engine and the literal reference agree
    (outcome shares, mean coverage, moves, distance, proposals within 4 standard errors)."""
    field = zone_field(range(0, SIZE), range(12, 13))
    s = settings(K=12, mfd_m=2000.0)
    engine = simulate(field, BASE, s, np.arange(20000), seed=7).table
    n_ref = 2000
    ref = summary(
        reference_batch(
            field,
            BASE,
            s.K,
            engine["alpha"][:n_ref],
            engine["beta"][:n_ref],
            s.mfd_m,
            s.decay,
            s.max_proposals,
            seed=99,
        )
    )
    assert_agrees(engine, ref)


# ---------------------------------------------------------------------------- real data


def test_the_example_zones_on_the_test_field(mirror, tmp_path):
    """config/test/no_fly.geojson on the field of config/test.yaml's region built from the
    mirror: both zones close the cells they touch, the test destinations lie outside them,
    one moved into the airport's zone is an error naming it, and the quick-look map draws
    both outlines."""
    import matplotlib.pyplot as plt
    import yaml

    from dronego.data.destinations import locate_destinations, read_destinations
    from dronego.data.field import FieldSettings
    from dronego.data.no_fly import zone_masks
    from dronego.plots.common import draw_no_fly, field_axes

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    bbox = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())["region"]["bbox"]
    zones = read_no_fly(ROOT / "config" / "test" / "no_fly.geojson")
    field, diagnostics = build_field(
        FieldSettings.from_config(config["field"], bbox),
        tiles=sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
        roads=gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg", bbox=tuple(bbox)),
        land=gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
        contours=gpd.read_file(
            mirror / "elevation/contours/contprl010a_contours.gpkg", bbox=tuple(bbox)
        ),
        no_fly=zones,
    )
    block = diagnostics["no_fly"]
    expected = np.zeros(field.grid.shape, bool)
    for polygon in zones.to_crs(field.grid.crs).geometry:
        expected |= touched_cells(polygon, field.grid)
    assert np.array_equal(field.no_fly == 1, expected)
    assert [z["zone"] for z in block["zones"]] == list(zones["zone"])
    assert all(z["cells"] > 10 for z in block["zones"])
    assert block["cells"] == int(expected.sum()) and block["land_cells"] > 0
    assert block["road_cells"] > 0 and 0 < block["road_importance_share"] < 0.05
    assert (field.land[expected] == 0).all() and (field.importance[expected] == 0).all()
    table = read_destinations(ROOT / "config" / "test" / "destinations.csv")
    labelled = list(zip(zones["zone"], zone_masks(zones, field.grid), strict=True))
    located = locate_destinations(
        table, field.grid, field.land, no_fly=field.no_fly, zones=labelled
    )
    assert len(located) == len(table)
    moved = table.iloc[:1].assign(lat=18.456, lon=-66.098)  # onto Isla Grande airport
    with pytest.raises(InputDataError, match=r"HPS .* inside no-fly zone SIG Isla Grande"):
        locate_destinations(moved, field.grid, field.land, no_fly=field.no_fly, zones=labelled)
    fig, ax, _ = field_axes(field, dpi=50)
    assert draw_no_fly(ax, field) == 2
    plt.close(fig)


def test_a_walk_from_a_zone_cell_is_an_error_naming_the_zone():
    field = zone_field(range(ROW - 1, ROW + 2), range(16, 17))
    with pytest.raises(InputDataError, match=r"base 2 at row 15, column 16 lies in a no-fly zone"):
        simulate(field, (ROW, 16), settings(), np.arange(3), seed=1, origin_name="base 2")


def test_run_field_reads_the_zones_file_and_writes_the_band_and_summary(tmp_path):
    """The entry point of rule build_field with ``field.no_fly``: the zones (a GeoPackage in
    Web Mercator) reach the GeoTIFF's no_fly band and the summary; a destination inside a
    zone is an error naming it."""
    import rasterio

    from dronego.data.field import BANDS
    from dronego.data.run import FieldInputs, FieldOutputs, run_field

    settings_, (tile,), roads = island(tmp_path)
    for role in ("elevation", "roads"):
        folder = tmp_path / role
        folder.mkdir()
        (folder / "provenance.json").write_text(json.dumps({"role": role}))
    tile.rename(tmp_path / "elevation" / "t.tif")
    roads.to_file(tmp_path / "roads" / "roads.gpkg", driver="GPKG")
    zone = gpd.GeoSeries([box(-66.157, 18.343, -66.141, 18.356)], crs="EPSG:4326")
    zones = tmp_path / "zones.gpkg"
    gpd.GeoDataFrame({"name": ["crossing"]}, geometry=zone.to_crs("EPSG:3857")).to_file(zones)
    destinations = tmp_path / "destinations.csv"
    destinations.write_text("id,name,lat,lon,MED1,MED2,MED3\nE,east,18.38,-66.12,1,0,0\n")
    inputs = FieldInputs(
        elevation=tmp_path / "elevation",
        roads=tmp_path / "roads",
        destinations=destinations,
        no_fly=zones,
    )
    outputs = FieldOutputs.in_folder(tmp_path / "field")
    run = run_field(inputs, settings_, outputs)
    inside = touched_cells(zone.to_crs(run.field.grid.crs).iloc[0], run.field.grid)
    with rasterio.open(outputs.field) as src:
        band = src.read(BANDS.index("no_fly") + 1)
    assert np.array_equal(band == 1, inside)
    block = json.loads(outputs.summary.read_text())["no_fly"]
    assert block["zones"] == [{"zone": "crossing", "cells": int(inside.sum())}]
    assert block["road_cells"] > 10
    destinations.write_text("id,name,lat,lon,MED1,MED2,MED3\nX,crossing,18.35,-66.15,1,0,0\n")
    with pytest.raises(InputDataError, match=r"destination X \(18.35, -66.15\) .* zone crossing"):
        run_field(inputs, settings_, outputs)


def test_the_maps_shade_the_ground_of_a_zone_as_land_and_outline_it():
    """A zone on land is drawn as land under its hatching (not as sea), and its outline."""
    import matplotlib.pyplot as plt

    from dronego.plots.common import draw_no_fly, field_axes, shaded_relief

    field = zone_field(range(ROW - 1, ROW + 2), range(16, 17))
    field.land[0, 0] = 0  # one sea cell, outside the zone
    relief = shaded_relief(field)
    zone = field.no_fly == 1
    assert np.allclose(relief[zone], relief[ROW + 5, 16])  # flat land: the same shade
    assert not np.allclose(relief[zone], relief[0, 0])  # not the sea's colour
    fig, ax, _ = field_axes(field, dpi=50)
    assert draw_no_fly(ax, field) == 1
    (patch,) = ax.patches
    box_km = patch.get_path().get_extents()
    assert box_km.width == pytest.approx(0.1) and box_km.height == pytest.approx(0.3)
    plt.close(fig)


def test_the_report_lists_the_zones_and_the_interactive_map_draws_them():
    from dronego.report.field_and_fleet import field_key_figures
    from dronego.report.map import interactive_map, no_fly_trace

    field = zone_field(range(ROW - 1, ROW + 2), range(16, 17))
    # The layer's outline, back in the grid CRS, is the zone's 1 x 3 cells.
    trace = no_fly_trace(field)
    assert trace["name"] == "No-fly zones" and trace["fill"] == "toself"
    ring = [(x, y) for x, y in zip(trace["x"], trace["y"], strict=True) if x is not None]
    outline = gpd.GeoSeries([Polygon(ring)], crs="EPSG:4326").to_crs(field.grid.crs).iloc[0]
    t = field.grid.transform
    expected = (t.c + 1600, t.f - 1700, t.c + 1700, t.f - 1400)  # rows 14-16, column 16
    assert outline.bounds == pytest.approx(expected, abs=1.5)  # m: rounded to 1e-5 degrees
    assert outline.area == pytest.approx(3 * 100.0**2, rel=0.02)
    assert no_fly_trace(toy_field(SIZE, ROAD)) is None
    # In the map: one always visible layer, also under every menu entry.
    bases, destinations = map_bases_and_destinations()
    line = LineString([bases.geometry.iloc[0].coords[0], destinations.geometry.iloc[0].coords[0]])
    routes = {
        e: gpd.GeoDataFrame(
            {"base": [1], "role": ["fleet"], "walker": [1], "coverage": [1.0], "order": [1.0]},
            geometry=[line],
            crs="EPSG:4326",
        )
        for e in ("preliminary", "modified")
    }
    fig = interactive_map(field, bases, destinations, routes)
    names = [t.name for t in fig.data]
    assert names.count("No-fly zones") == 1
    where = names.index("No-fly zones")
    for button in fig.layout.updatemenus[0].buttons:
        visible = button.args[0]["visible"]
        assert len(visible) == len(fig.data) and visible[where] is True
    summary = {
        "shape": {"rows": 2, "columns": 2},
        "cell_size_m": 100,
        "land_cells": 3,
        "land_area_km2": 0.03,
        "road_cells": 1,
        "elevation_m": {"min": 0, "max": 1},
        "no_fly": {
            "zones": [{"zone": "airport", "cells": 12}],
            "cells": 12,
            "land_cells": 10,
            "road_cells": 4,
            "road_importance": 6.5,
            "road_importance_share": 0.0123,
        },
    }
    rows = field_key_figures(summary).set_index("quantity")["value"]
    assert rows["no-fly zones (1)"] == "airport (12 cells)"
    assert rows["taken out by the no-fly zones"] == (
        "10 land cells, 4 road cells, road importance 6.5 (1.23 % of the field's)"
    )
    del summary["no_fly"]
    assert not any("no-fly" in q for q in field_key_figures(summary)["quantity"])
