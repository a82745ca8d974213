"""The field: grid, land, importance, elevation sources (synthetic data and the real mirror)."""

from __future__ import annotations

import json
import math

import geopandas as gpd
import numpy as np
import pytest
import rasterio
import rasterio.warp
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, box

from dronego.data.elevation import (
    SOURCE_CONTOURS,
    SOURCE_DEM,
    SOURCE_NEIGHBOURS,
    SOURCE_NONE,
    interpolate_points,
    raster_path,
)
from dronego.data.field import (
    BANDS,
    build_field,
    field_summary,
    rasterize_land,
    read_field,
    road_importance,
    road_weight,
    write_field,
)
from dronego.data.grid import Grid, grid_for_bounds
from dronego.data.run import FieldInputs, FieldOutputs, run_field

from helpers import ALBERS, WEIGHTS, field_settings, write_tile

# ---------------------------------------------------------------------------- grid


def test_grid_snaps_to_cell_multiples_with_margin():
    grid = grid_for_bounds((123, 456, 789, 1011), cell_size=100, margin=50, crs=ALBERS)
    assert grid.bounds == (0, 400, 900, 1100)
    assert grid.shape == (7, 9)


@settings(max_examples=200, deadline=None)
@given(
    x=st.floats(-1e6, 1e6),
    y=st.floats(-1e6, 1e6),
    w=st.floats(0, 5e4),
    h=st.floats(0, 5e4),
    cell=st.sampled_from([10.0, 30.0, 100.0, 250.0]),
    margin=st.floats(0, 5000),
)
def test_grid_is_the_smallest_snapped_cover(x, y, w, h, cell, margin):
    grid = grid_for_bounds((x, y, x + w, y + h), cell, margin, ALBERS)
    xmin, ymin, xmax, ymax = grid.bounds
    eps = 1e-6 * max(1.0, abs(x), abs(y))
    assert xmin <= x - margin + eps and xmax >= x + w + margin - eps
    assert ymin <= y - margin + eps and ymax >= y + h + margin - eps
    for edge in (xmin, ymin, xmax, ymax):
        assert abs(edge / cell - round(edge / cell)) < 1e-6
    assert xmin > x - margin - cell - eps and xmax < x + w + margin + cell + eps
    assert ymin > y - margin - cell - eps and ymax < y + h + margin + cell + eps


def test_rowcol_and_centres_agree():
    grid = grid_for_bounds((0, 0, 1000, 500), 100, 0, ALBERS)
    xs, ys = grid.centres()
    rows, cols = grid.rowcol(xs, ys)
    assert (rows == np.arange(5)[:, None]).all() and (cols == np.arange(10)[None, :]).all()
    assert not grid.contains(np.array([-1, 5]), np.array([0, 0])).any()


# ---------------------------------------------------------------------------- land and roads


def test_road_weight_links_take_parent_and_unknown_is_zero():
    assert road_weight("trunk_link", WEIGHTS) == pytest.approx(math.sqrt(3))
    assert road_weight("motorway", WEIGHTS) == 2.0
    assert road_weight("residential", WEIGHTS) == 0.0


def small_geographic_grid(cell=100.0, size_m=3000.0):
    """A grid near San Juan (in the Albers CRS)."""
    x0, y0 = 40000.0, 370000.0
    return grid_for_bounds((x0, y0, x0 + size_m, y0 + size_m), cell, 0, ALBERS)


def lines_in_grid_crs(grid, coords_list, classes):
    """Road lines given in grid coordinates (m), returned in EPSG:4326 like real inputs."""
    frame = gpd.GeoDataFrame(
        {"highway": classes}, geometry=[LineString(c) for c in coords_list], crs=grid.crs
    )
    return frame.to_crs("EPSG:4326")


