"""Retrieval: mirror verification and the real HTTP download code against a local server."""

from __future__ import annotations

import json
import threading

import pytest
import rasterio
from werkzeug import Response

from dronego.data.retrieve import (
    copy_from_mirror,
    dataset_files,
    download_elevation_tiles,
    download_file,
    elevation_tile_names,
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
