"""Retrieve raw inputs: from an offline mirror (verified against its manifest) or by HTTP.

A mirror is a folder with a ``MANIFEST.csv`` listing every file with its role
(``elevation_tile``, ``contours``, ``land``, ``roads``), size in bytes, sha256,
source and licence. Downloads use bounded retries and timeouts and are written
atomically; every retrieval returns a provenance record (source, licence,
sha256, retrieved at) that the workflow stores beside the data.
"""

from __future__ import annotations

import datetime as dt
import logging
import math
import os
import shutil
import time
from collections.abc import Collection, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
import requests

from dronego.errors import DownloadError, InputDataError
from dronego.files import atomic_path, sha256_file

log = logging.getLogger(__name__)

MANIFEST_COLUMNS = ("path", "role", "bytes", "sha256", "dataset", "source", "licence")
ROLES = ("elevation_tile", "contours", "land", "roads")
#: HTTP status codes worth retrying (server-side or rate-limit trouble).
RETRY_STATUS = frozenset({408, 425, 429, 500, 502, 503, 504})


def now_utc() -> str:
    """Current UTC time as an ISO 8601 string (seconds)."""
    return dt.datetime.now(dt.UTC).replace(microsecond=0).isoformat()


# --------------------------------------------------------------------------- mirror


def read_manifest(mirror: str | os.PathLike[str]) -> pd.DataFrame:
    """Read and check ``MANIFEST.csv`` of a mirror folder.

    Raises :class:`InputDataError` naming the manifest, and the row and column,
    when the file is missing, a column is absent or a value is malformed.
    """
    path = Path(mirror) / "MANIFEST.csv"
    if not path.is_file():
        raise InputDataError(f"{path}: mirror manifest not found (data.mirror = {mirror})")
    table = pd.read_csv(path, dtype=str, keep_default_na=False)
    missing = [c for c in MANIFEST_COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(
            f"{path}: missing column(s) {missing}; expected {list(MANIFEST_COLUMNS)}"
        )
    for i, row in table.iterrows():
        line = int(i) + 2  # header is line 1
        if row["role"] not in ROLES:
            raise InputDataError(
                f"{path}, line {line}, column role: {row['role']!r} is not one of {list(ROLES)}"
            )
        if not row["bytes"].isdigit():
            raise InputDataError(
                f"{path}, line {line}, column bytes: {row['bytes']!r} is not a byte count"
            )
        if len(row["sha256"]) != 64:
            raise InputDataError(
                f"{path}, line {line}, column sha256: expected 64 hex digits, got {row['sha256']!r}"
            )
    table["bytes"] = table["bytes"].astype(int)
    table["line"] = table.index + 2
    return table


def manifest_entries(mirror: str | os.PathLike[str], role: str) -> pd.DataFrame:
    """The manifest rows of one role (may be empty)."""
    if role not in ROLES:
        raise ValueError(f"unknown role {role!r}; expected one of {list(ROLES)}")
    table = read_manifest(mirror)
    return table[table["role"] == role].reset_index(drop=True)


def verify_entries(mirror: str | os.PathLike[str], entries: pd.DataFrame) -> None:
    """Check that each listed file exists with the manifest's size and sha256.

    Raises :class:`InputDataError` naming the file, its manifest line, and the
    expected and found values, before anything is copied.
    """
    manifest = Path(mirror) / "MANIFEST.csv"
    for _, row in entries.iterrows():
        path = Path(mirror) / row["path"]
        where = f"{path} ({manifest}, line {row['line']})"
        if not path.is_file():
            raise InputDataError(f"{where}: file listed in the manifest is missing")
        size = path.stat().st_size
        if size != row["bytes"]:
            raise InputDataError(
                f"{where}: size mismatch: expected {row['bytes']} bytes, found {size}"
            )
        digest = sha256_file(path)
        if digest != row["sha256"].lower():
            raise InputDataError(
                f"{where}: sha256 mismatch: expected {row['sha256']}, found {digest}; "
                "the file is corrupt or was changed"
            )


def copy_from_mirror(
    mirror: str | os.PathLike[str], role: str, destinations: Sequence[str | os.PathLike[str]]
) -> dict[str, Any]:
    """Verify the files of ``role`` and copy them, in manifest order, to ``destinations``.

    All files are verified before any is copied, so a corrupt mirror leaves
    nothing behind. Returns the provenance record.
    """
    entries = manifest_entries(mirror, role)
    if len(entries) != len(destinations):
        raise InputDataError(
            f"{Path(mirror) / 'MANIFEST.csv'}: {len(entries)} file(s) with role {role!r}, "
            f"but {len(destinations)} destination(s) were asked for"
        )
    verify_entries(mirror, entries)
    files = []
    for (_, row), dest in zip(entries.iterrows(), destinations, strict=True):
        src = Path(mirror) / row["path"]
        with atomic_path(dest) as tmp:
            shutil.copyfile(src, tmp)
        log.info("copied %s -> %s (%d bytes, sha256 verified)", src, dest, row["bytes"])
        files.append(
            {
                "path": str(dest),
                "origin": str(src.resolve()),
                "bytes": int(row["bytes"]),
                "sha256": row["sha256"].lower(),
                "dataset": row["dataset"],
                "source": row["source"],
                "licence": row["licence"],
            }
        )
    return {"role": role, "mode": "mirror", "retrieved_at": now_utc(), "files": files}


def mirror_destination_names(mirror: str | os.PathLike[str], role: str) -> list[str]:
    """File names (basenames) that the files of ``role`` keep when copied."""
    return [Path(p).name for p in manifest_entries(mirror, role)["path"]]


def copy_role_to_folder(
    mirror: str | os.PathLike[str], role: str, folder: str | os.PathLike[str]
) -> dict[str, Any]:
    """:func:`copy_from_mirror` of every file of ``role`` into ``folder``, each keeping its
    name (:func:`mirror_destination_names`). Returns the provenance record."""
    names = mirror_destination_names(mirror, role)
    return copy_from_mirror(mirror, role, [Path(folder) / n for n in names])


# --------------------------------------------------------------------------- HTTP


def download_file(
    url: str,
    dest: str | os.PathLike[str],
    *,
    timeout_s: float = 60.0,
    retries: int = 3,
    backoff_s: float = 2.0,
    missing_ok: bool = False,
    missing_status: Collection[int] = frozenset({404}),
    session: requests.Session | None = None,
) -> dict[str, Any] | None:
    """Download ``url`` to ``dest`` atomically, retrying transient failures.

    Connection errors, timeouts and the status codes in :data:`RETRY_STATUS`
    are retried up to ``retries`` times with exponential back-off starting at
    ``backoff_s`` seconds. A status in ``missing_status`` (default 404) returns ``None``
    when ``missing_ok`` (e.g. an elevation tile that would be all sea), otherwise raises.
    Any failure raises :class:`DownloadError` naming the URL and leaves no file at ``dest``.

    Returns ``{"url", "path", "bytes", "sha256"}``.
    """
    http = session or requests.Session()
    last: str = ""
    for attempt in range(retries + 1):
        if attempt:
            pause = backoff_s * 2 ** (attempt - 1)
            log.warning(
                "retrying %s in %.1f s (attempt %d of %d)", url, pause, attempt + 1, retries + 1
            )
            time.sleep(pause)
        try:
            with http.get(url, stream=True, timeout=timeout_s) as response:
                if missing_ok and response.status_code in missing_status:
                    log.info("%s: HTTP %d (treated as absent)", url, response.status_code)
                    return None
                if response.status_code in RETRY_STATUS:
                    last = f"HTTP {response.status_code} {response.reason}"
                    continue
                if response.status_code != 200:
                    raise DownloadError(
                        f"download of {url} failed: HTTP {response.status_code} {response.reason}"
                    )
                with atomic_path(dest) as tmp:
                    with open(tmp, "wb") as handle:
                        for block in response.iter_content(chunk_size=1 << 20):
                            handle.write(block)
                    expected = response.headers.get("Content-Length")
                    size = tmp.stat().st_size
                    if expected is not None and int(expected) != size:
                        raise requests.exceptions.ContentDecodingError(
                            f"truncated: {size} of {expected} bytes"
                        )
        except (
            requests.ConnectionError,
            requests.Timeout,
            requests.exceptions.ChunkedEncodingError,
            requests.exceptions.ContentDecodingError,
        ) as exc:
            last = f"{type(exc).__name__}: {exc}"
            continue
        size = Path(dest).stat().st_size
        log.info("downloaded %s -> %s (%d bytes)", url, dest, size)
        return {"url": url, "path": str(dest), "bytes": size, "sha256": sha256_file(dest)}
    raise DownloadError(f"download of {url} failed after {retries + 1} attempt(s): {last}")


def elevation_tile_names(bbox: Sequence[float]) -> list[str]:
    """USGS 3DEP 1-arc-second tile names covering ``bbox`` (lon_min, lat_min, lon_max, lat_max).

    Tiles are 1 x 1 degree and named by their north-west corner, e.g. ``n19w067``
    covers latitudes 18..19 N and longitudes 67..66 W.
    """
    west, south, east, north = bbox
    names = []
    for lat in range(math.floor(south), math.ceil(north)):
        for lon in range(math.floor(west), math.ceil(east)):
            top = lat + 1
            ns = f"n{top:02d}" if top >= 0 else f"s{-top:02d}"
            ew = f"w{-lon:03d}" if lon < 0 else f"e{lon:03d}"
            names.append(ns + ew)
    return names


def copernicus_tile_names(bbox: Sequence[float]) -> list[str]:
    """Copernicus DEM GLO-30 tile name parts covering ``bbox`` (lon_min, lat_min, lon_max,
    lat_max, degrees).

    Tiles are 1 x 1 degree and named by their south-west corner: ``N18_00_W067_00`` covers
    latitudes 18..19 N and longitudes 67..66 W, ``S01_00_E030_00`` latitudes 1 S..0 and
    longitudes 30..31 E. The full tile is ``Copernicus_DSM_COG_10_{name}_DEM``.
    """
    west, south, east, north = bbox
    names = []
    for lat in range(math.floor(south), math.ceil(north)):
        for lon in range(math.floor(west), math.ceil(east)):
            ns = f"N{lat:02d}" if lat >= 0 else f"S{-lat:02d}"
            ew = f"E{lon:03d}" if lon >= 0 else f"W{-lon:03d}"
            names.append(f"{ns}_00_{ew}_00")
    return names


#: Approximate lon/lat boxes (lon_min, lat_min, lon_max, lat_max, degrees) of USGS 3DEP's
#: 1-arc-second coverage: the United States and its territories. Approximate: a box also holds
#: some sea and foreign land, and Alaska's western Aleutians (east of 180) are left out.
THREEDEP_COVERAGE: dict[str, tuple[float, float, float, float]] = {
    "conterminous United States": (-125.0, 24.0, -66.0, 50.0),
    "Alaska": (-180.0, 51.0, -129.0, 72.0),
    "Hawaii": (-161.0, 18.5, -154.5, 22.5),
    "Puerto Rico and US Virgin Islands": (-68.0, 17.5, -64.5, 18.8),
    "Guam and Northern Mariana Islands": (144.5, 13.0, 146.5, 21.0),
    "American Samoa": (-171.5, -15.0, -168.0, -11.0),
}

#: What each elevation dataset's provenance says, and which HTTP codes mean "no such tile":
#: 3DEP answers 404; the Copernicus bucket answers 403 or 404 for open-sea tiles.
ELEVATION_DATASETS: dict[str, dict[str, Any]] = {
    "3dep": {
        "dataset": "USGS 3DEP 1 arc-second",
        "licence": "public domain",
        "missing_status": frozenset({404}),
        "tile_names": elevation_tile_names,
    },
    "copernicus": {
        "dataset": "Copernicus DEM GLO-30",
        "licence": (
            "Copernicus DEM licence (free use with attribution): (c) DLR e.V. 2010-2014 and "
            "(c) Airbus Defence and Space GmbH 2014-2018 provided under COPERNICUS by the "
            "European Union and ESA"
        ),
        "missing_status": frozenset({403, 404}),
        "tile_names": copernicus_tile_names,
    },
}


def in_3dep_coverage(bbox: Sequence[float]) -> str | None:
    """The name of the :data:`THREEDEP_COVERAGE` box that holds all of ``bbox`` (lon_min,
    lat_min, lon_max, lat_max, degrees), or ``None``."""
    west, south, east, north = bbox
    for name, (w, s, e, n) in THREEDEP_COVERAGE.items():
        if w <= west and s <= south and east <= e and north <= n:
            return name
    return None


def choose_elevation_dataset(choice: str, bbox: Sequence[float]) -> str:
    """``3dep`` or ``copernicus`` for ``data.download.elevation`` = ``choice``: ``auto``
    picks 3DEP when ``bbox`` lies inside its coverage (:func:`in_3dep_coverage`), else
    Copernicus GLO-30."""
    if choice in ELEVATION_DATASETS:
        return choice
    if choice != "auto":
        raise ValueError(
            f"data.download.elevation = {choice!r}: expected auto, {', '.join(ELEVATION_DATASETS)}"
        )
    return "3dep" if in_3dep_coverage(bbox) else "copernicus"


def download_elevation_tiles(
    bbox: Sequence[float],
    url_template: str,
    dest_dir: str | os.PathLike[str],
    *,
    dataset: str = "3dep",
    **http: Any,
) -> dict[str, Any]:
    """Download every elevation tile of ``dataset`` (``3dep`` or ``copernicus``) covering
    ``bbox`` into ``dest_dir``.

    ``url_template`` contains ``{tile}`` (:func:`elevation_tile_names` for 3DEP,
    :func:`copernicus_tile_names` for Copernicus). Tiles that do not exist upstream (all-sea
    tiles: HTTP 404, and 403 from the Copernicus bucket) are logged and recorded as absent; if
    none exists the call fails. Returns the provenance record.
    """
    spec = ELEVATION_DATASETS[dataset]
    files, absent = [], []
    for tile in spec["tile_names"](bbox):
        url = url_template.format(tile=tile)
        dest = Path(dest_dir) / f"{tile}{Path(url).suffix or '.tif'}"
        got = download_file(
            url, dest, missing_ok=True, missing_status=spec["missing_status"], **http
        )
        if got is None:
            log.info("%s tile %s does not exist (open sea?): skipped", spec["dataset"], tile)
            absent.append(url)
        else:
            files.append(got)
    if not files:
        codes = "/".join(str(c) for c in sorted(spec["missing_status"]))
        raise DownloadError(
            f"no elevation tile found for bbox {list(bbox)} in {spec['dataset']}: every URL "
            f"answered {codes} ({absent}); check region.bbox and data.download.elevation"
        )
    return {
        "role": "elevation_tile",
        "mode": "download",
        "retrieved_at": now_utc(),
        "dataset": spec["dataset"],
        "licence": spec["licence"],
        "source": url_template,
        "files": files,
        "absent": absent,
    }


def download_elevation(
    bbox: Sequence[float],
    choice: str,
    url_templates: dict[str, str],
    dest_dir: str | os.PathLike[str],
    **http: Any,
) -> dict[str, Any]:
    """Download the elevation tiles of ``bbox`` from the dataset ``data.download.elevation``
    = ``choice`` picks (:func:`choose_elevation_dataset`), ``url_templates`` giving each
    dataset's template (keys ``3dep``, ``copernicus``).

    The provenance record says which dataset was used, why (``choice``; under ``auto`` the
    3DEP coverage box that held the bbox) and every URL fetched or found absent.
    """
    dataset = choose_elevation_dataset(choice, bbox)
    box = in_3dep_coverage(bbox)
    log.info(
        "elevation: data.download.elevation = %s -> %s (3DEP coverage box: %s)",
        choice,
        dataset,
        box or "none",
    )
    record = download_elevation_tiles(
        bbox, url_templates[dataset], dest_dir, dataset=dataset, **http
    )
    record["elevation_choice"] = choice
    record["elevation_dataset"] = dataset
    record["threedep_coverage"] = box
    return record


def fetch_file(
    location: str, dest: str | os.PathLike[str], role: str, **http: Any
) -> dict[str, Any]:
    """Copy a local file, or download an ``http(s)://`` one, to ``dest`` with provenance."""
    if location.startswith(("http://", "https://")):
        got = download_file(location, dest, **http)
        assert got is not None
        files = [got]
    else:
        src = Path(location)
        if not src.is_file():
            raise InputDataError(f"{src}: {role} file given in the config does not exist")
        with atomic_path(dest) as tmp:
            shutil.copyfile(src, tmp)
        files = [
            {
                "origin": str(src.resolve()),
                "path": str(dest),
                "bytes": src.stat().st_size,
                "sha256": sha256_file(dest),
            }
        ]
    return {
        "role": role,
        "mode": "download",
        "retrieved_at": now_utc(),
        "source": location,
        "files": files,
    }


def dataset_files(folder: str | os.PathLike[str]) -> list[Path]:
    """The data files a retrieve rule left in ``folder`` (not provenance.json nor hidden files)."""
    files = sorted(
        p
        for p in Path(folder).iterdir()
        if p.is_file() and p.name != "provenance.json" and not p.name.startswith(".")
    )
    if not files:
        raise InputDataError(f"{folder}: no data file (was the retrieval interrupted?)")
    return files


def read_provenance(folder: str | os.PathLike[str]) -> dict[str, Any]:
    """The provenance record a retrieve rule wrote in ``folder``."""
    import json

    path = Path(folder) / "provenance.json"
    if not path.is_file():
        raise InputDataError(f"{path}: provenance record missing")
    return json.loads(path.read_text())


def read_dataset_layer(folder: str | os.PathLike[str]):
    """The one vector file of a retrieved dataset folder (:func:`dataset_files`), read with
    geopandas."""
    import geopandas as gpd

    return gpd.read_file(dataset_files(folder)[0])
