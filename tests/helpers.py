"""Shared test helpers: plain constants and functions that several test modules use.

Test modules import them from here (``from helpers import ...``), never from one another and
never from the fixtures file, conftest.py. :mod:`validators` is the separate validator of
packings and routes, independent of the library.
"""

from __future__ import annotations

import hashlib
import math
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import osmium
import rasterio
import yaml
from pyproj import Transformer
from rasterio.transform import from_origin

from dronego.data.field import Field
from dronego.data.grid import grid_for_bounds
from dronego.walk.engine import WalkSettings

from plan_reader import check_flight, json_plan

# ---------------------------------------------------------------------------- project paths

ROOT = Path(__file__).resolve().parents[1]
#: The Puerto Rico data kept in the repository (the default config's data.mirror).
MIRROR = ROOT / "data" / "puerto-rico"
ALBERS = (
    "+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18 +x_0=0 +y_0=0 +datum=NAD83 "
    "+units=m +no_defs"
)
WEIGHTS = {"motorway": 2.0, "trunk": math.sqrt(3), "primary": math.sqrt(2), "secondary": 1.0}

# ---------------------------------------------------------------------------- synthetic data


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


#: A recorded Overpass answer (roads around San Juan) and the text of its /status endpoint.
OVERPASS_ROADS = Path(__file__).parent / "fixtures" / "overpass_roads.json"
OVERPASS_STATUS = (
    "Connected as: 1\nCurrent time: 2024-06-01T00:00:00Z\nAnnounced endpoint: none\n"
    "Rate limit: 2\n2 slots available now.\nCurrently running queries (pid, space limit, "
    "time limit, start time):\n"
)


def field_settings(bbox, cell_size_m=100.0, margin_m=0.0):
    """Field settings on ``bbox`` (west, south, east, north) in :data:`ALBERS` with the
    default road weights (:data:`WEIGHTS`) and a 50 m road buffer."""
    from dronego.data.field import FieldSettings

    return FieldSettings(tuple(bbox), ALBERS, cell_size_m, margin_m, WEIGHTS, 50.0)


# ---------------------------------------------------------------------------- walk fields


