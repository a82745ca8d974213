"""Combining routes (docs/model.md section 8): pairs by CCR and by union coverage, fleet route sets.

Coverage counts the field importance of the distinct cells a route visits or overflies. Only
road cells (importance > 0) add to it, so route cell sets are kept as bit sets over the road
cells the candidate routes touch, one bit set per importance class: the importance of a union
is then a weighted popcount of an OR, for all pairs at once.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from dronego.data.field import Field
from dronego.data.grid import Grid
from dronego.fleet.reconnaissance import base_drones
from dronego.routes.geometry import route_cells, route_lines
from dronego.routes.reach import reach_importance

_POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.int64)


@dataclass
class RouteSets:
    """Bit sets of the road cells of ``n`` routes, per importance class, and their boxes."""

    bits: list[np.ndarray]  # per class: (n, bytes) uint8
    weights: np.ndarray  # importance of each class
    boxes: np.ndarray  # (n, 4): row min, col min, row max, col max of each route's cells
    coverage: np.ndarray  # importance of each route's cells

    def union_importance(self, i: int, others: np.ndarray | slice) -> np.ndarray:
        """Importance of route i's cells united with each of ``others``' cells."""
        total = 0.0
        for bits, weight in zip(self.bits, self.weights, strict=True):
            total = total + weight * _POPCOUNT[bits[i] | bits[others]].sum(axis=-1)
        return np.asarray(total, dtype=float)


def build_route_sets(routes: Sequence[np.ndarray], field: Field) -> RouteSets:
    """Bit sets of the road cells of ``routes`` (flat cell indices of the field grid)."""
    width = field.grid.width
    importance = field.importance.ravel()
    cells = [route_cells(r, width) for r in routes]
    roads = [c[importance[c] > 0] for c in cells]
    touched = np.unique(np.concatenate(roads)) if roads else np.zeros(0, np.int64)
    weights = np.unique(importance[touched]) if len(touched) else np.zeros(0)
    bits = []
    for w in weights:
        members = touched[importance[touched] == w]
        matrix = np.zeros((len(routes), len(members)), dtype=bool)
        for i, r in enumerate(roads):
            matrix[i, np.searchsorted(members, r[importance[r] == w])] = True
        bits.append(np.packbits(matrix, axis=1))
    boxes = np.array([_box(c, width) for c in cells], dtype=np.int64).reshape(-1, 4)
    coverage = np.array([float(importance[c].sum()) for c in cells])
    return RouteSets(bits, weights.astype(float), boxes, coverage)


def _box(cells: np.ndarray, width: int) -> list[int]:
    rows, cols = np.divmod(cells, width)
    return [int(rows.min()), int(cols.min()), int(rows.max()), int(cols.max())]


def road_table(field: Field) -> np.ndarray:
    """Summed-area table of road importance: S[r, c] = sum over rows < r, cols < c."""
    table = np.zeros((field.grid.height + 1, field.grid.width + 1))
    table[1:, 1:] = field.importance.astype(float).cumsum(0).cumsum(1)
    return table


def box_importance(table: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Road importance inside inclusive cell boxes (row0, col0, row1, col1), via the table."""
    r0, c0, r1, c1 = boxes.T
    return table[r1 + 1, c1 + 1] - table[r0, c1 + 1] - table[r1 + 1, c0] + table[r0, c0]


