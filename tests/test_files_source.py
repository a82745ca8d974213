"""data.source files: roads from an OSM extract (.osm.pbf written here with pyosmium) or a
vector file, DEMs in any CRS (a UTM GeoTIFF), provenance, the field built from them, the
equivalence with the mirror run, and every bad input failing early with the file named."""

from __future__ import annotations

import json
import re
from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import rasterio
from pyproj import Transformer
from scipy.ndimage import binary_erosion
from shapely.geometry import LineString, MultiLineString, box

from dronego.data.elevation import SOURCE_NEIGHBOURS, SOURCE_NONE, mosaic_to_grid
from dronego.data.field import FieldSettings, build_field, field_grid, road_importance
from dronego.data.files import (
    copy_elevation_files,
    copy_layer_file,
    copy_roads_file,
    read_roads_file,
)
from dronego.data.grid import grid_for_bounds
from dronego.data.retrieve import dataset_files, read_dataset_layer
from dronego.data.run import FieldInputs, FieldOutputs, run_field
from dronego.errors import InputDataError

from helpers import (
    ALBERS,
    BBOX,
    CLASSES,
    UTM,
    WEIGHTS,
    field_settings,
    sha256,
    toy_ways,
    utm_plane,
    write_pbf,
    write_utm_dem,
)

# ---------------------------------------------------------------------------- roads


@pytest.mark.parametrize("name", ["extract.osm.pbf", "extract.osm"])
def test_osm_extract_keeps_only_configured_classes_with_provenance(tmp_path, name):
    src = write_pbf(tmp_path / name, toy_ways())
    out = tmp_path / "roads"
    out.mkdir()
    record = copy_roads_file(src, CLASSES, out / "roads.gpkg", bbox=BBOX)
    roads = read_dataset_layer(out)
    assert sorted(roads["highway"]) == ["motorway", "primary", "secondary"]
    assert roads.crs.to_epsg() == 4326
    assert sorted(roads["ref"]) == ["R1", "R2", "R3"]
    assert sorted(roads["osm_id"]) == ["way/1", "way/2", "way/3"]
    assert record["mode"] == "files" and record["role"] == "roads"
    (entry,) = record["files"]
    assert entry["sha256"] == sha256(src)
    assert entry["bytes"] == src.stat().st_size
    assert entry["origin"] == str(src.resolve()) and "licence" not in entry


def test_osm_extract_outside_bbox_is_clipped_away(tmp_path):
    ways = [*toy_ways(), ("motorway", [(-65.5, 18.0), (-65.4, 18.0)])]
    roads = read_roads_file(write_pbf(tmp_path / "x.osm.pbf", ways), CLASSES, bbox=BBOX)
    assert len(roads) == 3


def test_vector_roads_take_their_class_from_the_attribute(tmp_path):
    lines = [LineString(points) for _, points in toy_ways()]
    frame = gpd.GeoDataFrame(
        {"fclass": [c for c, _ in toy_ways()]}, geometry=lines, crs="EPSG:4326"
    ).to_crs(UTM)
    path = tmp_path / "roads.gpkg"
    frame.to_file(path)
    roads = read_roads_file(path, CLASSES, attribute="fclass", bbox=BBOX)
    assert sorted(roads["highway"]) == ["motorway", "primary", "secondary"]
    assert roads.crs.to_epsg() == 4326
    assert roads.geometry.iloc[0].coords[0] == pytest.approx((-66.095, 18.425), abs=1e-7)
    with pytest.raises(InputDataError, match=r"roads\.gpkg: no attribute 'kind'.*fclass"):
        read_roads_file(path, CLASSES, attribute="kind")


# ---------------------------------------------------------------------------- elevation


