"""The columns of route tables: walk shards, planned routes, pools and route exports."""

from __future__ import annotations

#: The per-walker columns of a walk table, in order (a shard adds base, experiment, route).
#: Planned routes (results/plans/) and pools (results/campaign/planner/pool/) fill them too.
WALK_COLUMNS = (
    "walker",
    "alpha",
    "beta",
    "outcome",
    "moves",
    "proposals",
    "distance_m",
    "coverage",
)

#: The planner's own columns of a planned route (results/plans/{base}.parquet), carried by
#: :func:`dronego.routes.tables.best_routes` when present; walk shards have none of them.
PLANNED_ROUTE_COLUMNS = ("problem", "routes", "vehicle", "set_coverage", "bound", "gap")

#: The columns of a route export (results/routes/*/best_routes.geojson) before the planner's:
#: experiment, base, the route's rank within them, the walk columns and its number of cells.
BEST_ROUTE_COLUMNS = ("experiment", "base", "rank", *WALK_COLUMNS, "cells")
