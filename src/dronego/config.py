"""Validate the workflow configuration against its JSON schema, naming the key at fault."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from dronego.errors import ConfigError


def key_path(parts: Any) -> str:
    """Dotted key path (``field.cell_size_m``, ``region.bbox[2]``) of a schema error location."""
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "(top level)"


def validate_config(config: Mapping[str, Any], schema_path: str | os.PathLike[str]) -> None:
    """Check ``config`` against the schema and the cross-key rules the schema cannot express.

    Raises :class:`ConfigError` listing every problem as ``config key <path>: <what was
    expected>``.
    """
    schema = yaml.safe_load(Path(schema_path).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    for error in errors:
        if error.context:  # oneOf / anyOf: report the alternative that got deepest
            error = max(error.context, key=lambda e: len(e.absolute_path))
        where = list(error.absolute_path)
        message = error.message
        if error.validator == "additionalProperties":
            allowed = sorted(error.schema.get("properties", {}))
            message += f"; allowed keys: {allowed}"
        problems.append(f"config key {key_path(where)}: {message}")
    if not problems:
        west, south, east, north = config["region"]["bbox"]
        if not (west < east and south < north):
            problems.append(
                f"config key region.bbox: expected [west, south, east, north] with west < east and "
                f"south < north, got {config['region']['bbox']}"
            )
        if not (-90 <= south <= 90 and -90 <= north <= 90):
            problems.append("config key region.bbox: latitudes must lie in [-90, 90]")
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def data_source(config: Mapping[str, Any], root: str | os.PathLike[str]) -> str:
    """Resolve ``data.source``: ``auto`` means ``mirror`` when ``data.mirror`` (relative to
    ``root``) holds a MANIFEST.csv, else ``download``."""
    source = config["data"]["source"]
    mirror = Path(root) / config["data"]["mirror"]
    if source == "auto":
        return "mirror" if (mirror / "MANIFEST.csv").is_file() else "download"
    if source == "mirror" and not (mirror / "MANIFEST.csv").is_file():
        raise ConfigError(
            f"config key data.mirror: {mirror} holds no MANIFEST.csv (data.source is 'mirror')"
        )
    return source


def check_consistency(config: Mapping[str, Any], root: str | os.PathLike[str]) -> None:
    """Cross-key and cross-file rules: ``learning.experiment`` names an experiment of
    ``walks.experiments``; ``bases.k_max`` may exceed neither the number of destinations nor
    the number of containers available (``max_count`` of the container table)."""
    from dronego.destinations import read_destinations
    from dronego.fleet import read_container

    experiment = config["learning"]["experiment"]
    if experiment not in config["walks"]["experiments"]:
        raise ConfigError(
            f"config key learning.experiment: {experiment!r} is not one of walks.experiments "
            f"({', '.join(config['walks']['experiments'])})"
        )
    k_max = config["bases"]["k_max"]
    dest_path = Path(root) / config["destinations"]
    n_dest = len(read_destinations(dest_path))
    if k_max > n_dest:
        raise ConfigError(
            f"config key bases.k_max: {k_max} bases for {n_dest} destination(s) in {dest_path}; "
            "k_max must not exceed the number of destinations"
        )
    container_path = Path(root) / config["fleet"]["container"]
    available = int(read_container(container_path)["max_count"])
    if k_max > available:
        raise ConfigError(
            f"config key bases.k_max: {k_max} bases but {container_path} allows "
            f"{available} container(s) (max_count)"
        )
