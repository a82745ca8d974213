"""Delivery destinations: the table of docs/model.md section 1, validated against the field."""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import pandas as pd

from dronego.data.grid import Grid
from dronego.errors import InputDataError

#: Package types, in the order of the demand columns (packages per day).
PACKAGES = ("MED1", "MED2", "MED3")
COLUMNS = ("id", "name", "lat", "lon", *PACKAGES)


def read_destinations(path: str | os.PathLike[str]) -> pd.DataFrame:
    """Read ``destinations.csv`` (id, name, lat, lon in degrees, MED1..MED3 packages per day).

    Raises :class:`InputDataError` naming the file, row (CSV line) and column of
    any missing column, duplicate id, out-of-range coordinate or negative or
    non-integer demand.
    """
    try:
        table = pd.read_csv(path, dtype=str, keep_default_na=False)
    except FileNotFoundError as exc:
        raise InputDataError(f"{path}: destinations file not found") from exc
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise InputDataError(f"{path}: missing column(s) {missing}; expected {list(COLUMNS)}")
    if table.empty:
        raise InputDataError(f"{path}: no destination listed")
    out = table[list(COLUMNS)].copy()
    for i, row in table.iterrows():
        line = int(i) + 2
        if not row["id"].strip():
            raise InputDataError(f"{path}, line {line}, column id: empty id")
        for column, low, high in (("lat", -90, 90), ("lon", -180, 180)):
            try:
                value = float(row[column])
            except ValueError:
                value = float("nan")
            if not (low <= value <= high):
                raise InputDataError(
                    f"{path}, line {line} ({row['id']}), column {column}: {row[column]!r} is not "
                    f"a number of degrees in [{low}, {high}]"
                )
        for column in PACKAGES:
            if not row[column].strip().isdigit():
                raise InputDataError(
                    f"{path}, line {line} ({row['id']}), column {column}: {row[column]!r} is not "
                    "a non-negative whole number of packages per day"
                )
    duplicated = out["id"][out["id"].duplicated()].tolist()
    if duplicated:
        raise InputDataError(f"{path}: duplicate destination id(s) {duplicated}")
    out["lat"] = out["lat"].astype(float)
    out["lon"] = out["lon"].astype(float)
    for column in PACKAGES:
        out[column] = out[column].astype(int)
    return out


def locate_destinations(
    table: pd.DataFrame,
    grid: Grid,
    land: np.ndarray,
    source: str = "destinations",
    no_fly: np.ndarray | None = None,
    zones: Sequence[tuple[str, np.ndarray]] = (),
) -> pd.DataFrame:
    """Add projected x, y (m) and the grid row, col of each destination.

    A destination outside the grid, on a cell of a no-fly zone (``no_fly == 1``; named by the
    first of ``zones``, (label, cell mask) pairs, whose mask holds the cell) or on a sea cell
    (``land == 0``) is an :class:`InputDataError` naming its id, latitude and longitude.
    """
    x, y = grid.lonlat_to_xy(table["lon"].to_numpy(), table["lat"].to_numpy())
    row, col = grid.rowcol(x, y)
    inside = grid.contains(row, col)
    for i in np.flatnonzero(~inside):
        r = table.iloc[i]
        raise InputDataError(
            f"{source}: destination {r['id']} ({r['lat']}, {r['lon']}) lies outside the field "
            "grid; "
            "widen region.bbox or remove it"
        )
    if no_fly is not None:
        for i in np.flatnonzero(no_fly[row, col] == 1):
            r = table.iloc[i]
            named = [label for label, cells in zones if cells[row[i], col[i]]]
            zone = f"no-fly zone {named[0]}" if named else "a no-fly zone"
            raise InputDataError(
                f"{source}: destination {r['id']} ({r['lat']}, {r['lon']}) lies inside {zone} "
                f"(row {row[i]}, column {col[i]}); no drone may fly there: move it out of the "
                "zone or change field.no_fly"
            )
    at_sea = land[row, col] != 1
    for i in np.flatnonzero(at_sea):
        r = table.iloc[i]
        raise InputDataError(
            f"{source}: destination {r['id']} ({r['lat']}, {r['lon']}) lies on a sea cell "
            f"(row {row[i]}, column {col[i]}); move it onto land"
        )
    return table.assign(x=x, y=y, row=row, col=col)


def destinations_on(field, path) -> pd.DataFrame:
    """The destinations CSV at ``path`` located on ``field`` (a
    :class:`~dronego.data.field.Field`: its grid, land and no-fly cells) by
    :func:`locate_destinations`, errors naming the file."""
    return locate_destinations(
        read_destinations(path), field.grid, field.land, source=str(path), no_fly=field.no_fly
    )
