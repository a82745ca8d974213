"""Base placement: weighted k-means over road points and destinations (docs/model.md section 5).

Distances between bases and destinations are geodesic (WGS 84 ellipsoid), in km.
A destination is reached from a base by a drone type when the distance is within
that type's reach radius for the destination's plan (see
:func:`dronego.fleet.ranges.reach_radius_km`). Each base carries one delivery drone type,
chosen by :func:`dronego.fleet.selection.delivery_choice` (the same function the fleet stage
uses), and reach is always judged with that type: the k search, each destination's
status, margin and shortfall, never "any drone".
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from pyproj import Geod, Transformer

from dronego.data.field import Field
from dronego.errors import ConfigError, InputDataError
from dronego.export.settings import MissionSettings
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.ranges import reach_radius_km
from dronego.fleet.selection import delivery_choice, drone_margins, split_sorties
from dronego.fleet.tables import RANGE_MODELS
from dronego.routes.flown import FlownPaths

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
    """Reach radius (km) of each feasible (destination, drone) plan of the cargo-bay plans
    (one sortie per day's demand): columns destination, drone, sorties (1), D_km, radius_km.
    A reach table of :func:`dronego.fleet.loads.reach_options` (with ``radius_km``) is
    returned as it is."""
    if "radius_km" in plans.columns:
        return plans
    feasible = plans[plans["feasible"]][["destination", "drone", "D_km"]].copy()
    feasible.insert(2, "sorties", 1)
    feasible["radius_km"] = reach_radius_km(feasible["D_km"], range_model)
    return feasible


def geodesic_distances(roads: pd.DataFrame, destinations: pd.DataFrame) -> dict[str, np.ndarray]:
    """Geodesic distance (km) from every road cell to each destination: id -> array in the
    order of ``roads`` (the straight line, the paper's reading)."""
    lon, lat = roads["lon"].to_numpy(), roads["lat"].to_numpy()
    return {d["id"]: geodesic_km(lon, lat, d["lon"], d["lat"]) for _, d in destinations.iterrows()}


def geodesic_km(lon1, lat1, lon2, lat2) -> np.ndarray:
    """Geodesic distance (km) between points, broadcasting."""
    lon1, lat1, lon2, lat2 = np.broadcast_arrays(lon1, lat1, lon2, lat2)
    _, _, metres = GEOD.inv(lon1, lat1, lon2, lat2)
    return np.asarray(metres) / 1000.0


def margins_by_drone(
    distances_km: dict[str, np.ndarray], destinations: pd.DataFrame, reach: pd.DataFrame
) -> dict[str, np.ndarray]:
    """Worst reach margin (km; the farthest reach of any split minus the distance, minimum
    over ``destinations``) at each point whose distance to each destination (km) is
    ``distances_km[id]``, for every drone type that has a feasible plan for all of the
    destinations: where it is >= 0 the drone reaches them all."""
    out = {}
    ids = list(destinations["id"])
    points = len(next(iter(distances_km.values()))) if distances_km else 0
    for drone, group in reach.groupby("drone"):
        radius = group.groupby("destination")["radius_km"].max()
        if not all(d in radius.index for d in ids):
            continue
        worst = np.full(points, np.inf)
        for d in ids:
            worst = np.minimum(worst, radius[d] - np.asarray(distances_km[d], float))
        out[drone] = worst
    return out


@dataclass
class BaseLayout:
    """Bases for one k: their cells, delivery drones, destinations and reach figures."""

    k: int
    bases: pd.DataFrame  # base, row, col, x, y, lon, lat, centroid_x, centroid_y, snap_km,
    #                      delivery_drone, worst_margin_km
    assignment: pd.DataFrame  # destination, base, distance_km, delivery_drone, per-model
    #                           margins, shortfall_km, tight, status, ...
    rounds: int
    destination_weight: float
    range_model: str = "round_trip"
    unreachable: list[str] = field(default_factory=list)

    @property
    def shortfalls_km(self) -> dict[str, float]:
        """Unreachable destinations: km their base's delivery drone falls short (NaN when it
        has no plan for the destination)."""
        rows = self.assignment.set_index("destination")["shortfall_km"]
        return {d: float(rows[d]) for d in self.unreachable}

    @property
    def total_shortfall_km(self) -> float:
        """Sum of the finite shortfalls (km) of the unreachable destinations."""
        return float(sum(s for s in self.shortfalls_km.values() if np.isfinite(s)))


def cluster(points: np.ndarray, weights: np.ndarray, k: int, seed: int, n_init: int) -> np.ndarray:
    """Weighted k-means centroids (m) of ``points`` (n x 2) with scikit-learn."""
    from sklearn.cluster import KMeans  # here: scikit-learn takes seconds to import

    model = KMeans(n_clusters=k, n_init=n_init, random_state=seed)
    model.fit(points, sample_weight=weights)
    return model.cluster_centers_


def short_of_centroids(
    destinations: pd.DataFrame,
    nearest: np.ndarray,
    lon: np.ndarray,
    lat: np.ndarray,
    reach: pd.DataFrame,
) -> np.ndarray:
    """Which destinations (bool per row) are out of reach of their cluster's centroid
    (``lon``, ``lat`` per cluster, degrees) for every feasible drone plan (``reach``:
    :func:`reach_table`): docs/model.md section 5's trigger for reweighting the destinations.
    It only pulls the centroids towards the destinations; the base's one delivery drone
    judges reach at the placed base. A destination no drone can carry is not counted:
    moving the centroid cannot help it."""
    best_radius = reach.groupby("destination")["radius_km"].max()
    radius = destinations["id"].map(best_radius).to_numpy(float)
    dist = geodesic_km(lon[nearest], lat[nearest], destinations["lon"], destinations["lat"])
    return np.isfinite(radius) & ~(dist <= radius)


def destination_status(
    margin_km: float, drone: str | None, any_plan: bool, range_model: str, tight_margin_km: float
) -> str:
    """Status text of a destination whose base's delivery ``drone`` has reach margin
    ``margin_km`` (km; NaN: no plan of that drone) under ``range_model``."""
    if not any_plan:
        return "no drone can carry its daily demand"
    if drone is None or not np.isfinite(margin_km):
        return f"no plan of drone {drone} for it"
    if margin_km < 0:
        return f"out of reach by {-margin_km:.2f} km with drone {drone} ({range_model})"
    if margin_km < tight_margin_km:
        return f"reachable (tight: {margin_km:.2f} km margin)"
    return "reachable"


def place_bases(
    *,
    k: int,
    roads: pd.DataFrame,
    road_sample: pd.DataFrame,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    settings: BaseSettings,
    reach: dict[str, pd.DataFrame] | None = None,
    distances_km: dict[str, np.ndarray] | None = None,
    exact_km: Callable[[str, pd.Series], float] | None = None,
) -> BaseLayout:
    """Bases for ``k`` clusters (docs/model.md section 5) under ``settings``.

    ``reach``: range model -> reach table of the load splits
    (:func:`dronego.fleet.loads.reach_options`; None: the cargo-bay ``plans``, one sortie per
    day's demand); ``distances_km``: destination id -> distance (km) from every road cell of
    ``roads`` (the path as flown, :mod:`dronego.routes.flown`; None: the geodesic);
    ``exact_km(destination id, road cell)``: the distance at the chosen cell, when
    ``distances_km`` holds only a lower bound there (None: ``distances_km``'s).

    Destinations are oversampled so that together they weigh
    ``settings.destination_weight`` times all road points; k-means runs on projected
    coordinates; each destination joins its nearest centroid. While some destination is out
    of reach of its centroid for every feasible plan (:func:`short_of_centroids`), the
    destinations' weight is multiplied by ``settings.weight_growth`` (at most
    ``settings.max_reweights`` times). Each base then goes to the road cell nearest its
    centroid among those from which one drone type reaches all the base's destinations,
    else to the nearest road cell. The base's
    delivery drone is chosen at that cell by :func:`dronego.fleet.selection.delivery_choice`, and
    it alone judges each destination's reach, margin (km, both range models), shortfall
    and status under ``settings.range_model``; a margin below ``settings.tight_margin_km``
    (km) is flagged tight.
    """
    tables = {model: reach_table(reach[model] if reach else plans, model) for model in RANGE_MODELS}
    reach = tables[settings.range_model]
    if distances_km is None:
        distances_km = geodesic_distances(roads, destinations)
    planned = set(reach["destination"])
    dest_xy = destinations[["x", "y"]].to_numpy(float)
    road_xy = road_sample[["x", "y"]].to_numpy(float)
    points = np.vstack([road_xy, dest_xy])
    weight = settings.destination_weight * len(road_xy) / len(dest_xy)
    to_lonlat = Transformer.from_crs(roads.attrs["crs"], "EPSG:4326", always_xy=True)
    rounds = 0
    while True:
        weights = np.concatenate([np.ones(len(road_xy)), np.full(len(dest_xy), weight)])
        centroids = cluster(points, weights, k, settings.seed, settings.n_init)
        nearest = np.argmin(((dest_xy[:, None, :] - centroids[None]) ** 2).sum(-1), axis=1)
        c_lon, c_lat = to_lonlat.transform(centroids[:, 0], centroids[:, 1])
        short = short_of_centroids(
            destinations, nearest, np.asarray(c_lon), np.asarray(c_lat), reach
        )
        if not short.any() or rounds >= settings.max_reweights:
            break
        rounds += 1
        weight *= settings.weight_growth
        log.info(
            "k=%d: %s out of reach of their centroid for every feasible plan; "
            "destination weight x%g (round %d)",
            k,
            list(destinations["id"][short]),
            settings.weight_growth,
            rounds,
        )

    base_rows, assign_rows, unreachable = [], [], []
    for b in range(k):
        mine = destinations[nearest == b]
        ids = list(mine["id"])
        d2 = (roads["x"] - centroids[b, 0]) ** 2 + (roads["y"] - centroids[b, 1]) ** 2
        servable = mine[mine["id"].isin(planned)]  # an unservable destination cannot decide
        margins = margins_by_drone(distances_km, servable, reach)
        best = np.max(np.vstack(list(margins.values())), axis=0) if margins else None
        ok = best >= 0 if best is not None else np.zeros(len(roads), bool)
        if len(servable) == 0 or not ok.any():
            choice = int(np.argmin(d2.to_numpy()))
        else:
            choice = int(np.flatnonzero(ok)[np.argmin(d2.to_numpy()[ok])])
        cell = roads.iloc[choice]
        base_id = b + 1
        dist = {
            d: float(distances_km[d][choice] if exact_km is None else exact_km(d, cell))
            for d in ids
        }
        straight = dict(
            zip(ids, geodesic_km(cell["lon"], cell["lat"], mine["lon"], mine["lat"]), strict=True)
        )
        delivery = delivery_choice(ids, dist, reach, settings.range_model)
        by_model = {
            model: delivery
            if model == settings.range_model
            else drone_margins(delivery.drone, ids, dist, tables[model], model)
            for model in RANGE_MODELS
        }
        flown = split_sorties(ids, dist, reach, settings.range_model)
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
                "delivery_drone": delivery.drone or "",
                "worst_margin_km": delivery.worst_margin_km,
            }
        )
        for d in ids:
            r = float(dist[d])
            row: dict = {
                "destination": d,
                "base": base_id,
                "distance_km": r,
                "straight_km": float(straight[d]),
                "delivery_drone": delivery.drone or "",
                "sorties": int(flown.at[d, delivery.drone])
                if delivery.drone in flown.columns
                else 0,
            }
            for model in RANGE_MODELS:
                margin = by_model[model].margins_km[d]
                row[f"margin_{model}_km"] = margin
                row[f"reachable_{model}"] = bool(np.isfinite(margin) and margin >= 0)
                options = tables[model][tables[model]["destination"] == d]
                radii = options.groupby("drone")["radius_km"].max()
                row[f"drones_{model}"] = ";".join(radii.index[radii >= r].astype(str))
            margin = row[f"margin_{settings.range_model}_km"]
            reached = row[f"reachable_{settings.range_model}"]
            row["shortfall_km"] = max(0.0, -margin) if np.isfinite(margin) else np.nan
            row["tight"] = bool(reached and margin < settings.tight_margin_km)
            row["status"] = destination_status(
                margin, delivery.drone, d in planned, settings.range_model, settings.tight_margin_km
            )
            assign_rows.append(row)
            if not reached:
                unreachable.append(d)
    return BaseLayout(
        k=k,
        bases=pd.DataFrame(base_rows),
        assignment=pd.DataFrame(assign_rows),
        rounds=rounds,
        destination_weight=weight,
        range_model=settings.range_model,
        unreachable=unreachable,
    )


