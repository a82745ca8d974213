"""Download main roads from OpenStreetMap through the Overpass API (osmnx)."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

import geopandas as gpd
import pandas as pd
from shapely.geometry import box

from dronego.errors import DownloadError

log = logging.getLogger(__name__)

#: Columns kept in the roads layer, whatever its source.
ROAD_COLUMNS = ("osm_id", "highway", "name", "ref", "geometry")


def configure_osmnx(
    overpass_url: str, timeout_s: float, use_cache: bool, cache_folder: str
) -> None:
    """Point osmnx at an Overpass endpoint, with its request timeout (s) and response cache."""
    import osmnx as ox

    ox.settings.overpass_url = overpass_url.rstrip("/")
    ox.settings.requests_timeout = timeout_s
    ox.settings.use_cache = use_cache
    ox.settings.cache_folder = str(Path(cache_folder))
    ox.settings.log_console = False


def fetch_roads(bbox: Sequence[float], highway_classes: Sequence[str]) -> gpd.GeoDataFrame:
    """Road ways tagged ``highway`` in ``highway_classes`` inside ``bbox`` (lon/lat W, S, E, N).

    Uses ``osmnx.features_from_polygon`` with the current ``ox.settings``
    (see :func:`configure_osmnx`). Returns line geometries in EPSG:4326 with
    the columns of :data:`ROAD_COLUMNS`. Raises :class:`DownloadError` naming
    the Overpass URL when the request fails or returns no road.
    """
    import osmnx as ox

    polygon = box(*bbox)
    try:
        features = ox.features_from_polygon(polygon, tags={"highway": list(highway_classes)})
    except ox._errors.InsufficientResponseError as exc:
        raise DownloadError(
            f"Overpass ({ox.settings.overpass_url}) returned no highway in {list(highway_classes)} "
            f"inside bbox {list(bbox)}"
        ) from exc
    except Exception as exc:  # requests / JSON errors from osmnx
        raise DownloadError(
            f"Overpass request to {ox.settings.overpass_url} failed: {exc}"
        ) from exc
    return tidy_roads(features, highway_classes)


def tidy_roads(features: gpd.GeoDataFrame, highway_classes: Sequence[str]) -> gpd.GeoDataFrame:
    """Keep line features of the wanted classes, with the columns of :data:`ROAD_COLUMNS`."""
    lines = features[features.geometry.geom_type.isin(["LineString", "MultiLineString"])].copy()
    lines = lines[lines["highway"].isin(list(highway_classes))]
    if lines.empty:
        raise DownloadError("the Overpass answer holds no road line of the wanted classes")
    if isinstance(lines.index, pd.MultiIndex):
        lines["osm_id"] = [f"{kind}/{osm_id}" for kind, osm_id in lines.index]
    else:
        lines["osm_id"] = lines.index.astype(str)
    for column in ("name", "ref"):
        if column not in lines.columns:
            lines[column] = None
    out = gpd.GeoDataFrame(lines[list(ROAD_COLUMNS)].reset_index(drop=True), crs="EPSG:4326")
    log.info("%d road ways of classes %s", len(out), sorted(out["highway"].unique()))
    return out


def download_roads(bbox: Sequence[float], highway_classes: Sequence[str], dest: str | Path) -> dict:
    """Fetch the roads of ``bbox`` (see :func:`fetch_roads`), write them to the GeoPackage
    ``dest`` atomically and return the provenance record."""
    import osmnx as ox

    from dronego.data.retrieve import now_utc
    from dronego.files import atomic_path, sha256_file

    roads = fetch_roads(bbox, highway_classes)
    with atomic_path(dest) as tmp:
        roads.to_file(tmp, layer="roads", driver="GPKG")
    return {
        "role": "roads",
        "mode": "download",
        "retrieved_at": now_utc(),
        "source": f"OpenStreetMap, Overpass {ox.settings.overpass_url}, osmnx {ox.__version__}",
        "licence": "ODbL 1.0 - (c) OpenStreetMap contributors",
        "query": {"bbox": list(bbox), "highway": list(highway_classes)},
        "files": [
            {"path": str(dest), "bytes": Path(dest).stat().st_size, "sha256": sha256_file(dest)}
        ],
    }