def test_utm_dem_is_reprojected_onto_the_field_and_nodata_honoured(tmp_path):
    dem = write_utm_dem(tmp_path / "dem_utm.tif")
    out = tmp_path / "elevation"
    out.mkdir()
    record = copy_elevation_files([str(dem)], BBOX, out)
    assert record["files"][0]["sha256"] == sha256(dem)
    assert record["uncovered_share"] == 0.0
    grid = grid_for_bounds(
        Transformer.from_crs("EPSG:4326", ALBERS, always_xy=True).transform_bounds(*BBOX),
        100.0,
        0,
        ALBERS,
    )
    elevation = mosaic_to_grid(dataset_files(out), grid)
    rows, cols = np.mgrid[0 : grid.height, 0 : grid.width]
    x, y = grid.transform * (cols + 0.5, rows + 0.5)
    ux, uy = Transformer.from_crs(ALBERS, UTM, always_xy=True).transform(x, y)
    expected = utm_plane(ux, uy)
    valid = np.isfinite(elevation)
    # The hole (600 x 600 m of nodata) leaves NaN cells: never the nodata value averaged in.
    assert (~valid).sum() >= 16
    assert np.nanmin(elevation) > 0
    # A plane averaged over a cell is its value at the cell's centre, to the 30 m pixels (0.2 m
    # at its slope of 2.2 cm/m); cells half in the hole average the pixels left (up to 1.1 m).
    error = np.abs(elevation[valid] - expected[valid])
    assert np.percentile(error, 99) < 0.3 and error.max() < 1.5


def test_several_dems_are_all_copied(tmp_path):
    west = write_utm_dem(tmp_path / "a.tif", bbox=(-66.10, 18.40, -66.075, 18.45), hole=False)
    east = write_utm_dem(tmp_path / "b.tif", bbox=(-66.075, 18.40, -66.05, 18.45), hole=False)
    out = tmp_path / "elevation"
    out.mkdir()
    record = copy_elevation_files(str(tmp_path / "*.tif"), BBOX, out)
    assert [Path(f["origin"]).name for f in record["files"]] == ["a.tif", "b.tif"]
    assert [f["sha256"] for f in record["files"]] == [sha256(west), sha256(east)]
    assert sorted(p.name for p in dataset_files(out)) == ["a.tif", "b.tif"]


def test_dems_in_two_crss_are_mosaicked_each_in_its_own(tmp_path):
    """The west half in UTM 19 N and the east half warped to EPSG:4326: one field from both."""
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    west = write_utm_dem(tmp_path / "west.tif", bbox=(-66.10, 18.40, -66.075, 18.45), hole=False)
    east_utm = write_utm_dem(
        tmp_path / "east_utm.tif", bbox=(-66.075, 18.40, -66.05, 18.45), hole=False
    )
    east = tmp_path / "east_4326.tif"
    with rasterio.open(east_utm) as src:
        transform, width, height = calculate_default_transform(
            src.crs, "EPSG:4326", src.width, src.height, *src.bounds
        )
        profile = src.profile | {"crs": "EPSG:4326", "transform": transform}
        with rasterio.open(east, "w", **profile | {"width": width, "height": height}) as dst:
            reproject(
                rasterio.band(src, 1),
                rasterio.band(dst, 1),
                dst_nodata=src.nodata,
                resampling=Resampling.bilinear,
            )
    grid = grid_for_bounds(
        Transformer.from_crs("EPSG:4326", ALBERS, always_xy=True).transform_bounds(*BBOX),
        100.0,
        0,
        ALBERS,
    )
    elevation = mosaic_to_grid([west, east], grid)
    rows, cols = np.mgrid[0 : grid.height, 0 : grid.width]
    x, y = grid.transform * (cols + 0.5, rows + 0.5)
    expected = utm_plane(*Transformer.from_crs(ALBERS, UTM, always_xy=True).transform(x, y))
    assert np.isfinite(elevation).mean() > 0.99
    error = np.abs(elevation - expected)
    assert np.nanpercentile(error, 99) < 0.5 and np.nanmax(error) < 1.5