def test_road_importance_centre_rule_and_highest_class_wins():
    grid = small_geographic_grid()
    xmin, ymin, xmax, ymax = grid.bounds
    ymid = ymin + 1550.0  # a cell-centre row: centres lie at ymin + 50 + k * 100
    roads = lines_in_grid_crs(
        grid,
        [
            [(xmin, ymid), (xmax, ymid)],  # secondary, horizontal, through centres
            [(xmin + 1550, ymin), (xmin + 1550, ymax)],  # motorway, vertical, crosses it
            [(xmin, ymin + 2520), (xmax, ymin + 2520)],  # trunk_link, 30 m off centre row 2550
        ],
        ["secondary", "motorway", "trunk_link"],
    )
    imp = road_importance(roads, grid, WEIGHTS, buffer_m=50)
    row_mid = grid.height - 1 - 15  # row of ymid
    col_mid = 15
    assert imp[row_mid, 0] == pytest.approx(1.0)
    assert imp[row_mid, col_mid] == pytest.approx(2.0)  # overlap keeps the highest
    assert imp[0, col_mid] == pytest.approx(2.0)
    # Buffer of 50 m around y = 2520 contains centres at 2550 and 2480? (2480 is 40 m off: yes,
    # 2450 is 70 m off: no) -> rows of centres 2550 and 2450: only 2550 lies within 50 m.
    row_2550 = grid.height - 1 - 25
    row_2450 = grid.height - 1 - 24
    assert imp[row_2550, 3] == pytest.approx(math.sqrt(3))
    assert imp[row_2450, 3] == 0.0
    # Off-road cells weigh nothing.
    assert imp[5, 3] == 0.0


def test_rasterize_land_uses_cell_centres():
    grid = small_geographic_grid()
    xmin, ymin, _, _ = grid.bounds
    # Polygon edge at x = xmin + 1040: centres at ..., 950, 1050 -> columns 0..9 are land.
    poly = gpd.GeoSeries([box(xmin - 10, ymin - 10, xmin + 1040, ymin + 3010)], crs=grid.crs)
    land = rasterize_land(poly.to_crs("EPSG:4326").iloc[0], grid)
    assert land[:, :10].all() and not land[:, 11:].any()
    assert land[:, 10].sum() == 0  # centre 1050 lies 10 m outside


# ---------------------------------------------------------------------------- elevation


@settings(max_examples=50, deadline=None)
@given(a=st.floats(-5, 5), b=st.floats(-5, 5), c=st.floats(-100, 100))
def test_linear_interpolation_reproduces_a_plane(a, b, c):
    rng = np.random.default_rng(1)
    points = rng.uniform(0, 100, size=(200, 2))
    points = np.vstack([points, [[0, 0], [0, 100], [100, 0], [100, 100]]])
    values = a * points[:, 0] + b * points[:, 1] + c
    targets = rng.uniform(0, 100, size=(50, 2))
    got = interpolate_points(points, values, targets)
    assert np.allclose(got, a * targets[:, 0] + b * targets[:, 1] + c, atol=1e-6)


def test_raster_path_reads_zipped_hgt(mirror):
    path = raster_path(mirror / "elevation/srtm1/N18W066.hgt.zip")
    assert path.startswith("/vsizip/") and path.endswith("N18W066.hgt")
    with rasterio.open(path) as src:
        assert src.shape == (3601, 3601)


def synthetic_inputs(tmp_path):
    """A 0.1 x 0.1 degree island near San Juan: DEM on its east half only, contours, roads."""
    west, south, east, north = -66.20, 18.30, -66.10, 18.40
    tile = write_tile(tmp_path / "east.tif", west=-66.15, north=18.45, size=240, res=1 / 1200)
    land = gpd.GeoDataFrame(
        geometry=[box(west + 0.01, south + 0.01, east - 0.01, north - 0.01)], crs="EPSG:4326"
    )
    contours = gpd.GeoDataFrame(
        {"Contour": [50.0, 100.0]},
        geometry=[
            box(west + 0.03, south + 0.03, east - 0.03, north - 0.03).exterior,
            box(west + 0.045, south + 0.045, east - 0.045, north - 0.045).exterior,
        ],
        crs="EPSG:4326",
    )
    roads = gpd.GeoDataFrame(
        {"highway": ["primary", "motorway"]},
        geometry=[
            LineString([(west, 18.35), (east, 18.35)]),
            LineString([(-66.15, north), (-66.15, north + 0.2)]),
        ],  # second one at sea
        crs="EPSG:4326",
    )
    return dict(
        bbox=[west, south, east, north], tiles=[tile], land=land, contours=contours, roads=roads
    )


