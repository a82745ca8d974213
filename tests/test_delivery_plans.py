"""Delivery flight plans (docs/model.md section 13): read back with MAVSDK's QGroundControl
importer and judged on toy fields with the tests' own geometry (tests/plan_reader.py), the plan
out takes off at the base and lands at the destination, the plan back takes off there and lands
at the base, both set the speed, fence the no-fly zones and keep clear of the terrain along
every leg; the reconnaissance plans, which return to launch, are unchanged."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import geopandas as gpd
import numpy as np
import pandas as pd
import pytest
from pyproj import Transformer
from shapely.geometry import LineString, box

from dronego.data.field import Field
from dronego.delivery.plans import delivery_plans, path_facts
from dronego.errors import ConfigError, InputDataError
from dronego.export.flight import FlightTrack, MissionSettings
from dronego.export.missions import PlanBuilder, plan_items, qgc_plan
from dronego.files import write_geojson

from helpers import ALBERS, toy_field
from plan_reader import MavsdkReader, check_flight

MISSIONS = MissionSettings()
KML = {"k": "http://www.opengis.net/kml/2.2"}
#: The toy fields here: 20 x 20 cells of 100 m, the grid's top-left corner at (0, 2000) m.
SIZE, CELL, TOP = 20, 100.0, 2000.0
TO_LONLAT = Transformer.from_crs(ALBERS, "EPSG:4326", always_xy=True)
TO_XY = Transformer.from_crs("EPSG:4326", ALBERS, always_xy=True)


@pytest.fixture(scope="session")
def reader():
    """MAVSDK's QGroundControl importer, on a loopback autopilot (made once, closed in
    MAVSDK's order: :meth:`MavsdkReader.close`)."""
    reader = MavsdkReader()
    yield reader
    reader.close()


def flat(*rows_cols):
    """Flat cell indices of (row, col) pairs on a 20-column toy field."""
    return np.array([r * SIZE + c for r, c in rows_cols], dtype=np.int64)


def centre_xy(row, col):
    """The centre (x, y in m, the toy field's CRS) of cell (row, col), computed here."""
    return (col + 0.5) * CELL, TOP - (row + 0.5) * CELL


def distance_m(lat, lon, row, col):
    """Horizontal distance (m) from (lat, lon) to the centre of cell (row, col)."""
    x, y = TO_XY.transform(lon, lat)
    cx, cy = centre_xy(row, col)
    return math.hypot(x - cx, y - cy)


def field_with_zone(rows, cols):
    """A flat toy field whose cells ``rows`` x ``cols`` (two ranges) form one no-fly zone,
    and the zone as a GeoDataFrame (EPSG:4326) of its outline, built here from the cells."""
    field = toy_field(SIZE, {})
    land, no_fly = field.land.copy(), np.zeros_like(field.land)
    land[rows.start : rows.stop, cols.start : cols.stop] = 0
    no_fly[rows.start : rows.stop, cols.start : cols.stop] = 1
    fenced = Field(field.grid, field.elevation, field.importance, land, np.ones_like(land), no_fly)
    outline = box(
        cols.start * CELL, TOP - rows.stop * CELL, cols.stop * CELL, TOP - rows.start * CELL
    )
    zones = gpd.GeoDataFrame({"zone": ["airport"]}, geometry=[outline], crs=ALBERS).to_crs(
        "EPSG:4326"
    )
    return fenced, zones


def write_and_read(tmp_path, reader, plans):
    """Write every plan as a .plan file and read it back with MAVSDK."""
    read = {}
    for name, plan in plans.items():
        path = tmp_path / name
        path.write_text(json.dumps(plan, indent=2))
        read[name] = reader.read(path)
    return read


#: A path from the base at (12, 2) to the destination at (5, 14): a diagonal, then east.
PATH = [(12 - i, 2 + i) for i in range(8)] + [(5, c) for c in range(10, 15)]


