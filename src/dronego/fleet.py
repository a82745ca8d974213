"""Fleet tables (drones, cargo bays, packages, container) and flight range under load.

MODEL.md sections 1 and 3. Units: inches for sizes, pounds (lb) for weights,
km/h for speed, minutes for flight time, kilometres for distances.
"""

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
    """Read and validate the fleet tables (MODEL.md section 1).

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


# --------------------------------------------------------------------------- ranges


def max_drivable_capacity(payload_lb: float, k: float) -> float:
    """MDC = k * MPC (lb): the load at which the drone could no longer fly."""
    return k * payload_lb


def flight_time_min(load_lb, payload_lb, flight_time_min_, k):
    """Flight time under load l (minutes): t(l) = T * (1 - l / MDC)."""
    return flight_time_min_ * (
        1 - np.asarray(load_lb, float) / max_drivable_capacity(payload_lb, k)
    )


def round_trip_km(load_lb, payload_lb, speed_kmh, flight_time_min_, k):
    """Total round-trip distance D(l) (km): out loaded, back empty, legs of equal length,
    using up the battery: D = (l - MDC) / (l - 2 MDC) * V * T / 30."""
    mdc = max_drivable_capacity(payload_lb, k)
    load = np.asarray(load_lb, float)
    return (load - mdc) / (load - 2 * mdc) * speed_kmh * flight_time_min_ / 30


def max_flight_distance_km(speed_kmh, flight_time_min_):
    """MFD = D(0) = V * T / 60 (km)."""
    return speed_kmh * flight_time_min_ / 60


def one_way_km(load_lb, payload_lb, speed_kmh, flight_time_min_, k):
    """One-way range with load l between two bases with chargers (km): V * t(l) / 60."""
    return speed_kmh * flight_time_min(load_lb, payload_lb, flight_time_min_, k) / 60


def reach_radius_km(d_km, range_model: str):
    """Largest base-to-destination distance (km) a plan of round trip D reaches:
    D / 2 under ``round_trip`` (there and back), D under ``paper``."""
    if range_model not in RANGE_MODELS:
        raise ValueError(f"range model {range_model!r} is not one of {RANGE_MODELS}")
    return np.asarray(d_km, float) / (2.0 if range_model == "round_trip" else 1.0)


def destination_loads(destinations: pd.DataFrame, packages: pd.DataFrame) -> pd.Series:
    """Weight (lb) of each destination's daily demand, indexed by destination id."""
    names = list(packages.index)
    weights = packages["weight_lb"].to_numpy()
    return pd.Series(
        destinations[names].to_numpy() @ weights, index=destinations["id"], name="load_lb"
    )


def compute_ranges(destinations: pd.DataFrame, fleet: Fleet, k: float) -> pd.DataFrame:
    """D(l) of every (destination, drone able to carry medical packages) for the destination's
    daily load, with MFD, reach radii under both models and the one-way transfer range.

    Rows whose load exceeds the drone's payload have ``within_payload`` False and NaN ranges.
    """
    loads = destination_loads(destinations, fleet.packages)
    carriers = fleet.drones[fleet.drones["medical"]]
    rows = []
    for dest, load in loads.items():
        for drone, d in carriers.iterrows():
            ok = bool(load <= d["payload_lb"])
            dist = (
                float(round_trip_km(load, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], k))
                if ok
                else np.nan
            )
            rows.append(
                {
                    "destination": dest,
                    "drone": drone,
                    "load_lb": float(load),
                    "payload_lb": float(d["payload_lb"]),
                    "within_payload": ok,
                    "D_km": dist,
                    "MFD_km": float(max_flight_distance_km(d["speed_kmh"], d["flight_time_min"])),
                    "reach_round_trip_km": float(reach_radius_km(dist, "round_trip")),
                    "reach_paper_km": float(reach_radius_km(dist, "paper")),
                    "one_way_km": float(
                        one_way_km(load, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], k)
                    )
                    if ok
                    else np.nan,
                }
            )
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- fleet per base


def delivery_choice(
    destinations: list[str], distances_km: dict[str, float], plans: pd.DataFrame, range_model: str
) -> tuple[list[str], float]:
    """Delivery drone(s) of a base serving ``destinations`` at ``distances_km``.

    The drone type with a feasible plan for every destination and the best
    worst-case reach margin (km) under ``range_model``; when no type serves them
    all, each destination's best-margin type. Returns (drone types, worst margin).
    """
    feasible = plans[plans["feasible"] & plans["destination"].isin(destinations)].copy()
    if feasible.empty or not destinations:
        return [], float("nan")
    feasible["margin_km"] = reach_radius_km(feasible["D_km"], range_model) - feasible[
        "destination"
    ].map(distances_km)
    complete = feasible.groupby("drone").filter(
        lambda g: set(g["destination"]) >= set(destinations)
    )
    if not complete.empty:
        worst = complete.groupby("drone")["margin_km"].min()
        best = worst.sort_values(ascending=False, kind="stable")
        return [str(best.index[0])], float(best.iloc[0])
    per_destination = (
        feasible.sort_values("margin_km", ascending=False).groupby("destination").head(1)
    )
    return sorted(set(per_destination["drone"])), float(per_destination["margin_km"].min())


