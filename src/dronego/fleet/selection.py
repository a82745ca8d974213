"""The fleet of each base (docs/model.md section 5): its one delivery drone type with its reach
margins (km), the reconnaissance drone, spares and tethered drones, and base-to-base medicine
transfers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from dronego.errors import InputDataError
from dronego.fleet.loads import split_margin
from dronego.fleet.ranges import max_flight_distance_km, one_way_km, reach_radius_km
from dronego.fleet.tables import SIZE, Fleet


def plan_margins(
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> pd.DataFrame:
    """Reach margin (km; reach radius of the plan minus the distance) of every feasible
    (destination, drone) plan for ``destinations`` at ``distances_km`` from a base.

    ``plans`` is either the cargo-bay plans (results/fleet/drone_plans.csv: one sortie per
    day's demand, radius from D_km under ``range_model``) or a reach table with a
    ``radius_km`` column per (destination, drone, sorties) (:func:`dronego.fleet.loads.
    reach_options`, already under its range model), whose margin is that of the split flown
    (:func:`dronego.fleet.loads.split_margin`: the fewest sorties that reach).

    Rows: ``destinations`` in their order; columns: drone types with at least one feasible
    plan among them; NaN where the drone has no feasible plan for the destination.
    """
    return _split_table(destinations, distances_km, plans, range_model)[0]


def split_sorties(
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> pd.DataFrame:
    """The number of sorties of the split flown (0: none reaches) of every (destination,
    drone) of :func:`plan_margins` (same rows and columns)."""
    return _split_table(destinations, distances_km, plans, range_model)[1]


def _split_table(
    destinations: Sequence[str],
    distances_km: Mapping[str, float],
    plans: pd.DataFrame,
    range_model: str,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`plan_margins` and :func:`split_sorties` together."""
    ids = list(destinations)
    if "radius_km" in plans.columns:
        options = plans[plans["destination"].isin(ids)]
    else:
        feasible = plans[plans["feasible"].astype(bool) & plans["destination"].isin(ids)]
        options = pd.DataFrame(
            {
                "destination": feasible["destination"],
                "drone": feasible["drone"].astype(str),
                "sorties": 1,
                "radius_km": reach_radius_km(feasible["D_km"], range_model),
            }
        )
    index = pd.Index(ids, name="destination")
    if options.empty:
        empty = pd.DataFrame(index=index, dtype=float)
        return empty, empty
    drones = sorted(options["drone"].astype(str).unique())
    margins = pd.DataFrame(np.nan, index=index, columns=drones)
    sorties = pd.DataFrame(0, index=index, columns=drones)
    for (dest, drone), group in options.groupby(["destination", "drone"]):
        radii = np.full(int(group["sorties"].max()), np.nan)
        radii[group["sorties"].to_numpy(int) - 1] = group["radius_km"].to_numpy(float)
        margin, n = split_margin(radii, np.asarray([float(distances_km[dest])]))
        margins.at[dest, str(drone)] = float(margin[0])
        sorties.at[dest, str(drone)] = int(n[0])
    margins = margins.rename_axis(columns="drone")
    return margins, sorties.rename_axis(columns="drone")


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
    (docs/model.md section 5); a base carries one delivery type, which judges its reach.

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
    """Drones per base (docs/model.md section 5): its delivery drone, the reconnaissance drone,
    counts multiplied by ``spares_factor``, and ``tethered_per_base`` tethered drones.

    The delivery drone is the one the bases stage chose (``bases["delivery_drone"]``,
    decided by :func:`delivery_choice`); without that column it is decided here by the
    same function. Returns rows base, drone, role, count, flying (the drones of the row
    that fly: one per role, the other ``spares_factor - 1`` of each are spares; every
    tethered drone), worst_margin_km (km, under ``range_model``), reaches_all, shortfall_km
    (km the worst destination falls short, 0 when reached), tight (reached with a worst
    margin below ``tight_margin_km``), unreached (destinations missed, ``"CMC:4.34"`` or
    ``"T1:no plan"``), length_in, width_in, height_in; the reach columns are empty on the
    other roles' rows.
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
            row["flying"] = len(role)  # one flies per role, the others are spares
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
                    "flying": tethered_per_base,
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
    from dronego.fleet.packing import pack_bin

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


def add_reconnaissance(
    table: pd.DataFrame, base: int, extra: int, fleet: Fleet, spares_factor: int
) -> pd.DataFrame:
    """A :func:`select_fleet` table with ``extra`` more flying reconnaissance drones at
    ``base`` (docs/model.md section 14): a row of the reconnaissance drone, role
    ``reconnaissance``, ``extra`` flying and ``extra * spares_factor`` shipped (spares kept),
    after the base's rows. ``extra`` 0 returns the table as it is."""
    if extra < 0:
        raise ValueError(f"extra reconnaissance drones {extra} is not >= 0")
    if extra == 0:
        return table
    drone = reconnaissance_drone(fleet)
    row = {column: np.nan for column in table.columns}
    row.update(
        {
            "base": base,
            "drone": drone,
            "role": "reconnaissance",
            "count": int(extra) * int(spares_factor),
            "flying": int(extra),
            "reaches_all": None,
            "tight": None,
            "unreached": "",
            **{c: float(fleet.drones.loc[drone, c]) for c in SIZE if c in table.columns},
        }
    )
    position = int(np.flatnonzero(table["base"].to_numpy() == base).max()) + 1
    top, bottom = table.iloc[:position], table.iloc[position:]
    return pd.concat([top, pd.DataFrame([row]), bottom], ignore_index=True)
