"""A base's reconnaissance fleet: the max flight distance, the route budget, the drones and
where they take off (docs/model.md sections 6, 9 and 10)."""

from __future__ import annotations

import pandas as pd

from dronego.fleet.ranges import max_flight_distance_km
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet


def max_flight_distance_m(mfd_km: float | None, fleet: Fleet) -> float:
    """MFD (m) of a reconnaissance route: ``walks.mfd_km`` (km) or, when null, the
    reconnaissance drone's MFD."""
    if mfd_km is not None:
        return float(mfd_km) * 1000.0
    drone = fleet.drones.loc[reconnaissance_drone(fleet)]
    return float(max_flight_distance_km(drone["speed_kmh"], drone["flight_time_min"])) * 1000.0


def route_budget_m(mfd_km: float | None, fleet: Fleet, reserve_share: float) -> float:
    """The longest planned route or sortie (m): MFD * (1 - ``planner.reserve_share``), the MFD
    of :func:`max_flight_distance_m`."""
    return max_flight_distance_m(mfd_km, fleet) * (1.0 - float(reserve_share))


def sortie_budget_m(
    mfd_km: float | None, fleet: Fleet, reserve_share: float, speed_kmh: float
) -> float:
    """The longest campaign sortie (m) for the reconnaissance drone flying at ``speed_kmh``
    (its plans' ground speed, km/h): the distance it covers in its flight time at that speed,
    at most the MFD of :func:`max_flight_distance_m` (MFD = its own speed x flight time, so a
    drone flying slower than its own speed covers less before its battery is spent), times
    (1 - ``planner.reserve_share``)."""
    drone = fleet.drones.loc[reconnaissance_drone(fleet)]
    in_flight_time_m = float(speed_kmh) * float(drone["flight_time_min"]) / 60.0 * 1000.0
    return min(max_flight_distance_m(mfd_km, fleet), in_flight_time_m) * (
        1.0 - float(reserve_share)
    )


def base_origin(bases: pd.DataFrame, base: int) -> tuple[int, int]:
    """(row, col) of ``base`` in a bases table (results/bases/bases.csv, column ``base``)."""
    row = bases.set_index("base").loc[base]
    return int(row["row"]), int(row["col"])


def reconnaissance_drones(fleet_table: pd.DataFrame, base: int) -> float:
    """Reconnaissance drones of a base that fly, in ``results/fleet/fleet.csv``: the
    ``flying`` drones of every row with the reconnaissance role (a row serving both roles,
    "delivery+reconnaissance", flies all its flying drones on the campaign, the delivery
    drones among them sharing their timeline); without a ``flying`` column (tables of
    before it), a row serving several roles counts for each in equal parts."""
    rows = fleet_table[(fleet_table["base"] == base) & fleet_table["role"].str.contains("recon")]
    if "flying" in rows.columns:
        return float(rows["flying"].sum())
    return float(sum(r.count / (r.role.count("+") + 1) for r in rows.itertuples()))


def base_drones(fleet_table: pd.DataFrame, base: int, routes: int | None = None) -> int:
    """The routes a base flies at once, one per reconnaissance drone: ``routes`` when set
    (``planner.routes``, ``analysis.fleet_routes``), else the base's reconnaissance drones of
    results/fleet/fleet.csv (:func:`reconnaissance_drones`), rounded, at least 1."""
    return int(routes) if routes else max(1, round(reconnaissance_drones(fleet_table, base)))
