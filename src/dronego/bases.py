"""Base placement: weighted k-means over road points and destinations (MODEL.md section 5).

Distances between bases and destinations are geodesic (WGS 84 ellipsoid), in km.
A destination is reached from a base by a drone type when the distance is within
that type's reach radius for the destination's plan (see
:func:`dronego.fleet.reach_radius_km`); a base's destinations must all be reached
by one delivery drone type, because each base carries one delivery type.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from pyproj import Geod, Transformer
from sklearn.cluster import KMeans

from dronego.errors import ConfigError, InputDataError
from dronego.field import Field
from dronego.fleet import reach_radius_km

log = logging.getLogger(__name__)
GEOD = Geod(ellps="WGS84")


def road_cells(field: Field) -> pd.DataFrame:
    """Every road cell on land: row, col, x, y (m, grid CRS), lon, lat (degrees), importance."""
    rows, cols = np.nonzero((field.importance > 0) & (field.land == 1))
    if rows.size == 0:
        raise InputDataError("the field has no road cell on land: nowhere to place a base")
    t = field.grid.transform
    xs = t.c + (cols + 0.5) * t.a
    ys = t.f + (rows + 0.5) * t.e
    to_lonlat = Transformer.from_crs(field.grid.crs, "EPSG:4326", always_xy=True)
    lon, lat = to_lonlat.transform(xs, ys)
    return pd.DataFrame(
        {
            "row": rows,
            "col": cols,
            "x": xs,
            "y": ys,
            "lon": lon,
            "lat": lat,
            "importance": field.importance[rows, cols],
        }
    )


def sample_road_points(roads: pd.DataFrame, n: int, seed: int) -> pd.DataFrame:
    """``n`` road cells drawn without replacement (all of them when there are fewer)."""
    if n >= len(roads):
        return roads
    rng = np.random.default_rng(seed)
    return roads.iloc[np.sort(rng.choice(len(roads), size=n, replace=False))]


def reach_table(plans: pd.DataFrame, range_model: str) -> pd.DataFrame:
    """Reach radius (km) of each feasible (destination, drone) plan: columns destination,
    drone, D_km, radius_km."""
    feasible = plans[plans["feasible"]][["destination", "drone", "D_km"]].copy()
    feasible["radius_km"] = reach_radius_km(feasible["D_km"], range_model)
    return feasible


def geodesic_km(lon1, lat1, lon2, lat2) -> np.ndarray:
    """Geodesic distance (km) between points, broadcasting."""
    lon1, lat1, lon2, lat2 = np.broadcast_arrays(lon1, lat1, lon2, lat2)
    _, _, metres = GEOD.inv(lon1, lat1, lon2, lat2)
    return np.asarray(metres) / 1000.0


def margins_by_drone(
    lon: np.ndarray, lat: np.ndarray, destinations: pd.DataFrame, reach: pd.DataFrame
) -> dict[str, np.ndarray]:
    """Worst reach margin (km; radius - distance, minimum over ``destinations``) at each point,
    for every drone type that has a feasible plan for all of the destinations."""
    out = {}
    ids = list(destinations["id"])
    for drone, group in reach.groupby("drone"):
        radius = group.set_index("destination")["radius_km"]
        if not all(d in radius.index for d in ids):
            continue
        worst = np.full(np.shape(lon), np.inf)
        for _, d in destinations.iterrows():
            dist = geodesic_km(lon, lat, d["lon"], d["lat"])
            worst = np.minimum(worst, radius[d["id"]] - dist)
        out[drone] = worst
    return out


@dataclass
class BaseLayout:
    """Bases for one k: their cells, destinations and reach figures."""

    k: int
    bases: pd.DataFrame  # base, row, col, x, y, lon, lat, centroid_x, centroid_y
    assignment: pd.DataFrame  # destination, base, distance_km, per-model margins, ...
    rounds: int
    destination_weight: float
    unreachable: list[str] = field(default_factory=list)


def cluster(points: np.ndarray, weights: np.ndarray, k: int, seed: int, n_init: int) -> np.ndarray:
    """Weighted k-means centroids (m) of ``points`` (n x 2) with scikit-learn."""
    model = KMeans(n_clusters=k, n_init=n_init, random_state=seed)
    model.fit(points, sample_weight=weights)
    return model.cluster_centers_


def place_bases(
    *,
    k: int,
    roads: pd.DataFrame,
    road_sample: pd.DataFrame,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    range_model: str,
    destination_weight: float,
    weight_growth: float,
    max_reweights: int,
    seed: int,
    n_init: int = 10,
) -> BaseLayout:
    """Bases for ``k`` clusters (MODEL.md section 5).

    Destinations are oversampled so that together they weigh ``destination_weight``
    times all road points; k-means runs on projected coordinates; each destination
    joins its nearest centroid. While some destination is out of reach of its
    centroid for every feasible plan, the destinations' weight is multiplied by
    ``weight_growth`` (at most ``max_reweights`` times). Each base then goes to the
    road cell nearest its centroid among those from which one drone type reaches
    all the base's destinations, else to the nearest road cell, and the shortfall
    is recorded.
    """
    reach = reach_table(plans, range_model)
    best_radius = reach.groupby("destination")["radius_km"].max()
    dest_xy = destinations[["x", "y"]].to_numpy(float)
    road_xy = road_sample[["x", "y"]].to_numpy(float)
    points = np.vstack([road_xy, dest_xy])
    weight = destination_weight * len(road_xy) / len(dest_xy)
    to_lonlat = Transformer.from_crs(roads.attrs["crs"], "EPSG:4326", always_xy=True)
    rounds = 0
    while True:
        weights = np.concatenate([np.ones(len(road_xy)), np.full(len(dest_xy), weight)])
        centroids = cluster(points, weights, k, seed, n_init)
        nearest = np.argmin(((dest_xy[:, None, :] - centroids[None]) ** 2).sum(-1), axis=1)
        c_lon, c_lat = to_lonlat.transform(centroids[nearest, 0], centroids[nearest, 1])
        dist = geodesic_km(c_lon, c_lat, destinations["lon"], destinations["lat"])
        radius = destinations["id"].map(best_radius).to_numpy(float)
        short = ~(dist <= radius)  # NaN radius (no feasible plan) counts as short
        if not short.any() or rounds >= max_reweights:
            break
        rounds += 1
        weight *= weight_growth
        log.info(
            "k=%d: %s out of reach of their centroid; destination weight x%g (round %d)",
            k,
            list(destinations["id"][short]),
            weight_growth,
            rounds,
        )

    base_rows, assign_rows, unreachable = [], [], []
    for b in range(k):
        mine = destinations[nearest == b]
        d2 = (roads["x"] - centroids[b, 0]) ** 2 + (roads["y"] - centroids[b, 1]) ** 2
        margins = margins_by_drone(roads["lon"].to_numpy(), roads["lat"].to_numpy(), mine, reach)
        best = np.max(np.vstack(list(margins.values())), axis=0) if margins else None
        ok = best >= 0 if best is not None else np.zeros(len(roads), bool)
        if len(mine) == 0 or not ok.any():
            choice = int(np.argmin(d2.to_numpy()))
        else:
            choice = int(np.flatnonzero(ok)[np.argmin(d2.to_numpy()[ok])])
        cell = roads.iloc[choice]
        base_id = b + 1
        base_rows.append(
            {
                "base": base_id,
                "row": int(cell["row"]),
                "col": int(cell["col"]),
                "x": float(cell["x"]),
                "y": float(cell["y"]),
                "lon": float(cell["lon"]),
                "lat": float(cell["lat"]),
                "centroid_x": float(centroids[b, 0]),
                "centroid_y": float(centroids[b, 1]),
                "snap_km": float(np.sqrt(d2.iloc[choice])) / 1000,
            }
        )
        for _, d in mine.iterrows():
            r = float(geodesic_km(cell["lon"], cell["lat"], d["lon"], d["lat"]))
            row = {"destination": d["id"], "base": base_id, "distance_km": r}
            options = reach[reach["destination"] == d["id"]]
            for model in ("round_trip", "paper"):
                radii = reach_radius_km(options["D_km"], model)
                margin = float(np.max(radii) - r) if len(options) else np.nan
                row[f"margin_{model}_km"] = margin
                row[f"reachable_{model}"] = bool(margin >= 0) if len(options) else False
                reached_by = options["drone"][radii >= r].tolist()
                row[f"drones_{model}"] = ";".join(reached_by)
            margin = row[f"margin_{range_model}_km"]
            if not len(options):
                row["status"] = "no drone can carry its daily demand"
            elif margin < 0:
                row["status"] = f"out of reach by {-margin:.2f} km ({range_model})"
            else:
                row["status"] = "reachable"
            assign_rows.append(row)
            if not row[f"reachable_{range_model}"]:
                unreachable.append(d["id"])
    return BaseLayout(
        k, pd.DataFrame(base_rows), pd.DataFrame(assign_rows), rounds, weight, unreachable
    )


def choose_bases(
    *,
    field: Field,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    range_model: str,
    k_max: int,
    road_points: int,
    destination_weight: float,
    weight_growth: float,
    max_reweights: int,
    seed: int,
    n_init: int = 10,
) -> tuple[BaseLayout, list[BaseLayout], pd.DataFrame]:
    """Try k = 1..k_max and keep the smallest k whose bases reach every destination (under
    ``range_model``); if none does, the k_max layout (the most bases, so the fewest
    unreachable destinations), whose shortfall the assignment table records.

    ``destinations`` must carry x, y (grid CRS, m) and lon, lat. Returns the chosen
    layout, all layouts, and the sampled road points.
    """
    if k_max > len(destinations):
        raise ConfigError(
            f"config key bases.k_max: {k_max} bases for {len(destinations)} destination(s); "
            "k_max must not exceed the number of destinations"
        )
    roads = road_cells(field)
    roads.attrs["crs"] = field.grid.crs
    sample = sample_road_points(roads, road_points, seed)
    layouts = []
    for k in range(1, k_max + 1):
        layout = place_bases(
            k=k,
            roads=roads,
            road_sample=sample,
            destinations=destinations,
            plans=plans,
            range_model=range_model,
            destination_weight=destination_weight,
            weight_growth=weight_growth,
            max_reweights=max_reweights,
            seed=seed,
            n_init=n_init,
        )
        log.info(
            "k=%d: unreachable %s after %d reweighting round(s)",
            k,
            layout.unreachable,
            layout.rounds,
        )
        layouts.append(layout)
        if not layout.unreachable:
            return layout, layouts, sample
    return layouts[-1], layouts, sample


def base_distances(bases: pd.DataFrame) -> pd.DataFrame:
    """Geodesic distance (km) of every ordered pair of bases: from_base, to_base, distance_km."""
    rows = []
    for _, a in bases.iterrows():
        for _, b in bases.iterrows():
            if a["base"] != b["base"]:
                rows.append(
                    {
                        "from_base": a["base"],
                        "to_base": b["base"],
                        "distance_km": float(geodesic_km(a["lon"], a["lat"], b["lon"], b["lat"])),
                    }
                )
    return pd.DataFrame(rows, columns=["from_base", "to_base", "distance_km"])
