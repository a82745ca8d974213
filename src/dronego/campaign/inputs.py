"""The campaign's settings from the configuration and the fleet (docs/model.md section 10)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from dronego.analysis.combine import reconnaissance_drones
from dronego.campaign.schedule import CampaignSettings
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.planner.plan import PlannerSettings
from dronego.walk.batch import max_flight_distance_m

#: The planner's starting loops for a pool: one road-following weight and branch loops only
#: (no turning-point loops). With a pool of some 40 sorties a base, the turning-point loops
#: (60 shortest-path searches per sortie) took minutes; the solve shares the roads out anyway.
POOL_THETAS = (0.8,)
POOL_TURNS = 0


def sortie_budget_m(fleet: Fleet, mfd_km: float | None, reserve_share: float) -> float:
    """The longest sortie (m): MFD * (1 - ``planner.reserve_share``), MFD ``walks.mfd_km`` or
    the reconnaissance drone's."""
    return max_flight_distance_m({"mfd_km": mfd_km}, fleet) * (1.0 - float(reserve_share))


def schedule_settings(fleet: Fleet, campaign: Mapping[str, Any]) -> CampaignSettings:
    """The scheduler's settings: ``campaign.hours`` and ``turnaround_min``, the
    reconnaissance drone's speed."""
    drone = reconnaissance_drone(fleet)
    settings = CampaignSettings(
        hours=float(campaign["hours"]),
        turnaround_min=float(campaign["turnaround_min"]),
        speed_kmh=float(fleet.drones.loc[drone, "speed_kmh"]),
    )
    settings.validate()
    return settings


def base_drones(fleet_table: pd.DataFrame, base: int, routes: int | None) -> int:
    """Reconnaissance drones of a base: ``planner.routes`` when set, else those of
    results/fleet/fleet.csv (rounded, at least 1), as the planner's fleet problem."""
    return int(routes) if routes else max(1, round(reconnaissance_drones(fleet_table, base)))


def pool_settings(
    budget_m: float, planner: Mapping[str, Any], campaign: Mapping[str, Any], seed: int
) -> PlannerSettings:
    """The planner's settings for a base's pool of sorties: ``campaign.time_limit_s`` and
    ``iteration_limit``, ``planner.exact_radius_m``, the seed; no progress checkpoints."""
    settings = PlannerSettings(
        budget_m=budget_m,
        time_limit_s=float(campaign["time_limit_s"]),
        iteration_limit=campaign["iteration_limit"],
        seed=int(seed),
        exact_radius_m=float(planner["exact_radius_m"]),
        progress_s=(),
        thetas=POOL_THETAS,
        turns=POOL_TURNS,
    )
    settings.validate()
    return settings