def best_pairs(sets: RouteSets, table: np.ndarray) -> pd.DataFrame:
    """For every pair (i < j): union importance NC, box importance A and CCR = NC / A.

    Returns the two rows of interest: the pair with the highest CCR (ties: larger NC) and the
    pair with the largest NC (ties: larger CCR), columns kind, i, j, NC, A, CCR.
    """
    n = len(sets.coverage)
    best = {"max_ccr": None, "max_nc": None}
    for i in range(n - 1):
        others = np.arange(i + 1, n)
        nc = sets.union_importance(i, others)
        box = np.column_stack(
            [
                np.minimum(sets.boxes[i, 0], sets.boxes[others, 0]),
                np.minimum(sets.boxes[i, 1], sets.boxes[others, 1]),
                np.maximum(sets.boxes[i, 2], sets.boxes[others, 2]),
                np.maximum(sets.boxes[i, 3], sets.boxes[others, 3]),
            ]
        )
        area = box_importance(table, box)
        ccr = np.divide(nc, area, out=np.zeros_like(nc), where=area > 0)
        for kind, key in (("max_ccr", (ccr, nc)), ("max_nc", (nc, ccr))):
            order = np.lexsort((-key[1], -key[0]))[0]
            candidate = (
                key[0][order],
                key[1][order],
                i,
                int(others[order]),
                nc[order],
                area[order],
                ccr[order],
            )
            if best[kind] is None or candidate[:2] > best[kind][:2]:
                best[kind] = candidate
    rows = []
    for kind, value in best.items():
        if value is not None:
            _, _, i, j, nc, area, ccr = value
            rows.append(
                {"kind": kind, "i": i, "j": j, "NC": float(nc), "A": float(area), "CCR": float(ccr)}
            )
    return pd.DataFrame(rows, columns=["kind", "i", "j", "NC", "A", "CCR"])


def greedy_set(sets: RouteSets, n: int) -> list[tuple[int, float]]:
    """Up to ``n`` routes chosen greedily by the gain in union coverage: (index, union NC)."""
    chosen: list[tuple[int, float]] = []
    union = [np.zeros(b.shape[1], dtype=np.uint8) for b in sets.bits]
    current = 0.0
    for _ in range(min(n, len(sets.coverage))):
        totals = np.zeros(len(sets.coverage))
        for bits, weight, u in zip(sets.bits, sets.weights, union, strict=True):
            totals += weight * _POPCOUNT[bits | u].sum(axis=1)
        for index, _ in chosen:
            totals[index] = -np.inf
        pick = int(np.argmax(totals))
        if totals[pick] <= current and chosen:
            break
        union = [u | bits[pick] for u, bits in zip(union, sets.bits, strict=True)]
        current = float(totals[pick])
        chosen.append((pick, current))
    return chosen


def combine_base_routes(
    walks: pd.DataFrame,
    field: Field,
    base_cell: tuple[int, int],
    mfd_m: float,
    top: int,
    fleet_routes: int,
) -> tuple[pd.DataFrame, pd.DataFrame, list[np.ndarray]]:
    """Pairs and the fleet route set of one base's walks (with routes).

    Candidates are the ``top`` feasible (home) routes by coverage. Returns the pair table
    (kind, walkers, NC, A, CCR, reach-normalised NC), the greedy set of ``fleet_routes`` routes
    (order, walker, coverage, union NC, reach-normalised union) and the cell sets of that set.
    Reach-normalised: divided by the road importance within reach of the base, over land with
    round trips of at most ``mfd_m`` metres (:func:`dronego.routes.reach.reach_importance`).
    """
    feasible = walks[walks["outcome"] == "home"]
    candidates = feasible.sort_values(["coverage", "walker"], ascending=[False, True]).head(top)
    reach = reach_importance(field, base_cell, mfd_m)
    routes = [np.asarray(r) for r in candidates["route"]]
    walkers = candidates["walker"].to_numpy()
    if len(routes) < 2:
        pairs = pd.DataFrame(
            columns=[
                "kind",
                "walker_a",
                "walker_b",
                "NC",
                "A",
                "CCR",
                "reach_importance",
                "reach_normalised",
            ]
        )
    else:
        sets = build_route_sets(routes, field)
        pairs = best_pairs(sets, road_table(field))
        pairs["walker_a"] = walkers[pairs["i"]]
        pairs["walker_b"] = walkers[pairs["j"]]
        pairs["reach_importance"] = reach
        pairs["reach_normalised"] = pairs["NC"] / reach if reach > 0 else np.nan
        pairs = pairs.drop(columns=["i", "j"])
    chosen_rows, chosen_cells = [], []
    if routes:
        sets = build_route_sets(routes, field)
        for order, (index, union) in enumerate(greedy_set(sets, fleet_routes), start=1):
            chosen_rows.append(
                {
                    "order": order,
                    "walker": int(walkers[index]),
                    "coverage": float(sets.coverage[index]),
                    "union_NC": union,
                    "reach_normalised": union / reach if reach > 0 else np.nan,
                }
            )
            chosen_cells.append(route_cells(routes[index], field.grid.width))
    chosen = pd.DataFrame(
        chosen_rows, columns=["order", "walker", "coverage", "union_NC", "reach_normalised"]
    )
    return pairs, chosen, chosen_cells


