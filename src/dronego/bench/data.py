"""Benchmark of data.source files (``python -m dronego.bench data``): reading a large
OpenStreetMap extract and going from the roads file to the field.

The extract is generated (no country extract ships in a package): ``--ways`` road ways of
``--nodes-per-way`` jittered nodes over Puerto Rico (lon 66.5 to 65.5 W, lat 18.0 to 18.5 N),
eight highway classes in turn, written with pyosmium, nodes first as in a real extract. The
jitter (up to 0.01 degree) keeps the delta coding from shrinking it: 900 000 ways of 10
nodes make about 54 MB.

The extract is written, and each timing runs, in a fresh process, so that its peak resident
memory (``ru_maxrss``; in brackets the rise above the process's peak before it) is its own:
GDAL's OSM driver through pyogrio (the reader of :func:`dronego.data.files.read_osm_roads`,
the whole extract), pyosmium (a location handler and WKB factory, for comparison), and the
workflow's path from the roads file to the field on the San Juan test region's grid
(:func:`~dronego.data.files.copy_roads_file` with the region's bbox, then
:func:`~dronego.data.field.build_field` with the mirror's tiles, land and contours).
"""

from __future__ import annotations

import multiprocessing
import os
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

#: The San Juan test region (config/test.yaml) and its grid's settings.
TEST_BBOX = (-66.18, 18.30, -65.98, 18.50)
CLASSES = (
    "motorway",
    "trunk",
    "primary",
    "secondary",
    "tertiary",
    "residential",
    "service",
    "footway",
)


def write_extract(path: Path, ways: int, nodes_per_way: int, seed: int = 0) -> Path:
    """Write the generated extract (see the module's docstring) to ``path`` (.osm.pbf)."""
    import osmium

    rng = np.random.default_rng(seed)
    start_lon = -66.5 + rng.random(ways) * 1.0
    start_lat = 18.0 + rng.random(ways) * 0.5
    step = 0.001 * np.arange(nodes_per_way)
    lon = start_lon[:, None] + step[None, :] + rng.random((ways, nodes_per_way)) * 1e-2
    lat = start_lat[:, None] + rng.random((ways, nodes_per_way)) * 1e-2
    writer = osmium.SimpleWriter(str(path))
    try:
        node = osmium.osm.mutable.Node
        for i, (x, y) in enumerate(zip(lon.ravel().tolist(), lat.ravel().tolist(), strict=True)):
            writer.add_node(node(id=i + 1, location=(x, y)))
        way = osmium.osm.mutable.Way
        for w in range(ways):
            first = w * nodes_per_way + 1
            tags = {"highway": CLASSES[w % len(CLASSES)], "name": f"Road {w + 1}"}
            writer.add_way(
                way(id=w + 1, nodes=list(range(first, first + nodes_per_way)), tags=tags)
            )
    finally:
        writer.close()
    return path