def test_the_out_plan_lands_at_the_destination_and_the_back_plan_at_the_base(tmp_path, reader):
    field = toy_field(SIZE, {})
    route = flat(*PATH)
    sorties = pd.DataFrame({"base": [1], "destination": ["HPA"]})
    plans, _, _, table = delivery_plans(
        PlanBuilder(field, MISSIONS), sorties, {(1, "HPA"): route}, 12.5, {1: "B"}
    )
    assert sorted(plans) == ["base_1_HPA_back.plan", "base_1_HPA_out.plan"]
    read = write_and_read(tmp_path, reader, plans)
    out, back = read["base_1_HPA_out.plan"], read["base_1_HPA_back.plan"]
    # Out: take off at the base, land (MAV_CMD_NAV_LAND = 21) at the destination's centre.
    assert out.items[0].command == 22 and distance_m(out.items[0].lat, out.items[0].lon, 12, 2) < 1
    assert out.items[-1].command == 21
    assert distance_m(out.items[-1].lat, out.items[-1].lon, 5, 14) < 1.0
    assert out.items[-1].z == pytest.approx(0.0)  # the ground there, m AMSL (flat field at 0)
    # Back: the first position is the destination, the landing at the base.
    assert back.items[0].command == 22
    assert distance_m(back.items[0].lat, back.items[0].lon, 5, 14) < 1.0
    assert back.items[-1].command == 21
    assert distance_m(back.items[-1].lat, back.items[-1].lon, 12, 2) < 1.0
    home = plans["base_1_HPA_back.plan"]["mission"]["plannedHomePosition"]
    assert distance_m(home[0], home[1], 5, 14) < 1.0
    assert not any(i.command == 20 for p in (out, back) for i in p.items)  # no return to launch
    # The speed item and the clearance along every leg, judged by the tests' own geometry.
    flown_out = check_flight(out, field, route, speed_ms=12.5, end="land")
    flown_back = check_flight(back, field, route[::-1], speed_ms=12.5, end="land")
    # At a constant 50 m, no shorter than the straight line from the base to the destination
    # (1 200 m east, 700 m north) and no longer than the path's moves (7 diagonal, 5 east).
    assert math.hypot(1200, 700) < flown_out.length_m <= 700 * math.sqrt(2) + 500 + 1e-6
    # The way back is the same track reversed: the same legs, so the same length.
    assert flown_back.length_m == pytest.approx(flown_out.length_m, abs=0.05)
    assert flown_back.waypoints[::-1] == pytest.approx(flown_out.waypoints, abs=0.05)
    assert list(table["leg"]) == ["out", "back"] and set(table["items"]) == {5}
    assert table["length_m"].to_numpy() == pytest.approx([flown_out.length_m] * 2, abs=0.05)
    # The builder's own plan of a route ending in a landing reads back the same way.
    plan, _, _ = PlanBuilder(field, MISSIONS).plan("one_way", route, 12.5, 0.0, end="land")
    (read,) = write_and_read(tmp_path, reader, {"one_way.plan": plan}).values()
    assert distance_m(read.items[-1].lat, read.items[-1].lon, 5, 14) < 1.0
    check_flight(read, field, route, speed_ms=12.5, end="land")


def test_the_plans_fence_the_zones_and_fly_round_them(tmp_path, reader):
    field, zones = field_with_zone(range(6, 10), range(6, 9))
    # Round the zone's north-west corner: east along row 5 above it, then down column 9.
    route = flat(
        *[(8, c) for c in range(2, 6)],
        (7, 5),
        (6, 5),
        (5, 6),
        (5, 7),
        (5, 8),
        (6, 9),
        (7, 9),
        (8, 9),
        (8, 10),
        (8, 11),
    )
    # The straight line from the base to the destination would cross the zone.
    line = LineString([centre_xy(8, 2), centre_xy(8, 11)])
    assert line.intersects(box(6 * CELL, TOP - 10 * CELL, 9 * CELL, TOP - 6 * CELL))
    builder = PlanBuilder(field, MISSIONS, zones)
    sorties = pd.DataFrame({"base": [2], "destination": ["HPS"]})
    plans, _, _, table = delivery_plans(builder, sorties, {(2, "HPS"): route}, 20.0, {2: "B"})
    read = write_and_read(tmp_path, reader, plans)
    expected = [(y, x) for x, y in list(zones.geometry.iloc[0].exterior.coords)[:-1]]
    for name, cells in (("base_2_HPS_out.plan", route), ("base_2_HPS_back.plan", route[::-1])):
        plan = read[name]
        # check_flight enters no no-fly cell, along legs sampled every metre (shapely).
        check_flight(plan, field, cells, speed_ms=20.0, end="land")
        (ring,) = plan.exclusions
        assert len(ring) == len(expected) == 4
        for got, want in zip(ring, expected, strict=True):
            assert got == pytest.approx(want, abs=2e-7)
    assert list(table["fenced_zones"]) == [1, 1]


