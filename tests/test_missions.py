"""Flight plans (docs/model.md section 11): read back with MAVSDK's QGroundControl importer
and judged on the field with the tests' own geometry (tests/plan_reader.py), they set the
schedule's speed, keep clear of the terrain along every leg, fly over every cell their route
is credited with, stay out of the no-fly zones and need few waypoints."""

from __future__ import annotations

import json
import time
import xml.etree.ElementTree as ET

import geopandas as gpd
import numpy as np
import pytest
from pyproj import Transformer
from shapely.geometry import box

from dronego.data.field import Field
from dronego.errors import ConfigError
from dronego.export.flight import MissionSettings
from dronego.export.missions import PlanBuilder, kml_document, track_waypoints
from dronego.walk.engine import simulate

from helpers import ORIGIN, check_plan, rugged_field, settings, small_field, toy_field
from plan_reader import MavsdkReader, check_flight

MISSIONS = MissionSettings()


@pytest.fixture(scope="session")
def reader():
    """MAVSDK's QGroundControl importer, on a loopback autopilot (made once)."""
    return MavsdkReader()


def flat(*rows_cols):
    """Flat cell indices of (row, col) pairs on a 20-column toy field."""
    return np.array([r * 20 + c for r, c in rows_cols], dtype=np.int64)


def read_back(tmp_path, reader, builder, route, speed_ms=20.0, name="sortie"):
    """Write the plan of ``route`` and read it back with MAVSDK; also its track."""
    plan, track, facts = builder.plan(name, route, speed_ms, 0.0)
    path = tmp_path / f"{name}.plan"
    path.write_text(json.dumps(plan))
    return reader.read(path), track, facts


def out_and_back(cells):
    """A route along ``cells`` (row, col) and back to the first."""
    return flat(*cells, *cells[-2::-1])


def test_a_straight_road_needs_three_waypoints(tmp_path, reader):
    field = toy_field(20, {(10, c): 1.0 for c in range(2, 18)})
    route = out_and_back([(10, c) for c in range(2, 18)])
    read, track, facts = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    flight = check_flight(read, field, route, speed_ms=20.0)
    assert len(route) == 31 and facts["cells"] == 31
    assert len(track.cells) == facts["waypoints"] == 3
    assert len(read.items) == facts["items"] == 5
    assert flight.length_m == pytest.approx(track.length_m, abs=0.05)
    assert track.length_m == pytest.approx(2 * 1500.0)
    assert flight.min_clearance_m == pytest.approx(track.min_clearance_m) == 50.0


def test_a_zig_zag_road_keeps_every_turn(tmp_path, reader):
    cells = [(10 - (c % 2), c) for c in range(2, 12)]
    field = toy_field(20, dict.fromkeys(cells, 1.0))
    route = out_and_back(cells)
    read, track, _ = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    check_flight(read, field, route)
    assert len(track.cells) == len(route)


def test_a_ridge_under_a_two_cell_move_raises_its_waypoints(tmp_path, reader):
    field = toy_field(20, {(10, c): 1.0 for c in range(2, 12)})
    field.elevation[:, 5] = 120.0  # a ridge across the road, 70 m above the flight height
    route = flat((10, 2), (10, 4), (10, 6), (10, 8), (10, 6), (10, 4), (10, 2))
    read, track, _ = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    flight = check_flight(read, field, route)
    assert flight.min_clearance_m == pytest.approx(30.0, abs=1e-3)
    assert track.altitude_m.max() == pytest.approx(150.0, abs=1e-3)


def test_a_steep_drop_between_two_cells_is_cleared(tmp_path, reader):
    field = toy_field(20, {(10, c): 1.0 for c in range(2, 12)})
    field.elevation[:, :5] = 60.0  # a 60 m cliff between columns 4 and 5
    route = out_and_back([(10, c) for c in range(2, 9)])
    read, track, _ = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    flight = check_flight(read, field, route)
    assert flight.min_clearance_m >= 30.0 - 1e-6
    # The leg over the cliff starts on its edge: one waypoint on top, one below.
    assert 4 <= len(track.cells) < len(route)


def test_a_valley_under_a_straight_road_keeps_legs_near_the_ground(tmp_path, reader):
    field = toy_field(20, {(10, c): 1.0 for c in range(2, 18)})
    field.elevation[:] = 100.0
    field.elevation[:, 8:12] = 40.0  # a 60 m deep valley the road crosses
    route = out_and_back([(10, c) for c in range(2, 18)])
    read, track, _ = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    flight = check_flight(read, field, route)
    assert 3 < len(track.cells) < len(route)
    assert flight.min_clearance_m >= 30.0 - 1e-6


def cell_polygon(field, row, col):
    """The square of cell (row, col) in EPSG:4326 (computed here, not by DroneGo)."""
    t = field.grid.transform
    square = box(t.c + col * t.a, t.f + (row + 1) * t.e, t.c + (col + 1) * t.a, t.f + row * t.e)
    return gpd.GeoSeries([square], crs=field.grid.crs).to_crs("EPSG:4326").iloc[0]