# ---------------------------------------------------------------------------- the field


def retrieved_folders(tmp_path):
    """The folders of a files-mode run: roads, elevation and field, made empty."""
    folders = {name: tmp_path / name for name in ("roads", "elevation", "field")}
    for folder in folders.values():
        folder.mkdir()
    return folders


def field_from_records(tmp_path, folders, records, destination):
    """``run_field`` on the retrieved ``folders`` after writing each (folder, provenance
    record) of ``records`` beside its files, with one destination (a CSV row after
    ``id,name,lat,lon,MED1,MED2,MED3``)."""
    for folder, record in records:
        (folder / "provenance.json").write_text(json.dumps(record))
    destinations = tmp_path / "destinations.csv"
    destinations.write_text(f"id,name,lat,lon,MED1,MED2,MED3\n{destination}\n")
    return run_field(
        FieldInputs(folders["elevation"], folders["roads"], destinations),
        field_settings(BBOX),
        FieldOutputs.in_folder(folders["field"]),
    )


def test_field_from_files_end_to_end(tmp_path):
    folders = retrieved_folders(tmp_path)
    pbf = write_pbf(tmp_path / "region.osm.pbf", toy_ways())
    dem = write_utm_dem(tmp_path / "dem.tif", hole=False)
    records = (
        (
            folders["roads"],
            copy_roads_file(pbf, CLASSES, folders["roads"] / "roads.gpkg", bbox=BBOX),
        ),
        (folders["elevation"], copy_elevation_files(str(dem), BBOX, folders["elevation"])),
    )
    run = field_from_records(tmp_path, folders, records, "H,Hospital,18.425,-66.075,1,0,0")
    counts = {row["class"]: row["ways"] for row in run.summary["road_classes"]}
    assert counts == {"motorway": 1, "trunk": 0, "primary": 1, "secondary": 1}
    assert run.field.land.sum() == run.field.land.size  # no sea: the plane is above 0 m
    assert (run.field.importance == WEIGHTS["motorway"]).sum() > 30
    assert run.summary["provenance"][1]["files"][0]["sha256"] == sha256(pbf)
    assert (folders["field"] / "field.tif").is_file()


def test_report_lists_each_file_with_its_sha256(tmp_path):
    from dronego.report.provenance import provenance_table

    first = write_utm_dem(tmp_path / "a.tif", bbox=(-66.10, 18.40, -66.075, 18.45), hole=False)
    second = write_utm_dem(tmp_path / "b.tif", bbox=(-66.075, 18.40, -66.05, 18.45), hole=False)
    out = tmp_path / "elevation"
    out.mkdir()
    record = copy_elevation_files([str(first), str(second)], BBOX, out)
    (out / "provenance.json").write_text(json.dumps(record))
    table = provenance_table([out / "provenance.json"])
    assert table["dataset"].tolist() == ["a.tif", "b.tif"]
    assert table["sha256"].tolist() == [sha256(first), sha256(second)]
    assert table["source"].tolist() == [f"files: {first.resolve()}", f"files: {second.resolve()}"]
    assert table["mode"].tolist() == ["files", "files"] and table["files"].tolist() == [1, 1]


# ---------------------------------------------------------------------------- coastal regions

#: The land of the coastal region: the west half of BBOX, the only part its DEM covers (the
#: east half is open sea, for which e.g. Copernicus GLO-30 publishes no tile).
WEST = (-66.10, 18.40, -66.075, 18.45)


#: Roads on the DEM's part of BBOX only: (class, lon/lat points).
COASTAL_WAYS = [
    ("motorway", [(-66.095, 18.425), (-66.082, 18.425)]),
    ("primary", [(-66.09, 18.405), (-66.09, 18.445)]),
]


def coastal_roads(*extra):
    """:data:`COASTAL_WAYS` plus ``extra`` ways, as a roads layer (EPSG:4326)."""
    ways = [*COASTAL_WAYS, *extra]
    return gpd.GeoDataFrame(
        {"highway": [c for c, _ in ways]},
        geometry=[LineString(points) for _, points in ways],
        crs="EPSG:4326",
    )


