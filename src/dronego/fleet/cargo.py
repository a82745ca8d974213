"""Cargo-bay plans: for every (destination, drone) the weight check and the exact bay packing.

docs/model.md section 4: a destination's package plan is its whole daily demand,
carried in one flight. It is feasible for a drone iff its weight (lb) is within
the drone's payload and the boxes fit orthogonally into the drone's cargo bay.
Each plan's ``outcome`` is one of :data:`OUTCOMES`; a packing search stopped at its
node limit is ``"search limit"``: undecided, not feasible for planning, but listed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from dronego.fleet.packing import DOES_NOT_FIT, NODE_LIMIT, PLACED, SEARCH_LIMIT, pack_bin
from dronego.fleet.tables import SIZE, Fleet

TOO_HEAVY = "too heavy"
#: Outcomes of a plan in drone_plans.csv (column ``outcome``).
OUTCOMES = (PLACED, TOO_HEAVY, DOES_NOT_FIT, SEARCH_LIMIT)


def plan_boxes(demand: dict[str, int], packages: pd.DataFrame) -> list[tuple[str, tuple[int, ...]]]:
    """The boxes (name, edges in inches) of a package plan ``{package: count}``."""
    boxes = []
    for name, count in demand.items():
        dims = tuple(int(v) for v in packages.loc[name, list(SIZE)])
        boxes.extend([(name, dims)] * int(count))
    return boxes


def cargo_bay_plans(
    destinations: pd.DataFrame,
    fleet: Fleet,
    ranges: pd.DataFrame,
    node_limit: int = NODE_LIMIT,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Decide every (destination, drone able to carry medical packages) plan.

    ``ranges`` is :func:`dronego.fleet.ranges.compute_ranges` output (for D_km); ``node_limit``
    bounds each bay-packing search (:func:`dronego.fleet.packing.pack_bin`).
    Returns the plan table (destination, drone, bay, package counts, weight_lb,
    payload_lb, D_km, feasible, outcome (one of :data:`OUTCOMES`), reason, rank: 1 =
    longest D among the destination's feasible plans) and the placements
    ``{destination: {drone: {...}}}``.
    """
    names = list(fleet.packages.index)
    d_km = ranges.set_index(["destination", "drone"])["D_km"]
    rows, placements = [], {}
    for _, dest in destinations.iterrows():
        demand = {n: int(dest[n]) for n in names}
        weight = float(sum(demand[n] * fleet.packages.loc[n, "weight_lb"] for n in names))
        boxes = plan_boxes(demand, fleet.packages)
        for drone, d in fleet.drones[fleet.drones["medical"]].iterrows():
            bay = d["bay"]
            bay_dims = tuple(int(v) for v in fleet.bays.loc[bay, list(SIZE)])
            row = {
                "destination": dest["id"],
                "drone": drone,
                "bay": bay,
                **demand,
                "weight_lb": weight,
                "payload_lb": float(d["payload_lb"]),
                "D_km": float(d_km.get((dest["id"], drone), np.nan)),
            }
            if weight > d["payload_lb"]:
                row.update(
                    feasible=False,
                    outcome=TOO_HEAVY,
                    reason=f"too heavy: {weight:g} lb > payload {d['payload_lb']:g} lb",
                    D_km=np.nan,
                )
            else:
                result = pack_bin(bay_dims, boxes, node_limit=node_limit)
                row.update(feasible=result.feasible, outcome=result.outcome, reason=result.reason)
                if result.feasible:
                    placements.setdefault(dest["id"], {})[drone] = {
                        "bay": bay,
                        "bay_in": list(bay_dims),
                        "boxes": [p.as_dict() for p in result.placements],
                    }
                else:
                    row["D_km"] = np.nan
            rows.append(row)
    table = pd.DataFrame(rows)
    table["rank"] = (
        table[table["feasible"]]
        .groupby("destination")["D_km"]
        .rank(ascending=False, method="first")
    )
    table["rank"] = table["rank"].astype("Int64")
    return table, placements


def unserved_destinations(plans: pd.DataFrame) -> list[str]:
    """Destinations that no drone can serve (no feasible plan)."""
    served = set(plans.loc[plans["feasible"], "destination"])
    return [d for d in plans["destination"].unique() if d not in served]


def undecided_plans(plans: pd.DataFrame) -> pd.DataFrame:
    """The plans whose bay packing stopped at the search limit (outcome ``"search limit"``):
    undecided, counted as not feasible."""
    return plans[plans["outcome"] == SEARCH_LIMIT]
