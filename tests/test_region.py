"""Any region (docs/model.md section 2): field.crs auto, land without a sea or of several
islands, and the road classes (issue 21)."""

from __future__ import annotations

import geopandas as gpd
import numpy as np
import pytest
import rasterio
from pyproj import CRS, Geod, Transformer
from rasterio.transform import from_origin
from shapely.geometry import LineString

from dronego.data.field import (
    ELEVATION_LAND_RULE,
    FieldSettings,
    build_field,
    edge_sea,
    field_summary,
    road_landmasses,
    road_weight,
    unweighted_road_classes,
)
from dronego.data.grid import auto_crs, resolve_crs
from dronego.errors import InputDataError

from helpers import ALBERS, WEIGHTS

#: Regions of several latitudes: Puerto Rico's test region, the Dead Sea, Cape Town, Norway,
#: a tall bbox of 10 degrees, and one across the equator (the cylindrical case).
BBOXES = [
    (-66.18, 18.30, -65.98, 18.50),
    (35.2, 31.0, 35.7, 31.8),
    (18.3, -34.4, 18.9, -33.7),
    (5.0, 60.0, 15.0, 70.0),
    (-75.0, -5.0, -70.0, 5.0),
    (30.0, -1.0, 31.0, 1.2),
]


def corners_and_centre(bbox):
    west, south, east, north = bbox
    centre = ((west + east) / 2, (south + north) / 2)
    return [(west, south), (west, north), (east, south), (east, north), centre]


@pytest.mark.parametrize("bbox", BBOXES)
def test_auto_crs_is_equal_area_at_the_bbox_corners(bbox):
    crs = CRS.from_user_input(auto_crs(bbox))
    assert crs.is_projected and crs.axis_info[0].unit_name == "metre"
    to_xy = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    to_lonlat = Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
    geod = Geod(ellps="WGS84")
    cell = 100.0
    for lon, lat in corners_and_centre(bbox):
        x, y = to_xy.transform(lon, lat)
        xs = np.array([x, x + cell, x + cell, x])
        ys = np.array([y, y, y + cell, y + cell])
        lons, lats = to_lonlat.transform(xs, ys)
        area, _ = geod.polygon_area_perimeter(lons, lats)
        assert abs(area) == pytest.approx(cell**2, rel=1e-8), (lon, lat)


@pytest.mark.parametrize("bbox", BBOXES)
def test_auto_crs_is_centred_on_the_bbox(bbox):
    to_xy = Transformer.from_crs("EPSG:4326", auto_crs(bbox), always_xy=True)
    x, y = to_xy.transform((bbox[0] + bbox[2]) / 2, (bbox[1] + bbox[3]) / 2)
    assert abs(x) < 1 and abs(y) < 1
    # Its scale stays within 1 % of true over the bbox: the corners' distances from the
    # centre match the geodesic ones.
    geod = Geod(ellps="WGS84")
    lon_c, lat_c = corners_and_centre(bbox)[-1]
    for lon, lat in corners_and_centre(bbox)[:4]:
        cx, cy = to_xy.transform(lon, lat)
        _, _, metres = geod.inv(lon_c, lat_c, lon, lat)
        assert np.hypot(cx, cy) == pytest.approx(metres, rel=0.01)


def test_auto_crs_standard_parallels_and_datum():
    text = auto_crs((18.3, -34.4, 18.9, -33.8))
    crs = dict(
        item.lstrip("+").split("=") if "=" in item else (item.lstrip("+"), True)
        for item in text.split()
    )
    crs = {k: float(v) if k.startswith(("lat", "lon")) else v for k, v in crs.items()}
    assert crs["proj"] == "aea" and crs["datum"] == "WGS84" and crs["units"] == "m"
    assert crs["lat_0"] == pytest.approx(-34.1) and crs["lon_0"] == pytest.approx(18.6)
    assert crs["lat_1"] == pytest.approx(-34.3) and crs["lat_2"] == pytest.approx(-33.9)


def test_auto_crs_rejects_a_bbox_across_the_antimeridian():
    with pytest.raises(ValueError, match="antimeridian"):
        auto_crs((175.0, -20.0, -175.0, -10.0))


def test_resolve_crs_and_settings_from_config():
    bbox = [35.2, 31.0, 35.7, 31.8]
    assert resolve_crs("auto", bbox) == auto_crs(bbox)
    assert resolve_crs("EPSG:32636", bbox) == "EPSG:32636"
    field = {
        "crs": "auto",
        "cell_size_m": 100,
        "margin_m": 0,
        "importance": WEIGHTS,
        "road_buffer_m": 50,
        "contour_attribute": "Contour",
        "fill_max_distance_m": 1000,
    }
    settings = FieldSettings.from_config(field, bbox)
    assert settings.crs == auto_crs(bbox) and settings.crs_auto
    fixed = FieldSettings.from_config({**field, "crs": "EPSG:32636"}, bbox)
    assert fixed.crs == "EPSG:32636" and not fixed.crs_auto


# ---------------------------------------------------------------------------- land

#: The synthetic regions' bbox (near the Dead Sea) and their DEM's cell (degrees).
BBOX = (35.30, 31.20, 35.50, 31.40)
RES = 1 / 1200


