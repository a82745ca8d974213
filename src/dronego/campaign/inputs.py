"""The campaign's settings from the configuration and the fleet (docs/model.md section 10).

:class:`SortieSettings` are those of a base's candidate sorties (rule plan_sorties),
:class:`CampaignRunSettings` those of a source's campaign (rule plan_campaign); each reads
its config keys once, through :meth:`CampaignSettings.from_config
<dronego.campaign.schedule.CampaignSettings.from_config>` (the schedule) and
:meth:`PlannerSettings.from_config <dronego.planner.plan.PlannerSettings.from_config>` (the
planner and the sortie budget).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from dronego.campaign.schedule import CampaignSettings
from dronego.errors import ConfigError
from dronego.export.settings import MissionSettings
from dronego.fleet.reconnaissance import sortie_budget_m
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.planner.plan import PlannerSettings

#: The planner's starting loops for a pool: one road-following weight and branch loops only
#: (no turning-point loops). With a pool of some 40 sorties a base, the turning-point loops
#: (60 shortest-path searches per sortie) took minutes; the solve shares the roads out anyway.
POOL_THETAS = (0.8,)
POOL_TURNS = 0


def pool_settings(
    planner: Mapping[str, Any],
    campaign: Mapping[str, Any],
    mfd_km: float | None,
    fleet: Fleet,
    seed: int,
    speed_kmh: float,
) -> PlannerSettings:
    """The planner's settings for a base's pool of sorties: the sortie budget of sorties flown
    at ``speed_kmh`` (the schedule's speed: :func:`~dronego.fleet.reconnaissance.sortie_budget_m`)
    and ``planner.exact_radius_m``, ``campaign.time_limit_s`` and ``iteration_limit`` (per
    solve), the seed; no progress checkpoints; the pool's starting loops."""
    return PlannerSettings.from_config(
        planner,
        mfd_km,
        fleet,
        seed,
        budget_m=sortie_budget_m(mfd_km, fleet, planner["reserve_share"], speed_kmh),
        time_limit_s=float(campaign["time_limit_s"]),
        iteration_limit=campaign["iteration_limit"],
        progress_s=(),
        thetas=POOL_THETAS,
        turns=POOL_TURNS,
    )


@dataclass(frozen=True)
class SortieSettings:
    """The settings of a base's candidate sorties: ``schedule`` (how many sorties a drone
    flies in the horizon), ``planner`` (the pool's solver; its ``budget_m`` is the longest
    sortie, m; its ``routes`` the drones per base, ``planner.routes``) and ``method``
    (``campaign.method``: joint or sequential)."""

    schedule: CampaignSettings
    planner: PlannerSettings
    method: str

    @classmethod
    def from_config(
        cls,
        campaign: Mapping[str, Any],
        planner: Mapping[str, Any],
        mfd_km: float | None,
        fleet: Fleet,
        seed: int,
        missions: Mapping[str, Any] | None = None,
        bbox: Sequence[float] | None = None,
    ) -> SortieSettings:
        """From the config's ``campaign`` keys (hours, turnaround_min, method, time_limit_s,
        iteration_limit; start, timezone, windows), ``planner`` keys (routes, reserve_share,
        exact_radius_m), ``walks.mfd_km``, the fleet, the seed, ``missions`` (the speed cap)
        and ``region.bbox`` (daylight)."""
        schedule = CampaignSettings.from_config(campaign, fleet, missions, bbox)
        return cls(
            schedule=schedule,
            planner=pool_settings(planner, campaign, mfd_km, fleet, seed, schedule.speed_kmh),
            method=str(campaign["method"]),
        )


@dataclass(frozen=True)
class CampaignRunSettings:
    """The settings of a source's campaign: ``schedule``, ``budget_m`` (the longest sortie,
    m: a walk candidate must fit it, and the reach of every base is judged by it), ``drone``
    (the reconnaissance drone's name), ``routes`` (``planner.routes``), ``targets`` (shares of
    the reach the log reports the hours to), ``missions`` (how the flight plans are made,
    config ``missions``) and ``min_new_share`` (``campaign.min_new_share``: a sortie that
    would film less than this share of its base's reach, the road importance within reach of
    the base, is not flown)."""

    schedule: CampaignSettings
    budget_m: float
    drone: str
    routes: int | None = None
    targets: tuple[float, ...] = ()
    missions: MissionSettings = field(default_factory=MissionSettings)
    min_new_share: float = 0.0

    def __post_init__(self) -> None:
        if not 0 <= self.min_new_share < 1:
            raise ConfigError(
                f"config key campaign.min_new_share: {self.min_new_share} is not in [0, 1)"
            )

    @classmethod
    def from_config(
        cls,
        campaign: Mapping[str, Any],
        planner: Mapping[str, Any],
        mfd_km: float | None,
        fleet: Fleet,
        missions: Mapping[str, Any],
        bbox: Sequence[float] | None = None,
    ) -> CampaignRunSettings:
        """From the config's ``campaign`` keys (hours, turnaround_min, targets; start,
        timezone, windows; min_new_share, 0 when absent), ``planner`` keys (routes,
        reserve_share), ``walks.mfd_km``, the fleet, the ``missions`` section (speed cap and
        flight plans) and ``region.bbox`` (daylight)."""
        schedule = CampaignSettings.from_config(campaign, fleet, missions, bbox)
        return cls(
            schedule=schedule,
            budget_m=sortie_budget_m(mfd_km, fleet, planner["reserve_share"], schedule.speed_kmh),
            drone=str(reconnaissance_drone(fleet)),
            routes=planner["routes"],
            targets=tuple(float(t) for t in campaign["targets"]),
            missions=MissionSettings.from_config(missions),
            min_new_share=float(campaign.get("min_new_share", 0.0)),
        )
