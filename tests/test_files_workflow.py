"""The workflow in data.source files mode: results/field/field.tif from an .osm.pbf and a UTM
GeoTIFF written by the test (end-to-end: runs Snakemake), and the dry run's retrieve jobs."""

from __future__ import annotations

import json

import pytest

from helpers import (
    BBOX,
    CLASSES,
    dry_run,
    job_counts,
    run_workflow,
    sha256,
    toy_ways,
    write_pbf,
    write_utm_dem,
    write_yaml,
)

pytestmark = pytest.mark.e2e


def files_config(tmp_path, **files):
    """A config override: data.source files with ``files`` (absolute paths) on :data:`BBOX`."""
    destinations = tmp_path / "destinations.csv"
    destinations.write_text(
        "id,name,lat,lon,MED1,MED2,MED3\n"
        "H1,Hospital 1,18.425,-66.075,1,0,0\nH2,Hospital 2,18.41,-66.09,0,1,0\n"
        "H3,Hospital 3,18.44,-66.06,0,0,1\n"
    )
    data = {"source": "files", "files": {k: str(v) for k, v in files.items()}}
    return write_yaml(
        tmp_path / "files.yaml",
        {
            "region": {"bbox": list(BBOX)},
            "destinations": str(destinations),
            "data": data | {"highway_classes": CLASSES},
        },
    )


def test_field_from_files_with_snakemake(tmp_path):
    pbf = write_pbf(tmp_path / "region.osm.pbf", toy_ways())
    dem = write_utm_dem(tmp_path / "dem.tif", hole=False)
    config = files_config(tmp_path, roads=pbf, elevation=dem)
    work = tmp_path / "run"
    work.mkdir()
    result = run_workflow(work, config, extra=("--cores", "2", "results/field/field.tif"))
    assert result.returncode == 0, result.stderr[-4000:]
    roads = json.loads((work / "resources/data/roads/provenance.json").read_text())
    assert roads["mode"] == "files" and roads["files"][0]["sha256"] == sha256(pbf)
    summary = json.loads((work / "results/field/summary.json").read_text())
    counts = {row["class"]: row["ways"] for row in summary["road_classes"]}
    assert counts["motorway"] == 1 and counts["primary"] == 1 and counts["secondary"] == 1


def test_files_mode_retrieves_land_and_contours_only_when_given(tmp_path):
    pbf = write_pbf(tmp_path / "region.osm.pbf", toy_ways())
    dem = write_utm_dem(tmp_path / "dem.tif", hole=False)
    plain = files_config(tmp_path, roads=pbf, elevation=dem)
    (tmp_path / "run").mkdir()
    counts = job_counts(dry_run(tmp_path / "run", plain).stdout)
    assert counts["retrieve_roads"] == 1 and "retrieve_layer" not in counts
    land = tmp_path / "land.geojson"
    land.write_text('{"type": "FeatureCollection", "features": []}')
    with_land = files_config(tmp_path, roads=pbf, elevation=dem, land=land)
    assert job_counts(dry_run(tmp_path / "run", with_land).stdout)["retrieve_layer"] == 1