def chosen_route_features(
    walks: pd.DataFrame, pairs: pd.DataFrame, chosen: pd.DataFrame, grid: Grid, base: int
) -> list[dict]:
    """GeoJSON-ready records (EPSG:4326 LineStrings) of the routes of one base's pairs (role
    ``<kind>_pair``) and fleet set (role ``fleet``, with its ``order``); ``walks`` holds the
    base's walkers with routes."""
    by_walker = walks.set_index("walker")
    features = []
    for p in pairs.itertuples():
        for walker in (p.walker_a, p.walker_b):
            features.append(
                {
                    "base": base,
                    "role": f"{p.kind}_pair",
                    "walker": int(walker),
                    "coverage": float(by_walker.loc[walker, "coverage"]),
                    "geometry": route_lines(grid, by_walker.loc[walker, "route"]),
                }
            )
    for c in chosen.itertuples():
        features.append(
            {
                "base": base,
                "role": "fleet",
                "walker": int(c.walker),
                "coverage": c.coverage,
                "order": c.order,
                "geometry": route_lines(grid, by_walker.loc[c.walker, "route"]),
            }
        )
    return features


def island_coverage(field: Field, cells: set[int]) -> dict[str, float]:
    """Road importance of the union of flat cell indices ``cells`` (``union_NC``), of all
    land cells (``island_road_importance``) and their ratio (``share``)."""
    importance = field.importance.ravel()
    total = float(importance[field.land.ravel() == 1].sum())
    union = float(importance[np.fromiter(cells, dtype=np.int64)].sum()) if cells else 0.0
    return {
        "union_NC": union,
        "island_road_importance": total,
        "share": union / total if total else np.nan,
    }


def combine_experiment_routes(
    walks: pd.DataFrame,
    field: Field,
    bases: pd.DataFrame,
    fleet: pd.DataFrame,
    mfd_m: float,
    top: int,
    fleet_routes: int | None,
    experiment: str,
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Route pairs and fleet route sets of every base of one experiment (docs/model.md
    section 8), with the island coverage of all the bases' fleet routes together.

    ``walks``: the experiment's walkers with routes (column ``base``); ``bases``:
    ``results/bases/bases.csv`` (base, row, col); ``fleet``: ``results/fleet/fleet.csv``, whose
    reconnaissance drones give a base's number of fleet routes when ``fleet_routes`` is None.
    Returns the tables ``pairs``, ``fleet_routes`` (:func:`combine_base_routes` per base, with
    ``experiment`` and ``base`` columns), ``island`` (one row: experiment, bases, routes and
    :func:`island_coverage`) and the chosen routes' records (:func:`chosen_route_features`,
    with ``experiment``; a ``geometry`` column of EPSG:4326 LineStrings).
    """
    pair_tables, set_tables, features, island_cells = [], [], [], set()
    for base in bases.itertuples():
        mine = walks[walks["base"] == base.base]
        n_routes = base_drones(fleet, base.base, fleet_routes)
        pairs, chosen, cells = combine_base_routes(
            mine, field, (base.row, base.col), mfd_m, top, n_routes
        )
        features += chosen_route_features(mine, pairs, chosen, field.grid, base.base)
        pairs.insert(0, "base", base.base)
        chosen.insert(0, "base", base.base)
        pair_tables.append(pairs)
        set_tables.append(chosen)
        for c in cells:
            island_cells.update(c.tolist())
    routes_count = int(sum(len(t) for t in set_tables))
    island = pd.DataFrame(
        [
            {
                "experiment": experiment,
                "bases": len(bases),
                "routes": routes_count,
                **island_coverage(field, island_cells),
            }
        ]
    )
    pairs = pd.concat(pair_tables, ignore_index=True)
    chosen = pd.concat(set_tables, ignore_index=True)
    for table in (pairs, chosen):
        table.insert(0, "experiment", experiment)
    return pairs, chosen, island, pd.DataFrame(features).assign(experiment=experiment)
