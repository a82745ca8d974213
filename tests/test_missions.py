"""Flight-tool exports: QGroundControl plans and KML match the route they come from."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from dronego.missions import kml_document, qgc_plan, route_waypoints
from dronego.walk.engine import simulate

from test_walk import ORIGIN, settings, small_field


def check_plan(plan: dict, field, cells: np.ndarray, height: float) -> None:
    """A plan takes off at the route's first cell, visits every later cell centre at the
    cell's elevation + height (AMSL), then returns to launch."""
    assert plan["fileType"] == "Plan" and plan["version"] == 1
    items = plan["mission"]["items"]
    assert items[0]["command"] == 22 and items[-1]["command"] == 20
    expected = route_waypoints(field, cells, height)
    assert items[0]["params"][4:6] == pytest.approx(list(expected[0, :2]))
    waypoints = items[1:-1]
    assert len(waypoints) == len(cells) - 1
    got = np.array([w["params"][4:7] for w in waypoints])
    assert got == pytest.approx(expected[1:], abs=1e-9)
    assert all(w["command"] == 16 and w["frame"] == 0 for w in waypoints)
    rows, cols = np.divmod(cells[1:], field.grid.width)
    assert got[:, 2] == pytest.approx(field.elevation[rows, cols] + height)
    assert [w["doJumpId"] for w in items] == list(range(1, len(items) + 1))


def test_plan_and_kml_follow_the_route():
    field = small_field()
    result = simulate(field, ORIGIN, settings(), np.arange(50), seed=3)
    i = int(np.argmax(result.table["moves"]))
    cells = result.route(i)
    points = route_waypoints(field, cells, 50.0)
    plan = json.loads(json.dumps(qgc_plan(points, 50.0, 21.9)))
    check_plan(plan, field, cells, 50.0)
    kml = ET.fromstring(kml_document("test", [("sortie 1", "a & b", points)]))
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    coords = kml.find(".//k:coordinates", ns).text.split()
    assert len(coords) == len(cells)
    lon, lat, alt = map(float, coords[3].split(","))
    assert (lat, lon) == pytest.approx(tuple(points[3, :2]), abs=1e-6)
    assert alt == pytest.approx(points[3, 2], abs=0.05)
    assert kml.find(".//k:description", ns).text == "a & b"