def outside_dem(grid, dem):
    """Cells of ``grid`` whose centre lies outside the bounds of ``dem``: the centres
    projected to the DEM's CRS and compared with its bounds (not the library's footprint)."""
    with rasterio.open(dem) as src:
        left, bottom, right, top = src.bounds
        crs = src.crs
    xs, ys = grid.centres()
    ux, uy = Transformer.from_crs(grid.crs, crs, always_xy=True).transform(xs, ys)
    return ~((ux >= left) & (ux <= right) & (uy >= bottom) & (uy <= top))


def test_coastal_region_from_files_is_copied_and_built_with_its_sea(tmp_path, caplog):
    """A DEM on the west half of the bbox only: retrieval copies it with a warning (no error),
    and the field makes the uncovered east half sea and states its share in summary.json."""
    folders = retrieved_folders(tmp_path)
    dem = write_utm_dem(tmp_path / "west.tif", bbox=WEST, hole=False)
    pbf = write_pbf(tmp_path / "coast.osm.pbf", COASTAL_WAYS)
    with caplog.at_level("WARNING", logger="dronego.data.files"):
        record = copy_elevation_files(str(dem), BBOX, folders["elevation"])
    assert [p.name for p in dataset_files(folders["elevation"])] == ["west.tif"]
    assert 0.35 < record["uncovered_share"] < 0.45
    (message,) = [r.getMessage() for r in caplog.records if r.name == "dronego.data.files"]
    assert f"{100 * record['uncovered_share']:.1f} % of the bbox" in message
    assert "the field stage decides" in message and "sea unless they hold a road" in message
    records = (
        (folders["roads"], copy_roads_file(pbf, CLASSES, folders["roads"] / "roads.gpkg")),
        (folders["elevation"], record),
    )
    run = field_from_records(tmp_path, folders, records, "H,Hospital,18.425,-66.09,1,0,0")
    outside = outside_dem(run.field.grid, dem)
    assert outside[:, -1].all() and not outside[:, 0].any()
    assert (run.field.land[outside] == 0).all()
    summary = json.loads((folders["field"] / "summary.json").read_text())
    assert summary["land"]["uncovered_sea_share"] == pytest.approx(outside.mean(), abs=2e-4)
    assert summary["land"]["uncovered_sea_km2"] == pytest.approx(outside.sum() / 100, abs=0.02)


@pytest.mark.parametrize("outline", [False, True])
def test_cells_outside_every_dem_are_sea_and_voids_inside_are_filled(tmp_path, caplog, outline):
    """The coastal region (its DEM with a nodata void in the middle) with or without a land
    outline: every cell outside the DEM's footprint is sea (land 0, importance 0, never
    filled from its neighbours), the void inside it is filled, and the share made sea is
    logged and in the diagnostics."""
    dem = write_utm_dem(tmp_path / "west.tif", bbox=WEST, hole=True)
    land = None
    if outline:  # the coast a little west of the DEM's east edge; the grid 1 km beyond it
        land = gpd.GeoDataFrame(geometry=[box(-66.10, 18.40, -66.078, 18.45)], crs="EPSG:4326")
    settings = field_settings(BBOX, margin_m=1000.0 if outline else 0.0)
    with caplog.at_level("WARNING", logger="dronego.data.field"):
        field, diagnostics = build_field(settings, tiles=[dem], roads=coastal_roads(), land=land)
    outside = outside_dem(field.grid, dem)
    assert 0.2 < outside.mean() < 0.8
    assert (field.land[outside] == 0).all() and (field.importance[outside] == 0).all()
    assert (field.elevation[outside] == 0).all()
    assert (field.elevation_source[outside] == SOURCE_NONE).all()
    assert field.land.sum() > 0.3 * field.land.size
    assert (field.importance > 0).sum() > 40
    # The void inside the DEM (600 x 600 m of nodata) is land, filled from its neighbours.
    void = np.isnan(mosaic_to_grid([dem], field.grid)) & ~outside
    assert void.sum() >= 16
    assert (field.land[void] == 1).all() and (
        field.elevation_source[void] == SOURCE_NEIGHBOURS
    ).all()
    block = diagnostics["land"]
    assert block["uncovered_sea_share"] == pytest.approx(outside.mean(), abs=2 / outside.size)
    assert block["uncovered_sea_km2"] == pytest.approx(outside.sum() / 100, abs=0.03)
    (message,) = [r.getMessage() for r in caplog.records if "outside every DEM" in r.getMessage()]
    assert f"{100 * block['uncovered_sea_share']:.1f} % of the grid" in message
    assert f"{block['uncovered_sea_km2']:.2f} km²" in message


