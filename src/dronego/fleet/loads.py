"""Loads split to reach (docs/model.md section 13): a destination's day of demand split into
sorties that each fit the drone's cargo bay (the exact packing of section 4) and its payload,
and the reach of each split at the flown speed.

A lighter load reaches farther (D(l) falls with l), so for each number of sorties n the best
split is the one whose heaviest sortie is lightest. A drone type reaches a destination at path
length P when some split's heaviest sortie reaches P; the split flown is the one with the
fewest sorties that does, and its margin is its reach minus P (km).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from functools import cache

import numpy as np
import pandas as pd

from dronego.errors import InputDataError
from dronego.fleet.cargo import plan_boxes
from dronego.fleet.packing import pack_bin
from dronego.fleet.ranges import reach_radius_km, round_trip_km
from dronego.fleet.tables import SIZE, Fleet

#: Columns of results/fleet/load_splits.csv (:func:`load_splits`).
SPLIT_COLUMNS = (
    "destination",
    "drone",
    "sorties",
    "feasible",
    "max_load_lb",
    "loads_lb",
    "packages",
)


def packages_text(counts: Mapping[str, int], names: Sequence[str]) -> str:
    """``"MED1:2,MED3:1"``: a sortie's packages in the order of ``names``, zero counts out."""
    return ",".join(f"{n}:{int(counts[n])}" for n in names if int(counts.get(n, 0)) > 0)


def parse_packages(text: str) -> dict[str, int]:
    """The counts of a :func:`packages_text` string (empty: none)."""
    out: dict[str, int] = {}
    for part in str(text).split(","):
        if part.strip():
            name, count = part.split(":")
            out[name.strip()] = int(count)
    return out


def best_splits(
    demand: Sequence[int],
    weights: Sequence[float],
    fits,
    max_sorties: int | None = None,
) -> dict[int, tuple[float, list[tuple[int, ...]]]]:
    """For each number of sorties n (1 up to the number of packages, or ``max_sorties``) the
    split of ``demand`` (a count per package type) into n non-empty sorties that ``fits``
    (a callable on a tuple of counts) whose heaviest sortie (``weights`` in lb per type) is
    lightest: n -> (that weight in lb, the sorties' counts). Exact dynamic programme over the
    sub-multisets of the demand; n without such a split is left out."""
    demand = tuple(int(d) for d in demand)
    total = sum(demand)
    top = total if max_sorties is None else min(total, int(max_sorties))
    subsets = [s for s in itertools.product(*(range(d + 1) for d in demand)) if sum(s) > 0]
    fitting = [s for s in subsets if fits(s)]

    def weight(s: tuple[int, ...]) -> float:
        return float(sum(c * w for c, w in zip(s, weights, strict=True)))

    @cache
    def best(n: int, rest: tuple[int, ...]) -> tuple[float, tuple[tuple[int, ...], ...]] | None:
        if sum(rest) == 0:
            return (0.0, ()) if n == 0 else None
        if n == 0:
            return None
        found = None
        for part in fitting:
            if any(p > r for p, r in zip(part, rest, strict=True)):
                continue
            left = tuple(r - p for p, r in zip(part, rest, strict=True))
            sub = best(n - 1, left)
            if sub is None:
                continue
            heaviest = max(weight(part), sub[0])
            if found is None or heaviest < found[0] - 1e-12:
                found = (heaviest, (part, *sub[1]))
        return found

    out = {}
    for n in range(1, top + 1):
        result = best(n, demand)
        if result is not None:
            out[n] = (result[0], sorted(result[1], key=weight, reverse=True))
    return out


def load_splits(
    destinations: pd.DataFrame, fleet: Fleet, split: bool = True, node_limit: int | None = None
) -> pd.DataFrame:
    """Every (destination, drone able to carry medical packages, number of sorties) with the
    best split (:func:`best_splits`): columns :data:`SPLIT_COLUMNS` (``loads_lb``: each
    sortie's load, ``"6;6"``; ``packages``: each sortie's packages, ``"MED1:1,MED2:1|..."``).
    With ``split`` False only one sortie per day's demand (the paper's reading). A number of
    sorties with no split that fits has ``feasible`` False."""
    names = list(fleet.packages.index)
    weights = [float(fleet.packages.loc[n, "weight_lb"]) for n in names]
    rows = []
    for _, dest in destinations.iterrows():
        demand = [int(dest[n]) for n in names]
        for drone, d in fleet.drones[fleet.drones["medical"]].iterrows():
            bay = tuple(int(v) for v in fleet.bays.loc[d["bay"], list(SIZE)])
            payload = float(d["payload_lb"])

            def fits(counts, bay=bay, payload=payload) -> bool:
                load = sum(c * w for c, w in zip(counts, weights, strict=True))
                if load > payload + 1e-9:
                    return False
                boxes = plan_boxes(dict(zip(names, counts, strict=True)), fleet.packages)
                kwargs = {} if node_limit is None else {"node_limit": node_limit}
                return bool(pack_bin(bay, boxes, **kwargs).feasible)

            found = best_splits(demand, weights, fits, None if split else 1)
            for n in range(1, (sum(demand) if split else 1) + 1):
                row = {"destination": dest["id"], "drone": drone, "sorties": n}
                if n in found:
                    heaviest, parts = found[n]
                    loads = [sum(c * w for c, w in zip(p, weights, strict=True)) for p in parts]
                    row.update(
                        feasible=True,
                        max_load_lb=heaviest,
                        loads_lb=";".join(f"{v:g}" for v in loads),
                        packages="|".join(
                            packages_text(dict(zip(names, p, strict=True)), names) for p in parts
                        ),
                    )
                else:
                    row.update(feasible=False, max_load_lb=np.nan, loads_lb="", packages="")
                rows.append(row)
    return pd.DataFrame(rows, columns=list(SPLIT_COLUMNS))