def test_a_path_over_a_ridge_keeps_the_clearance_and_counts_the_climb(tmp_path, reader):
    field = toy_field(SIZE, {})
    field.elevation[:, 8:] = 120.0  # a 120 m step the path climbs between columns 7 and 8
    field.elevation[:, 12:] = 40.0  # and descends 80 m between columns 11 and 12
    route = flat(*[(10, c) for c in range(2, 16)])
    builder = PlanBuilder(field, MISSIONS)
    facts = path_facts(builder, route)
    sorties = pd.DataFrame({"base": [3], "destination": ["PRCH"]})
    plans, _, _, table = delivery_plans(builder, sorties, {(3, "PRCH"): route}, 15.0, {3: "F"})
    read = write_and_read(tmp_path, reader, plans)
    out = check_flight(read["base_3_PRCH_out.plan"], field, route, speed_ms=15.0, end="land")
    back = check_flight(
        read["base_3_PRCH_back.plan"], field, route[::-1], speed_ms=15.0, end="land"
    )
    for flown in (out, back):
        assert flown.min_clearance_m >= 30.0 - 1e-6
    assert facts["min_clearance_m"] >= 30.0 - 1e-6
    # 1 300 m east, from 50 m AMSL up to at least 150 m (30 m over the 120 m step) and down
    # to the destination's 90 m: 160 m of climb and descent at the least, so no shorter than
    # a straight line 1 300 m long that climbs 160 m (triangle inequality over the legs).
    assert out.length_m >= math.hypot(1300.0, 100.0 + 60.0) - 1e-6
    assert facts["length_m"] == pytest.approx(out.length_m, abs=0.05)
    assert facts["waypoints"] == len(out.waypoints)
    # The range the lead checks and the plan out agree exactly.
    assert table.loc[table["leg"] == "out", "length_m"].item() == facts["length_m"]


def test_a_sloping_path_is_one_leg_of_known_length():
    field = toy_field(SIZE, {})
    field.elevation[:] = 10.0 * np.arange(SIZE)[None, :]  # 10 m up per column, eastward
    route = flat(*[(10, c) for c in range(2, 13)])
    facts = path_facts(PlanBuilder(field, MISSIONS), route)
    # One straight leg 1 000 m east and 100 m up: sqrt(1000^2 + 100^2) m.
    assert facts["waypoints"] == 2
    assert facts["length_m"] == pytest.approx(math.hypot(1000.0, 100.0), abs=1e-6)
    assert facts["min_clearance_m"] == pytest.approx(45.0, abs=1e-6)  # half a cell's step
    _, _, _, table = delivery_plans(
        PlanBuilder(field, MISSIONS),
        pd.DataFrame({"base": [1], "destination": ["CMC"]}),
        {(1, "CMC"): route},
        20.0,
        {1: "B"},
    )
    # The path's own moves: 10 moves 100 m east and 10 m up each.
    assert table["route_m"].to_numpy() == pytest.approx([10 * math.hypot(100.0, 10.0)] * 2)


def test_the_back_plan_flies_the_out_path_reversed(tmp_path, reader):
    field = toy_field(SIZE, {})
    field.elevation[:] = (37.0 * ((np.arange(SIZE)[:, None] * 7 + np.arange(SIZE)) % 3)).astype(
        np.float32
    )  # rough terrain: few legs can be merged
    route = flat(*PATH)
    plans, records, _, _ = delivery_plans(
        PlanBuilder(field, MISSIONS),
        pd.DataFrame({"base": [1], "destination": ["HPA"]}),
        {(1, "HPA"): route},
        20.0,
        {1: "B"},
    )
    read = write_and_read(tmp_path, reader, plans)
    out = check_flight(read["base_1_HPA_out.plan"], field, route, end="land")
    back = check_flight(read["base_1_HPA_back.plan"], field, route[::-1], end="land")
    # Every waypoint of either plan is the centre of a cell of the path, visited in the
    # path's order out and in the reverse order back.
    centres = np.array([centre_xy(r, c) for r, c in PATH])

    def order(flown):
        d = np.hypot(*(flown.waypoints[:, None, :2] - centres[None]).transpose(2, 0, 1))
        assert d.min(axis=1).max() < 0.05
        return d.argmin(axis=1)

    out_order, back_order = order(out), order(back)
    assert out_order[0] == 0 and out_order[-1] == len(PATH) - 1
    assert back_order[0] == len(PATH) - 1 and back_order[-1] == 0
    assert (np.diff(out_order) > 0).all() and (np.diff(back_order) < 0).all()
    # The two GeoJSON tracks are the same line, one reversed.
    line_out, line_back = (records[i]["geometry"] for i in (0, 1))
    assert line_out.equals(LineString(line_back.coords[::-1]))