def synthetic_field(tmp_path, with_contours: bool, cell_size_m: float = 100, margin_m=500):
    """build_field on :func:`synthetic_inputs`, with or without the contour layer."""
    data = synthetic_inputs(tmp_path)
    return build_field(
        field_settings(data["bbox"], cell_size_m, margin_m),
        tiles=data["tiles"],
        roads=data["roads"],
        land=data["land"],
        contours=data["contours"] if with_contours else None,
    )


def test_build_field_sources_sea_and_roads(tmp_path):
    field, diagnostics = synthetic_field(tmp_path, with_contours=True)
    on_land = field.land == 1
    assert set(np.unique(field.elevation_source[on_land])) == {SOURCE_DEM, SOURCE_CONTOURS}
    assert (field.elevation_source[~on_land] == SOURCE_NONE).all()
    assert (field.elevation[~on_land] == 0).all()
    xs, _ = field.grid.centres()
    x_split, _ = field.grid.lonlat_to_xy(-66.15, 18.35)
    east_land = on_land & (xs > x_split + 200)
    west_land = on_land & (xs < x_split - 200)
    assert (field.elevation_source[east_land] == SOURCE_DEM).all()
    assert (field.elevation_source[west_land] == SOURCE_CONTOURS).all()
    # Contour interpolation stays between the coast (0 m) and the top contour (100 m).
    contour_values = field.elevation[field.elevation_source == SOURCE_CONTOURS]
    assert contour_values.min() >= 0 and contour_values.max() <= 100
    assert (field.importance[~on_land] == 0).all()
    assert np.isclose(field.importance[on_land].max(), math.sqrt(2))
    assert diagnostics["contours_vs_dem"]["cells"] > 0
    summary = field_summary(field, WEIGHTS, diagnostics)
    assert summary["road_cells_per_weight"][0]["classes"] == ["primary"]
    shares = summary["elevation_source_share"]
    assert shares["dem_tile"] + shares["contour_interpolation"] == pytest.approx(1.0)


def test_build_field_without_contours_fills_from_neighbours(tmp_path):
    field, _ = synthetic_field(tmp_path, with_contours=False)
    on_land = field.land == 1
    assert set(np.unique(field.elevation_source[on_land])) == {SOURCE_DEM, SOURCE_NEIGHBOURS}
    assert not np.isnan(field.elevation).any()


def test_build_field_derives_land_from_elevation(tmp_path):
    # DEM: a plane > 0 m except a 0 m sea strip; land = the patches above 0 m with a road:
    # the road runs on the east patch only, so the west patch is dropped.
    tile = tmp_path / "t.tif"
    cols = np.mgrid[0:120, 0:120][1]
    data = (5 + cols).astype(np.int16)
    data[:, 50:55] = 0  # a channel splits a small west patch from the main east patch
    profile = {
        "driver": "GTiff",
        "width": 120,
        "height": 120,
        "count": 1,
        "dtype": "int16",
        "crs": "EPSG:4326",
        "transform": rasterio.transform.from_origin(-66.2, 18.4, 1 / 1200, 1 / 1200),
        "nodata": -32768,
    }
    with rasterio.open(tile, "w", **profile) as dst:
        dst.write(data, 1)
    roads = gpd.GeoDataFrame(
        {"highway": ["secondary"]},
        geometry=[LineString([(-66.15, 18.35), (-66.11, 18.35)])],
        crs="EPSG:4326",
    )
    field, _ = build_field(
        field_settings((-66.2, 18.3, -66.1, 18.4)),
        tiles=[tile],
        roads=roads,
    )
    xs, _ = field.grid.centres()
    x_channel, _ = field.grid.lonlat_to_xy(-66.2 + 52 / 1200, 18.35)
    assert field.land[xs > x_channel + 300].mean() > 0.95
    assert field.land[xs < x_channel - 300].sum() == 0