@pytest.mark.parametrize("contours", [False, True])
def test_a_road_outside_every_dem_is_an_error_naming_its_cells_and_the_fix(tmp_path, contours):
    """Without a land outline (contours are then not used) a road running off the DEM into
    the uncovered part of the bbox stops build_field, before anything is written."""
    dem = write_utm_dem(tmp_path / "west.tif", bbox=WEST, hole=False)
    roads = coastal_roads(("secondary", [(-66.085, 18.43), (-66.055, 18.43)]))
    layer = None
    if contours:
        layer = gpd.GeoDataFrame(
            {"Contour": [50.0]}, geometry=[box(*BBOX).buffer(-0.01).exterior], crs="EPSG:4326"
        )
    settings = field_settings(BBOX)
    grid = field_grid(BBOX, None, settings.crs, settings.cell_size_m, settings.margin_m)
    stray = (road_importance(roads, grid, WEIGHTS, 50.0) > 0) & outside_dem(grid, dem)
    assert stray.sum() > 10
    with pytest.raises(InputDataError) as info:
        build_field(settings, tiles=[dem], roads=roads, contours=layer)
    message = str(info.value)
    assert re.search(rf"\b{stray.sum()} road cells\b", message), message
    assert re.search(r"lat 18\.4[23]\d*, lon -66\.0[5-8]\d*", message), message
    assert f"{100 * outside_dem(grid, dem).mean():.1f} % of the grid" in message
    assert "add the DEM tiles that cover them (data.files.elevation), or shrink region.bbox" in (
        message
    )


# ---------------------------------------------------------------------------- equivalence