def test_outputs_name_the_paths_and_agree(tmp_path):
    field = toy_field(SIZE, {})
    routes = {
        (1, "HPA"): flat(*PATH),
        (1, "CMC"): flat((12, 2), (13, 3), (14, 4)),
        (2, "HPA"): flat((2, 17), (3, 16), (4, 15), (5, 14)),
    }
    sorties = pd.DataFrame({"base": [1, 1, 2, 1], "destination": ["HPA", "CMC", "HPA", "HPA"]})
    plans, records, kml, table = delivery_plans(
        PlanBuilder(field, MISSIONS), sorties, routes, {1: 20.0, 2: 10.0}, {1: "B", 2: "F"}
    )
    names = [
        f"base_{b}_{d}_{leg}.plan"
        for b, d in [(1, "HPA"), (1, "CMC"), (2, "HPA")]
        for leg in ("out", "back")
    ]
    assert list(plans) == names == list(table["plan"]) == [r["plan"] for r in records]
    assert list(table["base"]) == [1, 1, 1, 1, 2, 2]
    assert list(table["destination"]) == ["HPA", "HPA", "CMC", "CMC", "HPA", "HPA"]
    assert list(table["leg"]) == ["out", "back"] * 3
    speeds = [p["mission"]["items"][1]["params"][1] for p in plans.values()]
    assert speeds == [20.0] * 4 + [10.0] * 2 == list(table["speed_ms"])
    assert [r["drone"] for r in records] == ["B"] * 4 + ["F"] * 2
    # airborne minutes: the length at the speed.
    assert table["airborne_min"].to_numpy() == pytest.approx(
        table["length_m"] / table["speed_ms"] / 60
    )
    # GeoJSON: written and read back as plain JSON, 3-D lines in lon/lat degrees.
    path = tmp_path / "paths.geojson"
    write_geojson(gpd.GeoDataFrame(records, geometry="geometry", crs="EPSG:4326"), path)
    features = json.loads(path.read_text())["features"]
    assert [f["properties"]["plan"] for f in features] == names
    first = np.array(features[0]["geometry"]["coordinates"])
    assert first.shape[1] == 3 and (first[:, 2] == 50.0).all()
    x, y = TO_XY.transform(first[0, 0], first[0, 1])
    assert math.hypot(x - centre_xy(12, 2)[0], y - centre_xy(12, 2)[1]) < 1.0
    # KML: one placemark per plan, named as its file, with the track's waypoints.
    marks = ET.fromstring(kml).findall(".//k:Placemark", KML)
    assert [m.findtext("k:name", None, KML) + ".plan" for m in marks] == names
    for mark, fact in zip(marks, table.itertuples(), strict=True):
        coords = mark.findtext(".//k:coordinates", None, KML).split()
        assert len(coords) == fact.waypoints
    last = marks[2].findtext(".//k:coordinates", None, KML).split()[-1]
    lon, lat, alt = map(float, last.split(","))
    assert distance_m(lat, lon, 14, 4) < 1.0 and alt == 50.0  # base 1 -> CMC lands at (14, 4)


def straight_track(start, end, altitude_m=50.0, clearance_m=50.0):
    """A flight track made here, as a path as flown is (routes.flown): one straight leg at
    ``altitude_m`` from the centre of cell ``start`` (row, col) to that of ``end`` on the flat
    toy field, reporting ``clearance_m`` as its lowest clearance."""
    xy = np.array([centre_xy(*start), centre_xy(*end)])
    lon, lat = TO_LONLAT.transform(xy[:, 0], xy[:, 1])
    return FlightTrack(
        flat(start, end),
        xy,
        np.array([altitude_m, altitude_m]),
        float(np.hypot(*(xy[1] - xy[0]))),
        clearance_m,
        np.column_stack([lon, lat]),
        2,
        np.zeros(2),
    )