def test_field_geotiff_round_trip_with_band_names(tmp_path):
    # 250 m cells (not a multiple of the roads' offsets, so that road cells exist).
    field, _ = synthetic_field(tmp_path, with_contours=False, cell_size_m=250, margin_m=0)
    write_field(field, tmp_path / "field.tif")
    with rasterio.open(tmp_path / "field.tif") as src:
        assert src.descriptions == BANDS
        assert src.crs.to_dict()["proj"] == "aea"
        assert src.res == (250.0, 250.0)
    back = read_field(tmp_path / "field.tif")
    for name in BANDS:
        assert np.array_equal(back.band(name), field.band(name))
    assert isinstance(back.grid, Grid) and back.grid.shape == field.grid.shape


def retrieved_folder(folder, name, data, role):
    """A retrieve rule's folder: ``data`` (a GeoDataFrame, written as GeoPackage, or the path
    of a file, moved in) and its provenance.json, whose record is returned."""
    folder.mkdir(parents=True)
    if isinstance(data, gpd.GeoDataFrame):
        data.to_file(folder / name, driver="GPKG")
    else:
        data.rename(folder / name)
    record = {"role": role, "source": f"unit test {role}"}
    (folder / "provenance.json").write_text(json.dumps(record))
    return record


#: Destinations on the synthetic island: on its DEM half (east), on its contour half (west,
#: land only with the outline: without it, land is where the DEM is above 0 m).
ISLAND_DESTINATIONS = {
    "EAST": "East clinic,18.36,-66.12,1,0,1",
    "WEST": "West clinic,18.34,-66.18,0,2,0",
}


