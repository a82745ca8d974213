"""A base's delivery sorties of one day (docs/model.md section 13): each destination's day of
demand split into the fewest sorties whose loads its delivery drone flies to it as flown, each
with its airborne hours and range margin; and the destinations no split reaches."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from dronego.delivery.schedule import DeliverySortie
from dronego.fleet.loads import parse_packages, split_margin
from dronego.fleet.ranges import reach_radius_km, round_trip_km
from dronego.fleet.tables import Fleet


@dataclass(frozen=True)
class Path:
    """A base-to-destination path as flown: ``out_km`` and ``back_km`` (3-D km of the out and
    back flight tracks) and ``reach_km``, the distance the range check compares with the
    reach (the out path's 3-D length, or the geodesic under ``delivery.path: straight``)."""

    out_km: float
    back_km: float
    reach_km: float


@dataclass(frozen=True)
class Shortfall:
    """A destination that no load split brings within range of its base as flown:
    ``path_km`` against the farthest reach ``range_km`` of any split (km)."""

    base: int
    destination: str
    drone: str
    path_km: float
    range_km: float

    @property
    def shortfall_km(self) -> float:
        """How far (km) the path is beyond the reach."""
        return self.path_km - self.range_km


def sortie_radius_km(
    load_lb: float, drone: pd.Series, speed_kmh: float, k: float, range_model: str, reserve: float
) -> float:
    """The reach radius (km) of one sortie of ``load_lb`` by ``drone`` (a row of the drone
    table) at ``speed_kmh`` under ``range_model`` with ``reserve`` of the battery left."""
    d_km = round_trip_km(load_lb, drone["payload_lb"], speed_kmh, drone["flight_time_min"], k)
    return float(reach_radius_km(d_km, range_model)) * (1.0 - reserve)


def destination_sorties(
    base: int,
    destination: str,
    drone: str,
    path: Path,
    splits: pd.DataFrame,
    reach: pd.DataFrame,
    fleet: Fleet,
    *,
    k: float,
    range_speed_kmh: float,
    plan_speed_kmh: float,
    range_model: str,
    reserve: float,
) -> list[DeliverySortie] | Shortfall:
    """The sorties that carry ``destination``'s day of demand from ``base`` with ``drone``:
    the split with the fewest sorties whose heaviest load reaches ``path.reach_km``
    (``reach``: :func:`dronego.fleet.loads.reach_options` of the ranges' model and speed;
    ``splits``: results/fleet/load_splits.csv), each sortie's margin its own reach at its
    load minus the path (km), its hours at ``plan_speed_kmh``; a :class:`Shortfall` when no
    split reaches."""
    mine = reach[(reach["destination"] == destination) & (reach["drone"] == drone)]
    if mine.empty:
        return Shortfall(base, destination, drone, path.reach_km, float("nan"))
    radii = np.full(int(mine["sorties"].max()), np.nan)
    radii[mine["sorties"].to_numpy(int) - 1] = mine["radius_km"].to_numpy(float)
    _, n = split_margin(radii, np.asarray([path.reach_km]))
    if int(n[0]) == 0:
        return Shortfall(base, destination, drone, path.reach_km, float(np.nanmax(radii)))
    row = splits[
        (splits["destination"] == destination)
        & (splits["drone"] == drone)
        & (splits["sorties"] == int(n[0]))
    ].iloc[0]
    spec = fleet.drones.loc[drone]
    weights = fleet.packages["weight_lb"].astype(float)
    out = []
    for part in str(row["packages"]).split("|"):
        counts = parse_packages(part)
        load = float(sum(weights[p] * c for p, c in counts.items()))
        radius = sortie_radius_km(load, spec, range_speed_kmh, k, range_model, reserve)
        out.append(
            DeliverySortie(
                base=base,
                destination=destination,
                packages=counts,
                load_lb=load,
                out_h=path.out_km / plan_speed_kmh,
                back_h=path.back_km / plan_speed_kmh,
                path_km=path.out_km,
                back_km=path.back_km,
                margin_km=radius - path.reach_km,
            )
        )
    return out


def base_sorties(
    base: int,
    assignment: pd.DataFrame,
    paths: Mapping[str, Path],
    splits: pd.DataFrame,
    reach: pd.DataFrame,
    fleet: Fleet,
    **flight,
) -> tuple[list[DeliverySortie], list[Shortfall]]:
    """The day's sorties of ``base`` to each of its destinations (``assignment``: its rows of
    results/bases/base_destinations.csv, with the delivery drone), in the order of the
    assignment, and the destinations no split reaches; ``flight``: the keyword arguments of
    :func:`destination_sorties` after ``fleet``."""
    sorties: list[DeliverySortie] = []
    short: list[Shortfall] = []
    for r in assignment.itertuples():
        got = destination_sorties(
            base, r.destination, str(r.delivery_drone), paths[r.destination], splits, reach,
            fleet, **flight,
        )  # fmt: skip
        if isinstance(got, Shortfall):
            short.append(got)
        else:
            sorties.extend(got)
    return sorties, short
