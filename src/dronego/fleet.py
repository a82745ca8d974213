"""Fleet tables (drones, cargo bays, packages, container) and flight range under load.

MODEL.md sections 1 and 3. Units: inches for sizes, pounds (lb) for weights,
km/h for speed, minutes for flight time, kilometres for distances.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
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


def plan_margins(
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> pd.DataFrame:
    """Reach margin (km; reach radius of the plan minus the distance) of every feasible
    (destination, drone) plan for ``destinations`` at ``distances_km`` from a base.

    Rows: ``destinations`` in their order; columns: drone types with at least one feasible
    plan among them; NaN where the drone has no feasible plan for the destination.
    """
    ids = list(destinations)
    feasible = plans[plans["feasible"].astype(bool) & plans["destination"].isin(ids)]
    if feasible.empty:
        return pd.DataFrame(index=pd.Index(ids, name="destination"), dtype=float)
    radius = reach_radius_km(feasible["D_km"], range_model)
    distance = feasible["destination"].map(distances_km).to_numpy(float)
    table = pd.DataFrame(
        {"destination": feasible["destination"], "drone": feasible["drone"].astype(str)}
    ).assign(margin_km=radius - distance)
    wide = table.pivot_table(
        index="destination", columns="drone", values="margin_km", aggfunc="max"
    )
    return wide.reindex(index=ids, columns=sorted(wide.columns)).rename_axis(
        index="destination", columns="drone"
    )


@dataclass(frozen=True)
class DeliveryChoice:
    """The one delivery drone type of a base and its reach margin (km) at each destination.

    ``drone`` is None when none of the destinations has a feasible plan of any drone;
    ``margins_km`` maps each destination to the chosen drone's margin (reach radius minus
    distance, km) under the range model of the choice, NaN where it has no feasible plan;
    ``complete`` tells whether the drone has a feasible plan for every destination that
    some drone has a feasible plan for.
    """

    drone: str | None
    margins_km: dict[str, float]
    complete: bool

    @property
    def worst_margin_km(self) -> float:
        """Smallest margin (km) over the destinations the drone has a plan for (NaN: none)."""
        finite = [m for m in self.margins_km.values() if np.isfinite(m)]
        return float(min(finite)) if finite else float("nan")

    @property
    def unreached(self) -> dict[str, float]:
        """Destinations the drone does not reach: shortfall (km, > 0), NaN for no plan."""
        return {
            d: (float(-m) if np.isfinite(m) else float("nan"))
            for d, m in self.margins_km.items()
            if not (np.isfinite(m) and m >= 0)
        }

    @property
    def reaches_all(self) -> bool:
        """Whether the drone reaches every destination (a plan for each, margins >= 0)."""
        return self.drone is not None and not self.unreached


def delivery_choice(
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> DeliveryChoice:
    """The delivery drone type of a base serving ``destinations`` at ``distances_km`` (km)
    (MODEL.md section 5); a base carries one delivery type, which judges its reach.

    Among the types with a feasible plan for every destination (every one that some drone
    can serve: a destination no drone can carry is unreachable whatever the choice), the
    one with the best worst-case reach margin under ``range_model``. When no type has plans
    for all, the type reaching the most destinations, then with the best worst margin over
    the destinations it has a plan for; the others are unreachable (no plan of that
    drone). Ties go to the first drone name in sort order.
    """
    ids = list(destinations)
    margins = plan_margins(ids, distances_km, plans, range_model)
    if not ids or margins.shape[1] == 0:
        return DeliveryChoice(None, dict.fromkeys(ids, float("nan")), False)
    servable = margins.notna().any(axis=1)
    key = pd.DataFrame(
        {
            "complete": margins[servable].notna().all(),
            "reached": (margins >= 0).sum(),
            "worst": margins.min(),
            "drone": margins.columns,
        },
        index=list(margins.columns),
    )
    if key["complete"].any():
        key = key[key["complete"]].sort_values(["worst", "drone"], ascending=[False, True])
    else:
        key = key.sort_values(["reached", "worst", "drone"], ascending=[False, False, True])
    drone = str(key.index[0])
    return DeliveryChoice(
        drone, {d: float(margins.at[d, drone]) for d in ids}, bool(key["complete"].iloc[0])
    )


def drone_margins(
    drone: str | None,
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> DeliveryChoice:
    """The margins (km) of a given delivery ``drone`` under ``range_model``, as a
    :class:`DeliveryChoice` (e.g. the other range model's margins of the chosen drone)."""
    ids = list(destinations)
    if drone is None:
        return DeliveryChoice(None, dict.fromkeys(ids, float("nan")), False)
    margins = plan_margins(ids, distances_km, plans, range_model)
    column = margins[drone] if drone in margins.columns else pd.Series(np.nan, index=ids)
    servable = margins.notna().any(axis=1) if margins.shape[1] else pd.Series(False, index=ids)
    return DeliveryChoice(
        drone, {d: float(column[d]) for d in ids}, bool(column[servable].notna().all())
    )


def reconnaissance_drone(fleet: Fleet) -> str:
    """The video-capable free-flying drone with the largest MFD (km)."""
    flying = fleet.drones[fleet.drones["video"] & ~fleet.drones["tethered"]]
    if flying.empty:
        raise InputDataError("no video-capable free-flying drone in the drone table")
    mfd = max_flight_distance_km(flying["speed_kmh"], flying["flight_time_min"])
    return str(mfd.idxmax())


def recorded_delivery_drone(bases: pd.DataFrame, base) -> str | None:
    """The delivery drone recorded for ``base`` in column ``delivery_drone`` of the bases
    table (bases.csv), None when the base has none (empty cell)."""
    value = bases.loc[bases["base"] == base, "delivery_drone"]
    if value.empty or pd.isna(value.iloc[0]) or str(value.iloc[0]).strip() == "":
        return None
    return str(value.iloc[0]).strip()


def unreached_text(choice: DeliveryChoice) -> str:
    """``"CMC:4.34;T1:no plan"``: the destinations ``choice`` misses with their shortfall (km)."""
    return ";".join(
        f"{d}:{s:.2f}" if np.isfinite(s) else f"{d}:no plan" for d, s in choice.unreached.items()
    )


def select_fleet(
    assignment: pd.DataFrame,
    bases: pd.DataFrame,
    plans: pd.DataFrame,
    fleet: Fleet,
    range_model: str,
    spares_factor: int,
    tethered_per_base: int,
    tight_margin_km: float = 1.0,
) -> pd.DataFrame:
    """Drones per base (MODEL.md section 5): its delivery drone, the reconnaissance drone,
    counts multiplied by ``spares_factor``, and ``tethered_per_base`` tethered drones.

    The delivery drone is the one the bases stage chose (``bases["delivery_drone"]``,
    decided by :func:`delivery_choice`); without that column it is decided here by the
    same function. Returns rows base, drone, role, count, worst_margin_km (km, under
    ``range_model``), reaches_all, shortfall_km (km the worst destination falls short, 0
    when reached), tight (reached with a worst margin below ``tight_margin_km``), unreached
    (destinations missed, ``"CMC:4.34"`` or ``"T1:no plan"``), length_in, width_in,
    height_in; the reach columns are empty on the other roles' rows.
    """
    recon = reconnaissance_drone(fleet)
    tethered = fleet.drones.index[fleet.drones["tethered"]]
    empty = {
        "worst_margin_km": np.nan,
        "reaches_all": None,
        "shortfall_km": np.nan,
        "tight": None,
        "unreached": "",
    }
    rows = []
    for base in bases["base"]:
        mine = assignment[assignment["base"] == base]
        ids = list(mine["destination"])
        distances = dict(zip(mine["destination"], mine["distance_km"], strict=True))
        if "delivery_drone" not in bases.columns:
            choice = delivery_choice(ids, distances, plans, range_model)
        else:
            recorded = recorded_delivery_drone(bases, base)
            if recorded is not None and recorded not in fleet.drones.index:
                raise InputDataError(
                    f"base {base}: delivery drone {recorded!r} of the bases table is not in "
                    f"the drone table ({sorted(fleet.drones.index)})"
                )
            choice = drone_margins(recorded, ids, distances, plans, range_model)
        roles: dict[str, list[str]] = {}
        if choice.drone is not None:
            roles[choice.drone] = ["delivery"]
        roles.setdefault(recon, []).append("reconnaissance")
        for drone, role in roles.items():
            row = {"base": base, "drone": drone, "role": "+".join(role)}
            row["count"] = len(role) * spares_factor
            if "delivery" in role:
                worst = choice.worst_margin_km
                row.update(
                    worst_margin_km=worst,
                    reaches_all=choice.reaches_all,
                    shortfall_km=max(0.0, -worst) if np.isfinite(worst) else np.nan,
                    tight=bool(choice.reaches_all and worst < tight_margin_km),
                    unreached=unreached_text(choice),
                )
            else:
                row.update(empty)
            rows.append(row)
        if tethered_per_base and len(tethered):
            rows.append(
                {
                    "base": base,
                    "drone": tethered[0],
                    "role": "tethered",
                    "count": tethered_per_base,
                    **empty,
                }
            )
    table = pd.DataFrame(rows)
    dims = fleet.drones[list(SIZE)]
    return table.join(dims, on="drone")


def fleet_warnings(table: pd.DataFrame, range_model: str) -> list[str]:
    """Warnings on a :func:`select_fleet` table: each base whose delivery drone does not
    reach all its destinations (naming base, drone, destinations and shortfalls in km) and
    each tight one."""
    out = []
    delivery = table[table["role"].str.contains("delivery")]
    for r in delivery.itertuples():
        if not r.reaches_all:
            out.append(
                f"base {r.base}: delivery drone {r.drone} does not reach {r.unreached} "
                f"(destination:shortfall km) under the {range_model} model; worst margin "
                f"{r.worst_margin_km:.2f} km, shortfall {r.shortfall_km:.2f} km"
            )
        elif r.tight:
            out.append(
                f"base {r.base}: delivery drone {r.drone} reaches all its destinations with "
                f"a tight worst margin of {r.worst_margin_km:.2f} km ({range_model})"
            )
    for base in sorted(set(table["base"]) - set(delivery["base"])):
        out.append(f"base {base}: no delivery drone (no feasible plan for its destinations)")
    return out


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