def write_dem(path, data, west=BBOX[0] - 0.02, north=BBOX[3] + 0.02):
    """``data`` (metres) as an EPSG:4326 float32 GeoTIFF of RES-degree cells from west, north."""
    profile = {
        "driver": "GTiff",
        "width": data.shape[1],
        "height": data.shape[0],
        "count": 1,
        "dtype": "float32",
        "crs": "EPSG:4326",
        "transform": from_origin(west, north, RES, RES),
        "nodata": -9999.0,
    }
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data.astype(np.float32), 1)
    return path


def dem_lonlat():
    """Longitudes and latitudes of the cell centres of a DEM covering BBOX plus 0.02 degrees."""
    n = round((BBOX[2] - BBOX[0] + 0.04) / RES)
    lon = BBOX[0] - 0.02 + (np.arange(n) + 0.5) * RES
    lat = BBOX[3] + 0.02 - (np.arange(n) + 0.5) * RES
    return np.meshgrid(lon, lat)


def roads_at(*lines, highway="secondary"):
    return gpd.GeoDataFrame(
        {"highway": [highway] * len(lines)},
        geometry=[LineString(line) for line in lines],
        crs="EPSG:4326",
    )


def settings_auto(bbox=BBOX):
    return FieldSettings(tuple(bbox), auto_crs(bbox), 100.0, 0.0, WEIGHTS, 50.0, crs_auto=True)


def test_inland_region_is_all_land_with_a_depression_below_sea_level(tmp_path):
    # No sea: a plateau at 300 m with a closed depression down to -400 m in the middle.
    lon, lat = dem_lonlat()
    r = np.hypot(lon - 35.40, lat - 31.30)
    data = np.where(r < 0.04, -400.0, 300.0)
    tile = write_dem(tmp_path / "inland.tif", data)
    roads = roads_at([(35.31, 31.22), (35.49, 31.22)])
    field, diagnostics = build_field(settings_auto(), tiles=[tile], roads=roads)
    assert (field.land == 1).all()  # every cell has a DEM value: all land, the depression too
    x, y = field.grid.lonlat_to_xy(35.40, 31.30)
    row, col = field.grid.rowcol(x, y)
    assert field.elevation[row, col] == pytest.approx(-400.0)
    block = diagnostics["land"]
    assert block["rule"] == ELEVATION_LAND_RULE
    assert block["landmasses"] == [
        {"cells": field.land.size, "road_cells": int((field.importance > 0).sum())}
    ]
    assert block["landmasses_dropped"] == 0
    summary = field_summary(field, WEIGHTS, diagnostics)
    assert summary["crs"] == auto_crs(BBOX) and summary["crs_rule"].startswith("auto")
    assert summary["land"]["rule"] == ELEVATION_LAND_RULE
    assert summary["elevation_m"]["min"] == pytest.approx(-400.0)


def test_several_islands_with_roads_are_kept_and_an_islet_without_one_dropped(tmp_path):
    # Sea at 0 m (as Copernicus gives it); island A in the west with a closed lagoon at -1 m,
    # island B in the east, a roadless islet in the north.
    lon, lat = dem_lonlat()
    data = np.zeros(lon.shape)
    west_island = (np.abs(lon - 35.34) < 0.03) & (np.abs(lat - 31.28) < 0.05)
    east_island = (np.abs(lon - 35.45) < 0.03) & (np.abs(lat - 31.28) < 0.05)
    islet = (np.abs(lon - 35.40) < 0.01) & (np.abs(lat - 31.37) < 0.01)
    data[west_island | east_island | islet] = 50.0
    lagoon = np.hypot(lon - 35.34, lat - 31.28) < 0.01
    data[lagoon] = -1.0
    tile = write_dem(tmp_path / "islands.tif", data)
    roads = roads_at([(35.32, 31.25), (35.36, 31.25)], [(35.43, 31.30), (35.47, 31.30)])
    field, diagnostics = build_field(settings_auto(), tiles=[tile], roads=roads)

    def land_at(lo, la):
        row, col = field.grid.rowcol(*field.grid.lonlat_to_xy(lo, la))
        return int(field.land[row, col])

    assert land_at(35.34, 31.31) == 1 and land_at(35.45, 31.26) == 1  # both islands
    assert land_at(35.34, 31.28) == 1  # the closed lagoon is land
    assert land_at(35.40, 31.37) == 0  # the islet has no road
    assert land_at(35.40, 31.28) == 0  # the strait between the islands is sea
    block = diagnostics["land"]
    assert len(block["landmasses"]) == 2
    assert all(m["road_cells"] > 0 for m in block["landmasses"])
    assert block["landmasses_dropped"] == 1 and 300 < block["cells_dropped"] < 600
    assert sum(m["cells"] for m in block["landmasses"]) == int(field.land.sum())


