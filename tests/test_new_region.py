"""docs/new-region.md, followed as a newcomer follows it: from a clean copy of the project with
nothing beside it, the guide's override file (its YAML block, with only the region's own values
changed) run end to end through --directory on a synthetic coastal region, whose DEM stops at
the coast as GLO-30's does (no open-sea tile)."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest
import rasterio
import yaml
from pyproj import Transformer
from rasterio.transform import from_origin

from helpers import ROOT, write_pbf

pytestmark = pytest.mark.e2e

#: The synthetic region: land west of COAST_LON (a DEM rising inland), open sea east of it (no
#: DEM at all), on Puerto Rico's north coast so that campaign.timezone: auto finds a zone.
BBOX = [-66.20, 18.38, -66.12, 18.44]
COAST_LON = -66.145


def guide_override(guide: str) -> dict:
    """The YAML block of the guide's section 2 (the override file a user copies)."""
    section = guide[guide.index("## 2. The config override") :]
    block = re.search(r"```yaml\n(.*?)```", section, re.S)
    assert block, "docs/new-region.md section 2 holds no ```yaml block"
    return yaml.safe_load(block.group(1))


def guide_commands(guide: str) -> list[str]:
    """The snakemake command lines of the guide's section 3."""
    section = guide[guide.index("## 3. Run it") : guide.index("## 4.")]
    block = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    return [line.split("#")[0].strip() for line in block.splitlines() if "snakemake" in line]


def clean_copy(target):
    """The project's files as a clone has them (tracked, and new files git does not ignore),
    at ``target``, with the project's .venv linked in: no results, no ../shared beside it."""
    listed = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
        cwd=ROOT,
        capture_output=True,
        check=True,
    ).stdout.decode()
    for name in filter(None, listed.split("\0")):
        source = ROOT / name
        if source.is_file():
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / name)
    (target / ".venv").symlink_to(ROOT / ".venv")
    return target


def write_coastal_dem(path, west=BBOX[0], east=COAST_LON, south=BBOX[1], north=BBOX[3]):
    """A GeoTIFF (EPSG:4326, 1 arc-second) of the land only: 2 m at the coast, rising 40 m per
    km inland (west), with a hill; nothing east of the coast."""
    res = 1 / 3600
    width, height = round((east - west) / res), round((north - south) / res)
    cols, rows = np.meshgrid(np.arange(width), np.arange(height))
    lon, lat = west + (cols + 0.5) * res, north - (rows + 0.5) * res
    km_inland = (east - lon) * 105.6
    hill = 60 * np.exp(-(((lon + 66.18) / 0.01) ** 2 + ((lat - 18.41) / 0.01) ** 2))
    data = (2 + 40 * km_inland + hill).astype(np.float32)
    profile = {"driver": "GTiff", "width": width, "height": height, "count": 1}
    profile |= {"dtype": "float32", "crs": "EPSG:4326", "nodata": -9999.0}
    profile["transform"] = from_origin(west, north, res, res)
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data, 1)
    return path


def coastal_roads():
    """A coast road, a motorway inland and secondary roads between them, all on land."""
    ways = [
        ("motorway", [(-66.195, 18.415), (-66.170, 18.418), (-66.150, 18.416)]),
        ("secondary", [(-66.150, 18.385), (-66.150, 18.400), (-66.149, 18.420), (-66.150, 18.435)]),
        ("trunk", [(-66.195, 18.390), (-66.175, 18.395), (-66.150, 18.390)]),
    ]
    for lon in (-66.190, -66.180, -66.170, -66.160):
        ways.append(("secondary", [(lon, 18.385), (lon + 0.002, 18.410), (lon, 18.435)]))
    for lat in (18.400, 18.428):
        ways.append(("secondary", [(-66.195, lat), (-66.170, lat + 0.002), (-66.150, lat)]))
    return ways


def test_the_guide_runs_a_coastal_region_end_to_end_from_a_clean_copy(tmp_path):
    guide = (ROOT / "docs" / "new-region.md").read_text()
    project = clean_copy(tmp_path / "dronego")
    assert not (project.parent / "shared").exists()  # no ../shared beside the copy
    region = project / "my-region"
    (region / "dem").mkdir(parents=True)
    write_coastal_dem(region / "dem" / "coast.tif")
    write_pbf(region / "coast.osm.pbf", coastal_roads())
    (region / "destinations.csv").write_text(
        "id,name,lat,lon,MED1,MED2,MED3\n"
        "WST,West clinic,18.415,-66.190,1,1,0\n"
        "EST,Coast clinic,18.395,-66.152,1,0,1\n"
    )
    zone = [[-66.165, 18.420], [-66.160, 18.420], [-66.160, 18.425], [-66.165, 18.425]]
    (region / "no_fly.geojson").write_text(
        json.dumps(
            {
                "type": "FeatureCollection",
                "features": [
                    {
                        "type": "Feature",
                        "properties": {"name": "Heliport"},
                        "geometry": {"type": "Polygon", "coordinates": [[*zone, zone[0]]]},
                    }
                ],
            }
        )
    )
    # The guide's file, with only what is the region's own: its name, bbox, extract and k.
    override = guide_override(guide)
    override["run"]["name"] = "Synthetic coast"
    override["region"]["bbox"] = BBOX
    override["data"]["files"]["roads"] = "my-region/coast.osm.pbf"
    override["bases"]["k_max"] = 2
    (region / "config.yaml").write_text(yaml.safe_dump(override))

    commands = guide_commands(guide)
    assert len(commands) == 2 and commands[0].endswith("-n")
    # The quick first pass the guide recommends: the test scenario's small settings first.
    run = commands[1].replace("--configfile", "--configfile config/test.yaml", 1)
    run = run.replace("--cores 4", "--cores 2").replace("runs/kathmandu", "runs/coast").split()
    assert run[0] == ".venv/bin/snakemake"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    result = subprocess.run(
        run, cwd=project, capture_output=True, text=True, timeout=1500, env=env, check=False
    )
    output = result.stdout + result.stderr
    assert result.returncode == 0, output[-5000:]

    work = project / "runs" / "coast"
    summary = json.loads((work / "results/field/summary.json").read_text())
    # The DEM stops at the coast: every cell of the grid outside it is sea, and the summary
    # says which share; counted here from the cell centres of the field written.
    with rasterio.open(work / "results/field/field.tif") as field:
        rows, cols = np.mgrid[0 : field.height, 0 : field.width]
        xs, ys = rasterio.transform.xy(field.transform, rows.ravel(), cols.ravel())
        lon, lat = Transformer.from_crs(field.crs, "EPSG:4326", always_xy=True).transform(xs, ys)
        land = field.read(list(field.descriptions).index("land") + 1).ravel()
    outside = (np.asarray(lon) > COAST_LON) | (np.asarray(lon) < BBOX[0])
    outside |= (np.asarray(lat) < BBOX[1]) | (np.asarray(lat) > BBOX[3])
    assert summary["land"]["uncovered_sea_share"] == pytest.approx(outside.mean(), abs=0.005)
    assert not land[outside].any()
    # ... and the run warned of it, in build_field's log.
    assert (
        "lie outside every DEM and off the land: they are sea"
        in (work / "logs" / "build_field.log").read_text()
    )
    assert summary["elevation_source_share"]["dem_tile"] > 0.99
    for path in ("results/report/report.html", "results/memo/memo.pdf"):
        assert (work / path).stat().st_size > 0, path
    assert not (project / "results").exists(), "the run wrote outside its --directory"