def reconnaissance_drone(fleet: Fleet) -> str:
    """The video-capable free-flying drone with the largest MFD (km)."""
    flying = fleet.drones[fleet.drones["video"] & ~fleet.drones["tethered"]]
    if flying.empty:
        raise InputDataError("no video-capable free-flying drone in the drone table")
    mfd = max_flight_distance_km(flying["speed_kmh"], flying["flight_time_min"])
    return str(mfd.idxmax())


def select_fleet(
    assignment: pd.DataFrame,
    bases: pd.DataFrame,
    plans: pd.DataFrame,
    fleet: Fleet,
    range_model: str,
    spares_factor: int,
    tethered_per_base: int,
) -> pd.DataFrame:
    """Drones per base (MODEL.md section 5): delivery drone(s), the reconnaissance drone,
    counts multiplied by ``spares_factor``, and ``tethered_per_base`` tethered drones.

    Returns rows base, drone, role, count, worst_margin_km, length_in, width_in, height_in.
    """
    recon = reconnaissance_drone(fleet)
    tethered = fleet.drones.index[fleet.drones["tethered"]]
    rows = []
    for base in bases["base"]:
        mine = assignment[assignment["base"] == base]
        delivery, margin = delivery_choice(
            list(mine["destination"]),
            dict(zip(mine["destination"], mine["distance_km"], strict=True)),
            plans,
            range_model,
        )
        roles: dict[str, list[str]] = {}
        for drone in delivery:
            roles.setdefault(drone, []).append("delivery")
        roles.setdefault(recon, []).append("reconnaissance")
        for drone, role in roles.items():
            rows.append(
                {
                    "base": base,
                    "drone": drone,
                    "role": "+".join(role),
                    "count": len(role) * spares_factor,
                    "worst_margin_km": margin if "delivery" in role else np.nan,
                }
            )
        if tethered_per_base and len(tethered):
            rows.append(
                {
                    "base": base,
                    "drone": tethered[0],
                    "role": "tethered",
                    "count": tethered_per_base,
                    "worst_margin_km": np.nan,
                }
            )
    table = pd.DataFrame(rows)
    dims = fleet.drones[list(SIZE)]
    return table.join(dims, on="drone")


def medicine_transfers(
    bases: pd.DataFrame,
    fleet_table: pd.DataFrame,
    fleet: Fleet,
    k: float,
    distances_km: pd.DataFrame,
) -> pd.DataFrame:
    """One-way base-to-base transfers of one package by a drone of the sending base.

    A transfer (from, to, drone, package) is feasible iff the package fits the drone's
    payload and bay and the distance (km) is within V * t(l) / 60 for its weight.
    ``distances_km`` has columns from_base, to_base, distance_km.
    """
    from dronego.packing import pack_bin

    rows = []
    carriers = fleet.drones[fleet.drones["medical"] & ~fleet.drones["tethered"]]
    for _, pair in distances_km.iterrows():
        here = fleet_table[fleet_table["base"] == pair["from_base"]]["drone"]
        for drone in [d for d in here if d in carriers.index]:
            d = carriers.loc[drone]
            bay = tuple(int(v) for v in fleet.bays.loc[d["bay"], list(SIZE)])
            for package, p in fleet.packages.iterrows():
                fits = (
                    p["weight_lb"] <= d["payload_lb"]
                    and pack_bin(bay, [(package, tuple(int(v) for v in p[list(SIZE)]))]).feasible
                )
                reach = (
                    float(
                        one_way_km(
                            p["weight_lb"], d["payload_lb"], d["speed_kmh"], d["flight_time_min"], k
                        )
                    )
                    if fits
                    else np.nan
                )
                rows.append(
                    {
                        "from_base": pair["from_base"],
                        "to_base": pair["to_base"],
                        "distance_km": pair["distance_km"],
                        "drone": drone,
                        "package": package,
                        "range_km": reach,
                        "feasible": bool(fits and reach >= pair["distance_km"]),
                    }
                )
    columns = ["from_base", "to_base", "distance_km", "drone", "package", "range_km", "feasible"]
    return pd.DataFrame(rows, columns=columns)
