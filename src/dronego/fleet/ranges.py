"""Flight range under load (docs/model.md section 3): D(l), MFD, reach radii and one-way
ranges, in kilometres."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from dronego.fleet.tables import RANGE_MODELS, Fleet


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


def compute_ranges(
    destinations: pd.DataFrame,
    fleet: Fleet,
    k: float,
    speeds_kmh: Mapping[str, float] | None = None,
) -> pd.DataFrame:
    """D(l) of every (destination, drone able to carry medical packages) for the destination's
    daily load, with MFD, reach radii under both models and the one-way transfer range.

    Ranges are flown at ``speeds_kmh[drone]`` (km/h; docs/model.md section 13: the plans'
    ground speed) or, when None, at the drone table's speed; ``speed_kmh`` records it, and
    ``D_catalogue_km`` is D(l) at the drone table's speed (the paper's reading). MFD is
    always at the drone table's speed (the reconnaissance routes' budget).
    Rows whose load exceeds the drone's payload have ``within_payload`` False and NaN ranges.
    """
    loads = destination_loads(destinations, fleet.packages)
    carriers = fleet.drones[fleet.drones["medical"]]
    rows = []
    for dest, load in loads.items():
        for drone, d in carriers.iterrows():
            ok = bool(load <= d["payload_lb"])
            speed = float(d["speed_kmh"] if speeds_kmh is None else speeds_kmh[drone])
            dist, catalogue = (
                (
                    float(round_trip_km(load, d["payload_lb"], speed, d["flight_time_min"], k)),
                    float(
                        round_trip_km(
                            load, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], k
                        )
                    ),
                )
                if ok
                else (np.nan, np.nan)
            )
            rows.append(
                {
                    "destination": dest,
                    "drone": drone,
                    "load_lb": float(load),
                    "payload_lb": float(d["payload_lb"]),
                    "within_payload": ok,
                    "speed_kmh": speed,
                    "D_km": dist,
                    "D_catalogue_km": catalogue,
                    "MFD_km": float(max_flight_distance_km(d["speed_kmh"], d["flight_time_min"])),
                    "reach_round_trip_km": float(reach_radius_km(dist, "round_trip")),
                    "reach_paper_km": float(reach_radius_km(dist, "paper")),
                    "one_way_km": float(
                        one_way_km(load, d["payload_lb"], speed, d["flight_time_min"], k)
                    )
                    if ok
                    else np.nan,
                }
            )
    return pd.DataFrame(rows)
