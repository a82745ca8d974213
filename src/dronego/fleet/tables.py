"""Fleet tables: drones, cargo bays, medical packages and the container (docs/model.md
section 1), read and validated. Units: inches for sizes, pounds (lb) for weights, km/h for
speed, minutes for flight time."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from dronego.errors import InputDataError

SIZE = ("length_in", "width_in", "height_in")
TABLES: Mapping[str, tuple[str, ...]] = {
    "drones": (
        "drone",
        *SIZE,
        "payload_lb",
        "speed_kmh",
        "flight_time_min",
        "video",
        "medical",
        "bay",
        "tethered",
    ),
    "bays": ("bay", *SIZE),
    "packages": ("package", *SIZE, "weight_lb"),
    "container": ("container", *SIZE, "door_width_in", "door_height_in", "max_count"),
}
RANGE_MODELS = ("round_trip", "paper")


@dataclass
class Fleet:
    """The four validated problem-data tables, indexed by their first column."""

    drones: pd.DataFrame
    bays: pd.DataFrame
    packages: pd.DataFrame
    container: pd.Series


def _read_table(path: str | os.PathLike[str], kind: str) -> pd.DataFrame:
    try:
        table = pd.read_csv(path, dtype=str, keep_default_na=False)
    except FileNotFoundError as exc:
        raise InputDataError(f"{path}: {kind} table not found") from exc
    missing = [c for c in TABLES[kind] if c not in table.columns]
    if missing:
        raise InputDataError(f"{path}: missing column(s) {missing}; expected {list(TABLES[kind])}")
    if table.empty:
        raise InputDataError(f"{path}: the {kind} table has no row")
    key = TABLES[kind][0]
    duplicated = table[key][table[key].duplicated()].tolist()
    if duplicated:
        raise InputDataError(f"{path}: duplicate {key}(s) {duplicated}")
    return table


def _number(path, table, column, *, required=True, positive=True) -> pd.Series:
    """A numeric column, naming file, row (CSV line) and column of a bad value."""
    out = []
    for i, text in enumerate(table[column]):
        line = i + 2
        if text.strip() == "":
            if required:
                raise InputDataError(f"{path}, line {line}, column {column}: value missing")
            out.append(np.nan)
            continue
        try:
            value = float(text)
        except ValueError:
            value = float("nan")
        if not np.isfinite(value) or value < 0 or (positive and value == 0):
            expected = "a positive number" if positive else "a non-negative number"
            raise InputDataError(
                f"{path}, line {line}, column {column}: {text!r} is not {expected}"
            )
        out.append(value)
    return pd.Series(out, index=table.index, dtype=float)


def _flag(path, table, column) -> pd.Series:
    values = table[column].str.strip().str.lower()
    bad = ~values.isin(["yes", "no", "true", "false", "1", "0"])
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputDataError(
            f"{path}, line {i + 2}, column {column}: {table[column].iloc[i]!r} is not yes or no"
        )
    return values.isin(["yes", "true", "1"])


def read_fleet(
    drones: str | os.PathLike[str],
    bays: str | os.PathLike[str],
    packages: str | os.PathLike[str],
    container: str | os.PathLike[str],
) -> Fleet:
    """Read and validate the fleet tables (docs/model.md section 1).

    A missing column, a negative or zero size, a bad flag or a drone whose bay
    type is not in the bay table raises :class:`InputDataError` naming the
    file, row (CSV line) and column.
    """
    tables = {}
    for kind, path in (("drones", drones), ("bays", bays), ("packages", packages)):
        table = _read_table(path, kind)
        for column in SIZE:
            table[column] = _number(path, table, column)
        tables[kind] = table
    bay = tables["bays"]
    bay["bay"] = bay["bay"].str.strip()
    pkg = tables["packages"]
    pkg["weight_lb"] = _number(packages, pkg, "weight_lb")
    dr = tables["drones"]
    dr["tethered"] = _flag(drones, dr, "tethered")
    dr["video"] = _flag(drones, dr, "video")
    dr["medical"] = _flag(drones, dr, "medical")
    flying = ~dr["tethered"]
    for column in ("payload_lb", "speed_kmh", "flight_time_min"):
        values = _number(drones, dr, column, required=False)
        for i in np.flatnonzero(flying.to_numpy() & values.isna().to_numpy()):
            raise InputDataError(
                f"{drones}, line {i + 2}, column {column}: value missing for a free-flying drone"
            )
        dr[column] = values
    dr["bay"] = dr["bay"].str.strip()
    for i, (carries, bay_type) in enumerate(zip(dr["medical"], dr["bay"], strict=True)):
        if carries and bay_type not in set(bay["bay"]):
            raise InputDataError(
                f"{drones}, line {i + 2}, column bay: unknown bay type {bay_type!r}; "
                f"{bays} lists {sorted(bay['bay'])}"
            )
    return Fleet(
        drones=dr.set_index("drone"),
        bays=bay.set_index("bay"),
        packages=pkg.set_index("package"),
        container=read_container(container),
    )


def read_fleet_folder(folder: str | os.PathLike[str]) -> Fleet:
    """:func:`read_fleet` of the tables named as in ``config/fleet/``: drones.csv, bays.csv,
    packages.csv and container.csv in ``folder``."""
    folder = Path(folder)
    return read_fleet(
        folder / "drones.csv",
        folder / "bays.csv",
        folder / "packages.csv",
        folder / "container.csv",
    )


def read_container(path: str | os.PathLike[str]) -> pd.Series:
    """The container table's first row, validated (inches; max_count containers)."""
    table = _read_table(path, "container")
    for column in (*SIZE, "door_width_in", "door_height_in", "max_count"):
        table[column] = _number(path, table, column)
    return table.iloc[0]