def test_a_track_made_elsewhere_is_flown_out_and_back(tmp_path, reader):
    field = toy_field(SIZE, {})
    track = straight_track((12, 2), (5, 14))
    # The route would fly a dog-leg; the track given wins.
    plans, records, _, table = delivery_plans(
        PlanBuilder(field, MISSIONS),
        pd.DataFrame({"base": [1], "destination": ["HPA"]}),
        {(1, "HPA"): flat(*PATH)},
        20.0,
        {1: "B"},
        tracks={(1, "HPA"): track},
    )
    read = write_and_read(tmp_path, reader, plans)
    out = check_flight(read["base_1_HPA_out.plan"], field, flat((12, 2), (5, 14)), end="land")
    back = check_flight(read["base_1_HPA_back.plan"], field, flat((5, 14), (12, 2)), end="land")
    # One leg 1 200 m east and 700 m north at a constant 50 m, each way.
    for flown in (out, back):
        assert len(flown.waypoints) == 2
        assert flown.length_m == pytest.approx(math.hypot(1200.0, 700.0), abs=0.05)
    landing_out = read["base_1_HPA_out.plan"].items[-1]
    landing_back = read["base_1_HPA_back.plan"].items[-1]
    assert distance_m(landing_out.lat, landing_out.lon, 5, 14) < 1.0
    assert distance_m(landing_back.lat, landing_back.lon, 12, 2) < 1.0
    assert table["route_m"].to_numpy() == pytest.approx([math.hypot(1200.0, 700.0)] * 2)
    assert [r["waypoints"] for r in records] == [2, 2]


def test_bad_paths_fail_early_naming_them():
    field, zones = field_with_zone(range(6, 7), range(6, 7))
    builder = PlanBuilder(field, MISSIONS, zones)
    one = pd.DataFrame({"base": [1], "destination": ["HPA"]})

    def plans(route, sorties=one, speed=20.0, drones=None):
        return delivery_plans(builder, sorties, {(1, "HPA"): route}, speed, drones or {1: "B"})

    with pytest.raises(InputDataError, match=r"base 1 -> HPA: the move from \(row 2, column 2\)"):
        plans(flat((2, 1), (2, 2), (2, 4)))
    with pytest.raises(InputDataError, match=r"base 1 -> HPA: the move .* at position 0"):
        plans(np.array([39, 40]))  # (1, 19) to (2, 0): not neighbours across the edge
    with pytest.raises(InputDataError, match=r"base 1 -> HPA: cell \(row 6, column 6\).*no-fly"):
        plans(flat((5, 5), (6, 6), (7, 7)))
    with pytest.raises(InputDataError, match=r"base 1 -> HPA: cell 400 .* outside"):
        plans(np.array([399, 400]))
    with pytest.raises(InputDataError, match=r"base 1 -> HPA: expected at least two"):
        plans(flat((2, 2)))
    with pytest.raises(InputDataError, match=r"no path given for base 2 -> CMC"):
        plans(flat((2, 2), (2, 3)), pd.DataFrame({"base": [1, 2], "destination": ["HPA", "CMC"]}))
    with pytest.raises(InputDataError, match=r"destination id 'H A'"):
        plans(flat((2, 2), (2, 3)), pd.DataFrame({"base": [1], "destination": ["H A"]}))
    with pytest.raises(InputDataError, match=r"speed 25.0 m/s for base 1"):
        plans(flat((2, 2), (2, 3)), speed=25.0)
    with pytest.raises(InputDataError, match=r"no delivery drone given for base 1"):
        plans(flat((2, 2), (2, 3)), drones={2: "B"})
    with pytest.raises(InputDataError, match=r"missing column\(s\) \['destination'\]"):
        plans(flat((2, 2), (2, 3)), pd.DataFrame({"base": [1]}))
    with pytest.raises(InputDataError, match=r"delivery path given: the move"):
        path_facts(builder, flat((2, 2), (4, 4)))

    def given(track):
        return delivery_plans(builder, one, {}, 20.0, {1: "B"}, tracks={(1, "HPA"): track})

    with pytest.raises(InputDataError, match=r"base 1 -> HPA: .* 20.00 m above the terrain"):
        given(straight_track((2, 2), (2, 9), 20.0, 20.0))
    with pytest.raises(InputDataError, match=r"base 1 -> HPA: waypoint 1 \(row 6, column 6\)"):
        given(straight_track((2, 2), (6, 6)))
    # A zig-zag of 19 waypoints needs 21 items: over missions.max_items 20.
    zig = flat(*[(10 - (c % 2), c) for c in range(19)])
    small = PlanBuilder(toy_field(SIZE, {}), MissionSettings(max_items=20))
    with pytest.raises(ConfigError, match=r"plan base_1_HPA_out has 21 mission items"):
        delivery_plans(small, one, {(1, "HPA"): zig}, 20.0, {1: "B"})


