"""Flight-tool exports: QGroundControl plans and KML match the route they come from."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from dronego.export.missions import kml_document, qgc_plan, route_waypoints
from dronego.walk.engine import simulate

from helpers import ORIGIN, check_plan, settings, small_field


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