def range_speeds_kmh(fleet: Fleet, max_speed_ms: float | None) -> pd.Series:
    """The speed (km/h) each drone's ranges are flown at: its own, at most ``max_speed_ms``
    (m/s; None: the catalogue speed, the paper's reading)."""
    speed = fleet.drones["speed_kmh"].astype(float)
    if max_speed_ms is None:
        return speed
    return np.minimum(speed, float(max_speed_ms) * 3.6)


def reach_options(
    splits: pd.DataFrame,
    fleet: Fleet,
    k: float,
    speeds_kmh: Mapping[str, float],
    range_model: str,
    reserve_share: float = 0.0,
) -> pd.DataFrame:
    """The reach of every feasible split: columns destination, drone, sorties, max_load_lb,
    D_km (round trip of the heaviest sortie at the drone's speed in ``speeds_kmh``, km) and
    radius_km (the farthest path it flies to under ``range_model``, with ``reserve_share`` of
    the battery left: the reach radius of D times 1 - reserve)."""
    ok = splits[splits["feasible"].astype(bool)].copy()
    drones = fleet.drones.loc[ok["drone"].astype(str)]
    ok["D_km"] = round_trip_km(
        ok["max_load_lb"].to_numpy(float),
        drones["payload_lb"].to_numpy(float),
        ok["drone"].astype(str).map(speeds_kmh).to_numpy(float),
        drones["flight_time_min"].to_numpy(float),
        k,
    )
    ok["radius_km"] = reach_radius_km(ok["D_km"], range_model) * (1.0 - float(reserve_share))
    columns = ["destination", "drone", "sorties", "max_load_lb", "D_km", "radius_km"]
    return ok[columns].sort_values(["destination", "drone", "sorties"]).reset_index(drop=True)


def split_margin(radii_km: np.ndarray, path_km: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The margin (km) and number of sorties of the split flown at each path length
    ``path_km``: ``radii_km[n - 1]`` is the reach of the best n-sortie split (NaN: none); the
    fewest sorties whose reach covers the path, margin reach - path; where none does, the
    farthest reach minus the path (negative: the shortfall) and 0 sorties."""
    radii = np.asarray(radii_km, float)
    path = np.asarray(path_km, float)
    margin = np.full(path.shape, np.nanmax(radii) if np.isfinite(radii).any() else np.nan)
    margin = margin - path
    sorties = np.zeros(path.shape, np.int64)
    for n in range(len(radii), 0, -1):
        if not np.isfinite(radii[n - 1]):
            continue
        covers = radii[n - 1] >= path
        margin = np.where(covers, radii[n - 1] - path, margin)
        sorties = np.where(covers, n, sorties)
    return margin, sorties


def check_carriable(splits: pd.DataFrame, fleet: Fleet, source: str) -> None:
    """Raise :class:`InputDataError` for a destination whose day of demand no drone can carry
    in any split (``splits``: :func:`load_splits` with splitting), naming it, the ``source``
    file and each package that no drone's payload and bay take alone."""
    carried = set(splits.loc[splits["feasible"].astype(bool), "destination"])
    for dest in [d for d in splits["destination"].unique() if d not in carried]:
        medical = fleet.drones[fleet.drones["medical"]]
        lone = []
        for name, p in fleet.packages.iterrows():
            boxes = plan_boxes({name: 1}, fleet.packages)
            if not any(
                float(p["weight_lb"]) <= float(d["payload_lb"])
                and pack_bin(
                    tuple(int(v) for v in fleet.bays.loc[d["bay"], list(SIZE)]), boxes
                ).feasible
                for _, d in medical.iterrows()
            ):
                lone.append(f"{name} ({float(p['weight_lb']):g} lb)")
        raise InputDataError(
            f"{source}: no drone can carry the day of demand of {dest}, even split into one "
            "sortie per package: "
            + (
                ", ".join(lone) + " fit(s) no drone's payload and cargo bay"
                if lone
                else "its packages fit no drone's payload and cargo bay"
            )
        )