def _peak_mb() -> float:
    """This process's peak resident memory (MB; Linux reports ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _read_gdal(path: str) -> dict[str, Any]:
    from dronego.data.files import read_osm_roads

    before = _peak_mb()
    start = time.perf_counter()
    roads = read_osm_roads(path)
    return {
        "s": time.perf_counter() - start,
        "ways": len(roads),
        "mb": _peak_mb() - before,
        "peak": _peak_mb(),
    }


def _read_pyosmium(path: str) -> dict[str, Any]:
    import osmium
    import shapely

    before = _peak_mb()
    start = time.perf_counter()
    factory = osmium.geom.WKBFactory()
    classes, wkbs = [], []
    processor = (
        osmium.FileProcessor(path).with_locations().with_filter(osmium.filter.KeyFilter("highway"))
    )
    for obj in processor:
        if obj.is_way():
            classes.append(obj.tags["highway"])
            wkbs.append(factory.create_linestring(obj.nodes))
    lines = shapely.from_wkb(wkbs)
    return {
        "s": time.perf_counter() - start,
        "ways": len(lines),
        "mb": _peak_mb() - before,
        "peak": _peak_mb(),
    }


def _roads_to_field(path: str, mirror: str, out: str) -> dict[str, Any]:
    import geopandas as gpd

    from dronego.data.field import FieldSettings, build_field
    from dronego.data.files import copy_roads_file
    from dronego.data.retrieve import read_dataset_layer

    weights = {"motorway": 2.0, "trunk": 3**0.5, "primary": 2**0.5, "secondary": 1.0}
    albers = (
        "+proj=aea +lat_0=15 +lon_0=-66.5 +lat_1=8 +lat_2=18 +x_0=0 +y_0=0 +datum=NAD83 "
        "+units=m +no_defs"
    )
    m = Path(mirror)
    land = gpd.read_file(m / "land/pr_osm_island.gpkg")
    contours = gpd.read_file(m / "elevation/contours/contprl010a_contours.gpkg")
    tiles = sorted((m / "elevation/srtm1").glob("*.hgt.zip"))
    before = _peak_mb()
    start = time.perf_counter()
    copy_roads_file(path, list(weights), Path(out) / "roads.gpkg", bbox=TEST_BBOX)
    read_s = time.perf_counter() - start
    field, _ = build_field(
        FieldSettings(TEST_BBOX, albers, 100.0, 2000.0, weights, 50.0),
        tiles=tiles,
        roads=read_dataset_layer(out),
        land=land,
        contours=contours,
    )
    return {
        "s": time.perf_counter() - start,
        "read_s": read_s,
        "road_cells": int((field.importance > 0).sum()),
        "shape": field.grid.shape,
        "mb": _peak_mb() - before,
        "peak": _peak_mb(),
    }


def _in_child(function, *args: Any) -> dict[str, Any]:
    """``function(*args)`` in a fresh (spawned) process, for its own peak memory."""
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(function, args)


def bench_data(root: Path, ways: int, nodes_per_way: int, keep: Path | None) -> None:
    """Generate the extract, time its reading by GDAL and pyosmium and the path from roads
    file to field, and print the figures."""
    folder = Path(keep) if keep else Path(tempfile.mkdtemp(prefix="dronego-bench-data-"))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "generated.osm.pbf"
    start = time.perf_counter()
    # In a child too: Linux keeps a process's peak memory across fork and exec, so a large
    # peak here would show in every later child's figure.
    _in_child(write_extract, path, ways, nodes_per_way)
    size = path.stat().st_size / 1e6
    print(
        f"extract: {ways} ways x {nodes_per_way} nodes, {size:.1f} MB, written by pyosmium "
        f"in {time.perf_counter() - start:.1f} s (load average {os.getloadavg()[0]:.2f})"
    )
    gdal = _in_child(_read_gdal, str(path))
    print(
        f"GDAL OSM driver via pyogrio (read_osm_roads): {gdal['ways']} ways in {gdal['s']:.1f} s"
        f" ({size / gdal['s']:.1f} MB/s), peak memory {gdal['peak']:.0f} MB (+{gdal['mb']:.0f} MB)"
    )
    osm = _in_child(_read_pyosmium, str(path))
    print(
        f"pyosmium (locations + WKB factory): {osm['ways']} ways in {osm['s']:.1f} s "
        f"({size / osm['s']:.1f} MB/s), peak memory {osm['peak']:.0f} MB (+{osm['mb']:.0f} MB)"
    )
    mirror = (root / "data" / "puerto-rico").resolve()
    if (mirror / "MANIFEST.csv").is_file():
        out = folder / "roads"
        out.mkdir(exist_ok=True)
        field = _in_child(_roads_to_field, str(path), str(mirror), str(out))
        print(
            f"roads file to field (San Juan test region, {field['shape'][0]} x "
            f"{field['shape'][1]} cells): {field['s']:.1f} s, of which reading and filtering "
            f"the extract {field['read_s']:.1f} s; {field['road_cells']} road cells; peak "
            f"memory {field['peak']:.0f} MB (+{field['mb']:.0f} MB)"
        )
    else:
        print(f"roads file to field: skipped (no mirror at {mirror})")
    print(f"load average after: {os.getloadavg()}")
    if not keep:
        import shutil

        shutil.rmtree(folder)
