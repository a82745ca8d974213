"""Retrieval: mirror verification and the real HTTP download code against a local server."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest
import rasterio
from werkzeug import Response

from dronego.data.retrieve import (
    choose_elevation_dataset,
    copernicus_tile_names,
    copy_from_mirror,
    dataset_files,
    download_elevation,
    download_elevation_tiles,
    download_file,
    elevation_tile_names,
    in_3dep_coverage,
    read_manifest,
)
from dronego.errors import DownloadError, InputDataError

from helpers import make_mirror, write_tile

FAST = {"timeout_s": 5, "retries": 2, "backoff_s": 0.01}


# ---------------------------------------------------------------------------- mirror


def test_mirror_copy_verifies_and_records_provenance(tmp_path):
    mirror = make_mirror(tmp_path / "m", {"a/x.bin": ("roads", b"abc"), "b/y.bin": ("land", b"z")})
    out = tmp_path / "out"
    record = copy_from_mirror(mirror, "roads", [out / "x.bin"])
    assert (out / "x.bin").read_bytes() == b"abc"
    [entry] = record["files"]
    assert entry["sha256"] == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    assert entry["licence"] == "public domain" and entry["source"] == "unit test"
    assert record["mode"] == "mirror" and record["retrieved_at"].endswith("+00:00")


def test_mirror_checksum_mismatch_is_named_and_nothing_copied(tmp_path):
    mirror = make_mirror(
        tmp_path / "m", {"t/1.bin": ("elevation_tile", b"one"), "t/2.bin": ("elevation_tile", b"2")}
    )
    (mirror / "t" / "2.bin").write_bytes(b"X")  # same size, other content
    out = tmp_path / "out"
    with pytest.raises(InputDataError, match=r"2\.bin.*line 3.*sha256 mismatch"):
        copy_from_mirror(mirror, "elevation_tile", [out / "1.bin", out / "2.bin"])
    assert not out.exists() or not any(out.iterdir())


def test_mirror_size_mismatch_and_missing_file(tmp_path):
    mirror = make_mirror(tmp_path / "m", {"r.bin": ("roads", b"abc")})
    (mirror / "r.bin").write_bytes(b"abcd")
    with pytest.raises(InputDataError, match="size mismatch: expected 3 bytes, found 4"):
        copy_from_mirror(mirror, "roads", [tmp_path / "r.bin"])
    (mirror / "r.bin").unlink()
    with pytest.raises(InputDataError, match="missing"):
        copy_from_mirror(mirror, "roads", [tmp_path / "r.bin"])
    assert not (tmp_path / "r.bin").exists()


def test_manifest_errors_name_line_and_column(tmp_path):
    (tmp_path / "MANIFEST.csv").write_text(
        "path,role,bytes,sha256,dataset,source,licence\nx,weather,1,abc,d,s,l\n"
    )
    with pytest.raises(InputDataError, match="line 2, column role: 'weather'"):
        read_manifest(tmp_path)
    with pytest.raises(InputDataError, match="manifest not found"):
        read_manifest(tmp_path / "nowhere")


def test_real_mirror_manifest_verifies(mirror):
    table = read_manifest(mirror)
    assert set(table["role"]) == {"elevation_tile", "contours", "land", "roads"}
    assert (table["role"] == "elevation_tile").sum() == 7


def test_dataset_files_skips_provenance_and_hidden(tmp_path):
    for name in ("provenance.json", ".snakemake_timestamp", "b.tif", "a.tif"):
        (tmp_path / name).write_text("x")
    assert [p.name for p in dataset_files(tmp_path)] == ["a.tif", "b.tif"]
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(InputDataError, match="no data file"):
        dataset_files(empty)


# ---------------------------------------------------------------------------- HTTP


def test_download_success(httpserver, tmp_path):
    httpserver.expect_request("/f.bin").respond_with_data(b"payload")
    got = download_file(httpserver.url_for("/f.bin"), tmp_path / "f.bin", **FAST)
    assert (tmp_path / "f.bin").read_bytes() == b"payload"
    assert got["bytes"] == 7 and len(got["sha256"]) == 64


def test_download_retries_after_http_500(httpserver, tmp_path):
    httpserver.expect_ordered_request("/f.bin").respond_with_data("busy", status=500)
    httpserver.expect_ordered_request("/f.bin").respond_with_data(b"ok")
    download_file(httpserver.url_for("/f.bin"), tmp_path / "f.bin", **FAST)
    assert (tmp_path / "f.bin").read_bytes() == b"ok"
    assert len(httpserver.log) == 2


def test_download_persistent_failure_names_url_and_leaves_nothing(httpserver, tmp_path):
    httpserver.expect_request("/f.bin").respond_with_data("down", status=503)
    url = httpserver.url_for("/f.bin")
    with pytest.raises(DownloadError, match=f"{url}.*3 attempt"):
        download_file(url, tmp_path / "f.bin", **FAST)
    assert list(tmp_path.iterdir()) == []


def test_download_truncated_body_is_retried_and_never_kept(httpserver, tmp_path):
    def truncated(_request):
        return Response(iter([b"short"]), headers={"Content-Length": "99"}, direct_passthrough=True)

    httpserver.expect_request("/f.bin").respond_with_handler(truncated)
    with pytest.raises(DownloadError, match="IncompleteRead"):
        download_file(httpserver.url_for("/f.bin"), tmp_path / "f.bin", **FAST)
    assert list(tmp_path.iterdir()) == []


def test_download_404_is_error_unless_missing_ok(httpserver, tmp_path):
    httpserver.no_handler_status_code = 404
    url = httpserver.url_for("/none.tif")
    with pytest.raises(DownloadError, match="HTTP 404"):
        download_file(url, tmp_path / "n.tif", **FAST)
    assert download_file(url, tmp_path / "n.tif", missing_ok=True, **FAST) is None


def test_download_timeout_is_retried(httpserver, tmp_path):
    release = threading.Event()

    def slow(_request):
        release.wait(1.0)
        return Response(b"late")

    httpserver.expect_request("/slow").respond_with_handler(slow)
    with pytest.raises(DownloadError, match="Timeout"):
        download_file(
            httpserver.url_for("/slow"), tmp_path / "s", timeout_s=0.2, retries=1, backoff_s=0
        )
    release.set()
    assert not (tmp_path / "s").exists()


def test_tile_names_follow_usgs_north_west_corner():
    assert elevation_tile_names([-66.5, 18.1, -65.9, 18.6]) == ["n19w067", "n19w066"]
    assert elevation_tile_names([-67.4, 17.85, -65.5, 18.6]) == [
        "n18w068",
        "n18w067",
        "n18w066",
        "n19w068",
        "n19w067",
        "n19w066",
    ]


def test_download_elevation_tiles_from_template(httpserver, tmp_path):
    httpserver.no_handler_status_code = 404
    tile = write_tile(tmp_path / "src.tif", west=-67, north=19)
    httpserver.expect_request("/tiles/n19w067/USGS_1_n19w067.tif").respond_with_data(
        tile.read_bytes(), content_type="image/tiff"
    )
    template = httpserver.url_for("/tiles/{tile}/USGS_1_{tile}.tif")
    out = tmp_path / "out"
    record = download_elevation_tiles([-66.9, 18.1, -65.5, 18.5], template, out, **FAST)
    assert [f["path"] for f in record["files"]] == [str(out / "n19w067.tif")]
    assert record["absent"] == [httpserver.url_for("/tiles/n19w066/USGS_1_n19w066.tif")]
    with rasterio.open(out / "n19w067.tif") as src:
        assert src.width == 60
    json.dumps(record)  # the provenance is JSON-serialisable


def test_download_elevation_all_absent_is_an_error(httpserver, tmp_path):
    httpserver.no_handler_status_code = 404
    template = httpserver.url_for("/{tile}.tif")
    with pytest.raises(DownloadError, match="no elevation tile"):
        download_elevation_tiles([-66.9, 18.1, -66.5, 18.5], template, tmp_path, **FAST)


# ---------------------------------------------------------------------------- Copernicus GLO-30

#: The default template's layout (config/config.yaml), served by the local server.
COPERNICUS_PATH = "/cop/Copernicus_DSM_COG_10_{tile}_DEM/Copernicus_DSM_COG_10_{tile}_DEM.tif"
PUERTO_RICO = [-67.40, 17.85, -65.50, 18.60]  # config/config.yaml region.bbox
NEPAL = [80.0, 26.3, 88.2, 30.5]
MOZAMBIQUE_BEIRA = [34.6, -20.2, 35.1, -19.6]


def test_copernicus_tile_names_follow_south_west_corner():
    # Northern and western hemispheres: N18_00_W067_00 covers 18..19 N, 67..66 W.
    assert copernicus_tile_names([-66.5, 18.1, -65.9, 18.6]) == ["N18_00_W067_00", "N18_00_W066_00"]
    # Southern and eastern: S20_00_E034_00 covers 20..19 S, 34..35 E.
    assert copernicus_tile_names(MOZAMBIQUE_BEIRA) == [
        "S21_00_E034_00",
        "S21_00_E035_00",
        "S20_00_E034_00",
        "S20_00_E035_00",
    ]
    # Across the equator and the prime meridian: four tiles, south row first, west first.
    assert copernicus_tile_names([-0.5, -0.5, 0.5, 0.5]) == [
        "S01_00_W001_00",
        "S01_00_E000_00",
        "N00_00_W001_00",
        "N00_00_E000_00",
    ]
    # Integer edges take no extra tile; three-digit longitudes keep their width.
    assert copernicus_tile_names([-180.0, 10.0, -179.0, 11.0]) == ["N10_00_W180_00"]
    assert copernicus_tile_names([179.2, -1.0, 180.0, 0.0]) == ["S01_00_E179_00"]


def test_auto_picks_3dep_inside_its_coverage_and_copernicus_elsewhere():
    assert in_3dep_coverage(PUERTO_RICO) == "Puerto Rico and US Virgin Islands"
    assert choose_elevation_dataset("auto", PUERTO_RICO) == "3dep"
    assert choose_elevation_dataset("auto", [-105.3, 39.6, -104.8, 40.0]) == "3dep"  # Denver
    assert choose_elevation_dataset("auto", [-155.9, 19.0, -154.8, 20.3]) == "3dep"  # Hawaii
    assert choose_elevation_dataset("auto", [-170.9, -14.4, -170.5, -14.2]) == "3dep"  # Tutuila
    assert choose_elevation_dataset("auto", NEPAL) == "copernicus"
    assert choose_elevation_dataset("auto", MOZAMBIQUE_BEIRA) == "copernicus"
    # Partly outside every box (Puerto Rico to the Dominican Republic) is Copernicus.
    assert choose_elevation_dataset("auto", [-69.0, 18.0, -66.0, 18.6]) == "copernicus"
    # An explicit choice is kept, wherever the region is.
    assert choose_elevation_dataset("3dep", NEPAL) == "3dep"
    assert choose_elevation_dataset("copernicus", PUERTO_RICO) == "copernicus"
    with pytest.raises(ValueError, match="srtm"):
        choose_elevation_dataset("srtm", NEPAL)


def test_copernicus_download_skips_missing_tiles_and_records_urls(httpserver, tmp_path):
    # Two land tiles exist; the open-sea tiles answer 403 (as the S3 bucket does) or 404.
    httpserver.no_handler_status_code = 404
    for tile, west, north in (("S20_00_E034_00", 34, -19), ("S21_00_E034_00", 34, -20)):
        data = write_tile(tmp_path / f"{tile}.src.tif", west=west, north=north).read_bytes()
        httpserver.expect_request(COPERNICUS_PATH.format(tile=tile)).respond_with_data(data)
    sea = COPERNICUS_PATH.format(tile="S20_00_E035_00")
    httpserver.expect_request(sea).respond_with_data("AccessDenied", status=403)
    templates = {
        "3dep": httpserver.url_for("/usgs/{tile}.tif"),
        "copernicus": httpserver.url_for(COPERNICUS_PATH),
    }
    out = tmp_path / "out"
    bbox = [34.6, -20.2, 35.1, -19.6]  # Beira: tiles at 34 E and 35 E, 21 S and 20 S
    record = download_elevation(bbox, "auto", templates, out, **FAST)
    assert record["elevation_dataset"] == "copernicus" and record["elevation_choice"] == "auto"
    assert record["dataset"] == "Copernicus DEM GLO-30" and "Copernicus" in record["licence"]
    assert sorted(p.name for p in out.iterdir()) == ["S20_00_E034_00.tif", "S21_00_E034_00.tif"]
    assert [f["url"] for f in record["files"]] == [
        httpserver.url_for(COPERNICUS_PATH.format(tile=t))
        for t in ("S21_00_E034_00", "S20_00_E034_00")
    ]
    assert record["absent"] == [
        httpserver.url_for(COPERNICUS_PATH.format(tile=t))
        for t in ("S21_00_E035_00", "S20_00_E035_00")
    ]
    with rasterio.open(out / "S20_00_E034_00.tif") as src:
        assert src.bounds.top == -19
    json.dumps(record)
    assert not any("/usgs/" in entry[0].path for entry in httpserver.log)


def test_copernicus_no_tile_is_an_error_naming_the_urls(httpserver, tmp_path):
    httpserver.no_handler_status_code = 403
    template = httpserver.url_for(COPERNICUS_PATH)
    with pytest.raises(DownloadError, match=r"no elevation tile.*Copernicus.*S01_00_W001_00"):
        download_elevation_tiles(
            [-0.5, -0.5, 0.5, 0.5], template, tmp_path, dataset="copernicus", **FAST
        )
    assert len(httpserver.log) == 4 and list(tmp_path.iterdir()) == []


def test_3dep_treats_403_as_a_failure_not_a_missing_tile(httpserver, tmp_path):
    # Only Copernicus' bucket answers 403 for open sea; from 3DEP it is a real error.
    httpserver.no_handler_status_code = 403
    with pytest.raises(DownloadError, match="HTTP 403"):
        download_elevation_tiles(
            [-66.9, 18.1, -66.5, 18.5], httpserver.url_for("/{tile}.tif"), tmp_path, **FAST
        )


def test_auto_downloads_3dep_for_puerto_rico(httpserver, tmp_path):
    httpserver.no_handler_status_code = 404
    data = write_tile(tmp_path / "src.tif", west=-67, north=19).read_bytes()
    httpserver.expect_request("/usgs/n19w067.tif").respond_with_data(data)
    templates = {
        "3dep": httpserver.url_for("/usgs/{tile}.tif"),
        "copernicus": httpserver.url_for(COPERNICUS_PATH),
    }
    record = download_elevation([-66.9, 18.1, -66.5, 18.5], "auto", templates, tmp_path, **FAST)
    assert record["elevation_dataset"] == "3dep" and record["dataset"] == "USGS 3DEP 1 arc-second"
    assert record["threedep_coverage"] == "Puerto Rico and US Virgin Islands"
    assert [p.name for p in tmp_path.glob("n*.tif")] == ["n19w067.tif"]
    assert not any("/cop/" in entry[0].path for entry in httpserver.log)


def test_copernicus_tile_retried_after_http_503_with_backoff(httpserver, tmp_path, monkeypatch):
    pauses: list[float] = []
    monkeypatch.setattr("dronego.data.retrieve.time.sleep", pauses.append)
    tile = COPERNICUS_PATH.format(tile="N27_00_E085_00")
    data = write_tile(tmp_path / "src.tif", west=85, north=28).read_bytes()
    httpserver.expect_ordered_request(tile).respond_with_data("slow down", status=503)
    httpserver.expect_ordered_request(tile).respond_with_data("slow down", status=503)
    httpserver.expect_ordered_request(tile).respond_with_data(data)
    out = tmp_path / "out"
    record = download_elevation_tiles(
        [85.2, 27.6, 85.5, 27.8],
        httpserver.url_for(COPERNICUS_PATH),
        out,
        dataset="copernicus",
        timeout_s=5,
        retries=2,
        backoff_s=0.5,
    )
    assert len(httpserver.log) == 3 and record["absent"] == []
    assert pauses == [0.5, 1.0]  # exponential back-off from data.http.backoff_s, as for 3DEP
    assert (out / "N27_00_E085_00.tif").read_bytes() == data
    # One retry fewer than the failures: the tile fails and nothing is left behind.
    httpserver.clear()
    httpserver.expect_request(tile).respond_with_data("slow down", status=503)
    with pytest.raises(DownloadError, match=r"N27_00_E085_00.*2 attempt.*503"):
        download_elevation_tiles(
            [85.2, 27.6, 85.5, 27.8],
            httpserver.url_for(COPERNICUS_PATH),
            tmp_path / "o2",
            dataset="copernicus",
            timeout_s=5,
            retries=1,
            backoff_s=0.01,
        )
    assert not (tmp_path / "o2").exists() or not any((tmp_path / "o2").iterdir())


def test_copernicus_tiles_across_the_prime_meridian_feed_the_field_mosaic(httpserver, tmp_path):
    # The download keeps the retrieve layout (tiles and provenance.json in one folder), so the
    # field's mosaic reads both tiles: every cell of a grid across 0 E gets a DEM value.
    from dronego.data.elevation import mosaic_to_grid
    from dronego.data.grid import grid_for_bounds

    httpserver.no_handler_status_code = 404
    for tile, west in (("N00_00_W001_00", -1), ("N00_00_E000_00", 0)):
        data = write_tile(tmp_path / f"{tile}.src.tif", west=west, north=1).read_bytes()
        httpserver.expect_request(COPERNICUS_PATH.format(tile=tile)).respond_with_data(data)
    out = tmp_path / "elevation"
    download_elevation(
        [-0.3, 0.2, 0.3, 0.4],
        "copernicus",
        {"copernicus": httpserver.url_for(COPERNICUS_PATH)},
        out,
        **FAST,
    )
    (out / "provenance.json").write_text("{}")
    crs = "+proj=laea +lat_0=0.3 +lon_0=0 +datum=WGS84 +units=m"
    grid = grid_for_bounds((-30000.0, -10000.0, 30000.0, 10000.0), 2000.0, 0.0, crs)
    elevation = mosaic_to_grid(dataset_files(out), grid)
    assert np.isfinite(elevation).all()
    # The plane rises east within each tile: the west tile's eastern edge (about 10 * 59 m)
    # lies far above the east tile's western edge (about 10 * 0 m).
    half = grid.width // 2
    assert elevation[:, half - 1].mean() > elevation[:, half].mean() + 400