@pytest.mark.parametrize("outline", [True, False])
def test_run_field_writes_the_field_and_its_summary(tmp_path, caplog, outline):
    """The entry point of rule build_field, on synthetic retrieved folders: with the land
    outline and contours, or with neither (land from the DEM: the primary road then starts on
    the DEM, since a road cell outside every DEM is an error without an outline)."""
    data = synthetic_inputs(tmp_path)
    if not outline:
        primary = data["roads"]["highway"] == "primary"
        data["roads"].loc[primary, "geometry"] = LineString([(-66.14, 18.35), (-66.10, 18.35)])
    provenance = [
        retrieved_folder(tmp_path / "elevation", "east.tif", data["tiles"][0], "elevation"),
        retrieved_folder(tmp_path / "roads", "roads.gpkg", data["roads"], "roads"),
    ]
    # Contours as line strings: GPKG writers do not take the inputs' linear rings.
    data["contours"] = data["contours"].set_geometry(
        [LineString(ring.coords) for ring in data["contours"].geometry]
    )
    folders = {}
    if outline:
        for role in ("land", "contours"):
            provenance.append(retrieved_folder(tmp_path / role, f"{role}.gpkg", data[role], role))
            folders[role] = tmp_path / role
    ids = ["EAST", "WEST"] if outline else ["EAST"]
    (tmp_path / "destinations.csv").write_text(
        "id,name,lat,lon,MED1,MED2,MED3\n" + "".join(f"{d},{ISLAND_DESTINATIONS[d]}\n" for d in ids)
    )
    outputs = FieldOutputs.in_folder(tmp_path / "results" / "field")
    settings = field_settings(data["bbox"], cell_size_m=100, margin_m=500)
    with caplog.at_level("WARNING", logger="dronego.data.run"):
        run = run_field(
            FieldInputs(
                elevation=tmp_path / "elevation",
                roads=tmp_path / "roads",
                destinations=tmp_path / "destinations.csv",
                **folders,
            ),
            settings,
            outputs,
        )
    assert outputs.field == tmp_path / "results" / "field" / "field.tif"
    with rasterio.open(outputs.field) as src:
        assert src.descriptions == BANDS
        assert src.res == (100.0, 100.0)
        land = src.read(BANDS.index("land") + 1)
        importance = src.read(BANDS.index("importance") + 1)
        sources = src.read(BANDS.index("elevation_source") + 1)
        transform, crs = src.transform, src.crs
    assert np.array_equal(land, run.field.land)
    summary = json.loads(outputs.summary.read_text())
    assert summary["land_cells"] == int((land == 1).sum()) > 0
    assert summary["road_cells"] == int((importance > 0).sum()) > 0
    on_land = land == 1
    shares = summary["elevation_source_share"]
    for code, name in ((SOURCE_DEM, "dem_tile"), (SOURCE_CONTOURS, "contour_interpolation")):
        assert shares[name] == pytest.approx((sources[on_land] == code).mean(), abs=1e-4)
    assert (shares["contour_interpolation"] > 0) == outline
    assert summary["provenance"] == provenance  # every dataset read, in order
    # Each destination lies in the cell of the GeoTIFF that holds its point.
    assert [d["id"] for d in summary["destinations"]] == ids
    for d in summary["destinations"]:
        (x,), (y,) = rasterio.warp.transform("EPSG:4326", crs, [d["lon"]], [d["lat"]])
        assert (d["row"], d["col"]) == rasterio.transform.rowcol(transform, x, y)
        assert land[d["row"], d["col"]] == 1
    # The roads carry a primary and a motorway: the other weighted classes are warned of.
    ways = {row["class"]: row["ways"] for row in summary["road_classes"]}
    assert ways == {"motorway": 1, "trunk": 0, "primary": 1, "secondary": 0}
    assert summary["unweighted_road_classes"] == []
    assert summary["crs"] == settings.crs and summary["crs_rule"] == "field.crs"
    assert summary["land"]["rule"].startswith("outline" if outline else "elevation")
    warned = sorted(
        r.getMessage().split()[4] for r in caplog.records if r.name == "dronego.data.run"
    )
    assert warned == ["secondary", "trunk"]


# ---------------------------------------------------------------------------- real data


def test_puerto_rico_field_matches_the_model(pr_field):
    field, diagnostics = pr_field
    summary = field_summary(field, WEIGHTS, diagnostics)
    assert summary["shape"] == {
        "rows": 693,
        "columns": 1820,
    }  # docs/model.md section 2: about 693 x 1820
    assert 850_000 < summary["land_cells"] < 890_000  # about 870 000
    shares = summary["elevation_source_share"]
    assert 0.6 < shares["contour_interpolation"] < 0.68  # about 64 % from the contours
    check = diagnostics["contours_vs_dem"]
    assert check["correlation"] > 0.98 and check["rmse_m"] < 30 and abs(check["bias_m"]) < 5
    assert {r["classes"][0] for r in summary["road_cells_per_weight"]} == {
        "motorway",
        "trunk",
        "secondary",
    }
    assert summary["elevation_m"]["max"] > 1000


def test_road_class_counts_name_the_classes_the_roads_carry():
    import geopandas as gpd
    from shapely.geometry import LineString

    from dronego.data.field import road_class_counts

    line = LineString([(0, 0), (1, 1)])
    roads = gpd.GeoDataFrame(
        {"highway": ["motorway", "motorway_link", "secondary", "residential"]},
        geometry=[line] * 4,
    )
    weights = {"motorway": 2.0, "trunk": 1.7320508, "primary": 1.4142136, "secondary": 1.0}
    counts = {r["class"]: r["ways"] for r in road_class_counts(roads, weights)}
    assert counts == {"motorway": 2, "trunk": 0, "primary": 0, "secondary": 1}