def test_legs_go_round_a_no_fly_cell_and_plans_fence_it(tmp_path, reader):
    cells = [(10, 0), (10, 1), (9, 2), (9, 3), (9, 4)]
    field = toy_field(20, dict.fromkeys(cells, 1.0))
    # A straight leg from (10, 0) to (9, 4) would cut across cell (10, 2).
    open_field = PlanBuilder(field, MISSIONS)
    route = out_and_back(cells)
    assert 10 * 20 + 2 in set(_crossed_by_straight_leg(field, (10, 0), (9, 4)))
    assert len(open_field.track(route).cells) == 3
    no_fly = np.zeros_like(field.land)
    no_fly[10, 2] = 1
    land = field.land.copy()
    land[10, 2] = 0
    fenced = Field(field.grid, field.elevation, field.importance, land, np.ones_like(land), no_fly)
    zones = gpd.GeoDataFrame(
        {"zone": ["helipad"]}, geometry=[cell_polygon(field, 10, 2)], crs="EPSG:4326"
    )
    read, track, facts = read_back(tmp_path, reader, PlanBuilder(fenced, MISSIONS, zones), route)
    check_flight(read, fenced, route)
    assert len(track.cells) > 3 and facts["fenced_zones"] == 1
    (ring,) = read.exclusions
    expected = list(zones.geometry.iloc[0].exterior.coords)[:-1]
    assert len(ring) == len(expected) == 4
    for (lat, lon), (x, y) in zip(ring, expected, strict=True):
        assert (lat, lon) == pytest.approx((y, x), abs=2e-7)


def test_legs_do_not_cut_across_the_sea(tmp_path, reader):
    cells = [(10, 0), (10, 1), (9, 2), (9, 3), (9, 4)]
    field = toy_field(20, dict.fromkeys(cells, 1.0), sea=[(10, 2)])
    route = out_and_back(cells)
    read, track, _ = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route)
    check_flight(read, field, route)
    assert len(track.cells) > 3


def _crossed_by_straight_leg(field, a, b):
    """Flat cells whose square the straight line between the centres of cells a and b
    crosses for a positive length (shapely)."""
    from shapely.geometry import LineString

    line = LineString([(a[1] + 0.5, a[0] + 0.5), (b[1] + 0.5, b[0] + 0.5)])
    return [
        r * field.grid.width + c
        for r in range(field.grid.height)
        for c in range(field.grid.width)
        if line.intersection(box(c, r, c + 1, r + 1)).length > 1e-9
    ]


@pytest.mark.parametrize("make_field", [small_field, rugged_field], ids=["plane", "rugged"])
@pytest.mark.parametrize("k", [8, 12])
def test_walk_plans_fly_their_routes(tmp_path, reader, make_field, k):
    field = make_field()
    result = simulate(field, ORIGIN, settings(K=k), np.arange(40), seed=3)
    builder = PlanBuilder(field, MISSIONS)
    before = after = 0
    for i in range(40):
        route = result.route(i)
        read, track, _ = read_back(tmp_path, reader, builder, route, 15.5, f"s{i}")
        flight = check_flight(read, field, route, speed_ms=15.5)
        # Coordinates are rounded to 1e-7 degree (about 1 cm) in a plan.
        assert flight.length_m == pytest.approx(track.length_m, abs=0.02 * len(track.cells))
        # Sampled each metre, the lowest clearance is at or above the exact one (at a cell
        # border) that the track reports: the track never overstates it.
        assert track.min_clearance_m <= flight.min_clearance_m + 0.05
        before += len(route)
        after += len(track.cells)
    # On the rugged field's 200 m checkerboard no longer leg keeps within the tolerance.
    assert after < before if make_field is small_field else after == before


def test_the_plan_sets_the_speed_the_schedule_flies(tmp_path, reader):
    assert MISSIONS.speed_ms(79.0) == 20.0 and MISSIONS.speed_ms(36.0) == pytest.approx(10.0)
    field = toy_field(20, {(10, c): 1.0 for c in range(2, 8)})
    route = out_and_back([(10, c) for c in range(2, 8)])
    read, _, facts = read_back(tmp_path, reader, PlanBuilder(field, MISSIONS), route, 10.0)
    assert check_flight(read, field, route, speed_ms=10.0).speed_ms == 10.0
    assert facts["speed_ms"] == 10.0


def test_a_plan_over_max_items_names_the_sortie():
    cells = [(10 - (c % 2), c) for c in range(2, 12)]
    field = toy_field(20, dict.fromkeys(cells, 1.0))
    route = out_and_back(cells)  # 19 waypoints: 21 items
    small = MissionSettings(max_items=20)
    with pytest.raises(ConfigError, match=r"base_3_drone_1_sortie_07 has 21 mission items"):
        PlanBuilder(field, small).plan("base_3_drone_1_sortie_07", route, 20.0, 0.0)
    PlanBuilder(field, MissionSettings(max_items=21)).plan("ok", route, 20.0, 0.0)


def test_plan_and_kml_follow_the_route():
    field = small_field()
    result = simulate(field, ORIGIN, settings(), np.arange(50), seed=3)
    i = int(np.argmax(result.table["moves"]))
    cells = result.route(i)
    plan, track, _ = PlanBuilder(field, MISSIONS).plan("s", cells, 21.9, 0.0)
    check_plan(json.loads(json.dumps(plan)), field, cells, 50.0, speed_ms=21.9)
    points = track_waypoints(track)
    kml = ET.fromstring(kml_document("test", [("sortie 1", "a & b", points)]))
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    coords = kml.find(".//k:coordinates", ns).text.split()
    assert len(coords) == len(track.cells)
    lon, lat, alt = map(float, coords[1].split(","))
    to_xy = Transformer.from_crs("EPSG:4326", field.grid.crs, always_xy=True)
    assert to_xy.transform(lon, lat) == pytest.approx(tuple(track.xy[1]), abs=0.05)
    assert alt == pytest.approx(track.altitude_m[1], abs=0.05)
    assert kml.find(".//k:description", ns).text == "a & b"


def test_flight_tracks_are_fast():
    field = rugged_field()
    result = simulate(field, ORIGIN, settings(K=12), np.arange(200), seed=5)
    builder = PlanBuilder(field, MISSIONS)
    builder.track(result.route(0))
    start = time.perf_counter()
    for i in range(200):
        builder.track(result.route(i))
    assert (time.perf_counter() - start) / 200 < 0.005