def test_reconnaissance_plans_are_unchanged():
    """A straight out-and-back route on the flat toy field: the plan, item by item as the
    reconnaissance plans have always been written (take-off, speed, waypoints AMSL, return to
    launch), is the same JSON text with or without ``end="rtl"``."""
    field = toy_field(SIZE, {})
    route = flat(*[(10, c) for c in range(2, 8)], *[(10, c) for c in range(6, 1, -1)])
    track = PlanBuilder(field, MISSIONS).track(route)
    lon, lat = TO_LONLAT.transform(
        [centre_xy(10, c)[0] for c in (2, 7, 2)], [centre_xy(10, c)[1] for c in (2, 7, 2)]
    )

    def item(jump, command, frame, params, altitude=None, mode=None):
        head = (
            {}
            if altitude is None
            else {"AMSLAltAboveTerrain": None, "Altitude": altitude, "AltitudeMode": mode}
        )
        return {
            **head,
            "autoContinue": True,
            "command": command,
            "doJumpId": jump,
            "frame": frame,
            "params": params,
            "type": "SimpleItem",
        }

    items = [
        item(1, 22, 3, [0, 0, 0, None, lat[0], lon[0], 50.0], 50.0, 1),
        item(2, 178, 2, [1, 15.5, -1, 0, 0, 0, 0]),
        item(3, 16, 0, [0, 0, 0, None, lat[1], lon[1], 50.0], 50.0, 2),
        item(4, 16, 0, [0, 0, 0, None, lat[2], lon[2], 50.0], 50.0, 2),
        item(5, 20, 3, [0, 0, 0, 0, 0, 0, 0]),
    ]
    fences = [
        {"inclusion": False, "polygon": [[18.0, -66.0], [18.1, -66.0], [18.1, -65.9]], "version": 1}
    ]
    expected = {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": fences, "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": 15.5,
            "firmwareType": 12,
            "globalPlanAltitudeMode": 2,
            "hoverSpeed": 5,
            "items": items,
            "plannedHomePosition": [lat[0], lon[0], 0.0],
            "vehicleType": 2,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }
    default = qgc_plan("s", track, MISSIONS, 15.5, fences)
    rtl = qgc_plan("s", track, MISSIONS, 15.5, fences, end="rtl")
    got = json.loads(json.dumps(default))
    assert got["mission"]["items"][0]["params"][4:6] == pytest.approx([lat[0], lon[0]], abs=1e-9)
    # The coordinates are pyproj's here and DroneGo's there: equal to the last digit or so.
    for mine, theirs in zip(expected["mission"]["items"], got["mission"]["items"], strict=True):
        if theirs.get("Altitude") is not None and theirs["command"] != 20:
            assert theirs["params"][4:6] == pytest.approx(mine["params"][4:6], abs=1e-12)
            mine["params"][4:6] = theirs["params"][4:6]
    expected["mission"]["plannedHomePosition"][:2] = got["mission"]["plannedHomePosition"][:2]
    assert json.dumps(default, indent=2) == json.dumps(expected, indent=2)
    assert json.dumps(rtl, indent=2) == json.dumps(default, indent=2)
    assert plan_items(3) == plan_items(3, "rtl") == plan_items(3, "land") == 5
    with pytest.raises(ValueError, match="not 'loiter'"):
        qgc_plan("s", track, MISSIONS, 15.5, end="loiter")