def test_mirror_inputs_given_as_files_give_the_same_field(tmp_path, mirror):
    """The San Juan test region from the mirror, and from the same inputs as files: roads
    as a GeoPackage and as an .osm.pbf, the SRTM tile as one GeoTIFF in UTM zone 20 N."""
    bbox = (-66.18, 18.30, -65.98, 18.50)
    settings = FieldSettings(bbox, ALBERS, 100.0, 2000.0, WEIGHTS, 50.0)
    roads = gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg")
    land = mirror / "land/pr_osm_island.gpkg"
    contours = mirror / "elevation/contours/contprl010a_contours.gpkg"
    tiles = sorted((mirror / "elevation/srtm1").glob("*.hgt.zip"))
    reference, _ = build_field(
        settings,
        tiles=tiles,
        roads=roads,
        land=gpd.read_file(land),
        contours=gpd.read_file(contours),
    )

    clipped = roads.clip(box(-66.4, 18.1, -65.8, 18.7))
    gpkg = tmp_path / "roads.gpkg"
    clipped[["highway", "geometry"]].to_file(gpkg)
    ways = []
    for highway, geometry in zip(clipped["highway"], clipped.geometry, strict=True):
        parts = geometry.geoms if isinstance(geometry, MultiLineString) else [geometry]
        ways += [(highway, list(part.coords)) for part in parts if part.geom_type == "LineString"]
    pbf = write_pbf(tmp_path / "roads.osm.pbf", ways)

    # The SRTM tile east of 66 W, reprojected to one 10 m GeoTIFF in EPSG:32620.
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    from dronego.data.elevation import raster_path

    tile = mirror / "elevation/srtm1/N18W066.hgt.zip"
    dem = tmp_path / "dem_32620.tif"
    with rasterio.open(raster_path(tile)) as src:
        window = rasterio.windows.Window(0, 1620, 540, 1080)  # 66 to 65.85 W, 18.55 to 18.25 N
        data = src.read(1, window=window)
        transform = src.window_transform(window)
        height, width = data.shape
        west, north = transform * (0, 0)
        east, south = transform * (width, height)
        dst_t, dst_w, dst_h = calculate_default_transform(
            src.crs, "EPSG:32620", width, height, west, south, east, north, resolution=10
        )
        out = np.full((dst_h, dst_w), -32768, dtype=np.int16)
        reproject(
            data,
            out,
            src_transform=transform,
            src_crs=src.crs,
            src_nodata=src.nodata,
            dst_transform=dst_t,
            dst_crs="EPSG:32620",
            dst_nodata=-32768,
            resampling=Resampling.bilinear,
        )
    profile = dict(driver="GTiff", width=dst_w, height=dst_h, count=1, dtype="int16")
    with rasterio.open(dem, "w", crs="EPSG:32620", transform=dst_t, nodata=-32768, **profile) as d:
        d.write(out, 1)

    folders = {n: tmp_path / n for n in ("elevation", "land", "contours", "gpkg", "pbf")}
    for folder in folders.values():
        folder.mkdir()
    copy_elevation_files(str(dem), bbox, folders["elevation"], contours=True)
    copy_layer_file(land, "land", folders["land"] / "land.gpkg")
    copy_layer_file(contours, "contours", folders["contours"] / "contours.gpkg")
    classes = list(WEIGHTS)
    copy_roads_file(gpkg, classes, folders["gpkg"] / "roads.gpkg", bbox=bbox)
    copy_roads_file(pbf, classes, folders["pbf"] / "roads.gpkg", bbox=bbox)

    ref_roads = reference.importance > 0
    ref_dem = reference.elevation_source == 1
    for kind in ("gpkg", "pbf"):
        field, _ = build_field(
            settings,
            tiles=dataset_files(folders["elevation"]),
            roads=read_dataset_layer(folders[kind]),
            land=read_dataset_layer(folders["land"]),
            contours=read_dataset_layer(folders["contours"]),
        )
        assert field.grid.shape == reference.grid.shape
        road = field.importance > 0
        shared = (road & ref_roads).sum() / (road | ref_roads).sum()
        assert shared >= 0.99, (kind, shared)
        assert np.array_equal(field.land, reference.land)
        # Cells away from the DEM's edge (66 W): a cell the edge cuts averages other pixels.
        interior = binary_erosion(ref_dem, iterations=2)
        both = interior & (field.elevation_source == 1) & (reference.land == 1)
        dz = field.elevation[both] - reference.elevation[both]
        diff = np.abs(dz)
        print(
            kind,
            f"shared road cells {shared:.4f}",
            f"DEM cells {both.sum()}",
            f"median |dz| {np.median(diff):.2f} m, p99 {np.percentile(diff, 99):.2f} m",
            f"max {diff.max():.2f} m, mean dz {np.mean(dz):.3f} m",
        )
        assert both.sum() >= 0.99 * (interior & (reference.land == 1)).sum()
        # Tolerance: the tile resampled twice (bilinear to 10 m UTM, then averaged onto the
        # 100 m cells) moves a cell's mean in steep terrain; measured: median 0.44 m, 99th
        # percentile 5.5 m, bias +0.24 m.
        assert np.median(diff) < 1.0 and np.percentile(diff, 99) < 8.0
        assert abs(np.mean(dz)) < 0.5


