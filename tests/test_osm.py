"""Road download through osmnx against a local Overpass stand-in (pytest-httpserver)."""

from __future__ import annotations

import json

import geopandas as gpd
import pytest

from dronego.data.osm import configure_osmnx, download_roads
from dronego.errors import DownloadError

from helpers import OVERPASS_ROADS, OVERPASS_STATUS

CLASSES = ["motorway", "motorway_link", "trunk", "secondary"]


@pytest.fixture
def overpass(httpserver, tmp_path):
    """A local Overpass API: /status and /interpreter answering the fixture."""
    httpserver.expect_request("/api/status").respond_with_data(OVERPASS_STATUS)
    configure_osmnx(
        httpserver.url_for("/api"),
        timeout_s=10,
        use_cache=False,
        cache_folder=str(tmp_path / "cache"),
    )
    return httpserver


def test_download_roads_from_overpass(overpass, tmp_path):
    overpass.expect_request("/api/interpreter", method="POST").respond_with_json(
        json.loads(OVERPASS_ROADS.read_text())
    )
    record = download_roads([-66.2, 18.3, -66.0, 18.5], CLASSES, tmp_path / "roads.gpkg")
    roads = gpd.read_file(tmp_path / "roads.gpkg")
    assert sorted(roads["highway"]) == ["motorway", "motorway_link", "secondary"]
    assert roads.crs.to_epsg() == 4326
    assert set(roads.geometry.geom_type) == {"LineString"}
    assert roads.set_index("highway").loc["motorway", "ref"] == "PR-22"
    assert record["files"][0]["sha256"] and record["licence"].startswith("ODbL")
    posted = [entry for entry, _ in overpass.log if entry.path == "/api/interpreter"]
    assert posted, "osmnx did not query the configured Overpass URL"
    assert "motorway" in posted[0].get_data(as_text=True)


def test_overpass_failure_names_the_endpoint(overpass, tmp_path):
    overpass.expect_request("/api/interpreter", method="POST").respond_with_data(
        "server error", status=500
    )
    with pytest.raises(DownloadError, match=overpass.url_for("/api")):
        download_roads([-66.2, 18.3, -66.0, 18.5], CLASSES, tmp_path / "roads.gpkg")
    assert not (tmp_path / "roads.gpkg").exists()