def best_layout(layouts: list[BaseLayout]) -> BaseLayout:
    """The layout to keep (docs/model.md section 5): the smallest k whose bases reach every
    destination; if none does, the fewest unreachable destinations, then the smallest
    total shortfall (km), then the smallest k."""
    reaching = [lay for lay in layouts if not lay.unreachable]
    if reaching:
        return min(reaching, key=lambda lay: lay.k)
    return min(layouts, key=lambda lay: (len(lay.unreachable), lay.total_shortfall_km, lay.k))


def unreachable_text(layout: BaseLayout) -> str:
    """``"CMC (base 1): out of reach by 4.34 km with drone C (paper)"``, one per unreachable
    destination, joined by ``"; "``."""
    rows = layout.assignment.set_index("destination")
    return "; ".join(
        f"{d} (base {rows.at[d, 'base']}): {rows.at[d, 'status']}" for d in layout.unreachable
    )


def tight_text(layout: BaseLayout) -> str:
    """``"HPS (base 3, drone F): 0.07 km"``, one per reached destination whose margin under
    the layout's range model is tight, joined by ``"; "``."""
    a = layout.assignment
    return "; ".join(
        f"{r['destination']} (base {r['base']}, drone {r['delivery_drone']}): "
        f"{r[f'margin_{layout.range_model}_km']:.2f} km"
        for _, r in a[a["tight"].astype(bool)].iterrows()
    )