def small_field(size=31, sea=True):
    """A size x size field of 100 m cells: a sloping plane, two roads, a sea bay."""
    grid = grid_for_bounds((0, 0, size * 100.0, size * 100.0), 100.0, 0, ALBERS)
    rows, cols = np.mgrid[0:size, 0:size]
    land = np.ones((size, size), np.uint8)
    if sea:
        land[:6, :10] = 0
        land[20:24, 20:] = 0
    importance = np.zeros((size, size), np.float32)
    importance[size // 2, :] = 2.0
    importance[:, 5] = math.sqrt(2)
    importance[land == 0] = 0
    elevation = (3.0 * rows + 1.5 * cols).astype(np.float32) * land
    return Field(grid, elevation, importance, land, np.ones_like(land))


def rugged_field(size=31):
    """:func:`small_field`'s land, roads and sea on steep, rough terrain: a valley along
    column 12 with flanks rising 60 m per cell and a 200 m checkerboard on top (whole metres,
    exact in float32). A move's 3-D length is up to 2.8 times its horizontal length, and the
    middle cell of a two-cell move lies 200 m above or below both its ends, so the 3-D step
    length and the overflight of the middle cell both decide when walkers are exhausted."""
    field = small_field(size)
    rows, cols = np.mgrid[0:size, 0:size]
    terrain = 200.0 * ((rows + cols) % 2) + 60.0 * np.abs(cols - 12)
    field.elevation[:] = (terrain * field.land).astype(np.float32)
    return field


def route_length_m(field, cells):
    """3-D length (m) of a route of flat cell indices, computed here from the field's
    elevation and cell size: sqrt(dx^2 + dy^2 + dz^2) per move, and a two-cell move as two
    segments over its middle cell (constant height above ground)."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), field.grid.width)
    z = field.elevation.astype(np.float64)
    cell = float(field.grid.cell_size)
    dr, dc = np.diff(rows), np.diff(cols)
    two = (np.abs(dr) == 2) | (np.abs(dc) == 2)
    z0, z1 = z[rows[:-1], cols[:-1]], z[rows[1:], cols[1:]]
    zm = z[rows[:-1] + dr // 2, cols[:-1] + dc // 2]  # the middle cell (= the start if one cell)
    one_cell = np.sqrt((dr * cell) ** 2 + (dc * cell) ** 2 + (z1 - z0) ** 2)
    two_cell = np.sqrt(cell**2 + (zm - z0) ** 2) + np.sqrt(cell**2 + (z1 - zm) ** 2)
    return float(np.where(two, two_cell, one_cell).sum())


#: The base cell of the walks on :func:`small_field` (on the east-west road).
ORIGIN = (15, 16)


def settings(**kw):
    """Walk settings of the modified model on :func:`small_field`, ``kw`` overriding."""
    base = dict(
        model="modified",
        alpha=(0.5, 0.7),
        beta=(0.5, 0.05),
        K=8,
        decay=0.5,
        mfd_m=2500.0,
        gamma_distance="travelled",
        max_proposals=2000,
    )
    base.update(kw)
    return WalkSettings(**base)


# ---------------------------------------------------------------------------- planner fields


def toy_field(size, roads, sea=()):
    """A flat size x size field of 100 m cells; ``roads``: {(row, col): importance};
    ``sea``: cells at sea."""
    grid = grid_for_bounds((0, 0, size * 100.0, size * 100.0), 100.0, 0, ALBERS)
    land = np.ones((size, size), np.uint8)
    for r, c in sea:
        land[r, c] = 0
    importance = np.zeros((size, size), np.float32)
    for (r, c), w in roads.items():
        importance[r, c] = w
    importance[land == 0] = 0
    elevation = np.zeros((size, size), np.float32)
    return Field(grid, elevation, importance, land, np.ones_like(land))


def square_loop(top, left, side, weight):
    """Road cells of the outline of a side x side square with its top-left cell at (top, left)."""
    cells = {}
    for i in range(side):
        for r, c in (
            (top, left + i),
            (top + side - 1, left + i),
            (top + i, left),
            (top + i, left + side - 1),
        ):
            cells[(r, c)] = weight
    return cells


# ---------------------------------------------------------------------------- flight plans


#: The config's ``missions`` section (config/config.yaml's defaults), as a rule passes it.
MISSIONS = {
    "height_m": 50,
    "max_speed_ms": 20,
    "min_clearance_m": 30,
    "altitude_tolerance_m": 15,
    "max_items": 500,
}


def check_plan(
    plan: dict,
    field,
    cells: np.ndarray,
    height: float,
    min_clearance: float = 30.0,
    speed_ms: float | None = None,
    max_items: int = 500,
):
    """A plan (QGroundControl JSON) flies the route ``cells`` on ``field``: take-off at the
    base, one ground-speed item, waypoints AMSL at least ``height`` above their terrain that
    keep ``min_clearance`` above the terrain along every leg and fly over every cell the route
    is credited with, back at the base, return to launch (:func:`plan_reader.check_flight`).
    Returns what was measured (:class:`plan_reader.Flight`)."""
    assert plan["fileType"] == "Plan" and plan["version"] == 1
    items = plan["mission"]["items"]
    assert [w["doJumpId"] for w in items] == list(range(1, len(items) + 1))
    assert plan["mission"]["cruiseSpeed"] == items[1]["params"][1]
    return check_flight(
        json_plan(plan),
        field,
        cells,
        height_m=height,
        min_clearance_m=min_clearance,
        speed_ms=speed_ms,
        max_items=max_items,
    )


# ---------------------------------------------------------------------------- workflow runs

SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def workflow_command(workdir: Path, *configfiles: Path, extra: tuple[str, ...] = ()) -> list[str]:
    """The snakemake command line of the workflow with config/test.yaml (plus ``configfiles``)
    in ``workdir`` on 2 cores, with ``extra`` options."""
    return [
        str(SNAKEMAKE),
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(workdir),
        "--cores",
        "2",
        "--configfile",
        str(ROOT / "config" / "test.yaml"),
        *map(str, configfiles),
        *extra,
    ]


def run_workflow(workdir: Path, *configfiles: Path, extra: tuple[str, ...] = ()):
    """Run the workflow with config/test.yaml (plus ``configfiles``) in ``workdir``.

    A test module that calls it is end-to-end: conftest.py marks every test of a module that
    holds the name ``run_workflow`` as ``e2e`` (and modules should say so themselves with
    ``pytestmark = pytest.mark.e2e``)."""
    command = workflow_command(workdir, *configfiles, extra=extra)
    return subprocess.run(command, capture_output=True, text=True, timeout=1200, check=False)


@dataclass(frozen=True)
class FinishedRun:
    """A finished run of the workflow: its working directory, its wall time (s) and
    Snakemake's output (stdout then stderr)."""

    workdir: Path
    wall_s: float
    output: str


def file_states(folder: Path) -> dict[str, tuple[int, int]]:
    """{path relative to ``folder``: (size in bytes, modification time in ns)} of every file
    under ``folder`` (links not followed)."""
    states = {}
    for path in folder.rglob("*"):
        if not path.is_dir() or path.is_symlink():
            stat = path.lstat()
            states[str(path.relative_to(folder))] = (stat.st_size, stat.st_mtime_ns)
    return states


def copy_run(workdir: Path, target: Path) -> Path:
    """A copy of the finished run in ``workdir`` at ``target``, with the files' modification
    times, so that Snakemake in the copy finds the same jobs done as in the original (its
    metadata in .snakemake names the outputs by their paths relative to the working
    directory)."""
    shutil.copytree(workdir, target, symlinks=True)
    return target


def dry_run(workdir: Path, *configfiles: Path):
    """``snakemake --dry-run`` of the workflow on config/test.yaml (plus ``configfiles``) in
    ``workdir``: the finished process. Runs no job, so it is not end-to-end."""
    command = workflow_command(workdir, *configfiles, extra=("--dry-run",))
    return subprocess.run(command, capture_output=True, text=True, timeout=300, check=False)


def job_counts(output: str) -> dict[str, int]:
    """{rule: count} of the first "Job stats" table of a (dry) run's output; {} when there is
    nothing to be done."""
    if "Job stats:" not in output:
        assert "Nothing to be done" in output, output[-3000:]
        return {}
    counts = {}
    for line in output[output.index("Job stats:") :].splitlines()[3:]:
        parts = line.split()
        if len(parts) != 2 or parts[0] == "total":
            break
        counts[parts[0]] = int(parts[1])
    return counts


def write_yaml(path: Path, data: dict) -> Path:
    """Write ``data`` as YAML to ``path`` (a config file for :func:`run_workflow`)."""
    path.write_text(yaml.safe_dump(data))
    return path


def map_bases_and_destinations():
    """The bases and destinations layers (EPSG:4326, columns of results/bases/bases.gpkg) of
    one base at (41.5 km, 378.5 km) and one destination at (43 km, 378 km) in ALBERS, for the
    interactive map's tests."""
    import geopandas as gpd
    from pyproj import Transformer
    from shapely.geometry import Point

    to_lonlat = Transformer.from_crs(ALBERS, "EPSG:4326", always_xy=True)
    bx, by = to_lonlat.transform(41500.0, 378500.0)
    dx, dy = to_lonlat.transform(43000.0, 378000.0)
    bases = gpd.GeoDataFrame(
        {
            "base": [1],
            "lat": [by],
            "lon": [bx],
            "destinations": ["HPS"],
            "margins_round_trip_km": ["HPS:13.95"],
        },
        geometry=[Point(bx, by)],
        crs="EPSG:4326",
    )
    destinations = gpd.GeoDataFrame(
        {
            "id": ["HPS"],
            "name": ["Hospital"],
            "MED1": [1],
            "MED2": [1],
            "MED3": [0],
            "base": [1],
            "distance_km": [1.6],
            "status": ["reachable"],
        },
        geometry=[Point(dx, dy)],
        crs="EPSG:4326",
    )
    return bases, destinations


# ---------------------------------------------------------------------------- user files

#: A small region near San Juan (lon/lat W, S, E, N), about 5 x 5.5 km.
BBOX = (-66.10, 18.40, -66.05, 18.45)
UTM = "EPSG:32619"
CLASSES = ["motorway", "trunk", "primary", "secondary"]


def write_pbf(path: Path, ways: list[tuple[str, list[tuple[float, float]]]]) -> Path:
    """An OSM extract (.osm.pbf or .osm by its name) of ``ways``: (highway class, lon/lat
    points); each way gets its own nodes, way ids from 1, ref ``R<id>``."""
    writer = osmium.SimpleWriter(str(path))
    node = 1
    for way_id, (highway, points) in enumerate(ways, start=1):
        ids = []
        for lon, lat in points:
            writer.add_node(osmium.osm.mutable.Node(id=node, location=(lon, lat)))
            ids.append(node)
            node += 1
        tags = {"highway": highway, "ref": f"R{way_id}"}
        writer.add_way(osmium.osm.mutable.Way(id=way_id, nodes=ids, tags=tags))
    writer.close()
    return path


def toy_ways() -> list[tuple[str, list[tuple[float, float]]]]:
    """Roads of five classes across :data:`BBOX` (two of them not configured)."""
    return [
        ("motorway", [(-66.095, 18.425), (-66.055, 18.425)]),
        ("primary", [(-66.075, 18.405), (-66.075, 18.445)]),
        ("secondary", [(-66.09, 18.41), (-66.06, 18.44)]),
        ("residential", [(-66.09, 18.44), (-66.06, 18.41)]),
        ("footway", [(-66.08, 18.43), (-66.07, 18.43)]),
    ]


def utm_plane(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The toy DEM's elevation (m) at UTM x, y (m): a plane rising east and north."""
    return 10.0 + 0.01 * (x - 790_000.0) + 0.02 * (y - 2_035_000.0)


def write_utm_dem(
    path: Path,
    bbox=BBOX,
    crs: str | None = UTM,
    res: float = 30.0,
    nodata: float = -9999.0,
    hole: bool = True,
) -> Path:
    """A float32 GeoTIFF in UTM zone 19 N covering ``bbox`` (with 300 m to spare), values of
    :func:`utm_plane`, and a 600 x 600 m block of ``nodata`` in its middle when ``hole``."""
    to_utm = Transformer.from_crs("EPSG:4326", UTM, always_xy=True)
    xs, ys = to_utm.transform(
        [bbox[0], bbox[2], bbox[0], bbox[2]], [bbox[1], bbox[1], bbox[3], bbox[3]]
    )
    left, right = min(xs) - 300, max(xs) + 300
    bottom, top = min(ys) - 300, max(ys) + 300
    width, height = int((right - left) / res), int((top - bottom) / res)
    cols, rows = np.meshgrid(np.arange(width), np.arange(height))
    data = utm_plane(left + (cols + 0.5) * res, top - (rows + 0.5) * res).astype(np.float32)
    if hole:
        r0, c0 = height // 2, width // 2
        data[r0 - 10 : r0 + 10, c0 - 10 : c0 + 10] = nodata
    profile = {
        "driver": "GTiff",
        "width": width,
        "height": height,
        "count": 1,
        "dtype": "float32",
        "transform": from_origin(left, top, res, res),
        "nodata": nodata,
    }
    if crs is not None:
        profile["crs"] = crs
    with rasterio.open(path, "w", **profile) as dst:
        dst.write(data, 1)
    return path


def sha256(path: Path) -> str:
    """The sha256 of the file at ``path`` (hex), by hashlib."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