def test_edge_sea_is_low_ground_connected_to_the_edge():
    elevation = np.full((7, 7), 10.0)
    elevation[3, 0:3] = 0.0  # an inlet from the west edge
    elevation[5, 5] = -3.0  # a closed depression
    elevation[1, 3] = np.nan  # a closed void
    elevation[0, 6] = np.nan  # a void on the edge
    sea = edge_sea(elevation)
    assert sea[3, 0:3].all() and sea[0, 6]
    assert not sea[5, 5] and not sea[1, 3]
    assert sea.sum() == 4


def test_one_island_keeps_the_old_largest_landmass():
    # One island (above 0 m) on a sea at 0 m: the land is the island, as the old rule
    # (largest 8-connected patch above 0 m) gave; a diagonal neighbour is connected.
    elevation = np.zeros((8, 8))
    elevation[2:5, 2:5] = 20.0
    elevation[5, 5] = 5.0
    importance = np.zeros((8, 8), np.float32)
    importance[3, 3] = 1.0
    land, block = road_landmasses(elevation, importance)
    assert land.sum() == 10 and land[5, 5] == 1 and land[0, 0] == 0
    assert block["landmasses"] == [{"cells": 10, "road_cells": 1}]


def test_no_land_is_an_error_and_a_roadless_landmass_is_dropped():
    with pytest.raises(InputDataError, match="no land"):
        road_landmasses(np.zeros((4, 4)), np.ones((4, 4), np.float32))
    elevation = np.zeros((6, 6))
    elevation[2:4, 2:4] = 10.0
    land, block = road_landmasses(elevation, np.zeros((6, 6), np.float32))
    assert land.sum() == 0 and block["landmasses"] == []
    assert block["landmasses_dropped"] == 1 and block["cells_dropped"] == 4


# ---------------------------------------------------------------------------- road classes


def test_a_region_without_a_weighted_road_class_names_the_classes_found(tmp_path):
    lon, _ = dem_lonlat()
    tile = write_dem(tmp_path / "flat.tif", np.full(lon.shape, 100.0))
    roads = gpd.GeoDataFrame(
        {"highway": ["residential", "residential", "tertiary"]},
        geometry=[
            LineString([(35.31, 31.22), (35.49, 31.22)]),
            LineString([(35.31, 31.25), (35.49, 31.25)]),
            LineString([(35.31, 31.30), (35.49, 31.30)]),
        ],
        crs="EPSG:4326",
    )
    with pytest.raises(InputDataError) as info:
        build_field(settings_auto(), tiles=[tile], roads=roads)
    message = str(info.value)
    assert "residential (2 ways)" in message and "tertiary (1 ways)" in message
    assert "field.importance" in message and "data.highway_classes" in message


def test_weighted_roads_only_on_the_sea_are_an_error(tmp_path):
    lon, _ = dem_lonlat()
    data = np.where(lon < 35.40, 30.0, 0.0)  # land west, sea east
    tile = write_dem(tmp_path / "coast.tif", data)
    roads = roads_at([(35.45, 31.22), (35.49, 31.35)], highway="motorway")
    with pytest.raises(InputDataError, match=r"motorway \(1 ways\)"):
        build_field(settings_auto(), tiles=[tile], roads=roads)


def test_a_listed_link_class_has_its_own_weight():
    weights = {"motorway": 2.0, "motorway_link": 0.5}
    assert road_weight("motorway_link", weights) == 0.5
    assert road_weight("motorway", weights) == 2.0
    assert road_weight("trunk_link", {"trunk": 1.7}) == 1.7
    assert road_weight("residential", weights) == 0.0


def test_unweighted_road_classes_count_the_ways_that_weigh_nothing():
    roads = gpd.GeoDataFrame(
        {"highway": ["residential", "motorway_link", "tertiary", "residential", "trunk"]},
        geometry=[LineString([(0, 0), (1, 1)])] * 5,
        crs="EPSG:4326",
    )
    assert unweighted_road_classes(roads, WEIGHTS) == [
        {"class": "residential", "ways": 2},
        {"class": "tertiary", "ways": 1},
    ]


# ---------------------------------------------------------------------------- real data


def test_auto_crs_gives_the_test_region_the_same_field_as_its_albers(mirror):
    """The San Juan test region (config/test.yaml) from the mirror, in Puerto Rico's Albers
    and in field.crs auto: both equal-area, so land and road areas agree (the cells differ
    only by where the grid falls)."""
    bbox = (-66.18, 18.30, -65.98, 18.50)
    inputs = {
        "tiles": sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
        "roads": gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg", bbox=bbox),
        "land": gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
    }
    albers = FieldSettings(bbox, ALBERS, 100.0, 2000.0, WEIGHTS, 50.0)
    auto = FieldSettings(bbox, auto_crs(bbox), 100.0, 2000.0, WEIGHTS, 50.0, crs_auto=True)
    fields = [build_field(s, **inputs)[0] for s in (albers, auto)]
    land = [int(f.land.sum()) for f in fields]
    roads = [int((f.importance > 0).sum()) for f in fields]
    assert land[1] == pytest.approx(land[0], rel=0.005)
    assert roads[1] == pytest.approx(roads[0], rel=0.01)
    heights = [float(f.elevation[f.land == 1].mean()) for f in fields]
    assert heights[1] == pytest.approx(heights[0], abs=1.0)