def _placer(
    field: Field,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    settings: BaseSettings,
    reach: dict[str, pd.DataFrame] | None,
) -> tuple[Callable[[int], BaseLayout], pd.DataFrame]:
    """k -> the layout of :func:`place_bases` for k, and the sampled road points. What it
    needs whatever k is made once: the road cells, the sampled road points, each
    destination's distance (km) from every road cell and, for paths as flown, the exact
    flown distance of one cell (None: the geodesic)."""
    roads = road_cells(field)
    roads.attrs["crs"] = field.grid.crs
    sample = sample_road_points(roads, settings.road_points, settings.seed)
    exact = None
    if settings.path == "flown":
        table = reach_table(reach[settings.range_model] if reach else plans, settings.range_model)
        cutoff = float(table["radius_km"].max()) + 1.0 if len(table) else 0.0
        distances = flown_distances(field, roads, destinations, settings.missions(), cutoff)
        by_id = destinations.set_index("id")

        def exact(d: str, cell: pd.Series) -> float:
            return flown_km(field, cell, by_id.loc[d], settings.missions())
    else:
        distances = geodesic_distances(roads, destinations)

    def place(k: int) -> BaseLayout:
        return place_bases(
            k=k,
            roads=roads,
            road_sample=sample,
            destinations=destinations,
            plans=plans,
            settings=settings,
            reach=reach,
            distances_km=distances,
            exact_km=exact,
        )

    return place, sample


