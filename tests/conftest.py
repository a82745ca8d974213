"""Shared fixtures: paths of the project and of the real data mirror, small synthetic inputs."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import geopandas as gpd
import numpy as np
import pytest
import rasterio
from rasterio.transform import from_origin

ROOT = Path(__file__).resolve().parents[1]
ALBERS = (
    "+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18 +x_0=0 +y_0=0 +datum=NAD83 "
    "+units=m +no_defs"
)
WEIGHTS = {"motorway": 2.0, "trunk": math.sqrt(3), "primary": math.sqrt(2), "secondary": 1.0}
MIRROR = (ROOT / ".." / "shared" / "data" / "puerto-rico").resolve()


@pytest.fixture(scope="session")
def root() -> Path:
    """The project root."""
    return ROOT


@pytest.fixture(scope="session")
def mirror() -> Path:
    """The shared Puerto Rico mirror (tests that need it are skipped without it)."""
    if not (MIRROR / "MANIFEST.csv").is_file():
        pytest.skip(f"data mirror {MIRROR} not available")
    return MIRROR


def write_tile(
    path: Path,
    west: float,
    north: float,
    size: int = 60,
    res: float = 1 / 60,
    nodata: float = -32768,
    void: tuple[int, int] | None = None,
) -> Path:
    """A small EPSG:4326 int16 elevation GeoTIFF: a plane rising east and north (metres)."""
    rows, cols = np.mgrid[0:size, 0:size]
    data = (10 * cols + 5 * (size - rows)).astype(np.int16)
    if void is not None:
        data[void] = nodata
    profile = {
        "driver": "GTiff",
        "width": size,
        "height": size,
        "count": 1,
        "dtype": "int16",
        "crs": "EPSG:4326",
        "transform": from_origin(west, north, res, res),
        "nodata": nodata,
    }
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data, 1)
    return path


def make_mirror(folder: Path, files: dict[str, tuple[str, bytes]]) -> Path:
    """A mirror folder with MANIFEST.csv for ``{relative path: (role, content)}``."""
    lines = ["path,role,bytes,sha256,dataset,source,licence,notes"]
    for rel, (role, content) in files.items():
        target = folder / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(content)
        digest = hashlib.sha256(content).hexdigest()
        lines.append(f"{rel},{role},{len(content)},{digest},test {role},unit test,public domain,")
    (folder / "MANIFEST.csv").write_text("\n".join(lines) + "\n")
    return folder


@pytest.fixture(scope="session")
def pr_field(mirror):
    """The field of the whole main island from the mirror (100 m cells) and its diagnostics."""
    from dronego.field import build_field

    return build_field(
        bbox=[-67.40, 17.85, -65.50, 18.60],
        crs=ALBERS,
        cell_size_m=100,
        margin_m=2000,
        tiles=sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
        roads=gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg"),
        weights=WEIGHTS,
        road_buffer_m=50,
        land=gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
        contours=gpd.read_file(mirror / "elevation/contours/contprl010a_contours.gpkg"),
    )


@pytest.fixture(scope="session")
def fleet(root):
    """The fleet tables of the default config."""
    from dronego.fleet import read_fleet_folder

    return read_fleet_folder(root / "config" / "fleet")


@pytest.fixture(scope="session")
def destinations(root):
    """The five destinations of the default config."""
    from dronego.destinations import read_destinations

    return read_destinations(root / "config" / "destinations.csv")
