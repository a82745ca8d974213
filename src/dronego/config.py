"""Validate the workflow configuration against its JSON schema, naming the key at fault, and
resolve the walk experiments (``walks.defaults`` with each experiment's own keys)."""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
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
        defined = config["walks"]["experiments"]
        for i, name in enumerate(config["walks"]["run"]):
            if name not in defined:
                problems.append(
                    f"config key walks.run[{i}]: {name!r} is not an experiment of "
                    f"walks.experiments ({', '.join(defined)})"
                )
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


def campaign_sources(config: Mapping[str, Any]) -> list[str]:
    """The campaign sources that run (``campaign.source``: one name or a list), planner
    first."""
    source = config["campaign"]["source"]
    chosen = {source} if isinstance(source, str) else set(source)
    return [s for s in ("planner", "walk") if s in chosen]


def check_consistency(config: Mapping[str, Any], root: str | os.PathLike[str]) -> None:
    """Cross-key and cross-file rules: ``learning.experiment``,
    ``planner.compare_experiment`` and ``campaign.walk_experiment`` name experiments that run
    (ones of ``walks.run``);
    ``bases.k_max`` may exceed neither the number of destinations nor
    the number of containers available (``max_count`` of the container table); the
    ``tradeoff`` keys (:func:`~dronego.tradeoff.settings.check_tradeoff`), and one step of
    the sweep's drones fits a container."""
    from dronego.data.destinations import read_destinations
    from dronego.fleet.tables import read_container
    from dronego.tradeoff.settings import check_tradeoff

    for key, experiment in (
        ("learning.experiment", config["learning"]["experiment"]),
        ("planner.compare_experiment", config["planner"]["compare_experiment"]),
        ("campaign.walk_experiment", config["campaign"]["walk_experiment"]),
    ):
        if experiment not in config["walks"]["run"]:
            raise ConfigError(
                f"config key {key}: {experiment!r} is not one of the experiments that "
                f"run (walks.run: {', '.join(config['walks']['run'])})"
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
    check_tradeoff(config, n_dest)
    _check_step_fits(config, root)


def _check_step_fits(config: Mapping[str, Any], root: str | os.PathLike[str]) -> None:
    """``tradeoff.step_drones`` reconnaissance drones with their spares must fit an empty
    container by volume, or no mix beyond the paper's fill could be packed."""
    from dronego.fleet.selection import reconnaissance_drone
    from dronego.fleet.tables import SIZE, read_fleet

    paths = [Path(root) / config["fleet"][k] for k in ("drones", "bays", "packages", "container")]
    fleet = read_fleet(*paths)
    drone = reconnaissance_drone(fleet)
    box = float(np.prod([fleet.drones.loc[drone, c] for c in SIZE]))
    volume = float(np.prod([fleet.container[c] for c in SIZE]))
    boxes = int(config["tradeoff"]["step_drones"]) * int(config["fleet"]["spares_factor"])
    if boxes * box > volume:
        raise ConfigError(
            f"config key tradeoff.step_drones: {boxes} boxes of drone {drone} "
            f"({boxes * box:.0f} cubic in) do not fit a container ({volume:.0f} cubic in): "
            "no mix beyond the paper's fill can be packed"
        )


#: The settings of a walk experiment, in the order its resolved settings list them.
#: ``walks.defaults`` gives every one; ``walks.experiments.<name>`` only those that differ.
EXPERIMENT_KEYS = ("model", "alpha", "beta", "K", "decay", "walkers_per_base", "walkers_per_shard")


def resolve_experiments(config: Mapping[str, Any], run_only: bool = True) -> dict[str, dict]:
    """The resolved settings of the walk experiments: ``{name: {key: value}}`` with the keys of
    :data:`EXPERIMENT_KEYS`, each taken from ``walks.experiments.<name>`` when the experiment
    gives it and from ``walks.defaults`` otherwise (a value replaces the default whole: a
    number replaces a ``{mean, variance}`` mapping and vice versa).

    ``run_only``: the experiments of ``walks.run``, in its order (what the workflow runs);
    else every experiment of ``walks.experiments``, in their order. Every experiment returned
    is checked: the ``preliminary`` model needs numbers for ``alpha`` and ``beta``, the
    ``modified`` model ``{mean, variance}``; :class:`ConfigError` names the key at fault and
    where its value came from. The config is not changed.
    """
    walks = config["walks"]
    defaults, experiments = walks["defaults"], walks["experiments"]
    names = list(walks["run"]) if run_only else list(experiments)
    resolved = {}
    for name in names:
        if name not in experiments:
            raise ConfigError(
                f"config key walks.run: {name!r} is not an experiment of walks.experiments "
                f"({', '.join(experiments)})"
            )
        own = experiments[name] or {}
        settings, origin = {}, {}
        for key in EXPERIMENT_KEYS:
            mine = key in own
            settings[key] = copy.deepcopy(own[key] if mine else defaults[key])
            origin[key] = f"walks.experiments.{name}.{key}" if mine else f"walks.defaults.{key}"
        lognormal = settings["model"] == "modified"
        for key in ("alpha", "beta"):
            if isinstance(settings[key], Mapping) != lognormal:
                need = "{mean, variance}" if lognormal else "a number"
                raise ConfigError(
                    f"config key {origin[key]}: experiment {name!r} uses the "
                    f"{settings['model']} model ({origin['model']}), whose {key} is {need}; "
                    f"got {settings[key]!r}"
                )
        resolved[name] = settings
    return resolved


def resolved_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``config`` whose ``walks.experiments`` holds the resolved settings of every
    experiment (:func:`resolve_experiments`), for readers of a run's configuration."""
    out = copy.deepcopy(dict(config))
    out["walks"] = {**out["walks"], "experiments": resolve_experiments(config, run_only=False)}
    return out