def layout_for_k(
    k: int,
    *,
    field: Field,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    settings: BaseSettings,
    reach: dict[str, pd.DataFrame] | None = None,
) -> BaseLayout:
    """The bases :func:`choose_bases` places for ``k`` (the same inputs, seed and steps),
    whether or not its search tries that k: the layouts the trade-offs compare
    (docs/model.md section 14)."""
    place, _ = _placer(field, destinations, plans, settings, reach)
    return place(k)


def choose_bases(
    *,
    field: Field,
    destinations: pd.DataFrame,
    plans: pd.DataFrame,
    settings: BaseSettings,
    reach: dict[str, pd.DataFrame] | None = None,
) -> tuple[BaseLayout, list[BaseLayout], pd.DataFrame]:
    """Try k = 1, 2, ... up to ``settings.k_max`` and keep the first k whose bases (each
    judged by its delivery drone) reach every destination under ``settings.range_model``;
    if none does, the layout of :func:`best_layout` (fewest unreachable, then smallest total
    shortfall in km, then smallest k), whose assignment table records each shortfall.

    ``reach``: range model -> reach table of the load splits (None: the cargo-bay
    ``plans``). Distances are those of ``settings.path``: the geodesic (``straight``) or
    the path as flown (``flown``: :func:`flown_distances`). ``destinations`` must carry x,
    y (grid CRS, m), lon, lat, row and col. Returns the chosen layout, all layouts tried,
    and the sampled road points.
    """
    if settings.k_max > len(destinations):
        raise ConfigError(
            f"config key bases.k_max: {settings.k_max} bases for {len(destinations)} "
            "destination(s); k_max must not exceed the number of destinations"
        )
    place, sample = _placer(field, destinations, plans, settings, reach)
    layouts = []
    for k in range(1, settings.k_max + 1):
        layout = place(k)
        log.info(
            "k=%d: delivery drones %s, unreachable %s (shortfall km %s) after %d reweighting "
            "round(s)",
            k,
            layout.bases["delivery_drone"].tolist(),
            layout.unreachable,
            {d: round(s, 2) for d, s in layout.shortfalls_km.items()},
            layout.rounds,
        )
        layouts.append(layout)
        if not layout.unreachable:
            break
    return best_layout(layouts), layouts, sample