def test_bench_data_reads_a_generated_extract(capsys, mirror):
    from dronego.bench import main

    assert main(["data", "--ways", "400", "--nodes-per-way", "3"]) == 0
    out = capsys.readouterr().out
    assert "extract: 400 ways x 3 nodes" in out
    assert (
        "(read_osm_roads): 400 ways" in out
        and "pyosmium (locations + WKB factory): 400 ways" in out
    )
    assert "roads file to field (San Juan test region, 235 x 253 cells)" in out


# ---------------------------------------------------------------------------- bad input


def test_pbf_without_configured_classes_names_the_classes_found(tmp_path):
    ways = [("residential", [(-66.09, 18.41), (-66.06, 18.44)])] * 2 + toy_ways()[-1:]
    src = write_pbf(tmp_path / "small.osm.pbf", ways)
    out = tmp_path / "roads.gpkg"
    with pytest.raises(
        InputDataError,
        match=r"small\.osm\.pbf: no road of the configured classes.*"
        r"residential \(2\), footway \(1\)",
    ):
        copy_roads_file(src, CLASSES, out, bbox=BBOX)
    assert not out.exists()


def test_dem_without_crs(tmp_path):
    dem = write_utm_dem(tmp_path / "nocrs.tif", crs=None)
    with pytest.raises(InputDataError, match=r"nocrs\.tif: the DEM has no CRS"):
        copy_elevation_files(str(dem), BBOX, tmp_path)


def test_truncated_files_are_named(tmp_path):
    pbf = write_pbf(tmp_path / "full.osm.pbf", toy_ways())
    cut = tmp_path / "cut.osm.pbf"
    cut.write_bytes(pbf.read_bytes()[: pbf.stat().st_size // 2])
    with pytest.raises(InputDataError, match=r"cut\.osm\.pbf: cannot read.*truncated"):
        copy_roads_file(cut, CLASSES, tmp_path / "roads.gpkg")
    dem = write_utm_dem(tmp_path / "full.tif")
    bad = tmp_path / "cut.tif"
    bad.write_bytes(dem.read_bytes()[: dem.stat().st_size // 2])
    with pytest.raises(InputDataError, match=r"cut\.tif: cannot read the DEM.*truncated"):
        copy_elevation_files(str(bad), BBOX, tmp_path / "x")
    junk = tmp_path / "land.gpkg"
    junk.write_bytes(b"not a geopackage" * 100)
    with pytest.raises(InputDataError, match=r"land\.gpkg: cannot read the land file"):
        copy_layer_file(junk, "land", tmp_path / "out.gpkg")
    assert not (tmp_path / "roads.gpkg").exists() and not (tmp_path / "out.gpkg").exists()


def test_unsupported_extension_lists_the_supported_ones(tmp_path):
    csv = tmp_path / "roads.csv"
    csv.write_text("a,b\n")
    with pytest.raises(InputDataError, match=r"roads\.csv: unsupported roads file.*\.osm\.pbf"):
        read_roads_file(csv, CLASSES)
    png = tmp_path / "dem.png"
    png.write_bytes(b"x")
    with pytest.raises(InputDataError, match=r"dem\.png: unsupported elevation.*\.tif"):
        copy_elevation_files(str(png), BBOX, tmp_path)


def test_missing_files_are_named(tmp_path):
    with pytest.raises(InputDataError, match=r"nowhere\.osm\.pbf: file of data\.files\.roads"):
        read_roads_file(tmp_path / "nowhere.osm.pbf", CLASSES)
    with pytest.raises(InputDataError, match=r"nodem\*\.tif: no file matches"):
        copy_elevation_files(str(tmp_path / "nodem*.tif"), BBOX, tmp_path)
    with pytest.raises(InputDataError, match=r"data\.files\.roads is not set"):
        read_roads_file(None, CLASSES)