def flown_distances(
    field: Field,
    roads: pd.DataFrame,
    destinations: pd.DataFrame,
    missions: MissionSettings,
    cutoff_km: float = np.inf,
) -> dict[str, np.ndarray]:
    """The 3-D length (km) of the path as flown (:class:`dronego.routes.flown.FlownPaths`)
    from every road cell of ``roads`` to each destination (columns row, col): id -> array in
    the order of ``roads``. Cells farther than ``cutoff_km`` in a straight line (beyond every
    drone's reach) keep that straight 2-D distance, a lower bound of their path: out of reach
    either way; :func:`flown_km` gives any one cell's exactly."""
    width = field.grid.width
    size = field.grid.cell_size / 1000.0
    rows, cols = roads["row"].to_numpy(np.int64), roads["col"].to_numpy(np.int64)
    starts = rows * width + cols
    out = {}
    for _, d in destinations.iterrows():
        start = time.perf_counter()
        straight = np.hypot(rows - int(d["row"]), cols - int(d["col"])) * size
        near = straight <= cutoff_km
        paths = FlownPaths(field, int(d["row"]) * width + int(d["col"]), missions)
        km = straight.copy()
        km[near] = paths.lengths_km(starts[near])
        out[d["id"]] = km
        log.info(
            "paths as flown to %s from %d of %d road cells (within %.1f km) in %.1f s "
            "(%.0f %% round a no-fly zone)",
            d["id"],
            int(near.sum()),
            len(starts),
            cutoff_km,
            time.perf_counter() - start,
            100.0 * paths.detours / max(1, int(near.sum())),
        )
    return out


def flown_km(field: Field, cell: pd.Series, destination: pd.Series, missions: MissionSettings):
    """The 3-D length (km) of the path as flown from road ``cell`` (row, col) to
    ``destination`` (row, col)."""
    width = field.grid.width
    paths = FlownPaths(field, int(destination["row"]) * width + int(destination["col"]), missions)
    return float(paths.lengths_km(np.array([int(cell["row"]) * width + int(cell["col"])]))[0])
